//! The strip under the menu while a live link is on: which pose is being sculpted, the file watched,
//! what its last save did, and the button that stops it.

use super::command::{Command, Commands};
use super::live_link::LiveLink;

/// Shows the live link's state; "Stop" pushes [`Command::StopLiveLink`].
pub fn live_link_ui(ui: &mut egui::Ui, link: &LiveLink, commands: &mut Commands) {
    ui.horizontal_wrapped(|ui| {
        // First, so that it stays in one place whatever the file's name and the last outcome.
        if ui
            .button("Stop")
            .on_hover_text("Stop watching the file (the correctives stay)")
            .clicked()
        {
            commands.push(Command::StopLiveLink);
        }
        let (dot, _) = ui.allocate_exact_size(egui::vec2(10.0, 10.0), egui::Sense::hover());
        ui.painter()
            .circle_filled(dot.center(), 4.5, egui::Color32::from_rgb(230, 120, 40));
        ui.strong("Live link");
        let name = link.file.file_name().map_or_else(
            || link.file.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        ui.label(format!("pose {}/{} from {name}", link.region, link.pose))
            .on_hover_text(link.file.display().to_string());
        ui.separator();
        match &link.last {
            None => {
                ui.label("waiting for the sculpting application to save the file");
            }
            Some((when, outcome)) => {
                let when = clock(*when);
                match outcome {
                    Ok(what) => ui.label(format!("{when}: {what}")),
                    Err(why) => {
                        ui.colored_label(ui.visuals().error_fg_color, format!("{when}: {why}"))
                    }
                };
            }
        }
    });
}

/// `when` as the time of day (UTC, `HH:MM:SS`): enough to tell one save from the next.
fn clock(when: std::time::SystemTime) -> String {
    let secs = when
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    format!(
        "{:02}:{:02}:{:02} UTC",
        secs / 3600 % 24,
        secs / 60 % 60,
        secs % 60
    )
}
