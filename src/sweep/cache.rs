//! The reference cache of a sweep: the model and the semi-inverse reference solved once per
//! distinct body and gait, shared by every thread.

use crate::error::{Error, Result};
use crate::gait::{self, Reference};
use crate::model::Model;
use crate::scenario::Scenario;
use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

/// The parts of a scenario that the model and the reference depend on, serialised: the robot
/// (`[model]`) or the body, actuator, gait, ZMP path, the timing's duration, sample time and
/// substeps, and the base directory (paths in the scenario are relative to it); None when they
/// cannot be serialised.
pub fn reference_bytes(sc: &Scenario) -> Option<Vec<u8>> {
    let t = &sc.timing;
    serde_json::to_vec(&(
        &sc.model,
        &sc.body,
        &sc.actuator,
        &sc.gait,
        &sc.zmp_reference,
        t.duration_s,
        t.sample_s,
        t.substeps,
        &sc.base_dir,
    ))
    .ok()
}

/// A 64-bit hash of [`reference_bytes`] (the workbench keys its cached reference by it); None
/// when these cannot be serialised (then nothing is reused).
pub fn reference_key(sc: &Scenario) -> Option<u64> {
    use std::hash::{Hash, Hasher};
    let bytes = reference_bytes(sc)?;
    let mut h = std::collections::hash_map::DefaultHasher::new();
    bytes.hash(&mut h);
    Some(h.finish())
}

/// A solved model and reference, or the error that stopped the solve (as text: every point
/// that shares the body and gait gets the same error).
pub type Solved = std::result::Result<(Arc<Model>, Arc<Reference>), String>;

/// Model + reference per distinct [`reference_bytes`] (exact, no hash collisions), solved
/// once: a second thread asking for the same key while the first solves waits for it.
/// `Sync`: share one `&ReferenceCache` across rayon threads.
#[derive(Default)]
pub struct ReferenceCache {
    map: Mutex<HashMap<Vec<u8>, Arc<OnceLock<Solved>>>>,
}

fn solve(sc: &Scenario) -> Solved {
    let model = sc.build_model().map_err(|e| e.to_string())?;
    let r = gait::reference(sc, &model).map_err(|e| format!("reference motion: {e}"))?;
    Ok((Arc::new(model), Arc::new(r)))
}

impl ReferenceCache {
    /// An empty cache.
    pub fn new() -> ReferenceCache {
        ReferenceCache::default()
    }

    /// The model and reference of `sc`, solved on the first request for its key.
    pub fn get(&self, sc: &Scenario) -> Result<(Arc<Model>, Arc<Reference>)> {
        let Some(key) = reference_bytes(sc) else {
            return solve(sc).map_err(|m| Error::input("reference", m));
        };
        let cell = {
            let mut map = self.map.lock().unwrap_or_else(|p| p.into_inner());
            Arc::clone(map.entry(key).or_default())
        };
        cell.get_or_init(|| solve(sc))
            .clone()
            .map_err(|m| Error::input("reference", m))
    }

    /// How many distinct bodies and gaits have been asked for.
    pub fn len(&self) -> usize {
        self.map.lock().unwrap_or_else(|p| p.into_inner()).len()
    }

    /// Whether nothing has been asked for yet.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_key_follows_what_the_reference_depends_on() {
        let sc = Scenario::paper();
        let mut control = sc.clone();
        control.control.zmp_pid.kp[0].max = 0.5;
        control.perturbation.offsets_deg.insert("9".into(), 1.0);
        assert_eq!(reference_key(&control), reference_key(&sc));
        let mut body = sc.clone();
        body.body.mass_kg = 80.0;
        assert_ne!(reference_key(&body), reference_key(&sc));
        let mut timing = sc.clone();
        timing.timing.sample_s = 0.002;
        assert_ne!(reference_bytes(&timing), reference_bytes(&sc));
        // A robot, and the other sole of it, are other models.
        let mut robot = sc.clone();
        robot.model = Some(crate::scenario::ModelSource {
            urdf: "r.urdf".into(),
            map: "r.toml".into(),
            support: crate::scenario::Side::Right,
            package_path: Vec::new(),
            srdf: None,
            posture: None,
            lock: Vec::new(),
        });
        assert_ne!(reference_bytes(&robot), reference_bytes(&sc));
        let mut left = robot.clone();
        left.model.as_mut().unwrap().support = crate::scenario::Side::Left;
        assert_ne!(reference_bytes(&left), reference_bytes(&robot));
    }

    #[test]
    fn one_solve_per_body_shared_across_threads() {
        let cache = ReferenceCache::new();
        let sc = Scenario::paper();
        let mut other = sc.clone();
        other.control.zone_mm = 4.0;
        let (a, b) = std::thread::scope(|s| {
            let h = s.spawn(|| cache.get(&sc).unwrap());
            let b = cache.get(&other).unwrap();
            (h.join().unwrap(), b)
        });
        assert!(Arc::ptr_eq(&a.1, &b.1));
        assert_eq!(cache.len(), 1);
    }
}
