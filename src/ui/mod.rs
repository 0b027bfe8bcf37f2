//! The editor: the eframe app, the only place that builds widgets.

pub mod pose_space;
