//! The human-readable form of an inspect report: aligned, compact, one fact per line.

use super::InspectReport;
use super::mesh_report::MeshReport;
use super::project_report::{PointEntry, RegionReport};
use crate::rig::ExtrapolationSetting;
use std::fmt::Write as _;

/// Width of the key column of `key  value` lines.
const KEY: usize = 12;

/// Width of the key column inside a region block (indent included).
const REGION_KEY: usize = 17;

/// Renders `report` as text (ends with a newline).
pub fn render(report: &InspectReport) -> String {
    let mut out = String::new();
    let file = if report.builtin {
        format!("{} (built in)", report.file)
    } else {
        report.file.clone()
    };
    line(&mut out, "file", &file);
    line(&mut out, "kind", report.kind);
    match &report.project {
        Some(project) => {
            line(&mut out, "mesh", &report.mesh.file);
            mesh_summary(&mut out, &report.mesh);
            line(&mut out, "regions", &project.regions.len().to_string());
            for region in &project.regions {
                region_block(&mut out, region);
            }
        }
        None => {
            mesh_summary(&mut out, &report.mesh);
            mesh_details(&mut out, &report.mesh);
        }
    }
    out
}

fn line(out: &mut String, key: &str, value: &str) {
    let _ = writeln!(out, "{key:<KEY$}{value}");
}

fn plural(n: usize, one: &str) -> String {
    count(n, one, &format!("{one}s"))
}

fn count(n: usize, one: &str, many: &str) -> String {
    if n == 1 {
        format!("{n} {one}")
    } else {
        format!("{n} {many}")
    }
}

/// A compact decimal: at most `digits` after the point, trailing zeros dropped.
fn num(value: f64, digits: usize) -> String {
    let text = format!("{value:.digits$}");
    let text = if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        text
    };
    if text == "-0" { "0".into() } else { text }
}

fn percent(fraction: f64) -> String {
    format!("{} %", num(100.0 * fraction, 2))
}

fn mesh_summary(out: &mut String, mesh: &MeshReport) {
    let t = &mesh.totals;
    line(out, "nodes", &mesh.nodes.to_string());
    line(
        out,
        "meshes",
        &format!(
            "{} ({}, {}, {})",
            t.meshes,
            plural(t.primitives, "primitive"),
            count(t.vertices, "vertex", "vertices"),
            plural(t.triangles, "triangle")
        ),
    );
    line(out, "shapes", &t.shapes.to_string());
    if let Some(units) = &mesh.units {
        line(
            out,
            "units",
            &format!(
                "{} m per file unit, {} up (converted to metres, +Y up)",
                num(units.unit_meters, 6),
                units.up_axis
            ),
        );
    }
    let skins: Vec<String> = mesh
        .skins
        .iter()
        .map(|s| format!("{} ({})", s.name, plural(s.joints, "joint")))
        .collect();
    line(out, "skins", &list(mesh.skins.len(), &skins));
    let clips: Vec<String> = mesh.animations.iter().map(|a| a.name.clone()).collect();
    line(out, "animations", &list(clips.len(), &clips));
    let i = &mesh.import;
    let mut notes = vec![
        plural(i.warnings.len(), "warning"),
        format!(
            "{} normalized",
            plural(i.normalized_skin_weights, "skin weight")
        ),
    ];
    for (n, what) in [
        (i.generated_normals, "with generated normals"),
        (i.converted_primitives, "converted to triangle lists"),
        (i.skipped_primitives, "skipped"),
    ] {
        if n > 0 {
            notes.push(format!("{} {what}", plural(n, "primitive")));
        }
    }
    if i.clamped_joint_indices > 0 {
        notes.push(format!(
            "{} clamped",
            plural(i.clamped_joint_indices, "joint index")
        ));
    }
    line(out, "import", &notes.join(", "));
}

fn list(n: usize, items: &[String]) -> String {
    if items.is_empty() {
        n.to_string()
    } else {
        format!("{n}: {}", items.join(", "))
    }
}

fn mesh_details(out: &mut String, mesh: &MeshReport) {
    for m in &mesh.meshes {
        let _ = writeln!(out, "\nmesh {}", m.name);
        let mut rows = vec![cells(&[
            "primitive",
            "vertices",
            "triangles",
            "normals",
            "skinned",
        ])];
        for (p, prim) in m.primitives.iter().enumerate() {
            rows.push(vec![
                p.to_string(),
                prim.vertices.to_string(),
                prim.triangles.to_string(),
                prim.normals.to_owned(),
                if prim.skinned { "yes" } else { "no" }.to_owned(),
            ]);
        }
        table(out, 2, &rows);
        if !m.targets.is_empty() {
            let mut rows = vec![cells(&["shape", "default", "position L1", "moves"])];
            for t in &m.targets {
                rows.push(vec![
                    t.shape.clone(),
                    num(t.default_weight, 4),
                    num(t.position_l1, 6),
                    count(t.nonzero_vertices, "vertex", "vertices"),
                ]);
            }
            table(out, 2, &rows);
        }
    }
    if !mesh.skins.is_empty() {
        out.push_str("\nskins\n");
        let rows: Vec<Vec<String>> = mesh
            .skins
            .iter()
            .map(|s| vec![s.name.clone(), plural(s.joints, "joint")])
            .collect();
        table(out, 2, &rows);
    }
    if !mesh.animations.is_empty() {
        out.push_str("\nanimations\n");
        let rows: Vec<Vec<String>> = mesh
            .animations
            .iter()
            .map(|a| {
                vec![
                    a.name.clone(),
                    format!("{} s", num(a.duration, 3)),
                    plural(a.channels, "channel"),
                ]
            })
            .collect();
        table(out, 2, &rows);
    }
    if !mesh.import.warnings.is_empty() {
        out.push_str("\nwarnings\n");
        for w in &mesh.import.warnings {
            let _ = writeln!(out, "  {w}");
        }
    }
}

fn region_block(out: &mut String, region: &RegionReport) {
    let _ = writeln!(out, "\nregion {}", region.name);
    out.push_str("  dofs\n");
    let mut rows = vec![cells(&[
        "name", "joint", "channel", "min", "max", "default", "range",
    ])];
    for d in &region.dofs {
        rows.push(vec![
            d.name.clone(),
            d.joint.clone(),
            d.channel.to_owned(),
            num(d.min, 6),
            num(d.max, 6),
            num(d.default, 6),
            format!("{}..{}", num(d.range[0], 6), num(d.range[1], 6)),
        ]);
    }
    table(out, 4, &rows);
    out.push_str("  poses\n");
    let mut header = vec!["name".to_owned()];
    header.extend(region.dofs.iter().map(|d| d.name.clone()));
    header.push("shape".into());
    let mut rows = vec![header];
    for p in &region.poses {
        let mut row = vec![p.name.clone()];
        row.extend(p.values.iter().map(|&v| num(v, 6)));
        let mut shape = p.shape.clone().unwrap_or_else(|| "-".into());
        if region.rest_pose.as_deref() == Some(p.name.as_str()) {
            shape.push_str(" (rest)");
        }
        if !p.enabled {
            shape.push_str(" (disabled)");
        }
        row.push(shape);
        rows.push(row);
    }
    table(out, 4, &rows);
    let extrapolation = match region.extrapolation {
        ExtrapolationSetting::Clamp => "clamp".to_owned(),
        ExtrapolationSetting::Fade { radius } => format!("fade, radius {}", num(radius, 6)),
        ExtrapolationSetting::Radial => "radial".to_owned(),
    };
    let pad = |out: &mut String, key: &str, value: &str| {
        let _ = writeln!(out, "  {key:<w$}{value}", w = REGION_KEY - 2);
    };
    pad(out, "extrapolation", &extrapolation);
    if let Some(error) = &region.error {
        pad(out, "error", error);
    }
    if let Some(s) = &region.space {
        pad(
            out,
            "space",
            &format!(
                "{}, rank {}, {}, {} ({} co-spherical, {}{}), {}",
                plural(s.samples, "sample"),
                s.rank,
                count(s.simplices, "simplex", "simplices"),
                plural(s.cells, "Delaunay cell"),
                s.cospherical_cells,
                count(s.virtual_vertices, "virtual vertex", "virtual vertices"),
                if s.symmetric {
                    ""
                } else {
                    ", not split symmetrically"
                },
                plural(s.hull_facets, "hull facet"),
            ),
        );
    }
    if let Some(c) = &region.coverage {
        pad(
            out,
            "coverage",
            &format!(
                "{} of the DOF box (95 % CI {} to {}; {} Monte Carlo samples, seed {}), mean distance {}",
                percent(c.fraction),
                percent(c.ci95[0]),
                percent(c.ci95[1]),
                c.samples,
                c.seed,
                num(c.mean_distance, 4)
            ),
        );
        pad(out, "worst", &point(region, &c.worst));
    }
    if let Some(n) = &region.next_pose {
        pad(
            out,
            "next pose",
            &format!(
                "{}, adds {} coverage",
                point(
                    region,
                    &PointEntry {
                        values: n.values.clone(),
                        normalized: n.normalized.clone(),
                        distance: n.distance,
                    }
                ),
                percent(n.added_coverage)
            ),
        );
    }
}

fn point(region: &RegionReport, p: &PointEntry) -> String {
    let values: Vec<String> = region
        .dofs
        .iter()
        .zip(&p.values)
        .map(|(d, &v)| format!("{} {}", d.name, num(v, 4)))
        .collect();
    format!("{}, distance {}", values.join(", "), num(p.distance, 4))
}

fn cells(texts: &[&str]) -> Vec<String> {
    texts.iter().map(|t| (*t).to_owned()).collect()
}

/// Writes `rows` as columns separated by two spaces, numbers right-aligned, text left-aligned.
fn table(out: &mut String, indent: usize, rows: &[Vec<String>]) {
    let columns = rows.iter().map(Vec::len).max().unwrap_or(0);
    let widths: Vec<usize> = (0..columns)
        .map(|c| {
            rows.iter()
                .filter_map(|r| r.get(c))
                .map(|t| t.chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    for row in rows {
        let mut text = " ".repeat(indent);
        for (c, cell) in row.iter().enumerate() {
            let w = widths[c];
            if c > 0 {
                text.push_str("  ");
            }
            // Padded by hand: `format!`'s width is a u16, so `{cell:<w$}` panics for a column of
            // 65,535 characters or more.
            let pad = w.saturating_sub(cell.chars().count());
            if c > 0 && cell.parse::<f64>().is_ok() {
                text.extend(std::iter::repeat_n(' ', pad));
                text.push_str(cell);
            } else {
                text.push_str(cell);
                text.extend(std::iter::repeat_n(' ', pad));
            }
        }
        out.push_str(text.trim_end());
        out.push('\n');
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_table_with_a_cell_of_70000_characters_is_laid_out_without_panicking() {
        // Issue 13, case 1: `{cell:<w$}` panicked ("Formatting argument out of range") from 65,535 on.
        let long = "n".repeat(70_000);
        let rows = vec![
            vec![long.clone(), "1.5".to_owned()],
            vec!["short".to_owned(), "22.25".to_owned()],
        ];
        let mut out = String::new();
        table(&mut out, 2, &rows);
        let lines: Vec<&str> = out.lines().collect();
        assert_eq!(lines.len(), 2);
        assert_eq!(lines[0], format!("  {long}    1.5"));
        assert_eq!(
            lines[1],
            format!("  short{}  22.25", " ".repeat(70_000 - 5))
        );
    }
}
