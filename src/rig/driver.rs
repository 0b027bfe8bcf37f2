//! DOF values in, a pose of the whole mesh out: the shape weights of every region and the posed
//! skeleton, as the renderer, the editor and the command line consume it.

use super::evaluate::{RegionError, RigEvaluator};
use super::posing::pose_locals;
use super::project::Project;
use crate::interp::{Evaluation, Locator};
use crate::mesh::{MeshAsset, ScenePose};

/// Drives a mesh from a project: one pose space per region, weight columns indexed like
/// [`MeshAsset::shapes`], and a locator per region so that a slider drag walks a short way.
#[derive(Clone, Debug)]
pub struct PoseDriver {
    evaluator: RigEvaluator,
    locators: Vec<Locator>,
}

impl PoseDriver {
    /// Builds every region's pose space for `asset`'s shapes.
    pub fn new(project: &Project, asset: &MeshAsset) -> Result<Self, RegionError> {
        Self::with_shapes(
            project,
            asset.shapes().into_iter().map(|s| s.name).collect(),
        )
    }

    /// Like [`Self::new`] with the mesh's shape names given (`MeshAsset::shapes` order), so that the
    /// pose spaces can be rebuilt on another thread without the mesh.
    pub fn with_shapes(project: &Project, shapes: Vec<String>) -> Result<Self, RegionError> {
        let evaluator = RigEvaluator::new(project, shapes)?;
        let locators = vec![Locator::default(); project.regions.len()];
        Ok(Self {
            evaluator,
            locators,
        })
    }

    /// The evaluator (pose spaces and weight columns).
    pub fn evaluator(&self) -> &RigEvaluator {
        &self.evaluator
    }

    /// The scene pose for per-region DOF values (`values[r]`, one value per DOF of region `r`): every
    /// shape's weight and every node's local transform. Also returns each region's evaluation (for
    /// weight bars and the pose-space view); a region whose values are invalid gets `None`.
    pub fn pose(
        &mut self,
        project: &Project,
        asset: &MeshAsset,
        values: &[Vec<f64>],
    ) -> (ScenePose, Vec<Option<Evaluation>>) {
        let mut pose = ScenePose::rest(asset);
        // Shapes the project drives start from zero; the others keep the file's weights.
        for space in &self.evaluator.regions {
            for column in space.sample_shape.iter().flatten() {
                if let Some(w) = pose.weights.get_mut(*column) {
                    *w = 0.0;
                }
            }
        }
        let mut evaluations = Vec::with_capacity(self.evaluator.regions.len());
        for (r, space) in self.evaluator.regions.iter().enumerate() {
            let evaluation = values
                .get(r)
                .and_then(|v| space.space.evaluate(v, &mut self.locators[r]).ok());
            if let Some(e) = &evaluation {
                for &(sample, w) in e.weights.entries() {
                    if let Some(Some(column)) = space.sample_shape.get(sample)
                        && let Some(slot) = pose.weights.get_mut(*column)
                    {
                        *slot += w as f32;
                    }
                }
            }
            evaluations.push(evaluation);
        }
        pose.locals = pose_locals(asset, project, values);
        (pose, evaluations)
    }
}
