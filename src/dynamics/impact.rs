//! The rigid, plastic impact of a landing sole (Hurmuzlu–Marghitu; Westervelt et al. 2007 ch. 3;
//! Drake's `CompassGait::CollisionDynamics`; Pinocchio's `impulseDynamics` with r = 0).
//!
//! During the impact the tree is free-floating: three translations of the whole tree (the base)
//! before joint 1, and every joint free, the old support foot included (it is assumed to lift off
//! without an impulse; [`ImpactResult::trailing_min_vz_m_s`] checks that afterwards). With
//! ν = (v_base, q̇) (3 + n) and the constraint rows J (the landing link's spatial velocity at a
//! point, and/or joint rates), the post-impact velocity solves
//!
//! ```text
//! M_e (ν⁺ − ν⁻) = Jᵀ Λ,   J ν⁺ = 0,   M_e = [[m 1, B], [Bᵀ, M]],  B = Σ_i m_i ∂v_ci/∂q̇
//! ```
//!
//! (M from [`crba`], armature included; B is the linear momentum per unit joint rate, the force
//! part of each joint's composite inertia times its axis). Not in the per-sample path: it
//! allocates (one impact per step).

use super::{Data, crba};
use crate::error::{Error, Result};
use crate::model::Model;
use crate::spatial::V3;
use nalgebra::{DMatrix, DVector};

/// One set of constraint rows of an impact.
#[derive(Clone, Debug, PartialEq)]
pub enum Constraint {
    /// The link is stopped: its spatial velocity at `point_m` (world) is zero (6 rows: linear,
    /// then angular, world axes). The impulse rows are the force (N·s) and the moment about the
    /// point (N·m·s) that the ground gives.
    Link {
        /// Link index.
        link: usize,
        /// A point of the link (world), m.
        point_m: V3,
    },
    /// Only the point stops (3 rows, world axes): a point contact.
    Point {
        /// Link index.
        link: usize,
        /// The contact point (world), m.
        point_m: V3,
    },
    /// These joints' rates are zero after the impact (one row each: the joint is locked).
    Joints(Vec<usize>),
    /// The base translation stops (3 rows): the old support foot stays on the ground.
    Base,
}

impl Constraint {
    fn rows(&self) -> usize {
        match self {
            Constraint::Link { .. } => 6,
            Constraint::Point { .. } | Constraint::Base => 3,
            Constraint::Joints(j) => j.len(),
        }
    }
}

/// The result of an impact.
#[derive(Clone, Debug)]
pub struct ImpactResult {
    /// Post-impact base translational velocity (world), m/s.
    pub base_vel_m_s: V3,
    /// Post-impact joint rates, rad/s.
    pub v: Vec<f64>,
    /// The impulse per constraint row, in the order of the constraints (N·s, N·m·s, or the
    /// joint's impulsive torque).
    pub impulse: Vec<f64>,
    /// Kinetic energy after − before (≤ 0), J.
    pub delta_ke_j: f64,
}

/// The floating-base mass matrix M_e ((3 + n)², armature included) at `q`; `data`'s poses, the
/// joints' world axes and their composite inertias are left current.
pub fn floating_mass_matrix(model: &Model, data: &mut Data, q: &[f64]) -> DMatrix<f64> {
    let n = model.nv();
    crba(model, data, q);
    let mut me = DMatrix::zeros(n + 3, n + 3);
    let m = model.total_mass_kg;
    for k in 0..3 {
        me[(k, k)] = m;
    }
    for j in 0..n {
        let (mj, h, _) = data.crb[j];
        let s = data.sw[j];
        let p = s.lin * mj - h.cross(s.ang);
        for (k, pk) in p.to_array().into_iter().enumerate() {
            me[(k, 3 + j)] = pk;
            me[(3 + j, k)] = pk;
        }
        for i in 0..n {
            me[(3 + j, 3 + i)] = data.mass_matrix[j * n + i];
        }
    }
    me
}

/// Adds the rows of the velocity of `point` (world) on `link`: linear (3) and, when `ang`,
/// angular (3), from the world axes left by [`crba`] in `data`.
fn point_rows(
    model: &Model,
    data: &Data,
    link: usize,
    point: V3,
    ang: bool,
    out: &mut DMatrix<f64>,
    r0: usize,
) {
    for k in 0..3 {
        out[(r0 + k, k)] = 1.0;
    }
    for j in chain(model, link) {
        let s = data.sw[j];
        let lin = s.lin + s.ang.cross(point);
        for (k, x) in lin.to_array().into_iter().enumerate() {
            out[(r0 + k, 3 + j)] = x;
        }
        if ang {
            for (k, x) in s.ang.to_array().into_iter().enumerate() {
                out[(r0 + 3 + k, 3 + j)] = x;
            }
        }
    }
}

/// `link` and its ancestors: the joints that move it.
fn chain(model: &Model, link: usize) -> impl Iterator<Item = usize> + '_ {
    std::iter::once(link).chain(model.ancestors(link).iter().map(|&a| a as usize))
}

/// The constraint Jacobian ((rows) × (3 + n)) of `cs` at the poses left in `data` by [`crba`].
pub fn constraint_jacobian(model: &Model, data: &Data, cs: &[Constraint]) -> DMatrix<f64> {
    let rows: usize = cs.iter().map(Constraint::rows).sum();
    let mut jac = DMatrix::zeros(rows, model.nv() + 3);
    let mut r = 0;
    for c in cs {
        match c {
            Constraint::Link { link, point_m } => {
                point_rows(model, data, *link, *point_m, true, &mut jac, r)
            }
            Constraint::Point { link, point_m } => {
                point_rows(model, data, *link, *point_m, false, &mut jac, r)
            }
            Constraint::Joints(js) => {
                for (k, &j) in js.iter().enumerate() {
                    jac[(r + k, 3 + j)] = 1.0;
                }
            }
            Constraint::Base => {
                for k in 0..3 {
                    jac[(r + k, k)] = 1.0;
                }
            }
        }
        r += c.rows();
    }
    jac
}

/// The impact map: post-impact (base velocity, joint rates) and the impulses, from the
/// pre-impact joint rates `v` (the base at rest before: the old support foot was held) at `q`.
pub fn impact(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    cs: &[Constraint],
) -> Result<ImpactResult> {
    impact_from(model, data, q, V3::ZERO, v, cs)
}

/// [`impact`] from a moving base (`base_vel_m_s`, world).
pub fn impact_from(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    base_vel_m_s: V3,
    v: &[f64],
    cs: &[Constraint],
) -> Result<ImpactResult> {
    let n = model.nv();
    let me = floating_mass_matrix(model, data, q);
    let jac = constraint_jacobian(model, data, cs);
    let mut nu = DVector::zeros(n + 3);
    for k in 0..3 {
        nu[k] = base_vel_m_s.get(k);
    }
    for j in 0..n {
        nu[3 + j] = v[j];
    }
    let bad = |what: &str| Error::input("impact", what.to_string());
    let chol = me
        .clone()
        .cholesky()
        .ok_or_else(|| bad("the floating-base mass matrix is not positive definite"))?;
    let minv_jt = chol.solve(&jac.transpose());
    let a = &jac * &minv_jt;
    let rhs = -(&jac * &nu);
    // A = J M⁻¹ Jᵀ is symmetric positive definite for independent rows: Cholesky. Dependent
    // rows (a joint locked twice) fall back to the pseudo-inverse. (nalgebra 0.35's SVD alone
    // was wrong by up to 1e-2 on ~5 % of random well-conditioned 9×9 cases, found against
    // Pinocchio's impulseDynamics: dimforge/nalgebra#1172.)
    let lam = match a.clone().cholesky() {
        Some(c) => c.solve(&rhs),
        None => a
            .svd(true, true)
            .solve(&rhs, 1e-12)
            .map_err(|_| bad("the impact's constraint system cannot be solved"))?,
    };
    let nu1 = &nu + &minv_jt * &lam;
    if nu1.iter().any(|x| !x.is_finite()) {
        return Err(bad("the post-impact velocity is not finite"));
    }
    let ke = |x: &DVector<f64>| 0.5 * x.dot(&(&me * x));
    Ok(ImpactResult {
        base_vel_m_s: V3::new(nu1[0], nu1[1], nu1[2]),
        v: nu1.iter().skip(3).copied().collect(),
        impulse: lam.iter().copied().collect(),
        delta_ke_j: ke(&nu1) - ke(&nu),
    })
}

/// The world velocity of `point_m` on `link` for base velocity `base` and joint rates `v`, from
/// the axes left in `data` by [`crba`] (or [`impact`]).
pub fn point_velocity(
    model: &Model,
    data: &Data,
    link: usize,
    point_m: V3,
    base: V3,
    v: &[f64],
) -> V3 {
    let mut out = base;
    for j in chain(model, link) {
        let s = data.sw[j];
        out += (s.lin + s.ang.cross(point_m)) * v[j];
    }
    out
}

/// Linear momentum (N·s) and angular momentum about `about_m` (N·m·s) of the links, world, for
/// base velocity `base` and joint rates `v` at `q`, computed from the links' own velocities (an
/// independent route from M_e; without the rotors' own spin, which the armature model leaves out).
pub fn momentum(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    base: V3,
    v: &[f64],
    about_m: V3,
) -> (V3, V3) {
    super::center_of_mass_velocity(model, data, q, v);
    let (mut p, mut l) = (V3::ZERO, V3::ZERO);
    for i in 0..model.nv() {
        if model.massless[i] {
            continue;
        }
        let inr = &model.links[i].inertia;
        let o = &data.o_m_i[i];
        let vl = &data.v[i];
        let w = o.r.mul_v(vl.ang);
        let c = o.point(inr.com_m);
        let vc = o.r.mul_v(vl.lin + vl.ang.cross(inr.com_m)) + base;
        let ic = o.r.mul(&inr.i_com).mul(&o.r.transpose());
        p += vc * inr.mass_kg;
        l += ic.mul_v(w) + (c - about_m).cross(vc * inr.mass_kg);
    }
    (p, l)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::paper_humanoid;

    fn state(n: usize, seed: u64) -> (Vec<f64>, Vec<f64>) {
        let mut r = crate::sensing::SplitMix64::new(seed);
        let mut u = || r.next_f64() * 2.0 - 1.0;
        let q: Vec<f64> = (0..n).map(|_| 0.3 * u()).collect();
        let mut v: Vec<f64> = (0..n).map(|_| u()).collect();
        for x in v.iter_mut().take(6) {
            *x = 0.0;
        }
        (q, v)
    }

    /// A point impact conserves the angular momentum about the contact point (no armature: the
    /// ideal-torque body), and the point stops.
    #[test]
    fn point_impact_conserves_angular_momentum_about_the_point() {
        let m = paper_humanoid();
        let mut d = Data::new(&m);
        for seed in 0..5 {
            let (q, v) = state(m.nv(), seed);
            crate::dynamics::forward_kinematics(&m, &mut d, &q);
            let foot = m.swing_foot[0];
            let p = d.o_m_i[foot].point(V3::new(-0.05, 0.0, 0.0));
            let cs = [Constraint::Point {
                link: foot,
                point_m: p,
            }];
            let r = impact(&m, &mut d, &q, &v, &cs).unwrap();
            let (p0, l0) = momentum(&m, &mut d, &q, V3::ZERO, &v, p);
            let (p1, l1) = momentum(&m, &mut d, &q, r.base_vel_m_s, &r.v, p);
            let scale = l0.norm().max(1.0);
            assert!((l1 - l0).norm() / scale < 1e-9, "ΔL = {:?}", l1 - l0);
            let f = V3::new(r.impulse[0], r.impulse[1], r.impulse[2]);
            assert!(((p1 - p0) - f).norm() < 1e-9 * p0.norm().max(1.0));
            crate::dynamics::crba(&m, &mut d, &q);
            assert!(point_velocity(&m, &d, foot, p, r.base_vel_m_s, &r.v).norm() < 1e-10);
            assert!(r.delta_ke_j <= 1e-9);
        }
    }

    /// A flat-sole impact: the momentum changes by exactly the impulse (force, and moment about
    /// the sole point), and the link's whole spatial velocity stops.
    #[test]
    fn link_impact_momentum_balance() {
        let m = paper_humanoid();
        let mut d = Data::new(&m);
        // 200 random states: an SVD solve failed on ~5 % of them (see impact_from).
        for seed in 0..200 {
            let (q, v) = state(m.nv(), 1000 + seed);
            crate::dynamics::forward_kinematics(&m, &mut d, &q);
            let foot = m.swing_foot[0];
            let p = d.o_m_i[foot].point(V3::new(0.05, 0.0, 0.0));
            let cs = [Constraint::Link {
                link: foot,
                point_m: p,
            }];
            let r = impact(&m, &mut d, &q, &v, &cs).unwrap();
            let (p0, l0) = momentum(&m, &mut d, &q, V3::ZERO, &v, p);
            let (p1, l1) = momentum(&m, &mut d, &q, r.base_vel_m_s, &r.v, p);
            let imp = &r.impulse;
            let tol = 1e-9 * p0.norm().max(l0.norm()).max(1.0);
            assert!(
                ((p1 - p0) - V3::new(imp[0], imp[1], imp[2])).norm() < tol,
                "seed {seed}"
            );
            assert!(
                ((l1 - l0) - V3::new(imp[3], imp[4], imp[5])).norm() < tol,
                "seed {seed}"
            );
            crate::dynamics::crba(&m, &mut d, &q);
            let q2 = p + V3::new(0.0, 0.1, 0.0);
            let vq = point_velocity(&m, &d, foot, q2, r.base_vel_m_s, &r.v).norm();
            assert!(vq < 1e-10, "seed {seed}: {vq}");
        }
    }
}
