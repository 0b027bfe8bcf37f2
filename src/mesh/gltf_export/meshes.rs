//! Meshes, their primitives and morph targets, and the materials their colours need.

use std::collections::BTreeMap;

use glam::Vec3;
use gltf::json;
use gltf::json::accessor::Type;
use gltf::json::mesh::{Mode, Semantic};
use gltf::json::validation::Checked;

use super::buffer::{BinWriter, Use};
use super::{ExportError, finite, index};
use crate::mesh::{Mesh, MeshAsset, MorphTarget, Primitive};

/// The base colour of a primitive without a material (what the importer gives it).
const WHITE: [f32; 4] = [1.0; 4];

/// The materials (one per distinct non-white base colour, in order of first use) and meshes.
pub(super) fn meshes(
    asset: &MeshAsset,
    bin: &mut BinWriter,
    sparse_targets: bool,
) -> Result<(Vec<json::Material>, Vec<json::Mesh>), ExportError> {
    let mut colours: Vec<[u32; 4]> = Vec::new();
    let mut materials = Vec::new();
    let mut out = Vec::with_capacity(asset.meshes.len());
    for (m, mesh) in asset.meshes.iter().enumerate() {
        let place = format!("mesh {m} {:?}", mesh.name);
        let target_count = target_count(mesh, &place)?;
        let mut primitives = Vec::with_capacity(mesh.primitives.len());
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            let place = format!("{place} primitive {p}");
            let material = material(primitive, &mut colours, &mut materials, &place)?;
            primitives.push(write_primitive(
                primitive,
                target_count,
                material,
                bin,
                &place,
                sparse_targets,
            )?);
        }
        out.push(json::Mesh {
            extensions: None,
            extras: target_names(mesh, &place)?,
            name: Some(mesh.name.clone()),
            primitives,
            weights: default_weights(mesh, target_count, &place)?,
        });
    }
    Ok((materials, out))
}

/// The number of morph targets of `mesh`: its primitives must agree with its names.
fn target_count(mesh: &Mesh, place: &str) -> Result<usize, ExportError> {
    let count = mesh.target_names.len();
    for (p, primitive) in mesh.primitives.iter().enumerate() {
        if primitive.targets.len() != count {
            return Err(ExportError::Length {
                what: format!("{place} primitive {p} morph targets (one per target name)"),
                expected: count,
                found: primitive.targets.len(),
            });
        }
    }
    Ok(count)
}

fn target_names(mesh: &Mesh, place: &str) -> Result<json::Extras, ExportError> {
    if mesh.target_names.is_empty() {
        return Ok(None);
    }
    let extras = serde_json::json!({ "targetNames": mesh.target_names });
    serde_json::value::to_raw_value(&extras)
        .map(Some)
        .map_err(|e| ExportError::Json(format!("{place} targetNames: {e}")))
}

fn default_weights(
    mesh: &Mesh,
    target_count: usize,
    place: &str,
) -> Result<Option<Vec<f32>>, ExportError> {
    if mesh.default_weights.len() != target_count {
        return Err(ExportError::Length {
            what: format!("{place} default weights"),
            expected: target_count,
            found: mesh.default_weights.len(),
        });
    }
    finite(mesh.default_weights.iter().copied(), || {
        format!("{place} default weights")
    })?;
    Ok(mesh
        .default_weights
        .iter()
        .any(|&w| w != 0.0)
        .then(|| mesh.default_weights.clone()))
}

fn material(
    primitive: &Primitive,
    colours: &mut Vec<[u32; 4]>,
    materials: &mut Vec<json::Material>,
    place: &str,
) -> Result<Option<json::Index<json::Material>>, ExportError> {
    let colour = primitive.base_color;
    finite(colour, || format!("{place} base colour"))?;
    if colour == WHITE {
        return Ok(None);
    }
    let key = colour.map(f32::to_bits);
    if let Some(i) = colours.iter().position(|&c| c == key) {
        return index(i, "materials").map(Some);
    }
    let i = index(materials.len(), "materials")?;
    colours.push(key);
    let mut material = json::Material {
        name: Some(format!("colour{}", materials.len())),
        ..json::Material::default()
    };
    material.pbr_metallic_roughness.base_color_factor = json::material::PbrBaseColorFactor(colour);
    materials.push(material);
    Ok(Some(i))
}

fn write_primitive(
    primitive: &Primitive,
    target_count: usize,
    material: Option<json::Index<json::Material>>,
    bin: &mut BinWriter,
    place: &str,
    sparse_targets: bool,
) -> Result<json::mesh::Primitive, ExportError> {
    let n = primitive.positions.len();
    if n == 0 || primitive.indices.is_empty() {
        return Err(ExportError::Invalid {
            what: place.into(),
            detail: "has no vertices or no triangles (glTF accessors hold at least one element)"
                .into(),
        });
    }
    check_indices(primitive, place)?;
    let mut attributes = BTreeMap::new();
    let positions = vec3s(&primitive.positions, n, &format!("{place} POSITION"))?;
    attributes.insert(
        Checked::Valid(Semantic::Positions),
        bin.floats(&positions, Type::Vec3, Use::Vertex, true)?,
    );
    let normals = vec3s(&primitive.normals, n, &format!("{place} NORMAL"))?;
    attributes.insert(
        Checked::Valid(Semantic::Normals),
        bin.floats(&normals, Type::Vec3, Use::Vertex, false)?,
    );
    if let Some(skin) = &primitive.skin {
        check_len(skin.joints.len(), n, || format!("{place} JOINTS_0"))?;
        check_len(skin.weights.len(), n, || format!("{place} WEIGHTS_0"))?;
        finite(skin.weights.iter().flatten().copied(), || {
            format!("{place} WEIGHTS_0")
        })?;
        attributes.insert(
            Checked::Valid(Semantic::Joints(0)),
            bin.joints(&skin.joints)?,
        );
        attributes.insert(
            Checked::Valid(Semantic::Weights(0)),
            bin.floats(&skin.weights, Type::Vec4, Use::Vertex, false)?,
        );
    }
    let indices = bin.indices(&primitive.indices, n)?;
    let mut targets = Vec::with_capacity(target_count);
    for (t, target) in primitive.targets.iter().enumerate() {
        targets.push(write_target(
            target,
            n,
            bin,
            &format!("{place} target {t}"),
            sparse_targets,
        )?);
    }
    Ok(json::mesh::Primitive {
        attributes,
        extensions: None,
        extras: None,
        indices: Some(indices),
        material,
        mode: Checked::Valid(Mode::Triangles),
        targets: (!targets.is_empty()).then_some(targets),
    })
}

fn write_target(
    target: &MorphTarget,
    n: usize,
    bin: &mut BinWriter,
    place: &str,
    sparse: bool,
) -> Result<json::mesh::MorphTarget, ExportError> {
    let positions = vec3s(&target.position_deltas, n, &format!("{place} POSITION"))?;
    let positions = if sparse {
        bin.sparse_floats(&positions, Type::Vec3, true)?
    } else {
        bin.floats(&positions, Type::Vec3, Use::Vertex, true)?
    };
    let normals = match &target.normal_deltas {
        Some(deltas) => {
            let deltas = vec3s(deltas, n, &format!("{place} NORMAL"))?;
            Some(if sparse {
                bin.sparse_floats(&deltas, Type::Vec3, false)?
            } else {
                bin.floats(&deltas, Type::Vec3, Use::Vertex, false)?
            })
        }
        None => None,
    };
    Ok(json::mesh::MorphTarget {
        positions: Some(positions),
        normals,
        tangents: None,
    })
}

fn check_len(
    found: usize,
    expected: usize,
    what: impl FnOnce() -> String,
) -> Result<(), ExportError> {
    if found == expected {
        Ok(())
    } else {
        Err(ExportError::Length {
            what: what(),
            expected,
            found,
        })
    }
}

/// `items` as arrays, checked for length `n` and finiteness.
fn vec3s(items: &[Vec3], n: usize, what: &str) -> Result<Vec<[f32; 3]>, ExportError> {
    check_len(items.len(), n, || what.to_owned())?;
    let arrays: Vec<[f32; 3]> = items.iter().map(|v| v.to_array()).collect();
    finite(arrays.iter().flatten().copied(), || what.to_owned())?;
    Ok(arrays)
}

fn check_indices(primitive: &Primitive, place: &str) -> Result<(), ExportError> {
    let n = primitive.positions.len();
    if !primitive.indices.len().is_multiple_of(3) {
        return Err(ExportError::Invalid {
            what: format!("{place} indices"),
            detail: format!(
                "{} indices is not a whole number of triangles",
                primitive.indices.len()
            ),
        });
    }
    if let Some((at, &bad)) = primitive
        .indices
        .iter()
        .enumerate()
        .find(|&(_, &i)| i as usize >= n)
    {
        return Err(ExportError::Invalid {
            what: format!("{place} indices"),
            detail: format!("index {at} is {bad}, but there are {n} vertices"),
        });
    }
    Ok(())
}
