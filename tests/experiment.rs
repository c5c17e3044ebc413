//! The paper's experiment on the shipped scenarios: balance, the three claims, reproducibility,
//! convergence, forking, and bad input.

mod common;
use common::scenario;
use halfstep::gait;
use halfstep::metrics::{self, Metrics};
use halfstep::scenario::{LocalKind, Scenario};
use halfstep::sim::{Balance, Simulation};
use std::path::Path;
use std::sync::Arc;

fn run(sc: &Scenario, local: LocalKind) -> (Simulation, Metrics) {
    let model = sc.build_model().unwrap();
    let r = Arc::new(gait::reference(sc, &model).unwrap());
    let mut sim = Simulation::with_reference(sc, model.clone(), r, local).unwrap();
    sim.run().unwrap();
    let pert = sc.perturbation.joint_indices(&model);
    let m = metrics::metrics(&model, &sim.recording, sc.control.zone_mm, &pert);
    (sim, m)
}

#[test]
fn both_regulators_keep_balance_and_the_claims_hold() {
    let pid_sc = scenario("paper-pid.toml");
    let fuzzy_sc = scenario("paper-fuzzy.toml");
    let (ps, pid) = run(&pid_sc, LocalKind::Pid);
    let (fs, fuzzy) = run(&fuzzy_sc, LocalKind::Fuzzy);
    for (name, s, m) in [("pid", &ps, &pid), ("fuzzy", &fs, &fuzzy)] {
        assert_eq!(s.balance(), Balance::Kept, "{name}: {}", m.outcome);
        assert!(m.balance_kept && m.zmp_margin_min_mm > 0.0, "{name}: {m:?}");
        // The half-step runs to the end or to the swing foot's (earlier) touch-down.
        let end = s.touchdown_s().map_or(pid_sc.samples(), |t| {
            (t / pid_sc.timing.sample_s).round() as usize
        });
        assert_eq!(s.recording.len(), end + 1, "{name}");
    }
    let c = metrics::claims(&pid, &fuzzy);
    assert!(c.both_balanced);
    assert!(
        c.fuzzy_closer_final_posture,
        "final error pid {} fuzzy {}",
        pid.final_joint_error_deg, fuzzy.final_joint_error_deg
    );
    // "Calmer" and "smaller effort" are reported, not asserted: with the ringing removed
    // (issue 11) neither holds on the shipped scenario (README).
}

#[test]
fn recording_is_bit_identical_between_runs() {
    let sc = scenario("paper-fuzzy.toml");
    let (a, _) = run(&sc, LocalKind::Fuzzy);
    let (b, _) = run(&sc, LocalKind::Fuzzy);
    let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a.recording.q), bits(&b.recording.q));
    assert_eq!(bits(&a.recording.du_local), bits(&b.recording.du_local));
    assert_eq!(a.recording.zmp, b.recording.zmp);
}

#[test]
fn halving_the_step_changes_the_metrics_by_less_than_one_percent() {
    for (file, local) in [
        ("paper-pid.toml", LocalKind::Pid),
        ("paper-fuzzy.toml", LocalKind::Fuzzy),
    ] {
        let sc = scenario(file);
        let mut fine = sc.clone();
        fine.timing.substeps *= 2;
        let (_, a) = run(&sc, local);
        let (_, b) = run(&fine, local);
        for (name, x, y) in [
            ("zmp_dev_max_mm", a.zmp_dev_max_mm, b.zmp_dev_max_mm),
            ("zmp_dev_rms_mm", a.zmp_dev_rms_mm, b.zmp_dev_rms_mm),
            (
                "final_joint_error_deg",
                a.final_joint_error_deg,
                b.final_joint_error_deg,
            ),
            (
                "final_perturbed_joint_error_deg",
                a.final_perturbed_joint_error_deg,
                b.final_perturbed_joint_error_deg,
            ),
            ("effort", a.effort, b.effort),
            (
                "zmp_velocity_rms_mm_s",
                a.zmp_velocity_rms_mm_s,
                b.zmp_velocity_rms_mm_s,
            ),
        ] {
            assert!(
                (x - y).abs() <= 0.01 * x.abs().max(1e-9),
                "{file} {name}: {x} vs {y} at half the step"
            );
        }
    }
}

#[test]
fn snapshot_and_restore_fork_exactly() {
    let sc = scenario("paper-pid.toml");
    let mut sim = Simulation::new(&sc).unwrap();
    sim.run_to(0.2).unwrap();
    let snap = sim.snapshot();
    sim.run().unwrap();
    let end_a = sim.recording.q.clone();
    sim.restore(&snap).unwrap();
    assert_eq!(sim.recording.len(), snap.sample());
    sim.run().unwrap();
    assert_eq!(end_a, sim.recording.q);
    // A fork with new gains diverges from the original after the fork point only.
    sim.restore(&snap).unwrap();
    let mut tuned = sc.clone();
    tuned.control.local_pid.kp[0].max = 50.0;
    sim.retune(&tuned).unwrap();
    sim.run().unwrap();
    let k = snap.sample() * 54;
    assert_eq!(end_a[..k], sim.recording.q[..k]);
}

#[test]
fn unstable_gains_run_to_a_reported_outcome() {
    let mut sc = scenario("paper-pid.toml");
    // A local PID stiffer than the ankle can bear without moving the ZMP off the sole.
    let r = &mut sc.control.local_pid.kp[0];
    (r.min, r.max, r.initial) = (2000.0, 2000.0, 2000.0);
    let (s, m) = run(&sc, LocalKind::Pid);
    assert!(!m.balance_kept);
    assert!(
        m.outcome.starts_with("balance lost at t = ") || m.outcome.starts_with("diverged at t = "),
        "{}",
        m.outcome
    );
    assert!(s.done());
}

#[test]
fn bad_scenarios_are_refused_with_the_field() {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper-pid.toml"),
    )
    .unwrap();
    let e = Scenario::from_toml(&text.replace("zone_mm = 5.0", "zone_mm = 0.0"), "z.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("control.zone_mm"), "{e}");
    let e = Scenario::from_toml(&text.replace("\"9\" = 5.0", "\"9\" = 60.0"), "p.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("perturbation.offsets_deg.\"9\""), "{e}");
    // Within the 45 deg cap but beyond the joint's limits: refused when the run starts.
    let sc = Scenario::from_toml(&text.replace("\"9\" = 5.0", "\"9\" = 40.0"), "p.toml").unwrap();
    let e = Simulation::new(&sc).err().unwrap().to_string();
    assert!(e.contains("joint 9") && e.contains("limits"), "{e}");
}

#[test]
fn the_fuzzy_system_can_be_inline_or_a_file() {
    let base = scenario("paper-fuzzy.toml");
    let (_, a) = run(&base, LocalKind::Fuzzy);
    // Inline: the same default system held in the scenario itself.
    let mut inline = base.clone();
    inline.control.fuzzy.file = None;
    inline.control.fuzzy.inline =
        Some(toml::Value::try_from(halfstep::fuzzy::Fis::paper_default()).unwrap());
    let text = inline.to_toml();
    let back = Scenario::from_toml(&text, "inline.toml").unwrap();
    let (_, b) = run(&back, LocalKind::Fuzzy);
    assert_eq!(a, b);
    // A file: the shipped asset (relative to the scenario's directory).
    let mut file = base.clone();
    file.control.fuzzy.file = Some("../assets/paper-regulator.fis".into());
    let (_, c) = run(&file, LocalKind::Fuzzy);
    assert_eq!(a, c);
    // A missing file is an error naming it.
    file.control.fuzzy.file = Some("nope.fis".into());
    let e = Simulation::with_reference(
        &file,
        file.build_model().unwrap(),
        Arc::new(gait::reference(&file, &file.build_model().unwrap()).unwrap()),
        LocalKind::Fuzzy,
    )
    .err()
    .unwrap()
    .to_string();
    assert!(e.contains("nope.fis"), "{e}");
}

#[test]
fn a_tipping_foot_never_goes_into_the_ground() {
    // Stiff local gains throw the ZMP off the sole: the foot tips about an edge.
    let mut sc = scenario("paper-pid.toml");
    let r = &mut sc.control.local_pid.kp[0];
    (r.min, r.max, r.initial) = (400.0, 400.0, 400.0);
    let (s, m) = run(&sc, LocalKind::Pid);
    assert!(
        !m.balance_kept && m.outcome.starts_with("balance lost at t = "),
        "{}",
        m.outcome
    );
    let rec = &s.recording;
    let model = sc.build_model().unwrap();
    let mut tipped = 0;
    for i in 0..rec.len() {
        let mi = halfstep::sim::model_for_sample(&model, rec, i);
        let mut di = halfstep::dynamics::Data::new(&mi);
        halfstep::dynamics::forward_kinematics(&mi, &mut di, rec.row(&rec.q, i));
        for &l in &mi.support_foot {
            for p in &mi.links[l].sole_m {
                let z = di.o_m_i[l].point(*p).z;
                assert!(
                    z > -1e-3,
                    "sample {i}: support sole {:.2} mm into the ground",
                    -z * 1e3
                );
                if z > 1e-3 {
                    tipped += 1;
                }
            }
        }
    }
    assert!(tipped > 0, "the foot should have lifted somewhere");
}

#[test]
fn the_half_step_ends_when_the_swing_foot_reaches_the_ground() {
    // Unperturbed, the run follows the reference, whose swing foot ends just above the ground
    // at heel strike: the run goes to the end and the foot never goes through the ground.
    let mut sc = scenario("paper-pid.toml");
    sc.perturbation.offsets_deg.clear();
    let (sim, m) = run(&sc, LocalKind::Pid);
    assert_eq!(sim.recording.len(), sc.samples() + 1);
    assert_eq!((sim.touchdown_s(), m.swing_touchdown_s), (None, None));
    assert!(
        m.swing_sole_min_mm > 0.0 && m.swing_sole_min_mm < 5.0,
        "lowest {} mm",
        m.swing_sole_min_mm
    );
    // Perturbed, the swing foot comes down early: the half-step ends at that sample, with the
    // sole on the ground (within one sample's travel).
    let sc = scenario("paper-pid.toml");
    for local in [LocalKind::Pid, LocalKind::Fuzzy] {
        let (sim, m) = run(&sc, local);
        let td = sim.touchdown_s().expect("an early touch-down");
        assert!(td > 0.4 * sc.timing.duration_s && td < sc.timing.duration_s);
        assert_eq!(m.swing_touchdown_s, Some(td));
        assert_eq!(*sim.recording.t.last().unwrap(), td);
        assert_eq!(m.duration_s, td);
        assert!(
            m.swing_sole_min_mm <= 0.0 && m.swing_sole_min_mm > -2.0,
            "{local:?}: lowest {} mm",
            m.swing_sole_min_mm
        );
    }
    // Without the stop, the foot goes on through the ground (no swing-foot contact).
    let mut sc = scenario("paper-pid.toml");
    sc.timing.end_at_touchdown = false;
    let (sim, m) = run(&sc, LocalKind::Pid);
    assert_eq!(sim.recording.len(), sc.samples() + 1);
    assert!(m.swing_sole_min_mm < -10.0, "{}", m.swing_sole_min_mm);
}

/// A fuzzylite system whose rules cannot fire near zero error answers its `default: nan`; the
/// simulation stops with an error naming the fuzzy regulator (no NaN reaches the actuators).
#[test]
fn a_fuzzy_regulator_answering_nan_is_an_error_not_a_nan_run() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("halfstep-nan-fll-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let fll = "Engine: never\n\
InputVariable: e\n  enabled: true\n  range: -1.000 1.000\n  lock-range: false\n  term: FAR Triangle 0.900 0.950 1.000\n\
InputVariable: de\n  enabled: true\n  range: -1.000 1.000\n  lock-range: false\n  term: FAR Triangle 0.900 0.950 1.000\n\
OutputVariable: du\n  enabled: true\n  range: -1.000 1.000\n  lock-range: false\n  aggregation: Maximum\n  defuzzifier: Centroid 100\n  default: nan\n  lock-previous: false\n  term: UP Triangle 0.000 0.500 1.000\n\
RuleBlock: rules\n  enabled: true\n  conjunction: Minimum\n  disjunction: Maximum\n  implication: Minimum\n  activation: General\n  rule: if e is FAR and de is FAR then du is UP\n";
    std::fs::write(dir.join("never.fll"), fll).unwrap();
    let mut sc = scenario("paper-fuzzy.toml");
    sc.control.fuzzy.file = Some(dir.join("never.fll").to_string_lossy().into_owned());
    let model = sc.build_model().unwrap();
    let reference = Arc::new(gait::reference(&sc, &model).unwrap());
    let err = halfstep::experiment::run_one(&sc, &model, reference, LocalKind::Fuzzy)
        .err()
        .expect("a NaN output must stop the run");
    let msg = err.to_string();
    assert!(
        msg.contains("fuzzy regulator") && msg.contains("NaN"),
        "{msg}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
