//! The project's own shapes: saved in a sidecar beside the project, loaded back bit for bit, merged
//! into the mesh for every consumer; version 1 files still load.

use super::support::{POSE, demo_on_disk, posed_positions, sculpt_field};
use posespace::rig::sculpt::{SculptOptions, apply_sculpt, find_pose, invert_sculpt};
use posespace::rig::sidecar::sidecar_name;
use posespace::rig::{load_project, save_project};

#[test]
fn sculpted_shapes_round_trip_through_the_sidecar_bit_for_bit() {
    let (dir, path) = demo_on_disk();
    let mut loaded = load_project(&path).unwrap();
    assert!(loaded.project.sculpted.is_empty());
    let at = find_pose(&loaded.project, POSE).unwrap();
    let posed = posed_positions(&loaded.project, &loaded.asset, at);
    let (sculpt, _) = sculpt_field(&posed);
    let outcome = invert_sculpt(
        &loaded.project,
        &loaded.asset,
        at,
        &sculpt,
        &SculptOptions::default(),
    )
    .unwrap();
    apply_sculpt(&mut loaded.project, &mut loaded.asset, &outcome);
    let source_before = std::fs::read(dir.path().join("demo_arm.glb")).unwrap();
    save_project(&loaded.project, &path).unwrap();
    let sidecar = dir.path().join(sidecar_name(&path));
    assert_eq!(sidecar.file_name().unwrap(), "demo_arm.shapes.glb");
    assert!(sidecar.is_file());
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("\"version\": 2"), "{text}");
    assert!(
        text.contains("\"shapes\": \"demo_arm.shapes.glb\""),
        "{text}"
    );
    // The user's source mesh is never written.
    assert_eq!(
        std::fs::read(dir.path().join("demo_arm.glb")).unwrap(),
        source_before
    );

    let again = load_project(&path).unwrap();
    let target = again.asset.find_shape(POSE).unwrap().target;
    let stored = &again.asset.meshes[0].primitives[0].targets[target];
    let expected = &loaded.asset.meshes[0].primitives[0].targets[target];
    let bits = |t: &posespace::mesh::MorphTarget| -> Vec<u32> {
        t.position_deltas
            .iter()
            .chain(t.normal_deltas.iter().flatten())
            .flat_map(|d| d.to_array().map(f32::to_bits))
            .collect()
    };
    assert_eq!(bits(stored), bits(expected), "bit-exact after load");
    assert_eq!(again.project.regions, loaded.project.regions);
    assert_eq!(again.asset.shapes().len(), loaded.asset.shapes().len());
    // Saving again keeps the previous sidecar and project as .bak and gives the same bytes.
    let first = std::fs::read(&sidecar).unwrap();
    save_project(&again.project, &path).unwrap();
    assert_eq!(std::fs::read(&sidecar).unwrap(), first);
    assert!(dir.path().join("demo_arm.shapes.glb.bak").is_file());
    assert!(dir.path().join("demo_arm.json.bak").is_file());
    // The posed mesh after loading equals the sculpt.
    let after = posed_positions(&again.project, &again.asset, at);
    let size = super::support::size_of(&posed);
    assert!(super::support::max_distance(&after, &sculpt) <= 1e-5 * size);
}

#[test]
fn version_1_loads_and_a_broken_sidecar_is_a_located_error() {
    let (dir, path) = demo_on_disk();
    let v1 = posespace::demo::DEMO_PROJECT_JSON.replace("\"version\": 2", "\"version\": 1");
    std::fs::write(&path, &v1).unwrap();
    let loaded = load_project(&path).unwrap();
    assert!(loaded.project.sculpted.file.is_none());
    assert_eq!(loaded.project.to_json(), posespace::demo::DEMO_PROJECT_JSON);
    // A version 1 file cannot have sculpted shapes.
    let bad = v1.replace(
        "\"mesh\": \"demo_arm.glb\",",
        "\"mesh\": \"demo_arm.glb\",\n  \"shapes\": \"x.glb\",",
    );
    std::fs::write(&path, bad).unwrap();
    let e = load_project(&path).unwrap_err().to_string();
    assert!(e.contains("version"), "{e}");
    // A version 2 file naming a missing or broken sidecar.
    let v2 = posespace::demo::DEMO_PROJECT_JSON.replace(
        "\"mesh\": \"demo_arm.glb\",",
        "\"mesh\": \"demo_arm.glb\",\n  \"shapes\": \"demo_arm.shapes.glb\",",
    );
    std::fs::write(&path, &v2).unwrap();
    let e = load_project(&path).unwrap_err().to_string();
    assert!(
        e.contains("demo_arm.shapes.glb") && e.contains("sculpted shapes"),
        "{e}"
    );
    std::fs::write(dir.path().join("demo_arm.shapes.glb"), b"glTF garbage").unwrap();
    let e = load_project(&path).unwrap_err().to_string();
    assert!(e.contains("demo_arm.shapes.glb"), "{e}");
}
