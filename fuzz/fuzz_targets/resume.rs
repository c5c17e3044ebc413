//! libFuzzer target `resume`: the checks of [`halfstep_fuzz::checks::resume`] (shared with
//! `tests/fuzz_corpus.rs`); a failed check panics, which libFuzzer reports as a crash.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    halfstep_fuzz::canary(data);
    halfstep_fuzz::checks::resume::check(data)
});
