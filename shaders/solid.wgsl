// Instanced lit solids (capsules and boxes): world = origin + axis * tip + R * (scale * pos).

struct VIn {
    @location(0) pos: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) tip: f32,
};

struct IIn {
    @location(3) origin: vec4<f32>,
    @location(4) axis: vec4<f32>,
    @location(5) scale: vec4<f32>,
    @location(6) r0: vec4<f32>,
    @location(7) r1: vec4<f32>,
    @location(8) r2: vec4<f32>,
    @location(9) color: vec4<f32>,
};

struct VOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal: vec3<f32>,
    @location(1) world: vec3<f32>,
    @location(2) color: vec4<f32>,
};

@vertex
fn vs_main(v: VIn, i: IIn) -> VOut {
    let r = mat3x3<f32>(i.r0.xyz, i.r1.xyz, i.r2.xyz);
    let world = i.origin.xyz + i.axis.xyz * v.tip + r * (i.scale.xyz * v.pos);
    var o: VOut;
    o.clip = g.view_proj * vec4<f32>(world, 1.0);
    o.normal = r * v.normal;
    o.world = world;
    o.color = i.color;
    return o;
}

@fragment
fn fs_main(o: VOut) -> @location(0) vec4<f32> {
    let n = normalize(o.normal);
    var view_dir = normalize(g.eye.xyz - o.world);
    if (g.eye.w > 0.5) {
        view_dir = g.back.xyz;
    }
    let key = max(dot(n, g.light.xyz), 0.0);
    let head = max(dot(n, view_dir), 0.0);
    let ambient = g.light.w;
    let shade = ambient + (1.0 - ambient) * (0.7 * key + 0.3 * head);
    var a = o.color.a;
    if (a < 0.999) {
        // Ghosts: stronger at the silhouette so the outline reads.
        let rim = 1.0 - abs(dot(n, view_dir));
        a = clamp(a * (0.55 + 1.2 * rim * rim), 0.0, 1.0);
    }
    return finish(vec4<f32>(o.color.rgb * shade, a));
}
