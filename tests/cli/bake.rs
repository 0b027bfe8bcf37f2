//! `posespace bake` end to end: the real binary on an animation CSV and on a glTF clip of the demo,
//! checked against the engine frame by frame, and its errors.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use posespace::demo::{DEMO_MESH_GLB, DEMO_PROJECT_JSON, demo_project};
use posespace::mesh::{
    Animation, AnimationChannel, ChannelValues, Interpolation, MeshAsset, Node, import_gltf,
    write_glb,
};
use posespace::rig::{Project, RigEvaluator, parse_project, pose_locals, retarget, sample_clip};
use std::path::{Path, PathBuf};
use std::process::Output;

use crate::cli_support::{self, parse_csv};
use cli_support::{assert_input_error, assert_success};

fn bake(args: &[&str]) -> Output {
    cli_support::posespace("bake", args)
}

/// The demo project and mesh in `dir`, the project changed by `edit`; returns the project's path.
fn demo_in(dir: &Path, edit: impl FnOnce(&mut Project)) -> (PathBuf, Project) {
    let mut project = parse_project(Path::new("demo.json"), DEMO_PROJECT_JSON).unwrap();
    edit(&mut project);
    let path = dir.join("demo_arm.project.json");
    std::fs::write(&path, project.to_json()).unwrap();
    std::fs::write(dir.join("demo_arm.glb"), DEMO_MESH_GLB).unwrap();
    (path, project)
}

/// The engine's weight of every driven shape at `values` (one query per frame, no locator kept).
fn engine(project: &Project, values: &[f64]) -> Vec<f64> {
    let evaluator = RigEvaluator::new(project, project.driven_shapes()).unwrap();
    let mut out = vec![0.0; evaluator.shapes.len()];
    let mut at = 0;
    for region in &evaluator.regions {
        let d = region.space.dim();
        for &(sample, w) in region.space.weights(&values[at..at + d]).entries() {
            if let Some(c) = region.sample_shape[sample] {
                out[c] += w;
            }
        }
        at += d;
    }
    out
}

/// A smooth path through the demo's DOF box and out of it: `[abduct, flex, elbow]` at frame `i`.
fn dofs_at(i: usize) -> [f64; 3] {
    let t = i as f64 / 30.0;
    [
        50.0 + 55.0 * (2.0 * t).sin(),
        40.0 + 45.0 * (1.3 * t).cos(),
        75.0 + 72.0 * (0.9 * t + 0.3).sin(),
    ]
}

#[test]
fn a_csv_animation_bakes_to_the_engine_weights() {
    let dir = tempfile::tempdir().unwrap();
    let (project_path, project) = demo_in(dir.path(), |_| {});
    let mut csv = String::from("frame,arm/elbow_flex,arm/shoulder_abduct,arm/shoulder_flex\n");
    for i in 0..240 {
        let [a, f, e] = dofs_at(i);
        csv.push_str(&format!("{},{e},{a},{f}\n", i + 100));
    }
    let anim = dir.path().join("anim.csv");
    std::fs::write(&anim, csv).unwrap();
    let out = bake(&[
        project_path.to_str().unwrap(),
        "--animation",
        anim.to_str().unwrap(),
    ]);
    assert_success(&out);
    let (header, rows) = parse_csv(&out.stdout);
    let mut expected_header = vec!["frame".to_owned()];
    expected_header.extend(project.driven_shapes());
    assert_eq!(header, expected_header);
    assert_eq!(rows.len(), 240);
    for (i, row) in rows.iter().enumerate() {
        assert_eq!(row[0], (i + 100) as f64, "the frame column is kept");
        let want = engine(&project, &dofs_at(i));
        for (got, want) in row[1..].iter().zip(&want) {
            assert!((got - want).abs() <= 1e-12, "frame {i}: {got} != {want}");
        }
    }

    // The same to a file, replaced atomically.
    let weights = dir.path().join("w.csv");
    std::fs::write(&weights, "old").unwrap();
    let to_file = bake(&[
        project_path.to_str().unwrap(),
        "--animation",
        anim.to_str().unwrap(),
        "--out",
        weights.to_str().unwrap(),
    ]);
    assert_success(&to_file);
    assert!(to_file.stdout.is_empty());
    assert_eq!(std::fs::read(&weights).unwrap(), out.stdout);
    let mut names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        ["anim.csv", "demo_arm.glb", "demo_arm.project.json", "w.csv"]
    );
}

#[test]
fn a_dof_without_a_column_stays_at_its_default() {
    let dir = tempfile::tempdir().unwrap();
    let (project_path, project) = demo_in(dir.path(), |p| p.regions[0].dofs[2].default = 100.0);
    let mut csv = String::from("frame,arm/shoulder_flex,arm/shoulder_abduct\n");
    for i in 0..50 {
        let [a, f, _] = dofs_at(i);
        csv.push_str(&format!("{i},{f},{a}\n"));
    }
    let anim = dir.path().join("anim.csv");
    std::fs::write(&anim, csv).unwrap();
    let out = bake(&[
        project_path.to_str().unwrap(),
        "--animation",
        anim.to_str().unwrap(),
    ]);
    assert_success(&out);
    let (_, rows) = parse_csv(&out.stdout);
    for (i, row) in rows.iter().enumerate() {
        let [a, f, _] = dofs_at(i);
        let want = engine(&project, &[a, f, 100.0]);
        for (got, want) in row[1..].iter().zip(&want) {
            assert!((got - want).abs() <= 1e-12, "frame {i}: {got} != {want}");
        }
    }
}

#[test]
fn bad_csv_cells_and_columns_are_located() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (project_path, _) = demo_in(d, |_| {});
    let project_arg = project_path.to_str().unwrap();
    let cases = [
        (
            "nan.csv",
            "frame,arm/elbow_flex\n0,1\n1,nan\n",
            "nan.csv:3:3: 'nan' is not a finite number",
        ),
        (
            "word.csv",
            "frame,arm/elbow_flex\nzero,1\n",
            "word.csv:2:1: 'zero' is not a number",
        ),
        (
            "unknown.csv",
            "frame,arm/elbow_flex,arm/wrist\n0,1,2\n",
            "unknown.csv:1:22: unknown column 'arm/wrist'",
        ),
        (
            "region.csv",
            "frame,leg/knee\n0,1\n",
            "region.csv:1:7: unknown column 'leg/knee'",
        ),
        (
            "noframe.csv",
            "arm/elbow_flex\n1\n",
            "noframe.csv:1:1: no 'frame' column",
        ),
        (
            "wide.csv",
            "frame,arm/elbow_flex\n0,1,2\n",
            "wide.csv:2:5: 3 fields, but the header has 2 columns",
        ),
    ];
    for (name, text, expected) in cases {
        let path = d.join(name);
        std::fs::write(&path, text).unwrap();
        let out = bake(&[project_arg, "--animation", path.to_str().unwrap()]);
        assert_input_error(&out, &[expected]);
    }
    let good = d.join("good.csv");
    std::fs::write(&good, "frame,arm/elbow_flex\n0,1\n").unwrap();
    let out = bake(&[
        project_arg,
        "--animation",
        good.to_str().unwrap(),
        "--clip",
        "x",
    ]);
    assert_input_error(&out, &["--clip and --fps apply to glTF"]);
    let missing = d.join("missing.json");
    let out = bake(&[
        missing.to_str().unwrap(),
        "--animation",
        good.to_str().unwrap(),
    ]);
    assert_input_error(&out, &["missing.json", "cannot read the project"]);
}

/// `nodes` in reverse order (parents and children renumbered), so that a clip written against them
/// only finds the project's joints by name.
fn reversed(nodes: &[Node]) -> Vec<Node> {
    let n = nodes.len();
    let flip = |i: usize| n - 1 - i;
    nodes
        .iter()
        .rev()
        .map(|node| Node {
            name: node.name.clone(),
            parent: node.parent.map(flip),
            children: node.children.iter().map(|&c| flip(c)).collect(),
            rest: node.rest,
        })
        .collect()
}

/// A rotation channel of `node` keyed at `times`.
fn rotations(node: usize, times: &[f32], keys: Vec<glam::Quat>) -> AnimationChannel {
    AnimationChannel {
        node,
        interpolation: Interpolation::Linear,
        times: times.to_vec(),
        values: ChannelValues::Rotation(keys),
    }
}

/// An animation-only `.glb` of the demo skeleton (nodes reversed) with a clip `wave` along [`dofs_at`]
/// (`frames` keys at 30 fps, posed with [`pose_locals`]) and a still clip `idle`.
fn write_demo_clip(path: &Path, frames: usize) {
    let loaded = demo_project().unwrap();
    let asset = &loaded.asset;
    let node = |name: &str| asset.nodes.iter().position(|n| n.name == name).unwrap();
    let (shoulder, elbow) = (node("shoulder"), node("elbow"));
    let times: Vec<f32> = (0..frames).map(|i| i as f32 / 30.0).collect();
    let poses: Vec<_> = (0..frames)
        .map(|i| pose_locals(asset, &loaded.project, &[dofs_at(i).to_vec()]))
        .collect();
    let flip = |i: usize| asset.nodes.len() - 1 - i;
    let wave = Animation {
        name: "wave".into(),
        channels: vec![
            rotations(
                flip(shoulder),
                &times,
                poses.iter().map(|l| l[shoulder].rotation).collect(),
            ),
            rotations(
                flip(elbow),
                &times,
                poses.iter().map(|l| l[elbow].rotation).collect(),
            ),
        ],
    };
    let idle = Animation {
        name: "idle".into(),
        channels: vec![rotations(
            flip(elbow),
            &[0.0, 1.0],
            vec![asset.nodes[elbow].rest.rotation; 2],
        )],
    };
    let clip_asset = MeshAsset {
        name: "anim".into(),
        nodes: reversed(&asset.nodes),
        animations: vec![wave, idle],
        ..MeshAsset::default()
    };
    std::fs::write(path, write_glb(&clip_asset).unwrap()).unwrap();
}

#[test]
fn a_gltf_clip_bakes_to_the_weights_of_its_known_dof_values() {
    let dir = tempfile::tempdir().unwrap();
    let (project_path, project) = demo_in(dir.path(), |_| {});
    let anim = dir.path().join("anim.glb");
    let frames = 91;
    write_demo_clip(&anim, frames);

    // The DOF values read off the clip (swing-twist shoulder, elbow past 90 degrees).
    let loaded = demo_project().unwrap();
    let source = import_gltf(&anim).unwrap();
    let clip = retarget(&source.animations[0], &source.nodes, &loaded.asset.nodes);
    let sampled = sample_clip(&loaded.asset, &loaded.project, &clip, 30.0).unwrap();
    assert_eq!(sampled.times.len(), frames);
    for i in 0..frames {
        for (d, want) in dofs_at(i).iter().enumerate() {
            let got = sampled.values[i * 3 + d];
            assert!(
                (got - want).abs() < 1e-3,
                "frame {i} DOF {d}: {got} != {want}"
            );
        }
    }

    let out = bake(&[
        project_path.to_str().unwrap(),
        "--animation",
        anim.to_str().unwrap(),
        "--clip",
        "wave",
        "--fps",
        "30",
    ]);
    assert_success(&out);
    let (header, rows) = parse_csv(&out.stdout);
    assert_eq!(header[1..], project.driven_shapes()[..]);
    assert_eq!(rows.len(), frames);
    for (i, row) in rows.iter().enumerate() {
        assert_eq!(row[0], i as f64);
        let want = engine(&project, &dofs_at(i));
        for (got, want) in row[1..].iter().zip(&want) {
            assert!((got - want).abs() < 1e-4, "frame {i}: {got} != {want}");
        }
    }

    // Half the frame rate: every other key.
    let half = bake(&[
        project_path.to_str().unwrap(),
        "--animation",
        anim.to_str().unwrap(),
        "--clip",
        "wave",
        "--fps",
        "15",
    ]);
    assert_success(&half);
    let (_, half_rows) = parse_csv(&half.stdout);
    assert_eq!(half_rows.len(), frames.div_ceil(2));
    for (i, row) in half_rows.iter().enumerate() {
        for (a, b) in row[1..].iter().zip(&rows[2 * i][1..]) {
            assert!((a - b).abs() < 1e-5);
        }
    }
}

#[test]
fn clip_errors_list_the_clips() {
    let dir = tempfile::tempdir().unwrap();
    let (project_path, _) = demo_in(dir.path(), |_| {});
    let project_arg = project_path.to_str().unwrap();
    let anim = dir.path().join("anim.glb");
    write_demo_clip(&anim, 10);
    let anim_arg = anim.to_str().unwrap();
    let out = bake(&[project_arg, "--animation", anim_arg, "--clip", "run"]);
    assert_input_error(
        &out,
        &["anim.glb", "no clip \"run\"", "available clips: wave, idle"],
    );
    let out = bake(&[project_arg, "--animation", anim_arg]);
    assert_input_error(&out, &["--clip", "available clips: wave, idle"]);
    let out = bake(&[
        project_arg,
        "--animation",
        anim_arg,
        "--clip",
        "wave",
        "--fps",
        "0",
    ]);
    assert_input_error(&out, &["anim.glb", "frame rate 0 is not a positive number"]);
    // The project's mesh is needed for the skeleton's rest pose.
    std::fs::remove_file(dir.path().join("demo_arm.glb")).unwrap();
    let out = bake(&[project_arg, "--animation", anim_arg, "--clip", "wave"]);
    assert_input_error(&out, &["demo_arm.glb"]);
}
