//! The FBX importer (binary and ASCII, 6100–7700), through ufbx, into the same [`MeshAsset`]
//! the glTF importer builds.
//!
//! ufbx is C: everything it returns is treated like file content. Counts and indices are
//! checked before they index anything, floats are checked for finiteness, and what ufbx warns
//! about becomes an import warning. ufbx is asked to make the scene glTF-like: the space
//! conversion to metres and +Y up goes into the root node, geometric transforms and Maya's
//! segment-scale compensation become helper nodes, so each node is a plain
//! translation-rotation-scale and the glTF deformer reproduces what Maya and Blender evaluate.

mod clips;
mod geometry;
mod scene;

use std::path::Path;

use super::error::{ErrorContext, ImportError, ImportErrorKind};
use super::{ImportReport, MeshAsset, SourceInfo};

/// The largest FBX file read (ufbx holds it in memory with the scene).
pub const MAX_FBX_BYTES: u64 = 1 << 30;

/// Imports an `.fbx` file (see the module docs for what is read).
pub fn import_fbx(path: &Path) -> Result<MeshAsset, ImportError> {
    let label = path.display().to_string();
    let bytes = crate::fileio::read_regular_file(path, MAX_FBX_BYTES).map_err(|e| {
        ErrorContext::new(&label).whole(ImportErrorKind::Io {
            path: path.to_owned(),
            source: std::io::Error::other(e.to_string()),
        })
    })?;
    import_fbx_slice(&bytes, &label)
}

/// Imports FBX from memory; `label` names the source in errors and gives the asset its name.
pub fn import_fbx_slice(bytes: &[u8], label: &str) -> Result<MeshAsset, ImportError> {
    let ctx = ErrorContext::new(label);
    let opts = ufbx::LoadOpts {
        target_axes: ufbx::CoordinateAxes::right_handed_y_up(),
        target_unit_meters: 1.0,
        space_conversion: ufbx::SpaceConversion::TransformRoot,
        geometry_transform_handling: ufbx::GeometryTransformHandling::HelperNodes,
        inherit_mode_handling: ufbx::InheritModeHandling::HelperNodes,
        generate_missing_normals: true,
        clean_skin_weights: true,
        load_external_files: false,
        ignore_embedded: true,
        // Hostile files nest nodes without end; a real rig is far shallower.
        node_depth_limit: 1024,
        // What ufbx may allocate, so that a small file cannot claim unbounded memory.
        temp_allocator: allocator_limit(),
        result_allocator: allocator_limit(),
        ..ufbx::LoadOpts::default()
    };
    let scene = ufbx::load_memory(bytes, opts).map_err(|e| {
        let info = e.info();
        let detail = if info.is_empty() {
            e.description.to_string()
        } else {
            format!("{} ({info})", e.description)
        };
        ctx.whole(ImportErrorKind::Fbx(detail))
    })?;
    let mut report = ImportReport::default();
    for warning in scene.metadata.warnings.iter() {
        let count = if warning.count > 1 {
            format!(" ({} times)", warning.count)
        } else {
            String::new()
        };
        report
            .warnings
            .push(format!("ufbx: {}{count}", warning.description));
    }
    let nodes = scene::nodes(&scene, ctx)?;
    let index = scene::NodeIndex::new(&scene);
    let mut source = source_info(&scene);
    let built = geometry::meshes(&scene, &index, ctx, &mut report, &mut source)?;
    let animations = clips::animations(&scene, &index, &built, ctx, &mut report)?;
    let name = Path::new(label).file_stem().map_or_else(
        || label.to_owned(),
        |stem| stem.to_string_lossy().into_owned(),
    );
    Ok(MeshAsset {
        name,
        nodes,
        meshes: built.meshes,
        skins: built.skins,
        instances: built.instances,
        animations,
        report,
        source,
    })
}

/// The most memory ufbx may use for the scene, and for its scratch space, per import.
const MAX_UFBX_MEMORY: usize = 4 << 30;

fn allocator_limit() -> ufbx::AllocatorOpts {
    ufbx::AllocatorOpts {
        memory_limit: MAX_UFBX_MEMORY,
        ..ufbx::AllocatorOpts::default()
    }
}

/// Units and axes as the file states them, and the way back to the file's space.
fn source_info(scene: &ufbx::Scene) -> SourceInfo {
    let settings = &scene.settings;
    let unit = settings.original_unit_meters;
    let up = match settings.original_axis_up {
        ufbx::CoordinateAxis::PositiveX => Some("+X"),
        ufbx::CoordinateAxis::NegativeX => Some("-X"),
        ufbx::CoordinateAxis::PositiveY => Some("+Y"),
        ufbx::CoordinateAxis::NegativeY => Some("-Y"),
        ufbx::CoordinateAxis::PositiveZ => Some("+Z"),
        ufbx::CoordinateAxis::NegativeZ => Some("-Z"),
        ufbx::CoordinateAxis::Unknown => None,
    };
    let world_from_file = scene::mat4(&scene.root_node.node_to_world);
    let file_from_world = Some(world_from_file)
        .filter(|m| m.is_finite() && m.determinant().abs() > 1e-30)
        .map(|m| m.inverse());
    SourceInfo {
        unit_meters: (unit.is_finite() && unit > 0.0).then_some(unit),
        up_axis: up.map(str::to_owned),
        file_from_world,
        ..SourceInfo::default()
    }
}
