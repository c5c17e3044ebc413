//! The articulated-body algorithm: forward dynamics with exactly held joints.
//!
//! Every joint is a revolute about a coordinate axis `K` of its frame, so the per-joint work is
//! specialised to `K` (a constant: `match` once per joint, then [`joint_backward`] and
//! [`joint_forward`] for that axis): the motion subspace `S` is the unit angular column `K`,
//! `U = I S` is a column of the articulated inertia, the rank-1 update touches its 21 distinct
//! entries ([`SymAbi`]), the bias `c = v × S q̇` has zero components `K`, and the articulated
//! inertia turns into the parent's axes by a rotation about `K` (8–12 products per 3×3 block
//! instead of 24).

use super::kernels::{base_acc, set_ang, x_force_k, x_inv_motion_k, x_sym_abi_k};
use super::{Data, JointSet};
use crate::model::Model;
use crate::spatial::{Axis, Force, Motion, SymAbi, sin_cos_into};

/// Which joints are held, and which are held with every ancestor held (the *roots*: at rest
/// with the ground; nothing above needs their articulated inertia).
trait Held {
    fn held(&self, i: usize) -> bool;
    fn root(&self, i: usize) -> bool;
    fn set_root(&mut self, i: usize);
}

/// A tree of at most 64 joints: one bit per joint in two words (kept in registers).
struct Bits {
    held: u64,
    root: u64,
}

impl Held for Bits {
    #[inline(always)]
    fn held(&self, i: usize) -> bool {
        (self.held >> i) & 1 == 1
    }
    #[inline(always)]
    fn root(&self, i: usize) -> bool {
        (self.root >> i) & 1 == 1
    }
    #[inline(always)]
    fn set_root(&mut self, i: usize) {
        self.root |= 1 << i;
    }
}

/// A larger tree: the set, and one flag per joint in `Data` for the roots.
struct Flags<'s> {
    held: JointSet<'s>,
    root: &'s mut [bool],
}

impl Held for Flags<'_> {
    #[inline(always)]
    fn held(&self, i: usize) -> bool {
        self.held.contains(i)
    }
    #[inline(always)]
    fn root(&self, i: usize) -> bool {
        self.root[i]
    }
    #[inline(always)]
    fn set_root(&mut self, i: usize) {
        self.root[i] = true;
    }
}

/// Articulated-body algorithm: joint accelerations (into `data.qdd`, rad/s²) for torques `tau`
/// (N·m), with armature. Joints in `held` are held: their acceleration is zero and their reaction
/// is whatever it takes (exact hybrid dynamics, not a stiff spring); their velocity must be zero.
pub fn aba<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    held: JointSet<'_>,
) -> &'a [f64] {
    let n = model.nv();
    if n <= 64 {
        let mut h = Bits {
            held: held.low_word(),
            root: 0,
        };
        aba_held(model, data, q, qd, tau, &mut h);
    } else {
        // The roots' flags are taken out of `data` for the call (no allocation) and put back.
        let mut root = std::mem::take(&mut data.held_root);
        root[..n].fill(false);
        let mut h = Flags {
            held,
            root: &mut root[..n],
        };
        aba_held(model, data, q, qd, tau, &mut h);
        data.held_root = root;
    }
    &data.qdd
}

/// [`aba`]'s three passes with the held joints `h`.
fn aba_held(model: &Model, data: &mut Data, q: &[f64], qd: &[f64], tau: &[f64], h: &mut impl Held) {
    let n = model.nv();
    sin_cos_into(&q[..n], &mut data.sc[..n]);
    for i in 0..n {
        let sc = data.sc[i];
        if h.held(i) && model.parents[i].is_none_or(|p| h.root(p)) {
            // Held with every ancestor held: at rest relative to the ground (held joints have
            // zero velocity), and nothing above needs its articulated inertia.
            h.set_root(i);
            data.v[i] = Motion::ZERO;
            continue;
        }
        let args = (model, &mut *data, i, sc, qd[i]);
        match model.axes[i] {
            Axis::X => joint_velocity::<0>(args),
            Axis::Y => joint_velocity::<1>(args),
            Axis::Z => joint_velocity::<2>(args),
        }
    }
    for i in (0..n).rev() {
        if h.root(i) {
            continue;
        }
        let args = (model, &mut *data, i, qd[i], tau[i], h.held(i));
        let parent_needs = model.parents[i].filter(|&p| !h.root(p));
        match model.axes[i] {
            Axis::X => joint_backward::<0>(args, parent_needs),
            Axis::Y => joint_backward::<1>(args, parent_needs),
            Axis::Z => joint_backward::<2>(args, parent_needs),
        }
    }
    for i in 0..n {
        let args = (model, &mut *data, i, qd[i], h.held(i), h.root(i));
        match model.axes[i] {
            Axis::X => joint_forward::<0>(args),
            Axis::Y => joint_forward::<1>(args),
            Axis::Z => joint_forward::<2>(args),
        }
    }
}

/// One joint of the first pass, about axis `K`: `v = X v_parent + S q̇`, the link's own
/// articulated inertia and bias force `v ×* I v`.
#[inline(always)]
fn joint_velocity<const K: usize>(
    (model, data, i, sc, qd): (&Model, &mut Data, usize, (f64, f64), f64),
) {
    let mut v = match model.parents[i] {
        Some(p) => x_inv_motion_k::<K>(model, i, sc, &data.v[p]),
        None => Motion::ZERO,
    };
    v.ang = v.ang.with(K, v.ang.get(K) + qd);
    data.v[i] = v;
    data.pa[i] = if model.massless[i] {
        Force::ZERO
    } else {
        let inertia = &model.links[i].inertia;
        v.cross_force(&inertia.mul_motion(&v))
    };
}

/// One joint of the backward pass, about axis `K`: with `c = v × S q̇` and `p = pᴬ + Iᴬ c`,
/// `U = Iᴬ S`, `d = Sᵀ U + armature`, `u = τ − Sᵀ p` (kept for the forward pass); the parent
/// (`parent`, when it needs it) gets `Iᴬ − U Uᵀ/d` and `p + U u/d`. A held joint passes
/// `Iᴬ` and `p` on whole.
#[inline(always)]
fn joint_backward<const K: usize>(
    (model, data, i, qd, tau, is_held): (&Model, &mut Data, usize, f64, f64, bool),
    parent: Option<usize>,
) {
    let v = &data.v[i];
    let c = Motion {
        lin: v.lin.cross_axis::<K>(qd),
        ang: v.ang.cross_axis::<K>(qd),
    };
    // In place: a joint's articulated inertia is not needed once its parent has it. A leaf's is
    // its rigid one; the others' were started by their first child (below), so that no pass
    // copies every link's inertia into the workspace.
    let (before, from_i) = data.ia.split_at_mut(i);
    let ia = &mut from_i[0];
    if model.children[i].is_empty() {
        *ia = data.abi0[i];
    }
    let mut pa = data.pa[i] + ia.mul_motion_perp::<K>(&c);
    if !is_held {
        let (u, dinv) = ia.sub_rank1_axis::<K>(model.armature_kgm2[i]);
        let uu = tau - pa.n.get(K);
        data.ud[i] = (u, dinv, uu);
        if parent.is_some() {
            pa += u * (uu * dinv);
        }
    }
    if let Some(p) = parent {
        let sc = data.sc[i];
        let t = x_sym_abi_k::<K>(model, i, sc, ia);
        let to = &mut before[p];
        // The backward pass meets the parent's children last-first: the last one starts it.
        if model.children[p].last() == Some(&i) {
            if model.massless[p] {
                *to = t;
            } else {
                *to = data.abi0[p];
                to.add_assign(&t);
            }
        } else {
            to.add_assign(&t);
        }
        data.pa[p] += x_force_k::<K>(model, i, sc, &pa);
    }
}

/// One joint of the forward pass, about axis `K`: `a = X a_parent + c + S q̈` with
/// `q̈ = (u − Uᵀ X a_parent) / d` (zero for a held joint).
#[inline(always)]
fn joint_forward<const K: usize>(
    (model, data, i, qd, is_held, at_rest): (&Model, &mut Data, usize, f64, bool, bool),
) {
    let sc = data.sc[i];
    let ap = match model.parents[i] {
        Some(p) => x_inv_motion_k::<K>(model, i, sc, &data.a[p]),
        None => x_inv_motion_k::<K>(model, i, sc, &base_acc(model)),
    };
    let mut a = ap;
    if !at_rest {
        let v = &data.v[i];
        a.lin += v.lin.cross_axis::<K>(qd);
        a.ang += v.ang.cross_axis::<K>(qd);
    }
    if is_held {
        data.qdd[i] = 0.0;
    } else {
        let (u, dinv, uu) = &data.ud[i];
        let qdd = (uu - (u.f.dot(ap.lin) + u.n.dot(ap.ang))) * dinv;
        data.qdd[i] = qdd;
        set_ang(&mut a, K, qdd);
    }
    data.a[i] = a;
}

/// `SymAbi` is the workspace's articulated inertia; the rigid inertias of the links, once.
pub(super) fn link_inertias(model: &Model) -> Vec<SymAbi> {
    model
        .links
        .iter()
        .map(|l| SymAbi::from_abi(&crate::spatial::Abi::from_inertia(&l.inertia)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::{JointMask, crba, rnea};
    use crate::model::{Actuator, Joint, Link, Role};
    use crate::spatial::{Inertia, M3, Se3, V3};

    /// A 70-joint chain with the first 66 joints held (indices past one 64-bit word): the held
    /// accelerations are zero and the free ones solve the reduced system M_ff a_f = τ_f − h_f.
    #[test]
    fn holds_joints_past_index_63() {
        let n = 70;
        let axes = [Axis::Y, Axis::X, Axis::Z];
        let joints = (0..n)
            .map(|i| Joint {
                number: i + 1,
                name: format!("j{i}"),
                parent: i.checked_sub(1),
                axis: axes[i % 3],
                placement: Se3::translation(V3::new(0.0, 0.01, 0.05)),
                limits_rad: (-3.0, 3.0),
                role: Role::Trunk,
                actuator: Actuator::Ideal,
            })
            .collect();
        let links = (0..n)
            .map(|i| Link {
                name: format!("l{i}"),
                inertia: Inertia {
                    mass_kg: 1.0 + 0.01 * i as f64,
                    com_m: V3::new(0.01, 0.0, 0.025),
                    i_com: M3::diag(V3::new(1e-3, 2e-3, 1.5e-3)),
                },
                shape: None,
                sole_m: Vec::new(),
            })
            .collect();
        let m = Model::from_parts(joints, links).unwrap();
        let held: JointMask = (0..66).collect();
        let mut d = Data::new(&m);
        let q: Vec<f64> = (0..n).map(|i| 0.1 * ((i * 7 % 11) as f64 - 5.0)).collect();
        let v: Vec<f64> = (0..n).map(|i| if i < 66 { 0.0 } else { 0.3 }).collect();
        let tau: Vec<f64> = (0..n).map(|i| 0.05 * (i % 5) as f64).collect();
        let a = aba(&m, &mut d, &q, &v, &tau, held.as_set()).to_vec();
        assert!(a[..66].iter().all(|&x| x == 0.0), "{:?}", &a[..66]);
        let h = rnea(&m, &mut d, &q, &v, &vec![0.0; n]).to_vec();
        let mm = crba(&m, &mut d, &q).to_vec();
        for i in 66..n {
            let r: f64 = (0..n).map(|j| mm[i * n + j] * a[j]).sum::<f64>() + h[i] - tau[i];
            assert!(r.abs() < 1e-9, "row {i}: residual {r:e}");
        }
        assert!(a[66..].iter().any(|x| x.abs() > 1e-3), "{:?}", &a[66..]);
    }
}
