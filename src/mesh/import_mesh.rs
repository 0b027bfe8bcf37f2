//! Importing meshes: primitives as triangle lists, morph targets, skin attributes.

use glam::Vec3;
use gltf::json;
use gltf::json::mesh::{Mode, Semantic};
use gltf::json::validation::Checked;

use super::accessor::AccessorReader;
use super::error::{ErrorContext, ImportError, ImportErrorKind};
use super::{ImportReport, Mesh, MorphTarget, Primitive, SkinAttributes, normals, topology};

/// Skin weights whose sum is further than this from 1 get normalized.
const WEIGHT_SUM_TOLERANCE: f32 = 1e-3;

/// All meshes of the document, in file order. Point and line primitives are skipped with a
/// warning, so a mesh may come back with fewer primitives than the file lists.
pub(crate) fn meshes(
    root: &json::Root,
    reader: &AccessorReader<'_>,
    ctx: ErrorContext<'_>,
    report: &mut ImportReport,
) -> Result<Vec<Mesh>, ImportError> {
    root.meshes
        .iter()
        .enumerate()
        .map(|(i, mesh)| import_mesh(root, i, mesh, reader, ctx, report))
        .collect()
}

fn import_mesh(
    root: &json::Root,
    index: usize,
    mesh: &json::Mesh,
    reader: &AccessorReader<'_>,
    ctx: ErrorContext<'_>,
    report: &mut ImportReport,
) -> Result<Mesh, ImportError> {
    let name = non_empty(mesh.name.as_deref()).unwrap_or_else(|| format!("mesh{index}"));
    let mesh_place = format!("mesh {index} {name:?}");
    let mut primitives = Vec::with_capacity(mesh.primitives.len());
    for (p, primitive) in mesh.primitives.iter().enumerate() {
        let place = format!("{mesh_place} primitive {p}");
        if let Some(imported) = import_primitive(root, primitive, &place, reader, ctx, report)? {
            primitives.push(imported);
        }
    }

    let target_counts: Vec<usize> = mesh
        .primitives
        .iter()
        .map(|p| p.targets.as_ref().map_or(0, Vec::len))
        .collect();
    let target_count = target_counts.iter().copied().max().unwrap_or(0);
    if target_counts.iter().any(|&n| n != target_count) {
        report.warnings.push(format!(
            "{mesh_place}: primitives have different numbers of morph targets {target_counts:?}; missing ones move nothing"
        ));
    }
    let target_names = target_names(root, mesh, target_count, &mesh_place, report);
    let default_weights = match &mesh.weights {
        None => vec![0.0; target_count],
        Some(weights) => {
            let mut weights = weights.clone();
            if weights.len() != target_count {
                report.warnings.push(format!(
                    "{mesh_place}: {} default weights for {target_count} morph targets; padded or cut",
                    weights.len()
                ));
                weights.resize(target_count, 0.0);
            }
            for weight in &mut weights {
                if !weight.is_finite() {
                    report
                        .warnings
                        .push(format!("{mesh_place}: non-finite default weight set to 0"));
                    *weight = 0.0;
                }
            }
            weights
        }
    };
    Ok(Mesh {
        name,
        primitives,
        target_names,
        default_weights,
    })
}

/// Target names: `extras.targetNames` when it has one string per target, else each
/// target's POSITION accessor name (first primitive that has one), else `target{i}`.
fn target_names(
    root: &json::Root,
    mesh: &json::Mesh,
    target_count: usize,
    mesh_place: &str,
    report: &mut ImportReport,
) -> Vec<String> {
    let from_extras: Option<Vec<String>> = mesh
        .extras
        .as_ref()
        .and_then(|raw| serde_json::from_str::<serde_json::Value>(raw.get()).ok())
        .and_then(|extras| extras.get("targetNames").cloned())
        .and_then(|names| serde_json::from_value(names).ok());
    if let Some(names) = from_extras {
        if names.len() == target_count {
            return names
                .into_iter()
                .enumerate()
                .map(|(t, name)| non_empty(Some(&name)).unwrap_or_else(|| format!("target{t}")))
                .collect();
        }
        report.warnings.push(format!(
            "{mesh_place}: extras.targetNames has {} names for {target_count} targets; ignored",
            names.len()
        ));
    }
    (0..target_count)
        .map(|t| {
            mesh.primitives
                .iter()
                .filter_map(|p| p.targets.as_ref()?.get(t)?.positions)
                .find_map(|accessor| {
                    non_empty(root.accessors.get(accessor.value())?.name.as_deref())
                })
                .unwrap_or_else(|| format!("target{t}"))
        })
        .collect()
}

/// `name` when it is present and not empty.
fn non_empty(name: Option<&str>) -> Option<String> {
    name.filter(|n| !n.is_empty()).map(str::to_owned)
}

fn import_primitive(
    root: &json::Root,
    primitive: &json::mesh::Primitive,
    place: &str,
    reader: &AccessorReader<'_>,
    ctx: ErrorContext<'_>,
    report: &mut ImportReport,
) -> Result<Option<Primitive>, ImportError> {
    let mode = match primitive.mode {
        Checked::Valid(mode) => mode,
        Checked::Invalid => {
            return Err(ctx.at(place, ImportErrorKind::Validation("invalid mode".into())));
        }
    };
    if !matches!(
        mode,
        Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan
    ) {
        report.skipped_primitives += 1;
        report.warnings.push(format!(
            "{place}: {mode:?} primitive skipped (only triangles are supported)"
        ));
        return Ok(None);
    }
    let attribute = |semantic: Semantic| {
        primitive
            .attributes
            .get(&Checked::Valid(semantic))
            .map(|index| index.value())
    };
    let position_index = attribute(Semantic::Positions).ok_or_else(|| {
        ctx.at(
            place,
            ImportErrorKind::Validation("has no POSITION attribute".into()),
        )
    })?;
    let positions: Vec<Vec3> = reader
        .floats::<3>(position_index, &format!("POSITION of {place}"), None)?
        .into_iter()
        .map(Vec3::from_array)
        .collect();
    let vertex_count = positions.len();

    let indices = read_indices(primitive, vertex_count, place, reader, ctx)?;
    let indices = match mode {
        Mode::TriangleStrip => {
            report.converted_primitives += 1;
            topology::strip_to_list(&indices)
        }
        Mode::TriangleFan => {
            report.converted_primitives += 1;
            topology::fan_to_list(&indices)
        }
        _ => {
            let mut indices = indices;
            if indices.len() % 3 != 0 {
                report.warnings.push(format!(
                    "{place}: {} indices is not a whole number of triangles; the last {} dropped",
                    indices.len(),
                    indices.len() % 3
                ));
                indices.truncate(indices.len() / 3 * 3);
            }
            indices
        }
    };

    let (normals, normals_generated) = match attribute(Semantic::Normals) {
        Some(index) => {
            let normals =
                reader.floats::<3>(index, &format!("NORMAL of {place}"), Some(vertex_count))?;
            (normals.into_iter().map(Vec3::from_array).collect(), false)
        }
        None => {
            report.generated_normals += 1;
            (normals::area_weighted_normals(&positions, &indices), true)
        }
    };

    let targets = read_targets(primitive, vertex_count, place, reader)?;
    let skin = read_skin(&attribute, vertex_count, place, reader, ctx, report)?;
    let base_color = base_color(root, primitive, place, report);
    Ok(Some(Primitive {
        positions,
        normals,
        normals_generated,
        indices,
        targets,
        skin,
        base_color,
    }))
}

fn read_indices(
    primitive: &json::mesh::Primitive,
    vertex_count: usize,
    place: &str,
    reader: &AccessorReader<'_>,
    ctx: ErrorContext<'_>,
) -> Result<Vec<u32>, ImportError> {
    let Some(index) = primitive.indices.map(|i| i.value()) else {
        let count = u32::try_from(vertex_count).map_err(|_| {
            ctx.at(
                place,
                ImportErrorKind::Unsupported("more than 2^32 vertices".into()),
            )
        })?;
        return Ok((0..count).collect());
    };
    let what = format!("indices of {place}");
    let indices: Vec<u32> = reader
        .uints::<1>(index, &what, None)?
        .into_iter()
        .map(|[i]| i)
        .collect();
    if let Some((position, &bad)) = indices
        .iter()
        .enumerate()
        .find(|&(_, &i)| i as usize >= vertex_count)
    {
        return Err(ctx.at(
            format_args!("accessor {index} ({what})"),
            ImportErrorKind::OutOfBounds(format!(
                "index {position} is {bad}, but the primitive has {vertex_count} vertices"
            )),
        ));
    }
    Ok(indices)
}

fn read_targets(
    primitive: &json::mesh::Primitive,
    vertex_count: usize,
    place: &str,
    reader: &AccessorReader<'_>,
) -> Result<Vec<MorphTarget>, ImportError> {
    let vec3s = |index: usize, what: String| -> Result<Vec<Vec3>, ImportError> {
        Ok(reader
            .floats::<3>(index, &what, Some(vertex_count))?
            .into_iter()
            .map(Vec3::from_array)
            .collect())
    };
    let mut targets = Vec::new();
    for (t, target) in primitive.targets.iter().flatten().enumerate() {
        let position_deltas = match target.positions {
            Some(index) => vec3s(index.value(), format!("POSITION of target {t} of {place}"))?,
            None => {
                let bytes = (vertex_count * size_of::<Vec3>()) as u64;
                reader.reserve(&format!("target {t} of {place}"), bytes)?;
                vec![Vec3::ZERO; vertex_count]
            }
        };
        let normal_deltas = target
            .normals
            .map(|index| vec3s(index.value(), format!("NORMAL of target {t} of {place}")))
            .transpose()?;
        targets.push(MorphTarget {
            position_deltas,
            normal_deltas,
        });
    }
    Ok(targets)
}

fn read_skin(
    attribute: &dyn Fn(Semantic) -> Option<usize>,
    vertex_count: usize,
    place: &str,
    reader: &AccessorReader<'_>,
    ctx: ErrorContext<'_>,
    report: &mut ImportReport,
) -> Result<Option<SkinAttributes>, ImportError> {
    if attribute(Semantic::Joints(1)).is_some() || attribute(Semantic::Weights(1)).is_some() {
        report.warnings.push(format!(
            "{place}: only the first 4 skin influences (JOINTS_0/WEIGHTS_0) are used"
        ));
    }
    let (joints_index, weights_index) = match (
        attribute(Semantic::Joints(0)),
        attribute(Semantic::Weights(0)),
    ) {
        (Some(j), Some(w)) => (j, w),
        (None, None) => return Ok(None),
        _ => {
            report.warnings.push(format!(
                "{place}: has only one of JOINTS_0 and WEIGHTS_0; treated as unskinned"
            ));
            return Ok(None);
        }
    };
    let what = format!("JOINTS_0 of {place}");
    let raw_joints = reader.uints::<4>(joints_index, &what, Some(vertex_count))?;
    let mut joints = Vec::with_capacity(raw_joints.len());
    for (v, raw) in raw_joints.iter().enumerate() {
        let mut converted = [0u16; 4];
        for (slot, &joint) in converted.iter_mut().zip(raw) {
            *slot = u16::try_from(joint).map_err(|_| {
                ctx.at(
                    format_args!("accessor {joints_index} ({what})"),
                    ImportErrorKind::Invalid(format!("vertex {v} has joint index {joint}")),
                )
            })?;
        }
        joints.push(converted);
    }
    let mut weights = reader.floats::<4>(
        weights_index,
        &format!("WEIGHTS_0 of {place}"),
        Some(vertex_count),
    )?;
    let mut fixed = 0;
    for w in &mut weights {
        if normalize_weights(w) {
            fixed += 1;
        }
    }
    if fixed > 0 {
        report.normalized_skin_weights += fixed;
        report.warnings.push(format!(
            "{place}: normalized the skin weights of {fixed} of {vertex_count} vertices (sum was not 1)"
        ));
    }
    Ok(Some(SkinAttributes { joints, weights }))
}

/// Makes `w` non-negative and summing to 1; returns whether it had to change anything beyond
/// the tolerance. All-zero weights become `[1, 0, 0, 0]` (bound to the first joint slot).
fn normalize_weights(w: &mut [f32; 4]) -> bool {
    let mut changed = false;
    for weight in w.iter_mut() {
        if *weight < 0.0 {
            *weight = 0.0;
            changed = true;
        }
    }
    let sum: f32 = w.iter().sum();
    if (sum - 1.0).abs() <= WEIGHT_SUM_TOLERANCE && !changed {
        return false;
    }
    if sum > 0.0 {
        for weight in w.iter_mut() {
            *weight /= sum;
        }
    } else {
        *w = [1.0, 0.0, 0.0, 0.0];
    }
    true
}

fn base_color(
    root: &json::Root,
    primitive: &json::mesh::Primitive,
    place: &str,
    report: &mut ImportReport,
) -> [f32; 4] {
    let Some(material) = primitive
        .material
        .and_then(|m| root.materials.get(m.value()))
    else {
        return [1.0; 4];
    };
    let color = material.pbr_metallic_roughness.base_color_factor.0;
    if color.iter().all(|c| c.is_finite()) {
        color.map(|c| c.clamp(0.0, 1.0))
    } else {
        report
            .warnings
            .push(format!("{place}: non-finite baseColorFactor, using white"));
        [1.0; 4]
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::normalize_weights;

    #[test]
    fn weights_are_normalized() {
        let mut ok = [0.5, 0.5, 0.0, 0.0];
        assert!(!normalize_weights(&mut ok));
        let mut close = [0.5, 0.5004, 0.0, 0.0];
        assert!(!normalize_weights(&mut close));
        let mut off = [0.5, 0.25, 0.0, 0.0];
        assert!(normalize_weights(&mut off));
        assert!((off[0] - 2.0 / 3.0).abs() < 1e-6);
        let mut negative = [1.5, -0.5, 0.0, 0.0];
        assert!(normalize_weights(&mut negative));
        assert_eq!(negative, [1.0, 0.0, 0.0, 0.0]);
        let mut zero = [0.0; 4];
        assert!(normalize_weights(&mut zero));
        assert_eq!(zero, [1.0, 0.0, 0.0, 0.0]);
    }
}
