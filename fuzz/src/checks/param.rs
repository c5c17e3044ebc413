//! `--param PATH=VALUES` (`sweep::Param::parse`) applied through `Scenario::with_values` /
//! `set_path`, as `halfstep sweep` and the Python package apply them, on a shipped scenario.

use super::{one_line, text};
use halfstep::scenario::Scenario;
use halfstep::sweep::{Param, ParamValue};
use std::sync::OnceLock;

const BASES: [(&str, &str); 3] = [
    (
        "paper-pid",
        include_str!("../../../scenarios/paper-pid.toml"),
    ),
    (
        "paper-fuzzy",
        include_str!("../../../scenarios/paper-fuzzy.toml"),
    ),
    ("walk-pid", include_str!("../../../scenarios/walk-pid.toml")),
];

fn bases() -> &'static [Scenario] {
    static B: OnceLock<Vec<Scenario>> = OnceLock::new();
    B.get_or_init(|| {
        BASES
            .iter()
            .map(|(n, t)| Scenario::from_toml(t, n).expect("shipped scenario"))
            .collect()
    })
}

/// The leaf's value as a `ParamValue` (to set it back).
fn param_of(v: &toml::Value) -> Option<ParamValue> {
    Some(match v {
        toml::Value::Float(x) => ParamValue::Float(*x),
        toml::Value::Integer(i) => ParamValue::Int(*i),
        toml::Value::Boolean(b) => ParamValue::Bool(*b),
        toml::Value::String(s) => ParamValue::Text(s.clone()),
        _ => return None,
    })
}

/// Input: the first byte picks the base scenario (paper-pid, paper-fuzzy, walk-pid), the rest
/// is one `--param` spec per line. Each spec parses or fails with a one-line `--param` error;
/// each of its values (the first and the last) is set alone and all first values
/// together: an error is one line naming the path(s); a scenario that validates keeps the
/// scenario promises ([`super::scenario::valid`]), reads back the value set, and setting the
/// old value again gives back the base's hash.
pub fn check(data: &[u8]) {
    let Some((&pick, rest)) = data.split_first() else {
        return;
    };
    let base = &bases()[pick as usize % BASES.len()];
    let text = text(rest);
    let mut firsts: Vec<(String, ParamValue)> = Vec::new();
    for spec in text.lines().take(8) {
        let p = match Param::parse(spec) {
            Ok(p) => p,
            Err(e) => {
                let m = e.to_string();
                one_line(&m);
                assert!(m.starts_with("--param: "), "{m}");
                continue;
            }
        };
        assert!(!p.is_empty(), "a parsed --param has no value");
        let n = p.len();
        let ks = if n > 1 { vec![0, n - 1] } else { vec![0] };
        for k in ks {
            set_one(base, &p.path, &p.value(k));
        }
        firsts.push((p.path.clone(), p.value(0)));
    }
    if firsts.len() > 1 {
        let vals: Vec<(&str, &ParamValue)> = firsts.iter().map(|(p, v)| (p.as_str(), v)).collect();
        match base.with_values(&vals) {
            Ok(sc) => super::scenario::valid_text(&sc),
            Err(e) => one_line(&e.to_string()),
        }
    }
}

fn set_one(base: &Scenario, path: &str, v: &ParamValue) {
    let mut sc = base.clone();
    match sc.set_path(path, v) {
        Err(e) => {
            let m = e.to_string();
            one_line(&m);
            let named = halfstep::error::printable(path.to_string());
            assert!(
                m.starts_with(&named),
                "error does not name the path `{named}`: {m}"
            );
            assert_eq!(&sc, base, "a failed set_path changed the scenario");
        }
        Ok(()) => {
            // The text promises always; the model and the fuzzy system where the path
            // reaches them (each costs a build).
            super::scenario::valid_text(&sc);
            if path.starts_with("body.") {
                super::scenario::valid_model(&sc);
            }
            if path.starts_with("control.fuzzy") || path == "control.local" {
                super::scenario::valid_fuzzy(&sc);
            }
            let old = base.get_path(path).expect("a path that was set exists");
            let new = sc.get_path(path).expect("a path that was set exists");
            let want = halfstep::sweep::convert(&old, v).expect("the value that was set converts");
            // Integers stay integers, floats compare by value.
            assert_eq!(new, want, "`{path}` reads back {new} after setting {v}");
            let back = param_of(&old).expect("a leaf");
            sc.set_path(path, &back)
                .unwrap_or_else(|e| panic!("setting `{path}` back to {old} fails: {e}"));
            assert_eq!(
                sc.hash(),
                base.hash(),
                "setting `{path}` back changed the hash"
            );
        }
    }
}
