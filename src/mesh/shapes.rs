//! Naming morph targets as shapes, the unit the pose-space editor works with.

use std::collections::HashSet;

use super::Mesh;

/// A morph target addressed by name: target `target` of mesh `mesh`, across all of that
/// mesh's primitives.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct ShapeInfo {
    /// `"{mesh name}/{target name}"`, unique within the asset.
    pub name: String,
    /// Index into [`crate::mesh::MeshAsset::meshes`].
    pub mesh: usize,
    /// Index into that mesh's targets.
    pub target: usize,
}

/// All shapes of `meshes`, in mesh then target order. A name already taken gets the first
/// free suffix `#2`, `#3`, ...
pub(crate) fn shapes(meshes: &[Mesh]) -> Vec<ShapeInfo> {
    let mut taken = HashSet::new();
    let mut out = Vec::new();
    for (mesh_index, mesh) in meshes.iter().enumerate() {
        let target_count = mesh
            .primitives
            .iter()
            .map(|p| p.targets.len())
            .max()
            .unwrap_or(0)
            .max(mesh.target_names.len());
        for target in 0..target_count {
            let target_name = mesh
                .target_names
                .get(target)
                .cloned()
                .unwrap_or_else(|| format!("target{target}"));
            let base = format!("{}/{}", mesh.name, target_name);
            let mut name = base.clone();
            let mut suffix = 2;
            while !taken.insert(name.clone()) {
                name = format!("{base}#{suffix}");
                suffix += 1;
            }
            out.push(ShapeInfo {
                name,
                mesh: mesh_index,
                target,
            });
        }
    }
    out
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    fn mesh(name: &str, targets: &[&str]) -> Mesh {
        Mesh {
            name: name.into(),
            target_names: targets.iter().map(|t| t.to_string()).collect(),
            ..Mesh::default()
        }
    }

    #[test]
    fn names_are_unique() {
        let meshes = vec![
            mesh("Head", &["Smile", "Smile"]),
            mesh("Head", &["Smile"]),
            mesh("Head", &["Smile#2"]),
        ];
        let names: Vec<String> = shapes(&meshes).into_iter().map(|s| s.name).collect();
        assert_eq!(
            names,
            [
                "Head/Smile",
                "Head/Smile#2",
                "Head/Smile#3",
                "Head/Smile#2#2"
            ]
        );
    }

    #[test]
    fn shape_points_at_mesh_and_target() {
        let meshes = vec![mesh("A", &[]), mesh("B", &["x", "y"])];
        let all = shapes(&meshes);
        assert_eq!(all.len(), 2);
        assert_eq!((all[1].mesh, all[1].target), (1, 1));
    }
}
