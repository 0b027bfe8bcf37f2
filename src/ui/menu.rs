//! The menu bar, listed from [`MENUS`]: every command with its shortcut, so the menus and the Help
//! window cannot drift apart.

use super::command::{Command, Commands, MENUS};
use super::config::recent_files;
use super::document::Document;
use crate::gpu::ViewOptions;
use std::path::Path;

/// What the menus show besides the document.
pub struct MenuInfo<'a> {
    /// Whether a live link is on (Edit ▸ Stop the live link).
    pub live_link: bool,
    /// The viewport's switches (ticked in the View menu).
    pub view: ViewOptions,
    /// Whether the editor's own file browser is in use.
    pub in_app_files: bool,
    /// The editor's folder (recent files).
    pub config: Option<&'a Path>,
}

/// File, Edit, View and Help menus.
pub fn menu_bar_ui(
    ui: &mut egui::Ui,
    doc: &Document,
    info: &MenuInfo<'_>,
    commands: &mut Commands,
) {
    egui::MenuBar::new().ui(ui, |ui| {
        for (menu, listed) in MENUS {
            ui.menu_button(menu, |ui| {
                for command in listed {
                    if *command == Command::OpenDemo {
                        recent_ui(ui, info.config, commands);
                    }
                    if matches!(
                        command,
                        Command::Save | Command::ToggleInAppFiles | Command::Quit
                    ) {
                        ui.separator();
                    }
                    if command_button(ui, doc, info, command) {
                        commands.push(command.clone());
                        ui.close();
                    }
                }
            });
        }
    });
}

/// The menu entry of `command`: its label (for undo and redo, what they would undo), its shortcut,
/// a tick for a switch; greyed out when it can do nothing.
fn command_button(
    ui: &mut egui::Ui,
    doc: &Document,
    info: &MenuInfo<'_>,
    command: &Command,
) -> bool {
    let text = match command {
        Command::Undo => doc
            .history
            .undo_label()
            .map_or_else(|| "Undo".to_owned(), |l| format!("Undo {l}")),
        Command::Redo => doc
            .history
            .redo_label()
            .map_or_else(|| "Redo".to_owned(), |l| format!("Redo {l}")),
        _ => command.label().to_owned(),
    };
    let enabled = match command {
        Command::Undo => doc.history.undo_label().is_some(),
        Command::Redo => doc.history.redo_label().is_some(),
        Command::ExportRegion | Command::AddPoseHere => !doc.project.regions.is_empty(),
        Command::StopLiveLink => info.live_link,
        _ => true,
    };
    let ticked = match command {
        Command::ToggleWireframe => Some(info.view.wireframe),
        Command::ToggleHeatmap => Some(info.view.heatmap),
        Command::ToggleSkeleton => Some(info.view.skeleton),
        Command::ToggleInAppFiles => Some(info.in_app_files),
        _ => None,
    };
    // A switch shows as selected while it is on.
    let mut button = egui::Button::selectable(ticked.unwrap_or(false), text);
    if let Some(shortcut) = command.shortcut() {
        button = button.shortcut_text(ui.ctx().format_shortcut(&shortcut));
    }
    let response = ui.add_enabled(enabled, button);
    let response = if *command == Command::ToggleInAppFiles {
        response.on_hover_text(
            "Choose files in a browser inside the editor: for desktops where the system's file \
             dialog does not open (no XDG desktop portal)",
        )
    } else {
        response
    };
    response.clicked()
}

fn recent_ui(ui: &mut egui::Ui, config: Option<&Path>, commands: &mut Commands) {
    ui.menu_button("Open recent", |ui| {
        let recent = recent_files(config);
        if recent.is_empty() {
            ui.label("(none yet)");
        }
        for path in recent {
            if ui.button(path.display().to_string()).clicked() {
                commands.push(Command::OpenPath(path));
                ui.close();
            }
        }
    });
}
