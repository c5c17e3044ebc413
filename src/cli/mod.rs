//! Subcommand implementations of the `halfstep` binary (the library never prints).

pub mod animate;
pub mod bench;
pub mod core;
pub mod design;
pub mod experiment;
#[cfg(feature = "gui")]
pub mod figures;
pub mod fis;
pub mod import;
pub mod interrupt;
pub mod progress;
pub mod sweep;

/// A CLI failure: printed as one line `halfstep: …`, exit code 2.
pub type CliResult<T = ()> = anyhow::Result<T>;
