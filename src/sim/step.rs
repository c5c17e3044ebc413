//! One control sample of the simulation: the regulators, the integration, the measured ZMP and
//! the balance state.

use super::*;

/// The held joints of `model` in balance state `b`: its flat foot's
/// ([`crate::model::Roles::held`]), less the freed ground joint while the foot tips.
fn held(model: &Model, b: Balance) -> JointSet<'_> {
    let flat = model.roles.held.as_set();
    match b {
        Balance::Tipping { joint, .. } => flat.without(joint),
        _ => flat,
    }
}

impl Simulation {
    /// Joint torques at time `s` into the sample for input `u + s·slope` at velocity `v`.
    pub(super) fn torques(
        model: &Model,
        u: &[f64],
        slope: &[f64],
        s: f64,
        v: &[f64],
        tau: &mut [f64],
    ) {
        let n = tau.len();
        let (u, slope, v) = (&u[..n], &slope[..n], &v[..n]);
        let (gain, damping) = (&model.gain[..n], &model.damping_nms[..n]);
        for j in 0..n {
            tau[j] = gain[j] * (u[j] + s * slope[j]) - damping[j] * v[j];
        }
    }

    /// The ZMP (and the CoM, into `self.com`) at the current state under `self.u`: ABA, then the
    /// ground reaction from the link accelerations it found.
    pub(super) fn measure_zmp(&mut self) -> Result<[f64; 2]> {
        if self.in_double_support() {
            return self.ds_measure_zmp();
        }
        let held = held(&self.model, self.st.balance);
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

    /// Records sample i's control and state, then integrates to sample i + 1.
    pub fn step(&mut self) -> Result<()> {
        if self.done() {
            return Ok(());
        }
        if self.checkpoint_every > 0 && self.st.i.is_multiple_of(self.checkpoint_every) {
            let snap = self.checkpoint();
            self.checkpoints.push(snap);
        }
        let r = self.step_inner();
        self.recording.end = self.st.balance;
        r
    }

    fn step_inner(&mut self) -> Result<()> {
        // The buffers leave `self` for the sample (no allocation: an empty `Scratch` holds none)
        // and come back whatever it returns.
        let mut w = std::mem::take(&mut self.scratch);
        let r = self.sample_with(&mut w);
        self.scratch = w;
        r
    }

    fn sample_with(&mut self, w: &mut Scratch) -> Result<()> {
        if self.in_double_support() && (self.ds_sample(w)? || self.st.stopped) {
            return Ok(());
        }
        let i = self.st.i;
        let li = i - self.st.step_start;
        let t = self.time();
        let r = Arc::clone(&self.st.step_ref);
        w.q_ref.copy_from_slice(r.row(&r.q, li));
        w.u_ref.copy_from_slice(r.row(&r.u, li));
        let mut zr = r.zmp_ref[li];
        w.du_swing.fill(0.0);
        if self.scenario.timing.steps > 1 && li == self.replan_sample() {
            self.capture_demand(li, &r);
        }
        if self.st.capture.is_some() {
            self.capture_step_sample(li, &r, &mut zr, w)?;
        }
        // The regulators read the sensed ZMP (scenario `[sensing]`; ideal: the true one).
        w.du_zmp.fill(0.0);
        w.du_loc.fill(0.0);
        let st = &mut self.st;
        regulate(
            (&mut st.zone, &mut st.zmp_reg, &mut st.local),
            st.zmp_on,
            &self.scenario.control.twins,
            (zr, st.zmp_sensed),
            (&w.q_ref, &st.q),
            (&mut w.du_zmp, &mut w.du_loc),
            &mut w.reg,
        )?;
        for (d, s) in w.du_loc.iter_mut().zip(&w.du_swing) {
            *d += *s;
        }
        let n = self.u.len();
        let (u_ref, du_zmp, du_loc) = (&w.u_ref[..n], &w.du_zmp[..n], &w.du_loc[..n]);
        for j in 0..n {
            self.u[j] = u_ref[j] + du_zmp[j] + du_loc[j];
        }
        self.record(t, &w.q_ref, &w.u_ref, zr, &w.du_zmp, &w.du_loc);
        if li == self.n
            && self.st.touchdown != Some(i)
            && self.st.step + 1 < self.scenario.timing.steps
        {
            self.recording.unfinished = Some(format!(
                "step {} ended with the swing foot {:.0} mm above the ground: the walk cannot go on",
                self.st.step + 1,
                self.swing_sole_lowest_m() * 1e3
            ));
        }
        if li == self.n || self.st.touchdown == Some(i) {
            self.st.i += 1;
            self.st.stopped |= self.st.touchdown.is_some();
            return Ok(());
        }
        let Some(t1) = self.advance(r.row(&r.u, li), r.row(&r.u, li + 1)) else {
            return Ok(());
        };
        self.update_balance(t1)?;
        self.st.zmp_sensed = self.st.sensor.measure(self.st.zmp_meas);
        if self.scenario.timing.steps > 1 && !self.st.stopped {
            self.check_fall(t1);
            if self.st.stopped {
                return Ok(());
            }
        }
        // Heel strike: the half-step ends when the swing foot reaches the ground (after the
        // first 40 %, past the toe-off). The ABA of the ZMP measurement left the frames current.
        if self.scenario.timing.end_at_touchdown
            && !self.st.stopped
            && self.st.touchdown.is_none()
            && self.st.i - self.st.step_start >= touchdown_search_start(self.n)
            && (self.swing_sole_lowest_m() <= 0.0 || self.lands_at_the_planned_end())
        {
            self.st.touchdown = Some(self.st.i);
            if self.scenario.timing.steps > 1 && self.st.step + 1 == self.scenario.timing.steps {
                // The walk's last heel strike: recorded, no exchange (the run ends here).
                self.record_touchdown();
            }
            if self.st.step + 1 < self.scenario.timing.steps {
                // Walking on: the support changes now; the post-impact state is the next step's
                // first sample (the pre-impact one is kept in the step's summary).
                self.exchange()?;
            }
        }
        Ok(())
    }

    /// Integrates the current sample to the next (the feed-forward `u_now` → `u_next` linear over
    /// it, the corrections held; `timing.substeps` integrator steps) and moves to it: its time,
    /// or None when the state ran away (the run is then diverged and stopped).
    pub(super) fn advance(&mut self, u_now: &[f64], u_next: &[f64]) -> Option<f64> {
        let dt = self.scenario.timing.sample_s;
        for ((s, a), b) in self.u_slope.iter_mut().zip(u_next).zip(u_now) {
            // The slope of the (nominal) feed-forward over the sample.
            *s = (a - b) / dt;
        }
        let sub = self.scenario.timing.substeps;
        let h = dt / sub as f64;
        for k in 0..sub {
            self.integrate(h, k as f64 * h);
        }
        self.s_meas = dt;
        self.st.i += 1;
        let t1 = self.time();
        let finite = self.st.q.iter().all(|x| x.abs() < DIVERGED_ANGLE_RAD)
            && self.st.v.iter().all(|x| x.abs() < DIVERGED_SPEED_RAD_S);
        if !finite {
            self.st.balance = Balance::Diverged { at_s: t1 };
            self.st.stopped = true;
            return None;
        }
        Some(t1)
    }

    /// Walking on: the step reached its planned end with the swing sole within
    /// [`LANDING_GAP_M`] of the ground (the nominal gait lands at its last sample): it lands.
    /// Walks only (the last step's too); a single half-step keeps the paper's rule.
    fn lands_at_the_planned_end(&self) -> bool {
        self.scenario.timing.steps > 1
            && self.st.i - self.st.step_start == self.n
            && self.swing_sole_lowest_m() <= LANDING_GAP_M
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
                // No positive vertical reaction: the ground would have to pull the foot down. A
                // foot already tipping about an edge that leaves the ground is a fall; a flat foot
                // pulled off is the sign of a runaway (an unstable gain): diverged.
                self.st.balance = match self.st.balance {
                    Balance::Tipping { since_s, .. } => Balance::LiftOff {
                        lost_s: since_s,
                        at_s: t1,
                    },
                    _ => Balance::Diverged { at_s: t1 },
                };
                self.st.stopped = true;
                return Ok(());
            }
        }
        match self.st.balance {
            Balance::Kept => {
                let margin = self.sole.signed_distance(self.st.zmp_meas);
                if margin <= 0.0 {
                    // Tip about the nearest edge: free the ground joint along it, pivot on the edge.
                    let [roll, pitch, _] = self.base_model.roles.ground()?;
                    let (pivot, joint) = nearest_edge(&self.sole, self.st.zmp_meas, [roll, pitch]);
                    self.model = self
                        .base_model
                        .with_ground_pivot(V3::new(pivot[0], pivot[1], 0.0))?;
                    self.st.pivot = Some(V3::new(pivot[0], pivot[1], 0.0));
                    // Data caches the links' articulated inertias; link 3's frame moved. The
                    // frames are recomputed at once: the fall test, the heel-strike test and the
                    // touch-down record of this sample read them (a fresh Data's are all at the
                    // origin, which read as a swing sole on the ground and a trunk of no length).
                    self.data = Data::new(&self.model);
                    dynamics::forward_kinematics(&self.model, &mut self.data, &self.st.q);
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

    pub(super) fn record(
        &mut self,
        t: f64,
        q_ref: &[f64],
        u_ref: &[f64],
        zmp_ref: [f64; 2],
        du_zmp: &[f64],
        du_loc: &[f64],
    ) {
        let li = self.st.i - self.st.step_start;
        let rec = &mut self.recording;
        rec.t.push(t);
        rec.q.extend_from_slice(&self.st.q);
        rec.v.extend_from_slice(&self.st.v);
        rec.q_ref.extend_from_slice(q_ref);
        rec.u_ref.extend_from_slice(u_ref);
        rec.du_zmp.extend_from_slice(du_zmp);
        rec.du_local.extend_from_slice(du_loc);
        push_gains(
            &mut rec.gains,
            self.st.zmp_on,
            &self.st.zmp_reg,
            &self.st.local,
            self.scenario.control.local_joints.len(),
        );
        rec.zmp.push(self.st.zmp_meas);
        rec.zmp_sensed.push(self.st.zmp_sensed);
        rec.zmp_ref.push(zmp_ref);
        rec.com.push(self.com);
        rec.com_vel.push(self.com_vel);
        rec.capture_point.push(crate::capture::capture_point(
            self.com,
            self.com_vel,
            self.st.step_ref.omega,
        ));
        let ds = self.ds_record_extras();
        let rec = &mut self.recording;
        rec.capture_point_ref.push(match ds {
            Some((xi, _)) => xi,
            None => self.st.step_ref.capture_point[li],
        });
        rec.step_of.push(self.st.step as u16);
        let support = match (ds, self.st.balance) {
            (Some((_, poly)), _) => poly,
            (None, Balance::Kept) => self.sole,
            _ => dynamics::support_polygon(&self.model, &self.data, &self.model.support_foot),
        };
        rec.support.push(support);
        rec.balance.push(self.st.balance);
        rec.pivot_m.push(self.st.pivot.map(V3::to_array));
    }

    /// One integrator step of length h starting `s0` seconds into the sample: the corrections are
    /// held over the sample, u_ref (a known feed-forward) is interpolated linearly to the next
    /// sample's value.
    pub(super) fn integrate(&mut self, h: f64, s0: f64) {
        let held = held(&self.model, self.st.balance);
        let m = &self.model;
        match self.scenario.integrator.method {
            Method::SemiImplicitEuler => {
                Self::torques(m, &self.u, &self.u_slope, s0, &self.st.v, &mut self.tau);
                let a = match self.st.ds.as_mut() {
                    Some(ds) => Self::ds_accel(
                        m,
                        &mut self.data,
                        ds.weld_mut(),
                        &self.st.q,
                        &self.st.v,
                        &self.tau,
                    ),
                    None => {
                        dynamics::aba(m, &mut self.data, &self.st.q, &self.st.v, &self.tau, held)
                    }
                };
                for ((q, v), a) in self.st.q.iter_mut().zip(&mut self.st.v).zip(a) {
                    *v += h * a;
                    *q += h * *v;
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
                let n = q0.len();
                for stage in 0..4 {
                    let c = C[stage] * h;
                    let (tq, tv) = (&mut self.tmp_q[..n], &mut self.tmp_v[..n]);
                    let (q0s, v0s, kqs, kvs) = (&q0[..n], &v0[..n], &kq[..n], &kv[..n]);
                    for j in 0..n {
                        tq[j] = q0s[j] + c * kqs[j];
                        tv[j] = v0s[j] + c * kvs[j];
                    }
                    Self::torques(
                        m,
                        &self.u,
                        &self.u_slope,
                        s0 + c,
                        &self.tmp_v,
                        &mut self.tau,
                    );
                    let a = match self.st.ds.as_mut() {
                        Some(ds) => Self::ds_accel(
                            m,
                            &mut self.data,
                            ds.weld_mut(),
                            &self.tmp_q,
                            &self.tmp_v,
                            &self.tau,
                        ),
                        None => dynamics::aba(
                            m,
                            &mut self.data,
                            &self.tmp_q,
                            &self.tmp_v,
                            &self.tau,
                            held,
                        ),
                    };
                    let (aq, av, tv, a) =
                        (&mut acc_q[..n], &mut acc_v[..n], &self.tmp_v[..n], &a[..n]);
                    for j in 0..n {
                        aq[j] += W[stage] * tv[j];
                        av[j] += W[stage] * a[j];
                    }
                    kq.copy_from_slice(&self.tmp_v);
                    kv.copy_from_slice(a);
                }
                let (q, v) = (&mut self.st.q[..n], &mut self.st.v[..n]);
                let (aq, av) = (&acc_q[..n], &acc_v[..n]);
                for j in 0..n {
                    q[j] += h / 6.0 * aq[j];
                    v[j] += h / 6.0 * av[j];
                }
            }
        }
        // Held joints stay exactly where they are.
        for j in self.model.roles.held.iter() {
            if held.contains(j) {
                self.st.v[j] = 0.0;
            }
        }
    }
}

/// The largest gap under the swing sole at a step's planned end that still counts as a landing, m.
pub const LANDING_GAP_M: f64 = 0.01;

/// The point on the polygon's boundary nearest to `p`, and the ground joint whose axis runs along
/// that edge (an x-directed edge → the roll joint `pivots[0]`, a y-directed one → the pitch
/// joint `pivots[1]`).
fn nearest_edge(poly: &Polygon, p: [f64; 2], pivots: [usize; 2]) -> ([f64; 2], usize) {
    match poly.nearest_boundary_point(p) {
        Some((c, k, _)) => {
            let (a, b) = (poly.pts[k], poly.pts[(k + 1) % poly.len]);
            let along_x = (b[0] - a[0]).abs() >= (b[1] - a[1]).abs();
            (c, if along_x { pivots[0] } else { pivots[1] })
        }
        None => (p, pivots[0]),
    }
}

/// One sample of the regulators (Eq. 1's corrections): the zone test on the deviation of the
/// sensed ZMP `zs` from its reference `zr`, Δu_ZMP (when `zmp_on`), Δu_local on the joint errors
/// q_ref − q, the twins applied to both. The simulation's sample and a resumed run's replay
/// ([`super::resume`]) both call it, so the replay is the run's own arithmetic.
pub(super) fn regulate(
    (zone, zmp, local): (&mut ZoneTest, &mut ZmpRegulator, &mut LocalRegulator),
    zmp_on: bool,
    twins: &[crate::scenario::Twin],
    (zr, zs): ([f64; 2], [f64; 2]),
    (q_ref, q): (&[f64], &[f64]),
    (du_zmp, du_loc): (&mut [f64], &mut [f64]),
    buf: &mut RegBuf,
) -> Result<()> {
    let dev_mm = [(zr[0] - zs[0]) * 1e3, (zr[1] - zs[1]) * 1e3];
    let outside = zone.update(dev_mm);
    let inside = zone.inside();
    let err = &mut buf.err;
    debug_assert_eq!(err.len(), q.len());
    for ((e, r), q) in err.iter_mut().zip(q_ref).zip(q) {
        *e = r - q;
    }
    if zmp_on {
        zmp.update(dev_mm, outside, du_zmp);
    }
    match local {
        LocalRegulator::Off => {}
        LocalRegulator::Pid(p) => p.update(err, inside, du_loc),
        LocalRegulator::Fuzzy(f) => f.update(err, inside, du_loc)?,
    }
    apply_twins(twins, du_zmp, &mut buf.add);
    apply_twins(twins, du_loc, &mut buf.add);
    Ok(())
}

/// Appends one sample's scheduled gains (the order of [`gain_names`]; NaN where a gain does
/// not run): what [`Simulation`] records, and what a resumed run's replay compares.
pub(super) fn push_gains(
    gains: &mut Vec<f64>,
    zmp_on: bool,
    zmp_reg: &ZmpRegulator,
    local: &LocalRegulator,
    n_local: usize,
) {
    for z in &zmp_reg.joints {
        if zmp_on {
            gains.extend_from_slice(&[z.gains.kp.value, z.gains.ki.value, z.gains.kd.value]);
        } else {
            gains.extend_from_slice(&[f64::NAN; 3]);
        }
    }
    match local {
        LocalRegulator::Off => {
            for _ in 0..n_local {
                gains.extend_from_slice(&[f64::NAN; 3]);
            }
            gains.push(f64::NAN);
        }
        LocalRegulator::Pid(p) => {
            for (_, g, _) in &p.joints {
                gains.extend_from_slice(&[g.kp.value, g.ki.value, g.kd.value]);
            }
            gains.push(f64::NAN);
        }
        LocalRegulator::Fuzzy(f) => {
            for _ in &f.joints {
                gains.extend_from_slice(&[f64::NAN; 3]);
            }
            gains.push(f.k_fuzzy.value);
        }
    }
}
