//! `reference`, `run`, `compare`: the paper's experiment from a scenario.

use super::CliResult;
use super::core::write_atomic;
use anyhow::Context;
use halfstep::gait;
use halfstep::model::NJ;
use halfstep::scenario::Scenario;
use serde_json::json;
use std::fmt::Write;
use std::path::Path;
use std::time::Instant;

/// Loads the scenario at `path`, or the built-in paper scenario.
pub fn load_scenario(path: Option<&Path>) -> CliResult<Scenario> {
    match path {
        Some(p) => Ok(Scenario::load(p)?),
        None => Ok(Scenario::paper()),
    }
}

/// `halfstep reference [SCENARIO] [--csv FILE] [--json]`.
pub fn reference_cmd(path: Option<&Path>, csv: Option<&Path>, json_out: bool) -> CliResult {
    let sc = load_scenario(path)?;
    let t0 = Instant::now();
    let model = sc.build_model()?;
    let r = gait::reference(&sc, &model).context("reference motion")?;
    let elapsed = t0.elapsed().as_secs_f64();
    let mismatch_mm = r.max_zmp_mismatch_m() * 1e3;
    let trunk: Vec<(usize, f64, f64)> = sc
        .gait
        .compensating
        .iter()
        .map(|&j| {
            let (lo, hi) = r.range(j - 1);
            (j, lo.to_degrees(), hi.to_degrees())
        })
        .collect();
    let trunk_range = [
        trunk.iter().map(|x| x.1).fold(f64::INFINITY, f64::min),
        trunk.iter().map(|x| x.2).fold(f64::NEG_INFINITY, f64::max),
    ];
    if let Some(p) = csv {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "# halfstep {} reference, scenario {} hash {}",
            env!("CARGO_PKG_VERSION"),
            sc.name,
            sc.hash()
        );
        let mut head = String::from("t_s");
        for j in 1..=NJ {
            let _ = write!(head, ",q{j:02}_rad");
        }
        head.push_str(",zmp_ref_x_m,zmp_ref_y_m,zmp_x_m,zmp_y_m,com_x_m,com_y_m,com_z_m");
        let _ = writeln!(s, "{head}");
        for i in 0..r.len {
            let _ = write!(s, "{:.6}", r.time(i));
            for j in 0..NJ {
                let _ = write!(s, ",{:.9e}", r.q[i * NJ + j]);
            }
            let (zr, z, c) = (r.zmp_ref[i], r.zmp[i], r.com[i]);
            let _ = writeln!(
                s,
                ",{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e}",
                zr[0], zr[1], z[0], z[1], c.x, c.y, c.z
            );
        }
        write_atomic(p, s.as_bytes())?;
    }
    let duration = r.time(r.len - 1);
    if json_out {
        println!(
            "{}",
            json!({
                "halfstep_version": env!("CARGO_PKG_VERSION"), "scenario": sc.name, "scenario_hash": sc.hash(),
                "duration_s": duration, "samples": r.len, "max_zmp_mismatch_mm": mismatch_mm,
                "trunk_range_deg": trunk_range, "shooting_iterations": r.shooting_iterations, "solve_ms": elapsed * 1e3,
                "compensating": trunk.iter().map(|x| json!({"joint": x.0, "min_deg": x.1, "max_deg": x.2})).collect::<Vec<_>>(),
            })
        );
    } else {
        println!(
            "reference of {} ({} samples over {:.3} s, solved in {:.1} ms, {} shooting iterations)",
            sc.name,
            r.len,
            duration,
            elapsed * 1e3,
            r.shooting_iterations
        );
        println!("max ZMP mismatch {:.2e} mm", mismatch_mm);
        for (j, lo, hi) in &trunk {
            println!("trunk joint {j}: {lo:+.2} .. {hi:+.2} deg");
        }
    }
    Ok(())
}

use halfstep::metrics::{self, Metrics};
use halfstep::scenario::LocalKind;
use halfstep::sim::Simulation;
use std::sync::Arc;

/// Runs one regulator on a scenario; returns the simulation (with its recording) and metrics.
pub fn run_one(
    sc: &Scenario,
    model: &halfstep::model::Model,
    reference: Arc<gait::Reference>,
    local: LocalKind,
) -> CliResult<(Simulation, Metrics)> {
    let mut sim = Simulation::with_reference(sc, model.clone(), reference, local)?;
    sim.run()?;
    let perturbed = sc.perturbation.joint_indices();
    let m = metrics::metrics(model, &sim.recording, sc.control.zone_mm, &perturbed);
    Ok((sim, m))
}

/// `--controller`: `pid`, `fuzzy`, or the scenario's regulator when absent.
pub fn parse_local(s: Option<&str>, sc: &Scenario) -> CliResult<LocalKind> {
    match s {
        None => Ok(sc.control.local),
        Some("pid") => Ok(LocalKind::Pid),
        Some("fuzzy") => Ok(LocalKind::Fuzzy),
        Some(o) => anyhow::bail!("--controller: expected pid or fuzzy, got `{o}`"),
    }
}

fn metrics_json(m: &Metrics) -> serde_json::Value {
    serde_json::to_value(m).unwrap_or_default()
}

/// `halfstep run [SCENARIO] [--controller pid|fuzzy] [--csv FILE] [--json]`.
pub fn run_cmd(
    path: Option<&Path>,
    controller: Option<&str>,
    csv: Option<&Path>,
    json_out: bool,
) -> CliResult {
    let sc = load_scenario(path)?;
    let local = parse_local(controller, &sc)?;
    let model = sc.build_model()?;
    let reference = Arc::new(gait::reference(&sc, &model).context("reference motion")?);
    let (sim, m) = run_one(&sc, &model, reference, local)?;
    if let Some(p) = csv {
        write_atomic(
            p,
            sim.recording.to_csv(&sc, 0..sim.recording.len()).as_bytes(),
        )?;
    }
    let name = match local {
        LocalKind::Pid => "pid",
        LocalKind::Fuzzy => "fuzzy",
    };
    if json_out {
        let mut v = metrics_json(&m);
        v["controller"] = json!(name);
        v["halfstep_version"] = json!(env!("CARGO_PKG_VERSION"));
        v["scenario"] = json!(sc.name);
        v["scenario_hash"] = json!(sc.hash());
        println!("{v}");
    } else {
        println!("{} with the {name} local regulator: {}", sc.name, m.outcome);
        print_metrics(&[(name, &m)]);
    }
    Ok(())
}

/// A labelled metric formatter.
pub type MetricRow = (&'static str, Box<dyn Fn(&Metrics) -> String>);

/// The metric rows shown by `run`, `compare` and `figures`' metrics.md, in order.
pub fn metric_rows() -> Vec<MetricRow> {
    vec![
        ("outcome", Box::new(|m: &Metrics| m.outcome.clone())),
        (
            "ZMP deviation max (mm)",
            Box::new(|m: &Metrics| format!("{:.2}", m.zmp_dev_max_mm)),
        ),
        (
            "ZMP deviation RMS (mm)",
            Box::new(|m: &Metrics| format!("{:.2}", m.zmp_dev_rms_mm)),
        ),
        (
            "  x max / RMS (mm)",
            Box::new(|m: &Metrics| {
                format!("{:.2} / {:.2}", m.zmp_dev_x_max_mm, m.zmp_dev_x_rms_mm)
            }),
        ),
        (
            "  y max / RMS (mm)",
            Box::new(|m: &Metrics| {
                format!("{:.2} / {:.2}", m.zmp_dev_y_max_mm, m.zmp_dev_y_rms_mm)
            }),
        ),
        (
            "time outside the zone (s)",
            Box::new(|m: &Metrics| format!("{:.3}", m.time_outside_zone_s)),
        ),
        (
            "least ZMP margin (mm)",
            Box::new(|m: &Metrics| format!("{:.1}", m.zmp_margin_min_mm)),
        ),
        (
            "final joint error, all (deg)",
            Box::new(|m: &Metrics| format!("{:.3}", m.final_joint_error_deg)),
        ),
        (
            "final joint error, perturbed (deg)",
            Box::new(|m: &Metrics| format!("{:.3}", m.final_perturbed_joint_error_deg)),
        ),
        (
            "final pelvis / head error (mm)",
            Box::new(|m: &Metrics| {
                format!(
                    "{:.1} / {:.1}",
                    m.final_pelvis_error_mm, m.final_head_error_mm
                )
            }),
        ),
        (
            "corrective effort (sum du^2 dt)",
            Box::new(|m: &Metrics| format!("{:.4}", m.effort)),
        ),
        (
            "ZMP velocity RMS (mm/s)",
            Box::new(|m: &Metrics| format!("{:.1}", m.zmp_velocity_rms_mm_s)),
        ),
        (
            "ZMP total variation (mm)",
            Box::new(|m: &Metrics| format!("{:.1}", m.zmp_total_variation_mm)),
        ),
        (
            "swing foot: touch-down (s) / lowest (mm)",
            Box::new(|m: &Metrics| {
                let t = m
                    .swing_touchdown_s
                    .map_or("none".into(), |t| format!("{t:.3}"));
                format!("{t} / {:.1}", m.swing_sole_min_mm)
            }),
        ),
    ]
}

fn print_metrics(cols: &[(&str, &Metrics)]) {
    let rows = metric_rows();
    let mut line = format!("{:<36}", "");
    for (n, _) in cols {
        let _ = write!(line, "{n:>28}");
    }
    println!("{line}");
    for (label, f) in rows {
        let mut line = format!("{label:<36}");
        for (_, m) in cols {
            let _ = write!(line, "{:>28}", f(m));
        }
        println!("{line}");
    }
}

/// `halfstep compare [SCENARIO] [--json]`.
pub fn compare_cmd(path: Option<&Path>, json_out: bool) -> CliResult {
    let sc = load_scenario(path)?;
    let model = sc.build_model()?;
    let reference = Arc::new(gait::reference(&sc, &model).context("reference motion")?);
    // The two runs are independent: one thread each.
    let (pid, fuzzy) = std::thread::scope(|s| {
        let r = Arc::clone(&reference);
        let (sc2, m2) = (&sc, &model);
        let h = s.spawn(move || run_one(sc2, m2, r, LocalKind::Pid).map(|x| x.1));
        let fuzzy = run_one(&sc, &model, Arc::clone(&reference), LocalKind::Fuzzy).map(|x| x.1);
        (
            h.join()
                .map_err(|_| anyhow::anyhow!("the PID run panicked")),
            fuzzy,
        )
    });
    let (pid, fuzzy) = (pid??, fuzzy?);
    let c = serde_json::to_value(metrics::claims(&pid, &fuzzy))?;
    if json_out {
        println!(
            "{}",
            json!({"halfstep_version": env!("CARGO_PKG_VERSION"), "scenario": sc.name, "scenario_hash": sc.hash(),
                   "pid": metrics_json(&pid), "fuzzy": metrics_json(&fuzzy), "claims": c})
        );
    } else {
        println!("{}: PID vs fuzzy local regulator", sc.name);
        print_metrics(&[("pid", &pid), ("fuzzy", &fuzzy)]);
        println!();
        for (k, label) in [
            ("both_balanced", "both keep balance"),
            (
                "fuzzy_closer_final_posture",
                "fuzzy ends closer to the reference posture",
            ),
            ("fuzzy_calmer_zmp", "fuzzy's ZMP is calmer"),
        ] {
            println!(
                "claim: {label:<44} {}",
                if c[k].as_bool() == Some(true) {
                    "holds"
                } else {
                    "does NOT hold"
                }
            );
        }
    }
    Ok(())
}
