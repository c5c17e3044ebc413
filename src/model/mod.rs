//! The immutable humanoid `Model`: a kinematic tree of 1-DOF revolute joints (PAPER-NOTES joint
//! table), link inertias from an editable anthropometric body file, sole polygons, limits and
//! actuators. Joint number k (1–54, the paper's) moves link k and lives at index k − 1.
//!
//! World frame: x forward (walking direction), y left, z up, origin on the ground under the
//! support (right) ankle. At q = 0 the body stands upright with both feet flat and every joint
//! frame parallel to the world frame. The support leg is the *reversed* chain (ground → toes →
//! foot → shank → thigh → pelvis), so the angles of joints 4–15 are minus the anatomical ones.

mod actuator;
mod body;
mod joint_set;
mod joint_table;
mod roles;

pub use actuator::Actuator;
pub use body::{BodyTable, DEFAULT_BODY_TOML, Geometry, Segment, build_humanoid, paper_humanoid};
pub use joint_set::{JointMask, JointSet};
pub use joint_table::paper_roles;
pub use roles::{LegChain, Roles};

use crate::error::{Error, Result};
use crate::spatial::{Axis, Inertia, M3, Se3, V3};
use serde::{Deserialize, Serialize};

/// Number of joints of the paper's humanoid: what the built-in body (`build_humanoid`, the joint
/// table) has, and the range of the paper joint numbers a scenario names. Not used by the
/// algorithms: they take a model's joint count from [`Model::nv`] (a `Reference` and a
/// `Recording` carry theirs as `nv`).
pub const PAPER_NJ: usize = 54;

/// The part of the body a joint belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// Joints 1–3: the support foot's contact with the ground (unactuated).
    GroundContact,
    /// Joints 4–15: the support leg (toe, ankle, knee, hip), reversed chain.
    SupportLeg,
    /// Joints 16–27: the swing leg.
    SwingLeg,
    /// Joints 28–48: lumbar and trunk.
    Trunk,
    /// Joints 49–54: shoulders and arms.
    Arm,
}

/// A 1-DOF revolute joint; it moves the link of the same index.
#[derive(Clone, Debug)]
pub struct Joint {
    /// The paper's joint number, 1–54.
    pub number: usize,
    /// A name carrying the number, e.g. `j07_r_ankle_pitch`.
    pub name: String,
    /// Index of the parent link, `None` for the ground.
    pub parent: Option<usize>,
    /// Rotation axis in the joint frame.
    pub axis: Axis,
    /// Joint frame in the parent link's frame at q = 0.
    pub placement: Se3,
    /// Lower and upper limit, rad.
    pub limits_rad: (f64, f64),
    /// Body part.
    pub role: Role,
    /// Drive.
    pub actuator: Actuator,
}

/// A shape for drawing a link, in the link frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// A capsule from `a_m` to `b_m` of radius `radius_m`.
    Capsule {
        /// One end, m.
        a_m: V3,
        /// Other end, m.
        b_m: V3,
        /// Radius, m.
        radius_m: f64,
    },
    /// An axis-aligned box.
    Box {
        /// Centre, m.
        center_m: V3,
        /// Half extents, m.
        half_m: V3,
    },
}

/// A rigid link: the body moved by the joint of the same index.
#[derive(Clone, Debug)]
pub struct Link {
    /// Name, e.g. `shank_r`.
    pub name: String,
    /// Spatial inertia in the link frame (zero for the paper's fictitious links).
    pub inertia: Inertia,
    /// Drawing shape, if any.
    pub shape: Option<Shape>,
    /// Sole polygon (counter-clockwise, on the ground at q = 0) in the link frame, if the link
    /// touches the ground with it.
    pub sole_m: Vec<V3>,
}

/// The immutable model: tree, inertias, limits, actuators, and derived data for the algorithms.
#[derive(Clone, Debug)]
pub struct Model {
    /// Joints by index (number − 1). Parents come before children.
    pub joints: Vec<Joint>,
    /// Links by index.
    pub links: Vec<Link>,
    /// Gravity, m/s² (world frame), `(0, 0, −9.81)` by default.
    pub gravity: V3,
    /// Armature per joint, kg·m².
    pub armature_kgm2: Vec<f64>,
    /// Back-EMF damping per joint, N·m·s/rad.
    pub damping_nms: Vec<f64>,
    /// Torque per unit input per joint.
    pub gain: Vec<f64>,
    /// Children of each link.
    pub children: Vec<Vec<usize>>,
    /// Parent of each joint (compact copy of `joints[i].parent` for the algorithms).
    pub parents: Vec<Option<usize>>,
    /// Axis of each joint (compact copy).
    pub axes: Vec<Axis>,
    /// Placement translation of each joint (compact copy), m.
    pub offsets: Vec<V3>,
    /// Ancestors of every joint, flattened (see [`Model::ancestors`]).
    anc: Vec<u16>,
    /// Start of joint i's ancestors in `anc` (length nv + 1).
    anc_start: Vec<usize>,
    /// `true` where the link has no mass.
    pub massless: Vec<bool>,
    /// `true` where the joint placement has an identity rotation.
    pub placement_rot_identity: Vec<bool>,
    /// `true` where the joint placement has zero translation (joints inside a multi-DOF joint).
    pub placement_zero: Vec<bool>,
    /// Index of the support foot body (link 6) and the support toes (link 3).
    pub support_foot: [usize; 2],
    /// Index of the swing foot body (link 24) and the swing toes (link 27).
    pub swing_foot: [usize; 2],
    /// Index of the pelvis link (link 15, `pelvis` in the body file's naming).
    pub pelvis: usize,
    /// Index of the head-carrying link (link 48, the trunk link named `…head`).
    pub head: usize,
    /// Total mass, kg.
    pub total_mass_kg: f64,
    /// The joints and links by role (held joints, legs, ground pivots, mirror map, …): what the
    /// core looks up instead of joint numbers. Empty ([`Roles::default`]) from
    /// [`Model::from_parts`]; set by the body's builder ([`Model::with_roles`]).
    pub roles: Roles,
}

impl Model {
    /// Number of joints (= degrees of freedom).
    pub fn nv(&self) -> usize {
        self.joints.len()
    }

    /// The ancestors of joint `i`, nearest first.
    #[inline]
    pub fn ancestors(&self, i: usize) -> &[u16] {
        &self.anc[self.anc_start[i]..self.anc_start[i + 1]]
    }

    /// Builds a model from joints and links, computing the derived data; checks the tree.
    pub fn from_parts(joints: Vec<Joint>, links: Vec<Link>) -> Result<Model> {
        let n = joints.len();
        if links.len() != n {
            return Err(Error::input("model", "one link per joint expected"));
        }
        let mut children = vec![Vec::new(); n];
        for (i, j) in joints.iter().enumerate() {
            if let Some(p) = j.parent {
                if p >= i {
                    return Err(Error::input(
                        format!("joint {}", j.number),
                        "parent must come before the child",
                    ));
                }
                children[p].push(i);
            }
            j.actuator
                .validate(&format!("joint {} actuator", j.number))?;
        }
        let find = |name: &str| links.iter().position(|l| l.name == name).unwrap_or(0);
        let support_foot = [find("foot_r"), find("toes_r")];
        let swing_foot = [find("foot_l"), find("toes_l")];
        let pelvis = find("pelvis");
        let head = links
            .iter()
            .position(|l| l.name.ends_with("head"))
            .unwrap_or(n.saturating_sub(1));
        let total_mass_kg = links.iter().map(|l| l.inertia.mass_kg).sum();
        Ok(Model {
            armature_kgm2: joints.iter().map(|j| j.actuator.armature_kgm2()).collect(),
            damping_nms: joints.iter().map(|j| j.actuator.damping_nms()).collect(),
            gain: joints.iter().map(|j| j.actuator.gain()).collect(),
            massless: links
                .iter()
                .map(|l| l.inertia.mass_kg == 0.0 && l.inertia.i_com == M3::ZERO)
                .collect(),
            placement_rot_identity: joints
                .iter()
                .map(|j| j.placement.r == M3::IDENTITY)
                .collect(),
            placement_zero: joints.iter().map(|j| j.placement.p == V3::ZERO).collect(),
            children,
            anc_start: {
                let mut st = vec![0];
                for i in 0..n {
                    let mut k = 0;
                    let mut j = joints[i].parent;
                    while let Some(p) = j {
                        k += 1;
                        j = joints[p].parent;
                    }
                    st.push(st[i] + k);
                }
                st
            },
            anc: {
                let mut a = Vec::new();
                for j in &joints {
                    let mut p = j.parent;
                    while let Some(x) = p {
                        a.push(x as u16);
                        p = joints[x].parent;
                    }
                }
                a
            },
            parents: joints.iter().map(|j| j.parent).collect(),
            axes: joints.iter().map(|j| j.axis).collect(),
            offsets: joints.iter().map(|j| j.placement.p).collect(),
            support_foot,
            swing_foot,
            pelvis,
            head,
            total_mass_kg,
            roles: Roles::default(),
            joints,
            links,
            gravity: V3::new(0.0, 0.0, -9.81),
        })
    }

    /// The same tree with every actuator replaced (e.g. `Actuator::None` for the plain rigid-body
    /// tree that `halfstep dynamics` and the URDF export describe).
    pub fn with_actuators(&self, f: impl Fn(&Joint) -> Actuator) -> Result<Model> {
        let joints = self
            .joints
            .iter()
            .map(|j| Joint {
                actuator: f(j),
                ..j.clone()
            })
            .collect();
        let mut m = Model::from_parts(joints, self.links.clone())?;
        m.keep_labels(self);
        Ok(m)
    }

    /// The joint a scenario key names (0-based): its number (1-based), or its name.
    pub fn joint_key(&self, key: &str) -> Option<usize> {
        match key.parse::<usize>() {
            Ok(n) => (1..=self.nv()).contains(&n).then(|| n - 1),
            Err(_) => self.joints.iter().position(|j| j.name == key),
        }
    }

    /// The same model with `roles` (checked: every index within the model).
    pub fn with_roles(mut self, roles: Roles) -> Result<Model> {
        roles.check(self.nv())?;
        self.roles = roles;
        Ok(self)
    }

    /// Takes over `from`'s gravity, roles and named links (the same tree, rebuilt).
    fn keep_labels(&mut self, from: &Model) {
        self.gravity = from.gravity;
        self.roles = from.roles.clone();
        self.support_foot = from.support_foot;
        self.swing_foot = from.swing_foot;
        self.pelvis = from.pelvis;
        self.head = from.head;
    }

    /// Index of the joint with paper number `number` (1–54).
    pub fn index_of(&self, number: usize) -> Option<usize> {
        self.joints.iter().position(|j| j.number == number)
    }

    /// The same model with the ground-contact joints ([`Roles::ground`]: the paper body's 1, 2,
    /// 3) moved to the ground point `pivot_m` while keeping every link where it is at the
    /// current posture; used when the support foot starts to tip about an edge. Valid when the
    /// ground joints are at 0.
    pub fn with_ground_pivot(&self, pivot_m: V3) -> Result<Model> {
        let [first, _, last] = self.roles.ground()?;
        let mut joints = self.joints.clone();
        let old = joints[first].placement.p;
        joints[first].placement.p = pivot_m;
        // The other ground joints sit on the first (zero length); the placements of the joints
        // on the last one's link shift back.
        for j in joints.iter_mut() {
            if j.parent == Some(last) {
                j.placement.p += old - pivot_m;
            }
        }
        let mut m = Model::from_parts(joints, self.links.clone())?;
        // That link's inertia and shapes are in its own frame, which moved: shift them too.
        let d = old - pivot_m;
        let l = &mut m.links[last];
        l.inertia.com_m += d;
        l.shape = l.shape.map(|s| shift_shape(s, d));
        for p in l.sole_m.iter_mut() {
            *p += d;
        }
        m.keep_labels(self);
        Ok(m)
    }
}

/// `s` moved by `d`, m.
pub(crate) fn shift_shape(s: Shape, d: V3) -> Shape {
    match s {
        Shape::Capsule { a_m, b_m, radius_m } => Shape::Capsule {
            a_m: a_m + d,
            b_m: b_m + d,
            radius_m,
        },
        Shape::Box { center_m, half_m } => Shape::Box {
            center_m: center_m + d,
            half_m,
        },
    }
}
