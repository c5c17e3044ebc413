// Ground triangles with per-vertex colour, unlit.

struct VIn {
    @location(0) pos: vec4<f32>,
    @location(1) color: vec4<f32>,
};

struct VOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn vs_main(v: VIn) -> VOut {
    var o: VOut;
    o.clip = g.view_proj * vec4<f32>(v.pos.xyz, 1.0);
    o.color = v.color;
    return o;
}

@fragment
fn fs_main(o: VOut) -> @location(0) vec4<f32> {
    return finish(o.color);
}
