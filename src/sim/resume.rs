//! Resuming a run after a control edit (issue 20, item 2): the first sample the edit changes,
//! found by replaying the new regulators along the previous recording, and the run resumed from
//! the last checkpoint at or before it.
//!
//! Why it is exact: a sample's row and the state after it depend on the control section only
//! through the regulators' outputs (Δu_ZMP, Δu_local, twins applied) and the recorded gains. The
//! replay feeds the new regulators the previous run's inputs (its sensed ZMP and ZMP reference,
//! q_ref − q) sample by sample; while their outputs are bit-identical to the recorded ones, so
//! are u, the physics, and hence the next sample's inputs. The first sample where an output
//! differs is the first the edit changes; every row before it is the previous run's. The
//! regulators the replay holds at a checkpoint are the ones a full run of the edited scenario
//! has there, so the snapshot (the state) with them in place goes on as that full run does.
//! `tests/resume_equivalence.rs` checks the whole recording bit for bit against a full run.
//!
//! Not resumed (run from sample 0): an edit outside `control`, a change of the gain layout
//! (joint lists), the `capture_step` controller (its swing-leg term is not replayed), and a walk
//! with a double-support phase (its joint PD is not replayed).

use super::step::{push_gains, regulate};
use super::*;

/// The local regulator that `controller` runs, fresh (a step's start).
pub(super) fn new_local(sc: &Scenario, controller: Controller) -> Result<LocalRegulator> {
    Ok(match controller.local() {
        None => LocalRegulator::Off,
        Some(LocalKind::Pid) => LocalRegulator::Pid(LocalPid::new(&sc.control)?),
        Some(LocalKind::Fuzzy) => LocalRegulator::Fuzzy(Box::new(FuzzyLocal::new(sc, None)?)),
    })
}

/// The control-dependent part of the state: the regulators and the zone test.
#[derive(Clone, Debug)]
struct Regs {
    zmp: ZmpRegulator,
    local: LocalRegulator,
    zone: ZoneTest,
}

impl Regs {
    /// As a step starts them.
    fn new(sc: &Scenario, controller: Controller) -> Result<Regs> {
        Ok(Regs {
            zmp: ZmpRegulator::new(&sc.control)?,
            local: new_local(sc, controller)?,
            zone: ZoneTest::new(&sc.control),
        })
    }
}

/// The previous run that [`Simulation::resume`] starts from.
#[derive(Clone, Copy, Debug)]
pub struct Previous<'a> {
    /// The scenario it ran (with the same controller's local regulator).
    pub scenario: &'a Scenario,
    /// Its recording.
    pub recording: &'a Recording,
    /// It ran to its end without an error (an error stops a run before its next row).
    pub complete: bool,
    /// Its snapshots ([`Simulation::keep_checkpoints`], [`Simulation::take_checkpoints`]).
    pub checkpoints: &'a [Snapshot],
}

/// What [`Simulation::resume`] found.
pub enum Resume {
    /// No sample of the previous run changes: it stands as it is (its end state included).
    Unchanged,
    /// The edited run, at the last checkpoint at or before `first_changed` (sample 0 when
    /// nothing could be reused), with the previous run's rows before it; `run()` finishes it.
    From {
        /// The simulation, ready to go on.
        sim: Box<Simulation>,
        /// The first sample whose row the edit changes.
        first_changed: usize,
    },
}

/// Whether `a` and `b` differ in their control section only.
fn control_only(a: &Scenario, b: &Scenario) -> bool {
    let mut x = a.clone();
    x.control = b.control.clone();
    x == *b
}

fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

/// The replay: the first sample whose recorded outputs the new regulators do not reproduce
/// (the recording's length when none), and the last checkpoint at or before it with the
/// regulators the edited run has there.
fn first_changed(
    sc: &Scenario,
    controller: Controller,
    prev: &Previous,
) -> Result<(usize, Option<(usize, Regs)>)> {
    let rec = prev.recording;
    let cps = prev.checkpoints;
    let len = rec.len();
    let mut regs = Regs::new(sc, controller)?;
    let zmp_on = controller.zmp();
    let n_local = sc.control.local_joints.len();
    let ng = rec.gain_names.len();
    let mut gains = Vec::with_capacity(ng);
    let mut saved = None;
    let mut k = 0;
    let nv = rec.nv;
    let (mut du_zmp, mut du_loc, mut buf) = (vec![0.0; nv], vec![0.0; nv], RegBuf::new(nv));
    for i in 0..len {
        if i > 0 && rec.step_of[i] != rec.step_of[i - 1] {
            // The support exchange starts fresh regulators.
            regs = Regs::new(sc, controller)?;
        }
        while k < cps.len() && cps[k].sample() <= i {
            if cps[k].sample() == i {
                saved = Some((k, regs.clone()));
            }
            k += 1;
        }
        du_zmp.fill(0.0);
        du_loc.fill(0.0);
        if regulate(
            (&mut regs.zone, &mut regs.zmp, &mut regs.local),
            zmp_on,
            &sc.control.twins,
            (rec.zmp_ref[i], rec.zmp_sensed[i]),
            (rec.row(&rec.q_ref, i), rec.row(&rec.q, i)),
            (&mut du_zmp, &mut du_loc),
            &mut buf,
        )
        .is_err()
        {
            // The fuzzy regulator failed here: the edited run stops at this sample.
            return Ok((i, saved));
        }
        for d in du_loc.iter_mut() {
            // As the run adds the (here zero) swing term: −0.0 + 0.0 is +0.0.
            *d += 0.0;
        }
        gains.clear();
        push_gains(&mut gains, zmp_on, &regs.zmp, &regs.local, n_local);
        if !same_bits(&du_zmp, rec.row(&rec.du_zmp, i))
            || !same_bits(&du_loc, rec.row(&rec.du_local, i))
            || !same_bits(&gains, &rec.gains[i * ng..(i + 1) * ng])
        {
            return Ok((i, saved));
        }
    }
    // A checkpoint at the recording's end (the previous run stopped there with an error).
    if let Some(c) = cps[k.min(cps.len())..]
        .iter()
        .position(|c| c.sample() == len)
    {
        let c = k + c;
        if len > 0 && cps[c].state.step_start == len {
            regs = Regs::new(sc, controller)?;
        }
        saved = Some((c, regs));
    }
    Ok((len, saved))
}

impl Simulation {
    /// The run of `sc` (an edit of `prev`'s scenario) with `controller`, on the model and
    /// reference `prev` ran on, resumed from `prev`'s last checkpoint before the first sample
    /// the edit changes. The result is bit for bit the run [`Simulation::with_reference`] then
    /// `run` gives (tested); see the module's header for why, and for what is not resumed.
    pub fn resume(
        sc: &Scenario,
        model: Model,
        reference: Arc<Reference>,
        controller: impl Into<Controller>,
        prev: Previous,
    ) -> Result<Resume> {
        let controller = controller.into();
        let fresh = || Simulation::with_reference(sc, model, reference, controller).map(Box::new);
        let from = |sim, first_changed| Ok(Resume::From { sim, first_changed });
        if controller == Controller::CaptureStep
            || (sc.timing.steps > 1 && sc.walk.double_support.duration_s > 0.0)
            || !control_only(prev.scenario, sc)
            || gain_names(sc) != prev.recording.gain_names
        {
            return from(fresh()?, 0);
        }
        let (first, at) = first_changed(sc, controller, &prev)?;
        if first == prev.recording.len() && prev.complete {
            return Ok(Resume::Unchanged);
        }
        let mut sim = fresh()?;
        let Some((k, regs)) = at else {
            return from(sim, first);
        };
        let snap = &prev.checkpoints[k];
        if snap.sample() > 0 {
            sim.recording
                .extend_from_prefix(prev.recording, snap.rec_len);
            sim.recording.steps = prev.recording.steps[..=snap.state.step].to_vec();
            sim.restore_state(snap)?;
            sim.st.zmp_reg = regs.zmp;
            sim.st.local = regs.local;
            sim.st.zone = regs.zone;
        } else {
            // Sample 0 of a fresh run: its regulators are the replay's there already.
            drop(regs);
        }
        from(sim, first)
    }
}
