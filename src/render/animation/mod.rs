//! Animation export: a recorded run drawn frame by frame offscreen (the same renderer as
//! screenshots and figures), each frame with a caption strip (time, scenario, controller), and
//! written as an animated GIF or a numbered PNG sequence. `halfstep animate` and the workbench's
//! Files menu both go through [`export`]; [`render_frames`] is the frame loop (time → scene →
//! render → RGBA).
//!
//! Frames: `n = max(1, round((to − from) · fps / speed))`; frame `k` shows the recorded sample
//! nearest `from + (to − from) · k / (n − 1)` (first frame at `from`, last at `to`), so played at
//! `fps` the animation lasts `n / fps` = (to − from) / speed seconds.

mod output;
pub mod palette;

// The figures' font (egui's bundled font registered with plotters), compiled into the library
// too so that the workbench's export draws the same caption as `halfstep animate`.
use crate::render::font;

pub use output::{OutputKind, Sink, StageTimes, check_output, sequence_names};

use super::offscreen::Offscreen;
use crate::dynamics::Data;
use crate::model::Model;
use crate::scene::{BodyStyle, Bounds, Camera, SceneInput, View, build_scene_into};
use crate::sim::Recording;
use crate::{Error, Result};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The largest width or height of an animation, px.
pub const MAX_SIZE_PX: u32 = 8192;
/// The largest frame rate, frames per second.
pub const MAX_FPS: f64 = 120.0;
/// The most frames one animation may have.
pub const MAX_FRAMES: usize = 10_000;
/// Samples of the animated range over which the camera framing is accumulated.
const FRAMING_SAMPLES: usize = 12;

/// Checks an animation size: both sides in 1..=[`MAX_SIZE_PX`].
pub fn check_size(width: u32, height: u32) -> Result<()> {
    if width == 0 || height == 0 || width > MAX_SIZE_PX || height > MAX_SIZE_PX {
        return Err(Error::input(
            "size",
            format!("{width}x{height}: width and height must be in 1..={MAX_SIZE_PX} px"),
        ));
    }
    Ok(())
}

/// Checks a frame rate (in (0, [`MAX_FPS`]]) and a playback speed (finite, > 0, ≤ 1000).
pub fn check_rate(fps: f64, speed: f64) -> Result<()> {
    if !(fps > 0.0 && fps <= MAX_FPS) {
        return Err(Error::input(
            "fps",
            format!("{fps}: expected a frame rate in (0, {MAX_FPS}] frames per second"),
        ));
    }
    if !(speed.is_finite() && speed > 0.0 && speed <= 1000.0) {
        return Err(Error::input(
            "speed",
            format!("{speed}: expected a playback speed in (0, 1000] (1 = real time)"),
        ));
    }
    Ok(())
}

/// Checks a simulated time range `[from_s, to_s]` against a run lasting `[0, duration_s]`.
pub fn check_range(from_s: f64, to_s: f64, duration_s: f64) -> Result<()> {
    const EPS: f64 = 1e-9;
    if !(from_s.is_finite() && to_s.is_finite()) {
        return Err(Error::input(
            "from/to",
            "times must be finite numbers of seconds",
        ));
    }
    if from_s > to_s {
        return Err(Error::input(
            "from",
            format!("--from {from_s} s is after --to {to_s} s"),
        ));
    }
    if from_s < -EPS || to_s > duration_s + EPS {
        return Err(Error::input(
            "from/to",
            format!("[{from_s}, {to_s}] s is outside the run, [0, {duration_s:.3}] s"),
        ));
    }
    Ok(())
}

/// The simulated times of the frames of `[from_s, to_s]` at `fps` and playback `speed` (see the
/// module documentation for the count and the rounding).
pub fn frame_times(from_s: f64, to_s: f64, fps: f64, speed: f64) -> Result<Vec<f64>> {
    check_rate(fps, speed)?;
    if !(from_s.is_finite() && to_s.is_finite() && from_s <= to_s) {
        return Err(Error::input(
            "from/to",
            format!("[{from_s}, {to_s}] s is not a range"),
        ));
    }
    let n = ((to_s - from_s) * fps / speed).round().max(1.0);
    if n > MAX_FRAMES as f64 {
        return Err(Error::input(
            "frames",
            format!(
                "{n} frames, over the limit of {MAX_FRAMES}: shorten the range or raise --speed"
            ),
        ));
    }
    let n = n as usize;
    Ok((0..n)
        .map(|k| match n {
            1 => from_s,
            _ => from_s + (to_s - from_s) * k as f64 / (n - 1) as f64,
        })
        .collect())
}

/// The recorded sample nearest `t` seconds (`rec.t` increases).
pub fn nearest_sample(rec: &Recording, t: f64) -> usize {
    let i = rec.t.partition_point(|&ti| ti < t);
    match i {
        0 => 0,
        _ if i >= rec.t.len() => rec.t.len().saturating_sub(1),
        _ if (rec.t[i] - t).abs() < (t - rec.t[i - 1]).abs() => i,
        _ => i - 1,
    }
}

/// What one animation shows.
pub struct Clip<'a> {
    /// The model the run was simulated with.
    pub model: &'a Model,
    /// The run.
    pub rec: &'a Recording,
    /// The ZMP tolerance zone's half-width, mm.
    pub zone_mm: f64,
    /// How the actual body is drawn.
    pub actual_style: BodyStyle,
    /// How the reference body is drawn.
    pub reference_style: BodyStyle,
    /// A previous run drawn beside (the workbench's A/B ghost): its model, recording, style.
    pub previous: Option<(&'a Model, &'a Recording, BodyStyle)>,
    /// The caption after the time: scenario and controller (e.g. `paper-pid · PID`).
    pub label: String,
}

/// How the camera is chosen.
#[derive(Clone, Copy, Debug)]
pub enum Framing {
    /// A preset view framed on the bodies over the animated range (one camera for all frames).
    View(View),
    /// This camera as it is (the workbench's 3D view).
    Camera(Camera),
}

/// What to render: the camera, the size and the frames.
#[derive(Clone, Debug)]
pub struct Spec {
    /// The camera.
    pub framing: Framing,
    /// Width, px.
    pub width: u32,
    /// Height, px (the caption strip included).
    pub height: u32,
    /// Frames per second of the output (the GIF's delays).
    pub fps: f64,
    /// The simulated time of each frame, s ([`frame_times`]).
    pub times_s: Vec<f64>,
}

/// One rendered frame.
pub struct Frame {
    /// Frame number, from 0.
    pub index: usize,
    /// The simulated time it shows (the recorded sample's), s.
    pub t_s: f64,
    /// `width · height · 4` bytes, RGBA8 sRGB, top row first.
    pub rgba: Vec<u8>,
}

/// Height of the caption strip under the picture, px (0: no strip, the frame is too small).
pub fn caption_strip_px(height: u32) -> u32 {
    let strip = (caption_font_px(height) * 1.5).round() as u32;
    if strip * 4 > height { 0 } else { strip }
}

fn caption_font_px(height: u32) -> f64 {
    (f64::from(height) / 24.0).clamp(12.0, 40.0)
}

/// The caption text of a frame at `t_s`: `t = 0.120 s   LABEL`.
pub fn caption_text(t_s: f64, label: &str) -> String {
    format!("t = {t_s:.3} s   {label}")
}

/// Draws `text` on a white `width × strip` strip with a grey rule on top (plotters, the bundled
/// font); RGBA8.
pub fn draw_caption(width: u32, strip: u32, text: &str) -> Result<Vec<u8>> {
    use plotters::prelude::*;
    font::register();
    let mut rgb = vec![255u8; width as usize * strip as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (width, strip)).into_drawing_area();
        let font_px = f64::from(strip) / 1.5;
        let err = |e: String| Error::input("caption", e);
        root.draw(&PathElement::new(
            [(0, 0), (width as i32, 0)],
            RGBColor(150, 150, 150),
        ))
        .map_err(|e| err(e.to_string()))?;
        let style = (font::FAMILY, font_px)
            .into_font()
            .color(&RGBColor(20, 20, 20));
        let y = (f64::from(strip) - font_px) / 2.0;
        root.draw(&Text::new(
            text.to_string(),
            ((font_px * 0.5) as i32, y as i32),
            style,
        ))
        .map_err(|e| err(e.to_string()))?;
        root.present().map_err(|e| err(e.to_string()))?;
    }
    let mut rgba = Vec::with_capacity(rgb.len() / 3 * 4);
    for p in rgb.chunks_exact(3) {
        rgba.extend_from_slice(&[p[0], p[1], p[2], 255]);
    }
    Ok(rgba)
}

/// The scene input of sample `i` of `clip`, into `input`.
fn input_at(clip: &Clip, data: &mut Data, i: usize, input: &mut SceneInput) {
    input.actual_style = clip.actual_style;
    input.reference_style = clip.reference_style;
    crate::pose::scene_input_into(clip.model, data, clip.rec, i, clip.zone_mm, input);
    match clip.previous {
        Some((m, prev, style)) if style != BodyStyle::Hidden => {
            crate::pose::previous_into(m, &mut Data::new(m), prev, i, input);
            input.previous_style = style;
        }
        _ => {
            input.previous_style = BodyStyle::Hidden;
            input.zmp_previous_trace.clear();
        }
    }
}

/// The frame loop: for each time of `times_s` (see [`frame_times`]) the nearest recorded sample
/// of `clip` → scene → offscreen render at `width × height` (caption strip included) → RGBA,
/// handed to `on_frame` in order. Stops at the first error (of the renderer or of `on_frame`).
pub fn render_frames(
    off: &mut Offscreen,
    clip: &Clip,
    spec: &Spec,
    on_frame: &mut dyn FnMut(Frame) -> Result<()>,
) -> Result<StageTimes> {
    let (width, height) = (spec.width, spec.height);
    check_size(width, height)?;
    if clip.rec.is_empty() {
        return Err(Error::input("animation", "the run recorded no samples"));
    }
    let strip = caption_strip_px(height);
    let view_h = height - strip;
    off.check_size(width, view_h)?;
    let samples: Vec<usize> = spec
        .times_s
        .iter()
        .map(|&t| nearest_sample(clip.rec, t))
        .collect();
    let mut data = Data::new(clip.model);
    let mut input = SceneInput::default();
    let aspect = f64::from(width) / f64::from(view_h);
    let camera = match spec.framing {
        Framing::Camera(c) => c,
        Framing::View(view) => {
            let mut b = Bounds::empty();
            if let (Some(&first), Some(&last)) = (samples.first(), samples.last()) {
                for k in 0..FRAMING_SAMPLES {
                    let i = first + (k * (last - first)) / (FRAMING_SAMPLES - 1);
                    input_at(clip, &mut data, i, &mut input);
                    b.extend_input(&input);
                }
            }
            Camera::framed(view, &b, aspect)
        }
    };
    let mut times = StageTimes::default();
    let mut scene = crate::scene::Scene::default();
    for (index, &i) in samples.iter().enumerate() {
        let t0 = Instant::now();
        input_at(clip, &mut data, i, &mut input);
        build_scene_into(&input, &mut scene);
        let mut rgba = off.render_rgba(&scene, &camera, width, view_h)?;
        let t1 = Instant::now();
        times.render_s += (t1 - t0).as_secs_f64();
        let t_s = clip.rec.t[i];
        if strip > 0 {
            let mut text = caption_text(t_s, &clip.label);
            if crate::pose::is_walk(clip.rec) {
                // A walk: which half-step this frame is in.
                let k = clip.rec.step_of.get(i).map_or(1, |&k| usize::from(k) + 1);
                text.push_str(&format!("   step {k}/{}", clip.rec.steps_planned));
            }
            rgba.extend(draw_caption(width, strip, &text)?);
        }
        times.caption_s += t1.elapsed().as_secs_f64();
        on_frame(Frame { index, t_s, rgba })?;
    }
    Ok(times)
}

/// What [`export`] wrote.
#[derive(Clone, Debug)]
pub struct Exported {
    /// The files (one GIF, or the PNG sequence in order).
    pub files: Vec<PathBuf>,
    /// Frames.
    pub frames: usize,
    /// Time per stage, s (the GIF's quantization and encoding run on a second thread, beside the
    /// rendering).
    pub times: StageTimes,
    /// Wall time of the whole export, s.
    pub wall_s: f64,
}

/// Renders the frames of `spec` of `clip` (see [`render_frames`]) and writes them to `out`: an
/// animated GIF (`.gif`, `spec.fps` frames per second, looping) or a PNG sequence (`.png`: `STEM_0001.png` …
/// next to it). The frames are encoded on a second thread while the next ones render.
/// `progress(done, total)` is called after each frame is written (from that thread). On any
/// error nothing is left behind.
pub fn export(
    off: &mut Offscreen,
    clip: &Clip,
    spec: &Spec,
    out: &Path,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Exported> {
    let t0 = Instant::now();
    let size = (spec.width, spec.height);
    check_size(size.0, size.1)?;
    check_rate(spec.fps, 1.0)?;
    let total = spec.times_s.len();
    let mut sink = Sink::create(out, total, spec.fps)?;
    let (tx, rx) = std::sync::mpsc::sync_channel::<Frame>(3);
    let (render, encoded) = std::thread::scope(|s| {
        let encoder = s.spawn(move || -> Result<(Sink, StageTimes)> {
            let mut times = StageTimes::default();
            for (done, f) in rx.iter().enumerate() {
                sink.push(size.0, size.1, &f.rgba, &mut times)?;
                progress(done + 1, total);
            }
            Ok((sink, times))
        });
        let render = render_frames(off, clip, spec, &mut |f| {
            // A closed channel: the encoder failed; its error is the one reported.
            tx.send(f)
                .map_err(|_| Error::input("animation", "the encoder stopped"))
        });
        drop(tx);
        let encoded = encoder
            .join()
            .unwrap_or_else(|_| Err(Error::input("animation", "the encoder thread panicked")));
        (render, encoded)
    });
    let (sink, enc_times) = encoded?;
    let mut times = render?;
    let files = sink.finish()?;
    times.quantize_s += enc_times.quantize_s;
    times.encode_s += enc_times.encode_s;
    Ok(Exported {
        files,
        frames: total,
        times,
        wall_s: t0.elapsed().as_secs_f64(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_counts_round_and_span_the_range() {
        // 0.4 s at 25 fps, four times slower: 40 frames, first at 0, last at 0.4.
        let t = frame_times(0.0, 0.4, 25.0, 0.25).unwrap();
        assert_eq!(t.len(), 40);
        assert_eq!(t[0], 0.0);
        assert!((t[39] - 0.4).abs() < 1e-12);
        // 0.13 s at 10 fps real time: 1.3 → 1 frame; 0.15 → 1.5 → 2 (round half away from 0).
        assert_eq!(frame_times(0.0, 0.13, 10.0, 1.0).unwrap().len(), 1);
        assert_eq!(frame_times(0.0, 0.15, 10.0, 1.0).unwrap().len(), 2);
        // An empty range: one frame.
        assert_eq!(frame_times(0.2, 0.2, 25.0, 1.0).unwrap(), vec![0.2]);
        for (fps, speed) in [
            (0.0, 1.0),
            (-1.0, 1.0),
            (121.0, 1.0),
            (f64::NAN, 1.0),
            (25.0, 0.0),
        ] {
            assert!(frame_times(0.0, 0.4, fps, speed).is_err(), "{fps} {speed}");
        }
        assert!(frame_times(0.3, 0.2, 25.0, 1.0).is_err());
        assert!(
            frame_times(0.0, 0.4, 120.0, 1e-3).is_err(),
            "too many frames"
        );
    }

    #[test]
    fn ranges_and_sizes_are_checked() {
        assert!(check_range(0.0, 0.4, 0.4).is_ok());
        assert!(check_range(0.3, 0.2, 0.4).is_err());
        assert!(check_range(-0.1, 0.2, 0.4).is_err());
        assert!(check_range(0.0, 0.5, 0.4).is_err());
        assert!(check_size(1, 8192).is_ok());
        assert!(check_size(0, 10).is_err());
        assert!(check_size(8193, 10).is_err());
    }

    #[test]
    fn nearest_sample_rounds_to_the_closest_time() {
        let rec = Recording {
            t: vec![0.0, 0.1, 0.2],
            ..Default::default()
        };
        assert_eq!(nearest_sample(&rec, -1.0), 0);
        assert_eq!(nearest_sample(&rec, 0.04), 0);
        assert_eq!(nearest_sample(&rec, 0.06), 1);
        assert_eq!(nearest_sample(&rec, 0.19), 2);
        assert_eq!(nearest_sample(&rec, 5.0), 2);
    }

    /// The caption draws dark text on white; a tiny frame has no strip.
    #[test]
    fn caption_draws_text() {
        let (w, strip) = (640, caption_strip_px(480));
        assert_eq!(strip, 30);
        assert_eq!(caption_strip_px(40), 0);
        let rgba = draw_caption(w, strip, &caption_text(0.12, "paper-pid · PID")).unwrap();
        assert_eq!(rgba.len(), (w * strip * 4) as usize);
        let dark = rgba.chunks(4).filter(|p| p[0] < 100).count();
        assert!(dark > 100, "only {dark} dark pixels");
        assert_eq!(caption_text(0.12, "x"), "t = 0.120 s   x");
    }
}
