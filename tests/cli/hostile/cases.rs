//! The cases of issue 13 that a user can reach from the command line, each a regression test: planted
//! symlinks (2), special files (3), the quadratic error list (4), overflowing pose values (6), long
//! names (7), what a killed write leaves (8).

use super::support::{assert_input_error, demo_dir, demo_json, make_fifo, run, run_guarded, text};
use std::path::Path;
use std::time::Duration;

const ANIMATION: &str = "frame,arm/elbow_flex\n0,0\n1,45\n2,90\n";

fn write_project(dir: &Path, name: &str, json: &serde_json::Value) -> std::path::PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, serde_json::to_string_pretty(json).unwrap()).unwrap();
    path
}

/// Case 2: a symlink planted at the old fixed temporary name `.F.json.saving` was written through.
#[cfg(unix)]
#[test]
fn outputs_are_never_written_through_a_planted_symlink() {
    let (dir, project) = demo_dir();
    let victim = dir.path().join("victim.txt");
    std::fs::write(&victim, "precious").unwrap();
    let animation = dir.path().join("anim.csv");
    std::fs::write(&animation, ANIMATION).unwrap();
    for (command, out_name) in [("export", "F.json"), ("bake", "W.csv")] {
        let out = dir.path().join(out_name);
        std::os::unix::fs::symlink(&victim, dir.path().join(format!(".{out_name}.saving")))
            .unwrap();
        let mut args = vec![command, text(&project), "--out", text(&out)];
        if command == "bake" {
            args.extend(["--animation", text(&animation)]);
        }
        let result = run(&args);
        assert!(
            result.status.success(),
            "{command}: {}",
            String::from_utf8_lossy(&result.stderr)
        );
        assert_eq!(
            std::fs::read_to_string(&victim).unwrap(),
            "precious",
            "{command}"
        );
        let meta = std::fs::symlink_metadata(&out).unwrap();
        assert!(
            meta.is_file(),
            "{command}: {out_name} is a regular file, not a link"
        );
    }
}

/// Case 2 also for the project save itself, through the library.
#[cfg(unix)]
#[test]
fn the_project_save_replaces_a_symlink_instead_of_writing_through_it() {
    let (dir, project_path) = demo_dir();
    let victim = dir.path().join("victim.txt");
    std::fs::write(&victim, "precious").unwrap();
    std::os::unix::fs::symlink(&victim, dir.path().join(".arm.posespace.json.saving")).unwrap();
    let project = posespace::rig::read_project(&project_path).unwrap();
    posespace::rig::save_project(&project, &project_path).unwrap();
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
    // A symlink at the target itself is replaced, not followed.
    let linked = dir.path().join("linked.json");
    std::os::unix::fs::symlink(&victim, &linked).unwrap();
    posespace::rig::save_project(&project, &linked).unwrap();
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
    assert!(std::fs::symlink_metadata(&linked).unwrap().is_file());
}

/// Case 3: a FIFO as the project, its mesh, a CSV or a glTF buffer hung until killed.
#[cfg(unix)]
#[test]
fn fifos_are_refused_without_blocking() {
    let (dir, project) = demo_dir();
    let guard = Duration::from_secs(60);
    let fifo = dir.path().join("pipe");
    make_fifo(&fifo);

    // As the project.
    let out = run_guarded(&["inspect", text(&fifo)], guard);
    assert_ne!(out.status.code(), Some(0));
    let fifo_json = dir.path().join("pipe.json");
    make_fifo(&fifo_json);
    let out = run_guarded(&["export", text(&fifo_json), "--out", "/dev/null/x"], guard);
    assert_input_error(&out, &["pipe.json", "not a regular file (a FIFO)"]);

    // As the project's mesh.
    let mut json = demo_json();
    json["mesh"] = "mesh_pipe.glb".into();
    make_fifo(&dir.path().join("mesh_pipe.glb"));
    let p = write_project(dir.path(), "fifo_mesh.json", &json);
    let out = run_guarded(&["inspect", text(&p)], guard);
    assert_input_error(&out, &["mesh_pipe.glb", "not a regular file (a FIFO)"]);

    // As a CSV (bake's animation, weights' samples).
    let csv = dir.path().join("anim.csv");
    make_fifo(&csv);
    let out = run_guarded(&["bake", text(&project), "--animation", text(&csv)], guard);
    assert_input_error(&out, &["anim.csv", "not a regular file (a FIFO)"]);
    let queries = dir.path().join("q.csv");
    std::fs::write(&queries, "a\n0\n").unwrap();
    let out = run_guarded(
        &[
            "weights",
            "--samples",
            text(&csv),
            "--queries",
            text(&queries),
        ],
        guard,
    );
    assert_input_error(&out, &["anim.csv", "not a regular file (a FIFO)"]);

    // As a glTF buffer URI inside the model's folder.
    let model = dir.path().join("model.gltf");
    std::fs::write(
        &model,
        r#"{"asset":{"version":"2.0"},"buffers":[{"uri":"buffer_pipe.bin","byteLength":12}],
           "bufferViews":[{"buffer":0,"byteLength":12}],
           "accessors":[{"bufferView":0,"componentType":5126,"count":1,"type":"VEC3",
                         "min":[0,0,0],"max":[0,0,0]}],
           "meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],
           "nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}]}"#,
    )
    .unwrap();
    make_fifo(&dir.path().join("buffer_pipe.bin"));
    let out = run_guarded(&["inspect", text(&model)], guard);
    assert_input_error(&out, &["buffer_pipe.bin", "not a regular file (a FIFO)"]);
}

/// Case 3: `/dev/zero` (or a link to it, or to `/dev/urandom`) as a project, CSV or mesh grew to
/// gigabytes before failing.
#[cfg(unix)]
#[test]
fn devices_and_links_to_devices_are_refused_at_once() {
    if !Path::new("/dev/zero").exists() {
        return;
    }
    let (dir, project) = demo_dir();
    let link = dir.path().join("zero.json");
    std::os::unix::fs::symlink("/dev/zero", &link).unwrap();
    let random = dir.path().join("random.csv");
    std::os::unix::fs::symlink("/dev/urandom", &random).unwrap();
    let guard = Duration::from_secs(60);
    for file in ["/dev/zero", text(&link)] {
        let out = run_guarded(
            &["export", file, "--out", text(&dir.path().join("o.json"))],
            guard,
        );
        assert_input_error(&out, &["not a regular file (a character device)"]);
    }
    let out = run_guarded(&["inspect", "/dev/zero"], guard);
    assert_ne!(out.status.code(), Some(0));
    for csv in ["/dev/zero", text(&random)] {
        let out = run_guarded(&["bake", text(&project), "--animation", csv], guard);
        assert_input_error(&out, &[csv, "not a regular file (a character device)"]);
    }
    let mut json = demo_json();
    json["mesh"] = "zero.glb".into();
    std::os::unix::fs::symlink("/dev/zero", dir.path().join("zero.glb")).unwrap();
    let p = write_project(dir.path(), "zero_mesh.json", &json);
    let out = run_guarded(&["inspect", text(&p)], guard);
    assert_input_error(
        &out,
        &["zero.glb", "not a regular file (a character device)"],
    );
}

/// Case 3: the size cap says what it was.
#[test]
fn a_file_over_the_cap_says_its_size_and_the_cap() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("big.json");
    std::fs::write(&path, vec![b' '; 100]).unwrap();
    let err = posespace::fileio::read_regular_file(&path, 64).unwrap_err();
    assert_eq!(
        err.to_string(),
        "the file has 100 bytes, more than the limit of 64 bytes"
    );
    let err = posespace::rig::read_project(&path).unwrap_err().to_string();
    assert!(err.contains("big.json"), "{err}");
}

/// Case 4: 5,000 enabled poses at identical values reported 12,497,500 problems (919 MB of stderr).
#[test]
fn identical_poses_give_a_bounded_error_list() {
    let (dir, _) = demo_dir();
    let mut json = demo_json();
    let poses: Vec<serde_json::Value> = (0..5000)
        .map(|i| serde_json::json!({"name": format!("p{i}"), "values": [10.0, 10.0, 10.0]}))
        .collect();
    json["regions"][0]["poses"] = poses.into();
    let p = write_project(dir.path(), "same.json", &json);
    let err = posespace::rig::read_project(&p).unwrap_err();
    let posespace::rig::ProjectError::Invalid { problems, .. } = &err else {
        panic!("{err}");
    };
    let repeats = problems
        .iter()
        .filter(|p| p.message.contains("is the same pose as \"p0\""))
        .count();
    assert_eq!(repeats, 4999, "each repeated pose once, against the first");
    // The other one: the demo's rest pose is gone.
    assert_eq!(problems.len(), 5000);
    let message = err.to_string();
    assert!(message.len() < 10_000, "{} bytes of message", message.len());
    assert!(message.contains("5000 problems"), "{message:.200}");
    assert!(message.contains("and 4950 more"), "{message:.200}");
    // And on the command line: a short stderr with exit status 2.
    let out = run(&["inspect", text(&p)]);
    assert_input_error(&out, &["and 4950 more"]);
    assert!(out.stderr.len() < 10_000);
}

/// Case 6: a pose value of 1e308 (the normalisation overflows) must be the same validation error
/// (exit 2, naming the value) in `inspect`, `export` and `bake`, not exit 0 in one and an "internal
/// error" in the others.
#[test]
fn overflowing_pose_values_are_one_validation_error_everywhere() {
    let (dir, _) = demo_dir();
    let animation = dir.path().join("anim.csv");
    std::fs::write(&animation, ANIMATION).unwrap();
    for value in [1e308, -1e308, f64::MAX] {
        let mut json = demo_json();
        json["regions"][0]["poses"][1]["values"][2] = value.into();
        let p = write_project(dir.path(), "huge.json", &json);
        let expected = ["huge.json", "regions[0].poses[1].values[2]"];
        let inspect = run(&["inspect", text(&p)]);
        assert_input_error(&inspect, &expected);
        let export = run(&[
            "export",
            text(&p),
            "--out",
            text(&dir.path().join("x.json")),
        ]);
        assert_input_error(&export, &expected);
        let bake = run(&["bake", text(&p), "--animation", text(&animation)]);
        assert_input_error(&bake, &expected);
        for out in [&inspect, &export, &bake] {
            let err = String::from_utf8_lossy(&out.stderr);
            assert!(!err.contains("internal"), "{err}");
        }
        assert_eq!(inspect.stderr, export.stderr, "the same message");
    }
}

/// Case 7: a 64 MiB name took 2.4 GB of memory and 1.3 GB of `inspect --json`; names over 1,024
/// bytes are an error naming the field.
#[test]
fn long_names_are_an_error_naming_the_field() {
    let (dir, _) = demo_dir();
    let long = "x".repeat(1025);
    for (field, at) in [
        ("pose", "regions[0].poses[2].name"),
        ("dof", "regions[0].dofs[1].name"),
        ("region", "regions[0].name"),
        ("mesh", "mesh"),
    ] {
        let mut json = demo_json();
        match field {
            "pose" => json["regions"][0]["poses"][2]["name"] = long.clone().into(),
            "dof" => json["regions"][0]["dofs"][1]["name"] = long.clone().into(),
            "region" => json["regions"][0]["name"] = long.clone().into(),
            _ => json["mesh"] = long.clone().into(),
        }
        let p = write_project(dir.path(), "long.json", &json);
        let out = run(&["inspect", "--json", text(&p)]);
        assert_input_error(&out, &[at, "1025 bytes", "at most 1024"]);
        assert!(out.stderr.len() < 2_000, "the name is not repeated");
    }
    // 1,024 bytes is still a name.
    let mut json = demo_json();
    json["regions"][0]["poses"][2]["name"] = "y".repeat(1024).into();
    let p = write_project(dir.path(), "fine.json", &json);
    assert!(posespace::rig::read_project(&p).is_ok());
    // A 32 MiB name: refused with a short message; a 64 MiB one makes the file pass the project
    // size cap, which says so.
    for (mib, expected) in [
        (32, "regions[0].poses[3].name: a name of 33554432 bytes"),
        (64, "more than the limit of 67108864 bytes"),
    ] {
        let mut json = demo_json();
        json["regions"][0]["poses"][3]["name"] = "z".repeat(mib << 20).into();
        let p = write_project(dir.path(), "huge_name.json", &json);
        drop(json);
        let out = run(&["inspect", "--json", text(&p)]);
        assert_input_error(&out, &["huge_name.json", expected]);
        assert!(out.stdout.is_empty() && out.stderr.len() < 2_000);
    }
}

/// Case 7 for meshes: a glTF mesh or target name over 1,024 bytes is an error naming the field.
#[test]
fn long_mesh_names_are_an_error_naming_the_field() {
    let long = "m".repeat(70_000);
    let model = format!(
        r#"{{"asset":{{"version":"2.0"}},"meshes":[{{"name":"{long}","primitives":[]}}]}}"#
    );
    let err = posespace::mesh::import_gltf_slice(model.as_bytes(), None, "long.gltf")
        .unwrap_err()
        .to_string();
    assert!(err.contains("long.gltf: meshes[0].name"), "{err:.300}");
    assert!(err.contains("70000 bytes") && err.len() < 500, "{err:.300}");
    let model = format!(
        r#"{{"asset":{{"version":"2.0"}},"meshes":[{{"primitives":[],"extras":{{"targetNames":["a","{long}"]}}}}]}}"#
    );
    let err = posespace::mesh::import_gltf_slice(model.as_bytes(), None, "t.gltf")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("meshes[0].extras.targetNames[1]"),
        "{err:.300}"
    );
}

/// Case 8: a killed `bake --out` leaves its temporary (random name, in the target's folder); the next
/// write of the same target removes it once it is stale, and a fresh one (a write in progress) is kept.
#[test]
fn the_next_write_removes_what_a_killed_write_left() {
    let (dir, project) = demo_dir();
    let animation = dir.path().join("anim.csv");
    std::fs::write(&animation, ANIMATION).unwrap();
    let out = dir.path().join("W.csv");
    let stale = dir.path().join(".W.csv.Xy12Ab.saving");
    let fresh = dir.path().join(".W.csv.Zz98Qq.saving");
    let unrelated = dir.path().join(".Other.csv.Xy12Ab.saving");
    for f in [&stale, &fresh, &unrelated] {
        std::fs::write(f, "half a bake").unwrap();
    }
    let old = std::time::SystemTime::now() - Duration::from_secs(3600);
    for f in [&stale, &unrelated] {
        std::fs::File::options()
            .write(true)
            .open(f)
            .unwrap()
            .set_modified(old)
            .unwrap();
    }
    let result = run(&[
        "bake",
        text(&project),
        "--animation",
        text(&animation),
        "--out",
        text(&out),
    ]);
    assert!(result.status.success());
    assert!(!stale.exists(), "the stale temporary of W.csv is removed");
    assert!(fresh.exists(), "a fresh one may be a write in progress");
    assert!(unrelated.exists(), "another target's temporary is not ours");
    assert!(std::fs::read_to_string(&out).unwrap().starts_with("frame"));
}

/// Case 8: `#` lines of a CSV are comments (documented in the README).
#[test]
fn hash_lines_in_csvs_are_comments() {
    let (dir, project) = demo_dir();
    let plain = dir.path().join("plain.csv");
    std::fs::write(&plain, ANIMATION).unwrap();
    let commented = dir.path().join("commented.csv");
    std::fs::write(
        &commented,
        format!(
            "# an animation\n{}  # not a frame\n",
            ANIMATION.replace("\n1,", "\n# 9,9\n1,")
        ),
    )
    .unwrap();
    let a = run(&["bake", text(&project), "--animation", text(&plain)]);
    let b = run(&["bake", text(&project), "--animation", text(&commented)]);
    assert!(a.status.success() && b.status.success());
    assert_eq!(a.stdout, b.stdout);
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    assert!(readme.contains("`#` are comments"), "the README says so");
}
