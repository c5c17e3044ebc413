//! Renderer speed: the CPU time to build the scene of one sample (target < 0.2 ms) and one
//! offscreen 1920×1080 frame with 4× MSAA including readback (target < 150 ms on lavapipe).
//! With no graphics adapter the frame benchmark is skipped with a message.

use criterion::{Criterion, criterion_group, criterion_main};
use halfstep::render::offscreen::Offscreen;
use halfstep::scene::{
    BodyPose, BodyStyle, Bounds, Camera, IDENTITY, JointAxis, Scene, SceneInput, Solid, View, Xy,
    build_scene_into,
};
use std::hint::black_box;
use std::time::Duration;

/// A body of the paper's size: 2 × 7 leg links, trunk, head, 2 × 6 arm links, 2 box feet, and
/// 54 joints, as forward kinematics would give it.
fn body(dx: f64) -> BodyPose {
    let mut solids = Vec::new();
    let mut joints = Vec::new();
    for side in [-1.0, 1.0] {
        let y = 0.09 * side;
        for k in 0..7 {
            let z0 = 0.08 + 0.11 * f64::from(k);
            solids.push(Solid::Capsule {
                a_m: [dx, y, z0],
                b_m: [dx + 0.005, y, z0 + 0.11],
                radius_m: 0.05,
            });
        }
        for k in 0..6 {
            let z0 = 1.35 - 0.09 * f64::from(k);
            solids.push(Solid::Capsule {
                a_m: [dx, 0.2 * side, z0],
                b_m: [dx + 0.01, 0.21 * side, z0 - 0.09],
                radius_m: 0.035,
            });
        }
        solids.push(Solid::Box {
            center_m: [dx + 0.04, y, 0.025],
            rotation: IDENTITY,
            half_extents_m: [0.11, 0.05, 0.025],
        });
    }
    solids.push(Solid::Capsule {
        a_m: [dx, 0.0, 0.9],
        b_m: [dx, 0.0, 1.4],
        radius_m: 0.12,
    });
    solids.push(Solid::Capsule {
        a_m: [dx, 0.0, 1.5],
        b_m: [dx, 0.0, 1.6],
        radius_m: 0.09,
    });
    let mut axes = Vec::new();
    for j in 0..54 {
        let p = [dx, 0.0, 0.03 * f64::from(j)];
        joints.push(p);
        axes.push(JointAxis {
            origin_m: p,
            axis: [0.0, 1.0, 0.0],
        });
    }
    BodyPose {
        solids,
        joints_m: joints,
        joint_axes: axes,
        frames: Vec::new(),
    }
}

fn input() -> SceneInput {
    // A 1 s half-step recorded at 1 kHz: 1000 points per trace.
    let n = 1000;
    let zmp_ref: Vec<Xy> = (0..n)
        .map(|i| {
            let t = f64::from(i) / f64::from(n - 1);
            [-0.05 + 0.2 * t, -0.09 + 0.18 * t]
        })
        .collect();
    let zmp_act = zmp_ref
        .iter()
        .enumerate()
        .map(|(i, p)| [p[0] + 0.004 * (i as f64 * 0.05).sin(), p[1] + 0.003])
        .collect();
    let sole = |cy: f64| {
        vec![
            [-0.07, cy - 0.05],
            [0.15, cy - 0.05],
            [0.15, cy + 0.05],
            [-0.07, cy + 0.05],
        ]
    };
    SceneInput {
        actual: body(0.01),
        reference: body(0.0),
        actual_style: BodyStyle::Solid,
        reference_style: BodyStyle::Ghost,
        soles: vec![sole(-0.09), sole(0.09)],
        support_polygon: vec![[-0.07, -0.14], [0.15, -0.14], [0.15, 0.14], [-0.07, 0.14]],
        zmp_ref_trace: zmp_ref,
        zmp_actual_trace: zmp_act,
        com_m: Some([0.03, 0.0, 0.9]),
        ..Default::default()
    }
}

fn bench(c: &mut Criterion) {
    let inp = input();
    let mut scene = Scene::default();
    c.bench_function("scene_build_one_sample", |b| {
        b.iter(|| build_scene_into(black_box(&inp), &mut scene))
    });
    let mut off = match Offscreen::new() {
        Ok(o) => o,
        Err(e) => {
            eprintln!("skipped: offscreen frame benchmark: {e}");
            return;
        }
    };
    eprintln!("adapter: {:?}", off.adapter());
    let cam = Camera::framed(View::Perspective, &Bounds::of_input(&inp), 16.0 / 9.0);
    let mut g = c.benchmark_group("offscreen");
    g.sample_size(10).measurement_time(Duration::from_secs(8));
    g.bench_function("frame_1920x1080_msaa4_with_readback", |b| {
        b.iter(|| {
            off.render_rgba(black_box(&scene), &cam, 1920, 1080)
                .unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
