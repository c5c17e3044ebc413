//! `halfstep animate`: the perturbed half-step of one controller as an animated GIF or a numbered
//! PNG sequence (offscreen, `halfstep::render::animation`), with a progress bar on a terminal.

use super::CliResult;
use std::path::PathBuf;

/// The arguments of `halfstep animate`.
#[derive(clap::Args)]
pub struct AnimateArgs {
    /// Scenario file (default: the built-in paper scenario).
    pub scenario: Option<PathBuf>,
    /// Controller: baseline, zmp_only, pid or fuzzy (default: the scenario's local regulator).
    #[arg(long, value_enum, ignore_case = true)]
    pub controller: Option<crate::ControllerArg>,
    /// View: perspective, sagittal, frontal or top.
    #[arg(long, value_enum, ignore_case = true, default_value = "perspective")]
    pub view: crate::ViewArg,
    /// Frame size WxH, pixels (each side 1..=8192; the caption strip is inside it).
    #[arg(long, default_value = "640x480")]
    pub size: String,
    /// Frames per second, in (0, 120].
    #[arg(long, default_value_t = 25.0)]
    pub fps: f64,
    /// First simulated time shown, s (default: the start of the run).
    #[arg(long)]
    pub from: Option<f64>,
    /// Last simulated time shown, s (default: the end of the run).
    #[arg(long)]
    pub to: Option<f64>,
    /// Playback speed: 1 = real time, 0.25 = four times slower.
    #[arg(long, default_value_t = 1.0)]
    pub speed: f64,
    /// Half-steps to walk (sets `timing.steps`; default: the scenario's). A walk is drawn in the
    /// world: the body walks on through its step frames, the camera frames the whole walk.
    #[arg(long)]
    pub steps: Option<usize>,
    /// Output: FILE.gif (animated GIF) or FILE.png (FILE_0001.png, FILE_0002.png, …).
    #[arg(short = 'o', long = "output")]
    pub o: PathBuf,
}

/// The controller as the paper writes it, for the caption.
#[cfg(feature = "gui")]
pub fn controller_label(c: halfstep::sim::Controller) -> &'static str {
    use halfstep::sim::Controller;
    match c {
        Controller::Baseline => "baseline (u_ref only)",
        Controller::ZmpOnly => "ZMP regulator only",
        Controller::Pid => "PID",
        Controller::Fuzzy => "fuzzy",
        Controller::CaptureStep => "capture_step (step adjustment)",
    }
}

/// `halfstep animate [SCENARIO] [--controller …] --view NAME --size WxH --fps N [--from T --to T]
/// [--speed S] [--steps N] -o FILE`.
#[cfg(feature = "gui")]
pub fn animate_cmd(a: &AnimateArgs) -> CliResult {
    use super::experiment::{controller_or_scenario, load_with_steps, run_one};
    use anyhow::Context;
    use halfstep::render::animation::{self as anim, Clip, Framing, Spec};
    use halfstep::scene::{BodyStyle, parse_size};

    // Cheap checks first: nothing is simulated or rendered for a bad argument.
    let (w, h) = parse_size(&a.size).context("--size")?;
    anim::check_size(w, h).context("--size")?;
    anim::check_rate(a.fps, a.speed)?;
    anim::check_output(&a.o)?;
    let sc = load_with_steps(a.scenario.as_deref(), a.steps)?;
    let controller = controller_or_scenario(a.controller.map(crate::ControllerArg::get), &sc);
    let mut off = open_offscreen()?;
    let model = sc.build_model()?;
    let reference =
        std::sync::Arc::new(halfstep::gait::reference(&sc, &model).context("reference motion")?);
    // The planned run: its half-steps one after the other (the default end; a walk may stop
    // sooner, see below).
    let planned_s = reference.time(reference.len - 1) * sc.timing.steps as f64;
    let (from, to) = (a.from.unwrap_or(0.0), a.to.unwrap_or(planned_s));
    anim::check_range(from, to, planned_s)?;
    let nothing = || format!("nothing written to {}", a.o.display());
    super::interrupt::check(nothing)?;
    let (sim, _) = run_one(&sc, &model, reference, controller)?;
    super::interrupt::check(nothing)?;
    let rec = &sim.recording;
    let end_s = rec.t.last().copied().unwrap_or(0.0);
    // The run may end early (touch-down, a fall): the default end follows it.
    let to = if a.to.is_none() { to.min(end_s) } else { to };
    anim::check_range(from, to, end_s).context("the run ended early")?;
    let spec = Spec {
        framing: Framing::View(a.view.get()),
        width: w,
        height: h,
        fps: a.fps,
        times_s: anim::frame_times(from, to, a.fps, a.speed)?,
    };
    let clip = Clip {
        model: &model,
        rec,
        zone_mm: sc.control.zone_mm,
        actual_style: BodyStyle::Solid,
        reference_style: BodyStyle::Ghost,
        previous: None,
        label: format!("{} · {}", sc.name, controller_label(controller)),
    };
    let bar = super::progress::bar(spec.times_s.len() as u64, "animate");
    // A signal stops the export after the frame being encoded: `unwind_if_interrupted` unwinds
    // the encoder thread, whose output (the temporary file or folder) removes itself on drop.
    let r = anim::export(&mut off, &clip, &spec, &a.o, &|done, _| {
        bar.set_position(done as u64);
        super::interrupt::unwind_if_interrupted();
    });
    bar.finish_and_clear();
    if r.is_err() {
        super::interrupt::check(|| {
            format!(
                "nothing written to {} (its temporary file is removed)",
                a.o.display()
            )
        })?;
    }
    let r = r?;
    let t = r.times;
    let shown = match r.files.as_slice() {
        [one] => one.display().to_string(),
        [first, .., last] => format!("{} … {}", first.display(), last.display()),
        [] => String::new(),
    };
    eprintln!(
        "wrote {shown} ({} frames, {w}x{h}, {} fps, {} view, t = {from:.3}..{to:.3} s, speed {}) in {:.2} s: render {:.2} s, caption {:.2} s, quantize {:.2} s, encode {:.2} s",
        r.frames,
        a.fps,
        a.view.get().name(),
        a.speed,
        r.wall_s,
        t.render_s,
        t.caption_s,
        t.quantize_s,
        t.encode_s,
    );
    Ok(())
}

/// Without the `gui` feature there is no renderer.
#[cfg(not(feature = "gui"))]
pub fn animate_cmd(_: &AnimateArgs) -> CliResult {
    anyhow::bail!("this command needs the `gui` feature: rebuild with `--features gui`")
}

/// Opens the headless renderer, with a one-line message when no adapter exists.
#[cfg(feature = "gui")]
fn open_offscreen() -> CliResult<halfstep::render::offscreen::Offscreen> {
    match halfstep::render::offscreen::Offscreen::new() {
        Ok(o) => Ok(o),
        Err(halfstep::Error::NoAdapter(_)) => anyhow::bail!(
            "no graphics adapter: install mesa-vulkan-drivers (lavapipe, Vulkan on the CPU) or run where a GPU is available"
        ),
        Err(e) => Err(anyhow::anyhow!(
            e.to_string()
                .split_whitespace()
                .collect::<Vec<_>>()
                .join(" ")
        )),
    }
}
