//! The figures rendered with wgpu: Figs. 8–9 (stick diagrams, start | end, perspective and
//! sagittal) and 10–11 (the ZMP and the capture point under the feet, top view) of one
//! regulator, each with a caption strip, a legend and (top views) a scale bar.

use super::caption::{Annotation, LegendItem, Mark, Panel, annotate_rgba, annotate_svg, rgb8};
use super::output::{Format, write_file, write_png};
use super::{Drawer, display_name};
use crate::cli::CliResult;
use anyhow::Context;
use halfstep::model::Model;
use halfstep::render::offscreen::Offscreen;
use halfstep::scenario::Scenario;
use halfstep::scene::{BodyStyle, Bounds, Camera, Palette, View, build_scene};
use halfstep::sim::{Controller, Recording};
use image::{Rgba, RgbaImage};
use std::path::{Path, PathBuf};

/// Size of one stick-diagram panel and of one top-view panel, px.
pub(super) const PANEL: (u32, u32) = (640, 800);

/// What the figures of one regulator need.
pub(super) struct Job<'a> {
    /// The scenario.
    pub sc: &'a Scenario,
    /// Its model.
    pub model: &'a Model,
    /// The regulator's run.
    pub rec: &'a Recording,
    /// The regulator.
    pub controller: Controller,
    /// File name prefixes of the stick figures and the top view ("fig8", "fig10").
    pub names: (&'a str, &'a str),
    /// The output folder.
    pub dir: &'a Path,
    /// Which files.
    pub format: Format,
}

/// Writes `stem.png` / `stem.svg` of an annotated render; returns the files written.
pub(super) fn write_annotated(
    img: &RgbaImage,
    a: &Annotation,
    dir: &Path,
    stem: &str,
    format: Format,
) -> CliResult<Vec<PathBuf>> {
    let mut out = Vec::new();
    if format.png() {
        let file = dir.join(format!("{stem}.png"));
        write_png(&file, &annotate_rgba(img, a)?)?;
        out.push(file);
    }
    if format.svg() {
        let file = dir.join(format!("{stem}.svg"));
        write_file(&file, annotate_svg(img, a)?.as_bytes())?;
        out.push(file);
    }
    Ok(out)
}

/// The ground grid as the caption says it.
fn grid_text(spacing_m: f64, major_every: u32) -> String {
    format!(
        "ground grid {:.0} mm (darker lines every {:.0} mm)",
        spacing_m * 1e3,
        spacing_m * 1e3 * f64::from(major_every.max(1))
    )
}

/// Image pixels per metre of an orthographic view (`None` for a perspective one, whose scale
/// changes with depth): measured along the screen's right at the target.
fn px_per_m(cam: &Camera, w: u32, h: u32) -> Option<f64> {
    if !cam.orthographic {
        return None;
    }
    let (t, r) = (cam.target_m, cam.right());
    let a = cam.project(t, w, h)?;
    let b = cam.project([0, 1, 2].map(|k| t[k] + 0.1 * r[k]), w, h)?;
    let d = (b[0] - a[0]).hypot(b[1] - a[1]) / 0.1;
    (d.is_finite() && d > 0.0).then_some(d)
}

/// Figs. 8–9 and 10–11 of one regulator; returns the files written.
pub(super) fn controller_figures(
    off: &mut Offscreen,
    job: &Job,
    bar: &indicatif::ProgressBar,
) -> CliResult<Vec<PathBuf>> {
    let (sc, rec) = (job.sc, job.rec);
    let name = job.controller.name();
    let shown = display_name(job.controller);
    let (fig_sticks, fig_zmp) = job.names;
    let fig_no = |s: &str| s.trim_start_matches("fig").to_string();
    let mut written = Vec::new();
    let last = rec.len() - 1;
    let (t0_ms, t1_ms) = (rec.t[0] * 1e3, rec.t[last] * 1e3);
    let mut d = Drawer::new(job.model, rec, sc.control.zone_mm);
    let p = Palette::default();
    // A walk (`--steps`): drawn in the world, with its planned and actual footholds and its
    // one-step capture landings.
    let walk = halfstep::pose::is_walk(rec);
    let footholds = || {
        walk.then(|| {
            [
                LegendItem::new("planned foothold", rgb8(p.foothold_planned), Mark::Ring),
                LegendItem::new("actual foothold", rgb8(p.foothold_actual), Mark::Dot),
                LegendItem::new(
                    "one-step capture landing",
                    rgb8(p.capture_landing),
                    Mark::Cross,
                ),
            ]
        })
        .into_iter()
        .flatten()
    };

    // Figs. 8–9: stick diagrams, reference vs actual, start | end.
    let (st_a, st_r) = (BodyStyle::Stick, BodyStyle::Stick);
    let bounds = d.bounds(st_a, st_r);
    for (sub, view) in [("a", View::Perspective), ("b", View::Sagittal)] {
        let (pw, ph) = PANEL;
        let cam = Camera::framed(view, &bounds, f64::from(pw) / f64::from(ph));
        let mut halves = Vec::new();
        let mut grid = String::new();
        for i in [0, last] {
            let mut input = d.input(i, st_a, st_r);
            grid = grid_text(input.grid_spacing_m, input.grid_major_every);
            // The traces are drawn in Figs. 10–11; here only the current points.
            for t in [
                &mut input.zmp_ref_trace,
                &mut input.zmp_actual_trace,
                &mut input.capture_point_trace,
                &mut input.capture_point_ref_trace,
            ] {
                t.drain(..t.len().saturating_sub(1));
            }
            halves.push(off.render_rgba(&build_scene(&input), &cam, pw, ph)?);
        }
        let end = halves.pop().unwrap_or_default();
        let start = halves.pop().unwrap_or_default();
        let img = side_by_side(start, end, pw, ph)?;
        let a = Annotation {
            title: format!(
                "Fig. {}{sub}: {shown} regulator, reference and actual posture at the start and the end ({} view)",
                fig_no(fig_sticks),
                view.name()
            ),
            caption: format!(
                "scenario {}, run with controller {shown} · left t = {t0_ms:.0} ms, right t = {t1_ms:.0} ms (end of the {}) · {grid}",
                sc.name,
                if walk { "run" } else { "half-step" }
            ),
            panels: vec![
                panel(
                    0,
                    pw,
                    format!("start, t = {t0_ms:.0} ms"),
                    px_per_m(&cam, pw, ph),
                ),
                panel(
                    pw,
                    pw,
                    format!("end, t = {t1_ms:.0} ms"),
                    px_per_m(&cam, pw, ph),
                ),
            ],
            legend: vec![
                LegendItem::new(
                    "reference body (sticks)",
                    rgb8(p.reference_stick),
                    Mark::Line,
                ),
                LegendItem::new("actual body (sticks)", rgb8(p.actual_stick), Mark::Line),
                LegendItem::new("reference ZMP", rgb8(p.zmp_ref), Mark::Dot),
                LegendItem::new("actual ZMP", rgb8(p.zmp_actual), Mark::Dot),
                LegendItem::new("centre of mass", rgb8(p.com), Mark::Dot),
                LegendItem::new("capture point ξ", rgb8(p.capture_point), Mark::Dot),
                LegendItem::new("support polygon", rgb8(p.support_outline), Mark::Outline),
            ]
            .into_iter()
            .chain(footholds())
            .collect(),
        };
        let stem = format!("{fig_sticks}{sub}_{name}_{}", view.name());
        written.extend(write_annotated(&img, &a, job.dir, &stem, job.format)?);
        bar.inc(1);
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
    let (pw, zh) = PANEL;
    let aspect = f64::from(pw) / f64::from(zh);
    let cam_full = Camera::framed(View::Top, &b, aspect);
    let full = off.render_rgba(&build_scene(&input), &cam_full, pw, zh)?;
    let mut zb = Bounds::empty();
    for q in input.zmp_ref_trace.iter().chain(&input.zmp_actual_trace) {
        zb.extend_sphere([q[0], q[1], 0.0], 0.015);
    }
    let mut zoomed = input.clone();
    zoomed.com_m = None;
    zoomed.grid_spacing_m = 0.01;
    let cam_zoom = Camera::framed(View::Top, &zb, aspect);
    let zoom = off.render_rgba(&build_scene(&zoomed), &cam_zoom, pw, zh)?;
    let img = side_by_side(full, zoom, pw, zh)?;
    let a = Annotation {
        title: format!(
            "Fig. {}: {shown} regulator, ZMP and capture point under the feet over the half-step (top view: x forward to the right, y left upward)",
            fig_no(fig_zmp)
        ),
        caption: format!(
            "scenario {}, run with controller {shown} · traces t = {t0_ms:.0} … {t1_ms:.0} ms, points at the end · grid: left {:.0} mm, right {:.0} mm",
            sc.name,
            input.grid_spacing_m * 1e3,
            zoomed.grid_spacing_m * 1e3
        ),
        panels: vec![
            panel(0, pw, "both feet".into(), px_per_m(&cam_full, pw, zh)),
            panel(
                pw,
                pw,
                "zoomed on the ZMP traces (CoM omitted)".into(),
                px_per_m(&cam_zoom, pw, zh),
            ),
        ],
        legend: vec![
            LegendItem::new("reference ZMP", rgb8(p.zmp_ref), Mark::Line),
            LegendItem::new("actual ZMP", rgb8(p.zmp_actual), Mark::Line),
            LegendItem::new("CoM (ground point, at the end)", rgb8(p.com), Mark::Dot),
            LegendItem::new("capture point ξ", rgb8(p.capture_point), Mark::Line),
            LegendItem::new(
                "reference capture point ξ_ref",
                rgb8(p.capture_point_ref),
                Mark::Line,
            ),
            LegendItem::new("support polygon", rgb8(p.support_outline), Mark::Outline),
            LegendItem::new(
                "reachable region (step)",
                rgb8(p.reach_region),
                Mark::Outline,
            ),
            LegendItem::new("soles", rgb8(p.sole_outline), Mark::Outline),
        ]
        .into_iter()
        .chain(footholds())
        .collect(),
    };
    let stem = format!("{fig_zmp}_{name}_zmp_top");
    written.extend(write_annotated(&img, &a, job.dir, &stem, job.format)?);
    bar.inc(1);
    Ok(written)
}

fn panel(x_px: u32, width_px: u32, label: String, px_per_m: Option<f64>) -> Panel {
    Panel {
        x_px,
        width_px,
        label,
        px_per_m,
    }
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
