//! The articulated-body algorithm: forward dynamics with exactly held joints.

use super::kernels::{base_acc, n_axis, set_ang, x_abi, x_force, x_inv_motion};
use super::{Data, JointSet};
use crate::model::Model;
use crate::spatial::{Force, Motion, sin_cos};

/// Articulated-body algorithm: joint accelerations (into `data.qdd`, rad/s²) for torques `tau`
/// (N·m), with armature. Joints in `held` are held: their acceleration is zero and their reaction
/// is whatever it takes (exact hybrid dynamics, not a stiff spring); their velocity must be zero.
pub fn aba<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    held: JointSet,
) -> &'a [f64] {
    let n = model.nv();
    // Held joints whose ancestors are all held: nothing above them needs their articulated inertia.
    let mut held_root = JointSet::EMPTY;
    for i in 0..n {
        let sc = sin_cos(q[i]);
        data.sc[i] = sc;
        if held.contains(i) && model.parents[i].is_none_or(|p| held_root.contains(p)) {
            // Held with every ancestor held: at rest relative to the ground (held joints have
            // zero velocity), and nothing above needs its articulated inertia.
            held_root.0 |= 1 << i;
            data.v[i] = Motion::ZERO;
            data.c[i] = Motion::ZERO;
            continue;
        }
        let vp = match model.parents[i] {
            Some(p) => x_inv_motion(model, i, sc, &data.v[p]),
            None => Motion::ZERO,
        };
        let mut v = vp;
        set_ang(&mut v, model.axes[i].index(), qd[i]);
        data.v[i] = v;
        data.c[i] = v.cross_axis(model.axes[i], qd[i]);
        data.ia[i] = data.abi0[i];
        data.pa[i] = if model.massless[i] {
            Force::ZERO
        } else {
            let inertia = &model.links[i].inertia;
            v.cross_force(&inertia.mul_motion(&v))
        };
    }
    for i in (0..n).rev() {
        if held_root.contains(i) {
            continue;
        }
        let k = model.axes[i].index();
        let parent_needs = model.parents[i].is_some_and(|p| !held_root.contains(p));
        if held.contains(i) {
            if parent_needs {
                let ia = data.ia[i];
                let pa = data.pa[i] + ia.mul_motion(&data.c[i]);
                let p = model.parents[i].unwrap_or(0);
                let sc = data.sc[i];
                let t = x_abi(model, i, sc, &ia);
                data.ia[p].add_assign(&t);
                data.pa[p] += x_force(model, i, sc, &pa);
            }
            continue;
        }
        let ia = data.ia[i];
        let u = ia.col_axis(model.axes[i]);
        let d = n_axis(&u, k) + model.armature_kgm2[i];
        let dinv = 1.0 / d;
        let uu = tau[i] - n_axis(&data.pa[i], k);
        data.uf[i] = u;
        data.dinv[i] = dinv;
        data.uu[i] = uu;
        if parent_needs {
            let mut ia2 = ia;
            ia2.sub_rank1(&u, dinv);
            let pa = data.pa[i] + ia2.mul_motion(&data.c[i]) + u * (uu * dinv);
            let p = model.parents[i].unwrap_or(0);
            let sc = data.sc[i];
            let t = x_abi(model, i, sc, &ia2);
            data.ia[p].add_assign(&t);
            data.pa[p] += x_force(model, i, sc, &pa);
        }
    }
    let a0 = base_acc(model);
    for i in 0..n {
        let sc = data.sc[i];
        let ap = match model.parents[i] {
            Some(p) => x_inv_motion(model, i, sc, &data.a[p]),
            None => x_inv_motion(model, i, sc, &a0),
        };
        let mut a = ap + data.c[i];
        if held.contains(i) {
            data.qdd[i] = 0.0;
        } else {
            let u = &data.uf[i];
            let qdd = (data.uu[i] - (u.f.dot(a.lin) + u.n.dot(a.ang))) * data.dinv[i];
            data.qdd[i] = qdd;
            set_ang(&mut a, model.axes[i].index(), qdd);
        }
        data.a[i] = a;
    }
    &data.qdd
}
