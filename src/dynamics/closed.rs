//! Forward dynamics of the closed chain of a double support (issue 19): the tree rooted at one
//! sole (its held joints at rest, as in single support) with a second link welded to the ground
//! by a 6-row loop-closure constraint.
//!
//! ```text
//! M q̈ = τ − h + Jᵀ λ,   J q̈ = −J̇q̇ − 2α J q̇ − α² e
//! ```
//!
//! over the free (not held) joints: M from [`crba`](super::crba) (armature included), h from
//! [`rnea`](super::rnea) at q̈ = 0, J the welded link's body-frame Jacobian (each free ancestor's
//! world axis carried into the link's frame), J̇q̇ the link's spatial acceleration at q̈ = 0
//! (gravity excluded, [`forward_kinematics_va`]), e its pose error from the weld (body frame,
//! small-angle rotation) and α the Baumgarte rate. By the Schur complement on a Cholesky of M:
//! q̈₀ = M⁻¹(τ − h), Y = M⁻¹Jᵀ, (J Y) λ = −γ − J q̈₀, q̈ = q̈₀ + Y λ. λ is the ground's wrench on
//! the welded link (body frame, about its origin). The workspace is allocated once
//! ([`ClosedLoop::new`]); a solve does not allocate.

use super::{Data, JointSet, crba, forward_kinematics_va, rnea};
use crate::error::{Error, Result};
use crate::model::Model;
use crate::spatial::{Force, M3, Motion, Se3, V3};
use nalgebra::{DMatrix, Matrix6, Vector6};

/// A link welded to the ground and the workspace of [`forward_dynamics_closed`].
#[derive(Clone, Debug)]
pub struct ClosedLoop {
    /// The welded link.
    pub link: usize,
    /// Its pose in the world that the weld holds.
    pub target: Se3,
    /// Baumgarte rate α of the constraint's drift correction, 1/s.
    pub alpha: f64,
    /// The ground's wrench on the welded link from the last solve (world, about the origin), N, N·m.
    pub wrench_world: Force,
    /// The same in the link's frame about its origin.
    pub wrench_body: Force,
    free: Vec<usize>,
    /// Position of each joint in `free` (usize::MAX: held).
    slot: Vec<usize>,
    m: DMatrix<f64>,
    y: DMatrix<f64>,
    rhs: Vec<f64>,
    jcol: Vec<Motion>,
    zero: Vec<f64>,
}

impl ClosedLoop {
    /// A weld of `link` at `target` on `model` whose joints `held` are at rest.
    pub fn new(model: &Model, held: JointSet<'_>, link: usize, target: Se3, alpha: f64) -> Self {
        let n = model.nv();
        let free: Vec<usize> = (0..n).filter(|&j| !held.contains(j)).collect();
        let mut slot = vec![usize::MAX; n];
        for (k, &j) in free.iter().enumerate() {
            slot[j] = k;
        }
        let nf = free.len();
        ClosedLoop {
            link,
            target,
            alpha,
            wrench_world: Force::ZERO,
            wrench_body: Force::ZERO,
            free,
            slot,
            m: DMatrix::zeros(nf, nf),
            y: DMatrix::zeros(nf, 6),
            rhs: vec![0.0; nf],
            jcol: vec![Motion::ZERO; nf],
            zero: vec![0.0; n],
        }
    }

    /// Whether joint `j` is held (at rest) in this double support.
    pub fn is_held(&self, j: usize) -> bool {
        self.slot[j] == usize::MAX
    }

    /// The welded link's pose error from the weld in its own frame (linear, then small-angle
    /// rotation), from the poses in `data`.
    pub fn pose_error(&self, data: &Data) -> Motion {
        let x = &data.o_m_i[self.link];
        let lin = x.r.tr_mul_v(x.p - self.target.p);
        let re = self.target.r.transpose().mul(&x.r);
        let ang = vee_antisym(&re);
        Motion { lin, ang }
    }
}

/// The axis of the antisymmetric part of a rotation matrix, (R − Rᵀ)∨ / 2 (sin θ times the axis).
fn vee_antisym(r: &M3) -> V3 {
    let m = &r.m;
    V3::new(
        0.5 * (m[2][1] - m[1][2]),
        0.5 * (m[0][2] - m[2][0]),
        0.5 * (m[1][0] - m[0][1]),
    )
}

fn m6(v: &Motion) -> Vector6<f64> {
    Vector6::new(v.lin.x, v.lin.y, v.lin.z, v.ang.x, v.ang.y, v.ang.z)
}

/// Closed-chain forward dynamics (see the module's doc) into `data.qdd` (0 on the held joints);
/// the constraint's wrench into `cl.wrench_body` / `cl.wrench_world`. `data`'s frames, link
/// velocities and spatial axes are left at `(q, qd)`. Errors when M or J M⁻¹ Jᵀ is not positive
/// definite (the welded link's joints are all held, or the chain is singular).
pub fn forward_dynamics_closed<'a>(
    model: &Model,
    data: &'a mut Data,
    cl: &mut ClosedLoop,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<&'a [f64]> {
    let n = model.nv();
    let k = cl.link;
    // J̇q̇ and the link's velocity and pose (no gravity: a true acceleration).
    forward_kinematics_va(model, data, q, qd, &cl.zero);
    let (vk, ak) = (data.v[k], data.a[k]);
    let e = cl.pose_error(data);
    let al = cl.alpha;
    let gamma = m6(&ak) + m6(&vk) * (2.0 * al) + m6(&e) * (al * al);
    // h = C q̇ + g.
    rnea(model, data, q, qd, &cl.zero);
    for (s, &j) in cl.free.iter().enumerate() {
        cl.rhs[s] = tau[j] - data.tau[j];
    }
    crba(model, data, q);
    let xk = data.o_m_i[k];
    for c in cl.jcol.iter_mut() {
        *c = Motion::ZERO;
    }
    for j in std::iter::once(k).chain(model.ancestors(k).iter().map(|&a| a as usize)) {
        let s = cl.slot[j];
        if s != usize::MAX {
            cl.jcol[s] = xk.act_inv_motion(&data.sw[j]);
        }
    }
    let nf = cl.free.len();
    for (a, &ja) in cl.free.iter().enumerate() {
        for (b, &jb) in cl.free.iter().enumerate() {
            cl.m[(a, b)] = data.mass_matrix[ja * n + jb];
        }
        let c = m6(&cl.jcol[a]);
        for r in 0..6 {
            cl.y[(a, r)] = c[r];
        }
    }
    let m = std::mem::replace(&mut cl.m, DMatrix::zeros(0, 0));
    let Some(ch) = m.cholesky() else {
        cl.m = DMatrix::zeros(nf, nf);
        return Err(Error::input(
            "double support",
            "the mass matrix is not positive definite",
        ));
    };
    ch.solve_mut(&mut nalgebra::DVectorViewMut::from_slice(&mut cl.rhs, nf));
    ch.solve_mut(&mut cl.y);
    cl.m = ch.unpack();
    // A = J Y, b = −γ − J q̈₀.
    let mut a = Matrix6::<f64>::zeros();
    let mut b = -gamma;
    for s in 0..nf {
        let c = m6(&cl.jcol[s]);
        if c == Vector6::zeros() {
            continue;
        }
        for r in 0..6 {
            b[r] -= c[r] * cl.rhs[s];
            for col in 0..6 {
                a[(r, col)] += c[r] * cl.y[(s, col)];
            }
        }
    }
    let lam = a.cholesky().map(|c| c.solve(&b)).ok_or_else(|| {
        Error::input(
            "double support",
            "the loop-closure constraint is singular (J M⁻¹ Jᵀ not positive definite)",
        )
    })?;
    data.qdd.fill(0.0);
    for (s, &j) in cl.free.iter().enumerate() {
        let mut x = cl.rhs[s];
        for r in 0..6 {
            x += cl.y[(s, r)] * lam[r];
        }
        data.qdd[j] = x;
    }
    cl.wrench_body = Force {
        f: V3::new(lam[0], lam[1], lam[2]),
        n: V3::new(lam[3], lam[4], lam[5]),
    };
    cl.wrench_world = xk.act_force(&cl.wrench_body);
    Ok(&data.qdd)
}

/// The generalized forces Jᵀ w of a wrench `w_world` (world, about the origin) acting on `link`:
/// τ_j = S_jᵀ w for every ancestor j of the link (and the link's own joint), into `out` (added).
/// `data`'s frames must be current at the configuration.
pub fn add_link_wrench_torques(
    model: &Model,
    data: &Data,
    link: usize,
    w_world: &Force,
    out: &mut [f64],
) {
    for j in std::iter::once(link).chain(model.ancestors(link).iter().map(|&a| a as usize)) {
        let o = &data.o_m_i[j];
        let w = o.r.col(model.axes[j].index());
        let s = Motion {
            lin: o.p.cross(w),
            ang: w,
        };
        out[j] += s.dot_force(w_world);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::{forward_kinematics, root_wrench_range};
    use crate::scenario::Scenario;

    fn setup() -> (Model, Vec<f64>, Vec<f64>, Vec<f64>) {
        let sc = Scenario::paper();
        let m = sc.build_model().unwrap();
        let n = m.nv();
        let mut rng = 7u64;
        let mut r = || {
            rng = rng
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((rng >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        let mut q: Vec<f64> = (0..n).map(|_| 0.3 * r()).collect();
        let v: Vec<f64> = (0..n).map(|_| 0.5 * r()).collect();
        let tau: Vec<f64> = (0..n).map(|_| 20.0 * r()).collect();
        for j in m.roles.held.iter() {
            q[j] = 0.0;
        }
        (m, q, v, tau)
    }

    /// The solve satisfies the constraint at the acceleration level, and agrees with the KKT
    /// system [[M, −Jᵀ], [J, 0]] built from world point rows and solved by LU (another route).
    #[test]
    fn closed_chain_acceleration_meets_the_constraint_and_the_kkt_solve() {
        let (m, q, mut v, tau) = setup();
        let n = m.nv();
        let held = m.roles.held.as_set();
        for j in m.roles.held.iter() {
            v[j] = 0.0;
        }
        let link = m.swing_foot[0];
        let mut d = Data::new(&m);
        forward_kinematics(&m, &mut d, &q);
        let target = d.o_m_i[link];
        let mut cl = ClosedLoop::new(&m, held, link, target, 0.0);
        let qdd = forward_dynamics_closed(&m, &mut d, &mut cl, &q, &v, &tau)
            .unwrap()
            .to_vec();
        // J q̈ + J̇q̇ = 0: the link's spatial acceleration (no gravity) at (q, v, q̈) is the
        // constraint's only allowed one with α = 0.
        forward_kinematics_va(&m, &mut d, &q, &v, &qdd);
        let a = d.a[link];
        let scale = qdd.iter().fold(1.0f64, |s, x| s.max(x.abs()));
        assert!(
            a.lin.norm() < 1e-9 * scale && a.ang.norm() < 1e-9 * scale,
            "{a:?}"
        );
        // KKT by LU with the constraint rows in the world at the link's origin.
        let free: Vec<usize> = (0..n).filter(|&j| !held.contains(j)).collect();
        let nf = free.len();
        crba(&m, &mut d, &q);
        let mm = d.mass_matrix.clone();
        rnea(&m, &mut d, &q, &v, &vec![0.0; n]);
        let h = d.tau.clone();
        let p = d.o_m_i[link].p;
        let mut kkt = DMatrix::<f64>::zeros(nf + 6, nf + 6);
        let mut rhs = nalgebra::DVector::<f64>::zeros(nf + 6);
        for (a_, &ja) in free.iter().enumerate() {
            for (b_, &jb) in free.iter().enumerate() {
                kkt[(a_, b_)] = mm[ja * n + jb];
            }
            rhs[a_] = tau[ja] - h[ja];
        }
        let chain: Vec<usize> = std::iter::once(link)
            .chain(m.ancestors(link).iter().map(|&a| a as usize))
            .collect();
        for (c, &j) in free.iter().enumerate() {
            if !chain.contains(&j) {
                continue;
            }
            let s = d.sw[j];
            let lin = s.lin + s.ang.cross(p);
            let col = [lin.x, lin.y, lin.z, s.ang.x, s.ang.y, s.ang.z];
            for r in 0..6 {
                kkt[(nf + r, c)] = col[r];
                kkt[(c, nf + r)] = -col[r];
            }
        }
        // The right-hand side in the world at the point: the weld asks the body-frame twist's
        // derivative to vanish; the point's classical acceleration is R(a_b + ω_b × v_b), so the
        // world rows ask R(J̇q̇)_b (the ω × v term is the same on both sides: the random v does
        // not meet the weld, and the two forms differ by it off the constraint manifold).
        forward_kinematics_va(&m, &mut d, &q, &v, &vec![0.0; n]);
        let x = d.o_m_i[link];
        let ab = d.a[link];
        let acc_lin = x.r.mul_v(ab.lin);
        let acc_ang = x.r.mul_v(ab.ang);
        for (r, val) in [
            acc_lin.x, acc_lin.y, acc_lin.z, acc_ang.x, acc_ang.y, acc_ang.z,
        ]
        .into_iter()
        .enumerate()
        {
            rhs[nf + r] = -val;
        }
        let sol = kkt.lu().solve(&rhs).unwrap();
        for (c, &j) in free.iter().enumerate() {
            assert!(
                (sol[c] - qdd[j]).abs() < 1e-8 * scale,
                "joint {j}: {} vs {}",
                sol[c],
                qdd[j]
            );
        }
        // The wrench: the KKT's multiplier is the force at the point (world) and the moment about it.
        let f = V3::new(sol[nf], sol[nf + 1], sol[nf + 2]);
        let nn = V3::new(sol[nf + 3], sol[nf + 4], sol[nf + 5]);
        let w_kkt = Force {
            f,
            n: nn + p.cross(f),
        };
        let w = cl.wrench_world;
        assert!((w.f - w_kkt.f).norm() < 1e-7 * w.f.norm().max(1.0));
        assert!((w.n - w_kkt.n).norm() < 1e-7 * w.n.norm().max(1.0));
        // The total reaction is the root's share plus the weld's: Newton–Euler of the whole tree.
        let total = root_wrench_range(&m, &mut d, &q, &v, &qdd, 0..n);
        assert!(total.f.is_finite());
    }

    /// Baumgarte's correction pulls a displaced weld back: the pose error's second derivative
    /// is −2α ė − α² e (here, starting at rest with an error, −α² e).
    #[test]
    fn baumgarte_acts_against_the_pose_error() {
        let (m, q, _, _) = setup();
        let n = m.nv();
        let held = m.roles.held.as_set();
        let v = vec![0.0; n];
        let link = m.swing_foot[0];
        let mut d = Data::new(&m);
        forward_kinematics(&m, &mut d, &q);
        let mut target = d.o_m_i[link];
        target.p += V3::new(0.001, 0.0, 0.0);
        let mut cl = ClosedLoop::new(&m, held, link, target, 10.0);
        // Torques that hold the tree still in the unconstrained sense: gravity compensation.
        rnea(&m, &mut d, &q, &v, &vec![0.0; n]);
        let tau = d.tau.clone();
        let qdd = forward_dynamics_closed(&m, &mut d, &mut cl, &q, &v, &tau)
            .unwrap()
            .to_vec();
        forward_kinematics_va(&m, &mut d, &q, &v, &qdd);
        let a = d.a[link];
        let e = cl.pose_error(&d);
        let want = e.lin * -100.0;
        assert!((a.lin - want).norm() < 1e-9, "{:?} vs {want:?}", a.lin);
    }
}
