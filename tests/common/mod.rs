//! Helpers shared by the integration tests (each test crate uses a part of them).
#![allow(dead_code)]

use halfstep::scenario::Scenario;
use std::path::Path;

/// A shipped scenario from `scenarios/`.
pub fn scenario(name: &str) -> Scenario {
    Scenario::load(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenarios")
            .join(name),
    )
    .unwrap()
}

/// Sets a private, 0700 `XDG_RUNTIME_DIR` when none is set (lavapipe wants one). Call it once,
/// inside a `OnceLock` initialisation, before any adapter exists: other test threads are then
/// blocked on that cell and read no environment meanwhile.
pub fn private_xdg_runtime_dir() {
    if std::env::var_os("XDG_RUNTIME_DIR").is_some() {
        return;
    }
    let dir = std::env::temp_dir().join(format!("halfstep-xdg-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&dir);
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let _ = std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700));
    }
    // SAFETY: see the function's doc: called once before any thread reads the environment.
    unsafe { std::env::set_var("XDG_RUNTIME_DIR", &dir) };
}
