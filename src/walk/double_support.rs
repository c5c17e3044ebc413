//! The reference of a double-support phase (issue 19; ARCHITECTURE.md "Walking on"): after a
//! heel strike both soles stay on the ground for `walk.double_support.duration_s` while the ZMP
//! moves from between the feet onto the landing sole, where the next single support's ZMP path
//! starts.
//!
//! The tree is rooted at the landing sole (the next step's model); the trailing foot (its swing
//! foot) is welded where the impact left it. Over the phase, with τ = t / T:
//! - **the CoM** follows the linear inverted pendulum c̈ = ω²(c − p) from its actual state, with
//!   the ZMP path p moving by a smoothstep from the CoM's ground point at the start to the first
//!   ZMP reference sample of the nominal half-step (on the landing sole); the pelvis keeps its
//!   own initial velocity and takes that CoM's horizontal acceleration; its vertical velocity
//!   fades out (smoothstep);
//! - **the pelvis's orientation**: its angular velocity fades out, and a bump ∫b = 1 turns it by
//!   `trunk_fraction` of its error from the nominal half-step's first sample;
//! - **every joint but the legs' main chains** (trunk, arms, head, the knees' extra axes) moves
//!   by a quintic from its actual (q, q̇, 0) to its coasting end with the velocity faded out
//!   (q0 + q̇0 T / 2, 0), plus `trunk_fraction` of the way to the nominal half-step's first
//!   sample (q, q̇) (default 0: with 1 the phase's ZMP swings 0.2–0.3 m out of the soles);
//! - **both legs' main chains** (hip yaw, roll, pitch, knee, ankle pitch, roll: 12 unknowns) by
//!   Newton on the pelvis pose and the welded foot's pose (analytic world Jacobians). The
//!   trailing foot is welded flat (its toe joints held), or with `roll_over_toes` only its toes
//!   are welded and its toe pitch is free (13 unknowns: a least-norm pass with the toe's change
//!   weighted up, then that toe path ramped in from rest over [`TOE_RAMP_S`] and the 12 leg joints
//!   solved again, so that the reference starts at the post-impact velocities);
//! - q̇, q̈ by finite differences (second order), the torques by inverse dynamics with the load
//!   split between the soles ([`split`]: the trailing share s, both centres of pressure 5 mm
//!   inside their soles, the middle of the feasible interval of s), s ramped to 0 over the
//!   phase's last fifth so that the release needs no jump. u = (τ + b q̇) / k as in the single
//!   support's reference.

use super::sole_points;
use crate::dynamics::{self, Data, Polygon};
use crate::error::{Error, Result};
use crate::gait::Reference;
use crate::model::Model;
use crate::spatial::{Force, M3, Se3, V3};

/// A double-support phase's reference, sampled like a [`Reference`] (`len × nv` row-major).
#[derive(Clone, Debug)]
pub struct DoubleSupportRef {
    /// Sample time, s.
    pub dt: f64,
    /// Samples (t = 0 … T).
    pub len: usize,
    /// Joints per row.
    pub nv: usize,
    /// Joint angles, rad.
    pub q: Vec<f64>,
    /// Joint velocities, rad/s.
    pub v: Vec<f64>,
    /// Joint accelerations, rad/s².
    pub a: Vec<f64>,
    /// Reference control input, V (0 on the held and unactuated joints).
    pub u: Vec<f64>,
    /// The reference motion's ZMP (both soles' summed reaction), m.
    pub zmp: Vec<[f64; 2]>,
    /// The trailing sole's share of the vertical reaction, per sample.
    pub trailing_share: Vec<f64>,
    /// The reference's capture point c + ċ/ω (x, y), m.
    pub capture_point: Vec<[f64; 2]>,
    /// The welded (trailing) foot's pose, and the link.
    pub weld: (usize, Se3),
    /// Both soles' hull (the support polygon of the phase).
    pub polygon: Polygon,
    /// The trailing sole's hull and the landing sole's.
    pub trailing_sole: Polygon,
    /// The landing sole's hull.
    pub landing_sole: Polygon,
    /// The smallest distance of the reference ZMP inside the polygon over the phase, m
    /// (negative: it leaves the polygon).
    pub min_zmp_margin_m: f64,
}

impl DoubleSupportRef {
    /// Row `i` of one of the `len × nv` arrays.
    pub fn row<'a>(&self, x: &'a [f64], i: usize) -> &'a [f64] {
        &x[i * self.nv..(i + 1) * self.nv]
    }
}

fn smoothstep(t: f64) -> f64 {
    t * t * (3.0 - 2.0 * t)
}

/// Quintic Hermite on [0, 1]: from (x0, d0, 0) to (x1, d1, 0), derivatives per unit τ.
fn quintic(x0: f64, d0: f64, x1: f64, d1: f64, t: f64) -> f64 {
    let (t2, t3) = (t * t, t * t * t);
    let (t4, t5) = (t3 * t, t3 * t2);
    let h00 = 1.0 - 10.0 * t3 + 15.0 * t4 - 6.0 * t5;
    let h10 = t - 6.0 * t3 + 8.0 * t4 - 3.0 * t5;
    let h01 = 10.0 * t3 - 15.0 * t4 + 6.0 * t5;
    let h11 = -4.0 * t3 + 7.0 * t4 - 3.0 * t5;
    h00 * x0 + h10 * d0 + h01 * x1 + h11 * d1
}

/// The rotation vector of a rotation matrix (log map), rad.
fn log_so3(r: &M3) -> V3 {
    let m = &r.m;
    let c = ((m[0][0] + m[1][1] + m[2][2] - 1.0) * 0.5).clamp(-1.0, 1.0);
    let th = c.acos();
    let w = V3::new(m[2][1] - m[1][2], m[0][2] - m[2][0], m[1][0] - m[0][1]);
    if th < 1e-9 {
        w * 0.5
    } else {
        w * (th / (2.0 * th.sin()))
    }
}

fn rot_vec(w: V3) -> M3 {
    let a = w.norm();
    if a < 1e-15 {
        M3::IDENTITY
    } else {
        M3::rotation(w * (1.0 / a), a)
    }
}

fn hull(model: &Model, d: &Data, links: &[usize]) -> Polygon {
    let mut pts: Vec<[f64; 2]> = sole_points(model, d, links)
        .iter()
        .map(|(_, p)| [p.x, p.y])
        .collect();
    Polygon::convex_hull(&mut pts)
}

fn centre(model: &Model, d: &Data, links: &[usize]) -> V3 {
    let pts = sole_points(model, d, links);
    let n = pts.len().max(1) as f64;
    let c = pts.iter().fold(V3::ZERO, |a, (_, p)| a + *p) * (1.0 / n);
    V3::new(c.x, c.y, 0.0)
}

/// The IK of both legs' main chains: the pelvis at `pelvis` and the welded link at `weld`.
/// With `toe_last`, `unknowns`' last is the trailing toe joint, whose change costs
/// [`TOE_WEIGHT`]⁻² more in the least-norm step (the heel rises only as far as the legs need).
fn legs_ik(
    model: &Model,
    d: &mut Data,
    q: &mut [f64],
    unknowns: &[usize],
    toe_last: bool,
    goals: [(usize, &Se3); 2],
) -> std::result::Result<(), String> {
    let nu = unknowns.len();
    for _ in 0..30 {
        dynamics::forward_kinematics(model, d, q);
        let mut e = nalgebra::DVector::<f64>::zeros(12);
        for (g, (link, x)) in goals.iter().enumerate() {
            let o = &d.o_m_i[*link];
            let el = x.p - o.p;
            let ea = {
                let r = x.r.mul(&o.r.transpose());
                log_so3(&r)
            };
            for k in 0..3 {
                e[6 * g + k] = el.get(k);
                e[6 * g + 3 + k] = ea.get(k);
            }
        }
        if e.amax() < 1e-11 {
            return Ok(());
        }
        let mut jac = nalgebra::DMatrix::<f64>::zeros(12, nu);
        for (g, (link, _)) in goals.iter().enumerate() {
            let pl = d.o_m_i[*link].p;
            let anc = model.ancestors(*link);
            for (c, &j) in unknowns.iter().enumerate() {
                if j != *link && !anc.iter().any(|&a| a as usize == j) {
                    continue;
                }
                let o = &d.o_m_i[j];
                let sc = if toe_last && c + 1 == nu {
                    TOE_WEIGHT
                } else {
                    1.0
                };
                let w = o.r.col(model.axes[j].index()) * sc;
                let lin = w.cross(pl - o.p);
                for k in 0..3 {
                    jac[(6 * g + k, c)] = lin.get(k);
                    jac[(6 * g + 3 + k, c)] = w.get(k);
                }
            }
        }
        let step = jac
            .svd(true, true)
            .solve(&e, 1e-12)
            .map_err(|m| format!("leg IK: {m}"))?;
        for (c, &j) in unknowns.iter().enumerate() {
            let sc = if toe_last && c + 1 == nu {
                TOE_WEIGHT
            } else {
                1.0
            };
            q[j] += (sc * step[c]).clamp(-0.2, 0.2);
        }
    }
    dynamics::forward_kinematics(model, d, q);
    let bad = goals
        .iter()
        .any(|(link, x)| (d.o_m_i[*link].p - x.p).norm() > 1e-6);
    if bad {
        return Err(
            "the legs cannot carry the pelvis on its path with the trailing foot on the ground"
                .into(),
        );
    }
    Ok(())
}

/// How far inside each sole the load split keeps its centre of pressure, m (at most a third of
/// the sole's smaller half size).
const SPLIT_MARGIN_M: f64 = 0.005;

/// `p` moved into the polygon shrunk by `margin` (toward `centre` from the boundary's nearest
/// point when it is not that far inside).
fn into_sole(poly: &Polygon, p: [f64; 2], centre: [f64; 2], margin: f64) -> [f64; 2] {
    if poly.signed_distance(p) >= margin {
        return p;
    }
    let Some((b, _, _)) = poly.nearest_boundary_point(p) else {
        return centre;
    };
    let (dx, dy) = (centre[0] - b[0], centre[1] - b[1]);
    let l = dx.hypot(dy);
    if l <= margin {
        return centre;
    }
    [b[0] + dx * margin / l, b[1] + dy * margin / l]
}

/// The load split of a ZMP `p` between the trailing and the landing sole: the trailing share s
/// and its centre of pressure, with both centres of pressure inside their soles (less
/// [`SPLIT_MARGIN_M`]) and s c_t + (1 − s) c_l = p. For each s on a grid of 0.01, alternating
/// projections at that s (c_l = the landing sole's point nearest (p − s c_t)/(1 − s), c_t the
/// trailing sole's nearest (p − (1 − s) c_l)/s) find whether the split is feasible; the middle of
/// the feasible interval of s is taken (the most room either way, and it moves continuously with
/// p). Where no s is feasible (p outside both soles' hull), the s with the smallest residual.
fn split(
    p: [f64; 2],
    trailing: &Polygon,
    landing: &Polygon,
    ct0: [f64; 2],
    cl0: [f64; 2],
) -> (f64, [f64; 2]) {
    let solve = |s: f64| -> (f64, [f64; 2]) {
        if s <= 1e-9 {
            let cl = into_sole(landing, p, cl0, SPLIT_MARGIN_M);
            return ((cl[0] - p[0]).hypot(cl[1] - p[1]), ct0);
        }
        if s >= 1.0 - 1e-9 {
            let ct = into_sole(trailing, p, ct0, SPLIT_MARGIN_M);
            return ((ct[0] - p[0]).hypot(ct[1] - p[1]), ct);
        }
        let mut ct = into_sole(trailing, p, ct0, SPLIT_MARGIN_M);
        let mut cl = cl0;
        for _ in 0..30 {
            cl = into_sole(
                landing,
                [
                    (p[0] - s * ct[0]) / (1.0 - s),
                    (p[1] - s * ct[1]) / (1.0 - s),
                ],
                cl0,
                SPLIT_MARGIN_M,
            );
            ct = into_sole(
                trailing,
                [
                    (p[0] - (1.0 - s) * cl[0]) / s,
                    (p[1] - (1.0 - s) * cl[1]) / s,
                ],
                ct0,
                SPLIT_MARGIN_M,
            );
        }
        let r = [
            s * ct[0] + (1.0 - s) * cl[0] - p[0],
            s * ct[1] + (1.0 - s) * cl[1] - p[1],
        ];
        (r[0].hypot(r[1]), ct)
    };
    let mut feasible: Option<(f64, f64)> = None;
    let mut best = (f64::INFINITY, 0.0);
    for k in 0..=100 {
        let s = k as f64 / 100.0;
        let (r, _) = solve(s);
        if r < 1e-6 {
            feasible = Some(match feasible {
                None => (s, s),
                Some((lo, _)) => (lo, s),
            });
        }
        if r < best.0 {
            best = (r, s);
        }
    }
    let s = match feasible {
        Some((lo, hi)) => 0.5 * (lo + hi),
        None => best.1,
    };
    (s, solve(s).1)
}

/// The ramp of the trailing toe's path from rest at the phase's start, s.
const TOE_RAMP_S: f64 = 0.03;

/// The scale of the trailing toe joint's column in the legs' IK.
const TOE_WEIGHT: f64 = 0.2;

/// The ZMP path of the phase at τ on one axis: a smoothstep from `base[0]` to `base[1]`.
fn zmp_path(base: [f64; 2], tau: f64) -> f64 {
    base[0] + (base[1] - base[0]) * smoothstep(tau.clamp(0.0, 1.0))
}

/// The LIP c̈ = ω²(c − p) from `x0` = (c_x, c_y, ċ_x, ċ_y) under [`zmp_path`] per axis (RK4 at
/// dt/4), sampled at `len` samples of `dt`.
fn lip_run(
    x0: [f64; 4],
    om: f64,
    tt: f64,
    dt: f64,
    len: usize,
    base: [[f64; 2]; 2],
) -> Vec<[f64; 4]> {
    let mut out = vec![x0; len];
    let mut x = x0;
    let h = dt / 4.0;
    let f = |t: f64, x: [f64; 4]| {
        let (px, py) = (zmp_path(base[0], t / tt), zmp_path(base[1], t / tt));
        [x[2], x[3], om * om * (x[0] - px), om * om * (x[1] - py)]
    };
    for (i, c) in out.iter_mut().enumerate().skip(1) {
        for s in 0..4 {
            let t = (i - 1) as f64 * dt + s as f64 * h;
            let k1 = f(t, x);
            let k2 = f(t + h / 2.0, std::array::from_fn(|m| x[m] + h / 2.0 * k1[m]));
            let k3 = f(t + h / 2.0, std::array::from_fn(|m| x[m] + h / 2.0 * k2[m]));
            let k4 = f(t + h, std::array::from_fn(|m| x[m] + h * k3[m]));
            x = std::array::from_fn(|m| {
                x[m] + h / 6.0 * (k1[m] + 2.0 * k2[m] + 2.0 * k3[m] + k4[m])
            });
        }
        *c = x;
    }
    out
}

/// The settings of one double-support phase.
#[derive(Clone, Copy, Debug)]
pub struct DoubleSupportPlan {
    /// Duration, s.
    pub duration_s: f64,
    /// Fraction of the trunk's and pelvis orientation's error from the nominal half-step's first
    /// sample that the phase removes (0: none, 1: all).
    pub trunk_fraction: f64,
    /// The trailing foot rolls over its toes (the toes welded, the toe pitch free); else the
    /// whole foot is welded flat.
    pub roll_over_toes: bool,
}

/// The reference of a double-support phase from the post-impact state `(q0, v0)` on `model`
/// (rooted at the landing sole, both soles at rest), toward the nominal half-step `nominal`'s
/// first sample (see the module's doc).
pub fn double_support_reference(
    model: &Model,
    nominal: &Reference,
    q0: &[f64],
    v0: &[f64],
    plan: DoubleSupportPlan,
) -> Result<DoubleSupportRef> {
    let nv = model.nv();
    let dt = nominal.dt;
    let steps = (plan.duration_s / dt).round().max(2.0) as usize;
    let len = steps + 1;
    let tt = steps as f64 * dt;
    let support = model.roles.support_leg()?;
    let swing = model.roles.swing_leg()?;
    let mut unknowns: Vec<usize> = Vec::with_capacity(12);
    for c in [support, swing] {
        unknowns.extend(c.hip_yaw);
        unknowns.extend(c.main());
    }
    // The trailing foot rolls over its toes (toe-off): the toes are welded, the toe link's own
    // joint (its pitch) is free, so the heel can rise as the pelvis moves on; the trailing sole
    // is the toes'.
    let weld_link = if plan.roll_over_toes {
        model.swing_foot[1]
    } else {
        model.swing_foot[0]
    };
    if plan.roll_over_toes {
        unknowns.push(weld_link);
    }
    let sole_links: &[usize] = if plan.roll_over_toes {
        &model.swing_foot[1..]
    } else {
        &model.swing_foot
    };
    let held = model.roles.held.as_set();
    let pelvis = model.pelvis;
    let mut d = Data::new(model);
    dynamics::forward_kinematics_va(model, &mut d, q0, v0, &vec![0.0; nv]);
    let weld = d.o_m_i[weld_link];
    let x_p0 = d.o_m_i[pelvis];
    let w_p0 = x_p0.r.mul_v(d.v[pelvis].ang);
    let v_p0 = x_p0.r.mul_v(d.v[pelvis].lin);
    let trailing_sole = hull(model, &d, sole_links);
    let landing_sole = hull(model, &d, &model.support_foot);
    let polygon = {
        let mut pts: Vec<[f64; 2]> = trailing_sole.points().to_vec();
        pts.extend_from_slice(landing_sole.points());
        Polygon::convex_hull(&mut pts)
    };
    let c_t = centre(model, &d, sole_links);
    let c_l = centre(model, &d, &model.support_foot);
    let (c0, cd0) = dynamics::center_of_mass_velocity(model, &mut d, q0, v0);
    // The nominal first sample.
    let qn = nominal.row(&nominal.q, 0);
    let vn = nominal.row(&nominal.v, 0);
    dynamics::forward_kinematics(model, &mut d, qn);
    let r_pn = d.o_m_i[pelvis].r;
    let p_end = nominal.zmp_ref[0];
    let om = nominal.omega;
    // The CoM on the LIP from its actual state under the ZMP path. Meeting the nominal half-step's
    // first (c, ċ) as well (two bumps of the path per axis, solved as a 2×2 linear system) was
    // tried and dropped: over 0.1 s the LIP hardly answers the ZMP (ω²T² ≈ 0.1), and the bumps
    // needed came to 0.9 m, far outside the soles; the next single support's re-plan takes the
    // CoM's state as it is.
    let p_base = [[c0.x, p_end[0]], [c0.y, p_end[1]]];
    let com = lip_run([c0.x, c0.y, cd0.x, cd0.y], om, tt, dt, len, p_base);
    // Orientation: ω(t) = ω0 (1 − smoothstep) + θ b(τ)/T, θ the fraction of the error left by
    // the fading ω alone (∫ ω0 (1 − smoothstep) dt = ω0 T / 2).
    let r_free = rot_vec(w_p0 * (tt / 2.0)).mul(&x_p0.r);
    let theta = log_so3(&r_pn.mul(&r_free.transpose())) * plan.trunk_fraction;
    let omega_at = |t: f64| -> V3 {
        let s = (t / tt).clamp(0.0, 1.0);
        let bump = 30.0 * s * s * (1.0 - s) * (1.0 - s);
        w_p0 * (1.0 - smoothstep(s)) + theta * (bump / tt)
    };
    // Two passes: the first leaves the toe pitch to the least-norm IK (the heel rises as the legs
    // need); the second prescribes that toe path ramped in from rest over TOE_RAMP_S (the
    // post-impact state has the whole trailing foot at rest, so a toe rate at once would be a
    // jump in the reference's velocity) and solves the 12 leg joints for the 12 conditions.
    let toe = weld_link;
    let legs: Vec<usize> = unknowns.iter().copied().filter(|&j| j != toe).collect();
    let pass = |toe_path: Option<&[f64]>| -> Result<Vec<f64>> {
        let mut q = vec![0.0; len * nv];
        let mut cur = q0.to_vec();
        let mut r_p = x_p0.r;
        let mut tmp = Data::new(model);
        for i in 0..len {
            let t = i as f64 * dt;
            let s = t / tt;
            if i > 0 {
                // The midpoint rule for the orientation over [t − dt, t].
                let w = omega_at(t - dt / 2.0);
                r_p = rot_vec(w * dt).mul(&r_p);
            }
            let vz = v_p0.z * tt * (s - s * s * s + 0.5 * s * s * s * s);
            // The pelvis keeps its own initial velocity and takes the LIP CoM's acceleration.
            let pos = V3::new(
                x_p0.p.x + v_p0.x * t + (com[i][0] - c0.x - cd0.x * t),
                x_p0.p.y + v_p0.y * t + (com[i][1] - c0.y - cd0.y * t),
                x_p0.p.z + vz,
            );
            for j in 0..nv {
                if held.contains(j) || unknowns.contains(&j) {
                    continue;
                }
                // Its velocity fades out (q0 + v0 T / 2 with no correction), then the fraction
                // of the way to the nominal first sample.
                let free = q0[j] + 0.5 * v0[j] * tt;
                let (x1, d1) = (
                    free + plan.trunk_fraction * (qn[j] - free),
                    plan.trunk_fraction * vn[j],
                );
                cur[j] = quintic(q0[j], v0[j] * tt, x1, d1 * tt, s);
            }
            if i > 0 {
                let goal_p = Se3 { r: r_p, p: pos };
                let ik = match toe_path {
                    None => legs_ik(
                        model,
                        &mut tmp,
                        &mut cur,
                        &unknowns,
                        plan.roll_over_toes,
                        [(pelvis, &goal_p), (weld_link, &weld)],
                    ),
                    Some(path) => {
                        cur[toe] = path[i];
                        legs_ik(
                            model,
                            &mut tmp,
                            &mut cur,
                            &legs,
                            false,
                            [(pelvis, &goal_p), (weld_link, &weld)],
                        )
                    }
                };
                ik.map_err(|e| Error::input("double support", format!("at t = {t:.3} s: {e}")))?;
            }
            q[i * nv..(i + 1) * nv].copy_from_slice(&cur);
        }
        Ok(q)
    };
    let q = if plan.roll_over_toes {
        let first = pass(None)?;
        let th0 = q0[toe];
        let toe_path: Vec<f64> = (0..len)
            .map(|i| {
                let r = smoothstep((i as f64 * dt / TOE_RAMP_S).min(1.0));
                th0 + (first[i * nv + toe] - th0) * r
            })
            .collect();
        pass(Some(&toe_path))?
    } else {
        // The whole trailing foot welded: the 12 leg joints for the 12 conditions, one pass.
        pass(None)?
    };
    // Derivatives (second order), the first velocity the actual one.
    let mut v = vec![0.0; len * nv];
    let mut a = vec![0.0; len * nv];
    for i in 0..len {
        for j in 0..nv {
            let x = |k: usize| q[k * nv + j];
            let (vi, ai) = if i == 0 {
                (
                    v0[j],
                    (2.0 * x(0) - 5.0 * x(1) + 4.0 * x(2) - x(3)) / (dt * dt),
                )
            } else if i == len - 1 {
                (
                    (3.0 * x(i) - 4.0 * x(i - 1) + x(i - 2)) / (2.0 * dt),
                    (2.0 * x(i) - 5.0 * x(i - 1) + 4.0 * x(i - 2) - x(i - 3)) / (dt * dt),
                )
            } else {
                (
                    (x(i + 1) - x(i - 1)) / (2.0 * dt),
                    (x(i + 1) - 2.0 * x(i) + x(i - 1)) / (dt * dt),
                )
            };
            v[i * nv + j] = if held.contains(j) { 0.0 } else { vi };
            a[i * nv + j] = if held.contains(j) { 0.0 } else { ai };
        }
    }
    let mut u = vec![0.0; len * nv];
    let mut zmp = vec![[0.0; 2]; len];
    let mut share = vec![0.0; len];
    let mut xi = vec![[0.0; 2]; len];
    let mut min_margin = f64::INFINITY;
    let mut tau = vec![0.0; nv];
    for i in 0..len {
        let (qi, vi, ai) = (
            &q[i * nv..(i + 1) * nv],
            &v[i * nv..(i + 1) * nv],
            &a[i * nv..(i + 1) * nv],
        );
        tau.copy_from_slice(dynamics::rnea(model, &mut d, qi, vi, ai));
        let w = d.root_wrench;
        let p = dynamics::zmp_from_wrench(&w).ok_or_else(|| {
            Error::input(
                "double support",
                format!(
                    "the reference pulls on the ground at t = {:.3} s",
                    i as f64 * dt
                ),
            )
        })?;
        zmp[i] = p;
        min_margin = min_margin.min(polygon.signed_distance(p));
        let (s_nat, cp_t) = split(
            p,
            &trailing_sole,
            &landing_sole,
            [c_t.x, c_t.y],
            [c_l.x, c_l.y],
        );
        // The split's own share (it reaches 0 where the ZMP is on the landing sole), ramped out
        // over the phase's last fifth so that the release needs no jump.
        let tau_i = i as f64 / steps as f64;
        let s = s_nat * (1.0 - smoothstep(((tau_i - 0.8) / 0.2).clamp(0.0, 1.0)));
        share[i] = s;
        // The trailing sole's wrench: share s of the force with its centre of pressure at cp_t,
        // s of the yaw moment about it.
        let ct = V3::new(cp_t[0], cp_t[1], 0.0);
        let f = w.f * s;
        let n_c = w.n - ct.cross(w.f);
        let wt = Force {
            f,
            n: ct.cross(f) + V3::new(0.0, 0.0, s * n_c.z),
        };
        dynamics::forward_kinematics(model, &mut d, qi);
        let neg = Force { f: -wt.f, n: -wt.n };
        dynamics::add_link_wrench_torques(model, &d, weld_link, &neg, &mut tau);
        for j in 0..nv {
            u[i * nv + j] = if held.contains(j) || model.gain[j] == 0.0 {
                0.0
            } else {
                (tau[j] + model.damping_nms[j] * vi[j]) / model.gain[j]
            };
        }
        let (c, cd) = dynamics::center_of_mass_velocity(model, &mut d, qi, vi);
        xi[i] = [c.x + cd.x / om, c.y + cd.y / om];
    }
    Ok(DoubleSupportRef {
        dt,
        len,
        nv,
        q,
        v,
        a,
        u,
        zmp,
        trailing_share: share,
        capture_point: xi,
        weld: (weld_link, weld),
        polygon,
        trailing_sole,
        landing_sole,
        min_zmp_margin_m: min_margin,
    })
}
