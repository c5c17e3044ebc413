//! The stepwise simulation of the perturbed half-step (Eq. 1): `u = u_ref + Δu_ZMP + Δu_local`
//! at every sample, forward dynamics with the actuators and the held support foot, and a
//! [`Recording`] of every sample.
//!
//! Per sample tᵢ: the ZMP at tᵢ (the ground reaction under the control of the previous sample),
//! read through the sensor model (`[sensing]`: low-pass, delay, noise), gives ΔZMP; the regulators update; over the sample the
//! corrections Δu_ZMP + Δu_local are held and u_ref is interpolated linearly to the next sample's
//! value (a known feed-forward; `step.rs`, `integrate`) while the integrator advances (RK4 or semi-implicit Euler, `substeps` steps); the new ZMP and
//! the balance state are evaluated. While the ZMP is strictly inside the sole, the held joints
//! (`Roles::held`: the ground and toe joints, the paper body's 1–6) are held exactly (hybrid
//! ABA). When it reaches the edge, the ground joint whose axis runs along that edge (roll or
//! pitch, `Roles::ground`) is freed about a pivot on the edge: the run reports "balance lost at
//! t = …" and goes on until the foot has tipped 20° ("fell") or the half-step ends. A non-finite
//! or runaway state stops the run with "diverged at t = …".

mod double_support;
mod local;
mod recording;
mod resume;
mod step;
mod walking;

pub use local::{FuzzyLocal, LocalRegulator, fuzzy_inputs, gain_names, load_fis};
pub use recording::{Fall, Recording, StepInfo};
pub use resume::{Previous, Resume};
pub use walking::CaptureStepState;

use crate::control::{LocalPid, ScheduledGain, ZmpRegulator, ZoneTest, apply_twins};
use crate::dynamics::{self, Data, JointSet, Polygon};
use crate::error::{Error, Result};
use crate::fuzzy::{Evaluator, Fis};
use crate::gait::{self, Reference};
use crate::model::Model;
use crate::scenario::{LocalKind, Method, Scenario};
use crate::sensing::ZmpSensor;
use crate::spatial::{Se3, V3};
use std::fmt::Write as _;
use std::sync::Arc;

/// The balance state at a sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Balance {
    /// The support foot is flat and held; the ZMP is inside the sole.
    Kept,
    /// The foot tips about an edge since `since_s` (freed ground joint index).
    Tipping {
        /// When the ZMP reached the edge, s.
        since_s: f64,
        /// The freed ground joint's index (`Roles::ground`'s roll or pitch joint: the paper
        /// body's 0 or 1).
        joint: usize,
    },
    /// The foot has tipped beyond 20°: the fall is evident.
    Fallen {
        /// When balance was lost, s.
        lost_s: f64,
        /// When the tilt passed 20°, s.
        at_s: f64,
    },
    /// The support foot, tipping about an edge, left the ground: the ground would have to pull on
    /// it to hold it (the vertical reaction is not positive), which a unilateral contact cannot (a
    /// fall). A flat foot pulled off is [`Balance::Diverged`] (a runaway state).
    LiftOff {
        /// When balance was lost (the foot began to tip), s.
        lost_s: f64,
        /// When the foot left the ground, s.
        at_s: f64,
    },
    /// The state became non-finite or ran away.
    Diverged {
        /// When, s.
        at_s: f64,
    },
}

/// Which terms of Eq. 1 run: the ablation of issue 11. `u = u_ref` (baseline), `+ Δu_ZMP`
/// (zmp_only), `+ Δu_local` with the PID or the fuzzy local regulator.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Controller {
    /// u_ref only: no regulator at all.
    Baseline,
    /// u_ref + Δu_ZMP (Table 1), no local regulator.
    ZmpOnly,
    /// u_ref + Δu_ZMP + the local PID (Table 2).
    Pid,
    /// u_ref + Δu_ZMP + the fuzzy local regulator (Eqs. 5–6).
    Fuzzy,
    /// Beyond the paper (issue 19): `Pid` plus capture-point feedback on the ZMP reference,
    /// step adjustment and swing-leg tracking (scenario `[walk.capture_step]`).
    CaptureStep,
}

impl Controller {
    /// All four, in the order the tables show them.
    pub const ALL: [Controller; 4] = [
        Controller::Baseline,
        Controller::ZmpOnly,
        Controller::Pid,
        Controller::Fuzzy,
    ];
    /// The four of the paper's ablation and the fifth, `capture_step`.
    pub const ALL5: [Controller; 5] = [
        Controller::Baseline,
        Controller::ZmpOnly,
        Controller::Pid,
        Controller::Fuzzy,
        Controller::CaptureStep,
    ];
    /// The stable name (JSON keys, CLI): `baseline`, `zmp_only`, `pid`, `fuzzy`, `capture_step`.
    pub fn name(self) -> &'static str {
        match self {
            Controller::Baseline => "baseline",
            Controller::ZmpOnly => "zmp_only",
            Controller::Pid => "pid",
            Controller::Fuzzy => "fuzzy",
            Controller::CaptureStep => "capture_step",
        }
    }
    /// The local regulator it runs, if any.
    pub fn local(self) -> Option<LocalKind> {
        match self {
            Controller::Pid | Controller::CaptureStep => Some(LocalKind::Pid),
            Controller::Fuzzy => Some(LocalKind::Fuzzy),
            _ => None,
        }
    }
    /// Whether Δu_ZMP runs.
    pub fn zmp(self) -> bool {
        !matches!(self, Controller::Baseline)
    }
}

impl From<LocalKind> for Controller {
    fn from(k: LocalKind) -> Controller {
        match k {
            LocalKind::Pid => Controller::Pid,
            LocalKind::Fuzzy => Controller::Fuzzy,
        }
    }
}

/// The state that a snapshot holds (everything but the recording).
#[derive(Clone, Debug)]
struct State {
    i: usize,
    q: Vec<f64>,
    v: Vec<f64>,
    zmp_reg: ZmpRegulator,
    local: LocalRegulator,
    balance: Balance,
    zmp_meas: [f64; 2],
    /// Δu_ZMP runs (not in the baseline).
    zmp_on: bool,
    sensor: ZmpSensor,
    zone: ZoneTest,
    /// What the sensor gave for the current sample's true ZMP.
    zmp_sensed: [f64; 2],
    pivot: Option<V3>,
    stopped: bool,
    /// The sample at which the swing foot reached the ground (the run ends after recording it).
    touchdown: Option<usize>,
    /// The current step (0-based) and its first sample.
    step: usize,
    step_start: usize,
    /// The current step's reference (the first: [`Simulation::reference`]).
    step_ref: Arc<Reference>,
    /// The current step's frame in the world.
    frame: crate::walk::Frame,
    /// The walk-level fall (trunk tilt, CoM height, landing slip), once found.
    fell: Option<Fall>,
    /// The capture_step controller's re-planning state.
    capture: Option<CaptureStepState>,
    /// A double-support phase in progress (`walk.double_support`).
    ds: Option<double_support::DsState>,
}

/// A cheap copy of a simulation at a sample, to fork from: the state, and what the next sample
/// reads of the last measurement (the CoM, its velocity, the link poses), so that a run
/// restored to it goes on bit for bit as the original did.
#[derive(Clone, Debug)]
pub struct Snapshot {
    state: State,
    rec_len: usize,
    com: V3,
    com_vel: V3,
    /// The links' world poses of the last measurement (the support polygon of a tipping foot
    /// and the swing sole's height are read from them at the next sample).
    frames: Vec<Se3>,
    /// A checkpoint ([`Simulation::keep_checkpoints`]): the local regulator is left out (a
    /// resumed run puts the replayed one in), so only [`Simulation::resume`] restores it.
    checkpoint: bool,
}

impl Snapshot {
    /// The sample index it was taken at.
    pub fn sample(&self) -> usize {
        self.state.i
    }
}

/// The stepwise simulation.
pub struct Simulation {
    /// The scenario it runs.
    pub scenario: Scenario,
    base_model: Model,
    model: Model,
    /// The reference half-step (shared between forks and between the two regulators).
    pub reference: Arc<Reference>,
    data: Data,
    st: State,
    /// Every sample so far.
    pub recording: Recording,
    n: usize,
    k: [Vec<f64>; 4],
    tmp_q: Vec<f64>,
    tmp_v: Vec<f64>,
    tau: Vec<f64>,
    u: Vec<f64>,
    /// The per-joint buffers of one sample (`step.rs`), reused from sample to sample.
    scratch: Scratch,
    sole: Polygon,
    com: V3,
    com_vel: V3,
    /// Which terms of Eq. 1 run.
    controller: Controller,
    /// Slope of u_ref over the current sample, per s.
    u_slope: Vec<f64>,
    /// Time into the sample at which the ZMP is measured (the sample's end).
    s_meas: f64,
    /// The re-rooting map for the support exchange (built at the first heel strike).
    reroot: Option<crate::walk::Reroot>,
    /// Scratch workspace of the capture_step controller (re-planning, feed-forward).
    data_ff: Data,
    /// Take a [`Snapshot`] before every sample whose index is a multiple of this (0: none);
    /// see [`Simulation::keep_checkpoints`].
    checkpoint_every: usize,
    /// The snapshots taken so far, in sample order.
    checkpoints: Vec<Snapshot>,
}

/// The per-joint work buffers of one sample, each of the model's `nv()`: allocated once with the
/// simulation, so that [`Simulation::step`] does not allocate.
#[derive(Clone, Debug, Default)]
struct Scratch {
    /// The sample's joint reference and feed-forward (capture_step re-plans them).
    q_ref: Vec<f64>,
    u_ref: Vec<f64>,
    /// capture_step's swing-leg PD, Δu_ZMP and Δu_local of the sample.
    du_swing: Vec<f64>,
    du_zmp: Vec<f64>,
    du_loc: Vec<f64>,
    /// capture_step's re-planned swing reference (q, v, a).
    q1: Vec<f64>,
    v1: Vec<f64>,
    a1: Vec<f64>,
    /// capture_step's re-planning: the posture predicted at touch-down, and the landing IK's
    /// iterate.
    q_pred: Vec<f64>,
    q_ik: Vec<f64>,
    /// The regulators' buffers.
    reg: RegBuf,
}

impl Scratch {
    fn new(nv: usize) -> Scratch {
        let z = || vec![0.0; nv];
        Scratch {
            q_ref: z(),
            u_ref: z(),
            du_swing: z(),
            du_zmp: z(),
            du_loc: z(),
            q1: z(),
            v1: z(),
            a1: z(),
            q_pred: z(),
            q_ik: z(),
            reg: RegBuf::new(nv),
        }
    }
}

/// The work buffers of [`step::regulate`] (the joint errors, the twins' shares), of the model's
/// `nv()`.
#[derive(Clone, Debug, Default)]
pub(super) struct RegBuf {
    err: Vec<f64>,
    add: Vec<f64>,
}

impl RegBuf {
    pub(super) fn new(nv: usize) -> RegBuf {
        RegBuf {
            err: vec![0.0; nv],
            add: vec![0.0; nv],
        }
    }
}

const FALL_TILT_RAD: f64 = 20.0 * std::f64::consts::PI / 180.0;
/// A joint angle beyond this has run away (about 16 turns), rad.
const DIVERGED_ANGLE_RAD: f64 = 100.0;
/// A joint speed beyond this has run away, rad/s (the swing leg's fastest is ~10 rad/s).
const DIVERGED_SPEED_RAD_S: f64 = 1.0e3;

impl Simulation {
    /// Builds the model and the reference, and starts the perturbed run with the scenario's
    /// local regulator.
    pub fn new(sc: &Scenario) -> Result<Simulation> {
        let model = sc.build_model()?;
        let reference = Arc::new(gait::reference(sc, &model)?);
        Simulation::with_reference(sc, model, reference, sc.control.local)
    }

    /// Starts a run on a given model and reference with the chosen controller (a [`LocalKind`]
    /// for the full Eq. 1, or a [`Controller`] for the ablation's runs).
    pub fn with_reference(
        sc: &Scenario,
        model: Model,
        reference: Arc<Reference>,
        controller: impl Into<Controller>,
    ) -> Result<Simulation> {
        let controller = controller.into();
        let n = sc.samples();
        if reference.len != n + 1 {
            return Err(Error::input(
                "reference",
                "does not match the scenario's timing",
            ));
        }
        let nv = model.nv();
        if reference.nv != nv {
            return Err(Error::input(
                "reference",
                format!("has {} joints per sample, the model {nv}", reference.nv),
            ));
        }
        let mut q = reference.row(&reference.q, 0).to_vec();
        for (k, off) in &sc.perturbation.offsets_deg {
            let j = model.joint_key(k).map(|i| i + 1).ok_or_else(|| {
                Error::input(
                    format!("perturbation.offsets_deg.\"{k}\""),
                    format!("names no joint (numbers 1..={nv} or the model's joint names)"),
                )
            })?;
            q[j - 1] += off.to_radians();
            let (lo, hi) = model.joints[j - 1].limits_rad;
            if q[j - 1] < lo || q[j - 1] > hi {
                return Err(Error::input(
                    format!("perturbation.offsets_deg.\"{k}\""),
                    format!(
                        "joint {j} starts at {:.1} deg, beyond its limits [{:.0}, {:.0}] deg",
                        q[j - 1].to_degrees(),
                        lo.to_degrees(),
                        hi.to_degrees()
                    ),
                ));
            }
        }
        let v = reference.row(&reference.v, 0).to_vec();
        let local = resume::new_local(sc, controller)?;
        let gain_names = gain_names(sc);
        // A walk reserves up to 8 half-steps (a 1000-step walk would reserve gigabytes up front;
        // past 8 the recording grows by doubling).
        // Each later step's double support adds its samples.
        let ds = if sc.timing.steps > 1 && sc.walk.double_support.duration_s > 0.0 {
            (sc.walk.double_support.duration_s / sc.timing.sample_s).ceil() as usize + 1
        } else {
            0
        };
        let cap = (n + 1 + ds) * sc.timing.steps.min(8);
        let recording = Recording {
            dt: sc.timing.sample_s,
            samples: n,
            t: Vec::with_capacity(cap),
            nv,
            q: Vec::with_capacity(cap * nv),
            v: Vec::with_capacity(cap * nv),
            q_ref: Vec::with_capacity(cap * nv),
            u_ref: Vec::with_capacity(cap * nv),
            du_zmp: Vec::with_capacity(cap * nv),
            du_local: Vec::with_capacity(cap * nv),
            gains: Vec::with_capacity(cap * gain_names.len()),
            gain_names,
            zmp: Vec::with_capacity(cap),
            zmp_sensed: Vec::with_capacity(cap),
            zmp_ref: Vec::with_capacity(cap),
            com: Vec::with_capacity(cap),
            com_vel: Vec::with_capacity(cap),
            capture_point: Vec::with_capacity(cap),
            capture_point_ref: Vec::with_capacity(cap),
            omega: reference.omega,
            reach_region: reference.reach_region,
            support: Vec::with_capacity(cap),
            balance: Vec::with_capacity(cap),
            end: Balance::Kept,
            pivot_m: Vec::with_capacity(cap),
            step_of: Vec::with_capacity(cap),
            steps: vec![StepInfo::first(&reference)],
            fall: None,
            steps_planned: sc.timing.steps,
            unfinished: None,
        };
        let sole = gait::standing_sole(&model);
        let data = Data::new(&model);
        let model_ff = model.clone();
        let step_ref = Arc::clone(&reference);
        let mut sim = Simulation {
            scenario: sc.clone(),
            base_model: model.clone(),
            model,
            reference,
            data,
            st: State {
                i: 0,
                q,
                v,
                zmp_reg: ZmpRegulator::new(&sc.control)?,
                local,
                balance: Balance::Kept,
                zmp_meas: [0.0; 2],
                zmp_on: controller.zmp(),
                sensor: ZmpSensor::new(&sc.sensing, sc.timing.sample_s, [0.0; 2]),
                zone: ZoneTest::new(&sc.control),
                zmp_sensed: [0.0; 2],
                pivot: None,
                stopped: false,
                touchdown: None,
                step: 0,
                step_start: 0,
                step_ref,
                frame: crate::walk::Frame::IDENTITY,
                fell: None,
                capture: (controller == Controller::CaptureStep).then(CaptureStepState::new),
                ds: None,
            },
            recording,
            n,
            k: std::array::from_fn(|_| vec![0.0; nv]),
            tmp_q: vec![0.0; nv],
            tmp_v: vec![0.0; nv],
            tau: vec![0.0; nv],
            u: vec![0.0; nv],
            scratch: Scratch::new(nv),
            sole,
            com: V3::ZERO,
            com_vel: V3::ZERO,
            controller,
            u_slope: vec![0.0; nv],
            s_meas: 0.0,
            reroot: None,
            data_ff: Data::new(&model_ff),
            checkpoint_every: 0,
            checkpoints: Vec::new(),
        };
        // The ZMP at t = 0 under the reference control.
        sim.u
            .copy_from_slice(sim.reference.row(&sim.reference.u, 0));
        sim.recording.steps[0].frame = sim.st.frame;
        sim.st.zmp_meas = sim.measure_zmp()?;
        // The sensor has been reading the standing robot: in steady state at the first ZMP.
        sim.st.sensor = ZmpSensor::new(&sc.sensing, sc.timing.sample_s, sim.st.zmp_meas);
        sim.st.zmp_sensed = sim.st.sensor.measure(sim.st.zmp_meas);
        Ok(sim)
    }

    /// Current time, s.
    pub fn time(&self) -> f64 {
        self.st.i as f64 * self.scenario.timing.sample_s
    }
    /// Current sample index.
    pub fn sample(&self) -> usize {
        self.st.i
    }
    /// True when the half-step (the walk) is over or the run stopped.
    pub fn done(&self) -> bool {
        self.st.stopped || self.st.i > self.st.step_start + self.n
    }
    /// The current step, 1-based.
    pub fn step_number(&self) -> usize {
        self.st.step + 1
    }
    /// The current balance state.
    pub fn balance(&self) -> Balance {
        self.st.balance
    }
    /// The model in use (re-pivoted while the foot tips).
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Steps until time `t` (s) is reached or the run stops.
    pub fn run_to(&mut self, t: f64) -> Result<()> {
        let target = (t / self.scenario.timing.sample_s).round() as usize;
        while !self.done() && self.st.i <= target {
            self.step()?;
        }
        Ok(())
    }

    /// Runs the whole half-step.
    pub fn run(&mut self) -> Result<()> {
        while !self.done() {
            self.step()?;
        }
        Ok(())
    }

    /// A copy of the current state (the recording is kept up to here on restore).
    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            state: self.st.clone(),
            rec_len: self.recording.len(),
            com: self.com,
            com_vel: self.com_vel,
            frames: self.data.o_m_i.clone(),
            checkpoint: false,
        }
    }

    /// A snapshot without the local regulator (cheaper: the fuzzy one holds its compiled
    /// system), for [`Simulation::resume`] only.
    pub(super) fn checkpoint(&mut self) -> Snapshot {
        let local = std::mem::replace(&mut self.st.local, LocalRegulator::Off);
        let mut s = self.snapshot();
        self.st.local = local;
        s.checkpoint = true;
        s
    }

    /// From now on, take a [`Snapshot`] before every sample whose index is a multiple of
    /// `every` (0: stop), for [`Simulation::resume`] after a later control edit. Each costs a
    /// copy of the state (an allocation every `every` samples, not per sample).
    pub fn keep_checkpoints(&mut self, every: usize) {
        self.checkpoint_every = every;
    }

    /// The snapshots taken so far (see [`Simulation::keep_checkpoints`]), in sample order.
    pub fn take_checkpoints(&mut self) -> Vec<Snapshot> {
        std::mem::take(&mut self.checkpoints)
    }

    /// Returns to a snapshot: the state is restored and the recording cut back to it. A
    /// checkpoint ([`Simulation::take_checkpoints`]) is refused: it is for
    /// [`Simulation::resume`].
    pub fn restore(&mut self, s: &Snapshot) -> Result<()> {
        if s.checkpoint {
            return Err(Error::input(
                "restore",
                "a checkpoint holds no regulator state (it is for Simulation::resume)",
            ));
        }
        self.restore_state(s)
    }

    /// [`Simulation::restore`] of any snapshot (a checkpoint's local regulator is `Off`).
    pub(super) fn restore_state(&mut self, s: &Snapshot) -> Result<()> {
        self.recording.steps.truncate(s.state.step + 1);
        if let Some(last) = self.recording.steps.last_mut()
            && s.state.touchdown.is_none()
        {
            last.touchdown_s = None;
            last.foothold_m = None;
            last.capture_point_error_at_touchdown_mm = None;
            last.trunk_lean_at_touchdown_deg = None;
            last.impact = None;
        }
        self.recording.fall = s.state.fell.clone();
        if s.state.pivot != self.st.pivot || s.state.step != self.st.step {
            self.model = match s.state.pivot {
                Some(p) => self.base_model.with_ground_pivot(p)?,
                None => self.base_model.clone(),
            };
            self.data = Data::new(&self.model);
        }
        self.st = s.state.clone();
        self.com = s.com;
        self.com_vel = s.com_vel;
        if self.data.o_m_i.len() == s.frames.len() {
            self.data.o_m_i.copy_from_slice(&s.frames);
        }
        // A walk's step summary gets the capture demand at the first re-planning sample: a run
        // restored to or before it finds it again (or, stopping earlier, has none).
        let li = s.state.i - s.state.step_start;
        if self.scenario.timing.steps > 1
            && li <= self.replan_sample()
            && let Some(last) = self.recording.steps.last_mut()
        {
            last.capture_landing_m = None;
            last.capture_landing_beyond_reach_m = None;
        }
        self.recording.truncate(s.rec_len);
        self.recording.end = self.st.balance;
        Ok(())
    }

    /// The step-local sample of a walk's first re-planning time (`capture_demand`).
    fn replan_sample(&self) -> usize {
        (self.scenario.walk.capture_step.replan_from_s / self.scenario.timing.sample_s).round()
            as usize
    }

    /// Replaces the scenario's control parameters from the current sample on (live tuning):
    /// the regulators are rebuilt with the new gains, keeping their integrator and history state
    /// where the structure matches.
    pub fn retune(&mut self, sc: &Scenario) -> Result<()> {
        let mut zmp_reg = ZmpRegulator::new(&sc.control)?;
        for (new, old) in zmp_reg.joints.iter_mut().zip(&self.st.zmp_reg.joints) {
            if new.joint == old.joint {
                new.state = old.state;
            }
        }
        let local = match self.controller.local() {
            None => LocalRegulator::Off,
            Some(LocalKind::Pid) => {
                let mut p = LocalPid::new(&sc.control)?;
                if let LocalRegulator::Pid(old) = &self.st.local {
                    for (n, o) in p.joints.iter_mut().zip(&old.joints) {
                        if n.0 == o.0 {
                            n.2 = o.2;
                        }
                    }
                }
                LocalRegulator::Pid(p)
            }
            Some(LocalKind::Fuzzy) => {
                let history = match &self.st.local {
                    LocalRegulator::Fuzzy(o) => Some((o.prev.clone(), o.started)),
                    _ => None,
                };
                LocalRegulator::Fuzzy(Box::new(FuzzyLocal::new(sc, history)?))
            }
        };
        self.st.zmp_reg = zmp_reg;
        self.st.local = local;
        self.st.zone.zone_mm = sc.control.zone_mm;
        self.st.zone.hysteresis_mm = sc.control.zone_hysteresis_mm;
        self.scenario.control = sc.control.clone();
        self.recording.gain_names = gain_names(sc);
        Ok(())
    }

    /// The outcome in words: "balance kept", "balance lost at t = 0.31 s", "diverged at t = …";
    /// for a walk also the step ("fell at t = 0.93 s (step 3): …").
    pub fn outcome(&self) -> String {
        self.recording.walk_outcome()
    }
}

/// The model that sample `i` of a recording was simulated with: `model` itself, or a copy with
/// the ground joints moved to the pivot the foot was tipping about.
pub fn model_for_sample<'a>(
    model: &'a Model,
    rec: &Recording,
    i: usize,
) -> std::borrow::Cow<'a, Model> {
    match rec.pivot_m.get(i).copied().flatten() {
        Some(p) => match model.with_ground_pivot(V3::from_array(p)) {
            Ok(m) => std::borrow::Cow::Owned(m),
            Err(_) => std::borrow::Cow::Borrowed(model),
        },
        None => std::borrow::Cow::Borrowed(model),
    }
}

/// The first sample at which the swing foot's reaching the ground counts as the touch-down (heel
/// strike) in a half-step of `samples` samples: past its first 40 %, so that the toe-off does
/// not count. The simulation, the metrics and the poses share this rule.
pub fn touchdown_search_start(samples: usize) -> usize {
    samples * 2 / 5 + 1
}

/// The outcome of a balance state in words.
pub fn outcome_text(b: Balance) -> String {
    match b {
        Balance::Kept => "balance kept".into(),
        Balance::Tipping { since_s, .. } => format!("balance lost at t = {since_s:.3} s"),
        Balance::Fallen { lost_s, at_s } => format!(
            "balance lost at t = {lost_s:.3} s; fell (foot tilted 20 deg at t = {at_s:.3} s)"
        ),
        Balance::LiftOff { lost_s, at_s } => format!(
            "balance lost at t = {lost_s:.3} s; fell (the support foot left the ground at t = {at_s:.3} s)"
        ),
        Balance::Diverged { at_s } => format!("diverged at t = {at_s:.3} s"),
    }
}
