//! The node hierarchy, mesh instances and skins.

use glam::{Quat, Vec3};
use gltf::json;
use gltf::json::accessor::Type;

use super::buffer::{BinWriter, Use};
use super::{ExportError, finite, index};
use crate::mesh::{MeshAsset, MeshInstance, Node};

fn invalid(what: impl Into<String>, detail: impl Into<String>) -> ExportError {
    ExportError::Invalid {
        what: what.into(),
        detail: detail.into(),
    }
}

/// Every node with its TRS (identity parts left out), children, and the mesh, skin and morph
/// weights of its instance.
pub(super) fn nodes(asset: &MeshAsset) -> Result<Vec<json::Node>, ExportError> {
    check_hierarchy(&asset.nodes)?;
    let mut instance_of: Vec<Option<&MeshInstance>> = vec![None; asset.nodes.len()];
    for (i, instance) in asset.instances.iter().enumerate() {
        let what = format!("instance {i}");
        let slot = instance_of
            .get_mut(instance.node)
            .ok_or_else(|| invalid(&what, format!("node {} does not exist", instance.node)))?;
        if slot.is_some() {
            return Err(invalid(
                &what,
                format!("node {} already shows a mesh", instance.node),
            ));
        }
        check_instance(asset, instance, &what)?;
        *slot = Some(instance);
    }
    asset
        .nodes
        .iter()
        .zip(instance_of)
        .enumerate()
        .map(|(i, (node, instance))| write_node(i, node, instance))
        .collect()
}

fn write_node(
    i: usize,
    node: &Node,
    instance: Option<&MeshInstance>,
) -> Result<json::Node, ExportError> {
    let rest = node.rest;
    let t = rest.translation.to_array();
    let s = rest.scale.to_array();
    let what = || format!("node {i} {:?} rest transform", node.name);
    finite(t.into_iter().chain(rest.rotation.to_array()).chain(s), what)?;
    // glTF wants a unit quaternion; one that is off by rounding is written normalised.
    let length = rest.rotation.length();
    if length < 1e-6 {
        return Err(invalid(what(), "rotation is a zero quaternion"));
    }
    let r = if (length - 1.0).abs() < 1e-7 {
        rest.rotation.to_array()
    } else {
        (rest.rotation / length).to_array()
    };
    let children = node
        .children
        .iter()
        .map(|&c| index(c, "nodes"))
        .collect::<Result<Vec<_>, _>>()?;
    let (mesh, skin, weights) = match instance {
        Some(instance) => (
            Some(index(instance.mesh, "meshes")?),
            instance.skin.map(|s| index(s, "skins")).transpose()?,
            instance.weights.clone(),
        ),
        None => (None, None, None),
    };
    Ok(json::Node {
        camera: None,
        children: (!children.is_empty()).then_some(children),
        extensions: None,
        extras: None,
        matrix: None,
        mesh,
        name: Some(node.name.clone()),
        rotation: (rest.rotation != Quat::IDENTITY).then_some(json::scene::UnitQuaternion(r)),
        scale: (rest.scale != Vec3::ONE).then_some(s),
        translation: (rest.translation != Vec3::ZERO).then_some(t),
        skin,
        weights,
    })
}

/// Parents and children must describe the same forest: each child's parent names it, each
/// parent lists its child, no node has two parents, no cycles.
fn check_hierarchy(nodes: &[Node]) -> Result<(), ExportError> {
    let mut parent_of: Vec<Option<usize>> = vec![None; nodes.len()];
    for (i, node) in nodes.iter().enumerate() {
        let what = || format!("node {i} {:?}", node.name);
        for &child in &node.children {
            let slot = parent_of
                .get_mut(child)
                .ok_or_else(|| invalid(what(), format!("child {child} does not exist")))?;
            if let Some(other) = *slot {
                return Err(invalid(
                    what(),
                    format!("node {child} is also a child of node {other}"),
                ));
            }
            *slot = Some(i);
        }
    }
    for (i, (node, listed)) in nodes.iter().zip(&parent_of).enumerate() {
        if node.parent != *listed {
            return Err(invalid(
                format!("node {i} {:?}", node.name),
                format!(
                    "parent is {:?} but the children lists say {:?}",
                    node.parent, listed
                ),
            ));
        }
    }
    // With consistent links, a cycle is a chain of parents that never reaches a root.
    for start in 0..nodes.len() {
        let mut current = parent_of[start];
        let mut steps = 0;
        while let Some(p) = current {
            steps += 1;
            if steps > nodes.len() {
                return Err(invalid(
                    format!("node {start} {:?}", nodes[start].name),
                    "the hierarchy has a cycle through this node",
                ));
            }
            current = parent_of[p];
        }
    }
    Ok(())
}

fn check_instance(
    asset: &MeshAsset,
    instance: &MeshInstance,
    what: &str,
) -> Result<(), ExportError> {
    let mesh = asset
        .meshes
        .get(instance.mesh)
        .ok_or_else(|| invalid(what, format!("mesh {} does not exist", instance.mesh)))?;
    if let Some(weights) = &instance.weights {
        if weights.len() != mesh.target_names.len() {
            return Err(ExportError::Length {
                what: format!("{what} morph weights"),
                expected: mesh.target_names.len(),
                found: weights.len(),
            });
        }
        finite(weights.iter().copied(), || format!("{what} morph weights"))?;
    }
    let Some(s) = instance.skin else {
        return Ok(());
    };
    let skin = asset
        .skins
        .get(s)
        .ok_or_else(|| invalid(what, format!("skin {s} does not exist")))?;
    for (p, primitive) in mesh.primitives.iter().enumerate() {
        let joints = primitive
            .skin
            .iter()
            .flat_map(|a| a.joints.iter().flatten());
        if let Some(&bad) = joints
            .into_iter()
            .find(|&&j| usize::from(j) >= skin.joints.len())
        {
            return Err(invalid(
                format!("mesh {} primitive {p} JOINTS_0", instance.mesh),
                format!(
                    "joint {bad} is out of range for skin {s} with {} joints",
                    skin.joints.len()
                ),
            ));
        }
    }
    Ok(())
}

/// The scene's roots: every node without a parent, in order.
pub(super) fn roots(asset: &MeshAsset) -> Vec<json::Index<json::Node>> {
    asset
        .nodes
        .iter()
        .enumerate()
        .filter(|(_, n)| n.parent.is_none())
        .map(|(i, _)| json::Index::new(i as u32))
        .collect()
}

/// Every skin with its joints, inverse bind matrices (one per joint) and skeleton root.
pub(super) fn skins(
    asset: &MeshAsset,
    bin: &mut BinWriter,
) -> Result<Vec<json::Skin>, ExportError> {
    let node_count = asset.nodes.len();
    let mut out = Vec::with_capacity(asset.skins.len());
    for (i, skin) in asset.skins.iter().enumerate() {
        let what = format!("skin {i} {:?}", skin.name);
        if skin.joints.is_empty() {
            return Err(invalid(&what, "has no joints"));
        }
        if let Some(&bad) = skin
            .joints
            .iter()
            .chain(&skin.skeleton)
            .find(|&&j| j >= node_count)
        {
            return Err(invalid(&what, format!("node {bad} does not exist")));
        }
        if skin.inverse_bind_matrices.len() != skin.joints.len() {
            return Err(ExportError::Length {
                what: format!("{what} inverse bind matrices"),
                expected: skin.joints.len(),
                found: skin.inverse_bind_matrices.len(),
            });
        }
        let matrices: Vec<[f32; 16]> = skin
            .inverse_bind_matrices
            .iter()
            .map(|m| m.to_cols_array())
            .collect();
        finite(matrices.iter().flatten().copied(), || {
            format!("{what} inverse bind matrices")
        })?;
        let joints = skin
            .joints
            .iter()
            .map(|&j| index(j, "nodes"))
            .collect::<Result<_, _>>()?;
        out.push(json::Skin {
            extensions: None,
            extras: None,
            inverse_bind_matrices: Some(bin.floats(&matrices, Type::Mat4, Use::Other, false)?),
            joints,
            name: Some(skin.name.clone()),
            skeleton: skin.skeleton.map(|s| index(s, "nodes")).transpose()?,
        });
    }
    Ok(out)
}
