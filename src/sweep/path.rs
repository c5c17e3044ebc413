//! Dotted paths into a scenario as its TOML file spells it (`control.zmp_pid.kp.2.max`,
//! `perturbation.offsets_deg.9`): read a leaf, set leaves, list them, name the nearest.
//!
//! Setting goes through the scenario's TOML form: the scenario is serialised to a
//! `toml::Value`, the leaves are replaced (no key is ever created), and the tree is deserialised
//! back through the same serde structs and [`Scenario::validate`] as a scenario file, so every
//! value gets the file's validation.

use crate::error::{Error, Result};
use crate::scenario::Scenario;
use serde::{Deserialize, Serialize};
use std::fmt;

/// A value given for a path: a number, a flag or text. Text is parsed to the type of the
/// existing leaf (`"0.5"` into a number, `"true"` into a flag); serialised untagged (JSON
/// `0.5`, `2`, `true`, `"pid"`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ParamValue {
    /// A flag.
    Bool(bool),
    /// An integer.
    Int(i64),
    /// A real number.
    Float(f64),
    /// Text, parsed to the leaf's type when the leaf is not text.
    Text(String),
}

impl fmt::Display for ParamValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParamValue::Bool(b) => write!(f, "{b}"),
            ParamValue::Int(i) => write!(f, "{i}"),
            ParamValue::Float(x) => write!(f, "{x}"),
            ParamValue::Text(t) => write!(f, "{t}"),
        }
    }
}

impl From<f64> for ParamValue {
    fn from(x: f64) -> Self {
        ParamValue::Float(x)
    }
}

impl From<i64> for ParamValue {
    fn from(i: i64) -> Self {
        ParamValue::Int(i)
    }
}

impl From<bool> for ParamValue {
    fn from(b: bool) -> Self {
        ParamValue::Bool(b)
    }
}

impl From<&str> for ParamValue {
    fn from(t: &str) -> Self {
        ParamValue::Text(t.to_string())
    }
}

/// The segments of a path: `a.b.2.c`; `kp[2]` is read as `kp.2` and `"9"` as `9`.
pub fn segments(path: &str) -> Vec<String> {
    path.replace('[', ".")
        .replace(']', "")
        .split('.')
        .map(|s| s.trim().trim_matches('"').to_string())
        .collect()
}

/// The canonical spelling of a path (`a.kp.2.max`).
pub fn canonical(path: &str) -> String {
    segments(path).join(".")
}

fn child<'a>(v: &'a toml::Value, seg: &str) -> Option<&'a toml::Value> {
    match v {
        toml::Value::Table(t) => t.get(seg),
        toml::Value::Array(a) => seg.parse::<usize>().ok().and_then(|i| a.get(i)),
        _ => None,
    }
}

fn child_mut<'a>(v: &'a mut toml::Value, seg: &str) -> Option<&'a mut toml::Value> {
    match v {
        toml::Value::Table(t) => t.get_mut(seg),
        toml::Value::Array(a) => seg.parse::<usize>().ok().and_then(|i| a.get_mut(i)),
        _ => None,
    }
}

fn is_leaf(v: &toml::Value) -> bool {
    !matches!(v, toml::Value::Table(_) | toml::Value::Array(_))
}

fn leaves_into(v: &toml::Value, prefix: &str, out: &mut Vec<String>) {
    let join = |k: &str| {
        if prefix.is_empty() {
            k.to_string()
        } else {
            format!("{prefix}.{k}")
        }
    };
    match v {
        toml::Value::Table(t) => t.iter().for_each(|(k, c)| leaves_into(c, &join(k), out)),
        toml::Value::Array(a) => a
            .iter()
            .enumerate()
            .for_each(|(i, c)| leaves_into(c, &join(&i.to_string()), out)),
        _ => out.push(prefix.to_string()),
    }
}

/// Levenshtein distance on characters.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diag = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let up = row[j + 1];
            row[j + 1] = (up + 1).min(row[j] + 1).min(diag + usize::from(ca != *cb));
            diag = up;
        }
    }
    row[b.len()]
}

/// The `k` leaf paths nearest to `path` by edit distance (ties in the file's order).
pub fn nearest<'a>(path: &str, leaves: &'a [String], k: usize) -> Vec<&'a str> {
    let mut d: Vec<(usize, usize, &str)> = leaves
        .iter()
        .enumerate()
        .map(|(i, l)| (edit_distance(path, l), i, l.as_str()))
        .collect();
    d.sort();
    d.into_iter().take(k).map(|x| x.2).collect()
}

/// `value` converted to the TOML type of the existing leaf `old`, or why not.
pub fn convert(old: &toml::Value, value: &ParamValue) -> std::result::Result<toml::Value, String> {
    use toml::Value as T;
    let text = match value {
        ParamValue::Text(t) => Some(t.trim()),
        _ => None,
    };
    let finite = |x: f64| {
        if x.is_finite() {
            Ok(x)
        } else {
            Err(format!("expected a finite number, got {x}"))
        }
    };
    match old {
        T::Float(_) => match value {
            ParamValue::Float(x) => Ok(T::Float(finite(*x)?)),
            ParamValue::Int(i) => Ok(T::Float(*i as f64)),
            ParamValue::Text(_) => match text.and_then(|t| t.parse::<f64>().ok()) {
                Some(x) => Ok(T::Float(finite(x)?)),
                None => Err(format!("expected a number, got `{value}`")),
            },
            ParamValue::Bool(_) => Err(format!("expected a number, got `{value}`")),
        },
        T::Integer(_) => {
            let x = match value {
                ParamValue::Int(i) => return Ok(T::Integer(*i)),
                ParamValue::Float(x) => Some(*x),
                ParamValue::Text(t) => match t.trim().parse::<i64>() {
                    Ok(i) => return Ok(T::Integer(i)),
                    Err(_) => t.trim().parse::<f64>().ok(),
                },
                ParamValue::Bool(_) => None,
            };
            match x {
                Some(x) if x.is_finite() && x.fract() == 0.0 && x.abs() < 9.0e15 => {
                    Ok(T::Integer(x as i64))
                }
                _ => Err(format!("expected an integer, got `{value}`")),
            }
        }
        T::Boolean(_) => match (value, text) {
            (ParamValue::Bool(b), _) => Ok(T::Boolean(*b)),
            (_, Some("true")) => Ok(T::Boolean(true)),
            (_, Some("false")) => Ok(T::Boolean(false)),
            _ => Err(format!("expected true or false, got `{value}`")),
        },
        T::String(_) => match value {
            ParamValue::Text(t) => Ok(T::String(t.clone())),
            _ => Err(format!("expected text, got `{value}`")),
        },
        _ => Err("this leaf cannot be set".into()),
    }
}

impl Scenario {
    /// The scenario as a TOML tree (what [`Scenario::to_toml`] writes).
    /// Fields that a file may leave out at their default and the writer skips (`timing.steps`,
    /// `[walk]`, `[walk.double_support]`, `walk.trunk_steer`) are present in the tree, so that they have paths.
    fn tree(&self) -> Result<toml::Value> {
        let err = |e: toml::ser::Error| Error::input("scenario", e.to_string());
        let mut t = toml::Value::try_from(self).map_err(err)?;
        if let Some(tbl) = t.as_table_mut() {
            if let Some(tm) = tbl.get_mut("timing").and_then(|v| v.as_table_mut()) {
                tm.entry("steps")
                    .or_insert(toml::Value::Integer(self.timing.steps as i64));
            }
            if !tbl.contains_key("walk") {
                tbl.insert(
                    "walk".into(),
                    toml::Value::try_from(&self.walk).map_err(err)?,
                );
            }
            if let Some(w) = tbl.get_mut("walk").and_then(|v| v.as_table_mut()) {
                if !w.contains_key("double_support") {
                    w.insert(
                        "double_support".into(),
                        toml::Value::try_from(&self.walk.double_support).map_err(err)?,
                    );
                }
                if !w.contains_key("trunk_steer") {
                    w.insert(
                        "trunk_steer".into(),
                        toml::Value::try_from(self.walk.trunk_steer).map_err(err)?,
                    );
                }
            }
        }
        Ok(t)
    }

    /// Every leaf path (a number, flag or text that [`Scenario::set_path`] can set), in the
    /// file's order. Absent optional fields have no path.
    pub fn leaf_paths(&self) -> Vec<String> {
        let mut out = Vec::new();
        if let Ok(t) = self.tree() {
            leaves_into(&t, "", &mut out);
        }
        out
    }

    /// The error for a path that names no leaf: it names the three nearest valid paths.
    fn unknown_path(&self, path: &str, why: &str) -> Error {
        let leaves = self.leaf_paths();
        let near = nearest(&canonical(path), &leaves, 3).join(", ");
        Error::input(path, format!("{why}; nearest valid paths: {near}"))
    }

    /// The leaf at `path`, or an error naming the nearest valid paths.
    pub fn get_path(&self, path: &str) -> Result<toml::Value> {
        let tree = self.tree()?;
        let mut v = &tree;
        for s in segments(path) {
            v = child(v, &s).ok_or_else(|| self.unknown_path(path, "unknown path"))?;
        }
        if !is_leaf(v) {
            return Err(self.unknown_path(path, "a table or array, not a value"));
        }
        Ok(v.clone())
    }

    /// A copy with every `(path, value)` set at once, deserialised and validated as a scenario
    /// file is. Errors: an unknown path (names the nearest valid ones), a value of the wrong
    /// type, or a scenario that fails validation (names the path(s) and the field).
    pub fn with_values(&self, values: &[(&str, &ParamValue)]) -> Result<Scenario> {
        let mut tree = self.tree()?;
        for (path, value) in values {
            let mut v = &mut tree;
            for s in segments(path) {
                match child_mut(v, &s) {
                    Some(c) => v = c,
                    None => return Err(self.unknown_path(path, "unknown path")),
                }
            }
            if !is_leaf(v) {
                return Err(self.unknown_path(path, "a table or array, not a value"));
            }
            *v = convert(v, value).map_err(|m| Error::input(*path, m))?;
        }
        let which = || {
            values
                .iter()
                .map(|(p, v)| format!("{p} = {v}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let mut sc: Scenario = tree
            .try_into()
            .map_err(|e: toml::de::Error| Error::input(which(), e.message().trim().to_string()))?;
        sc.validate()
            .map_err(|e| Error::input(which(), e.to_string()))?;
        sc.base_dir = self.base_dir.clone();
        Ok(sc)
    }

    /// Sets the leaf at `path` (see [`Scenario::with_values`]); on error `self` is unchanged.
    pub fn set_path(&mut self, path: &str, value: &ParamValue) -> Result<()> {
        *self = self.with_values(&[(path, value)])?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_read_and_set_the_leaves_the_file_spells() {
        let mut sc = Scenario::paper();
        assert_eq!(
            sc.get_path("control.zmp_pid.kp.2.max").unwrap(),
            toml::Value::Float(1.0)
        );
        sc.set_path("control.zmp_pid.kp.2.max", &2.5.into())
            .unwrap();
        assert_eq!(sc.control.zmp_pid.kp[2].max, 2.5);
        sc.set_path("perturbation.offsets_deg.9", &"3".into())
            .unwrap();
        assert_eq!(sc.perturbation.offsets_deg["9"], 3.0);
        sc.set_path("body.mass_kg", &ParamValue::Int(80)).unwrap();
        assert_eq!(sc.body.mass_kg, 80.0);
        sc.set_path("control.fuzzy.output_scale", &"0.25".into())
            .unwrap();
        assert_eq!(sc.control.fuzzy.output_scale, 0.25);
        sc.set_path("timing.end_at_touchdown", &"false".into())
            .unwrap();
        assert!(!sc.timing.end_at_touchdown);
        sc.set_path("timing.substeps", &2.0.into()).unwrap();
        assert_eq!(sc.timing.substeps, 2);
        sc.set_path("control.local", &"fuzzy".into()).unwrap();
        assert_eq!(sc.control.local, crate::scenario::LocalKind::Fuzzy);
        // The validate spelling and quoted keys are the same paths.
        sc.set_path("control.zmp_pid.kp[0].max", &0.2.into())
            .unwrap();
        sc.set_path("perturbation.offsets_deg.\"15\"", &(-1.0).into())
            .unwrap();
        assert_eq!(sc.control.zmp_pid.kp[0].max, 0.2);
        assert_eq!(sc.perturbation.offsets_deg["15"], -1.0);
    }

    #[test]
    fn unknown_paths_name_the_nearest_and_bad_values_the_field() {
        let mut sc = Scenario::paper();
        let before = sc.clone();
        let e = sc
            .set_path("control.zmp_pid.kp.2.mx", &1.0.into())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("nearest valid paths: control.zmp_pid.kp.2.max"),
            "{e}"
        );
        let e = sc
            .set_path("body.mass", &1.0.into())
            .unwrap_err()
            .to_string();
        assert!(e.contains("body.mass_kg"), "{e}");
        let e = sc.set_path("control.zmp_pid.kp", &1.0.into()).unwrap_err();
        assert!(e.to_string().contains("not a value"), "{e}");
        let e = sc.set_path("control.zmp_pid.kp.7.max", &1.0.into());
        assert!(e.unwrap_err().to_string().contains("unknown path"));
        // No key is created: the perturbation has no joint 10.
        assert!(
            sc.set_path("perturbation.offsets_deg.10", &1.0.into())
                .is_err()
        );
        // Validation: min above max names the field.
        let e = sc
            .set_path("control.zmp_pid.kp.2.max", &(-1.0).into())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("control.zmp_pid.kp[2]") && e.contains("above max"),
            "{e}"
        );
        let e = sc.set_path("timing.substeps", &1.5.into()).unwrap_err();
        assert!(e.to_string().contains("integer"), "{e}");
        let e = sc.set_path("body.mass_kg", &"heavy".into()).unwrap_err();
        assert!(e.to_string().contains("expected a number"), "{e}");
        let e = sc.set_path("control.local", &"pd".into()).unwrap_err();
        assert!(e.to_string().contains("control.local = pd"), "{e}");
        assert!(sc.set_path("body.mass_kg", &f64::NAN.into()).is_err());
        assert_eq!(sc, before);
    }

    #[test]
    fn leaf_paths_cover_the_file_and_edit_distance_is_levenshtein() {
        let sc = Scenario::paper();
        let l = sc.leaf_paths();
        for p in [
            "control.zmp_pid.kp.2.max",
            "perturbation.offsets_deg.9",
            "body.mass_kg",
            "control.fuzzy.output_scale",
            "gait.joints_deg.7.10",
            "control.twins.3.sign",
        ] {
            assert!(l.iter().any(|x| x == p), "{p}");
        }
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("same", "same"), 0);
    }
}
