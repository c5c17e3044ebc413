//! `halfstep import-urdf`: check a robot's URDF (and its joint-role map), print its tree, masses
//! and roles; with `--sole` the tree re-rooted at that sole, and with `--state` its inverse
//! dynamics (for `scripts/check_urdf_pinocchio.py`).

use super::CliResult;
use anyhow::{Context, bail};
use halfstep::dynamics::{self, Data};
use halfstep::robot::{JointSource, Rerooted, RobotMap, reroot};
use halfstep::spatial::{Axis, Se3};
use halfstep::urdf::{ImportOptions, Imported, import};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};

/// Arguments of `import-urdf`.
#[derive(clap::Args, Debug)]
pub struct ImportArgs {
    /// The robot's URDF file.
    pub urdf: PathBuf,
    /// Its joint-role map (TOML).
    #[arg(long)]
    pub map: Option<PathBuf>,
    /// A folder searched for `package://NAME/…` (repeatable; then ROS_PACKAGE_PATH, then the
    /// URDF's folder and its ancestors).
    #[arg(long = "package-path")]
    pub package_path: Vec<PathBuf>,
    /// Re-root the tree at this sole link (the robot standing on it).
    #[arg(long)]
    pub sole: Option<String>,
    /// A JSON state {q, v, a} (arrays in the URDF's document order of its movable joints, rad,
    /// rad/s, rad/s²): print the re-rooted model's RNEA torques, ground reaction and CoM with the
    /// sole held (needs --sole).
    #[arg(long)]
    pub state: Option<PathBuf>,
    /// JSON output.
    #[arg(long)]
    pub json: bool,
}

fn axis_name(a: Axis) -> &'static str {
    match a {
        Axis::X => "x",
        Axis::Y => "y",
        Axis::Z => "z",
    }
}

fn se3_json(x: &Se3) -> Value {
    json!({"r": x.r.m, "p": x.p.to_array()})
}

/// Reads the URDF with the command's search path.
pub fn load(args: &ImportArgs) -> CliResult<Imported> {
    let text = std::fs::read_to_string(&args.urdf)
        .with_context(|| format!("cannot read {}", args.urdf.display()))?;
    let opts = ImportOptions {
        package_path: args.package_path.clone(),
        ros_package_path: true,
        base_dir: args
            .urdf
            .parent()
            .map(|p| {
                if p.as_os_str().is_empty() {
                    Path::new(".")
                } else {
                    p
                }
            })
            .map(Path::to_path_buf),
        locked: Vec::new(),
    };
    Ok(import(&text, &args.urdf.display().to_string(), &opts)?)
}

/// A state vector of the URDF's movable joints, in document order → imported model order.
fn read_state(v: &Value, key: &str, imp: &Imported, file: &str) -> CliResult<Vec<f64>> {
    let n = imp.model.nv();
    let arr = v
        .get(key)
        .and_then(Value::as_array)
        .with_context(|| format!("{file}: field `{key}`: expected an array of {n} numbers"))?;
    if arr.len() != n {
        bail!(
            "{file}: field `{key}`: expected {n} numbers (the movable joints in the URDF's order), got {}",
            arr.len()
        );
    }
    let mut out = vec![0.0; n];
    for (k, e) in arr.iter().enumerate() {
        let x = e.as_f64().filter(|x| x.is_finite()).with_context(|| {
            format!("{file}: field `{key}`[{k}]: expected a finite number, got {e}")
        })?;
        let i = imp.urdf_order[k];
        // The URDF's angle → the model's (axis sign).
        out[i] = imp.joints[i].sign * x;
    }
    Ok(out)
}

/// The re-rooted model's dynamics at a state: torques in URDF order, ground reaction, CoM.
fn dynamics_json(imp: &Imported, rr: &Rerooted, state: &Path) -> CliResult<Value> {
    let file = state.display().to_string();
    let text = std::fs::read_to_string(state).with_context(|| format!("cannot read {file}"))?;
    let v: Value = serde_json::from_str(&text)
        .map_err(|e| anyhow::anyhow!("{file}:{}: invalid JSON: {e}", e.line()))?;
    let q = rr.to_rerooted(&read_state(&v, "q", imp, &file)?);
    let qd = rr.to_rerooted(&read_state(&v, "v", imp, &file)?);
    let a = rr.to_rerooted(&read_state(&v, "a", imp, &file)?);
    let m = &rr.model;
    let mut d = Data::new(m);
    let tau_new = dynamics::rnea(m, &mut d, &q, &qd, &a).to_vec();
    let w = d.root_wrench;
    let com = dynamics::center_of_mass(m, &mut d, &q);
    let tau_imp = rr.from_rerooted(&tau_new);
    let tau: Vec<f64> = imp
        .urdf_order
        .iter()
        .map(|&i| imp.joints[i].sign * tau_imp[i])
        .collect();
    Ok(json!({
        "tau": tau,
        "ground_tau": tau_new[..3],
        "ground_reaction": {"force": w.f.to_array(), "torque": w.n.to_array()},
        "com": com.to_array(),
    }))
}

/// `halfstep import-urdf ROBOT.urdf [--map MAP.toml] [--package-path DIR]... [--sole LINK]
/// [--state FILE.json] [--json]`.
pub fn import_cmd(args: &ImportArgs) -> CliResult {
    let imp = load(args)?;
    let map = match &args.map {
        Some(p) => Some(RobotMap::load(p, &imp)?),
        None => None,
    };
    if args.state.is_some() && args.sole.is_none() {
        bail!("--state: only with --sole LINK (the dynamics are the re-rooted model's)");
    }
    let rr = match &args.sole {
        Some(s) => Some(reroot(&imp, s, map.as_ref())?),
        None => None,
    };
    let m = &imp.model;
    let parent_name = |i: usize| -> String {
        m.joints[i]
            .parent
            .map(|p| m.links[p].name.clone())
            .unwrap_or_else(|| imp.root_link.clone())
    };
    let role = |i: usize| map.as_ref().and_then(|mp| mp.role_name(i));
    if args.json {
        let joints: Vec<Value> = imp
            .urdf_order
            .iter()
            .map(|&i| {
                let j = &m.joints[i];
                json!({
                    "name": j.name, "parent_link": parent_name(i), "link": m.links[i].name,
                    "urdf_axis": imp.joints[i].urdf_axis.to_array(), "axis": axis_name(j.axis),
                    "sign": imp.joints[i].sign, "link_mass_kg": m.links[i].inertia.mass_kg,
                    "limits_rad": [j.limits_rad.0, j.limits_rad.1], "role": role(i),
                })
            })
            .collect();
        let mut out = json!({
            "robot": imp.robot_name,
            "root_link": imp.root_link,
            "root_mass_kg": imp.root_inertia.mass_kg,
            "total_mass_kg": imp.total_mass_kg(),
            "joint_names": imp.urdf_order.iter().map(|&i| m.joints[i].name.clone()).collect::<Vec<_>>(),
            "joints": joints,
            "merged": imp.merged.iter().map(|x| json!({"joint": x.name, "link": x.child_link, "into": x.into})).collect::<Vec<_>>(),
            "mimic_locked": imp.mimic.iter().map(|x| json!({"joint": x.joint, "master": x.master, "multiplier": x.multiplier, "offset_rad": x.offset_rad})).collect::<Vec<_>>(),
        });
        if let Some(mp) = &map {
            out["soles"] = json!({
                "right": {"link": mp.right.sole_link, "polygon_m": mp.right.sole_polygon_m, "from_geometry": mp.right.polygon_from_geometry},
                "left": {"link": mp.left.sole_link, "polygon_m": mp.left.sole_polygon_m, "from_geometry": mp.left.polygon_from_geometry},
            });
        }
        if let Some(rr) = &rr {
            let js: Vec<Value> = rr
                .model
                .joints
                .iter()
                .zip(&rr.joint_source)
                .map(|(j, s)| match *s {
                    JointSource::Ground(_) => json!({"name": j.name, "axis": axis_name(j.axis), "source": null}),
                    JointSource::Imported { index, sign } => json!({"name": j.name, "axis": axis_name(j.axis), "source": m.joints[index].name, "sign": sign, "link": rr.model.links[rr.new_index[index]].name}),
                })
                .collect();
            out["rerooted"] = json!({
                "sole_link": rr.sole_link,
                "nv": rr.model.nv(),
                "total_mass_kg": rr.model.total_mass_kg,
                "ground_in_root": se3_json(&rr.ground_in_root),
                "sole_in_world": se3_json(&rr.sole_in_world),
                "joints": js,
            });
            if let Some(st) = &args.state {
                out["dynamics"] = dynamics_json(&imp, rr, st)?;
            }
        }
        println!("{out}");
        return Ok(());
    }
    print_text(&imp, map.as_ref(), rr.as_ref());
    Ok(())
}

fn print_text(imp: &Imported, map: Option<&RobotMap>, rr: Option<&Rerooted>) {
    let m = &imp.model;
    println!(
        "robot `{}` ({}): {} movable joints, root link `{}`",
        imp.robot_name,
        imp.file,
        m.nv(),
        imp.root_link
    );
    println!(
        "{} {:.3} kg (root body)",
        imp.root_link, imp.root_inertia.mass_kg
    );
    // The tree, indented by depth.
    fn walk(imp: &Imported, map: Option<&RobotMap>, body: Option<usize>, depth: usize) {
        let m = &imp.model;
        for i in 0..m.nv() {
            if m.joints[i].parent != body {
                continue;
            }
            let j = &imp.joints[i];
            let a = j.urdf_axis;
            let role = map
                .and_then(|mp| mp.role_name(i))
                .map(|r| format!("  [{r}]"))
                .unwrap_or_default();
            println!(
                "{:indent$}└ {}  axis ({:.3}, {:.3}, {:.3}) → {}{}  parent {}  → {} {:.3} kg{role}",
                "",
                j.name,
                a.x,
                a.y,
                a.z,
                if j.sign < 0.0 { "−" } else { "+" },
                axis_name(m.joints[i].axis),
                imp.body_name(body),
                m.links[i].name,
                m.links[i].inertia.mass_kg,
                indent = 2 * depth
            );
            walk(imp, map, Some(i), depth + 1);
        }
    }
    walk(imp, map, None, 1);
    println!("total mass {:.3} kg", imp.total_mass_kg());
    if !imp.merged.is_empty() {
        println!("merged fixed joints ({}):", imp.merged.len());
        for x in &imp.merged {
            println!("  {} : {} into {}", x.name, x.child_link, x.into);
        }
    }
    if !imp.mimic.is_empty() {
        println!("mimic joints locked at their offset ({}):", imp.mimic.len());
        for x in &imp.mimic {
            println!(
                "  {} (follows {} ×{}) locked at {} rad",
                x.joint, x.master, x.multiplier, x.offset_rad
            );
        }
    }
    if let Some(mp) = map {
        println!("map {}: roles checked", mp.file);
        for (side, l) in [("right", &mp.right), ("left", &mp.left)] {
            println!(
                "  {side} sole `{}`: {} points ({})",
                l.sole_link,
                l.sole_polygon_m.len(),
                if l.polygon_from_geometry {
                    "from the collision geometry"
                } else {
                    "from the map"
                }
            );
        }
        let names = |v: &[halfstep::robot::SignedJoint]| {
            v.iter()
                .map(|j| format!("{}{}", if j.sign < 0.0 { "-" } else { "" }, j.name))
                .collect::<Vec<_>>()
                .join(", ")
        };
        println!("  perturbed: {}", names(&mp.perturbed));
        for (k, rows) in [("table1", &mp.table1), ("table2", &mp.table2)] {
            for (i, r) in rows.iter().enumerate() {
                println!("  {k}[{i}]: {}", names(r));
            }
        }
        println!("  fuzzy: {}", names(&mp.fuzzy));
    }
    if let Some(rr) = rr {
        let support = rr
            .model
            .joints
            .iter()
            .filter(|j| j.role == halfstep::model::Role::SupportLeg)
            .count();
        println!(
            "re-rooted at `{}`: {} joints (3 ground + {} reversed + {} as before), {:.3} kg",
            rr.sole_link,
            rr.model.nv(),
            support,
            rr.model.nv() - 3 - support,
            rr.model.total_mass_kg
        );
        // A `[model]` scenario's joint numbers are these.
        let names: Vec<String> = rr
            .model
            .joints
            .iter()
            .enumerate()
            .map(|(i, j)| {
                let sign = match rr.joint_source[i] {
                    JointSource::Imported { sign, .. } if sign < 0.0 => " (negated)",
                    _ => "",
                };
                format!("{} {}{sign}", i + 1, j.name)
            })
            .collect();
        println!("  joint numbers: {}", names.join(", "));
    }
}
