//! How a pose space is built and how it extrapolates.

/// What the weights do for poses outside the hull of the samples, the usual case at 4–6 DOFs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Extrapolation {
    /// The weights of the nearest point of the hull (in normalised space). Every weight stays in
    /// `[0, 1]` and the weights are continuous; a pose past the last sculpt keeps that sculpt.
    Clamp,
    /// [`Extrapolation::Clamp`], blended towards the rest pose with the distance from the hull: the
    /// clamped weights at the hull, the rest pose alone at `radius` (normalised units) and beyond, with a
    /// smoothstep in between. For correctives that should die off past the sculpted range.
    Fade {
        /// Distance from the hull, in normalised units, at which only the rest pose remains.
        radius: f64,
    },
    /// The weights of the point where the straight path from the rest pose to the pose leaves the hull.
    /// Keeps the direction of the pose rather than its nearest point; needs the rest pose strictly
    /// inside the hull (as for a ball joint sampled all around its rest).
    Radial,
}

impl Extrapolation {
    /// A short lower-case name, as the command line spells it.
    pub fn name(&self) -> &'static str {
        match self {
            Extrapolation::Clamp => "clamp",
            Extrapolation::Fade { .. } => "fade",
            Extrapolation::Radial => "radial",
        }
    }
}

/// Options of [`super::PoseSpace::build`].
#[derive(Clone, Debug, PartialEq)]
pub struct BuildOptions {
    /// Per-DOF `(min, max)` mapped to `[0, 1]` before triangulating, so that degrees of different joints
    /// weigh alike; `None` uses the samples' bounding box.
    pub ranges: Option<Vec<(f64, f64)>>,
    /// Behaviour outside the hull.
    pub extrapolation: Extrapolation,
    /// Index of the rest pose among the samples; needed by [`Extrapolation::Fade`] and
    /// [`Extrapolation::Radial`].
    pub rest: Option<usize>,
}

impl Default for BuildOptions {
    fn default() -> Self {
        Self {
            ranges: None,
            extrapolation: Extrapolation::Clamp,
            rest: None,
        }
    }
}
