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
//! five main joints of each leg at the scenario's keyframe times, splined (C2). For
//! `capture_step` ([`Landing::FollowCapturePoint`] with `zmp_offset`) the step's ZMP path is offset
//! by a constant P chosen to bring ξ's error to zero by the step's end ([`offset_plan`]), δ(t) is
//! that of the offset path ([`lip_error`]), and the landing moves by the error left. The trunk
//! is then solved by the semi-inverse method as for any step, and the start blend removes what
//! remains of the (q, v) mismatch at t = 0.

use crate::dynamics::{self, Data};
use crate::error::{Error, Result};
use crate::gait::{Prescription, Reference, Spline, ZmpOffset};
use crate::model::Model;
use crate::scenario::Scenario;
use crate::spatial::V3;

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

/// The swing foot's IK in the air (every keyframe but the landing): accepted within 3 cm.
const SWING_AIR: Newton = Newton {
    accept: 0.03,
    ..REPLAN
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
pub(crate) fn point_and_tilt(
    point_link: usize,
    tilt_link: usize,
) -> impl Fn(&Model, &Data) -> [f64; 5] {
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
        /// With `Some((margin_m, ramp_s))`, the step's ZMP path is offset as well
        /// ([`offset_plan`]): the offset within the sole less `margin_m`, ramped in over `ramp_s`.
        zmp_offset: Option<(f64, f64)>,
    },
}

/// The linear inverted pendulum's CoM error δ about the nominal path under a ZMP offset: from
/// (δ₀, δ̇₀), δ̈ = ω² (δ − P r(t)) with P r(t) = `off.eval(t)`; returns (δ, δ̇) at `t` (per axis
/// x, y; RK4 at ≤ 0.5 ms). Without an offset, the closed form δ₀ cosh ωt + (δ̇₀/ω) sinh ωt.
pub(crate) fn lip_error(d0: V3, dd0: V3, w: f64, off: &ZmpOffset, t: f64) -> (V3, V3) {
    if off.is_zero() {
        let (ch, sh) = ((w * t).cosh(), (w * t).sinh());
        return (d0 * ch + dd0 * (sh / w), d0 * (w * sh) + dd0 * ch);
    }
    let n = ((t / 5e-4).ceil() as usize).max(1);
    let h = t / n as f64;
    let w2 = w * w;
    let mut x = [[d0.x, dd0.x], [d0.y, dd0.y]];
    let f = |k: usize, tt: f64, y: [f64; 2]| [y[1], w2 * (y[0] - off.eval(tt)[k])];
    for i in 0..n {
        let t0 = i as f64 * h;
        for (k, y) in x.iter_mut().enumerate() {
            let k1 = f(k, t0, *y);
            let k2 = f(
                k,
                t0 + h / 2.0,
                [y[0] + h / 2.0 * k1[0], y[1] + h / 2.0 * k1[1]],
            );
            let k3 = f(
                k,
                t0 + h / 2.0,
                [y[0] + h / 2.0 * k2[0], y[1] + h / 2.0 * k2[1]],
            );
            let k4 = f(k, t0 + h, [y[0] + h * k3[0], y[1] + h * k3[1]]);
            for c in 0..2 {
                y[c] += h / 6.0 * (k1[c] + 2.0 * k2[c] + 2.0 * k3[c] + k4[c]);
            }
        }
    }
    (
        V3::new(x[0][0], x[1][0], 0.0),
        V3::new(x[0][1], x[1][1], 0.0),
    )
}

/// The ZMP offset of a re-planned step ([`ZmpOffset`]): per axis the P that brings the LIP's
/// capture-point error e = δ + δ̇/ω from e₀ to zero at the step's end T,
/// e(T) = e₀ e^{ωT} − P ω ∫₀ᵀ e^{ω(T−τ)} r(τ) dτ = 0, clamped so that the offset nominal path
/// stays inside the sole's bounding box less `margin_m` over the whole step.
pub(crate) fn offset_plan(
    sc: &Scenario,
    model: &Model,
    e0: V3,
    w: f64,
    t_end: f64,
    margin_m: f64,
    ramp_s: f64,
) -> ZmpOffset {
    let shape = ZmpOffset {
        p_m: [1.0, 1.0],
        ramp_s,
    };
    // K = ω ∫₀ᵀ e^{ω(T−τ)} r(τ) dτ (trapezoid, 1000 intervals).
    let n = 1000;
    let h = t_end / n as f64;
    let k_int: f64 = (0..=n)
        .map(|i| {
            let t = i as f64 * h;
            let wt = if i == 0 || i == n { 0.5 } else { 1.0 };
            wt * (w * (t_end - t)).exp() * shape.ramp(t)
        })
        .sum::<f64>()
        * h
        * w;
    let g = (w * t_end).exp();
    // The room the sole leaves around the nominal path.
    let (lo, hi) = crate::gait::standing_sole(model).bounds();
    let z = &sc.zmp_reference;
    let path = [
        Spline::new(&z.times_s, &z.x_m),
        Spline::new(&z.times_s, &z.y_m),
    ];
    let mut p = [0.0; 2];
    for k in 0..2 {
        let (mut plo, mut phi) = (f64::NEG_INFINITY, f64::INFINITY);
        for i in 0..=n {
            let t = i as f64 * h;
            let r = shape.ramp(t);
            if r <= 0.0 {
                continue;
            }
            let pk = path[k].eval(t).0;
            plo = plo.max((lo[k] + margin_m - pk) / r);
            phi = phi.min((hi[k] - margin_m - pk) / r);
        }
        let want = [e0.x, e0.y][k] * g / k_int;
        p[k] = if plo <= phi {
            want.clamp(plo.min(0.0), phi.max(0.0))
        } else {
            0.0
        };
    }
    ZmpOffset { p_m: p, ramp_s }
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
    // The support leg's and the swing leg's five main joints (`LegChain::main`: the paper body's
    // 7, 9, 10, 13, 15 and 16, 18, 19, 22, 24): what the re-plan solves (`capture_step` re-plans
    // and tracks the swing ones).
    let support = model.roles.support_leg()?.main();
    let swing = model.roles.swing_leg()?.main();
    let hip = model.roles.support_hip()?;
    let pelvis = model.pelvis;
    let ankle = model.swing_foot[0];
    let w = nominal.omega;
    let (c0, cd0) = dynamics::center_of_mass_velocity(model, &mut d, q0, v0);
    let (cn, cdn) = (nominal.com[0], nominal.com_vel[0]);
    let (d0, dd0) = (c0 - cn, cd0 - cdn);
    dynamics::forward_kinematics(model, &mut d, q0);
    let (ankle0, hip0) = (d.o_m_i[ankle].p, d.o_m_i[hip].p);
    let (zp0, zf0) = (d.o_m_i[pelvis].r.col(2), d.o_m_i[ankle].r.col(2));
    dynamics::forward_kinematics(model, &mut d, nominal.row(&nominal.q, 0));
    let ankle_off = ankle0 - d.o_m_i[ankle].p;
    // Where the hip and the orientations start, against the path: faded out over the step.
    let hip_off = hip0 - d.o_m_i[hip].p - V3::new(d0.x, d0.y, 0.0);
    let (zp_off, zf_off) = (
        zp0 - d.o_m_i[pelvis].r.col(2),
        zf0 - d.o_m_i[ankle].r.col(2),
    );
    let times = &sc.gait.times_s;
    let t_end = times.last().copied().unwrap_or(0.0);
    // The capture-point error the step starts with, and (capture_step) the ZMP offset that
    // brings it back within the step; the landing moves by what is left of it at the end.
    let e0 = d0 + dd0 * (1.0 / w);
    let off = match landing {
        Landing::FollowCapturePoint {
            zmp_offset: Some((margin_m, ramp_s)),
            ..
        } => offset_plan(sc, model, e0, w, t_end, margin_m, ramp_s),
        _ => ZmpOffset::default(),
    };
    let shift = match landing {
        Landing::Nominal => V3::ZERO,
        Landing::FollowCapturePoint {
            max_dx_m,
            min_y_m,
            max_y_m,
            ..
        } => {
            let (dt_, ddt) = lip_error(d0, dd0, w, &off, t_end);
            let e = dt_ + ddt * (1.0 / w);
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
        let qn = nominal.row(&nominal.q, i);
        dynamics::forward_kinematics(model, &mut d, qn);
        let (hip_n, rp_n) = (d.o_m_i[hip].p, d.o_m_i[pelvis].r);
        let (ank_n, rf_n) = (d.o_m_i[ankle].p, d.o_m_i[ankle].r);
        let delta = lip_error(d0, dd0, w, &off, t).0;
        let s = (t / t_end).clamp(0.0, 1.0);
        let fade = 1.0 - s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
        let hip_goal = hip_n + V3::new(delta.x, delta.y, 0.0) + hip_off * fade;
        let ank_goal = ank_n + ankle_off * fade + shift * (1.0 - fade);
        // Everything but the ten leg joints as in the nominal half-step at t.
        for j in 0..q.len() {
            if !support.contains(&j) && !swing.contains(&j) {
                q[j] = qn[j];
            }
        }
        let zp = rp_n.col(2) + zp_off * fade;
        let hip_task = point_and_tilt(hip, pelvis);
        let hip_goal = [hip_goal.x, hip_goal.y, hip_goal.z, zp.x, zp.y];
        if ik5(model, &mut d, &mut q, support, &hip_task, hip_goal, REPLAN).is_none() {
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
        // In the air the swing foot may pass a few cm off its path where a wide stance puts the
        // path out of the leg's reach (the best reachable pose is kept); the landing is exact.
        let last = k + 1 == times.len();
        let n_swing = if last { REPLAN } else { SWING_AIR };
        if ik5(
            model,
            &mut d,
            &mut q,
            swing,
            &ankle_task,
            ankle_goal,
            n_swing,
        )
        .is_none()
        {
            return Err(Error::input(
                "walk",
                format!("re-planning: the swing foot cannot follow its path at t = {t:.3} s"),
            ));
        }
        for (c, &j) in support.iter().chain(swing.iter()).enumerate() {
            vals[k][c] = q[j];
        }
    }
    let joints = support
        .iter()
        .chain(swing.iter())
        .enumerate()
        .map(|(c, &j)| {
            let y: Vec<f64> = vals.iter().map(|v| v[c]).collect();
            (j, Spline::new(times, &y))
        })
        .collect();
    Ok(Prescription::with_joints(sc, model, joints).with_zmp_offset(off))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Without an offset the LIP error is the closed form; with one, RK4 agrees with the modal
    /// solution e(t) = P + (e₀ − P) e^{ωt} (no ramp) to 1e-9 m.
    #[test]
    fn lip_error_matches_the_closed_forms() {
        let (w, t) = (3.2, 0.5);
        let (d0, dd0) = (V3::new(0.01, -0.02, 0.0), V3::new(0.05, 0.03, 0.0));
        let (d, dd) = lip_error(d0, dd0, w, &ZmpOffset::default(), t);
        let (ch, sh) = ((w * t).cosh(), (w * t).sinh());
        assert_eq!(d, d0 * ch + dd0 * (sh / w));
        assert_eq!(dd, d0 * (w * sh) + dd0 * ch);
        let off = ZmpOffset {
            p_m: [0.02, -0.01],
            ramp_s: 0.0,
        };
        let (d, dd) = lip_error(d0, dd0, w, &off, t);
        let e = d + dd * (1.0 / w);
        for (k, p) in off.p_m.iter().enumerate() {
            let e0 = [d0.x + dd0.x / w, d0.y + dd0.y / w][k];
            let want = p + (e0 - p) * (w * t).exp();
            assert!(([e.x, e.y][k] - want).abs() < 1e-9, "{k}");
        }
    }

    /// The planned offset brings ξ's error to zero at the step's end where the sole leaves room
    /// for it, and is clamped into the sole (less the margin) where it does not.
    #[test]
    fn the_offset_catches_what_fits_in_the_sole() {
        let sc = Scenario::paper();
        let model = sc.build_model().unwrap();
        let (w, t_end) = (3.2, sc.timing.duration_s);
        let small = V3::new(0.005, -0.008, 0.0);
        let off = offset_plan(&sc, &model, small, w, t_end, 0.02, 0.1);
        let (d, dd) = lip_error(small, V3::ZERO, w, &off, t_end);
        let e = d + dd * (1.0 / w);
        assert!(e.x.abs() < 1e-6 && e.y.abs() < 1e-6, "{e:?} with {off:?}");
        let big = V3::new(0.2, 0.2, 0.0);
        let off = offset_plan(&sc, &model, big, w, t_end, 0.02, 0.1);
        let sole = crate::gait::standing_sole(&model);
        let z = &sc.zmp_reference;
        let path = [
            Spline::new(&z.times_s, &z.x_m),
            Spline::new(&z.times_s, &z.y_m),
        ];
        let worst = (0..=500)
            .map(|i| {
                let t = i as f64 * t_end / 500.0;
                let o = off.eval(t);
                sole.signed_distance([path[0].eval(t).0 + o[0], path[1].eval(t).0 + o[1]])
            })
            .fold(f64::INFINITY, f64::min);
        assert!(worst >= 0.02 - 1e-9, "{worst} m inside with {off:?}");
        assert!(off.p_m[0] > 0.0 && off.p_m[1] > 0.0, "{off:?}");
    }
}
