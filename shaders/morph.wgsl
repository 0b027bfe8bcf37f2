// Morph, then linear-blend skinning, into the deformed vertex buffer.
//
// Two entry points, run in one compute pass each frame (see src/gpu/gpu_data.rs for the
// layout and why):
//   morph_shape    once per active shape: sums[v] += w * delta over the shape's entries;
//   skin_vertices  once over all vertices: p = rest + sums, skin with the palette, store,
//                  and clear the sums for the next frame.
// The maths is the CPU reference's (src/mesh/deform.rs), operation for operation.

// Keep in sync with `RestVertex` in src/gpu/gpu_data.rs.
struct RestVertex {
    position: vec3<f32>,
    joints01: u32,
    normal: vec3<f32>,
    joints23: u32,
    weights: vec4<f32>,
}

// Keep in sync with `DeformedVertex` in src/gpu/gpu_data.rs.
struct DeformedVertex {
    position: vec3<f32>,
    displacement: f32,
    normal: vec3<f32>,
    pad: f32,
}

// Keep in sync with `MorphSum` in src/gpu/gpu_data.rs.
struct MorphSum {
    position: vec4<f32>,
    normal: vec4<f32>,
}

// Keep in sync with `MorphDelta` in src/gpu/gpu_data.rs.
struct MorphDelta {
    delta: vec3<f32>,
    vertex: u32,
}

// Keep in sync with `NormalDelta` in src/gpu/gpu_data.rs.
struct NormalDelta {
    delta: vec3<f32>,
    pad: f32,
}

// Keep in sync with `MorphDispatch` in src/gpu/gpu_data.rs.
struct MorphDispatch {
    first: u32,
    count: u32,
    normal_first: u32,
    weight: f32,
}

// Keep in sync with `SkinParams` in src/gpu/gpu_data.rs.
struct SkinParams {
    vertex_count: u32,
    read_sums: u32,
    pad0: u32,
    pad1: u32,
}

// `NO_NORMALS` in src/gpu/gpu_data.rs.
const NO_NORMALS: u32 = 0xffffffffu;
const WORKGROUP: u32 = 64u;

// Skinning pass.
@group(0) @binding(0) var<storage, read> rest: array<RestVertex>;
@group(0) @binding(1) var<storage, read> palette: array<mat4x4<f32>>;
@group(0) @binding(2) var<storage, read_write> sums: array<MorphSum>;
@group(0) @binding(3) var<storage, read_write> deformed: array<DeformedVertex>;
@group(0) @binding(4) var<uniform> params: SkinParams;

// Morph pass: its own group, so its pipeline layout leaves group 0 empty. `morph_sums` is
// the same buffer as `sums`.
@group(1) @binding(0) var<storage, read_write> morph_sums: array<MorphSum>;
@group(1) @binding(1) var<storage, read> deltas: array<MorphDelta>;
@group(1) @binding(2) var<storage, read> normal_deltas: array<NormalDelta>;
@group(1) @binding(3) var<uniform> shape: MorphDispatch;

// Dispatches larger than 65535 workgroups are laid out in two dimensions.
fn flat_index(id: vec3<u32>, groups: vec3<u32>) -> u32 {
    return id.x + id.y * groups.x * WORKGROUP;
}

@compute @workgroup_size(64)
fn morph_shape(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let i = flat_index(id, groups);
    if i >= shape.count {
        return;
    }
    let entry = deltas[shape.first + i];
    var sum = morph_sums[entry.vertex];
    sum.position = vec4<f32>(sum.position.xyz + shape.weight * entry.delta, 0.0);
    if shape.normal_first != NO_NORMALS {
        let dn = normal_deltas[shape.normal_first + i].delta;
        sum.normal = vec4<f32>(sum.normal.xyz + shape.weight * dn, 0.0);
    }
    morph_sums[entry.vertex] = sum;
}

fn unpack_joints(packed: u32) -> vec2<u32> {
    return vec2<u32>(packed & 0xffffu, packed >> 16u);
}

// `transform_normal` in src/mesh/deform.rs: the cofactor of the linear part, sign restored.
fn transform_normal(m: mat4x4<f32>, n: vec3<f32>) -> vec3<f32> {
    let x = m[0].xyz;
    let y = m[1].xyz;
    let z = m[2].xyz;
    let c0 = cross(y, z);
    let c1 = cross(z, x);
    let c2 = cross(x, y);
    let det = dot(x, c0);
    let sign = select(1.0, -1.0, det < 0.0);
    let out = (c0 * n.x + c1 * n.y + c2 * n.z) * sign;
    let len2 = dot(out, out);
    return select(vec3<f32>(0.0), out * inverseSqrt(len2), len2 > 0.0);
}

@compute @workgroup_size(64)
fn skin_vertices(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let v = flat_index(id, groups);
    if v >= params.vertex_count {
        return;
    }
    let r = rest[v];
    var dp = vec3<f32>(0.0);
    var dn = vec3<f32>(0.0);
    if params.read_sums != 0u {
        let sum = sums[v];
        dp = sum.position.xyz;
        dn = sum.normal.xyz;
        sums[v] = MorphSum(vec4<f32>(0.0), vec4<f32>(0.0));
    }
    let j01 = unpack_joints(r.joints01);
    let j23 = unpack_joints(r.joints23);
    let w = r.weights;
    let m = palette[j01.x] * w.x + palette[j01.y] * w.y + palette[j23.x] * w.z + palette[j23.y] * w.w;
    let p = r.position + dp;
    let n = r.normal + dn;
    deformed[v] = DeformedVertex((m * vec4<f32>(p, 1.0)).xyz, length(dp), transform_normal(m, n), 0.0);
}
