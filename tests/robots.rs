//! Real humanoids (issue 23): PAL Robotics' Talos and the Unitree G1 from example-robot-data
//! 6.0.0, imported with the joint-role maps of `assets/robots/` and re-rooted at the right sole.
//! The robot files are fetched, not shipped: `.ci/run` downloads the example-robot-data wheel from
//! PyPI and unpacks the two robots' URDFs (not their meshes) into a temporary folder named by
//! `HALFSTEP_ROBOTS_DIR` (the wheel's `share/example-robot-data/robots`); each robot keeps its
//! own licence there. Without that variable the test prints a SKIPPED line, unless
//! `HALFSTEP_REQUIRE_ROBOTS=1` (CI) makes a missing folder a failure.
//!
//! What is checked, against numbers that do not come from halfstep: the total masses
//! (Pinocchio's on the same files: 90.272 and 33.341 kg), the movable joint counts, Talos's box
//! sole found from its collision box (0.21 × 0.13 m, PAL's foot); and, on the re-rooted tree with the sole held, Newton's law for the
//! whole body: at rest the ground reaction is m·g straight up through the CoM; at a random state
//! its force is m (c̈ − g), with c̈ from the CoM at three postures along the motion (central
//! difference).

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

const G: f64 = 9.81;

/// The robots folder, or None (skip) where it is not set and not required.
fn robots_dir() -> Option<PathBuf> {
    match std::env::var_os("HALFSTEP_ROBOTS_DIR") {
        Some(d) => Some(PathBuf::from(d)),
        None if std::env::var("HALFSTEP_REQUIRE_ROBOTS").as_deref() == Ok("1") => {
            panic!("HALFSTEP_ROBOTS_DIR is not set (HALFSTEP_REQUIRE_ROBOTS=1)")
        }
        None => {
            eprintln!(
                "SKIPPED: set HALFSTEP_ROBOTS_DIR to example-robot-data's robots folder (see .ci/run)"
            );
            None
        }
    }
}

fn import(urdf: &Path, map: &str, sole: &str, state: Option<&Path>) -> Value {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_halfstep"));
    cmd.arg("import-urdf")
        .arg(urdf)
        .arg("--map")
        .arg(root.join(map))
        .args(["--sole", sole, "--json"]);
    if let Some(s) = state {
        cmd.arg("--state").arg(s);
    }
    let out = cmd.output().expect("runs halfstep");
    assert!(
        out.status.success(),
        "import-urdf {}: {}",
        urdf.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON")
}

fn arr(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// A small deterministic generator (no dependency): uniform in [-1, 1).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

/// The ground reaction (force, torque about the world origin) and CoM at a state.
fn dynamics(
    urdf: &Path,
    map: &str,
    sole: &str,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> ([f64; 3], [f64; 3], [f64; 3]) {
    let dir = std::env::temp_dir().join(format!("halfstep-robots-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join(format!("{sole}.json"));
    let s = serde_json::json!({ "q": q, "v": v, "a": a });
    std::fs::write(&f, s.to_string()).unwrap();
    let d = import(urdf, map, sole, Some(&f));
    let st = &d["dynamics"];
    let g = |x: &Value| -> [f64; 3] {
        let v = arr(x);
        [v[0], v[1], v[2]]
    };
    (
        g(&st["ground_reaction"]["force"]),
        g(&st["ground_reaction"]["torque"]),
        g(&st["com"]),
    )
}

fn check_robot(urdf: &Path, map: &str, sole: &str, mass_kg: f64, movable: usize) {
    let d = import(urdf, map, sole, None);
    let m = d["total_mass_kg"].as_f64().unwrap();
    assert!((m - mass_kg).abs() < 1e-3, "{}: mass {m}", urdf.display());
    let n = d["joints"].as_array().unwrap().len();
    assert_eq!(n, movable, "{}: movable joints", urdf.display());
    // At rest: the ground carries the weight, straight up through the CoM.
    let zero = vec![0.0; n];
    let (f, t, c) = dynamics(urdf, map, sole, &zero, &zero, &zero);
    let w = m * G;
    assert!(
        f[0].abs() < 1e-9 * w && f[1].abs() < 1e-9 * w,
        "horizontal force at rest {f:?}"
    );
    assert!(
        (f[2] - w).abs() < 1e-9 * w,
        "vertical force {} vs m g {w}",
        f[2]
    );
    // Torque about the origin of a vertical force through c: (c_y F, −c_x F, 0).
    let want = [c[1] * f[2], -c[0] * f[2], 0.0];
    for k in 0..3 {
        assert!(
            (t[k] - want[k]).abs() < 1e-8 * w,
            "torque {t:?} vs {want:?}"
        );
    }
    // Moving: F = m (c̈ − g), c̈ by a central difference of the CoM along q(s) = q + v s + a s²/2.
    let mut rng = Lcg(23);
    let q: Vec<f64> = (0..n).map(|_| 0.2 * rng.next()).collect();
    let v: Vec<f64> = (0..n).map(|_| 0.5 * rng.next()).collect();
    let a: Vec<f64> = (0..n).map(|_| 2.0 * rng.next()).collect();
    let (f, _, _) = dynamics(urdf, map, sole, &q, &v, &a);
    let h = 1e-3;
    let at = |s: f64| -> [f64; 3] {
        let qs: Vec<f64> = (0..n)
            .map(|j| q[j] + v[j] * s + 0.5 * a[j] * s * s)
            .collect();
        dynamics(urdf, map, sole, &qs, &zero, &zero).2
    };
    let (cm, c0, cp) = (at(-h), at(0.0), at(h));
    for k in 0..3 {
        let cdd = (cp[k] - 2.0 * c0[k] + cm[k]) / (h * h);
        let want = m * (cdd + if k == 2 { G } else { 0.0 });
        assert!(
            (f[k] - want).abs() < 1e-3 * w,
            "{}: force {k} = {} vs m (c̈ − g) = {want}",
            urdf.display(),
            f[k]
        );
    }
}

#[test]
fn talos_and_g1_import_and_stand_on_their_sole() {
    let Some(dir) = robots_dir() else { return };
    let talos = dir.join("talos_data/robots/talos_reduced_box.urdf");
    check_robot(
        &talos,
        "assets/robots/talos.toml",
        "right_sole_link",
        90.272,
        32,
    );
    // Talos's box sole from the collision box of talos_reduced_box.urdf: the map without its
    // polygons (they are there for talos_reduced.urdf, whose foot is a mesh).
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("assets/robots/talos.toml")).unwrap();
    let no_poly: String = text
        .lines()
        .filter(|l| !l.starts_with("sole_polygon_m"))
        .map(|l| format!("{l}\n"))
        .collect();
    let map = std::env::temp_dir().join(format!("halfstep-talos-{}.toml", std::process::id()));
    std::fs::write(&map, no_poly).unwrap();
    let d = import(&talos, map.to_str().unwrap(), "right_sole_link", None);
    assert_eq!(d["soles"]["right"]["from_geometry"], true, "{}", d["soles"]);
    let poly: Vec<Vec<f64>> = d["soles"]["right"]["polygon_m"]
        .as_array()
        .unwrap()
        .iter()
        .map(arr)
        .collect();
    let span = |k: usize| {
        let (lo, hi) = poly
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
                (l.min(p[k]), h.max(p[k]))
            });
        hi - lo
    };
    assert!(
        (span(0) - 0.21).abs() < 1e-6 && (span(1) - 0.13).abs() < 1e-6,
        "{poly:?}"
    );
    let g1 = dir.join("g1_description/urdf/g1_29dof_rev_1_0.urdf");
    check_robot(
        &g1,
        "assets/robots/unitree-g1.toml",
        "right_ankle_roll_link",
        33.341,
        29,
    );
}

/// `halfstep ARGS` with the robots folder on ROS_PACKAGE_PATH (how the robot scenarios find
/// their `package://` URDFs).
fn halfstep(dir: &Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_halfstep"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("ROS_PACKAGE_PATH", dir)
        .args(args)
        .output()
        .expect("runs halfstep")
}

fn ok_json(out: std::process::Output, what: &str) -> Value {
    assert!(
        out.status.success(),
        "{what}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON")
}

/// The stdout of a run that must succeed (else its stderr in the failure).
fn ok_stdout(out: std::process::Output) -> String {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8")
}

/// A fresh scratch folder of this test process.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("halfstep-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `scenarios/talos-pid.toml`'s text with its map named by an absolute path (so that a copy
/// anywhere finds it) and `extra` lines added to its `[model]`.
fn talos_scenario(extra: &str) -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("scenarios/talos-pid.toml")).unwrap();
    let map = root.join("assets/robots/talos.toml");
    let rel = "\"../assets/robots/talos.toml\"";
    assert!(text.contains(rel));
    text.replace(rel, &format!("{:?}{extra}", map.display().to_string()))
}

/// The numbers of a TOML array line `"KEY" = [a, b, …]` or `KEY = […]` in `text`.
fn toml_row(text: &str, key: &str) -> Vec<f64> {
    let line = text
        .lines()
        .find(|l| l.split('=').next().map(str::trim) == Some(key))
        .unwrap_or_else(|| panic!("no line {key}"));
    let inner = line.split_once('[').unwrap().1.split_once(']').unwrap().0;
    inner
        .split(',')
        .map(|x| x.trim().parse().unwrap())
        .collect()
}

/// Issue 23 item 4: the paper's experiment on Talos and the G1, each with the gait that
/// `halfstep design-gait` designs for its size (the scenario holds what it printed, unedited).
#[test]
fn the_paper_experiment_runs_on_talos_and_g1() {
    let Some(dir) = robots_dir() else { return };
    // Talos's support hip roll compensates (its trunk has no roll), so nine leg joints are
    // prescribed there; the G1's waist pitch and roll compensate, as the paper's lumbar joints.
    for (sc, joints, legs) in [
        ("scenarios/talos-pid.toml", 35, 9),
        ("scenarios/g1-pid.toml", 32, 10),
    ] {
        // The shipped gait is the design command's output (printed to 3 decimals).
        let out = halfstep(&dir, &["design-gait", sc]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let printed = String::from_utf8(out.stdout).unwrap();
        assert!(String::from_utf8_lossy(&out.stderr).contains(&format!("({joints} joints")));
        let file = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(sc)).unwrap();
        let keys: Vec<&str> = printed
            .lines()
            .filter(|l| l.starts_with('"'))
            .map(|l| l.split('"').nth(1).unwrap())
            .collect();
        assert_eq!(keys.len(), legs, "{sc}: the prescribed leg joints");
        for k in keys {
            let (a, b) = (
                toml_row(&printed, &format!("\"{k}\"")),
                toml_row(&file, &format!("\"{k}\"")),
            );
            assert_eq!(a, b, "{sc}: gait.joints_deg.{k} is not the design's");
        }
        for k in ["x_m", "y_m"] {
            assert_eq!(
                toml_row(&printed, k),
                toml_row(&file, k),
                "{sc}: zmp_reference.{k}"
            );
        }
        // The semi-inverse method meets the ZMP path with the map's compensators.
        let r = ok_json(halfstep(&dir, &["reference", sc, "--json"]), sc);
        let mismatch = r["max_zmp_mismatch_mm"].as_f64().unwrap();
        assert!(mismatch < 1e-6, "{sc}: ZMP mismatch {mismatch} mm");
        let c = ok_json(halfstep(&dir, &["compare", sc, "--json"]), sc);
        let rms = |k: &str| c[k]["zmp_dev_rms_mm"].as_f64().unwrap();
        // What was measured (findings page): Δu_ZMP brings the ZMP closer than u_ref alone; the
        // paper's four keep the ZMP in the sole; and, as on the paper body, no controller keeps
        // the capture point in the reachable region.
        assert!(
            rms("zmp_only") < rms("baseline"),
            "{sc}: {} vs {}",
            rms("zmp_only"),
            rms("baseline")
        );
        for k in ["baseline", "zmp_only", "pid", "fuzzy", "capture_step"] {
            assert!(
                c[k]["capture_point_left_region_s"].is_number(),
                "{sc} {k}: {}",
                c[k]
            );
        }
        for k in ["baseline", "zmp_only", "pid", "fuzzy"] {
            assert_eq!(c[k]["balance_kept"], true, "{sc} {k}: {}", c[k]["outcome"]);
        }
    }
}

/// Talos's trunk has a yaw, not a roll: as the lateral compensator the semi-inverse method
/// cannot use it (the finding the scenario's comment states); the support hip roll works.
#[test]
fn talos_trunk_yaw_cannot_compensate_the_lateral_zmp() {
    let Some(dir) = robots_dir() else { return };
    let tmp = scratch("talos-yaw");
    let text = talos_scenario("");
    let yaw = text.replace("compensating = [17, 8]", "compensating = [17, 16]");
    assert_ne!(yaw, text);
    let (a, b) = (tmp.join("yaw.toml"), tmp.join("yaw-designed.toml"));
    std::fs::write(&a, yaw).unwrap();
    // The hip roll is prescribed again (designed), torso_1 compensates.
    let (a, b) = (a.to_str().unwrap(), b.to_str().unwrap());
    ok_stdout(halfstep(&dir, &["design-gait", a, "-o", b]));
    assert!(
        std::fs::read_to_string(b)
            .unwrap()
            .contains("leg_right_2_joint")
    );
    let out = halfstep(&dir, &["reference", b]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("trunk falls over"),
        "{err}"
    );
    std::fs::remove_dir_all(&tmp).ok();
}

/// Issue 23 item 5 (its fallback): the viewer draws an imported robot. Its meshes are not loaded;
/// the re-rooted model gets capsules and boxes from its joints and soles, so an offscreen
/// screenshot shows a body (before, only the ZMP markers were drawn: under 1000 dark pixels).
#[cfg(feature = "gui")]
#[test]
fn the_viewer_draws_a_robot() {
    let Some(dir) = robots_dir() else { return };
    let tmp = scratch("robot-shot");
    for sc in ["scenarios/talos-pid.toml", "scenarios/g1-pid.toml"] {
        let png = tmp.join("shot.png");
        let out = halfstep(
            &dir,
            &[
                "screenshot",
                sc,
                "--time",
                "0.2",
                "-o",
                png.to_str().unwrap(),
            ],
        );
        let err = String::from_utf8_lossy(&out.stderr);
        if !out.status.success() && err.contains("adapter") {
            assert!(
                std::env::var("HALFSTEP_REQUIRE_ADAPTER").as_deref() != Ok("1"),
                "HALFSTEP_REQUIRE_ADAPTER=1 but: {err}"
            );
            eprintln!("SKIPPED (no graphics adapter): {err}");
            return;
        }
        assert!(out.status.success(), "{sc}: {err}");
        let img = image::open(&png).unwrap().to_rgb8();
        let dark = img
            .pixels()
            .filter(|p| p.0.iter().map(|&c| c as u32).sum::<u32>() < 300)
            .count();
        assert!(dark > 10_000, "{sc}: {dark} dark pixels: no body drawn");
    }
    std::fs::remove_dir_all(&tmp).ok();
}

/// The five controllers' walk metrics of `sc` unperturbed (its four pattern joints at 0).
fn unperturbed_walks(dir: &Path, sc: &str, joints: [&str; 4]) -> Vec<Value> {
    let zero = joints.map(|j| format!("perturbation.offsets_deg.{j}=0"));
    let tmp = scratch(&format!("walk-{}", joints[0]));
    let lines = tmp.join("walk.jsonl");
    let mut args = vec!["sweep", sc, "-o", lines.to_str().unwrap()];
    args.extend(["--controllers", "baseline,zmp_only,pid,fuzzy,capture_step"]);
    for z in &zero {
        args.extend(["--param", z.as_str()]);
    }
    ok_stdout(halfstep(dir, &args));
    let text = std::fs::read_to_string(&lines).unwrap();
    std::fs::remove_dir_all(&tmp).ok();
    text.lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

/// Walking on with a robot (issue 19 on issue 23's Talos): the support exchange re-roots Talos at
/// each landing sole through its links' mirror map (by name). What was measured: unperturbed,
/// `capture_step` walks the four half-steps and the paper's four fall at step 3 (the trunk tilts
/// 45°); under the paper's pattern at 5° the two checked here fall in step 2.
#[test]
fn talos_walks_on_with_capture_step() {
    let Some(dir) = robots_dir() else { return };
    let sc = "scenarios/talos-walk-pid.toml";
    let rows = unperturbed_walks(
        &dir,
        sc,
        [
            "leg_right_6_joint",
            "leg_right_2_joint",
            "leg_left_2_joint",
            "leg_left_6_joint",
        ],
    );
    assert_eq!(rows.len(), 5);
    for r in &rows {
        let m = r.get("metrics").unwrap_or(r);
        let c = r["controller"].as_str().unwrap();
        if c == "capture_step" {
            assert_eq!(m["steps_completed"], 4, "{c}: {}", m["outcome"]);
            assert_eq!(m["fell"], false, "{c}: {}", m["outcome"]);
        } else {
            assert_eq!(m["fell"], true, "{c}: {}", m["outcome"]);
            assert_eq!(m["fall_step"], 3, "{c}: {}", m["outcome"]);
        }
    }
    // Perturbed (the scenario's own 5° of the paper's pattern).
    for c in ["pid", "capture_step"] {
        let r = ok_json(halfstep(&dir, &["run", sc, "--controller", c, "--json"]), c);
        assert_eq!(r["fell"], true, "{c}: {}", r["outcome"]);
        assert_eq!(r["fall_step"], 2, "{c}: {}", r["outcome"]);
    }
}

/// Walking on with the G1: the mirror re-rooting is exact enough for every exchange (it failed
/// its own check at the second one before the mirror plane left the reversed chain out).
/// Measured: unperturbed, `capture_step` walks the four half-steps; the paper's four complete two
/// and step 3's swing foot does not land.
#[test]
fn the_g1_walks_on_with_capture_step() {
    let Some(dir) = robots_dir() else { return };
    let rows = unperturbed_walks(
        &dir,
        "scenarios/g1-walk-pid.toml",
        [
            "right_ankle_roll_joint",
            "right_hip_roll_joint",
            "left_hip_roll_joint",
            "left_ankle_roll_joint",
        ],
    );
    assert_eq!(rows.len(), 5);
    for r in &rows {
        let m = r.get("metrics").unwrap_or(r);
        let c = r["controller"].as_str().unwrap();
        let out = m["outcome"].as_str().unwrap();
        assert!(!out.contains("support exchange failed"), "{c}: {out}");
        let done = if c == "capture_step" { 4 } else { 2 };
        assert_eq!(m["steps_completed"], done, "{c}: {out}");
    }
}

/// Bad input in a robot's scenario (issue 23): a package that does not resolve, a joint name the
/// robot lacks, a joint number beyond it → one line naming the scenario file and the field; exit 2.
#[test]
fn a_robot_scenarios_bad_input_names_its_file_and_field() {
    let Some(dir) = robots_dir() else { return };
    let text = talos_scenario("");
    let tmp = scratch("robot-bad");
    for (k, (from, to, field, says)) in [
        (
            "package://talos_data/",
            "package://talos_datx/",
            "model.urdf",
            "ROS_PACKAGE_PATH",
        ),
        (
            "\"leg_left_6_joint\" = -5.0",
            "\"leg_left_7_joint\" = -5.0",
            "perturbation.offsets_deg.\"leg_left_7_joint\"",
            "no joint of the model is named",
        ),
        (
            "compensating = [17, 8]",
            "compensating = [17, 99]",
            "gait.compensating",
            "not in 1..=35",
        ),
    ]
    .into_iter()
    .enumerate()
    {
        assert!(text.contains(from), "{from}");
        let f = tmp.join(format!("bad{k}.toml"));
        std::fs::write(&f, text.replace(from, to)).unwrap();
        let out = halfstep(&dir, &["run", f.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        for w in [f.to_str().unwrap(), field, says] {
            assert!(err.contains(w), "{w} not in: {err}");
        }
    }
    std::fs::remove_dir_all(&tmp).ok();
}

/// An SRDF posture (issue 23 item 1): with `model.srdf` and `model.posture = "half_sitting"`,
/// `design-gait` holds Talos's arms, head and trunk in PAL's half-sitting posture through the
/// half-step (constant keyframes, in the URDF's angles: the arms are not on the reversed chain), and
/// the experiment runs on it.
#[test]
fn an_srdf_posture_holds_the_joints_off_the_legs() {
    let Some(dir) = robots_dir() else { return };
    let text = talos_scenario(
        "\nsrdf = \"package://talos_data/srdf/talos.srdf\"\nposture = \"half_sitting\"",
    );
    let tmp = scratch("srdf");
    let (a, b) = (tmp.join("hs.toml"), tmp.join("hs-designed.toml"));
    std::fs::write(&a, text).unwrap();
    let (a, b) = (a.to_str().unwrap(), b.to_str().unwrap());
    let printed = ok_stdout(halfstep(&dir, &["design-gait", a]));
    // half_sitting: arm_left_4_joint -0.525366 rad; the compensating torso_2 is solved, not held.
    let arm = toml_row(&printed, "\"arm_left_4_joint\"");
    assert_eq!(arm.len(), 11);
    assert!(
        arm.iter()
            .all(|v| (v - (-0.525366f64).to_degrees()).abs() < 1e-3),
        "{arm:?}"
    );
    assert!(!printed.contains("\"torso_2_joint\""), "{printed}");
    ok_stdout(halfstep(&dir, &["design-gait", a, "-o", b]));
    let c = ok_json(halfstep(&dir, &["compare", b, "--json"]), "compare");
    for k in ["baseline", "zmp_only", "pid", "fuzzy"] {
        assert_eq!(c[k]["balance_kept"], true, "{k}: {}", c[k]["outcome"]);
    }
    // A state the SRDF lacks: one line naming the file and the states it has.
    let bad = std::fs::read_to_string(a)
        .unwrap()
        .replace("half_sitting", "standing");
    std::fs::write(a, bad).unwrap();
    let out = halfstep(&dir, &["design-gait", a]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("talos.srdf") && err.contains("half_sitting"),
        "{err}"
    );
    std::fs::remove_dir_all(&tmp).ok();
}

/// `model.lock` (issue 23 item 1): Talos's head joints locked at the SRDF posture are merged into
/// the torso (two joints fewer, the same mass and CoM), the experiment's result is the same, and
/// locking a joint the map gives a role is refused with the map's line.
#[test]
fn locked_joints_are_merged_and_a_mapped_one_is_refused() {
    let Some(dir) = robots_dir() else { return };
    let srdf = "\nsrdf = \"package://talos_data/srdf/talos.srdf\"\nposture = \"half_sitting\"";
    let tmp = scratch("lock");
    let (free, locked, bad) = (tmp.join("f.toml"), tmp.join("l.toml"), tmp.join("b.toml"));
    std::fs::write(&free, talos_scenario(srdf)).unwrap();
    let lock = format!("{srdf}\nlock = [\"head_1_joint\", \"head_2_joint\"]");
    std::fs::write(&locked, talos_scenario(&lock)).unwrap();
    let lock_arm = format!("{srdf}\nlock = [\"arm_left_5_joint\"]");
    std::fs::write(&bad, talos_scenario(&lock_arm)).unwrap();
    let (free, locked, bad) = (
        free.to_str().unwrap(),
        locked.to_str().unwrap(),
        bad.to_str().unwrap(),
    );
    let mf = ok_json(halfstep(&dir, &["model", free, "--json"]), "model");
    let ml = ok_json(halfstep(&dir, &["model", locked, "--json"]), "model");
    let n = |m: &Value| m["joints"].as_array().expect("joints").len();
    assert_eq!(n(&mf), n(&ml) + 2);
    let num = |m: &Value, k: &str| m[k].as_f64().unwrap_or_else(|| panic!("{k}: {m}"));
    assert!((num(&mf, "total_mass_kg") - num(&ml, "total_mass_kg")).abs() < 1e-9);
    for k in 0..3 {
        let (a, b) = (mf["com_m"][k].as_f64(), ml["com_m"][k].as_f64());
        assert!(
            (a.unwrap() - b.unwrap()).abs() < 1e-9,
            "com {k}: {a:?} {b:?}"
        );
    }
    let rf = ok_json(halfstep(&dir, &["run", free, "--json"]), "run");
    let rl = ok_json(halfstep(&dir, &["run", locked, "--json"]), "run");
    assert_eq!(rf["outcome"], rl["outcome"]);
    let out = halfstep(&dir, &["model", bad]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("talos.toml:") && err.contains("arm_left_5_joint") && err.contains("fixed"),
        "{err}"
    );
}
