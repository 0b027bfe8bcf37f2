//! `posespace posed`: the posed mesh as OBJ and glb, equal to the library's deformation.

use super::cli_support::{assert_input_error, assert_success, posespace};
use super::support::{POSE, demo, posed_positions};
use posespace::mesh::obj::read_obj;
use posespace::rig::sculpt::find_pose;

#[test]
fn posed_obj_is_the_deformed_mesh_in_vertex_order() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("pose.obj");
    let run = posespace(
        "posed",
        &[
            "--pose",
            "arm/shoulder_abduct=90",
            "--pose",
            "arm/elbow_flex=90",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert_success(&run);
    let obj = read_obj(&out).unwrap();
    let loaded = demo();
    let at = find_pose(&loaded.project, POSE).unwrap();
    let expected = posed_positions(&loaded.project, &loaded.asset, at);
    assert_eq!(obj.positions.len(), 3410);
    assert_eq!(obj.positions, expected, "bit for bit, in the mesh's order");
    assert_eq!(obj.objects.len(), 1);
    assert_eq!(obj.objects[0].name, "arm");
    let indices = &loaded.asset.meshes[0].primitives[0].indices;
    let triangles: Vec<u32> = obj.triangles().into_iter().flat_map(|t| t.0).collect();
    assert_eq!(&triangles, indices);

    let glb = dir.path().join("pose.glb");
    let run = posespace(
        "posed",
        &[
            "--pose",
            "arm/shoulder_abduct=90",
            "--pose",
            "arm/elbow_flex=90",
            "--out",
            glb.to_str().unwrap(),
        ],
    );
    assert_success(&run);
    let asset = posespace::mesh::import_gltf(&glb).unwrap();
    assert_eq!(asset.meshes[0].primitives[0].positions, expected);
    assert!(asset.skins.is_empty() && asset.shapes().is_empty());
}

#[test]
fn posed_bad_input_is_exit_2_with_the_place() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("p.obj");
    let out = out.to_str().unwrap();
    let txt = dir.path().join("p.txt");
    assert_input_error(
        &posespace("posed", &["--out", txt.to_str().unwrap()]),
        &["p.txt", ".obj or .glb"],
    );
    assert_input_error(
        &posespace("posed", &["--pose", "arm/nope=3", "--out", out]),
        &["arm/nope=3", "no DOF 'nope'"],
    );
    assert_input_error(
        &posespace("posed", &["--pose", "arm/elbow_flex=nan", "--out", out]),
        &["not a finite number"],
    );
    assert_input_error(
        &posespace("posed", &["missing.json", "--out", out]),
        &["missing.json"],
    );
    assert!(
        !dir.path().join("p.obj").exists(),
        "nothing written on error"
    );
}
