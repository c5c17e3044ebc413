//! Helpers shared by the integration tests.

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
