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
