//! Walking on (issue 19, item 7): what a walk costs against the paper's half-step, on
//! `scenarios/walk-pid.toml` with the PID controller (its 5° perturbation, paper pattern).
//!
//! - `half-step, with its reference`: `timing.steps = 1`, the reference solve + one run;
//! - `4 half-steps, with the first reference`: `timing.steps = 4` (the scenario's), the first
//!   reference solve + the walk, which re-solves each later step's reference from the actual
//!   state (`gait::reference_from_state`) inside the run (target: ≤ 4× the half-step);
//! - `4 half-steps, without the first reference`: the same walk on a reference solved once
//!   outside the timing;
//! - the same two on the unperturbed walk (offsets 0), which gets one step further.
//!
//! The perturbed walk falls in step 2; the unperturbed one walks all 4 steps since each later
//! step's trunk is steered (the README's finding): each bench prints what its run did, so the
//! times compare with the steps actually simulated.
//!
//! `cargo bench --no-default-features --bench walk`.

use criterion::{Criterion, criterion_group, criterion_main};
use halfstep::experiment;
use halfstep::model::Model;
use halfstep::scenario::Scenario;
use halfstep::sim::Controller;
use halfstep::sweep::ParamValue;
use std::hint::black_box;
use std::path::Path;
use std::sync::Arc;
use std::time::Duration;

fn scenario(steps: usize, perturbed: bool) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/walk-pid.toml");
    let mut sc = Scenario::load(&path)
        .unwrap()
        .with_values(&[("timing.steps", &ParamValue::Int(steps as i64))])
        .unwrap();
    if !perturbed {
        for v in sc.perturbation.offsets_deg.values_mut() {
            *v = 0.0;
        }
    }
    sc
}

/// Reference solve + run; returns the simulated time (s) so nothing is optimised away.
fn with_reference(sc: &Scenario, model: &Model) -> f64 {
    let r = experiment::reference(sc, model).unwrap();
    let (sim, _) = experiment::run_one(sc, model, r, Controller::Pid).unwrap();
    sim.recording.len() as f64 * sc.timing.sample_s
}

/// What one run did, printed once beside the timings.
fn describe(name: &str, sc: &Scenario, model: &Model) {
    let r = experiment::reference(sc, model).unwrap();
    let t = std::time::Instant::now();
    let (sim, m) = experiment::run_one(sc, model, r, Controller::Pid).unwrap();
    let what = match &m.walk {
        None => "the single half-step".to_string(),
        Some(w) => format!(
            "{} of {} steps completed, {}",
            w.steps_completed,
            sc.timing.steps,
            match (w.fall_s, w.fall_step) {
                (Some(s), Some(k)) => format!("fell at {s:.2} s (step {k})"),
                _ => "no fall".to_string(),
            }
        ),
    };
    eprintln!(
        "{name}: {} samples simulated ({what}); this run {:.1} ms without the first reference",
        sim.recording.len(),
        t.elapsed().as_secs_f64() * 1e3
    );
}

fn bench(c: &mut Criterion) {
    let half = scenario(1, true);
    let walk = scenario(4, true);
    let calm = scenario(4, false);
    let model = half.build_model().unwrap();
    describe("half-step", &half, &model);
    describe("walk (5 deg)", &walk, &model);
    describe("walk (0 deg)", &calm, &model);
    let r_walk = experiment::reference(&walk, &model).unwrap();
    let r_calm = experiment::reference(&calm, &model).unwrap();

    let mut g = c.benchmark_group("walk");
    g.sample_size(10).measurement_time(Duration::from_secs(8));
    g.bench_function("half-step, with its reference", |b| {
        b.iter(|| black_box(with_reference(&half, &model)))
    });
    g.bench_function("4 half-steps (5 deg), with the first reference", |b| {
        b.iter(|| black_box(with_reference(&walk, &model)))
    });
    g.bench_function("4 half-steps (5 deg), without the first reference", |b| {
        b.iter(|| {
            let (sim, _) =
                experiment::run_one(&walk, &model, Arc::clone(&r_walk), Controller::Pid).unwrap();
            black_box(sim.recording.len())
        })
    });
    g.bench_function("4 half-steps (0 deg), with the first reference", |b| {
        b.iter(|| black_box(with_reference(&calm, &model)))
    });
    g.bench_function("4 half-steps (0 deg), without the first reference", |b| {
        b.iter(|| {
            let (sim, _) =
                experiment::run_one(&calm, &model, Arc::clone(&r_calm), Controller::Pid).unwrap();
            black_box(sim.recording.len())
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
