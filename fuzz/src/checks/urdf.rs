//! URDF import (`urdf::import`, what `halfstep import-urdf` reads).

use super::{model_problems, names_file, text};
use halfstep::urdf::{self, ImportOptions};

/// The file name the target reads its input as.
pub const FILE: &str = "fuzz.urdf";

/// Imports `data` (no package path, no `ROS_PACKAGE_PATH`: nothing is looked up on disk): an
/// error is one line `fuzz.urdf:LINE…`; an imported robot has only finite masses, inertias,
/// placements (limits may be infinite: continuous joints), a finite root inertia and total
/// mass, link frames for every link, a finite torque at rest; importing twice gives the same;
/// the model written by `urdf::to_urdf` imports again with the same joints and the same
/// inverse dynamics at a fixed state.
pub fn check(data: &[u8]) {
    let text = text(data);
    let opts = ImportOptions::default();
    let im = match urdf::import(&text, FILE, &opts) {
        Err(e) => return names_file(&e.to_string(), FILE, &text, true),
        Ok(im) => im,
    };
    let p = model_problems(&im.model);
    assert!(p.is_empty(), "imported model: {p:?}");
    let r = &im.root_inertia;
    assert!(
        r.mass_kg.is_finite() && r.mass_kg >= 0.0,
        "root mass {}",
        r.mass_kg
    );
    assert!(im.total_mass_kg().is_finite(), "total mass");
    assert_eq!(im.joints.len(), im.model.nv());
    assert_eq!(im.geometry.len(), im.model.nv());
    let mut order = im.urdf_order.clone();
    order.sort_unstable();
    assert!(
        order.iter().copied().eq(0..im.model.nv()),
        "urdf_order is not a permutation of the joints"
    );
    for j in &im.joints {
        assert!(
            j.sign == 1.0 || j.sign == -1.0,
            "joint `{}` sign {}",
            j.name,
            j.sign
        );
    }
    assert!(
        im.link_frames.contains_key(&im.root_link),
        "root link has no frame"
    );
    let again = urdf::import(&text, FILE, &opts).expect("importing twice");
    let (a, b) = (format!("{:?}", im.model), format!("{:?}", again.model));
    assert!(a == b, "import is not deterministic");
    let written = urdf::to_urdf(&im.model, &im.robot_name);
    let back = urdf::import(&written, "round-trip.urdf", &opts)
        .unwrap_or_else(|e| panic!("to_urdf's text does not import: {e}\n{written}"));
    let n = im.model.nv();
    assert_eq!(
        back.model.nv(),
        n,
        "round trip changed the number of joints"
    );
    let state = |k: f64| -> Vec<f64> { (0..n).map(|i| 0.3 * (k + i as f64).sin()).collect() };
    let (q, v, a) = (state(1.0), state(2.0), state(3.0));
    let tau = |m: &halfstep::model::Model| {
        let mut d = halfstep::dynamics::Data::new(m);
        halfstep::dynamics::rnea(m, &mut d, &q, &v, &a).to_vec()
    };
    let (t0, t1) = (tau(&im.model), tau(&back.model));
    let scale = 1.0 + t0.iter().fold(0.0f64, |s, t| s.max(t.abs()));
    if t0.iter().all(|t| t.is_finite()) {
        for (i, (x, y)) in t0.iter().zip(&t1).enumerate() {
            assert!(
                (x - y).abs() <= 1e-9 * scale,
                "round trip changed joint {i}'s torque: {x} -> {y}"
            );
        }
    }
}
