//! `halfstep bench [--json]`: median ns per call of the core algorithms on the paper's model.

use super::CliResult;
use halfstep::dynamics::{self, Data, JointSet};
use halfstep::model;
use serde_json::json;
use std::hint::black_box;
use std::time::Instant;

/// Median and minimum over `reps` loops of `n` calls, ns per call.
fn time(n: usize, reps: usize, mut f: impl FnMut()) -> (f64, f64) {
    for _ in 0..n / 10 {
        f();
    }
    let mut v: Vec<f64> = (0..reps)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..n {
                f();
            }
            t.elapsed().as_nanos() as f64 / n as f64
        })
        .collect();
    v.sort_by(f64::total_cmp);
    (v[reps / 2], v[0])
}

/// Runs the timings. `sample_ns` is one full simulation sample (control + RK4 + ZMP + recording)
/// of the paper scenario, the mean over whole perturbed half-steps with the PID regulator.
pub fn bench_cmd(json_out: bool, quick: bool) -> CliResult {
    let sc = halfstep::scenario::Scenario::paper();
    let sm = sc.build_model()?;
    let r = std::sync::Arc::new(halfstep::gait::reference(&sc, &sm)?);
    let mut per_sample = Vec::new();
    for _ in 0..if quick { 1 } else { 7 } {
        let mut s = halfstep::sim::Simulation::with_reference(
            &sc,
            sm.clone(),
            std::sync::Arc::clone(&r),
            halfstep::scenario::LocalKind::Pid,
        )?;
        let t = Instant::now();
        s.run()?;
        per_sample.push(t.elapsed().as_nanos() as f64 / s.recording.len() as f64);
    }
    per_sample.sort_by(f64::total_cmp);
    let sample_ns = per_sample[per_sample.len() / 2];
    let m = model::paper_humanoid().with_actuators(|_| model::Actuator::None)?;
    let mut d = Data::new(&m);
    let nv = m.nv();
    let mut s = 0x9E3779B97F4A7C15u64;
    let mut rnd = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let q: Vec<f64> = (0..nv).map(|_| rnd()).collect();
    let v: Vec<f64> = (0..nv).map(|_| rnd()).collect();
    let a: Vec<f64> = (0..nv).map(|_| rnd()).collect();
    let tau: Vec<f64> = (0..nv).map(|_| rnd()).collect();
    let (n, reps) = if quick { (200, 3) } else { (20_000, 15) };
    let rnea = time(n, reps, || {
        black_box(dynamics::rnea(&m, &mut d, black_box(&q), &v, &a));
    });
    let aba = time(n, reps, || {
        black_box(dynamics::aba(
            &m,
            &mut d,
            black_box(&q),
            &v,
            &tau,
            JointSet::EMPTY,
        ));
    });
    let crba = time(n, reps, || {
        black_box(dynamics::crba(&m, &mut d, black_box(&q)));
    });
    let fk = time(n, reps, || {
        dynamics::forward_kinematics_va(&m, &mut d, black_box(&q), &v, &a);
        black_box(&d.a);
    });
    let com = time(n, reps, || {
        black_box(dynamics::center_of_mass(&m, &mut d, black_box(&q)));
    });
    let zmp = time(n, reps, || {
        black_box(dynamics::zmp(&m, &mut d, black_box(&q), &v, &a));
    });
    let out = json!({
        "rnea_ns": rnea.0, "aba_ns": aba.0, "crba_ns": crba.0, "forward_kinematics_ns": fk.0,
        "com_ns": com.0, "zmp_ns": zmp.0, "sample_ns": sample_ns, "sample_min_ns": per_sample[0],
        "rnea_min_ns": rnea.1, "aba_min_ns": aba.1, "crba_min_ns": crba.1, "forward_kinematics_min_ns": fk.1,
        "com_min_ns": com.1, "zmp_min_ns": zmp.1,
    });
    if json_out {
        println!("{out}");
    } else {
        for (k, val) in out.as_object().into_iter().flatten() {
            println!("{k:<24} {val}");
        }
    }
    Ok(())
}
