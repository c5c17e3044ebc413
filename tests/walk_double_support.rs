//! The double-support phase of a walk (issue 19, `walk.double_support`): both soles held after
//! each heel strike, the trailing foot welded (closed-chain dynamics), the ZMP that of both
//! soles' summed reaction, each sole's share checked.

use halfstep::dynamics::{Data, forward_kinematics};
use halfstep::gait;
use halfstep::scenario::Scenario;
use halfstep::sim::{Controller, Simulation};
use std::path::Path;
use std::sync::Arc;

fn scenario(file: &str, steps: usize, perturbed_deg: f64) -> Scenario {
    let mut sc = Scenario::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(file)).unwrap();
    // The walk findings' pattern − + − + (outward) at `perturbed_deg`.
    for (j, sign) in [("9", -1.0), ("15", 1.0), ("16", -1.0), ("22", 1.0)] {
        sc.perturbation
            .offsets_deg
            .insert(j.into(), sign * perturbed_deg);
    }
    sc.timing.steps = steps;
    sc
}

fn run(sc: &Scenario, c: Controller) -> Simulation {
    let model = sc.build_model().unwrap();
    let r = Arc::new(gait::reference(sc, &model).unwrap());
    let mut sim = Simulation::with_reference(sc, model, r, c).unwrap();
    sim.run().unwrap();
    sim
}

/// On the gait designed for it (`scenarios/walk-ds-pid.toml`), the unperturbed `capture_step`
/// walk goes 8 of 8 half-steps with every double support held to its planned end (0.1 s, the
/// soles checked), its trunk's lean steady (within 10° of the vertical at every heel strike),
/// and in the second step's phase the simulated ZMP on the reference's (within 2 mm), the
/// trailing foot where it was welded (0.1 mm), the CoM continuous.
#[test]
fn the_designed_gait_walks_on_with_every_double_support_held() {
    let sc = scenario("scenarios/walk-ds-pid.toml", 8, 0.0);
    let sim = run(&sc, Controller::CaptureStep);
    let rec = &sim.recording;
    assert!(rec.fall.is_none(), "{:?}", rec.fall);
    assert_eq!(
        rec.steps.iter().filter(|s| s.touchdown_s.is_some()).count(),
        8
    );
    for (k, s) in rec.steps.iter().enumerate().skip(1) {
        assert_eq!(
            s.double_support_s,
            Some(0.1),
            "step {}: {:?}",
            k + 1,
            s.double_support_note
        );
        assert_eq!(
            s.double_support_note.as_deref(),
            Some("held to its planned end")
        );
        let lean = s.trunk_lean_at_touchdown_deg.unwrap();
        assert!(lean[0].abs() < 10.0, "step {}: lean {lean:?}", k + 1);
    }
    let start = rec.steps[1].start_sample;
    let model = sim.model();
    let foot = model.swing_foot[0];
    let mut d = Data::new(model);
    let nv = rec.nv;
    let foot_at = |d: &mut Data, i: usize| {
        forward_kinematics(model, d, &rec.q[i * nv..(i + 1) * nv]);
        d.o_m_i[foot].p
    };
    let p0 = foot_at(&mut d, start);
    let mut worst: f64 = 0.0;
    for i in start..start + 100 {
        let (z, zr) = (rec.zmp[i], rec.zmp_ref[i]);
        worst = worst.max((z[0] - zr[0]).hypot(z[1] - zr[1]));
        let p = foot_at(&mut d, i);
        assert!(
            (p - p0).norm() < 1e-4,
            "sample {i}: the foot moved {:?}",
            p - p0
        );
        if i > start {
            assert!(
                (rec.com[i] - rec.com[i - 1]).norm() < 2e-3,
                "sample {i}: the CoM jumped"
            );
        }
    }
    assert!(worst < 2e-3, "ZMP off its reference by {worst} m");
}

/// On the walk scenario's gait (made for an instantaneous exchange, 0.30 m steps) there is no
/// double support to have: the pelvis moving on puts the flat trailing foot out of the leg's
/// reach within the phase, and the note says when; rolling over the toes instead, the phase ends
/// before its planned end (measured: at 91 ms, the landing sole's centre of pressure at its
/// edge) and the walk falls in its second step.
#[test]
fn the_walk_scenarios_gait_has_no_room_for_one() {
    let mut sc = scenario("scenarios/walk-pid.toml", 3, 0.0);
    sc.walk.double_support.duration_s = 0.1;
    let sim = run(&sc, Controller::Pid);
    let note = sim.recording.steps[1].double_support_note.clone().unwrap();
    assert!(
        note.starts_with("no double support: at t = 0.0")
            && note.contains("cannot carry the pelvis"),
        "{note}"
    );
    sc.walk.double_support.roll_over_toes = true;
    let sim = run(&sc, Controller::CaptureStep);
    let s2 = &sim.recording.steps[1];
    assert!(
        s2.double_support_s.unwrap() < 0.1,
        "{:?}",
        s2.double_support_s
    );
    let why = s2.double_support_note.as_deref().unwrap();
    assert!(
        why.contains("centre of pressure") || why.contains("unloaded"),
        "{why}"
    );
    assert_eq!(sim.recording.fall.as_ref().map(|f| f.step), Some(2));
}

/// Perturbed (3°, the outward pattern − + − +), the designed gait's phases end early — a sole's
/// centre of pressure reaches its edge or the trailing sole unloads — and `capture_step` falls
/// within 8 half-steps: the phase's reference does not adapt to the perturbed state (the finding
/// of issue 19; the guide's findings page).
#[test]
fn perturbed_the_double_supports_end_early_and_the_walk_falls() {
    let sc = scenario("scenarios/walk-ds-pid.toml", 8, 3.0);
    let sim = run(&sc, Controller::CaptureStep);
    let rec = &sim.recording;
    assert!(rec.fall.is_some());
    let early = rec.steps.iter().skip(1).any(|s| {
        s.double_support_note
            .as_deref()
            .is_some_and(|n| n.contains("centre of pressure") || n.contains("unloaded"))
    });
    assert!(
        early,
        "{:?}",
        rec.steps
            .iter()
            .map(|s| &s.double_support_note)
            .collect::<Vec<_>>()
    );
}
