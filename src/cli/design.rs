//! `halfstep design-gait`: a scenario's `[gait]` and `[zmp_reference]` designed for its model
//! (`halfstep::design`): how a robot from URDF gets a gait of its own size.

use super::CliResult;
use super::core::write_atomic;
use super::experiment::load_scenario;
use anyhow::Context;
use halfstep::design::{DesignOptions, design_gait};
use std::fmt::Write;
use std::path::PathBuf;

/// Arguments of `design-gait`.
#[derive(clap::Args, Debug)]
pub struct DesignArgs {
    /// The scenario (its model, `timing.duration_s`, `zmp_reference.margin_m`); default: the
    /// built-in paper scenario.
    pub scenario: Option<PathBuf>,
    /// The walk's periodic gait (swing foot flat from one step behind to one ahead).
    #[arg(long)]
    pub walk: bool,
    /// Step length, m (default: 0.30 m scaled by the model's hip height over the paper body's).
    #[arg(long)]
    pub step: Option<f64>,
    /// Hip height over the straight-legged one (default 0.97, the paper gait's knee bend).
    #[arg(long, default_value_t = 0.97)]
    pub hip_height: f64,
    /// Write the whole scenario with the designed blocks to this file (atomically) instead of
    /// printing the two blocks.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// Runs `design-gait`.
pub fn design_cmd(a: &DesignArgs) -> CliResult {
    let mut sc = load_scenario(a.scenario.as_deref())?;
    if !(a.hip_height > 0.5 && a.hip_height < 1.0) {
        anyhow::bail!(
            "--hip-height: expected a fraction in (0.5, 1), got {}",
            a.hip_height
        );
    }
    if let Some(s) = a.step
        && !(s.is_finite() && s > 0.0 && s < 2.0)
    {
        anyhow::bail!("--step: expected a length in (0, 2) m, got {s}");
    }
    // A robot's SRDF posture (model.srdf, model.posture) holds the joints off the legs.
    let (model, posture) = match &sc.model {
        Some(src) => {
            let (rr, _) = sc.build_robot(src)?;
            let posture = sc.robot_posture(&rr).context("model.srdf")?;
            (rr.model, posture)
        }
        None => (sc.build_model()?, Vec::new()),
    };
    let opts = DesignOptions {
        walk: a.walk,
        step_m: a.step,
        hip_height_fraction: a.hip_height,
        // The built-in body's scenarios key joints by number, a robot's by name.
        keys_by_number: sc.model.is_none(),
        posture,
        ..DesignOptions::default()
    };
    let d = design_gait(
        &model,
        sc.timing.duration_s,
        sc.zmp_reference.margin_m,
        &opts,
    )
    .context("design-gait")?;
    eprintln!(
        "# designed for {} ({} joints, {:.2} kg): lengths x{:.3} of the paper body's",
        sc.name,
        model.nv(),
        model.total_mass_kg,
        d.scale
    );
    for (t, c) in d.times_s.iter().zip(&d.com_m) {
        eprintln!("# t={t:.3} com=({:+.4},{:+.4},{:.4})", c.x, c.y, c.z);
    }
    sc.gait.times_s = d.times_s.clone();
    // A compensating joint (the support hip's roll on a robot whose trunk has none) is solved
    // by the semi-inverse method, not prescribed.
    let comp = sc.gait.compensating.map(|c| c.wrapping_sub(1));
    sc.gait.joints_deg = d
        .joints_deg
        .iter()
        .filter(|(k, _)| !model.joint_key(k).is_some_and(|j| comp.contains(&j)))
        .map(|(k, v)| {
            (
                k.clone(),
                v.iter().map(|x| (x * 1e3).round() / 1e3).collect(),
            )
        })
        .collect();
    sc.zmp_reference = d.zmp.clone();
    for v in [&mut sc.zmp_reference.x_m, &mut sc.zmp_reference.y_m] {
        v.iter_mut().for_each(|x| *x = (*x * 1e5).round() / 1e5);
    }
    match &a.output {
        Some(p) => {
            write_atomic(p, sc.to_toml().as_bytes())
                .with_context(|| format!("cannot write {}", p.display()))?;
            eprintln!("wrote {}", p.display());
        }
        None => {
            let mut out = String::new();
            let fmt = |v: &[f64], p: usize| {
                v.iter()
                    .map(|x| format!("{x:.p$}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            writeln!(out, "[gait]")?;
            writeln!(out, "times_s = [{}]", fmt(&sc.gait.times_s, 3))?;
            writeln!(out, "\n[gait.joints_deg]")?;
            for (k, v) in &sc.gait.joints_deg {
                writeln!(out, "\"{k}\" = [{}]", fmt(v, 3))?;
            }
            let z = &sc.zmp_reference;
            writeln!(out, "\n[zmp_reference]")?;
            writeln!(out, "times_s = [{}]", fmt(&z.times_s, 3))?;
            writeln!(out, "x_m = [{}]", fmt(&z.x_m, 5))?;
            writeln!(out, "y_m = [{}]", fmt(&z.y_m, 5))?;
            writeln!(out, "margin_m = {}", z.margin_m)?;
            print!("{out}");
        }
    }
    Ok(())
}
