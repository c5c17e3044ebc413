//! `halfstep animate` and the workbench's animation export end to end: the GIF decodes with the
//! expected frame count, size and delays; the PNG sequence has the expected files; bad input
//! exits 2 with one line and leaves no file. Frames: n = max(1, round((to − from) · fps / speed)).
//! With no graphics adapter the rendering tests print "skipped: no graphics adapter" and pass,
//! unless `HALFSTEP_REQUIRE_ADAPTER=1`, when they fail.
#![cfg(feature = "gui")]

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

/// Sets a private XDG_RUNTIME_DIR (lavapipe wants one) and says whether an adapter exists.
fn adapter() -> bool {
    static HAS: OnceLock<bool> = OnceLock::new();
    *HAS.get_or_init(|| {
        common::private_xdg_runtime_dir();
        match halfstep::render::offscreen::probe_adapter() {
            Ok(_) => true,
            Err(e) => {
                if std::env::var("HALFSTEP_REQUIRE_ADAPTER").as_deref() == Ok("1") {
                    panic!("HALFSTEP_REQUIRE_ADAPTER=1 but no graphics adapter: {e}");
                }
                println!("skipped: no graphics adapter");
                false
            }
        }
    })
}

/// A fresh empty directory for one test.
fn scratch(tag: &str) -> PathBuf {
    let d = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("halfstep-animate-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn animate(args: &[&str]) -> Output {
    adapter();
    Command::new(env!("CARGO_BIN_EXE_halfstep"))
        .arg("animate")
        .args(args)
        .output()
        .unwrap()
}

/// The GIF's frames, size and delays (1/100 s).
fn decode_gif(path: &Path) -> (u16, u16, Vec<u16>) {
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::Indexed);
    let mut d = opts.read_info(std::fs::File::open(path).unwrap()).unwrap();
    let (w, h) = (d.width(), d.height());
    let mut delays = Vec::new();
    while let Some(f) = d.read_next_frame().unwrap() {
        assert!(
            f.left + f.width <= w && f.top + f.height <= h,
            "every frame inside the canvas"
        );
        delays.push(f.delay);
    }
    (w, h, delays)
}

/// The GIF's frames as a viewer shows them: each frame's opaque pixels drawn at its offset
/// over the previous picture (disposal "keep"), RGBA8.
fn composite_gif(path: &Path) -> Vec<Vec<u8>> {
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut d = opts.read_info(std::fs::File::open(path).unwrap()).unwrap();
    let w = usize::from(d.width());
    let mut canvas = vec![0u8; w * usize::from(d.height()) * 4];
    let mut out = Vec::new();
    while let Some(f) = d.read_next_frame().unwrap() {
        let (l, t, fw) = (
            usize::from(f.left),
            usize::from(f.top),
            usize::from(f.width),
        );
        for (i, px) in f.buffer.chunks_exact(4).enumerate() {
            if px[3] > 0 {
                let at = ((t + i / fw) * w + l + i % fw) * 4;
                canvas[at..at + 4].copy_from_slice(px);
            }
        }
        out.push(canvas.clone());
    }
    out
}

#[test]
fn gif_has_the_expected_frames_size_and_delays() {
    if !adapter() {
        return;
    }
    let d = scratch("gif");
    let out = d.join("walk.gif");
    // 0.1 s of simulated time at 20 fps, half speed: round(0.1 · 20 / 0.5) = 4 frames of 5 cs.
    let o = animate(
        &[
            "--size", "96x72", "--fps", "20", "--from", "0.1", "--to", "0.2", "--speed", "0.5",
            "--view", "sagittal", "-o",
        ]
        .iter()
        .copied()
        .chain([out.to_str().unwrap()])
        .collect::<Vec<_>>(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (w, h, delays) = decode_gif(&out);
    assert_eq!((w, h), (96, 72));
    assert_eq!(delays, vec![5; 4]);
    assert_eq!(names(&d), vec!["walk.gif"], "no temporary file left");
    // The same frames as a PNG sequence: the GIF's frames, composited as a viewer shows them
    // (each one's opaque pixels over the previous), match them up to the palette's error.
    let seq = d.join("walk.png");
    let o = animate(&[
        "--size",
        "96x72",
        "--fps",
        "20",
        "--from",
        "0.1",
        "--to",
        "0.2",
        "--speed",
        "0.5",
        "--view",
        "sagittal",
        "-o",
        seq.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let shown = composite_gif(&out);
    assert_eq!(shown.len(), 4);
    for (k, frame) in shown.iter().enumerate() {
        let png = image::open(d.join(format!("walk_{:04}.png", k + 1)))
            .unwrap()
            .to_rgba8()
            .into_raw();
        let err: u64 = frame
            .iter()
            .zip(&png)
            .map(|(a, b)| u64::from(a.abs_diff(*b)))
            .sum();
        let mean = err as f64 / png.len() as f64;
        assert!(mean < 4.0, "frame {k}: mean error {mean} per channel");
    }
    for f in names(&d).iter().filter(|n| n.ends_with(".png")) {
        std::fs::remove_file(d.join(f)).unwrap();
    }
    // The whole run (to the end the run reports) at the default 1× speed, 10 fps.
    let run = Command::new(env!("CARGO_BIN_EXE_halfstep"))
        .args(["run", "--json"])
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    let duration_s = v["duration_s"].as_f64().unwrap();
    let o = animate(&[
        "--size",
        "64x48",
        "--fps",
        "10",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (_, _, delays) = decode_gif(&out);
    let want = (duration_s * 10.0).round().max(1.0) as usize;
    assert!(
        delays.len().abs_diff(want) <= 1,
        "{} frames for {duration_s} s at 10 fps (the last sample's time may differ by one sample)",
        delays.len()
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn png_sequence_has_the_expected_files_and_size() {
    if !adapter() {
        return;
    }
    let d = scratch("png");
    let out = d.join("frame.png");
    // round(0.3 · 10 / 1) = 3 frames.
    let o = animate(&[
        "--size",
        "80x60",
        "--fps",
        "10",
        "--from",
        "0",
        "--to",
        "0.3",
        "--controller",
        "fuzzy",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        names(&d),
        vec!["frame_0001.png", "frame_0002.png", "frame_0003.png"],
        "the sequence and nothing else"
    );
    let mut first = Vec::new();
    for (k, n) in names(&d).iter().enumerate() {
        let img = image::open(d.join(n)).unwrap().to_rgba8();
        assert_eq!(img.dimensions(), (80, 60));
        if k == 0 {
            first = img.into_raw();
        } else {
            assert_ne!(img.into_raw(), first, "the body moves between frames");
        }
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// The caption strip at the bottom carries dark text; the picture above is the render.
#[test]
fn frames_carry_a_caption_strip() {
    if !adapter() {
        return;
    }
    let d = scratch("caption");
    let out = d.join("c.png");
    let o = animate(&[
        "--size",
        "320x240",
        "--fps",
        "10",
        "--to",
        "0.1",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let img = image::open(d.join("c_0001.png")).unwrap().to_rgb8();
    let strip = halfstep::render::animation::caption_strip_px(240);
    assert!(strip > 10);
    let dark = (240 - strip + 2..240)
        .flat_map(|y| (0..160).map(move |x| (x, y)))
        .filter(|&(x, y)| img.get_pixel(x, y).0[0] < 160)
        .count();
    assert!(dark > 30, "only {dark} dark caption pixels");
    let _ = std::fs::remove_dir_all(&d);
}

fn assert_bad(args: &[&str], needle: &str, tag: &str, file: &str) {
    let d = scratch(tag);
    let out = d.join(file);
    let mut all: Vec<&str> = args.to_vec();
    all.extend(["-o", out.to_str().unwrap()]);
    let o = animate(&all);
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
    let lines: Vec<&str> = e
        .lines()
        .filter(|l| !l.contains("XDG_RUNTIME_DIR"))
        .collect();
    assert_eq!(lines.len(), 1, "{args:?}: one line expected: {e}");
    assert!(lines[0].starts_with("halfstep: "), "{e}");
    // Checks after the simulation need the renderer; without one the line says so instead.
    assert!(
        lines[0].contains(needle) || (!adapter() && lines[0].contains("adapter")),
        "{args:?}: `{}` should mention {needle}",
        lines[0]
    );
    assert!(!e.contains("panicked"));
    assert!(names(&d).is_empty(), "{args:?}: left {:?}", names(&d));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn bad_input_exits_2_with_one_line_and_no_file() {
    let cases: [(&[&str], &str); 12] = [
        (&["--view", "diagonal"], "--view"),
        (&["--size", "0x10"], "size"),
        (&["--size", "8193x10"], "8192"),
        (&["--size", "640"], "WxH"),
        (&["--fps", "0"], "fps"),
        (&["--fps=-5"], "fps"),
        (&["--fps", "121"], "fps"),
        (&["--speed", "0"], "speed"),
        (&["--from", "0.3", "--to", "0.2"], "after"),
        (&["--from=-0.1"], "outside"),
        (&["--to", "5"], "outside"),
        (&["--fps", "abc"], "--fps"),
    ];
    for (k, (args, needle)) in cases.iter().enumerate() {
        assert_bad(args, needle, &format!("bad{k}"), "a.gif");
    }
    // A PNG sequence with a bad argument leaves no frame either.
    assert_bad(
        &["--from", "0.3", "--to", "0.2"],
        "after",
        "badseq",
        "a.png",
    );
    // Unwritable: a missing directory, a directory as the name, an unknown extension.
    let d = scratch("unwritable");
    let o = animate(&["-o", d.join("missing/a.gif").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("does not exist"));
    let sub = d.join("sub.gif");
    std::fs::create_dir(&sub).unwrap();
    let o = animate(&["-o", sub.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("directory"));
    assert_eq!(names(&d), vec!["sub.gif"], "nothing written");
    assert_eq!(names(&sub).len(), 0);
    let _ = std::fs::remove_dir_all(&d);
    assert_bad(&[], ".gif", "ext", "a.mp4");
}

/// The workbench's Files-menu export: the selected range at the playback speed, on a thread.
#[test]
fn workbench_exports_the_selected_range() {
    if !adapter() {
        return;
    }
    let d = scratch("workbench");
    let out = d.join("range.gif");
    let mut app = halfstep::workbench::App::paper();
    let rec_t = app.run.as_ref().unwrap().rec.t.clone();
    // Samples 0..=k where t[k] ≈ 0.1 s; 0.5× speed at 20 fps: round(0.1 · 20 / 0.5) = 4 frames.
    let k = rec_t.iter().position(|&t| t >= 0.1 - 1e-9).unwrap();
    app.range = (0, k);
    app.play.speed = 0.5;
    app.animation.size = (80, 60);
    app.animation.fps = 20.0;
    assert!(app.start_animation_export(&out), "{}", app.status);
    assert!(app.animation.running());
    assert!(!app.start_animation_export(&out), "one export at a time");
    assert!(app.wait_animation_export(), "{}", app.status);
    assert!(
        app.status.to_string().contains("4 frames"),
        "{}",
        app.status
    );
    let (w, h, delays) = decode_gif(&out);
    assert_eq!((w, h, delays.len()), (80, 60, 4));
    assert_eq!(names(&d), vec!["range.gif"]);
    // A bad size is refused at once, with nothing written.
    app.animation.size = (0, 60);
    assert!(!app.start_animation_export(&d.join("bad.gif")));
    assert!(app.status.is_error());
    assert_eq!(names(&d), vec!["range.gif"]);
    let _ = std::fs::remove_dir_all(&d);
}

/// The File menu's item drives the same export, with the typed path, and the status line counts
/// the frames while it runs.
#[test]
fn file_menu_exports_an_animation() {
    use egui_kittest::kittest::Queryable;
    if !adapter() {
        return;
    }
    let d = scratch("menu");
    let out = d.join("menu.gif");
    let mut app = halfstep::workbench::App::paper();
    app.typed_path = out.to_str().unwrap().to_string();
    app.animation.size = (64, 48);
    app.play.speed = 4.0; // a few frames only
    let mut h = egui_kittest::Harness::builder()
        .with_size(egui::vec2(1600.0, 1000.0))
        .build_ui_state(
            |ui, app: &mut halfstep::workbench::App| halfstep::workbench::ui::run_frame(ui, app),
            app,
        );
    h.get_by_label("File").click();
    h.run();
    h.get_by_label("Export animation of the selected range...")
        .click();
    h.run();
    assert!(
        h.state().animation.running() || h.state().status.to_string().contains("wrote"),
        "{}",
        h.state().status
    );
    for _ in 0..500 {
        if !h.state().animation.running() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
        h.run();
    }
    h.run();
    let status = h.state().status.to_string();
    assert!(
        status.contains("wrote") && status.contains("menu.gif"),
        "{status}"
    );
    let (w, hh, delays) = decode_gif(&out);
    assert_eq!((w, hh), (64, 48));
    assert!(!delays.is_empty());
    assert_eq!(names(&d), vec!["menu.gif"]);
    let _ = std::fs::remove_dir_all(&d);
}

/// Walking on (issue 19): `--steps 2` on the walk scenario animates the whole walk (its frames
/// span the run, past the first heel strike, to where it ends), the caption names the step;
/// a bad `--steps` is one line, exit 2, no file.
#[test]
fn steps_animates_a_walk() {
    let walk = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/walk-pid.toml");
    for (args, needle) in [
        (&[walk, "--steps", "0"][..], "timing.steps"),
        (&[walk, "--steps", "two"][..], "--steps"),
        (&[walk, "--steps=-1"][..], "--steps"),
    ] {
        assert_bad(args, needle, "badsteps", "w.gif");
    }
    if !adapter() {
        return;
    }
    // The run the GIF shows, simulated here too: its end and its first heel strike.
    let sc = halfstep::scenario::Scenario::load(Path::new(walk))
        .unwrap()
        .with_values(&[("timing.steps", &halfstep::sweep::ParamValue::Int(2))])
        .unwrap();
    let model = sc.build_model().unwrap();
    let r = halfstep::experiment::reference(&sc, &model).unwrap();
    let (sim, _) =
        halfstep::experiment::run_one(&sc, &model, r, halfstep::sim::Controller::Pid).unwrap();
    let rec = &sim.recording;
    let end_s = *rec.t.last().unwrap();
    let strike_s = rec.steps[0].touchdown_s.expect("a heel strike");
    assert!(
        rec.steps.len() == 2 && end_s > strike_s + 0.05,
        "{end_s} {strike_s}"
    );
    let d = scratch("steps");
    let out = d.join("walk.gif");
    let o = animate(&[
        walk,
        "--steps",
        "2",
        "--controller",
        "pid",
        "--size",
        "128x96",
        "--fps",
        "10",
        "-o",
        out.to_str().unwrap(),
    ]);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{e}");
    assert!(e.contains(&format!("t = 0.000..{end_s:.3} s")), "{e}");
    let (w, h, delays) = decode_gif(&out);
    assert_eq!((w, h), (128, 96));
    assert_eq!(delays.len(), (end_s * 10.0).round().max(1.0) as usize);
    assert_eq!(names(&d), vec!["walk.gif"]);
    let _ = std::fs::remove_dir_all(&d);
}
