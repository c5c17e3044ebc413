use halfstep::gait;
use halfstep::scenario::Scenario;
use halfstep::sim::{Controller, Simulation};
use std::sync::Arc;

#[test]
#[ignore]
fn probe() {
    let amp: f64 = std::env::var("AMP").ok().and_then(|s| s.parse().ok()).unwrap_or(5.0);
    let steps: usize = std::env::var("STEPS").ok().and_then(|s| s.parse().ok()).unwrap_or(4);
    let mut sc = match std::env::var("SC") { Ok(p) => Scenario::load(std::path::Path::new(&p)).unwrap(), Err(_) => Scenario::paper() };
    sc.timing.steps = steps;
    for (_, v) in sc.perturbation.offsets_deg.iter_mut() {
        *v = v.signum() * amp;
    }
    let model = sc.build_model().unwrap();
    let r = Arc::new(gait::reference(&sc, &model).unwrap());
    for c in Controller::ALL5 {
        let t0 = std::time::Instant::now();
        let mut sim = Simulation::with_reference(&sc, model.clone(), Arc::clone(&r), c).unwrap();
        let res = sim.run();
        let rec = &sim.recording;
        println!("{:12} {:?} {} samples, {:.0} ms: {}", c.name(), res.err(), rec.len(), t0.elapsed().as_secs_f64()*1e3, sim.outcome());
        for s in &rec.steps {
            println!("   start {} td {:?} foot {:?} nom {:?} xi_err {:?} ref {:?}", s.start_sample, s.touchdown_s, s.foothold_m, s.nominal_foothold_m, s.capture_point_error_at_touchdown_mm, s.reference_note.as_ref().map(|x| &x[..30.min(x.len())]));
        }
    }
}
