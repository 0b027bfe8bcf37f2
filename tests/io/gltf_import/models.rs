//! The real models against `expected.json` (computed by an independent parser).

use posespace::mesh::{MeshAsset, import_gltf};
use serde_json::Value;

use super::support::{expected, model};

fn close(got: f64, want: f64) -> bool {
    (got - want).abs() <= 1e-4 * want.abs() + 1e-6
}

/// Compares one imported asset with its `expected.json` entry; returns the mismatches.
fn compare(asset: &MeshAsset, want: &Value) -> Vec<String> {
    let mut bad = Vec::new();
    let mut check = |ok: bool, what: String| {
        if !ok {
            bad.push(what);
        }
    };
    let nodes = want["nodes"].as_u64().unwrap() as usize;
    check(
        asset.nodes.len() == nodes,
        format!("nodes: {} vs {nodes}", asset.nodes.len()),
    );

    let names: Vec<String> = want["animations"]
        .as_array()
        .unwrap()
        .iter()
        .enumerate()
        .map(|(i, n)| {
            n.as_str()
                .map_or_else(|| format!("animation{i}"), str::to_owned)
        })
        .collect();
    let got: Vec<&str> = asset.animations.iter().map(|a| a.name.as_str()).collect();
    check(got == names, format!("animations: {got:?} vs {names:?}"));

    let skins = want["skins"].as_array().unwrap();
    check(
        asset.skins.len() == skins.len(),
        format!("skins: {} vs {}", asset.skins.len(), skins.len()),
    );
    for (s, (skin, want)) in asset.skins.iter().zip(skins).enumerate() {
        let joints = want["joints"].as_u64().unwrap() as usize;
        check(
            skin.joints.len() == joints,
            format!("skin {s} joints: {} vs {joints}", skin.joints.len()),
        );
        check(
            skin.inverse_bind_matrices.len() == joints,
            format!("skin {s} inverse bind matrices"),
        );
    }

    let meshes = want["meshes"].as_array().unwrap();
    check(
        asset.meshes.len() == meshes.len(),
        format!("meshes: {} vs {}", asset.meshes.len(), meshes.len()),
    );
    for (m, (mesh, want)) in asset.meshes.iter().zip(meshes).enumerate() {
        let name = want["name"]
            .as_str()
            .map_or_else(|| format!("mesh{m}"), str::to_owned);
        check(
            mesh.name == name,
            format!("mesh {m} name: {:?} vs {name:?}", mesh.name),
        );
        let prims = want["primitives"].as_array().unwrap();
        check(
            mesh.primitives.len() == prims.len(),
            format!(
                "mesh {m} primitives: {} vs {}",
                mesh.primitives.len(),
                prims.len()
            ),
        );
        let target_count = prims
            .first()
            .map_or(0, |p| p["targets"].as_array().unwrap().len());
        let weights: Vec<f32> = match want["default_weights"].as_array() {
            Some(w) => w.iter().map(|v| v.as_f64().unwrap() as f32).collect(),
            None => vec![0.0; target_count],
        };
        check(
            mesh.default_weights == weights,
            format!(
                "mesh {m} default weights: {:?} vs {weights:?}",
                mesh.default_weights
            ),
        );
        check(
            mesh.target_names.len() == target_count,
            format!("mesh {m} target name count"),
        );
        if let Some(names) = want["target_names"].as_array() {
            let names: Vec<&str> = names.iter().map(|n| n.as_str().unwrap()).collect();
            check(
                mesh.target_names == names,
                format!(
                    "mesh {m} target names: {:?} vs {names:?}",
                    mesh.target_names
                ),
            );
        }
        for (p, (prim, want)) in mesh.primitives.iter().zip(prims).enumerate() {
            let at = format!("mesh {m} primitive {p}");
            let field = |key: &str| want[key].as_u64().unwrap() as usize;
            check(
                prim.positions.len() == field("vertices"),
                format!(
                    "{at} vertices: {} vs {}",
                    prim.positions.len(),
                    field("vertices")
                ),
            );
            check(
                prim.normals.len() == prim.positions.len(),
                format!("{at} one normal per vertex"),
            );
            // Every mode in the models is 4 (triangles), so the index count is as in the file.
            check(want["mode"] == 4, format!("{at} mode"));
            check(
                prim.indices.len() == field("indices"),
                format!(
                    "{at} indices: {} vs {}",
                    prim.indices.len(),
                    field("indices")
                ),
            );
            check(
                prim.indices
                    .iter()
                    .all(|&i| (i as usize) < prim.positions.len()),
                format!("{at} indices in range"),
            );
            let has_normals = want["has_normals"].as_bool().unwrap();
            check(
                prim.normals_generated != has_normals,
                format!("{at} has_normals {has_normals}"),
            );
            check(
                prim.skin.is_some() == want["skinned"].as_bool().unwrap(),
                format!("{at} skinned"),
            );
            if let Some(skin) = &prim.skin {
                check(
                    skin.joints.len() == prim.positions.len()
                        && skin.weights.len() == prim.positions.len(),
                    format!("{at} skin lengths"),
                );
                check(
                    skin.weights
                        .iter()
                        .all(|w| (w.iter().sum::<f32>() - 1.0).abs() <= 1e-3),
                    format!("{at} weights sum to 1"),
                );
            }
            let targets = want["targets"].as_array().unwrap();
            check(
                prim.targets.len() == targets.len(),
                format!("{at} targets: {} vs {}", prim.targets.len(), targets.len()),
            );
            for (t, (target, want)) in prim.targets.iter().zip(targets).enumerate() {
                let at = format!("{at} target {t}");
                let l1 = want["POSITION_l1"].as_f64().unwrap();
                check(
                    close(target.position_l1(), l1),
                    format!("{at} POSITION L1: {} vs {l1}", target.position_l1()),
                );
                let nz = want["POSITION_nonzero_vertices"].as_u64().unwrap() as usize;
                check(
                    target.nonzero_vertices() == nz,
                    format!(
                        "{at} POSITION nonzero: {} vs {nz}",
                        target.nonzero_vertices()
                    ),
                );
                match want.get("NORMAL_l1").and_then(Value::as_f64) {
                    Some(l1) => {
                        let got = target.normal_l1();
                        check(
                            got.is_some_and(|g| close(g, l1)),
                            format!("{at} NORMAL L1: {got:?} vs {l1}"),
                        );
                        let nz = want["NORMAL_nonzero_vertices"].as_u64().unwrap() as usize;
                        check(
                            target.normal_nonzero_vertices() == Some(nz),
                            format!("{at} NORMAL nonzero"),
                        );
                    }
                    None => check(
                        target.normal_deltas.is_none(),
                        format!("{at} has no NORMAL deltas"),
                    ),
                }
            }
        }
    }
    bad
}

#[test]
fn every_model_matches_the_independent_parser() {
    let Some(expected) = expected() else { return };
    let mut failures = Vec::new();
    let mut checked = 0;
    for (relative, want) in expected.as_object().unwrap() {
        let Some(path) = model(relative) else {
            continue;
        };
        match import_gltf(&path) {
            Ok(asset) => {
                failures.extend(
                    compare(&asset, want)
                        .into_iter()
                        .map(|m| format!("{relative}: {m}")),
                );
                checked += 1;
            }
            Err(e) => failures.push(format!("{relative}: import failed: {e}")),
        }
    }
    assert!(
        failures.is_empty(),
        "{} mismatches:\n{}",
        failures.len(),
        failures.join("\n")
    );
    assert_eq!(checked, 8, "expected.json lists the eight shared models");
}

fn load(relative: &str) -> Option<MeshAsset> {
    model(relative).map(|path| import_gltf(&path).unwrap())
}

#[test]
fn robot_expressive_has_its_expressions_and_fixes_weights() {
    let Some(robot) = load("RobotExpressive/RobotExpressive.glb") else {
        return;
    };
    for name in ["Head/Angry", "Head/Surprised", "Head/Sad"] {
        let shape = robot
            .find_shape(name)
            .unwrap_or_else(|| panic!("{name} missing"));
        assert_eq!(robot.meshes[shape.mesh].name, "Head");
    }
    assert_eq!(robot.shapes().len(), 3);
    assert_eq!(robot.skins.len(), 2);
    assert!(robot.skins.iter().all(|s| s.joints.len() == 43));
    assert_eq!(robot.animations.len(), 14);
    // The Khronos validator reports 752 ACCESSOR_WEIGHTS_NON_NORMALIZED errors.
    assert_eq!(
        robot.report.normalized_skin_weights, 752,
        "{:#?}",
        robot.report
    );
}

#[test]
fn fox_is_skinned_and_gets_normals() {
    let Some(fox) = load("Fox/Fox.glb") else {
        return;
    };
    assert_eq!(fox.skins.len(), 1);
    assert_eq!(fox.skins[0].joints.len(), 24);
    assert_eq!(fox.instances.len(), 1);
    assert_eq!(fox.instances[0].skin, Some(0));
    let prim = &fox.meshes[0].primitives[0];
    assert!(prim.normals_generated);
    assert_eq!(fox.report.generated_normals, 1);
    assert!(prim.normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-4));
    let names: Vec<&str> = fox.animations.iter().map(|a| a.name.as_str()).collect();
    assert_eq!(names, ["Survey", "Walk", "Run"]);
    assert!(fox.animations.iter().all(|a| a.duration() > 0.5));
}

#[test]
fn shared_target_is_one_shape() {
    let Some(asset) = load("MorphPrimitivesTest/MorphPrimitivesTest.glb") else {
        return;
    };
    let shapes = asset.shapes();
    assert_eq!(shapes.len(), 1, "{shapes:?}");
    assert_eq!(asset.meshes[shapes[0].mesh].primitives.len(), 2);
}

#[test]
fn target_names_fall_back_to_accessor_names_then_indices() {
    if let Some(cube) = load("AnimatedMorphCube/AnimatedMorphCube.glb") {
        assert_eq!(cube.meshes[0].target_names, ["thin", "angle"]);
        assert!(cube.find_shape("Cube/thin").is_some());
        // NORMAL deltas are read; TANGENT deltas are ignored.
        assert!(
            cube.meshes[0].primitives[0]
                .targets
                .iter()
                .all(|t| t.normal_deltas.is_some())
        );
    }
    if let Some(simple) = load("SimpleMorph/SimpleMorph.gltf") {
        let names: Vec<String> = simple.shapes().into_iter().map(|s| s.name).collect();
        assert_eq!(names, ["mesh0/target0", "mesh0/target1"]);
        assert_eq!(simple.meshes[0].default_weights, [0.5, 0.5]);
    }
}

#[test]
fn sparse_target_without_buffer_view_starts_from_zero() {
    let Some(cube) = load("SparseMorphCube/singleBlendshapeCube_sparse.glb") else {
        return;
    };
    let target = &cube.meshes[0].primitives[0].targets[0];
    assert_eq!(target.position_deltas.len(), 24);
    assert_eq!(target.nonzero_vertices(), 12);
    assert!(cube.find_shape("pCube1/blendShape1.pCube2").is_some());
}

#[test]
fn morph_stress_test_names_all_eight_keys() {
    let Some(asset) = load("MorphStressTest/MorphStressTest.glb") else {
        return;
    };
    let names: Vec<String> = asset.shapes().into_iter().map(|s| s.name).collect();
    assert_eq!(names.len(), 8);
    assert_eq!(names[0], "Cube/Key 1");
    assert_eq!(names[7], "Cube/Key 8");
}
