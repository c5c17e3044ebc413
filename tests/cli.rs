//! The headless command line end to end: outputs, JSON keys, and bad input (exit 2, one line).

use std::io::Write;
use std::process::{Command, Output, Stdio};

fn halfstep(args: &[&str], stdin: Option<&str>) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_halfstep"));
    c.args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    let mut child = c.spawn().unwrap();
    if let Some(s) = stdin {
        child.stdin.take().unwrap().write_all(s.as_bytes()).unwrap();
    } else {
        drop(child.stdin.take());
    }
    child.wait_with_output().unwrap()
}

fn json(o: &Output) -> serde_json::Value {
    assert!(
        o.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).unwrap()
}

fn assert_bad(o: &Output, needle: &str) {
    assert_eq!(
        o.status.code(),
        Some(2),
        "stdout {}",
        String::from_utf8_lossy(&o.stdout)
    );
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(e.trim().lines().count(), 1, "one line expected: {e}");
    assert!(e.contains(needle), "{e} should mention {needle}");
    assert!(!e.contains("panicked"));
}

#[test]
fn dynamics_round_trip_and_static_zmp() {
    let zeros = vec![0.0; 54];
    let state = serde_json::json!({"q": zeros, "v": zeros, "a": zeros}).to_string();
    let v = json(&halfstep(&["dynamics"], Some(&state)));
    for k in ["tau", "a", "com", "root_wrench", "zmp"] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    let fz = v["root_wrench"]["force"][2].as_f64().unwrap();
    assert!((fz - 75.0 * 9.81).abs() < 1e-9);
    let (zx, cx) = (v["zmp"][0].as_f64().unwrap(), v["com"][0].as_f64().unwrap());
    assert!((zx - cx).abs() < 1e-9);
    // Forward dynamics of the inverse-dynamics torques gives back a = 0.
    let tau: Vec<f64> = v["tau"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let state = serde_json::json!({"q": zeros, "v": zeros, "tau": tau}).to_string();
    let w = json(&halfstep(&["dynamics"], Some(&state)));
    for a in w["a"].as_array().unwrap() {
        assert!(a.as_f64().unwrap().abs() < 1e-8);
    }
}

#[test]
fn dynamics_bad_input_names_the_field() {
    assert_bad(
        &halfstep(&["dynamics"], Some("{\"q\": [1, 2], \"v\": [], \"a\": []}")),
        "`q`",
    );
    assert_bad(&halfstep(&["dynamics"], Some("not json")), "invalid JSON");
    let zeros = vec![0.0; 54];
    let s = serde_json::json!({"q": zeros, "v": zeros}).to_string();
    assert_bad(&halfstep(&["dynamics"], Some(&s)), "`a` or `tau`");
    let mut q: Vec<serde_json::Value> = zeros.iter().map(|&x| serde_json::json!(x)).collect();
    q[7] = serde_json::json!("x");
    let s = serde_json::json!({"q": q, "v": zeros, "a": zeros}).to_string();
    assert_bad(&halfstep(&["dynamics"], Some(&s)), "joint 8");
    // Finite but so large that the torques overflow: an error naming the input, not `null`.
    let mut v = zeros.clone();
    v[20] = 1e200;
    let s = serde_json::json!({"q": zeros, "v": v, "a": zeros}).to_string();
    assert_bad(
        &halfstep(&["dynamics"], Some(&s)),
        "field `v`[20] = 1e200: the dynamics overflow",
    );
}

/// `weld`: the closed-chain forward dynamics of a welded link. Standing still under the
/// gravity-compensating torques the weld carries nothing and nothing accelerates; the weld's
/// bad input names its field.
#[test]
fn dynamics_weld_at_rest_and_its_bad_input() {
    let zeros = vec![0.0; 54];
    let state = serde_json::json!({"q": zeros, "v": zeros, "a": zeros}).to_string();
    let tau = json(&halfstep(&["dynamics"], Some(&state)))["tau"].clone();
    let held: Vec<usize> = (0..6).collect();
    let toes = 26; // toes_l, moved by joint 27
    let s = serde_json::json!({"q": zeros, "v": zeros, "tau": tau,
        "weld": {"link": toes, "held": held}})
    .to_string();
    let v = json(&halfstep(&["dynamics"], Some(&s)));
    for a in v["weld"]["a"].as_array().unwrap() {
        assert!(a.as_f64().unwrap().abs() < 1e-8, "{a}");
    }
    for f in v["weld"]["wrench"]["force"].as_array().unwrap() {
        assert!(f.as_f64().unwrap().abs() < 1e-6, "{f}");
    }
    let bad = |weld: serde_json::Value, want: &str| {
        let s = serde_json::json!({"q": zeros, "v": zeros, "tau": zeros, "weld": weld}).to_string();
        assert_bad(&halfstep(&["dynamics"], Some(&s)), want);
    };
    bad(
        serde_json::json!({"link": 99, "held": []}),
        "field `weld.link`",
    );
    bad(
        serde_json::json!({"link": 3, "held": [70]}),
        "field `weld.held`[0]",
    );
    bad(serde_json::json!({"link": 3}), "field `weld.held`");
    bad(
        serde_json::json!({"link": 3, "held": [], "x": 1}),
        "field `weld.x`",
    );
    // A weld whose every joint is held has no free chain: refused, not a NaN.
    bad(
        serde_json::json!({"link": 2, "held": [0, 1, 2, 3, 4, 5]}),
        "field `weld`",
    );
}

#[test]
fn model_json_lists_54_joints_and_the_mass() {
    let v = json(&halfstep(&["model", "--json"], None));
    assert_eq!(v["joints"].as_array().unwrap().len(), 54);
    assert!((v["total_mass_kg"].as_f64().unwrap() - 75.0).abs() < 1e-9);
    assert!((v["standing_height_m"].as_f64().unwrap() - 1.75).abs() < 1e-9);
    assert_eq!(v["joints"][15]["name"], "j16_l_hip_roll");
}

#[test]
fn urdf_export_parses_back_with_the_same_inertias() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("halfstep-urdf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("h.urdf");
    let o = halfstep(&["export-urdf", "-o", p.to_str().unwrap()], None);
    assert!(o.status.success());
    let text = std::fs::read_to_string(&p).unwrap();
    let back = halfstep::urdf::from_urdf(&text, "h.urdf").unwrap();
    let orig = halfstep::model::paper_humanoid();
    assert_eq!(back.nv(), 54);
    for i in 0..54 {
        assert_eq!(back.joints[i].name, orig.joints[i].name);
        assert_eq!(back.joints[i].axis, orig.joints[i].axis);
        assert_eq!(back.parents[i], orig.parents[i]);
        let (a, b) = (&back.links[i].inertia, &orig.links[i].inertia);
        assert!((a.mass_kg - b.mass_kg).abs() < 1e-12);
        assert!((a.com_m - b.com_m).norm() < 1e-12);
        for r in 0..3 {
            for c in 0..3 {
                assert!((a.i_com.m[r][c] - b.i_com.m[r][c]).abs() < 1e-12);
            }
        }
        assert!((back.joints[i].placement.p - orig.joints[i].placement.p).norm() < 1e-12);
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn reference_run_and_compare_json_keys() {
    let r = json(&halfstep(&["reference", "--json"], None));
    for k in [
        "duration_s",
        "samples",
        "max_zmp_mismatch_mm",
        "trunk_range_deg",
        "scenario_hash",
        "halfstep_version",
    ] {
        assert!(r.get(k).is_some(), "reference: missing {k}");
    }
    assert!(r["max_zmp_mismatch_mm"].as_f64().unwrap() < 0.1);
    let v = json(&halfstep(&["run", "--controller", "fuzzy", "--json"], None));
    for k in [
        "balance_kept",
        "outcome",
        "zmp_dev_max_mm",
        "zmp_dev_rms_mm",
        "zmp_margin_min_mm",
        "final_joint_error_deg",
        "final_perturbed_joint_error_deg",
        "effort",
        "zmp_velocity_rms_mm_s",
        "scenario_hash",
        "halfstep_version",
    ] {
        assert!(v.get(k).is_some(), "run: missing {k}");
    }
    assert_eq!(v["balance_kept"], true);
    let c = json(&halfstep(&["compare", "--json"], None));
    // The claims that hold on the shipped scenario (README); the other two are reported, and
    // do not hold since the ZMP ringing was removed (issue 11).
    for k in ["both_balanced", "fuzzy_closer_final_posture"] {
        assert_eq!(c["claims"][k], true, "claim {k}");
    }
    for k in ["fuzzy_calmer_zmp", "fuzzy_smaller_effort"] {
        assert!(c["claims"][k].is_boolean(), "claim {k}");
    }
    assert!(c["pid"]["effort"].is_number() && c["fuzzy"]["effort"].is_number());
    // The ablation: baseline and zmp_only carry the same keys as the regulators' runs.
    let keys: Vec<&String> = c["pid"].as_object().unwrap().keys().collect();
    for run in ["baseline", "zmp_only", "fuzzy"] {
        let o = c[run]
            .as_object()
            .unwrap_or_else(|| panic!("compare: missing {run}"));
        assert_eq!(o.keys().collect::<Vec<_>>(), keys, "{run}");
    }
    assert_eq!(c["baseline"]["effort"], 0.0);
    for k in [
        "zmp_ringing_mm",
        "zmp_step_lag1",
        "capture_point_dev_max_mm",
        "capture_point_margin_min_mm",
        "capture_point_left_region_s",
        "capture_point_final_m",
        "perturbed_error_initial_deg",
        "perturbed_error_final_deg",
        "perturbed_error_diminishing",
    ] {
        assert!(c["fuzzy"].get(k).is_some(), "compare: missing {k}");
    }
}

#[test]
fn run_writes_csv_with_version_and_hash() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("halfstep-csv-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("run.csv");
    let o = halfstep(&["run", "--csv", p.to_str().unwrap()], None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&p).unwrap();
    let mut lines = text.lines();
    let first = lines.next().unwrap();
    assert!(first.contains(env!("CARGO_PKG_VERSION")) && first.contains("hash"));
    assert!(lines.next().unwrap().starts_with("t_s,zmp_x_m"));
    // Every sample from t = 0 to the end of the half-step (the swing foot's touch-down).
    let last: f64 = text
        .lines()
        .last()
        .and_then(|l| l.split(',').next())
        .and_then(|t| t.parse().ok())
        .unwrap();
    assert!(last > 0.2 && last <= 0.5, "{last}");
    assert_eq!(
        text.lines().count(),
        2 + (last / 0.001).round() as usize + 1
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_scenarios_and_arguments_exit_2() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("halfstep-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/paper-pid.toml"
    ))
    .unwrap();
    let p = dir.join("bad.toml");
    std::fs::write(&p, text.replace("zone_mm = 5.0", "zone_mm = -1.0")).unwrap();
    assert_bad(
        &halfstep(&["run", p.to_str().unwrap()], None),
        "control.zone_mm",
    );
    std::fs::write(&p, text.replace("[timing]", "[timing]\nbogus = 3")).unwrap();
    assert_bad(&halfstep(&["run", p.to_str().unwrap()], None), "bad.toml:");
    assert_bad(
        &halfstep(&["run", "--controller", "lqr"], None),
        "--controller",
    );
    assert_bad(
        &halfstep(&["run", "/nonexistent/s.toml"], None),
        "/nonexistent/s.toml",
    );
    // The sensor model and the boundary's amplitudes (issue 11).
    for (from, to, needle) in [
        (
            "zmp_cutoff_hz = 20.0",
            "zmp_cutoff_hz = 500.0",
            "sensing.zmp_cutoff_hz",
        ),
        (
            "zmp_cutoff_hz = 20.0",
            "zmp_cutoff_hz = -3.0",
            "sensing.zmp_cutoff_hz",
        ),
        (
            "zmp_delay_samples = 1",
            "zmp_delay_samples = -1",
            "bad.toml:",
        ),
    ] {
        std::fs::write(&p, text.replace(from, to)).unwrap();
        assert_bad(&halfstep(&["compare", p.to_str().unwrap()], None), needle);
    }
    std::fs::write(
        &p,
        text.replace("zmp_delay_samples = 1", "zmp_delay_samples = -1"),
    )
    .unwrap();
    assert_bad(
        &halfstep(&["run", p.to_str().unwrap()], None),
        "zmp_delay_samples",
    );
    for bad in ["", "2,1", "1,1", "x", "0,1"] {
        assert_bad(
            &halfstep(&["boundary", "--amplitudes", bad], None),
            "--amplitudes",
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn boundary_json_has_four_patterns_of_four_controllers() {
    let b = json(&halfstep(
        &["boundary", "--amplitudes", "0.5,5", "--json"],
        None,
    ));
    assert_eq!(b["amplitudes_deg"], serde_json::json!([0.5, 5.0]));
    let pats = b["patterns"].as_array().unwrap();
    assert_eq!(pats.len(), 4);
    assert_eq!(pats[0]["signs"], serde_json::json!([1.0, -1.0, 1.0, -1.0]));
    for p in pats {
        for c in ["baseline", "zmp_only", "pid", "fuzzy"] {
            let o = &p[c];
            assert!(
                o["balance_deg"].is_number() || o["balance_deg"].is_null(),
                "{c}"
            );
            assert!(
                o["small_deg"].is_number() || o["small_deg"].is_null(),
                "{c}"
            );
            assert_eq!(o["final_error_deg"].as_array().unwrap().len(), 2, "{c}");
        }
    }
    assert!(b["scenario_hash"].is_string() && b["halfstep_version"].is_string());
}

#[test]
fn bench_json_has_the_keys() {
    let v = json(&halfstep(&["bench", "--json", "--quick"], None));
    for k in [
        "rnea_ns",
        "aba_ns",
        "crba_ns",
        "forward_kinematics_ns",
        "com_ns",
        "zmp_ns",
        "sample_ns",
    ] {
        assert!(v[k].as_f64().unwrap() > 0.0, "{k}");
    }
}

/// The golden output of `compare --json` on the built-in scenario (issue 12: restructuring must
/// not change behaviour). Only `halfstep_version` may differ. Regenerate it — only when a change
/// of the results is intended, and say so in the commit — with
/// `halfstep compare --json > tests/golden/compare.json`.
#[test]
fn compare_json_matches_the_golden_file() {
    let strip = |s: &str| {
        let v = "\"halfstep_version\":\"";
        match s.find(v) {
            Some(i) => {
                let rest = &s[i + v.len()..];
                let end = rest.find('"').unwrap_or(0);
                format!("{}{}", &s[..i + v.len()], &rest[end..])
            }
            None => s.to_string(),
        }
    };
    let o = halfstep(&["compare", "--json"], None);
    assert!(o.status.success());
    let got = strip(String::from_utf8_lossy(&o.stdout).trim());
    let want = strip(include_str!("golden/compare.json").trim());
    assert_eq!(got, want, "compare --json changed: see the doc comment");
}

/// The masses `<mass value="…"/>` of a URDF, in the file's order.
fn urdf_masses(text: &str) -> Vec<f64> {
    text.split("<mass value=\"")
        .skip(1)
        .map(|t| t.split('"').next().unwrap().parse().unwrap())
        .collect()
}

#[test]
fn export_urdf_and_model_describe_the_scenarios_body() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("halfstep-body-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let paper = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/paper-pid.toml"
    ))
    .unwrap();
    let small = paper
        .replace("mass_kg = 75.0", "mass_kg = 60.0")
        .replace("height_m = 1.75", "height_m = 1.62");
    assert_ne!(small, paper);
    let sc = dir.join("small.toml");
    std::fs::write(&sc, small).unwrap();
    let sc = sc.to_str().unwrap();
    let urdf = dir.join("small.urdf");
    let o = halfstep(&["export-urdf", sc, "-o", urdf.to_str().unwrap()], None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let masses = urdf_masses(&std::fs::read_to_string(&urdf).unwrap());
    let m = json(&halfstep(&["model", sc, "--json"], None));
    let total = m["total_mass_kg"].as_f64().unwrap();
    assert!((total - 60.0).abs() < 1e-9, "{total}");
    let links: Vec<f64> = m["joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|j| j["link_mass_kg"].as_f64().unwrap())
        .filter(|&x| x > 0.0)
        .collect();
    assert_eq!(masses.len(), links.len());
    for (a, b) in masses.iter().zip(&links) {
        assert!((a - b).abs() <= 1e-12 * b.max(1.0), "{a} vs {b}");
    }
    // Without a scenario: the built-in 75 kg body, which the default export still writes.
    let o = halfstep(&["export-urdf"], None);
    let total: f64 = urdf_masses(&String::from_utf8_lossy(&o.stdout))
        .iter()
        .sum();
    let expected: f64 = masses.iter().sum::<f64>() * 75.0 / 60.0;
    assert!(
        (total - expected).abs() < 1e-6 * expected,
        "{total} vs {expected}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_csvs_carry_every_joints_velocity() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("halfstep-csv-v-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for cmd in ["run", "reference"] {
        let p = dir.join(format!("{cmd}.csv"));
        let o = halfstep(&[cmd, "--csv", p.to_str().unwrap()], None);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let text = std::fs::read_to_string(&p).unwrap();
        let mut lines = text.lines().filter(|l| !l.starts_with('#'));
        let head: Vec<&str> = lines.next().unwrap().split(',').collect();
        let rows: Vec<Vec<f64>> = lines
            .map(|l| {
                l.split(',')
                    .map(|x| x.parse().unwrap_or(f64::NAN))
                    .collect()
            })
            .collect();
        let col = |name: &str| {
            let k = head
                .iter()
                .position(|h| *h == name)
                .unwrap_or_else(|| panic!("{cmd}: {name}"));
            rows.iter().map(|r| r[k]).collect::<Vec<f64>>()
        };
        let t = col("t_s");
        // Each joint's q̇ column is the derivative of its q column (central differences, to
        // the O(dt²) of the difference over the whole run).
        for j in [9, 15, 28, 30] {
            let (q, v) = (col(&format!("q{j:02}_rad")), col(&format!("v{j:02}_rad_s")));
            let scale = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            assert!(scale > 1e-3, "{cmd}: joint {j} moves");
            for i in 1..t.len() - 1 {
                let d = (q[i + 1] - q[i - 1]) / (t[i + 1] - t[i - 1]);
                assert!(
                    (d - v[i]).abs() < 0.02 * scale,
                    "{cmd}: joint {j} at t = {}: {d} vs {}",
                    t[i],
                    v[i]
                );
            }
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}
