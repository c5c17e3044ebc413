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
