//! The view: named presets, an orbiting [`Camera`] (orbit/pan/zoom, framing on [`Bounds`]) and
//! its matrices, all computed with `nalgebra` and handed out as plain arrays.

use super::{Bounds, Xyz};
use crate::{Error, Result};
use nalgebra::{Matrix4, Point3, Vector3, Vector4};
use std::f64::consts::FRAC_PI_2;
use std::str::FromStr;

/// The named camera presets.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    /// Perspective from the front right, slightly above.
    Perspective,
    /// Orthographic side view from the right: `x` to the right, `z` up (Figs. 8b/9b).
    Sagittal,
    /// Orthographic front view: looking back along `−x`, the robot's left (`+y`) on screen right.
    Frontal,
    /// Orthographic view from above: `x` to the right, `y` up (Figs. 10–11).
    Top,
}

impl View {
    /// All presets, in the order of [`View::NAMES`].
    pub const ALL: [View; 4] = [View::Perspective, View::Sagittal, View::Frontal, View::Top];
    /// Preset names as parsed by `FromStr`.
    pub const NAMES: [&'static str; 4] = ["perspective", "sagittal", "frontal", "top"];
    /// The preset's name.
    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }
}

impl FromStr for View {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        let l = s.to_ascii_lowercase();
        Self::NAMES
            .iter()
            .position(|n| *n == l)
            .map(|i| Self::ALL[i])
            .ok_or_else(|| {
                Error::input(
                    "view",
                    format!("unknown view '{s}'; expected perspective|sagittal|frontal|top"),
                )
            })
    }
}

/// Parses an image size `WxH` (e.g. `1920x1080`); both at least 1. The adapter's upper limit is
/// checked by the renderer.
pub fn parse_size(s: &str) -> Result<(u32, u32)> {
    let bad = || {
        Error::input(
            "size",
            format!("'{s}' is not WxH with W, H ≥ 1 (e.g. 1920x1080)"),
        )
    };
    let (w, h) = s.split_once(['x', 'X', '×']).ok_or_else(bad)?;
    let w: u32 = w.trim().parse().map_err(|_| bad())?;
    let h: u32 = h.trim().parse().map_err(|_| bad())?;
    if w == 0 || h == 0 {
        return Err(bad());
    }
    Ok((w, h))
}

/// An orbiting camera around a target point. Orthographic views use the same `distance_m` and
/// `fov_y_rad` to set their scale: the visible half-height at the target is
/// `distance_m · tan(fov_y_rad / 2)` in both projections.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Point looked at, metres.
    pub target_m: Xyz,
    /// Eye distance from the target, metres.
    pub distance_m: f64,
    /// Azimuth of the eye about `z` from `+x`, radians.
    pub yaw_rad: f64,
    /// Elevation of the eye above the ground plane, radians, in `[−π/2, π/2]`.
    pub pitch_rad: f64,
    /// Vertical field of view, radians.
    pub fov_y_rad: f64,
    /// Orthographic instead of perspective projection.
    pub orthographic: bool,
}

impl Default for Camera {
    fn default() -> Self {
        Self::preset(View::Perspective)
    }
}

/// Distance at which an orthographic eye sits from its target, metres (clipping only).
const ORTHO_EYE_M: f64 = 50.0;

/// A usable aspect ratio (1 when not finite or not positive).
fn sane_aspect(aspect: f64) -> f64 {
    if aspect.is_finite() && aspect > 0.0 {
        aspect
    } else {
        1.0
    }
}

impl Camera {
    /// The preset's angles and projection, looking at a 1.6 m tall body at the origin.
    pub fn preset(view: View) -> Self {
        let (yaw, pitch, ortho) = match view {
            View::Perspective => (-55f64.to_radians(), 18f64.to_radians(), false),
            View::Sagittal => (-FRAC_PI_2, 0.0, true),
            View::Frontal => (0.0, 0.0, true),
            View::Top => (-FRAC_PI_2, FRAC_PI_2, true),
        };
        Self {
            target_m: [0.0, 0.0, 0.8],
            distance_m: 3.0,
            yaw_rad: yaw,
            pitch_rad: pitch,
            fov_y_rad: 35f64.to_radians(),
            orthographic: ortho,
        }
    }

    /// The preset, framed on `bounds` for a viewport of aspect `width / height`.
    pub fn framed(view: View, bounds: &Bounds, aspect: f64) -> Self {
        let mut c = Self::preset(view);
        c.frame(bounds, aspect);
        c
    }

    /// Unit vector from the target to the eye.
    pub fn back(&self) -> Xyz {
        self.back_v().into()
    }
    /// Screen-up unit vector (never degenerate, also straight from above).
    pub fn up(&self) -> Xyz {
        self.up_v().into()
    }
    /// Screen-right unit vector.
    pub fn right(&self) -> Xyz {
        self.right_v().into()
    }
    /// The eye position, metres (placed far back for orthographic views).
    pub fn eye(&self) -> Xyz {
        self.eye_p().coords.into()
    }
    /// Visible half-height at the target distance, metres.
    pub fn half_height_m(&self) -> f64 {
        self.distance_m * (0.5 * self.fov_y_rad).tan()
    }

    fn back_v(&self) -> Vector3<f64> {
        let (sy, cy) = self.yaw_rad.sin_cos();
        let (sp, cp) = self.pitch_rad.sin_cos();
        Vector3::new(cp * cy, cp * sy, sp)
    }
    fn up_v(&self) -> Vector3<f64> {
        let (sy, cy) = self.yaw_rad.sin_cos();
        let (sp, cp) = self.pitch_rad.sin_cos();
        Vector3::new(-sp * cy, -sp * sy, cp)
    }
    fn right_v(&self) -> Vector3<f64> {
        (-self.back_v()).cross(&self.up_v())
    }
    fn target_p(&self) -> Point3<f64> {
        Point3::from(self.target_m)
    }
    fn eye_p(&self) -> Point3<f64> {
        let d = if self.orthographic {
            ORTHO_EYE_M
        } else {
            self.distance_m
        };
        self.target_p() + self.back_v() * d
    }
    fn clip_planes(&self) -> (f64, f64) {
        if self.orthographic {
            (0.1, 2.0 * ORTHO_EYE_M)
        } else {
            (
                (self.distance_m * 0.02).max(0.005),
                self.distance_m * 20.0 + 10.0,
            )
        }
    }

    /// Rotates the eye about the target: `d_yaw` about `z`, `d_pitch` up, radians.
    pub fn orbit(&mut self, d_yaw_rad: f64, d_pitch_rad: f64) {
        self.yaw_rad = (self.yaw_rad + d_yaw_rad).rem_euclid(std::f64::consts::TAU);
        self.pitch_rad = (self.pitch_rad + d_pitch_rad).clamp(-FRAC_PI_2, FRAC_PI_2);
    }
    /// Moves the target in the screen plane so the picture follows a drag of `(dx, dy)` pixels
    /// (`y` down) in a viewport `viewport_h_px` high.
    pub fn pan(&mut self, dx_px: f64, dy_px: f64, viewport_h_px: f64) {
        let m_per_px = 2.0 * self.half_height_m() / viewport_h_px.max(1.0);
        let d = self.right_v() * (-dx_px * m_per_px) + self.up_v() * (dy_px * m_per_px);
        self.target_m = (self.target_p() + d).coords.into();
    }
    /// Zooms in by `factor` (> 1 closer, < 1 farther); distance kept in 0.05..=200 m.
    pub fn zoom(&mut self, factor: f64) {
        if factor.is_finite() && factor > 0.0 {
            self.distance_m = (self.distance_m / factor).clamp(0.05, 200.0);
        }
    }

    /// Aims at the centre of `bounds` and sets the distance so all of it is visible with a margin
    /// in a viewport of aspect `width / height`. Empty bounds leave the camera unchanged.
    pub fn frame(&mut self, bounds: &Bounds, aspect: f64) {
        if bounds.is_empty() {
            return;
        }
        let aspect = sane_aspect(aspect);
        const MARGIN: f64 = 1.12;
        let c = Point3::from(bounds.center());
        let (r, u, b) = (self.right_v(), self.up_v(), self.back_v());
        let ty = (0.5 * self.fov_y_rad).tan();
        let tx = ty * aspect;
        let mut need = 0.0f64;
        for k in bounds.corners() {
            let d = Point3::from(k) - c;
            let (x, y, z) = (d.dot(&r).abs(), d.dot(&u).abs(), d.dot(&b));
            need = if self.orthographic {
                need.max(y / ty).max(x / tx)
            } else {
                need.max(z + MARGIN * (y / ty).max(x / tx))
            };
        }
        self.target_m = c.coords.into();
        self.distance_m = if self.orthographic {
            need * MARGIN
        } else {
            need
        }
        .max(0.05);
    }

    /// World-to-view matrix (right-handed, looking down `−z`), column-major `m[col][row]`.
    pub fn view_matrix(&self) -> [[f32; 4]; 4] {
        self.view64().cast::<f32>().into()
    }
    /// Projection matrix for `aspect = width / height` (depth 0..1), column-major.
    pub fn projection_matrix(&self, aspect: f64) -> [[f32; 4]; 4] {
        self.proj64(aspect).cast::<f32>().into()
    }
    /// `projection · view`, column-major, as the shaders take it.
    pub fn view_projection(&self, aspect: f64) -> [[f32; 4]; 4] {
        (self.proj64(aspect) * self.view64()).cast::<f32>().into()
    }
    /// Pixel coordinates (origin top left, `y` down, pixel centres at `i + 0.5`) of a world point
    /// in a `width × height` viewport, and its depth 0..1; `None` behind the eye.
    pub fn project(&self, p: Xyz, width: u32, height: u32) -> Option<[f64; 3]> {
        let m = self.proj64(f64::from(width) / f64::from(height.max(1))) * self.view64();
        let clip = m * Vector4::new(p[0], p[1], p[2], 1.0);
        if clip.w <= 1e-9 {
            return None;
        }
        let ndc = clip.xyz() / clip.w;
        Some([
            (ndc.x + 1.0) * 0.5 * f64::from(width),
            (1.0 - ndc.y) * 0.5 * f64::from(height),
            ndc.z,
        ])
    }

    /// The look-at matrix: rows `right`, `up`, `back`, eye at the origin.
    fn view64(&self) -> Matrix4<f64> {
        Matrix4::look_at_rh(&self.eye_p(), &self.target_p(), &self.up_v())
    }
    /// Perspective or orthographic projection to wgpu's clip space (depth 0..1, which
    /// `nalgebra`'s `Perspective3`/`Orthographic3` do not use, hence written out).
    fn proj64(&self, aspect: f64) -> Matrix4<f64> {
        let aspect = sane_aspect(aspect);
        let (n, f) = self.clip_planes();
        if self.orthographic {
            let hh = self.half_height_m().max(1e-6);
            let hw = hh * aspect;
            #[rustfmt::skip]
            let m = Matrix4::new(
                1.0 / hw, 0.0, 0.0, 0.0,
                0.0, 1.0 / hh, 0.0, 0.0,
                0.0, 0.0, 1.0 / (n - f), n / (n - f),
                0.0, 0.0, 0.0, 1.0,
            );
            m
        } else {
            let fy = 1.0 / (0.5 * self.fov_y_rad).tan();
            #[rustfmt::skip]
            let m = Matrix4::new(
                fy / aspect, 0.0, 0.0, 0.0,
                0.0, fy, 0.0, 0.0,
                0.0, 0.0, f / (n - f), n * f / (n - f),
                0.0, 0.0, -1.0, 0.0,
            );
            m
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::input;
    use super::*;

    #[test]
    fn views_parse_and_unknown_is_an_error() {
        for (v, n) in View::ALL.iter().zip(View::NAMES) {
            assert_eq!(n.parse::<View>().unwrap(), *v);
            assert_eq!(v.name(), n);
        }
        assert_eq!("TOP".parse::<View>().unwrap(), View::Top);
        let e = "isometric".parse::<View>().unwrap_err().to_string();
        assert!(e.contains("isometric") && e.contains("sagittal"), "{e}");
    }

    #[test]
    fn sizes_parse() {
        assert_eq!(parse_size("1920x1080").unwrap(), (1920, 1080));
        for bad in ["0x10", "10x0", "10", "ax3", "-1x3", ""] {
            assert!(parse_size(bad).is_err(), "{bad}");
        }
    }

    /// The look-at matrix is the orthonormal basis the camera names: rows right, up, back and
    /// the eye mapped to the origin (the hand-written matrix it replaced).
    #[test]
    fn view_matrix_is_the_camera_basis() {
        for v in View::ALL {
            let mut c = Camera::preset(v);
            c.orbit(0.3, -0.2);
            let m = c.view64();
            let (r, u, b, e) = (c.right_v(), c.up_v(), c.back_v(), c.eye_p().coords);
            for (row, axis) in [r, u, b].iter().enumerate() {
                for col in 0..3 {
                    assert!(
                        (m[(row, col)] - axis[col]).abs() < 1e-12,
                        "{v:?} {row} {col}"
                    );
                }
                assert!((m[(row, 3)] + axis.dot(&e)).abs() < 1e-9, "{v:?} {row}");
            }
            assert_eq!(m.row(3), nalgebra::RowVector4::new(0.0, 0.0, 0.0, 1.0));
        }
    }

    #[test]
    fn presets_orient_the_picture() {
        let (w, h) = (800, 600);
        let px = |c: &Camera, p: Xyz| c.project(p, w, h).unwrap();
        let side = Camera::preset(View::Sagittal);
        assert!(
            px(&side, [1.0, 0.0, 0.8])[0] > px(&side, [0.0, 0.0, 0.8])[0],
            "x right"
        );
        assert!(
            px(&side, [0.0, 0.0, 1.0])[1] < px(&side, [0.0, 0.0, 0.5])[1],
            "z up"
        );
        let top = Camera::preset(View::Top);
        assert!(
            px(&top, [1.0, 0.0, 0.0])[0] > px(&top, [0.0, 0.0, 0.0])[0],
            "x right"
        );
        assert!(
            px(&top, [0.0, 1.0, 0.0])[1] < px(&top, [0.0, 0.0, 0.0])[1],
            "y up"
        );
        let front = Camera::preset(View::Frontal);
        assert!(px(&front, [0.0, 1.0, 0.8])[0] > px(&front, [0.0, 0.0, 0.8])[0]);
        for v in View::ALL {
            let c = Camera::preset(v);
            let t = px(&c, c.target_m);
            assert!((t[0] - 400.0).abs() < 1e-6 && (t[1] - 300.0).abs() < 1e-6);
            let z = t[2];
            assert!((0.0..=1.0).contains(&z), "{v:?} depth {z}");
        }
    }

    #[test]
    fn framing_keeps_bounds_in_view() {
        let mut b = Bounds::of_input(&input());
        b.extend([0.4, 0.2, 1.6]); // as if accumulated over a half-step
        for aspect in [0.5, 1.0, 16.0 / 9.0] {
            let (w, h) = ((600.0 * aspect) as u32, 600);
            for v in View::ALL {
                let c = Camera::framed(v, &b, f64::from(w) / f64::from(h));
                let mut lo = [f64::MAX; 2];
                let mut hi = [f64::MIN; 2];
                for k in b.corners() {
                    let p = c.project(k, w, h).unwrap();
                    assert!(p[0] >= 0.0 && p[0] <= f64::from(w), "{v:?} {p:?}");
                    assert!(p[1] >= 0.0 && p[1] <= f64::from(h), "{v:?} {p:?}");
                    assert!((0.0..=1.0).contains(&p[2]));
                    for k in 0..2 {
                        lo[k] = lo[k].min(p[k]);
                        hi[k] = hi[k].max(p[k]);
                    }
                }
                // And not tiny: the bounds fill a good part of one direction.
                let fill = ((hi[0] - lo[0]) / f64::from(w)).max((hi[1] - lo[1]) / f64::from(h));
                assert!(fill > 0.6, "{v:?} fill {fill}");
            }
        }
    }

    #[test]
    fn orbit_pan_zoom() {
        let mut c = Camera::preset(View::Perspective);
        let d = c.distance_m;
        c.zoom(2.0);
        assert!((c.distance_m - d / 2.0).abs() < 1e-12);
        c.zoom(0.0);
        assert!((c.distance_m - d / 2.0).abs() < 1e-12);
        c.orbit(0.0, 10.0);
        assert_eq!(c.pitch_rad, FRAC_PI_2);
        let mut c = Camera::preset(View::Sagittal);
        let before = c.project([0.0, 0.0, 0.8], 800, 600).unwrap();
        c.pan(10.0, 5.0, 600.0);
        let after = c.project([0.0, 0.0, 0.8], 800, 600).unwrap();
        assert!((after[0] - before[0] - 10.0).abs() < 1e-6);
        assert!((after[1] - before[1] - 5.0).abs() < 1e-6);
    }
}
