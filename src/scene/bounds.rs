//! [`Bounds`]: the axis-aligned box a camera frames.

use super::{BodyPose, BodyStyle, SceneInput, Solid, Xyz};
use nalgebra::Vector3;

/// An axis-aligned bounding box in the world, metres; accumulate it over a whole half-step so
/// framing keeps the body in view throughout.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// Smallest corner.
    pub min: Xyz,
    /// Largest corner.
    pub max: Xyz,
}

impl Default for Bounds {
    fn default() -> Self {
        Self::empty()
    }
}

impl Bounds {
    /// A box containing nothing (extending it with a point gives that point).
    pub fn empty() -> Self {
        Self {
            min: [f64::INFINITY; 3],
            max: [f64::NEG_INFINITY; 3],
        }
    }
    /// Whether nothing was added.
    pub fn is_empty(&self) -> bool {
        (0..3).any(|k| self.min[k] > self.max[k])
    }
    /// Grows the box to contain `p`; non-finite points are ignored.
    pub fn extend(&mut self, p: Xyz) {
        if p.iter().all(|v| v.is_finite()) {
            let p = Vector3::from(p);
            self.min = Vector3::from(self.min).inf(&p).into();
            self.max = Vector3::from(self.max).sup(&p).into();
        }
    }
    /// Grows the box to contain a sphere.
    pub fn extend_sphere(&mut self, c: Xyz, r: f64) {
        let (c, r) = (Vector3::from(c), Vector3::repeat(r));
        self.extend((c + r).into());
        self.extend((c - r).into());
    }
    /// Grows the box to contain every solid and joint of a pose.
    pub fn extend_pose(&mut self, pose: &BodyPose) {
        for s in &pose.solids {
            match s {
                Solid::Capsule { a_m, b_m, radius_m } => {
                    self.extend_sphere(*a_m, *radius_m);
                    self.extend_sphere(*b_m, *radius_m);
                }
                Solid::Box {
                    center_m,
                    half_extents_m,
                    ..
                } => self.extend_sphere(*center_m, Vector3::from(*half_extents_m).norm()),
            }
        }
        for j in &pose.joints_m {
            self.extend(*j);
        }
    }
    /// Grows the box to contain the visible bodies, soles, support polygon, ZMP traces, reachable
    /// region, reference capture point, a walk's footholds (capture landings included) and CoM of an input (not the actual capture point, which
    /// runs off when balance is lost).
    pub fn extend_input(&mut self, input: &SceneInput) {
        if input.actual_style != BodyStyle::Hidden {
            self.extend_pose(&input.actual);
        }
        if input.reference_style != BodyStyle::Hidden {
            self.extend_pose(&input.reference);
        }
        if input.previous_style != BodyStyle::Hidden {
            self.extend_pose(&input.previous);
        }
        let ground = input
            .soles
            .iter()
            .flatten()
            .chain(&input.support_polygon)
            .chain(&input.zmp_ref_trace)
            .chain(&input.zmp_actual_trace)
            .chain(&input.reach_region)
            .chain(&input.capture_point_ref_trace)
            .chain(&input.footholds_planned)
            .chain(&input.footholds_actual)
            .chain(input.capture_landings.iter().map(|pl| &pl[1]));
        for q in ground {
            self.extend([q[0], q[1], 0.0]);
        }
        if let Some(c) = input.com_m {
            self.extend(c);
            self.extend([c[0], c[1], 0.0]);
        }
    }
    /// The box of one input.
    pub fn of_input(input: &SceneInput) -> Self {
        let mut b = Self::empty();
        b.extend_input(input);
        b
    }
    /// Centre, metres (origin when empty).
    pub fn center(&self) -> Xyz {
        if self.is_empty() {
            return [0.0; 3];
        }
        ((Vector3::from(self.min) + Vector3::from(self.max)) * 0.5).into()
    }
    /// The eight corners (all at the origin when empty).
    pub fn corners(&self) -> [Xyz; 8] {
        if self.is_empty() {
            return [[0.0; 3]; 8];
        }
        std::array::from_fn(|i| {
            [
                if i & 1 == 0 { self.min[0] } else { self.max[0] },
                if i & 2 == 0 { self.min[1] } else { self.max[1] },
                if i & 4 == 0 { self.min[2] } else { self.max[2] },
            ]
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extend_ignores_non_finite_and_spans_spheres() {
        let mut b = Bounds::empty();
        assert!(b.is_empty());
        assert_eq!(b.center(), [0.0; 3]);
        b.extend([f64::NAN, 0.0, 0.0]);
        assert!(b.is_empty());
        b.extend_sphere([1.0, 2.0, 3.0], 0.5);
        assert_eq!((b.min, b.max), ([0.5, 1.5, 2.5], [1.5, 2.5, 3.5]));
        b.extend([-1.0, 2.0, 4.0]);
        assert_eq!((b.min, b.max), ([-1.0, 1.5, 2.5], [1.5, 2.5, 4.0]));
        assert_eq!(b.center(), [0.25, 2.0, 3.25]);
        assert_eq!(b.corners()[7], b.max);
        assert_eq!(b.corners()[0], b.min);
    }
}
