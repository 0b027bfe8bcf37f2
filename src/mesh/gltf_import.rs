//! Entry points of the glTF importer: container, JSON, validation, then the pieces.

use std::path::Path;

use gltf::json;
use gltf::json::validation::Checked;

use super::accessor::AccessorReader;
use super::buffers::{self, BufferSources};
use super::error::{ErrorContext, ImportError, ImportErrorKind};
use super::{ImportReport, MeshAsset, glb, import_animation, import_mesh, import_scene};

/// Required extensions we can honour: ones that only concern materials, textures or lights
/// (which the importer ignores) and `KHR_mesh_quantization` (integer attributes, which the
/// accessor reader decodes). Any other required extension is refused.
const HARMLESS_REQUIRED_EXTENSIONS: &[&str] = &[
    "KHR_mesh_quantization",
    "KHR_texture_transform",
    "KHR_texture_basisu",
    "EXT_texture_webp",
    "EXT_texture_avif",
    "KHR_lights_punctual",
    "KHR_materials_variants",
];

/// Imports a `.gltf` or `.glb` file. External buffers are read from the file's folder (and
/// nowhere else).
///
/// What comes back is safe to index without checks: triangle indices are below the vertex
/// count, every attribute and morph target has one entry per vertex, floats are finite,
/// skin weights sum to 1, weighted joint slots are in range, and the node hierarchy is a
/// forest. What had to be fixed to get there is in [`MeshAsset::report`].
///
/// Not supported (refused with an error): Draco and meshopt compression and other required
/// extensions that change geometry, non-base64 `data:` URIs, URIs with a scheme or outside
/// the model's folder. Ignored: materials beyond `baseColorFactor`, textures, cameras,
/// TANGENT and its morph deltas, `TEXCOORD_n`, `COLOR_n`, `JOINTS_1`/`WEIGHTS_1`.
pub fn import_gltf(path: &Path) -> Result<MeshAsset, ImportError> {
    let label = path.display().to_string();
    // A regular file only (a FIFO would block, `/dev/zero` never ends), with a stated size cap.
    let bytes =
        crate::fileio::read_regular_file(path, crate::fileio::limits::MESH_BYTES).map_err(|e| {
            ErrorContext::new(&label).whole(ImportErrorKind::Io {
                path: path.to_owned(),
                source: e.into(),
            })
        })?;
    let base_dir = match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => Path::new("."),
    };
    import_gltf_slice(&bytes, Some(base_dir), &label)
}

/// Imports glTF from memory (`.gltf` JSON or `.glb` bytes). `label` names the source in
/// errors and gives the asset its name; `base_dir` is the folder external buffers are read
/// from, or `None` to refuse them (only `data:` URIs and the GLB BIN chunk then work).
pub fn import_gltf_slice(
    bytes: &[u8],
    base_dir: Option<&Path>,
    label: &str,
) -> Result<MeshAsset, ImportError> {
    let ctx = ErrorContext::new(label);
    let (json_bytes, bin) = if glb::is_glb(bytes) {
        let chunks = glb::split(bytes).map_err(|e| ctx.whole(ImportErrorKind::Container(e)))?;
        (chunks.json, chunks.bin)
    } else {
        (bytes, None)
    };
    let mut report = ImportReport::default();
    let root = parse_and_validate(json_bytes, ctx, &mut report)?;

    let needed = needed_buffers(&root);
    let sources = BufferSources { bin, base_dir };
    let buffers = buffers::load(&root, &needed, sources, ctx)?;
    let input_bytes = bytes.len() as u64 + buffers.iter().map(|b| b.len() as u64).sum::<u64>();
    let reader = AccessorReader::new(&root, &buffers, input_bytes, ctx);

    let nodes = import_scene::nodes(&root, ctx, &mut report)?;
    let mut meshes = import_mesh::meshes(&root, &reader, ctx, &mut report)?;
    let skins = import_scene::skins(&root, &reader, ctx)?;
    let instances = import_scene::instances(&root, &mut meshes, &skins, ctx, &mut report)?;
    let animations = import_animation::animations(&root, &reader, &meshes, ctx, &mut report)?;

    let name = Path::new(label).file_stem().map_or_else(
        || label.to_owned(),
        |stem| stem.to_string_lossy().into_owned(),
    );
    Ok(MeshAsset {
        name,
        nodes,
        meshes,
        skins,
        instances,
        animations,
        report,
        source: super::SourceInfo::default(),
    })
}

/// Longest name (of a mesh, node, skin, accessor, animation or morph target) a model may hold, in
/// bytes; a longer one is an error naming the field, so that a hostile file cannot make every report
/// and message repeat megabytes.
pub const MAX_NAME_BYTES: usize = 1024;

/// Refuses any name longer than [`MAX_NAME_BYTES`], naming the field.
fn check_name_lengths(root: &json::Root, ctx: ErrorContext<'_>) -> Result<(), ImportError> {
    let too_long = |place: String, name: &str| {
        ctx.at(
            place,
            ImportErrorKind::Invalid(format!(
                "a name of {} bytes; names have at most {MAX_NAME_BYTES}",
                name.len()
            )),
        )
    };
    let named = |list: &mut dyn Iterator<Item = Option<&String>>, what: &str| {
        for (i, name) in list.enumerate() {
            if let Some(name) = name
                && name.len() > MAX_NAME_BYTES
            {
                return Err(too_long(format!("{what}[{i}].name"), name));
            }
        }
        Ok(())
    };
    named(&mut root.meshes.iter().map(|m| m.name.as_ref()), "meshes")?;
    named(&mut root.nodes.iter().map(|m| m.name.as_ref()), "nodes")?;
    named(&mut root.skins.iter().map(|m| m.name.as_ref()), "skins")?;
    named(
        &mut root.accessors.iter().map(|m| m.name.as_ref()),
        "accessors",
    )?;
    named(
        &mut root.animations.iter().map(|m| m.name.as_ref()),
        "animations",
    )?;
    for (m, mesh) in root.meshes.iter().enumerate() {
        let names = mesh
            .extras
            .as_ref()
            .and_then(|extras| serde_json::from_str::<serde_json::Value>(extras.get()).ok())
            .and_then(|extras| extras.get("targetNames").cloned());
        if let Some(serde_json::Value::Array(names)) = names {
            for (t, name) in names.iter().enumerate() {
                if let Some(name) = name.as_str()
                    && name.len() > MAX_NAME_BYTES
                {
                    return Err(too_long(
                        format!("meshes[{m}].extras.targetNames[{t}]"),
                        name,
                    ));
                }
            }
        }
    }
    Ok(())
}

/// Parses the JSON and runs the `gltf` crate's validation (index ranges, required fields),
/// after guarding the one place where that validation itself would panic.
fn parse_and_validate(
    json_bytes: &[u8],
    ctx: ErrorContext<'_>,
    report: &mut ImportReport,
) -> Result<json::Root, ImportError> {
    let mut root: json::Root = json::deserialize::from_slice(json_bytes)
        .map_err(|e| ctx.whole(ImportErrorKind::Json(e.to_string())))?;

    for extension in std::mem::take(&mut root.extensions_required) {
        let harmless = HARMLESS_REQUIRED_EXTENSIONS.contains(&extension.as_str())
            || extension.starts_with("KHR_materials_");
        if !harmless {
            return Err(ctx.at(
                "extensionsRequired",
                ImportErrorKind::Unsupported(format!("required extension {extension}")),
            ));
        }
        report.warnings.push(format!(
            "required extension {extension} only affects what this importer ignores (or is decoded as plain data)"
        ));
    }

    check_name_lengths(&root, ctx)?;

    // gltf-json's primitive validation indexes `accessors[POSITION]` without a bounds check.
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            let position = primitive
                .attributes
                .get(&Checked::Valid(json::mesh::Semantic::Positions));
            if let Some(index) = position
                && index.value() >= root.accessors.len()
            {
                return Err(ctx.at(
                    format_args!("meshes[{m}].primitives[{p}].attributes.POSITION"),
                    ImportErrorKind::Validation(format!(
                        "accessor {} does not exist ({} accessors)",
                        index.value(),
                        root.accessors.len()
                    )),
                ));
            }
        }
    }

    match gltf::Document::from_json(root) {
        Ok(document) => Ok(document.into_json()),
        Err(gltf::Error::Validation(errors)) => {
            let place = errors
                .first()
                .map(|(path, _)| path.to_string())
                .unwrap_or_default();
            // The first error's path is the place; further ones (up to 5) keep theirs.
            let listed: Vec<String> = errors
                .iter()
                .take(5)
                .enumerate()
                .map(|(i, (path, error))| {
                    if i == 0 {
                        error.to_string()
                    } else {
                        format!("{path}: {error}")
                    }
                })
                .collect();
            let more = errors.len().saturating_sub(listed.len());
            let tail = if more > 0 {
                format!(" (and {more} more)")
            } else {
                String::new()
            };
            Err(ctx.at(
                place,
                ImportErrorKind::Validation(format!("{}{tail}", listed.join("; "))),
            ))
        }
        Err(other) => Err(ctx.whole(ImportErrorKind::Validation(other.to_string()))),
    }
}

/// Which buffers hold accessor data (dense or sparse); only those are loaded, so a missing
/// image-only buffer does not block the import.
fn needed_buffers(root: &json::Root) -> Vec<bool> {
    let mut needed = vec![false; root.buffers.len()];
    let mut mark = |view: usize| {
        if let Some(view) = root.buffer_views.get(view)
            && let Some(slot) = needed.get_mut(view.buffer.value())
        {
            *slot = true;
        }
    };
    for accessor in &root.accessors {
        if let Some(view) = accessor.buffer_view {
            mark(view.value());
        }
        if let Some(sparse) = &accessor.sparse {
            mark(sparse.indices.buffer_view.value());
            mark(sparse.values.buffer_view.value());
        }
    }
    needed
}
