//! Any humanoid (issue 23): the joint-role map of an imported URDF, and the tree re-rooted at a
//! sole ([`reroot`]).
//!
//! The map is a TOML file beside the URDF (serde, unknown keys refused):
//!
//! ```toml
//! perturbed = ["leg_right_2_joint", "-leg_left_2_joint"]   # joints offset at t = 0
//! table1 = [["leg_right_5_joint", "leg_left_5_joint"]]       # rows of Table 1 (ZMP regulator)
//! table2 = [["leg_right_5_joint"]]                           # rows of Table 2 (local PID)
//! fuzzy = ["leg_right_5_joint"]                              # fuzzy-regulated joints
//! arms = ["arm_left_1_joint"]                                # role Arm (the rest: Trunk)
//!
//! [legs.right]            # and [legs.left]
//! hip_yaw = "leg_right_1_joint"    # optional
//! hip_roll = "leg_right_2_joint"
//! hip_pitch = "leg_right_3_joint"
//! knee = "leg_right_4_joint"
//! ankle_pitch = "leg_right_5_joint"
//! ankle_roll = "leg_right_6_joint"
//! other = []                       # further joints of the leg (toes, …): role only
//! sole = "right_sole_link"         # the URDF link of the sole
//! sole_polygon_m = [[-0.1, -0.06], [0.11, -0.06], [0.11, 0.07], [-0.1, 0.07]]  # optional
//!
//! [trunk]
//! zmp_x = "torso_2_joint"   # the compensator of the ZMP's x (the semi-inverse method's pitch)
//! zmp_y = "torso_1_joint"   # and of its y
//! ```
//!
//! A joint is its URDF name; a leading `-` says the role's positive direction is the joint's
//! negative one (the sign, ±1). The sole polygon (x, y, m) is in the ground frame under the sole
//! link's origin at the standing pose (q = 0; x forward, y left as the root link's axes), counter-
//! clockwise; without it, the convex hull of the lowest points (within 5 mm) of the sole body's
//! collision boxes, spheres and cylinders at q = 0, projected on the ground (meshes are not
//! loaded: a mesh-only foot needs the polygon). The structural roles (the legs' slots, `other`,
//! the two compensators, `arms`) take each joint at most once; the sets (`perturbed`, the table
//! rows, `fuzzy`) name joints that have a role already.

mod reroot;

pub use reroot::{JointSource, Rerooted, reroot};

/// A named posture of an SRDF (`<group_state name="…">`, e.g. Talos's `half_sitting`): each
/// single-valued `<joint name value>` in URDF angles, rad (a multi-valued one, the floating base's
/// `root_joint`, is left out). Errors name the file, the line and what was expected.
pub fn srdf_posture(text: &str, file: &str, state: &str) -> Result<Vec<(String, f64)>> {
    let doc = roxmltree::Document::parse(text)
        .map_err(|e| Error::input(format!("{file}:{}", e.pos().row), e.to_string()))?;
    let line = |n: roxmltree::Node| format!("{file}:{}", doc.text_pos_at(n.range().start).row);
    let gs = doc
        .root_element()
        .children()
        .find(|n| n.has_tag_name("group_state") && n.attribute("name") == Some(state))
        .ok_or_else(|| {
            let names: Vec<&str> = doc
                .root_element()
                .children()
                .filter(|n| n.has_tag_name("group_state"))
                .filter_map(|n| n.attribute("name"))
                .collect();
            Error::input(
                file,
                format!(
                    "no <group_state name=\"{state}\">; the file has: {}",
                    if names.is_empty() {
                        "none".to_string()
                    } else {
                        names.join(", ")
                    }
                ),
            )
        })?;
    let mut out = Vec::new();
    for j in gs.children().filter(|n| n.has_tag_name("joint")) {
        let (Some(name), Some(value)) = (j.attribute("name"), j.attribute("value")) else {
            return Err(Error::input(line(j), "<joint>: expected name and value"));
        };
        let vals: Vec<&str> = value.split_whitespace().collect();
        if vals.len() != 1 {
            continue;
        }
        let v: f64 = vals[0].parse().map_err(|_| {
            Error::input(
                line(j),
                format!("<joint name=\"{name}\">: value `{value}` is not a number"),
            )
        })?;
        if !v.is_finite() {
            return Err(Error::input(
                line(j),
                format!("<joint name=\"{name}\">: value is not finite"),
            ));
        }
        out.push((name.to_string(), v));
    }
    Ok(out)
}

use crate::dynamics::{Data, forward_kinematics};
use crate::error::{Error, Result};
use crate::model::Role;
use crate::spatial::{Se3, V3};
use crate::urdf::{Imported, convex_hull};
use serde::Deserialize;
use std::collections::HashMap;
use toml::Spanned;

type Name = Spanned<String>;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LegFile {
    #[serde(default)]
    hip_yaw: Option<Name>,
    hip_roll: Name,
    hip_pitch: Name,
    knee: Name,
    ankle_pitch: Name,
    ankle_roll: Name,
    #[serde(default)]
    other: Vec<Name>,
    sole: Name,
    #[serde(default)]
    sole_polygon_m: Option<Spanned<Vec<[f64; 2]>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LegsFile {
    right: LegFile,
    left: LegFile,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TrunkFile {
    zmp_x: Name,
    zmp_y: Name,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MapFile {
    #[serde(default)]
    perturbed: Vec<Name>,
    #[serde(default)]
    table1: Vec<Vec<Name>>,
    #[serde(default)]
    table2: Vec<Vec<Name>>,
    #[serde(default)]
    fuzzy: Vec<Name>,
    #[serde(default)]
    arms: Vec<Name>,
    legs: LegsFile,
    trunk: TrunkFile,
}

/// A joint of the imported model with the map's sign.
#[derive(Clone, Debug, PartialEq)]
pub struct SignedJoint {
    /// The URDF joint name.
    pub name: String,
    /// The imported model's joint index.
    pub index: usize,
    /// +1, or −1 where the role's positive direction is the joint's negative one.
    pub sign: f64,
}

/// One leg of the map.
#[derive(Clone, Debug, PartialEq)]
pub struct LegMap {
    /// Hip yaw, if the leg has one.
    pub hip_yaw: Option<SignedJoint>,
    /// Hip roll.
    pub hip_roll: SignedJoint,
    /// Hip pitch.
    pub hip_pitch: SignedJoint,
    /// Knee.
    pub knee: SignedJoint,
    /// Ankle pitch.
    pub ankle_pitch: SignedJoint,
    /// Ankle roll.
    pub ankle_roll: SignedJoint,
    /// Further joints of the leg.
    pub other: Vec<SignedJoint>,
    /// The URDF link of the sole.
    pub sole_link: String,
    /// The sole polygon (x, y), m, counter-clockwise, in the ground frame under the sole link's
    /// origin at q = 0.
    pub sole_polygon_m: Vec<[f64; 2]>,
    /// `true` when the polygon came from the collision geometry, not the map.
    pub polygon_from_geometry: bool,
}

impl LegMap {
    /// Every joint of the leg.
    pub fn joints(&self) -> impl Iterator<Item = &SignedJoint> {
        self.hip_yaw
            .iter()
            .chain([
                &self.hip_roll,
                &self.hip_pitch,
                &self.knee,
                &self.ankle_pitch,
                &self.ankle_roll,
            ])
            .chain(self.other.iter())
    }
}

/// The joint-role map, checked against an imported model.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotMap {
    /// The map file's name (for messages).
    pub file: String,
    /// The right leg.
    pub right: LegMap,
    /// The left leg.
    pub left: LegMap,
    /// The trunk compensator of the ZMP's x.
    pub zmp_x: SignedJoint,
    /// The trunk compensator of the ZMP's y.
    pub zmp_y: SignedJoint,
    /// Perturbed joints.
    pub perturbed: Vec<SignedJoint>,
    /// Table 1's rows.
    pub table1: Vec<Vec<SignedJoint>>,
    /// Table 2's rows.
    pub table2: Vec<Vec<SignedJoint>>,
    /// Fuzzy-regulated joints.
    pub fuzzy: Vec<SignedJoint>,
    /// Arm joints (role Arm).
    pub arms: Vec<SignedJoint>,
}

/// 1-based line of a byte offset.
fn line_of(text: &str, at: usize) -> usize {
    text[..at.min(text.len())].matches('\n').count() + 1
}

struct Checker<'a> {
    file: &'a str,
    text: &'a str,
    imp: &'a Imported,
    urdf: String,
    roles: HashMap<usize, (String, usize)>,
}

impl Checker<'_> {
    fn err(&self, span: std::ops::Range<usize>, key: &str, msg: String) -> Error {
        Error::input(
            format!("{}:{}: {key}", self.file, line_of(self.text, span.start)),
            msg,
        )
    }

    fn joint(&self, n: &Name, key: &str) -> Result<SignedJoint> {
        let raw = n.get_ref().trim();
        let (sign, name) = match raw.strip_prefix('-') {
            Some(s) => (-1.0, s.trim()),
            None => (1.0, raw),
        };
        match self.imp.joint_index(name) {
            Some(index) => Ok(SignedJoint {
                name: name.to_string(),
                index,
                sign,
            }),
            None => {
                let why = if self.imp.mimic.iter().any(|m| m.joint == name) {
                    "is a mimic joint, locked at its offset"
                } else if self.imp.merged.iter().any(|m| m.name == name) {
                    "is a fixed joint (merged into its parent link)"
                } else {
                    "is not a joint of"
                };
                let msg = if why == "is not a joint of" {
                    format!(
                        "joint `{name}` is not a joint of {}; expected one of its revolute or continuous joints",
                        self.urdf
                    )
                } else {
                    format!(
                        "joint `{name}` {why} in {}; expected a revolute or continuous joint",
                        self.urdf
                    )
                };
                Err(self.err(n.span(), key, msg))
            }
        }
    }

    /// A joint taking a structural role (at most one per joint).
    fn role(&mut self, n: &Name, key: &str) -> Result<SignedJoint> {
        let j = self.joint(n, key)?;
        let line = line_of(self.text, n.span().start);
        if let Some((k, l)) = self.roles.get(&j.index) {
            return Err(self.err(
                n.span(),
                key,
                format!(
                    "joint `{}` already has the role `{k}` (line {l}); expected one role per joint",
                    j.name
                ),
            ));
        }
        self.roles.insert(j.index, (key.to_string(), line));
        Ok(j)
    }

    fn set(&self, names: &[Name], key: &str) -> Result<Vec<SignedJoint>> {
        let mut out: Vec<SignedJoint> = Vec::new();
        for (i, n) in names.iter().enumerate() {
            let k = format!("{key}[{i}]");
            let j = self.joint(n, &k)?;
            if out.iter().any(|o| o.index == j.index) {
                return Err(self.err(
                    n.span(),
                    &k,
                    format!(
                        "joint `{}` is listed twice; expected each joint once",
                        j.name
                    ),
                ));
            }
            out.push(j);
        }
        Ok(out)
    }

    fn leg(&mut self, l: &LegFile, side: &str) -> Result<LegMap> {
        let k = |s: &str| format!("legs.{side}.{s}");
        let hip_yaw = match &l.hip_yaw {
            Some(n) => Some(self.role(n, &k("hip_yaw"))?),
            None => None,
        };
        let hip_roll = self.role(&l.hip_roll, &k("hip_roll"))?;
        let hip_pitch = self.role(&l.hip_pitch, &k("hip_pitch"))?;
        let knee = self.role(&l.knee, &k("knee"))?;
        let ankle_pitch = self.role(&l.ankle_pitch, &k("ankle_pitch"))?;
        let ankle_roll = self.role(&l.ankle_roll, &k("ankle_roll"))?;
        let mut other = Vec::new();
        for (i, n) in l.other.iter().enumerate() {
            other.push(self.role(n, &format!("{}[{i}]", k("other")))?);
        }
        let sole_link = l.sole.get_ref().trim().to_string();
        if !self.imp.link_frames.contains_key(&sole_link) {
            return Err(self.err(
                l.sole.span(),
                &k("sole"),
                format!(
                    "link `{sole_link}` is not a link of {}; expected the URDF link of the sole",
                    self.urdf
                ),
            ));
        }
        let (sole_polygon_m, polygon_from_geometry) = match &l.sole_polygon_m {
            Some(p) => {
                let pts = p.get_ref().clone();
                if pts.len() < 3 || pts.iter().flatten().any(|x| !x.is_finite()) {
                    return Err(self.err(
                        p.span(),
                        &k("sole_polygon_m"),
                        "expected at least three finite [x, y] points, m".into(),
                    ));
                }
                (pts, false)
            }
            None => match sole_polygon_from_geometry(self.imp, &sole_link) {
                Some(p) => (p, true),
                None => {
                    return Err(self.err(
                        l.sole.span(),
                        &k("sole"),
                        format!(
                            "link `{sole_link}` has no collision box, sphere or cylinder (meshes are not loaded) and the map gives no `sole_polygon_m`; expected one of them"
                        ),
                    ));
                }
            },
        };
        Ok(LegMap {
            hip_yaw,
            hip_roll,
            hip_pitch,
            knee,
            ankle_pitch,
            ankle_roll,
            other,
            sole_link,
            sole_polygon_m,
            polygon_from_geometry,
        })
    }
}

impl RobotMap {
    /// Parses a map and checks it against `imp`; errors name `file`, the line and the key.
    pub fn parse(text: &str, file: &str, imp: &Imported) -> Result<RobotMap> {
        let raw: MapFile =
            toml::from_str(text).map_err(|e| crate::error::toml_error(file, text, e))?;
        let mut c = Checker {
            file,
            text,
            imp,
            urdf: imp.file.clone(),
            roles: HashMap::new(),
        };
        let right = c.leg(&raw.legs.right, "right")?;
        let left = c.leg(&raw.legs.left, "left")?;
        if right.sole_link == left.sole_link {
            return Err(c.err(
                raw.legs.left.sole.span(),
                "legs.left.sole",
                format!(
                    "link `{}` is also the right sole; expected two soles",
                    left.sole_link
                ),
            ));
        }
        let zmp_x = c.role(&raw.trunk.zmp_x, "trunk.zmp_x")?;
        let zmp_y = c.role(&raw.trunk.zmp_y, "trunk.zmp_y")?;
        let mut arms = Vec::new();
        for (i, n) in raw.arms.iter().enumerate() {
            arms.push(c.role(n, &format!("arms[{i}]"))?);
        }
        let rows = |rows: &[Vec<Name>], key: &str| -> Result<Vec<Vec<SignedJoint>>> {
            rows.iter()
                .enumerate()
                .map(|(i, r)| c.set(r, &format!("{key}[{i}]")))
                .collect()
        };
        let table1 = rows(&raw.table1, "table1")?;
        let table2 = rows(&raw.table2, "table2")?;
        Ok(RobotMap {
            file: file.to_string(),
            perturbed: c.set(&raw.perturbed, "perturbed")?,
            fuzzy: c.set(&raw.fuzzy, "fuzzy")?,
            table1,
            table2,
            right,
            left,
            zmp_x,
            zmp_y,
            arms,
        })
    }

    /// Reads and checks a map file.
    pub fn load(path: &std::path::Path, imp: &Imported) -> Result<RobotMap> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
            path: path.display().to_string(),
            source: e,
        })?;
        RobotMap::parse(&text, &path.display().to_string(), imp)
    }

    /// The leg whose sole is `link`.
    pub fn leg_of_sole(&self, link: &str) -> Option<&LegMap> {
        [&self.right, &self.left]
            .into_iter()
            .find(|l| l.sole_link == link)
    }

    /// The role of each imported joint: the legs' joints `SwingLeg` (which leg supports is
    /// decided by re-rooting), `arms` `Arm`, the rest `Trunk`.
    pub fn roles(&self, nv: usize) -> Vec<Role> {
        let mut r = vec![Role::Trunk; nv];
        for j in self.right.joints().chain(self.left.joints()) {
            r[j.index] = Role::SwingLeg;
        }
        for j in &self.arms {
            r[j.index] = Role::Arm;
        }
        r
    }

    /// The structural role of an imported joint as the map's key (`legs.right.knee`, …).
    pub fn role_name(&self, index: usize) -> Option<String> {
        for (side, l) in [("right", &self.right), ("left", &self.left)] {
            let slots = [
                ("hip_yaw", l.hip_yaw.as_ref()),
                ("hip_roll", Some(&l.hip_roll)),
                ("hip_pitch", Some(&l.hip_pitch)),
                ("knee", Some(&l.knee)),
                ("ankle_pitch", Some(&l.ankle_pitch)),
                ("ankle_roll", Some(&l.ankle_roll)),
            ];
            for (k, j) in slots {
                if let Some(j) = j
                    && j.index == index
                {
                    return Some(format!("legs.{side}.{k}{}", sign_tag(j.sign)));
                }
            }
            if let Some(j) = l.other.iter().find(|j| j.index == index) {
                return Some(format!("legs.{side}.other{}", sign_tag(j.sign)));
            }
        }
        for (k, j) in [("trunk.zmp_x", &self.zmp_x), ("trunk.zmp_y", &self.zmp_y)] {
            if j.index == index {
                return Some(format!("{k}{}", sign_tag(j.sign)));
            }
        }
        if self.arms.iter().any(|j| j.index == index) {
            return Some("arms".into());
        }
        None
    }
}

fn sign_tag(s: f64) -> &'static str {
    if s < 0.0 { " (−)" } else { "" }
}

/// The world (root-frame) pose of every body at q = 0: index n is the root.
fn standing_poses(imp: &Imported) -> Vec<Se3> {
    let m = &imp.model;
    let mut d = Data::new(m);
    forward_kinematics(m, &mut d, &vec![0.0; m.nv()]);
    let mut out = d.o_m_i.clone();
    out.push(Se3::IDENTITY);
    out
}

/// The lowest points (within 5 mm) of the collision boxes, spheres and cylinders of the body
/// carrying `link`, at q = 0, in the root frame; `None` when it has none of them.
pub fn sole_contact_points(imp: &Imported, link: &str) -> Option<Vec<V3>> {
    let body = imp.body_of(link)?;
    let poses = standing_poses(imp);
    let x = poses[body.unwrap_or(imp.model.nv())];
    let mut pts = Vec::new();
    for g in imp.body_geometry(body).iter().filter(|g| g.collision) {
        if let Some(p) = g.support_points(&x.r) {
            pts.extend(p.into_iter().map(|p| x.point(p)));
        }
    }
    if pts.is_empty() {
        return None;
    }
    let zmin = pts.iter().map(|p| p.z).fold(f64::INFINITY, f64::min);
    pts.retain(|p| p.z <= zmin + 0.005);
    Some(pts)
}

/// The sole polygon from the collision geometry (see the module documentation), in the ground
/// frame under the sole link's origin; `None` without boxes, spheres or cylinders.
pub fn sole_polygon_from_geometry(imp: &Imported, link: &str) -> Option<Vec<[f64; 2]>> {
    let pts = sole_contact_points(imp, link)?;
    let lf = imp.link_frames.get(link)?;
    let poses = standing_poses(imp);
    let o = poses[lf.body.unwrap_or(imp.model.nv())]
        .compose(&lf.in_body)
        .p;
    let hull = convex_hull(pts.iter().map(|p| [p.x - o.x, p.y - o.y]).collect());
    (hull.len() >= 3).then_some(hull)
}

#[cfg(test)]
mod tests;
