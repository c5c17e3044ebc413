//! The fuzz targets' library: the checks (shared, through `#[path]`, with the stable replay test
//! `tests/fuzz_corpus.rs`) and the in-process driver of `halfstep dynamics`.

pub mod checks;
pub mod dynamics_cmd;

/// The word of the planted crash: see [`canary`].
pub const CANARY: &[u8] = b"HALFSTEP_FUZZ_CANARY";

/// The planted crash of the guide's CI run (issue 22; `tests/doc_examples/ci_run.rs`): with
/// `HALFSTEP_FUZZ_CANARY` set in the environment, an input that contains [`CANARY`] panics, so
/// that the guide's `cargo fuzz tmin TARGET artifacts/TARGET/crash-…` line has a crash to
/// minimise in CI (there is no real one to hand). Without the variable it does nothing; every
/// target calls it first.
pub fn canary(data: &[u8]) {
    static ON: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    if *ON.get_or_init(|| std::env::var_os("HALFSTEP_FUZZ_CANARY").is_some())
        && data.windows(CANARY.len()).any(|w| w == CANARY)
    {
        panic!("the planted crash (HALFSTEP_FUZZ_CANARY is set and the input holds its word)");
    }
}

/// As `src/cli/mod.rs` defines it: what the binary's `core.rs` (below) names as `super::CliResult`.
pub type CliResult<T = ()> = anyhow::Result<T>;

/// The binary's `src/cli/core.rs` (`halfstep dynamics` and its state reader), compiled here.
#[allow(dead_code, clippy::all)]
#[path = "../../src/cli/core.rs"]
mod cli_core;
