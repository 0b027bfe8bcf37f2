//! What the editor computes from the document: the pose driver (pose spaces), each region's
//! evaluation, the scene pose and the coverage. Recomputed when the document's revision or the DOF
//! values change, never by comparing or serialising the project. The coverage is measured on a
//! worker thread of its own that runs only the newest request.

use super::document::Document;
use super::jobs::{CoverageReport, JobDone, Jobs};
use super::worker::Worker;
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
    coverage: Option<Measured>,
    coverage_requested: Option<(u64, usize)>,
    /// The measurement whose job ended without a report (it panicked), and why: not asked again.
    coverage_failed: Option<((u64, usize), String)>,
    coverage_worker: Worker<Measured>,
}

/// A coverage report with the driver revision and the region it was measured for.
type Measured = (u64, usize, Box<CoverageReport>);

/// How a region's coverage is measured: the pose space, each sample's corrective size, and whether
/// the measurement is no longer wanted (then it may stop with `None`).
pub type MeasureFn =
    fn(&crate::interp::PoseSpace, &[f64], &dyn Fn() -> bool) -> Option<CoverageReport>;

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
            coverage_failed: None,
            coverage_worker: Worker::new("posespace coverage"),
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

    /// Why the coverage of region `region` could not be measured for the current pose spaces, if its
    /// measurement failed.
    pub fn coverage_failure(&self, region: usize) -> Option<&str> {
        match &self.coverage_failed {
            Some(((revision, r), why)) if *revision == self.driver_revision && *r == region => {
                Some(why)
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

    /// Whether a coverage measurement is on its way.
    pub fn is_measuring(&self) -> bool {
        self.coverage_requested.is_some()
    }

    /// Takes a coverage measured on the worker: kept if it is of the current pose spaces, and ends
    /// the wait if it is the one asked for last.
    fn coverage_measured(&mut self, measured: Measured) {
        let key = (measured.0, measured.1);
        if self.coverage_requested == Some(key) {
            self.coverage_requested = None;
        }
        if key.0 == self.driver_revision {
            self.coverage = Some(measured);
        }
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

    /// Takes in a finished coverage, then measures the selected region's on the worker if the pose
    /// spaces changed (a measurement still running for older ones is superseded).
    pub fn request_coverage(
        &mut self,
        region: usize,
        measure: MeasureFn,
        asset: &crate::mesh::MeshAsset,
        region_poses: &[crate::rig::Pose],
        ctx: &egui::Context,
    ) {
        let polled = self.coverage_worker.poll();
        let missing = polled.missing("the measurement ended without a report");
        for measured in polled.results {
            self.coverage_measured(measured);
        }
        if let Some(why) = missing
            && let Some(key) = self.coverage_requested.take()
        {
            self.coverage_failed = Some((key, why));
        }
        let key = (self.driver_revision, region);
        if self.coverage_report(region).is_some()
            || self.coverage_requested == Some(key)
            || self.coverage_failure(region).is_some()
        {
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
        let job = move |progress: &mut crate::ui::worker::Progress<'_, Measured>| {
            if let Some(report) = measure(&space, &sizes, &|| progress.superseded()) {
                progress.emit((key.0, key.1, Box::new(report)));
            }
        };
        if let Some(measured) = self.coverage_worker.submit(ctx, job) {
            self.coverage_measured(measured);
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::{Derived, Document, Jobs};
    use crate::ui::jobs::CoverageReport;
    use std::time::{Duration, Instant};

    fn panicking_measure(
        _: &crate::interp::PoseSpace,
        _: &[f64],
        _: &dyn Fn() -> bool,
    ) -> Option<CoverageReport> {
        panic!("the measurement broke")
    }

    #[test]
    fn a_measurement_that_panics_is_reported_once_and_not_waited_for() {
        let demo = crate::demo::demo_project().unwrap();
        let doc = Document::from_loaded(demo, None);
        let ctx = egui::Context::default();
        let mut jobs = Jobs::default();
        let mut derived = Derived::default();
        derived.update(&doc, &mut jobs, &ctx);
        let poses = doc.project.regions[0].poses.clone();
        derived.request_coverage(0, panicking_measure, doc.asset(), &poses, &ctx);
        assert!(derived.is_measuring());
        let start = Instant::now();
        while derived.is_measuring() {
            assert!(
                start.elapsed() < Duration::from_secs(30),
                "still measuring: a failed job is waited for forever"
            );
            std::thread::sleep(Duration::from_millis(2));
            derived.request_coverage(0, panicking_measure, doc.asset(), &poses, &ctx);
        }
        assert_eq!(
            derived.coverage_failure(0),
            Some("the measurement broke"),
            "the panel can say why"
        );
        assert!(derived.coverage_report(0).is_none());
        // Not asked again every frame for the same pose spaces.
        derived.request_coverage(0, panicking_measure, doc.asset(), &poses, &ctx);
        assert!(!derived.is_measuring());
        assert_eq!(
            derived.coverage_failure(1),
            None,
            "another region is its own"
        );
    }
}
