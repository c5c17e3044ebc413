//! The double-support phase of a walk (issue 19, `walk.double_support`; ARCHITECTURE.md
//! "Walking on"): after a heel strike whose two-sole impact left both soles at rest, the tree
//! rooted at the landing sole runs with the trailing foot welded ([`dynamics::ClosedLoop`],
//! closed-chain forward dynamics in every RK4 stage) on a reference of its own
//! ([`walk::double_support_reference`]), tracked by a joint PD on every free joint; the
//! regulators of Eq. 1 pause (they restart with the single support). The ZMP is that of both
//! soles' summed reaction. Each sample checks each sole's share: the trailing sole is released
//! early when its vertical force is no longer positive or its centre of pressure leaves it, and
//! the phase ends when the landing sole's does (the single support's tipping test takes over);
//! otherwise it ends at its planned duration, with the trailing sole unloaded by the reference.

use super::*;
use crate::dynamics::{ClosedLoop, JointMask};
use crate::spatial::Force;
use crate::walk::{self, DoubleSupportPlan, DoubleSupportRef};

/// A double-support phase in progress.
#[derive(Clone, Debug)]
pub(super) struct DsState {
    /// Its reference.
    r: Arc<DoubleSupportRef>,
    /// Its first sample.
    start: usize,
    /// The weld and the closed-chain workspace.
    cl: ClosedLoop,
    /// Why it ends before its planned end, once known.
    release: Option<String>,
}

impl DsState {
    /// The weld (for the integrator's stages).
    pub(super) fn weld_mut(&mut self) -> &mut ClosedLoop {
        &mut self.cl
    }
}

impl Simulation {
    /// Begins a double support at sample `i` from the post-impact state (both soles at rest) on
    /// the base model, rooted at the landing sole.
    pub(super) fn begin_double_support(&mut self, i: usize) -> Result<()> {
        let w = &self.scenario.walk.double_support;
        let plan = DoubleSupportPlan {
            duration_s: w.duration_s,
            trunk_fraction: w.trunk_fraction,
            roll_over_toes: w.roll_over_toes,
        };
        let r = walk::double_support_reference(
            &self.base_model,
            &self.reference,
            &self.st.q,
            &self.st.v,
            plan,
        )?;
        // Held: the landing sole's joints (ground, toes) and the trailing foot's toe joints but
        // the toe link's own (its pitch: the foot rolls over the welded toes).
        let m = &self.base_model;
        let [foot, toes] = m.swing_foot;
        let mut held: JointMask = m.roles.held.iter().collect();
        for j in m
            .ancestors(toes)
            .iter()
            .map(|&a| a as usize)
            .take_while(|&j| j != foot)
        {
            held.insert(j);
        }
        if !w.roll_over_toes {
            // The whole foot welded flat: its toe pitch held too.
            held.insert(toes);
        }
        for j in held.iter() {
            self.st.v[j] = 0.0;
        }
        let (link, target) = r.weld;
        let cl = ClosedLoop::new(m, held.as_set(), link, target, w.baumgarte_per_s);
        self.st.ds = Some(DsState {
            r: Arc::new(r),
            start: i,
            cl,
            release: None,
        });
        let n = self.u.len();
        self.u
            .copy_from_slice(&self.st.ds.as_ref().expect("set").r.u[..n]);
        self.u_slope.fill(0.0);
        self.s_meas = 0.0;
        match self.measure_zmp() {
            Ok(z) => self.st.zmp_meas = z,
            Err(e) => {
                self.st.ds = None;
                return Err(e);
            }
        }
        Ok(())
    }

    /// Whether a double support is in progress.
    pub(super) fn in_double_support(&self) -> bool {
        self.st.ds.is_some()
    }

    /// The double support's reference capture point and support polygon at the current sample.
    pub(super) fn ds_record_extras(&self) -> Option<([f64; 2], Polygon)> {
        let ds = self.st.ds.as_ref()?;
        let li = (self.st.i - ds.start).min(ds.r.len - 1);
        Some((ds.r.capture_point[li], ds.r.polygon))
    }

    /// The closed-chain accelerations at `(q, v)` under `tau` into `data.qdd` (NaN where the
    /// solve fails: the run is then found diverged).
    pub(super) fn ds_accel<'a>(
        model: &Model,
        data: &'a mut Data,
        cl: &mut ClosedLoop,
        q: &[f64],
        v: &[f64],
        tau: &[f64],
    ) -> &'a [f64] {
        if dynamics::forward_dynamics_closed(model, data, cl, q, v, tau).is_err() {
            data.qdd.fill(f64::NAN);
        }
        &data.qdd
    }

    /// The ZMP of both soles' summed reaction at the current state under `self.u`, the CoM into
    /// `self.com`; the trailing sole's wrench is left in the weld.
    pub(super) fn ds_measure_zmp(&mut self) -> Result<[f64; 2]> {
        let st = &mut self.st;
        let ds = st.ds.as_mut().expect("in double support");
        Self::torques(
            &self.model,
            &self.u,
            &self.u_slope,
            self.s_meas,
            &st.v,
            &mut self.tau,
        );
        let m = &self.model;
        Self::ds_accel(m, &mut self.data, &mut ds.cl, &st.q, &st.v, &self.tau);
        let qdd = std::mem::take(&mut self.data.qdd);
        let total = dynamics::root_wrench_range(m, &mut self.data, &st.q, &st.v, &qdd, 0..m.nv());
        self.data.qdd = qdd;
        self.data.root_wrench = total;
        let mut s = V3::ZERO;
        for i in 0..m.nv() {
            if !m.massless[i] {
                let inr = &m.links[i].inertia;
                s += self.data.o_m_i[i].point(inr.com_m) * inr.mass_kg;
            }
        }
        self.data.com = s * (1.0 / m.total_mass_kg);
        self.com = self.data.com;
        self.com_vel = dynamics::com_velocity_from_data(m, &mut self.data);
        dynamics::zmp_from_wrench(&total).ok_or_else(|| {
            Error::input(
                "simulation",
                format!(
                    "both feet leave the ground at t = {:.3} s",
                    self.st.i as f64 * self.scenario.timing.sample_s
                ),
            )
        })
    }

    /// One sample of the double support: the reference and the joint PD, the record, the
    /// closed-chain integration, the ZMP and each sole's share. `false`: the phase ended at this
    /// sample (the single support has begun; the caller runs the sample as its first).
    pub(super) fn ds_sample(&mut self, w: &mut Scratch) -> Result<bool> {
        let i = self.st.i;
        let t = self.time();
        let (r, li, release) = {
            let ds = self.st.ds.as_ref().expect("in double support");
            (Arc::clone(&ds.r), i - ds.start, ds.release.clone())
        };
        if li + 1 >= r.len || release.is_some() {
            self.end_double_support(i, li, release)?;
            return Ok(false);
        }
        w.q_ref.copy_from_slice(r.row(&r.q, li));
        w.u_ref.copy_from_slice(r.row(&r.u, li));
        let (vr, dsw) = (r.row(&r.v, li), &self.scenario.walk.double_support);
        w.du_zmp.fill(0.0);
        {
            let ds = self.st.ds.as_ref().expect("in double support");
            for j in 0..self.u.len() {
                w.du_loc[j] = if ds.cl.is_held(j) || self.model.gain[j] == 0.0 {
                    0.0
                } else {
                    (dsw.kp_v_per_rad * (w.q_ref[j] - self.st.q[j])
                        + dsw.kd_v_s_per_rad * (vr[j] - self.st.v[j]))
                        .clamp(-dsw.max_v, dsw.max_v)
                };
            }
        }
        for j in 0..self.u.len() {
            self.u[j] = w.u_ref[j] + w.du_loc[j];
        }
        self.record(t, &w.q_ref, &w.u_ref, r.zmp[li], &w.du_zmp, &w.du_loc);
        let Some(t1) = self.advance(r.row(&r.u, li), r.row(&r.u, li + 1)) else {
            return Ok(true);
        };
        match self.ds_measure_zmp() {
            Ok(z) => self.st.zmp_meas = z,
            Err(_) => {
                self.st.balance = Balance::Diverged { at_s: t1 };
                self.st.stopped = true;
                return Ok(true);
            }
        }
        self.ds_check_soles(t1);
        self.st.zmp_sensed = self.st.sensor.measure(self.st.zmp_meas);
        self.check_fall(t1);
        Ok(true)
    }

    /// Each sole's share of the reaction now: the reasons to end the phase early.
    fn ds_check_soles(&mut self, t: f64) {
        let total = self.data.root_wrench;
        let ds = self.st.ds.as_mut().expect("in double support");
        let wt = ds.cl.wrench_world;
        let wl = total - wt;
        let cop = |w: &Force| [-w.n.y / w.f.z, w.n.x / w.f.z];
        let why = if !(wt.f.z > 0.0) {
            Some(format!("the trailing sole unloaded at t = {t:.3} s"))
        } else if ds.r.trailing_sole.signed_distance(cop(&wt)) < 0.0 {
            Some(format!(
                "the trailing sole's centre of pressure reached its edge at t = {t:.3} s (it rolls off)"
            ))
        } else if !(wl.f.z > 0.0) {
            Some(format!("the landing sole unloaded at t = {t:.3} s"))
        } else if ds.r.landing_sole.signed_distance(cop(&wl)) < 0.0 {
            Some(format!(
                "the landing sole's centre of pressure reached its edge at t = {t:.3} s"
            ))
        } else {
            None
        };
        if ds.release.is_none() && self.scenario.walk.double_support.check_soles {
            ds.release = why;
        }
    }

    /// Ends the double support at sample `i` (its `held` samples done): the trailing sole
    /// released and the single support begun (the caller runs this sample as its first).
    fn end_double_support(&mut self, i: usize, held: usize, why: Option<String>) -> Result<()> {
        let dt = self.scenario.timing.sample_s;
        self.st.ds = None;
        {
            let s = self.recording.steps.last_mut().expect("a step");
            s.double_support_s = Some(held as f64 * dt);
            s.double_support_note = Some(why.unwrap_or_else(|| "held to its planned end".into()));
        }
        self.begin_step(i)
    }
}
