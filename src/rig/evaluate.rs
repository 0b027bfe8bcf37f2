//! From DOF values to blendshape weights: each region's pose space, and the weight of every shape.

use super::project::Project;
use super::region::{ExtrapolationSetting, Region};
use crate::interp::{BuildError, BuildOptions, Extrapolation, Locator, PoseSpace};
use thiserror::Error;

/// A region's pose space could not be built.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("region \"{region}\": {error}")]
pub struct RegionError {
    /// The region's name.
    pub region: String,
    /// What the engine said.
    pub error: BuildError,
}

/// The rest pose of a region: the one named in its settings, else the enabled pose without a shape at
/// the DOFs' defaults.
pub fn rest_pose(region: &Region) -> Option<usize> {
    if let Some(name) = &region.settings.rest_pose {
        return region.poses.iter().position(|p| &p.name == name);
    }
    let defaults = region.default_values();
    region
        .poses
        .iter()
        .position(|p| p.enabled && p.shape.is_none() && p.values == defaults)
}

/// The normalisation range of each DOF: the region's settings, else each DOF's own range.
pub fn normalisation_ranges(region: &Region) -> Vec<(f64, f64)> {
    match &region.settings.ranges {
        Some(r) => r.iter().map(|&[lo, hi]| (lo, hi)).collect(),
        None => region.dofs.iter().map(|d| (d.min, d.max)).collect(),
    }
}

/// The engine's extrapolation mode for a saved setting.
pub fn extrapolation(setting: ExtrapolationSetting) -> Extrapolation {
    match setting {
        ExtrapolationSetting::Clamp => Extrapolation::Clamp,
        ExtrapolationSetting::Fade { radius } => Extrapolation::Fade { radius },
        ExtrapolationSetting::Radial => Extrapolation::Radial,
    }
}

/// One region's pose space and how its samples map back to poses and shapes.
#[derive(Clone, Debug)]
pub struct RegionSpace {
    /// The triangulated pose space of the region's enabled poses.
    pub space: PoseSpace,
    /// For each sample of `space`, the index of its pose in the region.
    pub sample_pose: Vec<usize>,
    /// For each sample, the column of its shape in the evaluator's shape list.
    pub sample_shape: Vec<Option<usize>>,
}

impl RegionSpace {
    /// Builds the pose space of `region`'s enabled poses; `shapes` names the weight columns.
    pub fn build(region: &Region, shapes: &[String]) -> Result<Self, RegionError> {
        let sample_pose: Vec<usize> = (0..region.poses.len())
            .filter(|&p| region.poses[p].enabled)
            .collect();
        let samples: Vec<&[f64]> = sample_pose
            .iter()
            .map(|&p| region.poses[p].values.as_slice())
            .collect();
        let rest = rest_pose(region).and_then(|p| sample_pose.iter().position(|&s| s == p));
        let options = BuildOptions {
            ranges: Some(normalisation_ranges(region)),
            extrapolation: extrapolation(region.settings.extrapolation),
            rest,
        };
        let space = PoseSpace::build(&samples, &options).map_err(|error| RegionError {
            region: region.name.clone(),
            error,
        })?;
        let sample_shape = sample_pose
            .iter()
            .map(|&p| {
                region.poses[p]
                    .shape
                    .as_ref()
                    .and_then(|s| shapes.iter().position(|n| n == s))
            })
            .collect();
        Ok(Self {
            space,
            sample_pose,
            sample_shape,
        })
    }
}

/// Every region of a project, ready to turn DOF values into shape weights.
#[derive(Clone, Debug)]
pub struct RigEvaluator {
    /// One per project region, in order.
    pub regions: Vec<RegionSpace>,
    /// The weight columns, by shape name.
    pub shapes: Vec<String>,
}

impl RigEvaluator {
    /// Builds every region's pose space. `shapes` are the output columns (e.g. all of the mesh's shapes,
    /// or [`Project::driven_shapes`]).
    pub fn new(project: &Project, shapes: Vec<String>) -> Result<Self, RegionError> {
        let regions = project
            .regions
            .iter()
            .map(|r| RegionSpace::build(r, &shapes))
            .collect::<Result<_, _>>()?;
        Ok(Self { regions, shapes })
    }

    /// Shape weights (one per column) for per-region DOF values, written to `out`. Regions whose values
    /// are invalid contribute nothing.
    pub fn shape_weights(&self, values: &[Vec<f64>], locators: &mut [Locator], out: &mut [f32]) {
        out.fill(0.0);
        for (r, region) in self.regions.iter().enumerate() {
            let (Some(v), Some(locator)) = (values.get(r), locators.get_mut(r)) else {
                continue;
            };
            let Ok(evaluation) = region.space.evaluate(v, locator) else {
                continue;
            };
            for &(sample, w) in evaluation.weights.entries() {
                if let Some(Some(column)) = region.sample_shape.get(sample)
                    && let Some(slot) = out.get_mut(*column)
                {
                    *slot += w as f32;
                }
            }
        }
    }
}
