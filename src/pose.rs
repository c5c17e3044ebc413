//! From the core's state to the renderer's plain draw data: body poses by forward kinematics and
//! the [`SceneInput`] of one recorded sample. Core side: no GPU types.

use crate::dynamics::{self, Data};
use crate::model::{Model, Shape};
use crate::scene::{BodyPose, Frame, JointAxis, SceneInput, Solid};
use crate::sim::Recording;
use crate::spatial::{M3, Se3};

fn m3(r: &M3) -> [[f64; 3]; 3] {
    r.m
}

/// Fills `pose` with the body at configuration `q` (rad): link shapes, joint origins and axes,
/// link frames. Reuses `pose`'s buffers.
pub fn body_pose_into(model: &Model, data: &mut Data, q: &[f64], pose: &mut BodyPose) {
    dynamics::forward_kinematics(model, data, q);
    pose.solids.clear();
    pose.joints_m.clear();
    pose.joint_axes.clear();
    pose.frames.clear();
    for i in 0..model.nv() {
        let o: &Se3 = &data.o_m_i[i];
        match model.links[i].shape {
            Some(Shape::Capsule { a_m, b_m, radius_m }) => pose.solids.push(Solid::Capsule {
                a_m: o.point(a_m).to_array(),
                b_m: o.point(b_m).to_array(),
                radius_m,
            }),
            Some(Shape::Box { center_m, half_m }) => pose.solids.push(Solid::Box {
                center_m: o.point(center_m).to_array(),
                rotation: m3(&o.r),
                half_extents_m: half_m.to_array(),
            }),
            None => {}
        }
        pose.joints_m.push(o.p.to_array());
        pose.joint_axes.push(JointAxis {
            origin_m: o.p.to_array(),
            axis: o.r.col(model.axes[i].index()).to_array(),
        });
        if !model.massless[i] {
            pose.frames.push(Frame {
                origin_m: o.p.to_array(),
                rotation: m3(&o.r),
            });
        }
    }
}

/// The body at `q` as a new pose.
pub fn body_pose(model: &Model, q: &[f64]) -> BodyPose {
    let mut d = Data::new(model);
    let mut p = BodyPose::default();
    body_pose_into(model, &mut d, q, &mut p);
    p
}

/// Fills `input` with sample `i` of a recording: actual and reference bodies, both feet's soles,
/// the support polygon, the ZMP traces up to sample `i`, the zone (half-width `zone_mm`) and the
/// CoM. Styles, palette and grid in `input` are left as they are.
pub fn scene_input_into(
    model: &Model,
    data: &mut Data,
    rec: &Recording,
    i: usize,
    zone_mm: f64,
    input: &mut SceneInput,
) {
    let i = i.min(rec.len().saturating_sub(1));
    body_pose_into(
        model,
        data,
        Recording::row(&rec.q_ref, i),
        &mut input.reference,
    );
    // While the foot tips, the ground joints sit on the pivot edge: pose with that model.
    let m_i = crate::sim::model_for_sample(model, rec, i);
    let mut d_tip = match &m_i {
        std::borrow::Cow::Owned(m) => Some(Data::new(m)),
        std::borrow::Cow::Borrowed(_) => None,
    };
    let (mm, dd): (&Model, &mut Data) = match d_tip.as_mut() {
        Some(d) => (&m_i, d),
        None => (model, &mut *data),
    };
    body_pose_into(mm, dd, Recording::row(&rec.q, i), &mut input.actual);
    // Only soles on (or within 5 mm of) the ground are drawn as footprints; the polygon buffers
    // of the previous call are reused.
    let mut k = 0;
    for &l in model.support_foot.iter().chain(&model.swing_foot) {
        let o = dd.o_m_i[l];
        let sole = &mm.links[l].sole_m;
        if sole
            .iter()
            .map(|p| o.point(*p).z)
            .fold(f64::INFINITY, f64::min)
            >= 0.005
        {
            continue;
        }
        if input.soles.len() <= k {
            input.soles.push(Vec::new());
        }
        let poly = &mut input.soles[k];
        poly.clear();
        poly.extend(sole.iter().map(|p| {
            let w = o.point(*p);
            [w.x, w.y]
        }));
        k += 1;
    }
    input.soles.truncate(k);
    input.support_polygon.clear();
    input
        .support_polygon
        .extend_from_slice(rec.support[i].points());
    input.zmp_ref_trace.clear();
    input.zmp_ref_trace.extend_from_slice(&rec.zmp_ref[..=i]);
    input.zmp_actual_trace.clear();
    input.zmp_actual_trace.extend_from_slice(&rec.zmp[..=i]);
    input.zone_radius_m = zone_mm * 1e-3;
    input.com_m = Some(rec.com[i].to_array());
    let com_ref = dynamics::center_of_mass(model, data, Recording::row(&rec.q_ref, i));
    input.com_ref_m = Some(com_ref.to_array());
}
