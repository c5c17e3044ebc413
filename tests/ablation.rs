//! Issue 11: the ablation of Eq. 1, the sensed ZMP, ringing, the capture point and the
//! small-disturbance boundary on the shipped scenarios. Each assertion is a result the README
//! reports; they fail if a change to the model or the tuning moves the result.

mod common;
use common::scenario;
use halfstep::boundary::{self, PATTERNS};
use halfstep::capture;
use halfstep::dynamics::{self, Data};
use halfstep::gait::{self, Reference};
use halfstep::metrics::{self, Metrics};
use halfstep::model::Model;
use halfstep::scenario::Scenario;
use halfstep::sim::{Controller, Recording, Simulation};
use std::sync::Arc;

struct Setup {
    sc: Scenario,
    model: Model,
    reference: Arc<Reference>,
}

fn setup(sc: Scenario) -> Setup {
    let model = sc.build_model().unwrap();
    let reference = Arc::new(gait::reference(&sc, &model).unwrap());
    Setup {
        sc,
        model,
        reference,
    }
}

fn run(s: &Setup, c: Controller) -> (Recording, Metrics) {
    let mut sim =
        Simulation::with_reference(&s.sc, s.model.clone(), Arc::clone(&s.reference), c).unwrap();
    sim.run().unwrap();
    let p = s.sc.perturbation.joint_indices(&s.model);
    let m = metrics::metrics(&s.model, &sim.recording, s.sc.control.zone_mm, &p);
    (std::mem::take(&mut sim.recording), m)
}

fn all(s: &Setup) -> [Metrics; 4] {
    Controller::ALL.map(|c| run(s, c).1)
}

#[test]
fn each_term_of_eq1_does_its_job_on_the_paper_scenario() {
    let s = setup(scenario("paper-pid.toml"));
    let [baseline, zmp_only, pid, fuzzy] = all(&s);
    assert_eq!(baseline.effort, 0.0);
    // (b) Δu_ZMP keeps the ZMP closer to its reference than doing nothing.
    assert!(
        zmp_only.zmp_dev_rms_mm < baseline.zmp_dev_rms_mm
            && zmp_only.zmp_dev_max_mm < baseline.zmp_dev_max_mm,
        "zmp_only {zmp_only:?} baseline {baseline:?}"
    );
    // (c) the local regulators end closer to the reference posture than Δu_ZMP alone.
    for m in [&pid, &fuzzy] {
        assert!(
            m.final_joint_error_deg < zmp_only.final_joint_error_deg
                && m.perturbed_error_final_deg < zmp_only.perturbed_error_final_deg,
            "{m:?} vs zmp_only {zmp_only:?}"
        );
    }
    // (d) no ringing at the sampling rate in any regulated run.
    for (name, m) in [("zmp_only", &zmp_only), ("pid", &pid), ("fuzzy", &fuzzy)] {
        assert!(m.balance_kept, "{name}: {}", m.outcome);
        assert!(
            m.zmp_ringing_mm < 0.1 && m.zmp_step_lag1 > 0.0,
            "{name}: ringing {} mm, lag-1 {}",
            m.zmp_ringing_mm,
            m.zmp_step_lag1
        );
    }
    // The baseline's ZMP moves smoothly: the ringing metric does not count the ZMP's own motion.
    assert!(baseline.zmp_ringing_mm < 0.01 && baseline.zmp_step_lag1 > 0.9);
}

#[test]
fn regulated_runs_keep_balance_wherever_the_baseline_does() {
    // (a) on all four lateral/medial sign patterns at 3 and 5 deg.
    let base = scenario("paper-pid.toml");
    let s0 = setup(base.clone());
    for signs in PATTERNS {
        for amp in [3.0, 5.0] {
            let s = Setup {
                sc: boundary::perturbed(&base, signs, amp),
                model: s0.model.clone(),
                reference: Arc::clone(&s0.reference),
            };
            let [b, z, p, f] = all(&s);
            if b.balance_kept {
                for (name, m) in [("zmp_only", z), ("pid", p), ("fuzzy", f)] {
                    assert!(m.balance_kept, "{signs:?} {amp} deg {name}: {}", m.outcome);
                }
            }
        }
    }
}

#[test]
fn the_regulator_reads_the_sensed_zmp_and_the_recording_keeps_both() {
    let s = setup(scenario("paper-pid.toml"));
    let (rec, _) = run(&s, Controller::Pid);
    assert_eq!(rec.zmp_sensed.len(), rec.len());
    // 20 Hz low-pass and one sample of delay: the sensed ZMP lags the true one but follows it.
    let diff = rec
        .zmp
        .iter()
        .zip(&rec.zmp_sensed)
        .map(|(a, b)| (a[1] - b[1]).abs())
        .fold(0.0, f64::max);
    assert!(diff > 1e-4 && diff < 5e-3, "sensed vs true: {diff} m");
    // With ideal sensing the regulator reads the true ZMP.
    let mut ideal = s.sc.clone();
    ideal.sensing = Default::default();
    let si = Setup {
        sc: ideal,
        model: s.model.clone(),
        reference: Arc::clone(&s.reference),
    };
    let (rec, _) = run(&si, Controller::ZmpOnly);
    assert_eq!(rec.zmp, rec.zmp_sensed);
    // And then the fuzzy run misses the ringing target: the filter is one of the three changes
    // it needs (scripts/ringing_ablation.py; the ankle feeds straight through to the ZMP).
    let (_, m) = run(&si, Controller::Fuzzy);
    assert!(
        m.zmp_ringing_mm > 0.1,
        "ideal sensing: {}",
        m.zmp_ringing_mm
    );
    // Noise with a fixed seed is reproducible and changes the run.
    let mut noisy = s.sc.clone();
    noisy.sensing.zmp_noise_mm = 0.5;
    noisy.sensing.noise_seed = 3;
    let sn = Setup {
        sc: noisy,
        model: s.model.clone(),
        reference: Arc::clone(&s.reference),
    };
    let (a, _) = run(&sn, Controller::Pid);
    let (b, _) = run(&sn, Controller::Pid);
    assert_eq!(a.q, b.q);
    assert_ne!(a.zmp_sensed, rec.zmp_sensed);
}

#[test]
fn recorded_capture_point_is_c_plus_cdot_over_omega() {
    let s = setup(scenario("paper-fuzzy.toml"));
    let (rec, m) = run(&s, Controller::Fuzzy);
    // ω from the reference's mean CoM height.
    let zc = s.reference.com.iter().map(|c| c.z).sum::<f64>() / s.reference.com.len() as f64;
    assert!((rec.omega - (9.81 / zc).sqrt()).abs() < 1e-12);
    // The recorded ξ against an independent CoM-velocity pass from the recorded (q, v).
    let mut d = Data::new(&s.model);
    for i in [0, rec.len() / 2, rec.len() - 1] {
        let (c, cd) = dynamics::center_of_mass_velocity(
            &s.model,
            &mut d,
            rec.row(&rec.q, i),
            rec.row(&rec.v, i),
        );
        let xi = capture::capture_point(c, cd, rec.omega);
        let r = rec.capture_point[i];
        assert!(
            (xi[0] - r[0]).abs() < 1e-9 && (xi[1] - r[1]).abs() < 1e-9,
            "{i}"
        );
    }
    // The reference's own ξ stays inside the region the step reaches.
    for (i, x) in s.reference.capture_point.iter().enumerate() {
        assert!(
            s.reference.reach_region.signed_distance(*x) > 0.0,
            "{i}: {x:?}"
        );
    }
    // The perturbed body's ξ leaves it early, sideways (−y, away from the landing foot), for
    // every controller: the headline finding.
    let t = m
        .capture_point_left_region_s
        .expect("capture point leaves the region");
    assert!(t < 0.1, "{t}");
    assert!(
        m.capture_point_final_m[1] < -0.1,
        "{:?}",
        m.capture_point_final_m
    );
    assert!(
        m.outcome
            .contains("capture point left the reachable region at t = ")
    );
}

#[test]
fn no_amplitude_is_small_and_the_capture_point_is_lost_below_one_degree() {
    let sc = scenario("paper-pid.toml");
    let b = boundary::boundary(&sc, &[0.25, 0.75, 1.0, 3.0, 5.0], 2).unwrap();
    assert_eq!(b.patterns.len(), 4);
    for p in &b.patterns {
        assert_eq!(p.curves.len(), 4);
        for c in &p.curves {
            // Under the paper's control structure the perturbed error grows at every amplitude.
            assert_eq!(c.small_deg, None, "{:?} {}", p.signs, c.controller);
            // Balance by the ZMP criterion is kept through 5 deg.
            assert_eq!(c.balance_deg, Some(5.0), "{:?} {}", p.signs, c.controller);
            // The error grows roughly in proportion to the amplitude (a linear instability).
            let e: Vec<f64> = c.points.iter().map(|q| q.final_error_deg).collect();
            assert!(e.windows(2).all(|w| w[1] > w[0]), "{e:?}");
        }
    }
    // The paper's pattern: ξ stays in the reachable region at 0.75 deg and leaves it at 1 deg.
    for c in &b.patterns[0].curves {
        assert_eq!(c.capture_deg, Some(0.75), "{}", c.controller);
    }
}

#[test]
fn bad_sensing_is_refused_with_the_field() {
    let base = halfstep::scenario::PAPER_PID_TOML;
    for (from, to, field) in [
        (
            "zmp_cutoff_hz = 20.0",
            "zmp_cutoff_hz = 600.0",
            "sensing.zmp_cutoff_hz",
        ),
        (
            "zmp_cutoff_hz = 20.0",
            "zmp_cutoff_hz = 0.0",
            "sensing.zmp_cutoff_hz",
        ),
        (
            "zmp_delay_samples = 1",
            "zmp_delay_samples = -1",
            "zmp_delay_samples",
        ),
        (
            "zmp_delay_samples = 1",
            "zmp_delay_samples = 99",
            "sensing.zmp_delay_samples",
        ),
        (
            "zmp_delay_samples = 1",
            "zmp_delay_samples = 1\nzmp_noise_mm = -1.0",
            "sensing.zmp_noise_mm",
        ),
        (
            "zone_hysteresis_mm = 2.0",
            "zone_hysteresis_mm = 6.0",
            "control.zone_hysteresis_mm",
        ),
    ] {
        assert!(base.contains(from), "{from}");
        let e = Scenario::from_toml(&base.replace(from, to), "bad.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("bad.toml") && e.contains(field), "{to}: {e}");
    }
}
