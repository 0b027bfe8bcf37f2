//! What the editor computes from the document: the pose driver (pose spaces), each region's
//! evaluation, the scene pose and the coverage. Recomputed when the document's revision or the DOF
//! values change, never by comparing or serialising the project.

use super::document::Document;
use super::jobs::{CoverageReport, JobDone, Jobs};
use crate::interp::Evaluation;
use crate::mesh::ScenePose;
use crate::rig::PoseDriver;
use std::time::Instant;

/// Pose spaces with at most this many poses (over all regions) are rebuilt in the frame of the edit;
/// bigger ones on a thread, so the window never freezes.
const INLINE_REBUILD_POSES: usize = 64;

/// The editor's derived data.
pub struct Derived {
    driver: Option<PoseDriver>,
    /// The document revision the driver (or its build error) belongs to.
    driver_revision: u64,
    rebuild_requested: Option<u64>,
    /// The last region build error, shown in the region panel.
    pub build_error: Option<String>,
    /// The scene pose of the current values.
    pub pose: ScenePose,
    /// Per region: weights and where the pose landed.
    pub evaluations: Vec<Option<Evaluation>>,
    evaluated: Option<(u64, Vec<Vec<f64>>)>,
    /// Time of the last interpolation (all regions), milliseconds.
    pub eval_ms: f64,
    coverage: Option<(u64, usize, Box<CoverageReport>)>,
    coverage_requested: Option<(u64, usize)>,
}

impl Default for Derived {
    fn default() -> Self {
        Self {
            driver: None,
            driver_revision: u64::MAX,
            rebuild_requested: None,
            build_error: None,
            pose: ScenePose::default(),
            evaluations: Vec::new(),
            evaluated: None,
            eval_ms: 0.0,
            coverage: None,
            coverage_requested: None,
        }
    }
}

impl Derived {
    /// The pose driver, once built for the project.
    pub fn driver(&self) -> Option<&PoseDriver> {
        self.driver.as_ref()
    }

    /// The pose space of region `r`, if built.
    pub fn space(&self, r: usize) -> Option<&crate::rig::RegionSpace> {
        self.driver.as_ref()?.evaluator().regions.get(r)
    }

    /// The evaluation of region `r` at the current values.
    pub fn evaluation(&self, r: usize) -> Option<&Evaluation> {
        self.evaluations.get(r)?.as_ref()
    }

    /// The shape columns the pose spaces index.
    pub fn shape_names(&self) -> Vec<String> {
        self.driver
            .as_ref()
            .map(|d| d.evaluator().shapes.clone())
            .unwrap_or_default()
    }

    /// The coverage of region `region`, once measured for the current pose spaces.
    pub fn coverage_report(&self, region: usize) -> Option<&CoverageReport> {
        match &self.coverage {
            Some((revision, r, report)) if *revision == self.driver_revision && *r == region => {
                Some(report)
            }
            _ => None,
        }
    }

    /// Forgets everything (a new document).
    pub fn reset(&mut self) {
        *self = Self::default();
    }

    /// Brings the pose spaces and evaluations up to date with the document.
    pub fn update(&mut self, doc: &Document, jobs: &mut Jobs, ctx: &egui::Context) {
        if self.driver_revision != doc.revision && self.rebuild_requested != Some(doc.revision) {
            self.rebuild(doc, jobs, ctx);
        }
        self.evaluate(doc);
    }

    /// Takes the pose spaces rebuilt on a thread for document revision `revision`.
    pub fn rebuilt(
        &mut self,
        doc: &Document,
        revision: u64,
        result: Result<PoseDriver, crate::rig::RegionError>,
    ) {
        if self.rebuild_requested == Some(revision) {
            self.rebuild_requested = None;
        }
        self.install(doc, revision, result);
    }

    /// Takes a coverage measured on a thread.
    pub fn coverage_measured(&mut self, revision: u64, region: usize, report: Box<CoverageReport>) {
        self.coverage = Some((revision, region, report));
        self.coverage_requested = None;
    }

    /// Rebuilds the pose spaces: at once for small projects, else on a thread.
    fn rebuild(&mut self, doc: &Document, jobs: &mut Jobs, ctx: &egui::Context) {
        let revision = doc.revision;
        let poses: usize = doc.project.regions.iter().map(|r| r.poses.len()).sum();
        let shapes: Vec<String> = doc.asset().shapes().into_iter().map(|s| s.name).collect();
        if poses <= INLINE_REBUILD_POSES {
            let result = PoseDriver::with_shapes(&doc.project, shapes);
            self.install(doc, revision, result);
        } else {
            self.rebuild_requested = Some(revision);
            let project = doc.project.clone();
            jobs.spawn("rebuilding", ctx, move || {
                JobDone::Rebuilt(revision, PoseDriver::with_shapes(&project, shapes))
            });
        }
    }

    fn install(
        &mut self,
        doc: &Document,
        revision: u64,
        result: Result<PoseDriver, crate::rig::RegionError>,
    ) {
        if revision != doc.revision {
            return;
        }
        match result {
            Ok(driver) => {
                self.driver = Some(driver);
                self.build_error = None;
            }
            // Keep the last working pose spaces for display; say what is wrong with the new ones.
            Err(e) => self.build_error = Some(e.to_string()),
        }
        self.driver_revision = revision;
        self.evaluated = None;
    }

    /// Re-evaluates the weights and the scene pose when the values or the pose spaces changed.
    fn evaluate(&mut self, doc: &Document) {
        if self
            .evaluated
            .as_ref()
            .is_some_and(|(r, v)| *r == self.driver_revision && *v == doc.values)
        {
            return;
        }
        let started = Instant::now();
        match &mut self.driver {
            Some(driver) if driver.evaluator().regions.len() == doc.project.regions.len() => {
                let (pose, evaluations) = driver.pose(&doc.project, doc.asset(), &doc.values);
                self.pose = pose;
                self.evaluations = evaluations;
            }
            _ => {
                self.pose = ScenePose::rest(doc.asset());
                self.pose.locals = crate::rig::pose_locals(doc.asset(), &doc.project, &doc.values);
                self.evaluations = vec![None; doc.project.regions.len()];
            }
        }
        self.eval_ms = started.elapsed().as_secs_f64() * 1e3;
        self.evaluated = Some((self.driver_revision, doc.values.clone()));
    }

    /// Measures the selected region's coverage on a thread when the pose spaces changed.
    pub fn request_coverage(
        &mut self,
        region: usize,
        measure: fn(&crate::interp::PoseSpace, &[f64]) -> CoverageReport,
        asset: &crate::mesh::MeshAsset,
        region_poses: &[crate::rig::Pose],
        jobs: &mut Jobs,
        ctx: &egui::Context,
    ) {
        let key = (self.driver_revision, region);
        if self.coverage_report(region).is_some() || self.coverage_requested == Some(key) {
            return;
        }
        let Some(region_space) = self.space(region) else {
            return;
        };
        let space = region_space.space.clone();
        // How large each sample's corrective is: "Sculpt next" weighs the box by it.
        let sizes: Vec<f64> = region_space
            .sample_pose
            .iter()
            .map(|&p| {
                region_poses
                    .get(p)
                    .and_then(|pose| pose.shape.as_deref())
                    .and_then(|shape| asset.shape_size(shape))
                    .unwrap_or(0.0)
            })
            .collect();
        self.coverage_requested = Some(key);
        jobs.spawn("coverage", ctx, move || {
            JobDone::Coverage(key.0, key.1, Box::new(measure(&space, &sizes)))
        });
    }
}
