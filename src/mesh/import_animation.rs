//! Importing animation clips, with key times and value counts validated.

use glam::{Quat, Vec3};
use gltf::json;
use gltf::json::animation::{Interpolation as JsonInterpolation, Property};
use gltf::json::validation::Checked;

use super::accessor::AccessorReader;
use super::error::{ErrorContext, ImportError, ImportErrorKind};
use super::{Animation, AnimationChannel, ChannelValues, ImportReport, Interpolation, Mesh};

/// All clips of the document. Key times must be finite and non-decreasing, and every
/// channel must have exactly the values its keys need.
pub(crate) fn animations(
    root: &json::Root,
    reader: &AccessorReader<'_>,
    meshes: &[Mesh],
    ctx: ErrorContext<'_>,
    report: &mut ImportReport,
) -> Result<Vec<Animation>, ImportError> {
    root.animations
        .iter()
        .enumerate()
        .map(|(a, animation)| {
            let name = animation
                .name
                .clone()
                .unwrap_or_else(|| format!("animation{a}"));
            let place = format!("animation {a} {name:?}");
            let channels = animation
                .channels
                .iter()
                .enumerate()
                .map(|(c, channel)| {
                    let place = format!("{place} channel {c}");
                    import_channel(
                        root, animation, channel, &place, reader, meshes, ctx, report,
                    )
                })
                .collect::<Result<_, _>>()?;
            Ok(Animation { name, channels })
        })
        .collect()
}

#[allow(clippy::too_many_arguments)]
fn import_channel(
    root: &json::Root,
    animation: &json::Animation,
    channel: &json::animation::Channel,
    place: &str,
    reader: &AccessorReader<'_>,
    meshes: &[Mesh],
    ctx: ErrorContext<'_>,
    report: &mut ImportReport,
) -> Result<AnimationChannel, ImportError> {
    let invalid = |message: String| ctx.at(place, ImportErrorKind::Invalid(message));
    let sampler = animation
        .samplers
        .get(channel.sampler.value())
        .ok_or_else(|| {
            ctx.at(
                place,
                ImportErrorKind::Validation("sampler does not exist".into()),
            )
        })?;
    let node = channel.target.node.value();
    let json_node = root.nodes.get(node).ok_or_else(|| {
        ctx.at(
            place,
            ImportErrorKind::Validation(format!("node {node} does not exist")),
        )
    })?;
    let (Checked::Valid(property), Checked::Valid(interpolation)) =
        (channel.target.path, sampler.interpolation)
    else {
        return Err(ctx.at(
            place,
            ImportErrorKind::Validation("invalid path or interpolation".into()),
        ));
    };
    let interpolation = match interpolation {
        JsonInterpolation::Step => Interpolation::Step,
        JsonInterpolation::Linear => Interpolation::Linear,
        JsonInterpolation::CubicSpline => Interpolation::CubicSpline,
    };
    let per_key = if interpolation == Interpolation::CubicSpline {
        3
    } else {
        1
    };

    let input = sampler.input.value();
    let times: Vec<f32> = reader
        .floats::<1>(input, &format!("input of {place}"), None)?
        .into_iter()
        .map(|[t]| t)
        .collect();
    if times.is_empty() {
        return Err(invalid(format!("input accessor {input} has no keys")));
    }
    if let Some(k) = times.windows(2).position(|w| w[1] < w[0]) {
        return Err(invalid(format!(
            "key times decrease at key {}: {} after {}",
            k + 1,
            times[k + 1],
            times[k]
        )));
    }
    let keys = times.len();
    let output = sampler.output.value();
    let what = format!("output of {place}");
    let element_count = keys * per_key;
    let values = match property {
        Property::Translation => {
            ChannelValues::Translation(vec3s(reader, output, &what, element_count)?)
        }
        Property::Scale => ChannelValues::Scale(vec3s(reader, output, &what, element_count)?),
        Property::Rotation => {
            let raw = reader.floats::<4>(output, &what, Some(element_count))?;
            let rotations = raw
                .into_iter()
                .enumerate()
                .map(|(i, q)| {
                    let q = Quat::from_array(q);
                    // Cubic tangents are not rotations; keep them as they are.
                    let is_tangent = per_key == 3 && i % 3 != 1;
                    if is_tangent {
                        q
                    } else {
                        q.try_normalize_quat()
                    }
                })
                .collect();
            ChannelValues::Rotation(rotations)
        }
        Property::MorphTargetWeights => {
            let weights: Vec<f32> = reader
                .floats::<1>(output, &what, None)?
                .into_iter()
                .map(|[w]| w)
                .collect();
            if weights.is_empty() || !weights.len().is_multiple_of(element_count) {
                return Err(invalid(format!(
                    "output accessor {output} has {} weights, not a multiple of {element_count} (keys × {per_key})",
                    weights.len()
                )));
            }
            let per_element = weights.len() / element_count;
            let target_count = json_node
                .mesh
                .and_then(|m| meshes.get(m.value()))
                .map(|m| m.target_names.len());
            if target_count != Some(per_element) {
                report.warnings.push(format!(
                    "{place}: animates {per_element} morph weights, but node {node}'s mesh has {} targets",
                    target_count.map_or_else(|| "no mesh and no".to_owned(), |n| n.to_string())
                ));
            }
            ChannelValues::Weights(weights)
        }
    };
    Ok(AnimationChannel {
        node,
        interpolation,
        times,
        values,
    })
}

fn vec3s(
    reader: &AccessorReader<'_>,
    index: usize,
    what: &str,
    count: usize,
) -> Result<Vec<Vec3>, ImportError> {
    Ok(reader
        .floats::<3>(index, what, Some(count))?
        .into_iter()
        .map(Vec3::from_array)
        .collect())
}

trait TryNormalizeQuat {
    fn try_normalize_quat(self) -> Self;
}

impl TryNormalizeQuat for Quat {
    /// Unit length, or the identity for a zero quaternion.
    fn try_normalize_quat(self) -> Self {
        let length = self.length();
        if length > 1e-12 {
            self / length
        } else {
            Quat::IDENTITY
        }
    }
}
