//! URDF export (and import of the same subset) of a [`Model`]: the plain rigid-body tree, fixed
//! base at the ground, joint names carrying the paper's numbers (`j07_r_ankle_pitch`).
//! Fictitious (massless) links are written without `<inertial>`, which Pinocchio and RBDL accept.
//!
//! [`import`] (in `import.rs`) reads any robot's URDF: fixed joints merged, any axis, any element
//! order, the root's mass and every inertia's orientation kept, geometry recorded (issue 23).
//! [`from_urdf`] stays the strict reader of [`to_urdf`]'s own subset.

mod geometry;
mod import;
#[cfg(test)]
mod import_tests;
mod parse;

pub use geometry::{Geometry, GeometryShape, convex_hull};
pub use import::{
    ImportOptions, Imported, ImportedJoint, LinkFrame, MergedJoint, MimicLock, import,
    resolve_package,
};

use crate::error::{Error, Result};
use crate::model::{Actuator, Joint, Link, Model, Role};
use crate::spatial::{Axis, Inertia, M3, Se3, V3};
use std::fmt::Write;

/// Name of the URDF link moved by joint index `i`.
pub fn link_name(model: &Model, i: usize) -> String {
    format!("l{:02}_{}", i + 1, model.links[i].name)
}

/// URDF's roll-pitch-yaw of a rotation, R = Rz(yaw) Ry(pitch) Rx(roll) (nalgebra's convention).
pub(crate) fn rpy(r: &M3) -> [f64; 3] {
    let m = nalgebra::Matrix3::from_fn(|i, j| r.m[i][j]);
    let (roll, pitch, yaw) = nalgebra::Rotation3::from_matrix_unchecked(m).euler_angles();
    [roll, pitch, yaw]
}

/// The rotation of URDF's roll-pitch-yaw.
pub(crate) fn from_rpy(r: [f64; 3]) -> M3 {
    let m = nalgebra::Rotation3::from_euler_angles(r[0], r[1], r[2]);
    let mut out = M3::IDENTITY;
    for i in 0..3 {
        for j in 0..3 {
            out.m[i][j] = m[(i, j)];
        }
    }
    out
}

/// `s` escaped for an XML attribute value in double quotes (`&`, `<`, `>`, `"`, `'`).
fn xml_attr(s: &str) -> std::borrow::Cow<'_, str> {
    if !s.contains(['&', '<', '>', '"', '\'']) {
        return s.into();
    }
    let mut o = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            c => o.push(c),
        }
    }
    o.into()
}

/// The model as a URDF document (names escaped as XML attribute values).
pub fn to_urdf(model: &Model, robot_name: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "<?xml version=\"1.0\"?>");
    let _ = writeln!(
        s,
        "<!-- halfstep {}: the paper's 54-DOF humanoid; joint jNN is the paper's joint NN. -->",
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(s, "<robot name=\"{}\">", xml_attr(robot_name));
    let _ = writeln!(s, "  <link name=\"ground\"/>");
    for (i, l) in model.links.iter().enumerate() {
        let _ = writeln!(s, "  <link name=\"{}\">", xml_attr(&link_name(model, i)));
        if !model.massless[i] {
            let inr = &l.inertia;
            let c = inr.com_m;
            let ic = &inr.i_com.m;
            let _ = writeln!(s, "    <inertial>");
            let _ = writeln!(
                s,
                "      <origin xyz=\"{:e} {:e} {:e}\" rpy=\"0 0 0\"/>",
                c.x, c.y, c.z
            );
            let _ = writeln!(s, "      <mass value=\"{:e}\"/>", inr.mass_kg);
            let _ = writeln!(
                s,
                "      <inertia ixx=\"{:e}\" ixy=\"{:e}\" ixz=\"{:e}\" iyy=\"{:e}\" iyz=\"{:e}\" izz=\"{:e}\"/>",
                ic[0][0], ic[0][1], ic[0][2], ic[1][1], ic[1][2], ic[2][2]
            );
            let _ = writeln!(s, "    </inertial>");
        }
        let _ = writeln!(s, "  </link>");
    }
    for (i, j) in model.joints.iter().enumerate() {
        let parent = j
            .parent
            .map(|p| link_name(model, p))
            .unwrap_or_else(|| "ground".into());
        let p = j.placement.p;
        let r = rpy(&j.placement.r);
        let a = j.axis.unit();
        // Unbounded both ways (an imported continuous joint): `continuous`, which URDF readers
        // take as unbounded (a revolute joint's limits must be finite numbers).
        let continuous = j.limits_rad == (f64::NEG_INFINITY, f64::INFINITY);
        let ty = if continuous { "continuous" } else { "revolute" };
        let _ = writeln!(s, "  <joint name=\"{}\" type=\"{ty}\">", xml_attr(&j.name));
        let _ = writeln!(s, "    <parent link=\"{}\"/>", xml_attr(&parent));
        let _ = writeln!(
            s,
            "    <child link=\"{}\"/>",
            xml_attr(&link_name(model, i))
        );
        let _ = writeln!(
            s,
            "    <origin xyz=\"{:e} {:e} {:e}\" rpy=\"{:e} {:e} {:e}\"/>",
            p.x, p.y, p.z, r[0], r[1], r[2]
        );
        let _ = writeln!(s, "    <axis xyz=\"{} {} {}\"/>", a.x, a.y, a.z);
        if continuous {
            let _ = writeln!(s, "    <limit effort=\"1000\" velocity=\"20\"/>");
        } else {
            let _ = writeln!(
                s,
                "    <limit lower=\"{:e}\" upper=\"{:e}\" effort=\"1000\" velocity=\"20\"/>",
                j.limits_rad.0, j.limits_rad.1
            );
        }
        let _ = writeln!(s, "  </joint>");
    }
    let _ = writeln!(s, "</robot>");
    s
}

fn attr_v3(node: roxmltree::Node, name: &str, what: &str) -> Result<V3> {
    let Some(t) = node.attribute(name) else {
        return Ok(V3::ZERO);
    };
    let v: Vec<f64> = t
        .split_whitespace()
        .map(|x| x.parse::<f64>())
        .collect::<std::result::Result<_, _>>()
        .map_err(|_| Error::input(what, format!("`{name}` must be three numbers, got `{t}`")))?;
    if v.len() != 3 {
        return Err(Error::input(
            what,
            format!("`{name}` must be three numbers, got `{t}`"),
        ));
    }
    Ok(V3::new(v[0], v[1], v[2]))
}

fn attr_f(node: roxmltree::Node, name: &str, what: &str) -> Result<f64> {
    let t = node
        .attribute(name)
        .ok_or_else(|| Error::input(what, format!("missing attribute `{name}`")))?;
    t.trim()
        .parse()
        .map_err(|_| Error::input(what, format!("`{name}` must be a number, got `{t}`")))
}

/// Reads a URDF of the subset [`to_urdf`] writes: revolute joints about x, y or z, a tree rooted at
/// one fixed link, joints in parent-before-child order. Actuators are `Ideal` except on joints
/// named `*ground*` (none).
///
/// Long on purpose (~150 lines): one pass over the XML's links, then its joints, each element's
/// errors named with the file and the element, in document order.
pub fn from_urdf(text: &str, file: &str) -> Result<Model> {
    let doc = roxmltree::Document::parse(text)
        .map_err(|e| Error::input(format!("{file}:{}", e.pos().row), e.to_string()))?;
    let robot = doc.root_element();
    let line = |n: roxmltree::Node| format!("{file}:{}", doc.text_pos_at(n.range().start).row);
    let mut link_names = Vec::new();
    let mut inertias = std::collections::HashMap::new();
    for l in robot.children().filter(|n| n.has_tag_name("link")) {
        let name = l
            .attribute("name")
            .ok_or_else(|| Error::input(line(l), "link without a name"))?
            .to_string();
        let mut inr = Inertia::ZERO;
        if let Some(ine) = l.children().find(|n| n.has_tag_name("inertial")) {
            let w = line(ine);
            let origin = ine.children().find(|n| n.has_tag_name("origin"));
            let com = match origin {
                Some(o) => attr_v3(o, "xyz", &w)?,
                None => V3::ZERO,
            };
            let mass = ine
                .children()
                .find(|n| n.has_tag_name("mass"))
                .ok_or_else(|| Error::input(&w, "inertial without mass"))?;
            let i = ine
                .children()
                .find(|n| n.has_tag_name("inertia"))
                .ok_or_else(|| Error::input(&w, "inertial without inertia"))?;
            let g = |k| attr_f(i, k, &w);
            let (ixx, ixy, ixz, iyy, iyz, izz) = (
                g("ixx")?,
                g("ixy")?,
                g("ixz")?,
                g("iyy")?,
                g("iyz")?,
                g("izz")?,
            );
            inr = Inertia {
                mass_kg: attr_f(mass, "value", &w)?,
                com_m: com,
                i_com: M3 {
                    m: [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]],
                },
            };
        }
        inertias.insert(name.clone(), inr);
        link_names.push(name);
    }
    let mut joints: Vec<Joint> = Vec::new();
    let mut links: Vec<Link> = Vec::new();
    let mut child_index = std::collections::HashMap::new();
    for j in robot.children().filter(|n| n.has_tag_name("joint")) {
        let w = line(j);
        let name = j.attribute("name").unwrap_or("").to_string();
        if j.attribute("type") != Some("revolute") && j.attribute("type") != Some("continuous") {
            return Err(Error::input(
                &w,
                format!("joint `{name}`: only revolute joints are supported"),
            ));
        }
        let parent = j
            .children()
            .find(|n| n.has_tag_name("parent"))
            .and_then(|n| n.attribute("link"))
            .ok_or_else(|| Error::input(&w, "joint without parent"))?;
        let child = j
            .children()
            .find(|n| n.has_tag_name("child"))
            .and_then(|n| n.attribute("link"))
            .ok_or_else(|| Error::input(&w, "joint without child"))?;
        let parent_ix = match child_index.get(parent) {
            Some(&k) => Some(k),
            None if joints.is_empty()
                || parent == link_names.first().map(String::as_str).unwrap_or("") =>
            {
                None
            }
            None => {
                return Err(Error::input(
                    &w,
                    format!(
                        "parent link `{parent}` is not yet defined (joints must come parent first)"
                    ),
                ));
            }
        };
        let (xyz, r) = match j.children().find(|n| n.has_tag_name("origin")) {
            Some(o) => (attr_v3(o, "xyz", &w)?, attr_v3(o, "rpy", &w)?),
            None => (V3::ZERO, V3::ZERO),
        };
        let ax = match j.children().find(|n| n.has_tag_name("axis")) {
            Some(a) => attr_v3(a, "xyz", &w)?,
            None => V3::new(1.0, 0.0, 0.0),
        };
        let axis = if ax == V3::new(1.0, 0.0, 0.0) {
            Axis::X
        } else if ax == V3::new(0.0, 1.0, 0.0) {
            Axis::Y
        } else if ax == V3::new(0.0, 0.0, 1.0) {
            Axis::Z
        } else {
            return Err(Error::input(
                &w,
                format!("joint `{name}`: axis must be 1 0 0, 0 1 0 or 0 0 1"),
            ));
        };
        let limits = match j.children().find(|n| n.has_tag_name("limit")) {
            Some(l) => (
                attr_f(l, "lower", &w).unwrap_or(-std::f64::consts::PI),
                attr_f(l, "upper", &w).unwrap_or(std::f64::consts::PI),
            ),
            None => (-std::f64::consts::PI, std::f64::consts::PI),
        };
        let number = joints.len() + 1;
        let ground = name.contains("ground");
        joints.push(Joint {
            number,
            name: name.clone(),
            parent: parent_ix,
            axis,
            placement: Se3 {
                r: if r == V3::ZERO {
                    M3::IDENTITY
                } else {
                    from_rpy(r.to_array())
                },
                p: xyz,
            },
            limits_rad: limits,
            role: if ground {
                Role::GroundContact
            } else {
                Role::Trunk
            },
            actuator: if ground {
                Actuator::None
            } else {
                Actuator::Ideal
            },
        });
        let lname = child.to_string();
        let short = lname
            .split_once('_')
            .map(|(_, b)| b.to_string())
            .unwrap_or(lname.clone());
        links.push(Link {
            name: short,
            inertia: inertias.get(child).copied().unwrap_or(Inertia::ZERO),
            shape: None,
            sole_m: Vec::new(),
        });
        child_index.insert(lname, joints.len() - 1);
    }
    Model::from_parts(joints, links)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rpy_round_trip() {
        let r = from_rpy([0.3, -0.4, 1.1]);
        let back = rpy(&r);
        assert!(
            (back[0] - 0.3).abs() < 1e-12
                && (back[1] + 0.4).abs() < 1e-12
                && (back[2] - 1.1).abs() < 1e-12
        );
    }
}
