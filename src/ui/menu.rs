//! The menu bar: files, edits and view switches.

use super::app::EditorApp;
use super::jobs::DialogPurpose;

/// File, Edit, View and Help menus.
pub fn menu_bar_ui(app: &mut EditorApp, ui: &mut egui::Ui) {
    let ctx = ui.ctx().clone();
    egui::MenuBar::new().ui(ui, |ui| {
        ui.menu_button("File", |ui| {
            if ui.button("Open project or mesh…").clicked() {
                app.file_dialog(&ctx, DialogPurpose::Open);
                ui.close();
            }
            if ui.button("Import mesh into this project…").clicked() {
                app.file_dialog(&ctx, DialogPurpose::ImportMesh);
                ui.close();
            }
            ui.menu_button("Open recent", |ui| {
                let recent = app.recent_files();
                if recent.is_empty() {
                    ui.label("(none yet)");
                }
                for path in recent {
                    if ui.button(path.display().to_string()).clicked() {
                        app.open(&ctx, path);
                        ui.close();
                    }
                }
            });
            if ui.button("Open the built-in demo").clicked() {
                app.open_demo();
                ui.close();
            }
            ui.separator();
            if ui.button("Save").clicked() {
                app.save(&ctx);
                ui.close();
            }
            if ui.button("Save as…").clicked() {
                app.save_as(&ctx);
                ui.close();
            }
            if ui
                .add_enabled(
                    !app.doc.project.regions.is_empty(),
                    egui::Button::new("Export region setup…"),
                )
                .clicked()
            {
                app.file_dialog(&ctx, DialogPurpose::ExportRegion);
                ui.close();
            }
            ui.separator();
            if ui.button("Quit").clicked() {
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                ui.close();
            }
        });
        ui.menu_button("Edit", |ui| {
            let undo = app.history.undo_label().map(|l| format!("Undo {l}"));
            if ui
                .add_enabled(
                    undo.is_some(),
                    egui::Button::new(undo.unwrap_or_else(|| "Undo".into())),
                )
                .clicked()
            {
                app.undo(&ctx);
                ui.close();
            }
            let redo = app.history.redo_label().map(|l| format!("Redo {l}"));
            if ui
                .add_enabled(
                    redo.is_some(),
                    egui::Button::new(redo.unwrap_or_else(|| "Redo".into())),
                )
                .clicked()
            {
                app.redo(&ctx);
                ui.close();
            }
            ui.separator();
            if ui.button("Add pose at current values").clicked() {
                super::regions::add_pose_at_current(app, &ctx);
                ui.close();
            }
            if ui
                .button("Sculpt the current pose…")
                .on_hover_text(
                    "Add a pose at the current values and write it posed as OBJ to sculpt",
                )
                .clicked()
            {
                super::sculpt_pose::sculpt_current_pose(app, &ctx);
                ui.close();
            }
        });
        ui.menu_button("View", |ui| {
            ui.checkbox(&mut app.viewport.view.wireframe, "Wireframe");
            ui.checkbox(
                &mut app.viewport.view.heatmap,
                "Heat map of the correctives",
            );
            ui.checkbox(&mut app.viewport.view.skeleton, "Skeleton");
            if ui.button("Frame the mesh").clicked() {
                app.viewport.frame_all();
                ui.close();
            }
            if ui.button("Reset view").clicked() {
                app.viewport.reset_view();
                ui.close();
            }
        });
        ui.menu_button("Help", |ui| {
            if ui.button("Keyboard shortcuts").clicked() {
                app.show_help = true;
                ui.close();
            }
        });
    });
}
