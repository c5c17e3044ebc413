//! Collision and visual geometry recorded by the URDF importer (never loaded: meshes are file
//! names), and the points of it that can touch the ground (for sole polygons).

use crate::spatial::{M3, Se3, V3};
use std::path::PathBuf;

/// One URDF geometry element.
#[derive(Clone, Debug, PartialEq)]
pub enum GeometryShape {
    /// A box with full side lengths `size_m` along its frame's axes, m.
    Box {
        /// Full side lengths, m.
        size_m: V3,
    },
    /// A sphere about its frame's origin.
    Sphere {
        /// Radius, m.
        radius_m: f64,
    },
    /// A cylinder along its frame's z axis, centred on the origin.
    Cylinder {
        /// Radius, m.
        radius_m: f64,
        /// Length along z, m.
        length_m: f64,
    },
    /// A mesh file (not loaded).
    Mesh {
        /// The file name as written (`package://…` or a path).
        filename: String,
        /// The resolved path (`package://` looked up on the search path; a relative path
        /// against the URDF's folder). Not checked for existence.
        path: PathBuf,
        /// Scale per axis.
        scale: V3,
    },
}

/// A `<collision>` or `<visual>` element, in the frame of the model link that carries it (the
/// URDF link merged into its body and, where the joint axis was rotated, in the rotated frame).
#[derive(Clone, Debug, PartialEq)]
pub struct Geometry {
    /// The URDF link it was written in.
    pub urdf_link: String,
    /// `true` for `<collision>`, `false` for `<visual>`.
    pub collision: bool,
    /// The geometry's frame in the model link's frame.
    pub origin: Se3,
    /// What it is.
    pub shape: GeometryShape,
}

impl Geometry {
    /// Points of the shape in the model link's frame that can be its lowest for a link frame
    /// rotated by `r_world` (the link's orientation in the world): a box's 8 corners, a sphere's
    /// lowest point, 16 points on each rim of a cylinder. `None` for a mesh (not loaded).
    pub fn support_points(&self, r_world: &M3) -> Option<Vec<V3>> {
        let o = &self.origin;
        match &self.shape {
            GeometryShape::Box { size_m } => {
                let h = *size_m * 0.5;
                let mut pts = Vec::with_capacity(8);
                for sx in [-1.0, 1.0] {
                    for sy in [-1.0, 1.0] {
                        for sz in [-1.0, 1.0] {
                            pts.push(o.point(V3::new(sx * h.x, sy * h.y, sz * h.z)));
                        }
                    }
                }
                Some(pts)
            }
            GeometryShape::Sphere { radius_m } => {
                // The lowest point: the centre minus the radius along the world's z, in the link.
                let down = r_world.tr_mul_v(V3::new(0.0, 0.0, -*radius_m));
                Some(vec![o.point(V3::ZERO) + down])
            }
            GeometryShape::Cylinder { radius_m, length_m } => {
                let mut pts = Vec::with_capacity(32);
                for k in 0..16 {
                    let t = k as f64 * std::f64::consts::TAU / 16.0;
                    for z in [-0.5 * length_m, 0.5 * length_m] {
                        pts.push(o.point(V3::new(radius_m * t.cos(), radius_m * t.sin(), z)));
                    }
                }
                Some(pts)
            }
            GeometryShape::Mesh { .. } => None,
        }
    }

    /// The same element seen in another frame: `x` maps the current link frame into it.
    pub fn transformed(&self, x: &Se3) -> Geometry {
        Geometry {
            origin: x.compose(&self.origin),
            ..self.clone()
        }
    }
}

/// The convex hull of 2-D points, counter-clockwise, without collinear points (Andrew's
/// monotone chain). Fewer than three distinct points give them back as they are.
pub fn convex_hull(mut pts: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    pts.dedup_by(|a, b| (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12);
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut hull: Vec<[f64; 2]> = Vec::with_capacity(2 * pts.len());
    for pass in 0..2 {
        let start = hull.len();
        let it: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 {
            Box::new(pts.iter())
        } else {
            Box::new(pts.iter().rev())
        };
        for &p in it {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 1e-15
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hull_of_a_square_with_inner_points() {
        let h = convex_hull(vec![
            [0.0, 0.0],
            [1.0, 0.0],
            [0.5, 0.5],
            [1.0, 1.0],
            [0.0, 1.0],
            [0.5, 0.0],
        ]);
        assert_eq!(h, vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]);
    }
}
