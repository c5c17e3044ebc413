//! The general URDF importer (issue 23): any robot's URDF as a halfstep [`Model`].
//!
//! What it does with the file:
//! - **Fixed joints are merged** into their parent link: mass, CoM and inertia combined with the
//!   parallel-axis theorem ([`Inertia::plus`]); the merged link's frame is kept
//!   ([`Imported::link_frames`]) for geometry and soles.
//! - **Any joint axis**: halfstep's joints turn about x, y or z of their frame, so the joint frame
//!   is rotated: placement' = placement · R, R mapping the unit axis e_k (k the axis' largest
//!   component) onto ±a (a the normalised URDF axis, the sign making R the smaller rotation). The
//!   child link's inertia, geometry and its children's placements are expressed in the rotated
//!   frame. Where a = −e_k the model's angle is minus the URDF's: [`ImportedJoint::sign`]. An axis
//!   within 1e-12 of a unit axis is taken as that axis (R = I).
//! - **Any element order**; the root is the one link that is no joint's child. Errors (one line,
//!   `file:line: <element> `name`: what was expected`): two roots, a loop, a link with two
//!   parents, a joint naming a missing link, a zero axis, prismatic/floating/planar joints.
//! - **The root link** (the pelvis or base link) has no joint in a [`Model`]: the imported
//!   model is fixed-base, the root welded to the world at the identity, and the root's merged
//!   inertia is kept in [`Imported::root_inertia`] (it enters the dynamics once the tree is
//!   re-rooted at a sole, `robot::reroot`). [`Imported::total_mass_kg`] counts it.
//! - **Mimic joints are locked** at their offset (q = offset, the master at zero): they become
//!   fixed joints and are merged; listed in [`Imported::mimic`].
//! - **Joint order**: the URDF's document order of the movable joints, except that a joint is
//!   moved after its parent joint where the file lists it earlier ([`Imported::urdf_order`]
//!   is the document order).
//! - Limits: `<limit>` of a revolute joint (±π when absent), ±∞ for a continuous joint; both
//!   negated and swapped where `sign` is −1.

use super::geometry::Geometry;
pub use super::parse::resolve_package;
use super::parse::{Kind, RawJoint, RawLink, inertial, link_geometry, read_joint};
use crate::error::{Error, Result};
use crate::model::{Actuator, Joint, Link, Model, Role};
use crate::spatial::{Axis, Inertia, M3, Se3, V3};
use roxmltree::Node;
use std::collections::HashMap;
use std::path::PathBuf;

/// Where `package://NAME/…` is looked up, and where relative mesh paths start.
#[derive(Clone, Debug, Default)]
pub struct ImportOptions {
    /// Directories searched first, in order: `DIR/NAME` is the package, or `DIR` itself when its
    /// last component is `NAME`.
    pub package_path: Vec<PathBuf>,
    /// Search `ROS_PACKAGE_PATH` (colon-separated) after `package_path`.
    pub ros_package_path: bool,
    /// The URDF's folder: relative mesh paths are resolved against it, and its ancestors are
    /// searched last for a folder named `NAME` (how example-robot-data lays its files out).
    pub base_dir: Option<PathBuf>,
    /// Movable joints locked (made fixed and merged) at an angle: (URDF joint name, rad), e.g.
    /// a robot's head or grippers at its SRDF posture (`model.lock`). A name the URDF lacks is
    /// an error.
    pub locked: Vec<(String, f64)>,
}

/// One movable joint of the imported model (same index as the model's joint).
#[derive(Clone, Debug)]
pub struct ImportedJoint {
    /// The URDF joint name.
    pub name: String,
    /// Line of its `<joint>` element.
    pub line: usize,
    /// The URDF axis, normalised, in the URDF joint frame.
    pub urdf_axis: V3,
    /// +1, or −1 where the model's angle is minus the URDF's (axis along −e_k).
    pub sign: f64,
    /// R: the rotation from the model's joint frame to the URDF joint frame.
    pub rotation: M3,
    /// `continuous` (no limits) rather than `revolute`.
    pub continuous: bool,
}

/// A fixed joint merged away (or a mimic joint locked and merged).
#[derive(Clone, Debug)]
pub struct MergedJoint {
    /// The URDF joint name.
    pub name: String,
    /// The child link that was merged.
    pub child_link: String,
    /// The URDF link name of the model link it was merged into.
    pub into: String,
}

/// A `<mimic>` joint, locked at its offset.
#[derive(Clone, Debug)]
pub struct MimicLock {
    /// The mimic joint.
    pub joint: String,
    /// The joint it would follow.
    pub master: String,
    /// q = multiplier · q_master + offset.
    pub multiplier: f64,
    /// The angle it is locked at, rad.
    pub offset_rad: f64,
}

/// Where a URDF link went: the model link that carries it and its frame there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkFrame {
    /// The model link index; `None` for the root body.
    pub body: Option<usize>,
    /// The URDF link's frame in that body's frame.
    pub in_body: Se3,
}

/// A URDF as a halfstep model, with what the import did.
#[derive(Clone, Debug)]
pub struct Imported {
    /// The file name used in messages.
    pub file: String,
    /// `<robot name>`.
    pub robot_name: String,
    /// The fixed-base model (the root welded to the world at the identity; the root's mass is
    /// not in it, see [`Imported::root_inertia`]). Link names are the URDF link names of the
    /// bodies; joint names the URDF joint names. Roles `Trunk`, actuators `Ideal`.
    pub model: Model,
    /// The root link's name.
    pub root_link: String,
    /// The root body's inertia (the root link with its merged fixed children) in the root frame.
    pub root_inertia: Inertia,
    /// Per model joint: its URDF data.
    pub joints: Vec<ImportedJoint>,
    /// The model joint indices in the URDF's document order.
    pub urdf_order: Vec<usize>,
    /// Every URDF link's body and frame.
    pub link_frames: HashMap<String, LinkFrame>,
    /// Collision and visual geometry of each model link (by index), in its frame.
    pub geometry: Vec<Vec<Geometry>>,
    /// Geometry of the root body, in the root frame.
    pub root_geometry: Vec<Geometry>,
    /// Fixed (and locked mimic) joints merged, in document order.
    pub merged: Vec<MergedJoint>,
    /// Mimic joints locked at their offset.
    pub mimic: Vec<MimicLock>,
    /// Line of each `<link>` element.
    pub link_lines: HashMap<String, usize>,
}

impl Imported {
    /// Total mass including the root body, kg.
    pub fn total_mass_kg(&self) -> f64 {
        self.model.total_mass_kg + self.root_inertia.mass_kg
    }
    /// The model joint index of a URDF joint name (movable joints only).
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }
    /// The body (model link index, `None` = root) of a URDF link name.
    pub fn body_of(&self, link: &str) -> Option<Option<usize>> {
        self.link_frames.get(link).map(|f| f.body)
    }
    /// The geometry of a body (`None` = root).
    pub fn body_geometry(&self, body: Option<usize>) -> &[Geometry] {
        match body {
            Some(i) => &self.geometry[i],
            None => &self.root_geometry,
        }
    }
    /// The URDF name of a body.
    pub fn body_name(&self, body: Option<usize>) -> &str {
        match body {
            Some(i) => &self.model.links[i].name,
            None => &self.root_link,
        }
    }
}

/// The model axis e_k, the sign and R (R e_k = sign · a) of a unit URDF axis `a`.
/// Every number of a rigid inertia is finite.
fn inertia_finite(i: &Inertia) -> bool {
    i.mass_kg.is_finite()
        && i.com_m.is_finite()
        && i.i_com.m.iter().flatten().all(|x| x.is_finite())
}

pub(crate) fn axis_frame(a: V3) -> (Axis, f64, M3) {
    let arr = a.to_array();
    let k = (0..3)
        .max_by(|&i, &j| arr[i].abs().total_cmp(&arr[j].abs()))
        .unwrap_or(0);
    let sign = if arr[k] < 0.0 { -1.0 } else { 1.0 };
    let axis = [Axis::X, Axis::Y, Axis::Z][k];
    let b = a * sign;
    let e = axis.unit();
    let v = e.cross(b);
    if v.norm() < 1e-12 {
        return (axis, sign, M3::IDENTITY);
    }
    // R = I + [v]x + [v]x² / (1 + c): the rotation taking e onto b (c = e·b ≥ 1/√3 > 0).
    let c = e.dot(b);
    let s = M3::skew(v);
    let r = M3::IDENTITY.add(&s).add(&s.mul(&s).scale(1.0 / (1.0 + c)));
    (axis, sign, r)
}

/// Reads any robot's URDF (see the module documentation for what is kept and what is refused).
///
/// Long on purpose (~200 lines): the passes over one document — links, joints, the tree checks,
/// the frames, the model — share the element lines for their messages.
pub fn import(text: &str, file: &str, opts: &ImportOptions) -> Result<Imported> {
    let doc = roxmltree::Document::parse(text)
        .map_err(|e| Error::input(format!("{file}:{}", e.pos().row), e.to_string()))?;
    let robot = doc.root_element();
    let line_no = |n: Node| doc.text_pos_at(n.range().start).row as usize;
    let at = |n: Node| format!("{file}:{}", line_no(n));
    if !robot.has_tag_name("robot") {
        return Err(Error::input(
            at(robot),
            format!("<{}>: expected <robot>", robot.tag_name().name()),
        ));
    }
    let robot_name = robot.attribute("name").unwrap_or("robot").to_string();

    // Links.
    let mut links: Vec<RawLink> = Vec::new();
    let mut link_ix: HashMap<String, usize> = HashMap::new();
    for l in robot.children().filter(|n| n.has_tag_name("link")) {
        let w = at(l);
        let name = l
            .attribute("name")
            .ok_or_else(|| Error::input(&w, "<link> has no `name`"))?
            .to_string();
        let what = format!("{w}: link `{name}`");
        if let Some(&k) = link_ix.get(&name) {
            return Err(Error::input(
                what,
                format!(
                    "defined twice (first at line {}); expected unique link names",
                    links[k].line
                ),
            ));
        }
        let inertia = inertial(l, &what)?;
        link_ix.insert(name.clone(), links.len());
        links.push(RawLink {
            name,
            line: line_no(l),
            inertia,
            node: l,
        });
    }
    if links.is_empty() {
        return Err(Error::input(
            at(robot),
            format!("robot `{robot_name}`: no <link>"),
        ));
    }

    // Joints, each checked against the links.
    let mut joints: Vec<RawJoint> = Vec::new();
    let mut parent_joint: Vec<Option<usize>> = vec![None; links.len()];
    let mut seen_joint: HashMap<String, usize> = HashMap::new();
    for j in robot.children().filter(|n| n.has_tag_name("joint")) {
        let w = at(j);
        let mut rj = read_joint(j, &w)?;
        rj.line = line_no(j);
        let what = format!("{w}: joint `{}`", rj.name);
        if let Some(&k) = seen_joint.get(&rj.name) {
            return Err(Error::input(
                what,
                format!(
                    "defined twice (first at line {}); expected unique joint names",
                    joints[k].line
                ),
            ));
        }
        for (role, l) in [("parent", &rj.parent), ("child", &rj.child)] {
            if !link_ix.contains_key(l) {
                return Err(Error::input(
                    &what,
                    format!("{role} link `{l}` is not a <link> of this file"),
                ));
            }
        }
        let c = link_ix[&rj.child];
        if rj.parent == rj.child {
            return Err(Error::input(
                &what,
                format!("link `{}` is its own parent; expected a tree", rj.child),
            ));
        }
        if let Some(k) = parent_joint[c] {
            return Err(Error::input(
                &what,
                format!(
                    "link `{}` already has parent joint `{}` (line {}); expected one parent per link (a tree)",
                    rj.child, joints[k].name, joints[k].line
                ),
            ));
        }
        parent_joint[c] = Some(joints.len());
        seen_joint.insert(rj.name.clone(), joints.len());
        joints.push(rj);
    }

    // Locked joints: fixed at their angle (merged below as any fixed joint is).
    for (name, angle) in &opts.locked {
        let Some(&k) = seen_joint.get(name) else {
            return Err(Error::input(
                format!("{file}: locked joint `{name}`"),
                "the URDF has no joint of that name",
            ));
        };
        let j = &mut joints[k];
        if matches!(j.kind, Kind::Movable { .. }) {
            j.kind = Kind::Fixed;
            j.origin = j.origin.compose(&Se3 {
                r: M3::rotation(j.axis * (1.0 / j.axis.norm().max(1e-300)), *angle),
                p: V3::ZERO,
            });
        }
    }

    // The root: the one link that is no joint's child.
    let roots: Vec<usize> = (0..links.len())
        .filter(|&i| parent_joint[i].is_none())
        .collect();
    let root = match roots.as_slice() {
        [r] => *r,
        [] => {
            return Err(Error::input(
                at(robot),
                format!(
                    "robot `{robot_name}`: every link is some joint's child (a loop); expected one root link"
                ),
            ));
        }
        [a, b, ..] => {
            return Err(Error::input(
                format!("{file}:{}", links[*b].line),
                format!(
                    "link `{}`: a second root (no joint has it as child; the first is `{}` at line {}); expected one tree",
                    links[*b].name, links[*a].name, links[*a].line
                ),
            ));
        }
    };
    // Every link must reach the root through its parents; otherwise it sits on a loop.
    for start in 0..links.len() {
        let mut l = start;
        let mut steps = 0;
        while let Some(k) = parent_joint[l] {
            l = link_ix[&joints[k].parent];
            steps += 1;
            if steps > links.len() {
                let j = &joints[parent_joint[start].unwrap_or(k)];
                return Err(Error::input(
                    format!("{file}:{}", j.line),
                    format!(
                        "joint `{}`: closes a loop through link `{}`; expected a tree",
                        j.name, links[start].name
                    ),
                ));
            }
        }
    }
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); links.len()];
    for (k, j) in joints.iter().enumerate() {
        children[link_ix[&j.parent]].push(k);
    }
    for j in &joints {
        if let Some(m) = &j.mimic
            && !seen_joint.contains_key(&m.master)
        {
            return Err(Error::input(
                format!("{file}:{}: joint `{}`", j.line, j.name),
                format!("<mimic joint=\"{}\">: no such joint", m.master),
            ));
        }
    }

    // Frames: each link's body (None = root; Some(k) = movable joint k's body) and its frame.
    let mut frame: Vec<(Option<usize>, Se3)> = vec![(None, Se3::IDENTITY); links.len()];
    // Per movable joint: parent body, placement, axis, sign, R.
    struct Mov {
        parent_body: Option<usize>,
        placement: Se3,
        axis: Axis,
        sign: f64,
        r: M3,
    }
    let mut mov: HashMap<usize, Mov> = HashMap::new();
    let mut merged = Vec::new();
    let mut mimic = Vec::new();
    let mut stack = vec![root];
    let mut visit = Vec::new();
    while let Some(l) = stack.pop() {
        visit.push(l);
        for &k in children[l].iter().rev() {
            let j = &joints[k];
            let c = link_ix[&j.child];
            let (pb, pt) = frame[l];
            match j.kind {
                Kind::Movable { .. } => {
                    let (axis, sign, r) = axis_frame(j.axis);
                    mov.insert(
                        k,
                        Mov {
                            parent_body: pb,
                            placement: pt.compose(&j.origin).compose(&Se3 { r, p: V3::ZERO }),
                            axis,
                            sign,
                            r,
                        },
                    );
                    frame[c] = (
                        Some(k),
                        Se3 {
                            r: r.transpose(),
                            p: V3::ZERO,
                        },
                    );
                }
                Kind::Fixed => {
                    let mut o = j.origin;
                    if let Some(m) = &j.mimic {
                        o = o.compose(&Se3 {
                            r: M3::rotation(
                                j.axis * (1.0 / j.axis.norm().max(1e-300)),
                                m.offset_rad,
                            ),
                            p: V3::ZERO,
                        });
                        mimic.push(m.clone());
                    }
                    frame[c] = (pb, pt.compose(&o));
                    let into = match pb {
                        Some(b) => joints[b].child.clone(),
                        None => links[root].name.clone(),
                    };
                    merged.push((
                        k,
                        MergedJoint {
                            name: j.name.clone(),
                            child_link: j.child.clone(),
                            into,
                        },
                    ));
                }
            }
            stack.push(c);
        }
    }
    merged.sort_by_key(|(k, _)| *k);
    let merged: Vec<MergedJoint> = merged.into_iter().map(|(_, m)| m).collect();

    // Model order: document order, each joint after its parent joint.
    let mut order: Vec<usize> = Vec::new();
    let mut index_of: HashMap<usize, usize> = HashMap::new();
    let mut doc_movable: Vec<usize> = mov.keys().copied().collect();
    doc_movable.sort_unstable();
    for &k in &doc_movable {
        let mut chain = vec![k];
        let mut p = mov[&k].parent_body;
        while let Some(pk) = p {
            if index_of.contains_key(&pk) {
                break;
            }
            chain.push(pk);
            p = mov[&pk].parent_body;
        }
        for &c in chain.iter().rev() {
            if let std::collections::hash_map::Entry::Vacant(e) = index_of.entry(c) {
                e.insert(order.len());
                order.push(c);
            }
        }
    }
    if order.is_empty() {
        return Err(Error::input(
            at(robot),
            format!("robot `{robot_name}`: no revolute or continuous joint; expected at least one"),
        ));
    }

    // Bodies: inertia and geometry of every link merged into them.
    let n = order.len();
    let mut inertia = vec![Inertia::ZERO; n];
    let mut geometry = vec![Vec::new(); n];
    let mut root_inertia = Inertia::ZERO;
    let mut root_geometry = Vec::new();
    let mut link_frames = HashMap::new();
    for &l in &visit {
        let (b, x) = frame[l];
        let body = b.map(|k| index_of[&k]);
        let inr = links[l].inertia.transformed(&x);
        let geo = link_geometry(links[l].node, &links[l].name, opts, &at)?;
        let geo = geo.into_iter().map(|g| g.transformed(&x));
        let merged_into = match body {
            Some(i) => {
                inertia[i] = inertia[i].plus(&inr);
                geometry[i].extend(geo);
                inertia[i]
            }
            None => {
                root_inertia = root_inertia.plus(&inr);
                root_geometry.extend(geo);
                root_inertia
            }
        };
        // Finite values can still overflow once placed and summed (a CoM of 1e308 m squared in
        // the parallel-axis term; found by the urdf fuzz target).
        if !inertia_finite(&inr) || !inertia_finite(&merged_into) {
            return Err(Error::input(
                at(links[l].node),
                format!(
                    "link `{}`: its mass properties are not finite once placed in its body (a CoM, inertia or offset too large)",
                    links[l].name
                ),
            ));
        }
        link_frames.insert(links[l].name.clone(), LinkFrame { body, in_body: x });
    }

    let mut mjoints = Vec::with_capacity(n);
    let mut mlinks = Vec::with_capacity(n);
    let mut ijoints = Vec::with_capacity(n);
    for (i, &k) in order.iter().enumerate() {
        let j = &joints[k];
        let m = &mov[&k];
        let limits = if m.sign > 0.0 {
            j.limits
        } else {
            (-j.limits.1, -j.limits.0)
        };
        mjoints.push(Joint {
            number: i + 1,
            name: j.name.clone(),
            parent: m.parent_body.map(|p| index_of[&p]),
            axis: m.axis,
            placement: m.placement,
            limits_rad: limits,
            role: Role::Trunk,
            actuator: Actuator::Ideal,
        });
        mlinks.push(Link {
            name: j.child.clone(),
            inertia: inertia[i],
            shape: None,
            sole_m: Vec::new(),
        });
        ijoints.push(ImportedJoint {
            name: j.name.clone(),
            line: j.line,
            urdf_axis: j.axis,
            sign: m.sign,
            rotation: m.r,
            continuous: matches!(j.kind, Kind::Movable { continuous: true }),
        });
    }
    let model = Model::from_parts(mjoints, mlinks)
        .map_err(|e| Error::input(file.to_string(), e.to_string()))?;
    Ok(Imported {
        file: file.to_string(),
        robot_name,
        model,
        root_link: links[root].name.clone(),
        root_inertia,
        joints: ijoints,
        urdf_order: doc_movable.iter().map(|k| index_of[k]).collect(),
        link_frames,
        geometry,
        root_geometry,
        merged,
        mimic,
        link_lines: links.iter().map(|l| (l.name.clone(), l.line)).collect(),
    })
}
