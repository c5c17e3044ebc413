//! The `halfstep` command line: the workbench with no arguments, headless subcommands otherwise.

use clap::{Parser, Subcommand};
use halfstep::fuzzy::cli::FisCmd;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "halfstep",
    version,
    about = "Humanoid balance-control workbench (PID vs fuzzy, ZMP)"
)]
struct Cli {
    #[command(subcommand)]
    cmd: Option<Cmd>,
}

#[derive(Subcommand)]
enum Cmd {
    /// Fuzzy inference systems: evaluate, surface, convert (.fis, .fll, .toml, .json).
    Fis {
        #[command(subcommand)]
        cmd: FisCmd,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.cmd {
        None => {
            eprintln!("halfstep: the workbench is not built yet");
            ExitCode::from(2)
        }
        Some(Cmd::Fis { cmd }) => report(halfstep::fuzzy::cli::run(&cmd, &mut std::io::stdout())),
    }
}

/// One line on stderr and exit code 2 on failure.
fn report(r: halfstep::Result<()>) -> ExitCode {
    match r {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("halfstep: {e}");
            ExitCode::from(2)
        }
    }
}
