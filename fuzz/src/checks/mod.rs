//! The checks of every fuzz target, as plain functions: `check(data)` panics when an input
//! breaks a promise of the reader it feeds. Shared by the libFuzzer targets (`fuzz/`, nightly)
//! and the stable replay test `tests/fuzz_corpus.rs` (included there with `#[path]`), so a
//! corpus file or a regression input is judged by the same code on both.
//!
//! The promises, for every reader: no panic; an error is one line that names the file (and,
//! where the reader knows it, a line within the file); a successful read round-trips (written
//! by halfstep's own writer and read again it gives the same value, the same
//! `Scenario::hash`); nothing non-finite gets through to the simulation.

#![allow(dead_code)]

pub mod body;
pub mod dynamics;
pub mod fis;
pub mod fll;
pub mod param;
pub mod recovery;
pub mod resume;
pub mod scenario;
pub mod settings;
pub mod urdf;

use halfstep::dynamics::{self as dyn_, Data};
use halfstep::model::Model;

/// The input as text, as `read_to_string` would give it to the reader (invalid UTF-8 replaced:
/// the readers take `&str`; a file that is not UTF-8 is refused by `read_to_string` before them).
pub fn text(data: &[u8]) -> String {
    String::from_utf8_lossy(data).into_owned()
}

/// Panics unless `msg` is one non-empty printable line (no newline, carriage return, NUL or
/// other control character: it is printed after `halfstep: ` on a terminal).
pub fn one_line(msg: &str) {
    assert!(!msg.trim().is_empty(), "empty error message");
    assert!(
        !msg.chars().any(|c| c.is_control() && c != '\t'),
        "error message is not one printable line: {msg:?}"
    );
}

/// The line number `msg` gives right after `file:` (`file:LINE: …` / `file:LINE`), if any.
pub fn line_of(msg: &str, file: &str) -> Option<usize> {
    let rest = msg.strip_prefix(file)?.strip_prefix(':')?;
    let digits: String = rest.chars().take_while(char::is_ascii_digit).collect();
    digits.parse().ok()
}

/// Panics unless `msg` is one line starting with `file`, and a line it names right after
/// `file:` lies within `text` (1 ..= lines, counting a last line without its newline; 0 is
/// `Error::Parse`'s "the file as a whole"). With `need_line`, a line must be named.
pub fn names_file(msg: &str, file: &str, text: &str, need_line: bool) {
    one_line(msg);
    assert!(msg.starts_with(file), "error does not name {file}: {msg:?}");
    match line_of(msg, file) {
        Some(l) => {
            let lines = text.matches('\n').count() + 1;
            assert!(
                l <= lines,
                "error names line {l} of a {lines}-line file: {msg:?}"
            );
        }
        None => assert!(!need_line, "error names no line: {msg:?}"),
    }
}

/// The dotted paths of the non-finite floats in a TOML tree (`skip`: subtrees left out).
pub fn non_finite(v: &toml::Value, prefix: &str, skip: &[&str], out: &mut Vec<String>) {
    if skip.contains(&prefix) {
        return;
    }
    let join = |k: &str| {
        if prefix.is_empty() {
            k.to_string()
        } else {
            format!("{prefix}.{k}")
        }
    };
    match v {
        toml::Value::Float(x) if !x.is_finite() => out.push(format!("{prefix} = {x}")),
        toml::Value::Table(t) => t
            .iter()
            .for_each(|(k, c)| non_finite(c, &join(k), skip, out)),
        toml::Value::Array(a) => a
            .iter()
            .enumerate()
            .for_each(|(i, c)| non_finite(c, &join(&i.to_string()), skip, out)),
        _ => {}
    }
}

fn finite3(v: halfstep::spatial::V3) -> bool {
    v.x.is_finite() && v.y.is_finite() && v.z.is_finite()
}

fn finite33(m: &halfstep::spatial::M3) -> bool {
    m.m.iter().flatten().all(|x| x.is_finite())
}

/// What is non-finite (or a negative mass) in a model, and in its inverse dynamics at rest:
/// the numbers the simulation starts from. Joint limits may be infinite (a continuous joint),
/// never NaN.
pub fn model_problems(m: &Model) -> Vec<String> {
    let mut out = Vec::new();
    for (i, l) in m.links.iter().enumerate() {
        let inr = &l.inertia;
        if !(inr.mass_kg.is_finite() && inr.mass_kg >= 0.0) {
            out.push(format!("link {i} `{}`: mass {}", l.name, inr.mass_kg));
        }
        if !finite3(inr.com_m) || !finite33(&inr.i_com) {
            out.push(format!("link {i} `{}`: non-finite CoM or inertia", l.name));
        }
        if !l.sole_m.iter().all(|p| finite3(*p)) {
            out.push(format!("link {i} `{}`: non-finite sole point", l.name));
        }
        let shape_ok = match &l.shape {
            None => true,
            Some(halfstep::model::Shape::Capsule { a_m, b_m, radius_m }) => {
                finite3(*a_m) && finite3(*b_m) && radius_m.is_finite()
            }
            Some(halfstep::model::Shape::Box { center_m, half_m }) => {
                finite3(*center_m) && finite3(*half_m)
            }
        };
        if !shape_ok {
            out.push(format!("link {i} `{}`: non-finite drawing shape", l.name));
        }
    }
    for (i, j) in m.joints.iter().enumerate() {
        if !finite3(j.placement.p) || !finite33(&j.placement.r) {
            out.push(format!("joint {i} `{}`: non-finite placement", j.name));
        }
        if j.limits_rad.0.is_nan() || j.limits_rad.1.is_nan() {
            out.push(format!("joint {i} `{}`: NaN limit", j.name));
        }
    }
    if !(m.total_mass_kg.is_finite() && m.total_mass_kg >= 0.0) {
        out.push(format!("total mass {}", m.total_mass_kg));
    }
    if out.is_empty() {
        let n = m.nv();
        let zero = vec![0.0; n];
        let mut d = Data::new(m);
        let tau = dyn_::rnea(m, &mut d, &zero, &zero, &zero).to_vec();
        if !tau.iter().all(|t| t.is_finite()) {
            out.push("RNEA at rest: non-finite torque".into());
        }
        if !finite3(d.root_wrench.f) || !finite3(d.root_wrench.n) {
            out.push("RNEA at rest: non-finite ground reaction".into());
        }
        // A tree whose links carry no mass (an imported robot can keep all of it in the root,
        // which the fixed-base model leaves out) has no centre of mass: 0/0 (found by `urdf`).
        if m.total_mass_kg > 0.0 && !finite3(dyn_::center_of_mass(m, &mut d, &zero)) {
            out.push("non-finite centre of mass".into());
        }
    }
    out
}

/// Files of a corpus or regression folder, sorted (README files skipped).
pub fn files_in(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut v: Vec<_> = match std::fs::read_dir(dir) {
        Ok(rd) => rd
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.is_file())
            .filter(|p| p.file_name().is_some_and(|n| n != "README.md"))
            .collect(),
        Err(_) => Vec::new(),
    };
    v.sort();
    v
}
