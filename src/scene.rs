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

use crate::{Error, Result};
use std::f64::consts::FRAC_PI_2;
use std::str::FromStr;

/// A point or vector in the world frame, metres.
pub type V3 = [f64; 3];
/// A point on the ground (`x`, `y`), metres.
pub type V2 = [f64; 2];
/// A rotation matrix, row-major: `rotation[row][col]`; its columns are the local axes in world.
pub type M3 = [[f64; 3]; 3];
/// An RGBA colour: sRGB components and straight alpha, all in 0..=1.
pub type Rgba = [f32; 4];

/// The identity rotation.
pub const IDENTITY: M3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// One rigid link drawn as a solid.
#[derive(Clone, Debug, PartialEq)]
pub enum Solid {
    /// A capsule (cylinder with hemispherical ends) from `a_m` to `b_m` of radius `radius_m`;
    /// `a_m` and `b_m` are the centres of the end caps, typically the two joints of a link.
    Capsule {
        /// Centre of one end cap (world), m.
        a_m: V3,
        /// Centre of the other end cap (world), m.
        b_m: V3,
        /// Radius, m.
        radius_m: f64,
    },
    /// A box centred at `center_m`, local axes given by `rotation` (columns), half sizes in metres.
    Box {
        /// Centre (world), m.
        center_m: V3,
        /// Local axes as the columns of a rotation matrix.
        rotation: M3,
        /// Half sizes along the local axes, m.
        half_extents_m: V3,
    },
}

/// A joint's rotation axis at a point, for the optional joint-axis overlay.
#[derive(Clone, Debug, PartialEq)]
pub struct JointAxis {
    /// Joint centre, metres.
    pub origin_m: V3,
    /// Rotation axis in world (need not be unit; it is normalised).
    pub axis: V3,
}

/// A link frame (origin and orientation) for the optional frame overlay.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Frame origin, metres.
    pub origin_m: V3,
    /// Orientation; columns are the frame's x, y, z axes in world.
    pub rotation: M3,
}

/// One posture of the body, as forward kinematics gives it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BodyPose {
    /// The links as solids (capsules from joint to joint, feet as boxes).
    pub solids: Vec<Solid>,
    /// Joint centres, metres; drawn as dots in stick mode.
    pub joints_m: Vec<V3>,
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
    pub zmp_previous_trace: Vec<V2>,
    /// Sole outlines on the ground (one polygon per foot in contact or not), metres, convex, any winding.
    pub soles: Vec<Vec<V2>>,
    /// Support polygon (convex hull of the contact soles), metres; empty to omit.
    pub support_polygon: Vec<V2>,
    /// Reference ZMP from the start up to the current time; the last point is the current one.
    pub zmp_ref_trace: Vec<V2>,
    /// Actual ZMP from the start up to the current time; the last point is the current one.
    pub zmp_actual_trace: Vec<V2>,
    /// Radius of the tolerance zone drawn around the current reference ZMP, metres (0 to omit).
    pub zone_radius_m: f64,
    /// Actual capture point ξ from the start up to the current time, metres; the last point is
    /// the current one (empty to omit).
    pub capture_point_trace: Vec<V2>,
    /// Reference capture point ξ_ref from the start up to the current time, metres; the last
    /// point is the current one (empty to omit).
    pub capture_point_ref_trace: Vec<V2>,
    /// Outline of the reachable region (convex, any winding), metres; empty to omit.
    pub reach_region: Vec<V2>,
    /// Actual centre of mass, metres; drawn with its ground projection.
    pub com_m: Option<V3>,
    /// Reference centre of mass, metres (optional, drawn as a ring on the ground).
    pub com_ref_m: Option<V3>,
    /// Draw joint axes of both bodies' visible poses.
    pub show_joint_axes: bool,
    /// Draw link frames (RGB triads) of the actual body.
    pub show_frames: bool,
    /// Grid centre on the ground, metres.
    pub grid_center_m: V2,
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

/// Builds the draw list of `input` into a fresh [`Scene`].
pub fn build_scene(input: &SceneInput) -> Scene {
    let mut s = Scene::default();
    build_scene_into(input, &mut s);
    s
}

/// Heights above the ground of the flat layers, metres (only for the depth-tested grid lines).
const GRID_LIFT_M: f32 = 0.0005;
const ZONE_SEGMENTS: usize = 48;

/// Builds the draw list of `input` into `scene`, reusing its allocations.
pub fn build_scene_into(input: &SceneInput, scene: &mut Scene) {
    scene.clear();
    let p = &input.palette;
    scene.background = p.background;

    // Ground plane and grid.
    let c = input.grid_center_m;
    let h = input.grid_half_extent_m.max(0.0);
    if h > 0.0 {
        let quad = [
            [c[0] - h, c[1] - h],
            [c[0] + h, c[1] - h],
            [c[0] + h, c[1] + h],
            [c[0] - h, c[1] + h],
        ];
        push_polygon(&mut scene.ground, &quad, p.ground);
        let sp = input.grid_spacing_m;
        if sp > 0.0 && h / sp <= 1000.0 {
            let n = (h / sp).floor() as i64;
            let major = i64::from(input.grid_major_every.max(1));
            for i in -n..=n {
                let off = i as f64 * sp;
                let is_major = i % major == 0;
                let (col, w) = if is_major {
                    (p.grid_major, 1.5)
                } else {
                    (p.grid_minor, 1.0)
                };
                let x = c[0] + off;
                let y = c[1] + off;
                scene.lines.push(seg(
                    [x, c[1] - h, 0.0],
                    [x, c[1] + h, 0.0],
                    GRID_LIFT_M,
                    col,
                    w,
                ));
                scene.lines.push(seg(
                    [c[0] - h, y, 0.0],
                    [c[0] + h, y, 0.0],
                    GRID_LIFT_M,
                    col,
                    w,
                ));
            }
        }
    }

    // Soles and support polygon on the ground.
    for sole in &input.soles {
        push_polygon(&mut scene.ground, sole, p.sole_fill);
    }
    if input.support_polygon.len() >= 3 {
        push_polygon(&mut scene.ground, &input.support_polygon, p.support_fill);
    }

    // Bodies.
    push_body(
        scene,
        &input.actual,
        input.actual_style,
        [p.actual_solid, p.actual_ghost, p.actual_stick],
        p,
    );
    push_body(
        scene,
        &input.reference,
        input.reference_style,
        [p.reference_solid, p.reference_ghost, p.reference_stick],
        p,
    );
    push_body(
        scene,
        &input.previous,
        input.previous_style,
        p.previous_body,
        p,
    );
    if input.show_joint_axes {
        for (pose, style) in [
            (&input.actual, input.actual_style),
            (&input.reference, input.reference_style),
        ] {
            if style == BodyStyle::Hidden {
                continue;
            }
            for ja in &pose.joint_axes {
                let d = normalize(ja.axis);
                let a = add(ja.origin_m, scale(d, -0.06));
                let b = add(ja.origin_m, scale(d, 0.06));
                scene.lines.push(seg(a, b, 0.0, p.joint_axis, 2.5));
            }
        }
    }
    if input.show_frames && input.actual_style != BodyStyle::Hidden {
        const AXIS_COLORS: [Rgba; 3] = [
            [0.84, 0.15, 0.16, 1.0],
            [0.17, 0.63, 0.17, 1.0],
            [0.12, 0.47, 0.71, 1.0],
        ];
        for f in &input.actual.frames {
            for (k, col) in AXIS_COLORS.iter().enumerate() {
                let axis = [f.rotation[0][k], f.rotation[1][k], f.rotation[2][k]];
                let b = add(f.origin_m, scale(normalize(axis), 0.05));
                scene.lines.push(seg(f.origin_m, b, 0.0, *col, 2.0));
            }
        }
    }

    // Overlays: outlines, zone, traces, current points, CoM.
    for sole in &input.soles {
        push_loop(
            &mut scene.overlay_lines,
            sole,
            p.sole_outline,
            p.outline_width_px * 0.75,
        );
    }
    if input.support_polygon.len() >= 2 {
        push_loop(
            &mut scene.overlay_lines,
            &input.support_polygon,
            p.support_outline,
            p.outline_width_px,
        );
    }
    if input.reach_region.len() >= 2 {
        push_loop(
            &mut scene.overlay_lines,
            &input.reach_region,
            p.reach_region,
            p.outline_width_px * 0.6,
        );
    }
    if let Some(&cur) = input.zmp_ref_trace.last()
        && input.zone_radius_m > 0.0
    {
        let r = input.zone_radius_m;
        let base = scene.ground.len();
        let mut prev = [cur[0] + r, cur[1]];
        for k in 1..=ZONE_SEGMENTS {
            let t = k as f64 / ZONE_SEGMENTS as f64 * std::f64::consts::TAU;
            let q = [cur[0] + r * t.cos(), cur[1] + r * t.sin()];
            scene.overlay_lines.push(seg(
                [prev[0], prev[1], 0.0],
                [q[0], q[1], 0.0],
                0.0,
                p.zmp_ref,
                1.5,
            ));
            scene.ground.push(flat(cur, p.zone_fill));
            scene.ground.push(flat(prev, p.zone_fill));
            scene.ground.push(flat(q, p.zone_fill));
            prev = q;
        }
        debug_assert_eq!(scene.ground.len(), base + 3 * ZONE_SEGMENTS);
    }
    push_trace(
        &mut scene.overlay_lines,
        &input.capture_point_ref_trace,
        p.capture_point_ref,
        p.trace_width_px * 0.75,
    );
    push_trace(
        &mut scene.overlay_lines,
        &input.capture_point_trace,
        p.capture_point,
        p.trace_width_px * 0.75,
    );
    push_trace(
        &mut scene.overlay_lines,
        &input.zmp_ref_trace,
        p.zmp_ref,
        p.trace_width_px,
    );
    push_trace(
        &mut scene.overlay_lines,
        &input.zmp_previous_trace,
        p.zmp_previous,
        p.trace_width_px * 0.75,
    );
    push_trace(
        &mut scene.overlay_lines,
        &input.zmp_actual_trace,
        p.zmp_actual,
        p.trace_width_px,
    );
    if let Some(&q) = input.zmp_previous_trace.last() {
        scene.overlay_markers.push(marker(
            [q[0], q[1], 0.0],
            p.zmp_previous,
            p.marker_px * 0.75,
            MarkerShape::Ring,
        ));
    }
    if let Some(&q) = input.capture_point_ref_trace.last() {
        scene.overlay_markers.push(marker(
            [q[0], q[1], 0.0],
            p.capture_point_ref,
            p.marker_px * 0.8,
            MarkerShape::Ring,
        ));
    }
    if let Some(&q) = input.capture_point_trace.last() {
        scene.overlay_markers.push(marker(
            [q[0], q[1], 0.0],
            p.capture_point,
            p.marker_px * 0.8,
            MarkerShape::Disc,
        ));
    }
    if let Some(&q) = input.zmp_ref_trace.last() {
        scene.overlay_markers.push(marker(
            [q[0], q[1], 0.0],
            p.zmp_ref,
            p.marker_px,
            MarkerShape::Disc,
        ));
    }
    if let Some(&q) = input.zmp_actual_trace.last() {
        scene.overlay_markers.push(marker(
            [q[0], q[1], 0.0],
            p.zmp_actual,
            p.marker_px,
            MarkerShape::Disc,
        ));
    }
    if let Some(cm) = input.com_m {
        let ground = [cm[0], cm[1], 0.0];
        let mut col = p.com;
        col[3] *= 0.6;
        scene.lines.push(seg(cm, ground, 0.0, col, 1.5));
        scene
            .overlay_markers
            .push(marker(cm, p.com, p.marker_px, MarkerShape::Disc));
        scene
            .overlay_markers
            .push(marker(ground, p.com, p.marker_px, MarkerShape::Ring));
    }
    if let Some(cm) = input.com_ref_m {
        scene.overlay_markers.push(marker(
            [cm[0], cm[1], 0.0],
            p.reference_stick,
            p.marker_px * 0.8,
            MarkerShape::Ring,
        ));
    }
}

fn push_body(scene: &mut Scene, pose: &BodyPose, style: BodyStyle, cols: [Rgba; 3], p: &Palette) {
    match style {
        BodyStyle::Hidden => {}
        BodyStyle::Solid | BodyStyle::Ghost => {
            let (list, col) = if style == BodyStyle::Solid {
                (&mut scene.solids, cols[0])
            } else {
                (&mut scene.ghosts, cols[1])
            };
            list.extend(pose.solids.iter().map(|s| solid_instance(s, col)));
        }
        BodyStyle::Stick => {
            let col = cols[2];
            let w = p.stick_width_px;
            for s in &pose.solids {
                match s {
                    Solid::Capsule { a_m, b_m, .. } => {
                        scene.lines.push(seg(*a_m, *b_m, 0.0, col, w));
                    }
                    Solid::Box {
                        center_m,
                        rotation,
                        half_extents_m,
                    } => {
                        let corner = |i: usize| {
                            let sx = if i & 1 == 0 { -1.0 } else { 1.0 };
                            let sy = if i & 2 == 0 { -1.0 } else { 1.0 };
                            let sz = if i & 4 == 0 { -1.0 } else { 1.0 };
                            let l = [
                                sx * half_extents_m[0],
                                sy * half_extents_m[1],
                                sz * half_extents_m[2],
                            ];
                            add(*center_m, mat_vec(rotation, l))
                        };
                        for i in 0..8usize {
                            for bit in [1usize, 2, 4] {
                                if i & bit == 0 {
                                    scene.lines.push(seg(
                                        corner(i),
                                        corner(i | bit),
                                        0.0,
                                        col,
                                        w * 0.6,
                                    ));
                                }
                            }
                        }
                    }
                }
            }
            scene.markers.extend(
                pose.joints_m
                    .iter()
                    .map(|j| marker(*j, col, w * 2.2, MarkerShape::Disc)),
            );
        }
    }
}

/// The instance of one solid with a colour (capsule basis computed here).
pub fn solid_instance(s: &Solid, color: Rgba) -> SolidInstance {
    match s {
        Solid::Capsule { a_m, b_m, radius_m } => {
            let axis = sub(*b_m, *a_m);
            let len = norm(axis);
            let e3 = if len > 1e-12 {
                scale(axis, 1.0 / len)
            } else {
                [0.0, 0.0, 1.0]
            };
            let helper = if e3[2].abs() < 0.9 {
                [0.0, 0.0, 1.0]
            } else {
                [1.0, 0.0, 0.0]
            };
            let e1 = normalize(cross(helper, e3));
            let e2 = cross(e3, e1);
            let r = radius_m.max(0.0) as f32;
            SolidInstance {
                kind: SolidKind::Capsule,
                origin: f32x3(*a_m),
                axis: f32x3(axis),
                scale: [r, r, r],
                rotation: [f32x3(e1), f32x3(e2), f32x3(e3)],
                color,
            }
        }
        Solid::Box {
            center_m,
            rotation,
            half_extents_m,
        } => {
            let col = |k: usize| {
                [
                    rotation[0][k] as f32,
                    rotation[1][k] as f32,
                    rotation[2][k] as f32,
                ]
            };
            SolidInstance {
                kind: SolidKind::Box,
                origin: f32x3(*center_m),
                axis: [0.0; 3],
                scale: f32x3(half_extents_m.map(|v| v.max(0.0))),
                rotation: [col(0), col(1), col(2)],
                color,
            }
        }
    }
}

fn push_polygon(out: &mut Vec<FlatVertex>, poly: &[V2], color: Rgba) {
    if poly.len() < 3 {
        return;
    }
    for k in 1..poly.len() - 1 {
        out.push(flat(poly[0], color));
        out.push(flat(poly[k], color));
        out.push(flat(poly[k + 1], color));
    }
}

fn push_loop(out: &mut Vec<LineSeg>, poly: &[V2], color: Rgba, w: f32) {
    let n = poly.len();
    for k in 0..n {
        let a = poly[k];
        let b = poly[(k + 1) % n];
        out.push(seg([a[0], a[1], 0.0], [b[0], b[1], 0.0], 0.0, color, w));
    }
}

fn push_trace(out: &mut Vec<LineSeg>, trace: &[V2], color: Rgba, w: f32) {
    out.extend(trace.windows(2).map(|ab| {
        seg(
            [ab[0][0], ab[0][1], 0.0],
            [ab[1][0], ab[1][1], 0.0],
            0.0,
            color,
            w,
        )
    }));
}

fn seg(a: V3, b: V3, lift: f32, color: Rgba, width_px: f32) -> LineSeg {
    let mut a = f32x3(a);
    let mut b = f32x3(b);
    a[2] += lift;
    b[2] += lift;
    LineSeg {
        a,
        b,
        color,
        width_px,
    }
}

fn marker(pos: V3, color: Rgba, size_px: f32, shape: MarkerShape) -> Marker {
    Marker {
        pos: f32x3(pos),
        color,
        size_px,
        shape,
    }
}

fn flat(p: V2, color: Rgba) -> FlatVertex {
    FlatVertex {
        pos: [p[0] as f32, p[1] as f32, 0.0],
        color,
    }
}

fn f32x3(v: V3) -> [f32; 3] {
    [v[0] as f32, v[1] as f32, v[2] as f32]
}
fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn scale(a: V3, s: f64) -> V3 {
    [a[0] * s, a[1] * s, a[2] * s]
}
fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn norm(a: V3) -> f64 {
    dot(a, a).sqrt()
}
fn normalize(a: V3) -> V3 {
    let n = norm(a);
    if n > 1e-12 {
        scale(a, 1.0 / n)
    } else {
        [0.0, 0.0, 1.0]
    }
}
fn mat_vec(m: &M3, v: V3) -> V3 {
    [dot(m[0], v), dot(m[1], v), dot(m[2], v)]
}

/// An axis-aligned bounding box in the world, metres; accumulate it over a whole half-step so
/// framing keeps the body in view throughout.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// Smallest corner.
    pub min: V3,
    /// Largest corner.
    pub max: V3,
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
    pub fn extend(&mut self, p: V3) {
        if p.iter().all(|v| v.is_finite()) {
            self.min = [0, 1, 2].map(|k| self.min[k].min(p[k]));
            self.max = [0, 1, 2].map(|k| self.max[k].max(p[k]));
        }
    }
    /// Grows the box to contain a sphere.
    pub fn extend_sphere(&mut self, c: V3, r: f64) {
        self.extend(add(c, [r; 3]));
        self.extend(sub(c, [r; 3]));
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
                } => self.extend_sphere(*center_m, norm(*half_extents_m)),
            }
        }
        for j in &pose.joints_m {
            self.extend(*j);
        }
    }
    /// Grows the box to contain the visible bodies, soles, support polygon, ZMP traces, reachable
    /// region, reference capture point and CoM of an input (not the actual capture point, which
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
            .chain(&input.capture_point_ref_trace);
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
    pub fn center(&self) -> V3 {
        if self.is_empty() {
            return [0.0; 3];
        }
        [0, 1, 2].map(|k| 0.5 * (self.min[k] + self.max[k]))
    }
    /// The eight corners (all at the origin when empty).
    pub fn corners(&self) -> [V3; 8] {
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
    pub target_m: V3,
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
    pub fn back(&self) -> V3 {
        let (sy, cy) = self.yaw_rad.sin_cos();
        let (sp, cp) = self.pitch_rad.sin_cos();
        [cp * cy, cp * sy, sp]
    }
    /// Screen-up unit vector (never degenerate, also straight from above).
    pub fn up(&self) -> V3 {
        let (sy, cy) = self.yaw_rad.sin_cos();
        let (sp, cp) = self.pitch_rad.sin_cos();
        [-sp * cy, -sp * sy, cp]
    }
    /// Screen-right unit vector.
    pub fn right(&self) -> V3 {
        cross(scale(self.back(), -1.0), self.up())
    }
    /// The eye position, metres (placed far back for orthographic views).
    pub fn eye(&self) -> V3 {
        let d = if self.orthographic {
            ORTHO_EYE_M
        } else {
            self.distance_m
        };
        add(self.target_m, scale(self.back(), d))
    }
    /// Visible half-height at the target distance, metres.
    pub fn half_height_m(&self) -> f64 {
        self.distance_m * (0.5 * self.fov_y_rad).tan()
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
        let d = add(
            scale(self.right(), -dx_px * m_per_px),
            scale(self.up(), dy_px * m_per_px),
        );
        self.target_m = add(self.target_m, d);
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
        let aspect = if aspect.is_finite() && aspect > 0.0 {
            aspect
        } else {
            1.0
        };
        const MARGIN: f64 = 1.12;
        let c = bounds.center();
        let (r, u, b) = (self.right(), self.up(), self.back());
        let ty = (0.5 * self.fov_y_rad).tan();
        let tx = ty * aspect;
        let mut need = 0.0f64;
        for k in bounds.corners() {
            let d = sub(k, c);
            let (x, y, z) = (dot(d, r).abs(), dot(d, u).abs(), dot(d, b));
            need = if self.orthographic {
                need.max(y / ty).max(x / tx)
            } else {
                need.max(z + MARGIN * (y / ty).max(x / tx))
            };
        }
        self.target_m = c;
        self.distance_m = if self.orthographic {
            need * MARGIN
        } else {
            need
        }
        .max(0.05);
    }

    /// World-to-view matrix (right-handed, looking down `−z`), column-major `m[col][row]`.
    pub fn view_matrix(&self) -> [[f32; 4]; 4] {
        to_f32(self.view64())
    }
    /// Projection matrix for `aspect = width / height` (depth 0..1), column-major.
    pub fn projection_matrix(&self, aspect: f64) -> [[f32; 4]; 4] {
        to_f32(self.proj64(aspect))
    }
    /// `projection · view`, column-major, as the shaders take it.
    pub fn view_projection(&self, aspect: f64) -> [[f32; 4]; 4] {
        to_f32(mul4(&self.proj64(aspect), &self.view64()))
    }
    /// Pixel coordinates (origin top left, `y` down, pixel centres at `i + 0.5`) of a world point
    /// in a `width × height` viewport, and its depth 0..1; `None` behind the eye.
    pub fn project(&self, p: V3, width: u32, height: u32) -> Option<[f64; 3]> {
        let m = mul4(
            &self.proj64(f64::from(width) / f64::from(height.max(1))),
            &self.view64(),
        );
        let v = [p[0], p[1], p[2], 1.0];
        let clip: [f64; 4] = std::array::from_fn(|row| (0..4).map(|c| m[c][row] * v[c]).sum());
        if clip[3] <= 1e-9 {
            return None;
        }
        let (x, y, z) = (clip[0] / clip[3], clip[1] / clip[3], clip[2] / clip[3]);
        Some([
            (x + 1.0) * 0.5 * f64::from(width),
            (1.0 - y) * 0.5 * f64::from(height),
            z,
        ])
    }

    fn view64(&self) -> [[f64; 4]; 4] {
        let (r, u, b) = (self.right(), self.up(), self.back());
        let e = self.eye();
        // Rows of the view matrix are r, u, b; stored by columns.
        [
            [r[0], u[0], b[0], 0.0],
            [r[1], u[1], b[1], 0.0],
            [r[2], u[2], b[2], 0.0],
            [-dot(r, e), -dot(u, e), -dot(b, e), 1.0],
        ]
    }
    fn proj64(&self, aspect: f64) -> [[f64; 4]; 4] {
        let aspect = if aspect.is_finite() && aspect > 0.0 {
            aspect
        } else {
            1.0
        };
        let (n, f) = self.clip_planes();
        if self.orthographic {
            let hh = self.half_height_m().max(1e-6);
            let hw = hh * aspect;
            [
                [1.0 / hw, 0.0, 0.0, 0.0],
                [0.0, 1.0 / hh, 0.0, 0.0],
                [0.0, 0.0, 1.0 / (n - f), 0.0],
                [0.0, 0.0, n / (n - f), 1.0],
            ]
        } else {
            let fy = 1.0 / (0.5 * self.fov_y_rad).tan();
            [
                [fy / aspect, 0.0, 0.0, 0.0],
                [0.0, fy, 0.0, 0.0],
                [0.0, 0.0, f / (n - f), -1.0],
                [0.0, 0.0, n * f / (n - f), 0.0],
            ]
        }
    }
}

fn mul4(a: &[[f64; 4]; 4], b: &[[f64; 4]; 4]) -> [[f64; 4]; 4] {
    std::array::from_fn(|c| std::array::from_fn(|r| (0..4).map(|k| a[k][r] * b[c][k]).sum()))
}
fn to_f32(m: [[f64; 4]; 4]) -> [[f32; 4]; 4] {
    m.map(|c| c.map(|v| v as f32))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn body() -> BodyPose {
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

    fn input() -> SceneInput {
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

    #[test]
    fn build_counts_and_reuse() {
        let inp = input();
        let mut s = build_scene(&inp);
        assert_eq!(s.solids.len(), 2);
        assert_eq!(s.ghosts.len(), 2);
        // Two traces of 100 points: 99 segments each, plus sole + support loops + zone circle.
        assert_eq!(s.overlay_lines.len(), 99 * 2 + 4 + 4 + ZONE_SEGMENTS);
        assert_eq!(s.overlay_markers.len(), 2 + 2);
        let caps = (
            s.lines.capacity(),
            s.overlay_lines.capacity(),
            s.ground.capacity(),
        );
        build_scene_into(&inp, &mut s);
        assert_eq!(
            caps,
            (
                s.lines.capacity(),
                s.overlay_lines.capacity(),
                s.ground.capacity()
            )
        );
        let mut stick = inp.clone();
        stick.reference_style = BodyStyle::Stick;
        let s2 = build_scene(&stick);
        assert!(s2.ghosts.is_empty());
        // One capsule line + 12 box edges more than the grid-only case, and 2 joint dots.
        assert_eq!(s2.lines.len(), s.lines.len() + 13);
        assert_eq!(s2.markers.len(), 2);
    }

    #[test]
    fn capture_point_traces_markers_and_reach_region_are_drawn() {
        let mut inp = input();
        let base = build_scene(&inp);
        inp.capture_point_trace = (0..10).map(|i| [i as f64 * 0.01, 0.0]).collect();
        inp.capture_point_ref_trace = (0..20).map(|i| [i as f64 * 0.01, 0.01]).collect();
        inp.reach_region = vec![[0.0, -0.1], [0.3, -0.1], [0.3, 0.2], [0.0, 0.2]];
        let s = build_scene(&inp);
        let p = &inp.palette;
        let count = |c: Rgba| s.overlay_lines.iter().filter(|l| l.color == c).count();
        assert_eq!(count(p.capture_point), 9);
        assert_eq!(count(p.capture_point_ref), 19);
        assert_eq!(count(p.reach_region), 4);
        assert_eq!(s.overlay_lines.len(), base.overlay_lines.len() + 9 + 19 + 4);
        let cur = |c: Rgba| {
            s.overlay_markers
                .iter()
                .filter(|m| m.color == c)
                .map(|m| m.pos)
                .collect::<Vec<_>>()
        };
        assert_eq!(cur(p.capture_point), vec![[0.09, 0.0, 0.0]]);
        assert_eq!(cur(p.capture_point_ref), vec![[0.19, 0.01, 0.0]]);
    }

    #[test]
    fn capsule_basis_is_orthonormal_and_along_axis() {
        let i = solid_instance(
            &Solid::Capsule {
                a_m: [0.0, 0.0, 0.0],
                b_m: [0.3, 0.4, 0.0],
                radius_m: 0.02,
            },
            [1.0; 4],
        );
        let r = i.rotation.map(|c| c.map(f64::from));
        for a in 0..3 {
            for b in 0..3 {
                let d = dot(r[a], r[b]);
                assert!((d - if a == b { 1.0 } else { 0.0 }).abs() < 1e-6);
            }
        }
        assert!((r[2][0] - 0.6).abs() < 1e-6 && (r[2][1] - 0.8).abs() < 1e-6);
        assert!(dot(cross(r[0], r[1]), r[2]) > 0.99, "right-handed");
    }

    #[test]
    fn presets_orient_the_picture() {
        let (w, h) = (800, 600);
        let px = |c: &Camera, p: V3| c.project(p, w, h).unwrap();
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
