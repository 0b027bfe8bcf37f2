//! Importing the node hierarchy, skins and mesh instances.

use glam::{Mat4, Quat, Vec3};
use gltf::json;

use super::accessor::AccessorReader;
use super::error::{ErrorContext, ImportError, ImportErrorKind};
use super::{ImportReport, Mesh, MeshInstance, Node, Skin, Transform};

/// How far a decomposed node matrix may stray from the original before we warn.
const MATRIX_TOLERANCE: f32 = 1e-4;

/// All nodes with parents, children and rest transforms. A node with two parents or a cycle
/// in the hierarchy is an error (glTF requires a forest).
pub(crate) fn nodes(
    root: &json::Root,
    ctx: ErrorContext<'_>,
    report: &mut ImportReport,
) -> Result<Vec<Node>, ImportError> {
    let count = root.nodes.len();
    let mut parents: Vec<Option<usize>> = vec![None; count];
    let mut nodes = Vec::with_capacity(count);
    for (i, json_node) in root.nodes.iter().enumerate() {
        let place = || node_place(root, i);
        let mut children = Vec::new();
        for child in json_node.children.iter().flatten() {
            let child = child.value();
            let slot = parents.get_mut(child).ok_or_else(|| {
                ctx.at(
                    place(),
                    ImportErrorKind::Validation(format!("child {child} does not exist")),
                )
            })?;
            if let Some(other) = *slot {
                return Err(ctx.at(
                    place(),
                    ImportErrorKind::Invalid(format!(
                        "node {child} is a child of both node {other} and node {i}"
                    )),
                ));
            }
            *slot = Some(i);
            children.push(child);
        }
        nodes.push(Node {
            name: json_node.name.clone().unwrap_or_else(|| format!("node{i}")),
            parent: None,
            children,
            rest: rest_transform(json_node, ctx, &place(), report)?,
        });
    }
    for (node, parent) in nodes.iter_mut().zip(&parents) {
        node.parent = *parent;
    }
    if let Some(node) = find_cycle(&parents) {
        return Err(ctx.at(
            node_place(root, node),
            ImportErrorKind::Invalid("the node hierarchy has a cycle through this node".into()),
        ));
    }
    Ok(nodes)
}

fn node_place(root: &json::Root, i: usize) -> String {
    match root.nodes.get(i).and_then(|n| n.name.as_deref()) {
        Some(name) => format!("node {i} {name:?}"),
        None => format!("node {i}"),
    }
}

/// A node on a parent cycle, if any. Each node has at most one parent, so following parents
/// from any node either ends at a root or enters a cycle.
fn find_cycle(parents: &[Option<usize>]) -> Option<usize> {
    // 0 = unvisited, 1 = on the current walk, 2 = known to reach a root.
    let mut state = vec![0u8; parents.len()];
    let mut walk = Vec::new();
    for start in 0..parents.len() {
        let mut current = Some(start);
        while let Some(i) = current {
            match state.get(i).copied() {
                Some(0) => {
                    state[i] = 1;
                    walk.push(i);
                    current = parents[i];
                }
                Some(1) => return Some(i),
                _ => break,
            }
        }
        for i in walk.drain(..) {
            state[i] = 2;
        }
    }
    None
}

fn rest_transform(
    node: &json::Node,
    ctx: ErrorContext<'_>,
    place: &str,
    report: &mut ImportReport,
) -> Result<Transform, ImportError> {
    let not_finite = |what: &str| {
        ctx.at(
            place,
            ImportErrorKind::Invalid(format!("{what} is not finite")),
        )
    };
    if let Some(matrix) = node.matrix {
        let matrix = Mat4::from_cols_array(&matrix);
        if !matrix.is_finite() {
            return Err(not_finite("matrix"));
        }
        let transform = Transform::from_mat4(&matrix);
        if !transform.reproduces(&matrix, MATRIX_TOLERANCE) {
            report.warnings.push(format!(
                "{place}: matrix has shear or projection; using the nearest translation/rotation/scale"
            ));
        }
        return Ok(transform);
    }
    let translation = Vec3::from_array(node.translation.unwrap_or([0.0; 3]));
    let scale = Vec3::from_array(node.scale.unwrap_or([1.0; 3]));
    let rotation = Quat::from_array(node.rotation.map_or([0.0, 0.0, 0.0, 1.0], |r| r.0));
    if !translation.is_finite() {
        return Err(not_finite("translation"));
    }
    if !scale.is_finite() {
        return Err(not_finite("scale"));
    }
    if !rotation.is_finite() {
        return Err(not_finite("rotation"));
    }
    let length = rotation.length();
    let rotation = if length < 1e-6 {
        report
            .warnings
            .push(format!("{place}: zero rotation quaternion, using identity"));
        Quat::IDENTITY
    } else {
        if (length - 1.0).abs() > 1e-3 {
            report.warnings.push(format!(
                "{place}: rotation quaternion has length {length}, normalized"
            ));
        }
        rotation / length
    };
    Ok(Transform {
        translation,
        rotation,
        scale,
    })
}

/// All skins with their joints and inverse bind matrices (identity when absent).
pub(crate) fn skins(
    root: &json::Root,
    reader: &AccessorReader<'_>,
    ctx: ErrorContext<'_>,
) -> Result<Vec<Skin>, ImportError> {
    let mut skins = Vec::with_capacity(root.skins.len());
    for (i, json_skin) in root.skins.iter().enumerate() {
        let name = json_skin.name.clone().unwrap_or_else(|| format!("skin{i}"));
        let joints: Vec<usize> = json_skin.joints.iter().map(|j| j.value()).collect();
        if let Some(&bad) = joints.iter().find(|&&j| j >= root.nodes.len()) {
            return Err(ctx.at(
                format_args!("skin {i} {name:?}"),
                ImportErrorKind::Validation(format!("joint node {bad} does not exist")),
            ));
        }
        let inverse_bind_matrices = match json_skin.inverse_bind_matrices {
            None => vec![Mat4::IDENTITY; joints.len()],
            Some(accessor) => {
                let what = format!("inverseBindMatrices of skin {i} {name:?}");
                let matrices = reader.floats::<16>(accessor.value(), &what, None)?;
                if matrices.len() < joints.len() {
                    return Err(ctx.at(
                        format_args!("accessor {} ({what})", accessor.value()),
                        ImportErrorKind::Invalid(format!(
                            "has {} matrices for {} joints",
                            matrices.len(),
                            joints.len()
                        )),
                    ));
                }
                matrices
                    .iter()
                    .take(joints.len())
                    .map(Mat4::from_cols_array)
                    .collect()
            }
        };
        skins.push(Skin {
            name,
            joints,
            inverse_bind_matrices,
            skeleton: json_skin.skeleton.map(|s| s.value()),
        });
    }
    Ok(skins)
}

/// One instance per node with a mesh. Checks every skinned primitive's joint indices against
/// the joint count of each skin it is drawn with: an out-of-range joint with weight 0 is set
/// to 0 (counted in the report); one with a weight is an error.
pub(crate) fn instances(
    root: &json::Root,
    meshes: &mut [Mesh],
    skins: &[Skin],
    ctx: ErrorContext<'_>,
    report: &mut ImportReport,
) -> Result<Vec<MeshInstance>, ImportError> {
    let mut instances = Vec::new();
    for (node_index, node) in root.nodes.iter().enumerate() {
        let Some(mesh_index) = node.mesh.map(|m| m.value()) else {
            if node.skin.is_some() {
                report.warnings.push(format!(
                    "{}: has a skin but no mesh",
                    node_place(root, node_index)
                ));
            }
            continue;
        };
        let mesh = meshes.get_mut(mesh_index).ok_or_else(|| {
            ctx.at(
                node_place(root, node_index),
                ImportErrorKind::Validation(format!("mesh {mesh_index} does not exist")),
            )
        })?;
        let skin_index = node.skin.map(|s| s.value());
        match skin_index {
            Some(s) => {
                let skin = skins.get(s).ok_or_else(|| {
                    ctx.at(
                        node_place(root, node_index),
                        ImportErrorKind::Validation(format!("skin {s} does not exist")),
                    )
                })?;
                check_joints(mesh, mesh_index, skin, s, ctx, report)?;
            }
            None => {
                if mesh.primitives.iter().any(|p| p.skin.is_some()) {
                    report.warnings.push(format!(
                        "{}: mesh {mesh_index} {:?} has skin weights but the node has no skin; it is drawn unskinned",
                        node_place(root, node_index),
                        mesh.name
                    ));
                }
            }
        }
        let weights = node.weights.as_ref().map(|weights| {
            let targets = mesh.target_names.len();
            let mut weights = weights.clone();
            if weights.len() != targets || weights.iter().any(|w| !w.is_finite()) {
                report.warnings.push(format!(
                    "{}: {} morph weights for {targets} targets (or non-finite ones); padded, cut or zeroed",
                    node_place(root, node_index),
                    weights.len()
                ));
                weights.resize(targets, 0.0);
                weights.iter_mut().filter(|w| !w.is_finite()).for_each(|w| *w = 0.0);
            }
            weights
        });
        instances.push(MeshInstance {
            node: node_index,
            mesh: mesh_index,
            skin: skin_index,
            weights,
        });
    }
    Ok(instances)
}

fn check_joints(
    mesh: &mut Mesh,
    mesh_index: usize,
    skin: &Skin,
    skin_index: usize,
    ctx: ErrorContext<'_>,
    report: &mut ImportReport,
) -> Result<(), ImportError> {
    let joint_count = skin.joints.len();
    for (p, primitive) in mesh.primitives.iter_mut().enumerate() {
        let Some(attributes) = primitive.skin.as_mut() else {
            continue;
        };
        let mut clamped = 0;
        for (v, (joints, weights)) in attributes
            .joints
            .iter_mut()
            .zip(&attributes.weights)
            .enumerate()
        {
            for (joint, &weight) in joints.iter_mut().zip(weights) {
                if usize::from(*joint) < joint_count {
                    continue;
                }
                if weight != 0.0 {
                    return Err(ctx.at(
                        format_args!("mesh {mesh_index} {:?} primitive {p} JOINTS_0", mesh.name),
                        ImportErrorKind::Invalid(format!(
                            "vertex {v} uses joint {} with weight {weight}, but skin {skin_index} {:?} has {joint_count} joints",
                            *joint, skin.name
                        )),
                    ));
                }
                *joint = 0;
                clamped += 1;
            }
        }
        if clamped > 0 {
            report.clamped_joint_indices += clamped;
            report.warnings.push(format!(
                "mesh {mesh_index} {:?} primitive {p}: {clamped} unused joint slots pointed past skin {skin_index}'s {joint_count} joints; set to 0",
                mesh.name
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::find_cycle;

    #[test]
    fn finds_cycles() {
        assert_eq!(find_cycle(&[None, Some(0), Some(1)]), None);
        assert!(find_cycle(&[Some(2), Some(0), Some(1)]).is_some());
        assert_eq!(find_cycle(&[None, Some(1)]), Some(1));
        assert!(find_cycle(&[None, Some(3), Some(1), Some(2), Some(0)]).is_some());
    }
}
