//! FBX nodes into the asset's node list, and ufbx's maths types into glam's.

use std::collections::HashMap;

use glam::{Mat4, Quat, Vec3, Vec4};

use crate::mesh::error::{ErrorContext, ImportError, ImportErrorKind};
use crate::mesh::{Node, Transform};

/// Maps ufbx nodes (by element id) to indices into the asset's node list, which is
/// `scene.nodes` in order.
pub(super) struct NodeIndex {
    by_element: HashMap<u32, usize>,
}

impl NodeIndex {
    pub(super) fn new(scene: &ufbx::Scene) -> Self {
        let by_element = scene
            .nodes
            .iter()
            .enumerate()
            .map(|(i, node)| (node.element.element_id, i))
            .collect();
        Self { by_element }
    }

    /// The asset index of `node`, if it is one of the scene's nodes.
    pub(super) fn of(&self, node: &ufbx::Node) -> Option<usize> {
        self.by_element.get(&node.element.element_id).copied()
    }
}

/// The display name of a node: its FBX name, `RootNode` for the root, else `node{i}`.
fn node_name(node: &ufbx::Node, i: usize) -> String {
    let name = node.element.name.to_string();
    if !name.is_empty() {
        name
    } else if node.is_root {
        "RootNode".to_owned()
    } else {
        format!("node{i}")
    }
}

/// Every node of the scene with parent, children and rest transform (as ufbx evaluates the
/// file's static properties: pivots, pre/post rotation and joint orients folded in).
pub(super) fn nodes(scene: &ufbx::Scene, ctx: ErrorContext<'_>) -> Result<Vec<Node>, ImportError> {
    let index = NodeIndex::new(scene);
    let mut nodes = Vec::with_capacity(scene.nodes.len());
    for (i, node) in scene.nodes.iter().enumerate() {
        let name = node_name(node, i);
        let rest = transform(&node.local_transform).ok_or_else(|| {
            ctx.at(
                format_args!("node {i} {name:?}"),
                ImportErrorKind::Invalid("its transform is not finite".into()),
            )
        })?;
        let parent = node.parent.as_ref().and_then(|p| index.of(p));
        let children = node.children.iter().filter_map(|c| index.of(c)).collect();
        nodes.push(Node {
            name,
            parent,
            children,
            rest,
        });
    }
    // ufbx builds a tree, but nothing here relies on it: a parent must come with a child link.
    for i in 0..nodes.len() {
        if let Some(p) = nodes[i].parent
            && (p == i || !nodes.get(p).is_some_and(|n| n.children.contains(&i)))
        {
            nodes[i].parent = None;
        }
    }
    Ok(nodes)
}

/// A ufbx transform as a posespace one; `None` when a component is not finite.
pub(super) fn transform(t: &ufbx::Transform) -> Option<Transform> {
    let translation = vec3(&t.translation);
    let scale = vec3(&t.scale);
    let q = &t.rotation;
    let rotation = Quat::from_xyzw(q.x as f32, q.y as f32, q.z as f32, q.w as f32);
    if !translation.is_finite() || !scale.is_finite() || !rotation.is_finite() {
        return None;
    }
    let length = rotation.length();
    let rotation = if length > 1e-12 {
        rotation / length
    } else {
        Quat::IDENTITY
    };
    Some(Transform {
        translation,
        rotation,
        scale,
    })
}

/// A ufbx vector as glam's (f64 to f32).
pub(super) fn vec3(v: &ufbx::Vec3) -> Vec3 {
    Vec3::new(v.x as f32, v.y as f32, v.z as f32)
}

/// A ufbx 3×4 affine matrix as a glam 4×4 one.
pub(super) fn mat4(m: &ufbx::Matrix) -> Mat4 {
    Mat4::from_cols(
        Vec4::new(m.m00 as f32, m.m10 as f32, m.m20 as f32, 0.0),
        Vec4::new(m.m01 as f32, m.m11 as f32, m.m21 as f32, 0.0),
        Vec4::new(m.m02 as f32, m.m12 as f32, m.m22 as f32, 0.0),
        Vec4::new(m.m03 as f32, m.m13 as f32, m.m23 as f32, 1.0),
    )
}
