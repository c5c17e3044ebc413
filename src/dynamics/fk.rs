//! Forward kinematics: link poses (and velocities, accelerations) from the joint state.

use super::Data;
use super::kernels::{compose_joint, forward_link, joint_transform};
use crate::model::{Model, Shape};
use crate::spatial::{Motion, sin_cos_into};

/// Link poses in the world (`o_m_i`) at configuration `q` (rad).
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64]) {
    let n = model.nv();
    sin_cos_into(&q[..n], &mut data.sc[..n]);
    for i in 0..n {
        let sc = data.sc[i];
        data.o_m_i[i] = match model.parents[i] {
            Some(p) => compose_joint(model, i, sc, &data.o_m_i[p]),
            None => joint_transform(model, i, sc),
        };
    }
}

/// Link poses, spatial velocities and accelerations (gravity excluded: `a` is the true
/// acceleration) at `(q, v, a)`.
pub fn forward_kinematics_va(model: &Model, data: &mut Data, q: &[f64], qd: &[f64], qdd: &[f64]) {
    let n = model.nv();
    sin_cos_into(&q[..n], &mut data.sc[..n]);
    for i in 0..n {
        let sc = data.sc[i];
        data.li_m_i[i] = joint_transform(model, i, sc);
        forward_link(model, data, i, sc, qd[i], qdd[i], &Motion::ZERO);
    }
}

/// Standing height at q = 0: the highest point of any link's shape, m.
pub fn standing_height_m(model: &Model) -> f64 {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, &vec![0.0; model.nv()]);
    let mut top = 0.0f64;
    for (i, l) in model.links.iter().enumerate() {
        let x = &data.o_m_i[i];
        match l.shape {
            Some(Shape::Capsule { a_m, b_m, radius_m }) => {
                top = top
                    .max(x.point(a_m).z + radius_m)
                    .max(x.point(b_m).z + radius_m)
            }
            Some(Shape::Box { center_m, half_m }) => top = top.max(x.point(center_m).z + half_m.z),
            None => {}
        }
    }
    top
}
