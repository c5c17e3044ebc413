//! `export-urdf`, `dynamics`, `model`.

use super::CliResult;
use anyhow::{Context, bail};
use halfstep::dynamics::{self, Data, JointSet};
use halfstep::model::{self, Actuator, Model};
use serde_json::{Value, json};
use std::io::Read;
use std::path::Path;

/// The plain rigid-body tree: no actuators, no armature, no damping.
pub fn plain_model() -> Model {
    model::paper_humanoid()
        .with_actuators(|_| Actuator::None)
        .expect("plain model")
}

/// The plain rigid-body tree of a scenario's body (its `[body]` mass, height and body file), or
/// the built-in paper body without a scenario.
pub fn plain_model_of(scenario: Option<&Path>) -> CliResult<Model> {
    let Some(path) = scenario else {
        return Ok(plain_model());
    };
    let sc = halfstep::scenario::Scenario::load(path)?;
    // A robot's errors name the scenario already (`Scenario::build_robot`): no second prefix.
    let file = path.display().to_string();
    let m = sc.build_model().map_err(|e| {
        if e.to_string().starts_with(&file) {
            anyhow::Error::new(e)
        } else {
            anyhow::Error::new(e).context(format!("{file}: the body"))
        }
    })?;
    Ok(m.with_actuators(|_| Actuator::None)?)
}

/// [`halfstep::io::write_atomic`] (the one atomic write, which removes its temporary file on
/// failure) with the path in the error.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> CliResult {
    halfstep::io::write_atomic(path, bytes)
        .with_context(|| format!("cannot write {}", path.display()))
}

/// `halfstep export-urdf [SCENARIO] [-o FILE]`: the scenario's body (default: the built-in
/// paper body).
pub fn export_urdf(scenario: Option<&Path>, out: Option<&Path>) -> CliResult {
    let text = halfstep::urdf::to_urdf(&plain_model_of(scenario)?, "halfstep_humanoid54");
    match out {
        Some(p) => write_atomic(p, text.as_bytes()),
        None => {
            print!("{text}");
            Ok(())
        }
    }
}

/// Field `key` of `v`: an array of `nj` finite numbers (the model's joint count), if present.
fn read_vec(v: &Value, key: &str, nj: usize) -> CliResult<Option<Vec<f64>>> {
    let Some(x) = v.get(key) else { return Ok(None) };
    let Some(arr) = x.as_array() else {
        bail!("field `{key}`: expected an array of {nj} numbers")
    };
    if arr.len() != nj {
        bail!(
            "field `{key}`: expected {nj} numbers (paper joint order 1..{nj}), got {}",
            arr.len()
        );
    }
    let mut out = Vec::with_capacity(nj);
    for (i, e) in arr.iter().enumerate() {
        match e.as_f64() {
            Some(f) if f.is_finite() => out.push(f),
            _ => bail!(
                "field `{key}`[{i}] (joint {}): expected a finite number, got {e}",
                i + 1
            ),
        }
    }
    Ok(Some(out))
}

/// `halfstep dynamics`: one JSON state on stdin, inverse and forward dynamics on stdout.
pub fn dynamics_cmd() -> CliResult {
    let mut input = String::new();
    std::io::stdin()
        .read_to_string(&mut input)
        .context("cannot read stdin")?;
    let v: Value = serde_json::from_str(&input).map_err(|e| {
        anyhow::anyhow!(
            "stdin: invalid JSON at line {} column {}: {e}",
            e.line(),
            e.column()
        )
    })?;
    if !v.is_object() {
        bail!("stdin: expected a JSON object with `q`, `v` and `a` or `tau`");
    }
    if let Some(obj) = v.as_object() {
        for k in obj.keys() {
            if !["q", "v", "a", "tau", "impact", "weld"].contains(&k.as_str()) {
                // Escaped: a key may hold control characters (found by the fuzz target `dynamics`).
                bail!(
                    "field `{}`: unknown (expected q, v, a or tau, and optionally impact or weld)",
                    k.escape_debug()
                );
            }
        }
    }
    let m = plain_model();
    let nj = m.nv();
    let q = read_vec(&v, "q", nj)?
        .with_context(|| format!("field `q`: missing ({nj} joint angles, rad)"))?;
    let qd = read_vec(&v, "v", nj)?
        .with_context(|| format!("field `v`: missing ({nj} joint velocities, rad/s)"))?;
    let a_in = read_vec(&v, "a", nj)?;
    let tau_in = read_vec(&v, "tau", nj)?;
    let mut d = Data::new(&m);
    // The largest input (field, index, magnitude), for an overflow's message below.
    let mut largest = ("q", 0, 0.0f64);
    for (k, xs) in [
        ("q", Some(&q)),
        ("v", Some(&qd)),
        ("a", a_in.as_ref()),
        ("tau", tau_in.as_ref()),
    ] {
        for (i, x) in xs.into_iter().flatten().enumerate() {
            if x.abs() > largest.2 {
                largest = (k, i, x.abs());
            }
        }
    }
    let (tau, a) = match (a_in, tau_in) {
        (Some(a), None) => (dynamics::rnea(&m, &mut d, &q, &qd, &a).to_vec(), a),
        (None, Some(t)) => {
            let a = dynamics::aba(&m, &mut d, &q, &qd, &t, JointSet::EMPTY).to_vec();
            (t, a)
        }
        (Some(_), Some(_)) => bail!("fields `a` and `tau`: give one of them, not both"),
        (None, None) => bail!("field `a` or `tau`: missing ({nj} numbers)"),
    };
    // Forward dynamics of the torques and the reaction wrench at the accelerations used.
    let a_fd = dynamics::aba(&m, &mut d, &q, &qd, &tau, JointSet::EMPTY).to_vec();
    dynamics::rnea(&m, &mut d, &q, &qd, &a);
    let w = d.root_wrench;
    let zmp = dynamics::zmp_from_wrench(&w);
    let com = dynamics::center_of_mass(&m, &mut d, &q);
    let mut out = json!({
        "tau": tau,
        "a": a_fd,
        "com": com.to_array(),
        "root_wrench": {"force": w.f.to_array(), "torque": w.n.to_array()},
        "zmp": zmp,
    });
    if let Some(spec) = v.get("impact") {
        let (c, base) = read_impact(&m, spec)?;
        let r = dynamics::impact_from(&m, &mut d, &q, base, &qd, &[c]).context("field `impact`")?;
        out["impact"] = json!({
            "base_vel": r.base_vel_m_s.to_array(),
            "v": r.v,
            "impulse": r.impulse,
            "delta_ke": r.delta_ke_j,
        });
    }
    if let Some(spec) = v.get("weld") {
        let (link, held) = read_weld(&m, spec)?;
        dynamics::forward_kinematics(&m, &mut d, &q);
        let target = d.o_m_i[link];
        let mut cl = dynamics::ClosedLoop::new(&m, held.as_set(), link, target, 0.0);
        let qdd = dynamics::forward_dynamics_closed(&m, &mut d, &mut cl, &q, &qd, &tau)
            .context("field `weld`")?
            .to_vec();
        let w = cl.wrench_world;
        out["weld"] = json!({
            "a": qdd,
            "wrench": {"force": w.f.to_array(), "torque": w.n.to_array()},
        });
    }
    // Finite inputs so large that the dynamics overflow (|v| ~ 1e200 squares past f64) would
    // print `null`: an error naming the largest input instead (issue 21). `zmp` is null by
    // design where there is no vertical force.
    let overflow = ["tau", "a", "com", "root_wrench", "impact", "weld"]
        .iter()
        .filter_map(|k| out.get(*k))
        .any(|o| o.to_string().contains("null"));
    if overflow {
        let (key, idx, big) = largest;
        bail!(
            "field `{key}`[{idx}] = {big:e}: the dynamics overflow at this state (no finite result); the largest input is this one"
        );
    }
    println!("{out}");
    Ok(())
}

/// A fixed-length array of finite numbers at `spec[key]` (None when absent).
fn read_fixed<const N: usize>(spec: &Value, key: &str) -> CliResult<Option<[f64; N]>> {
    let Some(x) = spec.get(key) else {
        return Ok(None);
    };
    let arr = x
        .as_array()
        .filter(|a| a.len() == N)
        .with_context(|| format!("field `impact.{key}`: expected an array of {N} numbers"))?;
    let mut out = [0.0; N];
    for (o, e) in out.iter_mut().zip(arr) {
        *o = e
            .as_f64()
            .filter(|f| f.is_finite())
            .with_context(|| format!("field `impact.{key}`: expected finite numbers, got {e}"))?;
    }
    Ok(Some(out))
}

/// `weld: {link, held}`: the link welded where it is (closed-chain forward dynamics of `tau`,
/// `dynamics::forward_dynamics_closed`, no drift correction) with the joints `held` (indices) at
/// rest.
fn read_weld(m: &Model, spec: &Value) -> anyhow::Result<(usize, dynamics::JointMask)> {
    let Some(obj) = spec.as_object() else {
        bail!("field `weld`: expected an object {{link, held}}");
    };
    for k in obj.keys() {
        if k != "link" && k != "held" {
            bail!(
                "field `weld.{}`: unknown (expected link, held)",
                k.escape_debug()
            );
        }
    }
    let link = obj
        .get("link")
        .and_then(Value::as_u64)
        .context("field `weld.link`: missing or not a link index")? as usize;
    if link >= m.nv() {
        bail!(
            "field `weld.link`: {link} is not a link index (0..{})",
            m.nv()
        );
    }
    let mut held = dynamics::JointMask::new();
    for (i, h) in obj
        .get("held")
        .and_then(Value::as_array)
        .context("field `weld.held`: missing (an array of joint indices)")?
        .iter()
        .enumerate()
    {
        match h.as_u64() {
            Some(j) if (j as usize) < m.nv() => held.insert(j as usize),
            _ => bail!(
                "field `weld.held`[{i}]: expected a joint index (0..{}), got {h}",
                m.nv()
            ),
        }
    }
    Ok((link, held))
}

/// `impact: {link, point (world, m), kind: "link" | "point", base_vel (world, m/s, default 0)}`:
/// the one constraint of the impact and the pre-impact base velocity.
fn read_impact(
    m: &Model,
    spec: &Value,
) -> CliResult<(dynamics::Constraint, halfstep::spatial::V3)> {
    use halfstep::spatial::V3;
    let Some(obj) = spec.as_object() else {
        bail!("field `impact`: expected an object {{link, point, kind, base_vel}}")
    };
    for k in obj.keys() {
        if !["link", "point", "kind", "base_vel"].contains(&k.as_str()) {
            bail!(
                "field `impact.{}`: unknown (expected link, point, kind, base_vel)",
                k.escape_debug()
            );
        }
    }
    let link = spec
        .get("link")
        .and_then(Value::as_u64)
        .context("field `impact.link`: missing or not a link index")? as usize;
    if link >= m.links.len() {
        bail!(
            "field `impact.link`: {link} is not a link index (0..{})",
            m.links.len()
        );
    }
    let p = read_fixed::<3>(spec, "point")?
        .context("field `impact.point`: missing (3 numbers, world, m)")?;
    let base = read_fixed::<3>(spec, "base_vel")?.unwrap_or([0.0; 3]);
    let point_m = V3::new(p[0], p[1], p[2]);
    let c = match spec.get("kind") {
        None => dynamics::Constraint::Link { link, point_m },
        Some(k) => match k.as_str() {
            Some("link") => dynamics::Constraint::Link { link, point_m },
            Some("point") => dynamics::Constraint::Point { link, point_m },
            _ => bail!("field `impact.kind`: expected \"link\" or \"point\", got {k}"),
        },
    };
    Ok((c, V3::new(base[0], base[1], base[2])))
}

/// `halfstep model [--json]`.
pub fn model_cmd(scenario: Option<&Path>, json_out: bool) -> CliResult {
    let m = plain_model_of(scenario)?;
    let mut d = Data::new(&m);
    let com = dynamics::center_of_mass(&m, &mut d, &vec![0.0; m.nv()]);
    let height = halfstep::dynamics::standing_height_m(&m);
    let axis = |a: halfstep::spatial::Axis| match a {
        halfstep::spatial::Axis::X => "x",
        halfstep::spatial::Axis::Y => "y",
        halfstep::spatial::Axis::Z => "z",
    };
    if json_out {
        let joints: Vec<Value> = m
            .joints
            .iter()
            .enumerate()
            .map(|(i, j)| {
                json!({
                    "number": j.number, "name": j.name, "axis": axis(j.axis),
                    "parent": j.parent.map(|p| p + 1), "link": m.links[i].name,
                    "link_mass_kg": m.links[i].inertia.mass_kg,
                    "limits_deg": [j.limits_rad.0.to_degrees(), j.limits_rad.1.to_degrees()],
                })
            })
            .collect();
        println!(
            "{}",
            json!({"joints": joints, "total_mass_kg": m.total_mass_kg, "standing_height_m": height, "com_m": com.to_array()})
        );
    } else {
        println!(
            "{:>3}  {:<22} {:>4} {:>6}  {:<16} {:>8}",
            "#", "joint", "axis", "parent", "link", "mass kg"
        );
        for (i, j) in m.joints.iter().enumerate() {
            let parent = j
                .parent
                .map(|p| (p + 1).to_string())
                .unwrap_or_else(|| "ground".into());
            println!(
                "{:>3}  {:<22} {:>4} {:>6}  {:<16} {:>8.3}",
                j.number,
                j.name,
                axis(j.axis),
                parent,
                m.links[i].name,
                m.links[i].inertia.mass_kg
            );
        }
        println!(
            "total mass {:.3} kg, standing height {:.3} m, CoM ({:.4}, {:.4}, {:.4}) m",
            m.total_mass_kg, height, com.x, com.y, com.z
        );
    }
    Ok(())
}
