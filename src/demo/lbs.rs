//! A small f64 linear-blend skinner for the demo's figures and corrective extraction.
//!
//! Kept private to the demo (the renderer has its own): it skins the asset's stored f32 data
//! in f64, so measured errors are the method's and not the arithmetic's.

use glam::{DMat3, DMat4, DVec3};

use crate::mesh::{Primitive, Skin, SkinAttributes};

/// The blended skinning matrix `M(v) = Σ wⱼ Tⱼ` of every vertex.
pub(crate) fn blend_matrices(
    skin: &Skin,
    attributes: &SkinAttributes,
    world: &[DMat4],
) -> Vec<DMat4> {
    let joints: Vec<DMat4> = skin
        .joints
        .iter()
        .enumerate()
        .map(|(slot, &node)| {
            let world_from_joint = world.get(node).copied().unwrap_or(DMat4::IDENTITY);
            let bind = skin
                .inverse_bind_matrices
                .get(slot)
                .map_or(DMat4::IDENTITY, |m| m.as_dmat4());
            world_from_joint * bind
        })
        .collect();
    attributes
        .joints
        .iter()
        .zip(&attributes.weights)
        .map(|(js, ws)| {
            let mut m = DMat4::ZERO;
            for (&j, &w) in js.iter().zip(ws) {
                if w != 0.0
                    && let Some(joint) = joints.get(usize::from(j))
                {
                    m += *joint * f64::from(w);
                }
            }
            m
        })
        .collect()
}

/// Rest positions of `primitive` plus `Σ shape_weights[t] · targets[t]`, in f64.
pub(crate) fn morphed_rest(primitive: &Primitive, shape_weights: &[f64]) -> Vec<DVec3> {
    let mut out: Vec<DVec3> = primitive.positions.iter().map(|p| p.as_dvec3()).collect();
    for (target, &w) in primitive.targets.iter().zip(shape_weights) {
        if w == 0.0 {
            continue;
        }
        for (p, d) in out.iter_mut().zip(&target.position_deltas) {
            *p += d.as_dvec3() * w;
        }
    }
    out
}

/// Skins `rest` (one point per vertex) with the blended matrices.
pub(crate) fn skin_points(matrices: &[DMat4], rest: &[DVec3]) -> Vec<DVec3> {
    matrices
        .iter()
        .zip(rest)
        .map(|(m, &p)| m.transform_point3(p))
        .collect()
}

/// The linear part `L(v)` of a blended matrix.
pub(crate) fn linear_part(m: &DMat4) -> DMat3 {
    DMat3::from_mat4(*m)
}
