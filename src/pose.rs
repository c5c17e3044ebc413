//! From the core's state to the renderer's plain draw data: body poses by forward kinematics and
//! the [`SceneInput`] of one recorded sample. Core side: no GPU types.
//!
//! Walking on (issue 19): every sample of a walk is in its step's frame (mirrored on every other
//! step); what is posed here is put into the world by that frame ([`sample_frame`],
//! [`pose_to_world`]), so the body walks on without a jump or a flip at a heel strike. Step 1's
//! frame is the world: a single half-step is posed exactly as before.

use crate::dynamics::{self, Data};
use crate::model::{Model, Shape};
use crate::scene::{BodyPose, Frame, JointAxis, SceneInput, Solid, Xy};
use crate::sim::Recording;
use crate::spatial::{M3, Se3, V3};
use crate::walk::Frame as StepFrame;

fn m3(r: &M3) -> [[f64; 3]; 3] {
    r.m
}

/// y ↦ −y: the mirror of a link's own frame (the reflection of a mirrored step).
const S: M3 = M3 {
    m: [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]],
};

/// The world frame of sample `i`'s step (`x_world = frame.point(x_step)`), or None when it is
/// the world itself (step 1, a single half-step, a recording without steps).
pub fn sample_frame(rec: &Recording, i: usize) -> Option<StepFrame> {
    let k = *rec.step_of.get(i)? as usize;
    let f = rec.steps.get(k)?.frame;
    (f != StepFrame::IDENTITY).then_some(f)
}

/// Whether `rec` is a walk (more than one half-step asked for, or begun).
pub fn is_walk(rec: &Recording) -> bool {
    rec.steps_planned > 1 || rec.steps.len() > 1
}

/// A ground point `p` of sample `i` (in its step's frame) in the world.
pub fn world_xy(rec: &Recording, i: usize, p: Xy) -> Xy {
    match sample_frame(rec, i) {
        Some(f) => frame_xy(&f, p),
        None => p,
    }
}

fn frame_xy(f: &StepFrame, p: Xy) -> Xy {
    let w = f.point(V3::new(p[0], p[1], 0.0));
    [w.x, w.y]
}

fn frame_point(f: &StepFrame, p: [f64; 3]) -> [f64; 3] {
    f.point(V3::from_array(p)).to_array()
}

/// A link orientation `r` (columns: its axes in the step frame) in the world: `F.r · R`, times
/// `S` = diag(1, −1, 1) when the frame mirrors, so that it stays a proper rotation. The
/// mirrored model's link is the physical mirror link: drawn at `F.r · R · S` and `F.point(p)`,
/// its shape is the mirror image of itself, which for the mirror-symmetric body is that
/// physical link (the re-rooting's `l_old = S l_new + e`).
fn frame_rotation(f: &StepFrame, r: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let w = f.r.mul(&M3 { m: *r });
    if f.mirrors() { w.mul(&S).m } else { w.m }
}

/// Puts a body posed in a step frame into the world by `f` (see [`sample_frame`]): points by
/// `f.point`, joint axes by `f.vector`, orientations by `F.r · R (· S when mirrored)`.
pub fn pose_to_world(pose: &mut BodyPose, f: &StepFrame) {
    for s in &mut pose.solids {
        match s {
            Solid::Capsule { a_m, b_m, .. } => {
                *a_m = frame_point(f, *a_m);
                *b_m = frame_point(f, *b_m);
            }
            Solid::Box {
                center_m, rotation, ..
            } => {
                *center_m = frame_point(f, *center_m);
                *rotation = frame_rotation(f, rotation);
            }
        }
    }
    for j in &mut pose.joints_m {
        *j = frame_point(f, *j);
    }
    for a in &mut pose.joint_axes {
        a.origin_m = frame_point(f, a.origin_m);
        a.axis = f.vector(V3::from_array(a.axis)).to_array();
    }
    for fr in &mut pose.frames {
        fr.origin_m = frame_point(f, fr.origin_m);
        fr.rotation = frame_rotation(f, &fr.rotation);
    }
}

/// Extends `out` with the points of `pts` (sample `j` at index `j`) that pass `keep`, each in
/// the world by its own sample's step frame (copied as they are for a single half-step).
fn extend_world(out: &mut Vec<Xy>, rec: &Recording, pts: &[Xy], keep: impl Fn(&Xy) -> bool) {
    if rec.steps.iter().all(|s| s.frame == StepFrame::IDENTITY) {
        out.extend(pts.iter().filter(|p| keep(p)));
        return;
    }
    out.extend(
        pts.iter()
            .enumerate()
            .filter(|(_, p)| keep(p))
            .map(|(j, p)| world_xy(rec, j, *p)),
    );
}

/// The footholds of a walk up to sample `i` (world x, y): the planned landing of every step
/// begun by then, and the actual landing of every heel strike reached by then. Empty for a
/// single half-step.
pub fn footholds_into(rec: &Recording, i: usize, planned: &mut Vec<Xy>, actual: &mut Vec<Xy>) {
    planned.clear();
    actual.clear();
    if !is_walk(rec) || rec.is_empty() {
        return;
    }
    let i = i.min(rec.len() - 1);
    let t = rec.t[i];
    for s in rec.steps.iter().filter(|s| s.start_sample <= i) {
        planned.push(s.nominal_foothold_m);
        if let (Some(f), Some(td)) = (s.foothold_m, s.touchdown_s)
            && td <= t + 1e-12
        {
            actual.push(f);
        }
    }
}

/// The one-step capture landings of a walk up to sample `i` (world x, y): for every step begun
/// by then that has one (`StepInfo::capture_landing_m`, found early in its swing), its planned
/// foothold and the landing, `[planned, landing]`. Empty for a single half-step.
pub fn capture_landings_into(rec: &Recording, i: usize, out: &mut Vec<[Xy; 2]>) {
    out.clear();
    if !is_walk(rec) || rec.is_empty() {
        return;
    }
    let i = i.min(rec.len() - 1);
    out.extend(
        rec.steps
            .iter()
            .filter(|s| s.start_sample <= i)
            .filter_map(|s| Some([s.nominal_foothold_m, s.capture_landing_m?]))
            .filter(|[_, q]| q[0].is_finite() && q[1].is_finite()),
    );
}

/// The ground a walk's picture needs: a grid centre and half size (m) on multiples of 0.5 m
/// that hold the start and every foothold with 0.6 m to spare (at least the default 1 m).
/// None for a single half-step (the caller's grid is kept).
pub fn walk_grid(rec: &Recording) -> Option<(Xy, f64)> {
    if !is_walk(rec) {
        return None;
    }
    let (mut lo, mut hi) = ([0.0f64; 2], [0.0f64; 2]);
    let pts = rec
        .steps
        .iter()
        .flat_map(|s| std::iter::once(s.nominal_foothold_m).chain(s.foothold_m));
    for p in pts.filter(|p| p[0].is_finite() && p[1].is_finite()) {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let c = [0, 1].map(|k| (0.5 * (lo[k] + hi[k]) / 0.5).round() * 0.5);
    let need = (0..2)
        .map(|k| (hi[k] - c[k]).max(c[k] - lo[k]) + 0.6)
        .fold(1.0f64, f64::max);
    Some((c, (need / 0.5).ceil() * 0.5))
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
    let q = rec.row(&rec.q, i);
    if !q.iter().all(|v| v.is_finite()) {
        return f64::NAN;
    }
    with_sample_model(model, data, rec, i, |m, d| swing_sole_height_m(m, d, q))
}

/// The first sample of the configurations `q` (rows of `model.nv()`, as in [`Recording::q`]) at which
/// the swing foot reaches the ground (lowest sole point at z ≤ 0: touch-down, the start of
/// double support, as the simulation detects it), from
/// [`touchdown_search_start`](crate::sim::touchdown_search_start) on so the toe-off does not
/// count. For a reference motion (the plain model) of `samples + 1` rows.
pub fn touchdown_sample(model: &Model, data: &mut Data, q: &[f64]) -> Option<usize> {
    let nv = model.nv();
    let n = q.len() / nv;
    (crate::sim::touchdown_search_start(n.saturating_sub(1))..n).find(|&i| {
        let q = &q[i * nv..(i + 1) * nv];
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
        body_pose_into(mm, dd, prev.row(&prev.q, i), pose)
    });
    if let Some(f) = sample_frame(prev, i) {
        pose_to_world(pose, &f);
    }
    extend_world(&mut input.zmp_previous_trace, prev, &prev.zmp[..=i], |z| {
        z[0].is_finite() && z[1].is_finite()
    });
}

/// Fills `input` with sample `i` of a recording: actual and reference bodies, both feet's soles,
/// the support polygon, the ZMP and capture-point traces up to sample `i` (non-finite capture
/// points left out), the reachable region, the zone (half-width `zone_mm`) and the CoM, all in
/// the world (a walk's samples by their step frames, see [`sample_frame`]); for a walk also the
/// footholds ([`footholds_into`]) and a ground grid holding them ([`walk_grid`]), and the
/// one-step capture landings ([`capture_landings_into`]). Styles, palette and (but for a
/// walk's) grid in `input` are left as they are.
pub fn scene_input_into(
    model: &Model,
    data: &mut Data,
    rec: &Recording,
    i: usize,
    zone_mm: f64,
    input: &mut SceneInput,
) {
    let i = i.min(rec.len().saturating_sub(1));
    let frame = sample_frame(rec, i);
    body_pose_into(model, data, rec.row(&rec.q_ref, i), &mut input.reference);
    let (actual, soles) = (&mut input.actual, &mut input.soles);
    with_sample_model(model, data, rec, i, |mm, dd| {
        body_pose_into(mm, dd, rec.row(&rec.q, i), actual);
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
                match &frame {
                    Some(f) => frame_xy(f, [w.x, w.y]),
                    None => [w.x, w.y],
                }
            }));
            k += 1;
        }
        soles.truncate(k);
    });
    if let Some(f) = &frame {
        pose_to_world(&mut input.actual, f);
        pose_to_world(&mut input.reference, f);
    }
    let here = |p: &Xy| match &frame {
        Some(f) => frame_xy(f, *p),
        None => *p,
    };
    input.support_polygon.clear();
    input
        .support_polygon
        .extend(rec.support[i].points().iter().map(here));
    let all = |_: &Xy| true;
    let finite = |p: &Xy| p[0].is_finite() && p[1].is_finite();
    input.zmp_ref_trace.clear();
    extend_world(&mut input.zmp_ref_trace, rec, &rec.zmp_ref[..=i], all);
    input.zmp_actual_trace.clear();
    extend_world(&mut input.zmp_actual_trace, rec, &rec.zmp[..=i], all);
    input.capture_point_trace.clear();
    if let Some(cp) = rec.capture_point.get(..=i) {
        extend_world(&mut input.capture_point_trace, rec, cp, finite);
    }
    input.capture_point_ref_trace.clear();
    if let Some(cp) = rec.capture_point_ref.get(..=i) {
        extend_world(&mut input.capture_point_ref_trace, rec, cp, finite);
    }
    // The reachable region of the step (the nominal one, in every step's frame).
    input.reach_region.clear();
    input
        .reach_region
        .extend(rec.reach_region.points().iter().map(here));
    input.zone_radius_m = zone_mm * 1e-3;
    let com_ref = dynamics::center_of_mass(model, data, rec.row(&rec.q_ref, i)).to_array();
    let (com, com_ref) = match &frame {
        Some(f) => (
            frame_point(f, rec.com[i].to_array()),
            frame_point(f, com_ref),
        ),
        None => (rec.com[i].to_array(), com_ref),
    };
    input.com_m = Some(com);
    input.com_ref_m = Some(com_ref);
    footholds_into(
        rec,
        i,
        &mut input.footholds_planned,
        &mut input.footholds_actual,
    );
    capture_landings_into(rec, i, &mut input.capture_landings);
    if let Some((c, h)) = walk_grid(rec) {
        input.grid_center_m = c;
        input.grid_half_extent_m = h;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;
    use crate::sim::touchdown_search_start;

    /// The walk scenario with `steps` half-steps, run with the PID regulator: model, recording.
    fn walk(steps: i64, perturbed: bool) -> (Model, Recording) {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/walk-pid.toml");
        let mut sc = Scenario::load(std::path::Path::new(path))
            .unwrap()
            .with_values(&[("timing.steps", &crate::sweep::ParamValue::Int(steps))])
            .unwrap();
        if !perturbed {
            sc.perturbation.offsets_deg.clear();
        }
        let model = sc.build_model().unwrap();
        let r = crate::experiment::reference(&sc, &model).unwrap();
        let (sim, _) =
            crate::experiment::run_one(&sc, &model, r, crate::sim::Controller::Pid).unwrap();
        (model, sim.recording)
    }

    /// Greatest distance from a point of `a` to the nearest point of `b`, m.
    fn farthest(a: &[[f64; 3]], b: &[[f64; 3]]) -> f64 {
        let d = |p: &[f64; 3], q: &[f64; 3]| (0..3).map(|k| (p[k] - q[k]).powi(2)).sum::<f64>();
        a.iter()
            .map(|p| b.iter().map(|q| d(p, q)).fold(f64::INFINITY, f64::min))
            .fold(0.0, f64::max)
            .sqrt()
    }

    fn boxes(p: &BodyPose) -> Vec<([f64; 3], [[f64; 3]; 3])> {
        p.solids
            .iter()
            .filter_map(|s| match s {
                Solid::Box {
                    center_m, rotation, ..
                } => Some((*center_m, *rotation)),
                _ => None,
            })
            .collect()
    }

    /// The posed body of sample `x` (the first of a step) and of the sample before, in the
    /// world: neither jumps nor flips. The mirrored model's links are the other side's, so the
    /// posed bodies are compared as sets: every joint (but the ground joints, on the support
    /// pivot) and capsule end of sample `x` lies within 5 mm of one of the sample before (and
    /// back), every box (feet, toes, trunk, head) has one within 5 mm with the same orientation
    /// (a proper rotation), and the head's and the pelvis's centres of mass move less than 5 mm.
    /// Returns the two scene inputs.
    fn assert_continuous(model: &Model, rec: &Recording, x: usize) -> (SceneInput, SceneInput) {
        let mut d = Data::new(model);
        let pose = |i: usize, d: &mut Data| {
            let mut inp = SceneInput::default();
            scene_input_into(model, d, rec, i, 5.0, &mut inp);
            inp
        };
        let (a, b) = (pose(x - 1, &mut d), pose(x, &mut d));
        // The ground joints (1–3) sit on the support pivot, which moves to the landing foot.
        let points = |p: &BodyPose| -> Vec<[f64; 3]> {
            let mut v = p.joints_m[3..].to_vec();
            for s in &p.solids {
                if let Solid::Capsule { a_m, b_m, .. } = s {
                    v.extend([*a_m, *b_m]);
                }
            }
            v
        };
        let (pa, pb) = (points(&a.actual), points(&b.actual));
        let jump = farthest(&pa, &pb).max(farthest(&pb, &pa));
        assert!(jump < 5e-3, "the body jumps {:.1} mm", jump * 1e3);
        let (ba, bb) = (boxes(&a.actual), boxes(&b.actual));
        assert_eq!(ba.len(), bb.len());
        for (c, r) in &bb {
            let m = M3 { m: *r };
            let det = m.col(0).cross(m.col(1)).dot(m.col(2));
            assert!((det - 1.0).abs() < 1e-9, "a proper rotation: det {det}");
            let near = ba.iter().any(|(c0, r0)| {
                farthest(&[*c], &[*c0]) < 5e-3
                    && (0..3).all(|i| (0..3).all(|j| (r[i][j] - r0[i][j]).abs() < 0.05))
            });
            assert!(near, "a box at {c:?} flipped or jumped");
        }
        // The head's and the pelvis's centres of mass (link origins sit on a joint, which the
        // re-rooting may move: the pelvis's is on the support hip), in each sample's frame.
        for (name, l) in [("head", model.head), ("pelvis", model.pelvis)] {
            let at = |i: usize, d: &mut Data| {
                dynamics::forward_kinematics(model, d, rec.row(&rec.q, i));
                let p = d.o_m_i[l].point(model.links[l].inertia.com_m);
                sample_frame(rec, i).map_or(p, |f| f.point(p))
            };
            let (p0, p1) = (at(x - 1, &mut d), at(x, &mut d));
            assert!(
                (p1 - p0).norm() < 5e-3,
                "{name} moves {:.1} mm",
                (p1 - p0).norm() * 1e3
            );
        }
        (a, b)
    }

    /// A walk is posed in the world: step 2's frame mirrors, step 3's is a proper motion, and at
    /// each heel strike the body neither jumps nor flips ([`assert_continuous`]); the traces and
    /// footholds are in the world too.
    #[test]
    fn a_walk_is_posed_continuously_across_the_heel_strike() {
        let (model, rec) = walk(2, true);
        assert!(
            rec.steps.len() >= 2,
            "the walk reached its first heel strike"
        );
        let x = rec.steps[1].start_sample;
        assert_eq!(rec.step_of[x], 1);
        assert_eq!(rec.step_of[x - 1], 0);
        assert!(sample_frame(&rec, x - 1).is_none(), "step 1 is the world");
        let f = sample_frame(&rec, x).expect("step 2 has a frame");
        assert!(f.mirrors(), "step 2's frame mirrors");
        let (a, b) = assert_continuous(&model, &rec, x);
        // The traces and the footholds are in the world too: the ZMP trace has every sample,
        // the landing is drawn where it was, the planned one beside it.
        assert_eq!(b.zmp_actual_trace.len(), x + 1);
        assert_eq!(b.footholds_planned.len(), 2);
        assert_eq!(b.footholds_actual, vec![rec.steps[0].foothold_m.unwrap()]);
        assert!(
            a.footholds_actual.is_empty(),
            "not landed before the heel strike"
        );
        // The new support sole is the landing one: the foothold (the mean of its corners) lies
        // on its footprint.
        let fh = rec.steps[0].foothold_m.unwrap();
        let near_sole = b.soles.iter().any(|s| {
            (0..2).all(|k| {
                let (lo, hi) = s
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
                        (l.min(p[k]), h.max(p[k]))
                    });
                (lo..=hi).contains(&fh[k])
            })
        });
        assert!(
            near_sole,
            "a footprint at the foothold {fh:?}: {:?}",
            b.soles
        );
    }

    /// Unperturbed, the walk reaches step 3, whose frame (two mirrors) is a proper motion
    /// ahead of step 2's: the body is continuous at that heel strike too, and walks forward.
    #[test]
    fn the_second_heel_strike_is_continuous_and_the_walk_goes_forward() {
        let (model, rec) = walk(3, false);
        assert!(rec.steps.len() >= 3, "step 3 begun");
        let x = rec.steps[2].start_sample;
        let f = sample_frame(&rec, x).expect("step 3 has a frame");
        assert!(!f.mirrors(), "step 3's frame does not mirror");
        let (a, b) = assert_continuous(&model, &rec, x);
        let f2 = rec.steps[1].frame;
        assert!(
            f.p.x > f2.p.x + 0.1,
            "step 3 starts ahead of step 2: {f:?} {f2:?}"
        );
        let com = |i: &SceneInput| i.com_m.unwrap();
        assert!((com(&a)[0] - com(&b)[0]).abs() < 5e-3);
        assert!(com(&b)[0] > 0.3, "the CoM walked forward: {:?}", com(&b));
        assert_eq!(b.footholds_actual.len(), 2);
    }

    /// Perturbed (the scenario's default), step 1's one-step capture landing lies beyond the
    /// support foot (y < 0): the scene has it, paired with step 1's planned foothold, and draws
    /// it (a cross and a line in its own colour).
    #[test]
    fn a_walk_shows_the_one_step_capture_landing() {
        let (model, rec) = walk(2, true);
        let u = rec.steps[0]
            .capture_landing_m
            .expect("step 1 has a capture landing");
        assert!(u[1] < 0.0, "beyond the support foot: {u:?}");
        let mut inp = SceneInput::default();
        scene_input_into(&model, &mut Data::new(&model), &rec, 0, 5.0, &mut inp);
        assert_eq!(
            inp.capture_landings[0],
            [rec.steps[0].nominal_foothold_m, u]
        );
        let last = rec.len() - 1;
        scene_input_into(&model, &mut Data::new(&model), &rec, last, 5.0, &mut inp);
        let n = rec
            .steps
            .iter()
            .filter(|s| s.capture_landing_m.is_some())
            .count();
        assert_eq!(inp.capture_landings.len(), n);
        let scene = crate::scene::build_scene(&inp);
        let c = inp.palette.capture_landing;
        let lines = scene.overlay_lines.iter().filter(|l| l.color == c).count();
        assert_eq!(lines, 3 * n, "a line and a cross per capture landing");
        let b = crate::scene::Bounds::of_input(&inp);
        let inside = (0..2).all(|k| (b.min[k]..=b.max[k]).contains(&u[k]));
        assert!(inside, "framed: {u:?} in {b:?}");
    }

    /// A single half-step is posed as before the walk: no frame, no footholds, the caller's grid.
    #[test]
    fn a_single_half_step_has_no_frame_and_no_footholds() {
        let sc = Scenario::paper();
        let model = sc.build_model().unwrap();
        let r = crate::experiment::reference(&sc, &model).unwrap();
        let (sim, _) =
            crate::experiment::run_one(&sc, &model, r, crate::sim::Controller::Pid).unwrap();
        let rec = &sim.recording;
        assert!(!is_walk(rec));
        assert!((0..rec.len()).all(|i| sample_frame(rec, i).is_none()));
        assert_eq!(walk_grid(rec), None);
        let mut inp = SceneInput::default();
        let last = rec.len() - 1;
        scene_input_into(&model, &mut Data::new(&model), rec, last, 5.0, &mut inp);
        assert!(inp.footholds_planned.is_empty() && inp.footholds_actual.is_empty());
        assert!(inp.capture_landings.is_empty(), "no capture landing");
        let mut cl = vec![[[1.0; 2]; 2]];
        capture_landings_into(rec, last, &mut cl);
        assert!(cl.is_empty());
        assert_eq!(inp.grid_center_m, SceneInput::default().grid_center_m);
        assert_eq!(inp.zmp_actual_trace, rec.zmp);
        assert_eq!(inp.com_m, Some(rec.com[last].to_array()));
    }

    /// The touch-down is the first sample from the shared search start on (not before: the
    /// toe-off) whose lowest swing-sole point is on the ground; non-finite samples are skipped.
    #[test]
    fn touchdown_sample_is_the_first_grounded_sample_from_the_search_start() {
        let sc = Scenario::paper();
        let model = sc.build_model().unwrap();
        let r = crate::gait::reference(&sc, &model).unwrap();
        let mut d = Data::new(&model);
        // A late reference posture: swing foot ahead, a few mm above the ground.
        let late = r.row(&r.q, r.len * 9 / 10).to_vec();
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
        let nv = model.nv();
        q[7 * nv] = f64::NAN;
        assert_eq!(touchdown_sample(&model, &mut d, &q), Some(9));
        q[9 * nv] = f64::NAN;
        assert_eq!(touchdown_sample(&model, &mut d, &q), None);
    }
}
