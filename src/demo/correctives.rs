//! Corrective shapes from the reference deformer ("invert shape").
//!
//! At a sample pose LBS puts rest vertex `v` at `M(v)·v`; the reference puts it at `p_ref`.
//! The rest-space offset that makes LBS land on the reference is
//! `δ = L(v)⁻¹ · (p_ref − M(v)·v)`, `L` the linear part of `M(v)`. Normal deltas carry the
//! reference mesh's normals back the way normals transform: a posed normal is
//! `L⁻ᵀ · n_rest`, so the rest normal that skins to `n_ref` is `normalize(Lᵀ · n_ref)`, and
//! the delta is that minus the rest normal. Offsets below a micrometre (normals: 1e-5) are
//! stored as exact zeros, so a shape is non-zero only where the joints need it.

use glam::{DMat4, DVec3, Vec3};

use super::lbs::{blend_matrices, linear_part, skin_points};
use crate::mesh::{MorphTarget, Primitive, Skin, area_weighted_normals};

/// Position offsets shorter than this (metres) are stored as zero.
pub(crate) const POSITION_EPSILON: f64 = 1e-6;
/// Normal offsets shorter than this are stored as zero.
pub(crate) const NORMAL_EPSILON: f64 = 1e-5;

/// The corrective of one sample pose: `reference` are the reference's world positions there,
/// `world` the skeleton's world matrices.
pub(crate) fn corrective(
    primitive: &Primitive,
    skin: &Skin,
    world: &[DMat4],
    reference: &[DVec3],
) -> MorphTarget {
    let Some(attributes) = &primitive.skin else {
        return MorphTarget::default();
    };
    let matrices = blend_matrices(skin, attributes, world);
    let rest: Vec<DVec3> = primitive.positions.iter().map(|p| p.as_dvec3()).collect();
    let skinned = skin_points(&matrices, &rest);
    let reference_f32: Vec<Vec3> = reference.iter().map(|p| p.as_vec3()).collect();
    let reference_normals = area_weighted_normals(&reference_f32, &primitive.indices);
    let mut position_deltas = Vec::with_capacity(rest.len());
    let mut normal_deltas = Vec::with_capacity(rest.len());
    for (i, m) in matrices.iter().enumerate() {
        let linear = linear_part(m);
        let inverse = if linear.determinant().abs() > 1e-12 {
            linear.inverse()
        } else {
            glam::DMat3::IDENTITY
        };
        let delta = inverse * (reference[i] - skinned[i]);
        position_deltas.push(if delta.length() < POSITION_EPSILON {
            Vec3::ZERO
        } else {
            delta.as_vec3()
        });
        let carried = (linear.transpose() * reference_normals[i].as_dvec3())
            .try_normalize()
            .unwrap_or(DVec3::Z);
        let normal_delta = carried - primitive.normals[i].as_dvec3();
        normal_deltas.push(if normal_delta.length() < NORMAL_EPSILON {
            Vec3::ZERO
        } else {
            normal_delta.as_vec3()
        });
    }
    MorphTarget {
        position_deltas,
        normal_deltas: Some(normal_deltas),
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::super::{SAMPLE_POSES, build_demo, rig::PoseFrames};
    use super::*;

    #[test]
    fn corrected_normals_skin_to_the_reference_normals() {
        let demo = build_demo();
        let primitive = &demo.asset.meshes[0].primitives[0];
        let attributes = primitive.skin.as_ref().unwrap();
        for (t, (name, values)) in SAMPLE_POSES.iter().skip(1).enumerate() {
            let frames = PoseFrames::new(&demo.asset.nodes, values);
            let matrices = blend_matrices(&demo.asset.skins[0], attributes, &frames.world);
            let reference = demo.reference_positions(values);
            let expected = area_weighted_normals(&reference, &primitive.indices);
            let deltas = primitive.targets[t].normal_deltas.as_ref().unwrap();
            let mut worst = 0.0f64;
            for (i, m) in matrices.iter().enumerate() {
                let rest = (primitive.normals[i] + deltas[i]).as_dvec3();
                let skinned = (linear_part(m).inverse().transpose() * rest).normalize();
                worst = worst.max(skinned.angle_between(expected[i].as_dvec3()));
            }
            assert!(worst < 1e-3, "{name}: {worst} rad");
        }
    }
}
