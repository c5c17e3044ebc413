//! The `halfstep` command line: the workbench with no arguments, headless subcommands otherwise.

mod cli;

use clap::{Parser, Subcommand};
use cli::fis::FisCmd;
use std::path::PathBuf;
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
    /// Write the model as URDF (the plain rigid-body tree; joint names carry the paper's numbers).
    ExportUrdf {
        /// Output file (stdout if absent).
        #[arg(short, long)]
        o: Option<PathBuf>,
    },
    /// Read one JSON state {q, v, a|tau} on stdin; print tau, a, com, root_wrench, zmp as JSON.
    Dynamics,
    /// Print the joints, link masses, total mass, standing height and CoM.
    Model {
        /// JSON output.
        #[arg(long)]
        json: bool,
    },
    /// Solve the reference half-step (semi-inverse method) and summarise it.
    Reference {
        /// Scenario file (default: the built-in paper scenario).
        scenario: Option<PathBuf>,
        /// Write every sample as CSV.
        #[arg(long)]
        csv: Option<PathBuf>,
        /// JSON summary.
        #[arg(long)]
        json: bool,
    },
    /// Simulate the perturbed half-step with one local regulator and print its metrics.
    Run {
        /// Scenario file (default: the built-in paper scenario).
        scenario: Option<PathBuf>,
        /// Controller: baseline (u_ref only), zmp_only, pid or fuzzy (default: the scenario's local regulator).
        #[arg(long)]
        controller: Option<String>,
        /// Write every sample as CSV.
        #[arg(long)]
        csv: Option<PathBuf>,
        /// JSON output.
        #[arg(long)]
        json: bool,
    },
    /// Run both local regulators on the same scenario and check the paper's three claims.
    Compare {
        /// Scenario file (default: the built-in paper scenario).
        scenario: Option<PathBuf>,
        /// JSON output.
        #[arg(long)]
        json: bool,
    },
    /// The small-disturbance boundary: the perturbation scaled over amplitudes for the four
    /// lateral/medial sign patterns of (9, 15, 16, 22); per controller the largest amplitude that
    /// keeps balance and the largest that is small (the error diminishes).
    Boundary {
        /// Scenario file (default: the built-in paper scenario).
        scenario: Option<PathBuf>,
        /// Amplitudes in degrees, comma-separated, increasing (default 0.25,0.5,…,8).
        #[arg(long)]
        amplitudes: Option<String>,
        /// JSON output.
        #[arg(long)]
        json: bool,
    },
    /// Fuzzy inference systems: evaluate, surface, convert (.fis, .fll, .toml, .json).
    Fis {
        #[command(subcommand)]
        cmd: FisCmd,
    },
    /// Render one recorded instant of a run offscreen to a PNG (needs the `gui` feature).
    Screenshot {
        /// Scenario file (default: the built-in paper scenario).
        scenario: Option<PathBuf>,
        /// Local regulator: pid or fuzzy (default: the scenario's).
        #[arg(long)]
        controller: Option<String>,
        /// Time in seconds, `start` or `end`; the nearest recorded sample is drawn.
        #[arg(long)]
        time: String,
        /// View: perspective, sagittal, frontal or top.
        #[arg(long, default_value = "perspective")]
        view: String,
        /// Image size WxH, pixels.
        #[arg(long, default_value = "1280x800")]
        size: String,
        /// Actual body style: solid, ghost, stick or hidden.
        #[arg(long, default_value = "solid")]
        actual: String,
        /// Reference body style: solid, ghost, stick or hidden.
        #[arg(long, default_value = "ghost")]
        reference: String,
        /// Output PNG file.
        #[arg(short = 'o', long = "output")]
        o: PathBuf,
    },
    /// Write the paper's figures (Figs. 5–11) as PNGs and metrics.md into a directory (needs the `gui` feature).
    Figures {
        /// Scenario file (default: the built-in paper scenario).
        scenario: Option<PathBuf>,
        /// Output directory (created).
        #[arg(short = 'o', long = "output")]
        o: PathBuf,
    },
    /// Time the core algorithms (median ns per call).
    Bench {
        /// One JSON line.
        #[arg(long)]
        json: bool,
        /// A few calls only (a smoke test, not a measurement).
        #[arg(long)]
        quick: bool,
    },
}

fn run(cmd: Cmd) -> cli::CliResult {
    match cmd {
        Cmd::ExportUrdf { o } => cli::core::export_urdf(o.as_deref()),
        Cmd::Dynamics => cli::core::dynamics_cmd(),
        Cmd::Model { json } => cli::core::model_cmd(json),
        Cmd::Reference {
            scenario,
            csv,
            json,
        } => cli::experiment::reference_cmd(scenario.as_deref(), csv.as_deref(), json),
        Cmd::Run {
            scenario,
            controller,
            csv,
            json,
        } => cli::experiment::run_cmd(
            scenario.as_deref(),
            controller.as_deref(),
            csv.as_deref(),
            json,
        ),
        Cmd::Compare { scenario, json } => cli::experiment::compare_cmd(scenario.as_deref(), json),
        Cmd::Boundary {
            scenario,
            amplitudes,
            json,
        } => cli::experiment::boundary_cmd(scenario.as_deref(), amplitudes.as_deref(), json),
        Cmd::Fis { cmd } => Ok(cli::fis::run(&cmd, &mut std::io::stdout())?),
        Cmd::Bench { json, quick } => cli::bench::bench_cmd(json, quick),
        #[cfg(feature = "gui")]
        Cmd::Screenshot {
            scenario,
            controller,
            time,
            view,
            size,
            actual,
            reference,
            o,
        } => cli::figures::screenshot_cmd(&cli::figures::ScreenshotArgs {
            scenario: scenario.as_deref(),
            controller: controller.as_deref(),
            time: &time,
            view: &view,
            size: &size,
            actual: &actual,
            reference: &reference,
            out: &o,
        }),
        #[cfg(feature = "gui")]
        Cmd::Figures { scenario, o } => cli::figures::figures_cmd(scenario.as_deref(), &o),
        #[cfg(not(feature = "gui"))]
        Cmd::Screenshot { .. } | Cmd::Figures { .. } => {
            anyhow::bail!("this command needs the `gui` feature: rebuild with `--features gui`")
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let Some(cmd) = cli.cmd else {
        return workbench();
    };
    match run(cmd) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("halfstep: {e:#}");
            ExitCode::from(2)
        }
    }
}

const HEADLESS: &str = "headless commands still work: run, compare, boundary, reference, screenshot, figures, fis, dynamics, model, export-urdf, bench";

#[cfg(feature = "gui")]
fn workbench() -> ExitCode {
    match halfstep::workbench::window::run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("halfstep: cannot open the workbench: {e}; {HEADLESS}");
            ExitCode::from(2)
        }
    }
}

#[cfg(not(feature = "gui"))]
fn workbench() -> ExitCode {
    eprintln!("halfstep: built without the `gui` feature, no workbench; {HEADLESS}");
    ExitCode::from(2)
}
