//! Speed of the core: the rigid-body algorithms on the 54-DOF humanoid (issue 2, compare with
//! Pinocchio via scripts/bench_vs_pinocchio.sh), the reference half-step (issue 3, target
//! < 50 ms), and the perturbed half-step with each regulator (issue 5, target < 20 ms for both).

use criterion::{Criterion, criterion_group, criterion_main};
use halfstep::dynamics::{self, Data, JointSet};
use halfstep::gait;
use halfstep::model::{self, Actuator, PAPER_NJ};
use halfstep::scenario::{LocalKind, Scenario};
use halfstep::sim::Simulation;
use std::hint::black_box;
use std::sync::Arc;

fn state(seed: u64) -> Vec<f64> {
    let mut s = seed;
    (0..PAPER_NJ)
        .map(|_| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        })
        .collect()
}

fn rigid_body(c: &mut Criterion) {
    let m = model::paper_humanoid()
        .with_actuators(|_| Actuator::None)
        .unwrap();
    let mut d = Data::new(&m);
    let (q, v, a, tau) = (state(1), state(2), state(3), state(4));
    c.bench_function("rnea", |b| {
        b.iter(|| black_box(dynamics::rnea(&m, &mut d, black_box(&q), &v, &a)[0]))
    });
    c.bench_function("aba", |b| {
        b.iter(|| black_box(dynamics::aba(&m, &mut d, black_box(&q), &v, &tau, JointSet::EMPTY)[0]))
    });
    let mut v6 = v.clone();
    v6[..6].fill(0.0);
    c.bench_function("aba, support foot held (joints 1-6)", |b| {
        b.iter(|| {
            black_box(dynamics::aba(&m, &mut d, black_box(&q), &v6, &tau, JointSet::first(6))[0])
        })
    });
    c.bench_function("crba", |b| {
        b.iter(|| black_box(dynamics::crba(&m, &mut d, black_box(&q))[0]))
    });
    c.bench_function("forward_kinematics (q, v, a)", |b| {
        b.iter(|| {
            dynamics::forward_kinematics_va(&m, &mut d, black_box(&q), &v, &a);
            black_box(d.a[53].ang.x)
        })
    });
    c.bench_function("center_of_mass", |b| {
        b.iter(|| black_box(dynamics::center_of_mass(&m, &mut d, black_box(&q))))
    });
    c.bench_function("zmp", |b| {
        b.iter(|| black_box(dynamics::zmp(&m, &mut d, black_box(&q), &v, &a)))
    });
}

fn experiment(c: &mut Criterion) {
    // The whole 0.5 s half-step (501 samples), as the speed targets are stated: the default
    // run ends earlier, at the perturbed swing foot's touch-down (~410 samples).
    let mut sc = Scenario::paper();
    sc.timing.end_at_touchdown = false;
    let model = sc.build_model().unwrap();
    let mut g = c.benchmark_group("experiment");
    g.sample_size(10);
    g.bench_function("reference half-step (semi-inverse)", |b| {
        b.iter(|| black_box(gait::reference(&sc, &model).unwrap().len))
    });
    let r = Arc::new(gait::reference(&sc, &model).unwrap());
    for (name, k) in [
        ("half-step, PID", LocalKind::Pid),
        ("half-step, fuzzy", LocalKind::Fuzzy),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut s =
                    Simulation::with_reference(&sc, model.clone(), Arc::clone(&r), k).unwrap();
                s.run().unwrap();
                black_box(s.recording.len())
            })
        });
    }
    g.bench_function("half-step, both regulators in parallel (2 threads)", |b| {
        b.iter(|| {
            std::thread::scope(|s| {
                for k in [LocalKind::Pid, LocalKind::Fuzzy] {
                    let (sc, model, r) = (&sc, &model, Arc::clone(&r));
                    s.spawn(move || {
                        let mut sim = Simulation::with_reference(sc, model.clone(), r, k).unwrap();
                        sim.run().unwrap();
                        black_box(sim.recording.len());
                    });
                }
            })
        })
    });
    g.bench_function("half-step, both regulators", |b| {
        b.iter(|| {
            for k in [LocalKind::Pid, LocalKind::Fuzzy] {
                let mut s =
                    Simulation::with_reference(&sc, model.clone(), Arc::clone(&r), k).unwrap();
                s.run().unwrap();
                black_box(s.recording.len());
            }
        })
    });
    g.finish();
}

criterion_group!(benches, rigid_body, experiment);
criterion_main!(benches);
