//! Rigid-body algorithms over a [`Model`] and a reusable [`Data`] workspace (Featherstone, RBDA
//! 2008; Pinocchio's conventions): forward kinematics, RNEA, ABA with held joints, CRBA, centre of
//! mass, the ZMP from the ground reaction, and the support polygon.
//!
//! The base is the ground (fixed, world frame). Gravity enters as a base acceleration `−g`, so the
//! wrench that RNEA finds at the root is the ground reaction. Motions and forces of link `i` are
//! in link `i`'s frame; the root wrench is in the world frame about the world origin (on the
//! ground). No function here allocates.

use crate::model::{Model, Shape};
use crate::spatial::{Abi, Force, M3, Motion, Se3, V3, sin_cos};

/// A set of joints by index (0-based), as a bit mask; the humanoid has 54 < 64 joints.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct JointSet(pub u64);

impl JointSet {
    /// The empty set.
    pub const EMPTY: JointSet = JointSet(0);
    /// Joints with indices `0..n`.
    pub fn first(n: usize) -> JointSet {
        JointSet(if n >= 64 { u64::MAX } else { (1u64 << n) - 1 })
    }
    /// Membership.
    #[inline(always)]
    pub fn contains(self, i: usize) -> bool {
        (self.0 >> i) & 1 == 1
    }
    /// Number of members.
    pub fn len(self) -> usize {
        self.0.count_ones() as usize
    }
    /// True when empty.
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }
}

/// Maximum number of vertices of a support polygon.
pub const MAX_POLY: usize = 16;

/// A convex polygon on the ground (counter-clockwise), stored inline.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Polygon {
    /// Vertices (x, y), m; only the first `len` are used.
    pub pts: [[f64; 2]; MAX_POLY],
    /// Number of vertices.
    pub len: usize,
}

impl Default for Polygon {
    fn default() -> Self {
        Polygon {
            pts: [[0.0; 2]; MAX_POLY],
            len: 0,
        }
    }
}

impl Polygon {
    /// The vertices in use.
    pub fn points(&self) -> &[[f64; 2]] {
        &self.pts[..self.len]
    }
    /// Signed distance from `p` to the polygon's boundary: positive inside (the margin), negative
    /// outside, m. An empty polygon gives −∞.
    pub fn signed_distance(&self, p: [f64; 2]) -> f64 {
        if self.len < 3 {
            return f64::NEG_INFINITY;
        }
        let n = self.len;
        let inside = (0..n).all(|k| {
            let (a, b) = (self.pts[k], self.pts[(k + 1) % n]);
            (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) >= 0.0
        });
        let d = self
            .nearest_boundary_point(p)
            .map_or(f64::INFINITY, |e| e.2);
        if inside { d } else { -d }
    }

    /// The point of the boundary nearest to `p`: (that point, the index k of its edge from
    /// vertex k to k + 1, the distance, m). `None` for an empty polygon.
    pub fn nearest_boundary_point(&self, p: [f64; 2]) -> Option<([f64; 2], usize, f64)> {
        let n = self.len;
        let mut best: Option<([f64; 2], usize, f64)> = None;
        for k in 0..n {
            let a = self.pts[k];
            let b = self.pts[(k + 1) % n];
            let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
            let (wx, wy) = (p[0] - a[0], p[1] - a[1]);
            let len2 = ex * ex + ey * ey;
            let t = if len2 > 0.0 {
                ((wx * ex + wy * ey) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let (dx, dy) = (wx - t * ex, wy - t * ey);
            let d = (dx * dx + dy * dy).sqrt();
            if best.is_none_or(|b| d < b.2) {
                best = Some(([a[0] + t * ex, a[1] + t * ey], k, d));
            }
        }
        best
    }
    /// Convex hull (Andrew's monotone chain) of `pts`, counter-clockwise; at most `MAX_POLY` kept.
    pub fn convex_hull(pts: &mut [[f64; 2]]) -> Polygon {
        pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
        let mut hull = Polygon::default();
        let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
            (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
        };
        let mut h: [[f64; 2]; 2 * MAX_POLY + 2] = [[0.0; 2]; 2 * MAX_POLY + 2];
        let mut k = 0usize;
        let n = pts.len().min(MAX_POLY);
        for &p in pts.iter().take(n) {
            while k >= 2 && cross(h[k - 2], h[k - 1], p) <= 1e-15 {
                k -= 1;
            }
            h[k] = p;
            k += 1;
        }
        let lower = k + 1;
        for &p in pts.iter().take(n).rev().skip(1) {
            while k >= lower && cross(h[k - 2], h[k - 1], p) <= 1e-15 {
                k -= 1;
            }
            h[k] = p;
            k += 1;
        }
        let len = k.saturating_sub(1).min(MAX_POLY);
        hull.pts[..len].copy_from_slice(&h[..len]);
        hull.len = len;
        hull
    }
}

/// The reusable workspace of the algorithms: one per thread of work, allocated once.
#[derive(Clone, Debug)]
pub struct Data {
    /// Pose of link i in its parent's frame (filled by [`forward_kinematics_va`] only; the other
    /// algorithms work from the joint angles' sines and cosines).
    pub li_m_i: Vec<Se3>,
    /// Pose of link i in the world.
    pub o_m_i: Vec<Se3>,
    /// Spatial velocity of link i (link frame).
    pub v: Vec<Motion>,
    /// Spatial acceleration of link i (link frame), gravity included as base acceleration −g.
    pub a: Vec<Motion>,
    /// Net spatial force on link i, then the force transmitted by joint i (link frame).
    pub f: Vec<Force>,
    /// Joint torques from [`rnea`], N·m.
    pub tau: Vec<f64>,
    /// Joint accelerations from [`aba`], rad/s².
    pub qdd: Vec<f64>,
    /// Ground reaction wrench on the tree: world frame, about the world origin.
    pub root_wrench: Force,
    /// Joint-space inertia matrix from [`crba`], row-major n×n, armature included.
    pub mass_matrix: Vec<f64>,
    /// Centre of mass, m (world) from [`center_of_mass`].
    pub com: V3,
    /// Velocity of the centre of mass, m/s (world), from [`center_of_mass_velocity`].
    pub com_vel: V3,
    ia: Vec<Abi>,
    pa: Vec<Force>,
    c: Vec<Motion>,
    uf: Vec<Force>,
    dinv: Vec<f64>,
    uu: Vec<f64>,
    crb: Vec<(f64, V3, M3)>,
    sw: Vec<Motion>,
    abi0: Vec<Abi>,
    sc: Vec<(f64, f64)>,
    chol: Vec<f64>,
}

impl Data {
    /// Allocates a workspace for `model`.
    pub fn new(model: &Model) -> Data {
        let n = model.nv();
        Data {
            li_m_i: vec![Se3::IDENTITY; n],
            o_m_i: vec![Se3::IDENTITY; n],
            v: vec![Motion::ZERO; n],
            a: vec![Motion::ZERO; n],
            f: vec![Force::ZERO; n],
            tau: vec![0.0; n],
            qdd: vec![0.0; n],
            root_wrench: Force::ZERO,
            mass_matrix: vec![0.0; n * n],
            com: V3::ZERO,
            com_vel: V3::ZERO,
            ia: vec![Abi::default(); n],
            pa: vec![Force::ZERO; n],
            c: vec![Motion::ZERO; n],
            uf: vec![Force::ZERO; n],
            dinv: vec![0.0; n],
            uu: vec![0.0; n],
            crb: vec![(0.0, V3::ZERO, M3::ZERO); n],
            sw: vec![Motion::ZERO; n],
            abi0: model
                .links
                .iter()
                .map(|l| Abi::from_inertia(&l.inertia))
                .collect(),
            sc: vec![(0.0, 1.0); n],
            chol: vec![0.0; n * n],
        }
    }
}

#[inline(always)]
fn joint_transform(model: &Model, i: usize, sc: (f64, f64)) -> Se3 {
    let (s, c) = sc;
    if model.placement_rot_identity[i] {
        Se3 {
            r: model.axes[i].rot(s, c),
            p: model.offsets[i],
        }
    } else {
        Se3 {
            r: model.axes[i].post_mul(&model.joints[i].placement.r, s, c),
            p: model.offsets[i],
        }
    }
}

/// World pose of link i from its parent's world pose: `o_m_p ∘ li_m_i`, cheap for coordinate axes.
#[inline(always)]
fn compose_joint(model: &Model, i: usize, sc: (f64, f64), parent: &Se3) -> Se3 {
    if model.placement_rot_identity[i] {
        let r = model.axes[i].post_mul(&parent.r, sc.0, sc.1);
        let p = if model.placement_zero[i] {
            parent.p
        } else {
            parent.r.mul_v(model.offsets[i]) + parent.p
        };
        Se3 { r, p }
    } else {
        parent.compose(&joint_transform(model, i, sc))
    }
}

/// Motion from the parent's frame into link i's frame (`li_m_i⁻¹`), exploiting coordinate axes,
/// identity placement rotations and zero-length placements.
#[inline(always)]
fn x_inv_motion(model: &Model, i: usize, sc: (f64, f64), m: &Motion) -> Motion {
    let lin = if model.placement_zero[i] {
        m.lin
    } else {
        m.lin - model.offsets[i].cross(m.ang)
    };
    if model.placement_rot_identity[i] {
        Motion {
            lin: model.axes[i].rot_tr_mul(sc.0, sc.1, lin),
            ang: model.axes[i].rot_tr_mul(sc.0, sc.1, m.ang),
        }
    } else {
        let r = model.axes[i].post_mul(&model.joints[i].placement.r, sc.0, sc.1);
        Motion {
            lin: r.tr_mul_v(lin),
            ang: r.tr_mul_v(m.ang),
        }
    }
}

/// Force from link i's frame into the parent's frame (`li_m_i`).
#[inline(always)]
fn x_force(model: &Model, i: usize, sc: (f64, f64), f: &Force) -> Force {
    let (ff, nn) = if model.placement_rot_identity[i] {
        (
            model.axes[i].rot_mul(sc.0, sc.1, f.f),
            model.axes[i].rot_mul(sc.0, sc.1, f.n),
        )
    } else {
        let r = model.axes[i].post_mul(&model.joints[i].placement.r, sc.0, sc.1);
        (r.mul_v(f.f), r.mul_v(f.n))
    };
    if model.placement_zero[i] {
        Force { f: ff, n: nn }
    } else {
        Force {
            f: ff,
            n: nn + model.offsets[i].cross(ff),
        }
    }
}

/// Articulated inertia from link i's frame into the parent's frame.
#[inline(always)]
fn x_abi(model: &Model, i: usize, sc: (f64, f64), ia: &Abi) -> Abi {
    if model.placement_rot_identity[i] {
        let (s, c) = sc;
        let a = model.axes[i].conj(s, c, &ia.a);
        let b = model.axes[i].conj(s, c, &ia.b);
        let cc = model.axes[i].conj(s, c, &ia.c);
        Abi::translated(a, b, cc, model.offsets[i])
    } else {
        ia.transformed(&joint_transform(model, i, sc))
    }
}

#[inline(always)]
fn base_acc(model: &Model) -> Motion {
    Motion {
        lin: -model.gravity,
        ang: V3::ZERO,
    }
}

/// Link poses in the world (`o_m_i`) at configuration `q` (rad).
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64]) {
    for i in 0..model.nv() {
        let sc = sin_cos(q[i]);
        data.sc[i] = sc;
        data.o_m_i[i] = match model.parents[i] {
            Some(p) => compose_joint(model, i, sc, &data.o_m_i[p]),
            None => joint_transform(model, i, sc),
        };
    }
}

/// Link poses, spatial velocities and accelerations (gravity excluded: `a` is the true
/// acceleration) at `(q, v, a)`.
pub fn forward_kinematics_va(model: &Model, data: &mut Data, q: &[f64], qd: &[f64], qdd: &[f64]) {
    for i in 0..model.nv() {
        let sc = sin_cos(q[i]);
        data.li_m_i[i] = joint_transform(model, i, sc);
        forward_link(model, data, i, sc, qd[i], qdd[i], &Motion::ZERO);
    }
}

/// One link of the forward recursion: link i's world pose, spatial velocity and acceleration
/// from its parent's (already in `data`) into `data`; `a0` is the base's acceleration (zero, or
/// −g to fold gravity in).
#[inline(always)]
fn forward_link(
    model: &Model,
    data: &mut Data,
    i: usize,
    sc: (f64, f64),
    qd: f64,
    qdd: f64,
    a0: &Motion,
) {
    let k = model.axes[i].index();
    let (op, vp, ap) = match model.parents[i] {
        Some(p) => (
            compose_joint(model, i, sc, &data.o_m_i[p]),
            x_inv_motion(model, i, sc, &data.v[p]),
            x_inv_motion(model, i, sc, &data.a[p]),
        ),
        None => (
            joint_transform(model, i, sc),
            Motion::ZERO,
            x_inv_motion(model, i, sc, a0),
        ),
    };
    data.o_m_i[i] = op;
    let mut v = vp;
    set_ang(&mut v, k, qd);
    let mut a = ap + v.cross_axis(model.axes[i], qd);
    set_ang(&mut a, k, qdd);
    data.v[i] = v;
    data.a[i] = a;
}

#[inline(always)]
fn set_ang(m: &mut Motion, k: usize, x: f64) {
    match k {
        0 => m.ang.x += x,
        1 => m.ang.y += x,
        _ => m.ang.z += x,
    }
}

#[inline(always)]
fn n_axis(f: &Force, k: usize) -> f64 {
    f.n.get(k)
}

/// Recursive Newton–Euler: the joint torques `τ = M(q)a + armature·a + h(q, v)` (into
/// `data.tau`, N·m) and the ground reaction wrench (`data.root_wrench`, world frame about the
/// world origin). Back-EMF damping is not included (the simulation adds it).
pub fn rnea<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> &'a [f64] {
    let n = model.nv();
    let a0 = base_acc(model);
    for i in 0..n {
        let sc = sin_cos(q[i]);
        data.sc[i] = sc;
        let k = model.axes[i].index();
        let (vp, ap) = match model.parents[i] {
            Some(p) => (
                x_inv_motion(model, i, sc, &data.v[p]),
                x_inv_motion(model, i, sc, &data.a[p]),
            ),
            None => (Motion::ZERO, x_inv_motion(model, i, sc, &a0)),
        };
        let mut v = vp;
        set_ang(&mut v, k, qd[i]);
        let mut a = ap + v.cross_axis(model.axes[i], qd[i]);
        set_ang(&mut a, k, qdd[i]);
        data.v[i] = v;
        data.a[i] = a;
        data.f[i] = if model.massless[i] {
            Force::ZERO
        } else {
            let inertia = &model.links[i].inertia;
            inertia.mul_motion(&a) + v.cross_force(&inertia.mul_motion(&v))
        };
    }
    let mut root = Force::ZERO;
    for i in (0..n).rev() {
        let f = data.f[i];
        data.tau[i] = n_axis(&f, model.axes[i].index()) + model.armature_kgm2[i] * qdd[i];
        let fp = x_force(model, i, data.sc[i], &f);
        match model.parents[i] {
            Some(p) => data.f[p] += fp,
            None => root += fp,
        }
    }
    data.root_wrench = root;
    &data.tau
}

/// Articulated-body algorithm: joint accelerations (into `data.qdd`, rad/s²) for torques `tau`
/// (N·m), with armature. Joints in `held` are held: their acceleration is zero and their reaction
/// is whatever it takes (exact hybrid dynamics, not a stiff spring); their velocity must be zero.
pub fn aba<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    held: JointSet,
) -> &'a [f64] {
    let n = model.nv();
    // Held joints whose ancestors are all held: nothing above them needs their articulated inertia.
    let mut held_root = JointSet::EMPTY;
    for i in 0..n {
        let sc = sin_cos(q[i]);
        data.sc[i] = sc;
        if held.contains(i) && model.parents[i].is_none_or(|p| held_root.contains(p)) {
            // Held with every ancestor held: at rest relative to the ground (held joints have
            // zero velocity), and nothing above needs its articulated inertia.
            held_root.0 |= 1 << i;
            data.v[i] = Motion::ZERO;
            data.c[i] = Motion::ZERO;
            continue;
        }
        let vp = match model.parents[i] {
            Some(p) => x_inv_motion(model, i, sc, &data.v[p]),
            None => Motion::ZERO,
        };
        let mut v = vp;
        set_ang(&mut v, model.axes[i].index(), qd[i]);
        data.v[i] = v;
        data.c[i] = v.cross_axis(model.axes[i], qd[i]);
        data.ia[i] = data.abi0[i];
        data.pa[i] = if model.massless[i] {
            Force::ZERO
        } else {
            let inertia = &model.links[i].inertia;
            v.cross_force(&inertia.mul_motion(&v))
        };
    }
    for i in (0..n).rev() {
        if held_root.contains(i) {
            continue;
        }
        let k = model.axes[i].index();
        let parent_needs = model.parents[i].is_some_and(|p| !held_root.contains(p));
        if held.contains(i) {
            if parent_needs {
                let ia = data.ia[i];
                let pa = data.pa[i] + ia.mul_motion(&data.c[i]);
                let p = model.parents[i].unwrap_or(0);
                let sc = data.sc[i];
                let t = x_abi(model, i, sc, &ia);
                data.ia[p].add_assign(&t);
                data.pa[p] += x_force(model, i, sc, &pa);
            }
            continue;
        }
        let ia = data.ia[i];
        let u = ia.col_axis(model.axes[i]);
        let d = n_axis(&u, k) + model.armature_kgm2[i];
        let dinv = 1.0 / d;
        let uu = tau[i] - n_axis(&data.pa[i], k);
        data.uf[i] = u;
        data.dinv[i] = dinv;
        data.uu[i] = uu;
        if parent_needs {
            let mut ia2 = ia;
            ia2.sub_rank1(&u, dinv);
            let pa = data.pa[i] + ia2.mul_motion(&data.c[i]) + u * (uu * dinv);
            let p = model.parents[i].unwrap_or(0);
            let sc = data.sc[i];
            let t = x_abi(model, i, sc, &ia2);
            data.ia[p].add_assign(&t);
            data.pa[p] += x_force(model, i, sc, &pa);
        }
    }
    let a0 = base_acc(model);
    for i in 0..n {
        let sc = data.sc[i];
        let ap = match model.parents[i] {
            Some(p) => x_inv_motion(model, i, sc, &data.a[p]),
            None => x_inv_motion(model, i, sc, &a0),
        };
        let mut a = ap + data.c[i];
        if held.contains(i) {
            data.qdd[i] = 0.0;
        } else {
            let u = &data.uf[i];
            let qdd = (data.uu[i] - (u.f.dot(a.lin) + u.n.dot(a.ang))) * data.dinv[i];
            data.qdd[i] = qdd;
            set_ang(&mut a, model.axes[i].index(), qdd);
        }
        data.a[i] = a;
    }
    &data.qdd
}

/// Composite-rigid-body algorithm: the joint-space inertia matrix M(q) + diag(armature) into
/// `data.mass_matrix` (row-major, symmetric, both triangles filled). Computed in the world frame.
pub fn crba<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> &'a [f64] {
    let n = model.nv();
    forward_kinematics(model, data, q);
    // Structural zeros (pairs that are not ancestor and descendant) are never written: they are
    // zero since `Data::new`, and nothing else writes `mass_matrix`.
    for i in 0..n {
        let o = &data.o_m_i[i];
        let w = o.r.col(model.axes[i].index());
        let lin = o.p.cross(w);
        data.sw[i] = Motion { lin, ang: w };
        data.crb[i] = if model.massless[i] {
            (0.0, V3::ZERO, M3::ZERO)
        } else {
            let inr = &model.links[i].inertia;
            let m = inr.mass_kg;
            let c = o.point(inr.com_m);
            (m, c * m, inertia_about_origin(&o.r, &inr.i_com, c, m))
        };
    }
    // One reverse pass: when i is reached, its composite inertia is complete (children come
    // after parents); form F_i = I_i^c S_i, fill row/column i, then hand I_i^c to the parent.
    for i in (0..n).rev() {
        let (m, h, io) = data.crb[i];
        let s = data.sw[i];
        let f = Force {
            f: s.lin * m - h.cross(s.ang),
            n: io.mul_v(s.ang) + h.cross(s.lin),
        };
        data.mass_matrix[i * n + i] = s.dot_force(&f) + model.armature_kgm2[i];
        // S_j · F_i over the ancestors j, from a flat precomputed list (no pointer chase).
        let row = i * n;
        for &jj in model.ancestors(i) {
            let jj = jj as usize;
            let x = data.sw[jj].dot_force(&f);
            data.mass_matrix[row + jj] = x;
            data.mass_matrix[jj * n + i] = x;
        }
        if let Some(p) = model.parents[i] {
            let e = &mut data.crb[p];
            e.0 += m;
            e.1 += h;
            e.2 = e.2.add(&io);
        }
    }
    &data.mass_matrix
}

/// `R I Rᵀ − m [c]×²`: a body's rotational inertia about the world origin, from its inertia
/// about its CoM in body axes (`i_com`), its orientation `r` and its world CoM `c`. Uses
/// `[c]×² = c cᵀ − |c|² 1` and, for a diagonal `i_com`, `R diag(d) Rᵀ = Σ d_k r_k r_kᵀ`.
#[inline(always)]
fn inertia_about_origin(r: &M3, i_com: &M3, c: V3, m: f64) -> M3 {
    let im = &i_com.m;
    let mut out = if im[0][1] == 0.0
        && im[0][2] == 0.0
        && im[1][2] == 0.0
        && im[1][0] == 0.0
        && im[2][0] == 0.0
        && im[2][1] == 0.0
    {
        let d = [im[0][0], im[1][1], im[2][2]];
        let mut o = [[0.0; 3]; 3];
        for (k, dk) in d.iter().enumerate() {
            let col = r.col(k).to_array();
            for a in 0..3 {
                let x = dk * col[a];
                for b in a..3 {
                    o[a][b] += x * col[b];
                }
            }
        }
        for a in 0..3 {
            for b in 0..a {
                o[a][b] = o[b][a];
            }
        }
        M3 { m: o }
    } else {
        r.mul(i_com).mul(&r.transpose())
    };
    // − m (c cᵀ − |c|² 1) = m |c|² 1 − m c cᵀ
    let ca = c.to_array();
    let c2 = c.dot(c);
    for a in 0..3 {
        for b in 0..3 {
            out.m[a][b] -= m * ca[a] * ca[b];
        }
        out.m[a][a] += m * c2;
    }
    out
}

/// Centre of mass at `q` (world, m), into `data.com`; also updates the link poses.
pub fn center_of_mass(model: &Model, data: &mut Data, q: &[f64]) -> V3 {
    forward_kinematics(model, data, q);
    let mut s = V3::ZERO;
    for i in 0..model.nv() {
        if !model.massless[i] {
            let inr = &model.links[i].inertia;
            s += data.o_m_i[i].point(inr.com_m) * inr.mass_kg;
        }
    }
    data.com = s * (1.0 / model.total_mass_kg);
    data.com
}

/// Centre of mass and its velocity (world, m and m/s), into `data.com` and `data.com_vel`.
pub fn center_of_mass_velocity(model: &Model, data: &mut Data, q: &[f64], qd: &[f64]) -> (V3, V3) {
    let n = model.nv();
    let mut s = V3::ZERO;
    let mut sv = V3::ZERO;
    for i in 0..n {
        let sc = sin_cos(q[i]);
        let (op, vp) = match model.parents[i] {
            Some(p) => (
                compose_joint(model, i, sc, &data.o_m_i[p]),
                x_inv_motion(model, i, sc, &data.v[p]),
            ),
            None => (joint_transform(model, i, sc), Motion::ZERO),
        };
        data.o_m_i[i] = op;
        let mut v = vp;
        set_ang(&mut v, model.axes[i].index(), qd[i]);
        data.v[i] = v;
        if !model.massless[i] {
            let inr = &model.links[i].inertia;
            s += op.point(inr.com_m) * inr.mass_kg;
            // velocity of the CoM point: R (v_lin + w × c)
            sv += op.r.mul_v(v.lin + v.ang.cross(inr.com_m)) * inr.mass_kg;
        }
    }
    let im = 1.0 / model.total_mass_kg;
    data.com = s * im;
    data.com_vel = sv * im;
    (data.com, data.com_vel)
}

/// The ZMP on the ground from a ground reaction wrench (world frame, about the world origin):
/// `p_x = −n_y/f_z`, `p_y = n_x/f_z` (all inertial terms included). `None` when `f_z ≤ 0`.
#[inline]
pub fn zmp_from_wrench(w: &Force) -> Option<[f64; 2]> {
    if w.f.z > 1e-9 {
        Some([-w.n.y / w.f.z, w.n.x / w.f.z])
    } else {
        None
    }
}

/// The ZMP at `(q, v, a)`: the ground reaction from the momentum rate of every link (the same
/// wrench as [`rnea`]'s root, without the backward pass); into `data.root_wrench`.
pub fn zmp(model: &Model, data: &mut Data, q: &[f64], qd: &[f64], qdd: &[f64]) -> Option<[f64; 2]> {
    let root = root_wrench_range(model, data, q, qd, qdd, 0..model.nv());
    data.root_wrench = root;
    zmp_from_wrench(&root)
}

/// The part of the ground reaction (world, about the origin) due to the links in `range`, by a
/// forward pass over them (poses, velocities, accelerations into `data`). The parents of the
/// first links must either be in the range or have valid `o_m_i`, `v`, `a` in `data`; used by
/// the semi-inverse solver, which computes the prescribed lower body once per time.
pub fn root_wrench_range(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    range: std::ops::Range<usize>,
) -> Force {
    let a0 = base_acc(model);
    let mut root = Force::ZERO;
    for i in range {
        forward_link(model, data, i, sin_cos(q[i]), qd[i], qdd[i], &a0);
        if !model.massless[i] {
            let inertia = &model.links[i].inertia;
            let (v, a) = (&data.v[i], &data.a[i]);
            let f = inertia.mul_motion(a) + v.cross_force(&inertia.mul_motion(v));
            root += data.o_m_i[i].act_force(&f);
        }
    }
    root
}

/// The support polygon: convex hull of the soles of `links` (world, projected on the ground),
/// from the poses in `data.o_m_i`.
pub fn support_polygon(model: &Model, data: &Data, links: &[usize]) -> Polygon {
    let mut pts = [[0.0; 2]; MAX_POLY];
    let mut k = 0;
    for &l in links {
        for p in &model.links[l].sole_m {
            if k < MAX_POLY {
                let w = data.o_m_i[l].point(*p);
                pts[k] = [w.x, w.y];
                k += 1;
            }
        }
    }
    Polygon::convex_hull(&mut pts[..k])
}

/// Total mechanical energy (kinetic incl. armature + gravitational potential), J, at `(q, v)`.
pub fn energy(model: &Model, data: &mut Data, q: &[f64], qd: &[f64]) -> f64 {
    center_of_mass_velocity(model, data, q, qd);
    let mut e = 0.0;
    for i in 0..model.nv() {
        if !model.massless[i] {
            e += model.links[i].inertia.kinetic_energy(&data.v[i]);
        }
        e += 0.5 * model.armature_kgm2[i] * qd[i] * qd[i];
    }
    e - model.total_mass_kg * model.gravity.dot(data.com)
}

/// Forward dynamics by CRBA and a dense Cholesky factorisation (`M a = τ − h`): the same answer as
/// [`aba`] with no held joints, by another route (a cross-check; ABA is faster). Into `data.qdd`.
pub fn forward_dynamics_crba<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> &'a [f64] {
    let n = model.nv();
    for i in 0..n {
        data.qdd[i] = 0.0;
    }
    let zero_acc = std::mem::take(&mut data.qdd);
    rnea(model, data, q, qd, &zero_acc);
    data.qdd = zero_acc;
    for i in 0..n {
        data.qdd[i] = tau[i] - data.tau[i];
    }
    crba(model, data, q);
    data.chol.copy_from_slice(&data.mass_matrix);
    let m = &mut data.chol;
    // In-place Cholesky M = L Lᵀ (lower triangle).
    for j in 0..n {
        let mut s = m[j * n + j];
        for k in 0..j {
            s -= m[j * n + k] * m[j * n + k];
        }
        let l = s.max(f64::MIN_POSITIVE).sqrt();
        m[j * n + j] = l;
        for i in j + 1..n {
            let mut s = m[i * n + j];
            for k in 0..j {
                s -= m[i * n + k] * m[j * n + k];
            }
            m[i * n + j] = s / l;
        }
    }
    let b = &mut data.qdd;
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= m[i * n + k] * b[k];
        }
        b[i] = s / m[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= m[k * n + i] * b[k];
        }
        b[i] = s / m[i * n + i];
    }
    &data.qdd
}

/// The ground reaction wrench (world, about the origin), the ZMP and the centre of mass right
/// after [`aba`] at `q`: from the link velocities and accelerations that ABA left in `data`
/// (cheaper than calling [`zmp`] again). Fills `data.o_m_i`, `data.root_wrench`, `data.com`.
pub fn zmp_after_aba(model: &Model, data: &mut Data, q: &[f64]) -> Option<[f64; 2]> {
    forward_kinematics(model, data, q);
    let mut root = Force::ZERO;
    let mut s = V3::ZERO;
    for i in 0..model.nv() {
        if !model.massless[i] {
            let inertia = &model.links[i].inertia;
            let (v, a) = (&data.v[i], &data.a[i]);
            let f = inertia.mul_motion(a) + v.cross_force(&inertia.mul_motion(v));
            let o = &data.o_m_i[i];
            root += o.act_force(&f);
            s += o.point(inertia.com_m) * inertia.mass_kg;
        }
    }
    data.root_wrench = root;
    data.com = s * (1.0 / model.total_mass_kg);
    zmp_from_wrench(&root)
}

/// Height of the lowest sole point of `links` (world z, m) from the link poses already in
/// `data` (after [`forward_kinematics`] or anything that runs it); +∞ when they have no sole.
pub fn lowest_sole_z_m(model: &Model, data: &Data, links: &[usize]) -> f64 {
    links
        .iter()
        .flat_map(|&l| {
            let o = data.o_m_i[l];
            model.links[l].sole_m.iter().map(move |p| o.point(*p).z)
        })
        .fold(f64::INFINITY, f64::min)
}

/// The centre of mass's velocity (world, m/s) from the link poses and velocities already in
/// `data` (after [`aba`] and [`zmp_after_aba`], or [`center_of_mass_velocity`]); into
/// `data.com_vel`.
pub fn com_velocity_from_data(model: &Model, data: &mut Data) -> V3 {
    let mut sv = V3::ZERO;
    for i in 0..model.nv() {
        if !model.massless[i] {
            let inr = &model.links[i].inertia;
            let v = &data.v[i];
            sv += data.o_m_i[i].r.mul_v(v.lin + v.ang.cross(inr.com_m)) * inr.mass_kg;
        }
    }
    data.com_vel = sv * (1.0 / model.total_mass_kg);
    data.com_vel
}

/// Standing height at q = 0: the highest point of any link's shape, m.
pub fn standing_height_m(model: &Model) -> f64 {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, &vec![0.0; model.nv()]);
    let mut top = 0.0f64;
    for (i, l) in model.links.iter().enumerate() {
        let x = &data.o_m_i[i];
        match l.shape {
            Some(Shape::Capsule { a_m, b_m, radius_m }) => {
                top = top
                    .max(x.point(a_m).z + radius_m)
                    .max(x.point(b_m).z + radius_m)
            }
            Some(Shape::Box { center_m, half_m }) => top = top.max(x.point(center_m).z + half_m.z),
            None => {}
        }
    }
    top
}
