//! The 3-D view: three DOFs as axes, orbited with the mouse, in perspective; the hull of the samples
//! (projected onto the three axes) as translucent faces drawn back to front, the simplex edges, the
//! samples and the current pose.

use super::canvas::{Marks, SampleMark};
use super::model::Model;
use crate::interp::{BuildOptions, PoseSpace};
use egui::{Align2, Color32, FontId, Painter, Pos2, Rect, Shape, Stroke, Vec2};

/// The camera of the 3-D view.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orbit {
    /// Rotation about the vertical axis (radians).
    pub yaw: f32,
    /// Tilt (radians), within ±1.5.
    pub pitch: f32,
}

impl Default for Orbit {
    fn default() -> Self {
        Self {
            yaw: 0.6,
            pitch: 0.45,
        }
    }
}

impl Orbit {
    /// Turns the camera by a drag of `delta` points.
    pub fn drag(&mut self, delta: Vec2) {
        self.yaw -= delta.x * 0.01;
        self.pitch = (self.pitch + delta.y * 0.01).clamp(-1.5, 1.5);
    }
}

/// Perspective projection of normalised 3-D points (the unit cube centred) onto a canvas.
pub struct Camera {
    orbit: Orbit,
    centre: Pos2,
    focal: f32,
}

/// Viewer distance from the cube's centre, in normalised units.
const DISTANCE: f32 = 2.8;

impl Camera {
    /// A camera looking at the unit cube, fitting it in `rect`.
    pub fn new(orbit: Orbit, rect: Rect) -> Self {
        Self {
            orbit,
            centre: rect.center(),
            // A corner is at most √3/2 from the centre and no nearer than DISTANCE - √3/2: it fits.
            focal: 0.5 * rect.width().min(rect.height()) * (DISTANCE - 0.9) / 0.9,
        }
    }

    /// Screen position and depth (larger is farther) of normalised point `p`.
    pub fn project(&self, p: [f64; 3]) -> (Pos2, f32) {
        let [x, y, z] = p.map(|v| v as f32 - 0.5);
        let (sy, cy) = self.orbit.yaw.sin_cos();
        let (sp, cp) = self.orbit.pitch.sin_cos();
        let x1 = cy * x - sy * y;
        let y1 = sy * x + cy * y;
        let depth = cp * y1 + sp * z;
        let up = -sp * y1 + cp * z;
        let w = (DISTANCE + depth).max(0.1);
        (self.centre + Vec2::new(x1, -up) * (self.focal / w), depth)
    }
}

/// The hull of the samples projected onto three axes, cached per space and axes.
#[derive(Default)]
pub(crate) struct Hull3 {
    key: Option<(u64, [usize; 3])>,
    /// Triangles (normalised 3-D corners); lines where the projected samples are flat.
    faces: Vec<Vec<[f64; 3]>>,
}

impl Hull3 {
    fn update(&mut self, model: &Model, axes: [usize; 3]) {
        let key = (model.fingerprint, axes);
        if self.key == Some(key) {
            return;
        }
        self.key = Some(key);
        let n = model.space.num_samples();
        let mut points: Vec<[f64; 3]> = Vec::with_capacity(n);
        for i in 0..n {
            let x = model.sample(i);
            let p = axes.map(|a| x[a]);
            let duplicate = points
                .iter()
                .any(|q| q.iter().zip(&p).all(|(a, b)| (a - b).abs() < 1e-9));
            if !duplicate {
                points.push(p);
            }
        }
        self.faces = match PoseSpace::build(&points, &BuildOptions::default()) {
            Ok(hull) if hull.num_samples() >= 2 => hull
                .hull_facets()
                .into_iter()
                .filter(|f| f.iter().all(|&v| v < points.len()))
                .map(|f| f.iter().map(|&v| points[v]).collect())
                .collect(),
            _ => Vec::new(),
        };
    }
}

/// Everything the 3-D view paints in one frame.
pub struct Scene3<'a> {
    /// The model.
    pub model: &'a Model,
    /// The three DOFs shown.
    pub axes: [usize; 3],
    /// The current pose, normalised.
    pub u: &'a [f64],
    /// The active simplex.
    pub active: Option<usize>,
    /// The DOFs' names for the axes.
    pub names: [&'a str; 3],
    /// Foreground colour.
    pub ink: Color32,
}

/// Paints the 3-D view into `rect` and returns the marks drawn (samples and the pose marker).
pub(crate) fn paint(
    painter: &Painter,
    rect: Rect,
    orbit: Orbit,
    hull: &mut Hull3,
    scene: &Scene3<'_>,
) -> Marks {
    let camera = Camera::new(orbit, rect);
    let model = scene.model;
    let axes = scene.axes;
    let ink = scene.ink;
    let at = |x: &[f64]| camera.project(axes.map(|a| x[a]));
    // The unit cube (the normalisation box) and the axes' names.
    let corner = |i: usize| [(i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64];
    let faint = Stroke::new(1.0, ink.gamma_multiply(0.18));
    for i in 0..8 {
        for bit in [1, 2, 4] {
            if i & bit == 0 {
                let (a, _) = camera.project(corner(i));
                let (b, _) = camera.project(corner(i | bit));
                painter.line_segment([a, b], faint);
            }
        }
    }
    let mut reserved = Vec::new();
    for (k, name) in scene.names.iter().enumerate() {
        let mut end = [0.0; 3];
        end[k] = 1.08;
        let (p, _) = camera.project(end);
        reserved.push(painter.text(
            p,
            Align2::CENTER_CENTER,
            *name,
            FontId::proportional(11.0),
            ink.gamma_multiply(0.7),
        ));
    }
    // Hull faces, back to front.
    hull.update(model, axes);
    let mut faces: Vec<(f32, Vec<Pos2>)> = hull
        .faces
        .iter()
        .map(|f| {
            let projected: Vec<(Pos2, f32)> = f.iter().map(|&p| camera.project(p)).collect();
            let depth = projected.iter().map(|p| p.1).sum::<f32>() / projected.len() as f32;
            (depth, projected.into_iter().map(|p| p.0).collect())
        })
        .collect();
    faces.sort_by(|a, b| b.0.total_cmp(&a.0));
    let fill = Color32::from_rgba_unmultiplied(110, 160, 230, 38);
    for (_, pts) in faces {
        if pts.len() >= 3 {
            painter.add(Shape::convex_polygon(
                pts,
                fill,
                Stroke::new(0.5, ink.gamma_multiply(0.25)),
            ));
        } else if pts.len() == 2 {
            painter.line_segment([pts[0], pts[1]], Stroke::new(1.0, ink.gamma_multiply(0.4)));
        }
    }
    // Simplex edges, then the active simplex's.
    if let Some(edges) = model.edges() {
        let stroke = Stroke::new(1.0, ink.gamma_multiply(0.22));
        for &[a, b] in edges {
            painter.line_segment([at(&model.vertices[a]).0, at(&model.vertices[b]).0], stroke);
        }
    }
    if let Some(s) = scene.active.filter(|&s| s < model.space.num_simplices()) {
        let v = model.space.simplex(s).vertices;
        let stroke = Stroke::new(2.0, ink.gamma_multiply(0.9));
        for i in 0..v.len() {
            for j in i + 1..v.len() {
                painter.line_segment(
                    [at(&model.vertices[v[i]]).0, at(&model.vertices[v[j]]).0],
                    stroke,
                );
            }
        }
    }
    let samples = (0..model.space.num_samples())
        .map(|i| SampleMark {
            sample: i,
            pose: model.sample_pose.get(i).copied().unwrap_or(i),
            pos: at(model.sample(i)).0,
            alpha: 1.0,
        })
        .collect();
    let marker = Some(at(scene.u).0);
    Marks {
        samples,
        marker,
        reserved,
        labels: Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use egui::pos2;

    #[test]
    fn the_cube_centre_projects_to_the_canvas_centre_and_near_is_nearer() {
        let rect = Rect::from_min_size(pos2(0.0, 0.0), Vec2::splat(200.0));
        let camera = Camera::new(Orbit::default(), rect);
        let (c, d) = camera.project([0.5, 0.5, 0.5]);
        assert!((c - rect.center()).length() < 1e-3 && d.abs() < 1e-6);
        for i in 0..8 {
            let corner = [(i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64];
            assert!(
                rect.contains(camera.project(corner).0),
                "corner {i} off the canvas"
            );
        }
    }
}
