//! The immutable humanoid `Model`: a kinematic tree of 1-DOF revolute joints (PAPER-NOTES joint
//! table), link inertias from an editable anthropometric body file, sole polygons, limits and
//! actuators. Joint number k (1–54, the paper's) moves link k and lives at index k − 1.
//!
//! World frame: x forward (walking direction), y left, z up, origin on the ground under the
//! support (right) ankle. At q = 0 the body stands upright with both feet flat and every joint
//! frame parallel to the world frame. The support leg is the *reversed* chain (ground → toes →
//! foot → shank → thigh → pelvis), so the angles of joints 4–15 are minus the anatomical ones.

use crate::error::{Error, Result};
use crate::spatial::{Axis, Inertia, M3, Se3, V3};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// Number of joints of the paper's humanoid.
pub const NJ: usize = 54;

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

/// How a joint's control input `u` becomes a torque (PAPER-NOTES "Actuators").
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Actuator {
    /// No actuator: the joint is passive (τ = 0) unless held.
    None,
    /// `u` is the joint torque in N·m.
    Ideal,
    /// A DC motor behind a gearbox; `u` is the motor voltage in V. Inductance neglected:
    /// τ = N k_t (u − k_e N q̇)/R, plus the reflected rotor inertia N² J_r on the joint.
    DcMotor {
        /// Gear ratio N (motor turns per joint turn).
        gear_ratio: f64,
        /// Rotor inertia J_r, kg·m².
        rotor_inertia_kgm2: f64,
        /// Torque constant k_t, N·m/A.
        torque_constant_nm_per_a: f64,
        /// Back-EMF constant k_e, V·s/rad.
        back_emf_v_s_per_rad: f64,
        /// Winding resistance R, Ω.
        resistance_ohm: f64,
    },
}

impl Actuator {
    /// Reflected inertia added to the joint (armature), kg·m².
    pub fn armature_kgm2(&self) -> f64 {
        match *self {
            Actuator::DcMotor {
                gear_ratio,
                rotor_inertia_kgm2,
                ..
            } => gear_ratio * gear_ratio * rotor_inertia_kgm2,
            _ => 0.0,
        }
    }
    /// Viscous back-EMF damping, N·m·s/rad.
    pub fn damping_nms(&self) -> f64 {
        match *self {
            Actuator::DcMotor {
                gear_ratio,
                torque_constant_nm_per_a,
                back_emf_v_s_per_rad,
                resistance_ohm,
                ..
            } => {
                gear_ratio * gear_ratio * torque_constant_nm_per_a * back_emf_v_s_per_rad
                    / resistance_ohm
            }
            _ => 0.0,
        }
    }
    /// Torque per unit of control input (N·m per V for a motor, 1 for ideal, 0 for none).
    pub fn gain(&self) -> f64 {
        match *self {
            Actuator::None => 0.0,
            Actuator::Ideal => 1.0,
            Actuator::DcMotor {
                gear_ratio,
                torque_constant_nm_per_a,
                resistance_ohm,
                ..
            } => gear_ratio * torque_constant_nm_per_a / resistance_ohm,
        }
    }
    /// Checks that the parameters are positive and finite.
    pub fn validate(&self, what: &str) -> Result<()> {
        if let Actuator::DcMotor {
            gear_ratio,
            rotor_inertia_kgm2,
            torque_constant_nm_per_a,
            back_emf_v_s_per_rad,
            resistance_ohm,
        } = *self
        {
            for (name, v) in [
                ("gear_ratio", gear_ratio),
                ("rotor_inertia_kgm2", rotor_inertia_kgm2),
                ("torque_constant_nm_per_a", torque_constant_nm_per_a),
                ("back_emf_v_s_per_rad", back_emf_v_s_per_rad),
                ("resistance_ohm", resistance_ohm),
            ] {
                if !(v.is_finite() && v > 0.0) {
                    return Err(Error::input(
                        format!("{what}.{name}"),
                        format!("expected a positive number, got {v}"),
                    ));
                }
            }
        }
        Ok(())
    }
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
        m.gravity = self.gravity;
        Ok(m)
    }

    /// Index of the joint with paper number `number` (1–54).
    pub fn index_of(&self, number: usize) -> Option<usize> {
        self.joints.iter().position(|j| j.number == number)
    }

    /// The same model with the ground-contact joints (1, 2, 3) moved to the ground point `pivot_m`
    /// while keeping every link where it is at the current posture; used when the support foot
    /// starts to tip about an edge. Valid when q₁ = q₂ = q₃ = 0.
    pub fn with_ground_pivot(&self, pivot_m: V3) -> Result<Model> {
        let mut joints = self.joints.clone();
        let old = joints[0].placement.p;
        joints[0].placement.p = pivot_m;
        // Joint 2 and 3 sit on joint 1 (zero length); joint 4's placement in link 3 shifts back.
        for j in joints.iter_mut().skip(1) {
            if j.parent == Some(2) {
                j.placement.p += old - pivot_m;
            }
        }
        let mut m = Model::from_parts(joints, self.links.clone())?;
        // Link 3's inertia and shapes are in its own frame, which moved: shift them too.
        let d = old - pivot_m;
        let l = &mut m.links[2];
        l.inertia.com_m += d;
        l.shape = l.shape.map(|s| shift_shape(s, d));
        for p in l.sole_m.iter_mut() {
            *p += d;
        }
        m.gravity = self.gravity;
        Ok(m)
    }
}

fn shift_shape(s: Shape, d: V3) -> Shape {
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

/// One segment row of the body file (de Leva's Table 4 style).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Segment {
    /// Fraction of body mass.
    pub mass_fraction: f64,
    /// Length as a fraction of stature.
    pub length_fraction: f64,
    /// CoM position from the proximal end, fraction of the length.
    pub com_fraction: f64,
    /// Radii of gyration about x, y, z (fractions of the length).
    pub gyration: [f64; 3],
}

/// Dimensions not in the anthropometric table (fractions of stature unless said otherwise).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Geometry {
    /// Ankle joint height above the sole.
    pub ankle_height_fraction: f64,
    /// Foot width.
    pub foot_width_fraction: f64,
    /// Heel-to-ankle distance, fraction of the foot length.
    pub heel_to_ankle_fraction: f64,
    /// Toe length, fraction of the foot length.
    pub toe_length_fraction: f64,
    /// Toe mass, fraction of the foot mass.
    pub toe_mass_fraction: f64,
    /// Toe joint height above the sole.
    pub toe_joint_height_fraction: f64,
    /// Distance between the hip joint centres.
    pub hip_width_fraction: f64,
    /// Distance between the shoulder joint centres.
    pub shoulder_width_fraction: f64,
    /// Trunk depth (x).
    pub trunk_depth_fraction: f64,
    /// Trunk width (y).
    pub trunk_width_fraction: f64,
    /// Number of trunk links (10 in the paper; the joint table needs exactly 10).
    pub trunk_slices: usize,
}

/// The editable body file (`assets/body-deleva.toml`).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyTable {
    /// Segments by name: head, upper_trunk, middle_trunk, lower_trunk, upper_arm, forearm, hand,
    /// thigh, shank, foot.
    pub segments: BTreeMap<String, Segment>,
    /// Other dimensions.
    pub geometry: Geometry,
    /// Joint ranges in degrees by joint kind, for the normal (swing / arm) chain direction.
    pub joint_limits_deg: BTreeMap<String, [f64; 2]>,
}

/// The default body file, built into the binary.
pub const DEFAULT_BODY_TOML: &str = include_str!("../assets/body-deleva.toml");

impl BodyTable {
    /// Parses a body file; `name` is used in error messages.
    pub fn from_toml(text: &str, name: &str) -> Result<BodyTable> {
        let t: BodyTable =
            toml::from_str(text).map_err(|e| crate::error::toml_error(name, text, e))?;
        t.validate(name)?;
        Ok(t)
    }
    /// Reads a body file.
    pub fn load(path: &Path) -> Result<BodyTable> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
            path: path.display().to_string(),
            source: e,
        })?;
        BodyTable::from_toml(&text, &path.display().to_string())
    }
    /// The built-in de Leva table.
    pub fn default_table() -> BodyTable {
        BodyTable::from_toml(DEFAULT_BODY_TOML, "assets/body-deleva.toml")
            .expect("built-in body file is valid")
    }
    fn seg(&self, name: &str) -> Result<&Segment> {
        self.segments
            .get(name)
            .ok_or_else(|| Error::input(format!("segments.{name}"), "missing segment"))
    }
    fn limit(&self, kind: &str) -> Result<(f64, f64)> {
        let l = self
            .joint_limits_deg
            .get(kind)
            .ok_or_else(|| Error::input(format!("joint_limits_deg.{kind}"), "missing"))?;
        Ok((l[0].to_radians(), l[1].to_radians()))
    }
    fn validate(&self, name: &str) -> Result<()> {
        for s in [
            "head",
            "upper_trunk",
            "middle_trunk",
            "lower_trunk",
            "upper_arm",
            "forearm",
            "hand",
            "thigh",
            "shank",
            "foot",
        ] {
            let seg = self.seg(s).map_err(|e| Error::input(name, e.to_string()))?;
            for (f, v) in [
                ("mass_fraction", seg.mass_fraction),
                ("length_fraction", seg.length_fraction),
                ("com_fraction", seg.com_fraction),
            ] {
                if !(v.is_finite() && v > 0.0 && v < 1.0) {
                    return Err(Error::input(
                        format!("{name}: segments.{s}.{f}"),
                        format!("expected a fraction in (0, 1), got {v}"),
                    ));
                }
            }
            if seg.gyration.iter().any(|g| !(g.is_finite() && *g > 0.0)) {
                return Err(Error::input(
                    format!("{name}: segments.{s}.gyration"),
                    "expected three positive fractions",
                ));
            }
        }
        let g = &self.geometry;
        if g.trunk_slices != 10 {
            return Err(Error::input(
                format!("{name}: geometry.trunk_slices"),
                "the paper's joint table needs exactly 10 trunk links",
            ));
        }
        for (k, l) in &self.joint_limits_deg {
            if !(l[0] < l[1]) {
                return Err(Error::input(
                    format!("{name}: joint_limits_deg.{k}"),
                    "expected [lower, upper] with lower < upper",
                ));
            }
        }
        Ok(())
    }
}

/// Box inertia about its centre, kg·m².
fn box_inertia(m: f64, dx: f64, dy: f64, dz: f64) -> M3 {
    M3::diag(V3::new(
        m * (dy * dy + dz * dz) / 12.0,
        m * (dx * dx + dz * dz) / 12.0,
        m * (dx * dx + dy * dy) / 12.0,
    ))
}

/// Inertia from a segment's gyration radii about its CoM.
fn seg_inertia(m: f64, len: f64, gyr: [f64; 3]) -> M3 {
    M3::diag(V3::new(
        m * (gyr[0] * len).powi(2),
        m * (gyr[1] * len).powi(2),
        m * (gyr[2] * len).powi(2),
    ))
}

/// Builds the paper's 54-DOF humanoid from a body table, scaled to `mass_kg` and `height_m`,
/// with `actuator(number)` giving each joint's drive.
pub fn build_humanoid(
    table: &BodyTable,
    mass_kg: f64,
    height_m: f64,
    actuator: &dyn Fn(usize) -> Actuator,
) -> Result<Model> {
    if !(mass_kg.is_finite() && mass_kg > 1.0 && mass_kg < 500.0) {
        return Err(Error::input(
            "body.mass_kg",
            format!("expected 1 < mass < 500 kg, got {mass_kg}"),
        ));
    }
    if !(height_m.is_finite() && height_m > 0.3 && height_m < 3.0) {
        return Err(Error::input(
            "body.height_m",
            format!("expected 0.3 < height < 3 m, got {height_m}"),
        ));
    }
    let h = height_m;
    let g = &table.geometry;
    let seg = |n: &str| table.seg(n);
    let (head, ut, mt, lt) = (
        seg("head")?,
        seg("upper_trunk")?,
        seg("middle_trunk")?,
        seg("lower_trunk")?,
    );
    let (ua, fa, hand) = (seg("upper_arm")?, seg("forearm")?, seg("hand")?);
    let (thigh, shank, foot) = (seg("thigh")?, seg("shank")?, seg("foot")?);

    // Heights above the ground at q = 0.
    let z_ankle = g.ankle_height_fraction * h;
    let z_knee = z_ankle + shank.length_fraction * h;
    let z_hip = z_knee + thigh.length_fraction * h;
    let z_lumbar = z_hip + lt.length_fraction * h;
    let trunk_len = (mt.length_fraction + ut.length_fraction) * h;
    let z_neck = z_lumbar + trunk_len;
    let head_len = head.length_fraction * h;
    let hip_w = g.hip_width_fraction * h;
    let sh_w = g.shoulder_width_fraction * h;
    let foot_len = foot.length_fraction * h;
    let foot_w = g.foot_width_fraction * h;
    let x_heel = -g.heel_to_ankle_fraction * foot_len;
    let x_toe = x_heel + (1.0 - g.toe_length_fraction) * foot_len;
    let x_tip = x_heel + foot_len;
    let z_toe = g.toe_joint_height_fraction * h;
    let yc = hip_w / 2.0; // body centre line
    let m_foot = foot.mass_fraction * mass_kg;
    let m_toes = g.toe_mass_fraction * m_foot;
    let m_footb = m_foot - m_toes;
    let nsl = g.trunk_slices;
    let dz_slice = trunk_len / nsl as f64;
    let m_slice = (mt.mass_fraction + ut.mass_fraction) * mass_kg / nsl as f64;
    let (t_dx, t_dy) = (g.trunk_depth_fraction * h, g.trunk_width_fraction * h);

    // World position of every joint at q = 0, and the link each joint moves.
    struct J {
        name: &'static str,
        parent: Option<usize>,
        axis: Axis,
        pos: V3,
        kind: &'static str,
        role: Role,
    }
    let mut js: Vec<J> = Vec::with_capacity(NJ);
    let mut add = |name, parent: Option<usize>, axis, pos, kind, role| {
        js.push(J {
            name,
            parent,
            axis,
            pos,
            kind,
            role,
        })
    };
    use Axis::{X, Y, Z};
    use Role::*;
    let o = V3::ZERO;
    let p_toe_r = V3::new(x_toe, 0.0, z_toe);
    let p_ank_r = V3::new(0.0, 0.0, z_ankle);
    let p_knee_r = V3::new(0.0, 0.0, z_knee);
    let p_hip_r = V3::new(0.0, 0.0, z_hip);
    let p_hip_l = V3::new(0.0, hip_w, z_hip);
    let p_knee_l = V3::new(0.0, hip_w, z_knee);
    let p_ank_l = V3::new(0.0, hip_w, z_ankle);
    let p_toe_l = V3::new(x_toe, hip_w, z_toe);
    let p_lumb = V3::new(0.0, yc, z_lumbar);
    // 1-3 ground contact under the support ankle
    add("ground_roll", None, X, o, "ground", GroundContact);
    add("ground_pitch", Some(0), Y, o, "ground", GroundContact);
    add("ground_yaw", Some(1), Z, o, "ground", GroundContact);
    // 4-6 support toe joint (link 6 = support foot body)
    add("r_toe_pitch", Some(2), Y, p_toe_r, "toe", SupportLeg);
    add("r_toe_yaw", Some(3), Z, p_toe_r, "toe", SupportLeg);
    add("r_toe_roll", Some(4), X, p_toe_r, "toe", SupportLeg);
    // 7-9 support ankle (link 9 = shank)
    add(
        "r_ankle_pitch",
        Some(5),
        Y,
        p_ank_r,
        "ankle_pitch",
        SupportLeg,
    );
    add("r_ankle_yaw", Some(6), Z, p_ank_r, "ankle_yaw", SupportLeg);
    add(
        "r_ankle_roll",
        Some(7),
        X,
        p_ank_r,
        "ankle_roll",
        SupportLeg,
    );
    // 10-12 support knee (link 12 = thigh)
    add(
        "r_knee_pitch",
        Some(8),
        Y,
        p_knee_r,
        "knee_pitch",
        SupportLeg,
    );
    add("r_knee_yaw", Some(9), Z, p_knee_r, "knee_minor", SupportLeg);
    add(
        "r_knee_roll",
        Some(10),
        X,
        p_knee_r,
        "knee_minor",
        SupportLeg,
    );
    // 13-15 support hip (link 15 = pelvis)
    add("r_hip_pitch", Some(11), Y, p_hip_r, "hip_pitch", SupportLeg);
    add("r_hip_yaw", Some(12), Z, p_hip_r, "hip_yaw", SupportLeg);
    add("r_hip_roll", Some(13), X, p_hip_r, "hip_roll", SupportLeg);
    // 16-18 swing hip (link 18 = swing thigh)
    add("l_hip_roll", Some(14), X, p_hip_l, "hip_roll", SwingLeg);
    add("l_hip_yaw", Some(15), Z, p_hip_l, "hip_yaw", SwingLeg);
    add("l_hip_pitch", Some(16), Y, p_hip_l, "hip_pitch", SwingLeg);
    // 19-21 swing knee (link 21 = swing shank)
    add(
        "l_knee_pitch",
        Some(17),
        Y,
        p_knee_l,
        "knee_pitch",
        SwingLeg,
    );
    add("l_knee_yaw", Some(18), Z, p_knee_l, "knee_minor", SwingLeg);
    add("l_knee_roll", Some(19), X, p_knee_l, "knee_minor", SwingLeg);
    // 22-24 swing ankle (link 24 = swing foot body)
    add("l_ankle_roll", Some(20), X, p_ank_l, "ankle_roll", SwingLeg);
    add("l_ankle_yaw", Some(21), Z, p_ank_l, "ankle_yaw", SwingLeg);
    add(
        "l_ankle_pitch",
        Some(22),
        Y,
        p_ank_l,
        "ankle_pitch",
        SwingLeg,
    );
    // 25-27 swing toe joint (link 27 = swing toes)
    add("l_toe_roll", Some(23), X, p_toe_l, "toe", SwingLeg);
    add("l_toe_yaw", Some(24), Z, p_toe_l, "toe", SwingLeg);
    add("l_toe_pitch", Some(25), Y, p_toe_l, "toe", SwingLeg);
    // 28-30 lumbar (link 30 = first trunk link)
    add("lumbar_pitch", Some(14), Y, p_lumb, "lumbar", Trunk);
    add("lumbar_yaw", Some(27), Z, p_lumb, "lumbar", Trunk);
    add("lumbar_roll", Some(28), X, p_lumb, "lumbar", Trunk);
    // 31-48 nine 2-DOF trunk joints (pitch, roll)
    const TRUNK_NAMES: [(&str, &str); 9] = [
        ("trunk1_pitch", "trunk1_roll"),
        ("trunk2_pitch", "trunk2_roll"),
        ("trunk3_pitch", "trunk3_roll"),
        ("trunk4_pitch", "trunk4_roll"),
        ("trunk5_pitch", "trunk5_roll"),
        ("trunk6_pitch", "trunk6_roll"),
        ("trunk7_pitch", "trunk7_roll"),
        ("trunk8_pitch", "trunk8_roll"),
        ("trunk9_pitch", "trunk9_roll"),
    ];
    for (k, (np, nr)) in TRUNK_NAMES.iter().enumerate() {
        let z = z_lumbar + (k + 1) as f64 * dz_slice;
        let parent = 29 + 2 * k; // link 30, 32, ... (index 29, 31, ...)
        add(np, Some(parent), Y, V3::new(0.0, yc, z), "trunk", Trunk);
        add(nr, Some(parent + 1), X, V3::new(0.0, yc, z), "trunk", Trunk);
    }
    // 49-51 right arm, 52-54 left arm, both from the top trunk link (48)
    let p_sh_r = V3::new(0.0, yc - sh_w / 2.0, z_neck);
    let p_sh_l = V3::new(0.0, yc + sh_w / 2.0, z_neck);
    let p_el_r = p_sh_r - V3::new(0.0, 0.0, ua.length_fraction * h);
    let p_el_l = p_sh_l - V3::new(0.0, 0.0, ua.length_fraction * h);
    add(
        "r_shoulder_pitch",
        Some(47),
        Y,
        p_sh_r,
        "shoulder_pitch",
        Arm,
    );
    add("r_shoulder_roll", Some(48), X, p_sh_r, "shoulder_roll", Arm);
    add("r_elbow_pitch", Some(49), Y, p_el_r, "elbow", Arm);
    add(
        "l_shoulder_pitch",
        Some(47),
        Y,
        p_sh_l,
        "shoulder_pitch",
        Arm,
    );
    add("l_shoulder_roll", Some(51), X, p_sh_l, "shoulder_roll", Arm);
    add("l_elbow_pitch", Some(52), Y, p_el_l, "elbow", Arm);
    debug_assert_eq!(js.len(), NJ);

    // Links (world-frame CoM and inertia at q = 0, converted to the joint frame below).
    let mut links: Vec<Link> = (0..NJ)
        .map(|_| Link {
            name: String::new(),
            inertia: Inertia::ZERO,
            shape: None,
            sole_m: Vec::new(),
        })
        .collect();
    let mut set = |num: usize,
                   name: &str,
                   m: f64,
                   com_w: V3,
                   i_com: M3,
                   shape_w: Option<Shape>,
                   sole_w: Vec<V3>| {
        let origin = js[num - 1].pos;
        links[num - 1] = Link {
            name: name.to_string(),
            inertia: Inertia {
                mass_kg: m,
                com_m: com_w - origin,
                i_com,
            },
            shape: shape_w.map(|s| shift_shape(s, -origin)),
            sole_m: sole_w.into_iter().map(|p| p - origin).collect(),
        };
    };
    let sole = |x0: f64, x1: f64, y: f64| {
        vec![
            V3::new(x0, y - foot_w / 2.0, 0.0),
            V3::new(x1, y - foot_w / 2.0, 0.0),
            V3::new(x1, y + foot_w / 2.0, 0.0),
            V3::new(x0, y + foot_w / 2.0, 0.0),
        ]
    };
    let toe_h = 2.0 * z_toe;
    let foot_h = z_ankle * 1.3;
    let toes_inertia = box_inertia(m_toes, x_tip - x_toe, foot_w, toe_h);
    let footb_inertia = seg_inertia(m_footb, foot_len, foot.gyration);
    for (side, y, n_toes, n_foot) in [("r", 0.0, 3usize, 6usize), ("l", hip_w, 27, 24)] {
        let toes_c = V3::new((x_toe + x_tip) / 2.0, y, z_toe);
        let foot_c = V3::new(x_heel + foot.com_fraction * foot_len, y, foot_h * 0.45);
        set(
            n_toes,
            &format!("toes_{side}"),
            m_toes,
            toes_c,
            toes_inertia,
            Some(Shape::Box {
                center_m: toes_c,
                half_m: V3::new((x_tip - x_toe) / 2.0, foot_w / 2.0, z_toe),
            }),
            sole(x_toe, x_tip, y),
        );
        set(
            n_foot,
            &format!("foot_{side}"),
            m_footb,
            foot_c,
            footb_inertia,
            Some(Shape::Box {
                center_m: V3::new((x_heel + x_toe) / 2.0, y, foot_h / 2.0),
                half_m: V3::new((x_toe - x_heel) / 2.0, foot_w / 2.0, foot_h / 2.0),
            }),
            sole(x_heel, x_toe, y),
        );
    }
    let rad = |f: f64| f * h;
    for (side, y, n_shank, n_thigh) in [("r", 0.0, 9usize, 12usize), ("l", hip_w, 21, 18)] {
        let m = shank.mass_fraction * mass_kg;
        let len = shank.length_fraction * h;
        let com = V3::new(0.0, y, z_knee - shank.com_fraction * len);
        set(
            n_shank,
            &format!("shank_{side}"),
            m,
            com,
            seg_inertia(m, len, shank.gyration),
            Some(Shape::Capsule {
                a_m: V3::new(0.0, y, z_ankle),
                b_m: V3::new(0.0, y, z_knee),
                radius_m: rad(0.025),
            }),
            vec![],
        );
        let m = thigh.mass_fraction * mass_kg;
        let len = thigh.length_fraction * h;
        let com = V3::new(0.0, y, z_hip - thigh.com_fraction * len);
        set(
            n_thigh,
            &format!("thigh_{side}"),
            m,
            com,
            seg_inertia(m, len, thigh.gyration),
            Some(Shape::Capsule {
                a_m: V3::new(0.0, y, z_knee),
                b_m: V3::new(0.0, y, z_hip),
                radius_m: rad(0.035),
            }),
            vec![],
        );
    }
    {
        let m = lt.mass_fraction * mass_kg;
        let len = lt.length_fraction * h;
        let com = V3::new(0.0, yc, z_lumbar - lt.com_fraction * len);
        set(
            15,
            "pelvis",
            m,
            com,
            seg_inertia(m, len, lt.gyration),
            Some(Shape::Box {
                center_m: V3::new(0.0, yc, (z_hip + z_lumbar) / 2.0),
                half_m: V3::new(t_dx / 2.0, (hip_w + rad(0.06)) / 2.0, len / 2.0),
            }),
            vec![],
        );
    }
    for k in 0..nsl {
        let num = 30 + 2 * k;
        let z0 = z_lumbar + k as f64 * dz_slice;
        let com = V3::new(0.0, yc, z0 + dz_slice / 2.0);
        let i_box = box_inertia(m_slice, t_dx, t_dy, dz_slice);
        let shape = Some(Shape::Box {
            center_m: com,
            half_m: V3::new(t_dx / 2.0, t_dy / 2.0, dz_slice / 2.0),
        });
        if k + 1 < nsl {
            set(
                num,
                &format!("trunk{}", k + 1),
                m_slice,
                com,
                i_box,
                shape,
                vec![],
            );
        } else {
            // The top trunk link also carries the head and neck.
            let mh = head.mass_fraction * mass_kg;
            let head_c = V3::new(0.0, yc, z_neck + (1.0 - head.com_fraction) * head_len);
            let a = Inertia {
                mass_kg: m_slice,
                com_m: com,
                i_com: i_box,
            };
            let b = Inertia {
                mass_kg: mh,
                com_m: head_c,
                i_com: seg_inertia(mh, head_len, head.gyration),
            };
            let c = a.plus(&b);
            let head_shape = Shape::Capsule {
                a_m: V3::new(0.0, yc, z_neck + 0.3 * head_len),
                b_m: V3::new(0.0, yc, z_neck + 0.75 * head_len),
                radius_m: 0.25 * head_len,
            };
            set(
                num,
                "trunk10_head",
                c.mass_kg,
                c.com_m,
                c.i_com,
                Some(head_shape),
                vec![],
            );
        }
    }
    for (side, p_sh, p_el, n_ua, n_fa) in [
        ("r", p_sh_r, p_el_r, 50usize, 51usize),
        ("l", p_sh_l, p_el_l, 53, 54),
    ] {
        let m = ua.mass_fraction * mass_kg;
        let len = ua.length_fraction * h;
        set(
            n_ua,
            &format!("upper_arm_{side}"),
            m,
            p_sh - V3::new(0.0, 0.0, ua.com_fraction * len),
            seg_inertia(m, len, ua.gyration),
            Some(Shape::Capsule {
                a_m: p_sh,
                b_m: p_el,
                radius_m: rad(0.022),
            }),
            vec![],
        );
        // Forearm and hand as one link.
        let (mf, lf) = (fa.mass_fraction * mass_kg, fa.length_fraction * h);
        let (mh, lh) = (hand.mass_fraction * mass_kg, hand.length_fraction * h);
        let a = Inertia {
            mass_kg: mf,
            com_m: p_el - V3::new(0.0, 0.0, fa.com_fraction * lf),
            i_com: seg_inertia(mf, lf, fa.gyration),
        };
        let b = Inertia {
            mass_kg: mh,
            com_m: p_el - V3::new(0.0, 0.0, lf + hand.com_fraction * lh),
            i_com: seg_inertia(mh, lh, hand.gyration),
        };
        let c = a.plus(&b);
        set(
            n_fa,
            &format!("forearm_hand_{side}"),
            c.mass_kg,
            c.com_m,
            c.i_com,
            Some(Shape::Capsule {
                a_m: p_el,
                b_m: p_el - V3::new(0.0, 0.0, lf + lh),
                radius_m: rad(0.018),
            }),
            vec![],
        );
    }
    for (i, l) in links.iter_mut().enumerate() {
        if l.name.is_empty() {
            l.name = format!("fict{:02}", i + 1);
        }
    }

    let mut joints = Vec::with_capacity(NJ);
    for (i, j) in js.iter().enumerate() {
        let parent_pos = j.parent.map(|p| js[p].pos).unwrap_or(V3::ZERO);
        let (lo, hi) = table.limit(j.kind)?;
        // The support leg's chain is reversed: its angle is minus the anatomical one.
        let limits_rad = if j.role == Role::SupportLeg {
            (-hi, -lo)
        } else {
            (lo, hi)
        };
        let number = i + 1;
        joints.push(Joint {
            number,
            name: format!("j{number:02}_{}", j.name),
            parent: j.parent,
            axis: j.axis,
            placement: Se3::translation(j.pos - parent_pos),
            limits_rad,
            role: j.role,
            actuator: if j.role == Role::GroundContact {
                Actuator::None
            } else {
                actuator(number)
            },
        });
    }
    Model::from_parts(joints, links)
}

/// The paper's humanoid with the built-in body table, 75 kg, 1.75 m, ideal-torque actuators.
pub fn paper_humanoid() -> Model {
    build_humanoid(&BodyTable::default_table(), 75.0, 1.75, &|_| {
        Actuator::Ideal
    })
    .expect("built-in humanoid is valid")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn humanoid_shape_and_mass() {
        let m = paper_humanoid();
        assert_eq!(m.nv(), NJ);
        assert!((m.total_mass_kg - 75.0).abs() < 1e-9, "{}", m.total_mass_kg);
        for (i, j) in m.joints.iter().enumerate() {
            assert_eq!(j.number, i + 1);
            assert!(j.name.starts_with(&format!("j{:02}_", i + 1)));
        }
        // Fictitious links: the ones inside multi-DOF joints.
        let massive: Vec<usize> = (0..NJ).filter(|&i| !m.massless[i]).map(|i| i + 1).collect();
        assert_eq!(
            massive,
            vec![
                3, 6, 9, 12, 15, 18, 21, 24, 27, 30, 32, 34, 36, 38, 40, 42, 44, 46, 48, 50, 51,
                53, 54
            ]
        );
        assert_eq!(m.joints[27].parent, Some(14));
        assert_eq!(m.joints[48].parent, Some(47));
        assert_eq!(m.joints[51].parent, Some(47));
    }

    #[test]
    fn bad_body_file_names_the_field() {
        let bad = DEFAULT_BODY_TOML.replace("mass_fraction = 0.1416", "mass_fraction = 1.5");
        let e = BodyTable::from_toml(&bad, "body.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("segments.thigh.mass_fraction"), "{e}");
        let bad = DEFAULT_BODY_TOML.replace("trunk_slices = 10", "trunk_slices = 10\nbogus = 1");
        let e = BodyTable::from_toml(&bad, "body.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("body.toml") && e.contains("bogus"), "{e}");
    }
}
