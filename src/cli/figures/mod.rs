//! `screenshot` and `figures`: offscreen pictures of a run and the paper's figures (Figs. 5–11)
//! as PNG files, plus `metrics.md`. Needs the `gui` feature (the renderer).

mod plots;
mod raster;

use super::CliResult;
use super::experiment::{controller_or_scenario, load_scenario, metric_rows, run_all, run_one};
use anyhow::{Context, bail};
use halfstep::dynamics::Data;
use halfstep::fuzzy::Variable;
use halfstep::gait;
use halfstep::metrics::{self, Metrics};
use halfstep::model::Model;
use halfstep::pose::scene_input_into;
use halfstep::render::offscreen::{Offscreen, write_png};
use halfstep::scenario::{LocalKind, Scenario};
use halfstep::scene::{BodyStyle, Bounds, Camera, SceneInput, View, build_scene, parse_size};
use halfstep::sim::{Controller, Recording};
use image::{Rgba, RgbaImage};
use plots::{plot_boundary, plot_mfs, plot_surface};
use raster::*;
use std::fmt::Write as _;
use std::path::Path;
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
    off.render_png(&build_scene(&input), &cam, w, h, a.out)?;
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

/// Size of one stick-diagram panel and of the ZMP picture.
const PANEL: (u32, u32) = (640, 800);
const ZMP_SIZE: (u32, u32) = (1280, 800);
const PLOT_SIZE: (u32, u32) = (800, 500);
const SURFACE_SIZE: (u32, u32) = (800, 640);

/// `halfstep figures [SCENARIO] -o DIR`.
pub fn figures_cmd(path: Option<&Path>, dir: &Path) -> CliResult {
    let t0 = Instant::now();
    let sc = load_scenario(path)?;
    std::fs::create_dir_all(dir).with_context(|| format!("{}: cannot create", dir.display()))?;
    if !dir.is_dir() {
        bail!("{}: not a directory", dir.display());
    }
    let mut off = open_offscreen()?;
    let model = sc.build_model()?;
    let reference = Arc::new(gait::reference(&sc, &model).context("reference motion")?);
    let mut written = Vec::new();
    for (local, fig_sticks, fig_zmp) in [
        (LocalKind::Pid, "fig8", "fig10"),
        (LocalKind::Fuzzy, "fig9", "fig11"),
    ] {
        let names = (fig_sticks, fig_zmp);
        let f = controller_figures(&mut off, &sc, &model, &reference, local, names, dir)?;
        written.extend(f);
    }
    // metrics.md: the four controllers of the ablation on the same reference.
    let all = run_all(&sc, &model, &reference)?;
    let runs: Vec<(&str, Metrics)> = Controller::ALL.iter().map(|c| c.name()).zip(all).collect();

    // The small-disturbance boundary: amplitude vs final perturbed error, per sign pattern.
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get());
    let b = halfstep::boundary::boundary(&sc, &halfstep::boundary::default_amplitudes(), threads)
        .context("boundary sweep")?;
    let file = dir.join("boundary.png");
    save(&plot_boundary(&b), &file)?;
    written.push(file);

    // Figs. 5–7: the fuzzy regulator's membership functions and transfer surface.
    let fis = halfstep::sim::load_fis(&sc)?;
    let vars: Vec<(&str, &Variable)> = [
        ("fig5a_mf_input1", fis.inputs.first()),
        ("fig5b_mf_input2", fis.inputs.get(1)),
        ("fig6_mf_output", fis.outputs.first()),
    ]
    .into_iter()
    .filter_map(|(n, v)| v.map(|v| (n, v)))
    .collect();
    for (n, v) in vars {
        let file = dir.join(format!("{n}.png"));
        save(&plot_mfs(v), &file)?;
        written.push(file);
    }
    if fis.inputs.len() >= 2 && !fis.outputs.is_empty() {
        let base: Vec<f64> = fis
            .inputs
            .iter()
            .map(|v| 0.5 * (v.range[0] + v.range[1]))
            .collect();
        let s = fis.compile()?.surface(0, 1, 0, 101, &base)?;
        let file = dir.join("fig7_surface.png");
        save(&plot_surface(&s.xs, &s.ys, &s.z), &file)?;
        written.push(file);
    }

    let md = metrics_md(&sc, &runs, &fis, &written);
    let file = dir.join("metrics.md");
    std::fs::write(&file, md).with_context(|| format!("{}: cannot write", file.display()))?;
    written.push(file);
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

/// Figs. 8–9 (stick diagrams, start | end, perspective and sagittal) and 10–11 (the ZMP and the
/// capture point under the feet, top view) of one regulator; returns the files written.
fn controller_figures(
    off: &mut Offscreen,
    sc: &Scenario,
    model: &Model,
    reference: &Arc<gait::Reference>,
    local: LocalKind,
    (fig_sticks, fig_zmp): (&str, &str),
    dir: &Path,
) -> CliResult<Vec<std::path::PathBuf>> {
    let mut written = Vec::new();
    let name = local_name(local);
    let (sim, _) = run_one(sc, model, Arc::clone(reference), local)?;
    let rec = &sim.recording;
    if rec.is_empty() {
        bail!("the {name} run recorded no samples");
    }
    let last = rec.len() - 1;
    let mut d = Drawer::new(model, rec, sc.control.zone_mm);

    // Figs. 8–9: stick diagrams, reference (blue) vs actual (dark), start | end.
    let (st_a, st_r) = (BodyStyle::Stick, BodyStyle::Stick);
    let bounds = d.bounds(st_a, st_r);
    for (sub, view) in [("a", View::Perspective), ("b", View::Sagittal)] {
        let (pw, ph) = PANEL;
        let cam = Camera::framed(view, &bounds, f64::from(pw) / f64::from(ph));
        let mut halves = Vec::new();
        for i in [0, last] {
            let mut input = d.input(i, st_a, st_r);
            // The traces are drawn in Figs. 10–11; here only the current points.
            input
                .zmp_ref_trace
                .drain(..input.zmp_ref_trace.len().saturating_sub(1));
            input
                .zmp_actual_trace
                .drain(..input.zmp_actual_trace.len().saturating_sub(1));
            input
                .capture_point_trace
                .drain(..input.capture_point_trace.len().saturating_sub(1));
            input
                .capture_point_ref_trace
                .drain(..input.capture_point_ref_trace.len().saturating_sub(1));
            halves.push(off.render_rgba(&build_scene(&input), &cam, pw, ph)?);
        }
        let end = halves.pop().unwrap_or_default();
        let start = halves.pop().unwrap_or_default();
        let img = side_by_side(start, end, pw, ph)?;
        let file = dir.join(format!("{fig_sticks}{sub}_{name}_{}.png", view.name()));
        save(&img, &file)?;
        written.push(file);
    }

    // Figs. 10–11: ZMP reference vs actual over the half-step under the feet, top view.
    let mut input = d.input(last, BodyStyle::Hidden, BodyStyle::Hidden);
    input.com_ref_m = None;
    // Frame on the feet, the reachable region and the traces, the capture point's included
    // (the CoM's ground point may lie outside them).
    let com = input.com_m.take();
    let mut b = Bounds::of_input(&input);
    for q in &input.capture_point_trace {
        b.extend([q[0], q[1], 0.0]);
    }
    input.com_m = com;
    input.palette.trace_width_px = 2.0;
    // Left: both feet; right: zoomed on the traces (±15 mm around them), CoM omitted.
    let (zw, zh) = ZMP_SIZE;
    let pw = zw / 2;
    let aspect = f64::from(pw) / f64::from(zh);
    let full = off.render_rgba(
        &build_scene(&input),
        &Camera::framed(View::Top, &b, aspect),
        pw,
        zh,
    )?;
    let mut zb = Bounds::empty();
    for q in input.zmp_ref_trace.iter().chain(&input.zmp_actual_trace) {
        zb.extend_sphere([q[0], q[1], 0.0], 0.015);
    }
    let mut zoomed = input.clone();
    zoomed.com_m = None;
    zoomed.grid_spacing_m = 0.01;
    let zoom = off.render_rgba(
        &build_scene(&zoomed),
        &Camera::framed(View::Top, &zb, aspect),
        pw,
        zh,
    )?;
    let file = dir.join(format!("{fig_zmp}_{name}_zmp_top.png"));
    let img = side_by_side(full, zoom, pw, zh)?;
    save(&with_top_view_legend(&img, &input.palette, pw), &file)?;
    written.push(file);
    Ok(written)
}

/// Two `w × h` RGBA8 renders next to each other, with a thin separator.
fn side_by_side(left: Vec<u8>, right: Vec<u8>, w: u32, h: u32) -> CliResult<RgbaImage> {
    let mut img = RgbaImage::new(2 * w, h);
    for (k, rgba) in [left, right].into_iter().enumerate() {
        let panel = RgbaImage::from_raw(w, h, rgba).context("readback size")?;
        image::imageops::replace(&mut img, &panel, i64::from(k as u32 * w), 0);
    }
    for y in 0..h {
        for x in w - 1..=w {
            img.put_pixel(x, y, Rgba([90, 90, 90, 255]));
        }
    }
    Ok(img)
}

/// sRGB float colour → 8-bit.
fn rgb8(c: halfstep::scene::Rgba) -> Rgb {
    [0, 1, 2].map(|k| (c[k].clamp(0.0, 1.0) * 255.0).round() as u8)
}

/// Figs. 10–11 with a legend strip below the two panels: what each colour is, and each
/// panel's grid spacing (the scale, in metres).
fn with_top_view_legend(top: &RgbaImage, p: &halfstep::scene::Palette, panel_w: u32) -> RgbaImage {
    const STRIP: u32 = 150;
    let mut img = RgbaImage::from_pixel(top.width(), top.height() + STRIP, Rgba([255; 4]));
    image::imageops::replace(&mut img, top, 0, 0);
    let entries: [(&str, Rgb, bool); 8] = [
        ("ZMP REFERENCE", rgb8(p.zmp_ref), false),
        ("ZMP ACTUAL", rgb8(p.zmp_actual), false),
        ("SUPPORT POLYGON", rgb8(p.support_outline), true),
        ("COM (GROUND POINT)", rgb8(p.com), false),
        ("CAPTURE POINT XI ACTUAL", rgb8(p.capture_point), false),
        (
            "CAPTURE POINT XI REFERENCE",
            rgb8(p.capture_point_ref),
            false,
        ),
        ("REACHABLE REGION", rgb8(p.reach_region), true),
        ("GRID: LEFT 0.1 M, RIGHT 0.01 M", GRID, true),
    ];
    let y = i64::from(top.height()) + 12;
    for (k, col) in entries.chunks(4).enumerate() {
        legend(&mut img, 12 + k as i64 * i64::from(panel_w), y, col);
    }
    img
}

/// A boxed legend at `(x, y)`: one row per entry, a line swatch (thin when `thin`) and its label.
fn legend(img: &mut RgbaImage, x: i64, y: i64, entries: &[(&str, Rgb, bool)]) {
    const ROW: i64 = 26;
    let wmax = entries.iter().map(|e| text_width(e.0)).max().unwrap_or(0);
    let (x1, y1) = (x + 60 + wmax + 12, y + ROW * entries.len() as i64 + 8);
    fill_rect(img, x, y, x1, y1, WHITE);
    let (xf, yf, xr, yb) = (x as f64, y as f64, x1 as f64, y1 as f64);
    for (a, b) in [
        ([xf, yf], [xr, yf]),
        ([xr, yf], [xr, yb]),
        ([xr, yb], [xf, yb]),
        ([xf, yb], [xf, yf]),
    ] {
        line(img, a, b, 1.0, BLACK);
    }
    for (k, (label, c, thin)) in entries.iter().enumerate() {
        let yc = (y + 8 + k as i64 * ROW + 7) as f64;
        let w = if *thin { 2.0 } else { 5.0 };
        line(img, [xf + 10.0, yc], [xf + 48.0, yc], w, *c);
        text(img, x + 60, yc as i64 - 5 * FONT_SCALE / 2, label, BLACK);
    }
}

fn save(img: &RgbaImage, path: &Path) -> CliResult {
    Ok(write_png(path, img.width(), img.height(), img.as_raw())?)
}

fn metrics_md(
    sc: &Scenario,
    runs: &[(&str, Metrics)],
    fis: &halfstep::fuzzy::Fis,
    files: &[std::path::PathBuf],
) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# halfstep figures: baseline, ZMP only, PID and fuzzy local regulator\n"
    );
    let _ = writeln!(
        s,
        "halfstep {}, scenario `{}` hash `{}`, fuzzy system `{}`.\n",
        env!("CARGO_PKG_VERSION"),
        sc.name,
        sc.hash(),
        fis.name
    );
    let _ = write!(s, "| metric |");
    for (n, _) in runs {
        let _ = write!(s, " {n} |");
    }
    let _ = write!(s, "\n|---|");
    for _ in runs {
        let _ = write!(s, "---:|");
    }
    s.push('\n');
    for (label, f) in metric_rows() {
        let _ = write!(s, "| {} |", label.trim());
        for (_, m) in runs {
            let _ = write!(s, " {} |", f(m));
        }
        s.push('\n');
    }
    let by_name = |n: &str| runs.iter().find(|r| r.0 == n).map(|r| &r.1);
    if let (Some(pid), Some(fuzzy)) = (by_name("pid"), by_name("fuzzy")) {
        let c = metrics::claims(pid, fuzzy);
        let _ = writeln!(s, "\n## The paper's claims\n");
        for (ok, label) in [
            (
                c.both_balanced,
                "both regulators keep the ZMP inside the support polygon",
            ),
            (
                c.fuzzy_closer_final_posture,
                "at the end the fuzzy run's posture is closer to the reference",
            ),
            (
                c.fuzzy_calmer_zmp,
                "the fuzzy run's ZMP is calmer (smaller RMS ZMP velocity and total variation)",
            ),
            (
                c.fuzzy_smaller_effort,
                "the fuzzy run's corrective effort (sum of squared corrections over time) is smaller",
            ),
        ] {
            let _ = writeln!(
                s,
                "- {label}: **{}**",
                if ok { "holds" } else { "does not hold" }
            );
        }
    }
    let _ = writeln!(s, "\n## Figures\n");
    for f in files {
        let n = f.file_name().map(|n| n.to_string_lossy().into_owned());
        if let Some(n) = n {
            let _ = writeln!(s, "- `{n}`: {}", describe(&n));
        }
    }
    s
}

fn describe(file: &str) -> &'static str {
    if file.starts_with("fig8") || file.starts_with("fig9") {
        "stick diagram, reference (blue) vs actual (dark grey); left: start, right: end of the half-step"
    } else if file.starts_with("fig10") || file.starts_with("fig11") {
        "top view at the end: left both feet (support polygon green, CoM magenta, 10 cm grid), right zoomed on the ZMP traces (1 cm grid); reference ZMP blue, actual ZMP orange, actual capture point ξ purple, reference ξ light purple over the half-step (current points: discs / rings), reachable region (support sole and the swing sole at its planned landing) thin dark purple outline; legend below the panels"
    } else if file.starts_with("boundary") {
        "small-disturbance boundary: final perturbed-joint error norm (deg, y) over the perturbation amplitude (deg, x), one panel per sign pattern of joints 9, 15, 16, 22, one line per controller (baseline, zmp_only, pid, fuzzy); discs: small (balance kept, error diminishing), rings: kept but not diminishing, crosses: balance lost; solid / dashed vertical lines: the largest balance-kept / small amplitude"
    } else if file.starts_with("fig7") {
        "transfer surface output(input 1 → right, input 2 → up) as a heat map; colour bar on the right, black line: output 0"
    } else if file.starts_with("fig5") || file.starts_with("fig6") {
        "membership functions over the variable's range (x), degree 0..1 (y); dashed lines at 0, 0.5, 1"
    } else {
        ""
    }
}

// ---- A small rasteriser for the 2D plots ----

#[cfg(test)]
mod tests {
    use super::plots::*;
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

    #[test]
    fn tick_labels_are_short() {
        assert_eq!(tick_label(0.0), "0");
        assert_eq!(tick_label(-0.5), "-0.5");
        assert_eq!(tick_label(2.0), "2");
        assert_eq!(tick_label(0.126), "0.13");
        assert_eq!(tick_label(0.0025), "0.0025");
        assert_eq!(tick_label(-1e-13), "0");
    }

    #[test]
    fn lines_and_text_touch_pixels() {
        let mut img = RgbaImage::from_pixel(40, 20, Rgba([255, 255, 255, 255]));
        line(&mut img, [2.0, 10.0], [38.0, 10.0], 3.0, BLACK);
        assert_eq!(img.get_pixel(20, 9).0[0], BLACK[0]);
        assert_eq!(img.get_pixel(20, 2).0[0], 255);
        text(&mut img, 0, 0, "-1.5", BLACK);
        assert_eq!(img.get_pixel(1, 1).0[0], 255);
        assert_eq!(text_width("-1.5"), 4 * 12 - 3);
    }

    #[test]
    fn nice_ranges_have_short_quarters() {
        assert_eq!(nice_ceil(7.3), 8.0);
        assert_eq!(nice_ceil(27.0), 40.0);
        assert_eq!(nice_ceil(0.15), 0.2);
        assert_eq!(nice_ceil(1.0), 1.0);
        assert_eq!(nice_ceil(f64::NAN), 1.0);
        assert_eq!(nice_ceil(-3.0), 1.0);
    }

    #[test]
    fn colormap_ends() {
        assert_eq!(colormap(0.0), [68, 1, 84]);
        assert_eq!(colormap(1.0), [253, 231, 37]);
        assert_eq!(colormap(f64::NAN), [68, 1, 84]);
    }
}
