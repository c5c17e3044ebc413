//! Animation export speed (target: a 2 s GIF at 640×480, 25 fps — 50 frames — in under 10 s on
//! lavapipe), end to end through `render::animation::export` on the paper scenario's PID run,
//! and per stage for one 640×480 frame: the render of the full scene and of an empty one (the
//! fixed cost: clear, copy, map and readback), the caption, learning the palette (once per GIF),
//! mapping a frame to it, and LZW-encoding it. With no graphics adapter the rendering benchmarks
//! are skipped with a message.

use criterion::{Criterion, criterion_group, criterion_main};
use halfstep::dynamics::Data;
use halfstep::render::animation::{self as anim, Clip, Framing, Spec, palette::GifPalette};
use halfstep::render::offscreen::Offscreen;
use halfstep::scenario::Scenario;
use halfstep::scene::{Bounds, Camera, Scene, SceneInput, View, build_scene};
use halfstep::sim::Simulation;
use std::hint::black_box;
use std::time::Duration;

const W: u32 = 640;
const H: u32 = 480;

fn bench(c: &mut Criterion) {
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        let dir = std::env::temp_dir().join(format!("halfstep-xdg-{}", std::process::id()));
        let _ = std::fs::create_dir_all(&dir);
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let _ = std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700));
        }
        // SAFETY: single-threaded here, before any adapter exists.
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", &dir) };
    }
    let mut off = match Offscreen::new() {
        Ok(o) => o,
        Err(e) => {
            println!("skipped: no graphics adapter ({e})");
            return;
        }
    };
    println!("adapter: {:?}", off.adapter());
    let sc = Scenario::paper();
    let model = sc.build_model().unwrap();
    let mut sim = Simulation::new(&sc).unwrap(); // the scenario's PID
    sim.run().unwrap();
    let rec = &sim.recording;
    let end_s = *rec.t.last().unwrap();
    let clip = Clip {
        model: &model,
        rec,
        zone_mm: sc.control.zone_mm,
        actual_style: halfstep::scene::BodyStyle::Solid,
        reference_style: halfstep::scene::BodyStyle::Ghost,
        previous: None,
        label: "paper-pid · PID".into(),
    };
    // The whole half-step played over 2 s: 50 frames at 25 fps.
    let spec = Spec {
        framing: Framing::View(View::Perspective),
        width: W,
        height: H,
        fps: 25.0,
        times_s: anim::frame_times(0.0, end_s, 25.0, end_s / 2.0).unwrap(),
    };
    assert_eq!(spec.times_s.len(), 50);
    let dir = std::env::temp_dir().join(format!("halfstep-bench-animate-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("bench.gif");

    let mut g = c.benchmark_group("animate");
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(20));
    g.bench_function("export_gif_50_frames_640x480", |b| {
        b.iter(|| {
            let r = anim::export(&mut off, &clip, &spec, &out, &|_, _| {}).unwrap();
            black_box(r.frames)
        })
    });
    let r = anim::export(&mut off, &clip, &spec, &out, &|_, _| {}).unwrap();
    println!(
        "one export: {:.2} s wall; summed stages: render {:.2} s, caption {:.3} s, quantize {:.3} s, encode {:.3} s; {} bytes",
        r.wall_s,
        r.times.render_s,
        r.times.caption_s,
        r.times.quantize_s,
        r.times.encode_s,
        std::fs::metadata(&out).map(|m| m.len()).unwrap_or(0)
    );
    g.finish();

    // Per stage, one frame (the middle of the half-step).
    let strip = anim::caption_strip_px(H);
    let mut input = SceneInput::default();
    let i = rec.len() / 2;
    halfstep::pose::scene_input_into(&model, &mut Data::new(&model), rec, i, 25.0, &mut input);
    let scene = build_scene(&input);
    let cam = Camera::framed(
        View::Perspective,
        &Bounds::of_input(&input),
        f64::from(W) / f64::from(H - strip),
    );
    let mut g = c.benchmark_group("animate_frame");
    g.sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4));
    g.bench_function("render_rgba_full_scene", |b| {
        b.iter(|| black_box(off.render_rgba(&scene, &cam, W, H - strip).unwrap()))
    });
    let empty = Scene {
        background: scene.background,
        ..Default::default()
    };
    g.bench_function("render_rgba_empty_scene_readback", |b| {
        b.iter(|| black_box(off.render_rgba(&empty, &cam, W, H - strip).unwrap()))
    });
    // The same frame without multisampling (for comparison; the export uses 4×).
    if let Ok(mut off1) = Offscreen::with_samples(1) {
        g.bench_function("render_rgba_full_scene_1x_msaa", |b| {
            b.iter(|| black_box(off1.render_rgba(&scene, &cam, W, H - strip).unwrap()))
        });
    }
    let text = anim::caption_text(0.12, "paper-pid · PID");
    g.bench_function("caption", |b| {
        b.iter(|| black_box(anim::draw_caption(W, strip, &text).unwrap()))
    });
    let mut frame = off.render_rgba(&scene, &cam, W, H - strip).unwrap();
    frame.extend(anim::draw_caption(W, strip, &text).unwrap());
    g.bench_function("palette_learn_once", |b| {
        b.iter(|| black_box(GifPalette::learn(&frame)))
    });
    let mut palette = GifPalette::learn(&frame);
    let mut idx = Vec::new();
    g.bench_function("palette_index_frame", |b| {
        b.iter(|| {
            palette.index_frame(&frame, &mut idx);
            black_box(idx.len())
        })
    });
    g.bench_function("lzw_encode_frame", |b| {
        // The first frame's whole picture (later frames store only their changed rectangle).
        b.iter(|| {
            let mut buf = Vec::new();
            let mut e = gif::Encoder::new(&mut buf, W as u16, H as u16, palette.rgb()).unwrap();
            let f = gif::Frame {
                width: W as u16,
                height: H as u16,
                buffer: std::borrow::Cow::Borrowed(idx.as_slice()),
                ..Default::default()
            };
            e.write_frame(&f).unwrap();
            drop(e);
            black_box(buf.len())
        })
    });
    g.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, bench);
criterion_main!(benches);
