//! End-to-end checks of the rigid-body core on the paper's 54-DOF humanoid.

use halfstep::dynamics::{self, Data, JointSet};
use halfstep::model::{self, Actuator, Model, PAPER_NJ};
use halfstep::spatial::V3;

/// A small deterministic generator (xorshift64*), so failures reproduce.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545F4914F6CDD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
    fn vec(&mut self, n: usize, lo: f64, hi: f64) -> Vec<f64> {
        (0..n).map(|_| self.range(lo, hi)).collect()
    }
}

fn motor_model() -> Model {
    model::build_humanoid(&model::BodyTable::default_table(), 75.0, 1.75, &|_| {
        Actuator::DcMotor {
            gear_ratio: 100.0,
            rotor_inertia_kgm2: 1e-5,
            torque_constant_nm_per_a: 0.05,
            back_emf_v_s_per_rad: 0.05,
            resistance_ohm: 1.0,
        }
    })
    .unwrap()
}

fn random_state(rng: &mut Rng, m: &Model) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let q = m
        .joints
        .iter()
        .map(|j| rng.range(j.limits_rad.0.max(-0.6), j.limits_rad.1.min(0.6)))
        .collect();
    // v, a uniform in [-1, 1] as in Pinocchio's own benchmark and checks.
    (
        q,
        rng.vec(PAPER_NJ, -1.0, 1.0),
        rng.vec(PAPER_NJ, -1.0, 1.0),
    )
}

#[test]
fn aba_inverts_rnea() {
    // With actuators (armature N²J_r on every powered joint, as the simulation runs) the error is
    // at round-off: ~5e-12. The bare tree (no armature) has cond(M) ~ 1e7: its light toe and
    // foot-yaw modes amplify the round-off of the large root torques (|τ₁| ~ 10² N·m), so its floor
    // is ~1e-9 for ABA and for CRBA + Cholesky alike (see `crba_cholesky_agrees_with_aba`).
    let mut rng = Rng(0x1234_5678);
    for (m, tol) in [(motor_model(), 1e-9), (model::paper_humanoid(), 5e-9)] {
        let mut d = Data::new(&m);
        for _ in 0..20 {
            let (q, v, a) = random_state(&mut rng, &m);
            let tau = dynamics::rnea(&m, &mut d, &q, &v, &a).to_vec();
            let a2 = dynamics::aba(&m, &mut d, &q, &v, &tau, JointSet::EMPTY);
            let err = a
                .iter()
                .zip(a2)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            assert!(err < tol, "|aba(rnea(a)) - a| = {err:e}");
        }
    }
}

#[test]
fn crba_matches_rnea_columns() {
    let mut rng = Rng(99);
    for m in [model::paper_humanoid(), motor_model()] {
        let mut d = Data::new(&m);
        let (q, _, _) = random_state(&mut rng, &m);
        let zero = vec![0.0; PAPER_NJ];
        let g = dynamics::rnea(&m, &mut d, &q, &zero, &zero).to_vec();
        let mm = dynamics::crba(&m, &mut d, &q).to_vec();
        let mut worst = 0.0f64;
        for j in 0..PAPER_NJ {
            let mut e = zero.clone();
            e[j] = 1.0;
            let t = dynamics::rnea(&m, &mut d, &q, &zero, &e);
            for i in 0..PAPER_NJ {
                worst = worst.max((t[i] - g[i] - mm[i * PAPER_NJ + j]).abs());
            }
        }
        assert!(worst < 1e-10, "CRBA vs RNEA columns: {worst:e}");
        for i in 0..PAPER_NJ {
            assert!(mm[i * PAPER_NJ + i] > 0.0);
        }
    }
}

#[test]
fn static_zmp_is_com_projection_and_reaction_is_weight() {
    let mut rng = Rng(7);
    let m = model::paper_humanoid();
    let mut d = Data::new(&m);
    let zero = vec![0.0; PAPER_NJ];
    for _ in 0..10 {
        let (q, _, _) = random_state(&mut rng, &m);
        dynamics::rnea(&m, &mut d, &q, &zero, &zero);
        let w = d.root_wrench;
        let p = dynamics::zmp_from_wrench(&w).unwrap();
        let com = dynamics::center_of_mass(&m, &mut d, &q);
        assert!(
            (p[0] - com.x).abs() < 1e-9 && (p[1] - com.y).abs() < 1e-9,
            "zmp {p:?} com {com:?}"
        );
        assert!(
            (w.f.z - m.total_mass_kg * 9.81).abs() < 1e-9,
            "f_z = {}",
            w.f.z
        );
        assert!(w.f.x.abs() < 1e-9 && w.f.y.abs() < 1e-9);
    }
}

#[test]
fn zmp_function_matches_rnea_root_wrench() {
    let mut rng = Rng(31);
    let m = model::paper_humanoid();
    let mut d = Data::new(&m);
    for _ in 0..10 {
        let (q, v, a) = random_state(&mut rng, &m);
        let v: Vec<f64> = v.iter().map(|x| x * 0.2).collect();
        let a: Vec<f64> = a.iter().map(|x| x * 0.2).collect();
        dynamics::rnea(&m, &mut d, &q, &v, &a);
        let w = d.root_wrench;
        let p1 = dynamics::zmp_from_wrench(&w).unwrap();
        let p2 = dynamics::zmp(&m, &mut d, &q, &v, &a).unwrap();
        let w2 = d.root_wrench;
        assert!((w.f - w2.f).norm() < 1e-9 && (w.n - w2.n).norm() < 1e-9);
        assert!((p1[0] - p2[0]).abs() < 1e-12 && (p1[1] - p2[1]).abs() < 1e-12);
        // The ground reaction's force from Newton's law on the centre of mass: f = M (c̈ − g),
        // c̈ by a central difference of c along the path q + v t + a t²/2.
        let h = 1e-4;
        let path = |t: f64| -> Vec<f64> {
            (0..PAPER_NJ)
                .map(|j| q[j] + v[j] * t + 0.5 * a[j] * t * t)
                .collect()
        };
        let c0 = dynamics::center_of_mass(&m, &mut d, &q);
        let cp = dynamics::center_of_mass(&m, &mut d, &path(h));
        let cm = dynamics::center_of_mass(&m, &mut d, &path(-h));
        let cdd = (cp + cm - c0 * 2.0) * (1.0 / (h * h));
        let f = (cdd - m.gravity) * m.total_mass_kg;
        let scale = 1.0 + w.f.norm();
        assert!(
            (f - w.f).norm() < 1e-5 * scale,
            "f from the CoM {f:?} vs root wrench {:?}",
            w.f
        );
    }
}

#[test]
fn held_joints_match_the_reduced_system() {
    // Holding joints 1–6 must equal solving M_ff a_f = τ_f − h_f with a_held = 0.
    let mut rng = Rng(4242);
    let m = motor_model();
    let mut d = Data::new(&m);
    let held = JointSet::first(6);
    let (q, mut v, _) = random_state(&mut rng, &m);
    for x in v.iter_mut().take(6) {
        *x = 0.0;
    }
    let tau = rng.vec(PAPER_NJ, -5.0, 5.0);
    let a = dynamics::aba(&m, &mut d, &q, &v, &tau, held).to_vec();
    assert!(a[..6].iter().all(|&x| x == 0.0));
    let h = dynamics::rnea(&m, &mut d, &q, &v, &vec![0.0; PAPER_NJ]).to_vec();
    let mm = dynamics::crba(&m, &mut d, &q).to_vec();
    // residual of the free rows: M_f,: a + h_f − τ_f
    let mut worst = 0.0f64;
    for i in 6..PAPER_NJ {
        let r: f64 = (0..PAPER_NJ)
            .map(|j| mm[i * PAPER_NJ + j] * a[j])
            .sum::<f64>()
            + h[i]
            - tau[i];
        worst = worst.max(r.abs());
    }
    assert!(worst < 1e-8, "held-joint residual {worst:e}");
}

#[test]
fn velocities_match_finite_differences() {
    let mut rng = Rng(555);
    let m = model::paper_humanoid();
    let mut d = Data::new(&m);
    let (q, v, _) = random_state(&mut rng, &m);
    let (_, vc) = dynamics::center_of_mass_velocity(&m, &mut d, &q, &v);
    let h = 1e-6;
    let qp: Vec<f64> = q.iter().zip(&v).map(|(a, b)| a + h * b).collect();
    let qm: Vec<f64> = q.iter().zip(&v).map(|(a, b)| a - h * b).collect();
    let cp = dynamics::center_of_mass(&m, &mut d, &qp);
    let cm = dynamics::center_of_mass(&m, &mut d, &qm);
    let fd = (cp - cm) * (0.5 / h);
    assert!((fd - vc).norm() < 1e-7, "CoM velocity {vc:?} vs FD {fd:?}");
    // Link twists: world velocity of each link's origin and angular velocity vs FD of its pose.
    dynamics::forward_kinematics_va(&m, &mut d, &q, &v, &vec![0.0; PAPER_NJ]);
    let (o0, v0) = (d.o_m_i.clone(), d.v.clone());
    dynamics::forward_kinematics(&m, &mut d, &qp);
    let op = d.o_m_i.clone();
    dynamics::forward_kinematics(&m, &mut d, &qm);
    let om = d.o_m_i.clone();
    for i in 0..PAPER_NJ {
        let lin_w = o0[i].r.mul_v(v0[i].lin);
        let fd_lin = (op[i].p - om[i].p) * (0.5 / h);
        assert!(
            (lin_w - fd_lin).norm() < 1e-6,
            "link {} linear velocity",
            i + 1
        );
        // dR/dt = [w_world]x R
        let w_world = o0[i].r.mul_v(v0[i].ang);
        let dr = op[i]
            .r
            .sub(&om[i].r)
            .scale(0.5 / h)
            .mul(&o0[i].r.transpose());
        let w_fd = V3::new(dr.m[2][1], dr.m[0][2], dr.m[1][0]);
        assert!(
            (w_world - w_fd).norm() < 1e-6,
            "link {} angular velocity",
            i + 1
        );
    }
}

/// One RK4 step of the free (held joints excepted) zero-torque system.
fn rk4(m: &Model, d: &mut Data, q: &mut [f64], v: &mut [f64], dt: f64, held: JointSet) {
    let n = q.len();
    let tau = vec![0.0; n];
    let f = |d: &mut Data, q: &[f64], v: &[f64]| dynamics::aba(m, d, q, v, &tau, held).to_vec();
    let k1v = f(d, q, v);
    let k1q = v.to_vec();
    let q2: Vec<f64> = (0..n).map(|i| q[i] + 0.5 * dt * k1q[i]).collect();
    let v2: Vec<f64> = (0..n).map(|i| v[i] + 0.5 * dt * k1v[i]).collect();
    let k2v = f(d, &q2, &v2);
    let q3: Vec<f64> = (0..n).map(|i| q[i] + 0.5 * dt * v2[i]).collect();
    let v3: Vec<f64> = (0..n).map(|i| v[i] + 0.5 * dt * k2v[i]).collect();
    let k3v = f(d, &q3, &v3);
    let q4: Vec<f64> = (0..n).map(|i| q[i] + dt * v3[i]).collect();
    let v4: Vec<f64> = (0..n).map(|i| v[i] + dt * k3v[i]).collect();
    let k4v = f(d, &q4, &v4);
    for i in 0..n {
        q[i] += dt / 6.0 * (k1q[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]);
        v[i] += dt / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
    }
}

#[test]
fn energy_is_conserved_and_drift_shrinks_with_the_step() {
    // Zero torque, no damping (armature only), support foot held: a passive collapse from a
    // slightly bent posture for 0.1 s.
    let m = model::build_humanoid(&model::BodyTable::default_table(), 75.0, 1.75, &|_| {
        Actuator::Ideal
    })
    .unwrap();
    let held = JointSet::first(6);
    let mut d = Data::new(&m);
    let mut rng = Rng(2024);
    let q0: Vec<f64> = (0..PAPER_NJ)
        .map(|i| if i < 6 { 0.0 } else { rng.range(-0.05, 0.05) })
        .collect();
    let v0: Vec<f64> = (0..PAPER_NJ)
        .map(|i| if i < 6 { 0.0 } else { rng.range(-0.2, 0.2) })
        .collect();
    let e0 = dynamics::energy(&m, &mut d, &q0, &v0);
    let mut drifts = Vec::new();
    for dt in [2e-4, 1e-4] {
        let (mut q, mut v) = (q0.clone(), v0.clone());
        let steps = (0.1 / dt) as usize;
        let mut worst = 0.0f64;
        for _ in 0..steps {
            rk4(&m, &mut d, &mut q, &mut v, dt, held);
            worst = worst.max((dynamics::energy(&m, &mut d, &q, &v) - e0).abs());
        }
        drifts.push(worst);
    }
    assert!(
        drifts[0] < 1e-3 * e0.abs().max(1.0),
        "energy drift {:e} J (E0 = {e0})",
        drifts[0]
    );
    assert!(
        drifts[1] < drifts[0] / 4.0,
        "drift must shrink with the step: {drifts:?}"
    );
}

#[test]
fn crba_cholesky_agrees_with_aba() {
    let mut rng = Rng(77);
    for m in [model::paper_humanoid(), motor_model()] {
        let mut d = Data::new(&m);
        let mut worst_aba = 0.0f64;
        let mut worst_chol = 0.0f64;
        for _ in 0..20 {
            let (q, v, a) = random_state(&mut rng, &m);
            let tau = dynamics::rnea(&m, &mut d, &q, &v, &a).to_vec();
            let a1 = dynamics::aba(&m, &mut d, &q, &v, &tau, JointSet::EMPTY).to_vec();
            let a2 = dynamics::forward_dynamics_crba(&m, &mut d, &q, &v, &tau).to_vec();
            for i in 0..PAPER_NJ {
                worst_aba = worst_aba.max((a1[i] - a[i]).abs());
                worst_chol = worst_chol.max((a2[i] - a[i]).abs());
            }
        }
        // Measured: bare tree (cond(M) ≈ 3.5e6) 1.2e-9 / 8.8e-10; with armature 5e-12 / 6e-12.
        assert!(worst_aba < 1e-8, "ABA(RNEA(a)) − a: {worst_aba:e}");
        assert!(worst_chol < 1e-8, "CRBA + Cholesky: {worst_chol:e}");
    }
}
