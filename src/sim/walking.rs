//! Walking on (issue 19): the support exchange at heel strike, walk-level falls, and the
//! `capture_step` controller's sample (ξ feedback on the ZMP reference, step adjustment with a
//! smoothly re-planned swing leg, swing-leg tracking).

use super::*;
use crate::scenario::TrunkSteer;
use crate::walk::{self, Newton, Reroot};

/// One smooth re-planning ramp: from `t0_s` to `t1_s` (step-local times) the swing joints move
/// by `dq` with a quintic smoothstep (zero velocity and acceleration at both ends), so a new
/// ramp adds no jump to the reference or its velocity.
#[derive(Clone, Debug, PartialEq)]
struct Ramp {
    t0_s: f64,
    t1_s: f64,
    dq: [f64; 5],
}

/// The `capture_step` controller's state within a step.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CaptureStepState {
    ramps: Vec<Ramp>,
    /// The next re-planning time (step-local), s.
    next_replan_s: f64,
    /// The landing shift currently planned (step frame), m.
    pub shift_m: [f64; 2],
    /// The swing joints' total planned change, rad.
    planned: [f64; 5],
}

impl CaptureStepState {
    /// A step's fresh state, its ramps reserved (one per re-planning period: ~20 per step), so
    /// that re-planning does not allocate in the per-sample path.
    pub fn new() -> CaptureStepState {
        CaptureStepState {
            ramps: Vec::with_capacity(64),
            ..CaptureStepState::default()
        }
    }

    /// Offsets (q, v, a) of the swing joints at step-local time t.
    fn offsets(&self, t: f64) -> [[f64; 3]; 5] {
        let mut out = [[0.0; 3]; 5];
        for r in &self.ramps {
            let d = r.t1_s - r.t0_s;
            let s = ((t - r.t0_s) / d).clamp(0.0, 1.0);
            let (y, dy, ddy) = if t >= r.t1_s {
                (1.0, 0.0, 0.0)
            } else if t <= r.t0_s {
                (0.0, 0.0, 0.0)
            } else {
                (
                    s * s * s * (10.0 - 15.0 * s + 6.0 * s * s),
                    30.0 * s * s * (1.0 - s) * (1.0 - s) / d,
                    60.0 * s * (1.0 - s) * (1.0 - 2.0 * s) / (d * d),
                )
            };
            for k in 0..5 {
                out[k][0] += r.dq[k] * y;
                out[k][1] += r.dq[k] * dy;
                out[k][2] += r.dq[k] * ddy;
            }
        }
        out
    }
}

/// The swing sole's centre, its lowest point's height and its tilt (z axis's x, y), from the
/// link poses in `d`: the step adjustment's task.
fn swing_task(model: &Model, d: &Data) -> [f64; 5] {
    let c = gait::swing_sole_center_from(model, d);
    let z = d.o_m_i[model.swing_foot[0]].r.col(2);
    let h = dynamics::lowest_sole_z_m(model, d, &model.swing_foot);
    [c[0], c[1], h, z.x, z.y]
}

/// The step adjustment's IK settings.
const LANDING: Newton = Newton {
    iters: 10,
    h: 1e-6,
    tol: 1e-7,
    accept: 1e-4,
    max_step: f64::INFINITY,
};

/// Swing-joint changes (of `swing`, the swing leg's five main joints) from the swing values of
/// `q_base` (a predicted posture at touch-down) that put the landing sole's centre at `goal`
/// (x, y, lowest-point height) with the sole flat. `q` is the IK's iterate (a buffer of the
/// model's size, overwritten).
fn landing_ik(
    model: &Model,
    d: &mut Data,
    q_base: &[f64],
    q: &mut [f64],
    goal: [f64; 3],
    swing: [usize; 5],
) -> Option<[f64; 5]> {
    let goal = [goal[0], goal[1], goal[2], 0.0, 0.0];
    q.copy_from_slice(q_base);
    walk::ik5(model, d, q, swing, &swing_task, goal, LANDING)
}

impl Simulation {
    /// The capture_step controller's part of sample `li` (step-local): the ZMP reference with ξ
    /// feedback (into `zr`), the re-planned swing reference (into `q_ref`), its feed-forward
    /// (inverse dynamics of the re-planned motion, into `u_ref`), and the swing-leg PD. Errs when
    /// the model has no swing leg chain ([`crate::model::Roles::swing_leg`]).
    pub(super) fn capture_step_sample(
        &mut self,
        li: usize,
        r: &Reference,
        zr: &mut [f64; 2],
        w: &mut Scratch,
    ) -> Result<()> {
        let swing = self.base_model.roles.swing_leg()?.main();
        let (q_ref, u_ref, du_swing) = (&mut w.q_ref, &mut w.u_ref, &mut w.du_swing);
        let cfg = self.scenario.walk.capture_step.clone();
        let dt = self.scenario.timing.sample_s;
        let t = li as f64 * dt;
        let omega = r.omega;
        let xi = crate::capture::capture_point(self.com, self.com_vel, omega);
        let xi_ref = r.capture_point[li];
        let zr_nominal = *zr;
        // (a) ξ feedback on the ZMP reference, clamped into the sole less the margin.
        if cfg.k_xi > 0.0 {
            let (lo, hi) = self.sole.bounds();
            for k in 0..2 {
                let z = zr[k] + cfg.k_xi * (xi[k] - xi_ref[k]);
                zr[k] = z.clamp(lo[k] + cfg.zmp_margin_m, hi[k] - cfg.zmp_margin_m);
            }
        }
        // (b) step adjustment: re-plan the landing every period.
        let t_end = (r.len - 1) as f64 * dt;
        let st = self.st.capture.as_mut().expect("capture_step state");
        if cfg.step_adjust
            && t + 1e-12 >= st.next_replan_s.max(cfg.replan_from_s)
            && t < t_end - cfg.replan_until_s
        {
            st.next_replan_s = t + cfg.replan_every_s;
            // The LIP about the reference: ė_ξ = ω (e_ξ − e_p), e_p held, gives the error of ξ
            // at the planned touch-down; the landing moves by it (Khadiv's u_T about the plan).
            let grow = (omega * (t_end - t)).exp();
            let mut shift = [0.0; 2];
            for k in 0..2 {
                let e_p = self.st.zmp_sensed[k] - zr_nominal[k];
                let e_xi = xi[k] - xi_ref[k];
                shift[k] = e_p + (e_xi - e_p) * grow - cfg.offset_b_m[k];
            }
            let nominal = r.landing_center_m;
            shift[0] = shift[0].clamp(-cfg.max_adjust_x_m, cfg.max_adjust_x_m);
            let y = (nominal[1] + shift[1]).clamp(cfg.min_width_m, cfg.max_width_m);
            shift[1] = y - nominal[1];
            // The posture predicted at touch-down: the reference's, plus the actual deviation of
            // every joint but the swing leg's (the support leg and trunk keep their error).
            let q_end = r.row(&r.q, r.len - 1);
            let q_now_ref = r.row(&r.q, li);
            let q_pred = &mut w.q_pred;
            q_pred.copy_from_slice(q_end);
            for j in 0..q_pred.len() {
                if !swing.contains(&j) {
                    q_pred[j] += self.st.q[j] - q_now_ref[j];
                }
            }
            dynamics::forward_kinematics(&self.base_model, &mut self.data_ff, q_end);
            let h_end = swing_task(&self.base_model, &self.data_ff)[2];
            let goal = [nominal[0] + shift[0], nominal[1] + shift[1], h_end];
            let ik = landing_ik(
                &self.base_model,
                &mut self.data_ff,
                &w.q_pred,
                &mut w.q_ik,
                goal,
                swing,
            );
            if let Some(dq) = ik {
                let mut add = [0.0; 5];
                for k in 0..5 {
                    add[k] = dq[k] - st.planned[k];
                }
                if add.iter().any(|x| x.abs() > 1e-6) {
                    st.ramps.push(Ramp {
                        t0_s: t,
                        t1_s: t_end,
                        dq: add,
                    });
                    st.planned = dq;
                    st.shift_m = shift;
                }
            }
        }
        // The swing reference: the step's own, plus the re-planning ramps (none yet: as is).
        let (q1, v1, a1) = (&mut w.q1, &mut w.v1, &mut w.a1);
        q1.copy_from_slice(r.row(&r.q, li));
        v1.copy_from_slice(r.row(&r.v, li));
        a1.copy_from_slice(r.row(&r.a, li));
        if !st.ramps.is_empty() {
            let off = st.offsets(t);
            for (k, &j) in swing.iter().enumerate() {
                q1[j] += off[k][0];
                v1[j] += off[k][1];
                a1[j] += off[k][2];
                q_ref[j] = q1[j];
            }
            // u_ref' = inverse dynamics of the re-planned reference (the trunk is not
            // re-solved, so its ZMP moves off the prescribed path by the swing leg's change).
            let tau = dynamics::rnea(&self.base_model, &mut self.data_ff, q1, v1, a1);
            let m = &self.base_model;
            for j in 0..m.nv() {
                if m.gain[j] != 0.0 && !m.roles.held.contains(j) {
                    u_ref[j] = (tau[j] + m.damping_nms[j] * v1[j]) / m.gain[j];
                }
            }
        }
        let lim = cfg.swing_max_v;
        for &j in &swing {
            du_swing[j] = (cfg.swing_kp * (q1[j] - self.st.q[j])
                + cfg.swing_kd * (v1[j] - self.st.v[j]))
                .clamp(-lim, lim);
        }
        Ok(())
    }

    /// What one step would have to do, for any controller (the one-step capture region of the
    /// LIP, Koolen et al. 2012, reduced to its centre): at `li` (the first re-planning time) the
    /// landing that puts ξ at touch-down where the plan has it, with the ZMP held at its current
    /// offset, u* = u_nom + e_p + (e_ξ − e_p) e^{ω (T − t)}; and how far u* lies beyond the reach
    /// limits of `[walk.capture_step]` (the cross-over limit `min_width_m`, `max_width_m`,
    /// `max_adjust_x_m`), m. Into the step's summary.
    pub(super) fn capture_demand(&mut self, li: usize, r: &Reference) {
        let cfg = &self.scenario.walk.capture_step;
        let dt = self.scenario.timing.sample_s;
        let t = li as f64 * dt;
        let t_end = (r.len - 1) as f64 * dt;
        let xi = crate::capture::capture_point(self.com, self.com_vel, r.omega);
        let grow = (r.omega * (t_end - t)).exp();
        let nominal = r.landing_center_m;
        let mut u = [0.0; 2];
        for k in 0..2 {
            let e_p = self.st.zmp_sensed[k] - r.zmp_ref[li][k];
            let e_xi = xi[k] - r.capture_point[li][k];
            u[k] = nominal[k] + e_p + (e_xi - e_p) * grow;
        }
        let dx = (u[0] - nominal[0]).abs() - cfg.max_adjust_x_m;
        let dy = if u[1] < cfg.min_width_m {
            cfg.min_width_m - u[1]
        } else {
            u[1] - cfg.max_width_m
        };
        let beyond = dx.max(0.0).hypot(dy.max(0.0));
        let w = self
            .st
            .frame
            .point(crate::spatial::V3::new(u[0], u[1], 0.0));
        let s = self.recording.steps.last_mut().expect("a step");
        s.capture_landing_m = Some([w.x, w.y]);
        s.capture_landing_beyond_reach_m = Some(beyond);
    }

    /// The walk-level fall test (trunk tilt, CoM height) on the frames of the last ZMP
    /// measurement.
    pub(super) fn check_fall(&mut self, t1: f64) {
        let w = &self.scenario.walk;
        let d = self.trunk_line();
        let tilt = (d.z / d.norm()).clamp(-1.0, 1.0).acos().to_degrees();
        let z0 = self.reference.com[0].z;
        let why = if tilt > w.fall_trunk_tilt_deg {
            Some(format!(
                "the trunk tilted {tilt:.0} deg (limit {:.0})",
                w.fall_trunk_tilt_deg
            ))
        } else if self.com.z < w.fall_com_height_fraction * z0 {
            Some(format!(
                "the CoM dropped to {:.2} m ({:.0} % of its start)",
                self.com.z,
                100.0 * self.com.z / z0
            ))
        } else {
            None
        };
        if let Some(why) = why {
            self.fall_now(t1, why);
        }
    }

    /// The pelvis-to-head line now (frames of the last ZMP measurement; step frame), m: what
    /// the fall test's tilt and the touch-down's lean are measured on.
    fn trunk_line(&self) -> crate::spatial::V3 {
        self.data.o_m_i[self.model.head].p - self.data.o_m_i[self.model.pelvis].p
    }

    /// The trunk's lean now: the pelvis-to-head line's angle from the vertical toward world +x
    /// and +y, deg.
    fn trunk_lean_deg(&self) -> [f64; 2] {
        let d = self.st.frame.vector(self.trunk_line());
        [d.x.atan2(d.z).to_degrees(), d.y.atan2(d.z).to_degrees()]
    }

    fn fall_now(&mut self, t: f64, why: String) {
        let f = Fall {
            at_s: t,
            step: self.st.step + 1,
            why,
        };
        self.st.fell = Some(f.clone());
        self.recording.fall = Some(f);
        self.st.stopped = true;
    }

    /// The heel strike just found, into the step's summary: its time, the landing sole's centre
    /// (world) and ξ's error relative to it, (ξ − c) − (ξ_ref − c_nominal), with c the sole's
    /// centre reached and c_nominal the plan's: what the next step starts with (a step that
    /// moved with ξ has caught this much of its error).
    pub(super) fn record_touchdown(&mut self) {
        let t = self.time();
        let li = self.st.i - self.st.step_start;
        let r = Arc::clone(&self.st.step_ref);
        let xi = crate::capture::capture_point(self.com, self.com_vel, r.omega);
        let xe = r.capture_point[li.min(r.len - 1)];
        let c = gait::swing_sole_center(&self.model, &mut self.data_ff, &self.st.q);
        let cn = r.landing_center_m;
        let e = [
            (xi[0] - c[0]) - (xe[0] - cn[0]),
            (xi[1] - c[1]) - (xe[1] - cn[1]),
        ];
        let w = self
            .st
            .frame
            .point(crate::spatial::V3::new(c[0], c[1], 0.0));
        let lean = self.trunk_lean_deg();
        let s = self.recording.steps.last_mut().expect("a step");
        s.touchdown_s = Some(t);
        s.foothold_m = Some([w.x, w.y]);
        s.capture_point_error_at_touchdown_mm = Some(1e3 * e[0].hypot(e[1]));
        s.trunk_lean_at_touchdown_deg = Some(lean);
    }

    /// The support exchange at the heel strike just found (state at sample `st.i`, pre-impact).
    pub(super) fn exchange(&mut self) -> Result<()> {
        let i = self.st.i;
        let t = self.time();
        if self.reroot.is_none() {
            self.reroot = Some(Reroot::new(&self.base_model)?);
        }
        self.record_touchdown();
        let reroot = self.reroot.as_ref().expect("built");
        let hold = self.scenario.walk.double_support.duration_s > 0.0;
        // The old support sole's load just before the impact (the last measurement), N.
        let pre_load_n = self.data.root_wrench.f.z;
        let ex = match walk::support_exchange(
            &self.model,
            &self.base_model,
            reroot,
            &self.st.q,
            &self.st.v,
            hold,
        ) {
            Ok(ex) => ex,
            Err(e) => {
                self.fall_now(t, format!("the support exchange failed: {e}"));
                return Ok(());
            }
        };
        // A double support needs the ground to push the old support sole up in the impact;
        // where it would pull, that sole lifts off: the one-sole impact stands.
        let mut ds_note = None;
        let allowed_pull = pre_load_n.max(0.0) * self.scenario.walk.double_support.impact_s;
        let ex = match (hold, ex.checks.trailing_normal_impulse_ns) {
            (true, Some(fz)) if !(fz > -allowed_pull) => {
                ds_note = Some(format!(
                    "no double support: a two-sole impact would pull the old support sole down by {:.2} N·s, more than its load of {pre_load_n:.0} N over the impact's {:.3} s; it lifts off",
                    -fz, self.scenario.walk.double_support.impact_s
                ));
                match walk::support_exchange(
                    &self.model,
                    &self.base_model,
                    reroot,
                    &self.st.q,
                    &self.st.v,
                    false,
                ) {
                    Ok(ex) => ex,
                    Err(e) => {
                        self.fall_now(t, format!("the support exchange failed: {e}"));
                        return Ok(());
                    }
                }
            }
            _ => ex,
        };
        let hold = hold && ds_note.is_none();
        let frame = self.st.frame;
        {
            let s = self.recording.steps.last_mut().expect("a step");
            let c = frame.point(ex.landing_center_m);
            s.foothold_m = Some([c.x, c.y]);
            s.impact = Some(ex.checks.clone());
        }
        let mu = self.scenario.walk.friction;
        if !(ex.checks.normal_impulse_ns > 0.0) {
            self.fall_now(
                t,
                "the landing impulse pulls the foot down (no contact)".into(),
            );
            return Ok(());
        }
        if ex.checks.friction_ratio > mu {
            self.fall_now(
                t,
                format!(
                    "the landing foot slips (tangential / normal impulse {:.2} > friction {mu:.2})",
                    ex.checks.friction_ratio
                ),
            );
            return Ok(());
        }
        // The next step: the base model (not pivoted), its frame; its summary begins here (a
        // double-support phase belongs to it).
        self.model = self.base_model.clone();
        self.data = Data::new(&self.model);
        self.st.q = ex.next.q;
        self.st.v = ex.next.v;
        self.st.pivot = None;
        self.st.balance = Balance::Kept;
        self.st.touchdown = None;
        self.st.step += 1;
        // The step's samples count from here (a double support's too; `begin_step` sets it again
        // at the single support's start).
        self.st.step_start = i;
        self.st.frame = frame.compose(&ex.next.to_old);
        let info = StepInfo::starting(&self.reference, self.recording.len(), self.st.frame);
        self.recording.steps.push(info);
        let mut note = ds_note;
        if hold {
            match self.begin_double_support(i) {
                Ok(()) => return Ok(()),
                Err(e) => {
                    let e = e.to_string();
                    note = Some(if e.starts_with("double support") {
                        format!("no {e}")
                    } else {
                        format!("no double support: {e}")
                    });
                }
            }
        }
        self.recording
            .steps
            .last_mut()
            .expect("a step")
            .double_support_note = note;
        self.begin_step(i)
    }

    /// The single support of the step begun at the last heel strike, from the state now (just
    /// after the impact, or at the end of its double support) at sample `i`: its reference
    /// re-planned from this state, fresh regulators, the ZMP sensor restarted.
    pub(super) fn begin_step(&mut self, i: usize) -> Result<()> {
        let t = self.time();
        let blend = self.scenario.walk.blend_s;
        // The next step's reference: re-solved from the actual state; where the semi-inverse
        // solve cannot absorb the state's error (its trunk falls over: the CoM is off and the
        // ZMP path is fixed), the nominal half-step (the first step's reference, valid in every
        // step frame of the mirror-symmetric body) and the regulators take the difference.
        let sc = &self.scenario;
        let (q0, v0) = (&self.st.q, &self.st.v);
        let cs = &sc.walk.capture_step;
        let landing = if self.controller == Controller::CaptureStep && cs.step_adjust {
            walk::Landing::FollowCapturePoint {
                max_dx_m: cs.max_adjust_x_m,
                min_y_m: cs.min_width_m,
                max_y_m: cs.max_width_m,
                zmp_offset: cs
                    .zmp_offset
                    .then_some((cs.zmp_margin_m, cs.zmp_offset_ramp_s)),
            }
        } else {
            walk::Landing::Nominal
        };
        // The trunk's end state to steer to: the periodic gait's (the first step's last sample;
        // the same in every step frame of the mirror-symmetric body); the solve starts from the
        // previous step's steering where there was one.
        let end = {
            let (r0, c) = (&self.reference, sc.gait.compensating);
            let (q, v) = (r0.row(&r0.q, r0.len - 1), r0.row(&r0.v, r0.len - 1));
            Some(gait::Steer {
                end: [q[c[0] - 1], q[c[1] - 1], v[c[0] - 1], v[c[1] - 1]],
                warm: self.st.step_ref.steer_warm,
                by: match sc.walk.trunk_steer {
                    TrunkSteer::ZmpPath => gait::SteerBy::ZmpPath,
                    TrunkSteer::Pelvis => gait::SteerBy::Pelvis,
                },
            })
        };
        let replanned = walk::replan_legs(sc, &self.base_model, &self.reference, q0, v0, landing)
            .and_then(|p| {
                gait::reference_from_prescription(sc, &self.base_model, p, q0, v0, blend, end)
            });
        // Where the re-plan fails, the nominal legs blended from the actual state; where that
        // fails too, the nominal half-step itself.
        let (next_ref, note) = match replanned {
            Ok(rf) => {
                let note = rf.valid_to_s.map(|t| {
                    format!("re-planned, valid to {t:.3} s (the semi-inverse solve breaks down after it: its last sample is held)")
                });
                (Arc::new(rf), note)
            }
            Err(e) => match gait::reference_from_state(sc, &self.base_model, q0, v0, blend, end) {
                Ok(rf) => (
                    Arc::new(rf),
                    Some(format!("blended nominal legs (the re-plan failed: {e})")),
                ),
                Err(e2) => (
                    Arc::clone(&self.reference),
                    Some(format!(
                        "nominal (the re-plan failed: {e}; the blend failed: {e2})"
                    )),
                ),
            },
        };
        let sc = &self.scenario;
        self.st.zmp_reg = ZmpRegulator::new(&sc.control)?;
        self.st.local = match self.controller.local() {
            None => LocalRegulator::Off,
            Some(LocalKind::Pid) => LocalRegulator::Pid(LocalPid::new(&sc.control)?),
            Some(LocalKind::Fuzzy) => LocalRegulator::Fuzzy(Box::new(FuzzyLocal::new(sc, None)?)),
        };
        self.st.zone = ZoneTest::new(&sc.control);
        self.st.step_start = i;
        if self.st.capture.is_some() {
            self.st.capture = Some(CaptureStepState::new());
        }
        let last = self.recording.steps.last_mut().expect("a step");
        let mut info = StepInfo::starting(&next_ref, last.start_sample, self.st.frame);
        info.reference_note = note;
        info.double_support_s = last.double_support_s;
        info.double_support_note = last.double_support_note.take();
        let shift = next_ref.zmp_shift;
        if shift.duration_s > 0.0 {
            info.trunk_steer_mm = Some(1e3 * shift.max_abs_m());
            info.trunk_steer_fraction = Some(shift.fraction);
        }
        if next_ref.pelvis_shift.duration_s > 0.0 {
            info.trunk_steer_mm = Some(1e3 * next_ref.pelvis_shift.max_abs_m());
            info.trunk_steer_fraction = Some(1.0);
        }
        *last = info;
        self.st.step_ref = next_ref;
        self.u
            .copy_from_slice(self.st.step_ref.row(&self.st.step_ref.u, 0));
        self.u_slope.fill(0.0);
        self.s_meas = 0.0;
        match self.measure_zmp() {
            Ok(z) => self.st.zmp_meas = z,
            Err(_) => {
                self.fall_now(t, "the new support foot is pulled off the ground".into());
                return Ok(());
            }
        }
        self.st.sensor = ZmpSensor::new(
            &self.scenario.sensing,
            self.scenario.timing.sample_s,
            self.st.zmp_meas,
        );
        self.st.zmp_sensed = self.st.sensor.measure(self.st.zmp_meas);
        Ok(())
    }
}
