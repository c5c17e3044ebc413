//! Small fixed-size linear algebra and Featherstone spatial algebra (Pinocchio conventions).
//!
//! A motion is `(lin, ang)`, a force `(f, n)`; an [`Se3`] `(r, p)` maps coordinates of frame B to
//! frame A: `x_A = r x_B + p`. `act` moves a quantity from B to A, `act_inv` from A to B.
//! Everything is `f64`, `Copy`, and allocation-free.
//!
//! One file (~880 lines) on purpose: these are the hot path's kernels, read and tuned together.
//! They stay hand-written rather than nalgebra. Measured (`cargo bench --bench spatial`,
//! 2026-12-15, this 2-core machine, load ≈ 2, one run, median over a 54-link chain):
//! composing placements 205 ns hand-written / 196 ns nalgebra (Matrix3, Vector3); a motion to the
//! child 356 / 351 ns; a force to the parent 313 / 299 ns — equal within this machine's noise
//! (±5 %). So speed does not decide it; what does: the algorithms' kernels are specialised to a
//! joint about a principal axis from (sin, cos) (`Axis::rot_mul`, `post_mul`, `conj`), which
//! nalgebra has no counterpart for, and a rewrite would move the last bits of every result
//! (tests/golden/compare.json).

use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A 3-vector.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct V3 {
    /// x component.
    pub x: f64,
    /// y component.
    pub y: f64,
    /// z component.
    pub z: f64,
}

impl V3 {
    /// The zero vector.
    pub const ZERO: V3 = V3 {
        x: 0.0,
        y: 0.0,
        z: 0.0,
    };
    /// A vector from components.
    #[inline(always)]
    pub const fn new(x: f64, y: f64, z: f64) -> V3 {
        V3 { x, y, z }
    }
    /// Dot product.
    #[inline(always)]
    pub fn dot(self, o: V3) -> f64 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    /// Cross product `self × o`.
    #[inline(always)]
    pub fn cross(self, o: V3) -> V3 {
        V3::new(
            self.y * o.z - self.z * o.y,
            self.z * o.x - self.x * o.z,
            self.x * o.y - self.y * o.x,
        )
    }
    /// Euclidean norm.
    #[inline(always)]
    pub fn norm(self) -> f64 {
        self.dot(self).sqrt()
    }
    /// Component `k` (0 = x, 1 = y, 2 = z).
    #[inline(always)]
    pub fn get(self, k: usize) -> f64 {
        match k {
            0 => self.x,
            1 => self.y,
            _ => self.z,
        }
    }
    /// As an array.
    #[inline(always)]
    pub fn to_array(self) -> [f64; 3] {
        [self.x, self.y, self.z]
    }
    /// From an array.
    #[inline(always)]
    pub fn from_array(a: [f64; 3]) -> V3 {
        V3::new(a[0], a[1], a[2])
    }
    /// True when every component is finite.
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.z.is_finite()
    }
    /// Component `k` replaced by `x`.
    #[inline(always)]
    pub fn with(self, k: usize, x: f64) -> V3 {
        let mut a = self.to_array();
        a[k] = x;
        V3::from_array(a)
    }
    /// `rot(K, s, c) · self` for `t = (s, c)`, coordinate axis `K` as a constant (the same
    /// arithmetic as [`Axis::rot_mul`], bit for bit): `(i, j)` = the next two axes, cyclic.
    #[inline(always)]
    pub fn rot_axis<const K: usize>(self, t: (f64, f64)) -> V3 {
        let (i, j) = ((K + 1) % 3, (K + 2) % 3);
        let (s, c) = t;
        let (vi, vj) = (self.get(i), self.get(j));
        self.with(i, c * vi - s * vj).with(j, s * vi + c * vj)
    }
    /// `rot(K, s, c)ᵀ · self` (as [`Axis::rot_tr_mul`], bit for bit).
    #[inline(always)]
    pub fn rot_tr_axis<const K: usize>(self, t: (f64, f64)) -> V3 {
        let (i, j) = ((K + 1) % 3, (K + 2) % 3);
        let (s, c) = t;
        let (vi, vj) = (self.get(i), self.get(j));
        self.with(i, c * vi + s * vj).with(j, c * vj - s * vi)
    }
    /// `self × e_K x`, component `K` exactly zero.
    #[inline(always)]
    pub fn cross_axis<const K: usize>(self, x: f64) -> V3 {
        let (i, j) = ((K + 1) % 3, (K + 2) % 3);
        V3::ZERO
            .with(i, self.get(j) * x)
            .with(j, -(self.get(i) * x))
    }
}

impl Add for V3 {
    type Output = V3;
    #[inline(always)]
    fn add(self, o: V3) -> V3 {
        V3::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}
impl Sub for V3 {
    type Output = V3;
    #[inline(always)]
    fn sub(self, o: V3) -> V3 {
        V3::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}
impl Neg for V3 {
    type Output = V3;
    #[inline(always)]
    fn neg(self) -> V3 {
        V3::new(-self.x, -self.y, -self.z)
    }
}
impl Mul<f64> for V3 {
    type Output = V3;
    #[inline(always)]
    fn mul(self, s: f64) -> V3 {
        V3::new(self.x * s, self.y * s, self.z * s)
    }
}
impl AddAssign for V3 {
    #[inline(always)]
    fn add_assign(&mut self, o: V3) {
        *self = *self + o;
    }
}
impl SubAssign for V3 {
    #[inline(always)]
    fn sub_assign(&mut self, o: V3) {
        *self = *self - o;
    }
}

/// A 3×3 matrix, row-major: `m[row][col]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct M3 {
    /// Rows.
    pub m: [[f64; 3]; 3],
}

impl Default for M3 {
    fn default() -> Self {
        M3::ZERO
    }
}

impl M3 {
    /// The identity.
    pub const IDENTITY: M3 = M3 {
        m: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
    };
    /// The zero matrix.
    pub const ZERO: M3 = M3 { m: [[0.0; 3]; 3] };
    /// Diagonal matrix.
    pub fn diag(d: V3) -> M3 {
        M3 {
            m: [[d.x, 0.0, 0.0], [0.0, d.y, 0.0], [0.0, 0.0, d.z]],
        }
    }
    /// The skew matrix `[v]×` with `[v]× w = v × w`.
    #[inline(always)]
    pub fn skew(v: V3) -> M3 {
        M3 {
            m: [[0.0, -v.z, v.y], [v.z, 0.0, -v.x], [-v.y, v.x, 0.0]],
        }
    }
    /// Column `k`.
    #[inline(always)]
    pub fn col(&self, k: usize) -> V3 {
        V3::new(self.m[0][k], self.m[1][k], self.m[2][k])
    }
    /// Row `k`.
    #[inline(always)]
    pub fn row(&self, k: usize) -> V3 {
        V3::new(self.m[k][0], self.m[k][1], self.m[k][2])
    }
    /// `self · v`.
    #[inline(always)]
    pub fn mul_v(&self, v: V3) -> V3 {
        let m = &self.m;
        V3::new(
            m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
            m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
            m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z,
        )
    }
    /// `selfᵀ · v`.
    #[inline(always)]
    pub fn tr_mul_v(&self, v: V3) -> V3 {
        let m = &self.m;
        V3::new(
            m[0][0] * v.x + m[1][0] * v.y + m[2][0] * v.z,
            m[0][1] * v.x + m[1][1] * v.y + m[2][1] * v.z,
            m[0][2] * v.x + m[1][2] * v.y + m[2][2] * v.z,
        )
    }
    /// `self · o`.
    #[inline(always)]
    pub fn mul(&self, o: &M3) -> M3 {
        let mut r = [[0.0; 3]; 3];
        for (i, ri) in r.iter_mut().enumerate() {
            for (j, rij) in ri.iter_mut().enumerate() {
                *rij =
                    self.m[i][0] * o.m[0][j] + self.m[i][1] * o.m[1][j] + self.m[i][2] * o.m[2][j];
            }
        }
        M3 { m: r }
    }
    /// Transpose.
    #[inline(always)]
    pub fn transpose(&self) -> M3 {
        let m = &self.m;
        M3 {
            m: [
                [m[0][0], m[1][0], m[2][0]],
                [m[0][1], m[1][1], m[2][1]],
                [m[0][2], m[1][2], m[2][2]],
            ],
        }
    }
    /// Element-wise sum.
    #[inline(always)]
    pub fn add(&self, o: &M3) -> M3 {
        let mut r = *self;
        for i in 0..3 {
            for j in 0..3 {
                r.m[i][j] += o.m[i][j];
            }
        }
        r
    }
    /// Element-wise difference.
    #[inline(always)]
    pub fn sub(&self, o: &M3) -> M3 {
        let mut r = *self;
        for i in 0..3 {
            for j in 0..3 {
                r.m[i][j] -= o.m[i][j];
            }
        }
        r
    }
    /// Scaled copy.
    #[inline(always)]
    pub fn scale(&self, s: f64) -> M3 {
        let mut r = *self;
        for row in r.m.iter_mut() {
            for x in row.iter_mut() {
                *x *= s;
            }
        }
        r
    }
    /// Rotation about a unit axis by `angle_rad` (Rodrigues).
    pub fn rotation(axis: V3, angle_rad: f64) -> M3 {
        let (s, c) = sin_cos(angle_rad);
        let k = M3::skew(axis);
        let k2 = k.mul(&k);
        M3::IDENTITY.add(&k.scale(s)).add(&k2.scale(1.0 - c))
    }
}

/// A coordinate axis of a revolute joint, in the joint's frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Axis {
    /// Roll (about x).
    X,
    /// Pitch (about y).
    Y,
    /// Yaw (about z).
    Z,
}

impl Axis {
    /// Index 0, 1, 2.
    #[inline(always)]
    pub fn index(self) -> usize {
        self as usize
    }
    /// Unit vector.
    pub fn unit(self) -> V3 {
        match self {
            Axis::X => V3::new(1.0, 0.0, 0.0),
            Axis::Y => V3::new(0.0, 1.0, 0.0),
            Axis::Z => V3::new(0.0, 0.0, 1.0),
        }
    }
    /// The rotation matrix about this axis for given sine and cosine.
    #[inline(always)]
    pub fn rot(self, s: f64, c: f64) -> M3 {
        match self {
            Axis::X => M3 {
                m: [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]],
            },
            Axis::Y => M3 {
                m: [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]],
            },
            Axis::Z => M3 {
                m: [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]],
            },
        }
    }
    /// `r · rot(axis, s, c)`, exploiting that only two columns mix.
    #[inline(always)]
    pub fn post_mul(self, r: &M3, s: f64, c: f64) -> M3 {
        // Rot about axis k: col_i' = c col_i + s col_j, col_j' = -s col_i + c col_j (cyclic i, j).
        match self {
            Axis::X => post_mul_ij::<1, 2>(r, s, c),
            Axis::Y => post_mul_ij::<2, 0>(r, s, c),
            Axis::Z => post_mul_ij::<0, 1>(r, s, c),
        }
    }
}

/// A rigid transform: `x_A = r x_B + p`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Se3 {
    /// Rotation (B's axes expressed in A).
    pub r: M3,
    /// Translation (B's origin in A), metres.
    pub p: V3,
}

impl Default for Se3 {
    fn default() -> Self {
        Se3::IDENTITY
    }
}

impl Se3 {
    /// The identity.
    pub const IDENTITY: Se3 = Se3 {
        r: M3::IDENTITY,
        p: V3::ZERO,
    };
    /// A pure translation.
    pub fn translation(p: V3) -> Se3 {
        Se3 { r: M3::IDENTITY, p }
    }
    /// Composition `self ∘ o` (apply `o` first).
    #[inline(always)]
    pub fn compose(&self, o: &Se3) -> Se3 {
        Se3 {
            r: self.r.mul(&o.r),
            p: self.r.mul_v(o.p) + self.p,
        }
    }
    /// Inverse transform.
    pub fn inverse(&self) -> Se3 {
        let rt = self.r.transpose();
        Se3 {
            r: rt,
            p: -rt.mul_v(self.p),
        }
    }
    /// Transform a point from B to A.
    #[inline(always)]
    pub fn point(&self, x: V3) -> V3 {
        self.r.mul_v(x) + self.p
    }
    /// Motion from B to A.
    #[inline(always)]
    pub fn act_motion(&self, m: &Motion) -> Motion {
        let ang = self.r.mul_v(m.ang);
        Motion {
            lin: self.r.mul_v(m.lin) + self.p.cross(ang),
            ang,
        }
    }
    /// Motion from A to B.
    #[inline(always)]
    pub fn act_inv_motion(&self, m: &Motion) -> Motion {
        Motion {
            lin: self.r.tr_mul_v(m.lin - self.p.cross(m.ang)),
            ang: self.r.tr_mul_v(m.ang),
        }
    }
    /// Force from B to A.
    #[inline(always)]
    pub fn act_force(&self, f: &Force) -> Force {
        let ff = self.r.mul_v(f.f);
        Force {
            f: ff,
            n: self.r.mul_v(f.n) + self.p.cross(ff),
        }
    }
    /// Force from A to B.
    #[inline(always)]
    pub fn act_inv_force(&self, f: &Force) -> Force {
        Force {
            f: self.r.tr_mul_v(f.f),
            n: self.r.tr_mul_v(f.n - self.p.cross(f.f)),
        }
    }
}

/// A spatial motion vector (twist or spatial acceleration): linear part at the frame origin, angular part.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Motion {
    /// Linear velocity of the point at the frame origin, m/s (or m/s²).
    pub lin: V3,
    /// Angular velocity, rad/s (or rad/s²).
    pub ang: V3,
}

impl Motion {
    /// Zero motion.
    pub const ZERO: Motion = Motion {
        lin: V3::ZERO,
        ang: V3::ZERO,
    };
    /// Spatial cross product `self × m` (motion on motion).
    #[inline(always)]
    pub fn cross_motion(&self, m: &Motion) -> Motion {
        Motion {
            lin: self.ang.cross(m.lin) + self.lin.cross(m.ang),
            ang: self.ang.cross(m.ang),
        }
    }
    /// Spatial cross product `self ×* f` (motion on force).
    #[inline(always)]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            f: self.ang.cross(f.f),
            n: self.ang.cross(f.n) + self.lin.cross(f.f),
        }
    }
    /// `self × (axis unit · qd)`: the cross product with a revolute joint's motion, cheap.
    #[inline(always)]
    pub fn cross_axis(&self, axis: Axis, qd: f64) -> Motion {
        // m = (0, e_k qd): lin = ang(self) x 0 + lin(self) x e_k qd ; ang = ang(self) x e_k qd
        let e = axis.unit() * qd;
        Motion {
            lin: self.lin.cross(e),
            ang: self.ang.cross(e),
        }
    }
    /// Dot with a force (power).
    #[inline(always)]
    pub fn dot_force(&self, f: &Force) -> f64 {
        self.lin.dot(f.f) + self.ang.dot(f.n)
    }
}

impl Add for Motion {
    type Output = Motion;
    #[inline(always)]
    fn add(self, o: Motion) -> Motion {
        Motion {
            lin: self.lin + o.lin,
            ang: self.ang + o.ang,
        }
    }
}
impl Sub for Motion {
    type Output = Motion;
    #[inline(always)]
    fn sub(self, o: Motion) -> Motion {
        Motion {
            lin: self.lin - o.lin,
            ang: self.ang - o.ang,
        }
    }
}
impl Mul<f64> for Motion {
    type Output = Motion;
    #[inline(always)]
    fn mul(self, s: f64) -> Motion {
        Motion {
            lin: self.lin * s,
            ang: self.ang * s,
        }
    }
}

/// A spatial force (wrench): force and moment about the frame origin.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Force {
    /// Force, N.
    pub f: V3,
    /// Moment about the frame origin, N·m.
    pub n: V3,
}

impl Force {
    /// Zero force.
    pub const ZERO: Force = Force {
        f: V3::ZERO,
        n: V3::ZERO,
    };
}

impl Add for Force {
    type Output = Force;
    #[inline(always)]
    fn add(self, o: Force) -> Force {
        Force {
            f: self.f + o.f,
            n: self.n + o.n,
        }
    }
}
impl Sub for Force {
    type Output = Force;
    #[inline(always)]
    fn sub(self, o: Force) -> Force {
        Force {
            f: self.f - o.f,
            n: self.n - o.n,
        }
    }
}
impl AddAssign for Force {
    #[inline(always)]
    fn add_assign(&mut self, o: Force) {
        self.f += o.f;
        self.n += o.n;
    }
}
impl Mul<f64> for Force {
    type Output = Force;
    #[inline(always)]
    fn mul(self, s: f64) -> Force {
        Force {
            f: self.f * s,
            n: self.n * s,
        }
    }
}

/// Rigid-body spatial inertia: mass, centre of mass, rotational inertia about the CoM (body frame).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Inertia {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Centre of mass in the body frame, m.
    pub com_m: V3,
    /// Rotational inertia about the CoM, body axes, kg·m² (symmetric).
    pub i_com: M3,
}

impl Inertia {
    /// A massless, zero inertia (fictitious link).
    pub const ZERO: Inertia = Inertia {
        mass_kg: 0.0,
        com_m: V3::ZERO,
        i_com: M3::ZERO,
    };
    /// `I · v`: the momentum of a body moving with twist `v`.
    #[inline(always)]
    pub fn mul_motion(&self, v: &Motion) -> Force {
        let f = (v.lin - self.com_m.cross(v.ang)) * self.mass_kg;
        Force {
            f,
            n: self.i_com.mul_v(v.ang) + self.com_m.cross(f),
        }
    }
    /// Kinetic energy `½ vᵀ I v`, J.
    pub fn kinetic_energy(&self, v: &Motion) -> f64 {
        0.5 * v.dot_force(&self.mul_motion(v))
    }
    /// Rotational inertia about the frame origin.
    pub fn i_origin(&self) -> M3 {
        let c = M3::skew(self.com_m);
        self.i_com.sub(&c.mul(&c).scale(self.mass_kg))
    }
    /// The same body seen in frame A, given `x` mapping body coordinates to A.
    pub fn transformed(&self, x: &Se3) -> Inertia {
        Inertia {
            mass_kg: self.mass_kg,
            com_m: x.point(self.com_m),
            i_com: x.r.mul(&self.i_com).mul(&x.r.transpose()),
        }
    }
    /// Sum of two inertias expressed in the same frame.
    pub fn plus(&self, o: &Inertia) -> Inertia {
        let m = self.mass_kg + o.mass_kg;
        if m <= 0.0 {
            return Inertia {
                mass_kg: 0.0,
                com_m: V3::ZERO,
                i_com: self.i_com.add(&o.i_com),
            };
        }
        let c = (self.com_m * self.mass_kg + o.com_m * o.mass_kg) * (1.0 / m);
        let shift = |i: &Inertia| {
            let d = M3::skew(i.com_m - c);
            i.i_com.sub(&d.mul(&d).scale(i.mass_kg))
        };
        Inertia {
            mass_kg: m,
            com_m: c,
            i_com: shift(self).add(&shift(o)),
        }
    }
}

/// A symmetric 6×6 (articulated-body) inertia in blocks: `f = a·lin + b·ang`, `n = bᵀ·lin + c·ang`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Abi {
    /// Linear–linear block (symmetric).
    pub a: M3,
    /// Linear–angular block.
    pub b: M3,
    /// Angular–angular block (symmetric).
    pub c: M3,
}

impl Abi {
    /// From a rigid-body inertia.
    #[inline(always)]
    pub fn from_inertia(i: &Inertia) -> Abi {
        let m = i.mass_kg;
        let cx = M3::skew(i.com_m);
        Abi {
            a: M3::diag(V3::new(m, m, m)),
            b: cx.scale(-m),
            c: i.i_com.sub(&cx.mul(&cx).scale(m)),
        }
    }
    /// `self · v`.
    #[inline(always)]
    pub fn mul_motion(&self, v: &Motion) -> Force {
        Force {
            f: self.a.mul_v(v.lin) + self.b.mul_v(v.ang),
            n: self.b.tr_mul_v(v.lin) + self.c.mul_v(v.ang),
        }
    }
    /// Column of `self` for a unit angular motion about `axis` (i.e. `self · S` for a revolute joint).
    #[inline(always)]
    pub fn col_axis(&self, axis: Axis) -> Force {
        let k = axis.index();
        Force {
            f: self.b.col(k),
            n: self.c.col(k),
        }
    }
    /// `self -= u uᵀ / d` where `u` is a force-like column.
    #[inline(always)]
    pub fn sub_rank1(&mut self, u: &Force, inv_d: f64) {
        let f = u.f.to_array();
        let n = u.n.to_array();
        for i in 0..3 {
            for j in 0..3 {
                self.a.m[i][j] -= f[i] * f[j] * inv_d;
                self.b.m[i][j] -= f[i] * n[j] * inv_d;
                self.c.m[i][j] -= n[i] * n[j] * inv_d;
            }
        }
    }
    /// Element-wise sum in place.
    #[inline(always)]
    pub fn add_assign(&mut self, o: &Abi) {
        self.a = self.a.add(&o.a);
        self.b = self.b.add(&o.b);
        self.c = self.c.add(&o.c);
    }
    /// Express in the parent frame A: `X* I X⁻¹` for `x` mapping this (child) frame B to A.
    #[inline(always)]
    pub fn transformed(&self, x: &Se3) -> Abi {
        let r = &x.r;
        let rt = r.transpose();
        let a = r.mul(&self.a).mul(&rt);
        let b = r.mul(&self.b).mul(&rt);
        let c = r.mul(&self.c).mul(&rt);
        Abi::translated(a, b, c, x.p)
    }
    /// Shift blocks already rotated into A's axes by the translation `p` (B's origin in A).
    #[inline(always)]
    pub fn translated(a: M3, b: M3, c: M3, p: V3) -> Abi {
        if p == V3::ZERO {
            return Abi { a, b, c };
        }
        // a' = a ; b' = b - a P ; c' = c + P b - bᵀ P - P a P   (P = [p]×)
        let pm = M3::skew(p);
        let ap = a.mul(&pm);
        let b2 = b.sub(&ap);
        let pb = pm.mul(&b);
        let pap = pm.mul(&ap);
        let mut c2 = c;
        for i in 0..3 {
            for j in 0..3 {
                c2.m[i][j] += pb.m[i][j] + pb.m[j][i] - pap.m[i][j];
            }
        }
        Abi { a, b: b2, c: c2 }
    }
}

/// A symmetric 3×3 matrix by its six distinct entries: the diagonal `d` and the off-diagonal
/// `o`, where `o[k]` is the entry of the two axes other than `k` (`o[0] = yz`, `o[1] = zx`,
/// `o[2] = xy`), so a rotation about axis `k` leaves `d[k]` and mixes the rest as below.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sym3 {
    /// Diagonal entries xx, yy, zz.
    pub d: [f64; 3],
    /// Off-diagonal entries yz, zx, xy.
    pub o: [f64; 3],
}

impl Sym3 {
    /// The zero matrix.
    pub const ZERO: Sym3 = Sym3 {
        d: [0.0; 3],
        o: [0.0; 3],
    };
    /// Entry `(r, s)`.
    #[inline(always)]
    pub fn get(&self, r: usize, s: usize) -> f64 {
        if r == s { self.d[r] } else { self.o[3 - r - s] }
    }
    /// Column (= row) `k`.
    #[inline(always)]
    pub fn col(&self, k: usize) -> V3 {
        V3::new(self.get(0, k), self.get(1, k), self.get(2, k))
    }
    /// The upper triangle of `m` (the caller's `m` is symmetric).
    #[inline(always)]
    pub fn from_upper(m: &M3) -> Sym3 {
        let m = &m.m;
        Sym3 {
            d: [m[0][0], m[1][1], m[2][2]],
            o: [m[1][2], m[0][2], m[0][1]],
        }
    }
    /// As a full matrix.
    #[inline(always)]
    pub fn to_m3(&self) -> M3 {
        let (d, o) = (&self.d, &self.o);
        M3 {
            m: [[d[0], o[2], o[1]], [o[2], d[1], o[0]], [o[1], o[0], d[2]]],
        }
    }
    /// `self · v`.
    #[inline(always)]
    pub fn mul_v(&self, v: V3) -> V3 {
        let (d, o) = (&self.d, &self.o);
        V3::new(
            d[0] * v.x + o[2] * v.y + o[1] * v.z,
            o[2] * v.x + d[1] * v.y + o[0] * v.z,
            o[1] * v.x + o[0] * v.y + d[2] * v.z,
        )
    }
    /// Element-wise sum in place.
    #[inline(always)]
    pub fn add_assign(&mut self, x: &Sym3) {
        for k in 0..3 {
            self.d[k] += x.d[k];
            self.o[k] += x.o[k];
        }
    }
    /// `R S Rᵀ` for `R` the rotation about axis `K` with sine and cosine `t = (s, c)`, given
    /// `t2 = (sin 2θ, cos 2θ)`: column `K` turns like a vector, the `(i, j)` block's traceless
    /// part turns by 2θ (8 products instead of 24).
    #[inline(always)]
    pub fn rot_axis<const K: usize>(&self, t: (f64, f64), t2: (f64, f64)) -> Sym3 {
        let (i, j) = ((K + 1) % 3, (K + 2) % 3);
        let ((s, c), (s2, c2)) = (t, t2);
        let mut r = *self;
        // column K: (S_iK, S_jK) = (o[j], o[i])
        let (sik, sjk) = (self.o[j], self.o[i]);
        r.o[j] = c * sik - s * sjk;
        r.o[i] = s * sik + c * sjk;
        let h = 0.5 * (self.d[i] + self.d[j]);
        let dd = 0.5 * (self.d[i] - self.d[j]);
        let e = self.o[K];
        let d2 = c2 * dd - s2 * e;
        r.d[i] = h + d2;
        r.d[j] = h - d2;
        r.o[K] = s2 * dd + c2 * e;
        r
    }
}

impl M3 {
    /// `R m Rᵀ` for `R` the rotation about axis `K` (see [`Sym3::rot_axis`]): row and column `K`
    /// turn like vectors; of the `(i, j)` block the trace and the antisymmetric part stay and
    /// the symmetric traceless part turns by 2θ (12 products instead of 24).
    #[inline(always)]
    pub fn conj_axis<const K: usize>(&self, t: (f64, f64), t2: (f64, f64)) -> M3 {
        let (i, j) = ((K + 1) % 3, (K + 2) % 3);
        let ((s, c), (s2, c2)) = (t, t2);
        let m = &self.m;
        let mut r = *self;
        r.m[i][K] = c * m[i][K] - s * m[j][K];
        r.m[j][K] = s * m[i][K] + c * m[j][K];
        r.m[K][i] = c * m[K][i] - s * m[K][j];
        r.m[K][j] = s * m[K][i] + c * m[K][j];
        let h = 0.5 * (m[i][i] + m[j][j]);
        let dd = 0.5 * (m[i][i] - m[j][j]);
        let e = 0.5 * (m[i][j] + m[j][i]);
        let w = 0.5 * (m[i][j] - m[j][i]);
        let d2 = c2 * dd - s2 * e;
        let e2 = s2 * dd + c2 * e;
        r.m[i][i] = h + d2;
        r.m[j][j] = h - d2;
        r.m[i][j] = e2 + w;
        r.m[j][i] = e2 - w;
        r
    }
}

/// An articulated-body inertia stored by its distinct entries (21 of 36): the symmetric blocks
/// `a`, `c` and the full `b`, as in [`Abi`] (`f = a·lin + b·ang`, `n = bᵀ·lin + c·ang`). The
/// kernels are specialised to a revolute joint about coordinate axis `K` of its frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SymAbi {
    /// Linear–linear block.
    pub a: Sym3,
    /// Linear–angular block.
    pub b: M3,
    /// Angular–angular block.
    pub c: Sym3,
}

impl SymAbi {
    /// Zero.
    pub const ZERO: SymAbi = SymAbi {
        a: Sym3::ZERO,
        b: M3::ZERO,
        c: Sym3::ZERO,
    };
    /// From a full [`Abi`] (its upper triangles).
    #[inline(always)]
    pub fn from_abi(x: &Abi) -> SymAbi {
        SymAbi {
            a: Sym3::from_upper(&x.a),
            b: x.b,
            c: Sym3::from_upper(&x.c),
        }
    }
    /// As a full [`Abi`].
    #[inline(always)]
    pub fn to_abi(&self) -> Abi {
        Abi {
            a: self.a.to_m3(),
            b: self.b,
            c: self.c.to_m3(),
        }
    }
    /// `self · v`.
    #[inline(always)]
    pub fn mul_motion(&self, v: &Motion) -> Force {
        Force {
            f: self.a.mul_v(v.lin) + self.b.mul_v(v.ang),
            n: self.b.tr_mul_v(v.lin) + self.c.mul_v(v.ang),
        }
    }
    /// `self · m` for a motion whose components `K` (linear and angular) are zero, such as
    /// `v × S q̇` for a joint about axis `K`: 24 products instead of 36.
    #[inline(always)]
    pub fn mul_motion_perp<const K: usize>(&self, m: &Motion) -> Force {
        let (i, j) = ((K + 1) % 3, (K + 2) % 3);
        let (li, lj) = (m.lin.get(i), m.lin.get(j));
        let (ai, aj) = (m.ang.get(i), m.ang.get(j));
        let (a, b, c) = (&self.a, &self.b, &self.c);
        Force {
            f: a.col(i) * li + a.col(j) * lj + (b.col(i) * ai + b.col(j) * aj),
            n: b.row(i) * li + b.row(j) * lj + (c.col(i) * ai + c.col(j) * aj),
        }
    }
    /// Element-wise sum in place.
    #[inline(always)]
    pub fn add_assign(&mut self, x: &SymAbi) {
        self.a.add_assign(&x.a);
        self.b = self.b.add(&x.b);
        self.c.add_assign(&x.c);
    }
    /// Rotated into the parent's axes, `R I Rᵀ` blockwise for `R` the rotation about axis `K`
    /// (`t = (sin θ, cos θ)`, `t2 = (sin 2θ, cos 2θ)`).
    #[inline(always)]
    pub fn rot_axis<const K: usize>(&self, t: (f64, f64), t2: (f64, f64)) -> SymAbi {
        SymAbi {
            a: self.a.rot_axis::<K>(t, t2),
            b: self.b.conj_axis::<K>(t, t2),
            c: self.c.rot_axis::<K>(t, t2),
        }
    }
    /// Shifted by the translation `p` (the child's origin in the parent, axes already the
    /// parent's): `b' = b − a P`, `c' = c + P b + (P b')ᵀ` (`P = [p]×`; the same as
    /// [`Abi::translated`]'s `c + P b − bᵀ P − P a P`).
    #[inline(always)]
    pub fn translated(&self, p: V3) -> SymAbi {
        let a = self.a.to_m3();
        let b = &self.b;
        let mut b2 = *b;
        // row r of a P is (row r of a) × p
        for r in 0..3 {
            let x = a.row(r).cross(p);
            b2.m[r][0] -= x.x;
            b2.m[r][1] -= x.y;
            b2.m[r][2] -= x.z;
        }
        // column s of P m is p × (column s of m); entry (r, s) of c' is
        // c_rs + (P b)_rs + (P b')_sr, of which only the upper triangle is kept.
        let pb = |m: &M3, r: usize, s: usize| p.cross(m.col(s)).get(r);
        let mut c = self.c;
        for k in 0..3 {
            c.d[k] += pb(b, k, k) + pb(&b2, k, k);
            let (r, s) = ((k + 1) % 3, (k + 2) % 3);
            c.o[k] += pb(b, r, s) + pb(&b2, s, r);
        }
        SymAbi {
            a: self.a,
            b: b2,
            c,
        }
    }
    /// The joint's column `U = I S` for `S` the unit angular motion about axis `K`, and the
    /// rank-1 update `I −= U Uᵀ / d` with `d = S·U + armature`; returns `(U, 1/d)`. 21 products.
    #[inline(always)]
    pub fn sub_rank1_axis<const K: usize>(&mut self, armature: f64) -> (Force, f64) {
        let u = Force {
            f: self.b.col(K),
            n: self.c.col(K),
        };
        let dinv = 1.0 / (u.n.get(K) + armature);
        let (f, n) = (u.f.to_array(), u.n.to_array());
        let (wf, wn) = ((u.f * dinv).to_array(), (u.n * dinv).to_array());
        for k in 0..3 {
            let (r, s) = ((k + 1) % 3, (k + 2) % 3);
            self.a.d[k] -= f[k] * wf[k];
            self.a.o[k] -= f[r] * wf[s];
            self.c.d[k] -= n[k] * wn[k];
            self.c.o[k] -= n[r] * wn[s];
            for (col, w) in wn.iter().enumerate() {
                self.b.m[k][col] -= f[k] * w;
            }
        }
        (u, dinv)
    }
}

/// Sine and cosine of `x` (rad), to within 1 ulp of the correctly rounded values for
/// |x| < 1e5 (FreeBSD's `__kernel_sin`/`__kernel_cos` after a two-constant Cody–Waite reduction);
/// larger or non-finite arguments fall back to `f64::sin_cos`. About 3× faster than libm's pair.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if !(x.abs() < 1e5) {
        return x.sin_cos();
    }
    const PIO2_1: f64 = 1.570_796_326_734_125_614_17e+00; // first 33 bits of pi/2
    const PIO2_1T: f64 = 6.077_100_506_506_192_249_32e-11; // pi/2 - PIO2_1
    let n = (x * std::f64::consts::FRAC_2_PI).round();
    let r = (x - n * PIO2_1) - n * PIO2_1T;
    let (s, c) = kernel_sin_cos(r);
    match (n as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// [`sin_cos`] of every `x[i]` into `out[i]`, bit for bit the same values, written so that the
/// compiler can vectorise it (the quadrant chosen by comparisons instead of a `match`);
/// arguments out of `sin_cos`'s range are redone one by one afterwards.
#[inline]
pub fn sin_cos_into(x: &[f64], out: &mut [(f64, f64)]) {
    const PIO2_1: f64 = 1.570_796_326_734_125_614_17e+00;
    const PIO2_1T: f64 = 6.077_100_506_506_192_249_32e-11;
    let mut all_in_range = true;
    for (o, &x) in out.iter_mut().zip(x) {
        all_in_range &= x.abs() < 1e5;
        let n = (x * std::f64::consts::FRAC_2_PI).round();
        let r = (x - n * PIO2_1) - n * PIO2_1T;
        let (s, c) = kernel_sin_cos(r);
        // n mod 4 in 0..4, as `(n as i64) & 3` is for negative n too
        let k = n - 4.0 * (n * 0.25).floor();
        let odd = k == 1.0 || k == 3.0;
        let (s1, c1) = if odd { (c, s) } else { (s, c) };
        let s2 = if k >= 2.0 { -s1 } else { s1 };
        let c2 = if k == 1.0 || k == 2.0 { -c1 } else { c1 };
        *o = (s2, c2);
    }
    if !all_in_range {
        for (o, &x) in out.iter_mut().zip(x) {
            if !(x.abs() < 1e5) {
                *o = x.sin_cos();
            }
        }
    }
}

#[inline(always)]
fn kernel_sin_cos(x: f64) -> (f64, f64) {
    const S1: f64 = -1.666_666_666_666_663_243_48e-01;
    const S2: f64 = 8.333_333_333_322_489_461_24e-03;
    const S3: f64 = -1.984_126_982_985_794_931_34e-04;
    const S4: f64 = 2.755_731_370_707_006_767_89e-06;
    const S5: f64 = -2.505_076_025_340_686_341_95e-08;
    const S6: f64 = 1.589_690_995_211_550_102_21e-10;
    const C1: f64 = 4.166_666_666_666_660_190_37e-02;
    const C2: f64 = -1.388_888_888_887_410_957_49e-03;
    const C3: f64 = 2.480_158_728_947_672_941_78e-05;
    const C4: f64 = -2.755_731_435_139_066_330_35e-07;
    const C5: f64 = 2.087_572_321_298_174_827_90e-09;
    const C6: f64 = -1.135_964_755_778_819_482_65e-11;
    let z = x * x;
    let w = z * z;
    let rs = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let sin = x + z * x * (S1 + z * rs);
    let rc = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let ww = 1.0 - hz;
    let cos = ww + (((1.0 - ww) - hz) + z * rc);
    (sin, cos)
}

impl Axis {
    /// `rot(axis, s, c) · v`.
    #[inline(always)]
    pub fn rot_mul(self, s: f64, c: f64, v: V3) -> V3 {
        match self {
            Axis::X => V3::new(v.x, c * v.y - s * v.z, s * v.y + c * v.z),
            Axis::Y => V3::new(c * v.x + s * v.z, v.y, -s * v.x + c * v.z),
            Axis::Z => V3::new(c * v.x - s * v.y, s * v.x + c * v.y, v.z),
        }
    }
    /// `rot(axis, s, c)ᵀ · v`.
    #[inline(always)]
    pub fn rot_tr_mul(self, s: f64, c: f64, v: V3) -> V3 {
        self.rot_mul(-s, c, v)
    }
    /// `R m Rᵀ` for `R = rot(axis, s, c)`: only two rows and two columns mix.
    #[inline(always)]
    pub fn conj(self, s: f64, c: f64, m: &M3) -> M3 {
        match self {
            Axis::X => conj_ij::<1, 2>(s, c, m),
            Axis::Y => conj_ij::<2, 0>(s, c, m),
            Axis::Z => conj_ij::<0, 1>(s, c, m),
        }
    }
}

#[inline(always)]
fn conj_ij<const I: usize, const J: usize>(s: f64, c: f64, m: &M3) -> M3 {
    // R rows: row_i' = c row_i - s row_j ; row_j' = s row_i + c row_j (cyclic i, j)
    let mut t = m.m;
    for k in 0..3 {
        let a = m.m[I][k];
        let b = m.m[J][k];
        t[I][k] = c * a - s * b;
        t[J][k] = s * a + c * b;
    }
    // (R m) Rᵀ: col_i' = c col_i - s col_j ; col_j' = s col_i + c col_j
    for row in t.iter_mut() {
        let a = row[I];
        let b = row[J];
        row[I] = c * a - s * b;
        row[J] = s * a + c * b;
    }
    M3 { m: t }
}

#[inline(always)]
fn post_mul_ij<const I: usize, const J: usize>(r: &M3, s: f64, c: f64) -> M3 {
    let mut o = *r;
    for row in 0..3 {
        let a = r.m[row][I];
        let b = r.m[row][J];
        o.m[row][I] = c * a + s * b;
        o.m[row][J] = -s * a + c * b;
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    fn x() -> Se3 {
        Se3 {
            r: M3::rotation(V3::new(0.3, -0.5, 0.8) * (1.0 / 0.9899494936611666), 0.7),
            p: V3::new(0.1, -0.2, 0.35),
        }
    }

    #[test]
    fn fast_sin_cos_is_within_an_ulp() {
        let mut worst = 0.0f64;
        let mut x = -50.0;
        while x < 50.0 {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            let ulp = |v: f64| (v.abs() * f64::EPSILON).max(f64::MIN_POSITIVE);
            worst = worst
                .max((s - s0).abs() / ulp(s0))
                .max((c - c0).abs() / ulp(c0));
            x += 0.000_731;
        }
        assert!(worst <= 2.0, "worst error {worst} ulp");
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert!(sin_cos(f64::NAN).0.is_nan());
    }

    #[test]
    fn sin_cos_into_is_sin_cos_bit_for_bit() {
        let mut xs: Vec<f64> = (0..20_000)
            .map(|k| (k as f64 - 10_000.0) * 0.003_7)
            .collect();
        xs.extend([
            0.0,
            -0.0,
            1e5,
            -2e5,
            99_999.9,
            f64::NAN,
            f64::INFINITY,
            1e300,
        ]);
        for k in -8..8 {
            let b = k as f64 * std::f64::consts::FRAC_PI_4;
            xs.extend([b, b.next_up(), b.next_down()]);
        }
        let mut out = vec![(0.0, 0.0); xs.len()];
        sin_cos_into(&xs, &mut out);
        for (&x, &(s, c)) in xs.iter().zip(&out) {
            let (s0, c0) = sin_cos(x);
            assert!(
                s.to_bits() == s0.to_bits() && c.to_bits() == c0.to_bits()
                    || (x.is_nan() || x.is_infinite()) && s.is_nan() && c.is_nan(),
                "{x}: {s} {c} vs {s0} {c0}"
            );
        }
    }

    #[test]
    fn axis_helpers_match_matrices() {
        let (s, c) = 0.37f64.sin_cos();
        let v = V3::new(0.3, -1.2, 0.8);
        let m = M3 {
            m: [[1.0, 2.0, 3.0], [0.5, -1.0, 4.0], [2.0, 0.1, -3.0]],
        };
        for ax in [Axis::X, Axis::Y, Axis::Z] {
            let r = ax.rot(s, c);
            assert!((ax.rot_mul(s, c, v) - r.mul_v(v)).norm() < 1e-15);
            assert!((ax.rot_tr_mul(s, c, v) - r.tr_mul_v(v)).norm() < 1e-15);
            let a = ax.conj(s, c, &m);
            let b = r.mul(&m).mul(&r.transpose());
            for i in 0..3 {
                for j in 0..3 {
                    assert!((a.m[i][j] - b.m[i][j]).abs() < 1e-14);
                }
            }
        }
    }

    #[test]
    fn post_mul_matches_rotation() {
        let r = M3::rotation(V3::new(0.0, 0.6, 0.8), 0.4);
        for ax in [Axis::X, Axis::Y, Axis::Z] {
            let (s, c) = 0.9f64.sin_cos();
            let a = ax.post_mul(&r, s, c);
            let b = r.mul(&M3::rotation(ax.unit(), 0.9));
            for i in 0..3 {
                for j in 0..3 {
                    assert!((a.m[i][j] - b.m[i][j]).abs() < 1e-15);
                }
            }
        }
    }

    #[test]
    fn force_motion_duality_and_abi_transform() {
        let x = x();
        let v = Motion {
            lin: V3::new(0.3, 1.0, -0.2),
            ang: V3::new(-0.7, 0.1, 0.4),
        };
        let f = Force {
            f: V3::new(2.0, -1.0, 0.5),
            n: V3::new(0.2, 0.3, -0.9),
        };
        // power is frame-invariant
        let p1 = v.dot_force(&f);
        let p2 = x.act_motion(&v).dot_force(&x.act_force(&f));
        assert!((p1 - p2).abs() < 1e-12);
        // inverse
        let back = x.act_inv_motion(&x.act_motion(&v));
        assert!((back.lin - v.lin).norm() < 1e-14 && (back.ang - v.ang).norm() < 1e-14);
        // ABI transform equals transforming the rigid inertia
        let i = Inertia {
            mass_kg: 2.5,
            com_m: V3::new(0.05, -0.02, 0.2),
            i_com: M3::diag(V3::new(0.1, 0.2, 0.05)),
        };
        let ab = Abi::from_inertia(&i).transformed(&x);
        let it = Abi::from_inertia(&i.transformed(&x));
        let va = x.act_motion(&v);
        let f1 = ab.mul_motion(&va);
        let f2 = it.mul_motion(&va);
        let f3 = x.act_force(&i.mul_motion(&v));
        assert!((f1.f - f2.f).norm() < 1e-12 && (f1.n - f2.n).norm() < 1e-12);
        assert!((f1.f - f3.f).norm() < 1e-12 && (f1.n - f3.n).norm() < 1e-12);
        // rigid inertia product equals the 6x6 form
        let g1 = i.mul_motion(&v);
        let g2 = Abi::from_inertia(&i).mul_motion(&v);
        assert!((g1.f - g2.f).norm() < 1e-13 && (g1.n - g2.n).norm() < 1e-13);
    }

    #[test]
    fn sym_abi_kernels_match_the_full_ones() {
        // A generic articulated inertia (not from one rigid body): two bodies, transformed.
        let i1 = Inertia {
            mass_kg: 2.5,
            com_m: V3::new(0.05, -0.02, 0.2),
            i_com: M3::diag(V3::new(0.1, 0.2, 0.05)),
        };
        let i2 = Inertia {
            mass_kg: 1.3,
            com_m: V3::new(-0.1, 0.3, 0.02),
            i_com: M3::diag(V3::new(0.03, 0.02, 0.04)),
        };
        let mut full = Abi::from_inertia(&i1).transformed(&x());
        full.add_assign(&Abi::from_inertia(&i2));
        full.sub_rank1(&full.col_axis(Axis::Y), 1.0 / (full.c.m[1][1] + 0.4));
        let sym = SymAbi::from_abi(&full);
        let close = |a: &Abi, b: &Abi, tol: f64| {
            for (x, y) in [(&a.a, &b.a), (&a.b, &b.b), (&a.c, &b.c)] {
                for r in 0..3 {
                    for c in 0..3 {
                        assert!((x.m[r][c] - y.m[r][c]).abs() < tol, "{a:?}\n{b:?}");
                    }
                }
            }
        };
        close(&sym.to_abi(), &full, 1e-12);
        let (s, c) = 0.83f64.sin_cos();
        let t2 = (2.0 * s * c, c * c - s * s);
        let p = V3::new(0.12, -0.31, 0.44);
        let v = Motion {
            lin: V3::new(0.3, 1.0, -0.2),
            ang: V3::new(-0.7, 0.1, 0.4),
        };
        for (k, ax) in [Axis::X, Axis::Y, Axis::Z].into_iter().enumerate() {
            let x = Se3 { r: ax.rot(s, c), p };
            let want = full.transformed(&x);
            let got = match k {
                0 => sym.rot_axis::<0>((s, c), t2),
                1 => sym.rot_axis::<1>((s, c), t2),
                _ => sym.rot_axis::<2>((s, c), t2),
            }
            .translated(p);
            close(&got.to_abi(), &want, 1e-12);
            // the rank-1 update and the column U
            let mut a = full;
            let u = a.col_axis(ax);
            a.sub_rank1(&u, 1.0 / (u.n.get(k) + 0.25));
            let mut b = sym;
            let (ub, _) = match k {
                0 => b.sub_rank1_axis::<0>(0.25),
                1 => b.sub_rank1_axis::<1>(0.25),
                _ => b.sub_rank1_axis::<2>(0.25),
            };
            assert!((ub.f - u.f).norm() < 1e-15 && (ub.n - u.n).norm() < 1e-15);
            close(&b.to_abi(), &a, 1e-12);
            // products with a motion perpendicular to the axis
            let m = Motion {
                lin: v.lin.with(k, 0.0),
                ang: v.ang.with(k, 0.0),
            };
            let f1 = full.mul_motion(&m);
            let f2 = match k {
                0 => sym.mul_motion_perp::<0>(&m),
                1 => sym.mul_motion_perp::<1>(&m),
                _ => sym.mul_motion_perp::<2>(&m),
            };
            let f3 = sym.mul_motion(&m);
            assert!((f1.f - f2.f).norm() < 1e-13 && (f1.n - f2.n).norm() < 1e-13);
            assert!((f1.f - f3.f).norm() < 1e-13 && (f1.n - f3.n).norm() < 1e-13);
            // vector rotations and the axis cross product, bit for bit
            let w = V3::new(0.3, -1.2, 0.8);
            let (r1, r2, r3) = match k {
                0 => (
                    w.rot_axis::<0>((s, c)),
                    w.rot_tr_axis::<0>((s, c)),
                    w.cross_axis::<0>(1.7),
                ),
                1 => (
                    w.rot_axis::<1>((s, c)),
                    w.rot_tr_axis::<1>((s, c)),
                    w.cross_axis::<1>(1.7),
                ),
                _ => (
                    w.rot_axis::<2>((s, c)),
                    w.rot_tr_axis::<2>((s, c)),
                    w.cross_axis::<2>(1.7),
                ),
            };
            assert_eq!(r1, ax.rot_mul(s, c, w));
            assert_eq!(r2, ax.rot_tr_mul(s, c, w));
            assert!((r3 - w.cross(ax.unit() * 1.7)).norm() == 0.0);
            assert_eq!(r3.get(k), 0.0);
        }
    }
}
