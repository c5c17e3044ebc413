//! Re-rooting an imported tree at a sole: the model of the robot standing on that foot.
//!
//! The imported tree hangs from its root link (pelvis, base link); a humanoid in support hangs
//! from the ground under its sole. The re-rooted [`Model`]:
//! 1. three ground joints (roll x, pitch y, yaw z, like the built-in body's joints 1–3: at the
//!    world origin, `Role::GroundContact`, `Actuator::None`), the first two moving massless
//!    links; the third moves the **support foot** (the body carrying the sole link);
//! 2. the **support leg reversed**: each joint on the path from the foot up to the root, in
//!    reverse, its angle negated (q' = −q, same axis); in the reversed chain a link's frame is
//!    the frame of the joint that now moves it (the original joint's frame, fixed in the link that
//!    was its parent), and its inertia is expressed in that frame;
//! 3. the **root** (pelvis) with its mass, then every other subtree as it was (the other leg,
//!    the trunk and arms), in the imported order.
//!
//! The world: origin on the ground under the sole link's origin (x, y of the sole link at q = 0;
//! z the lowest point of the foot's collision boxes, spheres, cylinders, or the sole link's own
//! height without them), axes those of the root link at q = 0 (z up for an upright URDF).
//! With the ground joints at zero the foot stands where it stood at q = 0.
//!
//! [`Rerooted::joint_source`] gives for each new joint the imported joint and the sign (q' =
//! sign · q), so a posture, a velocity, an acceleration or a torque converts both ways
//! ([`Rerooted::to_rerooted`], [`Rerooted::from_rerooted`]); [`Rerooted::link_source`] and
//! [`Rerooted::link_frame`] the body and the new link frame in the body's imported frame (for
//! geometry).

use super::{LegMap, RobotMap};
use crate::dynamics::{Data, forward_kinematics};
use crate::error::{Error, Result};
use crate::model::{Actuator, Joint, LegChain, Link, Model, Role, Roles, Shape};
use crate::spatial::{Axis, Inertia, Se3, V3};
use crate::urdf::Imported;
use std::collections::HashMap;

/// Where a joint of the re-rooted model comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointSource {
    /// A ground-contact joint (the floating base's orientation about the sole).
    Ground(Axis),
    /// The imported model's joint `index`; q' = sign · q (−1 in the reversed support chain).
    Imported {
        /// The imported joint index.
        index: usize,
        /// ±1.
        sign: f64,
    },
}

/// The tree re-rooted at a sole, with its correspondence to the imported model.
#[derive(Clone, Debug)]
pub struct Rerooted {
    /// The model standing on the sole (world = the ground frame).
    pub model: Model,
    /// The URDF sole link it stands on.
    pub sole_link: String,
    /// Per new joint: where it comes from.
    pub joint_source: Vec<JointSource>,
    /// Per new link: its imported body (`Some(None)` the root, `Some(Some(i))` imported link i),
    /// `None` for the massless ground links.
    pub link_source: Vec<Option<Option<usize>>>,
    /// Per new link: its frame in the imported body's frame (identity for ground links).
    pub link_frame: Vec<Se3>,
    /// The ground frame (the world) in the imported root frame at q = 0.
    pub ground_in_root: Se3,
    /// The sole link's frame in the world while the sole is held (ground joints at zero).
    pub sole_in_world: Se3,
    /// New joint index of each imported joint.
    pub new_index: Vec<usize>,
}

impl Rerooted {
    /// An imported joint-space vector (q, v, a) as the re-rooted one (ground joints zero).
    pub fn to_rerooted(&self, x: &[f64]) -> Vec<f64> {
        self.joint_source
            .iter()
            .map(|s| match *s {
                JointSource::Ground(_) => 0.0,
                JointSource::Imported { index, sign } => sign * x[index],
            })
            .collect()
    }
    /// A re-rooted joint-space vector (q, v, a, or torques) as the imported one (the ground
    /// joints, which are the base's freedom, are dropped).
    pub fn from_rerooted(&self, x: &[f64]) -> Vec<f64> {
        let n = self.new_index.len();
        let mut out = vec![0.0; n];
        for (s, v) in self.joint_source.iter().zip(x) {
            if let JointSource::Imported { index, sign } = *s {
                out[index] = sign * v;
            }
        }
        out
    }
}

struct Builder<'a> {
    imp: &'a Imported,
    on_path: Vec<bool>,
    xnew: HashMap<Option<usize>, Se3>,
    roles: Vec<Role>,
    joints: Vec<Joint>,
    links: Vec<Link>,
    source: Vec<JointSource>,
    link_source: Vec<Option<Option<usize>>>,
    link_frame: Vec<Se3>,
    /// The imported joint whose subtree goes last among its siblings (the map's ZMP-x trunk
    /// compensator): the semi-inverse method needs the upper body to be the last joints.
    last: Option<usize>,
}

impl Builder<'_> {
    fn inertia(&self, body: Option<usize>) -> Inertia {
        match body {
            Some(i) => self.imp.model.links[i].inertia,
            None => self.imp.root_inertia,
        }
    }

    fn frame(&self, body: Option<usize>) -> Se3 {
        self.xnew.get(&body).copied().unwrap_or(Se3::IDENTITY)
    }

    /// Adds the new joint moving `body` (parent new link `parent`).
    fn push(&mut self, joint: Joint, body: Option<usize>, src: JointSource) -> usize {
        let x = self.frame(body);
        self.joints.push(joint);
        self.links.push(Link {
            name: self.imp.body_name(body).to_string(),
            inertia: self.inertia(body).transformed(&x.inverse()),
            shape: None,
            sole_m: Vec::new(),
        });
        self.source.push(src);
        self.link_source.push(Some(body));
        self.link_frame.push(x);
        self.joints.len() - 1
    }

    /// Emits the joints hanging from `body` (already placed as new link `at`).
    fn emit(&mut self, body: Option<usize>, at: usize) {
        let imp = self.imp;
        let m = &imp.model;
        let inv = self.frame(body).inverse();
        // The reversed chain first: the joint that moved `body` now moves its old parent.
        if let Some(i) = body
            && self.on_path[i]
        {
            let j = &m.joints[i];
            let parent = j.parent;
            let nj = Joint {
                number: 0,
                name: j.name.clone(),
                parent: Some(at),
                axis: j.axis,
                placement: inv,
                limits_rad: (-j.limits_rad.1, -j.limits_rad.0),
                role: Role::SupportLeg,
                actuator: j.actuator,
            };
            let k = self.push(
                nj,
                parent,
                JointSource::Imported {
                    index: i,
                    sign: -1.0,
                },
            );
            self.emit(parent, k);
        }
        let mut kids: Vec<usize> = match body {
            Some(i) => m.children[i].clone(),
            None => (0..m.nv()).filter(|&c| m.parents[c].is_none()).collect(),
        };
        if let Some(l) = self.last {
            // Stable: the other subtrees keep their imported order.
            kids.sort_by_key(|&c| c == l || m.ancestors(l).contains(&(c as u16)));
        }
        for c in kids {
            if self.on_path[c] {
                continue;
            }
            let j = &m.joints[c];
            let nj = Joint {
                number: 0,
                name: j.name.clone(),
                parent: Some(at),
                axis: j.axis,
                placement: inv.compose(&j.placement),
                limits_rad: j.limits_rad,
                role: self.roles[c],
                actuator: j.actuator,
            };
            let k = self.push(
                nj,
                Some(c),
                JointSource::Imported {
                    index: c,
                    sign: 1.0,
                },
            );
            self.emit(Some(c), k);
        }
    }
}

/// Re-roots `imp` at the sole link `sole_link` (see the module documentation). With a map, the
/// joints of the other leg get `Role::SwingLeg`, the map's arms `Role::Arm`, the sole polygons
/// go on the two feet (`Link::sole_m`) and the model's `support_foot`/`swing_foot`/`pelvis`
/// indices are set; without one, everything off the support chain is `Role::Trunk`. The model's
/// [`Roles`]: the three ground joints (held, no toe joints: the foot is one body), the trunk
/// (`Role::Trunk`), and with a map the support leg (the one whose sole is `sole_link`), the
/// swing leg and the compensators; never the mirror map (not known yet).
pub fn reroot(imp: &Imported, sole_link: &str, map: Option<&RobotMap>) -> Result<Rerooted> {
    let m = &imp.model;
    let n = m.nv();
    let lf = *imp.link_frames.get(sole_link).ok_or_else(|| {
        Error::input(
            format!("--sole {sole_link}"),
            format!(
                "not a link of {}; expected the URDF link of a sole",
                imp.file
            ),
        )
    })?;
    for g in ["ground_roll", "ground_pitch", "ground_yaw"] {
        if imp.joint_index(g).is_some() {
            return Err(Error::input(
                imp.file.clone(),
                format!("joint `{g}`: the name is taken by the re-rooted model's ground joints"),
            ));
        }
    }
    let s = lf.body;
    let mut d = Data::new(m);
    forward_kinematics(m, &mut d, &vec![0.0; n]);
    let pose = |b: Option<usize>| b.map(|i| d.o_m_i[i]).unwrap_or(Se3::IDENTITY);
    let x_root_s = pose(s);
    let sole_root = x_root_s.compose(&lf.in_body);
    let zmin = super::sole_contact_points(imp, sole_link)
        .map(|p| p.iter().map(|p| p.z).fold(f64::INFINITY, f64::min))
        .unwrap_or(sole_root.p.z);
    let ground_in_root = Se3::translation(V3::new(sole_root.p.x, sole_root.p.y, zmin));

    let mut on_path = vec![false; n];
    let mut xnew = HashMap::new();
    xnew.insert(s, x_root_s.inverse().compose(&ground_in_root));
    let mut b = s;
    while let Some(i) = b {
        on_path[i] = true;
        xnew.insert(m.joints[i].parent, m.joints[i].placement);
        b = m.joints[i].parent;
    }
    let mut roles = match map {
        Some(mp) => mp.roles(n),
        None => vec![Role::Trunk; n],
    };
    for (i, r) in roles.iter_mut().enumerate() {
        if on_path[i] {
            *r = Role::SupportLeg;
        }
    }
    let mut bld = Builder {
        imp,
        on_path,
        xnew,
        roles,
        joints: Vec::with_capacity(n + 3),
        links: Vec::with_capacity(n + 3),
        source: Vec::with_capacity(n + 3),
        link_source: Vec::with_capacity(n + 3),
        link_frame: Vec::with_capacity(n + 3),
        last: map.map(|mp| mp.zmp_x.index),
    };
    for (k, (name, axis)) in [
        ("ground_roll", Axis::X),
        ("ground_pitch", Axis::Y),
        ("ground_yaw", Axis::Z),
    ]
    .into_iter()
    .enumerate()
    {
        let j = Joint {
            number: 0,
            name: name.into(),
            parent: k.checked_sub(1),
            axis,
            placement: Se3::IDENTITY,
            limits_rad: (-std::f64::consts::PI, std::f64::consts::PI),
            role: Role::GroundContact,
            actuator: Actuator::None,
        };
        if k < 2 {
            bld.joints.push(j);
            bld.links.push(Link {
                name: name.into(),
                inertia: Inertia::ZERO,
                shape: None,
                sole_m: Vec::new(),
            });
            bld.source.push(JointSource::Ground(axis));
            bld.link_source.push(None);
            bld.link_frame.push(Se3::IDENTITY);
        } else {
            bld.push(j, s, JointSource::Ground(axis));
        }
    }
    bld.emit(s, 2);
    let mut joints = bld.joints;
    for (i, j) in joints.iter_mut().enumerate() {
        j.number = i + 1;
    }
    let mut new_index = vec![0; n];
    for (k, src) in bld.source.iter().enumerate() {
        if let JointSource::Imported { index, .. } = *src {
            new_index[index] = k;
        }
    }
    let link_of = |body: Option<usize>| bld.link_source.iter().position(|&l| l == Some(body));
    let mut links = bld.links;
    let sole_in_world = ground_in_root.inverse().compose(&sole_root);
    // Sole polygons on the two feet, in their new frames at q = 0.
    let mut swing = None;
    if let Some(mp) = map {
        let mut probe = Model::from_parts(joints.clone(), links.clone())?;
        probe.gravity = m.gravity;
        let mut pd = Data::new(&probe);
        forward_kinematics(&probe, &mut pd, &vec![0.0; probe.nv()]);
        for leg in [&mp.right, &mp.left] {
            let Some(f) = imp.link_frames.get(&leg.sole_link) else {
                continue;
            };
            let Some(k) = link_of(f.body) else { continue };
            // The sole link's origin in the world at q = 0, dropped onto the ground.
            let o = ground_in_root
                .inverse()
                .compose(&pose(f.body).compose(&f.in_body))
                .p;
            let inv = pd.o_m_i[k].inverse();
            links[k].sole_m = leg
                .sole_polygon_m
                .iter()
                .map(|p| inv.point(V3::new(o.x + p[0], o.y + p[1], 0.0)))
                .collect();
            if leg.sole_link != sole_link {
                swing = Some(k);
            }
        }
    }
    viewer_shapes(&joints, &mut links);
    let mut roles = rerooted_roles(&joints, map, sole_link, &new_index);
    if map.is_some() {
        roles.mirror = mirror_by_name(&links);
        roles.mirror_tolerance_m = Some(1e-3);
    }
    let mut model = Model::from_parts(joints, links)?.with_roles(roles)?;
    model.gravity = m.gravity;
    model.pelvis = link_of(None).unwrap_or(0);
    // The head-carrying link (the fall test's pelvis-to-head line): the trunk's highest link at
    // q = 0.
    {
        let mut d = Data::new(&model);
        forward_kinematics(&model, &mut d, &vec![0.0; model.nv()]);
        if let Some(h) = model
            .roles
            .trunk
            .iter()
            .copied()
            .max_by(|&a, &b| d.o_m_i[a].p.z.total_cmp(&d.o_m_i[b].p.z))
        {
            model.head = h;
        }
    }
    model.support_foot = [2, 2];
    if let Some(k) = swing {
        model.swing_foot = [k, k];
    }
    Ok(Rerooted {
        model,
        sole_link: sole_link.to_string(),
        joint_source: bld.source,
        link_source: bld.link_source,
        link_frame: bld.link_frame,
        ground_in_root,
        sole_in_world,
        new_index,
    })
}

/// The mirror map of the links by name (`right` ↔ `left`, `Right` ↔ `Left`, `RIGHT` ↔ `LEFT`;
/// the first such part of the name): a link whose name has no side is its own mirror; the
/// massless ground links have none. `None` when a sided name has no counterpart or no name has a
/// side (the map then stays unknown).
fn mirror_by_name(links: &[Link]) -> Option<Vec<Option<usize>>> {
    let swap = |n: &str| -> Option<String> {
        for (a, b) in [("right", "left"), ("Right", "Left"), ("RIGHT", "LEFT")] {
            for (x, y) in [(a, b), (b, a)] {
                if n.contains(x) {
                    return Some(n.replacen(x, y, 1));
                }
            }
        }
        None
    };
    // Names without sides (the built-in body's export says `_l`/`_r`): no map, rather than every
    // link its own mirror.
    if !links.iter().any(|l| swap(&l.name).is_some()) {
        return None;
    }
    links
        .iter()
        .map(|l| {
            if l.inertia.mass_kg <= 0.0 {
                return Some(None);
            }
            match swap(&l.name) {
                None => Some(Some(links.iter().position(|k| k.name == l.name)?)),
                Some(m) => links.iter().position(|k| k.name == m).map(Some),
            }
        })
        .collect()
}

/// Shapes for the viewer (the URDF's meshes are not loaded): a foot is a 2 cm box over its sole
/// polygon; a link with one child a capsule from its origin to the child's joint, with several a
/// box around their joints, a leaf a capsule to twice its CoM offset; massless links and links
/// whose children sit at their origin (inside a multi-axis joint) get none. Dynamics never read
/// shapes.
fn viewer_shapes(joints: &[Joint], links: &mut [Link]) {
    for i in 0..links.len() {
        let l = &links[i];
        if l.shape.is_some() || l.inertia.mass_kg <= 0.0 {
            continue;
        }
        let radius_m = if l.inertia.mass_kg > 3.0 { 0.045 } else { 0.03 };
        let span = |pts: &[V3]| {
            let (mut lo, mut hi) = (pts[0], pts[0]);
            for p in pts {
                lo = V3::new(lo.x.min(p.x), lo.y.min(p.y), lo.z.min(p.z));
                hi = V3::new(hi.x.max(p.x), hi.y.max(p.y), hi.z.max(p.z));
            }
            (lo, hi)
        };
        let shape = if !l.sole_m.is_empty() {
            let (lo, hi) = span(&l.sole_m);
            let hi = V3::new(hi.x, hi.y, lo.z + 0.02);
            Some(Shape::Box {
                center_m: (lo + hi) * 0.5,
                half_m: (hi - lo) * 0.5,
            })
        } else {
            let kids: Vec<V3> = joints
                .iter()
                .filter(|j| j.parent == Some(i))
                .map(|j| j.placement.p)
                .filter(|p| p.norm() > 1e-3)
                .collect();
            match kids.len() {
                0 if joints.iter().any(|j| j.parent == Some(i)) => None,
                0 if l.inertia.com_m.norm() > 1e-3 => Some(Shape::Capsule {
                    a_m: V3::ZERO,
                    b_m: l.inertia.com_m * 2.0,
                    radius_m,
                }),
                0 => None,
                1 => Some(Shape::Capsule {
                    a_m: V3::ZERO,
                    b_m: kids[0],
                    radius_m,
                }),
                _ => {
                    let mut pts = kids;
                    pts.push(V3::ZERO);
                    let (lo, hi) = span(&pts);
                    let pad = V3::new(0.03, 0.03, 0.03);
                    Some(Shape::Box {
                        center_m: (lo + hi) * 0.5,
                        half_m: (hi - lo) * 0.5 + pad,
                    })
                }
            }
        };
        links[i].shape = shape;
    }
}

/// The re-rooted model's [`Roles`] (see [`reroot`]); `new_index` maps imported joints to new ones.
fn rerooted_roles(
    joints: &[Joint],
    map: Option<&RobotMap>,
    sole_link: &str,
    new_index: &[usize],
) -> Roles {
    // The re-rooted tree starts with its three ground joints (roll, pitch, yaw).
    let ground = [0, 1, 2];
    let chain = |l: &LegMap| LegChain {
        hip_yaw: l.hip_yaw.as_ref().map(|j| new_index[j.index]),
        hip_roll: new_index[l.hip_roll.index],
        hip_pitch: new_index[l.hip_pitch.index],
        knee: new_index[l.knee.index],
        ankle_pitch: new_index[l.ankle_pitch.index],
        ankle_roll: new_index[l.ankle_roll.index],
    };
    let legs = map.and_then(|mp| {
        let support = mp.leg_of_sole(sole_link)?;
        let swing = if support.sole_link == mp.right.sole_link {
            &mp.left
        } else {
            &mp.right
        };
        Some((chain(support), chain(swing)))
    });
    let (support, swing) = legs.unzip();
    Roles {
        ground: Some(ground),
        toes: Vec::new(),
        held: ground.into_iter().collect(),
        support,
        swing,
        trunk: (0..joints.len())
            .filter(|&i| joints[i].role == Role::Trunk)
            .collect(),
        compensators: map.map(|mp| [new_index[mp.zmp_x.index], new_index[mp.zmp_y.index]]),
        mirror: None,
        mirror_tolerance_m: None,
    }
}
