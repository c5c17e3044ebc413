//! The small-disturbance boundary (issue 11, item 5): the scenario's perturbation scaled over
//! amplitudes, for each lateral/medial sign pattern of the hip and ankle rolls
//! ([`pattern_joints`]: the paper body's 9, 15, 16, 22) and each controller of the ablation, the
//! largest amplitude at which balance is kept and the largest at which the disturbance is *small* (balance kept and the perturbed joints' error
//! diminishing, the paper's footnote 1; [`crate::metrics::Metrics::perturbed_error_diminishing`]).
//!
//! "Largest" is along the amplitude list from its smallest value: the last amplitude before the
//! first one that fails (None when the smallest already fails). A run whose simulation diverges
//! or errs counts as balance lost at that amplitude.
//!
//! Walking on (issue 19): with `timing.steps = N > 1` the boundary runs the five controllers
//! ([`Controller::ALL5`], `capture_step` too) and adds per controller `walk_deg`, the largest
//! amplitude at which all N half-steps complete without a fall, per pattern and overall (the
//! smallest over the four patterns, [`Boundary::walk_deg`]). With N = 1 it is the paper's: the
//! four controllers of the ablation and no walk fields.

use crate::error::{Error, Result};
use crate::experiment;
use crate::gait::Reference;
use crate::model::{Model, Roles};
use crate::scenario::Scenario;
use crate::sim::Controller;
use serde::Serialize;
use std::sync::Arc;

/// The perturbed joints whose signs make a pattern, as a scenario numbers them (index + 1): the
/// support ankle roll, the support hip roll, the swing hip roll and the swing ankle roll of
/// `roles` (the paper body's 9, 15, 16, 22); an error where the model has no legs' roles.
pub fn pattern_joints(roles: &Roles) -> Result<[usize; 4]> {
    let (s, w) = (roles.support_leg()?, roles.swing_leg()?);
    Ok([s.ankle_roll, s.hip_roll, w.hip_roll, w.ankle_roll].map(|i| i + 1))
}

/// The four sign patterns of [`pattern_joints`] that tilt the body laterally or medially: the
/// support ankle and hip roll either way, and the swing leg's twins follow them anatomically
/// (swing hip = −support hip, swing ankle = −support ankle, as the twin map's sign −1 says). The
/// first is the paper scenario's.
pub const PATTERNS: [[f64; 4]; 4] = [
    [1.0, -1.0, 1.0, -1.0],
    [-1.0, 1.0, -1.0, 1.0],
    [1.0, 1.0, -1.0, -1.0],
    [-1.0, -1.0, 1.0, 1.0],
];

/// The default amplitudes: 0.25° to 8° in steps of 0.25°.
pub fn default_amplitudes() -> Vec<f64> {
    (1..=32).map(|k| k as f64 * 0.25).collect()
}

/// One run of the sweep.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Point {
    /// Perturbation amplitude, deg.
    pub amplitude_deg: f64,
    /// Balance kept (a diverged or failed run: false).
    pub balance_kept: bool,
    /// Balance kept and the perturbed error diminishing.
    pub small: bool,
    /// The capture point stayed inside the reachable region over the whole run.
    pub capture_kept: bool,
    /// Norm of the perturbed joints' error at the end, deg (NaN when the run failed).
    pub final_error_deg: f64,
    /// A walk (N > 1 half-steps): the heel strikes reached (0 when the run failed); None for the
    /// single half-step.
    pub steps_completed: Option<usize>,
    /// A walk: all N half-steps completed without a fall; None for the single half-step.
    pub walked: Option<bool>,
}

impl Point {
    /// A run that failed or diverged before it could be measured: balance lost (and, on a walk
    /// of `steps` > 1 half-steps, no step completed).
    fn failed(amplitude_deg: f64, steps: usize) -> Point {
        Point {
            amplitude_deg,
            balance_kept: false,
            small: false,
            capture_kept: false,
            final_error_deg: f64::NAN,
            steps_completed: (steps > 1).then_some(0),
            walked: (steps > 1).then_some(false),
        }
    }
}

/// One controller on one pattern.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Curve {
    /// The controller's name (`baseline`, `zmp_only`, `pid`, `fuzzy`; `capture_step` on a walk).
    pub controller: &'static str,
    /// Largest amplitude at which balance is kept, deg.
    pub balance_deg: Option<f64>,
    /// Largest amplitude at which the disturbance is small, deg.
    pub small_deg: Option<f64>,
    /// Largest amplitude at which the capture point stays inside the reachable region, deg.
    pub capture_deg: Option<f64>,
    /// A walk: largest amplitude at which all N half-steps complete without a fall, deg (None
    /// when not even the smallest does, and always for the single half-step).
    pub walk_deg: Option<f64>,
    /// Every amplitude's run.
    pub points: Vec<Point>,
}

/// One sign pattern.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Pattern {
    /// Signs of joints 9, 15, 16, 22.
    pub signs: [f64; 4],
    /// Baseline, zmp_only, pid, fuzzy (and capture_step on a walk): [`controllers`]' order.
    pub curves: Vec<Curve>,
}

/// The whole table.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Boundary {
    /// The amplitudes swept, deg.
    pub amplitudes_deg: Vec<f64>,
    /// One entry per sign pattern.
    pub patterns: Vec<Pattern>,
    /// Half-steps per run (`timing.steps`; 1: the paper's half-step).
    pub steps: usize,
}

impl Boundary {
    /// A walk: more than one half-step per run.
    pub fn walking(&self) -> bool {
        self.steps > 1
    }

    /// The controllers swept, in order.
    pub fn controllers(&self) -> Vec<&'static str> {
        controllers(self.steps).iter().map(|c| c.name()).collect()
    }

    /// A walk's overall `walk_deg` of one controller: the smallest over the sign patterns (None
    /// when a pattern has none, when the controller was not swept, or for the single half-step).
    pub fn walk_deg(&self, controller: &str) -> Option<f64> {
        if !self.walking() {
            return None;
        }
        let mut out: Option<f64> = None;
        for p in &self.patterns {
            let c = p.curves.iter().find(|c| c.controller == controller)?;
            let w = c.walk_deg?;
            out = Some(out.map_or(w, |o| o.min(w)));
        }
        out
    }
}

/// The controllers a boundary of `steps` half-steps runs: the ablation's four
/// ([`Controller::ALL`]) for the single half-step, all five ([`Controller::ALL5`]) on a walk.
pub fn controllers(steps: usize) -> &'static [Controller] {
    if steps > 1 {
        &Controller::ALL5
    } else {
        &Controller::ALL
    }
}

/// Checks an amplitude list: non-empty, finite, positive, strictly increasing, at most 45°.
pub fn check_amplitudes(a: &[f64], what: &str) -> Result<()> {
    if a.is_empty() {
        return Err(Error::input(what, "expected at least one amplitude"));
    }
    if a.iter().any(|x| !(x.is_finite() && *x > 0.0 && *x <= 45.0)) {
        return Err(Error::input(what, "amplitudes must be in (0, 45] deg"));
    }
    if a.windows(2).any(|w| !(w[1] > w[0])) {
        return Err(Error::input(what, "amplitudes must increase strictly"));
    }
    Ok(())
}

/// The scenario with its perturbation scaled to `amplitude_deg` along `signs`: the
/// [`pattern_joints`] of the paper body (the scenario's body; [`crate::model::paper_roles`]) get
/// sign · amplitude · (their share of the scenario's largest offset; 1 when the scenario does not
/// perturb them); any other perturbed joint is scaled by the same factor.
pub fn perturbed(sc: &Scenario, signs: [f64; 4], amplitude_deg: f64) -> Scenario {
    let pattern = pattern_joints(&crate::model::paper_roles())
        .expect("the paper body's roles name both legs (tested)");
    perturbed_at(sc, pattern, signs, amplitude_deg, &|k| k.parse().ok())
}

/// [`perturbed`] with the pattern's joint numbers given (a model's [`pattern_joints`]) and
/// `number_of` resolving an offset's key to its joint number (a robot's keys may be joint names:
/// `Model::joint_key`). The pattern's joints are written under their numbers.
pub fn perturbed_at(
    sc: &Scenario,
    pattern: [usize; 4],
    signs: [f64; 4],
    amplitude_deg: f64,
    number_of: &dyn Fn(&str) -> Option<usize>,
) -> Scenario {
    let offs = &sc.perturbation.offsets_deg;
    let largest = offs.values().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut out = sc.clone();
    let scale = if largest > 0.0 {
        amplitude_deg / largest
    } else {
        1.0
    };
    for v in out.perturbation.offsets_deg.values_mut() {
        *v *= scale;
    }
    for (j, s) in pattern.iter().zip(signs) {
        let given = offs.iter().find(|(k, _)| number_of(k) == Some(*j));
        let share = match given {
            Some((_, v)) if largest > 0.0 => v.abs() / largest,
            _ => 1.0,
        };
        if let Some((k, _)) = given {
            out.perturbation.offsets_deg.remove(k);
        }
        out.perturbation
            .offsets_deg
            .insert(j.to_string(), s * amplitude_deg * share);
    }
    out
}

/// One run, through [`experiment::run_one`] (the metrics of `run --json`: for the single
/// half-step exactly [`crate::metrics::metrics`]; on a walk `balance_kept` also says it did not
/// fall).
fn one(sc: &Scenario, model: &Model, r: &Arc<Reference>, c: Controller, amp: f64) -> Point {
    let steps = sc.timing.steps;
    match experiment::run_one(sc, model, Arc::clone(r), c) {
        Ok((_, m)) => {
            let walk = m.walk.as_ref().filter(|_| steps > 1);
            Point {
                amplitude_deg: amp,
                balance_kept: m.balance_kept,
                small: m.balance_kept && m.perturbed_error_diminishing,
                capture_kept: m.capture_point_left_region_s.is_none(),
                final_error_deg: m.perturbed_error_final_deg,
                steps_completed: walk.map(|w| w.steps_completed),
                walked: walk.map(|w| w.steps_completed == steps && !w.fell),
            }
        }
        Err(_) => Point::failed(amp, steps),
    }
}

/// The largest amplitude before the first failure of `ok`.
fn last_before_failure(points: &[Point], ok: impl Fn(&Point) -> bool) -> Option<f64> {
    points
        .iter()
        .take_while(|p| ok(p))
        .last()
        .map(|p| p.amplitude_deg)
}

/// Sweeps the four patterns × four controllers (five on a walk, [`controllers`]) ×
/// `amplitudes_deg` on `threads` threads (at least one). The model and the first half-step's
/// reference are built once (the perturbation does not change them; a walk re-solves each later
/// step's reference from its run's own state).
pub fn boundary(sc: &Scenario, amplitudes_deg: &[f64], threads: usize) -> Result<Boundary> {
    boundary_with_progress(sc, amplitudes_deg, threads, &|_, _| {})
}

/// The number of runs of a sweep of the single half-step over `amplitudes` amplitudes
/// (patterns × four controllers × amplitudes).
pub fn runs(amplitudes: usize) -> usize {
    runs_with_steps(amplitudes, 1)
}

/// The number of runs of a sweep of `steps` half-steps per run over `amplitudes` amplitudes
/// (patterns × [`controllers`] × amplitudes).
pub fn runs_with_steps(amplitudes: usize, steps: usize) -> usize {
    PATTERNS.len() * controllers(steps).len() * amplitudes
}

/// [`boundary`], calling `progress(done, total)` after each run (from the worker threads, in
/// completion order; `total` = [`runs_with_steps`] of the scenario's `timing.steps`). The
/// results are the same.
pub fn boundary_with_progress(
    sc: &Scenario,
    amplitudes_deg: &[f64],
    threads: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Boundary> {
    check_amplitudes(amplitudes_deg, "amplitudes")?;
    let model = sc.build_model()?;
    let reference = Arc::new(crate::gait::reference(sc, &model)?);
    let steps = sc.timing.steps;
    let ctls = controllers(steps);
    let pattern = pattern_joints(&model.roles)?;
    let scenarios: Vec<Vec<Scenario>> = PATTERNS
        .iter()
        .map(|s| {
            amplitudes_deg
                .iter()
                .map(|&a| perturbed_at(sc, pattern, *s, a, &|k| model.joint_key(k).map(|i| i + 1)))
                .collect()
        })
        .collect();
    // Every perturbed scenario must still be valid (joint limits are checked at the start).
    for row in &scenarios {
        for s in row {
            s.validate()?;
        }
    }
    let jobs: Vec<(usize, usize, usize)> = (0..PATTERNS.len())
        .flat_map(|p| {
            (0..ctls.len()).flat_map(move |c| (0..amplitudes_deg.len()).map(move |a| (p, c, a)))
        })
        .collect();
    let next = std::sync::atomic::AtomicUsize::new(0);
    let done = std::sync::atomic::AtomicUsize::new(0);
    use std::sync::atomic::Ordering::Relaxed;
    let threads = threads.max(1);
    let results: Vec<Vec<(usize, Point)>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..threads)
            .map(|_| {
                s.spawn(|| {
                    let mut out = Vec::new();
                    loop {
                        let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        let Some(&(p, c, a)) = jobs.get(k) else { break };
                        let pt = one(
                            &scenarios[p][a],
                            &model,
                            &reference,
                            ctls[c],
                            amplitudes_deg[a],
                        );
                        out.push((k, pt));
                        progress(done.fetch_add(1, Relaxed) + 1, jobs.len());
                    }
                    out
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or_default())
            .collect()
    });
    let mut points = vec![None; jobs.len()];
    for (k, pt) in results.into_iter().flatten() {
        points[k] = Some(pt);
    }
    let na = amplitudes_deg.len();
    let patterns = PATTERNS
        .iter()
        .enumerate()
        .map(|(p, signs)| Pattern {
            signs: *signs,
            curves: ctls
                .iter()
                .enumerate()
                .map(|(c, ctl)| {
                    let base = (p * ctls.len() + c) * na;
                    let pts: Vec<Point> = (0..na)
                        .map(|a| {
                            points[base + a].unwrap_or(Point::failed(amplitudes_deg[a], steps))
                        })
                        .collect();
                    Curve {
                        controller: ctl.name(),
                        balance_deg: last_before_failure(&pts, |p| p.balance_kept),
                        small_deg: last_before_failure(&pts, |p| p.small),
                        capture_deg: last_before_failure(&pts, |p| p.capture_kept),
                        walk_deg: if steps > 1 {
                            last_before_failure(&pts, |p| p.walked == Some(true))
                        } else {
                            None
                        },
                        points: pts,
                    }
                })
                .collect(),
        })
        .collect();
    Ok(Boundary {
        amplitudes_deg: amplitudes_deg.to_vec(),
        patterns,
        steps,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The progress callback sees every run once, ending at the total, and does not change
    /// the results.
    #[test]
    fn progress_counts_every_run_without_changing_results() {
        use std::sync::atomic::{AtomicUsize, Ordering};
        let sc = Scenario::paper();
        let (calls, last) = (AtomicUsize::new(0), AtomicUsize::new(0));
        let b = boundary_with_progress(&sc, &[1.0], 2, &|done, total| {
            assert_eq!(total, runs(1));
            calls.fetch_add(1, Ordering::Relaxed);
            last.fetch_max(done, Ordering::Relaxed);
        })
        .unwrap();
        assert_eq!(calls.into_inner(), 16);
        assert_eq!(last.into_inner(), 16);
        assert_eq!(b, boundary(&sc, &[1.0], 1).unwrap());
    }

    #[test]
    fn amplitude_lists_are_checked() {
        assert!(check_amplitudes(&[], "x").is_err());
        assert!(check_amplitudes(&[1.0, 1.0], "x").is_err());
        assert!(check_amplitudes(&[2.0, 1.0], "x").is_err());
        assert!(check_amplitudes(&[-1.0], "x").is_err());
        assert!(check_amplitudes(&[0.5, 1.0, 8.0], "x").is_ok());
    }

    #[test]
    fn perturbation_is_scaled_along_the_pattern() {
        let sc = Scenario::paper();
        let s = perturbed(&sc, PATTERNS[1], 2.5);
        let o = &s.perturbation.offsets_deg;
        assert_eq!([o["9"], o["15"], o["16"], o["22"]], [-2.5, 2.5, -2.5, 2.5]);
        let same = perturbed(&sc, PATTERNS[0], 5.0);
        assert_eq!(same.perturbation, sc.perturbation);
    }

    #[test]
    fn a_diverging_run_counts_as_balance_lost() {
        // An unstable ZMP gain on an ideal sensor: the runs diverge or fall; no panic.
        let mut sc = Scenario::paper();
        sc.sensing = Default::default();
        for r in sc.control.zmp_pid.kp.iter_mut() {
            (r.max, r.initial) = (50.0, 50.0);
        }
        let b = boundary(&sc, &[1.0], 2).unwrap();
        for p in &b.patterns {
            for c in p.curves.iter().filter(|c| c.controller != "baseline") {
                assert_eq!(c.balance_deg, None, "{}", c.controller);
                assert!(!c.points[0].balance_kept);
            }
        }
    }

    /// `walk_deg` per pattern is the last walked amplitude before the first that does not walk;
    /// overall the smallest over the patterns, None when one pattern has none.
    #[test]
    fn walk_deg_overall_is_the_smallest_over_the_patterns() {
        let p = |a, w: bool| Point {
            walked: Some(w),
            steps_completed: Some(if w { 2 } else { 1 }),
            ..Point::failed(a, 2)
        };
        let curve = |controller, pts: Vec<Point>| Curve {
            controller,
            balance_deg: None,
            small_deg: None,
            capture_deg: None,
            walk_deg: last_before_failure(&pts, |p| p.walked == Some(true)),
            points: pts,
        };
        let pattern = |signs, a: [bool; 3], b: [bool; 3]| Pattern {
            signs,
            curves: vec![
                curve("pid", (0..3).map(|k| p(k as f64 + 1.0, a[k])).collect()),
                curve("fuzzy", (0..3).map(|k| p(k as f64 + 1.0, b[k])).collect()),
            ],
        };
        let mut b = Boundary {
            amplitudes_deg: vec![1.0, 2.0, 3.0],
            patterns: vec![
                pattern(PATTERNS[0], [true, true, true], [true, false, true]),
                pattern(PATTERNS[1], [true, true, false], [true, true, true]),
            ],
            steps: 2,
        };
        assert_eq!(b.patterns[0].curves[1].walk_deg, Some(1.0));
        assert_eq!(b.patterns[1].curves[0].walk_deg, Some(2.0));
        assert_eq!(b.walk_deg("pid"), Some(2.0));
        assert_eq!(b.walk_deg("fuzzy"), Some(1.0));
        assert_eq!(b.walk_deg("baseline"), None);
        b.patterns[1].curves[1].walk_deg = None;
        assert_eq!(b.walk_deg("fuzzy"), None);
        b.steps = 1;
        assert_eq!(b.walk_deg("pid"), None);
        assert_eq!(controllers(1), &Controller::ALL);
        assert_eq!(controllers(4), &Controller::ALL5);
        assert_eq!(runs_with_steps(3, 4), 60);
        assert_eq!(runs(3), 48);
    }

    #[test]
    fn largest_is_before_the_first_failure() {
        let p = |a, ok| Point {
            amplitude_deg: a,
            balance_kept: ok,
            small: false,
            capture_kept: false,
            final_error_deg: 0.0,
            steps_completed: None,
            walked: None,
        };
        let pts = [p(1.0, true), p(2.0, true), p(3.0, false), p(4.0, true)];
        assert_eq!(last_before_failure(&pts, |p| p.balance_kept), Some(2.0));
        assert_eq!(last_before_failure(&pts, |p| p.small), None);
    }
}
