//! Walking on (issue 19): several half-steps with a support exchange at each heel strike,
//! falls that name their step, the fifth controller, and the walk's bad inputs.

mod common;
use halfstep::scenario::Scenario;
use halfstep::sim::{Controller, Simulation};
use halfstep::sweep::ParamValue;
use halfstep::{experiment, gait};
use std::path::Path;
use std::sync::Arc;

fn walk() -> Scenario {
    Scenario::load(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/walk-pid.toml"
    )))
    .unwrap()
}

fn unperturbed(mut sc: Scenario) -> Scenario {
    for v in sc.perturbation.offsets_deg.values_mut() {
        *v = 0.0;
    }
    sc
}

fn run(sc: &Scenario, c: Controller) -> Simulation {
    let model = sc.build_model().unwrap();
    let r = Arc::new(gait::reference(sc, &model).unwrap());
    let mut sim = Simulation::with_reference(sc, model, r, c).unwrap();
    sim.run().unwrap();
    sim
}

/// The unperturbed walk changes support at least once; across each exchange the body is
/// where it was (the CoM in the world moves by less than 2 mm in the sample of the exchange)
/// and every other step frame is a mirror image.
#[test]
fn the_support_changes_and_the_world_stays_continuous() {
    let sc = unperturbed(walk());
    let sim = run(&sc, Controller::Pid);
    let rec = &sim.recording;
    assert!(rec.steps.len() >= 2, "{}", sim.outcome());
    assert!(rec.steps_completed() >= 1);
    for (k, s) in rec.steps.iter().enumerate() {
        assert_eq!(s.frame.mirrors(), k % 2 == 1, "step {}", k + 1);
        if k == 0 {
            continue;
        }
        let i = s.start_sample;
        let prev = &rec.steps[k - 1].frame;
        let a = prev.point(rec.com[i - 1]);
        let b = s.frame.point(rec.com[i]);
        assert!(
            (a - b).norm() < 2e-3,
            "step {}: CoM jumps {:.2} mm",
            k + 1,
            (a - b).norm() * 1e3
        );
        assert_eq!(rec.step_of[i] as usize, k);
        // A re-planned (or blended) reference starts where the body is (legs, arms, upper trunk).
        if !s
            .reference_note
            .as_deref()
            .is_some_and(|n| n.starts_with("nominal ("))
        {
            let q = &rec.q[i * 54..(i + 1) * 54];
            let qr = &rec.q_ref[i * 54..(i + 1) * 54];
            for j in (6..54).filter(|&j| j != 27 && j != 29) {
                assert!(
                    (q[j] - qr[j]).abs() < 1e-9,
                    "step {} joint {}",
                    k + 1,
                    j + 1
                );
            }
        }
        // The landing impact: the ground pushes up, within the friction cone.
        let imp = rec.steps[k - 1].impact.as_ref().unwrap();
        assert!(imp.normal_impulse_ns > 0.0 && imp.friction_ratio <= sc.walk.friction);
        assert!(imp.energy_lost_j >= 0.0);
    }
}

/// A walk that falls stops there, keeps its recording up to the fall, and says on which step.
#[test]
fn a_fall_names_its_step_and_keeps_the_recording() {
    let sc = walk();
    for c in Controller::ALL5 {
        let model = sc.build_model().unwrap();
        let r = experiment::reference(&sc, &model).unwrap();
        let (sim, m) = experiment::run_one(&sc, &model, r, c).unwrap();
        let w = m.walk.as_ref().expect("walk metrics");
        assert_eq!(w.steps_completed, sim.recording.steps_completed());
        assert_eq!(w.touchdown_s.len(), w.steps_completed);
        assert_eq!(w.foothold_m.len(), w.steps_completed);
        if w.fell {
            let (t, k) = (w.fall_s.unwrap(), w.fall_step.unwrap());
            assert!(m.outcome.contains(&format!("(step {k})")), "{}", m.outcome);
            assert!(m.outcome.contains("fell at t = "), "{}", m.outcome);
            let last = *sim.recording.t.last().unwrap();
            assert!(
                last <= t + 1e-9 && last > t - 0.01,
                "recording ends at {last}, fall at {t}"
            );
            assert!(!m.balance_kept);
            assert!(w.recovered_at_step.is_none());
        } else {
            assert_eq!(w.steps_completed, sc.timing.steps, "{}", m.outcome);
        }
    }
}

/// The same scenario gives the same walk, bit for bit.
#[test]
fn a_walk_is_reproducible() {
    let sc = walk();
    let a = run(&sc, Controller::CaptureStep);
    let b = run(&sc, Controller::CaptureStep);
    assert_eq!(a.recording.q, b.recording.q);
    assert_eq!(a.recording.steps, b.recording.steps);
}

/// One half-step (the default) has no walk metrics: the paper's results are unchanged (the
/// golden file pins them).
#[test]
fn one_half_step_has_no_walk_metrics() {
    let sc = Scenario::paper();
    let model = sc.build_model().unwrap();
    let r = experiment::reference(&sc, &model).unwrap();
    let (_, m) = experiment::run_one(&sc, &model, r, Controller::Pid).unwrap();
    assert!(m.walk.is_none());
    let v = experiment::metrics_json(&m);
    assert!(v.get("steps_completed").is_none());
}

/// Bad walk input: one error naming the field.
#[test]
fn bad_walk_input_names_the_field() {
    let sc = walk();
    for (path, value, want) in [
        ("timing.steps", ParamValue::Int(0), "timing.steps"),
        ("timing.steps", ParamValue::Int(1001), "timing.steps"),
        (
            "walk.capture_step.k_xi",
            ParamValue::Float(0.5),
            "k_xi must be > 1",
        ),
        (
            "walk.capture_step.offset_b_m.1",
            ParamValue::Float(0.2),
            "outside the sole",
        ),
        (
            "walk.capture_step.max_width_m",
            ParamValue::Float(-0.1),
            "walk.capture_step.max_width_m",
        ),
        (
            "walk.capture_step.zmp_margin_m",
            ParamValue::Float(-0.01),
            "walk.capture_step.zmp_margin_m",
        ),
        (
            "walk.capture_step.swing_max_v",
            ParamValue::Float(-1.0),
            "walk.capture_step.swing_max_v",
        ),
        ("walk.friction", ParamValue::Float(-1.0), "walk.friction"),
        (
            "walk.double_support.duration_s",
            ParamValue::Float(2.0),
            "walk.double_support.duration_s",
        ),
        (
            "walk.double_support.duration_s",
            ParamValue::Float(0.005),
            "shorter than the phase can be sampled",
        ),
        (
            "walk.double_support.trunk_fraction",
            ParamValue::Float(1.5),
            "walk.double_support.trunk_fraction",
        ),
        (
            "walk.double_support.kp_v_per_rad",
            ParamValue::Float(-1.0),
            "walk.double_support.kp_v_per_rad",
        ),
    ] {
        let e = sc.with_values(&[(path, &value)]).unwrap_err().to_string();
        assert!(e.contains(want), "{path}: {e}");
    }
    // And in a file: the line and the field.
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/walk-pid.toml"
    ))
    .unwrap()
    .replace("steps = 4", "steps = 0");
    let e = Scenario::from_toml(&text, "bad.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("bad.toml") && e.contains("timing.steps"), "{e}");
}

/// The chain impact → re-rooting → re-planned step is exact enough that the unperturbed walk's
/// second landing is where the plan puts it (< 2 mm) with ξ on its reference (< 2 mm).
#[test]
fn the_unperturbed_second_step_lands_on_plan() {
    let sc = unperturbed(walk());
    let sim = run(&sc, Controller::Pid);
    let rec = &sim.recording;
    assert!(rec.steps_completed() >= 2, "{}", sim.outcome());
    for s in &rec.steps[..2] {
        let f = s.foothold_m.unwrap();
        let shift = (f[0] - s.nominal_foothold_m[0]).hypot(f[1] - s.nominal_foothold_m[1]);
        assert!(shift < 2e-3, "landing {:.1} mm off the plan", shift * 1e3);
        let e = s.capture_point_error_at_touchdown_mm.unwrap();
        assert!(e < 2.0, "ξ {e:.1} mm off at touch-down");
    }
}

/// capture_step's step adjustment steps outward of ξ: pushed outward (pattern − − + + at 5°) it
/// lands more than 0.2 m outward of the plan, and ξ relative to that landing is closer to its
/// reference than with the PID controller, which keeps the planned foothold.
#[test]
fn capture_step_steps_outward_of_the_capture_point() {
    let mut sc = walk();
    for (k, s) in [("9", -5.0), ("15", -5.0), ("16", 5.0), ("22", 5.0)] {
        sc.perturbation.offsets_deg.insert(k.to_string(), s);
    }
    let cs = run(&sc, Controller::CaptureStep);
    let pid = run(&sc, Controller::Pid);
    let (a, b) = (&cs.recording.steps[0], &pid.recording.steps[0]);
    let (fa, fb) = (a.foothold_m.unwrap(), b.foothold_m.unwrap());
    assert!(
        fa[1] - a.nominal_foothold_m[1] > 0.2,
        "capture_step landed at y = {:.3}",
        fa[1]
    );
    assert!(
        (fb[1] - b.nominal_foothold_m[1]).abs() < 0.05,
        "pid landed at y = {:.3}",
        fb[1]
    );
    let (ea, eb) = (
        a.capture_point_error_at_touchdown_mm.unwrap(),
        b.capture_point_error_at_touchdown_mm.unwrap(),
    );
    assert!(
        ea < eb / 2.0,
        "ξ error at the first landing: capture_step {ea:.0} mm, pid {eb:.0} mm"
    );
}

/// The one-step capture landing of the paper's pattern at 5° lies on the far side of the support
/// foot, beyond the cross-over limit: no single step can catch it.
#[test]
fn the_paper_pattern_needs_a_cross_over_step() {
    let sc = walk();
    let model = sc.build_model().unwrap();
    let r = experiment::reference(&sc, &model).unwrap();
    let (_, m) = experiment::run_one(&sc, &model, r, Controller::Pid).unwrap();
    let w = m.walk.unwrap();
    let u = w.capture_landing_m[0].unwrap();
    let beyond = w.capture_landing_beyond_reach_mm[0].unwrap();
    assert!(u[1] < 0.0, "needed landing y = {:.3} m", u[1]);
    assert!(beyond > 100.0, "{beyond:.0} mm beyond the reach limits");
}

/// Unperturbed, the paper's controllers walk on: the impact of each heel strike takes speed
/// out of the gait, and each later step's trunk, started where it is, is steered back to the
/// periodic gait's end state by a shift of its ZMP path (`gait::ZmpShift`), all the way.
#[test]
fn the_unperturbed_walk_goes_on() {
    let mut sc = unperturbed(walk());
    sc.timing.steps = 4;
    let sim = run(&sc, Controller::Pid);
    let rec = &sim.recording;
    assert!(rec.fall.is_none(), "{}", sim.outcome());
    assert_eq!(rec.steps_completed(), 4, "{}", sim.outcome());
    assert_eq!(rec.steps[0].trunk_steer_mm, None);
    for s in &rec.steps[1..] {
        let mm = s.trunk_steer_mm.expect("steered");
        assert!(mm > 1.0 && mm < 100.0, "{mm} mm");
        assert_eq!(s.trunk_steer_fraction, Some(1.0));
    }
}

/// A later step's trunk starts at its actual state and ends at the requested end state; the
/// ZMP reference it follows starts and ends on the nominal path.
#[test]
fn a_steered_trunk_ends_where_it_was_sent() {
    let sc = walk();
    let model = sc.build_model().unwrap();
    let r0 = gait::reference(&sc, &model).unwrap();
    let (n, c) = (r0.len - 1, sc.gait.compensating.map(|k| k - 1));
    let row = |x: &[f64], i: usize| x[i * 54..(i + 1) * 54].to_vec();
    let (q0, mut v0) = (row(&r0.q, 0), row(&r0.v, 0));
    v0[c[0]] += 0.05;
    v0[c[1]] -= 0.05;
    let (qe, ve) = (row(&r0.q, n), row(&r0.v, n));
    let end = [qe[c[0]], qe[c[1]], ve[c[0]], ve[c[1]]];
    let steer = |warm| {
        Some(gait::Steer {
            end,
            warm,
            by: gait::SteerBy::ZmpPath,
        })
    };
    let r =
        gait::reference_from_state(&sc, &model, &q0, &v0, sc.walk.blend_s, steer(None)).unwrap();
    assert!(r.zmp_shift.duration_s > 0.0 && r.zmp_shift.fraction == 1.0);
    let (q, v) = (row(&r.q, n), row(&r.v, n));
    let got = [q[c[0]], q[c[1]], v[c[0]], v[c[1]]];
    for k in 0..4 {
        assert!(
            (got[k] - end[k]).abs() < 1e-6,
            "{k}: {} vs {}",
            got[k],
            end[k]
        );
    }
    assert!((v[c[0]] - v0[c[0]]).abs() > 0.0);
    for i in [0, n] {
        let (a, b) = (r.zmp_ref[i], r0.zmp_ref[i]);
        assert!((a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12);
    }
    assert!(r.zmp_shift.max_abs_m() > 1e-4);
    // Warm-started from that solve (as the next step is), another state's solve reaches the same
    // end state and the same shift as a cold one, to the solver's tolerance.
    v0[c[1]] += 0.01;
    let warm = r.steer_warm.expect("a steered solve leaves its warm start");
    let cold = gait::reference_from_state(&sc, &model, &q0, &v0, sc.walk.blend_s, steer(None));
    let hot = gait::reference_from_state(&sc, &model, &q0, &v0, sc.walk.blend_s, steer(Some(warm)));
    let (cold, hot) = (cold.unwrap(), hot.unwrap());
    for i in 0..=n {
        let (a, b) = (cold.zmp_ref[i], hot.zmp_ref[i]);
        assert!(
            (a[0] - b[0]).abs() < 1e-7 && (a[1] - b[1]).abs() < 1e-7,
            "sample {i}"
        );
    }
    let q = row(&hot.q, n);
    assert!((q[c[0]] - end[0]).abs() < 1e-6 && (q[c[1]] - end[1]).abs() < 1e-6);
    assert_ne!(
        hot.zmp_shift, r.zmp_shift,
        "the warm start is not the answer"
    );
}

/// Issue 19's target on the outward patterns: pushed toward the swing side (− + − + at 3°),
/// `capture_step` lands its first step outward, catches ξ at the second landing (< 20 mm,
/// `recovered_at_step` ≤ 2) and completes the 4-step walk; with its re-plan's ZMP offset off
/// (`walk.capture_step.zmp_offset = false`) it does not recover (the ablation of that part).
#[test]
fn capture_step_recovers_within_two_steps_when_pushed_outward() {
    let mut sc = walk();
    for (k, s) in [("9", -3.0), ("15", 3.0), ("16", -3.0), ("22", 3.0)] {
        sc.perturbation.offsets_deg.insert(k.to_string(), s);
    }
    let model = sc.build_model().unwrap();
    let r = experiment::reference(&sc, &model).unwrap();
    let (_, m) = experiment::run_one(&sc, &model, r, Controller::CaptureStep).unwrap();
    let w = m.walk.unwrap();
    assert_eq!(w.steps_completed, 4, "{}", m.outcome);
    assert!(!w.fell, "{}", m.outcome);
    let at = w.recovered_at_step.expect("recovered");
    assert!(at <= 2, "recovered at step {at}");
    // Every later step's re-plan used a ZMP offset; the first step's reference is the nominal.
    assert!(w.zmp_offset_mm[0].is_none());
    assert!(w.zmp_offset_mm[1..].iter().all(|o| o.is_some()));
    let off = sc
        .with_values(&[("walk.capture_step.zmp_offset", &ParamValue::Bool(false))])
        .unwrap();
    let model = off.build_model().unwrap();
    let r = experiment::reference(&off, &model).unwrap();
    let (_, m) = experiment::run_one(&off, &model, r, Controller::CaptureStep).unwrap();
    let w = m.walk.unwrap();
    assert!(
        w.recovered_at_step.is_none_or(|s| s > 2),
        "without the offset: {} (recovered at {:?})",
        m.outcome,
        w.recovered_at_step
    );
}
