//! DOF values ↔ joint rotations: posing the skeleton from sliders, and reading DOFs off an animation.

use super::dof::{Channel, RotationOrder, channel_from_rotation, rotation_from_channels};
use super::project::Project;
use super::region::Region;
use crate::mesh::{MeshAsset, Transform};

/// The channels driving one joint: its node, rotation order and `(channel, degrees)` values.
type JointChannels = (usize, RotationOrder, Vec<(Channel, f64)>);

/// A DOF as `(region, dof)` indices.
type DofRef = (usize, usize);

/// The node index of each DOF's joint in `asset` (`None` where the mesh lacks it).
pub fn dof_nodes(asset: &MeshAsset, region: &Region) -> Vec<Option<usize>> {
    region
        .dofs
        .iter()
        .map(|d| asset.nodes.iter().position(|n| n.name == d.joint))
        .collect()
}

/// Node local transforms for the project's DOF values (`values[r]` holds region `r`'s DOFs in order):
/// each driven joint gets its rest rotation times the rotation its channels describe. A joint channel
/// that several regions read takes the value of the first; the editor keeps such DOFs linked.
pub fn pose_locals(asset: &MeshAsset, project: &Project, values: &[Vec<f64>]) -> Vec<Transform> {
    let mut locals = asset.rest_locals();
    let mut per_joint: Vec<JointChannels> = Vec::new();
    for (region, region_values) in project.regions.iter().zip(values) {
        for ((dof, node), &value) in region
            .dofs
            .iter()
            .zip(dof_nodes(asset, region))
            .zip(region_values)
        {
            let Some(node) = node else { continue };
            let entry = match per_joint.iter_mut().position(|e| e.0 == node) {
                Some(i) => &mut per_joint[i],
                None => {
                    per_joint.push((node, dof.rotation_order, Vec::new()));
                    let last = per_joint.len() - 1;
                    &mut per_joint[last]
                }
            };
            if !entry.2.iter().any(|(c, _)| *c == dof.channel) && value.is_finite() {
                entry.2.push((dof.channel, value));
            }
        }
    }
    for (node, order, channels) in per_joint {
        if let Some(local) = locals.get_mut(node) {
            local.rotation = (asset.nodes[node].rest.rotation
                * rotation_from_channels(&channels, order))
            .normalize();
        }
    }
    locals
}

/// The DOF values of `region` that node local transforms `locals` show (the inverse of
/// [`pose_locals`]): each joint's rotation relative to rest, read per channel.
pub fn dof_values(asset: &MeshAsset, region: &Region, locals: &[Transform]) -> Vec<f64> {
    region
        .dofs
        .iter()
        .zip(dof_nodes(asset, region))
        .map(|(dof, node)| match node {
            Some(node) if node < locals.len() => {
                let delta = asset.nodes[node].rest.rotation.inverse() * locals[node].rotation;
                channel_from_rotation(delta, dof.channel, dof.rotation_order)
            }
            _ => dof.default,
        })
        .collect()
}

/// Groups of `(region, dof)` that read the same joint channel, so that moving one moves the others.
pub fn linked_dofs(project: &Project) -> Vec<Vec<DofRef>> {
    let mut groups: Vec<((String, Channel), Vec<DofRef>)> = Vec::new();
    for (r, region) in project.regions.iter().enumerate() {
        for (d, dof) in region.dofs.iter().enumerate() {
            let key = (dof.joint.clone(), dof.channel);
            match groups.iter_mut().find(|g| g.0 == key) {
                Some(g) => g.1.push((r, d)),
                None => groups.push((key, vec![(r, d)])),
            }
        }
    }
    groups
        .into_iter()
        .map(|g| g.1)
        .filter(|g| g.len() > 1)
        .collect()
}

/// Parses a DOF setting `REGION/DOF=VALUE` (the DOF's units: degrees for rotations) against the
/// project into `(region, dof, value)`; the error names the text and what is wrong with it.
pub fn parse_dof_setting(project: &Project, text: &str) -> Result<(usize, usize, f64), String> {
    let bad = |why: String| format!("'{text}': {why}");
    let (name, value) = text
        .split_once('=')
        .ok_or_else(|| bad("expected REGION/DOF=VALUE".into()))?;
    let (region_name, dof_name) = name
        .split_once('/')
        .ok_or_else(|| bad("expected REGION/DOF=VALUE".into()))?;
    let region = project.region_index(region_name.trim()).ok_or_else(|| {
        let names: Vec<&str> = project.regions.iter().map(|r| r.name.as_str()).collect();
        bad(format!(
            "no region '{region_name}' (the project has {})",
            names.join(", ")
        ))
    })?;
    let dofs = &project.regions[region].dofs;
    let dof = dofs
        .iter()
        .position(|d| d.name == dof_name.trim())
        .ok_or_else(|| {
            let names: Vec<&str> = dofs.iter().map(|d| d.name.as_str()).collect();
            bad(format!(
                "region '{region_name}' has no DOF '{dof_name}' (it has {})",
                names.join(", ")
            ))
        })?;
    let value: f64 = value
        .trim()
        .parse()
        .map_err(|_| bad(format!("'{value}' is not a number")))?;
    if !value.is_finite() {
        return Err(bad(format!("'{value}' is not a finite number")));
    }
    Ok((region, dof, value))
}
