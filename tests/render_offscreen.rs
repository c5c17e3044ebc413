//! Offscreen rendering on whatever adapter exists (lavapipe in CI): the picture is checked
//! against the camera math. With no adapter the tests print "skipped: no graphics adapter" and
//! pass, unless `HALFSTEP_REQUIRE_ADAPTER=1`, when they fail.
#![cfg(feature = "gui")]

mod common;

use halfstep::Error;
use halfstep::render::offscreen::Offscreen;
use halfstep::scene::{
    BodyPose, BodyStyle, Bounds, Camera, IDENTITY, Line2d, Palette, Rgba, Scene, SceneInput, Solid,
    View, Xy, build_scene,
};
use std::sync::{Mutex, OnceLock};

fn with_offscreen(f: impl FnOnce(&mut Offscreen)) {
    static CELL: OnceLock<Option<Mutex<Offscreen>>> = OnceLock::new();
    let cell = CELL.get_or_init(|| {
        common::private_xdg_runtime_dir();
        match Offscreen::new() {
            Ok(o) => {
                eprintln!("adapter: {:?}", o.adapter());
                Some(Mutex::new(o))
            }
            Err(Error::NoAdapter(msg)) => {
                if std::env::var("HALFSTEP_REQUIRE_ADAPTER").as_deref() == Ok("1") {
                    panic!("HALFSTEP_REQUIRE_ADAPTER=1 but no graphics adapter: {msg}");
                }
                None
            }
            Err(e) => panic!("adapter found but the device failed: {e}"),
        }
    });
    match cell {
        Some(m) => f(&mut m.lock().unwrap_or_else(|p| p.into_inner())),
        None => println!("skipped: no graphics adapter"),
    }
}

fn px(img: &[u8], w: u32, x: i64, y: i64) -> [u8; 3] {
    let i = (y as usize * w as usize + x as usize) * 4;
    [img[i], img[i + 1], img[i + 2]]
}

fn srgb8(c: Rgba) -> [u8; 3] {
    [0, 1, 2].map(|k| (c[k] * 255.0).round() as u8)
}

fn close(a: [u8; 3], b: [u8; 3], tol: i32) -> bool {
    (0..3).all(|k| (i32::from(a[k]) - i32::from(b[k])).abs() <= tol)
}

fn luma(c: [u8; 3]) -> f64 {
    0.2126 * f64::from(c[0]) + 0.7152 * f64::from(c[1]) + 0.0722 * f64::from(c[2])
}

/// Whether a pixel within `r` px of `(x, y)` has colour `c` (±`tol`).
fn colour_near(img: &[u8], w: u32, h: u32, at: [f64; 3], r: i64, c: [u8; 3], tol: i32) -> bool {
    let (cx, cy) = (at[0].floor() as i64, at[1].floor() as i64);
    (-r..=r).any(|dy| {
        (-r..=r).any(|dx| {
            let (x, y) = (cx + dx, cy + dy);
            x >= 0
                && y >= 0
                && x < i64::from(w)
                && y < i64::from(h)
                && close(px(img, w, x, y), c, tol)
        })
    })
}

fn dist_to_segment(p: [f64; 2], a: [f64; 3], b: [f64; 3]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let l2 = dx * dx + dy * dy;
    let t = if l2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    ((p[0] - a[0] - t * dx).powi(2) + (p[1] - a[1] - t * dy).powi(2)).sqrt()
}

fn capsule(x: f64, y: f64, z0: f64, z1: f64, r: f64) -> Solid {
    Solid::Capsule {
        a_m: [x, y, z0],
        b_m: [x, y, z1],
        radius_m: r,
    }
}

/// Two legs and a trunk standing at `(x, y)`, with box feet.
fn body_at(x: f64, y: f64) -> BodyPose {
    let mut solids = vec![
        capsule(x, y - 0.09, 0.08, 0.85, 0.05),
        capsule(x, y + 0.09, 0.08, 0.85, 0.05),
        capsule(x, y, 0.9, 1.4, 0.11),
    ];
    for dy in [-0.09, 0.09] {
        solids.push(Solid::Box {
            center_m: [x + 0.04, y + dy, 0.025],
            rotation: IDENTITY,
            half_extents_m: [0.11, 0.05, 0.025],
        });
    }
    BodyPose {
        solids,
        joints_m: vec![[x, y - 0.09, 0.85], [x, y + 0.09, 0.85], [x, y, 1.4]],
        ..Default::default()
    }
}

fn sole(cx: f64, cy: f64) -> Vec<Xy> {
    vec![
        [cx - 0.07, cy - 0.05],
        [cx + 0.15, cy - 0.05],
        [cx + 0.15, cy + 0.05],
        [cx - 0.07, cy + 0.05],
    ]
}

fn zmp_input() -> SceneInput {
    let n = 200;
    let zmp_ref: Vec<Xy> = (0..n)
        .map(|i| {
            let t = i as f64 / (n - 1) as f64;
            [-0.05 + 0.2 * t, -0.09 + 0.18 * t]
        })
        .collect();
    let zmp_act: Vec<Xy> = zmp_ref
        .iter()
        .enumerate()
        .map(|(i, p)| [p[0] + 0.01 * (i as f64 * 0.08).sin(), p[1] + 0.03])
        .collect();
    SceneInput {
        actual: body_at(0.0, 0.0),
        reference: body_at(0.0, 0.0),
        actual_style: BodyStyle::Hidden,
        reference_style: BodyStyle::Hidden,
        soles: vec![sole(0.0, -0.09), sole(0.0, 0.09)],
        support_polygon: vec![[-0.07, -0.14], [0.15, -0.14], [0.15, 0.14], [-0.07, 0.14]],
        zmp_ref_trace: zmp_ref,
        zmp_actual_trace: zmp_act,
        grid_half_extent_m: 0.5,
        ..Default::default()
    }
}

/// Checks that the actual and reference ZMP traces are where the camera math puts them, and
/// that the actual trace's colour appears nowhere else.
fn check_traces(o: &mut Offscreen, input: &SceneInput, view: View, w: u32, h: u32) {
    let scene = build_scene(input);
    let cam = Camera::framed(view, &Bounds::of_input(input), f64::from(w) / f64::from(h));
    let img = o.render_rgba(&scene, &cam, w, h).unwrap();
    assert_eq!(img.len(), (w * h * 4) as usize);
    let p = Palette::default();
    let (c_ref, c_act) = (srgb8(p.zmp_ref), srgb8(p.zmp_actual));
    let proj = |q: &Xy| cam.project([q[0], q[1], 0.0], w, h).unwrap();
    for (trace, c, name) in [
        (&input.zmp_ref_trace, c_ref, "reference"),
        (&input.zmp_actual_trace, c_act, "actual"),
    ] {
        // Interior points (the end points carry the current-point marker).
        for q in trace.iter().skip(10).step_by(17) {
            let at = proj(q);
            assert!(
                colour_near(&img, w, h, at, 2, c, 40),
                "{view:?} {w}x{h}: {name} trace colour missing near {at:?} (world {q:?})"
            );
        }
    }
    // No stray actual-trace colour: every orange pixel lies on the projected trace or its marker.
    let pts: Vec<[f64; 3]> = input.zmp_actual_trace.iter().map(proj).collect();
    let last = *pts.last().unwrap();
    let mut count = 0;
    for y in 0..h {
        for x in 0..w {
            if !close(px(&img, w, x.into(), y.into()), c_act, 30) {
                continue;
            }
            count += 1;
            let c = [f64::from(x) + 0.5, f64::from(y) + 0.5];
            let near_trace = pts.windows(2).any(|s| dist_to_segment(c, s[0], s[1]) < 4.0);
            let near_marker = dist_to_segment(c, last, last) < 10.0;
            assert!(
                near_trace || near_marker,
                "{view:?}: orange pixel at ({x},{y}) away from the trace"
            );
        }
    }
    assert!(count > 50, "{view:?}: only {count} trace pixels");
}

#[test]
fn zmp_traces_land_where_the_projection_says() {
    with_offscreen(|o| {
        let input = zmp_input();
        check_traces(o, &input, View::Top, 480, 360);
        check_traces(o, &input, View::Perspective, 480, 360);
        // A width whose rows are not 256-byte aligned: row padding must be stripped.
        check_traces(o, &input, View::Top, 301, 197);
    });
}

#[test]
fn zmp_traces_show_through_the_feet_in_top_view() {
    with_offscreen(|o| {
        let mut input = zmp_input();
        input.actual_style = BodyStyle::Solid;
        check_traces(o, &input, View::Top, 400, 300);
    });
}

fn two_bodies(solid_y: f64, ghost_x: f64, ghost_y: f64) -> SceneInput {
    SceneInput {
        actual: body_at(0.0, solid_y),
        reference: body_at(ghost_x, ghost_y),
        actual_style: BodyStyle::Solid,
        reference_style: BodyStyle::Ghost,
        grid_half_extent_m: 0.0,
        zone_radius_m: 0.0,
        ..Default::default()
    }
}

#[test]
fn ghost_and_solid_occupy_their_regions() {
    with_offscreen(|o| {
        let (w, h) = (400, 400);
        let input = two_bodies(-0.3, 0.0, 0.3);
        let mut b = Bounds::of_input(&input);
        b.extend([0.0, -0.6, 0.0]);
        b.extend([0.0, 0.6, 0.0]);
        let cam = Camera::framed(View::Frontal, &b, 1.0);
        let img = o
            .render_rgba(&build_scene(&input), &cam, w, h)
            .expect("render");
        let bg = srgb8(input.palette.background);
        let at = |p: [f64; 3]| {
            let q = cam.project(p, w, h).unwrap();
            px(&img, w, q[0] as i64, q[1] as i64)
        };
        // Trunk centres (z = 1.15): solid at y = −0.3 (screen left), ghost at y = +0.3.
        let solid = at([0.0, -0.3, 1.15]);
        let ghost = at([0.0, 0.3, 1.15]);
        let gap = at([0.0, 0.0, 1.15]);
        assert!(luma(solid) < 110.0, "solid body is dark: {solid:?}");
        assert!(luma(ghost) > 140.0, "ghost is light: {ghost:?}");
        assert!(
            !close(ghost, bg, 12),
            "ghost differs from background: {ghost:?}"
        );
        assert!(ghost[2] > ghost[0], "ghost is bluish: {ghost:?}");
        assert!(close(gap, bg, 2), "gap is background: {gap:?} vs {bg:?}");
        assert!(
            cam.project([0.0, -0.3, 1.15], w, h).unwrap()[0] < f64::from(w) / 2.0,
            "frontal view puts −y on the left"
        );
        // The solid trunk's width on screen matches its radius (0.11 m) through the projection.
        let c = cam.project([0.0, -0.3, 1.15], w, h).unwrap();
        let edge = cam.project([0.0, -0.3 + 0.11, 1.15], w, h).unwrap();
        let expect = 2.0 * (edge[0] - c[0]).abs();
        let row = c[1] as i64;
        let dark = (0..i64::from(w))
            .filter(|&x| luma(px(&img, w, x, row)) < 160.0)
            .filter(|&x| (x as f64 - c[0]).abs() < expect)
            .count() as f64;
        assert!(
            (dark - expect).abs() <= 3.0,
            "trunk width {dark} px, expected {expect:.1}"
        );
    });
}

#[test]
fn solid_in_front_hides_the_ghost_behind_it() {
    with_offscreen(|o| {
        let (w, h) = (300, 300);
        // Frontal view looks along −x: the solid at x = 0 is in front of the ghost at x = −0.4,
        // both at the same y, so the solid must hide it.
        let input = two_bodies(0.0, -0.4, 0.0);
        let cam = Camera::framed(View::Frontal, &Bounds::of_input(&input), 1.0);
        let img = o.render_rgba(&build_scene(&input), &cam, w, h).unwrap();
        let mut alone = input.clone();
        alone.reference_style = BodyStyle::Hidden;
        let img_alone = o.render_rgba(&build_scene(&alone), &cam, w, h).unwrap();
        let q = cam.project([0.0, 0.0, 1.15], w, h).unwrap();
        let (x, y) = (q[0] as i64, q[1] as i64);
        assert_eq!(
            px(&img, w, x, y),
            px(&img_alone, w, x, y),
            "ghost shows through"
        );
        // With the ghost in front instead, it tints the solid.
        let front = two_bodies(0.0, 0.4, 0.0);
        let img_front = o.render_rgba(&build_scene(&front), &cam, w, h).unwrap();
        assert!(
            luma(px(&img_front, w, x, y)) > luma(px(&img_alone, w, x, y)) + 10.0,
            "a ghost in front lightens the solid"
        );
    });
}

#[test]
fn stick_diagram_draws_links_in_the_stick_colour() {
    with_offscreen(|o| {
        let (w, h) = (320, 400);
        let mut input = two_bodies(0.0, 0.0, 0.0);
        input.actual_style = BodyStyle::Hidden;
        input.reference_style = BodyStyle::Stick;
        let cam = Camera::framed(View::Sagittal, &Bounds::of_input(&input), 0.8);
        let img = o.render_rgba(&build_scene(&input), &cam, w, h).unwrap();
        let c = srgb8(input.palette.reference_stick);
        for z in [0.3, 0.6, 1.0, 1.3] {
            let q = cam.project([0.0, 0.09, z], w, h).unwrap();
            assert!(colour_near(&img, w, h, q, 1, c, 30), "stick at z={z}");
        }
        let off = cam.project([0.3, 0.0, 0.6], w, h).unwrap();
        assert!(
            !colour_near(&img, w, h, off, 2, c, 60),
            "nothing beside the body"
        );
    });
}

#[test]
fn requested_sizes_are_honoured() {
    with_offscreen(|o| {
        let input = zmp_input();
        let scene = build_scene(&input);
        for (w, h) in [(1, 1), (37, 23), (257, 3), (640, 480), (64, 1000)] {
            let cam = Camera::framed(
                View::Top,
                &Bounds::of_input(&input),
                f64::from(w) / f64::from(h),
            );
            let img = o.render_rgba(&scene, &cam, w, h).unwrap();
            assert_eq!(img.len(), (w * h * 4) as usize, "{w}x{h}");
        }
    });
}

#[test]
fn bad_sizes_and_paths_are_errors_not_panics() {
    with_offscreen(|o| {
        let scene = build_scene(&zmp_input());
        let cam = Camera::preset(View::Top);
        let max = o.max_dimension();
        for (w, h) in [(0, 10), (10, 0), (max + 1, 10), (10, max + 1)] {
            match o.render_rgba(&scene, &cam, w, h) {
                Err(Error::Input { what, .. }) => assert_eq!(what, "size"),
                other => panic!("{w}x{h}: expected a size error, got {other:?}"),
            }
        }
        let bad = std::path::Path::new("/nonexistent-halfstep-dir/out.png");
        assert!(matches!(
            o.render_png(&scene, &cam, 10, 10, bad),
            Err(Error::Io { .. })
        ));
        let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"));
        assert!(matches!(
            o.render_png(&scene, &cam, 10, 10, dir),
            Err(Error::Io { .. })
        ));
        // Still usable afterwards.
        assert_eq!(o.render_rgba(&scene, &cam, 8, 8).unwrap().len(), 256);
    });
}

fn full_input() -> SceneInput {
    let mut input = zmp_input();
    input.actual = body_at(0.02, 0.0);
    input.reference = body_at(0.0, 0.0);
    input.actual_style = BodyStyle::Solid;
    input.reference_style = BodyStyle::Ghost;
    input.com_m = Some([0.03, 0.0, 0.9]);
    input
}

#[test]
fn identical_inputs_render_identically() {
    with_offscreen(|o| {
        let input = full_input();
        let scene = build_scene(&input);
        let cam = Camera::framed(View::Perspective, &Bounds::of_input(&input), 4.0 / 3.0);
        let a = o.render_rgba(&scene, &cam, 320, 240).unwrap();
        // Something else in between must leave no trace.
        let _ = o.render_rgba(
            &build_scene(&zmp_input()),
            &Camera::preset(View::Top),
            200,
            100,
        );
        let b = o.render_rgba(&scene, &cam, 320, 240).unwrap();
        assert!(a == b, "two renders of the same input differ");
    });
}

#[test]
fn png_file_matches_the_readback() {
    with_offscreen(|o| {
        let input = full_input();
        let scene = build_scene(&input);
        let cam = Camera::framed(View::Sagittal, &Bounds::of_input(&input), 1.5);
        let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
            .join(format!("halfstep-test-{}.png", std::process::id()));
        o.render_png(&scene, &cam, 300, 200, &path).unwrap();
        let png = image::open(&path).unwrap().to_rgba8();
        let _ = std::fs::remove_file(&path);
        assert_eq!(png.dimensions(), (300, 200));
        assert!(png.into_raw() == o.render_rgba(&scene, &cam, 300, 200).unwrap());
    });
}

#[test]
fn pixel_space_overlay_lines_draw_where_asked() {
    with_offscreen(|o| {
        let mut scene = Scene {
            background: [1.0, 1.0, 1.0, 1.0],
            ..Default::default()
        };
        scene.lines_2d.push(Line2d {
            a_px: [10.0, 20.5],
            b_px: [90.0, 20.5],
            color: [1.0, 0.0, 0.0, 1.0],
            width_px: 3.0,
        });
        let img = o.render_rgba(&scene, &Camera::default(), 100, 50).unwrap();
        assert_eq!(px(&img, 100, 50, 20), [255, 0, 0]);
        assert_eq!(px(&img, 100, 50, 30), [255, 255, 255]);
        assert_eq!(px(&img, 100, 5, 20), [255, 255, 255]);
    });
}

#[test]
#[ignore = "writes sample pictures to $HALFSTEP_SAMPLES_DIR for eyeballing"]
fn write_sample_pictures() {
    let Some(dir) = std::env::var_os("HALFSTEP_SAMPLES_DIR") else {
        return;
    };
    let dir = std::path::PathBuf::from(dir);
    std::fs::create_dir_all(&dir).unwrap();
    with_offscreen(|o| {
        let mut input = full_input();
        input.show_joint_axes = true;
        let b = Bounds::of_input(&input);
        for v in View::ALL {
            let cam = Camera::framed(v, &b, 4.0 / 3.0);
            let path = dir.join(format!("sample-{}.png", v.name()));
            o.render_png(&build_scene(&input), &cam, 800, 600, &path)
                .unwrap();
        }
        input.actual_style = BodyStyle::Stick;
        input.reference_style = BodyStyle::Stick;
        input.actual = body_at(0.05, 0.0);
        let cam = Camera::framed(View::Sagittal, &b, 4.0 / 3.0);
        let path = dir.join("sample-sticks-sagittal.png");
        o.render_png(&build_scene(&input), &cam, 800, 600, &path)
            .unwrap();
    });
}

/// How many pixels of the picture are within `tol` of `c`.
fn count_near(img: &[u8], c: [u8; 3], tol: i32) -> usize {
    img.chunks_exact(4)
        .filter(|p| close([p[0], p[1], p[2]], c, tol))
        .count()
}

#[test]
fn workbench_screenshot_shows_the_previous_run_and_saves_atomically() {
    use halfstep::workbench::App;
    with_offscreen(|o| {
        let mut app = App::paper();
        // A shorter body: the previous (taller) run's sticks stand out above the new one.
        let before = app.scenario.clone();
        app.scenario.body.height_m = (before.body.height_m * 0.8).max(1.2);
        assert!(app.apply_edit(before, false), "{}", app.status);
        assert!(app.ghost.is_some());
        app.set_cursor(app.len() / 2);
        let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
            .join(format!("halfstep-shot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let stick = srgb8(Palette::default().previous_body[2]);
        let (w, h) = (480, 360);
        let mut shot = |app: &App, name: &str| {
            let path = dir.join(name);
            app.screenshot_with(o, w, h, &path).unwrap();
            let img = image::open(&path).unwrap().to_rgba8();
            assert_eq!((img.width(), img.height()), (w, h));
            count_near(img.as_raw(), stick, 12)
        };
        let shown = shot(&app, "ab.png");
        app.ghost_style = BodyStyle::Hidden;
        let hidden = shot(&app, "no-ab.png");
        assert!(
            shown > 200 && hidden < shown / 20,
            "previous-run stick pixels: shown {shown}, hidden {hidden}"
        );
        // No temporary file is left beside the picture.
        let left: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.contains(".tmp"))
            .collect();
        assert!(left.is_empty(), "{left:?}");
        // An unwritable path is an error value, not a panic.
        let file_as_dir = dir.join("ab.png").join("x.png");
        assert!(app.screenshot_with(o, w, h, &file_as_dir).is_err());
        eprintln!("previous-run stick pixels: shown {shown}, hidden {hidden}");
        if std::env::var_os("HALFSTEP_KEEP_SHOTS").is_none() {
            let _ = std::fs::remove_dir_all(&dir);
        }
    });
}

/// The head of the body at configuration `q`: its centre and its highest point, world metres.
fn head_of(model: &halfstep::model::Model, q: &[f64]) -> ([f64; 3], [f64; 3]) {
    use halfstep::model::Shape;
    let mut data = halfstep::dynamics::Data::new(model);
    halfstep::dynamics::forward_kinematics(model, &mut data, q);
    let o = &data.o_m_i[model.head];
    let (c, top) = match model.links[model.head].shape {
        Some(Shape::Capsule { a_m, b_m, radius_m }) => {
            let (a, b) = (o.point(a_m).to_array(), o.point(b_m).to_array());
            let hi = if a[2] > b[2] { a } else { b };
            (
                [0, 1, 2].map(|k| 0.5 * (a[k] + b[k])),
                [hi[0], hi[1], hi[2] + radius_m],
            )
        }
        Some(Shape::Box {
            center_m, half_m, ..
        }) => {
            let c = o.point(center_m).to_array();
            (
                c,
                [
                    c[0],
                    c[1],
                    c[2] + half_m.to_array().iter().fold(0.0, |a, &b| a + b * b).sqrt(),
                ],
            )
        }
        None => panic!("the head has a shape"),
    };
    (c, top)
}

/// The workbench's default 3D framing (the paper scenario, the 3D view's shape at 1280×800 and
/// a wide screenshot's) shows the whole head of the actual and the reference body at t = 0 and
/// at the end of the half-step: its top projects inside the picture with a margin, and the
/// pixel at its centre is the body, not the background.
#[test]
fn the_head_is_inside_the_default_3d_frame_at_the_start_and_the_end() {
    use halfstep::workbench::App;
    with_offscreen(|o| {
        let mut app = App::paper();
        let n = app.len();
        let run = app.run.clone().expect("a run");
        for (w, h) in [(475u32, 598u32), (640, 360)] {
            let cam = app.shot_camera(w, h);
            for i in [0, n - 1] {
                app.set_cursor(i);
                let mut input = SceneInput::default();
                let mut data = halfstep::dynamics::Data::new(&run.model);
                assert!(app.scene_input_into(&mut data, &mut input));
                let scene = build_scene(&input);
                let img = o.render_rgba(&scene, &cam, w, h).unwrap();
                let bg = srgb8(scene.background);
                if let Some(dir) = std::env::var_os("HALFSTEP_SAMPLES_DIR") {
                    // For eyeballing: the default frame at this size and sample.
                    let png = halfstep::render::offscreen::encode_png(w, h, &img).unwrap();
                    let name = format!("default-frame-{w}x{h}-sample{i}.png");
                    std::fs::write(std::path::Path::new(&dir).join(name), png).unwrap();
                }
                for (body, q) in [
                    ("actual", run.rec.row(&run.rec.q, i)),
                    ("reference", run.rec.row(&run.rec.q_ref, i)),
                ] {
                    let (c, top) = head_of(&run.model, q);
                    let margin = 0.02 * f64::from(h);
                    for (what, p) in [("centre", c), ("top", top)] {
                        let s = cam.project(p, w, h).expect("in front of the eye");
                        assert!(
                            s[0] > margin
                                && s[1] > margin
                                && s[0] < f64::from(w) - margin
                                && s[1] < f64::from(h) - margin,
                            "{w}x{h}, sample {i}: the {body} head's {what} at {s:?}"
                        );
                    }
                    let s = cam.project(c, w, h).unwrap();
                    let at = px(&img, w, s[0] as i64, s[1] as i64);
                    assert!(
                        !close(at, bg, 6),
                        "{w}x{h}, sample {i}: the {body} head's centre is background {at:?}"
                    );
                }
            }
        }
    });
}
