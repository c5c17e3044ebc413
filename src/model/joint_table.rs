//! The paper's joint table (PAPER-NOTES "Joint numbering"): where each of the 54 joints sits
//! at q = 0, its axis, parent, kind and role.

use super::Role;
use super::body::Dims;
use crate::spatial::{Axis, V3};

/// One row of the joint table: where the joint sits at q = 0 and what it is.
pub(super) struct JointSpec {
    pub(super) name: &'static str,
    pub(super) parent: Option<usize>,
    pub(super) axis: Axis,
    pub(super) pos: V3,
    /// The joint kind whose limits the body file gives.
    pub(super) kind: &'static str,
    pub(super) role: Role,
}

/// A joint table row: name, parent, axis, position at q = 0, kind, role.
type Row = (&'static str, Option<usize>, Axis, V3, &'static str, Role);

/// Joints 1–27: the ground contact, the support leg (reversed chain) and the swing leg.
///
/// Long on purpose: it is the PAPER-NOTES joint table written out, one row per joint.
pub(super) fn leg_joints(d: &Dims, js: &mut Vec<JointSpec>) {
    use Axis::{X, Y, Z};
    use Role::*;
    let o = V3::ZERO;
    let (r, l) = (0.0, d.hip_w);
    let at = |y: f64, z: f64| V3::new(0.0, y, z);
    let (toe_r, toe_l) = (V3::new(d.x_toe, r, d.z_toe), V3::new(d.x_toe, l, d.z_toe));
    let rows: [Row; 27] = [
        // 1-3 ground contact under the support ankle
        ("ground_roll", None, X, o, "ground", GroundContact),
        ("ground_pitch", Some(0), Y, o, "ground", GroundContact),
        ("ground_yaw", Some(1), Z, o, "ground", GroundContact),
        // 4-6 support toe joint (link 6 = support foot body)
        ("r_toe_pitch", Some(2), Y, toe_r, "toe", SupportLeg),
        ("r_toe_yaw", Some(3), Z, toe_r, "toe", SupportLeg),
        ("r_toe_roll", Some(4), X, toe_r, "toe", SupportLeg),
        // 7-9 support ankle (link 9 = shank)
        (
            "r_ankle_pitch",
            Some(5),
            Y,
            at(r, d.z_ankle),
            "ankle_pitch",
            SupportLeg,
        ),
        (
            "r_ankle_yaw",
            Some(6),
            Z,
            at(r, d.z_ankle),
            "ankle_yaw",
            SupportLeg,
        ),
        (
            "r_ankle_roll",
            Some(7),
            X,
            at(r, d.z_ankle),
            "ankle_roll",
            SupportLeg,
        ),
        // 10-12 support knee (link 12 = thigh)
        (
            "r_knee_pitch",
            Some(8),
            Y,
            at(r, d.z_knee),
            "knee_pitch",
            SupportLeg,
        ),
        (
            "r_knee_yaw",
            Some(9),
            Z,
            at(r, d.z_knee),
            "knee_minor",
            SupportLeg,
        ),
        (
            "r_knee_roll",
            Some(10),
            X,
            at(r, d.z_knee),
            "knee_minor",
            SupportLeg,
        ),
        // 13-15 support hip (link 15 = pelvis)
        (
            "r_hip_pitch",
            Some(11),
            Y,
            at(r, d.z_hip),
            "hip_pitch",
            SupportLeg,
        ),
        (
            "r_hip_yaw",
            Some(12),
            Z,
            at(r, d.z_hip),
            "hip_yaw",
            SupportLeg,
        ),
        (
            "r_hip_roll",
            Some(13),
            X,
            at(r, d.z_hip),
            "hip_roll",
            SupportLeg,
        ),
        // 16-18 swing hip (link 18 = swing thigh)
        (
            "l_hip_roll",
            Some(14),
            X,
            at(l, d.z_hip),
            "hip_roll",
            SwingLeg,
        ),
        (
            "l_hip_yaw",
            Some(15),
            Z,
            at(l, d.z_hip),
            "hip_yaw",
            SwingLeg,
        ),
        (
            "l_hip_pitch",
            Some(16),
            Y,
            at(l, d.z_hip),
            "hip_pitch",
            SwingLeg,
        ),
        // 19-21 swing knee (link 21 = swing shank)
        (
            "l_knee_pitch",
            Some(17),
            Y,
            at(l, d.z_knee),
            "knee_pitch",
            SwingLeg,
        ),
        (
            "l_knee_yaw",
            Some(18),
            Z,
            at(l, d.z_knee),
            "knee_minor",
            SwingLeg,
        ),
        (
            "l_knee_roll",
            Some(19),
            X,
            at(l, d.z_knee),
            "knee_minor",
            SwingLeg,
        ),
        // 22-24 swing ankle (link 24 = swing foot body)
        (
            "l_ankle_roll",
            Some(20),
            X,
            at(l, d.z_ankle),
            "ankle_roll",
            SwingLeg,
        ),
        (
            "l_ankle_yaw",
            Some(21),
            Z,
            at(l, d.z_ankle),
            "ankle_yaw",
            SwingLeg,
        ),
        (
            "l_ankle_pitch",
            Some(22),
            Y,
            at(l, d.z_ankle),
            "ankle_pitch",
            SwingLeg,
        ),
        // 25-27 swing toe joint (link 27 = swing toes)
        ("l_toe_roll", Some(23), X, toe_l, "toe", SwingLeg),
        ("l_toe_yaw", Some(24), Z, toe_l, "toe", SwingLeg),
        ("l_toe_pitch", Some(25), Y, toe_l, "toe", SwingLeg),
    ];
    for (name, parent, axis, pos, kind, role) in rows {
        js.push(JointSpec {
            name,
            parent,
            axis,
            pos,
            kind,
            role,
        });
    }
}

/// Joints 28–54: the lumbar, the nine 2-DOF trunk joints and both arms.
pub(super) fn upper_joints(d: &Dims, js: &mut Vec<JointSpec>) {
    use Axis::{X, Y, Z};
    use Role::*;
    let mut add = |name, parent: usize, axis, pos, kind, role| {
        js.push(JointSpec {
            name,
            parent: Some(parent),
            axis,
            pos,
            kind,
            role,
        })
    };
    // 28-30 lumbar (link 30 = first trunk link)
    let p_lumb = V3::new(0.0, d.yc, d.z_lumbar);
    add("lumbar_pitch", 14, Y, p_lumb, "lumbar", Trunk);
    add("lumbar_yaw", 27, Z, p_lumb, "lumbar", Trunk);
    add("lumbar_roll", 28, X, p_lumb, "lumbar", Trunk);
    // 31-48 nine 2-DOF trunk joints (pitch, roll)
    const TRUNK_NAMES: [(&str, &str); 9] = [
        ("trunk1_pitch", "trunk1_roll"),
        ("trunk2_pitch", "trunk2_roll"),
        ("trunk3_pitch", "trunk3_roll"),
        ("trunk4_pitch", "trunk4_roll"),
        ("trunk5_pitch", "trunk5_roll"),
        ("trunk6_pitch", "trunk6_roll"),
        ("trunk7_pitch", "trunk7_roll"),
        ("trunk8_pitch", "trunk8_roll"),
        ("trunk9_pitch", "trunk9_roll"),
    ];
    for (k, (np, nr)) in TRUNK_NAMES.iter().enumerate() {
        let z = d.z_lumbar + (k + 1) as f64 * d.dz_slice;
        let parent = 29 + 2 * k; // link 30, 32, ... (index 29, 31, ...)
        add(np, parent, Y, V3::new(0.0, d.yc, z), "trunk", Trunk);
        add(nr, parent + 1, X, V3::new(0.0, d.yc, z), "trunk", Trunk);
    }
    // 49-51 right arm, 52-54 left arm, both from the top trunk link (48)
    let ([sh_r, sh_l], [el_r, el_l]) = d.arm_points();
    add("r_shoulder_pitch", 47, Y, sh_r, "shoulder_pitch", Arm);
    add("r_shoulder_roll", 48, X, sh_r, "shoulder_roll", Arm);
    add("r_elbow_pitch", 49, Y, el_r, "elbow", Arm);
    add("l_shoulder_pitch", 47, Y, sh_l, "shoulder_pitch", Arm);
    add("l_shoulder_roll", 51, X, sh_l, "shoulder_roll", Arm);
    add("l_elbow_pitch", 52, Y, el_l, "elbow", Arm);
}
