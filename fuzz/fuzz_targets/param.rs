//! libFuzzer target `param`: the checks of [`halfstep_fuzz::checks::param`] (shared with
//! `tests/fuzz_corpus.rs`); a failed check panics, which libFuzzer reports as a crash.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    halfstep_fuzz::canary(data);
    halfstep_fuzz::checks::param::check(data)
});
