//! The rig model: regions, DOFs, poses, shape assignments, the project file and its validation.

pub mod bake;
pub mod clip;
pub mod dof;
pub mod driver;
pub mod evaluate;
pub mod export;
pub mod file;
pub mod mirror;
pub mod posing;
pub mod project;
pub mod region;
pub mod rig_gltf;
pub mod sculpt;
pub mod sidecar;
pub mod symmetry;
pub mod validate;

pub use bake::{BakeError, Baker, default_frame};
pub use clip::{ClipError, ClipFrames, retarget, sample_clip};
pub use dof::{Channel, RotationOrder, channel_from_rotation, rotation_from_channels, swing_twist};
pub use driver::PoseDriver;
pub use evaluate::{RegionError, RegionSpace, RigEvaluator, normalisation_ranges, rest_pose};
pub use export::{RegionSetup, SetupError, export_all, export_region};
pub use file::{
    LoadedProject, ProjectError, load_project, parse_project, read_project, save_project,
};
pub use posing::{dof_values, linked_dofs, parse_dof_setting, pose_locals};
pub use project::{FORMAT, Project, VERSION, migrate};
pub use region::{Dof, ExtrapolationSetting, Pose, Region, RegionSettings};
pub use rig_gltf::{BakedWeights, RigClip, RigExportError, rig_asset, rig_glb};
pub use validate::{Problem, validate};
