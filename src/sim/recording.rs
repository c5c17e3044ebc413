//! Every sample of a run, and its CSV.

use super::*;
use crate::gait::Reference;

/// Every sample of a run.
#[derive(Clone, Debug)]
pub struct Recording {
    /// Sample time, s.
    pub dt: f64,
    /// Samples of the planned half-step (the recording has at most `samples + 1`).
    pub samples: usize,
    /// Time of each sample, s.
    pub t: Vec<f64>,
    /// Joints per row of the per-joint arrays (the model's `nv()`).
    pub nv: usize,
    /// Joint angles, rad (`len × nv`).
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
    /// The step (0-based) each sample belongs to. Every position, ZMP, CoM and capture point of
    /// a sample is in its step's frame (origin under that step's support ankle, x along the
    /// support foot, mirrored on every other step: see [`StepInfo::frame`]).
    pub step_of: Vec<u16>,
    /// Every step begun, in order.
    pub steps: Vec<StepInfo>,
    /// The walk-level fall, if one was found (trunk tilt, CoM height, a slipping landing).
    pub fall: Option<Fall>,
    /// Half-steps the scenario asked for (`timing.steps`).
    pub steps_planned: usize,
    /// Why a walk stopped short without a fall (its swing foot had not landed by the step's end).
    pub unfinished: Option<String>,
}

/// One step of a walk.
#[derive(Clone, Debug, PartialEq)]
pub struct StepInfo {
    /// Its first sample in the recording.
    pub start_sample: usize,
    /// World coordinates of its step frame: x_world = frame.point(x_step) (a reflection on
    /// every other step).
    pub frame: crate::walk::Frame,
    /// Heel strike that ended it, s (None: it did not end by a touch-down).
    pub touchdown_s: Option<f64>,
    /// The landing sole's centre at the touch-down (world x, y), m.
    pub foothold_m: Option<[f64; 2]>,
    /// The nominal plan's landing sole centre (world x, y), m.
    pub nominal_foothold_m: [f64; 2],
    /// |ξ − ξ_ref| at the touch-down relative to the landing sole, mm:
    /// |(ξ − c) − (ξ_ref − c_nominal)|, c the landing sole's centre reached, c_nominal the plan's
    /// (a step that moved with ξ caught that much of its error).
    pub capture_point_error_at_touchdown_mm: Option<f64>,
    /// The trunk's lean at the touch-down: the pelvis-to-head line's angle from the vertical
    /// toward world +x (forward) and +y (left), deg (what the fall test's tilt is made of).
    pub trunk_lean_at_touchdown_deg: Option<[f64; 2]>,
    /// The landing impact's checks.
    pub impact: Option<crate::walk::ImpactChecks>,
    /// The landing one step would need to capture ξ (world x, y), found at the first re-planning
    /// time of the swing (see `Simulation::capture_demand`), m.
    pub capture_landing_m: Option<[f64; 2]>,
    /// How far that landing lies beyond the reach limits (0: within them), m.
    pub capture_landing_beyond_reach_m: Option<f64>,
    /// None: the reference was re-planned from the actual state (or is the first step's); else
    /// what was used instead and why (the blended nominal legs, or the nominal half-step).
    pub reference_note: Option<String>,
    /// A later step whose trunk was steered to the periodic gait's end state: the largest shift
    /// of its ZMP path that took (`gait::ZmpShift`), mm; None for the first step, or where the
    /// shift would leave the sole (the trunk then starts where it is and drifts).
    pub trunk_steer_mm: Option<f64>,
    /// The fraction of the full steering shift used (1: the trunk ends in the periodic state;
    /// less where the sole cuts it short); None where not steered.
    pub trunk_steer_fraction: Option<f64>,
    /// A `capture_step` re-plan's constant offset of the ZMP path (x, y in the step frame;
    /// `gait::ZmpOffset`), mm; None where there is none.
    pub zmp_offset_mm: Option<[f64; 2]>,
    /// The double-support phase that began this step (`walk.double_support`): how long both
    /// soles were held, s; None where there was none.
    pub double_support_s: Option<f64>,
    /// How that phase ended (its planned end, or why the trailing sole was released early), or
    /// why there was none although one was asked for.
    pub double_support_note: Option<String>,
}

impl StepInfo {
    /// Step 1, starting at sample 0 in the world frame.
    pub fn first(r: &Reference) -> StepInfo {
        StepInfo::starting(r, 0, crate::walk::Frame::IDENTITY)
    }
    /// A step starting at `start_sample` in `frame` on reference `r`.
    pub fn starting(r: &Reference, start_sample: usize, frame: crate::walk::Frame) -> StepInfo {
        let c = r.landing_center_m;
        let w = frame.point(V3::new(c[0], c[1], 0.0));
        StepInfo {
            start_sample,
            frame,
            touchdown_s: None,
            foothold_m: None,
            nominal_foothold_m: [w.x, w.y],
            capture_point_error_at_touchdown_mm: None,
            trunk_lean_at_touchdown_deg: None,
            impact: None,
            capture_landing_m: None,
            capture_landing_beyond_reach_m: None,
            reference_note: None,
            trunk_steer_mm: None,
            trunk_steer_fraction: None,
            zmp_offset_mm: (!r.zmp_offset.is_zero()).then(|| r.zmp_offset.p_m.map(|x| 1e3 * x)),
            double_support_s: None,
            double_support_note: None,
        }
    }
}

/// A fall seen in a walk.
#[derive(Clone, Debug, PartialEq)]
pub struct Fall {
    /// When, s.
    pub at_s: f64,
    /// The step (1-based).
    pub step: usize,
    /// What: "trunk tilted 45 deg", "CoM below 0.70 m", "the landing foot slips", ….
    pub why: String,
}

impl Default for Recording {
    fn default() -> Self {
        Recording {
            dt: 0.0,
            samples: 0,
            t: Vec::new(),
            nv: 0,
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
            step_of: Vec::new(),
            steps: Vec::new(),
            fall: None,
            steps_planned: 1,
            unfinished: None,
        }
    }
}

impl Recording {
    /// The samples `range` (clamped to the recording) as CSV: a `#` line naming the halfstep
    /// version and the scenario (name, hash), a header, then per sample time, ZMP (actual,
    /// reference), CoM, ZMP margin to the support polygon's edge, balance state, the sensed ZMP,
    /// the capture point (actual, reference) and its margin to the reachable region, per joint
    /// (01, 02, …, `nv`) q (rad), q̇ (`vNN_rad_s`, rad/s), q_ref (rad), u_ref, Δu_ZMP, Δu_local, then the
    /// scheduled gains (empty when not defined). SI units.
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
        let nv = rec.nv;
        for j in 1..=nv {
            let _ = write!(
                head,
                ",q{j:02}_rad,v{j:02}_rad_s,q_ref{j:02}_rad,u_ref{j:02},du_zmp{j:02},du_local{j:02}"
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
                Balance::Fallen { .. } | Balance::LiftOff { .. } => "fallen",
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
            for j in 0..nv {
                let k = i * nv + j;
                let _ = write!(
                    s,
                    ",{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e}",
                    rec.q[k], rec.v[k], rec.q_ref[k], rec.u_ref[k], rec.du_zmp[k], rec.du_local[k]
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
    /// Row `i` of one of this recording's per-joint arrays (`q`, `v`, `q_ref`, `u_ref`,
    /// `du_zmp`, `du_local`: `len × nv`).
    pub fn row<'a>(&self, x: &'a [f64], i: usize) -> &'a [f64] {
        &x[i * self.nv..(i + 1) * self.nv]
    }
    /// Appends the first `n` samples of `other` (a run of the same scenario layout: the same
    /// gain names) to this recording's per-sample arrays, keeping this recording's reserved
    /// capacity; the per-step summaries are not touched. For a resumed run (snapshots only).
    pub(super) fn extend_from_prefix(&mut self, other: &Recording, n: usize) {
        let n = n.min(other.len());
        let g = other.gain_names.len();
        let nv = other.nv;
        debug_assert_eq!(nv, self.nv);
        self.t.extend_from_slice(&other.t[..n]);
        self.q.extend_from_slice(&other.q[..n * nv]);
        self.v.extend_from_slice(&other.v[..n * nv]);
        self.q_ref.extend_from_slice(&other.q_ref[..n * nv]);
        self.u_ref.extend_from_slice(&other.u_ref[..n * nv]);
        self.du_zmp.extend_from_slice(&other.du_zmp[..n * nv]);
        self.du_local.extend_from_slice(&other.du_local[..n * nv]);
        self.gains.extend_from_slice(&other.gains[..n * g]);
        self.zmp.extend_from_slice(&other.zmp[..n]);
        self.zmp_sensed.extend_from_slice(&other.zmp_sensed[..n]);
        self.zmp_ref.extend_from_slice(&other.zmp_ref[..n]);
        self.com.extend_from_slice(&other.com[..n]);
        self.com_vel.extend_from_slice(&other.com_vel[..n]);
        self.capture_point
            .extend_from_slice(&other.capture_point[..n]);
        self.capture_point_ref
            .extend_from_slice(&other.capture_point_ref[..n]);
        self.support.extend_from_slice(&other.support[..n]);
        self.balance.extend_from_slice(&other.balance[..n]);
        self.pivot_m.extend_from_slice(&other.pivot_m[..n]);
        self.step_of.extend_from_slice(&other.step_of[..n]);
    }

    pub(super) fn truncate(&mut self, n: usize) {
        let (g, nv) = (self.gain_names.len(), self.nv);
        self.t.truncate(n);
        for x in [
            &mut self.q,
            &mut self.v,
            &mut self.q_ref,
            &mut self.u_ref,
            &mut self.du_zmp,
            &mut self.du_local,
        ] {
            x.truncate(n * nv);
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
        self.step_of.truncate(n);
        // Set only at a step's last sample, which a truncated recording no longer reaches.
        self.unfinished = None;
    }

    /// The outcome of the whole run in words. One half-step: [`outcome_text`] of the end state
    /// (as before walking on). A walk: the first loss of balance and the fall or divergence with
    /// their steps, or how many steps were completed.
    pub fn walk_outcome(&self) -> String {
        if self.steps_planned <= 1 && self.fall.is_none() {
            return outcome_text(self.end);
        }
        let step_at = |t: f64| -> usize {
            let i = self
                .t
                .iter()
                .position(|&x| x >= t - 1e-12)
                .unwrap_or(self.t.len().saturating_sub(1));
            self.step_of.get(i).map_or(1, |&s| s as usize + 1)
        };
        let mut parts = Vec::new();
        let lost = self
            .balance
            .iter()
            .zip(&self.step_of)
            .find_map(|(b, &k)| match b {
                Balance::Tipping { since_s, .. }
                | Balance::Fallen {
                    lost_s: since_s, ..
                } => Some((*since_s, k as usize + 1)),
                _ => None,
            });
        let lost = lost.or(match self.end {
            Balance::Tipping { since_s, .. }
            | Balance::Fallen {
                lost_s: since_s, ..
            }
            | Balance::LiftOff {
                lost_s: since_s, ..
            } => Some((since_s, step_at(since_s))),
            _ => None,
        });
        if let Some((t, k)) = lost {
            parts.push(format!("balance lost at t = {t:.3} s (step {k})"));
        }
        match (&self.fall, self.end) {
            (Some(f), _) => parts.push(format!(
                "fell at t = {:.3} s (step {}): {}",
                f.at_s, f.step, f.why
            )),
            (None, Balance::Fallen { at_s, .. }) => parts.push(format!(
                "fell at t = {at_s:.3} s (step {}): the support foot tilted 20 deg",
                step_at(at_s)
            )),
            (None, Balance::LiftOff { at_s, .. }) => parts.push(format!(
                "fell at t = {at_s:.3} s (step {}): the support foot left the ground",
                step_at(at_s)
            )),
            (None, Balance::Diverged { at_s }) => parts.push(format!(
                "diverged at t = {at_s:.3} s (step {})",
                step_at(at_s)
            )),
            _ => {}
        }
        if let Some(u) = &self.unfinished {
            parts.push(u.clone());
        }
        let done = self.steps_completed();
        if parts.is_empty() {
            parts.push("balance kept".into());
        }
        parts.push(format!("{done} of {} steps completed", self.steps_planned));
        parts.join("; ")
    }

    /// Steps that ended by a heel strike (and, for the last, the run reached it).
    pub fn steps_completed(&self) -> usize {
        self.steps
            .iter()
            .filter(|s| s.touchdown_s.is_some())
            .count()
    }
}
