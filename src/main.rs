//! The `halfstep` command line: the workbench with no arguments, headless subcommands otherwise.

mod cli;

use clap::{Parser, Subcommand, ValueEnum};
use cli::fis::FisCmd;
use halfstep::sim::Controller;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "halfstep",
    version,
    about = "Humanoid balance-control workbench (PID vs fuzzy, ZMP)",
    after_help = cli::interrupt::HELP
)]
struct Cli {
    #[command(subcommand)]
    cmd: Option<Cmd>,
}

#[derive(Subcommand)]
enum Cmd {
    /// Write the model as URDF (the plain rigid-body tree; joint names carry the paper's numbers).
    ExportUrdf {
        /// Scenario whose body to write (default: the built-in paper body, 75 kg, 1.75 m).
        scenario: Option<PathBuf>,
        /// Output file (stdout if absent).
        #[arg(short, long)]
        o: Option<PathBuf>,
    },
    /// Read one JSON state {q, v, a|tau} on stdin; print tau, a, com, root_wrench, zmp as JSON.
    Dynamics,
    /// Print the joints, link masses, total mass, standing height and CoM.
    Model {
        /// Scenario whose body to describe (default: the built-in paper body).
        scenario: Option<PathBuf>,
        /// JSON output.
        #[arg(long)]
        json: bool,
    },
    /// Solve the reference half-step (semi-inverse method) and summarise it.
    Reference {
        /// Scenario file (default: the built-in paper scenario).
        scenario: Option<PathBuf>,
        /// Write every sample as CSV (t, q and q̇ of every joint, ZMP reference and actual, CoM).
        #[arg(long)]
        csv: Option<PathBuf>,
        /// JSON summary.
        #[arg(long)]
        json: bool,
    },
    /// Simulate the perturbed half-step with one controller (the ablation: baseline, zmp_only, pid, fuzzy) and print its metrics.
    Run {
        /// Scenario file (default: the built-in paper scenario).
        scenario: Option<PathBuf>,
        /// Controller: baseline (u_ref only), zmp_only, pid or fuzzy (default: the scenario's local regulator).
        #[arg(long, value_enum, ignore_case = true)]
        controller: Option<ControllerArg>,
        /// Write every sample as CSV (ZMP, CoM, capture point, per joint q, q̇, q_ref, u_ref, Δu; gains).
        #[arg(long)]
        csv: Option<PathBuf>,
        /// Half-steps to walk (sets `timing.steps`; default: the scenario's).
        #[arg(long)]
        steps: Option<usize>,
        /// JSON output.
        #[arg(long)]
        json: bool,
    },
    /// Run the ablation (baseline, zmp_only, pid, fuzzy) and capture_step on the same scenario and check the paper's claims.
    Compare {
        /// Scenario file (default: the built-in paper scenario).
        scenario: Option<PathBuf>,
        /// Half-steps to walk (sets `timing.steps`; default: the scenario's).
        #[arg(long)]
        steps: Option<usize>,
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
        /// Half-steps to walk (sets `timing.steps`; default: the scenario's). Beyond 1 the five
        /// controllers run and each gets `walk_deg` (all steps without a fall).
        #[arg(long)]
        steps: Option<usize>,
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
        /// Controller: baseline, zmp_only, pid or fuzzy (default: the scenario's local regulator).
        #[arg(long, value_enum, ignore_case = true)]
        controller: Option<ControllerArg>,
        /// Time in seconds, `start` or `end`; the nearest recorded sample is drawn.
        #[arg(long)]
        time: String,
        /// View: perspective, sagittal, frontal or top.
        #[arg(long, value_enum, ignore_case = true, default_value = "perspective")]
        view: ViewArg,
        /// Image size WxH, pixels.
        #[arg(long, default_value = "1280x800")]
        size: String,
        /// Actual body style: solid, ghost, stick or hidden.
        #[arg(long, value_enum, ignore_case = true, default_value = "solid")]
        actual: StyleArg,
        /// Reference body style: solid, ghost, stick or hidden.
        #[arg(long, value_enum, ignore_case = true, default_value = "ghost")]
        reference: StyleArg,
        /// Output PNG file.
        #[arg(short = 'o', long = "output")]
        o: PathBuf,
    },
    /// Write the paper's figures (Figs. 5–11), the time series and the boundary as PNG and/or SVG, with metrics.md and figures.md, into a directory (needs the `gui` feature).
    #[command(after_help = cli::interrupt::HELP)]
    Figures {
        /// Scenario file (default: the built-in paper scenario).
        scenario: Option<PathBuf>,
        /// Output directory (created).
        #[arg(short = 'o', long = "output")]
        o: PathBuf,
        /// Which files each figure is written as: png, svg or both.
        #[arg(long, value_enum, ignore_case = true, default_value = "both")]
        format: FormatArg,
        /// Amplitudes of the boundary figure, degrees, comma-separated (default: 0.25 to 8 in 0.25 steps, as `boundary`).
        #[arg(long)]
        amplitudes: Option<String>,
        /// Half-steps to walk (sets `timing.steps`; default: the scenario's).
        #[arg(long)]
        steps: Option<usize>,
    },
    /// Write the run as an animated GIF, or a numbered PNG sequence for FILE.png (needs the `gui` feature).
    #[command(after_help = cli::interrupt::HELP)]
    Animate(cli::animate::AnimateArgs),
    /// Check a robot's URDF (and its joint-role map): tree, masses, roles; with --sole, the tree re-rooted at that sole.
    ImportUrdf(cli::import::ImportArgs),
    /// Design a scenario's reference gait (`[gait]`, `[zmp_reference]`) for its model's size: the built-in body or a `[model]` robot.
    DesignGait(cli::design::DesignArgs),
    /// Many runs: a grid or Latin hypercube of parameter values, one JSON line per run.
    #[command(after_help = cli::interrupt::HELP)]
    Sweep(cli::sweep::SweepArgs),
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

/// `--controller`: which terms of Eq. 1 run.
#[derive(Clone, Copy, Debug, ValueEnum)]
enum ControllerArg {
    /// u_ref only.
    #[value(name = "baseline")]
    Baseline,
    /// u_ref + Δu_ZMP.
    #[value(name = "zmp_only")]
    ZmpOnly,
    /// + the local PID.
    #[value(name = "pid")]
    Pid,
    /// + the fuzzy local regulator.
    #[value(name = "fuzzy")]
    Fuzzy,
    /// pid + step adjustment with a re-planned ZMP offset, swing tracking (issue 19).
    #[value(name = "capture_step")]
    CaptureStep,
}

impl ControllerArg {
    fn get(self) -> Controller {
        match self {
            ControllerArg::Baseline => Controller::Baseline,
            ControllerArg::ZmpOnly => Controller::ZmpOnly,
            ControllerArg::Pid => Controller::Pid,
            ControllerArg::Fuzzy => Controller::Fuzzy,
            ControllerArg::CaptureStep => Controller::CaptureStep,
        }
    }
}

/// `--view`: a camera preset.
#[derive(Clone, Copy, Debug, ValueEnum)]
enum ViewArg {
    Perspective,
    Sagittal,
    Frontal,
    Top,
}

#[cfg_attr(not(feature = "gui"), allow(dead_code))]
impl ViewArg {
    fn get(self) -> halfstep::scene::View {
        use halfstep::scene::View;
        match self {
            ViewArg::Perspective => View::Perspective,
            ViewArg::Sagittal => View::Sagittal,
            ViewArg::Frontal => View::Frontal,
            ViewArg::Top => View::Top,
        }
    }
}

/// `--format`: which files `figures` writes.
#[derive(Clone, Copy, Debug, ValueEnum)]
enum FormatArg {
    /// PNG only.
    Png,
    /// SVG only.
    Svg,
    /// PNG and SVG.
    Both,
}

#[cfg(feature = "gui")]
impl FormatArg {
    fn get(self) -> cli::figures::Format {
        use cli::figures::Format;
        match self {
            FormatArg::Png => Format::Png,
            FormatArg::Svg => Format::Svg,
            FormatArg::Both => Format::Both,
        }
    }
}

/// `--actual`, `--reference`: how a body is drawn.
#[derive(Clone, Copy, Debug, ValueEnum)]
enum StyleArg {
    Solid,
    Ghost,
    Stick,
    #[value(alias = "none")]
    Hidden,
}

#[cfg_attr(not(feature = "gui"), allow(dead_code))]
impl StyleArg {
    fn get(self) -> halfstep::scene::BodyStyle {
        use halfstep::scene::BodyStyle;
        match self {
            StyleArg::Solid => BodyStyle::Solid,
            StyleArg::Ghost => BodyStyle::Ghost,
            StyleArg::Stick => BodyStyle::Stick,
            StyleArg::Hidden => BodyStyle::Hidden,
        }
    }
}

/// A clap usage error as one line (`halfstep: invalid value 'x' for '--view <VIEW>' [possible
/// values: …]`), like every other bad input.
fn one_line(e: &clap::Error) -> String {
    let text = e.render().to_string();
    text.lines()
        .map(str::trim)
        .filter(|l| {
            !l.is_empty() && !l.starts_with("Usage:") && !l.starts_with("For more information")
        })
        .map(|l| l.trim_start_matches("error: "))
        .collect::<Vec<_>>()
        .join(" ")
}

fn run(cmd: Cmd) -> cli::CliResult {
    match cmd {
        Cmd::ExportUrdf { scenario, o } => {
            cli::core::export_urdf(scenario.as_deref(), o.as_deref())
        }
        Cmd::Dynamics => cli::core::dynamics_cmd(),
        Cmd::Model { scenario, json } => cli::core::model_cmd(scenario.as_deref(), json),
        Cmd::Reference {
            scenario,
            csv,
            json,
        } => cli::experiment::reference_cmd(scenario.as_deref(), csv.as_deref(), json),
        Cmd::Run {
            scenario,
            controller,
            csv,
            steps,
            json,
        } => cli::experiment::run_cmd(
            scenario.as_deref(),
            controller.map(ControllerArg::get),
            csv.as_deref(),
            steps,
            json,
        ),
        Cmd::Compare {
            scenario,
            steps,
            json,
        } => cli::experiment::compare_cmd(scenario.as_deref(), steps, json),
        Cmd::Boundary {
            scenario,
            amplitudes,
            steps,
            json,
        } => cli::experiment::boundary_cmd(scenario.as_deref(), amplitudes.as_deref(), steps, json),
        Cmd::Fis { cmd } => Ok(cli::fis::run(&cmd, &mut std::io::stdout())?),
        Cmd::Bench { json, quick } => cli::bench::bench_cmd(json, quick),
        Cmd::Animate(a) => cli::animate::animate_cmd(&a),
        Cmd::Sweep(a) => cli::sweep::sweep_cmd(&a),
        Cmd::ImportUrdf(a) => cli::import::import_cmd(&a),
        Cmd::DesignGait(a) => cli::design::design_cmd(&a),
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
            controller: controller.map(ControllerArg::get),
            time: &time,
            view: view.get(),
            size: &size,
            actual: actual.get(),
            reference: reference.get(),
            out: &o,
        }),
        #[cfg(feature = "gui")]
        Cmd::Figures {
            scenario,
            o,
            format,
            amplitudes,
            steps,
        } => cli::figures::figures_cmd(
            scenario.as_deref(),
            &o,
            format.get(),
            amplitudes.as_deref(),
            steps,
        ),
        #[cfg(not(feature = "gui"))]
        Cmd::Screenshot { .. } | Cmd::Figures { .. } => {
            anyhow::bail!("this command needs the `gui` feature: rebuild with `--features gui`")
        }
    }
}

fn main() -> ExitCode {
    cli::interrupt::default_sigpipe();
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) if !e.use_stderr() => e.exit(), // --help, --version
        Err(e) => {
            eprintln!("halfstep: {}", one_line(&e));
            return ExitCode::from(2);
        }
    };
    let Some(cmd) = cli.cmd else {
        return workbench();
    };
    // The commands that check for a signal between their units of work (`cli::interrupt`);
    // the others keep the default handling (a signal ends them at once).
    if matches!(cmd, Cmd::Sweep(_) | Cmd::Figures { .. } | Cmd::Animate(_)) {
        cli::interrupt::install();
    }
    match run(cmd) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            let e: &(dyn std::error::Error + 'static) = e.as_ref();
            eprintln!("halfstep: {}", halfstep::error::chain_text(e));
            // 130 (SIGINT) / 143 (SIGTERM) when a signal stopped it, whatever error it gave.
            ExitCode::from(cli::interrupt::exit_code().unwrap_or(2))
        }
    }
}

const HEADLESS: &str = "to get a display on a machine without one, run `xvfb-run -a halfstep` (apt install xvfb); without a window, `halfstep screenshot` and `halfstep figures` render the 3D view and the figures offscreen; headless commands still work: run, compare, boundary, reference, screenshot, figures, animate, sweep, fis, dynamics, model, export-urdf, import-urdf, bench";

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
