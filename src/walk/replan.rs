//! Re-planning a later step's legs from the actual post-impact state (issue 19): the "semi-inverse
//! method for the footholds actually reached".
//!
//! The nominal half-step's legs put the CoM on a path c_nom(t) that the ZMP path p(t) sustains.
//! After a perturbed step the CoM starts elsewhere: (c₀, ċ₀) = c_nom(0) + (δ₀, δ̇₀). Under the same
//! ZMP path the linear inverted pendulum carries the difference as δ̈ = ω²δ, so
//! δ(t) = δ₀ cosh ωt + (δ̇₀/ω) sinh ωt: it decays when ξ's error δ₀ + δ̇₀/ω is zero (a caught
//! step) and grows otherwise. The support hip follows its nominal path shifted by δ(t) (pelvis
//! orientation nominal), and the swing ankle goes from where it is to the nominal landing
//! (a quintic smoothstep on the nominal swing path's offset); both by inverse kinematics of the
//! five main joints of each leg at the scenario's keyframe times, splined (C2). The trunk is then
//! solved by the semi-inverse method as for any step, and the start blend removes what remains of
//! the (q, v) mismatch at t = 0.

use crate::dynamics::{self, Data};
use crate::error::{Error, Result};
use crate::gait::{Prescription, Reference, Spline};
use crate::model::Model;
use crate::scenario::Scenario;
use crate::spatial::V3;

/// Support-leg joints solved (7, 9, 10, 13, 15).
const SUPPORT: [usize; 5] = [6, 8, 9, 12, 14];
/// The swing leg's five main joints (16 hip roll, 18 hip pitch, 19 knee, 22 ankle roll, 24 ankle
/// pitch): what the re-plan solves and `capture_step` re-plans and tracks.
pub(crate) const SWING: [usize; 5] = [15, 17, 18, 21, 23];

/// The settings of [`ik5`]'s Newton iteration.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Newton {
    /// Iterations at most.
    pub iters: usize,
    /// Finite-difference step, rad.
    pub h: f64,
    /// Converged when every residual is below this.
    pub tol: f64,
    /// Accepted after the last iteration when every residual is below this.
    pub accept: f64,
    /// Largest change of a joint per iteration, rad.
    pub max_step: f64,
}

/// The re-plan's settings.
const REPLAN: Newton = Newton {
    iters: 20,
    h: 1e-7,
    tol: 1e-9,
    accept: 1e-6,
    max_step: 0.3,
};

/// Newton on five joints for a five-component task of the link poses (finite-difference
/// Jacobian): `q` is moved in place; returns the joints' total change, or None when it does not
/// reach the goal.
pub(crate) fn ik5(
    model: &Model,
    d: &mut Data,
    q: &mut [f64],
    joints: [usize; 5],
    task: &dyn Fn(&Model, &Data) -> [f64; 5],
    goal: [f64; 5],
    n: Newton,
) -> Option<[f64; 5]> {
    let mut dq = [0.0; 5];
    for _ in 0..n.iters {
        dynamics::forward_kinematics(model, d, q);
        let f = task(model, d);
        let r: [f64; 5] = std::array::from_fn(|k| goal[k] - f[k]);
        if r.iter().all(|x| x.abs() < n.tol) {
            return Some(dq);
        }
        let mut jac = nalgebra::SMatrix::<f64, 5, 5>::zeros();
        for (c, &j) in joints.iter().enumerate() {
            q[j] += n.h;
            dynamics::forward_kinematics(model, d, q);
            let fp = task(model, d);
            q[j] -= n.h;
            for k in 0..5 {
                jac[(k, c)] = (fp[k] - f[k]) / n.h;
            }
        }
        let step = jac
            .lu()
            .solve(&nalgebra::SVector::<f64, 5>::from_column_slice(&r))?;
        for (c, &j) in joints.iter().enumerate() {
            let s = step[c].clamp(-n.max_step, n.max_step);
            q[j] += s;
            dq[c] += s;
        }
    }
    dynamics::forward_kinematics(model, d, q);
    let f = task(model, d);
    (0..5)
        .all(|k| (goal[k] - f[k]).abs() < n.accept)
        .then_some(dq)
}

/// A point of one link and the tilt (z axis's x, y) of another: the legs' IK tasks.
fn point_and_tilt(point_link: usize, tilt_link: usize) -> impl Fn(&Model, &Data) -> [f64; 5] {
    move |_, d| {
        let p = d.o_m_i[point_link].p;
        let z = d.o_m_i[tilt_link].r.col(2);
        [p.x, p.y, p.z, z.x, z.y]
    }
}

/// How the next landing is chosen by [`replan_legs`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Landing {
    /// The nominal landing relative to the new support sole.
    Nominal,
    /// Moved by ξ's error predicted at the planned touch-down (`capture_step`): by
    /// δ(T) + δ̇(T)/ω, the x part within ±`max_dx_m`, the landing's y within
    /// [`min_y_m`, `max_y_m`] of the support sole's centre line.
    FollowCapturePoint {
        /// Largest change along x, m.
        max_dx_m: f64,
        /// Cross-over limit, m.
        min_y_m: f64,
        /// Widest step, m.
        max_y_m: f64,
    },
}

/// The legs of the next step re-planned from the actual state `(q0, v0)` (step frame) on the
/// nominal half-step `nominal`; errors when a leg cannot reach (the CoM runs away: not caught).
pub fn replan_legs(
    sc: &Scenario,
    model: &Model,
    nominal: &Reference,
    q0: &[f64],
    v0: &[f64],
    landing: Landing,
) -> Result<Prescription> {
    let mut d = Data::new(model);
    let hip = model.index_of(13).unwrap_or(12);
    let pelvis = model.pelvis;
    let ankle = model.swing_foot[0];
    let w = nominal.omega;
    let (c0, cd0) = dynamics::center_of_mass_velocity(model, &mut d, q0, v0);
    let (cn, cdn) = (nominal.com[0], nominal.com_vel[0]);
    let (d0, dd0) = (c0 - cn, cd0 - cdn);
    dynamics::forward_kinematics(model, &mut d, q0);
    let (ankle0, hip0) = (d.o_m_i[ankle].p, d.o_m_i[hip].p);
    let (zp0, zf0) = (d.o_m_i[pelvis].r.col(2), d.o_m_i[ankle].r.col(2));
    dynamics::forward_kinematics(model, &mut d, Reference::row(&nominal.q, 0));
    let ankle_off = ankle0 - d.o_m_i[ankle].p;
    // Where the hip and the orientations start, against the path: faded out over the step.
    let hip_off = hip0 - d.o_m_i[hip].p - V3::new(d0.x, d0.y, 0.0);
    let (zp_off, zf_off) = (
        zp0 - d.o_m_i[pelvis].r.col(2),
        zf0 - d.o_m_i[ankle].r.col(2),
    );
    let times = &sc.gait.times_s;
    let t_end = times.last().copied().unwrap_or(0.0);
    let shift = match landing {
        Landing::Nominal => V3::ZERO,
        Landing::FollowCapturePoint {
            max_dx_m,
            min_y_m,
            max_y_m,
        } => {
            let (ch, sh) = ((w * t_end).cosh(), (w * t_end).sinh());
            let e = (d0 * ch + dd0 * (sh / w)) + (d0 * (w * sh) + dd0 * ch) * (1.0 / w);
            let y0 = nominal.landing_center_m[1];
            V3::new(
                e.x.clamp(-max_dx_m, max_dx_m),
                (y0 + e.y).clamp(min_y_m, max_y_m) - y0,
                0.0,
            )
        }
    };
    let mut vals = vec![[0.0; 10]; times.len()];
    let mut q = q0.to_vec();
    for (k, &t) in times.iter().enumerate() {
        let i = ((t / nominal.dt).round() as usize).min(nominal.len - 1);
        let qn = Reference::row(&nominal.q, i);
        dynamics::forward_kinematics(model, &mut d, qn);
        let (hip_n, rp_n) = (d.o_m_i[hip].p, d.o_m_i[pelvis].r);
        let (ank_n, rf_n) = (d.o_m_i[ankle].p, d.o_m_i[ankle].r);
        let (ch, sh) = ((w * t).cosh(), (w * t).sinh());
        let delta = d0 * ch + dd0 * (sh / w);
        let s = (t / t_end).clamp(0.0, 1.0);
        let fade = 1.0 - s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
        let hip_goal = hip_n + V3::new(delta.x, delta.y, 0.0) + hip_off * fade;
        let ank_goal = ank_n + ankle_off * fade + shift * (1.0 - fade);
        // Everything but the ten leg joints as in the nominal half-step at t.
        for j in 0..q.len() {
            if !SUPPORT.contains(&j) && !SWING.contains(&j) {
                q[j] = qn[j];
            }
        }
        let zp = rp_n.col(2) + zp_off * fade;
        let hip_task = point_and_tilt(hip, pelvis);
        let hip_goal = [hip_goal.x, hip_goal.y, hip_goal.z, zp.x, zp.y];
        if ik5(model, &mut d, &mut q, SUPPORT, &hip_task, hip_goal, REPLAN).is_none() {
            return Err(Error::input(
                "walk",
                format!(
                    "re-planning: the support leg cannot carry the hip to its path at t = {t:.3} s (CoM off by ({:.0}, {:.0}) mm)",
                    delta.x * 1e3,
                    delta.y * 1e3
                ),
            ));
        }
        let zf = rf_n.col(2) + zf_off * fade;
        let ankle_task = point_and_tilt(ankle, ankle);
        let ankle_goal = [ank_goal.x, ank_goal.y, ank_goal.z, zf.x, zf.y];
        if ik5(
            model,
            &mut d,
            &mut q,
            SWING,
            &ankle_task,
            ankle_goal,
            REPLAN,
        )
        .is_none()
        {
            return Err(Error::input(
                "walk",
                format!("re-planning: the swing foot cannot follow its path at t = {t:.3} s"),
            ));
        }
        for (c, &j) in SUPPORT.iter().chain(SWING.iter()).enumerate() {
            vals[k][c] = q[j];
        }
    }
    let joints = SUPPORT
        .iter()
        .chain(SWING.iter())
        .enumerate()
        .map(|(c, &j)| {
            let y: Vec<f64> = vals.iter().map(|v| v[c]).collect();
            (j, Spline::new(times, &y))
        })
        .collect();
    Ok(Prescription::with_joints(sc, model, joints))
}
