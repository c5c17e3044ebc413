//! `screenshot` and `figures`: offscreen pictures of a run and the paper's figures (Figs. 5–11)
//! as PNG files, plus `metrics.md`. Needs the `gui` feature (the renderer).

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
        let name = local_name(local);
        let (sim, _) = run_one(&sc, &model, Arc::clone(&reference), local)?;
        let rec = &sim.recording;
        if rec.is_empty() {
            bail!("the {name} run recorded no samples");
        }
        let last = rec.len() - 1;
        let mut d = Drawer::new(&model, rec, sc.control.zone_mm);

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

type Rgb = [u8; 3];

const BLACK: Rgb = [20, 20, 20];
const WHITE: Rgb = [255, 255, 255];
const GRID: Rgb = [215, 215, 215];
const SERIES: [Rgb; 8] = [
    [31, 119, 180],
    [255, 127, 14],
    [44, 160, 44],
    [214, 39, 40],
    [148, 103, 189],
    [140, 86, 75],
    [227, 119, 194],
    [23, 190, 207],
];

fn blend(img: &mut RgbaImage, x: i64, y: i64, c: Rgb, a: f64) {
    if x < 0 || y < 0 || x >= i64::from(img.width()) || y >= i64::from(img.height()) || a <= 0.0 {
        return;
    }
    let p = img.get_pixel_mut(x as u32, y as u32);
    let a = a.min(1.0);
    for (dst, &src) in p.0.iter_mut().zip(c.iter()).take(3) {
        *dst = (f64::from(*dst) * (1.0 - a) + f64::from(src) * a).round() as u8;
    }
    p.0[3] = 255;
}

/// An anti-aliased thick segment (pixel centres at `i + 0.5`).
fn line(img: &mut RgbaImage, a: [f64; 2], b: [f64; 2], width: f64, c: Rgb) {
    let r = 0.5 * width;
    let (x0, x1) = (a[0].min(b[0]) - r - 1.0, a[0].max(b[0]) + r + 1.0);
    let (y0, y1) = (a[1].min(b[1]) - r - 1.0, a[1].max(b[1]) + r + 1.0);
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let l2 = dx * dx + dy * dy;
    for y in y0.floor() as i64..=y1.ceil() as i64 {
        for x in x0.floor() as i64..=x1.ceil() as i64 {
            let p = [x as f64 + 0.5, y as f64 + 0.5];
            let t = if l2 > 0.0 {
                (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let d = (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy);
            blend(img, x, y, c, (r + 0.5 - d).clamp(0.0, 1.0));
        }
    }
}

fn fill_rect(img: &mut RgbaImage, x0: i64, y0: i64, x1: i64, y1: i64, c: Rgb) {
    for y in y0..y1 {
        for x in x0..x1 {
            blend(img, x, y, c, 1.0);
        }
    }
}

/// A 3×5 bitmap font for tick labels, axis labels and legends: digits, upper-case letters
/// (lower case is drawn upper case) and `- . + ( ) _ : , / = °`; other characters are blanks.
fn glyph(ch: char) -> Option<[u8; 5]> {
    Some(match ch.to_ascii_uppercase() {
        'A' => [0b010, 0b101, 0b111, 0b101, 0b101],
        'B' => [0b110, 0b101, 0b110, 0b101, 0b110],
        'C' => [0b011, 0b100, 0b100, 0b100, 0b011],
        'D' => [0b110, 0b101, 0b101, 0b101, 0b110],
        'E' => [0b111, 0b100, 0b110, 0b100, 0b111],
        'F' => [0b111, 0b100, 0b110, 0b100, 0b100],
        'G' => [0b011, 0b100, 0b101, 0b101, 0b011],
        'H' => [0b101, 0b101, 0b111, 0b101, 0b101],
        'I' => [0b111, 0b010, 0b010, 0b010, 0b111],
        'J' => [0b001, 0b001, 0b001, 0b101, 0b010],
        'K' => [0b101, 0b101, 0b110, 0b101, 0b101],
        'L' => [0b100, 0b100, 0b100, 0b100, 0b111],
        'M' => [0b101, 0b111, 0b111, 0b101, 0b101],
        'N' => [0b110, 0b101, 0b101, 0b101, 0b101],
        'O' => [0b010, 0b101, 0b101, 0b101, 0b010],
        'P' => [0b110, 0b101, 0b110, 0b100, 0b100],
        'Q' => [0b010, 0b101, 0b101, 0b110, 0b011],
        'R' => [0b110, 0b101, 0b110, 0b101, 0b101],
        'S' => [0b011, 0b100, 0b010, 0b001, 0b110],
        'T' => [0b111, 0b010, 0b010, 0b010, 0b010],
        'U' => [0b101, 0b101, 0b101, 0b101, 0b111],
        'V' => [0b101, 0b101, 0b101, 0b101, 0b010],
        'W' => [0b101, 0b101, 0b111, 0b111, 0b101],
        'X' => [0b101, 0b101, 0b010, 0b101, 0b101],
        'Y' => [0b101, 0b101, 0b010, 0b010, 0b010],
        'Z' => [0b111, 0b001, 0b010, 0b100, 0b111],
        '+' => [0b000, 0b010, 0b111, 0b010, 0b000],
        '(' => [0b001, 0b010, 0b010, 0b010, 0b001],
        ')' => [0b100, 0b010, 0b010, 0b010, 0b100],
        '_' => [0b000, 0b000, 0b000, 0b000, 0b111],
        ':' => [0b000, 0b010, 0b000, 0b010, 0b000],
        ',' => [0b000, 0b000, 0b000, 0b010, 0b100],
        '/' => [0b001, 0b001, 0b010, 0b100, 0b100],
        '=' => [0b000, 0b111, 0b000, 0b111, 0b000],
        '°' => [0b010, 0b101, 0b010, 0b000, 0b000],
        '0' => [0b111, 0b101, 0b101, 0b101, 0b111],
        '1' => [0b010, 0b110, 0b010, 0b010, 0b111],
        '2' => [0b111, 0b001, 0b111, 0b100, 0b111],
        '3' => [0b111, 0b001, 0b111, 0b001, 0b111],
        '4' => [0b101, 0b101, 0b111, 0b001, 0b001],
        '5' => [0b111, 0b100, 0b111, 0b001, 0b111],
        '6' => [0b111, 0b100, 0b111, 0b101, 0b111],
        '7' => [0b111, 0b001, 0b010, 0b010, 0b010],
        '8' => [0b111, 0b101, 0b111, 0b101, 0b111],
        '9' => [0b111, 0b101, 0b111, 0b001, 0b111],
        '-' => [0b000, 0b000, 0b111, 0b000, 0b000],
        '.' => [0b000, 0b000, 0b000, 0b000, 0b010],
        _ => return None,
    })
}

const FONT_SCALE: i64 = 3;

fn text_width(s: &str) -> i64 {
    s.chars().count() as i64 * 4 * FONT_SCALE - FONT_SCALE
}

/// Draws `s` with its top-left corner at `(x, y)`.
fn text(img: &mut RgbaImage, x: i64, y: i64, s: &str, c: Rgb) {
    for (k, ch) in s.chars().enumerate() {
        let Some(g) = glyph(ch) else { continue };
        let gx = x + k as i64 * 4 * FONT_SCALE;
        for (row, bits) in g.iter().enumerate() {
            for col in 0..3 {
                if bits & (0b100 >> col) != 0 {
                    let px = gx + col * FONT_SCALE;
                    let py = y + row as i64 * FONT_SCALE;
                    fill_rect(img, px, py, px + FONT_SCALE, py + FONT_SCALE, c);
                }
            }
        }
    }
}

/// A short label of a tick value.
fn tick_label(v: f64) -> String {
    let v = if v.abs() < 1e-12 { 0.0 } else { v };
    let a = v.abs();
    let s = if a >= 100.0 || a == a.round() {
        format!("{v:.0}")
    } else if a >= 1.0 {
        format!("{v:.1}")
    } else if a >= 0.01 {
        format!("{v:.2}")
    } else {
        format!("{v:.4}")
    };
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// A plot area in pixels and the data ranges it shows.
struct Axes {
    left: f64,
    top: f64,
    right: f64,
    bottom: f64,
    x: [f64; 2],
    y: [f64; 2],
}

impl Axes {
    fn px(&self, x: f64, y: f64) -> [f64; 2] {
        [
            self.left + (x - self.x[0]) / (self.x[1] - self.x[0]) * (self.right - self.left),
            self.bottom - (y - self.y[0]) / (self.y[1] - self.y[0]) * (self.bottom - self.top),
        ]
    }

    /// Frame, ticks with labels at `xt` / `yt`, and light grid lines at `grid_y`.
    fn draw(&self, img: &mut RgbaImage, xt: &[f64], yt: &[f64], grid_y: &[f64]) {
        for &g in grid_y {
            let (a, b) = (self.px(self.x[0], g), self.px(self.x[1], g));
            dashed(img, a, b, GRID);
        }
        let (l, t, r, b) = (self.left, self.top, self.right, self.bottom);
        for (p, q) in [
            ([l, t], [r, t]),
            ([r, t], [r, b]),
            ([r, b], [l, b]),
            ([l, b], [l, t]),
        ] {
            line(img, p, q, 1.5, BLACK);
        }
        for &v in xt {
            let p = self.px(v, self.y[0]);
            line(img, p, [p[0], p[1] + 8.0], 1.5, BLACK);
            let s = tick_label(v);
            text(
                img,
                p[0].round() as i64 - text_width(&s) / 2,
                p[1] as i64 + 14,
                &s,
                BLACK,
            );
        }
        for &v in yt {
            let p = self.px(self.x[0], v);
            line(img, [p[0] - 8.0, p[1]], p, 1.5, BLACK);
            let s = tick_label(v);
            text(
                img,
                p[0] as i64 - 14 - text_width(&s),
                p[1].round() as i64 - 5 * FONT_SCALE / 2,
                &s,
                BLACK,
            );
        }
    }
}

fn dashed(img: &mut RgbaImage, a: [f64; 2], b: [f64; 2], c: Rgb) {
    let len = (b[0] - a[0]).hypot(b[1] - a[1]);
    let n = (len / 12.0).ceil().max(1.0) as usize;
    for k in 0..n {
        let t0 = k as f64 / n as f64;
        let t1 = (k as f64 + 0.6) / n as f64;
        let p = |t: f64| [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
        line(img, p(t0), p(t1), 1.0, c);
    }
}

/// Five "nice" ticks over a range, including the ends.
fn ticks(r: [f64; 2]) -> Vec<f64> {
    (0..=4)
        .map(|k| r[0] + (r[1] - r[0]) * k as f64 / 4.0)
        .collect()
}

/// Figs. 5–6: a variable's membership functions as curves over its range.
fn plot_mfs(v: &Variable) -> RgbaImage {
    let (w, h) = PLOT_SIZE;
    let mut img = RgbaImage::from_pixel(w, h, Rgba([255, 255, 255, 255]));
    let ax = Axes {
        left: 90.0,
        top: 30.0,
        right: f64::from(w) - 30.0,
        bottom: f64::from(h) - 60.0,
        x: v.range,
        y: [0.0, 1.05],
    };
    ax.draw(&mut img, &ticks(v.range), &[0.0, 0.5, 1.0], &[0.5, 1.0]);
    let n = (ax.right - ax.left).ceil() as usize * 2;
    for (k, mf) in v.mfs.iter().enumerate() {
        let c = SERIES[k % SERIES.len()];
        let pts: Vec<[f64; 2]> = (0..=n)
            .map(|i| {
                let x = v.range[0] + (v.range[1] - v.range[0]) * i as f64 / n as f64;
                ax.px(x, mf.eval(x).clamp(0.0, 1.0))
            })
            .collect();
        for s in pts.windows(2) {
            line(&mut img, s[0], s[1], 3.0, c);
        }
    }
    img
}

/// A perceptual colour map (viridis, 9 stops), `t` in 0..1.
fn colormap(t: f64) -> Rgb {
    const STOPS: [Rgb; 9] = [
        [68, 1, 84],
        [71, 44, 122],
        [59, 81, 139],
        [44, 113, 142],
        [33, 144, 141],
        [39, 173, 129],
        [92, 200, 99],
        [170, 220, 50],
        [253, 231, 37],
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let f = t * (STOPS.len() - 1) as f64;
    let i = (f.floor() as usize).min(STOPS.len() - 2);
    let u = f - i as f64;
    [0, 1, 2].map(|k| {
        (f64::from(STOPS[i][k]) * (1.0 - u) + f64::from(STOPS[i + 1][k]) * u).round() as u8
    })
}

/// Bilinear sample of `z[j * nx + i]` at fractional grid coordinates.
fn bilinear(z: &[f64], nx: usize, ny: usize, fx: f64, fy: f64) -> f64 {
    let fx = fx.clamp(0.0, (nx - 1) as f64);
    let fy = fy.clamp(0.0, (ny - 1) as f64);
    let (i, j) = (
        (fx.floor() as usize).min(nx.saturating_sub(2)),
        (fy.floor() as usize).min(ny.saturating_sub(2)),
    );
    let (u, v) = (fx - i as f64, fy - j as f64);
    let at = |i: usize, j: usize| z[j.min(ny - 1) * nx + i.min(nx - 1)];
    (at(i, j) * (1.0 - u) + at(i + 1, j) * u) * (1.0 - v)
        + (at(i, j + 1) * (1.0 - u) + at(i + 1, j + 1) * u) * v
}

/// Fig. 7: the transfer surface as a heat map with a colour bar and the zero contour.
fn plot_surface(xs: &[f64], ys: &[f64], z: &[f64]) -> RgbaImage {
    let (w, h) = SURFACE_SIZE;
    let mut img = RgbaImage::from_pixel(w, h, Rgba([255, 255, 255, 255]));
    let (nx, ny) = (xs.len(), ys.len());
    if nx < 2 || ny < 2 || z.len() != nx * ny {
        return img;
    }
    let xr = [xs[0], xs[nx - 1]];
    let yr = [ys[0], ys[ny - 1]];
    let zmin = z.iter().copied().fold(f64::INFINITY, f64::min);
    let zmax = z.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let zr = if zmax > zmin {
        [zmin, zmax]
    } else {
        [zmin - 1.0, zmin + 1.0]
    };
    let ax = Axes {
        left: 100.0,
        top: 30.0,
        right: 100.0 + f64::from(h) - 100.0,
        bottom: f64::from(h) - 70.0,
        x: xr,
        y: yr,
    };
    let (l, t, r, b) = (
        ax.left as i64,
        ax.top as i64,
        ax.right as i64,
        ax.bottom as i64,
    );
    let mut field = vec![0.0; ((r - l) * (b - t)) as usize];
    for py in t..b {
        for px in l..r {
            let fx = (px as f64 + 0.5 - ax.left) / (ax.right - ax.left) * (nx - 1) as f64;
            let fy = (ax.bottom - (py as f64 + 0.5)) / (ax.bottom - ax.top) * (ny - 1) as f64;
            let v = bilinear(z, nx, ny, fx, fy);
            field[((py - t) * (r - l) + (px - l)) as usize] = v;
            blend(
                &mut img,
                px,
                py,
                colormap((v - zr[0]) / (zr[1] - zr[0])),
                1.0,
            );
        }
    }
    // Zero contour: pixels whose right or lower neighbour has the other sign.
    if zr[0] < 0.0 && zr[1] > 0.0 {
        let fw = (r - l) as usize;
        let fh = (b - t) as usize;
        for y in 0..fh {
            for x in 0..fw {
                let v = field[y * fw + x];
                let right = (x + 1 < fw).then(|| field[y * fw + x + 1]);
                let down = (y + 1 < fh).then(|| field[(y + 1) * fw + x]);
                if [right, down]
                    .into_iter()
                    .flatten()
                    .any(|u| (u > 0.0) != (v > 0.0))
                {
                    fill_rect(
                        &mut img,
                        l + x as i64,
                        t + y as i64,
                        l + x as i64 + 2,
                        t + y as i64 + 2,
                        BLACK,
                    );
                }
            }
        }
    }
    ax.draw(&mut img, &ticks(xr), &ticks(yr), &[]);
    // Colour bar.
    let cb = Axes {
        left: ax.right + 40.0,
        top: ax.top,
        right: ax.right + 70.0,
        bottom: ax.bottom,
        x: [0.0, 1.0],
        y: zr,
    };
    for py in cb.top as i64..cb.bottom as i64 {
        let tt = (cb.bottom - (py as f64 + 0.5)) / (cb.bottom - cb.top);
        fill_rect(
            &mut img,
            cb.left as i64,
            py,
            cb.right as i64,
            py + 1,
            colormap(tt),
        );
    }
    let (cl, ct, cr, cbm) = (cb.left, cb.top, cb.right, cb.bottom);
    for (p, q) in [
        ([cl, ct], [cr, ct]),
        ([cr, ct], [cr, cbm]),
        ([cr, cbm], [cl, cbm]),
        ([cl, cbm], [cl, ct]),
    ] {
        line(&mut img, p, q, 1.5, BLACK);
    }
    for v in ticks(zr) {
        let p = cb.px(1.0, v);
        line(&mut img, p, [p[0] + 8.0, p[1]], 1.5, BLACK);
        text(
            &mut img,
            p[0] as i64 + 14,
            p[1].round() as i64 - 5 * FONT_SCALE / 2,
            &tick_label(v),
            BLACK,
        );
    }
    img
}

/// One boundary panel's size, px, and the legend strip under the four.
const BOUNDARY_PANEL: (u32, u32) = (720, 500);
const BOUNDARY_LEGEND: u32 = 140;

/// The smallest of 1, 2, 4, 6, 8 × 10^k at or above `v` (1 for non-positive or non-finite
/// `v`): a range whose quarters are short tick labels.
fn nice_ceil(v: f64) -> f64 {
    if !(v.is_finite() && v > 0.0) {
        return 1.0;
    }
    let e = 10f64.powf(v.log10().floor());
    [1.0, 2.0, 4.0, 6.0, 8.0, 10.0]
        .into_iter()
        .map(|m| m * e)
        .find(|&c| c >= v * (1.0 - 1e-12))
        .unwrap_or(10.0 * e)
}

/// A sign as text: `+` or `-`.
fn sign_text(v: f64) -> &'static str {
    if v < 0.0 { "-" } else { "+" }
}

/// The boundary figure: for each sign pattern (a panel titled with the signs of joints 9, 15,
/// 16, 22) the final perturbed-joint error norm (deg) over the amplitude (deg), one line per
/// controller; filled discs: small (balance kept, error diminishing), rings: balance kept but
/// not small, crosses: balance lost (drawn at the panel's top when off the scale); the largest
/// balance-kept amplitude a solid vertical line, the largest small one a dashed line, in the
/// controller's colour. A legend under the panels.
fn plot_boundary(b: &halfstep::boundary::Boundary) -> RgbaImage {
    let (pw, ph) = BOUNDARY_PANEL;
    let (w, h) = (2 * pw, 2 * ph + BOUNDARY_LEGEND);
    let mut img = RgbaImage::from_pixel(w, h, Rgba([255, 255, 255, 255]));
    let amp_max = b
        .amplitudes_deg
        .iter()
        .copied()
        .filter(|a| a.is_finite())
        .fold(0.0_f64, f64::max);
    let xr = [0.0, if amp_max > 0.0 { amp_max } else { 1.0 }];
    let colour = |k: usize| SERIES[k % SERIES.len()];
    for (pi, pat) in b.patterns.iter().enumerate() {
        let (ox, oy) = (
            f64::from((pi as u32 % 2) * pw),
            f64::from((pi as u32 / 2) * ph),
        );
        // The y scale holds every balance-kept run's error; lost runs beyond it are drawn on
        // the top edge.
        let kept_max = pat
            .curves
            .iter()
            .flat_map(|c| &c.points)
            .filter(|p| p.balance_kept && p.final_error_deg.is_finite())
            .map(|p| p.final_error_deg)
            .fold(0.0_f64, f64::max);
        let yr = [0.0, nice_ceil(kept_max * 1.1)];
        let ax = Axes {
            left: ox + 90.0,
            top: oy + 60.0,
            right: ox + f64::from(pw) - 30.0,
            bottom: oy + f64::from(ph) - 70.0,
            x: xr,
            y: yr,
        };
        let title = format!(
            "SIGNS OF JOINTS 9,15,16,22: {} {} {} {}",
            sign_text(pat.signs[0]),
            sign_text(pat.signs[1]),
            sign_text(pat.signs[2]),
            sign_text(pat.signs[3])
        );
        text(&mut img, ax.left as i64, oy as i64 + 8, &title, BLACK);
        text(
            &mut img,
            ax.left as i64 - 70,
            ax.top as i64 - 28,
            "FINAL PERTURBED ERROR NORM (DEG)",
            BLACK,
        );
        let xl = "AMPLITUDE (DEG)";
        text(
            &mut img,
            ((ax.left + ax.right) / 2.0) as i64 - text_width(xl) / 2,
            ax.bottom as i64 + 40,
            xl,
            BLACK,
        );
        let yt = ticks(yr);
        ax.draw(&mut img, &ticks(xr), &yt, &yt[1..]);
        let clamp_y = |v: f64| {
            if v.is_finite() {
                v.clamp(yr[0], yr[1])
            } else {
                yr[1]
            }
        };
        for (k, c) in pat.curves.iter().enumerate() {
            let col = colour(k);
            // Largest amplitudes: balance kept (solid) and small (dashed), offset by a pixel
            // per controller so equal ones stay visible side by side.
            let off = k as f64 * 2.0 - 3.0;
            if let Some(a) = c.balance_deg {
                let x = ax.px(a, 0.0)[0] + off;
                line(&mut img, [x, ax.top], [x, ax.bottom], 1.5, col);
            }
            if let Some(a) = c.small_deg {
                let x = ax.px(a, 0.0)[0] + off;
                dashed(&mut img, [x, ax.top], [x, ax.bottom], col);
            }
            // The curve through the balance-kept runs up to the first loss.
            let kept: Vec<[f64; 2]> = c
                .points
                .iter()
                .take_while(|p| p.balance_kept)
                .filter(|p| p.final_error_deg.is_finite())
                .map(|p| ax.px(p.amplitude_deg, clamp_y(p.final_error_deg)))
                .collect();
            for s in kept.windows(2) {
                line(&mut img, s[0], s[1], 2.0, col);
            }
            for p in &c.points {
                let q = ax.px(p.amplitude_deg, clamp_y(p.final_error_deg));
                point_marker(&mut img, q, p.balance_kept, p.small, col);
            }
        }
    }
    // Legend strip: the controllers' colours, the markers and the vertical lines.
    let y0 = f64::from(2 * ph) + 16.0;
    let x0 = 20.0;
    for (k, c) in b
        .patterns
        .first()
        .map(|p| p.curves.as_slice())
        .unwrap_or(&[])
        .iter()
        .enumerate()
    {
        let y = y0 + k as f64 * 28.0;
        line(
            &mut img,
            [x0, y + 7.0],
            [x0 + 40.0, y + 7.0],
            3.0,
            colour(k),
        );
        text(&mut img, x0 as i64 + 52, y as i64, c.controller, BLACK);
    }
    let x1 = x0 + 300.0;
    let marks: [(&str, bool, bool); 3] = [
        ("SMALL: BALANCE KEPT, ERROR DIMINISHING", true, true),
        ("BALANCE KEPT, ERROR NOT DIMINISHING", true, false),
        ("BALANCE LOST (AT THE TOP WHEN OFF SCALE)", false, false),
    ];
    for (k, (label, kept, small)) in marks.into_iter().enumerate() {
        let y = y0 + k as f64 * 28.0;
        point_marker(&mut img, [x1 + 20.0, y + 7.0], kept, small, BLACK);
        text(&mut img, x1 as i64 + 52, y as i64, label, BLACK);
    }
    let x2 = x1 + 560.0;
    line(
        &mut img,
        [x2 + 20.0, y0 - 4.0],
        [x2 + 20.0, y0 + 18.0],
        1.5,
        BLACK,
    );
    text(
        &mut img,
        x2 as i64 + 40,
        y0 as i64,
        "LARGEST BALANCE-KEPT AMPLITUDE",
        BLACK,
    );
    dashed(
        &mut img,
        [x2 + 20.0, y0 + 24.0],
        [x2 + 20.0, y0 + 46.0],
        BLACK,
    );
    text(
        &mut img,
        x2 as i64 + 40,
        y0 as i64 + 28,
        "LARGEST SMALL AMPLITUDE",
        BLACK,
    );
    img
}

/// A run's marker at pixel `q`: a filled disc when small, a ring when balance is kept but the
/// error does not diminish, a cross when balance is lost.
fn point_marker(img: &mut RgbaImage, q: [f64; 2], kept: bool, small: bool, c: Rgb) {
    const R: f64 = 5.0;
    if !kept {
        line(img, [q[0] - R, q[1] - R], [q[0] + R, q[1] + R], 2.0, c);
        line(img, [q[0] - R, q[1] + R], [q[0] + R, q[1] - R], 2.0, c);
    } else if small {
        line(img, q, q, 2.0 * R, c);
    } else {
        let n = 16;
        for k in 0..n {
            let t = |k: usize| k as f64 / n as f64 * std::f64::consts::TAU;
            let p = |t: f64| [q[0] + R * t.cos(), q[1] + R * t.sin()];
            line(img, p(t(k)), p(t(k + 1)), 1.5, c);
        }
    }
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
