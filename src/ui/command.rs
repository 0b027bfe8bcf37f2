//! Every edit and action of the editor as one value: panels and dialogs push [`Command`]s, and the app
//! applies them in one place (undo, the document's revision, dialogs that refer to something gone).
//!
//! A command without data has a label and maybe a shortcut; the menus and the Help window list them
//! from [`MENUS`] and [`Command::shortcut`], so they cannot drift apart. Adding an action is one arm
//! here and one arm in the app's `apply`.

use super::autosave::Sidecar;
use crate::rig::{Dof, Region};
use egui::{Key, KeyboardShortcut, Modifiers};
use std::path::PathBuf;

/// What a file chooser (native or the editor's own) is asked for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FilePurpose {
    /// Open a project or a mesh.
    Open,
    /// Replace the mesh of the current project.
    ImportMesh,
    /// Choose where to save the project.
    SaveAs,
    /// Choose where to write the selected region's setup for a runtime.
    ExportRegion,
    /// Choose where to write the whole rig (mesh, skin, every corrective) as one binary glTF.
    ExportRig,
}

impl FilePurpose {
    /// Whether the chooser names a file to write (else one to read).
    pub fn writes(self) -> bool {
        matches!(self, Self::SaveAs | Self::ExportRegion | Self::ExportRig)
    }

    /// The chooser's title.
    pub fn title(self) -> &'static str {
        match self {
            Self::Open => "Open a project or mesh",
            Self::ImportMesh => "Import a mesh into this project",
            Self::SaveAs => "Save the project as",
            Self::ExportRegion => "Export the region setup to",
            Self::ExportRig => "Export the rig as glTF to",
        }
    }

    /// The file extensions shown (lower case, without the dot).
    pub fn extensions(self) -> &'static [&'static str] {
        match self {
            Self::Open => &["json", "glb", "gltf", "fbx"],
            Self::ImportMesh => &["glb", "gltf", "fbx"],
            Self::SaveAs | Self::ExportRegion => &["json"],
            Self::ExportRig => &["glb"],
        }
    }
}

/// Something that must wait for "Save / Discard / Cancel" about unsaved changes.
#[derive(Clone, Debug, PartialEq)]
pub enum Pending {
    /// Quit the editor.
    Quit,
    /// Open this file.
    Open(PathBuf),
    /// Go back to the built-in demo.
    Demo,
}

/// Which dialog to open (dialogs name their region and pose, never hold an index).
#[derive(Clone, Debug, PartialEq)]
pub enum DialogRequest {
    /// Rename the pose `pose` of region `region`.
    RenamePose {
        /// The region's name.
        region: String,
        /// The pose's name.
        pose: String,
    },
    /// Pick the shape of a pose.
    PickShape {
        /// The region's name.
        region: String,
        /// The pose's name.
        pose: String,
    },
    /// Rename a region.
    RenameRegion(String),
    /// Mirror a region.
    Mirror(String),
    /// Add a DOF to a region.
    AddDof(String),
    /// A new region with its first DOF.
    NewRegion,
}

/// An edit of the project, an action on the file, the view or the selection.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// Choose a project or mesh to open.
    Open,
    /// Open this file (asks about unsaved changes first).
    OpenPath(PathBuf),
    /// Choose a mesh to replace the project's mesh.
    ImportMesh,
    /// Go back to the built-in demo (asks about unsaved changes first).
    OpenDemo,
    /// Save to the project's file, or ask where.
    Save,
    /// Ask where to save.
    SaveAs,
    /// Choose where to write the selected region's setup.
    ExportRegion,
    /// Choose where to write the rig as one glTF (what `posespace export --gltf` writes).
    ExportRig,
    /// Use the editor's own file browser instead of the desktop's dialog (toggle).
    ToggleInAppFiles,
    /// Close the editor (asks about unsaved changes first).
    Quit,
    /// Undo the last edit.
    Undo,
    /// Redo the last undone edit.
    Redo,
    /// Add a pose of the selected region at the current values.
    AddPoseHere,
    /// Add a pose of the selected region at the current values and write it posed, to sculpt.
    SculptCurrentPose,
    /// Stop watching the sculpt file of the pose being sculpted.
    StopLiveLink,
    /// Frame the posed mesh in the viewport.
    FrameMesh,
    /// Put the viewport's camera back.
    ResetView,
    /// Show the wireframe (toggle).
    ToggleWireframe,
    /// Show the correctives' heat map (toggle).
    ToggleHeatmap,
    /// Show the skeleton (toggle).
    ToggleSkeleton,
    /// Show or hide the shortcut help.
    ToggleHelp,

    /// Select region `0`.
    SelectRegion(usize),
    /// Select a pose of the selected region (by index, checked when applied).
    SelectPose(Option<usize>),
    /// Set one DOF value (and the DOFs linked to it).
    SetValue {
        /// Region index.
        region: usize,
        /// DOF index.
        dof: usize,
        /// The value (degrees).
        value: f64,
    },
    /// Set the DOFs of a region to their defaults.
    ResetDofs(usize),
    /// Move the sliders to a pose and select it.
    GoToPose {
        /// Region index.
        region: usize,
        /// Pose index.
        pose: usize,
    },
    /// Add a pose named after `stem` at `values`, select it and go to it.
    AddPose {
        /// Region index.
        region: usize,
        /// The name, or its stem if taken (`stem2`, `stem3`, ...).
        stem: String,
        /// Its DOF values.
        values: Vec<f64>,
    },
    /// Turn a pose's part in the interpolation on or off.
    SetPoseEnabled {
        /// Region name.
        region: String,
        /// Pose name.
        pose: String,
        /// Whether it takes part.
        enabled: bool,
    },
    /// Move a pose to the current values.
    MovePoseHere {
        /// Region name.
        region: String,
        /// Pose name.
        pose: String,
    },
    /// Rename a pose.
    RenamePose {
        /// Region name.
        region: String,
        /// Pose name.
        pose: String,
        /// The new name.
        to: String,
    },
    /// Make a pose the region's rest pose.
    SetRestPose {
        /// Region name.
        region: String,
        /// Pose name.
        pose: String,
    },
    /// Write the mesh posed at a pose as OBJ beside the project, for a sculpting application, and
    /// watch it: each save becomes the pose's corrective (the live link; `posespace sculpt` does the
    /// same once).
    SculptPose {
        /// Region name.
        region: String,
        /// Pose name.
        pose: String,
    },
    /// Delete a pose.
    DeletePose {
        /// Region name.
        region: String,
        /// Pose name.
        pose: String,
    },
    /// Assign the shape a pose turns on (`None`: none).
    AssignShape {
        /// Region name.
        region: String,
        /// Pose name.
        pose: String,
        /// The shape.
        shape: Option<String>,
    },
    /// Add a region (made in the New-region dialog).
    AddRegion(Box<Region>),
    /// Rename a region.
    RenameRegion {
        /// Its name.
        region: String,
        /// The new name.
        to: String,
    },
    /// Delete a region.
    DeleteRegion(String),
    /// Add a mirrored region (made in the Mirror dialog); lists the shapes the mesh lacks.
    AddMirroredRegion(Box<Region>, Vec<String>),
    /// Add a DOF to a region.
    AddDof {
        /// Region name.
        region: String,
        /// The DOF.
        dof: Box<Dof>,
    },
    /// Remove a DOF from a region.
    RemoveDof {
        /// Region name.
        region: String,
        /// DOF name.
        dof: String,
    },
    /// Open a dialog.
    Dialog(DialogRequest),
    /// The unsaved-changes question was answered with Save (`save`) or Discard: do `pending`.
    ResolveUnsaved {
        /// What waited.
        pending: Pending,
        /// Save first (else discard the changes).
        save: bool,
    },
    /// Restore this autosave (found in the file), then remove the file.
    Recover(Box<Sidecar>, PathBuf),
    /// Remove an autosave without restoring it.
    DiscardAutosave(PathBuf),
    /// A file was chosen (in a native dialog or the editor's own browser) for `purpose`.
    FileChosen(FilePurpose, PathBuf),
    /// Show an error.
    Error(String),
}

/// The menus and the commands they list, in order (the Help window lists the same commands).
pub const MENUS: [(&str, &[Command]); 4] = [
    (
        "File",
        &[
            Command::Open,
            Command::ImportMesh,
            Command::OpenDemo,
            Command::Save,
            Command::SaveAs,
            Command::ExportRegion,
            Command::ExportRig,
            Command::ToggleInAppFiles,
            Command::Quit,
        ],
    ),
    (
        "Edit",
        &[
            Command::Undo,
            Command::Redo,
            Command::AddPoseHere,
            Command::SculptCurrentPose,
            Command::StopLiveLink,
        ],
    ),
    (
        "View",
        &[
            Command::ToggleWireframe,
            Command::ToggleHeatmap,
            Command::ToggleSkeleton,
            Command::FrameMesh,
            Command::ResetView,
        ],
    ),
    ("Help", &[Command::ToggleHelp]),
];

/// Mouse gestures, shown in the Help window below the commands.
pub const GESTURES: [(&str, &str); 4] = [
    ("Left drag / right drag", "Orbit / pan the viewport"),
    ("Wheel", "Zoom the viewport"),
    ("Double-click a slider", "Reset the DOF to its default"),
    ("Double-click a pose", "Go to the pose"),
];

const fn key(modifiers: Modifiers, key: Key) -> KeyboardShortcut {
    KeyboardShortcut::new(modifiers, key)
}

const SHIFT_COMMAND: Modifiers = Modifiers::COMMAND.plus(Modifiers::SHIFT);

impl Command {
    /// What the command does, as the menus and the Help window say it.
    pub fn label(&self) -> &'static str {
        match self {
            Self::Open => "Open project or mesh…",
            Self::OpenPath(_) => "Open file",
            Self::ImportMesh => "Import mesh into this project…",
            Self::OpenDemo => "Open the built-in demo",
            Self::Save => "Save",
            Self::SaveAs => "Save as…",
            Self::ExportRegion => "Export region setup…",
            Self::ExportRig => "Export rig as glTF…",
            Self::ToggleInAppFiles => "Use the editor's own file browser",
            Self::Quit => "Quit",
            Self::Undo => "Undo",
            Self::Redo => "Redo",
            Self::AddPoseHere => "Add pose at current values",
            Self::SculptCurrentPose => "Sculpt the current pose…",
            Self::StopLiveLink => "Stop the live link",
            Self::FrameMesh => "Frame the mesh",
            Self::ResetView => "Reset view",
            Self::ToggleWireframe => "Wireframe",
            Self::ToggleHeatmap => "Heat map of the correctives",
            Self::ToggleSkeleton => "Skeleton",
            Self::ToggleHelp => "Keyboard shortcuts",
            Self::SelectRegion(_) => "select region",
            Self::SelectPose(_) => "select pose",
            Self::SetValue { .. } => "set DOF value",
            Self::ResetDofs(_) => "reset DOFs",
            Self::GoToPose { .. } => "go to pose",
            Self::AddPose { .. } => "add pose",
            Self::SetPoseEnabled { enabled: true, .. } => "enable pose",
            Self::SetPoseEnabled { enabled: false, .. } => "disable pose",
            Self::MovePoseHere { .. } => "update pose",
            Self::RenamePose { .. } => "rename pose",
            Self::SetRestPose { .. } => "set rest pose",
            Self::SculptPose { .. } => "sculpt pose",
            Self::DeletePose { .. } => "delete pose",
            Self::AssignShape { .. } => "assign shape",
            Self::AddRegion(_) => "add region",
            Self::RenameRegion { .. } => "rename region",
            Self::DeleteRegion(_) => "delete region",
            Self::AddMirroredRegion(..) => "mirror region",
            Self::AddDof { .. } => "add DOF",
            Self::RemoveDof { .. } => "remove DOF",
            Self::Dialog(_) => "open a dialog",
            Self::ResolveUnsaved { .. } => "answer the unsaved-changes question",
            Self::Recover(..) => "recover the autosave",
            Self::DiscardAutosave(_) => "discard the autosave",
            Self::FileChosen(..) => "use the chosen file",
            Self::Error(_) => "show an error",
        }
    }

    /// The keyboard shortcut, if the command has one.
    pub fn shortcut(&self) -> Option<KeyboardShortcut> {
        Some(match self {
            Self::Open => key(Modifiers::COMMAND, Key::O),
            Self::Save => key(Modifiers::COMMAND, Key::S),
            Self::SaveAs => key(SHIFT_COMMAND, Key::S),
            Self::Quit => key(Modifiers::COMMAND, Key::Q),
            Self::Undo => key(Modifiers::COMMAND, Key::Z),
            Self::Redo => key(SHIFT_COMMAND, Key::Z),
            Self::AddPoseHere => key(Modifiers::COMMAND, Key::P),
            Self::FrameMesh => key(Modifiers::NONE, Key::F),
            Self::ResetView => key(Modifiers::NONE, Key::Home),
            Self::ToggleWireframe => key(Modifiers::NONE, Key::W),
            Self::ToggleHeatmap => key(Modifiers::NONE, Key::H),
            Self::ToggleSkeleton => key(Modifiers::NONE, Key::K),
            Self::ToggleHelp => key(Modifiers::NONE, Key::F1),
            _ => return None,
        })
    }

    /// Other keys that do the same (shown in the Help window after the main one).
    pub fn alternative_shortcut(&self) -> Option<KeyboardShortcut> {
        match self {
            Self::Redo => Some(key(Modifiers::COMMAND, Key::Y)),
            _ => None,
        }
    }

    /// Whether the command changes the project (and so is recorded for undo).
    pub fn is_edit(&self) -> bool {
        matches!(
            self,
            Self::AddPose { .. }
                | Self::AddPoseHere
                | Self::SculptCurrentPose
                | Self::SetPoseEnabled { .. }
                | Self::MovePoseHere { .. }
                | Self::RenamePose { .. }
                | Self::SetRestPose { .. }
                | Self::DeletePose { .. }
                | Self::AssignShape { .. }
                | Self::AddRegion(_)
                | Self::RenameRegion { .. }
                | Self::DeleteRegion(_)
                | Self::AddMirroredRegion(..)
                | Self::AddDof { .. }
                | Self::RemoveDof { .. }
        )
    }

    /// Whether a single-key shortcut (no Ctrl) would fire while typing: such shortcuts wait until no
    /// text field has the keyboard.
    pub fn is_plain_key(&self) -> bool {
        self.shortcut()
            .is_some_and(|s| s.modifiers.is_none() && s.logical_key != Key::F1)
    }

    /// Every command without data that the menus list, in menu order.
    pub fn listed() -> impl Iterator<Item = &'static Command> {
        MENUS.iter().flat_map(|(_, commands)| commands.iter())
    }
}

/// The commands pushed during one frame, applied in order at its end.
#[derive(Debug, Default)]
pub struct Commands(Vec<Command>);

impl Commands {
    /// Queues a command.
    pub fn push(&mut self, command: Command) {
        self.0.push(command);
    }

    /// Takes the queued commands, oldest first.
    pub fn take(&mut self) -> Vec<Command> {
        std::mem::take(&mut self.0)
    }

    /// How many commands are queued.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// Whether no command is queued.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

/// A shortcut as text for the current platform ("Ctrl+S").
pub fn shortcut_text(ctx: &egui::Context, shortcut: &KeyboardShortcut) -> String {
    ctx.format_shortcut(shortcut)
}
