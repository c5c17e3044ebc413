//! libFuzzer target `dynamics`: `halfstep dynamics` (the binary's `src/cli/core.rs`) run
//! in-process on the input as stdin, judged by [`halfstep_fuzz::checks::dynamics::judge`]
//! (shared with `tests/fuzz_corpus.rs`, which runs the binary).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    halfstep_fuzz::canary(data);
    let outcome = halfstep_fuzz::dynamics_cmd::run(data);
    halfstep_fuzz::checks::dynamics::judge(data, outcome);
});
