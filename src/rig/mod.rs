//! The rig model: regions, DOFs, poses, shape assignments, the project file and its validation.

pub mod dof;
pub mod region;

pub use dof::{Channel, RotationOrder, channel_from_rotation, rotation_from_channels, swing_twist};
pub use region::{Dof, ExtrapolationSetting, Pose, Region, RegionSettings};
