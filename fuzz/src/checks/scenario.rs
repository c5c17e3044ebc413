//! Scenario TOML (`Scenario::from_toml`, what `Scenario::load` runs on a file's text).

use super::{model_problems, names_file, non_finite, text};
use halfstep::scenario::Scenario;

/// The file name the target reads its input as.
pub const FILE: &str = "fuzz-scenario.toml";

/// Parses `data` as a scenario file and checks the promises (see [`valid`]).
pub fn check(data: &[u8]) {
    let text = text(data);
    match Scenario::from_toml(&text, FILE) {
        Err(e) => names_file(&e.to_string(), FILE, &text, false),
        Ok(sc) => valid(&sc),
    }
}

/// What a scenario that validated promises: only finite numbers (the inline fuzzy system is
/// the fuzzy loader's, checked through it); a body size that `build_model` refuses unless
/// finite; `to_toml` read again gives an equal scenario with the same hash and the same text;
/// the built-in body builds into a finite model; the inline fuzzy system, if it loads, is one
/// the `fis` checks accept.
pub fn valid(sc: &Scenario) {
    valid_text(sc);
    valid_model(sc);
    valid_fuzzy(sc);
}

/// Only finite numbers, and the TOML round trip (same scenario, hash and text).
pub fn valid_text(sc: &Scenario) {
    let tree = toml::Value::try_from(sc).expect("a validated scenario serialises");
    let mut bad = Vec::new();
    non_finite(&tree, "", &["control.fuzzy.inline", "body"], &mut bad);
    assert!(
        bad.is_empty(),
        "validated scenario has non-finite numbers: {bad:?}"
    );
    let written = sc.to_toml();
    assert!(!written.is_empty(), "to_toml wrote nothing");
    let again = Scenario::from_toml(&written, "round-trip.toml")
        .unwrap_or_else(|e| panic!("to_toml's text does not read back: {e}\n{written}"));
    assert_eq!(&again, sc, "round trip changed the scenario");
    assert_eq!(again.hash(), sc.hash(), "round trip changed the hash");
    assert_eq!(again.to_toml(), written, "round trip changed the text");
    assert!(
        sc.samples() >= 10,
        "validated scenario has {} samples",
        sc.samples()
    );
}

/// The built-in body (when no body file and no robot is named) builds into a finite model, or refuses with
/// one line.
pub fn valid_model(sc: &Scenario) {
    // Files named in the scenario (a body file, a `[model]` robot's URDF and map) are not read
    // here (a fuzzer must not read /dev/zero).
    if sc.body.file.is_none() && sc.model.is_none() {
        match sc.build_model() {
            Ok(m) => {
                let p = model_problems(&m);
                assert!(p.is_empty(), "scenario's model: {p:?}");
                assert!(sc.body.mass_kg.is_finite() && sc.body.height_m.is_finite());
            }
            Err(e) => super::one_line(&e.to_string()),
        }
    }
}

/// The inline (or built-in) fuzzy system loads into one the `fis` checks accept, or refuses
/// with one line.
pub fn valid_fuzzy(sc: &Scenario) {
    let builtin = matches!(
        sc.control.fuzzy.file.as_deref(),
        None | Some("builtin:paper-regulator")
    );
    if sc.control.fuzzy.inline.is_some() || builtin {
        match halfstep::sim::load_fis(sc) {
            Ok(fis) => super::fis::system_ok(&fis),
            Err(e) => super::one_line(&e.to_string()),
        }
    }
}
