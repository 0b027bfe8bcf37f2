//! A region's pose space as a self-contained setup that a game or DCC runtime evaluates without
//! posespace: the normalisation, the working frame, the triangulation, the hull and the extrapolation
//! rule, everything the reference evaluator of the README needs and nothing it has to recompute.
//!
//! Numbers are written as the shortest decimals that read back to the same `f64`, so a runtime that
//! parses the file holds exactly the vertices posespace queries against. Keys come in a fixed order.

use super::dof::{Channel, RotationOrder};
use super::evaluate::{RegionError, RegionSpace};
use super::project::{Project, compact_number_arrays};
use super::region::Region;
use crate::interp::Extrapolation;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// The value of a setup's `"format"` key.
pub const SETUP_FORMAT: &str = "posespace-region-setup";

/// The setup format version this build writes.
pub const SETUP_VERSION: u32 = 1;

/// Everything a runtime needs to turn one region's DOF values into shape weights.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RegionSetup {
    /// Always [`SETUP_FORMAT`].
    pub format: String,
    /// Always [`SETUP_VERSION`] for files this build writes.
    pub version: u32,
    /// The region's name.
    pub region: String,
    /// The region's axes, in the order of every pose's `values`.
    pub dofs: Vec<SetupDof>,
    /// The affine frame that normalised poses are projected into.
    pub working_frame: WorkingFrame,
    /// The enabled poses (disabled ones are left out); sample `i` is vertex `i`.
    pub samples: Vec<SetupSample>,
    /// The vertices of the triangulation: the samples first, then the virtual vertices (centroids of
    /// split co-spherical faces).
    pub vertices: Vec<SetupVertex>,
    /// The simplices, `k + 1` vertex indices each (one simplex `[0]` when `k = 0`).
    pub simplices: Vec<Vec<usize>>,
    /// The facets of the hull, `k` vertex indices each (none when `k = 0`).
    pub hull_facets: Vec<Vec<usize>>,
    /// The shapes the region's poses turn on, in order of first use (the weight columns; a shape of a
    /// disabled pose stays at 0).
    pub shapes: Vec<String>,
    /// What the weights do outside the hull.
    pub extrapolation: SetupExtrapolation,
}

/// One axis of the region and how it is normalised.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SetupDof {
    /// The DOF's name.
    pub name: String,
    /// The joint (skeleton node) it reads.
    pub joint: String,
    /// Which rotation of the joint, relative to its rest orientation.
    pub channel: Channel,
    /// The joint's Euler order (meaningful for Euler channels only).
    pub rotation_order: RotationOrder,
    /// The slider's lowest value (degrees).
    pub min: f64,
    /// The slider's highest value (degrees).
    pub max: f64,
    /// The rest value (degrees).
    pub default: f64,
    /// `[lo, hi]`: a value `x` normalises to `u = (x - lo) / (hi - lo)`.
    pub normalisation: [f64; 2],
}

/// The working frame: working coordinate `r` of a normalised pose `u` is `basis[r] · (u - origin)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WorkingFrame {
    /// `d` values (normalised coordinates).
    pub origin: Vec<f64>,
    /// `k` orthonormal rows of `d` values (`k` = the rank of the sample set, `k <= d`).
    pub basis: Vec<Vec<f64>>,
}

/// An enabled pose of the region.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SetupSample {
    /// The pose's name.
    pub name: String,
    /// One value per DOF, in the DOFs' units (degrees).
    pub values: Vec<f64>,
    /// The shape the pose turns on, or `null` (the rest pose, helper poses).
    pub shape: Option<String>,
}

/// A vertex of the triangulation in working coordinates.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SetupVertex {
    /// `k` working coordinates.
    pub working: Vec<f64>,
    /// The samples that share this vertex's weight equally: `[i]` for sample `i`, the face's samples
    /// for a virtual vertex.
    pub members: Vec<usize>,
}

/// The extrapolation modes, as a setup names them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ExtrapolationMode {
    /// The weights of the nearest hull point.
    Clamp,
    /// Clamp, faded to the rest sample by a smoothstep of the distance to the hull.
    Fade,
    /// The weights where the segment from the rest sample to the pose leaves the hull.
    Radial,
}

/// The extrapolation rule.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SetupExtrapolation {
    /// Which rule.
    pub mode: ExtrapolationMode,
    /// For `fade`: the distance (normalised units) at which only the rest sample remains; else `null`.
    pub radius: Option<f64>,
    /// The rest sample's index (needed by `fade` and `radial`), or `null`.
    pub rest: Option<usize>,
}

/// Why a region could not be exported.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SetupError {
    /// The region index is out of range.
    #[error("no region {index} (the project has {count})")]
    NoRegion {
        /// The index asked for.
        index: usize,
        /// How many regions there are.
        count: usize,
    },
    /// The region's pose space could not be built.
    #[error(transparent)]
    Build(#[from] RegionError),
}

impl RegionSetup {
    /// The setup as JSON text (pretty, number arrays on one line, trailing newline).
    pub fn to_json(&self) -> String {
        setup_json(self)
    }
}

/// Several setups as one JSON array (the output of `posespace export` without `--region`).
pub fn setups_to_json(setups: &[RegionSetup]) -> String {
    setup_json(&setups)
}

fn setup_json<T: Serialize + ?Sized>(value: &T) -> String {
    // Plain data with finite numbers always serialises.
    let mut text = compact_number_arrays(&serde_json::to_string_pretty(value).unwrap_or_default());
    text.push('\n');
    text
}

/// The shapes `region`'s poses turn on, in order of first use.
pub fn region_shapes(region: &Region) -> Vec<String> {
    let mut shapes: Vec<String> = Vec::new();
    for shape in region.poses.iter().filter_map(|p| p.shape.as_ref()) {
        if !shapes.contains(shape) {
            shapes.push(shape.clone());
        }
    }
    shapes
}

/// Builds region `region_index`'s pose space (its enabled poses) and describes it as a setup.
pub fn export_region(project: &Project, region_index: usize) -> Result<RegionSetup, SetupError> {
    let region = project
        .regions
        .get(region_index)
        .ok_or(SetupError::NoRegion {
            index: region_index,
            count: project.regions.len(),
        })?;
    let shapes = region_shapes(region);
    let built = RegionSpace::build(region, &shapes)?;
    let space = &built.space;
    let dofs = region
        .dofs
        .iter()
        .zip(space.ranges())
        .map(|(dof, (lo, hi))| SetupDof {
            name: dof.name.clone(),
            joint: dof.joint.clone(),
            channel: dof.channel,
            rotation_order: dof.rotation_order,
            min: dof.min,
            max: dof.max,
            default: dof.default,
            normalisation: [lo, hi],
        })
        .collect();
    let (origin, basis) = space.working_frame();
    let samples = built
        .sample_pose
        .iter()
        .map(|&p| {
            let pose = &region.poses[p];
            SetupSample {
                name: pose.name.clone(),
                values: pose.values.clone(),
                shape: pose.shape.clone(),
            }
        })
        .collect();
    let n = space.num_samples();
    let vertices = (0..n + space.num_virtual_vertices())
        .map(|v| SetupVertex {
            working: space.vertex_working(v),
            members: if v < n {
                vec![v]
            } else {
                space
                    .virtual_vertex(v - n)
                    .iter()
                    .map(|&m| m as usize)
                    .collect()
            },
        })
        .collect();
    let simplices = if space.rank() == 0 {
        vec![vec![0]]
    } else {
        (0..space.num_simplices())
            .map(|s| space.simplex(s).vertices)
            .collect()
    };
    let (mode, radius) = match space.extrapolation() {
        Extrapolation::Clamp => (ExtrapolationMode::Clamp, None),
        Extrapolation::Fade { radius } => (ExtrapolationMode::Fade, Some(radius)),
        Extrapolation::Radial => (ExtrapolationMode::Radial, None),
    };
    Ok(RegionSetup {
        format: SETUP_FORMAT.to_owned(),
        version: SETUP_VERSION,
        region: region.name.clone(),
        dofs,
        working_frame: WorkingFrame { origin, basis },
        samples,
        vertices,
        simplices,
        hull_facets: space.hull_facets(),
        shapes,
        extrapolation: SetupExtrapolation {
            mode,
            radius,
            rest: space.rest(),
        },
    })
}

/// Every region of `project`, in order.
pub fn export_all(project: &Project) -> Result<Vec<RegionSetup>, SetupError> {
    (0..project.regions.len())
        .map(|r| export_region(project, r))
        .collect()
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;
    use crate::demo::demo_project;

    #[test]
    fn the_demo_exports_its_samples_and_a_full_rank_frame() {
        let loaded = demo_project().unwrap();
        let setup = export_region(&loaded.project, 0).unwrap();
        assert_eq!(setup.format, SETUP_FORMAT);
        assert_eq!(setup.region, "arm");
        assert_eq!(setup.working_frame.basis.len(), 3);
        assert_eq!(setup.samples.len(), loaded.project.regions[0].poses.len());
        assert!(setup.samples[0].shape.is_none());
        assert!(setup.simplices.iter().all(|s| s.len() == 4));
        assert!(setup.hull_facets.iter().all(|f| f.len() == 3));
        assert_eq!(setup.extrapolation.rest, Some(0));
        let back: RegionSetup = serde_json::from_str(&setup.to_json()).unwrap();
        assert_eq!(back, setup, "the JSON reads back exactly");
        assert!(matches!(
            export_region(&loaded.project, 1),
            Err(SetupError::NoRegion { index: 1, count: 1 })
        ));
    }
}
