//! The instantaneous capture point of the linear inverted pendulum (Pratt et al. 2006; Koolen
//! et al. 2012) and the region the planned step can reach (issue 11; ARCHITECTURE.md,
//! "Capture point").
//!
//! ξ = c_xy + ċ_xy / ω with ω = √(g / z_c). z_c is one constant per half-step: the mean height
//! of the reference's CoM over the half-step, so that the run and the reference use the same ω.
//! The reachable region is the convex hull of the support sole (flat) and the swing sole at its
//! planned landing (the reference's last sample), projected on the ground.

use crate::dynamics::{self, Data, Polygon};
use crate::model::Model;
use crate::spatial::V3;

/// ω = √(g / z_c), 1/s, for gravity magnitude `g_mps2` and pendulum height `z_c_m`.
pub fn omega(g_mps2: f64, z_c_m: f64) -> f64 {
    (g_mps2 / z_c_m).sqrt()
}

/// The capture point ξ = c + ċ/ω on the ground (x, y), m.
pub fn capture_point(com_m: V3, com_vel_mps: V3, omega: f64) -> [f64; 2] {
    [
        com_m.x + com_vel_mps.x / omega,
        com_m.y + com_vel_mps.y / omega,
    ]
}

/// The region the step reaches: the hull of the support sole at `q_flat` (the support foot flat)
/// and the swing foot's soles at `q_landing` (the planned landing), projected on the ground.
pub fn reach_region(model: &Model, q_flat: &[f64], q_landing: &[f64]) -> Polygon {
    let mut d = Data::new(model);
    // Each foot's own hull first, so that the merged point count stays within the polygon's
    // capacity (`Polygon::convex_hull` keeps at most `MAX_POLY` input points).
    let mut merged = Vec::new();
    for (q, links) in [
        (q_flat, &model.support_foot),
        (q_landing, &model.swing_foot),
    ] {
        dynamics::forward_kinematics(model, &mut d, q);
        let mut pts = Vec::new();
        for &l in links.iter() {
            let o = d.o_m_i[l];
            for p in &model.links[l].sole_m {
                let w = o.point(*p);
                pts.push([w.x, w.y]);
            }
        }
        merged.extend_from_slice(Polygon::convex_hull(&mut pts).points());
    }
    Polygon::convex_hull(&mut merged)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_computed_capture_point() {
        // c = (0.10, −0.02, 0.9) m, ċ = (0.3, 0.06, 0) m/s, g = 9.81: ω = √(9.81/0.9) = 3.3015 1/s,
        // ξ = (0.10 + 0.3/3.3015, −0.02 + 0.06/3.3015) = (0.19087, −0.00183) m.
        let w = omega(9.81, 0.9);
        assert!((w - 3.301_514).abs() < 1e-6, "{w}");
        let xi = capture_point(V3::new(0.10, -0.02, 0.9), V3::new(0.3, 0.06, 0.0), w);
        assert!(
            (xi[0] - 0.190_867).abs() < 1e-6 && (xi[1] + 0.001_827).abs() < 1e-6,
            "{xi:?}"
        );
        // At rest the capture point is the CoM's projection.
        assert_eq!(
            capture_point(V3::new(0.1, 0.2, 0.8), V3::ZERO, w),
            [0.1, 0.2]
        );
    }
}
