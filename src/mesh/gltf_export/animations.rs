//! Animation clips: one sampler per channel, key times with `min`/`max`, values as the
//! importer reads them back.

use gltf::json;
use gltf::json::accessor::Type;
use gltf::json::animation::{Interpolation as JsonInterpolation, Property};
use gltf::json::validation::Checked;

use super::buffer::{BinWriter, Use};
use super::{ExportError, finite, index};
use crate::mesh::{AnimationChannel, ChannelValues, Interpolation, MeshAsset};

/// Every clip of `asset`.
pub(super) fn animations(
    asset: &MeshAsset,
    bin: &mut BinWriter,
) -> Result<Vec<json::Animation>, ExportError> {
    let mut out = Vec::with_capacity(asset.animations.len());
    for (a, animation) in asset.animations.iter().enumerate() {
        let mut channels = Vec::with_capacity(animation.channels.len());
        let mut samplers = Vec::with_capacity(animation.channels.len());
        for (c, channel) in animation.channels.iter().enumerate() {
            let what = format!("animation {a} {:?} channel {c}", animation.name);
            let (sampler, path) = write_channel(asset, channel, bin, &what)?;
            channels.push(json::animation::Channel {
                sampler: index(samplers.len(), "samplers")?,
                target: json::animation::Target {
                    extensions: None,
                    extras: None,
                    node: index(channel.node, "nodes")?,
                    path: Checked::Valid(path),
                },
                extensions: None,
                extras: None,
            });
            samplers.push(sampler);
        }
        out.push(json::Animation {
            extensions: None,
            extras: None,
            channels,
            name: Some(animation.name.clone()),
            samplers,
        });
    }
    Ok(out)
}

fn write_channel(
    asset: &MeshAsset,
    channel: &AnimationChannel,
    bin: &mut BinWriter,
    what: &str,
) -> Result<(json::animation::Sampler, Property), ExportError> {
    let invalid = |detail: String| ExportError::Invalid {
        what: what.to_owned(),
        detail,
    };
    if channel.node >= asset.nodes.len() {
        return Err(invalid(format!("node {} does not exist", channel.node)));
    }
    let keys = channel.times.len();
    if keys == 0 {
        return Err(invalid("has no keys".into()));
    }
    finite(channel.times.iter().copied(), || {
        format!("{what} key times")
    })?;
    if channel.times.windows(2).any(|w| w[1] < w[0]) {
        return Err(invalid("key times decrease".into()));
    }
    let per_key = match channel.interpolation {
        Interpolation::CubicSpline => 3,
        _ => 1,
    };
    let elements = keys * per_key;
    let values_what = || format!("{what} values");
    let check = |found: usize, expected: usize| {
        if found == expected {
            Ok(())
        } else {
            Err(ExportError::Length {
                what: values_what(),
                expected,
                found,
            })
        }
    };
    let (output, path) = match &channel.values {
        ChannelValues::Translation(v) | ChannelValues::Scale(v) => {
            check(v.len(), elements)?;
            let arrays: Vec<[f32; 3]> = v.iter().map(|x| x.to_array()).collect();
            finite(arrays.iter().flatten().copied(), values_what)?;
            let path = match channel.values {
                ChannelValues::Translation(_) => Property::Translation,
                _ => Property::Scale,
            };
            (bin.floats(&arrays, Type::Vec3, Use::Other, false)?, path)
        }
        ChannelValues::Rotation(v) => {
            check(v.len(), elements)?;
            let arrays: Vec<[f32; 4]> = v.iter().map(|q| q.to_array()).collect();
            finite(arrays.iter().flatten().copied(), values_what)?;
            (
                bin.floats(&arrays, Type::Vec4, Use::Other, false)?,
                Property::Rotation,
            )
        }
        ChannelValues::Weights(w) => {
            let targets = asset
                .instances
                .iter()
                .find(|i| i.node == channel.node)
                .and_then(|i| asset.meshes.get(i.mesh))
                .map(|m| m.target_names.len())
                .ok_or_else(|| invalid("animates morph weights of a node without a mesh".into()))?;
            check(w.len(), elements * targets)?;
            finite(w.iter().copied(), values_what)?;
            let scalars: Vec<[f32; 1]> = w.iter().map(|&x| [x]).collect();
            (
                bin.floats(&scalars, Type::Scalar, Use::Other, false)?,
                Property::MorphTargetWeights,
            )
        }
    };
    let times: Vec<[f32; 1]> = channel.times.iter().map(|&t| [t]).collect();
    let input = bin.floats(&times, Type::Scalar, Use::Other, true)?;
    let interpolation = match channel.interpolation {
        Interpolation::Step => JsonInterpolation::Step,
        Interpolation::Linear => JsonInterpolation::Linear,
        Interpolation::CubicSpline => JsonInterpolation::CubicSpline,
    };
    Ok((
        json::animation::Sampler {
            extensions: None,
            extras: None,
            input,
            interpolation: Checked::Valid(interpolation),
            output,
        },
        path,
    ))
}
