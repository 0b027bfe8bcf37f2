//! The viewport without a GPU: the CPU reference deformer's triangles, shaded per vertex and sorted
//! back to front, drawn with egui's painter. Slower and without multisampling, but the same mesh.

use crate::gpu::{Camera, ViewOptions};
use crate::mesh::deform::part_primitive;
use crate::mesh::{MeshAsset, ScenePose, deform};
use egui::{Color32, Painter, Pos2, Rect, epaint::Vertex};
use glam::{Vec3, Vec4Swizzles};

/// Paints `asset` at `pose` seen by `camera` into `rect`.
pub fn paint_cpu_mesh(
    painter: Painter,
    rect: Rect,
    asset: &MeshAsset,
    pose: &ScenePose,
    camera: &Camera,
    view: &ViewOptions,
) {
    let background = Color32::from_rgb(
        linear_to_srgb(view.background[0]),
        linear_to_srgb(view.background[1]),
        linear_to_srgb(view.background[2]),
    );
    painter.rect_filled(rect, 0.0, background);
    let scene = deform(asset, pose);
    let clip_from_world = camera.clip_from_world(rect.width() / rect.height().max(1.0));
    let eye = camera.eye();
    let mut mesh = egui::Mesh::default();
    let mut triangles: Vec<(f32, [u32; 3])> = Vec::new();
    for part in &scene.parts {
        let Some(primitive) = part_primitive(asset, part.part) else {
            continue;
        };
        let base = mesh.vertices.len() as u32;
        let color = primitive.base_color;
        for (p, n) in part.positions.iter().zip(&part.normals) {
            let clip = clip_from_world * p.extend(1.0);
            let ndc = if clip.w.abs() > 1e-9 {
                clip.xyz() / clip.w
            } else {
                Vec3::ZERO
            };
            let screen = Pos2::new(
                rect.left() + (ndc.x * 0.5 + 0.5) * rect.width(),
                rect.top() + (0.5 - ndc.y * 0.5) * rect.height(),
            );
            let to_eye = (eye - *p).normalize_or_zero();
            let lambert = n.dot(to_eye).abs();
            let light = 0.18 + 0.82 * lambert;
            let shade = |c: f32| linear_to_srgb(c * light);
            mesh.vertices.push(Vertex {
                pos: screen,
                uv: egui::epaint::WHITE_UV,
                color: Color32::from_rgb(shade(color[0]), shade(color[1]), shade(color[2])),
            });
        }
        for t in primitive.indices.chunks_exact(3) {
            let [a, b, c] = [t[0] as usize, t[1] as usize, t[2] as usize];
            let (Some(pa), Some(pb), Some(pc)) = (
                part.positions.get(a),
                part.positions.get(b),
                part.positions.get(c),
            ) else {
                continue;
            };
            let depth = (eye - (*pa + *pb + *pc) / 3.0).length();
            // Skip triangles behind the camera.
            let behind = [pa, pb, pc]
                .iter()
                .all(|p| (clip_from_world * p.extend(1.0)).w <= 0.0);
            if !behind {
                triangles.push((depth, [base + t[0], base + t[1], base + t[2]]));
            }
        }
    }
    triangles.sort_by(|a, b| b.0.total_cmp(&a.0));
    for (_, t) in triangles {
        mesh.indices.extend_from_slice(&t);
    }
    painter.add(egui::Shape::mesh(mesh));
}

fn linear_to_srgb(c: f32) -> u8 {
    let c = c.clamp(0.0, 1.0);
    let s = if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    };
    (s * 255.0).round() as u8
}
