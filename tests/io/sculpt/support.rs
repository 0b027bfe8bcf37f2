//! What the sculpt tests share: the demo at a pose, a known sculpt field, posing after an import.
#![allow(dead_code)]

use glam::Vec3;
use posespace::mesh::{MeshAsset, ScenePose, deform, posed_meshes};
use posespace::rig::sculpt::pose_values;
use posespace::rig::{LoadedProject, PoseDriver, Project};
use std::path::PathBuf;

/// The pose the round trips sculpt.
pub const POSE: &str = "arm/abduct_90_elbow_90";

/// The demo project as the editor loads it.
pub fn demo() -> LoadedProject {
    posespace::demo::demo_project().unwrap()
}

/// The scene pose of `project` at pose `(region, pose)`.
pub fn scene_pose(project: &Project, asset: &MeshAsset, at: (usize, usize)) -> ScenePose {
    let mut driver = PoseDriver::new(project, asset).unwrap();
    driver
        .pose(project, asset, &pose_values(project, at.0, at.1))
        .0
}

/// All vertices of the asset posed at `(region, pose)`, in file order.
pub fn posed_positions(project: &Project, asset: &MeshAsset, at: (usize, usize)) -> Vec<Vec3> {
    let pose = scene_pose(project, asset, at);
    posed_meshes(asset, &deform(asset, &pose))
        .into_iter()
        .flat_map(|m| m.positions)
        .collect()
}

/// The known sculpt: every 7th vertex moved by a smooth field of up to 1 cm.
pub fn sculpt_field(posed: &[Vec3]) -> (Vec<Vec3>, Vec<usize>) {
    let mut out = posed.to_vec();
    let mut moved = Vec::new();
    for (i, p) in out.iter_mut().enumerate() {
        if i % 7 == 0 {
            let t = i as f32 * 0.01;
            *p += 0.01 * Vec3::new(t.sin(), t.cos(), 0.5);
            moved.push(i);
        }
    }
    (out, moved)
}

/// The size of a point set (its box's diagonal).
pub fn size_of(points: &[Vec3]) -> f32 {
    posespace::mesh::Aabb::from_points(points.iter().copied())
        .unwrap()
        .size()
        .length()
}

/// The largest distance between matching points.
pub fn max_distance(a: &[Vec3], b: &[Vec3]) -> f32 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(p, q)| p.distance(*q))
        .fold(0.0, f32::max)
}

/// Whether this run is CI (`CI=true`), where nothing may be skipped.
pub fn in_ci() -> bool {
    std::env::var("CI").is_ok_and(|ci| ci == "true")
}

/// A model of `$POSESPACE_SHARED/gltf` (else `../shared/gltf`), `None` with a note when it is missing
/// outside CI; under `CI=true` a missing model fails the test.
pub fn shared_model(relative: &str) -> Option<PathBuf> {
    let dir = match std::env::var_os("POSESPACE_SHARED") {
        Some(shared) if !shared.is_empty() => PathBuf::from(shared).join("gltf"),
        _ => PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/gltf"),
    };
    let path = dir.join(relative);
    if path.is_file() {
        return Some(path);
    }
    let message = format!("test model {} is missing", path.display());
    if in_ci() {
        panic!("{message} (CI=true: shared/gltf must be present)");
    }
    eprintln!("note: {message}; skipping");
    None
}

/// The demo project and mesh written into a fresh folder: `(folder, project path)`.
pub fn demo_on_disk() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("demo_arm.glb"),
        posespace::demo::DEMO_MESH_GLB,
    )
    .unwrap();
    let path = dir.path().join("demo_arm.json");
    std::fs::write(&path, posespace::demo::DEMO_PROJECT_JSON).unwrap();
    (dir, path)
}
