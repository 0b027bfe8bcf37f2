//! Baking: per-frame DOF values of every region in, per-frame shape weights out.
//!
//! A frame is the concatenation of every region's DOF values, in project order (region by region, each
//! in its DOF order). The output columns are the project's driven shapes ([`Project::driven_shapes`]).
//! Consecutive frames of an animation are close, so each region keeps one [`Locator`] across frames:
//! a query then starts in the simplex the previous frame landed in.

use super::evaluate::{RegionError, RigEvaluator};
use super::project::Project;
use crate::interp::{Evaluation, Locator};
use thiserror::Error;

/// Why a frame could not be baked.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum BakeError {
    /// The frame has the wrong number of DOF values.
    #[error("frame {frame}: {found} DOF values, expected {expected}")]
    WrongWidth {
        /// The frame's index.
        frame: usize,
        /// How many DOFs the project has.
        expected: usize,
        /// How many values were given.
        found: usize,
    },
    /// A DOF value is NaN or infinite.
    #[error("frame {frame}: {region}/{dof} is {value}, not a finite number")]
    NonFinite {
        /// The frame's index.
        frame: usize,
        /// The region's name.
        region: String,
        /// The DOF's name.
        dof: String,
        /// The value.
        value: f64,
    },
}

/// Turns frames of DOF values into frames of shape weights, keeping each region's place between frames.
#[derive(Clone, Debug)]
pub struct Baker {
    evaluator: RigEvaluator,
    /// Region `r`'s DOFs are `frame[offsets[r]..offsets[r + 1]]`.
    offsets: Vec<usize>,
    /// `(region, dof)` names of every frame value.
    names: Vec<(String, String)>,
    locators: Vec<Locator>,
    /// The last region's weights, kept so that each frame's are written in place.
    evaluation: Evaluation,
}

impl Baker {
    /// Builds every region's pose space; the weight columns are the project's driven shapes.
    pub fn new(project: &Project) -> Result<Self, RegionError> {
        let evaluator = RigEvaluator::new(project, project.driven_shapes())?;
        let mut offsets = vec![0];
        let mut names = Vec::new();
        for region in &project.regions {
            names.extend(
                region
                    .dofs
                    .iter()
                    .map(|d| (region.name.clone(), d.name.clone())),
            );
            offsets.push(names.len());
        }
        let locators = vec![Locator::default(); project.regions.len()];
        Ok(Self {
            evaluator,
            offsets,
            names,
            locators,
            evaluation: Evaluation::default(),
        })
    }

    /// The weight columns, by shape name.
    pub fn shapes(&self) -> &[String] {
        &self.evaluator.shapes
    }

    /// The number of DOF values in a frame.
    pub fn width(&self) -> usize {
        self.names.len()
    }

    /// The `region/dof` name of every frame value, in frame order (the animation CSV's column names).
    pub fn dof_names(&self) -> Vec<String> {
        self.names.iter().map(|(r, d)| format!("{r}/{d}")).collect()
    }

    /// Forgets where the last frame landed (before baking an unrelated animation).
    pub fn reset(&mut self) {
        self.locators.fill(Locator::default());
    }

    /// The shape weights of one frame (`values`: [`Self::width`] DOF values) into `out` (one per shape).
    /// `frame` only labels errors.
    pub fn bake_frame(
        &mut self,
        frame: usize,
        values: &[f64],
        out: &mut [f64],
    ) -> Result<(), BakeError> {
        if values.len() != self.width() {
            return Err(BakeError::WrongWidth {
                frame,
                expected: self.width(),
                found: values.len(),
            });
        }
        if let Some((i, &value)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            let (region, dof) = self.names[i].clone();
            return Err(BakeError::NonFinite {
                frame,
                region,
                dof,
                value,
            });
        }
        out.fill(0.0);
        for (r, region) in self.evaluator.regions.iter().enumerate() {
            let slice = &values[self.offsets[r]..self.offsets[r + 1]];
            // The values are checked above, so the query cannot fail.
            let Some(locator) = self.locators.get_mut(r) else {
                continue;
            };
            let evaluation = &mut self.evaluation;
            if region
                .space
                .evaluate_into(slice, locator, evaluation)
                .is_err()
            {
                continue;
            }
            for &(sample, w) in evaluation.weights.entries() {
                if let Some(Some(column)) = region.sample_shape.get(sample)
                    && let Some(slot) = out.get_mut(*column)
                {
                    *slot += w;
                }
            }
        }
        Ok(())
    }

    /// The shape weights of consecutive frames (`frames`: [`Self::width`] values per frame, row-major),
    /// row-major with [`Self::shapes`]`.len()` weights per frame.
    pub fn bake(&mut self, frames: &[f64]) -> Result<Vec<f64>, BakeError> {
        let width = self.width();
        let columns = self.shapes().len();
        let count = frames.len().checked_div(width).unwrap_or(0);
        if width > 0 && !frames.len().is_multiple_of(width) {
            return Err(BakeError::WrongWidth {
                frame: count,
                expected: width,
                found: frames.len() % width,
            });
        }
        let mut out = vec![0.0; count * columns];
        for f in 0..count {
            let (values, row) = (
                &frames[f * width..(f + 1) * width],
                &mut out[f * columns..(f + 1) * columns],
            );
            self.bake_frame(f, values, row)?;
        }
        Ok(out)
    }
}

/// Every DOF's default value, in frame order: the frame a DOF without data falls back to.
pub fn default_frame(project: &Project) -> Vec<f64> {
    project
        .regions
        .iter()
        .flat_map(|r| r.dofs.iter().map(|d| d.default))
        .collect()
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;
    use crate::demo::demo_project;

    #[test]
    fn a_sample_pose_turns_its_shape_fully_on() {
        let project = demo_project().unwrap().project;
        let mut baker = Baker::new(&project).unwrap();
        assert_eq!(baker.width(), 3);
        assert_eq!(baker.dof_names()[2], "arm/elbow_flex");
        let frames = [0.0, 0.0, 0.0, 0.0, 0.0, 90.0];
        let weights = baker.bake(&frames).unwrap();
        let columns = baker.shapes().len();
        assert!(
            weights[..columns].iter().all(|&w| w.abs() < 1e-12),
            "rest: no shape {:?}",
            &weights[..columns]
        );
        let elbow = baker
            .shapes()
            .iter()
            .position(|s| s == "arm/elbow_90")
            .unwrap();
        assert!((weights[columns + elbow] - 1.0).abs() < 1e-12);
        assert!(matches!(
            baker.bake_frame(7, &[0.0, f64::NAN, 0.0], &mut vec![0.0; columns]),
            Err(BakeError::NonFinite { frame: 7, ref dof, .. }) if dof == "shoulder_flex"
        ));
        assert!(baker.bake(&[0.0; 4]).is_err());
    }
}
