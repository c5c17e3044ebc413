//! The workbench's recovery file (`recovery.toml` in the config folder): the scenario's
//! `to_recovery_toml` (its base folder on the first line, then `to_toml`), written by
//! `App::write_recovery` through the atomic write and restored with `Scenario::load_recovery`.
//! The same reader as a scenario file; this target adds the trip through a real file: what is
//! restored is what was written, base folder included.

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
    // The scenario came from another folder (its relative paths resolve there).
    let mut sc = sc;
    let from = dir.join("scenario folder \"quoted\" ü");
    sc.base_dir = Some(from.clone());
    halfstep::io::write_atomic(&path, sc.to_recovery_toml().as_bytes())
        .expect("write recovery.toml");
    let back = Scenario::load_recovery(&path)
        .unwrap_or_else(|e| panic!("recovery file does not load: {e}"));
    assert_eq!(back.base_dir.as_deref(), Some(from.as_path()));
    assert_eq!(back, sc, "restored scenario differs from the one written");
    assert_eq!(back.hash(), sc.hash(), "restored scenario has another hash");
}
