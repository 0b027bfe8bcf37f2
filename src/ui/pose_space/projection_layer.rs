//! Projection mode's picture: every simplex edge projected onto the two axes, and the active simplex
//! filled with its vertices' colours (a fan from its centre), with a dashed line from a pose outside the
//! hull to the hull point whose weights it takes.

use super::model::Model;
use super::plane::PlaneFrame;
use crate::interp::Extrapolation;
use egui::{Color32, Mesh, Painter, Pos2, Shape, Stroke};

/// Projects normalised point `x` onto the canvas.
fn project(frame: &PlaneFrame, x: &[f64], axes: [usize; 2]) -> Pos2 {
    frame.screen_pos([x[axes[0]], x[axes[1]]])
}

/// The convex hull of `points` (indices into it, counter-clockwise on screen), by the monotone chain.
pub fn convex_hull(points: &[Pos2]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| {
        points[a]
            .x
            .total_cmp(&points[b].x)
            .then(points[a].y.total_cmp(&points[b].y))
    });
    if order.len() < 3 {
        return order;
    }
    let cross = |o: Pos2, a: Pos2, b: Pos2| (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
    let mut hull: Vec<usize> = Vec::with_capacity(2 * order.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &usize>> = if pass == 0 {
            Box::new(order.iter())
        } else {
            Box::new(order.iter().rev())
        };
        for &i in iter {
            while hull.len() >= start + 2
                && cross(
                    points[hull[hull.len() - 2]],
                    points[hull[hull.len() - 1]],
                    points[i],
                ) <= 0.0
            {
                hull.pop();
            }
            hull.push(i);
        }
        hull.pop();
    }
    hull
}

/// Paints the projected edges (all of them, or only the active simplex's when there are too many) and
/// the active simplex.
pub fn paint(
    painter: &Painter,
    frame: &PlaneFrame,
    model: &Model,
    axes: [usize; 2],
    active: Option<usize>,
    ink: Color32,
) {
    let p = |v: usize| project(frame, &model.vertices[v], axes);
    if let Some(edges) = model.edges() {
        let stroke = Stroke::new(1.0, ink.gamma_multiply(0.28));
        for &[a, b] in edges {
            painter.line_segment([p(a), p(b)], stroke);
        }
    }
    let Some(s) = active.filter(|&s| s < model.space.num_simplices()) else {
        return;
    };
    let vertices = model.space.simplex(s).vertices;
    let points: Vec<Pos2> = vertices.iter().map(|&v| p(v)).collect();
    let hull = convex_hull(&points);
    if hull.len() >= 3 {
        let mut mesh = Mesh::default();
        let alpha = 0.45;
        let centre = hull
            .iter()
            .fold(egui::Vec2::ZERO, |acc, &i| acc + points[i].to_vec2())
            / hull.len() as f32;
        let centre_color = super::colors::blend(
            &hull
                .iter()
                .map(|&i| (model.vertex_colors[vertices[i]], 1.0))
                .collect::<Vec<_>>(),
        );
        mesh.colored_vertex(centre.to_pos2(), centre_color.gamma_multiply(alpha));
        for &i in &hull {
            mesh.colored_vertex(
                points[i],
                model.vertex_colors[vertices[i]].gamma_multiply(alpha),
            );
        }
        let m = hull.len() as u32;
        for j in 0..m {
            mesh.add_triangle(0, 1 + j, 1 + (j + 1) % m);
        }
        painter.add(Shape::mesh(mesh));
    }
    let stroke = Stroke::new(1.5, ink.gamma_multiply(0.9));
    for i in 0..points.len() {
        for j in i + 1..points.len() {
            painter.line_segment([points[i], points[j]], stroke);
        }
    }
}

/// For a pose outside the hull: a dashed line from its marker to the point whose weights it takes
/// (the weighted mean of the samples: the nearest hull point under clamp, the exit point under radial;
/// nothing under fade, whose weights blend towards the rest pose instead).
pub fn paint_extrapolation(
    painter: &Painter,
    frame: &PlaneFrame,
    model: &Model,
    axes: [usize; 2],
    marker: Pos2,
    weights: &[(usize, f64)],
) {
    if matches!(model.space.extrapolation(), Extrapolation::Fade { .. }) || weights.is_empty() {
        return;
    }
    let mut at = [0.0; 2];
    for &(sample, w) in weights {
        let x = model.sample(sample);
        at[0] += w * x[axes[0]];
        at[1] += w * x[axes[1]];
    }
    let target = frame.screen_pos(at);
    painter.extend(Shape::dashed_line(
        &[marker, target],
        Stroke::new(1.5, Color32::from_rgb(255, 150, 40)),
        5.0,
        4.0,
    ));
    painter.circle_filled(target, 3.0, Color32::from_rgb(255, 150, 40));
}

#[cfg(test)]
mod tests {
    use super::*;
    use egui::pos2;

    #[test]
    fn the_hull_of_a_square_and_its_centre_is_the_square() {
        let pts = [
            pos2(0.0, 0.0),
            pos2(1.0, 0.0),
            pos2(0.5, 0.5),
            pos2(1.0, 1.0),
            pos2(0.0, 1.0),
        ];
        let mut hull = convex_hull(&pts);
        hull.sort_unstable();
        assert_eq!(hull, vec![0, 1, 3, 4]);
    }
}
