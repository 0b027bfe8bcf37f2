//! The one place that picks an importer by file name: `.fbx` goes to ufbx, `.glb`/`.gltf`
//! to the glTF importer. Every command and the editor open meshes through it.

use std::path::Path;

use super::{ImportError, MeshAsset, import_fbx, import_gltf};

/// The file extensions of mesh files, lower case.
pub const MESH_EXTENSIONS: &[&str] = &["glb", "gltf", "fbx"];

/// Whether `path` names a mesh file (by its extension, any case).
pub fn is_mesh_file(path: &Path) -> bool {
    path.extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .is_some_and(|e| MESH_EXTENSIONS.contains(&e.as_str()))
}

/// Whether `path` names an FBX file (by its extension, any case).
pub fn is_fbx_file(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("fbx"))
}

/// Imports a mesh file: FBX by ufbx, anything else as glTF.
pub fn import_mesh_file(path: &Path) -> Result<MeshAsset, ImportError> {
    if is_fbx_file(path) {
        import_fbx(path)
    } else {
        import_gltf(path)
    }
}
