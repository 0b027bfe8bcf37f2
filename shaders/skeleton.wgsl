// The skeleton overlay: bones as lines, joints as square dots of constant pixel size,
// drawn over everything. (frame.wgsl is prepended.)

struct OverlayOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec3<f32>,
}

// Vertex inputs: `OverlayVertex` (src/gpu/gpu_data.rs).
@vertex
fn vs_bone(@location(0) position: vec3<f32>, @location(1) color: vec4<f32>) -> OverlayOut {
    var out: OverlayOut;
    out.clip = frame.clip_from_world * vec4<f32>(position, 1.0);
    out.color = linear_from_srgb(color.rgb);
    return out;
}

// One instance per joint, six vertices (two triangles) per dot.
@vertex
fn vs_joint(
    @builtin(vertex_index) corner: u32,
    @location(0) position: vec3<f32>,
    @location(1) color: vec4<f32>,
) -> OverlayOut {
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, 1.0),
    );
    var out: OverlayOut;
    let center = frame.clip_from_world * vec4<f32>(position, 1.0);
    let pixels = corners[corner % 6u] * 0.5 * frame.joint_size;
    // A pixel is 2 / viewport in NDC; scale by w to stay constant after the divide.
    let offset = pixels * 2.0 * frame.viewport.zw * center.w;
    out.clip = vec4<f32>(center.xy + offset, center.z, center.w);
    out.color = linear_from_srgb(color.rgb);
    return out;
}

@fragment
fn fs_overlay(in: OverlayOut) -> @location(0) vec4<f32> {
    return vec4<f32>(srgb_from_linear(in.color), 1.0);
}
