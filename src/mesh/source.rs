//! What an asset keeps of the file it came from beyond glTF's model: units and axes, the map
//! from imported vertices back to the file's control points, and blend-shape channels with
//! in-between targets (FBX). A glTF import leaves all of it empty.

use glam::Mat4;

/// Facts about the source file that the glTF model has no place for.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SourceInfo {
    /// Metres per file unit as the file states it (FBX `UnitScaleFactor`), when it states one.
    pub unit_meters: Option<f64>,
    /// The file's up axis as written (`"+Y"`, `"+Z"`, ...), when it states one.
    pub up_axis: Option<String>,
    /// Takes posespace's world space (metres, +Y up) back to the file's own units and axes; the
    /// identity for glTF. The OBJ frames Maya and Blender export are in that space.
    pub file_from_world: Option<Mat4>,
    /// Per mesh: how its vertices map back to the file's control points (empty for glTF).
    pub control_points: Vec<ControlPointMap>,
    /// Blend-shape channels whose shape is more than one target (in-betweens), or whose one
    /// target is full at a weight other than 1.
    pub channels: Vec<ShapeChannel>,
}

/// How one mesh's vertices map back to the file's control points (FBX vertices), so a mesh can
/// be written in the file's own vertex order (as Maya and Blender write OBJ).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ControlPointMap {
    /// Index into [`crate::mesh::MeshAsset::meshes`].
    pub mesh: usize,
    /// The number of control points.
    pub count: usize,
    /// Per primitive, the control point of each vertex (each `< count`).
    pub vertex_control_points: Vec<Vec<u32>>,
    /// The file's polygons as control-point indices, in file order.
    pub polygons: Vec<Vec<u32>>,
}

/// A blend-shape channel: one shape driven by one weight, made of several targets that are
/// each full at their own channel weight (Maya's in-betweens).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ShapeChannel {
    /// Index into [`crate::mesh::MeshAsset::meshes`].
    pub mesh: usize,
    /// The target whose weight is the channel weight; the only one [`crate::mesh::MeshAsset::shapes`]
    /// lists.
    pub shape_target: usize,
    /// `(target, full weight)` of every target of the channel, by ascending full weight,
    /// `shape_target` included.
    pub keys: Vec<(usize, f32)>,
}

impl SourceInfo {
    /// Whether target `target` of mesh `mesh` is an in-between that only its channel drives.
    pub fn is_inbetween(&self, mesh: usize, target: usize) -> bool {
        self.channels.iter().any(|c| {
            c.mesh == mesh && c.shape_target != target && c.keys.iter().any(|k| k.0 == target)
        })
    }

    /// Turns per-target weights of mesh `mesh`, where each channel's shape target holds the
    /// channel weight, into the weights of every target of the channel (see [`key_weights`]).
    pub fn expand_channels(&self, mesh: usize, weights: &mut [f32]) {
        for channel in self.channels.iter().filter(|c| c.mesh == mesh) {
            let x = weights.get(channel.shape_target).copied().unwrap_or(0.0);
            let full: Vec<f32> = channel.keys.iter().map(|k| k.1).collect();
            let effective = key_weights(&full, x);
            for (&(target, _), w) in channel.keys.iter().zip(effective) {
                if let Some(slot) = weights.get_mut(target) {
                    *slot = w;
                }
            }
        }
    }
}

/// The weight of each target of a channel at channel weight `x`, given the targets' full weights
/// in ascending order: linear between the two neighbouring targets (with the base, delta 0, as a
/// target full at 0), and extrapolated from the last segment past either end. This is Maya's
/// in-between rule as ufbx implements it (targets with negative full weights serve `x < 0`).
pub fn key_weights(full: &[f32], x: f32) -> Vec<f32> {
    let mut out = vec![0.0; full.len()];
    if full.is_empty() || !x.is_finite() {
        return out;
    }
    // `None` is the base (full at 0).
    let full_at = |k: Option<usize>| k.and_then(|k| full.get(k).copied()).unwrap_or(0.0);
    let last_negative = full.iter().rposition(|&w| w < 0.0);
    let (mut prev, mut next): (Option<usize>, Option<usize>) = (None, None);
    if x > 0.0 {
        if let Some(n) = last_negative {
            prev = Some(n);
        }
        let first = last_negative.map_or(0, |n| n + 1);
        for i in first..full.len() {
            prev = next;
            next = Some(i);
            if full[i] > x {
                break;
            }
        }
    } else {
        let start = last_negative.map_or(0, |n| n + 1);
        if start < full.len() {
            prev = Some(start);
        }
        if let Some(n) = last_negative {
            for i in (0..=n).rev() {
                prev = next;
                next = Some(i);
                if full[i] < x {
                    break;
                }
            }
        }
    }
    let delta = full_at(next) - full_at(prev);
    if delta != 0.0 {
        let t = (x - full_at(prev)) / delta;
        if let Some(p) = prev {
            out[p] = 1.0 - t;
        }
        if let Some(n) = next {
            out[n] = t;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: &[f32], b: &[f32]) -> bool {
        a.len() == b.len() && a.iter().zip(b).all(|(a, b)| (a - b).abs() < 1e-6)
    }

    #[test]
    fn single_target_is_linear_and_extrapolates() {
        assert!(close(&key_weights(&[1.0], 0.25), &[0.25]));
        assert!(close(&key_weights(&[1.0], 1.5), &[1.5]));
        assert!(close(&key_weights(&[1.0], -0.5), &[-0.5]));
        assert!(close(&key_weights(&[1.0], 0.0), &[0.0]));
    }

    #[test]
    fn inbetweens_interpolate_between_neighbours() {
        let full = [0.25, 0.5, 1.0];
        assert!(close(&key_weights(&full, 0.125), &[0.5, 0.0, 0.0]));
        assert!(close(&key_weights(&full, 0.25), &[1.0, 0.0, 0.0]));
        assert!(close(&key_weights(&full, 0.375), &[0.5, 0.5, 0.0]));
        assert!(close(&key_weights(&full, 0.75), &[0.0, 0.5, 0.5]));
        assert!(close(&key_weights(&full, 1.0), &[0.0, 0.0, 1.0]));
        // Past the end: the last segment, extrapolated.
        assert!(close(&key_weights(&full, 1.5), &[0.0, -1.0, 2.0]));
        // Below zero without negative targets: from the base through the first target.
        assert!(close(&key_weights(&full, -0.25), &[-1.0, 0.0, 0.0]));
    }

    #[test]
    fn expand_channels_writes_every_key() {
        let info = SourceInfo {
            channels: vec![ShapeChannel {
                mesh: 0,
                shape_target: 2,
                keys: vec![(1, 0.5), (2, 1.0)],
            }],
            ..SourceInfo::default()
        };
        let mut weights = [0.7, 0.0, 0.75];
        info.expand_channels(0, &mut weights);
        assert!(close(&weights, &[0.7, 0.5, 0.5]));
        assert!(info.is_inbetween(0, 1));
        assert!(!info.is_inbetween(0, 2));
        assert!(!info.is_inbetween(1, 1));
        let mut other = [0.3, 0.0, 0.0];
        info.expand_channels(1, &mut other);
        assert_eq!(other, [0.3, 0.0, 0.0]);
    }

    #[test]
    fn nan_and_empty_are_zero() {
        assert!(key_weights(&[], 0.5).is_empty());
        assert_eq!(key_weights(&[0.5, 1.0], f32::NAN), [0.0, 0.0]);
    }
}
