//! The double-support phase of a walk (issue 19, `walk.double_support`): both soles held after
//! each heel strike, the trailing toes welded (closed-chain dynamics), the ZMP that of both
//! soles' summed reaction.

use halfstep::dynamics::{Data, forward_kinematics};
use halfstep::gait;
use halfstep::scenario::Scenario;
use halfstep::sim::{Controller, Simulation};
use std::path::Path;
use std::sync::Arc;

fn walk(steps: usize, duration_s: f64, check_soles: bool) -> Scenario {
    let mut sc = Scenario::load(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/walk-pid.toml"
    )))
    .unwrap();
    for v in sc.perturbation.offsets_deg.values_mut() {
        *v = 0.0;
    }
    sc.timing.steps = steps;
    sc.walk.double_support.duration_s = duration_s;
    sc.walk.double_support.check_soles = check_soles;
    sc
}

fn run(sc: &Scenario) -> Simulation {
    let model = sc.build_model().unwrap();
    let r = Arc::new(gait::reference(sc, &model).unwrap());
    let mut sim = Simulation::with_reference(sc, model, r, Controller::Pid).unwrap();
    sim.run().unwrap();
    sim
}

/// With the weld bilateral (the soles not checked), the unperturbed walk's second step begins
/// with 0.1 s of double support that runs to its end: the simulated ZMP follows the phase's
/// reference (to 15 mm in the first 10 ms, 4 mm after), the trailing toes stay where they were welded (to
/// 0.1 mm) and the CoM moves on continuously.
#[test]
fn a_bilateral_double_support_tracks_its_reference() {
    let sc = walk(2, 0.1, false);
    let sim = run(&sc);
    let rec = &sim.recording;
    let s2 = &rec.steps[1];
    assert_eq!(
        s2.double_support_s,
        Some(0.1),
        "{:?}",
        s2.double_support_note
    );
    assert_eq!(
        s2.double_support_note.as_deref(),
        Some("held to its planned end")
    );
    let start = s2.start_sample;
    let model = sim.model();
    let toes = model.swing_foot[1];
    let mut d = Data::new(model);
    let nv = rec.nv;
    let toes_at = |d: &mut Data, i: usize| {
        forward_kinematics(model, d, &rec.q[i * nv..(i + 1) * nv]);
        d.o_m_i[toes].p
    };
    let p0 = toes_at(&mut d, start);
    let (mut first, mut after): (f64, f64) = (0.0, 0.0);
    for i in start..start + 100 {
        let (z, zr) = (rec.zmp[i], rec.zmp_ref[i]);
        let e = (z[0] - zr[0]).hypot(z[1] - zr[1]);
        if i < start + 10 {
            first = first.max(e);
        } else {
            after = after.max(e);
        }
        let p = toes_at(&mut d, i);
        assert!(
            (p - p0).norm() < 1e-4,
            "sample {i}: toes moved {:?}",
            p - p0
        );
        if i > start {
            let (c, cp) = (rec.com[i], rec.com[i - 1]);
            assert!((c - cp).norm() < 2e-3, "sample {i}: the CoM jumped");
        }
    }
    // Measured (2026-12-23): 10.7 mm at the third sample, then under 4 mm and 1.1 mm at the end:
    // the joint PD takes up the post-impact state's velocity mismatch with the reference (the
    // trailing knee 0.2 rad/s) in the first milliseconds.
    assert!(
        first < 15e-3,
        "ZMP off its reference by {first} m in the first 10 ms"
    );
    assert!(
        after < 4e-3,
        "ZMP off its reference by {after} m after 10 ms"
    );
}

/// With the soles checked (the default), the phase ends within its first samples on this gait
/// and says why: at its heel strike the ZMP lies near the trailing toes with the landing sole
/// barely loaded, and a small load's centre of pressure reaches a sole's edge at once (the
/// finding of issue 19's double support; the guide's findings page).
#[test]
fn the_checked_soles_end_the_phase_early_on_this_gait_and_say_why() {
    let sc = walk(2, 0.1, true);
    let sim = run(&sc);
    let s2 = &sim.recording.steps[1];
    let held = s2.double_support_s.expect("a double support began");
    assert!(held < 0.01, "held {held} s");
    let why = s2.double_support_note.as_deref().unwrap();
    assert!(
        why.contains("centre of pressure") || why.contains("unloaded"),
        "{why}"
    );
}
