// Thick line segments as screen-space quads (6 vertices per instance, no vertex buffer).
// a.w: 0 world coordinates, 1 pixel coordinates (origin top left, y down). b.w: width (px).

struct LIn {
    @location(0) a: vec4<f32>,
    @location(1) b: vec4<f32>,
    @location(2) color: vec4<f32>,
};

struct VOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
};

fn px_to_clip(p: vec2<f32>) -> vec4<f32> {
    let ndc = vec2<f32>(p.x / g.viewport.x * 2.0 - 1.0, 1.0 - p.y / g.viewport.y * 2.0);
    return vec4<f32>(ndc, 0.0, 1.0);
}

@vertex
fn vs_main(@builtin(vertex_index) vi: u32, l: LIn) -> VOut {
    var o: VOut;
    o.color = l.color;
    var ca: vec4<f32>;
    var cb: vec4<f32>;
    var width = l.b.w;
    if (l.a.w > 0.5) {
        ca = px_to_clip(l.a.xy);
        cb = px_to_clip(l.b.xy);
    } else {
        width = width * g.viewport.z;
        ca = g.view_proj * vec4<f32>(l.a.xyz, 1.0);
        cb = g.view_proj * vec4<f32>(l.b.xyz, 1.0);
        let eps = 1e-5;
        if (ca.w < eps && cb.w < eps) {
            o.clip = vec4<f32>(2.0, 2.0, 2.0, 1.0);
            return o;
        }
        if (ca.w < eps) {
            ca = mix(ca, cb, (eps - ca.w) / (cb.w - ca.w));
        }
        if (cb.w < eps) {
            cb = mix(cb, ca, (eps - cb.w) / (ca.w - cb.w));
        }
    }
    let half_vp = 0.5 * g.viewport.xy;
    let sa = ca.xy / ca.w * half_vp;
    let sb = cb.xy / cb.w * half_vp;
    let d = sb - sa;
    let len = length(d);
    var dir = vec2<f32>(1.0, 0.0);
    if (len > 1e-6) {
        dir = d / len;
    }
    let nrm = vec2<f32>(-dir.y, dir.x);
    // (t, side) per corner of two triangles.
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(0.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(0.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(0.0, 1.0),
    );
    let k = corners[vi];
    var base = ca;
    if (k.x > 0.5) {
        base = cb;
    }
    let hw = 0.5 * width;
    let off = nrm * k.y * hw + dir * (k.x * 2.0 - 1.0) * hw;
    o.clip = base + vec4<f32>(off / half_vp * base.w, 0.0, 0.0);
    return o;
}

@fragment
fn fs_main(o: VOut) -> @location(0) vec4<f32> {
    return finish(o.color);
}
