//! Centre of mass, its velocity, and the mechanical energy.

use super::kernels::{compose_joint, joint_transform, set_ang, x_inv_motion};
use super::{Data, forward_kinematics};
use crate::model::Model;
use crate::spatial::{Motion, V3, sin_cos_into};

/// Centre of mass at `q` (world, m), into `data.com`; also updates the link poses. A tree without
/// mass (`total_mass_kg` 0: an imported robot with all its mass in the root) has none: NaN.
pub fn center_of_mass(model: &Model, data: &mut Data, q: &[f64]) -> V3 {
    forward_kinematics(model, data, q);
    let mut s = V3::ZERO;
    for i in 0..model.nv() {
        if !model.massless[i] {
            let inr = &model.links[i].inertia;
            s += data.o_m_i[i].point(inr.com_m) * inr.mass_kg;
        }
    }
    data.com = s * (1.0 / model.total_mass_kg);
    data.com
}

/// Centre of mass and its velocity (world, m and m/s), into `data.com` and `data.com_vel`.
pub fn center_of_mass_velocity(model: &Model, data: &mut Data, q: &[f64], qd: &[f64]) -> (V3, V3) {
    let n = model.nv();
    let mut s = V3::ZERO;
    let mut sv = V3::ZERO;
    sin_cos_into(&q[..n], &mut data.sc[..n]);
    for i in 0..n {
        let sc = data.sc[i];
        let (op, vp) = match model.parents[i] {
            Some(p) => (
                compose_joint(model, i, sc, &data.o_m_i[p]),
                x_inv_motion(model, i, sc, &data.v[p]),
            ),
            None => (joint_transform(model, i, sc), Motion::ZERO),
        };
        data.o_m_i[i] = op;
        let mut v = vp;
        set_ang(&mut v, model.axes[i].index(), qd[i]);
        data.v[i] = v;
        if !model.massless[i] {
            let inr = &model.links[i].inertia;
            s += op.point(inr.com_m) * inr.mass_kg;
            // velocity of the CoM point: R (v_lin + w × c)
            sv += op.r.mul_v(v.lin + v.ang.cross(inr.com_m)) * inr.mass_kg;
        }
    }
    let im = 1.0 / model.total_mass_kg;
    data.com = s * im;
    data.com_vel = sv * im;
    (data.com, data.com_vel)
}

/// The centre of mass's velocity (world, m/s) from the link poses and velocities already in
/// `data` (after [`aba`](super::aba) and [`zmp_after_aba`](super::zmp_after_aba), or [`center_of_mass_velocity`]); into
/// `data.com_vel`.
pub fn com_velocity_from_data(model: &Model, data: &mut Data) -> V3 {
    let mut sv = V3::ZERO;
    for i in 0..model.nv() {
        if !model.massless[i] {
            let inr = &model.links[i].inertia;
            let v = &data.v[i];
            sv += data.o_m_i[i].r.mul_v(v.lin + v.ang.cross(inr.com_m)) * inr.mass_kg;
        }
    }
    data.com_vel = sv * (1.0 / model.total_mass_kg);
    data.com_vel
}

/// Total mechanical energy (kinetic incl. armature + gravitational potential), J, at `(q, v)`.
pub fn energy(model: &Model, data: &mut Data, q: &[f64], qd: &[f64]) -> f64 {
    center_of_mass_velocity(model, data, q, qd);
    let mut e = 0.0;
    for i in 0..model.nv() {
        if !model.massless[i] {
            e += model.links[i].inertia.kinetic_energy(&data.v[i]);
        }
        e += 0.5 * model.armature_kgm2[i] * qd[i] * qd[i];
    }
    e - model.total_mass_kg * model.gravity.dot(data.com)
}
