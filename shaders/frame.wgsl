// Shared by mesh.wgsl and skeleton.wgsl (prepended to each when loaded).

// Keep in sync with `FrameUniform` in src/gpu/gpu_data.rs.
struct Frame {
    clip_from_world: mat4x4<f32>,
    eye: vec4<f32>,
    light: vec4<f32>,
    viewport: vec4<f32>,
    heat_scale: f32,
    flags: u32,
    joint_size: f32,
    pad: f32,
}

// `FLAG_HEATMAP` in src/gpu/gpu_data.rs.
const FLAG_HEATMAP: u32 = 1u;

@group(0) @binding(0) var<uniform> frame: Frame;

// The colour target is Rgba8Unorm holding sRGB-encoded values (what egui expects of a
// native texture, and what a PNG stores), so fragments encode their linear colour here.
fn srgb_from_linear(c: vec3<f32>) -> vec3<f32> {
    let x = clamp(c, vec3<f32>(0.0), vec3<f32>(1.0));
    let low = x * 12.92;
    let high = 1.055 * pow(x, vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(high, low, x <= vec3<f32>(0.0031308));
}

// Vertex colours arrive sRGB-encoded (`pack_color` in src/gpu/gpu_data.rs).
fn linear_from_srgb(c: vec3<f32>) -> vec3<f32> {
    let low = c / 12.92;
    let high = pow((c + 0.055) / 1.055, vec3<f32>(2.4));
    return select(high, low, c <= vec3<f32>(0.04045));
}
