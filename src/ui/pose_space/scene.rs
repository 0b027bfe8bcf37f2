//! What one frame of the view's canvas works from: the input, the model, the current pose and its
//! evaluation, with the look-ups every mode needs.

use super::canvas::{Marks, draw_samples};
use super::model::Model;
use super::{MAX_LABELS, PoseSpaceInput};
use crate::interp::{Evaluation, Location};
use egui::Color32;
use std::sync::Arc;

/// What one frame of the canvas works from.
pub(super) struct Scene<'a> {
    pub(super) input: &'a PoseSpaceInput<'a>,
    pub(super) model: &'a Arc<Model>,
    /// The current pose, normalised.
    pub(super) u: Vec<f64>,
    pub(super) evaluation: Option<&'a Evaluation>,
    pub(super) ink: Color32,
}

impl Scene<'_> {
    pub(super) fn location(&self) -> Option<Location> {
        self.evaluation.map(|e| e.location)
    }

    pub(super) fn active(&self) -> Option<usize> {
        match self.location()? {
            Location::Inside { simplex } | Location::Outside { simplex, .. } => Some(simplex),
            Location::Single => None,
        }
    }

    pub(super) fn outside(&self) -> bool {
        matches!(self.location(), Some(Location::Outside { .. }))
    }

    pub(super) fn weight(&self, sample: usize) -> f64 {
        self.evaluation.map_or(0.0, |e| e.weights.get(sample))
    }

    pub(super) fn pose_name(&self, pose: usize) -> String {
        self.input
            .region
            .poses
            .get(pose)
            .map_or_else(|| format!("pose {pose}"), |p| p.name.clone())
    }

    pub(super) fn dof_name(&self, a: usize) -> &str {
        self.input
            .region
            .dofs
            .get(a)
            .map_or("?", |d| d.name.as_str())
    }

    pub(super) fn ranges(&self) -> Vec<(f64, f64)> {
        self.model.space.ranges()
    }

    /// Draws the samples and their labels, recording where the labels went in `marks`.
    pub(super) fn samples_drawn(&self, marks: &mut Marks, painter: &egui::Painter) {
        let labels = self.model.space.num_samples() <= MAX_LABELS;
        marks.labels = draw_samples(
            painter,
            marks,
            &self.model.vertex_colors,
            &|p| self.pose_name(p),
            labels,
            &|s| self.weight(s),
            self.ink,
        );
    }
}
