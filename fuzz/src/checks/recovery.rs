//! The workbench's recovery file (`recovery.toml` in the config folder): the scenario's
//! `to_toml`, written by `App::write_recovery` through the atomic write and restored with
//! `Scenario::load`. The same reader as a scenario file; this target adds the trip through a
//! real file: what is restored is what was written.

use super::{names_file, text};
use halfstep::scenario::Scenario;

/// Parses `data` as a recovery file; a scenario that reads is written as the workbench writes
/// it and loaded from disk again, which must give the same scenario and hash.
pub fn check(data: &[u8]) {
    let text = text(data);
    let sc = match Scenario::from_toml(&text, "recovery.toml") {
        Err(e) => return names_file(&e.to_string(), "recovery.toml", &text, false),
        Ok(sc) => sc,
    };
    super::scenario::valid(&sc);
    let dir = std::env::temp_dir().join(format!("halfstep-fuzz-recovery-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temporary folder");
    let path = dir.join("recovery.toml");
    halfstep::io::write_atomic(&path, sc.to_toml().as_bytes()).expect("write recovery.toml");
    let back = Scenario::load(&path).unwrap_or_else(|e| panic!("recovery file does not load: {e}"));
    assert_eq!(back.base_dir.as_deref(), Some(dir.as_path()));
    let mut same = back.clone();
    same.base_dir = None;
    assert_eq!(same, sc, "restored scenario differs from the one written");
    assert_eq!(back.hash(), sc.hash(), "restored scenario has another hash");
}
