//! The body file (`model::BodyTable::from_toml`, `body.file` of a scenario) and the humanoid
//! built from it (`model::build_humanoid`).

use super::{model_problems, names_file, one_line, text};
use halfstep::model::{Actuator, BodyTable, build_humanoid};

/// The file name the target reads its input as.
pub const FILE: &str = "fuzz-body.toml";

/// Parses `data` as a body file: an error names the file (and the line, for TOML syntax); a
/// table that validates has only finite numbers (joint limits may be infinite, never NaN),
/// round-trips through its TOML form, and builds the 75 kg, 1.75 m humanoid without a
/// non-finite mass, inertia, placement or torque at rest (or refuses with one line).
pub fn check(data: &[u8]) {
    let text = text(data);
    let t = match BodyTable::from_toml(&text, FILE) {
        Err(e) => return names_file(&e.to_string(), FILE, &text, false),
        Ok(t) => t,
    };
    let tree = toml::Value::try_from(&t).expect("a validated body table serialises");
    let mut bad = Vec::new();
    super::non_finite(&tree, "", &["joint_limits_deg"], &mut bad);
    for (k, l) in &t.joint_limits_deg {
        if l.iter().any(|x| x.is_nan()) {
            bad.push(format!("joint_limits_deg.{k}"));
        }
    }
    assert!(
        bad.is_empty(),
        "validated body file has non-finite numbers: {bad:?}"
    );
    let written = toml::to_string_pretty(&t).expect("a body table writes");
    let back = BodyTable::from_toml(&written, "round-trip.toml")
        .unwrap_or_else(|e| panic!("the written body file does not read back: {e}\n{written}"));
    let (a, b) = (format!("{t:?}"), format!("{back:?}"));
    assert!(a == b, "round trip changed the body table:\n{a}\n!=\n{b}");
    match build_humanoid(&t, 75.0, 1.75, &|_| Actuator::Ideal) {
        Ok(m) => {
            let p = model_problems(&m);
            assert!(p.is_empty(), "humanoid from a validated body file: {p:?}");
        }
        Err(e) => one_line(&e.to_string()),
    }
}
