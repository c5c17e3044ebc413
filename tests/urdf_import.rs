//! `halfstep import-urdf` end to end on small URDFs written into a temporary folder: the tree,
//! masses, merged and mimic joints, roles, the re-rooted dynamics, and the one-line errors (exit 2).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn exe() -> &'static str {
    env!("CARGO_BIN_EXE_halfstep")
}

fn tmp(tag: &str) -> PathBuf {
    let d = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("halfstep_urdf_{tag}_{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(args: &[&str]) -> Output {
    Command::new(exe())
        .arg("import-urdf")
        .args(args)
        .output()
        .unwrap()
}

fn link(name: &str, mass: f64, extra: &str) -> String {
    format!(
        "  <link name=\"{name}\"><inertial><origin xyz=\"0 0 -0.05\"/><mass value=\"{mass}\"/>\
         <inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial>{extra}</link>\n"
    )
}

fn joint(name: &str, ty: &str, parent: &str, child: &str, xyz: &str, axis: &str) -> String {
    format!(
        "  <joint name=\"{name}\" type=\"{ty}\"><parent link=\"{parent}\"/><child link=\"{child}\"/>\
         <origin xyz=\"{xyz}\"/><axis xyz=\"{axis}\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n"
    )
}

const FOOT_BOX: &str = "<collision><origin xyz=\"0.03 0 -0.05\"/><geometry><box size=\"0.2 0.1 0.02\"/></geometry></collision>";

/// A tiny biped: pelvis, two 3-joint legs (hip roll, hip pitch, knee pitch, ankle pitch, ankle
/// roll), a torso with pitch and roll, a fixed head and a mimic joint.
fn biped() -> Vec<String> {
    let mut p = vec![link("pelvis", 5.0, "")];
    for (s, y) in [("r", "-0.1"), ("l", "0.1")] {
        let names = ["hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll"];
        let axes = ["1 0 0", "0 1 0", "0 1 0", "0 1 0", "1 0 0"];
        let off = [
            format!("0 {y} -0.1"),
            "0 0 0".into(),
            "0 0 -0.4".into(),
            "0 0 -0.4".into(),
            "0 0 0".into(),
        ];
        let mut parent = "pelvis".to_string();
        for k in 0..5 {
            let l = format!("{s}_{}_link", names[k]);
            let extra = if k == 4 { FOOT_BOX } else { "" };
            p.push(link(&l, 1.0, extra));
            p.push(joint(
                &format!("{s}_{}", names[k]),
                "revolute",
                &parent,
                &l,
                &off[k],
                axes[k],
            ));
            parent = l;
        }
        p.push("  <link name=\"".to_string() + s + "_sole\"/>\n");
        p.push(joint(
            &format!("{s}_sole_fix"),
            "fixed",
            &parent,
            &format!("{s}_sole"),
            "0 0 -0.06",
            "0 0 0",
        ));
    }
    p.push(link("torso_1", 3.0, ""));
    p.push(joint(
        "torso_pitch",
        "revolute",
        "pelvis",
        "torso_1",
        "0 0 0.1",
        "0 1 0",
    ));
    p.push(link("torso_2", 10.0, ""));
    p.push(joint(
        "torso_roll",
        "revolute",
        "torso_1",
        "torso_2",
        "0 0 0",
        "-1 0 0",
    ));
    p.push(link("head", 2.0, ""));
    p.push(joint(
        "neck_fix", "fixed", "torso_2", "head", "0 0 0.5", "0 0 0",
    ));
    p.push(link("finger", 0.1, ""));
    p.push(
        "  <joint name=\"finger_j\" type=\"revolute\"><parent link=\"head\"/><child link=\"finger\"/>\
         <axis xyz=\"0 0 1\"/><mimic joint=\"torso_pitch\" offset=\"0.2\"/></joint>\n"
            .into(),
    );
    p
}

fn robot(parts: &[String]) -> String {
    format!(
        "<?xml version=\"1.0\"?>\n<robot name=\"biped\">\n{}</robot>\n",
        parts.concat()
    )
}

const MAP: &str = r#"perturbed = ["r_ankle_roll", "-l_hip_roll"]
table1 = [["r_ankle_pitch", "torso_pitch"]]
fuzzy = ["r_ankle_pitch"]

[legs.right]
hip_roll = "r_hip_roll"
hip_pitch = "r_hip_pitch"
knee = "r_knee"
ankle_pitch = "r_ankle_pitch"
ankle_roll = "r_ankle_roll"
sole = "r_sole"

[legs.left]
hip_roll = "l_hip_roll"
hip_pitch = "l_hip_pitch"
knee = "l_knee"
ankle_pitch = "l_ankle_pitch"
ankle_roll = "l_ankle_roll"
sole = "l_sole"

[trunk]
zmp_x = "torso_pitch"
zmp_y = "-torso_roll"
"#;

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

/// The error of a failed run: exit 2, one line `halfstep: …`.
fn one_line_error(o: &Output) -> String {
    assert_eq!(
        o.status.code(),
        Some(2),
        "stdout {}",
        String::from_utf8_lossy(&o.stdout)
    );
    let e = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(e.trim_end().lines().count(), 1, "{e}");
    assert!(e.starts_with("halfstep: "), "{e}");
    e.trim_end().to_string()
}

#[test]
fn prints_the_tree_masses_and_roles() {
    let d = tmp("tree");
    let urdf = write(&d, "biped.urdf", &robot(&biped()));
    let map = write(&d, "biped.toml", MAP);
    let o = run(&[&urdf, "--map", &map]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        out.contains("12 movable joints, root link `pelvis`"),
        "{out}"
    );
    assert!(
        out.contains("└ r_hip_roll  axis (1.000, 0.000, 0.000) → +x  parent pelvis"),
        "{out}"
    );
    assert!(
        out.contains("torso_roll  axis (-1.000, 0.000, 0.000) → −x"),
        "{out}"
    );
    assert!(out.contains("[legs.right.knee]"), "{out}");
    assert!(out.contains("[trunk.zmp_y (−)]"), "{out}");
    assert!(out.contains("total mass 30.100 kg"), "{out}");
    assert!(out.contains("neck_fix : head into torso_2"), "{out}");
    assert!(
        out.contains("finger_j (follows torso_pitch ×1) locked at 0.2 rad"),
        "{out}"
    );
    assert!(
        out.contains("right sole `r_sole`: 4 points (from the collision geometry)"),
        "{out}"
    );
    let _ = std::fs::remove_dir_all(d);
}

#[test]
fn json_and_the_rerooted_dynamics() {
    let d = tmp("json");
    let urdf = write(&d, "biped.urdf", &robot(&biped()));
    let map = write(&d, "biped.toml", MAP);
    let o = run(&[&urdf, "--map", &map, "--sole", "r_sole", "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["joint_names"].as_array().unwrap().len(), 12);
    assert_eq!(v["rerooted"]["nv"], 15);
    let poly = v["soles"]["right"]["polygon_m"].as_array().unwrap();
    assert_eq!(poly.len(), 4);
    // Static: the ground carries the weight, under the CoM.
    let state = write(
        &d,
        "s.json",
        &serde_json::json!({"q": vec![0.0; 12], "v": vec![0.0; 12], "a": vec![0.0; 12]})
            .to_string(),
    );
    let o = run(&[&urdf, "--sole", "r_sole", "--state", &state, "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let f = v["dynamics"]["ground_reaction"]["force"]
        .as_array()
        .unwrap();
    let fz = f[2].as_f64().unwrap();
    assert!((fz - 9.81 * 30.1).abs() < 1e-9, "{fz}");
    assert!(f[0].as_f64().unwrap().abs() < 1e-12);
    // A state of the wrong length: one line naming the file and the field.
    let bad = write(&d, "bad.json", r#"{"q": [0], "v": [0], "a": [0]}"#);
    let e = one_line_error(&run(&[
        &urdf, "--sole", "r_sole", "--state", &bad, "--json",
    ]));
    assert!(
        e.contains("bad.json: field `q`: expected 12 numbers"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(d);
}

#[test]
fn bad_urdfs_exit_2_with_one_line() {
    let d = tmp("bad");
    let base = biped();
    let find = |name: &str| {
        base.iter()
            .position(|s| s.contains(&format!("name=\"{name}\"")))
            .unwrap()
    };
    // Line of part k: 1 xml, 2 robot, then one part per line.
    let line = |k: usize| k + 3;
    let mut cases: Vec<(Vec<String>, String)> = Vec::new();
    let mut p = base.clone();
    let k = find("torso_pitch");
    p[k] = "<!-- cut -->\n".into();
    cases.push((p, "link `torso_1`: a second root".into()));
    let mut p = base.clone();
    p[k] = joint(
        "torso_pitch",
        "floating",
        "pelvis",
        "torso_1",
        "0 0 0",
        "1 0 0",
    );
    cases.push((
        p,
        format!("biped.urdf:{}: joint `torso_pitch`: type `floating`: the tree needs a fixed base (halfstep roots it at a sole)", line(k)),
    ));
    let mut p = base.clone();
    p[k] = joint(
        "torso_pitch",
        "prismatic",
        "pelvis",
        "torso_1",
        "0 0 0",
        "1 0 0",
    );
    cases.push((
        p,
        format!(
            "biped.urdf:{}: joint `torso_pitch`: type `prismatic`: the tree is revolute only",
            line(k)
        ),
    ));
    let mut p = base.clone();
    p[k] = joint(
        "torso_pitch",
        "revolute",
        "head",
        "torso_1",
        "0 0 0",
        "1 0 0",
    );
    cases.push((p, "closes a loop".into()));
    let mut p = base.clone();
    p[k] = joint(
        "torso_pitch",
        "revolute",
        "pelvis",
        "torso_x",
        "0 0 0",
        "1 0 0",
    );
    cases.push((
        p,
        format!(
            "biped.urdf:{}: joint `torso_pitch`: child link `torso_x` is not a <link> of this file",
            line(k)
        ),
    ));
    let mut p = base.clone();
    p[k] = joint(
        "torso_pitch",
        "revolute",
        "pelvis",
        "torso_1",
        "0 0 0",
        "0 0 0",
    );
    cases.push((
        p,
        format!(
            "biped.urdf:{}: joint `torso_pitch`: axis `0 0 0` is zero",
            line(k)
        ),
    ));
    let mut p = base.clone();
    let h = find("head");
    p[h] = "  <link name=\"head\"><visual><geometry><mesh filename=\"package://no_pkg/head.stl\"/></geometry></visual></link>\n".into();
    cases.push((
        p,
        format!(
            "biped.urdf:{}: link `head` <mesh>: `package://no_pkg/head.stl`: package not found",
            line(h)
        ),
    ));
    for (parts, want) in cases {
        let urdf = write(&d, "biped.urdf", &robot(&parts));
        let e = one_line_error(&run(&[&urdf]));
        assert!(e.contains(&want), "got  {e}\nwant {want}");
    }
    let _ = std::fs::remove_dir_all(d);
}

#[test]
fn bad_maps_exit_2_with_one_line() {
    let d = tmp("badmap");
    let urdf = write(&d, "biped.urdf", &robot(&biped()));
    let line_of = |text: &str, pat: &str| text.lines().position(|l| l.contains(pat)).unwrap() + 1;
    let cases = [
        (
            MAP.replace("knee = \"r_knee\"", "knee = \"r_shin\""),
            "knee = \"r_shin\"",
            "legs.right.knee: joint `r_shin` is not a joint of",
        ),
        (
            MAP.replace("zmp_y = \"-torso_roll\"", "zmp_y = \"r_knee\""),
            "zmp_y = \"r_knee\"",
            "trunk.zmp_y: joint `r_knee` already has the role `legs.right.knee`",
        ),
        (
            MAP.replace("sole = \"l_sole\"", "sole = \"torso_1\""),
            "sole = \"torso_1\"",
            "legs.left.sole: link `torso_1` has no collision box, sphere or cylinder (meshes are not loaded) and the map gives no `sole_polygon_m`; expected one of them",
        ),
        (
            MAP.replace("fuzzy = [\"r_ankle_pitch\"]", "fuzzy = [\"finger_j\"]"),
            "fuzzy = [",
            "fuzzy[0]: joint `finger_j` is a mimic joint, locked at its offset",
        ),
        (
            MAP.replace(
                "fuzzy = [\"r_ankle_pitch\"]",
                "fuzzy = [\"r_ankle_pitch\"]\nlegz = 1",
            ),
            "legz = 1",
            "unknown field `legz`",
        ),
    ];
    for (text, at, want) in cases {
        let map = write(&d, "m.toml", &text);
        let e = one_line_error(&run(&[&urdf, "--map", &map]));
        let prefix = format!("halfstep: {}:{}: ", map, line_of(&text, at));
        assert!(
            e.starts_with(&prefix) && e.contains(want),
            "got  {e}\nwant {prefix}…{want}"
        );
    }
    let _ = std::fs::remove_dir_all(d);
}
