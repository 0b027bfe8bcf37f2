//! The node hierarchy and skins: world transforms and joint matrices.

use glam::Mat4;

use super::Transform;

/// A node of the glTF scene graph.
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    /// The node's name in the file, or `node{i}` when it has none.
    pub name: String,
    /// The parent node, `None` for a root.
    pub parent: Option<usize>,
    /// Child nodes, in file order.
    pub children: Vec<usize>,
    /// The local transform at rest (a `matrix` in the file is decomposed into TRS).
    pub rest: Transform,
}

/// A skin: the joints that deform a mesh and their bind pose.
#[derive(Clone, Debug, PartialEq)]
pub struct Skin {
    /// The skin's name in the file, or `skin{i}` when it has none.
    pub name: String,
    /// Joint nodes; [`crate::mesh::SkinAttributes::joints`] index this list.
    pub joints: Vec<usize>,
    /// One matrix per joint, taking mesh space to the joint's space at bind time
    /// (`joint_from_mesh`); identity when the file gives none.
    pub inverse_bind_matrices: Vec<Mat4>,
    /// The skeleton's root node, if the file names one (informational).
    pub skeleton: Option<usize>,
}

impl Skin {
    /// The skinning matrix of every joint, `world[joint] * inverse_bind`, which takes a
    /// vertex from bind-time mesh space to posed world space. A joint outside `world` (a
    /// hand-built mismatch) uses the identity.
    pub fn joint_matrices(&self, world: &[Mat4]) -> Vec<Mat4> {
        self.joints
            .iter()
            .enumerate()
            .map(|(slot, &joint)| {
                let world_from_joint = world.get(joint).copied().unwrap_or(Mat4::IDENTITY);
                let joint_from_bind = self
                    .inverse_bind_matrices
                    .get(slot)
                    .copied()
                    .unwrap_or(Mat4::IDENTITY);
                world_from_joint * joint_from_bind
            })
            .collect()
    }
}

/// World matrices of all `nodes`, with `locals[i]` as node `i`'s local transform (rest
/// transform where `locals` is short). Iterative, so deep chains cannot overflow the stack,
/// and a parent cycle is cut where it closes instead of looping.
pub fn world_from_local(nodes: &[Node], locals: &[Transform]) -> Vec<Mat4> {
    let local = |i: usize| -> Mat4 {
        locals
            .get(i)
            .or_else(|| nodes.get(i).map(|node| &node.rest))
            .map_or(Mat4::IDENTITY, Transform::to_mat4)
    };
    let mut world: Vec<Option<Mat4>> = vec![None; nodes.len()];
    let mut on_chain = vec![false; nodes.len()];
    let mut chain = Vec::new();
    for start in 0..nodes.len() {
        // Climb to the first resolved ancestor (or a root, or a cycle)...
        let mut current = Some(start);
        while let Some(i) = current {
            if world[i].is_some() || on_chain[i] {
                break;
            }
            on_chain[i] = true;
            chain.push(i);
            current = nodes[i].parent.filter(|&p| p < nodes.len());
        }
        // ...then resolve downwards.
        while let Some(i) = chain.pop() {
            on_chain[i] = false;
            let parent = nodes[i]
                .parent
                .and_then(|p| world.get(p).copied().flatten())
                .unwrap_or(Mat4::IDENTITY);
            world[i] = Some(parent * local(i));
        }
    }
    world
        .into_iter()
        .map(|m| m.unwrap_or(Mat4::IDENTITY))
        .collect()
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use glam::{Quat, Vec3};

    use super::*;

    fn node(parent: Option<usize>, translation: Vec3) -> Node {
        Node {
            name: String::new(),
            parent,
            children: Vec::new(),
            rest: Transform {
                translation,
                ..Transform::IDENTITY
            },
        }
    }

    #[test]
    fn chain_accumulates_in_any_order() {
        // Children listed before parents.
        let nodes = vec![
            node(Some(2), Vec3::X),
            node(None, Vec3::Y),
            node(Some(1), Vec3::Z),
        ];
        let world = world_from_local(&nodes, &[]);
        assert!(world[1].w_axis.truncate().abs_diff_eq(Vec3::Y, 1e-6));
        assert!(
            world[2]
                .w_axis
                .truncate()
                .abs_diff_eq(Vec3::Y + Vec3::Z, 1e-6)
        );
        assert!(world[0].w_axis.truncate().abs_diff_eq(Vec3::ONE, 1e-6));
    }

    #[test]
    fn rotation_of_parent_moves_child() {
        let nodes = vec![node(None, Vec3::ZERO), node(Some(0), Vec3::X)];
        let mut locals: Vec<Transform> = nodes.iter().map(|n| n.rest).collect();
        locals[0].rotation = Quat::from_rotation_z(std::f32::consts::FRAC_PI_2);
        let world = world_from_local(&nodes, &locals);
        assert!(
            world[1]
                .transform_point3(Vec3::ZERO)
                .abs_diff_eq(Vec3::Y, 1e-6)
        );
    }

    #[test]
    fn cycles_and_bad_parents_terminate() {
        let nodes = vec![
            node(Some(1), Vec3::X),
            node(Some(0), Vec3::X),
            node(Some(2), Vec3::X),
            node(Some(99), Vec3::X),
        ];
        let world = world_from_local(&nodes, &[]);
        assert_eq!(world.len(), 4);
        assert!(world.iter().all(|m| m.is_finite()));
    }

    #[test]
    fn deep_chain_does_not_overflow() {
        let nodes: Vec<Node> = (0..200_000)
            .map(|i: usize| node(i.checked_sub(1), Vec3::X))
            .collect();
        let world = world_from_local(&nodes, &[]);
        assert!((world[199_999].w_axis.x - 200_000.0).abs() < 1.0);
    }

    #[test]
    fn joint_matrices_undo_the_bind_pose() {
        let world = vec![Mat4::from_translation(Vec3::new(1.0, 2.0, 3.0))];
        let skin = Skin {
            name: "s".into(),
            joints: vec![0, 7],
            inverse_bind_matrices: vec![world[0].inverse()],
            skeleton: None,
        };
        let m = skin.joint_matrices(&world);
        assert!(m[0].abs_diff_eq(Mat4::IDENTITY, 1e-6));
        assert_eq!(m[1], Mat4::IDENTITY);
    }
}
