// The deformed surface, lit for judging a sculpt, and its wireframe overlay.
// (frame.wgsl is prepended.)

struct MeshOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec3<f32>,
    @location(3) displacement: f32,
}

// Vertex inputs: `DeformedVertex` (src/gpu/gpu_data.rs) and the part colour.
@vertex
fn vs_mesh(
    @location(0) position: vec3<f32>,
    @location(1) displacement: f32,
    @location(2) normal: vec3<f32>,
    @location(3) color: vec4<f32>,
) -> MeshOut {
    var out: MeshOut;
    out.clip = frame.clip_from_world * vec4<f32>(position, 1.0);
    out.world = position;
    out.normal = normal;
    out.color = linear_from_srgb(color.rgb);
    out.displacement = displacement;
    return out;
}

// Blue (barely moved) through green and yellow to red (`heat_scale` or more).
fn heat_ramp(t: f32) -> vec3<f32> {
    let x = clamp(t, 0.0, 1.0);
    let r = clamp(1.5 - abs(4.0 * x - 3.0), 0.0, 1.0);
    let g = clamp(1.5 - abs(4.0 * x - 2.0), 0.0, 1.0);
    let b = clamp(1.5 - abs(4.0 * x - 1.0), 0.0, 1.0);
    return vec3<f32>(r, g, b);
}

// Two-sided Lambert from a key light that follows the camera, a hemisphere fill, and a soft
// rim that outlines the silhouette. Flat enough to read surface shape, no speculars to
// confuse a sculpt with a highlight.
@fragment
fn fs_mesh(in: MeshOut) -> @location(0) vec4<f32> {
    let v = normalize(frame.eye.xyz - in.world);
    let len = length(in.normal);
    var n = select(v, in.normal / len, len > 1e-8);
    if dot(n, v) < 0.0 {
        n = -n;
    }
    var albedo = in.color;
    if (frame.flags & FLAG_HEATMAP) != 0u {
        albedo = select(vec3<f32>(0.3), heat_ramp(in.displacement / frame.heat_scale), in.displacement > 0.0);
    }
    let key = max(dot(n, frame.light.xyz), 0.0);
    let hemisphere = 0.5 + 0.5 * n.y;
    let rim = pow(1.0 - max(dot(n, v), 0.0), 3.0);
    let lit = albedo * (0.12 + 0.18 * hemisphere + 0.75 * key) + vec3<f32>(0.12) * rim;
    return vec4<f32>(srgb_from_linear(lit), 1.0);
}

// Pull lines this fraction of their depth towards the camera so they win against the
// surface they lie on (portable: depth bias does not apply to lines everywhere).
const WIRE_PULL: f32 = 5e-4;

@vertex
fn vs_wire(@location(0) position: vec3<f32>) -> @builtin(position) vec4<f32> {
    var clip = frame.clip_from_world * vec4<f32>(position, 1.0);
    // Reversed depth: nearer is larger.
    clip.z = clip.z * (1.0 + WIRE_PULL);
    return clip;
}

@fragment
fn fs_wire() -> @location(0) vec4<f32> {
    return vec4<f32>(srgb_from_linear(vec3<f32>(0.008, 0.01, 0.012)), 1.0);
}
