//! FBX animation stacks into clips, sampled at every frame of the file's frame rate.
//!
//! ufbx evaluates each node's full local transform at each frame (curves, pivots, pre/post
//! rotation, scale helpers), so a clip is exact at every frame and linear (slerp) between
//! frames. Blend-channel weights are sampled the same way into a morph-weights channel.

use glam::{Quat, Vec3};

use super::geometry::Built;
use super::scene::{NodeIndex, transform};
use crate::mesh::error::{ErrorContext, ImportError};
use crate::mesh::{
    Animation, AnimationChannel, ChannelValues, ImportReport, Interpolation, Transform,
};

/// The most frames sampled per clip.
const MAX_FRAMES: usize = 100_000;
/// The most node-frames (nodes × frames) sampled per clip.
const MAX_NODE_FRAMES: usize = 20_000_000;
/// The frame rate used when the file's is missing or absurd.
const DEFAULT_FPS: f64 = 24.0;

/// Every animation stack of `scene` as a clip, in file order.
pub(super) fn animations(
    scene: &ufbx::Scene,
    index: &NodeIndex,
    built: &Built,
    _ctx: ErrorContext<'_>,
    report: &mut ImportReport,
) -> Result<Vec<Animation>, ImportError> {
    let fps = Some(scene.settings.frames_per_second)
        .filter(|f| f.is_finite() && (1.0..=1000.0).contains(f))
        .unwrap_or(DEFAULT_FPS);
    let mut clips = Vec::new();
    for (s, stack) in scene.anim_stacks.iter().enumerate() {
        let name = {
            let n = stack.element.name.to_string();
            if n.is_empty() {
                format!("animation{s}")
            } else {
                n
            }
        };
        let (begin, end) = (stack.time_begin, stack.time_end);
        if !begin.is_finite() || !(end - begin).is_finite() || end < begin {
            report
                .warnings
                .push(format!("clip {name:?}: its time range is broken; left out"));
            continue;
        }
        let times = frame_times(begin, end, fps, scene.nodes.len(), &name, report);
        let anim = &stack.anim;
        let mut channels = Vec::new();
        for (i, node) in scene.nodes.iter().enumerate() {
            if node.is_root {
                continue;
            }
            let Some(rest) = transform(&node.local_transform) else {
                continue;
            };
            let mut samples = Vec::with_capacity(times.len());
            for &t in &times {
                match transform(&ufbx::evaluate_transform(anim, node, t)) {
                    Some(sample) => samples.push(sample),
                    None => break,
                }
            }
            if samples.len() != times.len() {
                report.warnings.push(format!(
                    "clip {name:?}: node {:?} has a transform that is not finite; not animated",
                    node.element.name.to_string()
                ));
                continue;
            }
            if let Some(node) = index.of(node) {
                push_transform_channels(&mut channels, node, &times, &samples, &rest);
            } else {
                debug_assert!(i < scene.nodes.len());
            }
        }
        push_weight_channels(&mut channels, scene, built, anim, &times);
        clips.push(Animation { name, channels });
    }
    Ok(clips)
}

/// Frame times from `begin` to `end` (both included) at `fps`, fewer when the clip is too long.
fn frame_times(
    begin: f64,
    end: f64,
    fps: f64,
    nodes: usize,
    name: &str,
    report: &mut ImportReport,
) -> Vec<f64> {
    let budget = MAX_FRAMES.min(MAX_NODE_FRAMES / nodes.max(1)).max(2);
    let wanted = ((end - begin) * fps - 1e-6).ceil().max(0.0);
    let mut step = 1.0 / fps;
    let mut frames = wanted as usize;
    if wanted >= budget as f64 {
        frames = budget - 1;
        step = (end - begin) / frames as f64;
        report.warnings.push(format!(
            "clip {name:?}: {wanted} frames; sampled at {frames} instead"
        ));
    }
    let mut times: Vec<f64> = (0..=frames).map(|k| begin + k as f64 * step).collect();
    // The end itself, unless a frame is already there (within what f32 keys can tell apart).
    let tolerance = 1e-3 * step.max(1e-9);
    times.retain(|&t| t <= end + tolerance);
    if let Some(last) = times.last_mut()
        && (*last - end).abs() <= tolerance
    {
        *last = end;
    }
    if times.last().is_some_and(|&l| end - l > tolerance) {
        times.push(end);
    }
    times
}

fn push_transform_channels(
    channels: &mut Vec<AnimationChannel>,
    node: usize,
    times: &[f64],
    samples: &[Transform],
    rest: &Transform,
) {
    let times32: Vec<f32> = times.iter().map(|&t| t as f32).collect();
    let moved =
        |a: Vec3, b: Vec3| (a - b).abs().max_element() > 1e-7 * (1.0 + b.abs().max_element());
    let translations: Vec<Vec3> = samples.iter().map(|s| s.translation).collect();
    if translations.iter().any(|&t| moved(t, rest.translation)) {
        channels.push(AnimationChannel {
            node,
            interpolation: Interpolation::Linear,
            times: times32.clone(),
            values: ChannelValues::Translation(translations),
        });
    }
    // Keep neighbouring quaternions on one hemisphere so that slerp and plain lerp agree.
    let mut rotations: Vec<Quat> = Vec::with_capacity(samples.len());
    for s in samples {
        let q = match rotations.last() {
            Some(prev) if prev.dot(s.rotation) < 0.0 => -s.rotation,
            _ => s.rotation,
        };
        rotations.push(q);
    }
    if rotations
        .iter()
        .any(|q| q.dot(rest.rotation).abs() < 1.0 - 1e-7)
    {
        channels.push(AnimationChannel {
            node,
            interpolation: Interpolation::Linear,
            times: times32.clone(),
            values: ChannelValues::Rotation(rotations),
        });
    }
    let scales: Vec<Vec3> = samples.iter().map(|s| s.scale).collect();
    if scales.iter().any(|&s| moved(s, rest.scale)) {
        channels.push(AnimationChannel {
            node,
            interpolation: Interpolation::Linear,
            times: times32,
            values: ChannelValues::Scale(scales),
        });
    }
}

/// One morph-weights channel per instance node of each mesh whose blend channels the clip
/// moves away from their static weight. Each channel's shape target carries the channel
/// weight; in-between slots stay 0 (the deformer expands channels).
fn push_weight_channels(
    channels: &mut Vec<AnimationChannel>,
    scene: &ufbx::Scene,
    built: &Built,
    anim: &ufbx::Anim,
    times: &[f64],
) {
    for (m, mesh_channels) in built.channels.iter().enumerate() {
        if mesh_channels.is_empty() {
            continue;
        }
        let Some(mesh) = built.meshes.get(m) else {
            continue;
        };
        let width = mesh.target_names.len();
        let mut values = vec![0.0f32; width * times.len()];
        let mut animated = false;
        for &(channel_at, target) in mesh_channels {
            let Some(channel) = scene.blend_channels.get(channel_at) else {
                continue;
            };
            let default = mesh.default_weights.get(target).copied().unwrap_or(0.0);
            for (k, &t) in times.iter().enumerate() {
                let w = ufbx::evaluate_blend_weight(anim, channel, t) as f32;
                let w = if w.is_finite() { w } else { 0.0 };
                animated |= w != default;
                if let Some(slot) = values.get_mut(k * width + target) {
                    *slot = w;
                }
            }
        }
        if !animated {
            continue;
        }
        for instance in built.instances.iter().filter(|i| i.mesh == m) {
            channels.push(AnimationChannel {
                node: instance.node,
                interpolation: Interpolation::Linear,
                times: times.iter().map(|&t| t as f32).collect(),
                values: ChannelValues::Weights(values.clone()),
            });
        }
    }
}
