//! [`build_scene_into`]: a [`SceneInput`] turned into the flat draw list of a [`Scene`], in the
//! order the renderer draws it (ground, bodies, overlays). Vector math through `nalgebra`.

use super::{
    BodyPose, BodyStyle, FlatVertex, LineSeg, Marker, MarkerShape, Palette, Rgba, Rot3, Scene,
    SceneInput, Solid, SolidInstance, SolidKind, Xy, Xyz,
};
use nalgebra::{Matrix3, Vector3};

/// Heights above the ground of the flat layers, metres (only for the depth-tested grid lines).
const GRID_LIFT_M: f32 = 0.0005;
/// Segments of the tolerance zone's circle.
pub(crate) const ZONE_SEGMENTS: usize = 48;

/// Builds the draw list of `input` into a fresh [`Scene`].
pub fn build_scene(input: &SceneInput) -> Scene {
    let mut s = Scene::default();
    build_scene_into(input, &mut s);
    s
}

/// Builds the draw list of `input` into `scene`, reusing its allocations.
pub fn build_scene_into(input: &SceneInput, scene: &mut Scene) {
    scene.clear();
    scene.background = input.palette.background;
    push_ground(input, scene);
    push_bodies(input, scene);
    push_outlines_and_zone(input, scene);
    push_traces(input, scene);
    push_com(input, scene);
}

/// The ground square, its grid, the soles' and the support polygon's fills.
fn push_ground(input: &SceneInput, scene: &mut Scene) {
    let p = &input.palette;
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
        push_grid(input, scene);
    }
    for sole in &input.soles {
        push_polygon(&mut scene.ground, sole, p.sole_fill);
    }
    if input.support_polygon.len() >= 3 {
        push_polygon(&mut scene.ground, &input.support_polygon, p.support_fill);
    }
}

/// The grid lines (at most 1000 each way from the centre), every `grid_major_every`-th major.
fn push_grid(input: &SceneInput, scene: &mut Scene) {
    let p = &input.palette;
    let c = input.grid_center_m;
    let h = input.grid_half_extent_m.max(0.0);
    let sp = input.grid_spacing_m;
    if !(sp > 0.0 && h / sp <= 1000.0) {
        return;
    }
    let n = (h / sp).floor() as i64;
    let major = i64::from(input.grid_major_every.max(1));
    for i in -n..=n {
        let off = i as f64 * sp;
        let (col, w) = if i % major == 0 {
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

/// The three bodies in their styles, then the joint axes and link frames when asked for.
fn push_bodies(input: &SceneInput, scene: &mut Scene) {
    let p = &input.palette;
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
                let (o, d) = (Vector3::from(ja.origin_m), unit(Vector3::from(ja.axis)));
                let (a, b) = (o - d * 0.06, o + d * 0.06);
                scene
                    .lines
                    .push(seg(a.into(), b.into(), 0.0, p.joint_axis, 2.5));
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
            let r = rotation(&f.rotation);
            for (k, col) in AXIS_COLORS.iter().enumerate() {
                let b = Vector3::from(f.origin_m) + unit(r.column(k).into_owned()) * 0.05;
                scene.lines.push(seg(f.origin_m, b.into(), 0.0, *col, 2.0));
            }
        }
    }
}

/// The sole, support polygon and reachable region outlines, a walk's footholds, and the zone
/// around the current reference ZMP (outline on top, fill on the ground).
fn push_outlines_and_zone(input: &SceneInput, scene: &mut Scene) {
    let p = &input.palette;
    push_footholds(input, scene);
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
}

/// Half the arm length of a capture landing's cross on the ground, m.
const CAPTURE_CROSS_M: f64 = 0.02;

/// A walk's footholds: a ring at each planned one, a disc at each actual one and a line from
/// the planned to the actual landing (the foothold's error), on top; under them a cross at each
/// one-step capture landing with a thin line from its step's planned foothold.
fn push_footholds(input: &SceneInput, scene: &mut Scene) {
    let p = &input.palette;
    for [a, b] in &input.capture_landings {
        if !(a.iter().chain(b).all(|v| v.is_finite())) {
            continue;
        }
        scene.overlay_lines.push(seg(
            [a[0], a[1], 0.0],
            [b[0], b[1], 0.0],
            0.0,
            p.capture_landing,
            p.outline_width_px * 0.5,
        ));
        let d = CAPTURE_CROSS_M;
        for (u, v) in [(d, d), (d, -d)] {
            scene.overlay_lines.push(seg(
                [b[0] - u, b[1] - v, 0.0],
                [b[0] + u, b[1] + v, 0.0],
                0.0,
                p.capture_landing,
                p.outline_width_px * 1.25,
            ));
        }
    }
    for (a, b) in input.footholds_planned.iter().zip(&input.footholds_actual) {
        scene.overlay_lines.push(seg(
            [a[0], a[1], 0.0],
            [b[0], b[1], 0.0],
            0.0,
            p.foothold_actual,
            p.outline_width_px,
        ));
    }
    for q in &input.footholds_planned {
        scene.overlay_markers.push(marker(
            [q[0], q[1], 0.0],
            p.foothold_planned,
            p.marker_px * 1.3,
            MarkerShape::Ring,
        ));
    }
    for q in &input.footholds_actual {
        scene.overlay_markers.push(marker(
            [q[0], q[1], 0.0],
            p.foothold_actual,
            p.marker_px * 0.8,
            MarkerShape::Disc,
        ));
    }
}

/// The capture-point and ZMP traces, then a marker at each one's current (last) point.
fn push_traces(input: &SceneInput, scene: &mut Scene) {
    let p = &input.palette;
    let traces = [
        (&input.capture_point_ref_trace, p.capture_point_ref, 0.75),
        (&input.capture_point_trace, p.capture_point, 0.75),
        (&input.zmp_ref_trace, p.zmp_ref, 1.0),
        (&input.zmp_previous_trace, p.zmp_previous, 0.75),
        (&input.zmp_actual_trace, p.zmp_actual, 1.0),
    ];
    for (trace, color, w) in traces {
        push_trace(&mut scene.overlay_lines, trace, color, p.trace_width_px * w);
    }
    let current = [
        (
            &input.zmp_previous_trace,
            p.zmp_previous,
            0.75,
            MarkerShape::Ring,
        ),
        (
            &input.capture_point_ref_trace,
            p.capture_point_ref,
            0.8,
            MarkerShape::Ring,
        ),
        (
            &input.capture_point_trace,
            p.capture_point,
            0.8,
            MarkerShape::Disc,
        ),
        (&input.zmp_ref_trace, p.zmp_ref, 1.0, MarkerShape::Disc),
        (
            &input.zmp_actual_trace,
            p.zmp_actual,
            1.0,
            MarkerShape::Disc,
        ),
    ];
    for (trace, color, size, shape) in current {
        if let Some(&q) = trace.last() {
            scene
                .overlay_markers
                .push(marker([q[0], q[1], 0.0], color, p.marker_px * size, shape));
        }
    }
}

/// The actual CoM (marker, drop line, ground ring) and the reference CoM's ground ring.
fn push_com(input: &SceneInput, scene: &mut Scene) {
    let p = &input.palette;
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
                        rotation: r,
                        half_extents_m,
                    } => push_wire_box(scene, *center_m, r, *half_extents_m, col, w * 0.6),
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

/// The 12 edges of a box as depth-tested lines.
fn push_wire_box(scene: &mut Scene, center: Xyz, r: &Rot3, half: Xyz, col: Rgba, w: f32) {
    let (c, r, h) = (Vector3::from(center), rotation(r), Vector3::from(half));
    let corner = |i: usize| {
        let s = |bit: usize| if i & bit == 0 { -1.0 } else { 1.0 };
        let local = h.component_mul(&Vector3::new(s(1), s(2), s(4)));
        (c + r * local).into()
    };
    for i in 0..8usize {
        for bit in [1usize, 2, 4] {
            if i & bit == 0 {
                scene
                    .lines
                    .push(seg(corner(i), corner(i | bit), 0.0, col, w));
            }
        }
    }
}

/// The instance of one solid with a colour (capsule basis computed here).
pub fn solid_instance(s: &Solid, color: Rgba) -> SolidInstance {
    match s {
        Solid::Capsule { a_m, b_m, radius_m } => {
            let axis = Vector3::from(*b_m) - Vector3::from(*a_m);
            let len = axis.norm();
            let e3 = if len > 1e-12 {
                axis / len
            } else {
                Vector3::z()
            };
            let helper = if e3.z.abs() < 0.9 {
                Vector3::z()
            } else {
                Vector3::x()
            };
            let e1 = unit(helper.cross(&e3));
            let e2 = e3.cross(&e1);
            let r = radius_m.max(0.0) as f32;
            SolidInstance {
                kind: SolidKind::Capsule,
                origin: f32x3(*a_m),
                axis: axis.cast::<f32>().into(),
                scale: [r, r, r],
                rotation: Matrix3::from_columns(&[e1, e2, e3]).cast::<f32>().into(),
                color,
            }
        }
        Solid::Box {
            center_m,
            rotation: r,
            half_extents_m,
        } => SolidInstance {
            kind: SolidKind::Box,
            origin: f32x3(*center_m),
            axis: [0.0; 3],
            scale: f32x3(half_extents_m.map(|v| v.max(0.0))),
            rotation: rotation(r).cast::<f32>().into(),
            color,
        },
    }
}

/// A row-major rotation of the draw data as an `nalgebra` matrix.
fn rotation(rows: &Rot3) -> Matrix3<f64> {
    // `From<[[T; 3]; 3]>` reads columns, so the rows come in transposed.
    Matrix3::from(*rows).transpose()
}

/// `v` normalised; `+z` when it has no length.
fn unit(v: Vector3<f64>) -> Vector3<f64> {
    v.try_normalize(1e-12).unwrap_or_else(Vector3::z)
}

fn push_polygon(out: &mut Vec<FlatVertex>, poly: &[Xy], color: Rgba) {
    if poly.len() < 3 {
        return;
    }
    for k in 1..poly.len() - 1 {
        out.push(flat(poly[0], color));
        out.push(flat(poly[k], color));
        out.push(flat(poly[k + 1], color));
    }
}

fn push_loop(out: &mut Vec<LineSeg>, poly: &[Xy], color: Rgba, w: f32) {
    let n = poly.len();
    for k in 0..n {
        let a = poly[k];
        let b = poly[(k + 1) % n];
        out.push(seg([a[0], a[1], 0.0], [b[0], b[1], 0.0], 0.0, color, w));
    }
}

fn push_trace(out: &mut Vec<LineSeg>, trace: &[Xy], color: Rgba, w: f32) {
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

fn seg(a: Xyz, b: Xyz, lift: f32, color: Rgba, width_px: f32) -> LineSeg {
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

fn marker(pos: Xyz, color: Rgba, size_px: f32, shape: MarkerShape) -> Marker {
    Marker {
        pos: f32x3(pos),
        color,
        size_px,
        shape,
    }
}

fn flat(p: Xy, color: Rgba) -> FlatVertex {
    FlatVertex {
        pos: [p[0] as f32, p[1] as f32, 0.0],
        color,
    }
}

/// The `f32` copy the GPU takes.
fn f32x3(v: Xyz) -> [f32; 3] {
    v.map(|x| x as f32)
}

#[cfg(test)]
mod tests {
    use super::super::tests::input;
    use super::*;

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
        let r = Matrix3::from(i.rotation).cast::<f64>();
        assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-6);
        assert!((r[(0, 2)] - 0.6).abs() < 1e-6 && (r[(1, 2)] - 0.8).abs() < 1e-6);
        assert!(r.determinant() > 0.99, "right-handed");
    }

    /// A rotated box keeps its axes: the instance's columns and the stick edges follow the
    /// row-major rotation of the draw data, and the frame triad points along its columns.
    #[test]
    fn rotated_box_and_frames_follow_the_rotation_columns() {
        // 90° about z: local x → world y, local y → world −x.
        let rz: Rot3 = [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]];
        let b = Solid::Box {
            center_m: [1.0, 2.0, 3.0],
            rotation: rz,
            half_extents_m: [0.3, 0.1, 0.05],
        };
        let i = solid_instance(&b, [1.0; 4]);
        assert_eq!(
            i.rotation,
            [[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
        );
        let mut inp = SceneInput {
            grid_half_extent_m: 0.0,
            reference_style: BodyStyle::Hidden,
            actual_style: BodyStyle::Stick,
            show_frames: true,
            ..Default::default()
        };
        inp.actual.solids.push(b);
        inp.actual.frames.push(super::super::Frame {
            origin_m: [0.0; 3],
            rotation: rz,
        });
        let s = build_scene(&inp);
        assert_eq!(s.lines.len(), 12 + 3);
        // The box's local-x edges (length 0.6) run along world y.
        let long: Vec<_> = s.lines[..12]
            .iter()
            .filter(|l| ((l.b[1] - l.a[1]).abs() - 0.6).abs() < 1e-6)
            .collect();
        assert_eq!(long.len(), 4);
        for l in &long {
            assert!((l.b[0] - l.a[0]).abs() < 1e-6 && ((l.a[0] - 1.0).abs() - 0.1).abs() < 1e-6);
        }
        // Frame x axis drawn 5 cm along world +y.
        let fx = s.lines[12];
        assert!(
            (fx.b[1] - 0.05).abs() < 1e-6 && fx.b[0].abs() < 1e-6,
            "{fx:?}"
        );
    }
}
