//! The paper's joint table (PAPER-NOTES "Joint numbering"): where each of the 54 joints sits
//! at q = 0, its axis, parent, kind and role.

use super::body::Dims;
use super::{LegChain, Role, Roles};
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

/// The paper body's roles by its joint numbers (PAPER-NOTES "Joint numbering"; index = number
/// − 1): the one place in the core that names them. The mirror map, which needs the links'
/// names, is added by [`super::build_humanoid`] (`None` here).
pub fn paper_roles() -> Roles {
    let ix = |number: usize| number - 1;
    let ground = [ix(1), ix(2), ix(3)];
    let toes = vec![ix(4), ix(5), ix(6)];
    Roles {
        ground: Some(ground),
        held: ground.into_iter().chain(toes.iter().copied()).collect(),
        toes,
        support: Some(LegChain {
            hip_yaw: Some(ix(14)),
            hip_roll: ix(15),
            hip_pitch: ix(13),
            knee: ix(10),
            ankle_pitch: ix(7),
            ankle_roll: ix(9),
        }),
        swing: Some(LegChain {
            hip_yaw: Some(ix(17)),
            hip_roll: ix(16),
            hip_pitch: ix(18),
            knee: ix(19),
            ankle_pitch: ix(24),
            ankle_roll: ix(22),
        }),
        trunk: (28..=48).map(ix).collect(),
        compensators: Some([ix(28), ix(30)]),
        mirror: None,
        mirror_tolerance_m: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::paper_humanoid;

    /// The paper body's roles are the joint numbers of PAPER-NOTES' joint table (and the joint
    /// names the builder gives them agree); the mirror map pairs the two legs' links.
    #[test]
    fn paper_roles_are_the_paper_notes_joint_numbers() {
        let m = paper_humanoid();
        let r = &m.roles;
        let num = |i: usize| m.joints[i].number;
        let nums = |ix: &[usize]| ix.iter().map(|&i| num(i)).collect::<Vec<_>>();
        let ground = r.ground().unwrap();
        assert_eq!(nums(&ground), [1, 2, 3]);
        assert_eq!(ground.map(|i| m.axes[i]), [Axis::X, Axis::Y, Axis::Z]);
        assert_eq!(nums(&r.toes), [4, 5, 6]);
        assert_eq!(nums(&r.held.iter().collect::<Vec<_>>()), [1, 2, 3, 4, 5, 6]);
        let chain = |c: &LegChain| {
            [
                c.hip_yaw.map(num).unwrap_or(0),
                num(c.hip_roll),
                num(c.hip_pitch),
                num(c.knee),
                num(c.ankle_pitch),
                num(c.ankle_roll),
            ]
        };
        let (s, w) = (r.support_leg().unwrap(), r.swing_leg().unwrap());
        // hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll
        assert_eq!(chain(s), [14, 15, 13, 10, 7, 9]);
        assert_eq!(chain(w), [17, 16, 18, 19, 24, 22]);
        assert_eq!(nums(&s.main()), [7, 9, 10, 13, 15]);
        assert_eq!(nums(&w.main()), [16, 18, 19, 22, 24]);
        assert_eq!(num(r.support_hip().unwrap()), 13);
        for (c, side) in [(s, "r"), (w, "l")] {
            for (i, what) in [
                (c.hip_yaw.unwrap(), "hip_yaw"),
                (c.hip_roll, "hip_roll"),
                (c.hip_pitch, "hip_pitch"),
                (c.knee, "knee_pitch"),
                (c.ankle_pitch, "ankle_pitch"),
                (c.ankle_roll, "ankle_roll"),
            ] {
                let name = &m.joints[i].name;
                assert!(name.ends_with(&format!("_{side}_{what}")), "{name}");
            }
        }
        assert_eq!(nums(&r.trunk), (28..=48).collect::<Vec<_>>());
        assert_eq!(nums(&r.compensators.unwrap()), [28, 30]);
        // Links by number: toes 3 ↔ 27, foot 6 ↔ 24, shank 9 ↔ 21, thigh 12 ↔ 18, the pelvis and
        // the trunk to themselves, the fictitious links (1, 2, inside the joints) to none.
        let mirror = r.mirror_links().unwrap();
        let mm = |n: usize| mirror[n - 1].map(|k| k + 1);
        for (a, b) in [(3, 27), (6, 24), (9, 21), (12, 18)] {
            assert_eq!((mm(a), mm(b)), (Some(b), Some(a)), "links {a}, {b}");
        }
        for n in [15, 30, 48] {
            assert_eq!(mm(n), Some(n));
        }
        for n in [1, 2, 4, 5, 7, 8] {
            assert_eq!(mm(n), None);
        }
        // The builder's roles are paper_roles() plus the mirror map.
        let mut p = paper_roles();
        p.mirror = r.mirror.clone();
        assert_eq!(&p, r);
    }
}
