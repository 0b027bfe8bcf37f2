//! The bottom panel: the active weights of the selected region as labelled bars.

use super::derived::Derived;
use super::document::Document;
use crate::interp::Location;

/// Labelled bars for the shapes that are on, heaviest first, and where the pose landed.
pub fn weights_ui(ui: &mut egui::Ui, doc: &Document, derived: &Derived) {
    let r = doc.region;
    let (Some(region), Some(evaluation)) = (doc.project.regions.get(r), derived.evaluation(r))
    else {
        ui.label("No weights: the region has no pose space yet.");
        return;
    };
    let Some(space) = derived.space(r) else {
        return;
    };
    let location = match evaluation.location {
        Location::Single => "one pose: it takes all the weight".to_owned(),
        Location::Inside { simplex } => format!("inside the hull, simplex {simplex}"),
        Location::Outside { distance, .. } => {
            format!("outside the hull by {distance:.3} (normalised): extrapolating")
        }
    };
    ui.horizontal(|ui| {
        ui.strong(format!("Weights · {}", region.name));
        ui.label(location).on_hover_text(
            "The poses' DOF values are points; the editor joins them into simplices (triangles, \
             tetrahedra, ...: a Delaunay triangulation). Inside one, the weights blend its corner \
             poses; outside the hull of all poses, the editor extrapolates from the nearest face.",
        );
    });
    let mut entries: Vec<(usize, f64)> = evaluation.weights.entries().to_vec();
    entries.sort_by(|a, b| b.1.total_cmp(&a.1));
    egui::ScrollArea::vertical().show(ui, |ui| {
        egui::Grid::new("weights").num_columns(2).show(ui, |ui| {
            for (sample, w) in entries {
                let Some(pose) = space
                    .sample_pose
                    .get(sample)
                    .and_then(|&p| region.poses.get(p))
                else {
                    continue;
                };
                let label = match &pose.shape {
                    Some(shape) => format!("{} ({shape})", pose.name),
                    None => pose.name.clone(),
                };
                ui.label(label);
                ui.add(
                    egui::ProgressBar::new(w as f32)
                        .text(format!("{w:.4}"))
                        .desired_width(260.0),
                );
                ui.end_row();
            }
        });
    });
}
