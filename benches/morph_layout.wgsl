// The two sparse morph layouts compared by benches/morph_layout.rs. Both end in the same
// linear-blend skinning; only how the morph offsets are found differs.

struct BaseVertex { position: vec4<f32>, normal: vec4<f32> }
struct SkinVertex { joints: vec2<u32>, w01: vec2<f32>, w23: vec2<f32> }
struct OutVertex { position: vec3<f32>, displacement: f32, normal: vec3<f32>, pad: f32 }
struct MorphSum { position: vec4<f32>, normal: vec4<f32> }
// One dispatch of the per-shape layout: `count` entries from `first`, scaled by `weight`.
struct ShapeDispatch { first: u32, count: u32, normal_first: u32, weight: f32 }
struct Params { vertex_count: u32, read_sums: u32, pad0: u32, pad1: u32 }

@group(0) @binding(0) var<storage, read> base: array<BaseVertex>;
@group(0) @binding(1) var<storage, read> skin: array<SkinVertex>;
@group(0) @binding(2) var<storage, read> palette: array<mat4x4<f32>>;
@group(0) @binding(3) var<storage, read_write> out_vertices: array<OutVertex>;
@group(0) @binding(4) var<storage, read_write> sums: array<MorphSum>;
@group(0) @binding(5) var<uniform> params: Params;

// Per-shape lists: entry = (Δp.xyz, vertex) and, in a parallel array, (Δn.xyz, 0).
@group(1) @binding(0) var<storage, read> shape_dp: array<vec4<f32>>;
@group(1) @binding(1) var<storage, read> shape_dn: array<vec4<f32>>;
@group(1) @binding(2) var<uniform> dispatch: ShapeDispatch;

// Per-vertex CSR: vertex v's entries are row[v]..row[v+1], each (shape, Δp, Δn).
@group(2) @binding(0) var<storage, read> csr_row: array<u32>;
@group(2) @binding(1) var<storage, read> csr_shape: array<u32>;
@group(2) @binding(2) var<storage, read> csr_dp: array<vec4<f32>>;
@group(2) @binding(3) var<storage, read> csr_dn: array<vec4<f32>>;
@group(2) @binding(4) var<storage, read> weights: array<f32>;

// Whether the CSR kernel skips the deltas of zero-weight entries (else it always reads them).
override CSR_SKIP_ZERO: bool = true;

fn flat_index(id: vec3<u32>, groups: vec3<u32>) -> u32 {
    return id.x + id.y * groups.x * 64u;
}

fn skin_and_store(v: u32, dp: vec3<f32>, dn: vec3<f32>) {
    let b = base[v];
    let s = skin[v];
    let j = vec4<u32>(s.joints.x & 0xffffu, s.joints.x >> 16u, s.joints.y & 0xffffu, s.joints.y >> 16u);
    let m = palette[j.x] * s.w01.x + palette[j.y] * s.w01.y + palette[j.z] * s.w23.x + palette[j.w] * s.w23.y;
    let p = b.position.xyz + dp;
    let n = b.normal.xyz + dn;
    let l = mat3x3<f32>(m[0].xyz, m[1].xyz, m[2].xyz);
    let c0 = cross(l[1], l[2]);
    let c1 = cross(l[2], l[0]);
    let c2 = cross(l[0], l[1]);
    let sign = select(1.0, -1.0, dot(l[0], c0) < 0.0);
    let nn = (c0 * n.x + c1 * n.y + c2 * n.z) * sign;
    let len2 = dot(nn, nn);
    let unit = select(vec3<f32>(0.0), nn * inverseSqrt(len2), len2 > 0.0);
    out_vertices[v] = OutVertex((m * vec4<f32>(p, 1.0)).xyz, length(dp), unit, 0.0);
}

@compute @workgroup_size(64)
fn shape_morph(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let i = flat_index(id, groups);
    if i >= dispatch.count { return; }
    let e = dispatch.first + i;
    let d = shape_dp[e];
    let v = bitcast<u32>(d.w);
    var sum = sums[v];
    sum.position += vec4<f32>(dispatch.weight * d.xyz, 0.0);
    if dispatch.normal_first != 0xffffffffu {
        sum.normal += vec4<f32>(dispatch.weight * shape_dn[dispatch.normal_first + i].xyz, 0.0);
    }
    sums[v] = sum;
}

@compute @workgroup_size(64)
fn shape_skin(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let v = flat_index(id, groups);
    if v >= params.vertex_count { return; }
    var dp = vec3<f32>(0.0);
    var dn = vec3<f32>(0.0);
    if params.read_sums != 0u {
        let sum = sums[v];
        dp = sum.position.xyz;
        dn = sum.normal.xyz;
        sums[v] = MorphSum(vec4<f32>(0.0), vec4<f32>(0.0));
    }
    skin_and_store(v, dp, dn);
}

@compute @workgroup_size(64)
fn csr_deform(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let v = flat_index(id, groups);
    if v >= params.vertex_count { return; }
    var dp = vec3<f32>(0.0);
    var dn = vec3<f32>(0.0);
    let end = csr_row[v + 1u];
    for (var e = csr_row[v]; e < end; e++) {
        let w = weights[csr_shape[e]];
        if w != 0.0 || !CSR_SKIP_ZERO {
            dp += w * csr_dp[e].xyz;
            dn += w * csr_dn[e].xyz;
        }
    }
    skin_and_store(v, dp, dn);
}
