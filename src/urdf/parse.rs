//! The URDF importer's element readers: numbers, origins, inertials, geometry and joints, each
//! element's errors named with its line (used by `import.rs`).

use super::from_rpy;
use super::geometry::{Geometry, GeometryShape};
use super::import::{ImportOptions, MimicLock};
use crate::error::{Error, Result};
use crate::spatial::{Inertia, M3, Se3, V3};
use roxmltree::Node;
use std::path::{Path, PathBuf};

pub(super) struct RawLink<'a> {
    pub(super) name: String,
    pub(super) line: usize,
    pub(super) inertia: Inertia,
    pub(super) node: Node<'a, 'a>,
}

pub(super) enum Kind {
    Movable { continuous: bool },
    Fixed,
}

pub(super) struct RawJoint {
    pub(super) name: String,
    pub(super) line: usize,
    pub(super) kind: Kind,
    pub(super) parent: String,
    pub(super) child: String,
    pub(super) origin: Se3,
    pub(super) axis: V3,
    pub(super) limits: (f64, f64),
    pub(super) mimic: Option<MimicLock>,
}

/// Numbers of an attribute (`n` of them), or `default` when the attribute is absent.
pub(super) fn attr_nums<const N: usize>(
    node: Node,
    name: &str,
    default: [f64; N],
    what: &str,
) -> Result<[f64; N]> {
    let Some(t) = node.attribute(name) else {
        return Ok(default);
    };
    let bad = || {
        Error::input(
            what,
            format!("`{name}` must be {N} finite numbers, got `{t}`"),
        )
    };
    let v: Vec<f64> = t
        .split_whitespace()
        .map(str::parse::<f64>)
        .collect::<std::result::Result<_, _>>()
        .map_err(|_| bad())?;
    if v.len() != N || v.iter().any(|x| !x.is_finite()) {
        return Err(bad());
    }
    let mut out = [0.0; N];
    out.copy_from_slice(&v);
    Ok(out)
}

/// A required finite number attribute.
pub(super) fn attr_num(node: Node, name: &str, what: &str) -> Result<f64> {
    let t = node.attribute(name).ok_or_else(|| {
        Error::input(
            what,
            format!("<{}> has no `{name}`", node.tag_name().name()),
        )
    })?;
    t.trim()
        .parse::<f64>()
        .ok()
        .filter(|x| x.is_finite())
        .ok_or_else(|| Error::input(what, format!("`{name}` must be a finite number, got `{t}`")))
}

pub(super) fn child<'a>(node: Node<'a, 'a>, tag: &str) -> Option<Node<'a, 'a>> {
    node.children().find(|n| n.has_tag_name(tag))
}

/// `<origin xyz rpy>` of `node` (identity when absent).
pub(super) fn origin(node: Node, what: &str) -> Result<Se3> {
    let Some(o) = child(node, "origin") else {
        return Ok(Se3::IDENTITY);
    };
    let p = attr_nums::<3>(o, "xyz", [0.0; 3], what)?;
    let r = attr_nums::<3>(o, "rpy", [0.0; 3], what)?;
    Ok(Se3 {
        r: if r == [0.0; 3] {
            M3::IDENTITY
        } else {
            from_rpy(r)
        },
        p: V3::from_array(p),
    })
}

/// A link's `<inertial>` in the link frame (zero when absent).
pub(super) fn inertial(l: Node, what: &str) -> Result<Inertia> {
    let Some(ine) = child(l, "inertial") else {
        return Ok(Inertia::ZERO);
    };
    let frame = origin(ine, what)?;
    let mass = child(ine, "mass")
        .ok_or_else(|| Error::input(what, "<inertial> has no <mass>"))
        .and_then(|m| attr_num(m, "value", what))?;
    if mass < 0.0 {
        return Err(Error::input(
            what,
            format!("mass must be ≥ 0 kg, got {mass}"),
        ));
    }
    let i =
        child(ine, "inertia").ok_or_else(|| Error::input(what, "<inertial> has no <inertia>"))?;
    let g = |k| attr_num(i, k, what);
    let (ixx, ixy, ixz, iyy, iyz, izz) = (
        g("ixx")?,
        g("ixy")?,
        g("ixz")?,
        g("iyy")?,
        g("iyz")?,
        g("izz")?,
    );
    // The tensor is given about the CoM in the inertial frame; rotate it into the link frame.
    let local = Inertia {
        mass_kg: mass,
        com_m: V3::ZERO,
        i_com: M3 {
            m: [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]],
        },
    };
    Ok(local.transformed(&frame))
}

/// `package://NAME/rest` on the search path; a relative path against the URDF's folder; other
/// paths (and `file://`) as they are. `None` when a package is not found.
pub fn resolve_package(filename: &str, opts: &ImportOptions) -> Option<PathBuf> {
    if let Some(rest) = filename.strip_prefix("package://") {
        let (name, tail) = rest.split_once('/').unwrap_or((rest, ""));
        let mut dirs: Vec<PathBuf> = opts.package_path.clone();
        if opts.ros_package_path
            && let Ok(p) = std::env::var("ROS_PACKAGE_PATH")
        {
            dirs.extend(p.split(':').filter(|s| !s.is_empty()).map(PathBuf::from));
        }
        if let Some(b) = &opts.base_dir {
            dirs.extend(b.ancestors().map(Path::to_path_buf));
        }
        for d in dirs {
            if d.file_name().is_some_and(|f| f == name) && d.is_dir() {
                return Some(d.join(tail));
            }
            let p = d.join(name);
            if p.is_dir() {
                return Some(p.join(tail));
            }
        }
        return None;
    }
    let f = filename.strip_prefix("file://").unwrap_or(filename);
    let p = PathBuf::from(f);
    Some(match (&opts.base_dir, p.is_relative()) {
        (Some(b), true) => b.join(p),
        _ => p,
    })
}

/// The `<collision>` and `<visual>` elements of a link, in the link frame.
pub(super) fn link_geometry(
    l: Node,
    name: &str,
    opts: &ImportOptions,
    at: &dyn Fn(Node) -> String,
) -> Result<Vec<Geometry>> {
    let mut out = Vec::new();
    for g in l
        .children()
        .filter(|n| n.has_tag_name("collision") || n.has_tag_name("visual"))
    {
        let w = at(g);
        let what = format!("{w}: link `{name}` <{}>", g.tag_name().name());
        let o = origin(g, &what)?;
        let Some(geo) = child(g, "geometry") else {
            continue;
        };
        let Some(s) = geo.children().find(|n| n.is_element()) else {
            continue;
        };
        let what = format!("{}: link `{name}` <{}>", at(s), s.tag_name().name());
        let shape = match s.tag_name().name() {
            "box" => GeometryShape::Box {
                size_m: V3::from_array(attr_nums::<3>(s, "size", [0.0; 3], &what)?),
            },
            "sphere" => GeometryShape::Sphere {
                radius_m: attr_num(s, "radius", &what)?,
            },
            "cylinder" => GeometryShape::Cylinder {
                radius_m: attr_num(s, "radius", &what)?,
                length_m: attr_num(s, "length", &what)?,
            },
            "mesh" => {
                let filename = s
                    .attribute("filename")
                    .ok_or_else(|| Error::input(&what, "<mesh> has no `filename`"))?
                    .to_string();
                let path = resolve_package(&filename, opts).ok_or_else(|| {
                    Error::input(
                        &what,
                        format!(
                            "`{filename}`: package not found on the search path (give --package-path DIR, a folder holding it, or set ROS_PACKAGE_PATH)"
                        ),
                    )
                })?;
                GeometryShape::Mesh {
                    filename,
                    path,
                    scale: V3::from_array(attr_nums::<3>(s, "scale", [1.0; 3], &what)?),
                }
            }
            // Capsules and other extensions: not recorded.
            _ => continue,
        };
        out.push(Geometry {
            urdf_link: name.to_string(),
            collision: g.has_tag_name("collision"),
            origin: o,
            shape,
        });
    }
    Ok(out)
}

/// One `<joint>` element, checked on its own.
pub(super) fn read_joint(j: Node, w: &str) -> Result<RawJoint> {
    let name = j
        .attribute("name")
        .ok_or_else(|| Error::input(w, "<joint> has no `name`"))?
        .to_string();
    let what = format!("{w}: joint `{name}`");
    let ty = j.attribute("type").unwrap_or("");
    // `<mimic>` on a fixed joint (Talos's gripper) is ignored: the joint is fixed anyway.
    let mimic_node = child(j, "mimic").filter(|_| ty == "revolute" || ty == "continuous");
    let kind = match ty {
        "revolute" | "continuous" if mimic_node.is_some() => Kind::Fixed,
        "revolute" => Kind::Movable { continuous: false },
        "continuous" => Kind::Movable { continuous: true },
        "fixed" => Kind::Fixed,
        "prismatic" => {
            return Err(Error::input(
                what,
                "type `prismatic`: the tree is revolute only (halfstep's joints are 1-DOF revolute); expected revolute, continuous or fixed",
            ));
        }
        "floating" | "planar" => {
            return Err(Error::input(
                what,
                format!(
                    "type `{ty}`: the tree needs a fixed base (halfstep roots it at a sole); expected revolute, continuous or fixed"
                ),
            ));
        }
        _ => {
            return Err(Error::input(
                what,
                format!("type `{ty}`: expected revolute, continuous or fixed"),
            ));
        }
    };
    let link_of = |tag: &str| {
        child(j, tag)
            .and_then(|n| n.attribute("link"))
            .map(str::to_string)
            .ok_or_else(|| Error::input(&what, format!("no <{tag} link=\"…\">")))
    };
    let parent = link_of("parent")?;
    let child_link = link_of("child")?;
    let origin = origin(j, &what)?;
    let a = match child(j, "axis") {
        Some(a) => V3::from_array(attr_nums::<3>(a, "xyz", [1.0, 0.0, 0.0], &what)?),
        None => V3::new(1.0, 0.0, 0.0),
    };
    let movable = ty == "revolute" || ty == "continuous";
    let n = a.norm();
    if movable && !(n > 1e-9) {
        return Err(Error::input(
            &what,
            format!(
                "axis `{} {} {}` is zero: expected a direction",
                a.x, a.y, a.z
            ),
        ));
    }
    let axis = if movable { a * (1.0 / n) } else { a };
    let pi = std::f64::consts::PI;
    let limits = if ty == "continuous" {
        (f64::NEG_INFINITY, f64::INFINITY)
    } else {
        match child(j, "limit") {
            Some(l) => (
                if l.attribute("lower").is_some() {
                    attr_num(l, "lower", &what)?
                } else {
                    -pi
                },
                if l.attribute("upper").is_some() {
                    attr_num(l, "upper", &what)?
                } else {
                    pi
                },
            ),
            None => (-pi, pi),
        }
    };
    let mimic = match mimic_node {
        Some(m) => Some(MimicLock {
            joint: name.clone(),
            master: m
                .attribute("joint")
                .ok_or_else(|| Error::input(&what, "<mimic> has no `joint`"))?
                .to_string(),
            multiplier: if m.attribute("multiplier").is_some() {
                attr_num(m, "multiplier", &what)?
            } else {
                1.0
            },
            offset_rad: if m.attribute("offset").is_some() {
                attr_num(m, "offset", &what)?
            } else {
                0.0
            },
        }),
        None => None,
    };
    Ok(RawJoint {
        name,
        line: 0,
        kind,
        parent,
        child: child_link,
        origin,
        axis,
        limits,
        mimic,
    })
}
