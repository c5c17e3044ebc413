//! The paper's experiment as library calls: one run, the ablation, and their JSON objects.
//!
//! The CLI's `run --json` and `compare --json` and the Python package (`python/`) both go
//! through these functions, so the two give the same keys and the same numbers.

use crate::gait::{self, Reference};
use crate::metrics::{self, Metrics};
use crate::model::Model;
use crate::scenario::Scenario;
use crate::sim::{Controller, Simulation};
use crate::{Error, Result};
use serde_json::{Value, json};
use std::sync::Arc;

/// The halfstep version every output carries (`halfstep_version`).
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// The reference half-step of a scenario on its model; an error reads `reference motion: …`.
pub fn reference(sc: &Scenario, model: &Model) -> Result<Arc<Reference>> {
    gait::reference(sc, model)
        .map(Arc::new)
        .map_err(|e| Error::input("reference motion", e.to_string()))
}

/// Runs one controller on a scenario; returns the simulation (with its recording) and metrics.
pub fn run_one(
    sc: &Scenario,
    model: &Model,
    reference: Arc<Reference>,
    controller: impl Into<Controller>,
) -> Result<(Simulation, Metrics)> {
    let mut sim = Simulation::with_reference(sc, model.clone(), reference, controller)?;
    sim.run()?;
    let m = run_metrics(sc, model, &sim);
    Ok((sim, m))
}

/// The metrics of a finished run of `sc` on `model` (those of [`run_one`]; a caller that steps
/// the simulation itself, e.g. to check for signals, gets the same object).
pub fn run_metrics(sc: &Scenario, model: &Model, sim: &Simulation) -> Metrics {
    let perturbed = sc.perturbation.joint_indices(model);
    let mut m = metrics::metrics(model, &sim.recording, sc.control.zone_mm, &perturbed);
    m.walk = metrics::walk_metrics(&sim.recording, sc.walk.recovered_mm);
    if let Some(w) = &m.walk {
        m.balance_kept = m.balance_kept && !w.fell;
        m.swing_touchdown_s = w.touchdown_s.first().copied();
    }
    m
}

/// Runs the four controllers of the ablation (baseline, zmp_only, pid, fuzzy) on one scenario,
/// two threads; metrics in `Controller::ALL`'s order.
pub fn run_all(sc: &Scenario, model: &Model, reference: &Arc<Reference>) -> Result<[Metrics; 4]> {
    let run = |c: Controller| run_one(sc, model, Arc::clone(reference), c).map(|x| x.1);
    let (a, b) = std::thread::scope(|s| {
        let h = s.spawn(|| -> Result<(Metrics, Metrics)> {
            Ok((run(Controller::Pid)?, run(Controller::Baseline)?))
        });
        let b = (|| -> Result<(Metrics, Metrics)> {
            Ok((run(Controller::Fuzzy)?, run(Controller::ZmpOnly)?))
        })();
        (
            h.join()
                .map_err(|_| Error::input("simulation", "a simulation thread panicked")),
            b,
        )
    });
    let ((pid, baseline), (fuzzy, zmp_only)) = (a??, b?);
    Ok([baseline, zmp_only, pid, fuzzy])
}

/// The metrics as their stable JSON object (the keys of `run --json`, without the run's
/// identity).
pub fn metrics_json(m: &Metrics) -> Value {
    serde_json::to_value(m).unwrap_or_default()
}

/// The object `halfstep run --json` prints: every metric, `controller`, `halfstep_version`,
/// `scenario`, `scenario_hash`.
pub fn run_json(sc: &Scenario, controller: Controller, m: &Metrics) -> Value {
    let mut v = metrics_json(m);
    v["controller"] = json!(controller.name());
    v["halfstep_version"] = json!(VERSION);
    v["scenario"] = json!(sc.name);
    v["scenario_hash"] = json!(sc.hash());
    v
}

/// The object `halfstep compare --json` prints, from the ablation's metrics in
/// `Controller::ALL`'s order and the fifth controller's (`capture_step`, issue 19): the
/// scenario's identity, one object per controller, the claims (PID vs fuzzy, as the paper's).
pub fn compare_json(sc: &Scenario, all: &[Metrics; 4], capture_step: &Metrics) -> Value {
    let [baseline, zmp_only, pid, fuzzy] = all;
    let c = metrics::claims(pid, fuzzy);
    json!({"halfstep_version": VERSION, "scenario": sc.name, "scenario_hash": sc.hash(),
           "baseline": metrics_json(baseline), "zmp_only": metrics_json(zmp_only),
           "pid": metrics_json(pid), "fuzzy": metrics_json(fuzzy),
           "capture_step": metrics_json(capture_step),
           "claims": serde_json::to_value(c).unwrap_or_default()})
}

/// The five controllers: [`run_all`]'s four and `capture_step`.
pub fn run_five(
    sc: &Scenario,
    model: &Model,
    reference: &Arc<Reference>,
) -> Result<([Metrics; 4], Metrics)> {
    let all = run_all(sc, model, reference)?;
    let cs = run_one(sc, model, Arc::clone(reference), Controller::CaptureStep)?.1;
    Ok((all, cs))
}

/// `compare --json` of a scenario from start to finish: model, reference, the five runs.
pub fn compare(sc: &Scenario) -> Result<Value> {
    let model = sc.build_model()?;
    let reference = reference(sc, &model)?;
    let (all, cs) = run_five(sc, &model, &reference)?;
    Ok(compare_json(sc, &all, &cs))
}
