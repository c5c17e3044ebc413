//! The reference half-step by the semi-inverse method (PAPER-NOTES "Half-step and reference
//! motion"): legs prescribed by C2 splines through the scenario's keyframes, the ZMP prescribed,
//! and the two compensating trunk joints computed so that the ZMP follows its reference; then
//! u_ref from inverse dynamics.
//!
//! At each instant the moment of the ground reaction about the prescribed ZMP p has no horizontal
//! component: `n_O − p × f` has zero x and y. The root wrench is affine in the accelerations, and
//! a unit acceleration of compensating joint k changes it by `I_k S_k` (the world-frame composite
//! inertia of k's subtree times its motion axis), so the two conditions are a 2×2 linear system
//! in the two trunk accelerations. They are integrated with RK4 over each sample. The trunk is an
//! inverted pendulum, so the initial trunk state is found by shooting: (q, v) of the two joints at
//! t = 0 such that the half-step is periodic for the next, mirrored half-step — pitch returns to
//! its initial angle and rate, roll to minus them — solved by Newton with a finite-difference
//! Jacobian (the map is nearly affine; 2–3 iterations).

use crate::dynamics::{self, Data, JointMask, Polygon};
use crate::error::{Error, Result};
use crate::model::Model;
use crate::scenario::Scenario;
use crate::spatial::{Force, Inertia, M3, Motion, Se3, V3};

/// A natural cubic spline (C2) through knots.
#[derive(Clone, Debug, PartialEq)]
pub struct Spline {
    t: Vec<f64>,
    y: Vec<f64>,
    m: Vec<f64>,
}

impl Spline {
    /// Through `(t[k], y[k])`; `t` strictly increasing, at least two knots.
    pub fn new(t: &[f64], y: &[f64]) -> Spline {
        let n = t.len();
        let mut m = vec![0.0; n];
        if n > 2 {
            // Tridiagonal system for the second derivatives, natural ends (m0 = mn = 0).
            let mut c = vec![0.0; n];
            let mut d = vec![0.0; n];
            for i in 1..n - 1 {
                let h0 = t[i] - t[i - 1];
                let h1 = t[i + 1] - t[i];
                let a = h0 / 6.0;
                let b = (h0 + h1) / 3.0;
                let cc = h1 / 6.0;
                let r = (y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0;
                let denom = b - a * c[i - 1];
                c[i] = cc / denom;
                d[i] = (r - a * d[i - 1]) / denom;
            }
            for i in (1..n - 1).rev() {
                m[i] = d[i] - c[i] * m[i + 1];
            }
        }
        Spline {
            t: t.to_vec(),
            y: y.to_vec(),
            m,
        }
    }

    /// Value, first and second derivative at `x` (clamped to the knot range).
    #[inline]
    pub fn eval(&self, x: f64) -> (f64, f64, f64) {
        let n = self.t.len();
        let x = x.clamp(self.t[0], self.t[n - 1]);
        let mut k = self.t.partition_point(|&tk| tk <= x).saturating_sub(1);
        if k >= n - 1 {
            k = n - 2;
        }
        let (t0, t1) = (self.t[k], self.t[k + 1]);
        let h = t1 - t0;
        let (a, b) = ((t1 - x) / h, (x - t0) / h);
        let (m0, m1) = (self.m[k], self.m[k + 1]);
        let (y0, y1) = (self.y[k], self.y[k + 1]);
        let y = a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
        let dy = (y1 - y0) / h + (-(3.0 * a * a - 1.0) * m0 + (3.0 * b * b - 1.0) * m1) * h / 6.0;
        let ddy = a * m0 + b * m1;
        (y, dy, ddy)
    }
}

/// The prescribed motion: splines of the prescribed joints and of the ZMP reference.
#[derive(Clone, Debug)]
pub struct Prescription {
    /// (joint index, spline of its angle in rad).
    pub joints: Vec<(usize, Spline)>,
    /// ZMP reference x and y, m.
    pub zmp: [Spline; 2],
    /// Indices of the two compensating joints.
    pub comp: [usize; 2],
    /// Massive links in the subtree of each compensating joint.
    subtree: [Vec<usize>; 2],
    /// True when both subtrees hold the same bodies (the usual case: 28 and 30 on one point).
    same_subtree: bool,
    /// A start blend (steps after the first): from the actual state into the nominal motion.
    blend: Option<Blend>,
    /// A constant offset of the ZMP path ramped in at the start (`capture_step`'s re-plan).
    zmp_offset: ZmpOffset,
    /// The model's held joints ([`crate::model::Roles::held`]): the start blend leaves them.
    held: JointMask,
}

/// A constant offset P of a later step's ZMP path, ramped in by a quintic smoothstep over
/// `ramp_s` from the step's start and held to its end (issue 19, `capture_step`'s re-plan,
/// `walk::replan_legs`): the linear inverted pendulum's capture-point error e = δ + δ̇/ω obeys
/// ė = ω (e − P r(t)), so an offset inside the sole brings ξ back toward the plan within the
/// step (the ankle strategy, planned) instead of leaving all of it to the next landing.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ZmpOffset {
    /// P (x, y in the step frame), m.
    pub p_m: [f64; 2],
    /// The ramp's duration, s (0: P from the start).
    pub ramp_s: f64,
}

impl ZmpOffset {
    /// The ramp r(t) in [0, 1].
    pub fn ramp(&self, t: f64) -> f64 {
        if self.ramp_s <= 0.0 {
            return 1.0;
        }
        let s = (t / self.ramp_s).clamp(0.0, 1.0);
        s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
    }

    /// The offset at t (x, y), m.
    pub fn eval(&self, t: f64) -> [f64; 2] {
        let r = self.ramp(t);
        [self.p_m[0] * r, self.p_m[1] * r]
    }

    /// True when there is no offset.
    pub fn is_zero(&self) -> bool {
        self.p_m == [0.0; 2]
    }
}

/// The start of a later step's reference (issue 19): every joint but the held and the
/// compensating ones starts at the actual post-impact (q, v) and blends into the nominal
/// half-step over `duration_s` with quintic Hermite terms (no jump in q, v or a):
/// q = q_nom + Δq h₀(t) + Δv h₁(t), h₀ = 1 − 10s³ + 15s⁴ − 6s⁵, h₁ = T(s − 6s³ + 8s⁴ − 3s⁵),
/// s = t / T.
#[derive(Clone, Debug)]
pub struct Blend {
    /// T, s.
    pub duration_s: f64,
    /// Δq per joint, rad.
    pub dq: Vec<f64>,
    /// Δv per joint, rad/s.
    pub dv: Vec<f64>,
    /// The joints it moves (all but the held and compensating ones), ascending, each with
    /// whether the prescription leaves it unprescribed (then it blends from 0).
    free: Vec<(usize, bool)>,
}

impl Blend {
    /// (h₀, h₀', h₀'', h₁, h₁', h₁'') at t.
    fn basis(&self, t: f64) -> [f64; 6] {
        let tb = self.duration_s;
        if t >= tb {
            return [0.0; 6];
        }
        let s = (t / tb).max(0.0);
        let (s2, s3) = (s * s, s * s * s);
        let h0 = 1.0 - 10.0 * s3 + 15.0 * s3 * s - 6.0 * s3 * s2;
        let h0d = (-30.0 * s2 + 60.0 * s3 - 30.0 * s2 * s2) / tb;
        let h0dd = (-60.0 * s + 180.0 * s2 - 120.0 * s3) / (tb * tb);
        let h1 = tb * (s - 6.0 * s3 + 8.0 * s3 * s - 3.0 * s3 * s2);
        let h1d = 1.0 - 18.0 * s2 + 32.0 * s3 - 15.0 * s2 * s2;
        let h1dd = (-36.0 * s + 96.0 * s2 - 60.0 * s3) / tb;
        [h0, h0d, h0dd, h1, h1d, h1dd]
    }
}

impl Prescription {
    /// From a scenario and its model; checks limits and the ZMP path against the sole.
    pub fn new(sc: &Scenario, model: &Model) -> Result<Prescription> {
        let g = &sc.gait;
        let mut joints = Vec::new();
        for (k, v) in &g.joints_deg {
            let j = model.joint_key(k).ok_or_else(|| {
                Error::input(
                    format!("gait.joints_deg.\"{k}\""),
                    "names no joint of the model",
                )
            })?;
            if joints.iter().any(|(i, _)| *i == j) {
                return Err(Error::input(
                    format!("gait.joints_deg.\"{k}\""),
                    format!("joint {} is given twice (by number and by name)", j + 1),
                ));
            }
            let rad: Vec<f64> = v.iter().map(|d| d.to_radians()).collect();
            joints.push((j, Spline::new(&g.times_s, &rad)));
        }
        let p = Prescription::with_joints(sc, model, joints);
        p.check(sc, model)?;
        Ok(p)
    }

    /// The scenario's ZMP path and compensating joints with the given joint splines (index,
    /// spline in rad): a re-planned step (issue 19). Not checked against the limits.
    pub fn with_joints(sc: &Scenario, model: &Model, joints: Vec<(usize, Spline)>) -> Prescription {
        let g = &sc.gait;
        let z = &sc.zmp_reference;
        let zmp = [
            Spline::new(&z.times_s, &z.x_m),
            Spline::new(&z.times_s, &z.y_m),
        ];
        let comp = [g.compensating[0] - 1, g.compensating[1] - 1];
        let subtree = comp.map(|c| {
            let mut out = Vec::new();
            let mut stack = vec![c];
            while let Some(i) = stack.pop() {
                if !model.massless[i] {
                    out.push(i);
                }
                stack.extend(model.children[i].iter().copied());
            }
            out
        });
        let same_subtree = {
            let (mut a, mut b) = (subtree[0].clone(), subtree[1].clone());
            a.sort_unstable();
            b.sort_unstable();
            a == b
        };
        Prescription {
            joints,
            zmp,
            comp,
            subtree,
            same_subtree,
            blend: None,
            zmp_offset: ZmpOffset::default(),
            held: model.roles.held.clone(),
        }
    }

    /// The same prescription with its ZMP path offset by `off` (see [`ZmpOffset`]).
    pub fn with_zmp_offset(mut self, off: ZmpOffset) -> Prescription {
        self.zmp_offset = off;
        self
    }

    fn check(&self, sc: &Scenario, model: &Model) -> Result<()> {
        let n = sc.samples();
        let dt = sc.timing.sample_s;
        for (j, s) in &self.joints {
            let (lo, hi) = model.joints[*j].limits_rad;
            for i in 0..=n {
                let t = i as f64 * dt;
                let q = s.eval(t).0;
                if q < lo || q > hi {
                    return Err(Error::input(
                        format!("gait.joints_deg.\"{}\"", j + 1),
                        format!(
                            "joint {} at t = {t:.3} s is {:.1} deg, outside its limits [{:.0}, {:.0}] deg",
                            j + 1,
                            q.to_degrees(),
                            lo.to_degrees(),
                            hi.to_degrees()
                        ),
                    ));
                }
            }
        }
        let sole = standing_sole(model);
        for i in 0..=n {
            let t = i as f64 * dt;
            let p = [self.zmp[0].eval(t).0, self.zmp[1].eval(t).0];
            let d = sole.signed_distance(p);
            if d < sc.zmp_reference.margin_m {
                return Err(Error::input(
                    "zmp_reference",
                    format!(
                        "at t = {t:.3} s the ZMP reference ({:.1}, {:.1}) mm is {:.1} mm inside the sole, less than the margin {:.1} mm",
                        p[0] * 1e3,
                        p[1] * 1e3,
                        d * 1e3,
                        sc.zmp_reference.margin_m * 1e3
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Prescribed q, v, a at time `t` into the given arrays (compensating joints untouched; every
    /// other joint 0).
    pub fn fill(&self, t: f64, q: &mut [f64], v: &mut [f64], a: &mut [f64]) {
        self.fill_from(t, q, v, a, 0);
    }

    /// [`Prescription::fill`] for the joints `first..` only (the others untouched): the
    /// semi-inverse solver's upper body, the lower body being tabulated.
    pub fn fill_from(&self, t: f64, q: &mut [f64], v: &mut [f64], a: &mut [f64], first: usize) {
        for (j, s) in &self.joints {
            if *j < first {
                continue;
            }
            let (y, dy, ddy) = s.eval(t);
            q[*j] = y;
            v[*j] = dy;
            a[*j] = ddy;
        }
        if let Some(b) = &self.blend {
            let h = b.basis(t);
            // After the blend its terms are zero (adding them would change no bit).
            let moving = t < b.duration_s;
            let from = b.free.partition_point(|&(j, _)| j < first);
            for &(j, unprescribed) in &b.free[from..] {
                if unprescribed {
                    q[j] = 0.0;
                    v[j] = 0.0;
                    a[j] = 0.0;
                }
                if moving {
                    q[j] += b.dq[j] * h[0] + b.dv[j] * h[3];
                    v[j] += b.dq[j] * h[1] + b.dv[j] * h[4];
                    a[j] += b.dq[j] * h[2] + b.dv[j] * h[5];
                }
            }
        }
    }

    /// Adds a start blend from the actual state `(q0, v0)` over `duration_s` (see [`Blend`]).
    pub fn with_start(mut self, q0: &[f64], v0: &[f64], duration_s: f64) -> Prescription {
        let n = q0.len();
        let (mut qn, mut vn, mut an) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        self.blend = None;
        self.fill(0.0, &mut qn, &mut vn, &mut an);
        self.blend = Some(Blend {
            duration_s,
            dq: (0..n).map(|j| q0[j] - qn[j]).collect(),
            dv: (0..n).map(|j| v0[j] - vn[j]).collect(),
            free: (0..n)
                .filter(|&j| !self.held.contains(j) && j != self.comp[0] && j != self.comp[1])
                .map(|j| (j, !self.joints.iter().any(|(k, _)| *k == j)))
                .collect(),
        });
        self
    }

    /// The ZMP reference at `t`, m.
    pub fn zmp_ref(&self, t: f64) -> [f64; 2] {
        let z = [self.zmp[0].eval(t).0, self.zmp[1].eval(t).0];
        if self.zmp_offset.is_zero() {
            return z;
        }
        let d = self.zmp_offset.eval(t);
        [z[0] + d[0], z[1] + d[1]]
    }
}

/// The centre of the swing foot's sole points (foot body and toes) at `q`, on the ground (x, y), m.
pub fn swing_sole_center(model: &Model, d: &mut Data, q: &[f64]) -> [f64; 2] {
    dynamics::forward_kinematics(model, d, q);
    swing_sole_center_from(model, d)
}

/// [`swing_sole_center`] from the link poses already in `d`.
pub fn swing_sole_center_from(model: &Model, d: &Data) -> [f64; 2] {
    let (mut c, mut k) = (V3::ZERO, 0.0);
    for &l in &model.swing_foot {
        for p in &model.links[l].sole_m {
            c += d.o_m_i[l].point(*p);
            k += 1.0;
        }
    }
    let c = c * (1.0 / f64::max(k, 1.0));
    [c.x, c.y]
}

/// The support sole (convex hull of the support foot body and toes) at q = 0.
pub fn standing_sole(model: &Model) -> Polygon {
    let mut d = Data::new(model);
    dynamics::forward_kinematics(model, &mut d, &vec![0.0; model.nv()]);
    dynamics::support_polygon(model, &d, &model.support_foot)
}

/// The reference half-step: every sample's state, controls and ZMP.
#[derive(Clone, Debug)]
pub struct Reference {
    /// Sample time, s.
    pub dt: f64,
    /// Number of samples + 1 (t = 0 … T).
    pub len: usize,
    /// Joints per row of the per-joint arrays (the model's `nv()`).
    pub nv: usize,
    /// Joint angles, rad, `len × nv` row-major.
    pub q: Vec<f64>,
    /// Joint velocities, rad/s.
    pub v: Vec<f64>,
    /// Joint accelerations, rad/s².
    pub a: Vec<f64>,
    /// Joint torques of the reference motion (inverse dynamics with armature), N·m.
    pub tau: Vec<f64>,
    /// Reference control input u_ref (V for a DC motor), 0 on the held joints
    /// ([`crate::model::Roles::held`]) and the unactuated ones.
    pub u: Vec<f64>,
    /// Prescribed ZMP, m.
    pub zmp_ref: Vec<[f64; 2]>,
    /// ZMP of the reference motion recomputed by [`dynamics::zmp`] from (q, v, a), m.
    pub zmp: Vec<[f64; 2]>,
    /// Centre of mass, m.
    pub com: Vec<V3>,
    /// Velocity of the centre of mass, m/s.
    pub com_vel: Vec<V3>,
    /// ω = √(g / z_c) of the linear inverted pendulum, 1/s; z_c = the mean CoM height of this
    /// reference (one constant for the run and the reference; see [`crate::capture`]).
    pub omega: f64,
    /// The reference's capture point ξ_ref = c + ċ/ω per sample (x, y), m.
    pub capture_point: Vec<[f64; 2]>,
    /// The region the step reaches: hull of the support sole and the swing sole at its planned
    /// landing (the last sample), on the ground.
    pub reach_region: Polygon,
    /// Newton iterations the shooting took.
    pub shooting_iterations: usize,
    /// The swing sole's centre at the last sample (the planned landing, x y on the ground), m.
    pub landing_center_m: [f64; 2],
    /// A later step's re-planned reference whose semi-inverse solve broke down in its last 10 %
    /// (the ground reaction would pull): valid to this time, its last sample held after, s.
    pub valid_to_s: Option<f64>,
    /// The shift of the prescribed ZMP path this step's solve used (a later step steered to the
    /// periodic end state; zero otherwise). `zmp_ref` includes it.
    pub zmp_shift: ZmpShift,
    /// The shift of the pelvis this step's solve used (a later step steered by the pelvis;
    /// zero otherwise). `q`, `v`, `a` include it.
    pub pelvis_shift: PelvisShift,
    /// What a steered solve leaves for the next step's (its full coefficients and Jacobian);
    /// `None` for an unsteered reference.
    pub steer_warm: Option<SteerWarm>,
    /// The constant offset of the ZMP path (a `capture_step` re-plan; zero otherwise).
    /// `zmp_ref` includes it.
    pub zmp_offset: ZmpOffset,
}

impl Reference {
    /// Row `i` of one of this reference's `len × nv` arrays (`q`, `v`, `a`, `tau`, `u`).
    pub fn row<'a>(&self, x: &'a [f64], i: usize) -> &'a [f64] {
        debug_assert_eq!(x.len(), self.len * self.nv);
        &x[i * self.nv..(i + 1) * self.nv]
    }
    /// Time of sample `i`, s.
    pub fn time(&self, i: usize) -> f64 {
        i as f64 * self.dt
    }
    /// Largest distance between the recomputed and the prescribed ZMP, m.
    pub fn max_zmp_mismatch_m(&self) -> f64 {
        self.zmp
            .iter()
            .zip(&self.zmp_ref)
            .map(|(a, b)| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt())
            .fold(0.0, f64::max)
    }
    /// Range (min, max) of joint `j`'s angle over the half-step, rad.
    pub fn range(&self, j: usize) -> (f64, f64) {
        (0..self.len)
            .map(|i| self.q[i * self.nv + j])
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                (lo.min(x), hi.max(x))
            })
    }
}

/// Work buffers of the semi-inverse solver.
struct Solver<'a> {
    model: &'a Model,
    p: &'a Prescription,
    data: Data,
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    /// Half-sample step of the lower-body table, s.
    half_dt: f64,
    /// Per half-sample time: the prescribed lower body's share of the ground reaction and the
    /// pelvis's pose, velocity and acceleration (they do not depend on the trunk).
    lower: Vec<(Force, Se3, Motion, Motion)>,
    /// The upper body is links `upper..nv` (the subtree of the first compensating joint).
    upper: usize,
    /// The link the upper body hangs from (the pelvis in the paper's tree).
    pelvis: usize,
    /// A later step's solve: its last 10 % may be held (see `Reference::valid_to_s`).
    tail_ok: bool,
    /// The shift of the prescribed ZMP path (zero but for a later step steered to its end state).
    shift: ZmpShift,
    /// The shift of the pelvis (zero but for a later step steered by it).
    pelvis_shift: PelvisShift,
    /// The upper body as few bodies as the prescription allows (see [`RigidUpper`]).
    rigid: Option<RigidUpper>,
}

/// The upper body of a [`Solver`] as few bodies as the prescription allows (issue 20): a still
/// subtree (no joint in it prescribed or compensating: the paper's upper trunk, neck and arms,
/// at 0 for all t) moves rigidly with the link it hangs from, so it is absorbed into that link's
/// composite inertia (in the link's frame, [`Inertia::plus`]), and one forward pass over the
/// remaining links gives the upper body's wrench (the paper body and the G1: 3 links instead of
/// 27 per evaluation). The same dynamics, summed in another order: results agree to the last
/// digits.
#[derive(Clone)]
struct RigidUpper {
    /// The upper body's links that are not absorbed, in tree order, each with the inertia it
    /// stands for (its own, plus its absorbed subtrees').
    bodies: Vec<(usize, Inertia)>,
    /// Per compensating joint: whether each body lies in its subtree.
    in_subtree: [Vec<bool>; 2],
    /// Valid from this time on, s: 0, or the end of a later step's start blend (before it the
    /// blended joints move).
    from_s: f64,
}

impl RigidUpper {
    /// The upper body of prescription `p` (first link `upper`) with every still subtree (no
    /// joint in it prescribed or compensating; a later step's start blend moves them until it
    /// ends, so this holds from then on) absorbed into the link it hangs from; None when no
    /// subtree is still.
    fn new(model: &Model, p: &Prescription, upper: usize) -> Option<RigidUpper> {
        let c = p.comp;
        let nv = model.nv();
        let still = |j: usize| j != c[0] && j != c[1] && !p.joints.iter().any(|(k, _)| *k == j);
        // Bottom-up (children follow their parents in the numbering): a still subtree.
        let mut still_sub = vec![false; nv];
        for l in (upper..nv).rev() {
            still_sub[l] = still(l) && model.children[l].iter().all(|&ch| still_sub[ch]);
        }
        let absorbed = |l: usize| l > upper && still_sub[l];
        if !(upper..nv).any(absorbed) {
            return None;
        }
        let from_s = p.blend.as_ref().map_or(0.0, |b| b.duration_s);
        // The still joints' posture (what `fill` leaves them at) and each body's composite.
        let (mut q, mut v, mut a) = (vec![0.0; nv], vec![0.0; nv], vec![0.0; nv]);
        p.fill(from_s, &mut q, &mut v, &mut a);
        let mut d = Data::new(model);
        dynamics::forward_kinematics(model, &mut d, &q);
        let mut owner = vec![usize::MAX; nv];
        let mut bodies: Vec<(usize, Inertia)> = Vec::new();
        let mut slot = vec![usize::MAX; nv];
        for l in upper..nv {
            if absorbed(l) {
                let parent = model.parents[l].expect("an absorbed link has a parent");
                owner[l] = if absorbed(parent) {
                    owner[parent]
                } else {
                    parent
                };
                if !model.massless[l] {
                    let o = owner[l];
                    let x = d.o_m_i[o].inverse().compose(&d.o_m_i[l]);
                    let b = &mut bodies[slot[o]].1;
                    *b = b.plus(&model.links[l].inertia.transformed(&x));
                }
            } else {
                slot[l] = bodies.len();
                let inr = if model.massless[l] {
                    Inertia::ZERO
                } else {
                    model.links[l].inertia
                };
                bodies.push((l, inr));
            }
        }
        let in_subtree = c.map(|ck| {
            bodies
                .iter()
                .map(|&(l, _)| l == ck || model.ancestors(l).contains(&(ck as u16)))
                .collect()
        });
        Some(RigidUpper {
            bodies,
            in_subtree,
            from_s,
        })
    }
}

/// Basis functions per axis of a [`ZmpShift`].
pub const ZMP_SHIFT_BASIS: usize = 4;

/// Coefficients of a [`ZmpShift`], x then y.
const NC: usize = 2 * ZMP_SHIFT_BASIS;

/// Where a later step's trunk is steered to (see [`reference_from_prescription`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Steer {
    /// The compensating joints' end state to reach (pitch, roll in rad; their rates in rad/s):
    /// the periodic gait's.
    pub end: [f64; 4],
    /// The previous step's solve, to start from (`None`: from no shift, a fresh Jacobian).
    pub warm: Option<SteerWarm>,
    /// What the steering moves: the ZMP path or the pelvis (`walk.trunk_steer`).
    pub by: SteerBy,
}

/// What steers a later step's trunk to the periodic end state (`walk.trunk_steer`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SteerBy {
    /// A shift of the ZMP path ([`ZmpShift`]): uses the sole's room.
    #[default]
    ZmpPath,
    /// A horizontal shift of the pelvis by the support leg ([`PelvisShift`]; the ZMP path kept).
    Pelvis,
}

/// A steered solve's result that the next step's solve starts from: the shift coefficients it
/// converged to (before any cut to a fraction) and the Jacobian of the trunk's end state in them.
/// Every step's solve is the same half-step in its own step frame, so the next step's map is
/// nearly the same: its Gauss–Newton starts there and uses that Jacobian for its chord
/// iterations (refreshed at the fourth iteration, or at once when an iteration does not halve
/// the residual).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SteerWarm {
    /// Coefficients c_kj (x then y), m.
    pub c_m: [f64; NC],
    /// ∂(end state) / ∂c, rad / m and rad/s / m.
    pub jacobian: [[f64; NC]; 4],
}

/// A shift of the prescribed ZMP path over a half-step of duration T, zero at both ends (the
/// ZMP reference stays continuous within a step and the next step starts on the nominal path):
/// Δp_k(t) = Σ_j c_kj s^(j+1) (1 − s), s = t / T, for k = x, y and j = 0 … 3. A later step (issue 19) whose trunk starts where the body is chooses
/// the coefficients (the least-norm ones) so that the compensating joints end the step in the
/// periodic gait's end state (see [`reference_from_prescription`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ZmpShift {
    /// T, s (0: no shift).
    pub duration_s: f64,
    /// Coefficients c_kj (k = x, y), m.
    pub c_m: [[f64; ZMP_SHIFT_BASIS]; 2],
    /// The fraction of the shift that steers the trunk all the way that the sole allowed
    /// (1: the trunk ends the step in the periodic state).
    pub fraction: f64,
}

impl ZmpShift {
    /// Δp at time t (x, y), m.
    pub fn eval(&self, t: f64) -> [f64; 2] {
        if self.duration_s <= 0.0 {
            return [0.0; 2];
        }
        let s = (t / self.duration_s).clamp(0.0, 1.0);
        let mut out = [0.0; 2];
        let mut b = s * (1.0 - s);
        for j in 0..ZMP_SHIFT_BASIS {
            for k in 0..2 {
                out[k] += self.c_m[k][j] * b;
            }
            b *= s;
        }
        out
    }

    /// The largest |Δp| over the half-step (sampled at 1 ms), m.
    pub fn max_abs_m(&self) -> f64 {
        max_over_step(self.duration_s, |t| {
            let d = self.eval(t);
            d[0].hypot(d[1])
        })
    }
}

/// A horizontal shift of the pelvis over a later step of duration T, made by the support leg's
/// five main joints with the pelvis's height and tilt kept, the swing leg's five main joints
/// keeping the swing foot where it was (both to first order: one joint direction per axis, from
/// the legs' Jacobians at the step's end, so that the landing is the plan's):
/// Δq(t) = Σ_k g_k Σ_j c_kj B_j(s), s = t / T, B_0 = s³(10 − 15s + 6s²) (the pelvis ends the step
/// moved), B_j = s^(j+2)(1 − s)² for j = 1 … 3 (zero at the end); no jump in q, v or a at the
/// start. The ZMP path is unchanged: the semi-inverse trunk answers the pelvis's motion (the hip
/// strategy). Why the end value: with the ZMP path fixed, the CoM's end state is nearly fixed
/// (the linear inverted pendulum), so the trunk's end lean is set by where the pelvis ends; a shift
/// zero at both ends barely moves it (measured: 154 mm of pelvis travel to steer the
/// unperturbed walk, and the reference loses ground contact). `walk.trunk_steer = "pelvis"`,
/// issue 19.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PelvisShift {
    /// T, s (0: no shift).
    pub duration_s: f64,
    /// Coefficients c_kj (k = x, y), m.
    pub c_m: [[f64; ZMP_SHIFT_BASIS]; 2],
    /// g_x, g_y: (joint, rad per m of pelvis travel) of the legs' main joints.
    dirs: [Vec<(usize, f64)>; 2],
}

/// The pose of link `l` as (x, y, z, z-axis x, z-axis y) at `q`.
fn pose5(model: &Model, d: &mut Data, q: &[f64], l: usize) -> [f64; 5] {
    dynamics::forward_kinematics(model, d, q);
    let o = &d.o_m_i[l];
    let z = o.r.col(2);
    [o.p.x, o.p.y, o.p.z, z.x, z.y]
}

/// The 5×5 Jacobian of [`pose5`] of link `l` in the joints `js` at `q` (finite differences).
fn jac5(
    model: &Model,
    d: &mut Data,
    q: &mut [f64],
    l: usize,
    js: &[usize; 5],
) -> nalgebra::SMatrix<f64, 5, 5> {
    let base = pose5(model, d, q, l);
    let h = 1e-7;
    let mut jac = nalgebra::SMatrix::<f64, 5, 5>::zeros();
    for (c, &j) in js.iter().enumerate() {
        let keep = q[j];
        q[j] = keep + h;
        let e = pose5(model, d, q, l);
        q[j] = keep;
        for r in 0..5 {
            jac[(r, c)] = (e[r] - base[r]) / h;
        }
    }
    jac
}

impl PelvisShift {
    /// The shift's joint directions for prescription `p` on `model` at its posture of the step's
    /// end; an error where a leg is singular there.
    fn new(model: &Model, p: &Prescription, duration_s: f64) -> Result<PelvisShift> {
        let (leg, swing) = (
            model.roles.support_leg()?.main(),
            model.roles.swing_leg()?.main(),
        );
        let nv = model.nv();
        let (mut q, mut v, mut a) = (vec![0.0; nv], vec![0.0; nv], vec![0.0; nv]);
        p.fill(duration_s, &mut q, &mut v, &mut a);
        let mut d = Data::new(model);
        let singular = || {
            Error::input(
                "walk.trunk_steer",
                "a leg cannot move the pelvis (or keep the swing foot) with height and tilt kept: singular at the step's end",
            )
        };
        if leg.iter().chain(&swing).any(|j| p.comp.contains(j)) {
            return Err(Error::input(
                "walk.trunk_steer",
                "\"pelvis\" moves the legs' main joints, and one of them is a compensating joint (gait.compensating)",
            ));
        }
        let ok = |g: &nalgebra::SVector<f64, 5>| g.iter().all(|x| x.is_finite() && x.abs() < 1e3);
        let lu = jac5(model, &mut d, &mut q, model.pelvis, &leg).lu();
        let js = jac5(model, &mut d, &mut q, model.swing_foot[0], &swing).lu();
        let base = pose5(model, &mut d, &q, model.swing_foot[0]);
        let mut dirs: [Vec<(usize, f64)>; 2] = [Vec::new(), Vec::new()];
        for (k, dir) in dirs.iter_mut().enumerate() {
            let mut e = nalgebra::SVector::<f64, 5>::zeros();
            e[k] = 1.0;
            let g = lu.solve(&e).filter(ok).ok_or_else(singular)?;
            // The swing foot carried by the pelvis's move, and the swing joints that undo it.
            let h = 1e-6;
            let mut qp = q.clone();
            for (&j, &x) in leg.iter().zip(g.iter()) {
                qp[j] += h * x;
            }
            let moved = pose5(model, &mut d, &qp, model.swing_foot[0]);
            let carried = nalgebra::SVector::<f64, 5>::from_fn(|r, _| (base[r] - moved[r]) / h);
            let gs = js.solve(&carried).filter(ok).ok_or_else(singular)?;
            *dir = leg.iter().zip(g.iter()).map(|(&j, &x)| (j, x)).collect();
            dir.extend(swing.iter().zip(gs.iter()).map(|(&j, &x)| (j, x)));
        }
        Ok(PelvisShift {
            duration_s,
            c_m: [[0.0; ZMP_SHIFT_BASIS]; 2],
            dirs,
        })
    }

    /// Σ_j c_kj (B_j, B_j', B_j'') per axis k at t (m, m/s, m/s²).
    fn eval(&self, t: f64) -> [[f64; 3]; 2] {
        let tt = self.duration_s;
        if tt <= 0.0 {
            return [[0.0; 3]; 2];
        }
        let s = (t / tt).clamp(0.0, 1.0);
        let mut out = [[0.0; 3]; 2];
        for j in 0..ZMP_SHIFT_BASIS {
            let (b, bd, bdd) = if j == 0 {
                let s2 = s * s;
                (
                    s2 * s * (10.0 - 15.0 * s + 6.0 * s2),
                    30.0 * s2 * (1.0 - s) * (1.0 - s),
                    60.0 * s * (1.0 - s) * (1.0 - 2.0 * s),
                )
            } else {
                // B = s^m (1 − s)² = s^m − 2 s^(m+1) + s^(m+2), m = j + 2.
                let m = (j + 2) as i32;
                let mf = m as f64;
                (
                    s.powi(m) - 2.0 * s.powi(m + 1) + s.powi(m + 2),
                    mf * s.powi(m - 1) - 2.0 * (mf + 1.0) * s.powi(m) + (mf + 2.0) * s.powi(m + 1),
                    mf * (mf - 1.0) * s.powi(m - 2) - 2.0 * (mf + 1.0) * mf * s.powi(m - 1)
                        + (mf + 2.0) * (mf + 1.0) * s.powi(m),
                )
            };
            for k in 0..2 {
                let c = self.c_m[k][j];
                out[k][0] += c * b;
                out[k][1] += c * bd / tt;
                out[k][2] += c * bdd / (tt * tt);
            }
        }
        out
    }

    /// Adds the shift's joint motion at t to (q, v, a).
    fn add(&self, t: f64, q: &mut [f64], v: &mut [f64], a: &mut [f64]) {
        if self.duration_s <= 0.0 {
            return;
        }
        let e = self.eval(t);
        for k in 0..2 {
            for &(j, g) in &self.dirs[k] {
                q[j] += g * e[k][0];
                v[j] += g * e[k][1];
                a[j] += g * e[k][2];
            }
        }
    }

    /// The largest horizontal pelvis travel |Δp| over the step (sampled at 1 ms), m.
    pub fn max_abs_m(&self) -> f64 {
        max_over_step(self.duration_s, |t| {
            let e = self.eval(t);
            e[0][0].hypot(e[1][0])
        })
    }
}

/// The largest `f(t)` over a step of `duration_s`, sampled at 1 ms (both ends included).
fn max_over_step(duration_s: f64, f: impl Fn(f64) -> f64) -> f64 {
    let n = (duration_s * 1e3).ceil().max(1.0) as usize;
    (0..=n)
        .map(|i| f(i as f64 * duration_s / n as f64))
        .fold(0.0, f64::max)
}

/// The split of the tree that the semi-inverse method uses: the upper body is the subtree of
/// the first compensating joint and must be the last links (`upper..nv`), its parent link (the
/// pelvis) below it; the rest (legs and pelvis) is prescribed. Returns (upper, pelvis).
fn upper_body(model: &Model, comp: [usize; 2]) -> Result<(usize, usize)> {
    let root = comp[0].min(comp[1]);
    let bad = |msg: String| Error::input("gait.compensating", msg);
    let pelvis = model.parents[root]
        .ok_or_else(|| bad("the compensating joints have no parent link".into()))?;
    for i in root + 1..model.nv() {
        if !model.ancestors(i).contains(&(root as u16)) {
            return Err(bad(format!(
                "joint {} follows the upper body (joint {}) in the tree but does not hang from it",
                i + 1,
                root + 1
            )));
        }
    }
    Ok((root, pelvis))
}

impl<'a> Solver<'a> {
    /// The solver of a half-step of `n` samples of `dt` on prescription `p`, its lower body
    /// tabulated; `tail_ok`: a later step's (its last 10 % may be held).
    fn new(
        model: &'a Model,
        p: &'a Prescription,
        n: usize,
        dt: f64,
        tail_ok: bool,
        shift: ZmpShift,
    ) -> Result<Solver<'a>> {
        let (upper, pelvis) = upper_body(model, p.comp)?;
        let mut s = Solver {
            model,
            p,
            data: Data::new(model),
            q: vec![0.0; model.nv()],
            v: vec![0.0; model.nv()],
            a: vec![0.0; model.nv()],
            half_dt: dt / 2.0,
            lower: Vec::with_capacity(2 * n + 1),
            upper,
            pelvis,
            tail_ok,
            shift,
            pelvis_shift: PelvisShift::default(),
            rigid: RigidUpper::new(model, p, upper),
        };
        s.tabulate(n, dt);
        Ok(s)
    }

    /// The prescribed q, v, a at t, the pelvis shift included (compensating joints untouched).
    fn fill(&self, t: f64, q: &mut [f64], v: &mut [f64], a: &mut [f64]) {
        self.p.fill(t, q, v, a);
        self.pelvis_shift.add(t, q, v, a);
    }

    /// The ZMP reference the solve follows at t: the prescription's plus the shift, m.
    fn zmp_ref(&self, t: f64) -> [f64; 2] {
        let (z, d) = (self.p.zmp_ref(t), self.shift.eval(t));
        [z[0] + d[0], z[1] + d[1]]
    }

    /// Tabulates the lower body at every half sample of a half-step of `n` samples.
    fn tabulate(&mut self, n: usize, dt: f64) {
        self.half_dt = dt / 2.0;
        self.lower.clear();
        for k in 0..=2 * n {
            let t = k as f64 * self.half_dt;
            self.p.fill(t, &mut self.q, &mut self.v, &mut self.a);
            self.pelvis_shift
                .add(t, &mut self.q, &mut self.v, &mut self.a);
            let w = dynamics::root_wrench_range(
                self.model,
                &mut self.data,
                &self.q,
                &self.v,
                &self.a,
                0..self.upper,
            );
            let p = self.pelvis;
            self.lower
                .push((w, self.data.o_m_i[p], self.data.v[p], self.data.a[p]));
        }
    }

    /// The compensating accelerations at time t for compensating state (qc, vc).
    fn accel(&mut self, t: f64, qc: [f64; 2], vc: [f64; 2]) -> Result<[f64; 2]> {
        let (m, p) = (self.model, self.p);
        let kk = (t / self.half_dt).round() as usize;
        let tabulated = kk < self.lower.len() && (kk as f64 * self.half_dt - t).abs() < 1e-9;
        // A tabulated time needs the upper body's joints only (the lower body's share is in
        // the table).
        let first = if tabulated { self.upper } else { 0 };
        p.fill_from(t, &mut self.q, &mut self.v, &mut self.a, first);
        self.pelvis_shift
            .add(t, &mut self.q, &mut self.v, &mut self.a);
        for k in 0..2 {
            self.q[p.comp[k]] = qc[k];
            self.v[p.comp[k]] = vc[k];
            self.a[p.comp[k]] = 0.0;
        }
        let w0 = match self.lower.get(kk) {
            Some(&(w, o, v, a)) if tabulated => {
                let pl = self.pelvis;
                self.data.o_m_i[pl] = o;
                self.data.v[pl] = v;
                self.data.a[pl] = a;
                w + match self.rigid.as_ref().filter(|r| t >= r.from_s) {
                    Some(r) => dynamics::root_wrench_bodies(
                        m,
                        &mut self.data,
                        &self.q,
                        &self.v,
                        &self.a,
                        &r.bodies,
                    ),
                    None => dynamics::root_wrench_range(
                        m,
                        &mut self.data,
                        &self.q,
                        &self.v,
                        &self.a,
                        self.upper..m.nv(),
                    ),
                }
            }
            _ => {
                dynamics::zmp(m, &mut self.data, &self.q, &self.v, &self.a);
                self.data.root_wrench
            }
        };
        let zr = self.zmp_ref(t);
        let moment = |w: &Force| [w.n.x - zr[1] * w.f.z, w.n.y + zr[0] * w.f.z];
        let b0 = moment(&w0);
        // World-frame composite inertia (mass, first moment, inertia about the origin) of each
        // compensating joint's subtree; computed once when the two subtrees hold the same bodies.
        let mut cols = [[0.0; 2]; 2];
        let mut crb = (0.0, V3::ZERO, M3::ZERO);
        let add = |crb: &mut (f64, V3, M3), ol: &Se3, inr: &Inertia| {
            let cw = ol.point(inr.com_m);
            let ic = ol.r.mul(&inr.i_com).mul(&ol.r.transpose());
            let cx = M3::skew(cw);
            crb.0 += inr.mass_kg;
            crb.1 += cw * inr.mass_kg;
            crb.2 = crb.2.add(&ic.sub(&cx.mul(&cx).scale(inr.mass_kg)));
        };
        // The rigid upper body holds the poses of its bodies only, not of the links they
        // absorb (and only on a tabulated sample; the other path computed every link).
        let rigid = self.rigid.as_ref().filter(|r| tabulated && t >= r.from_s);
        for k in 0..2 {
            if k == 0 || !p.same_subtree {
                crb = (0.0, V3::ZERO, M3::ZERO);
                match rigid {
                    Some(r) => {
                        for (b, &(l, inr)) in r.bodies.iter().enumerate() {
                            if r.in_subtree[k][b] && inr.mass_kg > 0.0 {
                                add(&mut crb, &self.data.o_m_i[l], &inr);
                            }
                        }
                    }
                    None => {
                        for &l in &p.subtree[k] {
                            add(&mut crb, &self.data.o_m_i[l], &m.links[l].inertia);
                        }
                    }
                }
            }
            let c = p.comp[k];
            let o = &self.data.o_m_i[c];
            let w = o.r.col(m.axes[c].index());
            let s = Motion {
                lin: o.p.cross(w),
                ang: w,
            };
            let (mass, h, io) = crb;
            let f = Force {
                f: s.lin * mass - h.cross(s.ang),
                n: io.mul_v(s.ang) + h.cross(s.lin),
            };
            cols[k] = moment(&f);
        }
        let det = cols[0][0] * cols[1][1] - cols[1][0] * cols[0][1];
        if !(det.abs() > 1e-9) || !det.is_finite() {
            return Err(Error::input(
                "gait.compensating",
                format!(
                    "at t = {t:.3} s the compensating joints cannot move the ZMP (singular system)"
                ),
            ));
        }
        let a0 = (-b0[0] * cols[1][1] + b0[1] * cols[1][0]) / det;
        let a1 = (-b0[1] * cols[0][0] + b0[0] * cols[0][1]) / det;
        if !(a0.is_finite() && a1.is_finite()) {
            return Err(Error::input(
                "gait",
                format!("semi-inverse solver diverged at t = {t:.3} s"),
            ));
        }
        Ok([a0, a1])
    }

    /// Integrates the compensating joints over the half-step with RK4; calls `visit(i, qc, vc)`
    /// at every sample.
    fn run(
        &mut self,
        n: usize,
        dt: f64,
        x0: [f64; 4],
        mut visit: impl FnMut(usize, [f64; 2], [f64; 2]),
    ) -> Result<[f64; 4]> {
        let (mut qc, mut vc) = ([x0[0], x0[1]], [x0[2], x0[3]]);
        for i in 0..n {
            visit(i, qc, vc);
            let t = i as f64 * dt;
            let add = |x: [f64; 2], d: [f64; 2], h: f64| [x[0] + h * d[0], x[1] + h * d[1]];
            let k1v = self.accel(t, qc, vc)?;
            let k1q = vc;
            let k2q = add(vc, k1v, dt / 2.0);
            let k2v = self.accel(t + dt / 2.0, add(qc, k1q, dt / 2.0), k2q)?;
            let k3q = add(vc, k2v, dt / 2.0);
            let k3v = self.accel(t + dt / 2.0, add(qc, k2q, dt / 2.0), k3q)?;
            let k4q = add(vc, k3v, dt);
            let k4v = self.accel(t + dt, add(qc, k3q, dt), k4q)?;
            for k in 0..2 {
                qc[k] += dt / 6.0 * (k1q[k] + 2.0 * k2q[k] + 2.0 * k3q[k] + k4q[k]);
                vc[k] += dt / 6.0 * (k1v[k] + 2.0 * k2v[k] + 2.0 * k3v[k] + k4v[k]);
            }
            if qc.iter().any(|x| x.abs() > 1.5) {
                return Err(Error::input(
                    "gait",
                    format!(
                        "the trunk falls over at t = {:.3} s (compensating joint beyond 86 deg)",
                        t + dt
                    ),
                ));
            }
        }
        visit(n, qc, vc);
        Ok([qc[0], qc[1], vc[0], vc[1]])
    }
}

/// Solves the reference half-step of a scenario.
pub fn reference(sc: &Scenario, model: &Model) -> Result<Reference> {
    let p = Prescription::new(sc, model)?;
    reference_of(sc, model, p, [0.0; 4], true, false)
}

/// A later step's reference (issue 19): the scenario's half-step in the new step frame, its
/// legs, arms and upper trunk starting at the actual post-impact state `(q0, v0)` and blending
/// into the nominal motion over `blend_s` (see [`Blend`]); the compensating joints as
/// [`reference_from_prescription`] solves them. The limits are not checked again: the blend
/// starts where the body actually is.
pub fn reference_from_state(
    sc: &Scenario,
    model: &Model,
    q0: &[f64],
    v0: &[f64],
    blend_s: f64,
    steer: Option<Steer>,
) -> Result<Reference> {
    reference_from_prescription(
        sc,
        model,
        Prescription::new(sc, model)?,
        q0,
        v0,
        blend_s,
        steer,
    )
}

/// [`reference_from_state`] on a given prescription (a re-planned step's legs). The trunk
/// (the two compensating joints) starts where it is, so its reference does not jump; being an
/// inverted pendulum it would drift from there, so with `steer` (its `end` = the periodic gait's
/// end state of the compensating joints: pitch, roll, their rates, the first step's last sample;
/// its `warm` = the previous step's [`SteerWarm`], `Reference::steer_warm`) the ZMP path
/// is shifted ([`ZmpShift`], zero at both ends) so that the trunk ends the step there. The
/// shifted path must stay inside the sole by half the scenario's margin; where the full shift
/// does not, the largest fraction of it that does (`ZmpShift::fraction`, at least 5 %). Failing
/// that (or with no `steer`), the unshifted solve from the actual state; where that falls over
/// within the step, the shooting for a periodic trunk from the actual state.
pub fn reference_from_prescription(
    sc: &Scenario,
    model: &Model,
    p: Prescription,
    q0: &[f64],
    v0: &[f64],
    blend_s: f64,
    steer: Option<Steer>,
) -> Result<Reference> {
    let p = p.with_start(q0, v0, blend_s);
    let c = p.comp;
    let actual = [q0[c[0]], q0[c[1]], v0[c[0]], v0[c[1]]];
    let mut steered_err = None;
    if let Some(steer) = steer {
        match reference_steered(sc, model, &p, actual, steer) {
            Ok(r) => return Ok(r),
            Err(e) => steered_err = Some(e),
        }
    }
    let why = steered_err.map(|e| format!("steered to the periodic end state: {e}; "));
    let why = why.unwrap_or_default();
    match reference_of(sc, model, p.clone(), actual, false, true) {
        Ok(r) => Ok(r),
        Err(e) => reference_of(sc, model, p, actual, true, true).map_err(|e2| {
            Error::input(
                "gait",
                format!("{why}from the actual trunk state: {e}; shot for a periodic trunk: {e2}"),
            )
        }),
    }
}

/// The trunk from `actual` steered to `steer.end` by a ZMP shift (see
/// [`reference_from_prescription`]).
fn reference_steered(
    sc: &Scenario,
    model: &Model,
    p: &Prescription,
    actual: [f64; 4],
    steer: Steer,
) -> Result<Reference> {
    let n = sc.samples();
    let dt = sc.timing.sample_s;
    let end = steer.end;
    let shift = ZmpShift {
        duration_s: n as f64 * dt,
        c_m: [[0.0; ZMP_SHIFT_BASIS]; 2],
        fraction: 1.0,
    };
    let by = steer.by;
    let mut s = Solver::new(model, p, n, dt, true, shift)?;
    if by == SteerBy::Pelvis {
        s.shift.duration_s = 0.0;
        s.pelvis_shift = PelvisShift::new(model, p, n as f64 * dt)?;
        let upper = s.upper;
        if s.pelvis_shift
            .dirs
            .iter()
            .flatten()
            .any(|&(j, _)| j >= upper)
        {
            s.rigid = None;
        }
    }
    let (nc, dtc) = if n.is_multiple_of(2) {
        (n / 2, 2.0 * dt)
    } else {
        (n, dt)
    };
    let set = |s: &mut Solver, c: &[f64; NC]| {
        let (x, y) = c.split_at(ZMP_SHIFT_BASIS);
        match by {
            SteerBy::ZmpPath => {
                s.shift.c_m[0].copy_from_slice(x);
                s.shift.c_m[1].copy_from_slice(y);
            }
            SteerBy::Pelvis => {
                s.pelvis_shift.c_m[0].copy_from_slice(x);
                s.pelvis_shift.c_m[1].copy_from_slice(y);
                s.tabulate(n, dt);
            }
        }
    };
    let residual = |xt: [f64; 4]| std::array::from_fn::<f64, 4, _>(|k| xt[k] - end[k]);
    let norm = |r: &[f64; 4]| r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    // Every fine-grid run keeps its trajectory: the last one is the recorded reference's.
    let mut traj = vec![[0.0; 4]; n + 1];
    let fine = |s: &mut Solver, traj: &mut [[f64; 4]]| {
        s.run(n, dt, actual, |i, q, v| traj[i] = [q[0], q[1], v[0], v[1]])
            .map(residual)
    };
    // The trunk's end state is nearly affine in the coefficients: Gauss-Newton with the
    // least-norm step dc = Jᵀ (J Jᵀ)⁻¹ r and a finite-difference Jacobian from the coarse grid,
    // refreshed at every fourth iteration (chord iterations: the same converged shift, and 14 %
    // less time than refreshing at the second iteration too, as `shoot` does). A warm start
    // (the previous step's coefficients and Jacobian) skips the first Jacobian; where its
    // coefficients make the trunk fall, it starts from no shift with that Jacobian.
    let (mut c, mut jac, mut refresh) = match steer.warm {
        Some(w) => (w.c_m, w.jacobian, false),
        None => ([0.0; NC], [[0.0; NC]; 4], true),
    };
    set(&mut s, &c);
    let mut r = match fine(&mut s, &mut traj) {
        Ok(r) => r,
        Err(_) if steer.warm.is_some() => {
            c = [0.0; NC];
            set(&mut s, &c);
            fine(&mut s, &mut traj)?
        }
        Err(e) => return Err(e),
    };
    let mut iterations = 0;
    const TOL: f64 = 1e-9;
    while norm(&r) > TOL {
        iterations += 1;
        if iterations > 12 {
            return Err(Error::input(
                "gait",
                format!(
                    "the ZMP shift did not converge (end-state residual {:.2e})",
                    norm(&r)
                ),
            ));
        }
        if refresh {
            set(&mut s, &c);
            let rc = residual(s.run(nc, dtc, actual, |_, _, _| {})?);
            for k in 0..NC {
                let mut cp = c;
                let h = 1e-6;
                cp[k] += h;
                set(&mut s, &cp);
                let rp = residual(s.run(nc, dtc, actual, |_, _, _| {})?);
                for i in 0..4 {
                    jac[i][k] = (rp[i] - rc[i]) / h;
                }
            }
        }
        let jjt: [[f64; 4]; 4] = std::array::from_fn(|i| {
            std::array::from_fn(|l| (0..NC).map(|k| jac[i][k] * jac[l][k]).sum())
        });
        let y = solve4(jjt, r)
            .ok_or_else(|| Error::input("gait", "the ZMP shift has a singular Jacobian"))?;
        let dc: [f64; NC] = std::array::from_fn(|k| -(0..4).map(|i| jac[i][k] * y[i]).sum::<f64>());
        let mut dc = dc;
        let c_old = c;
        let mut halvings = 0;
        let r_new = loop {
            for k in 0..NC {
                c[k] = c_old[k] + dc[k];
            }
            set(&mut s, &c);
            match fine(&mut s, &mut traj) {
                Ok(r) => break r,
                // A pelvis step is cut back until the trunk stands (the map is stiffer there).
                Err(_) if by == SteerBy::Pelvis && halvings < 8 => {
                    halvings += 1;
                    dc = dc.map(|x| 0.5 * x);
                }
                Err(e) => return Err(e),
            }
        };
        // Broyden's rank-one update J += (Δr − J Δc) Δcᵀ / |Δc|² keeps the Jacobian near the
        // map's at no cost; one that does not halve the residual is refreshed at once.
        let dc2: f64 = dc.iter().map(|x| x * x).sum();
        if dc2 > 0.0 {
            for i in 0..4 {
                let jdc: f64 = (0..NC).map(|k| jac[i][k] * dc[k]).sum();
                let e = (r_new[i] - r[i] - jdc) / dc2;
                for k in 0..NC {
                    jac[i][k] += e * dc[k];
                }
            }
        }
        refresh = norm(&r_new) > 0.5 * norm(&r);
        r = r_new;
    }
    let warm = SteerWarm {
        c_m: c,
        jacobian: jac,
    };
    // The shifted path must stay on the sole, half the scenario's margin kept; where the full
    // shift would not, the largest fraction α of it that does (bisection; the trunk then ends
    // the step part of the way to the periodic state). The full shift's run is the last one
    // of the loop above (it did not fail).
    let sole = standing_sole(model);
    let keep = 0.5 * sc.zmp_reference.margin_m;
    let full = s.shift.c_m;
    let on_sole =
        |s: &Solver| (0..=n).all(|i| sole.signed_distance(s.zmp_ref(i as f64 * dt)) >= keep);
    let fits = |s: &mut Solver, alpha: f64| -> bool {
        s.shift.c_m = full.map(|row| row.map(|x| alpha * x));
        on_sole(s) && s.run(n, dt, actual, |_, _, _| {}).is_ok()
    };
    // (A pelvis shift leaves the ZMP path as it is: nothing to cut.)
    let mut out = if by == SteerBy::Pelvis || on_sole(&s) {
        record(&mut s, n, dt, Trunk::Run(&traj), iterations)?
    } else {
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..10 {
            let mid = 0.5 * (lo + hi);
            if fits(&mut s, mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        if lo < 0.05 || !fits(&mut s, lo) {
            return Err(Error::input(
                "gait",
                format!(
                    "the ZMP shift it needs ({:.0} mm at most) leaves the sole",
                    1e3 * ZmpShift {
                        c_m: full,
                        ..s.shift
                    }
                    .max_abs_m()
                ),
            ));
        }
        s.shift.fraction = lo;
        record(&mut s, n, dt, Trunk::From(actual), iterations)?
    };
    out.steer_warm = Some(warm);
    Ok(out)
}

/// The semi-inverse solve on a prescription: the compensating joints from `guess`, shot for a
/// periodic half-step when `shoot_trunk`; `later`: a later step's (its last 10 % may be held).
fn reference_of(
    sc: &Scenario,
    model: &Model,
    p: Prescription,
    guess: [f64; 4],
    shoot_trunk: bool,
    later: bool,
) -> Result<Reference> {
    let n = sc.samples();
    let dt = sc.timing.sample_s;
    let mut s = Solver::new(model, &p, n, dt, later, ZmpShift::default())?;
    let (x, iterations) = if shoot_trunk {
        shoot(&mut s, n, dt, guess)?
    } else {
        (guess, 0)
    };
    record(&mut s, n, dt, Trunk::From(x), iterations)
}

/// The shooting on the compensating joints' initial state (pitch, roll, their rates) for a
/// periodic half-step; returns it and the Newton iterations taken.
fn shoot(s: &mut Solver, n: usize, dt: f64, guess: [f64; 4]) -> Result<([f64; 4], usize)> {
    // Periodicity residual of the mirrored gait: pitch (k = 0) periodic, roll (k = 1) antiperiodic.
    let residual =
        |x0: [f64; 4], xt: [f64; 4]| [xt[0] - x0[0], xt[1] + x0[1], xt[2] - x0[2], xt[3] + x0[3]];
    // The Jacobian comes from runs on a grid twice as coarse (half the cost; the map is nearly
    // affine, so chord iterations on the fine grid still converge fast).
    let (nc, dtc) = if n.is_multiple_of(2) {
        (n / 2, 2.0 * dt)
    } else {
        (n, dt)
    };
    let mut x = guess;
    let mut r = residual(x, s.run(n, dt, x, |_, _, _| {})?);
    let mut jac = [[0.0; 4]; 4];
    let mut iterations = 0;
    let norm = |r: &[f64; 4]| r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    const TOL_RAD: f64 = 1e-9;
    while norm(&r) > TOL_RAD {
        iterations += 1;
        if iterations > 12 {
            return Err(Error::input(
                "gait",
                format!(
                    "the semi-inverse shooting did not converge (periodicity residual {:.2e})",
                    norm(&r)
                ),
            ));
        }
        if iterations == 1 || iterations == 2 || iterations % 4 == 0 {
            let rc = residual(x, s.run(nc, dtc, x, |_, _, _| {})?);
            for k in 0..4 {
                let mut xp = x;
                let h = 1e-6;
                xp[k] += h;
                let rp = residual(xp, s.run(nc, dtc, xp, |_, _, _| {})?);
                for i in 0..4 {
                    jac[i][k] = (rp[i] - rc[i]) / h;
                }
            }
        }
        let dx = solve4(jac, r).ok_or_else(|| {
            Error::input("gait", "the semi-inverse shooting has a singular Jacobian")
        })?;
        for k in 0..4 {
            x[k] -= dx[k];
        }
        r = residual(x, s.run(n, dt, x, |_, _, _| {})?);
    }
    Ok((x, iterations))
}

/// The compensating joints' trajectory a reference is recorded from.
enum Trunk<'t> {
    /// Run from this initial state (pitch, roll, their rates).
    From([f64; 4]),
    /// Already run with the solver's shift: per sample (pitch, roll, their rates).
    Run(&'t [[f64; 4]]),
}

/// The final pass over the compensating joints' trajectory: every sample's state, controls,
/// ZMP, CoM and capture point.
fn record(s: &mut Solver, n: usize, dt: f64, trunk: Trunk, iterations: usize) -> Result<Reference> {
    let (model, p) = (s.model, s.p);
    let len = n + 1;
    let nv = model.nv();
    let mut qs = vec![0.0; len * nv];
    let mut vs = vec![0.0; len * nv];
    let comp = p.comp;
    let mut put = |i: usize, qc: [f64; 2], vc: [f64; 2]| {
        for k in 0..2 {
            qs[i * nv + comp[k]] = qc[k];
            vs[i * nv + comp[k]] = vc[k];
        }
    };
    match trunk {
        Trunk::From(x) => {
            s.run(n, dt, x, put)?;
        }
        Trunk::Run(traj) => {
            for (i, x) in traj.iter().enumerate().take(len) {
                put(i, [x[0], x[1]], [x[2], x[3]]);
            }
        }
    }
    let mut out = Reference {
        dt,
        len,
        nv,
        q: qs,
        v: vs,
        a: vec![0.0; len * nv],
        tau: vec![0.0; len * nv],
        u: vec![0.0; len * nv],
        zmp_ref: Vec::with_capacity(len),
        zmp: Vec::with_capacity(len),
        com: Vec::with_capacity(len),
        com_vel: Vec::with_capacity(len),
        omega: 0.0,
        capture_point: Vec::with_capacity(len),
        reach_region: Polygon::default(),
        shooting_iterations: iterations,
        landing_center_m: [0.0; 2],
        valid_to_s: None,
        zmp_shift: s.shift,
        pelvis_shift: s.pelvis_shift.clone(),
        steer_warm: None,
        zmp_offset: p.zmp_offset,
    };
    let mut d = Data::new(model);
    let held = &model.roles.held;
    let (mut q, mut v, mut a) = (vec![0.0; nv], vec![0.0; nv], vec![0.0; nv]);
    for i in 0..len {
        let t = i as f64 * dt;
        let row = i * nv..(i + 1) * nv;
        s.fill(t, &mut q, &mut v, &mut a);
        for k in 0..2 {
            q[comp[k]] = out.q[i * nv + comp[k]];
            v[comp[k]] = out.v[i * nv + comp[k]];
        }
        let ac = s.accel(t, [q[comp[0]], q[comp[1]]], [v[comp[0]], v[comp[1]]])?;
        a[comp[0]] = ac[0];
        a[comp[1]] = ac[1];
        // One RNEA gives both the torques and the ground reaction (hence the ZMP).
        let tau = dynamics::rnea(model, &mut d, &q, &v, &a);
        for j in 0..nv {
            out.u[i * nv + j] = if held.contains(j) || model.gain[j] == 0.0 {
                0.0
            } else {
                (tau[j] + model.damping_nms[j] * v[j]) / model.gain[j]
            };
        }
        out.tau[row.clone()].copy_from_slice(tau);
        let z = match dynamics::zmp_from_wrench(&d.root_wrench) {
            Some(z) => z,
            // A later step's reference may end early: its last 10 % held (see `valid_to_s`).
            None if s.tail_ok && i > 0 && i * 10 >= 9 * (len - 1) => {
                out.valid_to_s = Some((i - 1) as f64 * dt);
                for k in i..len {
                    let (prev, cur) = ((k - 1) * nv, k * nv);
                    out.q.copy_within(prev..prev + nv, cur);
                    out.u.copy_within(prev..prev + nv, cur);
                    out.tau.copy_within(prev..prev + nv, cur);
                    out.v[cur..cur + nv].fill(0.0);
                    out.a[cur..cur + nv].fill(0.0);
                    out.zmp_ref.push(s.zmp_ref(k as f64 * dt));
                    out.zmp.push(*out.zmp.last().expect("a sample"));
                    out.com.push(*out.com.last().expect("a sample"));
                    out.com_vel.push(V3::ZERO);
                }
                break;
            }
            None => {
                return Err(Error::input(
                    "gait",
                    format!("the reference loses ground contact at t = {t:.3} s"),
                ));
            }
        };
        out.q[row.clone()].copy_from_slice(&q);
        out.v[row.clone()].copy_from_slice(&v);
        out.a[row].copy_from_slice(&a);
        out.zmp_ref.push(s.zmp_ref(t));
        out.zmp.push(z);
        let (c, cd) = dynamics::center_of_mass_velocity(model, &mut d, &q, &v);
        out.com.push(c);
        out.com_vel.push(cd);
    }
    let z_c = out.com.iter().map(|c| c.z).sum::<f64>() / len.max(1) as f64;
    out.omega = crate::capture::omega(model.gravity.norm(), z_c);
    for (c, cd) in out.com.iter().zip(&out.com_vel) {
        out.capture_point
            .push(crate::capture::capture_point(*c, *cd, out.omega));
    }
    let q_end = out.row(&out.q, len - 1);
    out.reach_region = crate::capture::reach_region(model, &vec![0.0; nv], q_end);
    out.landing_center_m = swing_sole_center(model, &mut d, q_end);
    Ok(out)
}

/// Solves a 4×4 linear system by Gaussian elimination with partial pivoting.
///
/// Hand-written on purpose (issue 12 asked for nalgebra here): nalgebra's `Matrix4::lu().solve`
/// gives the same answer to ~1e-15 relative, but those last bits move 72 values of
/// `compare --json` (tried 2026-12-15), and the restructuring must leave that output
/// byte-identical (tests/golden/compare.json). The same holds for the 2×2 of `accel`.
fn solve4(mut a: [[f64; 4]; 4], mut b: [f64; 4]) -> Option<[f64; 4]> {
    for c in 0..4 {
        let piv = (c..4).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[piv][c].abs() < 1e-300 {
            return None;
        }
        a.swap(c, piv);
        b.swap(c, piv);
        for r in c + 1..4 {
            let f = a[r][c] / a[c][c];
            for k in c..4 {
                a[r][k] -= f * a[c][k];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = [0.0; 4];
    for c in (0..4).rev() {
        let s: f64 = (c + 1..4).map(|k| a[c][k] * x[k]).sum();
        x[c] = (b[c] - s) / a[c][c];
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_zmp_shift_is_zero_at_both_ends_and_linear_in_its_coefficients() {
        let mut z = ZmpShift {
            duration_s: 0.5,
            c_m: [[0.01, -0.02, 0.03, 0.04], [-0.05, 0.0, 0.02, 0.01]],
            fraction: 1.0,
        };
        assert_eq!(z.eval(0.0), [0.0; 2]);
        assert!(z.eval(0.5)[0].abs() < 1e-15 && z.eval(0.5)[1].abs() < 1e-15);
        let a = z.eval(0.2);
        z.c_m = z.c_m.map(|r| r.map(|x| 2.0 * x));
        let b = z.eval(0.2);
        assert!((b[0] - 2.0 * a[0]).abs() < 1e-15 && (b[1] - 2.0 * a[1]).abs() < 1e-15);
        assert!(z.max_abs_m() >= b[0].hypot(b[1]));
        assert_eq!(ZmpShift::default().eval(0.3), [0.0; 2]);
    }

    #[test]
    fn a_pelvis_shift_starts_at_rest_ends_on_its_first_coefficient_and_its_derivatives_agree() {
        let z = PelvisShift {
            duration_s: 0.5,
            c_m: [[0.01, -0.2, 0.3, 0.4], [-0.05, 0.0, 0.2, 0.1]],
            dirs: [vec![], vec![]],
        };
        assert_eq!(z.eval(0.0), [[0.0; 3]; 2]);
        let end = z.eval(0.5);
        for k in 0..2 {
            assert!((end[k][0] - z.c_m[k][0]).abs() < 1e-15 && end[k][1].abs() < 1e-14);
        }
        // Central differences of q and v at interior times give v and a.
        let h = 1e-5;
        for t in [0.05, 0.2, 0.31, 0.45] {
            let (m, c, p) = (z.eval(t - h), z.eval(t), z.eval(t + h));
            for k in 0..2 {
                assert!(((p[k][0] - m[k][0]) / (2.0 * h) - c[k][1]).abs() < 1e-8);
                assert!(((p[k][1] - m[k][1]) / (2.0 * h) - c[k][2]).abs() < 1e-6);
            }
        }
    }

    #[test]
    fn a_pelvis_shift_moves_the_pelvis_and_keeps_the_swing_foot_at_the_step_end() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/walk-pid.toml");
        let sc = Scenario::load(std::path::Path::new(path)).unwrap();
        let model = sc.build_model().unwrap();
        let p = Prescription::new(&sc, &model).unwrap();
        let tt = sc.samples() as f64 * sc.timing.sample_s;
        let mut z = PelvisShift::new(&model, &p, tt).unwrap();
        let nv = model.nv();
        let (mut q0, mut v, mut a) = (vec![0.0; nv], vec![0.0; nv], vec![0.0; nv]);
        p.fill(tt, &mut q0, &mut v, &mut a);
        let mut d = Data::new(&model);
        let (pel0, foot0) = (
            pose5(&model, &mut d, &q0, model.pelvis),
            pose5(&model, &mut d, &q0, model.swing_foot[0]),
        );
        for k in 0..2 {
            z.c_m = [[0.0; ZMP_SHIFT_BASIS]; 2];
            z.c_m[k][0] = 1e-4;
            let mut q = q0.clone();
            z.add(tt, &mut q, &mut v, &mut a);
            let (pel, foot) = (
                pose5(&model, &mut d, &q, model.pelvis),
                pose5(&model, &mut d, &q, model.swing_foot[0]),
            );
            for r in 0..5 {
                let want = if r == k { 1e-4 } else { 0.0 };
                // First order: the error is O(c²).
                assert!((pel[r] - pel0[r] - want).abs() < 1e-7, "pelvis {k} {r}");
                assert!((foot[r] - foot0[r]).abs() < 1e-7, "swing foot {k} {r}");
            }
        }
    }

    #[test]
    fn the_rigid_upper_body_gives_the_accelerations_of_the_full_forward_pass() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/walk-pid.toml");
        let sc = Scenario::load(std::path::Path::new(path)).unwrap();
        let model = sc.build_model().unwrap();
        let (n, dt) = (sc.samples(), sc.timing.sample_s);
        let nv = model.nv();
        // The first step's prescription (still arms) and a later step's (a start blend from a
        // disturbed state: the rigid body from the blend's end on).
        let plain = Prescription::new(&sc, &model).unwrap();
        let (mut q0, mut v0, mut a0) = (vec![0.0; nv], vec![0.0; nv], vec![0.0; nv]);
        plain.fill(0.0, &mut q0, &mut v0, &mut a0);
        for (j, x) in q0.iter_mut().enumerate().skip(30) {
            *x += 0.01 * (j as f64).sin();
            v0[j] += 0.1 * (j as f64).cos();
        }
        let blended = Prescription::new(&sc, &model)
            .unwrap()
            .with_start(&q0, &v0, 0.2);
        for (p, from) in [(&plain, 0.0), (&blended, 0.2)] {
            let mut s = Solver::new(&model, p, n, dt, false, ZmpShift::default()).unwrap();
            assert_eq!(
                s.rigid.as_ref().map(|r| (r.bodies.len(), r.from_s)),
                Some((3, from))
            );
            let rigid = s.rigid.take();
            for i in [0, 100, 200, 250, 377, n] {
                let t = i as f64 * dt;
                let (qc, vc) = ([-0.05, 0.02], [0.3, -0.2]);
                s.rigid = None;
                let full = s.accel(t, qc, vc).unwrap();
                s.rigid = rigid.clone();
                let fast = s.accel(t, qc, vc).unwrap();
                for k in 0..2 {
                    assert!(
                        (full[k] - fast[k]).abs() <= 1e-10 * full[k].abs().max(1.0),
                        "t = {t}: {full:?} vs {fast:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn spline_interpolates_and_is_c2() {
        let t = [0.0, 0.1, 0.25, 0.4, 0.5];
        let y = [0.0, 0.3, -0.1, 0.2, 0.0];
        let s = Spline::new(&t, &y);
        for k in 0..5 {
            assert!((s.eval(t[k]).0 - y[k]).abs() < 1e-14);
        }
        for &tk in &t[1..4] {
            let (l, r) = (s.eval(tk - 1e-9), s.eval(tk + 1e-9));
            assert!((l.1 - r.1).abs() < 1e-6 && (l.2 - r.2).abs() < 1e-5);
        }
        // derivative by finite differences
        let (y0, d0, dd0) = s.eval(0.3);
        let h = 1e-6;
        assert!(((s.eval(0.3 + h).0 - s.eval(0.3 - h).0) / (2.0 * h) - d0).abs() < 1e-7);
        assert!(((s.eval(0.3 + h).0 - 2.0 * y0 + s.eval(0.3 - h).0) / (h * h) - dd0).abs() < 1e-2);
    }

    #[test]
    fn solve4_solves() {
        let a = [
            [4.0, 1.0, 0.0, 2.0],
            [1.0, 3.0, 1.0, 0.0],
            [0.0, 1.0, 5.0, 1.0],
            [2.0, 0.0, 1.0, 6.0],
        ];
        let x = [1.0, -2.0, 0.5, 3.0];
        let b = [0, 1, 2, 3].map(|i| (0..4).map(|k| a[i][k] * x[k]).sum::<f64>());
        let y = solve4(a, b).unwrap();
        for k in 0..4 {
            assert!((x[k] - y[k]).abs() < 1e-12);
        }
    }
}
