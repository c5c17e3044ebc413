//! A run resumed after an edit ([`Simulation::resume`]: replay of the new regulators along the
//! previous recording, restore of the last checkpoint before the first changed sample) is bit
//! for bit the full run of the edited scenario: every per-sample array, the step summaries, the
//! fall, the end state, the error. On the paper's half-step (both regulators) and a 4-step walk,
//! for a gain, a zone edge, a fuzzy set and a perturbation.

mod common;

use halfstep::gait::{self, Reference};
use halfstep::model::Model;
use halfstep::scenario::{LocalKind, Scenario};
use halfstep::sim::{Previous, Recording, Resume, Simulation, Snapshot, load_fis};
use std::sync::Arc;

const EVERY: usize = 10;

/// A full run of `sc`: the simulation at its end, its error, its checkpoints.
fn full(
    sc: &Scenario,
    m: &Model,
    r: &Arc<Reference>,
    k: LocalKind,
) -> (Simulation, Option<String>, Vec<Snapshot>) {
    let mut sim = Simulation::with_reference(sc, m.clone(), r.clone(), k).unwrap();
    sim.keep_checkpoints(EVERY);
    let e = sim.run().err().map(|e| e.to_string());
    let cps = sim.take_checkpoints();
    (sim, e, cps)
}

fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

/// Panics naming the first field that differs.
fn assert_same(a: &Recording, b: &Recording, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: length");
    let f64s: [(&str, &[f64], &[f64]); 8] = [
        ("t", &a.t, &b.t),
        ("q", &a.q, &b.q),
        ("v", &a.v, &b.v),
        ("q_ref", &a.q_ref, &b.q_ref),
        ("u_ref", &a.u_ref, &b.u_ref),
        ("du_zmp", &a.du_zmp, &b.du_zmp),
        ("du_local", &a.du_local, &b.du_local),
        ("gains", &a.gains, &b.gains),
    ];
    for (name, x, y) in f64s {
        let (x, y) = (bits(x), bits(y));
        if let Some(i) = x.iter().zip(&y).position(|(p, q)| p != q) {
            panic!("{what}: {name}[{i}] differs");
        }
        assert_eq!(x.len(), y.len(), "{what}: {name} length");
    }
    let pairs = |v: &[[f64; 2]]| {
        v.iter()
            .flat_map(|p| p.iter().map(|x| x.to_bits()))
            .collect::<Vec<_>>()
    };
    for (name, x, y) in [
        ("zmp", &a.zmp, &b.zmp),
        ("zmp_sensed", &a.zmp_sensed, &b.zmp_sensed),
        ("zmp_ref", &a.zmp_ref, &b.zmp_ref),
        ("capture_point", &a.capture_point, &b.capture_point),
        (
            "capture_point_ref",
            &a.capture_point_ref,
            &b.capture_point_ref,
        ),
    ] {
        assert!(pairs(x) == pairs(y), "{what}: {name} differs");
    }
    // The rest by their Debug text (shortest round-trip floats: equal text, equal bits).
    let dbg = |r: &Recording| {
        format!(
            "{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}",
            r.com,
            r.com_vel,
            r.support,
            r.balance,
            r.end,
            r.pivot_m,
            r.step_of,
            r.steps,
            r.fall,
            r.unfinished,
            r.gain_names
        )
    };
    assert!(
        dbg(a) == dbg(b),
        "{what}: CoM, support, balance, steps or fall differ"
    );
}

/// Checks every edit of `edits` on base scenario `base` with regulator `k`; returns the samples
/// at which each resumed (`usize::MAX`: the previous run stood unchanged).
fn check(base: &Scenario, k: LocalKind, edits: &[(&str, Scenario)]) -> Vec<usize> {
    let mut base = base.clone();
    base.control.local = k;
    let m = base.build_model().unwrap();
    let r = Arc::new(gait::reference(&base, &m).unwrap());
    let (prev, prev_err, cps) = full(&base, &m, &r, k);
    assert!(
        cps.len() >= prev.recording.len() / EVERY,
        "checkpoints kept"
    );
    let mut starts = Vec::new();
    for (name, edited) in edits {
        let mut sc = edited.clone();
        sc.control.local = k;
        let what = format!("{k:?} {name}");
        let (want, want_err, _) = full(&sc, &m, &r, k);
        let p = Previous {
            scenario: &base,
            recording: &prev.recording,
            complete: prev_err.is_none(),
            checkpoints: &cps,
        };
        match Simulation::resume(&sc, m.clone(), r.clone(), k, p).unwrap() {
            Resume::Unchanged => {
                assert_same(&prev.recording, &want.recording, &what);
                assert_eq!(prev_err, want_err, "{what}");
                starts.push(usize::MAX);
            }
            Resume::From {
                mut sim,
                first_changed,
            } => {
                let at = sim.sample();
                assert!(at <= first_changed, "{what}");
                assert_eq!(sim.recording.len(), at, "{what}: the kept rows");
                let e = sim.run().err().map(|e| e.to_string());
                assert_same(&sim.recording, &want.recording, &what);
                assert_eq!(e, want_err, "{what}: error");
                assert_eq!(
                    format!("{:?}", sim.balance()),
                    format!("{:?}", want.balance())
                );
                assert_eq!(sim.outcome(), want.outcome(), "{what}");
                starts.push(at);
            }
        }
    }
    starts
}

/// The edits: Table 2 gains (k_d's limit, reached mid-run; k_p's, never reached), the zone
/// edge, a membership function of the error, k_fuzzy's limit, the perturbation.
fn edits(base: &Scenario) -> Vec<(&'static str, Scenario)> {
    let mut gain = base.clone();
    gain.control.local_pid.kd[0].max = 0.3;
    let mut kp = base.clone();
    kp.control.local_pid.kp[0].max -= 3.0;
    let mut zone = base.clone();
    zone.control.zone_mm += 0.5;
    let mut fuzzy = base.clone();
    let mut fis = load_fis(base).unwrap();
    let [lo, hi] = fis.inputs[0].range;
    let mf = fis.inputs[0].mfs.last_mut().unwrap();
    // The last set of the error widened towards the middle (its first parameter moved down).
    mf.params[0] -= 0.05 * (hi - lo);
    fuzzy.control.fuzzy.inline = Some(toml::Value::try_from(&fis).unwrap());
    let mut fuzzy_k = base.clone();
    fuzzy_k.control.fuzzy.k_fuzzy.max *= 0.9;
    let mut pert = base.clone();
    for v in pert.perturbation.offsets_deg.values_mut() {
        *v *= 1.1;
    }
    vec![
        ("gain", gain),
        ("kp max", kp),
        ("zone", zone),
        ("fuzzy set", fuzzy),
        ("k_fuzzy", fuzzy_k),
        ("perturbation", pert),
    ]
}

#[test]
fn resumed_half_steps_are_the_full_runs_bit_for_bit() {
    let base = common::scenario("paper-pid.toml");
    let e = edits(&base);
    let pid = check(&base, LocalKind::Pid, &e);
    let fuzzy = check(&base, LocalKind::Fuzzy, &e);
    eprintln!("resumed at (pid) {pid:?}, (fuzzy) {fuzzy:?} (MAX: unchanged)");
    // Not a tautology of full re-runs: edits resume mid-run or leave a run as it was.
    let mid = |x: usize| x > 0 && x < usize::MAX;
    assert!(mid(pid[0]), "k_d's limit is reached mid-run: {}", pid[0]);
    assert!(
        mid(pid[2]) && mid(fuzzy[2]),
        "the zone edge is reached mid-run"
    );
    assert_eq!(
        pid[1],
        usize::MAX,
        "k_p never reaches its limit in the half-step"
    );
    assert_eq!(
        fuzzy[0],
        usize::MAX,
        "a PID gain cannot change the fuzzy run"
    );
    assert_eq!(pid[3], usize::MAX, "a fuzzy set cannot change the PID run");
    assert_eq!(pid[4], usize::MAX, "nor can k_fuzzy");
    assert_eq!(
        (pid[5], fuzzy[5]),
        (0, 0),
        "a perturbation changes sample 0"
    );
}

/// The largest |ZMP reference − sensed ZMP| (either axis) over the samples of `steps`, mm.
fn max_dev_mm(rec: &Recording, steps: impl Fn(u16) -> bool) -> f64 {
    (0..rec.len())
        .filter(|&i| steps(rec.step_of[i]))
        .map(|i| {
            let (z, r) = (rec.zmp_sensed[i], rec.zmp_ref[i]);
            ((r[0] - z[0]).abs().max((r[1] - z[1]).abs())) * 1e3
        })
        .fold(0.0, f64::max)
}

#[test]
fn resumed_walks_are_the_full_runs_bit_for_bit() {
    let mut base = common::scenario("walk-pid.toml");
    base.timing.steps = 4;
    let e = edits(&base);
    let pid = check(&base, LocalKind::Pid, &e[..3]);
    eprintln!("walk resumed at (pid) {pid:?}");
    assert!(pid[0] > 0, "the walk's gain edit resumed after sample 0");
    // A resume inside a later step: with a zone no deviation of the walk reaches, an edit of
    // the zone to between step 1's largest deviation and the later steps' first changes a
    // sample of a later step.
    let mut wide = base.clone();
    wide.control.zone_mm = 1000.0;
    let m = wide.build_model().unwrap();
    let r = Arc::new(gait::reference(&wide, &m).unwrap());
    let (sim, _, _) = full(&wide, &m, &r, LocalKind::Pid);
    let rec = &sim.recording;
    let (first, later) = (max_dev_mm(rec, |s| s == 0), max_dev_mm(rec, |s| s > 0));
    assert!(
        later > first,
        "a later step deviates more ({later} mm vs {first} mm)"
    );
    let mut edge = wide.clone();
    edge.control.zone_mm = 0.5 * (first + later) - wide.control.zone_hysteresis_mm;
    let at = check(&wide, LocalKind::Pid, &[("zone in a later step", edge)]);
    eprintln!(
        "walk zone edit resumed at {at:?} (step 2 starts at {})",
        rec.steps[1].start_sample
    );
    assert!(
        at[0] >= rec.steps[1].start_sample && at[0] < usize::MAX,
        "resumed inside a later step"
    );
}
