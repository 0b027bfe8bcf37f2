//! The summary of a project: its regions, their pose spaces and how well the poses cover them.

use crate::interp::{PoseSpace, coverage, suggest_next_pose};
use crate::rig::{ExtrapolationSetting, Project, Region, RegionSpace, rest_pose};
use serde::Serialize;

/// A project: the mesh it names and its regions.
#[derive(Clone, Debug, Serialize)]
pub struct ProjectReport {
    /// The mesh as the project file writes it (relative to the project file).
    pub mesh: String,
    /// The regions, in file order.
    pub regions: Vec<RegionReport>,
}

/// One region: its DOFs and poses as written, and its pose space as built.
#[derive(Clone, Debug, Serialize)]
pub struct RegionReport {
    /// The region's name.
    pub name: String,
    /// Its DOFs, in order (pose values follow this order).
    pub dofs: Vec<DofEntry>,
    /// Its poses, in file order, disabled ones included.
    pub poses: Vec<PoseEntry>,
    /// The rest pose's name, when there is one.
    pub rest_pose: Option<String>,
    /// Behaviour outside the hull, as the project file writes it (`{"mode": "fade", "radius": 0.25}`).
    pub extrapolation: ExtrapolationSetting,
    /// The pose space of the enabled poses; `null` when it could not be built (see `error`).
    pub space: Option<SpaceEntry>,
    /// How well the poses cover the DOF box; `null` without a space.
    pub coverage: Option<CoverageEntry>,
    /// The pose whose sculpt would most reduce extrapolation; `null` without a space or when the box
    /// is covered.
    pub next_pose: Option<NextPoseEntry>,
    /// Why the pose space could not be built; `null` when it was.
    pub error: Option<String>,
}

/// A DOF.
#[derive(Clone, Debug, Serialize)]
pub struct DofEntry {
    /// Its name.
    pub name: String,
    /// The skeleton node it rotates.
    pub joint: String,
    /// The rotation channel (`rotate_x`, ..., `swing_y`, `swing_z`, `twist_x`).
    pub channel: &'static str,
    /// Slider minimum, degrees.
    pub min: f64,
    /// Slider maximum, degrees.
    pub max: f64,
    /// Rest value, degrees.
    pub default: f64,
    /// The normalisation range `[min, max]` mapped to `[0, 1]` (the region's settings, else the DOF's
    /// own range); distances are measured in these units.
    pub range: [f64; 2],
}

/// A pose.
#[derive(Clone, Debug, Serialize)]
pub struct PoseEntry {
    /// Its name.
    pub name: String,
    /// One value per DOF, degrees.
    pub values: Vec<f64>,
    /// The corrective shape it turns on, `null` for none.
    pub shape: Option<String>,
    /// Whether it takes part in the interpolation.
    pub enabled: bool,
}

/// The triangulated pose space of a region.
#[derive(Clone, Debug, Serialize)]
pub struct SpaceEntry {
    /// Samples: the enabled poses.
    pub samples: usize,
    /// Dimension of the affine hull of the samples (less than the DOF count when they are flat).
    pub rank: usize,
    /// Simplices the weights are interpolated on.
    pub simplices: usize,
    /// Delaunay cells.
    pub cells: usize,
    /// Cells with more than `rank + 1` co-spherical samples.
    pub cospherical_cells: usize,
    /// Whether those cells were split symmetrically (false only for input so nearly co-spherical that
    /// the split could not be made consistent; the plain triangulation is used then).
    pub symmetric: bool,
    /// Centroids added by those splits.
    pub virtual_vertices: usize,
    /// Facets of the hull.
    pub hull_facets: usize,
}

/// The coverage of the DOF box (see [`crate::interp::coverage`]).
#[derive(Clone, Debug, Serialize)]
pub struct CoverageEntry {
    /// Monte Carlo points.
    pub samples: usize,
    /// Their generator's seed.
    pub seed: u64,
    /// Estimated fraction of the DOF box inside the hull of the poses.
    pub fraction: f64,
    /// Its 95 % Wilson interval, `[low, high]`.
    pub ci95: [f64; 2],
    /// Mean distance of a random pose of the box from the hull, normalised units.
    pub mean_distance: f64,
    /// The point of the box farthest from the hull.
    pub worst: PointEntry,
}

/// A point of the DOF box and its distance from the hull.
#[derive(Clone, Debug, Serialize)]
pub struct PointEntry {
    /// DOF values, degrees.
    pub values: Vec<f64>,
    /// The same, normalised.
    pub normalized: Vec<f64>,
    /// Distance from the hull, normalised units.
    pub distance: f64,
}

/// The suggested next pose (see [`crate::interp::suggest_next_pose`]).
#[derive(Clone, Debug, Serialize)]
pub struct NextPoseEntry {
    /// DOF values, degrees, on multiples of `step` where they fit the range.
    pub values: Vec<f64>,
    /// The same, normalised.
    pub normalized: Vec<f64>,
    /// Distance from the current hull, normalised units.
    pub distance: f64,
    /// Fraction of the box the hull would grow by.
    pub added_coverage: f64,
    /// The rounding step used, degrees.
    pub step: f64,
}

/// How the coverage is estimated.
#[derive(Clone, Copy, Debug)]
pub struct CoverageSettings {
    /// Monte Carlo points per region.
    pub samples: usize,
    /// Generator seed.
    pub seed: u64,
    /// Rounding step of the suggested pose, degrees.
    pub step: f64,
}

impl ProjectReport {
    /// Summarises `project`; `shapes` are the mesh's shape names.
    pub fn new(project: &Project, shapes: &[String], settings: CoverageSettings) -> Self {
        Self {
            mesh: project.mesh.clone(),
            regions: project
                .regions
                .iter()
                .map(|r| region_report(r, shapes, settings))
                .collect(),
        }
    }
}

fn region_report(region: &Region, shapes: &[String], settings: CoverageSettings) -> RegionReport {
    let ranges = crate::rig::normalisation_ranges(region);
    let mut report = RegionReport {
        name: region.name.clone(),
        dofs: region
            .dofs
            .iter()
            .enumerate()
            .map(|(i, d)| DofEntry {
                name: d.name.clone(),
                joint: d.joint.clone(),
                channel: d.channel.name(),
                min: d.min,
                max: d.max,
                default: d.default,
                range: ranges.get(i).map_or([d.min, d.max], |&(lo, hi)| [lo, hi]),
            })
            .collect(),
        poses: region
            .poses
            .iter()
            .map(|p| PoseEntry {
                name: p.name.clone(),
                values: p.values.clone(),
                shape: p.shape.clone(),
                enabled: p.enabled,
            })
            .collect(),
        rest_pose: rest_pose(region).map(|p| region.poses[p].name.clone()),
        extrapolation: region.settings.extrapolation,
        space: None,
        coverage: None,
        next_pose: None,
        error: None,
    };
    match RegionSpace::build(region, shapes) {
        Ok(built) => {
            let space = &built.space;
            report.space = Some(space_entry(space));
            let c = coverage(space, settings.samples, settings.seed);
            report.coverage = Some(CoverageEntry {
                samples: c.samples,
                seed: c.seed,
                fraction: c.fraction,
                ci95: [c.interval.0, c.interval.1],
                mean_distance: c.mean_distance,
                worst: PointEntry {
                    values: c.worst.pose,
                    normalized: c.worst.normalized,
                    distance: c.worst.distance,
                },
            });
            let steps = vec![settings.step; space.dim()];
            report.next_pose = suggest_next_pose(space, &steps).map(|s| NextPoseEntry {
                values: s.pose,
                normalized: s.normalized,
                distance: s.distance,
                added_coverage: s.added_coverage,
                step: settings.step,
            });
        }
        Err(e) => report.error = Some(e.error.to_string()),
    }
    report
}

fn space_entry(space: &PoseSpace) -> SpaceEntry {
    let rank = space.rank();
    let cells = space.cells();
    SpaceEntry {
        samples: space.num_samples(),
        rank,
        simplices: space.num_simplices(),
        cells: cells.len(),
        cospherical_cells: cells.iter().filter(|c| c.len() > rank + 1).count(),
        symmetric: space.is_symmetric(),
        virtual_vertices: space.num_virtual_vertices(),
        hull_facets: space.hull_facets().len(),
    }
}
