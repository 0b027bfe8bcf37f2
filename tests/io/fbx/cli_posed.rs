//! `posespace posed FILE --animation FILE --time T --out F.obj`: the command a user runs to check a
//! frame against their DCC writes, for every reference frame, an OBJ whose `v` lines land on the
//! frame Maya or Blender wrote and whose faces are the same polygons.

use std::process::Command;

use posespace::mesh::import_fbx;
use posespace::mesh::obj::read_obj;

use super::frames::TOLERANCE;
use super::support::{clip, manifest_models, obj_positions, relative_error, shared};

#[test]
fn posed_writes_each_reference_frame_in_the_applications_own_layout() {
    let dir = tempfile::tempdir().unwrap();
    let mut checked = 0;
    for model in manifest_models() {
        let file = model["file"].as_str().unwrap();
        let Some(path) = shared(file) else { continue };
        let asset = import_fbx(&path).unwrap();
        for frame in model["frames"].as_array().unwrap() {
            let Some(time) = frame["time_s"].as_f64() else {
                continue;
            };
            let obj = frame["obj"].as_str().unwrap();
            let Some(reference_path) = shared(obj) else {
                continue;
            };
            let name = &clip(&asset, frame["stack"].as_str()).name;
            let out = dir.path().join(format!("{checked}.obj"));
            let run = Command::new(env!("CARGO_BIN_EXE_posespace"))
                .arg("posed")
                .arg(&path)
                .arg("--animation")
                .arg(&path)
                .args(["--clip", name, "--time", &time.to_string(), "--out"])
                .arg(&out)
                .output()
                .unwrap();
            assert!(
                run.status.success(),
                "{obj}: {}",
                String::from_utf8_lossy(&run.stderr)
            );
            let written = read_obj(&out).unwrap();
            let reference = read_obj(&reference_path).unwrap();
            // The reference holds one mesh; find the written object with its control points.
            let object = written
                .objects
                .iter()
                .find(|o| o.vertex_count == reference.positions.len())
                .unwrap_or_else(|| {
                    panic!("{obj}: no object of {} points", reference.positions.len())
                });
            let range = object.first_vertex..object.first_vertex + object.vertex_count;
            let error = relative_error(
                &written.positions[range.clone()],
                &obj_positions(&reference_path),
            );
            assert!(error < TOLERANCE, "{obj}: {error:e} of the diagonal");
            let faces: Vec<Vec<u32>> = written
                .faces
                .iter()
                .filter(|f| f.vertices.iter().all(|&v| range.contains(&(v as usize))))
                .map(|f| f.vertices.iter().map(|&v| v - range.start as u32).collect())
                .collect();
            let reference_faces: Vec<Vec<u32>> =
                reference.faces.iter().map(|f| f.vertices.clone()).collect();
            assert_eq!(faces, reference_faces, "{obj}: the polygons differ");
            checked += 1;
        }
    }
    if std::env::var("CI").is_ok_and(|ci| ci == "true") {
        assert!(
            checked >= 15,
            "only {checked} reference frames were checked"
        );
    }
}

#[test]
fn posed_refuses_a_bad_clip_time_or_format() {
    let Some(path) = shared("maya_game_sausage_7500_binary_wiggle.fbx") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let run = |extra: &[&str], out: &str| {
        Command::new(env!("CARGO_BIN_EXE_posespace"))
            .arg("posed")
            .arg(&path)
            .arg("--animation")
            .arg(&path)
            .args(extra)
            .arg("--out")
            .arg(dir.path().join(out))
            .output()
            .unwrap()
    };
    for (extra, out, expected) in [
        (
            &["--clip", "no such clip"][..],
            "a.obj",
            "no clip \"no such clip\"",
        ),
        (&["--time", "NaN"][..], "b.obj", "not a finite number"),
        (&[][..], "c.glb", "written as OBJ"),
    ] {
        let output = run(extra, out);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{extra:?}: {stderr}");
        assert!(stderr.contains(expected), "{extra:?}: {stderr}");
        assert!(!dir.path().join(out).exists());
    }
}
