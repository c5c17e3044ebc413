//! The recursive Newton–Euler algorithm: inverse dynamics and the ground reaction.

use super::Data;
use super::kernels::{base_acc, n_axis, set_ang, x_force, x_inv_motion};
use crate::model::Model;
use crate::spatial::{Force, Motion, sin_cos_into};

/// Recursive Newton–Euler: the joint torques `τ = M(q)a + armature·a + h(q, v)` (into
/// `data.tau`, N·m) and the ground reaction wrench (`data.root_wrench`, world frame about the
/// world origin). Back-EMF damping is not included (the simulation adds it).
pub fn rnea<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> &'a [f64] {
    let n = model.nv();
    let a0 = base_acc(model);
    sin_cos_into(&q[..n], &mut data.sc[..n]);
    for i in 0..n {
        let sc = data.sc[i];
        let k = model.axes[i].index();
        let (vp, ap) = match model.parents[i] {
            Some(p) => (
                x_inv_motion(model, i, sc, &data.v[p]),
                x_inv_motion(model, i, sc, &data.a[p]),
            ),
            None => (Motion::ZERO, x_inv_motion(model, i, sc, &a0)),
        };
        let mut v = vp;
        set_ang(&mut v, k, qd[i]);
        let mut a = ap + v.cross_axis(model.axes[i], qd[i]);
        set_ang(&mut a, k, qdd[i]);
        data.v[i] = v;
        data.a[i] = a;
        data.f[i] = if model.massless[i] {
            Force::ZERO
        } else {
            let inertia = &model.links[i].inertia;
            inertia.mul_motion(&a) + v.cross_force(&inertia.mul_motion(&v))
        };
    }
    let mut root = Force::ZERO;
    for i in (0..n).rev() {
        let f = data.f[i];
        data.tau[i] = n_axis(&f, model.axes[i].index()) + model.armature_kgm2[i] * qdd[i];
        let fp = x_force(model, i, data.sc[i], &f);
        match model.parents[i] {
            Some(p) => data.f[p] += fp,
            None => root += fp,
        }
    }
    data.root_wrench = root;
    &data.tau
}
