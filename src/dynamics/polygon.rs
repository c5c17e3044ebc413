//! The support polygon: a convex polygon on the ground, its signed distance and nearest boundary
//! point, and the soles' geometry.

use super::Data;
use crate::model::Model;

/// Maximum number of vertices of a support polygon.
pub const MAX_POLY: usize = 16;

/// A convex polygon on the ground (counter-clockwise), stored inline.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Polygon {
    /// Vertices (x, y), m; only the first `len` are used.
    pub pts: [[f64; 2]; MAX_POLY],
    /// Number of vertices.
    pub len: usize,
}

impl Default for Polygon {
    fn default() -> Self {
        Polygon {
            pts: [[0.0; 2]; MAX_POLY],
            len: 0,
        }
    }
}

impl Polygon {
    /// The vertices in use.
    pub fn points(&self) -> &[[f64; 2]] {
        &self.pts[..self.len]
    }
    /// The bounding box (lower, upper corner), m; (+∞, −∞) for an empty polygon.
    pub fn bounds(&self) -> ([f64; 2], [f64; 2]) {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in self.points() {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        (lo, hi)
    }
    /// Signed distance from `p` to the polygon's boundary: positive inside (the margin), negative
    /// outside, m. An empty polygon gives −∞.
    pub fn signed_distance(&self, p: [f64; 2]) -> f64 {
        if self.len < 3 {
            return f64::NEG_INFINITY;
        }
        let n = self.len;
        let inside = (0..n).all(|k| {
            let (a, b) = (self.pts[k], self.pts[(k + 1) % n]);
            (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) >= 0.0
        });
        let d = self
            .nearest_boundary_point(p)
            .map_or(f64::INFINITY, |e| e.2);
        if inside { d } else { -d }
    }

    /// The point of the boundary nearest to `p`: (that point, the index k of its edge from
    /// vertex k to k + 1, the distance, m). `None` for an empty polygon.
    pub fn nearest_boundary_point(&self, p: [f64; 2]) -> Option<([f64; 2], usize, f64)> {
        let n = self.len;
        let mut best: Option<([f64; 2], usize, f64)> = None;
        for k in 0..n {
            let a = self.pts[k];
            let b = self.pts[(k + 1) % n];
            let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
            let (wx, wy) = (p[0] - a[0], p[1] - a[1]);
            let len2 = ex * ex + ey * ey;
            let t = if len2 > 0.0 {
                ((wx * ex + wy * ey) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let (dx, dy) = (wx - t * ex, wy - t * ey);
            let d = (dx * dx + dy * dy).sqrt();
            if best.is_none_or(|b| d < b.2) {
                best = Some(([a[0] + t * ex, a[1] + t * ey], k, d));
            }
        }
        best
    }
    /// Convex hull (Andrew's monotone chain) of `pts`, counter-clockwise; at most `MAX_POLY` kept.
    pub fn convex_hull(pts: &mut [[f64; 2]]) -> Polygon {
        pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
        let mut hull = Polygon::default();
        let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
            (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
        };
        let mut h: [[f64; 2]; 2 * MAX_POLY + 2] = [[0.0; 2]; 2 * MAX_POLY + 2];
        let mut k = 0usize;
        let n = pts.len().min(MAX_POLY);
        for &p in pts.iter().take(n) {
            while k >= 2 && cross(h[k - 2], h[k - 1], p) <= 1e-15 {
                k -= 1;
            }
            h[k] = p;
            k += 1;
        }
        let lower = k + 1;
        for &p in pts.iter().take(n).rev().skip(1) {
            while k >= lower && cross(h[k - 2], h[k - 1], p) <= 1e-15 {
                k -= 1;
            }
            h[k] = p;
            k += 1;
        }
        let len = k.saturating_sub(1).min(MAX_POLY);
        hull.pts[..len].copy_from_slice(&h[..len]);
        hull.len = len;
        hull
    }
}

/// The support polygon: convex hull of the soles of `links` (world, projected on the ground),
/// from the poses in `data.o_m_i`.
pub fn support_polygon(model: &Model, data: &Data, links: &[usize]) -> Polygon {
    let mut pts = [[0.0; 2]; MAX_POLY];
    let mut k = 0;
    for &l in links {
        for p in &model.links[l].sole_m {
            if k < MAX_POLY {
                let w = data.o_m_i[l].point(*p);
                pts[k] = [w.x, w.y];
                k += 1;
            }
        }
    }
    Polygon::convex_hull(&mut pts[..k])
}

/// Height of the lowest sole point of `links` (world z, m) from the link poses already in
/// `data` (after [`forward_kinematics`](super::forward_kinematics) or anything that runs it); +∞ when they have no sole.
pub fn lowest_sole_z_m(model: &Model, data: &Data, links: &[usize]) -> f64 {
    links
        .iter()
        .flat_map(|&l| {
            let o = data.o_m_i[l];
            model.links[l].sole_m.iter().map(move |p| o.point(*p).z)
        })
        .fold(f64::INFINITY, f64::min)
}
