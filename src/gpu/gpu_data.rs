//! The data the shaders read, as `#[repr(C)]` [`Pod`] structs. Each is marked with the
//! WGSL struct it must stay byte-for-byte in sync with; sizes are checked at compile time.
//!
//! # Sparse morph layout: per-shape lists of touched vertices
//!
//! Each shape stores only the vertices it moves: `(Δp, vertex)` entries, shape after shape
//! ([`MorphDelta`]), plus a parallel list of normal deltas for shapes that have them
//! ([`NormalDelta`]). Per frame the CPU picks the *active* shapes (weight ≠ 0) and records
//! one compute dispatch per active shape ([`MorphDispatch`]), each adding `w Δ` into a
//! per-vertex sum buffer ([`MorphSum`]): a shape lists each vertex once, so a dispatch has
//! no write conflicts, and WebGPU orders dispatches within a pass, so shapes do not race each
//! other. A last pass over all vertices reads the sums (zeroing them for the next frame),
//! adds them to the rest vertex ([`RestVertex`]) and skins with the joint palette into
//! [`DeformedVertex`]. Inactive shapes cost nothing, so a frame costs
//! `O(vertices + Σ_active nonzero deltas)`, independent of how many shapes the rig has.
//!
//! The alternative, a per-vertex CSR of `(shape, Δp, Δn)` entries read in one fused pass,
//! must read every entry's shape id whatever the weights. Measured with
//! `benches/morph_layout.rs` on lavapipe (llvmpipe, LLVM 15.0.6, 2 CPU cores), 100k vertices
//! skinned to 32 joints, 64 shapes each moving 10% of the vertices (640k nonzero deltas),
//! fastest of 48 interleaved frames (morph + skin, submit and wait):
//!
//! | active shapes        | 0       | 4       | 16      | 64       |
//! |----------------------|---------|---------|---------|----------|
//! | per-shape lists      | 3.32 ms | 4.33 ms | 6.64 ms | 15.68 ms |
//! | CSR, skip zero `w`   | 6.35 ms | 7.59 ms | 9.52 ms | 9.51 ms  |
//! | CSR, read everything | 8.81 ms | 8.68 ms | 8.81 ms | 8.75 ms  |
//!
//! (The same with shapes confined to regions of a quarter of the mesh: 3.45 / 4.55 / 7.20 /
//! 15.86 ms per-shape.) Per-shape lists cost about 0.19 ms per active 10k-entry shape over a
//! 3.3 ms floor, so 4 of 64 active costs 28% of 64 of 64; CSR's 4-of-64 frame costs 80% of
//! its 64-of-64 frame, and even at 0 active it pays for every entry. CSR wins only past
//! ~30 simultaneously active shapes, while simplicial interpolation activates at most d+1
//! example poses per region, so a rigger's frame has a handful. Per-shape lists it is.
//!
//! Per frame the CPU uploads two small things: the joint palette (`mat4` per slot: every
//! skin's joint matrices and every rigid instance's node matrix) and the weight list, which
//! is the [`MorphDispatch`] slots of the active shapes (one 16-byte entry per active shape at
//! the device's uniform offset alignment), so an inactive shape is not even uploaded.
//!
//! Rigid parts are skinned too: their vertices name their node's palette slot with weight
//! 1, so one kernel handles every part. Palette slot 0 is always the identity (where joint
//! slots that point outside their skin land, as in the CPU reference).

use bytemuck::{Pod, Zeroable};

/// A vertex at rest, with its skinning influences. Keep in sync with `RestVertex` in
/// `shaders/morph.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct RestVertex {
    /// Position in mesh space.
    pub position: [f32; 3],
    /// Palette slots of joints 0 and 1, 16 bits each (low half first).
    pub joints01: u32,
    /// Normal in mesh space.
    pub normal: [f32; 3],
    /// Palette slots of joints 2 and 3.
    pub joints23: u32,
    /// The four skin weights.
    pub weights: [f32; 4],
}

/// A deformed vertex in world space, written by the compute pass and read as a vertex
/// buffer by the render pass. Keep in sync with `DeformedVertex` in `shaders/morph.wgsl`
/// and the vertex layout in `passes.rs`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct DeformedVertex {
    /// World-space position.
    pub position: [f32; 3],
    /// `|Σ w Δp|` in mesh space, for the heat map.
    pub displacement: f32,
    /// World-space unit normal (zero where degenerate).
    pub normal: [f32; 3],
    /// Unused.
    pub pad: f32,
}

/// The running morph sum of one vertex. Keep in sync with `MorphSum` in
/// `shaders/morph.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct MorphSum {
    /// `Σ w Δp` so far (w unused).
    pub position: [f32; 4],
    /// `Σ w Δn` so far (w unused).
    pub normal: [f32; 4],
}

/// One nonzero position delta of a shape. Keep in sync with `MorphDelta` in
/// `shaders/morph.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct MorphDelta {
    /// The offset at weight 1, in mesh space.
    pub delta: [f32; 3],
    /// The vertex it moves (index into the scene's vertex list).
    pub vertex: u32,
}

/// The normal delta of the [`MorphDelta`] at the same position in its shape. Keep in sync
/// with `NormalDelta` in `shaders/morph.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct NormalDelta {
    /// The normal offset at weight 1.
    pub delta: [f32; 3],
    /// Unused.
    pub pad: f32,
}

/// Marks a [`MorphDispatch`] whose shape has no normal deltas.
pub const NO_NORMALS: u32 = u32::MAX;

/// One morph dispatch: `count` entries from `first`, scaled by `weight`. Stored at a
/// dynamic-offset stride in a uniform buffer. Keep in sync with `MorphDispatch` in
/// `shaders/morph.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct MorphDispatch {
    /// First [`MorphDelta`] of the shape.
    pub first: u32,
    /// Number of entries.
    pub count: u32,
    /// First [`NormalDelta`] of the shape, or [`NO_NORMALS`].
    pub normal_first: u32,
    /// The shape's weight this frame.
    pub weight: f32,
}

/// Parameters of the skinning pass. Keep in sync with `SkinParams` in
/// `shaders/morph.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct SkinParams {
    /// Number of vertices.
    pub vertex_count: u32,
    /// 1 when any morph dispatch ran this frame (the sums must be read and cleared).
    pub read_sums: u32,
    /// Unused.
    pub pad: [u32; 2],
}

/// Per-frame constants of the render pass. Keep in sync with `Frame` in
/// `shaders/frame.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct FrameUniform {
    /// Clip space from world space (reversed Z).
    pub clip_from_world: [[f32; 4]; 4],
    /// Camera position in world space (w = 1).
    pub eye: [f32; 4],
    /// Unit direction towards the key light, world space (w unused).
    pub light: [f32; 4],
    /// Viewport width, height and their reciprocals, in pixels.
    pub viewport: [f32; 4],
    /// The displacement shown as full red by the heat map (world units, > 0).
    pub heat_scale: f32,
    /// Bit 0: heat map on.
    pub flags: u32,
    /// Size of a joint marker in pixels.
    pub joint_size: f32,
    /// Unused.
    pub pad: f32,
}

/// Bit of [`FrameUniform::flags`]: colour by displacement instead of base colour.
pub const FLAG_HEATMAP: u32 = 1;

/// One end of a skeleton line, or one joint marker (as an instance). Keep in sync with
/// the vertex inputs of `shaders/skeleton.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct OverlayVertex {
    /// World-space position.
    pub position: [f32; 3],
    /// Colour, packed by [`pack_color`].
    pub color: u32,
}

const _: () = {
    assert!(size_of::<RestVertex>() == 48);
    assert!(size_of::<DeformedVertex>() == 32);
    assert!(size_of::<MorphSum>() == 32);
    assert!(size_of::<MorphDelta>() == 16);
    assert!(size_of::<NormalDelta>() == 16);
    assert!(size_of::<MorphDispatch>() == 16);
    assert!(size_of::<SkinParams>() == 16);
    assert!(size_of::<FrameUniform>() == 128);
    assert!(size_of::<OverlayVertex>() == 16);
};

/// Packs two palette slots into one `u32` (low half first), as the shader unpacks them.
pub fn pack_joints(a: u16, b: u16) -> u32 {
    u32::from(a) | (u32::from(b) << 16)
}

/// Packs a linear RGBA colour (clamped to 0..=1) as unorm8x4, red in the low byte, with
/// RGB sRGB-encoded so 8 bits are spent evenly to the eye; the shaders decode it.
pub fn pack_color(rgba: [f32; 4]) -> u32 {
    let byte = |c: f32| (c.clamp(0.0, 1.0) * 255.0).round() as u32;
    let [r, g, b, a] = rgba;
    byte(srgb_from_linear(r))
        | (byte(srgb_from_linear(g)) << 8)
        | (byte(srgb_from_linear(b)) << 16)
        | (byte(a) << 24)
}

/// The sRGB transfer function (linear 0..=1 to encoded 0..=1), as `shaders/frame.wgsl`
/// applies it to every fragment.
pub fn srgb_from_linear(c: f32) -> f32 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.003_130_8 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}
