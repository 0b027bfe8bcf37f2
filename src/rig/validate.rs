//! Consistency checks of a project, all reported at once with where they are.

use super::project::Project;
use super::region::{ExtrapolationSetting, Region};
use crate::interp::{MAX_NORMALISED, POSE_TOLERANCE};
use crate::mesh::MeshAsset;
use std::collections::{BTreeMap, HashMap};
use std::fmt;

/// One problem, located by its JSON path in the project file.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// Where, e.g. `regions[0].poses[3].values`.
    pub at: String,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.at, self.message)
    }
}

/// Longest name (of a region, DOF, joint, pose, shape, or the mesh path) a project may hold, in bytes.
/// Far above any real rig's names; a longer one is a problem naming the field, so that a hostile file
/// cannot make every message and report repeat megabytes.
pub const MAX_NAME_BYTES: usize = 1024;

/// Every problem of `project`; with `asset`, also joints and shapes it does not have. A name longer
/// than [`MAX_NAME_BYTES`] is reported alone (with every other such name), before anything that would
/// quote it.
pub fn validate(project: &Project, asset: Option<&MeshAsset>) -> Vec<Problem> {
    let long = long_names(project);
    if !long.is_empty() {
        return long;
    }
    let mut out = Vec::new();
    let mut problem = |at: String, message: String| out.push(Problem { at, message });
    if project.mesh.trim().is_empty() {
        problem("mesh".into(), "no mesh file given".into());
    }
    let mut region_names: HashMap<&str, usize> = HashMap::new();
    // Which region and pose turn each shape on; a shape belongs to one region.
    let mut shape_owner: BTreeMap<&str, (usize, usize)> = BTreeMap::new();
    for (r, region) in project.regions.iter().enumerate() {
        let at = format!("regions[{r}]");
        if region.name.trim().is_empty() {
            problem(format!("{at}.name"), "empty region name".into());
        }
        if let Some(first) = region_names.insert(region.name.as_str(), r) {
            problem(
                format!("{at}.name"),
                format!("region \"{}\" repeats regions[{first}]", region.name),
            );
        }
        validate_region(region, &at, &mut problem);
        for (p, pose) in region.poses.iter().enumerate() {
            let Some(shape) = pose.shape.as_deref() else {
                continue;
            };
            match shape_owner.get(shape) {
                Some(&(other, q)) if other != r => problem(
                    format!("{at}.poses[{p}].shape"),
                    format!(
                        "shape \"{shape}\" is already driven by region \"{}\" (pose \"{}\")",
                        project.regions[other].name, project.regions[other].poses[q].name
                    ),
                ),
                Some(_) => {}
                None => {
                    shape_owner.insert(shape, (r, p));
                }
            }
        }
    }
    if let Some(asset) = asset {
        let shapes: Vec<String> = asset.shapes().into_iter().map(|s| s.name).collect();
        for (r, region) in project.regions.iter().enumerate() {
            for (d, dof) in region.dofs.iter().enumerate() {
                if !asset.nodes.iter().any(|n| n.name == dof.joint) {
                    problem(
                        format!("regions[{r}].dofs[{d}].joint"),
                        format!("the mesh has no joint \"{}\"", dof.joint),
                    );
                }
            }
            for (p, pose) in region.poses.iter().enumerate() {
                if let Some(shape) = &pose.shape
                    && !shapes.contains(shape)
                {
                    problem(
                        format!("regions[{r}].poses[{p}].shape"),
                        format!("the mesh has no shape \"{shape}\""),
                    );
                }
            }
        }
    }
    out
}

/// Every name of `project` longer than [`MAX_NAME_BYTES`], as problems naming the field.
fn long_names(project: &Project) -> Vec<Problem> {
    let mut out = Vec::new();
    let mut check = |at: &dyn Fn() -> String, what: &str, name: &str| {
        if name.len() > MAX_NAME_BYTES {
            out.push(Problem {
                at: at(),
                message: format!(
                    "{what} of {} bytes; names have at most {MAX_NAME_BYTES}",
                    name.len()
                ),
            });
        }
    };
    check(&|| "mesh".into(), "a mesh path", &project.mesh);
    for (r, region) in project.regions.iter().enumerate() {
        check(&|| format!("regions[{r}].name"), "a name", &region.name);
        for (d, dof) in region.dofs.iter().enumerate() {
            check(
                &|| format!("regions[{r}].dofs[{d}].name"),
                "a name",
                &dof.name,
            );
            check(
                &|| format!("regions[{r}].dofs[{d}].joint"),
                "a joint name",
                &dof.joint,
            );
        }
        for (p, pose) in region.poses.iter().enumerate() {
            check(
                &|| format!("regions[{r}].poses[{p}].name"),
                "a name",
                &pose.name,
            );
            if let Some(shape) = &pose.shape {
                check(
                    &|| format!("regions[{r}].poses[{p}].shape"),
                    "a shape name",
                    shape,
                );
            }
        }
        if let Some(rest) = &region.settings.rest_pose {
            check(
                &|| format!("regions[{r}].settings.rest_pose"),
                "a pose name",
                rest,
            );
        }
    }
    out
}

fn validate_region(region: &Region, at: &str, problem: &mut impl FnMut(String, String)) {
    if region.dofs.is_empty() {
        problem(
            format!("{at}.dofs"),
            "a region needs at least one DOF".into(),
        );
    }
    if region.dofs.len() > crate::interp::MAX_DOFS {
        problem(
            format!("{at}.dofs"),
            format!(
                "{} DOFs; a region has at most {}",
                region.dofs.len(),
                crate::interp::MAX_DOFS
            ),
        );
    }
    let mut dof_names: HashMap<&str, usize> = HashMap::new();
    let mut channels: HashMap<(&str, &str), usize> = HashMap::new();
    let mut joint_kind: HashMap<&str, (bool, super::dof::RotationOrder, usize)> = HashMap::new();
    for (d, dof) in region.dofs.iter().enumerate() {
        let here = format!("{at}.dofs[{d}]");
        if dof.name.trim().is_empty() {
            problem(format!("{here}.name"), "empty DOF name".into());
        }
        if let Some(first) = dof_names.insert(dof.name.as_str(), d) {
            problem(
                format!("{here}.name"),
                format!("DOF \"{}\" repeats dofs[{first}]", dof.name),
            );
        }
        if !(dof.min.is_finite() && dof.max.is_finite() && dof.min < dof.max) {
            problem(
                here.clone(),
                format!("min {} must be below max {}", dof.min, dof.max),
            );
        } else if !(dof.min..=dof.max).contains(&dof.default) {
            problem(
                format!("{here}.default"),
                format!(
                    "default {} is outside {}..{}",
                    dof.default, dof.min, dof.max
                ),
            );
        }
        if let Some(first) = channels.insert((dof.joint.as_str(), dof.channel.name()), d) {
            problem(
                format!("{here}.channel"),
                format!(
                    "joint \"{}\" channel {} is already dofs[{first}]",
                    dof.joint,
                    dof.channel.name()
                ),
            );
        }
        let kind = (dof.channel.is_swing_twist(), dof.rotation_order, d);
        match joint_kind.get(dof.joint.as_str()) {
            Some(&(swing, _, first)) if swing != kind.0 => problem(
                format!("{here}.channel"),
                format!(
                    "joint \"{}\" mixes Euler and swing-twist channels (dofs[{first}]); use one kind per joint",
                    dof.joint
                ),
            ),
            Some(&(false, order, first)) if !kind.0 && order != kind.1 => problem(
                format!("{here}.rotation_order"),
                format!(
                    "joint \"{}\" has another rotation order in dofs[{first}]",
                    dof.joint
                ),
            ),
            Some(_) => {}
            None => {
                joint_kind.insert(dof.joint.as_str(), kind);
            }
        }
    }
    let n = region.dofs.len();
    let mut pose_names: HashMap<&str, usize> = HashMap::new();
    for (p, pose) in region.poses.iter().enumerate() {
        let here = format!("{at}.poses[{p}]");
        if pose.name.trim().is_empty() {
            problem(format!("{here}.name"), "empty pose name".into());
        }
        if let Some(first) = pose_names.insert(pose.name.as_str(), p) {
            problem(
                format!("{here}.name"),
                format!("pose \"{}\" repeats poses[{first}]", pose.name),
            );
        }
        if pose.values.len() != n {
            problem(
                format!("{here}.values"),
                format!("{} values for {n} DOFs", pose.values.len()),
            );
        } else if let Some((d, v)) = pose.values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            problem(
                format!("{here}.values[{d}]"),
                format!("{v} is not a finite number"),
            );
        } else if let Some((d, v, (lo, hi))) = pose
            .values
            .iter()
            .zip(super::evaluate::normalisation_ranges(region))
            .enumerate()
            .find_map(|(d, (&v, (lo, hi)))| {
                let valid = lo.is_finite() && hi.is_finite() && lo < hi;
                let u = (v - lo) / (hi - lo);
                (valid && !(u.is_finite() && u.abs() <= MAX_NORMALISED)).then_some((d, v, (lo, hi)))
            })
        {
            // The engine normalises by this range; past the limit its arithmetic would overflow.
            problem(
                format!("{here}.values[{d}]"),
                format!(
                    "{v} is more than {MAX_NORMALISED} range widths outside the DOF's range {lo}..{hi}"
                ),
            );
        }
    }
    // Duplicate poses, compared the way the engine normalises them (a broken range, reported above,
    // counts as one unit wide). Each pose is reported once, against the first pose it repeats, and is
    // compared only with poses that repeat none before them: n copies of one pose give n - 1 problems
    // and O(n) comparisons, not n (n - 1) / 2 of each.
    {
        let same = |a: usize, b: usize| {
            region.dofs.iter().enumerate().all(|(d, dof)| {
                let w = if dof.max > dof.min {
                    dof.max - dof.min
                } else {
                    1.0
                };
                ((region.poses[a].values[d] - region.poses[b].values[d]) / w).abs()
                    <= POSE_TOLERANCE
            })
        };
        let mut distinct: Vec<usize> = Vec::new();
        for b in 0..region.poses.len() {
            if !(region.poses[b].enabled && region.poses[b].values.len() == n) {
                continue;
            }
            match distinct.iter().copied().find(|&a| same(a, b)) {
                Some(a) => problem(
                    format!("{at}.poses[{b}].values"),
                    format!(
                        "pose \"{}\" is the same pose as \"{}\"",
                        region.poses[b].name, region.poses[a].name
                    ),
                ),
                None => distinct.push(b),
            }
        }
    }
    if !region.poses.iter().any(|p| p.enabled) {
        problem(
            format!("{at}.poses"),
            "a region needs at least one enabled pose".into(),
        );
    }
    let settings = &region.settings;
    if let Some(ranges) = &settings.ranges {
        if ranges.len() != n {
            problem(
                format!("{at}.settings.ranges"),
                format!("{} ranges for {n} DOFs", ranges.len()),
            );
        }
        for (d, [lo, hi]) in ranges.iter().enumerate() {
            if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                problem(
                    format!("{at}.settings.ranges[{d}]"),
                    format!("{lo}..{hi} is not a valid range"),
                );
            }
        }
    }
    if let Some(rest) = &settings.rest_pose
        && !region.poses.iter().any(|p| &p.name == rest)
    {
        problem(
            format!("{at}.settings.rest_pose"),
            format!("no pose called \"{rest}\""),
        );
    }
    if let ExtrapolationSetting::Fade { radius } = settings.extrapolation
        && !(radius.is_finite() && radius > 0.0)
    {
        problem(
            format!("{at}.settings.extrapolation.radius"),
            format!("{radius} must be positive"),
        );
    }
}
