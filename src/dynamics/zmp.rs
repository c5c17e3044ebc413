//! The zero-moment point from the ground reaction wrench.

use super::kernels::{base_acc, forward_link};
use super::{Data, forward_kinematics};
use crate::model::Model;
use crate::spatial::{Force, Inertia, V3, sin_cos};

/// The ZMP on the ground from a ground reaction wrench (world frame, about the world origin):
/// `p_x = −n_y/f_z`, `p_y = n_x/f_z` (all inertial terms included). `None` when `f_z ≤ 0`.
#[inline]
pub fn zmp_from_wrench(w: &Force) -> Option<[f64; 2]> {
    if w.f.z > 1e-9 {
        Some([-w.n.y / w.f.z, w.n.x / w.f.z])
    } else {
        None
    }
}

/// The ZMP at `(q, v, a)`: the ground reaction from the momentum rate of every link (the same
/// wrench as [`rnea`](super::rnea)'s root, without the backward pass); into `data.root_wrench`.
pub fn zmp(model: &Model, data: &mut Data, q: &[f64], qd: &[f64], qdd: &[f64]) -> Option<[f64; 2]> {
    let root = root_wrench_range(model, data, q, qd, qdd, 0..model.nv());
    data.root_wrench = root;
    zmp_from_wrench(&root)
}

/// The part of the ground reaction (world, about the origin) due to the links in `range`, by a
/// forward pass over them (poses, velocities, accelerations into `data`). The parents of the
/// first links must either be in the range or have valid `o_m_i`, `v`, `a` in `data`; used by
/// the semi-inverse solver, which computes the prescribed lower body once per time.
pub fn root_wrench_range(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    range: std::ops::Range<usize>,
) -> Force {
    let a0 = base_acc(model);
    let mut root = Force::ZERO;
    for i in range {
        forward_link(model, data, i, sin_cos(q[i]), qd[i], qdd[i], &a0);
        if !model.massless[i] {
            let inertia = &model.links[i].inertia;
            let (v, a) = (&data.v[i], &data.a[i]);
            let f = inertia.mul_motion(a) + v.cross_force(&inertia.mul_motion(v));
            root += data.o_m_i[i].act_force(&f);
        }
    }
    root
}

/// [`root_wrench_range`] over the listed links only, each with the inertia given: a link's own,
/// or a composite of it and the descendants rigidly attached to it over the motion (the
/// semi-inverse solver's upper body when the arms and the upper trunk are still: their joints'
/// q̇ = q̈ = 0, so they move with their parent link as one body). A link's parent must come
/// before it in `links` or have valid `o_m_i`, `v`, `a` in `data`; the unlisted links' entries
/// in `data` are left as they were.
pub fn root_wrench_bodies(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    links: &[(usize, Inertia)],
) -> Force {
    let a0 = base_acc(model);
    let mut root = Force::ZERO;
    for (i, inertia) in links {
        let i = *i;
        forward_link(model, data, i, sin_cos(q[i]), qd[i], qdd[i], &a0);
        if inertia.mass_kg > 0.0 {
            let (v, a) = (&data.v[i], &data.a[i]);
            let f = inertia.mul_motion(a) + v.cross_force(&inertia.mul_motion(v));
            root += data.o_m_i[i].act_force(&f);
        }
    }
    root
}

/// The ground reaction wrench (world, about the origin), the ZMP and the centre of mass right
/// after [`aba`](super::aba) at `q`: from the link velocities and accelerations that ABA left in `data`
/// (cheaper than calling [`zmp`] again). Fills `data.o_m_i`, `data.root_wrench`, `data.com`.
pub fn zmp_after_aba(model: &Model, data: &mut Data, q: &[f64]) -> Option<[f64; 2]> {
    forward_kinematics(model, data, q);
    let mut root = Force::ZERO;
    let mut s = V3::ZERO;
    for i in 0..model.nv() {
        if !model.massless[i] {
            let inertia = &model.links[i].inertia;
            let (v, a) = (&data.v[i], &data.a[i]);
            let f = inertia.mul_motion(a) + v.cross_force(&inertia.mul_motion(v));
            let o = &data.o_m_i[i];
            root += o.act_force(&f);
            s += o.point(inertia.com_m) * inertia.mass_kg;
        }
    }
    data.root_wrench = root;
    data.com = s * (1.0 / model.total_mass_kg);
    zmp_from_wrench(&root)
}
