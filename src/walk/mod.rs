//! Walking on (issue 19): the support exchange at heel strike and its checks.
//!
//! The model chosen (ARCHITECTURE.md "Walking on"): at the swing sole's touch-down the landing
//! sole (foot body and toes as one piece) takes a rigid, plastic impact
//! ([`dynamics::impact`]: M_e(ν⁺ − ν⁻) = JᵀΛ, Jν⁺ = 0) while the old support foot is free; then
//! the checks of Westervelt et al. (2007): the normal impulse points up, the tangential impulse
//! lies in the friction cone, and the old support sole moves up (lifts off). If it would move
//! into the ground, both soles take the impact together (a double support of zero duration) and
//! the old one is released at rest. Then the tree is re-rooted at the landing sole
//! ([`Reroot`]), and the next half-step runs in the new step frame.

mod double_support;
pub(crate) mod replan;
mod reroot;

pub use double_support::{DoubleSupportPlan, DoubleSupportRef, double_support_reference};
pub use replan::{Landing, replan_legs};
pub(crate) use replan::{Newton, ik5};
pub use reroot::{Frame, Relabelled, Reroot};

use crate::dynamics::{self, Constraint, Data, ImpactResult};
use crate::error::Result;
use crate::model::Model;
use crate::spatial::V3;
use serde::Serialize;

/// What the landing impact did, and its validity checks.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct ImpactChecks {
    /// Vertical impulse on the landing sole, N·s (> 0: the ground pushes up).
    pub normal_impulse_ns: f64,
    /// |tangential| / normal impulse (must not exceed the friction coefficient).
    pub friction_ratio: f64,
    /// The impulse's centre of pressure: its signed distance inside the landing sole, m
    /// (negative: outside, the flat-sole impact is an approximation there).
    pub impulse_cop_margin_m: f64,
    /// The old support sole's lowest vertical velocity just after a one-sole impact, m/s
    /// (≥ 0: it lifts off).
    pub trailing_min_vz_m_s: f64,
    /// Both soles took the impact (the old one would have moved into the ground, or a
    /// double-support phase follows).
    pub double_support: bool,
    /// Where both soles took the impact: the vertical impulse on the old support sole, N·s
    /// (> 0: the ground pushes it up too).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trailing_normal_impulse_ns: Option<f64>,
    /// Kinetic energy lost in the impact, J (≥ 0).
    pub energy_lost_j: f64,
}

/// The support exchange: post-impact state re-rooted at the landing sole.
#[derive(Clone, Debug)]
pub struct Exchange {
    /// The state for the next step, in its frame.
    pub next: Relabelled,
    /// The impact.
    pub impact: ImpactResult,
    /// Its checks.
    pub checks: ImpactChecks,
    /// The landing sole's centre at touch-down (old step frame), m.
    pub landing_center_m: V3,
}

/// Corners of the soles of `links` in the world at the poses in `data`.
fn sole_points(model: &Model, data: &Data, links: &[usize]) -> Vec<(usize, V3)> {
    links
        .iter()
        .flat_map(|&l| {
            model.links[l]
                .sole_m
                .iter()
                .map(move |c| (l, data.o_m_i[l].point(*c)))
        })
        .collect()
}

/// The support exchange at the swing sole's touch-down. `old` is the model the step ran on (it
/// may be re-pivoted while the foot tipped), `new` the base model the next step runs on.
/// `hold_trailing`: both soles take the impact whatever the old one's velocity would be (a
/// double-support phase follows).
pub fn support_exchange(
    old: &Model,
    new: &Model,
    reroot: &Reroot,
    q: &[f64],
    v: &[f64],
    hold_trailing: bool,
) -> Result<Exchange> {
    let mut d = Data::new(old);
    dynamics::forward_kinematics(old, &mut d, q);
    let landing = sole_points(old, &d, &old.swing_foot);
    let n = landing.len().max(1) as f64;
    let center = landing.iter().fold(V3::ZERO, |a, (_, p)| a + *p) * (1.0 / n);
    let foot = old.swing_foot[0];
    let toes = old.swing_foot[1];
    // The toe joints between the foot body and the toes: the toes' ancestors below the foot.
    let toe_joints: Vec<usize> = std::iter::once(toes)
        .chain(old.ancestors(toes).iter().map(|&a| a as usize))
        .take_while(|&j| j != foot)
        .collect();
    let mut cs = vec![
        Constraint::Link {
            link: foot,
            point_m: center,
        },
        Constraint::Joints(toe_joints.clone()),
    ];
    let mut r = dynamics::impact(old, &mut d, q, v, &cs)?;
    let trailing = sole_points(old, &d, &old.support_foot);
    let min_vz = trailing
        .iter()
        .map(|(l, p)| dynamics::point_velocity(old, &d, *l, *p, r.base_vel_m_s, &r.v).z)
        .fold(f64::INFINITY, f64::min);
    let double_support = min_vz < -1e-6 || hold_trailing;
    let mut trailing_fz = None;
    if double_support {
        // Both soles stop: the base and the ground and toe joints of the old support foot too
        // (its held joints, `Roles::held`).
        cs.push(Constraint::Base);
        cs.push(Constraint::Joints(old.roles.held.iter().collect()));
        r = dynamics::impact(old, &mut d, q, v, &cs)?;
        // The base rows follow the landing link's 6 and its toe joints' rows.
        if hold_trailing {
            trailing_fz = Some(r.impulse[6 + toe_joints.len() + 2]);
        }
    }
    let imp = &r.impulse;
    let (fx, fy, fz) = (imp[0], imp[1], imp[2]);
    let (nx, ny) = (imp[3], imp[4]);
    let cop = if fz.abs() > 1e-12 {
        [center.x - ny / fz, center.y + nx / fz]
    } else {
        [center.x, center.y]
    };
    let mut pts: Vec<[f64; 2]> = landing.iter().map(|(_, p)| [p.x, p.y]).collect();
    let hull = dynamics::Polygon::convex_hull(&mut pts);
    let checks = ImpactChecks {
        normal_impulse_ns: fz,
        friction_ratio: if fz > 0.0 {
            (fx * fx + fy * fy).sqrt() / fz
        } else {
            f64::INFINITY
        },
        impulse_cop_margin_m: hull.signed_distance(cop),
        trailing_min_vz_m_s: min_vz,
        double_support,
        trailing_normal_impulse_ns: trailing_fz,
        energy_lost_j: -r.delta_ke_j,
    };
    let mut vv = r.v.clone();
    if double_support {
        for j in old.roles.held.iter() {
            vv[j] = 0.0;
        }
    }
    let mut dn = Data::new(new);
    let mut next = reroot.apply(old, new, &mut d, &mut dn, q, &vv, r.base_vel_m_s)?;
    // The new support sole is held: its ground and toe joints are at rest (to round-off).
    for j in new.roles.held.iter() {
        next.v[j] = 0.0;
    }
    Ok(Exchange {
        next,
        impact: r,
        checks,
        landing_center_m: center,
    })
}
