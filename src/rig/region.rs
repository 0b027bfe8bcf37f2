//! A body region: its DOFs, its sculpted poses and how it interpolates them.

use super::dof::{Channel, RotationOrder};
use serde::{Deserialize, Serialize};

/// One pose-space axis: a rotation channel of one joint, in degrees.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Dof {
    /// Unique within the region, e.g. `elbow_flex`.
    pub name: String,
    /// Name of the skeleton node the DOF rotates.
    pub joint: String,
    /// Which rotation of the joint this DOF measures.
    pub channel: Channel,
    /// Euler order of the joint (only meaningful for Euler channels; all DOFs of a joint agree).
    #[serde(default, skip_serializing_if = "is_default_order")]
    pub rotation_order: RotationOrder,
    /// Lowest value the slider allows (degrees).
    pub min: f64,
    /// Highest value the slider allows (degrees).
    pub max: f64,
    /// The rest value (degrees), where a slider resets to.
    #[serde(default)]
    pub default: f64,
}

fn is_default_order(order: &RotationOrder) -> bool {
    *order == RotationOrder::default()
}

fn is_true(v: &bool) -> bool {
    *v
}

fn yes() -> bool {
    true
}

/// A sculpted (or rest) pose: one value per DOF of its region and the corrective shape it carries.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pose {
    /// Unique within the region.
    pub name: String,
    /// One value per DOF of the region, in the DOFs' order (degrees).
    pub values: Vec<f64>,
    /// The corrective shape (`mesh/target`) that this pose turns fully on; `None` for the rest pose
    /// and for poses that only shape the interpolation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shape: Option<String>,
    /// Disabled poses stay in the file but take no part in the interpolation.
    #[serde(default = "yes", skip_serializing_if = "is_true")]
    pub enabled: bool,
}

/// How weights behave outside the hull of a region's poses, as saved in a project.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(tag = "mode", rename_all = "snake_case", deny_unknown_fields)]
pub enum ExtrapolationSetting {
    /// Weights of the nearest hull point.
    #[default]
    Clamp,
    /// Clamp, fading to the rest pose over `radius` normalised units.
    Fade {
        /// Normalised distance at which only the rest pose remains.
        radius: f64,
    },
    /// Weights where the path from the rest pose leaves the hull.
    Radial,
}

/// Per-region interpolation settings.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RegionSettings {
    /// Normalisation range per DOF as `[min, max]`; absent: each DOF's own `min..max`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ranges: Option<Vec<[f64; 2]>>,
    /// Behaviour outside the hull of the poses.
    #[serde(default)]
    pub extrapolation: ExtrapolationSetting,
    /// Name of the rest pose (the pose with no shape at the DOFs' defaults when absent).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rest_pose: Option<String>,
}

/// A body region (elbow, shoulder, knee, ...): an independent pose space.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Region {
    /// Unique within the project.
    pub name: String,
    /// The region's axes.
    pub dofs: Vec<Dof>,
    /// The sculpted poses (and the rest pose).
    pub poses: Vec<Pose>,
    /// Interpolation settings.
    #[serde(default)]
    pub settings: RegionSettings,
}

impl Region {
    /// The DOFs' default values: the rest pose of the region.
    pub fn default_values(&self) -> Vec<f64> {
        self.dofs.iter().map(|d| d.default).collect()
    }
}
