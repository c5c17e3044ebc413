//! Tests of the general importer: merging, axes, order, the root's mass, errors with lines, and
//! the round trip of the built-in model's export.

use super::*;
use crate::dynamics::{Data, center_of_mass, rnea};
use crate::model::{Actuator, paper_humanoid};
use crate::spatial::{M3, V3};

fn opts() -> ImportOptions {
    ImportOptions::default()
}

fn link(name: &str, mass: f64, com: &str, rpy: &str, diag: [f64; 3]) -> String {
    format!(
        "  <link name=\"{name}\"><inertial><origin xyz=\"{com}\" rpy=\"{rpy}\"/><mass value=\"{mass}\"/>\
         <inertia ixx=\"{}\" ixy=\"0.001\" ixz=\"0\" iyy=\"{}\" iyz=\"0\" izz=\"{}\"/></inertial></link>\n",
        diag[0], diag[1], diag[2]
    )
}

fn joint(
    name: &str,
    ty: &str,
    parent: &str,
    child: &str,
    xyz: &str,
    rpy: &str,
    axis: &str,
) -> String {
    format!(
        "  <joint name=\"{name}\" type=\"{ty}\"><parent link=\"{parent}\"/><child link=\"{child}\"/>\
         <origin xyz=\"{xyz}\" rpy=\"{rpy}\"/><axis xyz=\"{axis}\"/><limit lower=\"-1\" upper=\"2\" effort=\"1\" velocity=\"1\"/></joint>\n"
    )
}

fn robot(parts: &[String]) -> String {
    format!(
        "<?xml version=\"1.0\"?>\n<robot name=\"t\">\n{}</robot>\n",
        parts.concat()
    )
}

/// A small chain: base → (revolute) a → (fixed) a_tip, a → (revolute, tilted axis) b.
fn small(axis_b: &str) -> Vec<String> {
    vec![
        link("base", 3.0, "0 0 0.1", "0 0 0", [0.1, 0.2, 0.3]),
        link("a", 1.0, "0.1 0 0", "0.1 0.2 0.3", [0.01, 0.02, 0.03]),
        link("a_tip", 0.5, "0 0.05 0", "0 0 0", [0.001, 0.002, 0.003]),
        link("b", 2.0, "0 0 -0.2", "0 0 0", [0.04, 0.05, 0.06]),
        joint("ja", "revolute", "base", "a", "0 0.1 0", "0 0 0", "0 1 0"),
        joint(
            "jtip",
            "fixed",
            "a",
            "a_tip",
            "0.3 0 0",
            "0 0 1.5707963267948966",
            "0 0 0",
        ),
        joint("jb", "continuous", "a", "b", "0.2 0 0", "0.1 0 0", axis_b),
    ]
}

fn torques_by_name(m: &crate::model::Model, q: &[f64], v: &[f64], a: &[f64]) -> Vec<(String, f64)> {
    let mut d = Data::new(m);
    let t = rnea(m, &mut d, q, v, a).to_vec();
    let mut out: Vec<(String, f64)> = m.joints.iter().map(|j| j.name.clone()).zip(t).collect();
    out.sort_by(|x, y| x.0.cmp(&y.0));
    out
}

#[test]
fn merges_fixed_joints_with_the_parallel_axis_theorem() {
    let imp = import(&robot(&small("1 0 0")), "t.urdf", &opts()).unwrap();
    assert_eq!(imp.model.nv(), 2);
    assert_eq!(imp.merged.len(), 1);
    assert_eq!(imp.merged[0].into, "a");
    let a = imp.model.links[imp.joint_index("ja").unwrap()].inertia;
    // By hand: link a's inertia rotated by its inertial rpy, a_tip's moved by its joint.
    let ra = from_rpy([0.1, 0.2, 0.3]);
    let ia = M3 {
        m: [[0.01, 0.001, 0.0], [0.001, 0.02, 0.0], [0.0, 0.0, 0.03]],
    };
    let ia = ra.mul(&ia).mul(&ra.transpose());
    let rt = from_rpy([0.0, 0.0, std::f64::consts::FRAC_PI_2]);
    let it = M3 {
        m: [[0.001, 0.001, 0.0], [0.001, 0.002, 0.0], [0.0, 0.0, 0.003]],
    };
    let it = rt.mul(&it).mul(&rt.transpose());
    let ca = V3::new(0.1, 0.0, 0.0);
    let ct = V3::new(0.3, 0.0, 0.0) + rt.mul_v(V3::new(0.0, 0.05, 0.0));
    let c = (ca * 1.0 + ct * 0.5) * (1.0 / 1.5);
    let pa = |i: &M3, m: f64, r: V3| {
        let d = r - c;
        let mut o = *i;
        for p in 0..3 {
            for q in 0..3 {
                let dd = if p == q { d.dot(d) } else { 0.0 };
                o.m[p][q] += m * (dd - d.get(p) * d.get(q));
            }
        }
        o
    };
    let want = pa(&ia, 1.0, ca).add(&pa(&it, 0.5, ct));
    assert!((a.mass_kg - 1.5).abs() < 1e-15);
    assert!((a.com_m - c).norm() < 1e-15, "{:?}", a.com_m);
    for p in 0..3 {
        for q in 0..3 {
            assert!((a.i_com.m[p][q] - want.m[p][q]).abs() < 1e-15);
        }
    }
    // The merged link's frame is kept.
    let f = imp.link_frames["a_tip"];
    assert_eq!(f.body, imp.joint_index("ja"));
    assert!((f.in_body.p - V3::new(0.3, 0.0, 0.0)).norm() < 1e-15);
    // The root's mass is kept.
    assert!((imp.root_inertia.mass_kg - 3.0).abs() < 1e-15);
    assert!((imp.total_mass_kg() - 6.5).abs() < 1e-12);
}

#[test]
fn any_axis_turns_about_the_urdf_direction() {
    for (axis, want_sign) in [
        ("0 0.6 0.8", 1.0),
        ("0 -3 0", -1.0),
        ("1 1 1", 1.0),
        ("0.3 -0.1 -0.9", -1.0),
    ] {
        let imp = import(&robot(&small(axis)), "t.urdf", &opts()).unwrap();
        let jb = imp.joint_index("jb").unwrap();
        assert_eq!(imp.joints[jb].sign, want_sign, "{axis}");
        let u = imp.joints[jb].urdf_axis;
        assert!((u.norm() - 1.0).abs() < 1e-15);
        // R e_k = sign · u.
        let e = imp.model.joints[jb].axis.unit();
        assert!((imp.joints[jb].rotation.mul_v(e) - u * want_sign).norm() < 1e-15);
        // Link b's CoM turns about the URDF axis through the joint origin by the URDF angle.
        let th = 0.7;
        let mut q = vec![0.0; 2];
        q[jb] = want_sign * th;
        let m = &imp.model;
        let mut d = Data::new(m);
        crate::dynamics::forward_kinematics(m, &mut d, &q);
        let x = d.o_m_i[jb];
        let got = x.point(m.links[jb].inertia.com_m);
        let jo = Se3 {
            r: from_rpy([0.1, 0.0, 0.0]),
            p: V3::new(0.2, 0.1, 0.0),
        };
        let want = jo.point(M3::rotation(u, th).mul_v(V3::new(0.0, 0.0, -0.2)));
        assert!((got - want).norm() < 1e-14, "{axis}: {got:?} vs {want:?}");
        // Limits follow the sign (continuous: unbounded).
        assert!(m.joints[jb].limits_rad.0.is_infinite());
    }
}

#[test]
fn element_order_does_not_matter() {
    let parts = small("0 0.6 0.8");
    let a = import(&robot(&parts), "t.urdf", &opts()).unwrap();
    let mut rev = parts.clone();
    rev.reverse();
    let b = import(&robot(&rev), "t.urdf", &opts()).unwrap();
    assert_eq!(b.root_link, "base");
    let (q, v, acc) = ([0.3, -0.4], [1.0, 2.0], [-3.0, 0.5]);
    let perm = |imp: &Imported, x: [f64; 2]| {
        let mut o = [0.0; 2];
        for (k, n) in ["ja", "jb"].iter().enumerate() {
            o[imp.joint_index(n).unwrap()] = x[k];
        }
        o
    };
    let ta = torques_by_name(&a.model, &perm(&a, q), &perm(&a, v), &perm(&a, acc));
    let tb = torques_by_name(&b.model, &perm(&b, q), &perm(&b, v), &perm(&b, acc));
    for (x, y) in ta.iter().zip(&tb) {
        assert_eq!(x.0, y.0);
        assert!((x.1 - y.1).abs() < 1e-13, "{x:?} {y:?}");
    }
}

#[test]
fn mimic_joints_are_locked_at_their_offset() {
    let mut parts = small("1 0 0");
    parts.push(link("m", 1.0, "0.1 0 0", "0 0 0", [0.01, 0.01, 0.01]));
    parts.push(
        "  <joint name=\"jm\" type=\"revolute\"><parent link=\"b\"/><child link=\"m\"/>\
         <axis xyz=\"0 0 1\"/><mimic joint=\"jb\" multiplier=\"2\" offset=\"0.5\"/></joint>\n"
            .into(),
    );
    let imp = import(&robot(&parts), "t.urdf", &opts()).unwrap();
    assert_eq!(imp.model.nv(), 2);
    assert_eq!(imp.mimic.len(), 1);
    assert_eq!(imp.mimic[0].master, "jb");
    let f = imp.link_frames["m"];
    assert_eq!(f.body, imp.joint_index("jb"));
    let want = M3::rotation(V3::new(0.0, 0.0, 1.0), 0.5);
    // Link b's frame: jb's axis is x, so R = I and m's frame is the locked rotation.
    assert!(
        (f.in_body.r.mul_v(V3::new(1.0, 0.0, 0.0)) - want.mul_v(V3::new(1.0, 0.0, 0.0))).norm()
            < 1e-15
    );
}

#[test]
fn geometry_is_recorded_in_the_body_frame() {
    let mut parts = small("1 0 0");
    parts[2] = "  <link name=\"a_tip\"><collision><origin xyz=\"0 0 -0.05\"/><geometry><box size=\"0.2 0.1 0.02\"/></geometry></collision>\
                <visual><geometry><mesh filename=\"meshes/tip.stl\" scale=\"1 -1 1\"/></geometry></visual></link>\n"
        .into();
    let o = ImportOptions {
        base_dir: Some("/robots/t".into()),
        ..opts()
    };
    let imp = import(&robot(&parts), "t.urdf", &o).unwrap();
    let g = &imp.geometry[imp.joint_index("ja").unwrap()];
    assert_eq!(g.len(), 2);
    assert!(g[0].collision);
    assert!((g[0].origin.p - V3::new(0.3, 0.0, -0.05)).norm() < 1e-15);
    match &g[1].shape {
        GeometryShape::Mesh { path, scale, .. } => {
            assert_eq!(path, &std::path::PathBuf::from("/robots/t/meshes/tip.stl"));
            assert_eq!(*scale, V3::new(1.0, -1.0, 1.0));
        }
        s => panic!("{s:?}"),
    }
}

#[test]
fn package_paths_resolve_against_the_search_path() {
    let dir = std::env::temp_dir().join(format!("halfstep_pkg_{}", std::process::id()));
    std::fs::create_dir_all(dir.join("mypkg/meshes")).unwrap();
    let o = ImportOptions {
        package_path: vec![dir.clone()],
        ..opts()
    };
    assert_eq!(
        resolve_package("package://mypkg/meshes/a.stl", &o),
        Some(dir.join("mypkg/meshes/a.stl"))
    );
    assert_eq!(resolve_package("package://other/a.stl", &o), None);
    let mut parts = small("1 0 0");
    parts[0] = "<link name=\"base\">\n<visual><geometry>\n<mesh filename=\"package://nopkg/x.stl\"/></geometry></visual></link>\n".into();
    let e = import(&robot(&parts), "t.urdf", &o)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("t.urdf:5: link `base` <mesh>: `package://nopkg/x.stl`: package not found"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(dir);
}

/// Each bad input gives one line naming the file, the line and the element.
#[test]
fn bad_inputs_name_file_line_and_element() {
    let base = small("1 0 0");
    let with = |k: usize, s: String| {
        let mut p = base.clone();
        p[k] = s;
        robot(&p)
    };
    // Lines: 1 xml, 2 <robot>, 3.. one part per line.
    let cases: Vec<(String, &str)> = vec![
        (
            with(6, joint("jb", "continuous", "a", "b", "0 0 0", "0 0 0", "0 0 0")),
            "t.urdf:9: joint `jb`: axis `0 0 0` is zero: expected a direction",
        ),
        (
            with(6, joint("jb", "prismatic", "a", "b", "0 0 0", "0 0 0", "1 0 0")),
            "t.urdf:9: joint `jb`: type `prismatic`: the tree is revolute only",
        ),
        (
            with(6, joint("jb", "floating", "a", "b", "0 0 0", "0 0 0", "1 0 0")),
            "t.urdf:9: joint `jb`: type `floating`: the tree needs a fixed base (halfstep roots it at a sole)",
        ),
        (
            with(6, joint("jb", "planar", "a", "b", "0 0 0", "0 0 0", "1 0 0")),
            "t.urdf:9: joint `jb`: type `planar`: the tree needs a fixed base",
        ),
        (
            with(6, joint("jb", "revolute", "a", "nolink", "0 0 0", "0 0 0", "1 0 0")),
            "t.urdf:9: joint `jb`: child link `nolink` is not a <link> of this file",
        ),
        (
            with(6, joint("jb", "revolute", "a", "a_tip", "0 0 0", "0 0 0", "1 0 0")),
            "t.urdf:9: joint `jb`: link `a_tip` already has parent joint `jtip` (line 8); expected one parent per link",
        ),
        (
            with(6, joint("jb", "revolute", "a_tip", "nothing", "0 0 0", "0 0 0", "1 0 0")),
            "t.urdf:9: joint `jb`: child link `nothing` is not a <link> of this file",
        ),
        (
            // b loses its joint: a second root.
            with(6, "<!-- none -->\n".into()),
            "t.urdf:6: link `b`: a second root (no joint has it as child; the first is `base` at line 3); expected one tree",
        ),
        (
            // base becomes a's child: a → base closes a loop (b is left as the root).
            with(6, joint("jb", "revolute", "a", "base", "0 0 0", "0 0 0", "1 0 0")),
            "t.urdf:9: joint `jb`: closes a loop through link `base`; expected a tree",
        ),
        (
            // Every link a child: no root at all.
            robot(&[
                link("x", 1.0, "0 0 0", "0 0 0", [1.0, 1.0, 1.0]),
                link("y", 1.0, "0 0 0", "0 0 0", [1.0, 1.0, 1.0]),
                joint("jx", "revolute", "y", "x", "0 0 0", "0 0 0", "1 0 0"),
                joint("jy", "revolute", "x", "y", "0 0 0", "0 0 0", "1 0 0"),
            ]),
            "t.urdf:2: robot `t`: every link is some joint's child (a loop); expected one root link",
        ),
        (
            with(1, "  <link name=\"a\"><inertial><mass value=\"-1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>\n".into()),
            "t.urdf:4: link `a`: mass must be ≥ 0 kg, got -1",
        ),
        (
            with(1, link("base", 1.0, "0 0 0", "0 0 0", [1.0, 1.0, 1.0])),
            "t.urdf:4: link `base`: defined twice (first at line 3)",
        ),
    ];
    for (text, want) in cases {
        let e = import(&text, "t.urdf", &opts()).unwrap_err().to_string();
        assert!(e.starts_with(want), "got  {e}\nwant {want}");
        assert!(!e.contains('\n'), "{e}");
    }
    // A loop that leaves a root: c → d → c beside the tree.
    let mut p = base.clone();
    p.push(link("c", 1.0, "0 0 0", "0 0 0", [1.0, 1.0, 1.0]));
    p.push(link("d", 1.0, "0 0 0", "0 0 0", [1.0, 1.0, 1.0]));
    p.push(joint("jc", "revolute", "d", "c", "0 0 0", "0 0 0", "1 0 0"));
    p.push(joint("jd", "revolute", "c", "d", "0 0 0", "0 0 0", "1 0 0"));
    let e = import(&robot(&p), "t.urdf", &opts())
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("t.urdf:12: joint `jc`: closes a loop through link `c`; expected a tree"),
        "{e}"
    );
    // Malformed XML.
    let e = import("<robot><link name=\"a\"></robot>", "t.urdf", &opts())
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("t.urdf:1:"), "{e}");
}

/// The built-in model's export through the general importer: the same tree, the same RNEA.
#[test]
fn round_trip_of_the_builtin_export_gives_the_same_rnea() {
    let m = paper_humanoid().with_actuators(|_| Actuator::None).unwrap();
    let text = to_urdf(&m, "h");
    let imp = import(&text, "h.urdf", &opts()).unwrap();
    assert_eq!(imp.model.nv(), m.nv());
    assert_eq!(imp.root_inertia.mass_kg, 0.0);
    assert!(imp.merged.is_empty() && imp.mimic.is_empty());
    for (i, j) in m.joints.iter().enumerate() {
        // Same order, same axes (the export's order is parents first).
        assert_eq!(imp.model.joints[i].name, j.name);
        assert_eq!(imp.model.joints[i].axis, j.axis);
        assert_eq!(imp.joints[i].sign, 1.0);
    }
    let n = m.nv();
    let f = |k: usize, s: f64| {
        (0..n)
            .map(|i| ((i * 7 + k) as f64 * s).sin())
            .collect::<Vec<_>>()
    };
    let (q, v, a) = (f(1, 0.37), f(2, 1.3), f(3, 2.1));
    let mut d0 = Data::new(&m);
    let mut d1 = Data::new(&imp.model);
    let t0 = rnea(&m, &mut d0, &q, &v, &a).to_vec();
    let t1 = rnea(&imp.model, &mut d1, &q, &v, &a).to_vec();
    let mut worst = 0.0f64;
    for i in 0..n {
        worst = worst.max((t0[i] - t1[i]).abs());
    }
    let w =
        (d0.root_wrench.f - d1.root_wrench.f).norm() + (d0.root_wrench.n - d1.root_wrench.n).norm();
    assert!(worst <= 1e-12 && w <= 1e-12, "tau {worst:e}, wrench {w:e}");
    let c0 = center_of_mass(&m, &mut d0, &q);
    let c1 = center_of_mass(&imp.model, &mut d1, &q);
    assert!((c0 - c1).norm() < 1e-14);
    // The old reader still reads the export.
    assert_eq!(from_urdf(&text, "h.urdf").unwrap().nv(), n);
}

/// A `<mimic>` tag on a fixed joint (Talos's grippers) leaves it a plain fixed joint.
#[test]
fn mimic_on_a_fixed_joint_is_ignored() {
    let mut parts = small("1 0 0");
    parts[5] = "  <joint name=\"jtip\" type=\"fixed\"><parent link=\"a\"/><child link=\"a_tip\"/>\
                <origin xyz=\"0.3 0 0\"/><mimic joint=\"ja\" offset=\"0.7\"/></joint>\n"
        .into();
    let imp = import(&robot(&parts), "t.urdf", &opts()).unwrap();
    assert!(imp.mimic.is_empty());
    assert_eq!(imp.merged.len(), 1);
    assert_eq!(imp.link_frames["a_tip"].in_body.r, M3::IDENTITY);
}

/// Found by the `urdf` fuzz target (hour-long run, 2026-12-23): a robot named `&lt;l` in the input
/// was exported as `<robot name="<l">`, which does not parse. Names are escaped now.
#[test]
fn export_escapes_names_as_xml() {
    let m = paper_humanoid().with_actuators(|_| Actuator::None).unwrap();
    let text = to_urdf(&m, "<l & \"q\" 'r'>");
    assert!(text.contains("<robot name=\"&lt;l &amp; &quot;q&quot; &apos;r&apos;&gt;\">"));
    let doc = roxmltree::Document::parse(&text).unwrap();
    assert_eq!(
        doc.root_element().attribute("name"),
        Some("<l & \"q\" 'r'>")
    );
    import(&text, "h.urdf", &opts()).unwrap();
}

/// Found by the `urdf` fuzz target (a run meant for an hour, 2026-12-23, after 174 s and 791,475 inputs): a link
/// with a finite but huge CoM offset (1e308 m) merged by a fixed joint gave its body a
/// non-finite inertia (the parallel-axis term overflows). Refused now, naming the link's line.
#[test]
fn a_merged_link_whose_inertia_overflows_is_refused() {
    let text = r#"<robot name="r">
  <link name="base"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="a"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="tip"><inertial><origin xyz="0 1e308 0"/><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="j" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="f" type="fixed"><parent link="a"/><child link="tip"/></joint>
</robot>"#;
    let e = import(text, "h.urdf", &opts()).unwrap_err().to_string();
    assert!(e.starts_with("h.urdf:4"), "{e}");
    assert!(e.contains("link `tip`") && e.contains("not finite"), "{e}");
}

#[test]
fn a_locked_joint_is_merged_at_its_angle() {
    let text = robot(&small("0.3 -0.5 0.8"));
    let free = import(&text, "t.urdf", &opts()).unwrap();
    let theta = 0.7;
    let o = ImportOptions {
        locked: vec![("jb".into(), theta)],
        ..opts()
    };
    let locked = import(&text, "t.urdf", &o).unwrap();
    assert_eq!(free.model.nv(), 2);
    assert_eq!(locked.model.nv(), 1);
    assert!(locked.merged.iter().any(|m| m.name == "jb"));
    // Same mass and, at ja = 0.4, the same CoM as the free model at (0.4, θ).
    let (a, b) = (
        free.joint_index("ja").unwrap(),
        free.joint_index("jb").unwrap(),
    );
    let mut q = vec![0.0; 2];
    q[a] = 0.4;
    q[b] = theta * free.joints[b].sign;
    let c_free = center_of_mass(&free.model, &mut Data::new(&free.model), &q);
    let c_locked = center_of_mass(&locked.model, &mut Data::new(&locked.model), &[0.4]);
    assert!((free.model.total_mass_kg - locked.model.total_mass_kg).abs() < 1e-12);
    assert!(
        (c_free - c_locked).norm() < 1e-12,
        "{c_free:?} {c_locked:?}"
    );
    // A name the URDF lacks is refused, naming the file and the joint.
    let o = ImportOptions {
        locked: vec![("nope".into(), 0.0)],
        ..opts()
    };
    let e = import(&text, "t.urdf", &o).unwrap_err().to_string();
    assert!(e.contains("t.urdf") && e.contains("nope"), "{e}");
}
