//! `posespace sculpt` end to end: export, edit the OBJ, import; and every bad input refused with exit
//! status 2, the file and the place, the project left unchanged.

use super::cli_support::{assert_input_error, assert_success, posespace};
use super::support::demo_on_disk;
use glam::{Mat4, Vec3};
use posespace::mesh::obj::read_obj;
use posespace::mesh::{
    Mesh, MeshAsset, MeshInstance, Node, Primitive, Skin, SkinAttributes, Transform, write_glb,
};
use posespace::rig::{Channel, Dof, Pose, Project, Region, RegionSettings, RotationOrder};
use std::path::{Path, PathBuf};

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Writes `posed` of `project` at `pose` (`REGION/DOF=VALUE` settings) to `out`.
fn export(project: &Path, settings: &[&str], out: &Path) {
    let mut args = vec![s(project)];
    for setting in settings {
        args.extend(["--pose", setting]);
    }
    args.extend(["--out", s(out)]);
    assert_success(&posespace("posed", &args));
}

/// The OBJ text with vertex line `index` (0-based among `v` lines) replaced by `f(x, y, z)`.
fn edit_vertices(text: &str, mut f: impl FnMut(usize, [f32; 3]) -> Option<String>) -> String {
    let mut out = String::new();
    let mut v = 0;
    for line in text.lines() {
        if let Some(rest) = line.strip_prefix("v ") {
            let xyz: Vec<f32> = rest
                .split_whitespace()
                .map(|w| w.parse().unwrap())
                .collect();
            match f(v, [xyz[0], xyz[1], xyz[2]]) {
                Some(replacement) => out.push_str(&replacement),
                None => out.push_str(line),
            }
            v += 1;
        } else {
            out.push_str(line);
        }
        out.push('\n');
    }
    out
}

#[test]
fn a_new_user_exports_edits_imports_and_the_pose_shows_the_sculpt() {
    let (dir, project) = demo_on_disk();
    let obj = dir.path().join("pose.obj");
    let settings = ["arm/shoulder_abduct=90", "arm/elbow_flex=90"];
    export(&project, &settings, &obj);
    let text = std::fs::read_to_string(&obj).unwrap();
    let edited = edit_vertices(&text, |i, [x, y, z]| {
        (i % 11 == 0).then(|| format!("v {} {} {}", x, y + 0.02, z))
    });
    std::fs::write(&obj, &edited).unwrap();
    let out = posespace(
        "sculpt",
        &[
            s(&project),
            "--pose",
            "arm/abduct_90_elbow_90",
            "--mesh",
            s(&obj),
        ],
    );
    assert_success(&out);
    let summary = String::from_utf8_lossy(&out.stdout);
    assert!(
        summary.contains("replaced shape \"arm/abduct_90_elbow_90\""),
        "{summary}"
    );
    assert!(dir.path().join("demo_arm.shapes.glb").is_file());
    // The pose now shows the sculpt.
    let again = dir.path().join("again.obj");
    export(&project, &settings, &again);
    let want = read_obj(&obj).unwrap().positions;
    let got = read_obj(&again).unwrap().positions;
    let size = super::support::size_of(&want);
    let error = super::support::max_distance(&want, &got);
    assert!(error <= 1e-5 * size, "{error}");
    // Between poses the corrective blends into the neighbours: halfway, about half of the lift.
    let half = dir.path().join("half.obj");
    export(
        &project,
        &["arm/shoulder_abduct=90", "arm/elbow_flex=80"],
        &half,
    );
    assert_ne!(read_obj(&half).unwrap().positions, got);
    // inspect and the other commands see the sculpted shape.
    let out = posespace("inspect", &[s(&project)]);
    assert_success(&out);
    // A new shape for a new pose, named with --shape.
    let text = std::fs::read_to_string(&project).unwrap();
    let with_pose = text.replacen(
        "\"poses\": [",
        "\"poses\": [\n        {\"name\": \"up_45\", \"values\": [45.0, 0.0, 0.0]},",
        1,
    );
    std::fs::write(&project, with_pose).unwrap();
    let up = dir.path().join("up.obj");
    export(&project, &["arm/shoulder_abduct=45"], &up);
    let edited = edit_vertices(&std::fs::read_to_string(&up).unwrap(), |i, [x, y, z]| {
        (i == 5).then(|| format!("v {} {} {}", x + 0.01, y, z))
    });
    std::fs::write(&up, edited).unwrap();
    let out = posespace(
        "sculpt",
        &[
            s(&project),
            "--pose",
            "arm/up_45",
            "--mesh",
            s(&up),
            "--shape",
            "arm/raise",
        ],
    );
    assert_success(&out);
    let loaded = posespace::rig::load_project(&project).unwrap();
    assert_eq!(
        loaded.project.sculpted.names(),
        ["arm/abduct_90_elbow_90", "arm/raise"]
    );
    assert!(loaded.asset.find_shape("arm/raise").is_some());
}

/// A one-bone skinned triangle fan whose bone can be scaled to zero, with a region on the bone.
fn tiny_rig(dir: &Path, bone_scale: f32, skinned: bool) -> PathBuf {
    let node = |name: &str, parent, scale| Node {
        name: name.into(),
        parent,
        children: Vec::new(),
        rest: Transform {
            translation: Vec3::ZERO,
            rotation: glam::Quat::IDENTITY,
            scale: Vec3::splat(scale),
        },
    };
    let mut nodes = vec![node("root", None, 1.0), node("bone", Some(0), bone_scale)];
    nodes[0].children = vec![1];
    let positions = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(1.0, 1.0, 0.0)];
    let primitive = Primitive {
        normals: vec![Vec3::Z; 4],
        indices: vec![0, 1, 2, 1, 3, 2],
        skin: skinned.then(|| SkinAttributes {
            joints: vec![[1, 0, 0, 0], [1, 0, 0, 0], [0, 0, 0, 0], [0, 1, 0, 0]],
            weights: vec![
                [1.0, 0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0, 0.0],
                [0.5, 0.5, 0.0, 0.0],
            ],
        }),
        positions,
        base_color: [1.0; 4],
        ..Primitive::default()
    };
    let asset = MeshAsset {
        name: "tiny".into(),
        nodes,
        meshes: vec![Mesh {
            name: "sheet".into(),
            primitives: vec![primitive],
            target_names: Vec::new(),
            default_weights: Vec::new(),
        }],
        skins: if skinned {
            vec![Skin {
                name: "skin".into(),
                joints: vec![0, 1],
                inverse_bind_matrices: vec![Mat4::IDENTITY, Mat4::IDENTITY],
                skeleton: None,
            }]
        } else {
            Vec::new()
        },
        instances: vec![MeshInstance {
            node: 0,
            mesh: 0,
            skin: skinned.then_some(0),
            weights: None,
        }],
        ..MeshAsset::default()
    };
    std::fs::write(dir.join("tiny.glb"), write_glb(&asset).unwrap()).unwrap();
    let project = Project {
        mesh: "tiny.glb".into(),
        regions: vec![Region {
            name: "bend".into(),
            dofs: vec![Dof {
                name: "z".into(),
                joint: "bone".into(),
                channel: Channel::RotateZ,
                rotation_order: RotationOrder::Xyz,
                min: 0.0,
                max: 90.0,
                default: 0.0,
            }],
            poses: vec![
                Pose {
                    name: "rest".into(),
                    values: vec![0.0],
                    shape: None,
                    enabled: true,
                },
                Pose {
                    name: "bent".into(),
                    values: vec![60.0],
                    shape: None,
                    enabled: true,
                },
            ],
            settings: RegionSettings::default(),
        }],
        sculpted: Default::default(),
    };
    let path = dir.join("tiny.json");
    posespace::rig::save_project(&project, &path).unwrap();
    path
}

#[test]
fn singular_and_unskinned_poses_are_refused_unless_allowed() {
    let dir = tempfile::tempdir().unwrap();
    let project = tiny_rig(dir.path(), 0.0, true);
    let obj = dir.path().join("bent.obj");
    export(&project, &["bend/z=60"], &obj);
    let moved = edit_vertices(&std::fs::read_to_string(&obj).unwrap(), |_, [x, y, z]| {
        Some(format!("v {} {} {}", x + 0.5, y, z))
    });
    std::fs::write(&obj, moved).unwrap();
    let before = std::fs::read(&project).unwrap();
    let args = [s(&project), "--pose", "bend/bent", "--mesh", s(&obj)];
    assert_input_error(
        &posespace("sculpt", &args),
        &[
            "bent.obj",
            "2 vertices of mesh \"sheet\"",
            "cannot be inverted",
            "0, 1",
            "--allow-singular",
        ],
    );
    assert_eq!(
        std::fs::read(&project).unwrap(),
        before,
        "project unchanged"
    );
    assert!(!dir.path().join("tiny.shapes.glb").exists());
    let mut allowed = args.to_vec();
    allowed.push("--allow-singular");
    let out = posespace("sculpt", &allowed);
    assert_success(&out);
    let loaded = posespace::rig::load_project(&project).unwrap();
    let target = &loaded.asset.meshes[0].primitives[0].targets[0];
    assert_eq!(
        &target.position_deltas[..2],
        [Vec3::ZERO; 2],
        "singular vertices stay zero"
    );
    assert!(
        target.position_deltas[2].length() > 0.4,
        "the others are inverted"
    );

    let rigid_dir = tempfile::tempdir().unwrap();
    let rigid = tiny_rig(rigid_dir.path(), 1.0, false);
    let obj = rigid_dir.path().join("bent.obj");
    export(&rigid, &["bend/z=60"], &obj);
    assert_input_error(
        &posespace(
            "sculpt",
            &[s(&rigid), "--pose", "bend/bent", "--mesh", s(&obj)],
        ),
        &["bent.obj", "mesh \"sheet\" is not skinned"],
    );
}

#[test]
fn every_bad_sculpt_is_exit_2_with_the_place_and_the_project_unchanged() {
    let (dir, project) = demo_on_disk();
    let obj = dir.path().join("pose.obj");
    export(
        &project,
        &["arm/shoulder_abduct=90", "arm/elbow_flex=90"],
        &obj,
    );
    let good = std::fs::read_to_string(&obj).unwrap();
    let before = std::fs::read(&project).unwrap();
    let bad = dir.path().join("bad.obj");
    let sculpt = |pose: &str, text: &str, expected: &[&str]| {
        std::fs::write(&bad, text).unwrap();
        let out = posespace("sculpt", &[s(&project), "--pose", pose, "--mesh", s(&bad)]);
        assert_input_error(&out, expected);
        assert_eq!(
            std::fs::read(&project).unwrap(),
            before,
            "project unchanged"
        );
        assert!(!dir.path().join("demo_arm.shapes.glb").exists());
    };
    let pose = "arm/abduct_90_elbow_90";
    // The first v line is line 3 (a comment and the object come first).
    let nan = edit_vertices(&good, |i, [x, _, z]| {
        (i == 4).then(|| format!("v {x} nan {z}"))
    });
    sculpt(pose, &nan, &["bad.obj:7:", "not a finite number"]);
    let inf = edit_vertices(&good, |i, [_, y, z]| {
        (i == 0).then(|| format!("v -inf {y} {z}"))
    });
    sculpt(pose, &inf, &["bad.obj:3:", "not a finite number"]);
    let fewer = edit_vertices(&good, |i, _| (i == 10).then(String::new));
    sculpt(
        pose,
        &fewer
            .lines()
            .filter(|l| !l.is_empty() && !l.starts_with("f "))
            .map(|l| format!("{l}\n"))
            .collect::<String>(),
        &[
            "bad.obj",
            "the sculpt has 3409 vertices, the mesh has 3410",
            "mesh \"arm\": 3410",
            "object \"arm\" (line 2): 3409",
        ],
    );
    // Vertices 1 and 2 swapped, the faces renumbered the way a tool that reorders them would.
    let mut lines: Vec<String> = good.lines().map(String::from).collect();
    lines.swap(3, 4);
    let swapped: Vec<String> = lines
        .iter()
        .map(|l| {
            if !l.starts_with("f ") {
                return l.clone();
            }
            let corners: Vec<String> = l[2..]
                .split_whitespace()
                .map(|c| {
                    let i: u32 = c.split('/').next().unwrap().parse().unwrap();
                    let j = match i {
                        2 => 3,
                        3 => 2,
                        other => other,
                    };
                    format!("{j}//{j}")
                })
                .collect();
            format!("f {}", corners.join(" "))
        })
        .collect();
    sculpt(
        pose,
        &(swapped.join("\n") + "\n"),
        &["bad.obj", "line ", "vertex order does not match"],
    );
    sculpt("leg/x", &good, &["demo_arm.json", "no region \"leg\""]);
    sculpt(
        "arm/nope",
        &good,
        &["demo_arm.json", "has no pose \"nope\"", "\"elbow_90\""],
    );
    sculpt(pose, "v 1 2\n", &["bad.obj:1:", "3 coordinates"]);
    // A missing sculpt, a folder and an unknown format.
    let missing = dir.path().join("missing.obj");
    assert_input_error(
        &posespace(
            "sculpt",
            &[s(&project), "--pose", pose, "--mesh", s(&missing)],
        ),
        &["missing.obj", "cannot read"],
    );
    let folder = dir.path().join("folder.obj");
    std::fs::create_dir(&folder).unwrap();
    assert_input_error(
        &posespace(
            "sculpt",
            &[s(&project), "--pose", pose, "--mesh", s(&folder)],
        ),
        &["folder.obj", "not a regular file"],
    );
    assert_input_error(
        &posespace(
            "sculpt",
            &[s(&project), "--pose", pose, "--mesh", s(&project)],
        ),
        &["demo_arm.json", "must be .obj"],
    );
    // A FIFO is refused at once, never waited on.
    let fifo = dir.path().join("fifo.obj");
    if std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|st| st.success())
    {
        assert_input_error(
            &posespace("sculpt", &[s(&project), "--pose", pose, "--mesh", s(&fifo)]),
            &["fifo.obj", "a FIFO"],
        );
    }
    assert_eq!(std::fs::read(&project).unwrap(), before);
}

#[test]
fn a_glb_sculpt_works_like_an_obj_one() {
    let (dir, project) = demo_on_disk();
    let glb = dir.path().join("pose.glb");
    export(&project, &["arm/elbow_flex=90"], &glb);
    // Unchanged: the pose's shape is kept exactly, no vertex counts as sculpted.
    let out = posespace(
        "sculpt",
        &[s(&project), "--pose", "arm/elbow_90", "--mesh", s(&glb)],
    );
    assert_success(&out);
    let summary = String::from_utf8_lossy(&out.stdout);
    assert!(
        summary.contains(": 0 of 3410 vertices sculpted"),
        "{summary}"
    );
    let shipped = posespace::demo::demo_project().unwrap();
    let loaded = posespace::rig::load_project(&project).unwrap();
    let t = loaded.asset.find_shape("arm/elbow_90").unwrap().target;
    assert_eq!(
        loaded.asset.meshes[0].primitives[0].targets[t].position_deltas,
        shipped.asset.meshes[0].primitives[0].targets[t].position_deltas
    );
    // A glb of another mesh is refused with its counts.
    let other = dir.path().join("other.glb");
    let tiny = tempfile::tempdir().unwrap();
    let tiny_project = tiny_rig(tiny.path(), 1.0, true);
    export(&tiny_project, &[], &other);
    let before = std::fs::read(&project).unwrap();
    assert_input_error(
        &posespace(
            "sculpt",
            &[s(&project), "--pose", "arm/elbow_90", "--mesh", s(&other)],
        ),
        &["other.glb", "the sculpt has 4 vertices, the mesh has 3410"],
    );
    assert_eq!(std::fs::read(&project).unwrap(), before);
}
