//! The scene pose: everything that changes from frame to frame when a rigger poses an asset.

use super::{Animation, MeshAsset, Transform};

/// One pose of a whole [`MeshAsset`]: a weight per shape and a local transform per node.
///
/// This is the single notion of "pose" shared by the CPU reference deformer
/// ([`crate::mesh::deform()`]) and the GPU renderer, so both can be fed exactly the same thing
/// and compared. Lists that are too short are tolerated: a missing weight counts as 0 and a
/// missing local transform as the node's rest transform (as in
/// [`MeshAsset::world_from_local`]); extra entries are ignored.
///
/// A shape belongs to a mesh, not to a node: two instances of one mesh share its weights.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ScenePose {
    /// One weight per shape, indexed like [`MeshAsset::shapes`].
    pub weights: Vec<f32>,
    /// One local transform per node, indexed like [`MeshAsset::nodes`].
    pub locals: Vec<Transform>,
}

impl ScenePose {
    /// The asset at rest: rest transforms and each mesh's weights as the file gives them (the
    /// first instance's node weights where it has some, else the mesh's default weights).
    pub fn rest(asset: &MeshAsset) -> Self {
        let shapes = asset.shapes();
        let weights = shapes
            .iter()
            .map(|shape| {
                let node_weights = asset
                    .instances
                    .iter()
                    .find(|instance| instance.mesh == shape.mesh)
                    .and_then(|instance| instance.weights.as_ref());
                let defaults = asset.meshes.get(shape.mesh).map(|m| &m.default_weights);
                node_weights
                    .or(defaults)
                    .and_then(|w| w.get(shape.target))
                    .copied()
                    .unwrap_or(0.0)
            })
            .collect();
        Self {
            weights,
            locals: asset.rest_locals(),
        }
    }

    /// The pose a clip gives at time `t` (seconds): sampled node transforms, and the clip's
    /// morph weights for meshes whose instance node it animates (rest weights elsewhere).
    pub fn from_animation(asset: &MeshAsset, clip: &Animation, t: f32) -> Self {
        let mut pose = Self::rest(asset);
        pose.locals = clip.sample_local(&pose.locals, t);
        for (index, shape) in asset.shapes().iter().enumerate() {
            let sampled = asset
                .instances
                .iter()
                .filter(|instance| instance.mesh == shape.mesh)
                .find_map(|instance| clip.sample_weights(instance.node, t));
            if let Some(w) = sampled.and_then(|w| w.get(shape.target).copied()) {
                pose.weights[index] = w;
            }
        }
        pose
    }

    /// The weight of shape `shape` as the deformers use it: 0 where the list is short or the
    /// value is not finite (a NaN from a UI bug must not wipe out the mesh).
    pub fn weight(&self, shape: usize) -> f32 {
        self.weights
            .get(shape)
            .copied()
            .filter(|w| w.is_finite())
            .unwrap_or(0.0)
    }

    /// Sets the weight of the shape called `name` (as [`MeshAsset::shapes`] names it),
    /// growing the list if needed. Returns whether such a shape exists.
    pub fn set_weight_by_name(&mut self, asset: &MeshAsset, name: &str, weight: f32) -> bool {
        let Some(index) = asset.shapes().iter().position(|s| s.name == name) else {
            return false;
        };
        if self.weights.len() <= index {
            self.weights.resize(index + 1, 0.0);
        }
        self.weights[index] = weight;
        true
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;
    use crate::mesh::{Mesh, MeshInstance, Node};

    fn asset() -> MeshAsset {
        MeshAsset {
            nodes: vec![Node {
                name: "n".into(),
                parent: None,
                children: Vec::new(),
                rest: Transform::IDENTITY,
            }],
            meshes: vec![Mesh {
                name: "m".into(),
                target_names: vec!["a".into(), "b".into()],
                default_weights: vec![0.25, 0.5],
                ..Mesh::default()
            }],
            instances: vec![MeshInstance {
                node: 0,
                mesh: 0,
                skin: None,
                weights: None,
            }],
            ..MeshAsset::default()
        }
    }

    #[test]
    fn rest_uses_default_then_node_weights() {
        let mut a = asset();
        assert_eq!(ScenePose::rest(&a).weights, [0.25, 0.5]);
        a.instances[0].weights = Some(vec![1.0, 0.0]);
        assert_eq!(ScenePose::rest(&a).weights, [1.0, 0.0]);
    }

    #[test]
    fn weight_tolerates_short_and_nan() {
        let pose = ScenePose {
            weights: vec![f32::NAN, 0.5],
            locals: Vec::new(),
        };
        assert_eq!(pose.weight(0), 0.0);
        assert_eq!(pose.weight(1), 0.5);
        assert_eq!(pose.weight(7), 0.0);
    }

    #[test]
    fn set_by_name() {
        let a = asset();
        let mut pose = ScenePose::default();
        assert!(pose.set_weight_by_name(&a, "m/b", 0.8));
        assert_eq!(pose.weights, [0.0, 0.8]);
        assert!(!pose.set_weight_by_name(&a, "m/zz", 1.0));
    }
}
