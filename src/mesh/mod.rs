//! The CPU mesh model and its glTF 2.0 and FBX importers.
//!
//! [`import_gltf`] reads a `.gltf` (with `data:` URIs or external buffers beside it) or a
//! `.glb` into a [`MeshAsset`]: meshes as triangle lists with morph targets and skin
//! attributes, the node hierarchy with rest transforms, skins and animation clips. Everything
//! is plain `Vec`s of glam types, ready for the renderer and for pose-space baking.
//!
//! The importer treats every file as hostile: the `gltf` crate only parses and validates the
//! JSON, and all binary data goes through a bounds-checked reader. Bad input yields an
//! [`ImportError`] naming the file and the place in it, never a panic.
//!
//! A [`ScenePose`] (shape weights and node transforms) says how an asset is posed, and
//! [`deform()`] is the CPU reference of the deformation the GPU renderer performs.

mod accessor;
mod animation;
mod base64;
mod bounds;
mod buffers;
mod control_points;
pub mod deform;
mod error;
mod fbx_import;
mod glb;
mod gltf_export;
mod gltf_import;
mod import_animation;
mod import_mesh;
mod import_scene;
mod mesh_file;
mod normals;
pub mod obj;
mod pose;
mod posed;
mod shapes;
mod skeleton;
mod source;
mod topology;
mod transform;

use glam::{Mat4, Vec3};

pub use animation::{AnimatedProperty, Animation, AnimationChannel, ChannelValues, Interpolation};
pub use bounds::Aabb;
pub use control_points::{PosedControlPoints, control_points_of, posed_control_points};
pub use deform::{DeformedPart, DeformedScene, deform};
pub use error::{ImportError, ImportErrorKind};
pub use fbx_import::{MAX_FBX_BYTES, import_fbx, import_fbx_slice};
pub use gltf_export::{ExportError, write_glb, write_glb_with};
pub use gltf_import::{import_gltf, import_gltf_slice};
pub use mesh_file::{MESH_EXTENSIONS, import_mesh_file, is_fbx_file, is_mesh_file};
pub use normals::area_weighted_normals;
pub use pose::ScenePose;
pub use posed::{
    control_point_positions, file_point_count, mesh_vertex_ranges, posed_asset, posed_file_meshes,
    posed_meshes,
};
pub use shapes::ShapeInfo;
pub use skeleton::{Node, Skin, world_from_local};
pub use source::{ControlPointMap, ShapeChannel, SourceInfo, key_weights};
pub use transform::Transform;

/// Everything imported from one glTF or FBX file.
#[derive(Clone, Debug, Default)]
pub struct MeshAsset {
    /// The file's stem ("Fox" for `Fox.glb`), for display.
    pub name: String,
    /// All nodes of the file, in file order; indices elsewhere refer to this list.
    pub nodes: Vec<Node>,
    /// All meshes of the file, in file order.
    pub meshes: Vec<Mesh>,
    /// All skins of the file, in file order.
    pub skins: Vec<Skin>,
    /// Which node shows which mesh with which skin.
    pub instances: Vec<MeshInstance>,
    /// All animation clips of the file, in file order.
    pub animations: Vec<Animation>,
    /// What the importer had to fix or skip.
    pub report: ImportReport,
    /// What the source file holds beyond glTF's model (FBX units, control points, in-betweens).
    pub source: SourceInfo,
}

/// A mesh: primitives that share one set of morph targets (shapes).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// The mesh's name in the file, or `mesh{i}` when it has none.
    pub name: String,
    /// The drawable parts, each with its own vertices and material colour.
    pub primitives: Vec<Primitive>,
    /// One name per morph target: from `extras.targetNames`, else the target's POSITION
    /// accessor name, else `target{i}`. Not necessarily unique; [`MeshAsset::shapes`] is.
    pub target_names: Vec<String>,
    /// The mesh's default morph weights, one per target (zeros when the file gives none).
    pub default_weights: Vec<f32>,
}

/// One triangle list with its vertex attributes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Primitive {
    /// Vertex positions in the mesh's space.
    pub positions: Vec<Vec3>,
    /// Unit vertex normals, one per vertex (generated when the file has none).
    pub normals: Vec<Vec3>,
    /// Whether [`Primitive::normals`] were computed by the importer (area-weighted) rather
    /// than read from the file.
    pub normals_generated: bool,
    /// Triangle list: three vertex indices per triangle, each `< positions.len()`.
    /// Strips and fans are converted; non-indexed primitives get `0..n`.
    pub indices: Vec<u32>,
    /// Morph targets, indexed like [`Mesh::target_names`].
    pub targets: Vec<MorphTarget>,
    /// Skinning influences, when the primitive has `JOINTS_0` and `WEIGHTS_0`.
    pub skin: Option<SkinAttributes>,
    /// The material's `baseColorFactor` (linear RGBA), or opaque white without a material.
    pub base_color: [f32; 4],
}

impl Primitive {
    /// The number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// The number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }
}

/// One morph target of a primitive: per-vertex offsets added at weight 1.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MorphTarget {
    /// Position offset per vertex (zeros when the target has no POSITION).
    pub position_deltas: Vec<Vec3>,
    /// Normal offset per vertex, when the file gives them.
    pub normal_deltas: Option<Vec<Vec3>>,
}

impl MorphTarget {
    /// The sum over vertices and components of |position delta|: a cheap fingerprint of a
    /// shape, used to check imports against independent parsers.
    pub fn position_l1(&self) -> f64 {
        l1(&self.position_deltas)
    }

    /// How many vertices the target moves (position delta not exactly zero).
    pub fn nonzero_vertices(&self) -> usize {
        nonzero(&self.position_deltas)
    }

    /// Like [`MorphTarget::position_l1`] for the normal deltas; `None` without them.
    pub fn normal_l1(&self) -> Option<f64> {
        self.normal_deltas.as_deref().map(l1)
    }

    /// Like [`MorphTarget::nonzero_vertices`] for the normal deltas; `None` without them.
    pub fn normal_nonzero_vertices(&self) -> Option<usize> {
        self.normal_deltas.as_deref().map(nonzero)
    }
}

fn l1(deltas: &[Vec3]) -> f64 {
    deltas
        .iter()
        .map(|d| f64::from(d.x.abs()) + f64::from(d.y.abs()) + f64::from(d.z.abs()))
        .sum()
}

fn nonzero(deltas: &[Vec3]) -> usize {
    deltas.iter().filter(|d| **d != Vec3::ZERO).count()
}

/// Per-vertex skinning influences (glTF `JOINTS_0` / `WEIGHTS_0`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SkinAttributes {
    /// Four joint slots per vertex, indexing [`Skin::joints`] of the instance's skin. The
    /// importer guarantees every slot with a nonzero weight is in range for each skin the
    /// mesh is drawn with (else the import fails); out-of-range slots with weight 0 are set
    /// to 0 and counted in [`ImportReport::clamped_joint_indices`].
    pub joints: Vec<[u16; 4]>,
    /// Four weights per vertex, each `>= 0`, summing to 1 (the importer normalizes).
    pub weights: Vec<[f32; 4]>,
}

/// A node that shows a mesh, optionally skinned.
///
/// For a skinned instance glTF ignores the node's own transform: vertices skinned with
/// [`Skin::joint_matrices`] already land in world space. An unskinned instance is placed by
/// its node's world matrix.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MeshInstance {
    /// Index into [`MeshAsset::nodes`].
    pub node: usize,
    /// Index into [`MeshAsset::meshes`].
    pub mesh: usize,
    /// Index into [`MeshAsset::skins`], when the node is skinned.
    pub skin: Option<usize>,
    /// The node's own morph weights, which override [`Mesh::default_weights`] when present
    /// (one per target; the importer pads or cuts a mismatched list and warns).
    pub weights: Option<Vec<f32>>,
}

/// What the importer fixed, generated or skipped, so a user can trust (or doubt) the result.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ImportReport {
    /// Human-readable notes, one per issue (grouped per primitive, not per vertex).
    pub warnings: Vec<String>,
    /// Vertices whose skin weights did not sum to 1 (within 1e-3) and were normalized.
    pub normalized_skin_weights: usize,
    /// Joint slots with weight 0 whose out-of-range joint index was set to 0.
    pub clamped_joint_indices: usize,
    /// Primitives without normals in the file that got area-weighted normals.
    pub generated_normals: usize,
    /// Triangle strips and fans converted to triangle lists.
    pub converted_primitives: usize,
    /// Point and line primitives left out.
    pub skipped_primitives: usize,
}

impl MeshAsset {
    /// The rest (bind-time) local transform of every node, the starting point for posing.
    pub fn rest_locals(&self) -> Vec<Transform> {
        self.nodes.iter().map(|node| node.rest).collect()
    }

    /// World matrices (`world_from_node`) for every node, given each node's local transform.
    /// Nodes beyond `locals.len()` use their rest transform. Safe on any hierarchy, even a
    /// cyclic one built by hand (a cycle is cut where it closes).
    pub fn world_from_local(&self, locals: &[Transform]) -> Vec<Mat4> {
        world_from_local(&self.nodes, locals)
    }

    /// Every morph target of every mesh as a named shape, `"{mesh}/{target}"`, unique across
    /// the asset (clashes get `#2`, `#3`, ...). A target shared by a mesh's primitives is
    /// one shape.
    /// In-between targets of a blend-shape channel are not shapes: their channel's shape drives
    /// them.
    pub fn shapes(&self) -> Vec<ShapeInfo> {
        let mut shapes = shapes::shapes(&self.meshes);
        if !self.source.channels.is_empty() {
            shapes.retain(|s| !self.source.is_inbetween(s.mesh, s.target));
        }
        shapes
    }

    /// Vertices of all primitives of all meshes (a mesh shown twice counts once).
    pub fn vertex_count(&self) -> usize {
        self.meshes
            .iter()
            .flat_map(|m| &m.primitives)
            .map(|p| p.positions.len())
            .sum()
    }

    /// How large shape `name` is: the root mean square of its position deltas over every vertex of
    /// its mesh (mesh units); `None` for a shape the asset does not have.
    pub fn shape_size(&self, name: &str) -> Option<f64> {
        let shape = self.find_shape(name)?;
        let mesh = self.meshes.get(shape.mesh)?;
        let (mut sum, mut count) = (0.0f64, 0usize);
        for primitive in &mesh.primitives {
            count += primitive.positions.len();
            if let Some(target) = primitive.targets.get(shape.target) {
                sum += target
                    .position_deltas
                    .iter()
                    .map(|d| f64::from(d.length_squared()))
                    .sum::<f64>();
            }
        }
        Some((sum / count.max(1) as f64).sqrt())
    }

    /// The shape called `name` (as [`MeshAsset::shapes`] names it).
    pub fn find_shape(&self, name: &str) -> Option<ShapeInfo> {
        self.shapes().into_iter().find(|shape| shape.name == name)
    }
}
