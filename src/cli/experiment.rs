//! `reference`, `run`, `compare`: the paper's experiment from a scenario.

use super::CliResult;
use super::core::write_atomic;
use anyhow::Context;
use halfstep::gait;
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

/// [`load_scenario`] with `--steps N` applied (through the sweep path `timing.steps`, so the
/// value is checked as a file's would be).
pub fn load_with_steps(path: Option<&Path>, steps: Option<usize>) -> CliResult<Scenario> {
    let sc = load_scenario(path)?;
    match steps {
        None => Ok(sc),
        Some(n) => Ok(sc
            .with_values(&[("timing.steps", &halfstep::sweep::ParamValue::Int(n as i64))])
            .context("--steps")?),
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
            halfstep::experiment::VERSION,
            sc.name,
            sc.hash()
        );
        let mut head = String::from("t_s");
        let nv = r.nv;
        for j in 1..=nv {
            let _ = write!(head, ",q{j:02}_rad");
        }
        for j in 1..=nv {
            let _ = write!(head, ",v{j:02}_rad_s");
        }
        head.push_str(",zmp_ref_x_m,zmp_ref_y_m,zmp_x_m,zmp_y_m,com_x_m,com_y_m,com_z_m");
        let _ = writeln!(s, "{head}");
        for i in 0..r.len {
            let _ = write!(s, "{:.6}", r.time(i));
            for x in r.row(&r.q, i) {
                let _ = write!(s, ",{x:.9e}");
            }
            for x in r.row(&r.v, i) {
                let _ = write!(s, ",{x:.9e}");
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
                "halfstep_version": halfstep::experiment::VERSION, "scenario": sc.name, "scenario_hash": sc.hash(),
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

use halfstep::experiment;
use halfstep::metrics::{self, Metrics};
use halfstep::sim::{Controller, Simulation};
use std::sync::Arc;

/// Runs one controller on a scenario; returns the simulation (with its recording) and metrics
/// ([`halfstep::experiment::run_one`], which the Python package calls too).
pub fn run_one(
    sc: &Scenario,
    model: &halfstep::model::Model,
    reference: Arc<gait::Reference>,
    controller: impl Into<Controller>,
) -> CliResult<(Simulation, Metrics)> {
    Ok(experiment::run_one(sc, model, reference, controller)?)
}

/// `--controller`, or the scenario's local regulator when absent.
pub fn controller_or_scenario(c: Option<Controller>, sc: &Scenario) -> Controller {
    c.unwrap_or_else(|| sc.control.local.into())
}

/// `halfstep run [SCENARIO] [--controller pid|fuzzy] [--csv FILE] [--json]`.
pub fn run_cmd(
    path: Option<&Path>,
    controller: Option<Controller>,
    csv: Option<&Path>,
    steps: Option<usize>,
    json_out: bool,
) -> CliResult {
    let sc = load_with_steps(path, steps)?;
    let local = controller_or_scenario(controller, &sc);
    let model = sc.build_model()?;
    let reference = experiment::reference(&sc, &model)?;
    let (sim, m) = run_one(&sc, &model, reference, local)?;
    if let Some(p) = csv {
        write_atomic(
            p,
            sim.recording.to_csv(&sc, 0..sim.recording.len()).as_bytes(),
        )?;
    }
    let name = local.name();
    if json_out {
        println!("{}", experiment::run_json(&sc, local, &m));
    } else {
        println!("{} with the {name} controller: {}", sc.name, m.outcome);
        print_metrics(&[(name, &m)]);
    }
    Ok(())
}

/// A labelled metric formatter.
pub type MetricRow = (String, Box<dyn Fn(&Metrics) -> String>);

/// The metric rows shown by `run`, `compare` and `figures`' metrics.md, in order: the outcome,
/// then the library's table ([`halfstep::metrics::rows`], which the workbench shows too).
pub fn metric_rows() -> Vec<MetricRow> {
    let mut v: Vec<MetricRow> = vec![("outcome".into(), Box::new(|m: &Metrics| m.outcome.clone()))];
    v.extend(
        halfstep::metrics::rows()
            .iter()
            .map(|r| -> MetricRow { (r.heading(), Box::new(r.value)) }),
    );
    v
}

fn print_metrics(cols: &[(&str, &Metrics)]) {
    let rows = metric_rows();
    let mut line = format!("{:<42}", "");
    for (n, _) in cols {
        let _ = write!(line, "{n:>22}");
    }
    println!("{line}");
    for (label, f) in rows {
        let mut line = format!("{label:<42}");
        for (_, m) in cols {
            let _ = write!(line, "{:>22}", f(m));
        }
        println!("{line}");
    }
}

/// `halfstep compare [SCENARIO] [--json]`.
pub fn compare_cmd(path: Option<&Path>, steps: Option<usize>, json_out: bool) -> CliResult {
    let sc = load_with_steps(path, steps)?;
    let model = sc.build_model()?;
    let reference = experiment::reference(&sc, &model)?;
    let (all, cs) = experiment::run_five(&sc, &model, &reference)?;
    let [baseline, zmp_only, pid, fuzzy] = &all;
    let c = metrics::claims(pid, fuzzy);
    if json_out {
        println!("{}", experiment::compare_json(&sc, &all, &cs));
    } else {
        println!(
            "{}: the ablation of Eq. 1 (baseline = u_ref only, zmp_only = + du_ZMP), PID vs fuzzy local regulator, and capture_step",
            sc.name
        );
        print_metrics(&[
            ("baseline", baseline),
            ("zmp_only", zmp_only),
            ("pid", pid),
            ("fuzzy", fuzzy),
            ("capture_step", &cs),
        ]);
        println!();
        for (ok, label) in [
            (c.both_balanced, "both keep balance"),
            (
                c.fuzzy_closer_final_posture,
                "fuzzy ends closer to the reference posture",
            ),
            (c.fuzzy_calmer_zmp, "fuzzy's ZMP is calmer"),
            (c.fuzzy_smaller_effort, "fuzzy needs a smaller effort"),
        ] {
            println!(
                "claim: {label:<44} {}",
                if ok { "holds" } else { "does NOT hold" }
            );
        }
    }
    Ok(())
}

/// Parses `--amplitudes 0.5,1,2`: degrees, non-empty, increasing.
pub fn parse_amplitudes(s: Option<&str>) -> CliResult<Vec<f64>> {
    let Some(s) = s else {
        return Ok(halfstep::boundary::default_amplitudes());
    };
    let a = s
        .split(',')
        .filter(|t| !t.trim().is_empty())
        .map(|t| {
            t.trim()
                .parse::<f64>()
                .map_err(|_| anyhow::anyhow!("--amplitudes: `{}` is not a number", t.trim()))
        })
        .collect::<CliResult<Vec<f64>>>()?;
    halfstep::boundary::check_amplitudes(&a, "--amplitudes")?;
    Ok(a)
}

/// `halfstep boundary [SCENARIO] [--amplitudes A,B,…] [--steps N] [--json]`. With N > 1 (the
/// flag's or the scenario's `timing.steps`) the five controllers run and each gets `walk_deg`
/// (per pattern and overall: the largest amplitude at which all N half-steps complete without a
/// fall); with N = 1 the output is the paper's boundary, four controllers, no walk keys.
pub fn boundary_cmd(
    path: Option<&Path>,
    amplitudes: Option<&str>,
    steps: Option<usize>,
    json_out: bool,
) -> CliResult {
    let amps = parse_amplitudes(amplitudes)?;
    let sc = load_with_steps(path, steps)?;
    let n = sc.timing.steps;
    let total = halfstep::boundary::runs_with_steps(amps.len(), n);
    let t0 = Instant::now();
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get());
    let bar = super::progress::bar(total as u64, "boundary");
    let b = halfstep::boundary::boundary_with_progress(&sc, &amps, threads, &|done, _| {
        bar.set_position(done as u64)
    });
    bar.finish_and_clear();
    let b = b?;
    let elapsed = t0.elapsed().as_secs_f64();
    let f = |x: Option<f64>| x.map_or("none".to_string(), |v| format!("{v:.2}"));
    if json_out {
        let mut v = boundary_json(&sc, &b);
        if b.walking() {
            // The walk's keys, added to the paper's (which stay as they are).
            v["steps"] = json!(n);
            let mut overall = serde_json::Map::new();
            for c in b.controllers() {
                overall.insert(c.into(), json!(b.walk_deg(c)));
            }
            v["walk_deg"] = serde_json::Value::Object(overall);
            if let Some(pats) = v["patterns"].as_array_mut() {
                for (pj, p) in pats.iter_mut().zip(&b.patterns) {
                    for c in &p.curves {
                        let o = &mut pj[c.controller];
                        o["walk_deg"] = json!(c.walk_deg);
                        o["walked"] = json!(
                            c.points
                                .iter()
                                .map(|q| q.walked == Some(true))
                                .collect::<Vec<_>>()
                        );
                        o["steps_completed"] = json!(
                            c.points
                                .iter()
                                .map(|q| q.steps_completed.unwrap_or(0))
                                .collect::<Vec<_>>()
                        );
                    }
                }
            }
        }
        println!("{v}");
    } else {
        let walk = if b.walking() {
            format!(", {n} half-steps per run")
        } else {
            String::new()
        };
        println!(
            "{}: the small-disturbance boundary over {} amplitudes ({:.2}..{:.2} deg){walk}, {total} runs in {elapsed:.1} s",
            sc.name,
            amps.len(),
            amps[0],
            amps[amps.len() - 1],
        );
        if b.walking() {
            println!(
                "largest amplitude (deg) that keeps balance / that is small / that keeps the capture point in the reachable region / that walks all {n} half-steps without a fall"
            );
        } else {
            println!(
                "largest amplitude (deg) that keeps balance / that is small / that keeps the capture point in the reachable region"
            );
        }
        let w = if b.walking() { 29 } else { 22 };
        // A robot's pattern joints are its own (by role); name them.
        let label = match &sc.model {
            Some(_) => {
                let m = sc.build_model()?;
                let p = halfstep::boundary::pattern_joints(&m.roles)?;
                let names: Vec<&str> = p.iter().map(|&j| m.joints[j - 1].name.as_str()).collect();
                println!(
                    "the pattern's joints (the paper's 9, 15, 16, 22: support ankle roll, support hip roll, swing hip roll, swing ankle roll): {}",
                    names.join(", ")
                );
                "signs of those four"
            }
            None => "signs of 9,15,16,22",
        };
        let mut head = format!("{label:<22}");
        for c in b.controllers() {
            let _ = write!(head, "{c:>w$}");
        }
        println!("{head}");
        for p in &b.patterns {
            let signs: String = p
                .signs
                .iter()
                .map(|s| if *s > 0.0 { '+' } else { '-' })
                .collect();
            let mut line = format!("{signs:<22}");
            for c in &p.curves {
                let mut cell = format!(
                    "{} / {} / {}",
                    f(c.balance_deg),
                    f(c.small_deg),
                    f(c.capture_deg)
                );
                if b.walking() {
                    let _ = write!(cell, " / {}", f(c.walk_deg));
                }
                let _ = write!(line, "{cell:>w$}");
            }
            println!("{line}");
        }
        if b.walking() {
            let mut line = format!("{:<22}", "walk_deg, all signs");
            for c in b.controllers() {
                let _ = write!(line, "{:>w$}", f(b.walk_deg(c)));
            }
            println!("{line}");
        }
    }
    Ok(())
}

/// The boundary as JSON: `{"patterns": [{"signs", "baseline": {"balance_deg", "small_deg",
/// "capture_deg", "final_error_deg": [..], "balance_kept": [..], "small": [..],
/// "capture_kept": [..]}, "zmp_only", "pid", "fuzzy"}], "amplitudes_deg",
/// "scenario", "scenario_hash", "halfstep_version"}`.
pub fn boundary_json(sc: &Scenario, b: &halfstep::boundary::Boundary) -> serde_json::Value {
    let patterns: Vec<serde_json::Value> = b
        .patterns
        .iter()
        .map(|p| {
            let mut o = serde_json::Map::new();
            o.insert("signs".into(), json!(p.signs));
            for c in &p.curves {
                let fe: Vec<Option<f64>> = c
                    .points
                    .iter()
                    .map(|q| Some(q.final_error_deg).filter(|x| x.is_finite()))
                    .collect();
                let bk: Vec<bool> = c.points.iter().map(|q| q.balance_kept).collect();
                let sm: Vec<bool> = c.points.iter().map(|q| q.small).collect();
                let ck: Vec<bool> = c.points.iter().map(|q| q.capture_kept).collect();
                o.insert(
                    c.controller.into(),
                    json!({"balance_deg": c.balance_deg, "small_deg": c.small_deg, "capture_deg": c.capture_deg,
                           "final_error_deg": fe, "balance_kept": bk, "small": sm, "capture_kept": ck}),
                );
            }
            serde_json::Value::Object(o)
        })
        .collect();
    json!({"halfstep_version": halfstep::experiment::VERSION, "scenario": sc.name, "scenario_hash": sc.hash(),
           "amplitudes_deg": b.amplitudes_deg, "patterns": patterns})
}
