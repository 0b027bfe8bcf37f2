//! The coverage panel: how much of the DOF box the sculpted poses interpolate, where the pose is worst
//! covered, the pose to sculpt next (one click adds it), slivers, and poses without their mirror image.

use super::command::{Command, Commands};
use super::derived::Derived;
use super::document::Document;
use super::jobs::CoverageReport;
use super::pose_space::words;
use crate::rig::symmetry::missing_mirrors;

/// Monte Carlo samples per coverage estimate.
pub const SAMPLES: usize = 20_000;

/// Slider step (degrees) the suggested pose snaps to.
pub const STEP: f64 = 5.0;

/// Quality below which a simplex is listed as a sliver.
pub const SLIVER_QUALITY: f64 = 0.05;

fn values_text(names: &[String], values: &[f64]) -> String {
    names
        .iter()
        .zip(values)
        .map(|(n, v)| format!("{n} {v:.1}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Measures a region's coverage (run on a thread); `sizes` says how large each sample's corrective
/// is (see [`crate::interp::sculpt_next`]). Stops between its steps with `None` once `superseded`
/// says a newer measurement is wanted.
pub fn measure(
    space: &crate::interp::PoseSpace,
    sizes: &[f64],
    superseded: &dyn Fn() -> bool,
) -> Option<CoverageReport> {
    let steps = vec![STEP; space.dim()];
    let coverage = crate::interp::coverage(space, SAMPLES, 1);
    if superseded() {
        return None;
    }
    let sculpt_next = crate::interp::sculpt_next(space, &steps, sizes);
    if superseded() {
        return None;
    }
    Some(CoverageReport {
        coverage,
        sculpt_next,
        suggestion: crate::interp::suggest_next_pose(space, &steps),
        slivers: crate::interp::slivers(space, SLIVER_QUALITY),
    })
}

/// The panel for the selected region.
pub fn coverage_ui(ui: &mut egui::Ui, doc: &Document, derived: &Derived, commands: &mut Commands) {
    let r = doc.region;
    let Some(region) = doc.project.regions.get(r) else {
        return;
    };
    let names: Vec<String> = region.dofs.iter().map(|d| d.name.clone()).collect();
    ui.strong("Coverage");
    if let Some(why) = derived.coverage_failure(r) {
        ui.colored_label(
            ui.visuals().error_fg_color,
            format!("The coverage could not be measured: {why}"),
        );
        return;
    }
    let Some(report) = derived.coverage_report(r) else {
        ui.horizontal(|ui| {
            ui.spinner();
            ui.label("measuring…");
        });
        return;
    };
    let c = &report.coverage;
    ui.label(format!(
        "{:.1} % of the DOF box is interpolated (95 % CI {:.1}–{:.1} %, {} samples); the rest extrapolates.",
        100.0 * c.fraction,
        100.0 * c.interval.0,
        100.0 * c.interval.1,
        c.samples
    ));
    ui.horizontal_wrapped(|ui| {
        ui.label(format!(
            "Worst covered: {} (distance {:.3})",
            values_text(&names, &c.worst.pose),
            c.worst.distance
        ));
        if ui.small_button("Go there").clicked() {
            for (dof, v) in c.worst.pose.iter().enumerate() {
                commands.push(Command::SetValue {
                    region: r,
                    dof,
                    value: *v,
                });
            }
        }
    });
    let add_button =
        |ui: &mut egui::Ui, commands: &mut Commands, label: &str, values: &[f64], stem: &str| {
            if ui
                .button(label)
                .on_hover_text("A new pose here; then Sculpt… it and save the sculpt")
                .clicked()
            {
                commands.push(Command::AddPose {
                    region: r,
                    stem: stem.into(),
                    values: values.to_vec(),
                });
            }
        };
    if let Some(s) = &report.sculpt_next {
        ui.horizontal_wrapped(|ui| {
            ui.label(format!("Sculpt next: {}", values_text(&names, &s.pose)))
                .on_hover_text(words::SCULPT_NEXT);
            add_button(ui, commands, "Add this pose", &s.pose, "suggested");
        });
    }
    match &report.suggestion {
        Some(s) => {
            ui.horizontal_wrapped(|ui| {
                ui.label(format!(
                    "Widest hull: {} (adds {:.1} % coverage)",
                    values_text(&names, &s.pose),
                    100.0 * s.added_coverage
                ))
                .on_hover_text(words::WIDEST_HULL);
                add_button(ui, commands, "Add this corner", &s.pose, "corner");
            });
        }
        None => {
            ui.label("The whole DOF box is inside the hull: nothing to widen.");
        }
    }
    if !report.slivers.is_empty() {
        ui.label(format!("{} sliver simplices (quality below {SLIVER_QUALITY}); weights change fast across them:", report.slivers.len()))
            .on_hover_text(words::sliver(SLIVER_QUALITY));
        for sliver in report.slivers.iter().take(5) {
            let poses: Vec<String> = sliver
                .vertices
                .iter()
                .map(|&v| {
                    derived
                        .space(r)
                        .and_then(|space| space.sample_pose.get(v))
                        .and_then(|&p| region.poses.get(p))
                        .map_or_else(|| "(centre)".to_owned(), |p| p.name.clone())
                })
                .collect();
            let mut hover = format!("{}\n\n{}", words::SIMPLEX, words::sliver(SLIVER_QUALITY));
            if poses.iter().any(|p| p == "(centre)") {
                hover = format!("{hover}\n\n{}", words::CENTRE);
            }
            ui.label(format!(
                "  simplex {}: quality {:.4} ({})",
                sliver.simplex,
                sliver.quality,
                poses.join(", ")
            ))
            .on_hover_text(hover);
        }
    }
    let missing = missing_mirrors(region);
    if !missing.is_empty() {
        ui.label("Poses without their mirror image on a symmetric DOF:");
        for m in missing.iter().take(8) {
            ui.horizontal_wrapped(|ui| {
                ui.label(format!(
                    "  {} across {}",
                    region.poses[m.pose].name, region.dofs[m.dof].name
                ));
                if ui.small_button("Add mirror pose").clicked() {
                    let name = format!("{}_mirror", region.poses[m.pose].name);
                    commands.push(Command::AddPose {
                        region: r,
                        stem: name,
                        values: m.mirror.clone(),
                    });
                }
            });
        }
    }
}
