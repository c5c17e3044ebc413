//! Plain draw data: what the picture of one recorded sample contains, with no GPU types.
//!
//! The core fills a [`SceneInput`] from a recording (postures from forward kinematics, soles,
//! support polygon, ZMP traces, CoM); [`build_scene_into`] turns it into a flat [`Scene`] of
//! primitives (instanced capsules/boxes, thick line segments, point markers, ground triangles)
//! that the `render` module draws in the window and offscreen alike. [`Camera`] holds the view
//! (orbit/pan/zoom, presets) and produces plain `[[f32; 4]; 4]` matrices.
//!
//! World frame: metres, right-handed, `x` forward (walking direction), `y` to the left, `z` up,
//! ground at `z = 0`.
//!
//! Files: this one holds the input and output data types; `build.rs` the scene building,
//! `bounds.rs` [`Bounds`], `camera.rs` [`View`], [`Camera`] and [`parse_size`].

mod bounds;
mod build;
mod camera;

pub use bounds::Bounds;
pub use build::{build_scene, build_scene_into, solid_instance};
pub use camera::{Camera, View, parse_size};

use crate::{Error, Result};
use std::str::FromStr;

// The draw data is plain arrays (serde- and GPU-friendly, no math type in the interface); the
// math on them is `nalgebra`'s (`Vector3::from(xyz)`, `.into()`). The names differ from
// `spatial::V3`/`M3`, the dynamics' own types.

/// A point or vector in the world frame, metres.
pub type Xyz = [f64; 3];
/// A point on the ground (`x`, `y`), metres.
pub type Xy = [f64; 2];
/// A rotation matrix, row-major: `rotation[row][col]`; its columns are the local axes in world.
pub type Rot3 = [[f64; 3]; 3];
/// An RGBA colour: sRGB components and straight alpha, all in 0..=1.
pub type Rgba = [f32; 4];

/// The identity rotation.
pub const IDENTITY: Rot3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// One rigid link drawn as a solid.
#[derive(Clone, Debug, PartialEq)]
pub enum Solid {
    /// A capsule (cylinder with hemispherical ends) from `a_m` to `b_m` of radius `radius_m`;
    /// `a_m` and `b_m` are the centres of the end caps, typically the two joints of a link.
    Capsule {
        /// Centre of one end cap (world), m.
        a_m: Xyz,
        /// Centre of the other end cap (world), m.
        b_m: Xyz,
        /// Radius, m.
        radius_m: f64,
    },
    /// A box centred at `center_m`, local axes given by `rotation` (columns), half sizes in metres.
    Box {
        /// Centre (world), m.
        center_m: Xyz,
        /// Local axes as the columns of a rotation matrix.
        rotation: Rot3,
        /// Half sizes along the local axes, m.
        half_extents_m: Xyz,
    },
}

/// A joint's rotation axis at a point, for the optional joint-axis overlay.
#[derive(Clone, Debug, PartialEq)]
pub struct JointAxis {
    /// Joint centre, metres.
    pub origin_m: Xyz,
    /// Rotation axis in world (need not be unit; it is normalised).
    pub axis: Xyz,
}

/// A link frame (origin and orientation) for the optional frame overlay.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Frame origin, metres.
    pub origin_m: Xyz,
    /// Orientation; columns are the frame's x, y, z axes in world.
    pub rotation: Rot3,
}

/// One posture of the body, as forward kinematics gives it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BodyPose {
    /// The links as solids (capsules from joint to joint, feet as boxes).
    pub solids: Vec<Solid>,
    /// Joint centres, metres; drawn as dots in stick mode.
    pub joints_m: Vec<Xyz>,
    /// Joint axes, drawn when [`SceneInput::show_joint_axes`] is set.
    pub joint_axes: Vec<JointAxis>,
    /// Link frames, drawn when [`SceneInput::show_frames`] is set.
    pub frames: Vec<Frame>,
}

/// How one body is drawn.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum BodyStyle {
    /// Opaque lit solids with depth.
    #[default]
    Solid,
    /// Translucent lit solids drawn after everything opaque.
    Ghost,
    /// Stick diagram: link axes as thick lines, joints as dots, boxes as wire frames.
    Stick,
    /// Not drawn.
    Hidden,
}

impl FromStr for BodyStyle {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s.to_ascii_lowercase().as_str() {
            "solid" => Ok(Self::Solid),
            "ghost" => Ok(Self::Ghost),
            "stick" => Ok(Self::Stick),
            "hidden" | "none" => Ok(Self::Hidden),
            _ => Err(Error::input(
                "style",
                format!("unknown body style '{s}'; expected solid|ghost|stick|hidden"),
            )),
        }
    }
}

/// Colours (sRGB, alpha) and line widths (pixels at 1080 lines of output height).
#[derive(Clone, Debug, PartialEq)]
pub struct Palette {
    /// Clear colour behind everything.
    pub background: Rgba,
    /// Ground plane fill.
    pub ground: Rgba,
    /// Minor and major grid lines.
    pub grid_minor: Rgba,
    /// Major grid lines (every [`SceneInput::grid_major_every`] minor lines, and the axes).
    pub grid_major: Rgba,
    /// Actual body drawn as solids.
    pub actual_solid: Rgba,
    /// Actual body drawn as a ghost (alpha < 1).
    pub actual_ghost: Rgba,
    /// Actual body drawn as sticks.
    pub actual_stick: Rgba,
    /// Reference body drawn as solids.
    pub reference_solid: Rgba,
    /// Reference body drawn as a ghost (alpha < 1).
    pub reference_ghost: Rgba,
    /// Reference body drawn as sticks.
    pub reference_stick: Rgba,
    /// The previous run's body (A/B), as solids, ghost or sticks.
    pub previous_body: [Rgba; 3],
    /// The previous run's ZMP trace and current point.
    pub zmp_previous: Rgba,
    /// Sole fill on the ground.
    pub sole_fill: Rgba,
    /// Sole outline.
    pub sole_outline: Rgba,
    /// Support polygon fill.
    pub support_fill: Rgba,
    /// Support polygon outline.
    pub support_outline: Rgba,
    /// Reference ZMP trace and current point.
    pub zmp_ref: Rgba,
    /// Actual ZMP trace and current point.
    pub zmp_actual: Rgba,
    /// Fill of the tolerance zone around the current reference ZMP.
    pub zone_fill: Rgba,
    /// Centre of mass marker, its vertical drop line and ground projection.
    pub com: Rgba,
    /// Actual capture point ξ = c + ċ/ω: trace and current point.
    pub capture_point: Rgba,
    /// Reference capture point ξ_ref: trace and current point.
    pub capture_point_ref: Rgba,
    /// Outline of the reachable region (support sole and the swing sole at its landing).
    pub reach_region: Rgba,
    /// A walk's planned footholds (the nominal landing of each step): rings on the ground.
    pub foothold_planned: Rgba,
    /// A walk's actual footholds (where each heel strike landed): discs on the ground, with a
    /// line from the planned one.
    pub foothold_actual: Rgba,
    /// A walk's one-step capture landings (where one step would have to land to capture the
    /// capture point): crosses on the ground, with a thin line from the planned foothold.
    pub capture_landing: Rgba,
    /// Joint-axis lines.
    pub joint_axis: Rgba,
    /// Marker outlines.
    pub outline: Rgba,
    /// Stick-diagram line width, px.
    pub stick_width_px: f32,
    /// ZMP trace width, px.
    pub trace_width_px: f32,
    /// Support polygon / sole outline width, px.
    pub outline_width_px: f32,
    /// Current-point marker diameter, px.
    pub marker_px: f32,
}

impl Default for Palette {
    fn default() -> Self {
        Self {
            background: [0.97, 0.97, 0.96, 1.0],
            ground: [0.93, 0.93, 0.90, 1.0],
            grid_minor: [0.76, 0.76, 0.72, 1.0],
            grid_major: [0.58, 0.58, 0.54, 1.0],
            actual_solid: [0.30, 0.34, 0.42, 1.0],
            actual_ghost: [0.30, 0.34, 0.42, 0.35],
            actual_stick: [0.12, 0.14, 0.18, 1.0],
            reference_solid: [0.40, 0.62, 0.90, 1.0],
            reference_ghost: [0.45, 0.68, 0.98, 0.30],
            reference_stick: [0.12, 0.45, 0.90, 1.0],
            previous_body: [
                [0.55, 0.35, 0.70, 1.0],
                [0.60, 0.40, 0.78, 0.30],
                [0.50, 0.25, 0.68, 1.0],
            ],
            zmp_previous: [0.55, 0.30, 0.75, 1.0],
            sole_fill: [0.84, 0.80, 0.72, 1.0],
            sole_outline: [0.38, 0.34, 0.28, 1.0],
            support_fill: [0.20, 0.66, 0.32, 0.22],
            support_outline: [0.10, 0.52, 0.22, 1.0],
            zmp_ref: [0.05, 0.35, 0.85, 1.0],
            zmp_actual: [0.95, 0.45, 0.0, 1.0],
            zone_fill: [0.05, 0.35, 0.85, 0.18],
            com: [0.72, 0.0, 0.45, 1.0],
            capture_point: [0.50, 0.0, 0.62, 1.0],
            capture_point_ref: [0.74, 0.60, 0.92, 1.0],
            reach_region: [0.35, 0.20, 0.50, 1.0],
            foothold_planned: [0.0, 0.55, 0.58, 1.0],
            foothold_actual: [0.80, 0.10, 0.16, 1.0],
            capture_landing: [0.52, 0.52, 0.0, 1.0],
            joint_axis: [0.80, 0.60, 0.0, 1.0],
            outline: [0.08, 0.08, 0.08, 1.0],
            stick_width_px: 4.0,
            trace_width_px: 3.0,
            outline_width_px: 2.0,
            marker_px: 14.0,
        }
    }
}

/// Everything one picture shows, as plain data the core fills from a recording.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneInput {
    /// The actual (simulated) posture.
    pub actual: BodyPose,
    /// The reference (planned) posture.
    pub reference: BodyPose,
    /// How the actual body is drawn.
    pub actual_style: BodyStyle,
    /// How the reference body is drawn.
    pub reference_style: BodyStyle,
    /// The previous run's posture at the same time (A/B ghost of the workbench).
    pub previous: BodyPose,
    /// How the previous run's body is drawn ([`BodyStyle::Hidden`] by default).
    pub previous_style: BodyStyle,
    /// The previous run's ZMP from the start up to the current time (empty to omit).
    pub zmp_previous_trace: Vec<Xy>,
    /// Sole outlines on the ground (one polygon per foot in contact or not), metres, convex, any winding.
    pub soles: Vec<Vec<Xy>>,
    /// Support polygon (convex hull of the contact soles), metres; empty to omit.
    pub support_polygon: Vec<Xy>,
    /// Reference ZMP from the start up to the current time; the last point is the current one.
    pub zmp_ref_trace: Vec<Xy>,
    /// Actual ZMP from the start up to the current time; the last point is the current one.
    pub zmp_actual_trace: Vec<Xy>,
    /// Radius of the tolerance zone drawn around the current reference ZMP, metres (0 to omit).
    pub zone_radius_m: f64,
    /// Actual capture point ξ from the start up to the current time, metres; the last point is
    /// the current one (empty to omit).
    pub capture_point_trace: Vec<Xy>,
    /// Reference capture point ξ_ref from the start up to the current time, metres; the last
    /// point is the current one (empty to omit).
    pub capture_point_ref_trace: Vec<Xy>,
    /// Outline of the reachable region (convex, any winding), metres; empty to omit.
    pub reach_region: Vec<Xy>,
    /// A walk's planned footholds (the nominal landing sole centre of each step begun), metres;
    /// empty to omit (a single half-step).
    pub footholds_planned: Vec<Xy>,
    /// A walk's actual footholds (the landing sole centre of each heel strike reached), metres,
    /// in the order of the planned ones; empty to omit.
    pub footholds_actual: Vec<Xy>,
    /// A walk's one-step capture landings of the steps begun, metres, each with the planned
    /// foothold of its step: `[planned, landing]`; empty to omit (a single half-step).
    pub capture_landings: Vec<[Xy; 2]>,
    /// Actual centre of mass, metres; drawn with its ground projection.
    pub com_m: Option<Xyz>,
    /// Reference centre of mass, metres (optional, drawn as a ring on the ground).
    pub com_ref_m: Option<Xyz>,
    /// Draw joint axes of both bodies' visible poses.
    pub show_joint_axes: bool,
    /// Draw link frames (RGB triads) of the actual body.
    pub show_frames: bool,
    /// Grid centre on the ground, metres.
    pub grid_center_m: Xy,
    /// Grid half size, metres (the ground square is twice this wide).
    pub grid_half_extent_m: f64,
    /// Grid spacing, metres.
    pub grid_spacing_m: f64,
    /// Every how many minor lines a major line is drawn.
    pub grid_major_every: u32,
    /// Colours and widths.
    pub palette: Palette,
}

impl Default for SceneInput {
    fn default() -> Self {
        Self {
            actual: BodyPose::default(),
            reference: BodyPose::default(),
            actual_style: BodyStyle::Solid,
            reference_style: BodyStyle::Ghost,
            previous: BodyPose::default(),
            previous_style: BodyStyle::Hidden,
            zmp_previous_trace: Vec::new(),
            soles: Vec::new(),
            support_polygon: Vec::new(),
            zmp_ref_trace: Vec::new(),
            zmp_actual_trace: Vec::new(),
            zone_radius_m: 0.005,
            capture_point_trace: Vec::new(),
            capture_point_ref_trace: Vec::new(),
            reach_region: Vec::new(),
            footholds_planned: Vec::new(),
            footholds_actual: Vec::new(),
            capture_landings: Vec::new(),
            com_m: None,
            com_ref_m: None,
            show_joint_axes: false,
            show_frames: false,
            grid_center_m: [0.0, 0.0],
            grid_half_extent_m: 1.0,
            grid_spacing_m: 0.1,
            grid_major_every: 5,
            palette: Palette::default(),
        }
    }
}

/// The shape of an instanced solid.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SolidKind {
    /// Unit capsule mesh: hemispheres at `origin` and `origin + axis`.
    Capsule,
    /// Unit cube mesh (corners at ±1).
    Box,
}

/// One instanced solid: `world = origin + axis·tip + R·(scale ⊙ local)`, where `tip` is 0/1 per
/// mesh vertex (capsule end caps) and `R` has columns `rotation`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolidInstance {
    /// Mesh to instance.
    pub kind: SolidKind,
    /// Capsule start / box centre, metres.
    pub origin: [f32; 3],
    /// Capsule `b − a`, metres; zero for boxes.
    pub axis: [f32; 3],
    /// Capsule radius in all three / box half extents, metres.
    pub scale: [f32; 3],
    /// Columns of the orientation (capsule: third column along `axis`).
    pub rotation: [[f32; 3]; 3],
    /// sRGB colour and alpha.
    pub color: Rgba,
}

/// A thick line segment in the world, drawn as a screen-space quad.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineSeg {
    /// Start, metres.
    pub a: [f32; 3],
    /// End, metres.
    pub b: [f32; 3],
    /// sRGB colour and alpha.
    pub color: Rgba,
    /// Width in pixels at 1080 lines of output height.
    pub width_px: f32,
}

/// Marker shapes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MarkerShape {
    /// A filled disc with a dark outline.
    Disc,
    /// A ring (outline only) in the marker colour.
    Ring,
}

/// A point marker of constant screen size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Marker {
    /// Centre, metres.
    pub pos: [f32; 3],
    /// sRGB colour and alpha.
    pub color: Rgba,
    /// Diameter in pixels at 1080 lines of output height.
    pub size_px: f32,
    /// Shape.
    pub shape: MarkerShape,
}

/// A vertex of the ground triangles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlatVertex {
    /// Position, metres.
    pub pos: [f32; 3],
    /// sRGB colour and alpha.
    pub color: Rgba,
}

/// A thick line in pixel coordinates (origin top left, `y` down), drawn over the 3D picture:
/// the hook for 2D plot overlays.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line2d {
    /// Start, pixels.
    pub a_px: [f32; 2],
    /// End, pixels.
    pub b_px: [f32; 2],
    /// sRGB colour and alpha.
    pub color: Rgba,
    /// Width, pixels (not scaled with output height).
    pub width_px: f32,
}

/// The flat, GPU-free draw list of one picture. Draw order: `ground` (painter's order), `solids`
/// (opaque, depth), `lines` and `markers` (depth-tested), `ghosts` (translucent, nearest surface
/// only), `overlay_lines` and `overlay_markers` (always on top), `lines_2d`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scene {
    /// Clear colour (sRGB).
    pub background: Rgba,
    /// Ground plane and ground polygons as a triangle list, drawn in order without depth.
    pub ground: Vec<FlatVertex>,
    /// Opaque solids.
    pub solids: Vec<SolidInstance>,
    /// Depth-tested thick lines (grid, sticks, axes, frames).
    pub lines: Vec<LineSeg>,
    /// Depth-tested markers (joints).
    pub markers: Vec<Marker>,
    /// Translucent solids.
    pub ghosts: Vec<SolidInstance>,
    /// Lines always on top (ZMP traces, support polygon, soles' outlines, zone).
    pub overlay_lines: Vec<LineSeg>,
    /// Markers always on top (current ZMP points, CoM).
    pub overlay_markers: Vec<Marker>,
    /// Pixel-space lines drawn last.
    pub lines_2d: Vec<Line2d>,
}

impl Scene {
    /// Empties every list, keeping the allocations.
    pub fn clear(&mut self) {
        self.ground.clear();
        self.solids.clear();
        self.lines.clear();
        self.markers.clear();
        self.ghosts.clear();
        self.overlay_lines.clear();
        self.overlay_markers.clear();
        self.lines_2d.clear();
    }
}

/// Shared inputs of the scene's unit tests.
#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    pub(crate) fn body() -> BodyPose {
        BodyPose {
            solids: vec![
                Solid::Capsule {
                    a_m: [0.0, 0.1, 0.05],
                    b_m: [0.0, 0.1, 0.9],
                    radius_m: 0.05,
                },
                Solid::Box {
                    center_m: [0.05, -0.1, 0.025],
                    rotation: IDENTITY,
                    half_extents_m: [0.12, 0.05, 0.025],
                },
            ],
            joints_m: vec![[0.0, 0.1, 0.05], [0.0, 0.1, 0.9]],
            ..Default::default()
        }
    }

    pub(crate) fn input() -> SceneInput {
        SceneInput {
            actual: body(),
            reference: body(),
            soles: vec![vec![[0.0, 0.0], [0.2, 0.0], [0.2, 0.1], [0.0, 0.1]]],
            support_polygon: vec![[0.0, 0.0], [0.2, 0.0], [0.2, 0.1], [0.0, 0.1]],
            zmp_ref_trace: (0..100).map(|i| [i as f64 * 0.001, 0.05]).collect(),
            zmp_actual_trace: (0..100).map(|i| [i as f64 * 0.001, 0.052]).collect(),
            com_m: Some([0.05, 0.0, 0.8]),
            ..Default::default()
        }
    }
}
