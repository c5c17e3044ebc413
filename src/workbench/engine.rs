//! The workbench's re-simulation (issue 20 items 2–3): [`Engine`] holds the model and reference
//! (solved again only when what they depend on changed) and each regulator's last run with its
//! checkpoints, so that a control edit resumes each run at the first sample it changes
//! ([`Simulation::resume`]; a run the edit cannot change is kept as it is). [`Worker`] runs it
//! on a background thread: the UI posts the latest scenario (a newer post replaces a pending
//! one, so a drag never queues stale edits) and takes the answer when it is there.

use super::state::RunResult;
use crate::dynamics::Data;
use crate::gait::{self, Reference};
use crate::metrics;
use crate::model::Model;
use crate::scenario::{LocalKind, Scenario};
use crate::sim::{Balance, Controller, Previous, Resume, Simulation, Snapshot};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::Instant;

/// A checkpoint every this many samples (a resumed run replays at most this many samples that
/// the edit did not change; each costs a copy of the state, ~50 per half-step).
pub const CHECKPOINT_EVERY: usize = 10;

/// One regulator's last run, to resume from.
struct Last {
    /// The scenario it ran (its local regulator set to the run's).
    sc: Scenario,
    result: RunResult,
    checkpoints: Vec<Snapshot>,
}

/// What one re-simulation gives.
#[derive(Clone)]
pub struct Sims {
    /// The model both runs used.
    pub model: Arc<Model>,
    /// The reference both runs used.
    pub reference: Arc<Reference>,
    /// Its hash key ([`crate::sweep::reference_key`]).
    pub ref_key: Option<u64>,
    /// The reference's start of double support.
    pub planned_touchdown: usize,
    /// The scenario's regulator's run.
    pub main: RunResult,
    /// The other regulator's run (None when it failed).
    pub other: Option<RunResult>,
    /// Per run (main, other): the sample it was resumed from (None: it stood unchanged).
    pub resumed_at: [Option<usize>; 2],
    /// Time spent on the model and the reference solve when this re-simulation needed a new
    /// one (the first, a body or gait edit), ms; None when it reused them.
    pub reference_ms: Option<f64>,
}

/// The model, the reference and the two runs' caches.
#[derive(Default)]
pub struct Engine {
    model: Option<Arc<Model>>,
    reference: Option<Arc<Reference>>,
    ref_key: Option<u64>,
    planned_touchdown: usize,
    /// The last PID and fuzzy runs.
    last: [Option<Last>; 2],
}

/// `sc` with `controller`'s local regulator.
pub(super) fn with_local(sc: &Scenario, controller: Controller) -> Scenario {
    let mut s = sc.clone();
    if let Some(k) = controller.local() {
        s.control.local = k;
    }
    s
}

/// Runs the half-step of `sc` with `controller` from the start, or (forked) with `base` up to
/// the fork sample and `sc`'s control from there on: the simulation at its end and the error
/// that stopped it.
pub(super) fn run_controller(
    model: &Arc<Model>,
    reference: &Arc<Reference>,
    sc: &Scenario,
    controller: Controller,
    fork: Option<&(usize, Scenario)>,
) -> crate::Result<(Simulation, Option<String>)> {
    let sc = with_local(sc, controller);
    let mut sim;
    match fork {
        Some((at, base)) if *at > 0 => {
            let b = with_local(base, controller);
            sim = Simulation::with_reference(&b, (**model).clone(), reference.clone(), controller)?;
            while !sim.done() && sim.sample() < *at {
                sim.step()?;
            }
            sim.retune(&sc)?;
        }
        _ => {
            sim =
                Simulation::with_reference(&sc, (**model).clone(), reference.clone(), controller)?;
        }
    }
    let error = sim.run().err().map(|e| e.to_string());
    Ok((sim, error))
}

/// The metrics of the baseline and zmp_only runs of `sc` (forked like the regulators' runs),
/// or for each the message of the error that refused it.
pub(super) fn ablation_of(
    model: &Arc<Model>,
    reference: &Arc<Reference>,
    sc: &Scenario,
    fork: Option<&(usize, Scenario)>,
) -> super::app::Ablation {
    let perturbed = sc.perturbation.joint_indices(model);
    let one = |c: Controller| {
        run_controller(model, reference, sc, c, fork)
            .map(|(sim, _)| metrics::metrics(model, &sim.recording, sc.control.zone_mm, &perturbed))
            .map_err(|e| e.to_string())
    };
    [one(Controller::Baseline), one(Controller::ZmpOnly)]
}

impl Engine {
    /// The result of a finished simulation: metrics, zone exit, loss of balance, touch-downs.
    fn result(
        &self,
        sc: &Scenario,
        kind: LocalKind,
        rec: crate::sim::Recording,
        balance: Balance,
        error: Option<String>,
    ) -> RunResult {
        let model = self.model.clone().expect("a model");
        let perturbed = sc.perturbation.joint_indices(&model);
        let m = metrics::metrics(&model, &rec, sc.control.zone_mm, &perturbed);
        let zone = sc.control.zone_mm * 1e-3;
        let left_zone = rec.zmp.iter().zip(&rec.zmp_ref).position(|(a, r)| {
            (a[0] - r[0]).abs() > zone || (a[1] - r[1]).abs() > zone || !a[0].is_finite()
        });
        let lost = rec.balance.iter().position(|b| !matches!(b, Balance::Kept));
        // Touch-down: where the swing sole reaches the ground (the run ends there, see
        // `timing.end_at_touchdown`), as the metrics found it; planned: the reference's.
        let double_support = m
            .swing_touchdown_s
            .and_then(|t| rec.t.iter().position(|&ti| ti == t));
        let double_support_ref = Some(self.planned_touchdown).filter(|&i| i < rec.len());
        RunResult {
            kind,
            model,
            balance,
            rec,
            metrics: m,
            left_zone,
            lost,
            double_support,
            double_support_ref,
            error,
        }
    }

    /// One regulator's run of `sc`: resumed from its last run where that is the same model and
    /// reference and no fork is set, else from the start. Returns the result and the sample it
    /// started from (None: the last run stands unchanged); None when `cancel` said so (checked
    /// every 32 samples; the last run is kept then).
    fn simulate_kind(
        &self,
        sc: &Scenario,
        kind: LocalKind,
        fork: Option<&(usize, Scenario)>,
        last: &mut Option<Last>,
        cancel: &(dyn Fn() -> bool + Sync),
    ) -> crate::Result<Option<(RunResult, Option<usize>)>> {
        let (Some(model), Some(reference)) = (&self.model, &self.reference) else {
            return Err(crate::Error::input("simulation", "no model"));
        };
        let controller = Controller::from(kind);
        if fork.is_some() {
            *last = None;
            let (mut sim, error) = run_controller(model, reference, sc, controller, fork)?;
            let rec = std::mem::take(&mut sim.recording);
            return Ok(Some((
                self.result(sc, kind, rec, sim.balance(), error),
                Some(0),
            )));
        }
        let sck = with_local(sc, controller);
        let (mut sim, kept, before) = match last.take() {
            Some(l) => {
                let prev = Previous {
                    scenario: &l.sc,
                    recording: &l.result.rec,
                    complete: l.result.error.is_none(),
                    checkpoints: &l.checkpoints,
                };
                match Simulation::resume(
                    &sck,
                    (**model).clone(),
                    reference.clone(),
                    controller,
                    prev,
                )? {
                    Resume::Unchanged => {
                        let mut l = l;
                        if l.sc.control.zone_mm != sck.control.zone_mm {
                            let r = &mut l.result;
                            let rec = std::mem::take(&mut r.rec);
                            let error = r.error.take();
                            *r = self.result(sc, kind, rec, r.balance, error);
                        }
                        l.sc = sck;
                        let result = l.result.clone();
                        *last = Some(l);
                        return Ok(Some((result, None)));
                    }
                    Resume::From { sim, .. } => {
                        let at = sim.sample();
                        let kept = l.checkpoints.iter().filter(|c| c.sample() < at);
                        let kept = kept.cloned().collect();
                        (*sim, kept, Some(l))
                    }
                }
            }
            None => (
                Simulation::with_reference(&sck, (**model).clone(), reference.clone(), controller)?,
                Vec::new(),
                None,
            ),
        };
        let at = sim.sample();
        sim.keep_checkpoints(CHECKPOINT_EVERY);
        // `Simulation::run`, with a look at `cancel` now and then.
        let error = loop {
            if sim.done() {
                break None;
            }
            if sim.sample().is_multiple_of(32) && cancel() {
                *last = before;
                return Ok(None);
            }
            if let Err(e) = sim.step() {
                break Some(e.to_string());
            }
        };
        let mut checkpoints = kept;
        checkpoints.extend(sim.take_checkpoints());
        let rec = std::mem::take(&mut sim.recording);
        let result = self.result(sc, kind, rec, sim.balance(), error);
        *last = Some(Last {
            sc: sck,
            result: result.clone(),
            checkpoints,
        });
        Ok(Some((result, Some(at))))
    }

    /// Re-simulates `sc` (both regulators, one thread each), forked when `fork` is set. The
    /// error is the status line's text; None when `cancel` stopped it (a newer edit
    /// superseded it).
    pub fn simulate(
        &mut self,
        sc: &Scenario,
        fork: Option<&(usize, Scenario)>,
        cancel: &(dyn Fn() -> bool + Sync),
    ) -> Result<Option<Sims>, String> {
        sc.validate().map_err(|e| e.to_string())?;
        let key = crate::sweep::reference_key(sc);
        let mut reference_ms = None;
        if key.is_none() || key != self.ref_key || self.model.is_none() {
            let t0 = std::time::Instant::now();
            let m = sc.build_model().map_err(|e| e.to_string())?;
            let r = gait::reference(sc, &m).map_err(|e| e.to_string())?;
            self.planned_touchdown =
                crate::pose::touchdown_sample(&m, &mut Data::new(&m), &r.q).unwrap_or(r.len - 1);
            self.model = Some(Arc::new(m));
            self.reference = Some(Arc::new(r));
            self.ref_key = key;
            self.last = [None, None];
            reference_ms = Some(t0.elapsed().as_secs_f64() * 1e3);
        }
        let kind = sc.control.local;
        let other_kind = match kind {
            LocalKind::Pid => LocalKind::Fuzzy,
            LocalKind::Fuzzy => LocalKind::Pid,
        };
        let mut last = std::mem::take(&mut self.last);
        let [pid, fuzzy] = &mut last;
        let (lm, lo) = match kind {
            LocalKind::Pid => (pid, fuzzy),
            LocalKind::Fuzzy => (fuzzy, pid),
        };
        // The two regulators are independent: one thread each (on this 2-core machine this
        // halves a full re-simulation).
        let (main, other) = {
            let me = &*self;
            std::thread::scope(|s| {
                let h = s.spawn(move || me.simulate_kind(sc, other_kind, fork, lo, cancel));
                let main = me.simulate_kind(sc, kind, fork, lm, cancel);
                (main, h.join().ok().and_then(|r| r.ok()))
            })
        };
        self.last = last;
        let Some((main, at_main)) = main.map_err(|e| e.to_string())? else {
            return Ok(None);
        };
        let (other, at_other) = match other {
            Some(Some((r, at))) => (Some(r), at),
            Some(None) => return Ok(None),
            None => (None, Some(0)),
        };
        Ok(Some(Sims {
            model: self.model.clone().expect("a model"),
            reference: self.reference.clone().expect("a reference"),
            ref_key: self.ref_key,
            planned_touchdown: self.planned_touchdown,
            main,
            other,
            resumed_at: [at_main, at_other],
            reference_ms,
        }))
    }
}

/// A re-simulation asked of the worker.
pub(super) struct Job {
    /// Its number (later posts have larger ones).
    pub seq: u64,
    /// The scenario to simulate.
    pub sc: Scenario,
    /// The fork, if any.
    pub fork: Option<(usize, Scenario)>,
}

/// A finished re-simulation.
pub(super) struct Done {
    /// The job's number.
    pub seq: u64,
    /// The runs, or the status line's error.
    pub result: Result<Sims, String>,
    /// Its time, ms (both regulators).
    pub ms: f64,
}

#[derive(Default)]
struct Slot {
    job: Option<Job>,
    busy: bool,
    done: Option<Done>,
    quit: bool,
}

struct Shared {
    slot: Mutex<Slot>,
    cv: Condvar,
    /// A running job numbered below this stops (see [`Worker::supersede`]).
    stop_below: AtomicU64,
}

/// The background re-simulation thread (see the module's header).
pub struct Worker {
    shared: Arc<Shared>,
    handle: Option<std::thread::JoinHandle<()>>,
}

impl Worker {
    /// Starts the thread on `engine`; `wake` is called after each finished job (the window's
    /// redraw request).
    pub(super) fn start(engine: Arc<Mutex<Engine>>, wake: Option<super::app::Waker>) -> Worker {
        let shared = Arc::new(Shared {
            slot: Mutex::new(Slot::default()),
            cv: Condvar::new(),
            stop_below: AtomicU64::new(0),
        });
        let sh = shared.clone();
        let handle = std::thread::Builder::new()
            .name("halfstep-resim".into())
            .spawn(move || {
                loop {
                    let job = {
                        let mut s = sh.slot.lock().unwrap_or_else(|e| e.into_inner());
                        while s.job.is_none() && !s.quit {
                            s = sh.cv.wait(s).unwrap_or_else(|e| e.into_inner());
                        }
                        if s.quit {
                            return;
                        }
                        s.busy = true;
                        s.job.take().expect("a job")
                    };
                    let t0 = Instant::now();
                    let stop = || sh.stop_below.load(Ordering::Relaxed) > job.seq;
                    let result = engine.lock().unwrap_or_else(|e| e.into_inner()).simulate(
                        &job.sc,
                        job.fork.as_ref(),
                        &stop,
                    );
                    let result = match result {
                        Ok(Some(s)) => Ok(s),
                        Err(e) => Err(e),
                        Ok(None) => {
                            // Superseded: the newer job is waiting in the slot.
                            sh.slot.lock().unwrap_or_else(|e| e.into_inner()).busy = false;
                            sh.cv.notify_all();
                            continue;
                        }
                    };
                    let done = Done {
                        seq: job.seq,
                        result,
                        ms: t0.elapsed().as_secs_f64() * 1e3,
                    };
                    {
                        let mut s = sh.slot.lock().unwrap_or_else(|e| e.into_inner());
                        s.done = Some(done);
                        s.busy = false;
                    }
                    sh.cv.notify_all();
                    if let Some(w) = &wake {
                        w();
                    }
                }
            })
            .expect("a thread");
        Worker {
            shared,
            handle: Some(handle),
        }
    }

    /// Asks for a re-simulation; a job not yet started is replaced (only the latest runs).
    pub(super) fn post(&self, job: Job) {
        let mut s = self.shared.slot.lock().unwrap_or_else(|e| e.into_inner());
        s.job = Some(job);
        drop(s);
        self.shared.cv.notify_all();
    }

    /// Stops the running job if it is older than the one waiting (a drag ended: its last value
    /// is the one to show, and the value being simulated is stale).
    pub(super) fn supersede(&self) {
        let s = self.shared.slot.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(j) = &s.job {
            self.shared.stop_below.fetch_max(j.seq, Ordering::Relaxed);
        }
    }

    /// The latest finished job, if one finished since the last call.
    pub(super) fn take(&self) -> Option<Done> {
        self.shared
            .slot
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .done
            .take()
    }

    /// A job is waiting or running.
    pub(super) fn pending(&self) -> bool {
        let s = self.shared.slot.lock().unwrap_or_else(|e| e.into_inner());
        s.job.is_some() || s.busy
    }

    /// Waits until no job is waiting or running; then the latest finished one.
    pub(super) fn wait(&self) -> Option<Done> {
        let mut s = self.shared.slot.lock().unwrap_or_else(|e| e.into_inner());
        while s.job.is_some() || s.busy {
            s = self.shared.cv.wait(s).unwrap_or_else(|e| e.into_inner());
        }
        s.done.take()
    }
}

impl Drop for Worker {
    fn drop(&mut self) {
        self.shared
            .slot
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .quit = true;
        self.shared.cv.notify_all();
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}
