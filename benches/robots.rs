//! Any humanoid (issue 23, item 6): what a robot's half-step costs against the built-in body's.
//! One PID half-step (the reference solved once, outside the timing) on the paper scenario (54
//! joints), Talos (35) and the G1 (32); the target: Talos in ≤ 35/54 of the paper body's
//! time plus a fixed overhead. Each run is printed with its samples, so the times compare per
//! sample (the robots' half-steps end at their own heel strikes).
//!
//! And each model's ABA with its sole held, at the reference's middle state and input (the
//! simulation calls it five times a sample: four RK4 stages and the ZMP's), so that a sample
//! splits into what scales with the joints (5 ABAs) and the rest (the regulators, the
//! sensing, the recording, the balance tests): the fixed overhead the issue asks to state.
//!
//! The robots come from example-robot-data's folder on ROS_PACKAGE_PATH (or `HALFSTEP_ROBOTS_DIR`);
//! without it only the paper body is timed. `cargo bench --no-default-features --bench robots`.

use criterion::{Criterion, criterion_group, criterion_main};
use halfstep::dynamics::{self, Data};
use halfstep::experiment;
use halfstep::scenario::Scenario;
use halfstep::sim::Controller;
use std::hint::black_box;
use std::path::Path;
use std::sync::Arc;
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let robots =
        std::env::var_os("ROS_PACKAGE_PATH").or_else(|| std::env::var_os("HALFSTEP_ROBOTS_DIR"));
    let mut cases = vec![("paper body, 54 joints", Scenario::paper())];
    match &robots {
        Some(dir) => {
            for (name, file) in [
                ("Talos, 35 joints", "scenarios/talos-pid.toml"),
                ("G1, 32 joints", "scenarios/g1-pid.toml"),
            ] {
                let mut sc = Scenario::load(&root.join(file)).unwrap();
                if let Some(m) = sc.model.as_mut() {
                    m.package_path.push(dir.to_string_lossy().into_owned());
                }
                cases.push((name, sc));
            }
        }
        None => {
            eprintln!("robots: ROS_PACKAGE_PATH / HALFSTEP_ROBOTS_DIR not set: the paper body only")
        }
    }
    let mut g = c.benchmark_group("robots");
    g.sample_size(20).measurement_time(Duration::from_secs(4));
    for (name, sc) in &cases {
        let model = sc.build_model().unwrap();
        let r = experiment::reference(sc, &model).unwrap();
        let (sim, _) = experiment::run_one(sc, &model, Arc::clone(&r), Controller::Pid).unwrap();
        eprintln!("{name}: {} samples", sim.recording.len());
        let mid = r.len / 2;
        let (q, v, tau) = (r.row(&r.q, mid), r.row(&r.v, mid), r.row(&r.tau, mid));
        let mut d = Data::new(&model);
        g.bench_function(format!("{name}: ABA, sole held"), |b| {
            b.iter(|| {
                black_box(dynamics::aba(&model, &mut d, q, v, tau, model.roles.held.as_set())[0])
            })
        });
        g.bench_function(format!("{name}: PID half-step, reference given"), |b| {
            b.iter(|| {
                let (sim, _) =
                    experiment::run_one(sc, &model, Arc::clone(&r), Controller::Pid).unwrap();
                black_box(sim.recording.len())
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
