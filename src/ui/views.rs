//! The editor's views: what is shown and how, apart from the document (the 3-D view, the pose-space
//! view, the open dialog, the messages, the help window).

use super::modals::Modal;
use super::pose_space::PoseSpaceView;
use super::viewport::Viewport;

/// A message for the user: an error to read, or a note.
#[derive(Clone, Debug, PartialEq)]
pub struct Message {
    /// Whether it is an error.
    pub error: bool,
    /// The text (for errors: naming the file and place).
    pub text: String,
}

/// The views' state.
pub struct Views {
    /// The 3-D view.
    pub viewport: Viewport,
    /// The pose-space view's state.
    pub pose_space: PoseSpaceView,
    /// The open modal dialog.
    pub modal: Option<Modal>,
    /// Messages shown until dismissed.
    pub messages: Vec<Message>,
    /// Whether the shortcut help is shown.
    pub show_help: bool,
    /// Whether files are chosen in the editor's own browser rather than the desktop's dialog.
    pub in_app_files: bool,
}

impl Views {
    /// The views for a new editor around `viewport`.
    pub fn new(viewport: Viewport) -> Self {
        Self {
            viewport,
            // The slice is the honest picture when a region has more than two DOFs; its default plane
            // crosses the first and third DOFs, which in the usual region (a ball joint's two swing
            // DOFs, then a hinge) spans both joints.
            pose_space: {
                let mut view = PoseSpaceView::default();
                view.mode = super::pose_space::ViewMode::Slice;
                view.axes = [0, 2, 1];
                view
            },
            modal: None,
            messages: Vec::new(),
            show_help: false,
            in_app_files: false,
        }
    }

    /// Shows an error until the user dismisses it (the same text is not stacked twice).
    pub fn error(&mut self, text: impl Into<String>) {
        self.push(true, text.into());
    }

    /// Shows a note until the user dismisses it.
    pub fn note(&mut self, text: impl Into<String>) {
        self.push(false, text.into());
    }

    fn push(&mut self, error: bool, text: String) {
        let message = Message { error, text };
        if !self.messages.contains(&message) {
            self.messages.push(message);
        }
    }
}
