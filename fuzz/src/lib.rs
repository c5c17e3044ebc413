//! The fuzz targets' library: the checks (shared, through `#[path]`, with the stable replay test
//! `tests/fuzz_corpus.rs`) and the in-process driver of `halfstep dynamics`.

pub mod checks;
pub mod dynamics_cmd;

/// As `src/cli/mod.rs` defines it: what the binary's `core.rs` (below) names as `super::CliResult`.
pub type CliResult<T = ()> = anyhow::Result<T>;

/// The binary's `src/cli/core.rs` (`halfstep dynamics` and its state reader), compiled here.
#[allow(dead_code, clippy::all)]
#[path = "../../src/cli/core.rs"]
mod cli_core;
