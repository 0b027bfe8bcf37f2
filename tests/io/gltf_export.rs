#![allow(clippy::unwrap_used, clippy::expect_used)]
//! The GLB writer: round trips through the importer, the container rules, determinism and
//! refusals.

mod support {
    use glam::{Mat4, Quat, Vec3};
    use posespace::mesh::{
        Animation, AnimationChannel, ChannelValues, Interpolation, Mesh, MeshAsset, MeshInstance,
        MorphTarget, Node, Primitive, Skin, SkinAttributes, Transform,
    };

    /// Compares everything the writer writes (rotations up to the importer's normalisation).
    pub fn assert_same_asset(a: &MeshAsset, b: &MeshAsset) {
        assert_eq!(a.nodes.len(), b.nodes.len());
        for (x, y) in a.nodes.iter().zip(&b.nodes) {
            assert_eq!(
                (&x.name, x.parent, &x.children),
                (&y.name, y.parent, &y.children)
            );
            assert_eq!(x.rest.translation, y.rest.translation, "{}", x.name);
            assert_eq!(x.rest.scale, y.rest.scale, "{}", x.name);
            assert!(
                x.rest.rotation.abs_diff_eq(y.rest.rotation, 1e-7),
                "{}",
                x.name
            );
        }
        assert_eq!(a.meshes.len(), b.meshes.len());
        for (x, y) in a.meshes.iter().zip(&b.meshes) {
            assert_eq!(x.name, y.name);
            assert_eq!(x.target_names, y.target_names);
            assert_eq!(x.default_weights, y.default_weights);
            assert_eq!(x.primitives.len(), y.primitives.len());
            for (p, q) in x.primitives.iter().zip(&y.primitives) {
                assert_eq!(p.positions, q.positions);
                assert_eq!(p.normals, q.normals);
                assert_eq!(p.indices, q.indices);
                assert_eq!(p.targets, q.targets);
                assert_eq!(p.skin, q.skin);
                assert_eq!(p.base_color, q.base_color);
            }
        }
        assert_eq!(a.skins, b.skins);
        assert_eq!(a.instances, b.instances);
        assert_eq!(a.animations.len(), b.animations.len());
        for (x, y) in a.animations.iter().zip(&b.animations) {
            assert_eq!(x.name, y.name);
            for (c, d) in x.channels.iter().zip(&y.channels) {
                assert_eq!(
                    (c.node, c.interpolation, &c.times),
                    (d.node, d.interpolation, &d.times)
                );
                match (&c.values, &d.values) {
                    (ChannelValues::Rotation(r), ChannelValues::Rotation(s)) => {
                        for (q, t) in r.iter().zip(s) {
                            assert!(q.abs_diff_eq(*t, 1e-7));
                        }
                    }
                    (v, w) => assert_eq!(v, w),
                }
            }
        }
    }

    fn node(name: &str, parent: Option<usize>, children: Vec<usize>, rest: Transform) -> Node {
        Node {
            name: name.into(),
            parent,
            children,
            rest,
        }
    }

    /// A small asset that uses every feature the writer has: two primitives (one skinned,
    /// coloured, with two morph targets, one without normal deltas), a skin, a non-trivial
    /// hierarchy, instance weights, default weights and three kinds of animation channel.
    pub fn hand_built() -> MeshAsset {
        let joint_rest = Transform {
            translation: Vec3::new(0.0, 1.0, 0.0),
            rotation: Quat::from_rotation_z(0.3),
            scale: Vec3::new(1.0, 2.0, 1.0),
        };
        let nodes = vec![
            node(
                "root",
                None,
                vec![1],
                Transform {
                    translation: Vec3::new(0.5, 0.0, -0.25),
                    ..Transform::IDENTITY
                },
            ),
            node("joint", Some(0), Vec::new(), joint_rest),
            node("quad", None, Vec::new(), Transform::IDENTITY),
            node("plain", None, Vec::new(), Transform::IDENTITY),
        ];
        let world = [
            Mat4::from_translation(Vec3::new(0.5, 0.0, -0.25)),
            Mat4::from_translation(Vec3::new(0.5, 0.0, -0.25)) * joint_rest.to_mat4(),
        ];
        let positions = vec![
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(0.0, 1.0, 0.1),
        ];
        let skinned = Primitive {
            normals: vec![Vec3::Z; 4],
            positions: positions.clone(),
            normals_generated: false,
            indices: vec![0, 1, 2, 0, 2, 3],
            targets: vec![
                MorphTarget {
                    position_deltas: vec![Vec3::ZERO, Vec3::X * 0.1, Vec3::ZERO, Vec3::Y * -0.2],
                    normal_deltas: Some(vec![
                        Vec3::ZERO,
                        Vec3::new(0.1, 0.0, -0.01),
                        Vec3::ZERO,
                        Vec3::ZERO,
                    ]),
                },
                MorphTarget {
                    position_deltas: vec![Vec3::Z * 0.3; 4],
                    normal_deltas: None,
                },
            ],
            skin: Some(SkinAttributes {
                joints: vec![[0, 0, 0, 0], [0, 1, 0, 0], [1, 0, 0, 0], [1, 0, 0, 0]],
                weights: vec![
                    [1.0, 0.0, 0.0, 0.0],
                    [0.25, 0.75, 0.0, 0.0],
                    [1.0, 0.0, 0.0, 0.0],
                    [1.0, 0.0, 0.0, 0.0],
                ],
            }),
            base_color: [0.2, 0.4, 0.6, 1.0],
        };
        let mut second = skinned.clone();
        second
            .positions
            .iter_mut()
            .for_each(|p| *p += Vec3::X * 2.0);
        second.base_color = [1.0; 4];
        let plain = Primitive {
            positions: positions.clone(),
            normals: vec![Vec3::Z; 4],
            indices: vec![0, 1, 2],
            base_color: [0.2, 0.4, 0.6, 1.0],
            ..Primitive::default()
        };
        MeshAsset {
            name: "hand_built".into(),
            nodes,
            meshes: vec![
                Mesh {
                    name: "quad".into(),
                    primitives: vec![skinned, second],
                    target_names: vec!["lift".into(), "push".into()],
                    default_weights: vec![0.0, 0.5],
                },
                Mesh {
                    name: "plain".into(),
                    primitives: vec![plain],
                    target_names: Vec::new(),
                    default_weights: Vec::new(),
                },
            ],
            skins: vec![Skin {
                name: "skin".into(),
                joints: vec![0, 1],
                inverse_bind_matrices: world.iter().map(|m| m.inverse()).collect(),
                skeleton: Some(0),
            }],
            instances: vec![
                MeshInstance {
                    node: 2,
                    mesh: 0,
                    skin: Some(0),
                    weights: Some(vec![0.25, 0.0]),
                },
                MeshInstance {
                    node: 3,
                    mesh: 1,
                    skin: None,
                    weights: None,
                },
            ],
            animations: vec![Animation {
                name: "wave".into(),
                channels: vec![
                    AnimationChannel {
                        node: 1,
                        interpolation: Interpolation::Linear,
                        times: vec![0.0, 0.5, 1.0],
                        values: ChannelValues::Rotation(vec![
                            Quat::IDENTITY,
                            Quat::from_rotation_x(0.5),
                            Quat::from_rotation_x(1.0),
                        ]),
                    },
                    AnimationChannel {
                        node: 0,
                        interpolation: Interpolation::Step,
                        times: vec![0.0, 1.0],
                        values: ChannelValues::Translation(vec![Vec3::ZERO, Vec3::ONE]),
                    },
                    AnimationChannel {
                        node: 2,
                        interpolation: Interpolation::CubicSpline,
                        times: vec![0.0, 1.0],
                        // 2 keys × (in, value, out) × 2 targets.
                        values: ChannelValues::Weights(vec![
                            0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.5, 0.0, 0.0,
                        ]),
                    },
                ],
            }],
            report: Default::default(),
            source: Default::default(),
        }
    }
}

use posespace::mesh::{ExportError, MeshAsset, import_gltf_slice, write_glb};
use support::{assert_same_asset, hand_built};

fn u32_at(bytes: &[u8], at: usize) -> u32 {
    u32::from_le_bytes(bytes[at..at + 4].try_into().unwrap())
}

/// Checks the GLB container and the JSON's layout rules; returns the JSON.
fn check_container(bytes: &[u8]) -> serde_json::Value {
    assert_eq!(&bytes[0..4], b"glTF");
    assert_eq!(u32_at(bytes, 4), 2);
    assert_eq!(u32_at(bytes, 8) as usize, bytes.len());
    assert_eq!(bytes.len() % 4, 0);
    let json_len = u32_at(bytes, 12) as usize;
    assert_eq!(u32_at(bytes, 16), 0x4E4F_534A);
    assert_eq!(json_len % 4, 0);
    let json_bytes = &bytes[20..20 + json_len];
    let text = std::str::from_utf8(json_bytes).unwrap();
    // Padding is spaces, which JSON parsers skip.
    let json: serde_json::Value = serde_json::from_str(text).unwrap();
    assert!(!text.trim_end().ends_with(' ') || text.ends_with('}'));
    let bin_at = 20 + json_len;
    let bin_len = u32_at(bytes, bin_at) as usize;
    assert_eq!(u32_at(bytes, bin_at + 4), 0x004E_4942);
    assert_eq!(bin_len % 4, 0);
    assert_eq!(bin_at + 8 + bin_len, bytes.len());
    assert_eq!(json["asset"]["version"], "2.0");
    assert_eq!(
        json["buffers"][0]["byteLength"].as_u64().unwrap() as usize,
        bin_len
    );
    assert!(json["buffers"][0].get("uri").is_none());
    for view in json["bufferViews"].as_array().unwrap() {
        let offset = view["byteOffset"].as_u64().unwrap() as usize;
        let length = view["byteLength"].as_u64().unwrap() as usize;
        assert_eq!(offset % 4, 0, "bufferView offsets are 4-byte aligned");
        assert!(offset + length <= bin_len);
    }
    // POSITION accessors (mesh and morph target) carry min and max, and they are right.
    let bin = &bytes[bin_at + 8..];
    let accessors = json["accessors"].as_array().unwrap();
    let mut positions = Vec::new();
    for mesh in json["meshes"].as_array().unwrap() {
        for primitive in mesh["primitives"].as_array().unwrap() {
            positions.push(primitive["attributes"]["POSITION"].as_u64().unwrap());
            for target in primitive["targets"].as_array().into_iter().flatten() {
                positions.push(target["POSITION"].as_u64().unwrap());
            }
        }
    }
    for p in positions {
        let accessor = &accessors[p as usize];
        let view = &json["bufferViews"][accessor["bufferView"].as_u64().unwrap() as usize];
        let offset = view["byteOffset"].as_u64().unwrap() as usize;
        let count = accessor["count"].as_u64().unwrap() as usize;
        for c in 0..3 {
            let values = (0..count).map(|i| {
                f32::from_le_bytes(bin[offset + 12 * i + 4 * c..][..4].try_into().unwrap())
            });
            let (lo, hi) = values.fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            });
            assert_eq!(accessor["min"][c].as_f64().unwrap(), f64::from(lo));
            assert_eq!(accessor["max"][c].as_f64().unwrap(), f64::from(hi));
        }
    }
    json
}

#[test]
fn hand_built_asset_round_trips() {
    let asset = hand_built();
    let bytes = write_glb(&asset).unwrap();
    let json = check_container(&bytes);
    assert_eq!(json["meshes"][0]["extras"]["targetNames"][1], "push");
    assert_eq!(json["accessors"][0]["componentType"], 5126);
    let back = import_gltf_slice(&bytes, None, "hand_built.glb").unwrap();
    assert_eq!(back.name, "hand_built");
    assert!(
        back.report.warnings.is_empty(),
        "{:?}",
        back.report.warnings
    );
    assert_same_asset(&asset, &back);
    // Writing what was read gives the same bytes again.
    assert_eq!(write_glb(&back).unwrap(), bytes);
}

#[test]
fn output_is_deterministic() {
    let a = write_glb(&hand_built()).unwrap();
    let b = write_glb(&hand_built().clone()).unwrap();
    assert_eq!(a, b);
}

#[test]
fn empty_asset_is_a_valid_file() {
    let bytes = write_glb(&MeshAsset::default()).unwrap();
    assert_eq!(u32_at(&bytes, 8) as usize, bytes.len());
    let json_len = u32_at(&bytes, 12) as usize;
    assert_eq!(bytes.len(), 20 + json_len, "no BIN chunk without data");
    let back = import_gltf_slice(&bytes, None, "empty.glb").unwrap();
    assert!(back.nodes.is_empty() && back.meshes.is_empty());
}

fn refused(asset: &MeshAsset) -> ExportError {
    write_glb(asset).expect_err("the writer should refuse this asset")
}

#[test]
fn broken_assets_are_refused_not_written() {
    let mut a = hand_built();
    a.meshes[0].primitives[0].normals.pop();
    assert!(matches!(
        refused(&a),
        ExportError::Length {
            expected: 4,
            found: 3,
            ..
        }
    ));

    let mut a = hand_built();
    a.meshes[0].primitives[1].targets[0]
        .position_deltas
        .push(glam::Vec3::ZERO);
    assert!(matches!(refused(&a), ExportError::Length { .. }));

    let mut a = hand_built();
    a.meshes[0].primitives[0].indices[4] = 9;
    assert!(refused(&a).to_string().contains("index 4 is 9"));

    let mut a = hand_built();
    a.meshes[0].primitives[0].indices.pop();
    assert!(matches!(refused(&a), ExportError::Invalid { .. }));

    let mut a = hand_built();
    a.meshes[0].primitives[0].skin.as_mut().unwrap().joints[1][1] = 2;
    assert!(refused(&a).to_string().contains("joint 2 is out of range"));

    let mut a = hand_built();
    a.meshes[0].primitives[0].positions[2].y = f32::NAN;
    assert!(matches!(refused(&a), ExportError::NonFinite { .. }));

    let mut a = hand_built();
    a.meshes[0].target_names.pop();
    assert!(matches!(refused(&a), ExportError::Length { .. }));

    let mut a = hand_built();
    a.instances[0].skin = Some(3);
    assert!(refused(&a).to_string().contains("skin 3 does not exist"));

    let mut a = hand_built();
    a.instances[1].node = 2;
    assert!(refused(&a).to_string().contains("already shows a mesh"));

    let mut a = hand_built();
    a.nodes[1].parent = None;
    assert!(refused(&a).to_string().contains("children lists"));

    let mut a = hand_built();
    a.nodes[0].parent = Some(1);
    a.nodes[1].children = vec![0];
    assert!(refused(&a).to_string().contains("cycle"));

    let mut a = hand_built();
    a.skins[0].inverse_bind_matrices.pop();
    assert!(matches!(refused(&a), ExportError::Length { .. }));

    let mut a = hand_built();
    a.animations[0].channels[2].values = posespace::mesh::ChannelValues::Weights(vec![0.0; 5]);
    assert!(matches!(
        refused(&a),
        ExportError::Length {
            expected: 12,
            found: 5,
            ..
        }
    ));

    let mut a = hand_built();
    a.animations[0].channels[0].times = vec![1.0, 0.5, 2.0];
    assert!(refused(&a).to_string().contains("decrease"));
}

#[test]
fn big_meshes_use_u32_indices() {
    let mut a = hand_built();
    let p = &mut a.meshes[1].primitives[0];
    p.positions = (0..70_000)
        .map(|i| glam::Vec3::new(i as f32, 0.0, 0.0))
        .collect();
    p.normals = vec![glam::Vec3::Z; 70_000];
    p.indices = vec![0, 1, 69_999];
    let bytes = write_glb(&a).unwrap();
    let json = check_container(&bytes);
    let indices = json["meshes"][1]["primitives"][0]["indices"]
        .as_u64()
        .unwrap();
    assert_eq!(json["accessors"][indices as usize]["componentType"], 5125);
    let back = import_gltf_slice(&bytes, None, "big.glb").unwrap();
    assert_same_asset(&a, &back);
}
