//! The stepwise simulation of the perturbed half-step (Eq. 1): `u = u_ref + Δu_ZMP + Δu_local`
//! at every sample, forward dynamics with the actuators and the held support foot, and a
//! [`Recording`] of every sample.
//!
//! Per sample tᵢ: the ZMP measured at tᵢ (the ground reaction under the control of the previous
//! sample, as a force plate reads it) gives ΔZMP; the regulators update; u is held over the sample
//! while the integrator advances (RK4 or semi-implicit Euler, `substeps` steps); the new ZMP and
//! the balance state are evaluated. While the ZMP is strictly inside the sole, joints 1–6 are held
//! exactly (hybrid ABA). When it reaches the edge, the ground joint whose axis runs along that
//! edge (1: roll, 2: pitch) is freed about a pivot on the edge: the run reports "balance lost at
//! t = …" and goes on until the foot has tipped 20° ("fell") or the half-step ends. A non-finite
//! or runaway state stops the run with "diverged at t = …".

use crate::control::{LocalPid, ScheduledGain, ZmpRegulator, ZoneTest, apply_twins};
use crate::dynamics::{self, Data, JointSet, Polygon};
use crate::error::{Error, Result};
use crate::fuzzy::{Evaluator, Fis};
use crate::gait::{self, Reference};
use crate::model::{Model, NJ};
use crate::scenario::{LocalKind, Method, Scenario};
use crate::sensing::ZmpSensor;
use crate::spatial::V3;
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
        /// The freed ground joint (0: roll, 1: pitch).
        joint: usize,
    },
    /// The foot has tipped beyond 20°: the fall is evident.
    Fallen {
        /// When balance was lost, s.
        lost_s: f64,
        /// When the tilt passed 20°, s.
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
}

impl Controller {
    /// All four, in the order the tables show them.
    pub const ALL: [Controller; 4] = [
        Controller::Baseline,
        Controller::ZmpOnly,
        Controller::Pid,
        Controller::Fuzzy,
    ];
    /// The stable name (JSON keys, CLI): `baseline`, `zmp_only`, `pid`, `fuzzy`.
    pub fn name(self) -> &'static str {
        match self {
            Controller::Baseline => "baseline",
            Controller::ZmpOnly => "zmp_only",
            Controller::Pid => "pid",
            Controller::Fuzzy => "fuzzy",
        }
    }
    /// The local regulator it runs, if any.
    pub fn local(self) -> Option<LocalKind> {
        match self {
            Controller::Pid => Some(LocalKind::Pid),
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

/// The local regulator in use.
#[derive(Clone, Debug)]
pub enum LocalRegulator {
    /// None (the baseline and zmp_only runs).
    Off,
    /// PID of Eq. 4 with Table 2's schedule.
    Pid(LocalPid),
    /// Fuzzy regulator of Eqs. 5–6.
    Fuzzy(Box<FuzzyLocal>),
}

/// The fuzzy local regulator: `Δu = k_fuzzy · scale · fis(e, e − e_prev)` (Eqs. 5–6).
#[derive(Clone, Debug)]
pub struct FuzzyLocal {
    /// The compiled system.
    pub eval: Evaluator,
    /// Regulated joint indices.
    pub joints: Vec<usize>,
    /// Previous error per regulated joint, rad.
    pub prev: Vec<f64>,
    /// Whether `prev` is set.
    pub started: bool,
    /// k_fuzzy and its schedule.
    pub k_fuzzy: ScheduledGain,
    /// Input and output scales.
    pub scales: [f64; 3],
    /// The last crisp outputs (before k_fuzzy and the scale), per regulated joint.
    pub last_output: Vec<f64>,
}

impl FuzzyLocal {
    /// From the scenario's fuzzy section; `history` carries (previous errors, started) over
    /// from an earlier regulator when the joint list is unchanged (live retuning).
    fn new(sc: &Scenario, history: Option<(Vec<f64>, bool)>) -> Result<FuzzyLocal> {
        let f = &sc.control.fuzzy;
        let m = sc.control.local_joints.len();
        let (prev, started) = history
            .filter(|(p, _)| p.len() == m)
            .unwrap_or((vec![0.0; m], false));
        Ok(FuzzyLocal {
            eval: load_fis(sc)?.compile()?,
            joints: sc.control.local_joints.iter().map(|j| j - 1).collect(),
            prev,
            started,
            k_fuzzy: ScheduledGain::new(&f.k_fuzzy),
            scales: [f.error_scale, f.error_change_scale, f.output_scale],
            last_output: vec![0.0; m],
        })
    }

    fn update(&mut self, err: &[f64], inside: bool, du: &mut [f64; NJ]) -> Result<()> {
        self.k_fuzzy.step(inside);
        for (k, &j) in self.joints.iter().enumerate() {
            let e = err[j];
            let x = fuzzy_inputs(
                [self.scales[0], self.scales[1]],
                e,
                self.started.then(|| self.prev[k]),
            );
            self.prev[k] = e;
            let out = self.eval.eval1(&x)?;
            self.last_output[k] = out;
            du[j] += self.k_fuzzy.value * self.scales[2] * out;
        }
        self.started = true;
        Ok(())
    }
}

/// The fuzzy regulator's two inputs for one joint: the scaled error and the scaled error change,
/// `[scales[0]·e, scales[1]·(e − e_prev)]` (the change is 0 on the first sample, `prev_err`
/// None); `scales` are the scenario's `error_scale` and `error_change_scale`, `err` in rad.
pub fn fuzzy_inputs(scales: [f64; 2], err: f64, prev_err: Option<f64>) -> [f64; 2] {
    let de = prev_err.map_or(0.0, |p| err - p);
    [scales[0] * err, scales[1] * de]
}

/// Loads the scenario's fuzzy system.
pub fn load_fis(sc: &Scenario) -> Result<Fis> {
    let f = &sc.control.fuzzy;
    if let Some(v) = &f.inline {
        let fis: Fis = v.clone().try_into().map_err(|e: toml::de::Error| {
            Error::input("control.fuzzy.inline", e.message().to_string())
        })?;
        fis.validate()?;
        return Ok(fis);
    }
    match f.file.as_deref() {
        None | Some("builtin:paper-regulator") => Ok(Fis::paper_default()),
        Some(p) => Fis::load(sc.resolve(p)),
    }
}

/// Names of the scheduled gains recorded per sample, in order.
pub fn gain_names(sc: &Scenario) -> Vec<String> {
    let c = &sc.control;
    let mut v = Vec::new();
    for &j in c.zmp_x_joints.iter().chain(&c.zmp_y_joints) {
        for g in ["kp", "ki", "kd"] {
            v.push(format!("{g}_zmp_{j}"));
        }
    }
    for &j in &c.local_joints {
        for g in ["kp", "ki", "kd"] {
            v.push(format!("{g}_local_{j}"));
        }
    }
    v.push("k_fuzzy".into());
    v
}

/// Every sample of a run.
#[derive(Clone, Debug)]
pub struct Recording {
    /// Sample time, s.
    pub dt: f64,
    /// Samples of the planned half-step (the recording has at most `samples + 1`).
    pub samples: usize,
    /// Time of each sample, s.
    pub t: Vec<f64>,
    /// Joint angles, rad (`len × 54`).
    pub q: Vec<f64>,
    /// Joint velocities, rad/s.
    pub v: Vec<f64>,
    /// Reference joint angles, rad.
    pub q_ref: Vec<f64>,
    /// Reference control, per joint.
    pub u_ref: Vec<f64>,
    /// ZMP correction Δu_ZMP per joint (twins included).
    pub du_zmp: Vec<f64>,
    /// Local correction Δu_local per joint (twins included).
    pub du_local: Vec<f64>,
    /// Scheduled gains and k_fuzzy (`len × gain_names.len()`).
    pub gains: Vec<f64>,
    /// Names of the gains.
    pub gain_names: Vec<String>,
    /// True ZMP (the ground reaction's), m.
    pub zmp: Vec<[f64; 2]>,
    /// The ZMP the regulators read at this sample (the sensor model's output), m.
    pub zmp_sensed: Vec<[f64; 2]>,
    /// ZMP reference, m.
    pub zmp_ref: Vec<[f64; 2]>,
    /// Centre of mass, m.
    pub com: Vec<V3>,
    /// Velocity of the centre of mass, m/s.
    pub com_vel: Vec<V3>,
    /// Capture point ξ = c + ċ/ω (x, y), m.
    pub capture_point: Vec<[f64; 2]>,
    /// The reference's capture point ξ_ref, m.
    pub capture_point_ref: Vec<[f64; 2]>,
    /// ω of the capture point, 1/s (the reference's).
    pub omega: f64,
    /// The region the step reaches (support sole ∪ planned landing sole, hull).
    pub reach_region: Polygon,
    /// Support polygon.
    pub support: Vec<Polygon>,
    /// Balance state.
    pub balance: Vec<Balance>,
    /// The balance state when the run stopped or reached its last sample: a divergence or a fall
    /// found while integrating past the last recorded sample is only here.
    pub end: Balance,
    /// Where the ground joints were moved while the foot tipped (`None` while it is flat): the
    /// joint angles of such a sample are relative to that pivot (see [`model_for_sample`]).
    pub pivot_m: Vec<Option<[f64; 3]>>,
}

impl Default for Recording {
    fn default() -> Self {
        Recording {
            dt: 0.0,
            samples: 0,
            t: Vec::new(),
            q: Vec::new(),
            v: Vec::new(),
            q_ref: Vec::new(),
            u_ref: Vec::new(),
            du_zmp: Vec::new(),
            du_local: Vec::new(),
            gains: Vec::new(),
            gain_names: Vec::new(),
            zmp: Vec::new(),
            zmp_sensed: Vec::new(),
            zmp_ref: Vec::new(),
            com: Vec::new(),
            com_vel: Vec::new(),
            capture_point: Vec::new(),
            capture_point_ref: Vec::new(),
            omega: 0.0,
            reach_region: Polygon::default(),
            support: Vec::new(),
            balance: Vec::new(),
            end: Balance::Kept,
            pivot_m: Vec::new(),
        }
    }
}

impl Recording {
    /// The samples `range` (clamped to the recording) as CSV: a `#` line naming the halfstep
    /// version and the scenario (name, hash), a header, then per sample time, ZMP (actual,
    /// reference), CoM, ZMP margin to the support polygon's edge, balance state, the sensed ZMP,
    /// the capture point (actual, reference) and its margin to the reachable region, per joint
    /// (01–54) q, q_ref (rad), u_ref, Δu_ZMP, Δu_local, then the scheduled gains (empty when
    /// not defined). SI units.
    pub fn to_csv(&self, sc: &Scenario, range: std::ops::Range<usize>) -> String {
        let rec = self;
        let range = range.start.min(rec.len())..range.end.min(rec.len());
        let mut s = String::new();
        let _ = writeln!(
            s,
            "# halfstep {} recording, scenario {} hash {}",
            env!("CARGO_PKG_VERSION"),
            sc.name,
            sc.hash()
        );
        let mut head = String::from(
            "t_s,zmp_x_m,zmp_y_m,zmp_ref_x_m,zmp_ref_y_m,com_x_m,com_y_m,com_z_m,zmp_margin_m,balance,\
             zmp_sensed_x_m,zmp_sensed_y_m,capture_x_m,capture_y_m,capture_ref_x_m,capture_ref_y_m,\
             capture_margin_m",
        );
        for j in 1..=NJ {
            let _ = write!(
                head,
                ",q{j:02}_rad,q_ref{j:02}_rad,u_ref{j:02},du_zmp{j:02},du_local{j:02}"
            );
        }
        for g in &rec.gain_names {
            let _ = write!(head, ",{g}");
        }
        let _ = writeln!(s, "{head}");
        let ng = rec.gain_names.len();
        for i in range {
            let (z, r, c) = (rec.zmp[i], rec.zmp_ref[i], rec.com[i]);
            let bal = match rec.balance[i] {
                Balance::Kept => "kept",
                Balance::Tipping { .. } => "tipping",
                Balance::Fallen { .. } => "fallen",
                Balance::Diverged { .. } => "diverged",
            };
            let _ = write!(
                s,
                "{:.6},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{bal}",
                rec.t[i],
                z[0],
                z[1],
                r[0],
                r[1],
                c.x,
                c.y,
                c.z,
                rec.support[i].signed_distance(z)
            );
            let (zs, xi, xr) = (
                rec.zmp_sensed[i],
                rec.capture_point[i],
                rec.capture_point_ref[i],
            );
            let _ = write!(
                s,
                ",{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e}",
                zs[0],
                zs[1],
                xi[0],
                xi[1],
                xr[0],
                xr[1],
                rec.reach_region.signed_distance(xi)
            );
            for j in 0..NJ {
                let k = i * NJ + j;
                let _ = write!(
                    s,
                    ",{:.9e},{:.9e},{:.9e},{:.9e},{:.9e}",
                    rec.q[k], rec.q_ref[k], rec.u_ref[k], rec.du_zmp[k], rec.du_local[k]
                );
            }
            for g in 0..ng {
                let x = rec.gains[i * ng + g];
                if x.is_nan() {
                    s.push(',');
                } else {
                    let _ = write!(s, ",{x:.9e}");
                }
            }
            s.push('\n');
        }
        s
    }

    /// Number of recorded samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }
    /// True when nothing is recorded.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
    /// Row `i` of a per-joint array.
    pub fn row(x: &[f64], i: usize) -> &[f64] {
        &x[i * NJ..(i + 1) * NJ]
    }
    fn truncate(&mut self, n: usize) {
        let g = self.gain_names.len();
        self.t.truncate(n);
        for x in [
            &mut self.q,
            &mut self.v,
            &mut self.q_ref,
            &mut self.u_ref,
            &mut self.du_zmp,
            &mut self.du_local,
        ] {
            x.truncate(n * NJ);
        }
        self.gains.truncate(n * g);
        self.zmp.truncate(n);
        self.zmp_sensed.truncate(n);
        self.zmp_ref.truncate(n);
        self.com.truncate(n);
        self.com_vel.truncate(n);
        self.capture_point.truncate(n);
        self.capture_point_ref.truncate(n);
        self.support.truncate(n);
        self.balance.truncate(n);
        self.pivot_m.truncate(n);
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
}

/// A cheap copy of a simulation at a sample, to fork from.
#[derive(Clone, Debug)]
pub struct Snapshot {
    state: State,
    rec_len: usize,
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
    u: [f64; NJ],
    sole: Polygon,
    com: V3,
    com_vel: V3,
    /// Which terms of Eq. 1 run.
    controller: Controller,
    /// Slope of u_ref over the current sample, per s.
    u_slope: [f64; NJ],
    /// Time into the sample at which the ZMP is measured (the sample's end).
    s_meas: f64,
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
        let mut q = Reference::row(&reference.q, 0).to_vec();
        for (k, off) in &sc.perturbation.offsets_deg {
            let j: usize = k
                .parse()
                .map_err(|_| Error::input("perturbation", "bad key"))?;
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
        let v = Reference::row(&reference.v, 0).to_vec();
        let local = match controller.local() {
            None => LocalRegulator::Off,
            Some(LocalKind::Pid) => LocalRegulator::Pid(LocalPid::new(&sc.control)?),
            Some(LocalKind::Fuzzy) => LocalRegulator::Fuzzy(Box::new(FuzzyLocal::new(sc, None)?)),
        };
        let gain_names = gain_names(sc);
        let cap = n + 1;
        let recording = Recording {
            dt: sc.timing.sample_s,
            samples: n,
            t: Vec::with_capacity(cap),
            q: Vec::with_capacity(cap * NJ),
            v: Vec::with_capacity(cap * NJ),
            q_ref: Vec::with_capacity(cap * NJ),
            u_ref: Vec::with_capacity(cap * NJ),
            du_zmp: Vec::with_capacity(cap * NJ),
            du_local: Vec::with_capacity(cap * NJ),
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
        };
        let sole = gait::standing_sole(&model);
        let data = Data::new(&model);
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
            },
            recording,
            n,
            k: std::array::from_fn(|_| vec![0.0; NJ]),
            tmp_q: vec![0.0; NJ],
            tmp_v: vec![0.0; NJ],
            tau: vec![0.0; NJ],
            u: [0.0; NJ],
            sole,
            com: V3::ZERO,
            com_vel: V3::ZERO,
            controller,
            u_slope: [0.0; NJ],
            s_meas: 0.0,
        };
        // The ZMP at t = 0 under the reference control.
        sim.u.copy_from_slice(Reference::row(&sim.reference.u, 0));
        sim.st.zmp_meas = sim.measure_zmp()?;
        // The sensor has been reading the standing robot: in steady state at the first ZMP.
        sim.st.sensor = ZmpSensor::new(&sc.sensing, sc.timing.sample_s, sim.st.zmp_meas);
        sim.st.zmp_sensed = sim.st.sensor.measure(sim.st.zmp_meas);
        Ok(sim)
    }

    /// The held joints in the current balance state.
    fn held(&self) -> JointSet {
        match self.st.balance {
            Balance::Tipping { joint, .. } => JointSet(JointSet::first(6).0 & !(1u64 << joint)),
            _ => JointSet::first(6),
        }
    }

    /// Joint torques at time `s` into the sample for input `u + s·slope` at velocity `v`.
    fn torques(
        model: &Model,
        u: &[f64; NJ],
        slope: &[f64; NJ],
        s: f64,
        v: &[f64],
        tau: &mut [f64],
    ) {
        for j in 0..NJ {
            tau[j] = model.gain[j] * (u[j] + s * slope[j]) - model.damping_nms[j] * v[j];
        }
    }

    /// The ZMP (and the CoM, into `self.com`) at the current state under `self.u`: ABA, then the
    /// ground reaction from the link accelerations it found.
    fn measure_zmp(&mut self) -> Result<[f64; 2]> {
        let held = self.held();
        Self::torques(
            &self.model,
            &self.u,
            &self.u_slope,
            self.s_meas,
            &self.st.v,
            &mut self.tau,
        );
        dynamics::aba(
            &self.model,
            &mut self.data,
            &self.st.q,
            &self.st.v,
            &self.tau,
            held,
        );
        let z = dynamics::zmp_after_aba(&self.model, &mut self.data, &self.st.q);
        self.com = self.data.com;
        self.com_vel = dynamics::com_velocity_from_data(&self.model, &mut self.data);
        z.ok_or_else(|| {
            Error::input(
                "simulation",
                format!("the foot leaves the ground at t = {:.3} s", self.time()),
            )
        })
    }

    /// Current time, s.
    pub fn time(&self) -> f64 {
        self.st.i as f64 * self.scenario.timing.sample_s
    }
    /// Current sample index.
    pub fn sample(&self) -> usize {
        self.st.i
    }
    /// True when the half-step is over or the run stopped.
    pub fn done(&self) -> bool {
        self.st.stopped || self.st.i > self.n
    }
    /// The current balance state.
    pub fn balance(&self) -> Balance {
        self.st.balance
    }
    /// The model in use (re-pivoted while the foot tips).
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Records sample i's control and state, then integrates to sample i + 1.
    pub fn step(&mut self) -> Result<()> {
        if self.done() {
            return Ok(());
        }
        let r = self.step_inner();
        self.recording.end = self.st.balance;
        r
    }

    fn step_inner(&mut self) -> Result<()> {
        let i = self.st.i;
        let t = self.time();
        let r = Arc::clone(&self.reference);
        let q_ref = Reference::row(&r.q, i);
        let zr = r.zmp_ref[i];
        // The regulators read the sensed ZMP (scenario `[sensing]`; ideal: the true one).
        let zs = self.st.zmp_sensed;
        let dev_mm = [(zr[0] - zs[0]) * 1e3, (zr[1] - zs[1]) * 1e3];
        let outside = self.st.zone.update(dev_mm);
        let inside = self.st.zone.inside();
        let mut du_zmp = [0.0; NJ];
        let mut du_loc = [0.0; NJ];
        let mut err = [0.0; NJ];
        for j in 0..NJ {
            err[j] = q_ref[j] - self.st.q[j];
        }
        if self.st.zmp_on {
            self.st.zmp_reg.update(dev_mm, outside, &mut du_zmp);
        }
        match &mut self.st.local {
            LocalRegulator::Off => {}
            LocalRegulator::Pid(p) => p.update(&err, inside, &mut du_loc),
            LocalRegulator::Fuzzy(f) => f.update(&err, inside, &mut du_loc)?,
        }
        apply_twins(&self.scenario.control.twins, &mut du_zmp);
        apply_twins(&self.scenario.control.twins, &mut du_loc);
        let u_ref = Reference::row(&r.u, i);
        for j in 0..NJ {
            self.u[j] = u_ref[j] + du_zmp[j] + du_loc[j];
        }
        self.record(t, q_ref, u_ref, &du_zmp, &du_loc);
        if i == self.n || self.st.touchdown == Some(i) {
            self.st.i += 1;
            self.st.stopped |= self.st.touchdown.is_some();
            return Ok(());
        }
        let sub = self.scenario.timing.substeps;
        let h = self.scenario.timing.sample_s / sub as f64;
        let u_next = Reference::row(&r.u, i + 1);
        for j in 0..NJ {
            self.u_slope[j] = (u_next[j] - u_ref[j]) / self.scenario.timing.sample_s;
        }
        for k in 0..sub {
            self.integrate(h, k as f64 * h);
        }
        self.s_meas = self.scenario.timing.sample_s;
        self.st.i += 1;
        let t1 = self.time();
        let finite = self.st.q.iter().all(|x| x.abs() < DIVERGED_ANGLE_RAD)
            && self.st.v.iter().all(|x| x.abs() < DIVERGED_SPEED_RAD_S);
        if !finite {
            self.st.balance = Balance::Diverged { at_s: t1 };
            self.st.stopped = true;
            return Ok(());
        }
        self.update_balance(t1)?;
        self.st.zmp_sensed = self.st.sensor.measure(self.st.zmp_meas);
        // Heel strike: the half-step ends when the swing foot reaches the ground (after the
        // first 40 %, past the toe-off). The ABA of the ZMP measurement left the frames current.
        if self.scenario.timing.end_at_touchdown
            && !self.st.stopped
            && self.st.touchdown.is_none()
            && self.st.i >= touchdown_search_start(self.n)
            && self.swing_sole_lowest_m() <= 0.0
        {
            self.st.touchdown = Some(self.st.i);
        }
        Ok(())
    }

    /// Height of the swing foot's lowest sole point from the current frames, m.
    fn swing_sole_lowest_m(&self) -> f64 {
        dynamics::lowest_sole_z_m(&self.model, &self.data, &self.model.swing_foot)
    }

    /// When the swing foot reached the ground and ended the half-step, s (None: it did not, or
    /// `timing.end_at_touchdown` is off).
    pub fn touchdown_s(&self) -> Option<f64> {
        self.st
            .touchdown
            .map(|i| i as f64 * self.scenario.timing.sample_s)
    }

    fn update_balance(&mut self, t1: f64) -> Result<()> {
        match self.measure_zmp() {
            Ok(z) => self.st.zmp_meas = z,
            Err(_) => {
                self.st.balance = Balance::Diverged { at_s: t1 };
                self.st.stopped = true;
                return Ok(());
            }
        }
        match self.st.balance {
            Balance::Kept => {
                let margin = self.sole.signed_distance(self.st.zmp_meas);
                if margin <= 0.0 {
                    // Tip about the nearest edge: free the ground joint along it, pivot on the edge.
                    let (pivot, joint) = nearest_edge(&self.sole, self.st.zmp_meas);
                    self.model = self
                        .base_model
                        .with_ground_pivot(V3::new(pivot[0], pivot[1], 0.0))?;
                    self.st.pivot = Some(V3::new(pivot[0], pivot[1], 0.0));
                    // Data caches the links' articulated inertias; link 3's frame moved.
                    self.data = Data::new(&self.model);
                    self.st.balance = Balance::Tipping { since_s: t1, joint };
                }
            }
            Balance::Tipping { since_s, joint } if self.st.q[joint].abs() > FALL_TILT_RAD => {
                self.st.balance = Balance::Fallen {
                    lost_s: since_s,
                    at_s: t1,
                };
                self.st.stopped = true;
            }
            Balance::Tipping { joint, .. } => {
                // Unilateral contact: if the foot has turned back into the ground, it lands flat
                // again (a plastic impact on the freed joint) and is held once more. The run keeps
                // reporting that balance was lost.
                let low =
                    dynamics::lowest_sole_z_m(&self.model, &self.data, &self.model.support_foot);
                if low < -1e-6 {
                    self.st.q[joint] = 0.0;
                    self.st.v[joint] = 0.0;
                    self.st.balance = Balance::Kept;
                    self.st.zmp_meas = self.measure_zmp().unwrap_or(self.st.zmp_meas);
                }
            }
            _ => {}
        }
        Ok(())
    }

    fn record(
        &mut self,
        t: f64,
        q_ref: &[f64],
        u_ref: &[f64],
        du_zmp: &[f64; NJ],
        du_loc: &[f64; NJ],
    ) {
        let rec = &mut self.recording;
        rec.t.push(t);
        rec.q.extend_from_slice(&self.st.q);
        rec.v.extend_from_slice(&self.st.v);
        rec.q_ref.extend_from_slice(q_ref);
        rec.u_ref.extend_from_slice(u_ref);
        rec.du_zmp.extend_from_slice(du_zmp);
        rec.du_local.extend_from_slice(du_loc);
        for z in &self.st.zmp_reg.joints {
            if self.st.zmp_on {
                rec.gains.extend_from_slice(&[
                    z.gains.kp.value,
                    z.gains.ki.value,
                    z.gains.kd.value,
                ]);
            } else {
                rec.gains.extend_from_slice(&[f64::NAN; 3]);
            }
        }
        match &self.st.local {
            LocalRegulator::Off => {
                for _ in &self.scenario.control.local_joints {
                    rec.gains.extend_from_slice(&[f64::NAN; 3]);
                }
                rec.gains.push(f64::NAN);
            }
            LocalRegulator::Pid(p) => {
                for (_, g, _) in &p.joints {
                    rec.gains
                        .extend_from_slice(&[g.kp.value, g.ki.value, g.kd.value]);
                }
                rec.gains.push(f64::NAN);
            }
            LocalRegulator::Fuzzy(f) => {
                for _ in &f.joints {
                    rec.gains.extend_from_slice(&[f64::NAN; 3]);
                }
                rec.gains.push(f.k_fuzzy.value);
            }
        }
        rec.zmp.push(self.st.zmp_meas);
        rec.zmp_sensed.push(self.st.zmp_sensed);
        rec.zmp_ref.push(self.reference.zmp_ref[self.st.i]);
        rec.com.push(self.com);
        rec.com_vel.push(self.com_vel);
        rec.capture_point.push(crate::capture::capture_point(
            self.com,
            self.com_vel,
            self.reference.omega,
        ));
        rec.capture_point_ref
            .push(self.reference.capture_point[self.st.i]);
        let support = match self.st.balance {
            Balance::Kept => self.sole,
            _ => dynamics::support_polygon(&self.model, &self.data, &self.model.support_foot),
        };
        rec.support.push(support);
        rec.balance.push(self.st.balance);
        rec.pivot_m.push(self.st.pivot.map(V3::to_array));
    }

    /// One integrator step of length h starting `s0` seconds into the sample: the corrections are
    /// held over the sample, u_ref (a known feed-forward) is interpolated linearly to the next
    /// sample's value.
    fn integrate(&mut self, h: f64, s0: f64) {
        let held = self.held();
        let m = &self.model;
        match self.scenario.integrator.method {
            Method::SemiImplicitEuler => {
                Self::torques(m, &self.u, &self.u_slope, s0, &self.st.v, &mut self.tau);
                let a = dynamics::aba(m, &mut self.data, &self.st.q, &self.st.v, &self.tau, held);
                for j in 0..NJ {
                    self.st.v[j] += h * a[j];
                    self.st.q[j] += h * self.st.v[j];
                }
            }
            Method::Rk4 => {
                // Stage c: the state x0 + c·h·k_prev at time s0 + c·h; weights 1, 2, 2, 1.
                const C: [f64; 4] = [0.0, 0.5, 0.5, 1.0];
                const W: [f64; 4] = [1.0, 2.0, 2.0, 1.0];
                let (q0, v0) = (&self.st.q, &self.st.v);
                let [acc_q, acc_v, kq, kv, ..] = &mut self.k;
                acc_q.fill(0.0);
                acc_v.fill(0.0);
                kq.fill(0.0);
                kv.fill(0.0);
                for stage in 0..4 {
                    let c = C[stage] * h;
                    for j in 0..NJ {
                        self.tmp_q[j] = q0[j] + c * kq[j];
                        self.tmp_v[j] = v0[j] + c * kv[j];
                    }
                    Self::torques(
                        m,
                        &self.u,
                        &self.u_slope,
                        s0 + c,
                        &self.tmp_v,
                        &mut self.tau,
                    );
                    let a =
                        dynamics::aba(m, &mut self.data, &self.tmp_q, &self.tmp_v, &self.tau, held);
                    for j in 0..NJ {
                        acc_q[j] += W[stage] * self.tmp_v[j];
                        acc_v[j] += W[stage] * a[j];
                    }
                    kq.copy_from_slice(&self.tmp_v);
                    kv.copy_from_slice(a);
                }
                for j in 0..NJ {
                    self.st.q[j] += h / 6.0 * acc_q[j];
                    self.st.v[j] += h / 6.0 * acc_v[j];
                }
            }
        }
        // Held joints stay exactly where they are.
        for j in 0..6 {
            if held.contains(j) {
                self.st.v[j] = 0.0;
            }
        }
    }

    /// Steps until time `t` (s) is reached or the run stops.
    pub fn run_to(&mut self, t: f64) -> Result<()> {
        let target = (t / self.scenario.timing.sample_s).round() as usize;
        while !self.done() && self.st.i <= target.min(self.n) {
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
        }
    }

    /// Returns to a snapshot: the state is restored and the recording cut back to it.
    pub fn restore(&mut self, s: &Snapshot) -> Result<()> {
        if s.state.pivot != self.st.pivot {
            self.model = match s.state.pivot {
                Some(p) => self.base_model.with_ground_pivot(p)?,
                None => self.base_model.clone(),
            };
            self.data = Data::new(&self.model);
        }
        self.st = s.state.clone();
        self.recording.truncate(s.rec_len);
        self.recording.end = self.st.balance;
        Ok(())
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

    /// The outcome in words: "balance kept", "balance lost at t = 0.31 s", "diverged at t = …".
    pub fn outcome(&self) -> String {
        outcome_text(self.st.balance)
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
        Balance::Diverged { at_s } => format!("diverged at t = {at_s:.3} s"),
    }
}

/// The point on the polygon's boundary nearest to `p`, and the ground joint whose axis runs along
/// that edge (0: x-directed edge → roll joint 1, 1: y-directed edge → pitch joint 2).
fn nearest_edge(poly: &Polygon, p: [f64; 2]) -> ([f64; 2], usize) {
    match poly.nearest_boundary_point(p) {
        Some((c, k, _)) => {
            let (a, b) = (poly.pts[k], poly.pts[(k + 1) % poly.len]);
            let along_x = (b[0] - a[0]).abs() >= (b[1] - a[1]).abs();
            (c, if along_x { 0 } else { 1 })
        }
        None => (p, 0),
    }
}
