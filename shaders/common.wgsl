// Shared by every halfstep shader: the per-frame globals.
struct Globals {
    // projection · view, column-major.
    view_proj: mat4x4<f32>,
    // Eye position (xyz), w: 1 for orthographic, 0 for perspective.
    eye: vec4<f32>,
    // Unit direction towards the key light (xyz), w: ambient term.
    light: vec4<f32>,
    // Viewport width, height (px), line-width scale, 1 if the shader must sRGB-encode.
    viewport: vec4<f32>,
    // Orthographic view direction towards the eye (xyz).
    back: vec4<f32>,
};

@group(0) @binding(0) var<uniform> g: Globals;

fn srgb_encode(c: vec3<f32>) -> vec3<f32> {
    let lo = c * 12.92;
    let hi = 1.055 * pow(c, vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(hi, lo, c <= vec3<f32>(0.0031308));
}

fn finish(c: vec4<f32>) -> vec4<f32> {
    if (g.viewport.w > 0.5) {
        return vec4<f32>(srgb_encode(clamp(c.rgb, vec3<f32>(0.0), vec3<f32>(1.0))), c.a);
    }
    return c;
}
