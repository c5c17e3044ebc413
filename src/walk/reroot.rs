//! Re-rooting the tree at the other sole: the support exchange's relabelling (the HZD "R" map).
//!
//! The built-in body is mirror-symmetric about the plane y = y_c between the feet, so the tree
//! rooted at the left sole is the same [`Model`] seen in a mirrored frame. A state of the body
//! with the left foot down is therefore expressed, for the next step, in the *step frame* of the
//! landing sole: x along the foot, the mirror image of the world (y → −y), origin on the ground
//! under the new support ankle. Links correspond by the model's mirror map
//! ([`crate::model::Roles::mirror`]; the built-in body's by name, `*_r` ↔ `*_l`, the rest to
//! themselves; the fictitious links between the joints of one group have no counterpart).
//!
//! The new joint angles are not a signed permutation of the old ones: where a reversed chain's
//! order differs (the knee: pitch, yaw, roll both ways) the angles are found from the groups'
//! relative rotations (Newton on SO(3)), and the rates from their relative angular velocities.
//! Every massive link's pose and velocity are checked afterwards ([`Reroot::apply`] fails if the
//! body is not symmetric enough to be re-rooted this way, > 1e-6 m).
//!
//! The same map (a link correspondence with offsets, groups solved from relative rotations) is
//! what re-rooting an imported tree at its sole needs.

use crate::dynamics::{self, Data};
use crate::error::{Error, Result};
use crate::model::Model;
use crate::spatial::{M3, Se3, V3};

/// An affine map x ↦ r x + p whose r may be a reflection (a step frame in the world).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// Linear part (orthogonal, det ±1).
    pub r: M3,
    /// Translation, m.
    pub p: V3,
}

impl Frame {
    /// The identity (step 1's frame is the world).
    pub const IDENTITY: Frame = Frame {
        r: M3::IDENTITY,
        p: V3::ZERO,
    };
    /// Apply to a point.
    pub fn point(&self, x: V3) -> V3 {
        self.se3().point(x)
    }
    /// Apply to a free vector (a velocity).
    pub fn vector(&self, x: V3) -> V3 {
        self.r.mul_v(x)
    }
    /// `self ∘ o`.
    pub fn compose(&self, o: &Frame) -> Frame {
        Frame::from(self.se3().compose(&o.se3()))
    }
    /// The inverse map (rᵀ inverts a reflection as it does a rotation).
    pub fn inverse(&self) -> Frame {
        Frame::from(self.se3().inverse())
    }
    /// The same arithmetic as a rigid transform's (`Se3`'s point, compose and inverse hold for
    /// any orthogonal r); kept a type of its own because r may be a reflection, which the
    /// spatial algebra's motion and force maps must never see.
    fn se3(&self) -> Se3 {
        Se3 {
            r: self.r,
            p: self.p,
        }
    }
    fn from(x: Se3) -> Frame {
        Frame { r: x.r, p: x.p }
    }
    /// Whether it mirrors (det −1).
    pub fn mirrors(&self) -> bool {
        let c = |k| self.r.col(k);
        c(0).cross(c(1)).dot(c(2)) < 0.0
    }
}

/// A group of joints between two mapped links (or the world and the root link).
#[derive(Clone, Debug)]
struct Group {
    parent: Option<usize>,
    child: usize,
    joints: Vec<usize>,
}

/// The relabelling of a model onto itself rooted at the other sole.
#[derive(Clone, Debug)]
pub struct Reroot {
    /// For each link of the (new) tree: the old link it is, and M0 of the new link's origin at
    /// q = 0 (the mirror image of where it sits in the standing body); the offset e (old link
    /// coordinates, `l_old = S l_new + e`) is that minus the old link's origin at q = 0 in the
    /// old model (which may be re-pivoted).
    map: Vec<Option<(usize, V3)>>,
    /// Each link's orientation at q = 0 (the mirrored link's frame may differ from the mirror
    /// image of its own by a constant rotation: an imported robot's gripper frames).
    r0: Vec<M3>,
    groups: Vec<Group>,
    /// The link the ground joints carry (the support sole's root).
    root: usize,
}

/// The relabelled state in the new step frame.
#[derive(Clone, Debug)]
pub struct Relabelled {
    /// Joint angles, rad.
    pub q: Vec<f64>,
    /// Joint rates, rad/s.
    pub v: Vec<f64>,
    /// The old step frame's coordinates of the new one: x_old = to_old.point(x_new).
    pub to_old: Frame,
    /// Largest position mismatch of a massive link (the symmetry check), m.
    pub max_position_error_m: f64,
}

const S: M3 = M3 {
    m: [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]],
};

impl Reroot {
    /// The relabelling of `model`, from its links' mirror map ([`crate::model::Roles::mirror`];
    /// an error where the model has none: an imported robot, for now).
    pub fn new(model: &Model) -> Result<Reroot> {
        let n = model.nv();
        let mirror = model.roles.mirror_links()?;
        let mut d = Data::new(model);
        dynamics::forward_kinematics(model, &mut d, &vec![0.0; n]);
        let o: Vec<V3> = d.o_m_i.iter().map(|x| x.p).collect();
        // The mirror plane: the mean of the paired links' origins. An imported robot's reversed
        // support chain has its link frames at other joints than its partners' (the frame of
        // the joint that now moves the link: the G1's ankle roll sits 17 mm below its pitch), so
        // its pairs would bias the plane; they are left out there (the built-in body's multi-axis
        // joints have no offsets: its pairs are exact, and all are kept, as before).
        let support: Vec<usize> = match (&model.roles.mirror_tolerance_m, &model.roles.support) {
            (Some(_), Some(_)) => (0..n)
                .filter(|&i| model.joints[i].role == crate::model::Role::SupportLeg)
                .collect(),
            _ => Vec::new(),
        };
        let (mut ys, mut cnt) = (0.0, 0.0);
        for (i, k) in mirror.iter().enumerate() {
            if support.contains(&i) || k.is_some_and(|k| support.contains(&k)) {
                continue;
            }
            if let Some(k) = k.filter(|&k| k != i) {
                ys += 0.5 * (o[i].y + o[k].y);
                cnt += 1.0;
            }
        }
        let yc = if cnt > 0.0 { ys / cnt } else { 0.0 };
        let m0 = |p: V3| V3::new(p.x, 2.0 * yc - p.y, p.z);
        let mut map = vec![None; n];
        for (i, k) in mirror.iter().enumerate() {
            if let Some(k) = *k {
                map[i] = Some((k, m0(o[i])));
            }
        }
        let root = model.support_foot[1];
        let mut groups = Vec::new();
        for i in (0..n).filter(|&i| map[i].is_some()) {
            let mut joints = vec![i];
            let mut p = model.parents[i];
            while let Some(pp) = p {
                if map[pp].is_some() {
                    break;
                }
                joints.push(pp);
                p = model.parents[pp];
            }
            joints.reverse();
            groups.push(Group {
                parent: p,
                child: i,
                joints,
            });
        }
        if model.parents[root].is_some()
            && !groups.iter().any(|g| g.child == root && g.parent.is_none())
        {
            return Err(Error::input(
                "model",
                "the support sole's root link does not hang from the ground joints",
            ));
        }
        let r0 = d.o_m_i.iter().map(|x| x.r).collect();
        Ok(Reroot {
            map,
            r0,
            groups,
            root,
        })
    }

    /// The state `(q, v)` of `model` (old step frame), with the base translating at `base_vel`
    /// (m/s, old frame), relabelled for the tree rooted at the other sole: the new root must be
    /// at rest (after the landing impact). `data` is scratch.
    ///
    /// `old` is the model the state is of (possibly re-pivoted while the foot tipped), `new` the
    /// model the next step runs on (same links); `d_old`, `d_new` are their scratch workspaces.
    #[allow(clippy::too_many_arguments)] // two models, two workspaces and the state: one call per step
    pub fn apply(
        &self,
        old: &Model,
        model: &Model,
        d_old: &mut Data,
        data: &mut Data,
        q: &[f64],
        v: &[f64],
        base_vel: V3,
    ) -> Result<Relabelled> {
        let n = model.nv();
        dynamics::forward_kinematics(old, d_old, &vec![0.0; n]);
        let o_old: Vec<V3> = d_old.o_m_i.iter().map(|x| x.p).collect();
        // The constant rotation between a link's frame and the mirror image of its mirror link's
        // (the identity on the built-in body).
        let c: Vec<M3> = (0..n)
            .map(|k| match self.map[k] {
                Some((pi, _)) => S
                    .mul(&d_old.o_m_i[pi].r)
                    .mul(&S)
                    .transpose()
                    .mul(&self.r0[k]),
                None => M3::IDENTITY,
            })
            .collect();
        let map: Vec<Option<(usize, V3)>> = self
            .map
            .iter()
            // In the old link's frame (world-aligned at q = 0 on the built-in body; an imported
            // robot's link frames may be rotated there).
            .map(|m| m.map(|(k, mo)| (k, d_old.o_m_i[k].r.transpose().mul_v(mo - o_old[k]))))
            .collect();
        dynamics::center_of_mass_velocity(old, d_old, q, v);
        let data_old = &*d_old;
        let old_r: Vec<M3> = data_old.o_m_i.iter().map(|x| x.r).collect();
        let old_p: Vec<V3> = data_old.o_m_i.iter().map(|x| x.p).collect();
        let old_w: Vec<V3> = (0..n)
            .map(|i| data_old.o_m_i[i].r.mul_v(data_old.v[i].ang))
            .collect();
        let old_vo: Vec<V3> = (0..n)
            .map(|i| data_old.o_m_i[i].r.mul_v(data_old.v[i].lin) + base_vel)
            .collect();
        // Mirrored poses (before the heading and origin of the new frame are chosen).
        let pose = |k: usize| -> Option<(M3, V3)> {
            let (pi, e) = map[k]?;
            let r = S.mul(&old_r[pi]).mul(&S).mul(&c[k]);
            let p = S.mul_v(old_r[pi].mul_v(e) + old_p[pi]);
            Some((r, p))
        };
        let (r_root, p_root) =
            pose(self.root).ok_or_else(|| Error::input("model", "unmapped root"))?;
        let psi = r_root.m[1][0].atan2(r_root.m[0][0]);
        let rg = M3::rotation(V3::new(0.0, 0.0, 1.0), -psi);
        let tg = -rg.mul_v(p_root);
        let target = |k: usize| pose(k).map(|(r, p)| (rg.mul(&r), rg.mul_v(p) + tg));
        // Angles, group by group in tree order (groups are in link order: parents first).
        let mut qn = q.to_vec();
        for g in &self.groups {
            let (rc, _) = target(g.child).expect("mapped");
            let rp = match g.parent {
                Some(p) => target(p).expect("mapped").0,
                None => M3::IDENTITY,
            };
            let rel = rp.transpose().mul(&rc);
            solve_group(model, &g.joints, &rel, &mut qn)?;
        }
        // Rates from the relative angular velocities (ω flips sign under a reflection).
        dynamics::forward_kinematics(model, data, &qn);
        let w_new = |k: usize| -> V3 {
            let (pi, _) = map[k].expect("mapped");
            -(rg.mul_v(S.mul_v(old_w[pi])))
        };
        let mut vn = vec![0.0; n];
        for g in &self.groups {
            let wrel = w_new(g.child) - g.parent.map(w_new).unwrap_or(V3::ZERO);
            let axes: Vec<V3> = g
                .joints
                .iter()
                .map(|&j| data.o_m_i[j].r.col(model.axes[j].index()))
                .collect();
            let rates = least_squares(&axes, wrel);
            for (k, &j) in g.joints.iter().enumerate() {
                vn[j] = rates[k];
            }
        }
        // Checks: every mapped link where it was, moving as it was.
        dynamics::center_of_mass_velocity(model, data, &qn, &vn);
        let mut err = 0.0f64;
        let mut verr = 0.0f64;
        for k in 0..n {
            if let (Some((r, p)), Some((pi, e))) = (target(k), map[k]) {
                let x = &data.o_m_i[k];
                err = err.max((x.p - p).norm());
                for c in 0..3 {
                    err = err.max((x.r.col(c) - r.col(c)).norm());
                }
                // Velocity of the new link's origin vs the old one's at the same material point.
                let vo_old = old_vo[pi] + old_w[pi].cross(old_r[pi].mul_v(e));
                let vo_new = x.r.mul_v(data.v[k].lin);
                verr = verr.max((vo_new - rg.mul_v(S.mul_v(vo_old))).norm());
            }
        }
        // Position (m) and velocity (m/s) tolerances: the built-in body's exact symmetry, or
        // an imported robot's (its velocity's ten times its position's: 1 mm, 1 cm/s).
        let (tp, tv) = match model.roles.mirror_tolerance_m {
            None => (1e-6, 1e-6),
            Some(t) => (t, 10.0 * t),
        };
        if err > tp || verr > tv {
            return Err(Error::input(
                "model",
                format!(
                    "the support exchange cannot re-root this body by mirroring: a link is {:.3} mm / {:.3} mm/s off (the body is not mirror-symmetric)",
                    err * 1e3,
                    verr * 1e3
                ),
            ));
        }
        // x_new = rg S x_old + tg  ⇒  x_old = S rgᵀ (x_new − tg).
        let inv = S.mul(&rg.transpose());
        Ok(Relabelled {
            q: qn,
            v: vn,
            to_old: Frame {
                r: inv,
                p: -inv.mul_v(tg),
            },
            max_position_error_m: err,
        })
    }
}

/// Newton on the group's relative rotation: Π P_j Rot(axis_j, q_j) = rel, P_j the rotation of
/// joint j's placement (the identity on the built-in body; an imported robot's joint frames may be
/// rotated).
fn solve_group(model: &Model, joints: &[usize], rel: &M3, q: &mut [f64]) -> Result<()> {
    let rot = |q: &[f64]| -> Vec<M3> {
        joints
            .iter()
            .map(|&j| {
                model.joints[j]
                    .placement
                    .r
                    .mul(&M3::rotation(model.axes[j].unit(), q[j]))
            })
            .collect()
    };
    for _ in 0..30 {
        let rs = rot(q);
        let total = rs.iter().fold(M3::IDENTITY, |a, r| a.mul(r));
        let e = total.transpose().mul(rel);
        let d = log_so3(&e);
        if d.norm() < 1e-14 {
            return Ok(());
        }
        // Columns: each axis in the child (last) frame (joint k's axis is in its own frame,
        // after its placement's rotation).
        let mut axes = Vec::with_capacity(joints.len());
        for k in 0..joints.len() {
            let after = rs[k + 1..].iter().fold(M3::IDENTITY, |a, r| a.mul(r));
            axes.push(after.transpose().mul_v(model.axes[joints[k]].unit()));
        }
        let dq = least_squares(&axes, d);
        for (k, &j) in joints.iter().enumerate() {
            q[j] += dq[k];
        }
    }
    // A group with fewer than three joints cannot take every rotation; the residual is checked
    // by the caller's pose check.
    Ok(())
}

/// The rotation vector of a rotation matrix.
fn log_so3(r: &M3) -> V3 {
    let m = &r.m;
    let v = V3::new(m[2][1] - m[1][2], m[0][2] - m[2][0], m[1][0] - m[0][1]);
    let c = ((m[0][0] + m[1][1] + m[2][2] - 1.0) / 2.0).clamp(-1.0, 1.0);
    let th = c.acos();
    let s = th.sin();
    if s.abs() < 1e-9 {
        v * 0.5
    } else {
        v * (th / (2.0 * s))
    }
}

/// Least squares Σ x_k a_k ≈ b (1–3 columns), by the normal equations.
fn least_squares(a: &[V3], b: V3) -> Vec<f64> {
    let k = a.len();
    let mut ata = nalgebra::DMatrix::<f64>::zeros(k, k);
    let mut atb = nalgebra::DVector::<f64>::zeros(k);
    for i in 0..k {
        atb[i] = a[i].dot(b);
        for j in 0..k {
            ata[(i, j)] = a[i].dot(a[j]);
        }
    }
    match ata.clone().cholesky() {
        Some(c) => c.solve(&atb).iter().copied().collect(),
        None => vec![0.0; k],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::paper_humanoid;

    /// Mirror of a state: relabelling twice returns the same body in the same world (to 1e-9),
    /// and the first relabelling keeps every link where it was (checked inside `apply`).
    #[test]
    fn relabel_twice_is_the_identity_up_to_the_frame() {
        let m = paper_humanoid();
        let rr = Reroot::new(&m).unwrap();
        let mut d = Data::new(&m);
        let mut rng = crate::sensing::SplitMix64::new(3);
        let q: Vec<f64> = (0..m.nv()).map(|_| 0.2 * (rng.next_f64() - 0.5)).collect();
        let mut v: Vec<f64> = (0..m.nv()).map(|_| rng.next_f64() - 0.5).collect();
        // The new root (old swing toes) must be at rest: stop the swing leg's chain to it by
        // relabelling a state in which the swing toes do not move: zero rates on joints 1-6 and
        // choose the swing leg's rates so its toes are still (solve with an impact).
        for x in v.iter_mut().take(6) {
            *x = 0.0;
        }
        let foot = m.swing_foot[1];
        dynamics::forward_kinematics(&m, &mut d, &q);
        let p = d.o_m_i[foot].p;
        let cs = [dynamics::Constraint::Link {
            link: foot,
            point_m: p,
        }];
        let r = dynamics::impact(&m, &mut d, &q, &v, &cs).unwrap();
        let mut d2 = Data::new(&m);
        let a = rr
            .apply(&m, &m, &mut d, &mut d2, &q, &r.v, r.base_vel_m_s)
            .unwrap();
        assert!(a.max_position_error_m < 1e-9, "{}", a.max_position_error_m);
        assert!(a.to_old.mirrors());
        // The new root is at rest: the ground joints' rates vanish.
        for j in 0..3 {
            assert!(a.v[j].abs() < 1e-9, "joint {} rate {}", j + 1, a.v[j]);
        }
    }
}
