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

/// Height of the swing foot's lowest sole point (foot and toes) above the ground at `q`,
/// metres: about 0 at heel strike, the start of double support.
pub fn swing_sole_height_m(model: &Model, data: &mut Data, q: &[f64]) -> f64 {
    dynamics::forward_kinematics(model, data, q);
    dynamics::lowest_sole_z_m(model, data, &model.swing_foot)
}

/// [`swing_sole_height_m`] of the actual motion at sample `i` of `rec`, posed with the pivoted
/// model while a foot tips; NaN when the sample's angles are not finite.
pub fn recorded_swing_sole_height_m(
    model: &Model,
    data: &mut Data,
    rec: &Recording,
    i: usize,
) -> f64 {
    let q = Recording::row(&rec.q, i);
    if !q.iter().all(|v| v.is_finite()) {
        return f64::NAN;
    }
    with_sample_model(model, data, rec, i, |m, d| swing_sole_height_m(m, d, q))
}

/// The first sample of the configurations `q` (rows of 54, as in [`Recording::q`]) at which
/// the swing foot reaches the ground (lowest sole point at z ≤ 0: touch-down, the start of
/// double support, as the simulation detects it), from
/// [`touchdown_search_start`](crate::sim::touchdown_search_start) on so the toe-off does not
/// count. For a reference motion (the plain model) of `samples + 1` rows.
pub fn touchdown_sample(model: &Model, data: &mut Data, q: &[f64]) -> Option<usize> {
    let n = q.len() / crate::model::NJ;
    (crate::sim::touchdown_search_start(n.saturating_sub(1))..n).find(|&i| {
        let q = Recording::row(q, i);
        q.iter().all(|v| v.is_finite()) && swing_sole_height_m(model, data, q) <= 0.0
    })
}

/// Runs `f` with the model that poses sample `i` of `rec` and a workspace for it: `model`
/// itself, or while a foot tips, a copy whose ground joints sit on the pivot edge.
fn with_sample_model<R>(
    model: &Model,
    data: &mut Data,
    rec: &Recording,
    i: usize,
    f: impl FnOnce(&Model, &mut Data) -> R,
) -> R {
    let m_i = crate::sim::model_for_sample(model, rec, i);
    match &m_i {
        std::borrow::Cow::Owned(m) => f(m, &mut Data::new(m)),
        std::borrow::Cow::Borrowed(_) => f(model, data),
    }
}

/// Fills `input` with the previous run `prev` (the workbench's A/B ghost) at sample `i`
/// (clamped to its length): its actual body into [`SceneInput::previous`] and its ZMP trace up
/// to that sample. `model` is the model the previous run was simulated with; the style is left
/// as it is.
pub fn previous_into(
    model: &Model,
    data: &mut Data,
    prev: &Recording,
    i: usize,
    input: &mut SceneInput,
) {
    input.zmp_previous_trace.clear();
    if prev.is_empty() {
        input.previous.solids.clear();
        return;
    }
    let i = i.min(prev.len() - 1);
    let pose = &mut input.previous;
    with_sample_model(model, data, prev, i, |mm, dd| {
        body_pose_into(mm, dd, Recording::row(&prev.q, i), pose)
    });
    input.zmp_previous_trace.extend(
        prev.zmp[..=i]
            .iter()
            .filter(|z| z[0].is_finite() && z[1].is_finite()),
    );
}

/// Fills `input` with sample `i` of a recording: actual and reference bodies, both feet's soles,
/// the support polygon, the ZMP and capture-point traces up to sample `i` (non-finite capture
/// points left out), the reachable region, the zone (half-width `zone_mm`) and the CoM. Styles, palette and grid in `input` are left as they are.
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
    let (actual, soles) = (&mut input.actual, &mut input.soles);
    with_sample_model(model, data, rec, i, |mm, dd| {
        body_pose_into(mm, dd, Recording::row(&rec.q, i), actual);
        // Only soles on (or within 5 mm of) the ground are drawn as footprints; the polygon buffers
        // of the previous call are reused.
        let mut k = 0;
        for &l in model.support_foot.iter().chain(&model.swing_foot) {
            if dynamics::lowest_sole_z_m(mm, dd, std::slice::from_ref(&l)) >= 0.005 {
                continue;
            }
            let o = dd.o_m_i[l];
            let sole = &mm.links[l].sole_m;
            if soles.len() <= k {
                soles.push(Vec::new());
            }
            let poly = &mut soles[k];
            poly.clear();
            poly.extend(sole.iter().map(|p| {
                let w = o.point(*p);
                [w.x, w.y]
            }));
            k += 1;
        }
        soles.truncate(k);
    });
    input.support_polygon.clear();
    input
        .support_polygon
        .extend_from_slice(rec.support[i].points());
    input.zmp_ref_trace.clear();
    input.zmp_ref_trace.extend_from_slice(&rec.zmp_ref[..=i]);
    input.zmp_actual_trace.clear();
    input.zmp_actual_trace.extend_from_slice(&rec.zmp[..=i]);
    let finite = |p: &&[f64; 2]| p[0].is_finite() && p[1].is_finite();
    input.capture_point_trace.clear();
    if let Some(cp) = rec.capture_point.get(..=i) {
        input.capture_point_trace.extend(cp.iter().filter(finite));
    }
    input.capture_point_ref_trace.clear();
    if let Some(cp) = rec.capture_point_ref.get(..=i) {
        input
            .capture_point_ref_trace
            .extend(cp.iter().filter(finite));
    }
    input.reach_region.clear();
    input
        .reach_region
        .extend_from_slice(rec.reach_region.points());
    input.zone_radius_m = zone_mm * 1e-3;
    input.com_m = Some(rec.com[i].to_array());
    let com_ref = dynamics::center_of_mass(model, data, Recording::row(&rec.q_ref, i));
    input.com_ref_m = Some(com_ref.to_array());
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::NJ;
    use crate::scenario::Scenario;
    use crate::sim::touchdown_search_start;

    /// The touch-down is the first sample from the shared search start on (not before: the
    /// toe-off) whose lowest swing-sole point is on the ground; non-finite samples are skipped.
    #[test]
    fn touchdown_sample_is_the_first_grounded_sample_from_the_search_start() {
        let sc = Scenario::paper();
        let model = sc.build_model().unwrap();
        let r = crate::gait::reference(&sc, &model).unwrap();
        let mut d = Data::new(&model);
        // A late reference posture: swing foot ahead, a few mm above the ground.
        let late = Recording::row(&r.q, r.len * 9 / 10).to_vec();
        let mut h = |q: &[f64]| swing_sole_height_m(&model, &mut d, q);
        assert!(h(&late) > 0.0);
        // The same posture tipped about the ground pitch joint until the swing foot is down.
        let tipped = [0.05, -0.05]
            .map(|dq| {
                let mut q = late.clone();
                q[1] += dq;
                q
            })
            .into_iter()
            .min_by(|a, b| h(a).total_cmp(&h(b)))
            .unwrap();
        assert!(h(&tipped) <= 0.0, "tipping grounds the swing foot");
        // 10 samples (11 rows): the search starts at row 5.
        let samples = 10;
        let start = touchdown_search_start(samples);
        assert_eq!(start, 5);
        let mut q = Vec::new();
        for i in 0..=samples {
            let row = match i {
                i if i == start - 1 || i == 7 || i == 9 => &tipped,
                _ => &late,
            };
            q.extend_from_slice(row);
        }
        let mut d = Data::new(&model);
        assert_eq!(touchdown_sample(&model, &mut d, &q), Some(7));
        q[7 * NJ] = f64::NAN;
        assert_eq!(touchdown_sample(&model, &mut d, &q), Some(9));
        q[9 * NJ] = f64::NAN;
        assert_eq!(touchdown_sample(&model, &mut d, &q), None);
    }
}
