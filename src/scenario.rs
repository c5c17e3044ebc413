//! The scenario: the one source of truth for a run (TOML, serde, unknown fields refused).
//!
//! Every field is documented here with its unit; the shipped scenarios in `scenarios/` say why
//! each reconstructed value (PAPER-NOTES.md) was chosen. The paper scenario is built into the
//! binary ([`Scenario::paper`]), so `halfstep` runs with no file.

use crate::error::{Error, Result};
use crate::model::{self, Actuator, BodyTable, Model, PAPER_NJ};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The built-in paper scenario with the PID local regulator.
pub const PAPER_PID_TOML: &str = include_str!("../scenarios/paper-pid.toml");
/// The built-in paper scenario with the fuzzy local regulator.
pub const PAPER_FUZZY_TOML: &str = include_str!("../scenarios/paper-fuzzy.toml");

/// A whole scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Short name, shown in outputs.
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// A robot from its URDF and joint-role map instead of the built-in body (issue 23). Absent:
    /// the built-in 54-joint body of `[body]` (and nothing written).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<ModelSource>,
    /// Body size and parameters of the built-in body (ignored with `[model]`; absent: 75 kg,
    /// 1.75 m, the de Leva table).
    #[serde(default)]
    pub body: Body,
    /// Drive of every powered joint (joints 1–3 are never powered).
    pub actuator: Actuator,
    /// Half-step timing.
    pub timing: Timing,
    /// The forward-simulation integrator.
    pub integrator: Integrator,
    /// The prescribed leg motion and the semi-inverse solver.
    pub gait: Gait,
    /// The prescribed ZMP path (the lost Fig. 2).
    pub zmp_reference: ZmpReference,
    /// Initial joint offsets.
    pub perturbation: Perturbation,
    /// What the regulators see: the sensor model of the ZMP (absent: ideal, the true ZMP).
    #[serde(default)]
    pub sensing: Sensing,
    /// The regulators (Eqs. 1–6, Tables 1–2).
    pub control: Control,
    /// Walking on (issue 19): the support exchange, falls and the capture-point stepping
    /// controller. Absent: the defaults (and nothing written).
    #[serde(default, skip_serializing_if = "Walk::is_default")]
    pub walk: Walk,
    /// Directory that relative paths in the scenario are resolved against (not serialised).
    #[serde(skip)]
    pub base_dir: Option<PathBuf>,
    /// The file it was read from, for messages about a `[model]` robot's joints, which are
    /// checked when the model is built (not serialised; `None` for a scenario made in memory).
    #[serde(skip)]
    pub source: Option<String>,
}

/// A robot from URDF (issue 23): the tree imported (fixed joints merged, any axis), re-rooted at
/// the support leg's sole (`robot::reroot`), every joint but the ground contact driven by
/// `[actuator]`. The scenario's joint numbers are then the re-rooted model's (1-based, printed by
/// `halfstep import-urdf ROBOT --map MAP --sole SOLE`); the keys of `gait.joints_deg` and
/// `perturbation.offsets_deg` may also be the URDF's joint names (`control.zmp_signs` and the
/// joint lists stay numbers).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSource {
    /// The URDF: `package://NAME/…` (searched on `package_path`, then `ROS_PACKAGE_PATH`), or a
    /// path relative to the scenario's folder.
    pub urdf: String,
    /// The joint-role map (TOML; `robot::RobotMap`), found as `urdf` is.
    pub map: String,
    /// The leg whose sole supports the first half-step.
    #[serde(default)]
    pub support: Side,
    /// Folders searched first for `package://NAME` (relative to the scenario's folder).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub package_path: Vec<String>,
    /// An SRDF, found as `urdf` is, whose `posture` gives `halfstep design-gait` the standing
    /// posture of the joints off the legs (arms, head, trunk) instead of 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub srdf: Option<String>,
    /// The SRDF's `<group_state>` to use (needs `srdf`), e.g. Talos's `half_sitting`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub posture: Option<String>,
    /// URDF joints locked (made fixed, merged into their parent link) at their `posture` angle,
    /// 0 where the posture does not name them or there is none: e.g. a head or grippers the
    /// experiment does not use (fewer joints to simulate).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub lock: Vec<String>,
}

/// A leg of a robot's map.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// `[legs.right]` (the paper's support leg).
    #[default]
    Right,
    /// `[legs.left]`.
    Left,
}

/// Body size.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Body {
    /// Body mass, kg.
    pub mass_kg: f64,
    /// Stature, m.
    pub height_m: f64,
    /// Body-parameter file (relative to the scenario); absent: the built-in de Leva table.
    #[serde(default)]
    pub file: Option<String>,
}

impl Default for Body {
    /// The paper's average adult male (PAPER-NOTES), the built-in de Leva table.
    fn default() -> Self {
        Body {
            mass_kg: 75.0,
            height_m: 1.75,
            file: None,
        }
    }
}

/// Half-step timing.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Timing {
    /// Duration of the half-step (single support), s.
    pub duration_s: f64,
    /// Control sample time t_i − t_(i−1), s.
    pub sample_s: f64,
    /// Integrator steps per control sample.
    pub substeps: usize,
    /// End the half-step when the actual swing foot reaches the ground (heel strike, the start
    /// of double support; the simulation has no swing-foot contact), instead of always running
    /// to `duration_s`. Default true.
    #[serde(default = "yes")]
    pub end_at_touchdown: bool,
    /// Half-steps to walk (issue 19): 1 is the paper's single half-step; at each heel strike
    /// the support changes (see [`Walk`]). 1..=1000; needs `end_at_touchdown` beyond 1.
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub steps: usize,
}

fn one() -> usize {
    1
}

fn is_one(n: &usize) -> bool {
    *n == 1
}

fn yes() -> bool {
    true
}

/// Integration scheme.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Classical fourth-order Runge–Kutta (over a sample the corrections Δu are held, u_ref is
    /// interpolated linearly to the next sample's value).
    Rk4,
    /// Semi-implicit (symplectic) Euler.
    SemiImplicitEuler,
}

/// The integrator.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Integrator {
    /// Scheme.
    pub method: Method,
}

/// The prescribed leg motion: joint keyframes splined with C2 cubic splines.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gait {
    /// Keyframe times, s, increasing, from 0 to the half-step's duration.
    pub times_s: Vec<f64>,
    /// Joint angle keyframes in degrees by paper joint number (as a string key); joints not
    /// listed are held at 0 (the trunk and arms, except the compensating joints).
    pub joints_deg: BTreeMap<String, Vec<f64>>,
    /// The two trunk joints whose accelerations the semi-inverse method solves for (pitch
    /// compensates ZMP-x, roll compensates ZMP-y).
    pub compensating: [usize; 2],
}

/// The prescribed ZMP path, as knots splined with C2 cubic splines.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ZmpReference {
    /// Knot times, s.
    pub times_s: Vec<f64>,
    /// ZMP x at the knots, m (world: origin under the support ankle).
    pub x_m: Vec<f64>,
    /// ZMP y at the knots, m.
    pub y_m: Vec<f64>,
    /// Least distance the path must keep from the sole's edge, m.
    pub margin_m: f64,
}

/// The perturbation: offsets added to the reference joint angles at t = 0.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Perturbation {
    /// Offsets in degrees by paper joint number.
    pub offsets_deg: BTreeMap<String, f64>,
}

impl Perturbation {
    /// The perturbed joints of `model` as 0-based indices, those that name a joint (by number
    /// or name), in the keys' order.
    pub fn joint_indices(&self, model: &Model) -> Vec<usize> {
        self.offsets_deg
            .keys()
            .filter_map(|k| model.joint_key(k))
            .collect()
    }
}

/// The sensor model of the ZMP that the regulators see (the sole's force/torque measurement).
///
/// Per sample: raw = true ZMP + Gaussian noise (σ = `zmp_noise_mm`, fixed seed); a first-order
/// low-pass (cut-off `zmp_cutoff_hz`, discretised exactly: y += (1 − e^(−2π f_c T)) (raw − y));
/// then `zmp_delay_samples` samples of transport delay. The zone tests of Tables 1–2 and k_fuzzy
/// use the sensed ZMP too: the regulator knows nothing else. The recording keeps both.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sensing {
    /// Cut-off of the first-order low-pass, Hz; absent: no filter. Must be below Nyquist
    /// (1 / (2 · timing.sample_s)).
    #[serde(default)]
    pub zmp_cutoff_hz: Option<f64>,
    /// Transport delay, whole samples (0..=32).
    #[serde(default)]
    pub zmp_delay_samples: usize,
    /// Standard deviation of the measurement noise per axis, mm (0: none).
    #[serde(default)]
    pub zmp_noise_mm: f64,
    /// Seed of the noise generator (the same seed gives the same run).
    #[serde(default)]
    pub noise_seed: u64,
}

impl Default for Sensing {
    /// Ideal: the regulators see the true ZMP of the current sample.
    fn default() -> Self {
        Sensing {
            zmp_cutoff_hz: None,
            zmp_delay_samples: 0,
            zmp_noise_mm: 0.0,
            noise_seed: 0,
        }
    }
}

/// Walking on (issue 19). Reconstructions beyond the paper, each with its reason.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Walk {
    /// Blend of a later step's reference from the actual post-impact state into the nominal
    /// half-step, s (see `gait::Blend`). 0.2 s: half the single support.
    pub blend_s: f64,
    /// Friction coefficient of the ground for the landing impulse check (|Λ_t| ≤ μ Λ_n).
    pub friction: f64,
    /// Fallen when the trunk (pelvis to head) tilts beyond this from the vertical, deg.
    pub fall_trunk_tilt_deg: f64,
    /// Fallen when the CoM drops below this fraction of the reference's initial CoM height.
    pub fall_com_height_fraction: f64,
    /// Recovered (metric `recovered_at_step`) once |ξ − ξ_ref| at touch-down stays under this, mm.
    pub recovered_mm: f64,
    /// The `capture_step` controller.
    pub capture_step: CaptureStep,
    /// A double-support phase after each heel strike (off by default: the paper's half-step and
    /// the walks measured before it have none).
    #[serde(skip_serializing_if = "DoubleSupport::is_default")]
    pub double_support: DoubleSupport,
    /// What steers each later step's trunk to the periodic gait's end state: `"zmp_path"` (a
    /// shift of the ZMP path inside the sole; the default) or `"pelvis"` (a horizontal shift of
    /// the pelvis by the support leg, the ZMP path kept: `gait::PelvisShift`).
    #[serde(skip_serializing_if = "TrunkSteer::is_default")]
    pub trunk_steer: TrunkSteer,
}

/// What steers a later step's trunk (`walk.trunk_steer`; see `gait::SteerBy`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TrunkSteer {
    /// A shift of the ZMP path (uses the sole's room).
    #[default]
    ZmpPath,
    /// A shift of the pelvis (the hip strategy; the ZMP path kept).
    Pelvis,
}

impl TrunkSteer {
    fn is_default(&self) -> bool {
        *self == TrunkSteer::default()
    }
}

/// A double-support phase after each heel strike of a walk (issue 19, ARCHITECTURE.md "Walking
/// on"): both soles on the ground, the trailing one welded (closed-chain dynamics), the ZMP moved
/// onto the landing sole, the trunk brought back toward the periodic gait; then the trailing foot
/// is released and the next single support is planned from the state reached.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DoubleSupport {
    /// Its duration, s (0: none, the support changes at the impact; at most 1 s).
    pub duration_s: f64,
    /// The fraction of the trunk's (and the pelvis orientation's) error from the periodic gait
    /// that the phase removes, 0–1 (default 0: the joints off the legs let their velocity fade
    /// out; measured, 1 swings the phase's ZMP reference 0.2–0.3 m out of the soles in 0.1 s).
    pub trunk_fraction: f64,
    /// The joint PD that tracks the phase's reference on every free joint, V/rad.
    pub kp_v_per_rad: f64,
    /// Its damping, V·s/rad.
    pub kd_v_s_per_rad: f64,
    /// Its output's clamp, ± V.
    pub max_v: f64,
    /// Baumgarte rate of the weld's drift correction, 1/s.
    pub baumgarte_per_s: f64,
    /// The trailing foot rolls over its toes (the toes welded, the toe pitch free: its heel can
    /// rise); `false` (the default): the whole trailing foot is welded flat (measured: on the
    /// toes alone the support polygon at the heel strike has the ZMP at its edge, and the phase
    /// ends within 1 ms).
    pub roll_over_toes: bool,
    /// Whether each sole's share of the reaction is checked (vertical force > 0, centre of
    /// pressure inside the sole; else the phase ends early). `false` makes the weld bilateral:
    /// an idealised experiment, not a physical contact.
    pub check_soles: bool,
    /// The duration the rigid impact stands for, s: the old support sole stays on the ground
    /// when the pull a two-sole impact asks of it is less than its load before the impact over
    /// this time (its load, a finite force, acts through a real impact of finite duration).
    pub impact_s: f64,
}

impl Default for DoubleSupport {
    fn default() -> Self {
        DoubleSupport {
            duration_s: 0.0,
            trunk_fraction: 0.0,
            kp_v_per_rad: 300.0,
            kd_v_s_per_rad: 10.0,
            max_v: 12.0,
            baumgarte_per_s: 20.0,
            roll_over_toes: false,
            check_soles: true,
            impact_s: 0.01,
        }
    }
}

impl DoubleSupport {
    fn is_default(&self) -> bool {
        *self == DoubleSupport::default()
    }

    fn validate(&self) -> Result<()> {
        let f = |n: &str| format!("walk.double_support.{n}");
        if !(self.duration_s.is_finite() && (0.0..=1.0).contains(&self.duration_s)) {
            return Err(Error::input(
                f("duration_s"),
                format!("expected 0 <= duration <= 1 s, got {}", self.duration_s),
            ));
        }
        if self.duration_s > 0.0 && self.duration_s < 0.01 {
            return Err(Error::input(
                f("duration_s"),
                format!(
                    "{} s is shorter than the phase can be sampled (at least 0.01 s, or 0: none)",
                    self.duration_s
                ),
            ));
        }
        if !(self.trunk_fraction.is_finite() && (0.0..=1.0).contains(&self.trunk_fraction)) {
            return Err(Error::input(
                f("trunk_fraction"),
                format!("expected 0 <= fraction <= 1, got {}", self.trunk_fraction),
            ));
        }
        for (v, n) in [
            (self.kp_v_per_rad, "kp_v_per_rad"),
            (self.kd_v_s_per_rad, "kd_v_s_per_rad"),
            (self.max_v, "max_v"),
            (self.baumgarte_per_s, "baumgarte_per_s"),
            (self.impact_s, "impact_s"),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::input(
                    f(n),
                    format!("expected a number >= 0, got {v}"),
                ));
            }
        }
        Ok(())
    }
}

impl Default for Walk {
    fn default() -> Self {
        Walk {
            blend_s: 0.2,
            friction: 0.8,
            fall_trunk_tilt_deg: 45.0,
            fall_com_height_fraction: 0.7,
            recovered_mm: 20.0,
            capture_step: CaptureStep::default(),
            double_support: DoubleSupport::default(),
            trunk_steer: TrunkSteer::default(),
        }
    }
}

impl Walk {
    fn is_default(&self) -> bool {
        *self == Walk::default()
    }

    fn validate(&self) -> Result<()> {
        let nonneg = |v: f64, what: &str| -> Result<()> {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(Error::input(
                    format!("walk.{what}"),
                    format!("expected a number >= 0, got {v}"),
                ))
            }
        };
        nonneg(self.blend_s, "blend_s")?;
        nonneg(self.friction, "friction")?;
        nonneg(self.recovered_mm, "recovered_mm")?;
        self.double_support.validate()?;
        if !(self.fall_trunk_tilt_deg > 0.0 && self.fall_trunk_tilt_deg <= 90.0) {
            return Err(Error::input(
                "walk.fall_trunk_tilt_deg",
                "expected 0 < tilt <= 90 deg",
            ));
        }
        if !(self.fall_com_height_fraction > 0.0 && self.fall_com_height_fraction < 1.0) {
            return Err(Error::input(
                "walk.fall_com_height_fraction",
                "expected 0 < fraction < 1",
            ));
        }
        let c = &self.capture_step;
        let cs = |f: &str| format!("walk.capture_step.{f}");
        if !c.k_xi.is_finite() || (c.k_xi != 0.0 && c.k_xi <= 1.0) {
            return Err(Error::input(
                cs("k_xi"),
                format!(
                    "k_xi = {} makes the capture-point loop unstable: in the form p_ref' = p_ref + k_xi (ξ − ξ_ref) the error obeys ė = −ω (k_xi − 1) e, so k_xi must be > 1 (or 0: off)",
                    c.k_xi
                ),
            ));
        }
        for (v, f) in [
            (c.zmp_margin_m, "zmp_margin_m"),
            (c.max_adjust_x_m, "max_adjust_x_m"),
            (c.max_width_m, "max_width_m"),
            (c.min_width_m, "min_width_m"),
            (c.replan_from_s, "replan_from_s"),
            (c.replan_until_s, "replan_until_s"),
            (c.swing_kp, "swing_kp"),
            (c.swing_kd, "swing_kd"),
            (c.zmp_offset_ramp_s, "zmp_offset_ramp_s"),
            (c.swing_max_v, "swing_max_v"),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::input(
                    cs(f),
                    format!("expected a number >= 0, got {v}"),
                ));
            }
        }
        if !(c.replan_every_s.is_finite() && c.replan_every_s > 0.0) {
            return Err(Error::input(
                cs("replan_every_s"),
                "expected a positive period",
            ));
        }
        if c.min_width_m > c.max_width_m {
            return Err(Error::input(cs("min_width_m"), "larger than max_width_m"));
        }
        // The sole of the built-in body is about 0.26 x 0.10 m: b must lie inside it.
        if c.offset_b_m[0].abs() > 0.13
            || c.offset_b_m[1].abs() > 0.05
            || !c.offset_b_m.iter().all(|x| x.is_finite())
        {
            return Err(Error::input(
                cs("offset_b_m"),
                format!(
                    "({}, {}) m lies outside the sole (half size 0.13 x 0.05 m)",
                    c.offset_b_m[0], c.offset_b_m[1]
                ),
            ));
        }
        if c.zmp_margin_m >= 0.05 {
            return Err(Error::input(
                cs("zmp_margin_m"),
                "must be less than the sole's half width (0.05 m)",
            ));
        }
        Ok(())
    }
}

/// The fifth controller, `capture_step` (issue 19): Eq. 1 with the PID local regulator, plus
/// (a) capture-point feedback on the ZMP reference in the IHMC form
/// p_ref' = p_ref + k_xi (ξ − ξ_ref), clamped into the sole less `zmp_margin_m` (error dynamics
/// ė = −ω (k_xi − 1) e: stable only for k_xi > 1), (b) step adjustment: during the swing the
/// landing sole's centre moves by the predicted ξ error at touch-down, linearised about the
/// reference: Δu = e_p + (e_ξ − e_p) e^{ω (T − t)} − b, e_ξ = ξ − ξ_ref(t), e_p = p − p_ref(t)
/// held (Khadiv et al.'s u_T about the plan, whose own DCM offset is kept), within the reach
/// limits, by IK at the posture predicted for touch-down, the swing leg re-planned by smooth
/// ramps and tracked by a joint PD; each later step's re-plan also moves its landing by ξ's
/// predicted error (`walk::Landing::FollowCapturePoint`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CaptureStep {
    /// k_xi of the ξ feedback (> 1; Atlas 1.5–2.5), or 0: (a) off, the default (measured, issue
    /// 19: with k_xi = 2 the trunk takes the ZMP correction, leans, and every perturbed walk falls).
    pub k_xi: f64,
    /// The feedback's ZMP target stays this far inside the sole, m.
    pub zmp_margin_m: f64,
    /// Step adjustment on (b).
    pub step_adjust: bool,
    /// b: an extra offset of ξ at touch-down from the landing sole's centre beyond the
    /// reference's (x, y in the current step frame), m; within the sole's half size.
    pub offset_b_m: [f64; 2],
    /// Largest change of the landing point along x, m.
    pub max_adjust_x_m: f64,
    /// The landing sole's centre stays within this lateral distance of the support sole's, m.
    pub max_width_m: f64,
    /// ... and no closer than this (the cross-over limit: the feet must not collide), m.
    pub min_width_m: f64,
    /// Re-plan from this time into the swing, s, every `replan_every_s`, until `replan_until_s`
    /// before the planned touch-down.
    pub replan_from_s: f64,
    /// Re-planning period, s.
    pub replan_every_s: f64,
    /// No re-planning in the last part of the swing, s.
    pub replan_until_s: f64,
    /// Swing-leg joint PD (hip, knee, ankle): V/rad.
    pub swing_kp: f64,
    /// Swing-leg joint PD: V·s/rad.
    pub swing_kd: f64,
    /// The swing-leg PD's output per joint is clamped to ±this, V (the motor's voltage range:
    /// a stiff PD on a perturbed joint would otherwise ask for tens of volts at once).
    pub swing_max_v: f64,
    /// A later step's re-plan offsets its ZMP path by a constant P (ramped in over
    /// `zmp_offset_ramp_s`, within the sole less `zmp_margin_m`) chosen so that the linear
    /// inverted pendulum brings ξ back to the plan by the step's end, and moves the CoM path
    /// with it (`gait::ZmpOffset`); what P cannot absorb the landing takes. Off: the re-plan's
    /// ZMP path is the nominal one.
    pub zmp_offset: bool,
    /// The ramp of that offset, s.
    pub zmp_offset_ramp_s: f64,
}

impl Default for CaptureStep {
    fn default() -> Self {
        CaptureStep {
            k_xi: 0.0,
            zmp_margin_m: 0.02,
            step_adjust: true,
            offset_b_m: [0.0, 0.0],
            max_adjust_x_m: 0.2,
            max_width_m: 0.45,
            min_width_m: 0.12,
            replan_from_s: 0.02,
            replan_every_s: 0.02,
            replan_until_s: 0.08,
            swing_kp: 1500.0,
            swing_kd: 30.0,
            swing_max_v: 12.0,
            zmp_offset: true,
            zmp_offset_ramp_s: 0.1,
        }
    }
}

/// Longest transport delay of the ZMP sensor, samples.
pub const MAX_SENSOR_DELAY: usize = 32;

/// Which local regulator.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LocalKind {
    /// PID of Eq. 4 with the schedule of Table 2.
    Pid,
    /// Mamdani fuzzy regulator of Eqs. 5–6 scaled by k_fuzzy.
    Fuzzy,
}

/// One scheduled gain (a row of Table 1 or 2): within [min, max], changed by `inc` or `dec` per
/// sample.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Schedule {
    /// Paper joint numbers the row applies to.
    pub joints: Vec<usize>,
    /// Least value.
    pub min: f64,
    /// Greatest value.
    pub max: f64,
    /// Change per sample while growing.
    pub inc: f64,
    /// Change per sample while shrinking.
    pub dec: f64,
    /// Value at t = 0.
    pub initial: f64,
}

/// A PID whose three gains are scheduled.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScheduledPid {
    /// Proportional gain rows.
    pub kp: Vec<Schedule>,
    /// Integral gain rows.
    pub ki: Vec<Schedule>,
    /// Derivative gain rows.
    pub kd: Vec<Schedule>,
}

/// A copy of a support-leg joint's correction onto its swing-leg twin.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Twin {
    /// Support-leg joint (paper number).
    pub from: usize,
    /// Swing-leg joint that receives the same correction.
    pub to: usize,
    /// Factor applied (+1 or −1, by the axis conventions).
    pub sign: f64,
}

/// The fuzzy local regulator.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FuzzyConfig {
    /// A MATLAB .fis or fuzzylite .fll file (relative to the scenario; `builtin:paper-regulator` for the
    /// built-in default). Ignored when `inline` is given.
    #[serde(default)]
    pub file: Option<String>,
    /// The system inline, in the engine's serde form.
    #[serde(default)]
    pub inline: Option<toml::Value>,
    /// Scale of the fuzzy input 1 (joint error): input₁ = scale · Δq (Δq in rad).
    pub error_scale: f64,
    /// Scale of input 2 (error change per sample): input₂ = scale · (Δq(tᵢ) − Δq(tᵢ₋₁)).
    pub error_change_scale: f64,
    /// Scale of the output: Δu = k_fuzzy · output_scale · output (Eq. 6).
    pub output_scale: f64,
    /// The k_fuzzy schedule (grows inside the zone, shrinks outside).
    pub k_fuzzy: Schedule,
}

/// The regulators of Eqs. 1–6.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Control {
    /// The local regulator used by `halfstep run` (`compare` runs both).
    pub local: LocalKind,
    /// Half-width of the zone around the ZMP reference, mm.
    pub zone_mm: f64,
    /// Hysteresis of the zone test, mm (absent: 0, the paper's plain test |ΔZMP| > zone): a
    /// direction counts as outside once |ΔZMP| > zone + h and as inside again once
    /// |ΔZMP| < zone − h, so that the schedules of Tables 1–2 and k_fuzzy do not switch at every
    /// sample while the ZMP hovers at the zone's edge.
    #[serde(default)]
    pub zone_hysteresis_mm: f64,
    /// Joints compensating the ZMP deviation in x (Eq. 2).
    pub zmp_x_joints: Vec<usize>,
    /// Joints compensating the ZMP deviation in y (Eq. 3).
    pub zmp_y_joints: Vec<usize>,
    /// Sign of Δu_ZMP at each compensating joint, by paper number (absent: +1).
    pub zmp_signs: BTreeMap<String, f64>,
    /// Table 1: the ZMP PID gains (Δu per mm of ZMP deviation).
    pub zmp_pid: ScheduledPid,
    /// Joints with a local regulator.
    pub local_joints: Vec<usize>,
    /// Table 2: the local PID gains (Δu per rad of joint error).
    pub local_pid: ScheduledPid,
    /// The fuzzy regulator.
    pub fuzzy: FuzzyConfig,
    /// Support-leg corrections copied to the swing leg.
    pub twins: Vec<Twin>,
}

/// `file:line: what` where `what` (a checked field's path: `control.zone_mm`,
/// `perturbation.offsets_deg."9"`, `control.zmp_pid.kp.2.max`) is found in `text` (the
/// scenario file), else `file: what`.
fn located(file: &str, text: &str, what: &str) -> String {
    match line_of(text, what) {
        Some(l) => format!("{file}:{l}: {what}"),
        None => format!("{file}: {what}"),
    }
}

/// The 1-based line of `text` (a TOML file) that spells the deepest part of `path` it holds: a
/// key, a table's header, an array's element (a field left at its default names its table's
/// line). None when the file does not parse or holds no part of the path.
pub(crate) fn line_of(text: &str, path: &str) -> Option<usize> {
    use toml::de::{DeTable, DeValue};
    let doc = DeTable::parse(text).ok()?;
    let mut span: Option<std::ops::Range<usize>> = None;
    let mut table = Some(doc.get_ref());
    let mut array = None;
    for seg in crate::sweep::segments(path) {
        let next = match (table, array) {
            (Some(t), _) => t
                .iter()
                .find(|(k, _)| k.get_ref().as_ref() == seg.as_str())
                .map(|(k, v)| (k.span(), v.get_ref())),
            (None, Some(a)) => seg
                .parse::<usize>()
                .ok()
                .and_then(|i| <toml::de::DeArray as AsRef<[_]>>::as_ref(a).get(i))
                .map(|v| (v.span(), v.get_ref())),
            _ => None,
        };
        let Some((sp, v)) = next else { break };
        span = Some(sp);
        (table, array) = match v {
            DeValue::Table(t) => (Some(t), None),
            DeValue::Array(a) => (None, Some(a)),
            _ => (None, None),
        };
    }
    span.map(|s| text[..s.start.min(text.len())].matches('\n').count() + 1)
}

/// The first line's prefix of a recovery file ([`Scenario::to_recovery_toml`]).
const RECOVERY_HEAD: &str = "# halfstep recovery; base_dir = ";

impl Scenario {
    /// Parses a scenario; `name` (a file name) appears in error messages with the line.
    pub fn from_toml(text: &str, name: &str) -> Result<Scenario> {
        let s: Scenario =
            toml::from_str(text).map_err(|e| crate::error::toml_error(name, text, e))?;
        s.validate().map_err(|e| match e {
            Error::Input { what, msg } => Error::input(located(name, text, &what), msg),
            other => other,
        })?;
        Ok(s)
    }

    /// Reads a scenario file.
    pub fn load(path: &Path) -> Result<Scenario> {
        let text = read_text(path)?;
        let mut s = Scenario::from_toml(&text, &path.display().to_string())?;
        s.base_dir = path.parent().map(Path::to_path_buf);
        s.source = Some(path.display().to_string());
        Ok(s)
    }

    /// The built-in paper scenario (PID local regulator).
    pub fn paper() -> Scenario {
        Scenario::from_toml(PAPER_PID_TOML, "scenarios/paper-pid.toml")
            .expect("built-in scenario is valid")
    }

    /// The built-in paper scenario with the fuzzy local regulator.
    pub fn paper_fuzzy() -> Scenario {
        Scenario::from_toml(PAPER_FUZZY_TOML, "scenarios/paper-fuzzy.toml")
            .expect("built-in scenario is valid")
    }

    /// As TOML text.
    pub fn to_toml(&self) -> String {
        toml::to_string_pretty(self).unwrap_or_default()
    }

    /// The workbench's recovery file: [`Scenario::to_toml`] after a first comment line that
    /// keeps the folder the scenario's relative paths (`body.file`, `control.fuzzy.file`)
    /// resolve against, `# halfstep recovery; base_dir = "…"` (a TOML string; a non-UTF-8 path
    /// is kept lossily). Read back with [`Scenario::load_recovery`].
    pub fn to_recovery_toml(&self) -> String {
        let head = match &self.base_dir {
            Some(d) => format!(
                "{RECOVERY_HEAD}{}\n",
                toml::Value::String(d.to_string_lossy().into_owned())
            ),
            None => String::new(),
        };
        head + &self.to_toml()
    }

    /// Reads a recovery file written by [`Scenario::to_recovery_toml`]: the scenario, with its
    /// `base_dir` the one recorded in the first line (without that line, the file's folder, as
    /// [`Scenario::load`]), so that relative paths resolve as they did before the crash.
    pub fn load_recovery(path: &Path) -> Result<Scenario> {
        let text = read_text(path)?;
        let mut s = Scenario::from_toml(&text, &path.display().to_string())?;
        s.base_dir = path.parent().map(Path::to_path_buf);
        if let Some(rest) = text
            .lines()
            .next()
            .and_then(|l| l.strip_prefix(RECOVERY_HEAD))
            && let Ok(t) = toml::from_str::<toml::Table>(&format!("d = {rest}"))
            && let Some(toml::Value::String(d)) = t.get("d")
        {
            s.base_dir = Some(PathBuf::from(d));
        }
        Ok(s)
    }

    /// A stable 64-bit FNV-1a hash of the scenario's canonical TOML, as 16 hex digits.
    pub fn hash(&self) -> String {
        let mut h: u64 = 0xcbf29ce484222325;
        for b in self.to_toml().bytes() {
            h ^= b as u64;
            h = h.wrapping_mul(0x100000001b3);
        }
        format!("{h:016x}")
    }

    /// Resolves a path given in the scenario against its directory.
    pub fn resolve(&self, p: &str) -> PathBuf {
        let pb = PathBuf::from(p);
        match (&self.base_dir, pb.is_absolute()) {
            (Some(d), false) => d.join(pb),
            _ => pb,
        }
    }

    /// Builds the model: the built-in body (body file, size) or the `[model]` robot re-rooted at
    /// its support sole; the actuators of `[actuator]`. A robot's joint keys and numbers are
    /// checked here, against its model.
    pub fn build_model(&self) -> Result<Model> {
        if let Some(src) = &self.model {
            return Ok(self.build_robot(src)?.0.model);
        }
        self.build_body()
    }

    /// The built-in body of `[body]` with the `[actuator]` drive.
    fn build_body(&self) -> Result<Model> {
        let table = match &self.body.file {
            Some(f) => BodyTable::load(&self.resolve(f))?,
            None => BodyTable::default_table(),
        };
        let act = self.actuator;
        model::build_humanoid(&table, self.body.mass_kg, self.body.height_m, &|_| act)
    }

    /// The `[model]` robot: imported, its map read, re-rooted at the support leg's sole, driven
    /// by `[actuator]` (not the ground joints), its joints checked against the scenario.
    pub fn build_robot(
        &self,
        src: &ModelSource,
    ) -> Result<(crate::robot::Rerooted, crate::robot::RobotMap)> {
        self.build_robot_in(src)
            .map_err(|e| match (e, &self.source) {
                (Error::Input { what, msg }, Some(file)) => {
                    let text = std::fs::read_to_string(file).unwrap_or_default();
                    Error::input(located(file, &text, &what), msg)
                }
                (e, _) => e,
            })
    }

    fn build_robot_in(
        &self,
        src: &ModelSource,
    ) -> Result<(crate::robot::Rerooted, crate::robot::RobotMap)> {
        let urdf = self.model_file(src, &src.urdf, "model.urdf")?;
        let opts = crate::urdf::ImportOptions {
            package_path: self.package_dirs(src),
            ros_package_path: true,
            base_dir: urdf.parent().map(Path::to_path_buf),
            locked: self.locked_joints(src)?,
        };
        let imp = crate::urdf::import(&read_text(&urdf)?, &urdf.display().to_string(), &opts)?;
        let map =
            crate::robot::RobotMap::load(&self.model_file(src, &src.map, "model.map")?, &imp)?;
        let sole = match src.support {
            Side::Right => map.right.sole_link.clone(),
            Side::Left => map.left.sole_link.clone(),
        };
        let mut rr = crate::robot::reroot(&imp, &sole, Some(&map))?;
        let act = self.actuator;
        rr.model = rr.model.with_actuators(|j| match j.role {
            model::Role::GroundContact => Actuator::None,
            _ => act,
        })?;
        self.validate_in(Some(&JointSpace::of(&rr.model)))?;
        Ok((rr, map))
    }

    /// The `[model]`'s folders searched first for `package://NAME` (relative to the scenario).
    fn package_dirs(&self, src: &ModelSource) -> Vec<PathBuf> {
        src.package_path.iter().map(|p| self.resolve(p)).collect()
    }

    /// A file the `[model]` names (`what`: its field): `package://NAME/…` on
    /// [`Scenario::package_dirs`], then `ROS_PACKAGE_PATH`; any other path relative to the
    /// scenario's folder.
    fn model_file(&self, src: &ModelSource, f: &str, what: &str) -> Result<PathBuf> {
        if !f.starts_with("package://") {
            return Ok(self.resolve(f));
        }
        let opts = crate::urdf::ImportOptions {
            package_path: self.package_dirs(src),
            ros_package_path: true,
            base_dir: self.base_dir.clone(),
            locked: Vec::new(),
        };
        crate::urdf::resolve_package(f, &opts).ok_or_else(|| {
            Error::input(
                what,
                format!("`{f}`: the package is not on model.package_path or ROS_PACKAGE_PATH"),
            )
        })
    }

    /// The `[model]` robot's SRDF posture (`model.srdf`, `model.posture`) on `rr`'s joints: (joint
    /// index, angle in the re-rooted model's sign, rad) for every joint it names; empty without
    /// one. A posture joint the robot lacks (merged, locked) is left out.
    pub fn robot_posture(&self, rr: &crate::robot::Rerooted) -> Result<Vec<(usize, f64)>> {
        let Some(src) = &self.model else {
            return Ok(Vec::new());
        };
        let mut out = Vec::new();
        for (name, v) in self.srdf_posture(src)? {
            if let Some(i) = rr.model.joints.iter().position(|j| j.name == name)
                && let crate::robot::JointSource::Imported { sign, .. } = rr.joint_source[i]
            {
                out.push((i, sign * v));
            }
        }
        Ok(out)
    }

    /// The `[model]`'s SRDF posture by URDF joint name (URDF angles, rad); empty without
    /// `model.srdf` and `model.posture` (`validate` refuses one without the other).
    fn srdf_posture(&self, src: &ModelSource) -> Result<Vec<(String, f64)>> {
        let (Some(srdf), Some(state)) = (&src.srdf, &src.posture) else {
            return Ok(Vec::new());
        };
        let path = self.model_file(src, srdf, "model.srdf")?;
        let text = read_text(&path)?;
        crate::robot::srdf_posture(&text, &path.display().to_string(), state)
    }

    /// `model.lock`'s joints with their angles (URDF sign, rad): the SRDF posture's where it
    /// names them, else 0.
    fn locked_joints(&self, src: &ModelSource) -> Result<Vec<(String, f64)>> {
        if src.lock.is_empty() {
            return Ok(Vec::new());
        }
        let posture = self.srdf_posture(src)?;
        Ok(src
            .lock
            .iter()
            .map(|n| {
                let a = posture
                    .iter()
                    .find(|(p, _)| p == n)
                    .map_or(0.0, |(_, v)| *v);
                (n.clone(), a)
            })
            .collect())
    }

    /// Number of control samples in the half-step.
    pub fn samples(&self) -> usize {
        (self.timing.duration_s / self.timing.sample_s).round() as usize
    }

    /// Checks every field (ranges, lengths, joint numbers); what `from_toml` runs after parsing.
    ///
    /// Long on purpose (~220 lines): a flat list of checks, one per field and in the file's
    /// order, each naming its field; nothing to gain from splitting it.
    pub fn validate(&self) -> Result<()> {
        match self.model {
            // A robot's joints are checked against its model when it is built.
            Some(_) => self.validate_in(None),
            None => self.validate_in(Some(&JointSpace::paper())),
        }
    }

    /// [`Scenario::validate`] with the joint checks against `js` (`None`: skipped).
    fn validate_in(&self, js: Option<&JointSpace>) -> Result<()> {
        let pos = |v: f64, what: &str| -> Result<()> {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(Error::input(
                    what,
                    format!("expected a positive number, got {v}"),
                ))
            }
        };
        pos(self.timing.duration_s, "timing.duration_s")?;
        pos(self.timing.sample_s, "timing.sample_s")?;
        if self.timing.duration_s > 5.0 {
            return Err(Error::input(
                "timing.duration_s",
                "a half-step longer than 5 s is not a half-step",
            ));
        }
        if self.timing.sample_s > self.timing.duration_s / 10.0 {
            return Err(Error::input(
                "timing.sample_s",
                "expected at least 10 samples per half-step",
            ));
        }
        if self.timing.substeps == 0 || self.timing.substeps > 100 {
            return Err(Error::input("timing.substeps", "expected 1..=100"));
        }
        if !(1..=1000).contains(&self.timing.steps) {
            return Err(Error::input(
                "timing.steps",
                format!("expected 1..=1000 half-steps, got {}", self.timing.steps),
            ));
        }
        if self.timing.steps > 1 && !self.timing.end_at_touchdown {
            return Err(Error::input(
                "timing.steps",
                "walking on needs timing.end_at_touchdown = true (the support changes at heel strike)",
            ));
        }
        self.walk.validate()?;
        if let Some(m) = &self.model
            && m.srdf.is_some() != m.posture.is_some()
        {
            return Err(Error::input(
                "model.posture",
                "model.srdf and model.posture go together",
            ));
        }
        self.actuator.validate("actuator")?;
        let nv = js.map(|j| j.nv);
        let joint = |j: usize, what: &str| -> Result<()> {
            match js {
                Some(js) => js.joint(j, what),
                None => Ok(()),
            }
        };
        let key = |k: &str, what: &str| -> Result<Option<usize>> {
            js.map(|js| js.key(k, &format!("{what}.\"{k}\"")))
                .transpose()
        };
        let g = &self.gait;
        // A scenario's joint numbers are its model's: the roles say which are held and which
        // are trunk joints.
        increasing(&g.times_s, "gait.times_s")?;
        for (k, v) in &g.joints_deg {
            let j = key(k, "gait.joints_deg")?;
            if v.len() != g.times_s.len() {
                return Err(Error::input(
                    format!("gait.joints_deg.\"{k}\""),
                    format!(
                        "expected {} values (one per keyframe time), got {}",
                        g.times_s.len(),
                        v.len()
                    ),
                ));
            }
            if let (Some(js), Some(j)) = (js, j)
                && js.roles.held.contains(j - 1)
            {
                return Err(Error::input(
                    format!("gait.joints_deg.\"{k}\""),
                    format!(
                        "joints {} are held (support foot flat) and stay at 0",
                        number_runs(js.roles.held.iter(), "-")
                    ),
                ));
            }
            if v.iter().any(|x| !x.is_finite()) {
                return Err(Error::input(
                    format!("gait.joints_deg.\"{k}\""),
                    "non-finite value",
                ));
            }
        }
        for &c in &g.compensating {
            joint(c, "gait.compensating")?;
            // The trunk's joints, or the support hip's roll and pitch (a robot whose trunk lacks
            // a roll or a pitch: the whole upper body, swing leg included, turns about the hip).
            let hip = js
                .and_then(|js| js.roles.support.as_ref())
                .map(|l| [l.hip_roll, l.hip_pitch]);
            if let Some(js) = js
                && !js.roles.trunk.contains(&(c - 1))
                && !hip.is_some_and(|h| h.contains(&(c - 1)))
            {
                return Err(Error::input(
                    "gait.compensating",
                    format!(
                        "joint {c}: compensating joints must be trunk joints {}{}",
                        number_runs(js.roles.trunk.iter().copied(), "..="),
                        match hip {
                            Some(h) => format!(
                                " or the support hip's roll {} or pitch {}",
                                h[0] + 1,
                                h[1] + 1
                            ),
                            None => String::new(),
                        }
                    ),
                ));
            }
            let named = js.and_then(|js| js.name(c));
            if g.joints_deg.contains_key(&c.to_string())
                || named.is_some_and(|n| g.joints_deg.contains_key(n))
            {
                return Err(Error::input(
                    "gait.compensating",
                    format!("joint {c} is also prescribed in gait.joints_deg"),
                ));
            }
        }
        if (g.times_s.first().copied().unwrap_or(1.0)).abs() > 1e-12
            || (g.times_s.last().copied().unwrap_or(0.0) - self.timing.duration_s).abs() > 1e-9
        {
            return Err(Error::input(
                "gait.times_s",
                "must start at 0 and end at timing.duration_s",
            ));
        }
        let z = &self.zmp_reference;
        increasing(&z.times_s, "zmp_reference.times_s")?;
        if z.x_m.len() != z.times_s.len() || z.y_m.len() != z.times_s.len() {
            return Err(Error::input(
                "zmp_reference",
                "x_m and y_m need one value per knot time",
            ));
        }
        if !(z.margin_m.is_finite() && z.margin_m >= 0.0) {
            return Err(Error::input(
                "zmp_reference.margin_m",
                "expected a non-negative number",
            ));
        }
        let mut offset_joints = Vec::new();
        for (k, v) in &self.perturbation.offsets_deg {
            if let Some(j) = key(k, "perturbation.offsets_deg")? {
                if offset_joints.contains(&j) {
                    return Err(Error::input(
                        format!("perturbation.offsets_deg.\"{k}\""),
                        format!("joint {j} is given twice (by number and by name)"),
                    ));
                }
                offset_joints.push(j);
            }
            if !(v.is_finite() && v.abs() <= 45.0) {
                return Err(Error::input(
                    format!("perturbation.offsets_deg.\"{k}\""),
                    format!("expected |offset| <= 45 deg, got {v}"),
                ));
            }
        }
        let sn = &self.sensing;
        if let Some(fc) = sn.zmp_cutoff_hz {
            let nyquist = 0.5 / self.timing.sample_s;
            if !(fc.is_finite() && fc > 0.0 && fc < nyquist) {
                return Err(Error::input(
                    "sensing.zmp_cutoff_hz",
                    format!(
                        "expected a cut-off in (0, {nyquist} Hz) (below Nyquist of the {} s sample), got {fc}",
                        self.timing.sample_s
                    ),
                ));
            }
        }
        if sn.zmp_delay_samples > MAX_SENSOR_DELAY {
            return Err(Error::input(
                "sensing.zmp_delay_samples",
                format!(
                    "expected 0..={MAX_SENSOR_DELAY} samples, got {}",
                    sn.zmp_delay_samples
                ),
            ));
        }
        if !(sn.zmp_noise_mm.is_finite() && sn.zmp_noise_mm >= 0.0) {
            return Err(Error::input(
                "sensing.zmp_noise_mm",
                format!("expected a non-negative number, got {}", sn.zmp_noise_mm),
            ));
        }
        let c = &self.control;
        if !(c.zone_mm.is_finite() && c.zone_mm > 0.0) {
            return Err(Error::input(
                "control.zone_mm",
                format!("expected a zone half-width > 0 mm, got {}", c.zone_mm),
            ));
        }
        if !(c.zone_hysteresis_mm.is_finite()
            && c.zone_hysteresis_mm >= 0.0
            && c.zone_hysteresis_mm < c.zone_mm)
        {
            return Err(Error::input(
                "control.zone_hysteresis_mm",
                format!(
                    "expected 0 <= h < zone_mm ({}), got {}",
                    c.zone_mm, c.zone_hysteresis_mm
                ),
            ));
        }
        for (list, what) in [
            (&c.zmp_x_joints, "control.zmp_x_joints"),
            (&c.zmp_y_joints, "control.zmp_y_joints"),
            (&c.local_joints, "control.local_joints"),
        ] {
            for &j in list {
                joint(j, what)?;
                if js.is_some_and(|js| js.is_ground(j)) {
                    return Err(Error::input(
                        what,
                        format!("joint {j} is an unactuated ground-contact joint"),
                    ));
                }
            }
        }
        for k in c.zmp_signs.keys() {
            let what = format!("control.zmp_signs.\"{k}\"");
            let j: usize = k.parse().map_err(|_| {
                Error::input(&what, "keys are joint numbers, as in control.zmp_x_joints")
            })?;
            joint(j, &what)?;
        }
        for (pid, what) in [
            (&c.zmp_pid, "control.zmp_pid"),
            (&c.local_pid, "control.local_pid"),
        ] {
            for (rows, g) in [(&pid.kp, "kp"), (&pid.ki, "ki"), (&pid.kd, "kd")] {
                for (i, r) in rows.iter().enumerate() {
                    schedule_ok(r, &format!("{what}.{g}[{i}]"), nv)?;
                }
            }
        }
        schedule_ok(&c.fuzzy.k_fuzzy, "control.fuzzy.k_fuzzy", nv)?;
        for (v, w) in [
            (c.fuzzy.error_scale, "error_scale"),
            (c.fuzzy.error_change_scale, "error_change_scale"),
            (c.fuzzy.output_scale, "output_scale"),
        ] {
            if !v.is_finite() {
                return Err(Error::input(
                    format!("control.fuzzy.{w}"),
                    "expected a finite number",
                ));
            }
        }
        for (i, t) in c.twins.iter().enumerate() {
            joint(t.from, &format!("control.twins[{i}].from"))?;
            joint(t.to, &format!("control.twins[{i}].to"))?;
        }
        Ok(())
    }
}

/// Joint indices (increasing) as joint numbers in runs: `1-6`, `28..=48`, `3, 7-9` with `sep`
/// between a run's ends.
fn number_runs(ix: impl Iterator<Item = usize>, sep: &str) -> String {
    let mut runs: Vec<(usize, usize)> = Vec::new();
    for i in ix.map(|i| i + 1) {
        match runs.last_mut() {
            Some((_, hi)) if *hi + 1 == i => *hi = i,
            _ => runs.push((i, i)),
        }
    }
    let run = |&(lo, hi): &(usize, usize)| {
        if lo == hi {
            lo.to_string()
        } else {
            format!("{lo}{sep}{hi}")
        }
    };
    runs.iter().map(run).collect::<Vec<_>>().join(", ")
}

/// A file's text; an error names the file.
fn read_text(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| Error::Io {
        path: path.display().to_string(),
        source: e,
    })
}

fn increasing(t: &[f64], what: &str) -> Result<()> {
    if t.len() < 2 {
        return Err(Error::input(what, "expected at least two times"));
    }
    for w in t.windows(2) {
        if !(w[1] > w[0]) || !w[0].is_finite() || !w[1].is_finite() {
            return Err(Error::input(
                what,
                format!("times must increase strictly ({} then {})", w[0], w[1]),
            ));
        }
    }
    Ok(())
}

fn schedule_ok(r: &Schedule, what: &str, nv: Option<usize>) -> Result<()> {
    for (v, f) in [
        (r.min, "min"),
        (r.max, "max"),
        (r.inc, "inc"),
        (r.dec, "dec"),
        (r.initial, "initial"),
    ] {
        if !v.is_finite() {
            return Err(Error::input(
                format!("{what}.{f}"),
                "expected a finite number",
            ));
        }
    }
    if r.min > r.max {
        return Err(Error::input(
            what,
            format!("min {} is above max {}", r.min, r.max),
        ));
    }
    if r.inc < 0.0 || r.dec < 0.0 {
        return Err(Error::input(what, "inc and dec are magnitudes (>= 0)"));
    }
    if r.initial < r.min || r.initial > r.max {
        return Err(Error::input(
            format!("{what}.initial"),
            format!("expected within [{}, {}]", r.min, r.max),
        ));
    }
    if let Some(nv) = nv
        && let Some(j) = r.joints.iter().find(|&&j| !(1..=nv).contains(&j))
    {
        return Err(Error::input(
            format!("{what}.joints"),
            format!("joint number {j} is not in 1..={nv}"),
        ));
    }
    Ok(())
}

/// What a scenario's joint checks need of its model: the joint count, the roles (held, trunk,
/// ground) and, for a robot, the joint names its keys may use.
struct JointSpace {
    /// Number of joints.
    nv: usize,
    /// The model's roles.
    roles: crate::model::Roles,
    /// The joint names keys may use (a `[model]` robot); `None`: numbers only.
    names: Option<Vec<String>>,
}

impl JointSpace {
    /// The built-in body: joints 1..=54 by number.
    fn paper() -> JointSpace {
        JointSpace {
            nv: PAPER_NJ,
            roles: model::paper_roles(),
            names: None,
        }
    }

    /// A model's joints, by number or by name.
    fn of(model: &Model) -> JointSpace {
        JointSpace {
            nv: model.nv(),
            roles: model.roles.clone(),
            names: Some(model.joints.iter().map(|j| j.name.clone()).collect()),
        }
    }

    fn joint(&self, j: usize, what: &str) -> Result<()> {
        if (1..=self.nv).contains(&j) {
            Ok(())
        } else {
            Err(Error::input(
                what,
                format!("joint number {j} is not in 1..={}", self.nv),
            ))
        }
    }

    /// A key's joint number (1-based): a number, or a joint name where names are allowed.
    fn key(&self, k: &str, what: &str) -> Result<usize> {
        if let Ok(j) = k.parse::<usize>() {
            self.joint(j, what)?;
            return Ok(j);
        }
        match &self.names {
            Some(n) => n.iter().position(|n| n == k).map(|i| i + 1).ok_or_else(|| {
                Error::input(
                    what,
                    format!("no joint of the model is named `{k}` (keys are joint numbers 1..={} or names)", self.nv),
                )
            }),
            None => Err(Error::input(
                what,
                format!("keys are paper joint numbers 1..={}", self.nv),
            )),
        }
    }

    fn name(&self, j: usize) -> Option<&str> {
        self.names
            .as_ref()?
            .get(j.checked_sub(1)?)
            .map(String::as_str)
    }

    fn is_ground(&self, j: usize) -> bool {
        self.roles.ground.is_some_and(|g| g.contains(&(j - 1)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_recovery_file_keeps_the_scenarios_folder() {
        let dir = std::env::temp_dir().join(format!("halfstep-recovery-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut sc = Scenario::paper();
        sc.body.file = Some("my-body.toml".into());
        let from = PathBuf::from("/data/robots/\"mine\" é");
        sc.base_dir = Some(from.clone());
        let path = dir.join("recovery.toml");
        crate::io::write_atomic(&path, sc.to_recovery_toml().as_bytes()).unwrap();
        let back = Scenario::load_recovery(&path).unwrap();
        assert_eq!(back, sc);
        assert_eq!(back.resolve("my-body.toml"), from.join("my-body.toml"));
        // A plain scenario file read as a recovery file: its own folder, as `load`.
        std::fs::write(&path, Scenario::paper().to_toml()).unwrap();
        assert_eq!(Scenario::load_recovery(&path).unwrap().base_dir, Some(dir));
    }

    #[test]
    fn builtin_scenarios_parse_and_round_trip() {
        let s = Scenario::paper();
        let again = Scenario::from_toml(&s.to_toml(), "round-trip").unwrap();
        assert_eq!(s, again);
        assert_eq!(s.hash(), again.hash());
        let f = Scenario::paper_fuzzy();
        assert_eq!(f.control.local, LocalKind::Fuzzy);
        assert_ne!(s.hash(), f.hash());
    }

    /// The 1-based number of the first line of `text` that starts with `start`.
    fn line_starting(text: &str, start: &str) -> usize {
        1 + text.lines().position(|l| l.starts_with(start)).unwrap()
    }

    #[test]
    fn errors_name_file_line_and_field() {
        let bad = PAPER_PID_TOML.replace("zone_mm = 5.0", "zone_mm = 0.0");
        let e = Scenario::from_toml(&bad, "x.toml").unwrap_err().to_string();
        let line = line_starting(&bad, "zone_mm = 0.0");
        assert!(
            e.contains(&format!("x.toml:{line}: control.zone_mm")),
            "{e}"
        );
        let bad = PAPER_PID_TOML.replace("sample_s = ", "sampel_s = ");
        let e = Scenario::from_toml(&bad, "x.toml").unwrap_err().to_string();
        assert!(e.contains("x.toml:") && e.contains("sampel_s"), "{e}");
        let bad = PAPER_PID_TOML.replace("\"9\" = 5.0", "\"99\" = 5.0");
        let e = Scenario::from_toml(&bad, "x.toml").unwrap_err().to_string();
        let line = line_starting(&bad, "\"99\" = 5.0");
        assert!(
            e.contains(&format!("x.toml:{line}: perturbation.offsets_deg.\"99\"")),
            "{e}"
        );
    }

    #[test]
    fn line_of_finds_keys_headers_and_array_elements() {
        let t =
            "a = 1\n[b]\n# c\nc = 2\nd = [\n  1,\n  { e = 3 },\n]\n[[f]]\ng = 1\n[[f]]\ng = 2\n";
        assert_eq!(line_of(t, "a"), Some(1));
        assert_eq!(line_of(t, "b"), Some(2));
        assert_eq!(line_of(t, "b.c"), Some(4));
        assert_eq!(line_of(t, "b.d.1.e"), Some(7));
        assert_eq!(line_of(t, "b.missing"), Some(2));
        assert_eq!(line_of(t, "f.1.g"), Some(12));
        assert_eq!(line_of(t, "nothing.here"), None);
        assert_eq!(line_of("not = = toml", "a"), None);
    }
}
