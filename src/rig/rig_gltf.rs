//! The finished rig as one glTF: the mesh, its skin and skeleton, every corrective as a morph
//! target, and optionally one clip holding the joint animation and the baked corrective weights
//! as a morph-weights channel, so any glTF player plays the rig without posespace.
//!
//! glTF morph targets act linearly, one weight each. A blend channel with in-between targets
//! (FBX) is therefore written as its targets, each with the weight Maya's in-between rule gives
//! it at every frame ([`crate::mesh::SourceInfo::expand_channels`]): a player that blends the
//! targets linearly lands where posespace's deformer does.

use super::{BakeError, Baker, ClipFrames, LoadedProject, RegionError, pose_locals};
use crate::mesh::{
    Animation, AnimationChannel, ChannelValues, ExportError, Interpolation, MeshAsset, SourceInfo,
    Transform, write_glb,
};

/// Why a rig could not be exported.
#[derive(Debug, thiserror::Error)]
pub enum RigExportError {
    /// A region's pose space could not be built.
    #[error(transparent)]
    Region(#[from] RegionError),
    /// A frame could not be baked.
    #[error(transparent)]
    Bake(#[from] BakeError),
    /// The glTF writer refused the asset.
    #[error("cannot write the glTF: {0}")]
    Export(#[from] ExportError),
}

/// What drives the exported clip.
pub struct RigClip<'a> {
    /// The clip's name in the glTF.
    pub name: String,
    /// The frames: times (seconds, from 0) and every region's DOF values per frame.
    pub frames: &'a ClipFrames,
    /// The source clip on the project mesh's nodes (from a `.glb` or `.fbx`), whose joint and
    /// shape-weight channels are kept; `None` for a DOF table (CSV), whose joint rotations are
    /// then rebuilt from the DOF values at every frame.
    pub source: Option<&'a Animation>,
}

/// The baked clip of one export: the weights per frame, as `posespace bake` writes them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BakedWeights {
    /// The baker's shapes (`mesh/target`), the columns.
    pub shapes: Vec<String>,
    /// Row-major, one row per frame.
    pub weights: Vec<f64>,
}

/// The rig of `loaded` as a glTF asset, with `clip` baked into its one animation. Meshes
/// without triangles are left out (glTF requires a primitive per mesh).
pub fn rig_asset(
    loaded: &LoadedProject,
    clip: Option<RigClip<'_>>,
) -> Result<(MeshAsset, Option<BakedWeights>), RigExportError> {
    let source = &loaded.asset;
    let mut asset = source.clone();
    asset.animations.clear();
    let mut baked = None;
    if let Some(clip) = clip {
        let mut baker = Baker::new(&loaded.project)?;
        let width = baker.width();
        let shapes = baker.shapes().to_vec();
        let frame_count = clip.frames.times.len();
        let mut weights = vec![0.0; frame_count * shapes.len()];
        for f in 0..frame_count {
            let values = clip
                .frames
                .values
                .get(f * width..(f + 1) * width)
                .unwrap_or(&[]);
            let row = &mut weights[f * shapes.len()..(f + 1) * shapes.len()];
            baker.bake_frame(f, values, row)?;
        }
        let times: Vec<f32> = clip.frames.times.iter().map(|&t| t as f32).collect();
        let mut channels: Vec<AnimationChannel> = match clip.source {
            Some(animation) => animation
                .channels
                .iter()
                .filter(|c| !matches!(c.values, ChannelValues::Weights(_)))
                .cloned()
                .collect(),
            None => joint_channels(loaded, clip.frames, width, &times),
        };
        channels.extend(weight_channels(
            source,
            clip.source,
            &shapes,
            &weights,
            &times,
        ));
        asset.animations.push(Animation {
            name: clip.name,
            channels,
        });
        baked = Some(BakedWeights { shapes, weights });
    }
    flatten_channels(&mut asset);
    drop_empty_meshes(&mut asset);
    Ok((asset, baked))
}

/// [`rig_asset`] written as `.glb` bytes.
pub fn rig_glb(
    loaded: &LoadedProject,
    clip: Option<RigClip<'_>>,
) -> Result<(Vec<u8>, Option<BakedWeights>), RigExportError> {
    let (asset, baked) = rig_asset(loaded, clip)?;
    Ok((write_glb(&asset)?, baked))
}

/// Rotation channels of the DOF joints, rebuilt from the DOF values of every frame.
fn joint_channels(
    loaded: &LoadedProject,
    frames: &ClipFrames,
    width: usize,
    times: &[f32],
) -> Vec<AnimationChannel> {
    let project = &loaded.project;
    let asset = &loaded.asset;
    let mut per_frame: Vec<Vec<Transform>> = Vec::with_capacity(times.len());
    for f in 0..times.len() {
        let row = frames.values.get(f * width..(f + 1) * width).unwrap_or(&[]);
        let mut offset = 0;
        let values: Vec<Vec<f64>> = project
            .regions
            .iter()
            .map(|r| {
                let end = (offset + r.dofs.len()).min(row.len());
                let v = row.get(offset..end).unwrap_or(&[]).to_vec();
                offset = end;
                v
            })
            .collect();
        per_frame.push(pose_locals(asset, project, &values));
    }
    let rest = asset.rest_locals();
    let mut channels = Vec::new();
    for (node, rest) in rest.iter().enumerate() {
        let rotations: Vec<_> = per_frame
            .iter()
            .map(|locals| locals.get(node).map_or(rest.rotation, |l| l.rotation))
            .collect();
        if rotations.iter().any(|q| *q != rest.rotation) {
            channels.push(AnimationChannel {
                node,
                interpolation: Interpolation::Linear,
                times: times.to_vec(),
                values: ChannelValues::Rotation(rotations),
            });
        }
    }
    channels
}

/// One morph-weights channel per instance node of every mesh with targets: the rest weights
/// (or the source clip's), the baked weights on the shapes the project drives, and in-between
/// channels spread over their targets.
fn weight_channels(
    asset: &MeshAsset,
    source: Option<&Animation>,
    shapes: &[String],
    baked: &[f64],
    times: &[f32],
) -> Vec<AnimationChannel> {
    let all = asset.shapes();
    let column: Vec<Option<usize>> = all
        .iter()
        .map(|s| shapes.iter().position(|name| *name == s.name))
        .collect();
    let mut channels = Vec::new();
    for instance in &asset.instances {
        let Some(mesh) = asset.meshes.get(instance.mesh) else {
            continue;
        };
        let width = mesh
            .primitives
            .iter()
            .map(|p| p.targets.len())
            .max()
            .unwrap_or(0);
        if width == 0 || mesh.primitives.is_empty() {
            continue;
        }
        let rest = instance.weights.as_ref().unwrap_or(&mesh.default_weights);
        let mut values = Vec::with_capacity(width * times.len());
        for (f, &t) in times.iter().enumerate() {
            let mut row: Vec<f32> = (0..width)
                .map(|k| rest.get(k).copied().unwrap_or(0.0))
                .collect();
            if let Some(sampled) = source.and_then(|c| c.sample_weights(instance.node, t)) {
                for (slot, w) in row.iter_mut().zip(sampled) {
                    *slot = w;
                }
            }
            for (s, shape) in all.iter().enumerate() {
                if shape.mesh != instance.mesh {
                    continue;
                }
                if let (Some(Some(c)), Some(slot)) = (column.get(s), row.get_mut(shape.target))
                    && let Some(&w) = baked.get(f * shapes.len() + c)
                {
                    *slot = w as f32;
                }
            }
            asset.source.expand_channels(instance.mesh, &mut row);
            values.extend(row);
        }
        channels.push(AnimationChannel {
            node: instance.node,
            interpolation: Interpolation::Linear,
            times: times.to_vec(),
            values: ChannelValues::Weights(values),
        });
    }
    channels
}

/// Spreads in-between channels of the rest weights over their targets and forgets the channels:
/// in glTF every target is a plain one.
fn flatten_channels(asset: &mut MeshAsset) {
    let source = std::mem::take(&mut asset.source);
    for (m, mesh) in asset.meshes.iter_mut().enumerate() {
        source.expand_channels(m, &mut mesh.default_weights);
    }
    for instance in &mut asset.instances {
        if let Some(weights) = &mut instance.weights {
            source.expand_channels(instance.mesh, weights);
        }
    }
    asset.source = SourceInfo::default();
}

/// Removes meshes without primitives, and their instances.
fn drop_empty_meshes(asset: &mut MeshAsset) {
    let mut new_index = Vec::with_capacity(asset.meshes.len());
    let mut next = 0;
    for mesh in &asset.meshes {
        if mesh.primitives.is_empty() {
            new_index.push(None);
        } else {
            new_index.push(Some(next));
            next += 1;
        }
    }
    asset.meshes.retain(|m| !m.primitives.is_empty());
    asset.instances.retain_mut(
        |instance| match new_index.get(instance.mesh).copied().flatten() {
            Some(m) => {
                instance.mesh = m;
                true
            }
            None => false,
        },
    );
}
