// Screen-size point markers: disc with a dark outline, or ring. pos.w: diameter (px).
// params.x: shape (0 disc, 1 ring).

struct MIn {
    @location(0) pos: vec4<f32>,
    @location(1) color: vec4<f32>,
    @location(2) params: vec4<f32>,
};

struct VOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
    @location(1) uv: vec2<f32>,
    @location(2) radius_px: f32,
    @location(3) shape: f32,
};

@vertex
fn vs_main(@builtin(vertex_index) vi: u32, m: MIn) -> VOut {
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, 1.0),
    );
    let k = corners[vi];
    let r = 0.5 * m.pos.w * g.viewport.z + 1.0;
    let c = g.view_proj * vec4<f32>(m.pos.xyz, 1.0);
    var o: VOut;
    o.clip = c + vec4<f32>(k * r / (0.5 * g.viewport.xy) * c.w, 0.0, 0.0);
    if (c.w <= 0.0) {
        o.clip = vec4<f32>(2.0, 2.0, 2.0, 1.0);
    }
    o.color = m.color;
    o.uv = k * r;
    o.radius_px = r - 1.0;
    o.shape = m.params.x;
    return o;
}

@fragment
fn fs_main(o: VOut) -> @location(0) vec4<f32> {
    let d = length(o.uv);
    let r = o.radius_px;
    let edge = clamp(r - d + 0.5, 0.0, 1.0);
    if (edge <= 0.0) {
        discard;
    }
    let line = max(1.5 * g.viewport.z, 0.16 * r);
    var c = o.color;
    if (o.shape > 0.5) {
        // Ring: only the outer band, in the marker colour.
        let band = max(2.0, 0.22 * r);
        let inner = clamp(d - (r - band) + 0.5, 0.0, 1.0);
        c.a = c.a * edge * inner;
    } else {
        let outline = vec4<f32>(0.006, 0.006, 0.006, 1.0);
        let t = clamp(d - (r - line) + 0.5, 0.0, 1.0);
        c = mix(c, outline, t);
        c.a = c.a * edge;
    }
    if (c.a <= 0.0) {
        discard;
    }
    return finish(c);
}
