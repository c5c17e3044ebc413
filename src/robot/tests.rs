//! Tests of the joint-role map and the re-rooting (no Pinocchio needed; the comparison with it is
//! `scripts/check_urdf_pinocchio.py`).

use super::*;
use crate::dynamics::{Data, center_of_mass, forward_kinematics, rnea};
use crate::model::{Actuator, Model, paper_humanoid};
use crate::spatial::V3;
use crate::urdf::{ImportOptions, import, to_urdf};

/// The built-in body's export, imported.
fn paper() -> (Model, Imported) {
    let m = paper_humanoid().with_actuators(|_| Actuator::None).unwrap();
    let imp = import(&to_urdf(&m, "h"), "paper.urdf", &ImportOptions::default()).unwrap();
    (m, imp)
}

const PAPER_MAP: &str = include_str!("../../assets/robots/halfstep-paper.toml");

fn vecs(n: usize, k: usize) -> Vec<f64> {
    (0..n)
        .map(|i| (0.3 + (i * 13 + k * 7) as f64 * 0.77).sin() * 0.4)
        .collect()
}

#[test]
fn the_paper_map_checks_against_the_export() {
    let (m, imp) = paper();
    let map = RobotMap::parse(PAPER_MAP, "halfstep-paper.toml", &imp).unwrap();
    assert_eq!(map.zmp_x.index, 27);
    assert_eq!(map.zmp_y.index, 29);
    let nums = |v: &[SignedJoint]| v.iter().map(|j| j.index + 1).collect::<Vec<_>>();
    assert_eq!(nums(&map.perturbed), vec![9, 15, 16, 22]);
    assert_eq!(map.table1.len(), 3);
    assert_eq!(nums(&map.table1[0]), vec![7, 13]);
    assert_eq!(nums(&map.fuzzy), vec![7, 9, 13, 15, 28, 30]);
    // The map's sole polygons are the built-in body's.
    let foot = &m.links[m.support_foot[0]];
    assert_eq!(map.right.sole_polygon_m.len(), foot.sole_m.len());
    for (p, s) in map.right.sole_polygon_m.iter().zip(&foot.sole_m) {
        assert!(
            (p[0] - s.x).abs() < 1e-9 && (p[1] - s.y).abs() < 1e-9,
            "{p:?} {s:?}"
        );
    }
    assert!(!map.right.polygon_from_geometry);
}

#[test]
fn bad_maps_name_file_line_and_key() {
    let (_, imp) = paper();
    let cases = [
        (
            PAPER_MAP.replace("knee = \"-j10_r_knee_pitch\"", "knee = \"-no_such_joint\""),
            "legs.right.knee: joint `no_such_joint` is not a joint of paper.urdf; expected one of its revolute or continuous joints",
        ),
        (
            PAPER_MAP.replace("zmp_y = \"j30_lumbar_roll", "zmp_y = \"j28_lumbar_pitch"),
            "trunk.zmp_y: joint `j28_",
        ),
        (
            PAPER_MAP.replace("sole = \"l24_foot_l\"", "sole = \"l99_nothing\""),
            "legs.left.sole: link `l99_nothing` is not a link of paper.urdf",
        ),
        (
            PAPER_MAP.replace("[trunk]", "[trunk]\nextra = 1"),
            "unknown field `extra`",
        ),
    ];
    for (text, want) in cases {
        let e = RobotMap::parse(&text, "m.toml", &imp)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("m.toml:") && e.contains(want),
            "got  {e}\nwant {want}"
        );
        assert!(!e.contains('\n'));
    }
    // Two roles: the line is the second use.
    let text = PAPER_MAP.replace("zmp_y = \"j30_lumbar_roll", "zmp_y = \"j28_lumbar_pitch");
    let e = RobotMap::parse(&text, "m.toml", &imp)
        .unwrap_err()
        .to_string();
    let line = text.lines().position(|l| l.starts_with("zmp_y")).unwrap() + 1;
    assert!(
        e.starts_with(&format!("m.toml:{line}: trunk.zmp_y: ")),
        "{e}"
    );
    assert!(e.contains("already has the role `trunk.zmp_x`"), "{e}");
    // A sole with no geometry and no polygon.
    let text: String = PAPER_MAP
        .lines()
        .filter(|l| !l.starts_with("sole_polygon_m") && !l.starts_with("  ["))
        .map(|l| format!("{l}\n"))
        .collect();
    let e = RobotMap::parse(&text, "m.toml", &imp)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("legs.right.sole: link `l06_foot_r` has no collision box, sphere or cylinder"),
        "{e}"
    );
}

/// Re-rooted at the support foot it already stood on, the export is the built-in body with the
/// toes hanging from the foot: with the toe joints still, joints 7–54 carry the same torques and
/// the ground reaction is the same.
#[test]
fn rerooted_at_the_support_foot_matches_the_builtin_body() {
    let (m, imp) = paper();
    let rr = reroot(&imp, "l06_foot_r", None).unwrap();
    assert_eq!(rr.model.nv(), m.nv() + 3);
    assert!((rr.model.total_mass_kg - m.total_mass_kg).abs() < 1e-12);
    let n = m.nv();
    let (mut q, mut v, mut a) = (vecs(n, 1), vecs(n, 2), vecs(n, 3));
    for x in [&mut q, &mut v, &mut a] {
        for e in x.iter_mut().take(6) {
            *e = 0.0;
        }
    }
    let mut d0 = Data::new(&m);
    let t0 = rnea(&m, &mut d0, &q, &v, &a).to_vec();
    let mm = &rr.model;
    let mut d1 = Data::new(mm);
    let t1 = rnea(
        mm,
        &mut d1,
        &rr.to_rerooted(&q),
        &rr.to_rerooted(&v),
        &rr.to_rerooted(&a),
    )
    .to_vec();
    let t1 = rr.from_rerooted(&t1);
    let worst = (6..n).map(|i| (t0[i] - t1[i]).abs()).fold(0.0, f64::max);
    assert!(worst < 1e-10, "{worst:e}");
    // The ground frame sits at the foot link's origin: move the moment there.
    let o = rr.ground_in_root.p;
    let w0 = d0.root_wrench;
    let n0 = w0.n - o.cross(w0.f);
    let w1 = d1.root_wrench;
    assert!((w0.f - w1.f).norm() < 1e-10, "{:?} {:?}", w0.f, w1.f);
    assert!((n0 - w1.n).norm() < 1e-10, "{n0:?} {:?}", w1.n);
}

/// Re-rooted at the swing foot (the whole body reversed): every body keeps its pose relative to
/// the others, the map's roles and soles land on the right links, and the ground reaction is
/// the rate of change of momentum minus gravity.
#[test]
fn rerooted_at_the_other_foot_is_the_same_body() {
    let (_, imp) = paper();
    let map = RobotMap::parse(PAPER_MAP, "halfstep-paper.toml", &imp).unwrap();
    let rr = reroot(&imp, "l24_foot_l", Some(&map)).unwrap();
    let mm = &rr.model;
    let n = imp.model.nv();
    assert_eq!(mm.nv(), n + 3);
    assert_eq!(mm.links[2].name, "l24_foot_l");
    assert_eq!(mm.links[mm.pelvis].name, imp.root_link);
    assert!(!mm.links[2].sole_m.is_empty());
    assert!(!mm.links[mm.swing_foot[0]].sole_m.is_empty());
    // The left sole is on the ground in the new world at q = 0.
    let mut d = Data::new(mm);
    forward_kinematics(mm, &mut d, &vec![0.0; mm.nv()]);
    for p in &mm.links[2].sole_m {
        assert!(d.o_m_i[2].point(*p).z.abs() < 1e-12);
    }
    // Relative poses at a random posture.
    let q = vecs(n, 4);
    let qn = rr.to_rerooted(&q);
    assert_eq!(rr.from_rerooted(&qn), q);
    let mut di = Data::new(&imp.model);
    forward_kinematics(&imp.model, &mut di, &q);
    forward_kinematics(mm, &mut d, &qn);
    let body_pose = |k: usize| -> crate::spatial::Se3 {
        // The new link k's imported body, in the imported root frame.
        match rr.link_source[k].unwrap() {
            Some(i) => di.o_m_i[i],
            None => crate::spatial::Se3::IDENTITY,
        }
    };
    let s_new = d.o_m_i[2].compose(&rr.link_frame[2].inverse());
    let s_old = body_pose(2);
    for k in 2..mm.nv() {
        let new_rel = s_new
            .inverse()
            .compose(&d.o_m_i[k].compose(&rr.link_frame[k].inverse()));
        let old_rel = s_old.inverse().compose(&body_pose(k));
        let e = (new_rel.p - old_rel.p).norm()
            + (0..3)
                .map(|c| (new_rel.r.col(c) - old_rel.r.col(c)).norm())
                .sum::<f64>();
        assert!(e < 1e-12, "link {k} {}: {e:e}", mm.links[k].name);
    }
    // Ground reaction = m (c̈ − g), c̈ from central differences of the CoM along q + v t + a t²/2.
    let v = rr.to_rerooted(&vecs(n, 5));
    let a = rr.to_rerooted(&vecs(n, 6));
    let at = |t: f64| -> Vec<f64> {
        (0..mm.nv())
            .map(|i| qn[i] + v[i] * t + 0.5 * a[i] * t * t)
            .collect()
    };
    let h = 1e-4;
    let c = |t: f64, d: &mut Data| center_of_mass(mm, d, &at(t));
    let cdd = (c(h, &mut d) - c(0.0, &mut d) * 2.0 + c(-h, &mut d)) * (1.0 / (h * h));
    rnea(mm, &mut d, &qn, &v, &a);
    let f = d.root_wrench.f;
    let want = (cdd - mm.gravity) * mm.total_mass_kg;
    assert!((f - want).norm() < 1e-3 * want.norm(), "{f:?} vs {want:?}");
    // Statically the reaction carries the weight and its moment puts the ZMP under the CoM.
    let zero = vec![0.0; mm.nv()];
    rnea(mm, &mut d, &qn, &zero, &zero);
    let w = d.root_wrench;
    let com = center_of_mass(mm, &mut d, &qn);
    assert!((w.f - V3::new(0.0, 0.0, 9.81 * mm.total_mass_kg)).norm() < 1e-9);
    assert!((w.n - com.cross(w.f)).norm() < 1e-9);
}

/// The re-rooted model's roles: the ground joints held, the map's legs with the support leg the
/// one standing on the sole, the compensators; no mirror map yet, so the code that needs one
/// (the support exchange's `walk::Reroot`) and, without a map, the legs' users return
/// `Error::MissingRole`; an unrooted tree has no ground joints to pivot.
#[test]
fn rerooted_roles_come_from_the_map() {
    let (_, imp) = paper();
    let map = RobotMap::parse(PAPER_MAP, "halfstep-paper.toml", &imp).unwrap();
    let rr = reroot(&imp, "l24_foot_l", Some(&map)).unwrap();
    let (mm, r) = (&rr.model, &rr.model.roles);
    let name = |i: usize| mm.joints[i].name.as_str();
    assert_eq!(r.ground().unwrap(), [0, 1, 2]);
    assert_eq!(r.held.iter().collect::<Vec<_>>(), vec![0, 1, 2]);
    let (s, w) = (r.support_leg().unwrap(), r.swing_leg().unwrap());
    assert_eq!(
        [s.hip_pitch, s.knee, s.ankle_pitch, s.ankle_roll].map(name),
        [
            "j18_l_hip_pitch",
            "j19_l_knee_pitch",
            "j24_l_ankle_pitch",
            "j22_l_ankle_roll"
        ]
    );
    assert_eq!(name(s.hip_yaw.unwrap()), "j17_l_hip_yaw");
    assert_eq!(name(w.hip_roll), "j15_r_hip_roll");
    assert_eq!(name(r.support_hip().unwrap()), "j18_l_hip_pitch");
    assert_eq!(
        r.compensators.unwrap().map(name),
        ["j28_lumbar_pitch", "j30_lumbar_roll"]
    );
    assert!(r.trunk.iter().all(|&i| mm.joints[i].role == Role::Trunk));
    assert_eq!(r.trunk.len(), 21);
    let missing = |e: crate::error::Error| matches!(e, crate::error::Error::MissingRole { .. });
    assert!(missing(crate::walk::Reroot::new(mm).unwrap_err()));
    assert!(mm.with_ground_pivot(V3::new(0.01, 0.0, 0.0)).is_ok());
    let bare = reroot(&imp, "l24_foot_l", None).unwrap();
    assert!(missing(bare.model.roles.swing_leg().unwrap_err()));
    assert!(missing(
        crate::boundary::pattern_joints(&bare.model.roles).unwrap_err()
    ));
    assert!(missing(imp.model.with_ground_pivot(V3::ZERO).unwrap_err()));
}

#[test]
fn an_srdf_posture_is_read_by_name_and_its_errors_name_the_line() {
    let srdf = r#"<robot name="r">
  <group_state name="half_sitting" group="all">
    <joint name="root_joint" value="0. 0. 1.0 0. 0. 0. 1." />
    <joint name="arm_left_4_joint" value="-0.525366" />
    <joint name="torso_2_joint" value="0.006761" />
  </group_state>
  <group_state name="zero" group="all"/>
</robot>"#;
    let p = super::srdf_posture(srdf, "r.srdf", "half_sitting").unwrap();
    assert_eq!(
        p,
        vec![
            ("arm_left_4_joint".to_string(), -0.525366),
            ("torso_2_joint".to_string(), 0.006761)
        ]
    );
    let e = super::srdf_posture(srdf, "r.srdf", "standing")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("r.srdf") && e.contains("half_sitting, zero"),
        "{e}"
    );
    let bad = srdf.replace("-0.525366", "abc");
    let e = super::srdf_posture(&bad, "r.srdf", "half_sitting")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("r.srdf:4") && e.contains("arm_left_4_joint"),
        "{e}"
    );
}
