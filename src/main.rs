//! The `halfstep` command line: the workbench with no arguments, headless subcommands otherwise.

use clap::{Parser, Subcommand};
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
enum Cmd {}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.cmd {
        None => {
            eprintln!("halfstep: the workbench is not built yet");
            ExitCode::from(2)
        }
    }
}
