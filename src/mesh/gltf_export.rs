//! A deterministic binary glTF 2.0 (`.glb`) writer for [`MeshAsset`].
//!
//! [`write_glb`] writes what the importer reads: the node hierarchy with TRS rest transforms,
//! meshes (triangle lists with POSITION, NORMAL, `JOINTS_0` as u16 and `WEIGHTS_0` as f32,
//! u16 or u32 indices), morph targets with POSITION and NORMAL deltas and their names in
//! `extras.targetNames`, default morph weights, one material per distinct
//! `baseColorFactor`, skins with inverse bind matrices, mesh instances (a node's mesh, skin and
//! weights) and animation clips. Importing the result gives back the same asset (up to the
//! importer's normalisation of rotations, and generated normals then count as read).
//!
//! The output is byte-for-byte the same for the same asset: the JSON is serialised from
//! typed structs (fixed key order, no maps with unstable order), floats are written the same
//! way every time, and the layout of the binary chunk follows the order of the asset. Every
//! buffer view starts on a 4-byte boundary, the JSON chunk is padded with spaces and the BIN
//! chunk with zeros to 4 bytes, as the GLB container requires; POSITION accessors (of the
//! meshes and of their morph targets) and animation inputs carry `min` and `max`.
//!
//! Anything the file cannot say faithfully is an [`ExportError`], never a panic: attribute
//! lists of the wrong length, indices or joints out of range, references to missing nodes,
//! meshes or skins, an inconsistent or cyclic hierarchy, non-finite numbers.

mod animations;
mod buffer;
mod container;
mod meshes;
mod scene;

use gltf::json;
use thiserror::Error;

use super::MeshAsset;
use buffer::BinWriter;

/// Why an asset could not be written.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum ExportError {
    /// An attribute or list has the wrong number of entries.
    #[error("{what}: {found} entries, expected {expected}")]
    Length {
        /// Where, e.g. `mesh 0 "arm" primitive 0 NORMAL`.
        what: String,
        /// How many the rest of the asset implies.
        expected: usize,
        /// How many there are.
        found: usize,
    },
    /// A reference, an index or the hierarchy is not valid glTF.
    #[error("{what}: {detail}")]
    Invalid {
        /// Where.
        what: String,
        /// What is wrong.
        detail: String,
    },
    /// A number that glTF (and JSON) cannot carry.
    #[error("{what} is not finite")]
    NonFinite {
        /// Where.
        what: String,
    },
    /// The file would exceed the GLB container's 4 GiB (or glTF's u32 index) limit.
    #[error("the file would be too large for GLB ({what})")]
    TooLarge {
        /// What overflowed.
        what: String,
    },
    /// Serialising the JSON failed (not expected for a valid asset).
    #[error("JSON serialisation failed: {0}")]
    Json(String),
}

/// Writes `asset` as a binary glTF file (see the module documentation for what is written).
pub fn write_glb(asset: &MeshAsset) -> Result<Vec<u8>, ExportError> {
    write_glb_with(asset, false)
}

/// Like [`write_glb`], with the morph targets' deltas stored as glTF sparse accessors when
/// `sparse_targets` (only the vertices a target moves take space: what the project's sidecar of
/// sculpted shapes uses). The importer reads either back to the same values.
pub fn write_glb_with(asset: &MeshAsset, sparse_targets: bool) -> Result<Vec<u8>, ExportError> {
    let mut bin = BinWriter::default();
    let (materials, meshes) = meshes::meshes(asset, &mut bin, sparse_targets)?;
    let skins = scene::skins(asset, &mut bin)?;
    let nodes = scene::nodes(asset)?;
    let roots = scene::roots(asset);
    let animations = animations::animations(asset, &mut bin)?;
    let (views, accessors, data) = bin.finish();
    let buffers = if data.is_empty() {
        Vec::new()
    } else {
        vec![json::Buffer {
            byte_length: json::validation::USize64(data.len() as u64),
            name: None,
            uri: None,
            extensions: None,
            extras: None,
        }]
    };
    let root = json::Root {
        accessors,
        animations,
        asset: json::Asset {
            copyright: None,
            extensions: None,
            extras: None,
            generator: Some("posespace".into()),
            min_version: None,
            version: "2.0".into(),
        },
        buffers,
        buffer_views: views,
        scene: (!roots.is_empty()).then(|| json::Index::new(0)),
        materials,
        meshes,
        nodes,
        // glTF scenes list at least one node; an asset without nodes has no scene.
        scenes: scenes(roots),
        skins,
        ..json::Root::default()
    };
    let text = json::serialize::to_vec(&root).map_err(|e| ExportError::Json(e.to_string()))?;
    container::glb(&text, &data)
}

/// The one scene, holding `roots`, unless there are none.
fn scenes(roots: Vec<json::Index<json::Node>>) -> Vec<json::Scene> {
    if roots.is_empty() {
        return Vec::new();
    }
    vec![json::Scene {
        extensions: None,
        extras: None,
        name: None,
        nodes: roots,
    }]
}

/// `len` as a glTF index.
fn index<T>(len: usize, what: &str) -> Result<json::Index<T>, ExportError> {
    u32::try_from(len)
        .map(json::Index::new)
        .map_err(|_| ExportError::TooLarge { what: what.into() })
}

/// An error unless every float of `values` is finite.
fn finite(
    values: impl IntoIterator<Item = f32>,
    what: impl FnOnce() -> String,
) -> Result<(), ExportError> {
    if values.into_iter().all(f32::is_finite) {
        Ok(())
    } else {
        Err(ExportError::NonFinite { what: what() })
    }
}
