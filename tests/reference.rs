//! Acceptance of the reference half-step (semi-inverse method) on the shipped paper scenario.

use halfstep::dynamics::{self, Data};
use halfstep::gait;
use halfstep::model::Shape;
use halfstep::scenario::Scenario;

fn load(name: &str) -> Scenario {
    Scenario::load(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenarios")
            .join(name),
    )
    .unwrap()
}

#[test]
fn zmp_follows_the_prescription_and_trunk_stays_upright() {
    let sc = load("paper-pid.toml");
    let m = sc.build_model().unwrap();
    let r = gait::reference(&sc, &m).unwrap();
    assert_eq!(r.len, sc.samples() + 1);
    // Recompute the ZMP with the core's own function from (q, v, a) at every sample.
    let mut d = Data::new(&m);
    for i in 0..r.len {
        let z = dynamics::zmp(&m, &mut d, r.row(&r.q, i), r.row(&r.v, i), r.row(&r.a, i)).unwrap();
        let e = ((z[0] - r.zmp_ref[i][0]).powi(2) + (z[1] - r.zmp_ref[i][1]).powi(2)).sqrt();
        assert!(e < 1e-4, "sample {i}: ZMP mismatch {:.4} mm", e * 1e3);
    }
    for j in 28..=48 {
        let (lo, hi) = r.range(j - 1);
        assert!(
            lo > -15f64.to_radians() && hi < 15f64.to_radians(),
            "trunk joint {j} range {:.1}..{:.1} deg",
            lo.to_degrees(),
            hi.to_degrees()
        );
    }
    // Periodic for the mirrored next half-step: lumbar pitch returns, roll mirrors.
    let last = r.len - 1;
    assert!((r.q[27] - r.q[last * r.nv + 27]).abs() < 1e-8);
    assert!((r.q[29] + r.q[last * r.nv + 29]).abs() < 1e-8);
}

#[test]
fn swing_foot_clears_the_ground_and_lands_ahead() {
    let sc = load("paper-pid.toml");
    let m = sc.build_model().unwrap();
    let r = gait::reference(&sc, &m).unwrap();
    let mut d = Data::new(&m);
    let mut lowest_mid = f64::INFINITY;
    let mut lowest = f64::INFINITY;
    for i in 0..r.len {
        dynamics::forward_kinematics(&m, &mut d, r.row(&r.q, i));
        for &l in &m.swing_foot {
            let o = d.o_m_i[l];
            let mut pts: Vec<_> = m.links[l].sole_m.iter().map(|p| o.point(*p)).collect();
            if let Some(Shape::Box { center_m, half_m }) = m.links[l].shape {
                for sx in [-1.0, 1.0] {
                    for sy in [-1.0, 1.0] {
                        for sz in [-1.0, 1.0] {
                            pts.push(o.point(
                                center_m
                                    + halfstep::spatial::V3::new(
                                        sx * half_m.x,
                                        sy * half_m.y,
                                        sz * half_m.z,
                                    ),
                            ));
                        }
                    }
                }
            }
            for p in pts {
                lowest = lowest.min(p.z);
                if i > r.len / 5 && i < 4 * r.len / 5 {
                    lowest_mid = lowest_mid.min(p.z);
                }
            }
        }
        // The support foot stays flat on the ground.
        for p in &m.links[m.support_foot[0]].sole_m {
            assert!(d.o_m_i[m.support_foot[0]].point(*p).z.abs() < 1e-12);
        }
    }
    assert!(
        lowest > -1e-6,
        "swing foot goes {:.2} mm into the ground",
        -lowest * 1e3
    );
    assert!(
        lowest_mid > 0.01,
        "mid-swing clearance only {:.1} mm",
        lowest_mid * 1e3
    );
    dynamics::forward_kinematics(&m, &mut d, r.row(&r.q, 0));
    let start = d.o_m_i[m.swing_foot[0]].p;
    dynamics::forward_kinematics(&m, &mut d, r.row(&r.q, r.len - 1));
    let end = d.o_m_i[m.swing_foot[0]].p;
    assert!(
        start.x < -0.15 && end.x > 0.2,
        "swing ankle from {:.3} to {:.3} m",
        start.x,
        end.x
    );
}

#[test]
fn infeasible_prescriptions_are_reported() {
    let base = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper-pid.toml"),
    )
    .unwrap();
    // ZMP outside the sole.
    let bad = base.replace("margin_m = 0.02", "margin_m = 0.08");
    let sc = Scenario::from_toml(&bad, "bad.toml").unwrap();
    let e = gait::reference(&sc, &sc.build_model().unwrap())
        .unwrap_err()
        .to_string();
    assert!(e.contains("zmp_reference") && e.contains("t = "), "{e}");
    // A keyframe beyond the joint limits.
    let bad = base.replace("\"19\" = [43.730,", "\"19\" = [170.0,");
    assert_ne!(bad, base);
    let sc = Scenario::from_toml(&bad, "bad.toml").unwrap();
    let e = gait::reference(&sc, &sc.build_model().unwrap())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("joint 19") && e.contains("limits") && e.contains("t = 0.000 s"),
        "{e}"
    );
}

#[test]
fn u_ref_through_forward_dynamics_reproduces_the_reference() {
    // No perturbation, no corrections: the simulation (RK4, DC motors, held foot) driven by u_ref
    // alone must follow the reference computed by the semi-inverse method and inverse dynamics.
    let mut sc = load("paper-pid.toml");
    sc.perturbation.offsets_deg.clear();
    for pid in [&mut sc.control.zmp_pid, &mut sc.control.local_pid] {
        for r in pid
            .kp
            .iter_mut()
            .chain(pid.ki.iter_mut())
            .chain(pid.kd.iter_mut())
        {
            (r.min, r.max, r.initial) = (0.0, 0.0, 0.0);
        }
    }
    let mut sim = halfstep::sim::Simulation::new(&sc).unwrap();
    sim.run().unwrap();
    let rec = &sim.recording;
    let mut worst_q = 0.0f64;
    let mut worst_zmp = 0.0f64;
    for i in 0..rec.len() {
        for j in 0..rec.nv {
            worst_q = worst_q.max((rec.q[i * rec.nv + j] - rec.q_ref[i * rec.nv + j]).abs());
        }
        worst_zmp = worst_zmp
            .max((rec.zmp[i][0] - rec.zmp_ref[i][0]).hypot(rec.zmp[i][1] - rec.zmp_ref[i][1]));
    }
    eprintln!(
        "u_ref replay: max joint deviation {:.2e} deg, max ZMP deviation {:.3} mm",
        worst_q.to_degrees(),
        worst_zmp * 1e3
    );
    // Stated tolerance: 0.005 deg on every joint and 0.01 mm of ZMP over the half-step (measured:
    // 3.4e-4 deg and < 1e-3 mm; u_ref is interpolated linearly within each sample).
    assert!(
        worst_q.to_degrees() < 0.005,
        "max joint deviation {} deg",
        worst_q.to_degrees()
    );
    assert!(
        worst_zmp < 0.01e-3,
        "max ZMP deviation {} mm",
        worst_zmp * 1e3
    );
}
