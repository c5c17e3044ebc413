//! Per-joint kernels shared by the algorithms: a joint's transform from its (sin, cos), motion,
//! force and articulated-inertia transforms, one link of the forward pass.

use super::Data;
use crate::model::Model;
use crate::spatial::{Force, Motion, Se3, SymAbi, V3};

#[inline(always)]
pub(super) fn joint_transform(model: &Model, i: usize, sc: (f64, f64)) -> Se3 {
    let (s, c) = sc;
    if model.placement_rot_identity[i] {
        Se3 {
            r: model.axes[i].rot(s, c),
            p: model.offsets[i],
        }
    } else {
        Se3 {
            r: model.axes[i].post_mul(&model.joints[i].placement.r, s, c),
            p: model.offsets[i],
        }
    }
}

/// World pose of link i from its parent's world pose: `o_m_p ∘ li_m_i`, cheap for coordinate axes.
#[inline(always)]
pub(super) fn compose_joint(model: &Model, i: usize, sc: (f64, f64), parent: &Se3) -> Se3 {
    if model.placement_rot_identity[i] {
        let r = model.axes[i].post_mul(&parent.r, sc.0, sc.1);
        let p = if model.placement_zero[i] {
            parent.p
        } else {
            parent.r.mul_v(model.offsets[i]) + parent.p
        };
        Se3 { r, p }
    } else {
        parent.compose(&joint_transform(model, i, sc))
    }
}

/// Motion from the parent's frame into link i's frame (`li_m_i⁻¹`), exploiting coordinate axes,
/// identity placement rotations and zero-length placements.
#[inline(always)]
pub(super) fn x_inv_motion(model: &Model, i: usize, sc: (f64, f64), m: &Motion) -> Motion {
    let lin = if model.placement_zero[i] {
        m.lin
    } else {
        m.lin - model.offsets[i].cross(m.ang)
    };
    if model.placement_rot_identity[i] {
        Motion {
            lin: model.axes[i].rot_tr_mul(sc.0, sc.1, lin),
            ang: model.axes[i].rot_tr_mul(sc.0, sc.1, m.ang),
        }
    } else {
        let r = model.axes[i].post_mul(&model.joints[i].placement.r, sc.0, sc.1);
        Motion {
            lin: r.tr_mul_v(lin),
            ang: r.tr_mul_v(m.ang),
        }
    }
}

/// Force from link i's frame into the parent's frame (`li_m_i`).
#[inline(always)]
pub(super) fn x_force(model: &Model, i: usize, sc: (f64, f64), f: &Force) -> Force {
    let (ff, nn) = if model.placement_rot_identity[i] {
        (
            model.axes[i].rot_mul(sc.0, sc.1, f.f),
            model.axes[i].rot_mul(sc.0, sc.1, f.n),
        )
    } else {
        let r = model.axes[i].post_mul(&model.joints[i].placement.r, sc.0, sc.1);
        (r.mul_v(f.f), r.mul_v(f.n))
    };
    if model.placement_zero[i] {
        Force { f: ff, n: nn }
    } else {
        Force {
            f: ff,
            n: nn + model.offsets[i].cross(ff),
        }
    }
}

#[inline(always)]
pub(super) fn base_acc(model: &Model) -> Motion {
    Motion {
        lin: -model.gravity,
        ang: V3::ZERO,
    }
}

/// One link of the forward recursion: link i's world pose, spatial velocity and acceleration
/// from its parent's (already in `data`) into `data`; `a0` is the base's acceleration (zero, or
/// −g to fold gravity in).
#[inline(always)]
pub(super) fn forward_link(
    model: &Model,
    data: &mut Data,
    i: usize,
    sc: (f64, f64),
    qd: f64,
    qdd: f64,
    a0: &Motion,
) {
    let k = model.axes[i].index();
    let (op, vp, ap) = match model.parents[i] {
        Some(p) => (
            compose_joint(model, i, sc, &data.o_m_i[p]),
            x_inv_motion(model, i, sc, &data.v[p]),
            x_inv_motion(model, i, sc, &data.a[p]),
        ),
        None => (
            joint_transform(model, i, sc),
            Motion::ZERO,
            x_inv_motion(model, i, sc, a0),
        ),
    };
    data.o_m_i[i] = op;
    let mut v = vp;
    set_ang(&mut v, k, qd);
    let mut a = ap + v.cross_axis(model.axes[i], qd);
    set_ang(&mut a, k, qdd);
    data.v[i] = v;
    data.a[i] = a;
}

#[inline(always)]
pub(super) fn set_ang(m: &mut Motion, k: usize, x: f64) {
    match k {
        0 => m.ang.x += x,
        1 => m.ang.y += x,
        _ => m.ang.z += x,
    }
}

#[inline(always)]
pub(super) fn n_axis(f: &Force, k: usize) -> f64 {
    f.n.get(k)
}

/// [`x_inv_motion`] for a joint about coordinate axis `K` (a constant; the same arithmetic).
#[inline(always)]
pub(super) fn x_inv_motion_k<const K: usize>(
    model: &Model,
    i: usize,
    sc: (f64, f64),
    m: &Motion,
) -> Motion {
    let lin = if model.placement_zero[i] {
        m.lin
    } else {
        m.lin - model.offsets[i].cross(m.ang)
    };
    if model.placement_rot_identity[i] {
        Motion {
            lin: lin.rot_tr_axis::<K>(sc),
            ang: m.ang.rot_tr_axis::<K>(sc),
        }
    } else {
        let r = model.axes[i].post_mul(&model.joints[i].placement.r, sc.0, sc.1);
        Motion {
            lin: r.tr_mul_v(lin),
            ang: r.tr_mul_v(m.ang),
        }
    }
}

/// [`x_force`] for a joint about coordinate axis `K` (a constant; the same arithmetic).
#[inline(always)]
pub(super) fn x_force_k<const K: usize>(
    model: &Model,
    i: usize,
    sc: (f64, f64),
    f: &Force,
) -> Force {
    let (ff, nn) = if model.placement_rot_identity[i] {
        (f.f.rot_axis::<K>(sc), f.n.rot_axis::<K>(sc))
    } else {
        let r = model.axes[i].post_mul(&model.joints[i].placement.r, sc.0, sc.1);
        (r.mul_v(f.f), r.mul_v(f.n))
    };
    if model.placement_zero[i] {
        Force { f: ff, n: nn }
    } else {
        Force {
            f: ff,
            n: nn + model.offsets[i].cross(ff),
        }
    }
}

/// Articulated inertia from link i's frame into the parent's frame, for a joint about
/// coordinate axis `K`: the axis rotation blockwise, then the placement's translation.
#[inline(always)]
pub(super) fn x_sym_abi_k<const K: usize>(
    model: &Model,
    i: usize,
    sc: (f64, f64),
    ia: &SymAbi,
) -> SymAbi {
    if model.placement_rot_identity[i] {
        let (s, c) = sc;
        let r = ia.rot_axis::<K>(sc, (2.0 * s * c, c * c - s * s));
        if model.placement_zero[i] {
            r
        } else {
            r.translated(model.offsets[i])
        }
    } else {
        SymAbi::from_abi(&ia.to_abi().transformed(&joint_transform(model, i, sc)))
    }
}
