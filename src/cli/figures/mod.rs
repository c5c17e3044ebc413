//! `screenshot` and `figures`: offscreen pictures of a run, and the paper's figures (Figs. 5–11)
//! with the time series and the boundary as PNG and SVG, plus `metrics.md` and `figures.md`.
//! Needs the `gui` feature (the renderer). `caption` annotates renders (captions, legends,
//! scale bars), `plots` and `series` are the plotters figures, `renders` the wgpu ones.

pub mod caption;
mod markdown;
pub mod output;
mod plots;
mod renders;
mod series;

pub use output::Format;

use super::CliResult;
use super::experiment::{controller_or_scenario, load_scenario, run_one};
use anyhow::{Context, bail};
use halfstep::dynamics::Data;
use halfstep::fuzzy::Variable;
use halfstep::gait;
use halfstep::metrics::Metrics;
use halfstep::model::Model;
use halfstep::pose::scene_input_into;
use halfstep::render::offscreen::Offscreen;
use halfstep::scenario::Scenario;
use halfstep::scene::{BodyStyle, Bounds, Camera, SceneInput, View, build_scene, parse_size};
use halfstep::sim::{Controller, Recording};
use output::{write_file, write_plot};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

/// Samples of the whole recording over which the camera framing is accumulated.
const FRAMING_SAMPLES: usize = 12;

/// The arguments of `halfstep screenshot`.
pub struct ScreenshotArgs<'a> {
    /// Scenario file (built-in paper scenario when absent).
    pub scenario: Option<&'a Path>,
    /// The controller (the scenario's local regulator when absent).
    pub controller: Option<halfstep::sim::Controller>,
    /// Seconds, `start` or `end`.
    pub time: &'a str,
    /// View preset.
    pub view: View,
    /// `WxH`.
    pub size: &'a str,
    /// How the actual body is drawn.
    pub actual: BodyStyle,
    /// How the reference body is drawn.
    pub reference: BodyStyle,
    /// Output PNG.
    pub out: &'a Path,
}

/// A requested instant of the half-step.
#[derive(Clone, Copy, Debug, PartialEq)]
enum When {
    Start,
    End,
    At(f64),
}

fn parse_time(s: &str) -> CliResult<When> {
    match s.trim().to_ascii_lowercase().as_str() {
        "start" => Ok(When::Start),
        "end" => Ok(When::End),
        t => match t.trim_end_matches('s').parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(When::At(v)),
            _ => bail!("--time: '{s}' is not a time in seconds, 'start' or 'end'"),
        },
    }
}

/// Opens the headless renderer, with a one-line message when no adapter exists.
fn open_offscreen() -> CliResult<Offscreen> {
    match Offscreen::new() {
        Ok(o) => Ok(o),
        Err(halfstep::Error::NoAdapter(_)) => bail!(
            "no graphics adapter: install mesa-vulkan-drivers (lavapipe, Vulkan on the CPU) or run where a GPU is available"
        ),
        Err(e) => Err(anyhow::anyhow!(one_line(&e.to_string()))),
    }
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Fails early (before any simulation) when `out` cannot be a new file.
fn check_output_path(out: &Path) -> CliResult {
    if out.is_dir() {
        bail!(
            "{}: is a directory, expected a PNG file name",
            out.display()
        );
    }
    let parent = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if !parent.is_dir() {
        bail!(
            "{}: cannot write there: directory {} does not exist",
            out.display(),
            parent.display()
        );
    }
    Ok(())
}

/// The sample nearest `t` seconds.
fn nearest_sample(rec: &Recording, t: f64) -> usize {
    let mut best = 0;
    for (i, &ti) in rec.t.iter().enumerate() {
        if (ti - t).abs() < (rec.t[best] - t).abs() {
            best = i;
        }
    }
    best
}

/// Everything needed to draw samples of one run.
struct Drawer<'a> {
    model: &'a Model,
    rec: &'a Recording,
    zone_mm: f64,
    data: Data,
}

impl<'a> Drawer<'a> {
    fn new(model: &'a Model, rec: &'a Recording, zone_mm: f64) -> Self {
        Self {
            model,
            rec,
            zone_mm,
            data: Data::new(model),
        }
    }

    /// The scene input of sample `i` with the given styles.
    fn input(&mut self, i: usize, actual: BodyStyle, reference: BodyStyle) -> SceneInput {
        let mut input = SceneInput {
            actual_style: actual,
            reference_style: reference,
            ..Default::default()
        };
        scene_input_into(
            self.model,
            &mut self.data,
            self.rec,
            i,
            self.zone_mm,
            &mut input,
        );
        input
    }

    /// Bounds of what these styles show over the whole half-step (a few samples of it), so
    /// one camera keeps the body in view from start to end.
    fn bounds(&mut self, actual: BodyStyle, reference: BodyStyle) -> Bounds {
        let n = self.rec.len();
        let mut b = Bounds::empty();
        for k in 0..FRAMING_SAMPLES {
            let i = (k * n.saturating_sub(1)) / (FRAMING_SAMPLES - 1);
            b.extend_input(&self.input(i, actual, reference));
        }
        b
    }
}

/// `halfstep screenshot [SCENARIO] [--controller pid|fuzzy] --time T --view NAME --size WxH -o FILE`.
pub fn screenshot_cmd(a: &ScreenshotArgs) -> CliResult {
    // Cheap checks first: nothing is simulated for a bad argument.
    let (view, actual, reference) = (a.view, a.actual, a.reference);
    let (w, h) = parse_size(a.size).context("--size")?;
    let when = parse_time(a.time)?;
    let sc = load_scenario(a.scenario)?;
    let local = controller_or_scenario(a.controller, &sc);
    check_output_path(a.out)?;
    let mut off = open_offscreen()?;
    off.check_size(w, h).context("--size")?;

    let model = sc.build_model()?;
    let reference_motion = Arc::new(gait::reference(&sc, &model).context("reference motion")?);
    let duration = reference_motion.time(reference_motion.len - 1);
    if let When::At(t) = when
        && !(0.0..=duration + 1e-9).contains(&t)
    {
        bail!(
            "--time {t}: outside the half-step, expected a time in [0, {duration:.3}] s, 'start' or 'end'"
        );
    }
    let (sim, _) = run_one(&sc, &model, reference_motion, local)?;
    let rec = &sim.recording;
    if rec.is_empty() {
        bail!("the run recorded no samples");
    }
    let i = match when {
        When::Start => 0,
        When::End => rec.len() - 1,
        When::At(t) => nearest_sample(rec, t),
    };
    let mut d = Drawer::new(&model, rec, sc.control.zone_mm);
    let bounds = d.bounds(actual, reference);
    let input = d.input(i, actual, reference);
    let cam = Camera::framed(view, &bounds, f64::from(w) / f64::from(h));
    let rgba = off.render_rgba(&build_scene(&input), &cam, w, h)?;
    let img = image::RgbaImage::from_raw(w, h, rgba).context("readback size")?;
    output::write_png(a.out, &img)?;
    eprintln!(
        "wrote {} ({w}x{h}, {} view, t = {:.3} s, {})",
        a.out.display(),
        view.name(),
        rec.t[i],
        local_name(local)
    );
    Ok(())
}

fn local_name(l: impl Into<halfstep::sim::Controller>) -> &'static str {
    l.into().name()
}

/// `halfstep figures [SCENARIO] -o DIR [--format png|svg|both] [--amplitudes A,B,…] [--steps N]`:
/// Figs. 5–11, the time series, the boundary (over `amplitudes`, deg; `boundary`'s default when
/// absent), `metrics.md` and `figures.md`; `steps` sets `timing.steps` (a walk: the renders
/// show it in the world, with its footholds).
pub fn figures_cmd(
    path: Option<&Path>,
    dir: &Path,
    format: Format,
    amplitudes: Option<&str>,
    steps: Option<usize>,
) -> CliResult {
    let t0 = Instant::now();
    let amps = super::experiment::parse_amplitudes(amplitudes)?;
    let sc = super::experiment::load_with_steps(path, steps)?;
    std::fs::create_dir_all(dir).with_context(|| format!("{}: cannot create", dir.display()))?;
    if !dir.is_dir() {
        bail!("{}: not a directory", dir.display());
    }
    let mut off = open_offscreen()?;
    let model = sc.build_model()?;
    let bar = super::progress::bar(FIGURE_STEPS, "figures");
    let reference = Arc::new(gait::reference(&sc, &model).context("reference motion")?);
    // Between figures: a signal (SIGINT, SIGTERM) stops here, every file written whole.
    let stop = |written: &[PathBuf]| {
        super::interrupt::check(|| {
            format!(
                "{} files written whole in {}, the other figures and figures.md not written",
                written.len(),
                dir.display()
            )
        })
    };
    stop(&[])?;
    let runs = run_four(&sc, &model, &reference)?;
    bar.inc(1);
    let mut written: Vec<PathBuf> = Vec::new();
    let rec_of = |c: Controller| &runs[Controller::ALL.iter().position(|&k| k == c).unwrap_or(0)].0;
    for (local, fig_sticks, fig_zmp) in [
        (Controller::Pid, "fig8", "fig10"),
        (Controller::Fuzzy, "fig9", "fig11"),
    ] {
        let job = renders::Job {
            sc: &sc,
            model: &model,
            rec: rec_of(local),
            controller: local,
            names: (fig_sticks, fig_zmp),
            dir,
            format,
        };
        stop(&written)?;
        written.extend(renders::controller_figures(&mut off, &job, &bar)?);
    }

    // The time series: the ZMP of each regulator, the perturbed joints and the effort of all four.
    let palette = halfstep::scene::Palette::default();
    for (local, fig) in [(Controller::Pid, "fig10"), (Controller::Fuzzy, "fig11")] {
        let p = series::ZmpTimePlot {
            rec: rec_of(local),
            title: format!(
                "ZMP against time, {} regulator (the {} top view as time series)",
                display_name(local),
                if fig == "fig10" { "Fig. 10" } else { "Fig. 11" }
            ),
            zone_mm: sc.control.zone_mm,
            palette: &palette,
        };
        let stem = format!("{fig}t_{}_zmp_time", local.name());
        stop(&written)?;
        written.extend(write_plot(&p, dir, &stem, format)?);
        bar.inc(1);
    }
    let named: Vec<(&str, &Recording)> = Controller::ALL
        .iter()
        .zip(&runs)
        .map(|(c, r)| (display_name(*c), &r.0))
        .collect();
    let mut joints = sc.perturbation.joint_indices(&model);
    joints.sort_unstable();
    let p = series::PerturbedPlot {
        runs: &named,
        joints: &joints,
    };
    stop(&written)?;
    written.extend(write_plot(&p, dir, "perturbed_errors_time", format)?);
    bar.inc(1);
    let p = series::EffortPlot { runs: &named };
    stop(&written)?;
    written.extend(write_plot(&p, dir, "effort_time", format)?);
    bar.inc(1);
    stop(&written)?;

    // The small-disturbance boundary: amplitude vs final perturbed error, per sign pattern.
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get());
    // On a thread of its own (it writes nothing), so that a signal need not wait for its
    // hundreds of runs: they end with the process.
    let job = {
        let (sc, amps) = (sc.clone(), amps.clone());
        std::thread::spawn(move || halfstep::boundary::boundary(&sc, &amps, threads))
    };
    while !job.is_finished() {
        std::thread::sleep(std::time::Duration::from_millis(20));
        stop(&written)?;
    }
    let b = job
        .join()
        .map_err(|_| anyhow::anyhow!("boundary sweep: a thread panicked"))?
        .context("boundary sweep")?;
    written.extend(write_plot(
        &plots::BoundaryPlot(&b),
        dir,
        "boundary",
        format,
    )?);
    bar.inc(1);

    // Figs. 5–7: the fuzzy regulator's membership functions and transfer surface.
    stop(&written)?;
    let fis = halfstep::sim::load_fis(&sc)?;
    written.extend(fuzzy_figures(&sc, &fis, dir, format, &bar)?);
    stop(&written)?;

    let metrics: Vec<(&str, Metrics)> = Controller::ALL
        .iter()
        .map(|c| c.name())
        .zip(runs.iter().map(|r| r.1.clone()))
        .collect();
    let file = dir.join("metrics.md");
    write_file(&file, markdown::metrics_md(&sc, &metrics, &fis).as_bytes())?;
    written.push(file);
    let file = dir.join("figures.md");
    write_file(&file, markdown::figures_md(&sc, &written).as_bytes())?;
    written.push(file);
    bar.inc(1);
    bar.finish_and_clear();
    for f in &written {
        println!("{}", f.display());
    }
    eprintln!(
        "wrote {} files in {:.1} s",
        written.len(),
        t0.elapsed().as_secs_f64()
    );
    Ok(())
}

/// Steps of the progress bar: the runs, 2 × (two stick figures, one top view, one ZMP time
/// series), the perturbed errors, the effort, the boundary, three MF plots, the surface, the
/// Markdown.
const FIGURE_STEPS: u64 = 1 + 2 * 4 + 2 + 1 + 3 + 1 + 1;

/// The paper's way of writing a controller: PID, fuzzy (and the ablation's baseline, zmp_only).
pub(super) fn display_name(c: Controller) -> &'static str {
    match c {
        Controller::Pid => "PID",
        other => other.name(),
    }
}

/// The four runs of the ablation (`Controller::ALL`'s order) with their metrics, on two threads.
fn run_four(
    sc: &Scenario,
    model: &Model,
    reference: &Arc<gait::Reference>,
) -> CliResult<Vec<(Recording, Metrics)>> {
    let run = |c: Controller| {
        run_one(sc, model, Arc::clone(reference), c).map(|(sim, m)| (sim.recording, m))
    };
    let (a, b) = std::thread::scope(|s| {
        let h =
            s.spawn(|| -> CliResult<_> { Ok((run(Controller::Pid)?, run(Controller::Baseline)?)) });
        let b = (|| -> CliResult<_> { Ok((run(Controller::Fuzzy)?, run(Controller::ZmpOnly)?)) })();
        (
            h.join()
                .map_err(|_| anyhow::anyhow!("a simulation thread panicked")),
            b,
        )
    });
    let ((pid, baseline), (fuzzy, zmp_only)) = (a??, b?);
    for (c, r) in Controller::ALL
        .iter()
        .zip([&baseline, &zmp_only, &pid, &fuzzy])
    {
        if r.0.is_empty() {
            bail!("the {} run recorded no samples", c.name());
        }
    }
    Ok(vec![baseline, zmp_only, pid, fuzzy])
}

/// Figs. 5–7: the membership functions of the fuzzy system's first two inputs and first output,
/// and its transfer surface over the two inputs.
fn fuzzy_figures(
    sc: &Scenario,
    fis: &halfstep::fuzzy::Fis,
    dir: &Path,
    format: Format,
    bar: &indicatif::ProgressBar,
) -> CliResult<Vec<PathBuf>> {
    let f = &sc.control.fuzzy;
    // What each variable is in joint units (the scenario's scales).
    let desc_in = |k: usize, v: &Variable| match k {
        0 => format!("{} = {} × joint error (rad)", v.name, f.error_scale),
        _ => format!(
            "{} = {} × error change per sample (rad)",
            v.name, f.error_change_scale
        ),
    };
    let desc_out = |v: &Variable| format!("{} (1 = {} V before k_fuzzy)", v.name, f.output_scale);
    let mut out = Vec::new();
    let figs = [
        (
            "fig5a_mf_input1",
            "Fig. 5a",
            fis.inputs.first().map(|v| (v, desc_in(0, v))),
        ),
        (
            "fig5b_mf_input2",
            "Fig. 5b",
            fis.inputs.get(1).map(|v| (v, desc_in(1, v))),
        ),
        (
            "fig6_mf_output",
            "Fig. 6",
            fis.outputs.first().map(|v| (v, desc_out(v))),
        ),
    ];
    for (stem, fig, var) in figs {
        if let Some((v, x_desc)) = var {
            let p = plots::MfPlot {
                var: v,
                title: format!("{fig}: membership functions of '{}' ({})", v.name, fis.name),
                x_desc,
            };
            out.extend(write_plot(&p, dir, stem, format)?);
        }
        bar.inc(1);
    }
    if fis.inputs.len() >= 2 && !fis.outputs.is_empty() {
        let base: Vec<f64> = fis
            .inputs
            .iter()
            .map(|v| 0.5 * (v.range[0] + v.range[1]))
            .collect();
        let s = fis.compile()?.surface(0, 1, 0, 81, &base)?;
        let p = plots::SurfacePlot {
            xs: &s.xs,
            ys: &s.ys,
            z: &s.z,
            title: format!(
                "Fig. 7: transfer surface of the fuzzy regulator ({})",
                fis.name
            ),
            desc: [
                desc_in(0, &fis.inputs[0]),
                desc_in(1, &fis.inputs[1]),
                desc_out(&fis.outputs[0]),
            ],
        };
        out.extend(write_plot(&p, dir, "fig7_surface", format)?);
    }
    bar.inc(1);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn times_parse() {
        assert_eq!(parse_time("start").unwrap(), When::Start);
        assert_eq!(parse_time("END").unwrap(), When::End);
        assert_eq!(parse_time("0.25").unwrap(), When::At(0.25));
        assert_eq!(parse_time("0.25s").unwrap(), When::At(0.25));
        assert!(parse_time("soon").is_err());
        assert!(parse_time("nan").is_err());
    }
}
