//! The editable anthropometric body file (de Leva 1996) and the paper's 54-DOF humanoid built
//! from it, scaled to a body mass and stature.

use super::joint_table::{JointSpec, leg_joints, upper_joints};
use super::{Actuator, Joint, Link, Model, PAPER_NJ, Role, Shape, paper_roles, shift_shape};
use crate::error::{Error, Result};
use crate::spatial::{Inertia, M3, Se3, V3};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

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
    /// Drawing radius of the shank capsules (absent: 0.025).
    #[serde(default = "r_shank")]
    pub shank_radius_fraction: f64,
    /// Drawing radius of the thigh capsules (absent: 0.035).
    #[serde(default = "r_thigh")]
    pub thigh_radius_fraction: f64,
    /// Drawing radius of the upper-arm capsules (absent: 0.022).
    #[serde(default = "r_upper_arm")]
    pub upper_arm_radius_fraction: f64,
    /// Drawing radius of the forearm capsules (absent: 0.018).
    #[serde(default = "r_forearm")]
    pub forearm_radius_fraction: f64,
    /// The pelvis box is the hip width plus this, wide (absent: 0.06).
    #[serde(default = "w_pelvis")]
    pub pelvis_extra_width_fraction: f64,
    /// Radius of the head capsule, fraction of the head's length (absent: 0.25).
    #[serde(default = "r_head")]
    pub head_radius_fraction: f64,
}

fn r_shank() -> f64 {
    0.025
}
fn r_thigh() -> f64 {
    0.035
}
fn r_upper_arm() -> f64 {
    0.022
}
fn r_forearm() -> f64 {
    0.018
}
fn w_pelvis() -> f64 {
    0.06
}
fn r_head() -> f64 {
    0.25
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
pub const DEFAULT_BODY_TOML: &str = include_str!("../../assets/body-deleva.toml");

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
        for (f, v) in [
            ("shank_radius_fraction", g.shank_radius_fraction),
            ("thigh_radius_fraction", g.thigh_radius_fraction),
            ("upper_arm_radius_fraction", g.upper_arm_radius_fraction),
            ("forearm_radius_fraction", g.forearm_radius_fraction),
            ("pelvis_extra_width_fraction", g.pelvis_extra_width_fraction),
            ("head_radius_fraction", g.head_radius_fraction),
        ] {
            if !(v.is_finite() && (0.0..1.0).contains(&v)) {
                return Err(Error::input(
                    format!("{name}: geometry.{f}"),
                    format!("expected a fraction in [0, 1), got {v}"),
                ));
            }
        }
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

/// Every dimension the joint table and the links need, from the body file scaled to the body's
/// stature `h` (m) and mass (kg); positions at q = 0, world frame, m.
pub(super) struct Dims {
    pub(super) h: f64,
    pub(super) mass_kg: f64,
    pub(super) z_ankle: f64,
    pub(super) z_knee: f64,
    pub(super) z_hip: f64,
    pub(super) z_lumbar: f64,
    pub(super) z_neck: f64,
    pub(super) head_len: f64,
    pub(super) hip_w: f64,
    pub(super) sh_w: f64,
    pub(super) upper_arm_len: f64,
    pub(super) foot_len: f64,
    pub(super) foot_w: f64,
    pub(super) x_heel: f64,
    pub(super) x_toe: f64,
    pub(super) x_tip: f64,
    pub(super) z_toe: f64,
    /// The body's centre line (y), m.
    pub(super) yc: f64,
    pub(super) m_toes: f64,
    pub(super) m_footb: f64,
    pub(super) nsl: usize,
    pub(super) dz_slice: f64,
    pub(super) m_slice: f64,
    pub(super) t_dx: f64,
    pub(super) t_dy: f64,
}

impl Dims {
    fn new(table: &BodyTable, mass_kg: f64, h: f64) -> Result<Dims> {
        let g = &table.geometry;
        let seg = |n: &str| table.seg(n);
        let (head, ut, mt, lt) = (
            seg("head")?,
            seg("upper_trunk")?,
            seg("middle_trunk")?,
            seg("lower_trunk")?,
        );
        let (thigh, shank, foot) = (seg("thigh")?, seg("shank")?, seg("foot")?);
        let z_ankle = g.ankle_height_fraction * h;
        let z_knee = z_ankle + shank.length_fraction * h;
        let z_hip = z_knee + thigh.length_fraction * h;
        let z_lumbar = z_hip + lt.length_fraction * h;
        let trunk_len = (mt.length_fraction + ut.length_fraction) * h;
        let foot_len = foot.length_fraction * h;
        let x_heel = -g.heel_to_ankle_fraction * foot_len;
        let m_foot = foot.mass_fraction * mass_kg;
        let m_toes = g.toe_mass_fraction * m_foot;
        let nsl = g.trunk_slices;
        Ok(Dims {
            h,
            mass_kg,
            z_ankle,
            z_knee,
            z_hip,
            z_lumbar,
            z_neck: z_lumbar + trunk_len,
            head_len: head.length_fraction * h,
            hip_w: g.hip_width_fraction * h,
            sh_w: g.shoulder_width_fraction * h,
            upper_arm_len: seg("upper_arm")?.length_fraction * h,
            foot_len,
            foot_w: g.foot_width_fraction * h,
            x_heel,
            x_toe: x_heel + (1.0 - g.toe_length_fraction) * foot_len,
            x_tip: x_heel + foot_len,
            z_toe: g.toe_joint_height_fraction * h,
            yc: g.hip_width_fraction * h / 2.0,
            m_toes,
            m_footb: m_foot - m_toes,
            nsl,
            dz_slice: trunk_len / nsl as f64,
            m_slice: (mt.mass_fraction + ut.mass_fraction) * mass_kg / nsl as f64,
            t_dx: g.trunk_depth_fraction * h,
            t_dy: g.trunk_width_fraction * h,
        })
    }
    /// Shoulder and elbow joint centres (right, left), m.
    pub(super) fn arm_points(&self) -> ([V3; 2], [V3; 2]) {
        let sh = [
            V3::new(0.0, self.yc - self.sh_w / 2.0, self.z_neck),
            V3::new(0.0, self.yc + self.sh_w / 2.0, self.z_neck),
        ];
        let down = V3::new(0.0, 0.0, self.upper_arm_len);
        (sh, [sh[0] - down, sh[1] - down])
    }
}

/// The links under construction: world-frame CoM, inertia and shapes at q = 0, stored in the
/// frame of the joint that moves each link.
struct Links<'a> {
    js: &'a [JointSpec],
    links: Vec<Link>,
}

impl Links<'_> {
    /// Sets link `num` (paper number) from world-frame data.
    fn set(
        &mut self,
        num: usize,
        name: &str,
        inertia_w: Inertia,
        shape_w: Option<Shape>,
        sole_w: Vec<V3>,
    ) {
        let origin = self.js[num - 1].pos;
        self.links[num - 1] = Link {
            name: name.to_string(),
            inertia: Inertia {
                com_m: inertia_w.com_m - origin,
                ..inertia_w
            },
            shape: shape_w.map(|s| shift_shape(s, -origin)),
            sole_m: sole_w.into_iter().map(|p| p - origin).collect(),
        };
    }
}

fn inertia(mass_kg: f64, com_m: V3, i_com: M3) -> Inertia {
    Inertia {
        mass_kg,
        com_m,
        i_com,
    }
}

/// Links 3, 6 (support toes and foot) and 27, 24 (swing), with their soles.
fn foot_links(t: &BodyTable, d: &Dims, ls: &mut Links) -> Result<()> {
    let foot = t.seg("foot")?;
    let sole = |x0: f64, x1: f64, y: f64| {
        vec![
            V3::new(x0, y - d.foot_w / 2.0, 0.0),
            V3::new(x1, y - d.foot_w / 2.0, 0.0),
            V3::new(x1, y + d.foot_w / 2.0, 0.0),
            V3::new(x0, y + d.foot_w / 2.0, 0.0),
        ]
    };
    let toe_h = 2.0 * d.z_toe;
    let foot_h = d.z_ankle * 1.3;
    let toes_inertia = box_inertia(d.m_toes, d.x_tip - d.x_toe, d.foot_w, toe_h);
    let footb_inertia = seg_inertia(d.m_footb, d.foot_len, foot.gyration);
    for (side, y, n_toes, n_foot) in [("r", 0.0, 3usize, 6usize), ("l", d.hip_w, 27, 24)] {
        let toes_c = V3::new((d.x_toe + d.x_tip) / 2.0, y, d.z_toe);
        let foot_c = V3::new(d.x_heel + foot.com_fraction * d.foot_len, y, foot_h * 0.45);
        ls.set(
            n_toes,
            &format!("toes_{side}"),
            inertia(d.m_toes, toes_c, toes_inertia),
            Some(Shape::Box {
                center_m: toes_c,
                half_m: V3::new((d.x_tip - d.x_toe) / 2.0, d.foot_w / 2.0, d.z_toe),
            }),
            sole(d.x_toe, d.x_tip, y),
        );
        ls.set(
            n_foot,
            &format!("foot_{side}"),
            inertia(d.m_footb, foot_c, footb_inertia),
            Some(Shape::Box {
                center_m: V3::new((d.x_heel + d.x_toe) / 2.0, y, foot_h / 2.0),
                half_m: V3::new((d.x_toe - d.x_heel) / 2.0, d.foot_w / 2.0, foot_h / 2.0),
            }),
            sole(d.x_heel, d.x_toe, y),
        );
    }
    Ok(())
}

/// Shanks (9, 21), thighs (12, 18) and the pelvis (15).
fn leg_links(t: &BodyTable, d: &Dims, ls: &mut Links) -> Result<()> {
    let (thigh, shank, lt) = (t.seg("thigh")?, t.seg("shank")?, t.seg("lower_trunk")?);
    let g = &t.geometry;
    let h = d.h;
    for (side, y, n_shank, n_thigh) in [("r", 0.0, 9usize, 12usize), ("l", d.hip_w, 21, 18)] {
        let m = shank.mass_fraction * d.mass_kg;
        let len = shank.length_fraction * h;
        let com = V3::new(0.0, y, d.z_knee - shank.com_fraction * len);
        ls.set(
            n_shank,
            &format!("shank_{side}"),
            inertia(m, com, seg_inertia(m, len, shank.gyration)),
            Some(Shape::Capsule {
                a_m: V3::new(0.0, y, d.z_ankle),
                b_m: V3::new(0.0, y, d.z_knee),
                radius_m: g.shank_radius_fraction * h,
            }),
            vec![],
        );
        let m = thigh.mass_fraction * d.mass_kg;
        let len = thigh.length_fraction * h;
        let com = V3::new(0.0, y, d.z_hip - thigh.com_fraction * len);
        ls.set(
            n_thigh,
            &format!("thigh_{side}"),
            inertia(m, com, seg_inertia(m, len, thigh.gyration)),
            Some(Shape::Capsule {
                a_m: V3::new(0.0, y, d.z_knee),
                b_m: V3::new(0.0, y, d.z_hip),
                radius_m: g.thigh_radius_fraction * h,
            }),
            vec![],
        );
    }
    let m = lt.mass_fraction * d.mass_kg;
    let len = lt.length_fraction * h;
    let com = V3::new(0.0, d.yc, d.z_lumbar - lt.com_fraction * len);
    ls.set(
        15,
        "pelvis",
        inertia(m, com, seg_inertia(m, len, lt.gyration)),
        Some(Shape::Box {
            center_m: V3::new(0.0, d.yc, (d.z_hip + d.z_lumbar) / 2.0),
            half_m: V3::new(
                d.t_dx / 2.0,
                (d.hip_w + g.pelvis_extra_width_fraction * h) / 2.0,
                len / 2.0,
            ),
        }),
        vec![],
    );
    Ok(())
}

/// The ten trunk links (30, 32, …, 48); the last also carries the head and neck.
fn trunk_links(t: &BodyTable, d: &Dims, ls: &mut Links) -> Result<()> {
    let head = t.seg("head")?;
    let g = &t.geometry;
    for k in 0..d.nsl {
        let num = 30 + 2 * k;
        let z0 = d.z_lumbar + k as f64 * d.dz_slice;
        let com = V3::new(0.0, d.yc, z0 + d.dz_slice / 2.0);
        let i_box = box_inertia(d.m_slice, d.t_dx, d.t_dy, d.dz_slice);
        let shape = Some(Shape::Box {
            center_m: com,
            half_m: V3::new(d.t_dx / 2.0, d.t_dy / 2.0, d.dz_slice / 2.0),
        });
        if k + 1 < d.nsl {
            let name = format!("trunk{}", k + 1);
            ls.set(num, &name, inertia(d.m_slice, com, i_box), shape, vec![]);
        } else {
            let mh = head.mass_fraction * d.mass_kg;
            let hl = d.head_len;
            let head_c = V3::new(0.0, d.yc, d.z_neck + (1.0 - head.com_fraction) * hl);
            let c = inertia(d.m_slice, com, i_box).plus(&inertia(
                mh,
                head_c,
                seg_inertia(mh, hl, head.gyration),
            ));
            let head_shape = Shape::Capsule {
                a_m: V3::new(0.0, d.yc, d.z_neck + 0.3 * hl),
                b_m: V3::new(0.0, d.yc, d.z_neck + 0.75 * hl),
                radius_m: g.head_radius_fraction * hl,
            };
            ls.set(num, "trunk10_head", c, Some(head_shape), vec![]);
        }
    }
    Ok(())
}

/// Upper arms (50, 53) and forearms with hands (51, 54).
fn arm_links(t: &BodyTable, d: &Dims, ls: &mut Links) -> Result<()> {
    let (ua, fa, hand) = (t.seg("upper_arm")?, t.seg("forearm")?, t.seg("hand")?);
    let g = &t.geometry;
    let h = d.h;
    let (sh, el) = d.arm_points();
    for (k, (side, n_ua, n_fa)) in [("r", 50usize, 51usize), ("l", 53, 54)]
        .into_iter()
        .enumerate()
    {
        let (p_sh, p_el) = (sh[k], el[k]);
        let m = ua.mass_fraction * d.mass_kg;
        let len = ua.length_fraction * h;
        ls.set(
            n_ua,
            &format!("upper_arm_{side}"),
            inertia(
                m,
                p_sh - V3::new(0.0, 0.0, ua.com_fraction * len),
                seg_inertia(m, len, ua.gyration),
            ),
            Some(Shape::Capsule {
                a_m: p_sh,
                b_m: p_el,
                radius_m: g.upper_arm_radius_fraction * h,
            }),
            vec![],
        );
        // Forearm and hand as one link.
        let (mf, lf) = (fa.mass_fraction * d.mass_kg, fa.length_fraction * h);
        let (mh, lh) = (hand.mass_fraction * d.mass_kg, hand.length_fraction * h);
        let a = inertia(
            mf,
            p_el - V3::new(0.0, 0.0, fa.com_fraction * lf),
            seg_inertia(mf, lf, fa.gyration),
        );
        let b = inertia(
            mh,
            p_el - V3::new(0.0, 0.0, lf + hand.com_fraction * lh),
            seg_inertia(mh, lh, hand.gyration),
        );
        ls.set(
            n_fa,
            &format!("forearm_hand_{side}"),
            a.plus(&b),
            Some(Shape::Capsule {
                a_m: p_el,
                b_m: p_el - V3::new(0.0, 0.0, lf + lh),
                radius_m: g.forearm_radius_fraction * h,
            }),
            vec![],
        );
    }
    Ok(())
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
    let d = Dims::new(table, mass_kg, height_m)?;
    let mut js: Vec<JointSpec> = Vec::with_capacity(PAPER_NJ);
    leg_joints(&d, &mut js);
    upper_joints(&d, &mut js);
    debug_assert_eq!(js.len(), PAPER_NJ);

    let mut ls = Links {
        js: &js,
        links: (0..PAPER_NJ)
            .map(|_| Link {
                name: String::new(),
                inertia: Inertia::ZERO,
                shape: None,
                sole_m: Vec::new(),
            })
            .collect(),
    };
    foot_links(table, &d, &mut ls)?;
    leg_links(table, &d, &mut ls)?;
    trunk_links(table, &d, &mut ls)?;
    arm_links(table, &d, &mut ls)?;
    let mut links = ls.links;
    for (i, l) in links.iter_mut().enumerate() {
        if l.name.is_empty() {
            l.name = format!("fict{:02}", i + 1);
        }
    }

    let mut joints = Vec::with_capacity(PAPER_NJ);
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
    let mut roles = paper_roles();
    roles.mirror = mirror_by_name(&links);
    Model::from_parts(joints, links)?.with_roles(roles)
}

/// Each link's mirror link by the body's naming (`*_r` ↔ `*_l`, the rest to themselves), `None`
/// for the fictitious links (`fict…`, no counterpart); `None` overall when a link has no mirror.
fn mirror_by_name(links: &[Link]) -> Option<Vec<Option<usize>>> {
    let mirror_name = |n: &str| {
        if let Some(b) = n.strip_suffix("_r") {
            format!("{b}_l")
        } else if let Some(b) = n.strip_suffix("_l") {
            format!("{b}_r")
        } else {
            n.to_string()
        }
    };
    links
        .iter()
        .map(|l| {
            if l.name.starts_with("fict") {
                return Some(None);
            }
            let name = mirror_name(&l.name);
            links.iter().position(|k| k.name == name).map(Some)
        })
        .collect()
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
        assert_eq!(m.nv(), PAPER_NJ);
        assert!((m.total_mass_kg - 75.0).abs() < 1e-9, "{}", m.total_mass_kg);
        for (i, j) in m.joints.iter().enumerate() {
            assert_eq!(j.number, i + 1);
            assert!(j.name.starts_with(&format!("j{:02}_", i + 1)));
        }
        // Fictitious links: the ones inside multi-DOF joints.
        let massive: Vec<usize> = (0..PAPER_NJ)
            .filter(|&i| !m.massless[i])
            .map(|i| i + 1)
            .collect();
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
