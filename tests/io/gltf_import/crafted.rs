//! Hand-crafted hostile glTF JSON: each case must be refused with an error that names the
//! file and the culprit.

use posespace::mesh::{ImportError, MeshAsset, import_gltf_slice};
use serde_json::{Value, json};

use super::support::base64_encode;

const LABEL: &str = "crafted.gltf";

/// The bytes of one triangle (3 × VEC3 f32) followed by its u16 indices, padded to 44.
fn triangle_bytes() -> Vec<u8> {
    let mut bytes = Vec::new();
    for v in [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
        for c in v {
            bytes.extend_from_slice(&c.to_le_bytes());
        }
    }
    for i in [0u16, 1, 2, 0] {
        bytes.extend_from_slice(&i.to_le_bytes());
    }
    bytes
}

/// A valid one-triangle glTF with its buffer in a data URI.
fn base() -> Value {
    json!({
        "asset": {"version": "2.0"},
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
             "min": [0, 0, 0], "max": [1, 1, 0]},
            {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}
        ],
        "bufferViews": [
            {"buffer": 0, "byteLength": 36},
            {"buffer": 0, "byteOffset": 36, "byteLength": 6}
        ],
        "buffers": [{"byteLength": 44, "uri": format!("data:application/octet-stream;base64,{}", base64_encode(&triangle_bytes()))}]
    })
}

fn import(doc: &Value) -> Result<MeshAsset, ImportError> {
    let folder = tempfile::tempdir().unwrap();
    import_gltf_slice(doc.to_string().as_bytes(), Some(folder.path()), LABEL)
}

/// Imports `doc`, expects an error and that its message contains every `needle`.
fn refused(doc: &Value, needles: &[&str]) -> String {
    let message = match import(doc) {
        Ok(_) => panic!("imported a hostile file:\n{doc:#}"),
        Err(e) => e.to_string(),
    };
    assert!(message.starts_with(LABEL), "{message}");
    for needle in needles {
        assert!(message.contains(needle), "{message:?} lacks {needle:?}");
    }
    message
}

#[test]
fn the_base_case_imports() {
    let asset = import(&base()).unwrap();
    let prim = &asset.meshes[0].primitives[0];
    assert_eq!(prim.positions.len(), 3);
    assert_eq!(prim.indices, [0, 1, 2]);
    assert!(prim.normals_generated);
    assert!(prim.normals.iter().all(|n| n.z > 0.999));
    assert_eq!(asset.instances.len(), 1);
}

#[test]
fn huge_accessor_counts() {
    for count in [4u64, 1 << 31, u32::MAX as u64, 1 << 40, u64::MAX >> 1] {
        let mut doc = base();
        doc["accessors"][0]["count"] = json!(count);
        refused(&doc, &["accessor 0", "POSITION"]);
    }
    // A sparse accessor without bufferView has no data to bound its count: the budget does.
    let mut doc = base();
    doc["accessors"][0] = json!({"componentType": 5126, "count": 1u64 << 40, "type": "VEC3",
        "min": [0, 0, 0], "max": [1, 1, 0],
        "sparse": {"count": 1, "indices": {"bufferView": 1, "componentType": 5123},
                   "values": {"bufferView": 0}}});
    refused(&doc, &["accessor 0", "memory"]);
}

#[test]
fn out_of_range_indices_into_the_json() {
    let mut doc = base();
    doc["accessors"][0]["bufferView"] = json!(99);
    refused(&doc, &["accessors[0].bufferView"]);
    let mut doc = base();
    doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = json!(7);
    // gltf-json's own validation would index accessors[7] and panic; we must refuse first.
    refused(&doc, &["POSITION", "accessor 7"]);
    let mut doc = base();
    doc["bufferViews"][0]["buffer"] = json!(3);
    refused(&doc, &["bufferViews[0].buffer"]);
    let mut doc = base();
    doc["nodes"][0]["children"] = json!([5]);
    refused(&doc, &["nodes[0].children"]);
}

#[test]
fn data_outside_views_and_buffers() {
    let mut doc = base();
    doc["bufferViews"][0]["byteStride"] = json!(4);
    refused(&doc, &["accessor 0", "byteStride 4"]);
    let mut doc = base();
    doc["accessors"][0]["byteOffset"] = json!(4);
    refused(&doc, &["accessor 0", "out of bounds"]);
    let mut doc = base();
    doc["bufferViews"][1]["byteOffset"] = json!(40);
    refused(&doc, &["accessor 1", "buffer view 1"]);
    let mut doc = base();
    doc["buffers"][0]["byteLength"] = json!(4000);
    refused(&doc, &["buffer 0", "byteLength 4000"]);
    let mut doc = base();
    doc["accessors"][1]["count"] = json!(3);
    doc["accessors"][1]["componentType"] = json!(5125); // u32 indices: 12 bytes in a 6-byte view
    refused(&doc, &["accessor 1", "indices"]);
}

#[test]
fn vertex_indices_past_the_vertices() {
    let mut doc = base();
    let mut bytes = triangle_bytes();
    bytes[38..40].copy_from_slice(&9u16.to_le_bytes());
    doc["buffers"][0]["uri"] = json!(format!(
        "data:application/octet-stream;base64,{}",
        base64_encode(&bytes)
    ));
    refused(&doc, &["accessor 1", "is 9", "3 vertices"]);
}

#[test]
fn uris_that_leave_the_folder() {
    for (uri, needle) in [
        ("../../etc/passwd", "'..'"),
        ("/etc/passwd", "absolute"),
        ("http://example.invalid/triangle.bin", "scheme"),
        ("file:///etc/passwd", "scheme"),
        ("C:\\Windows\\win.ini", "drive"),
        ("data:application/octet-stream,notbase64", "base64"),
        ("data:application/octet-stream;base64,@@@@", "base64"),
    ] {
        let mut doc = base();
        doc["buffers"][0]["uri"] = json!(uri);
        refused(&doc, &["buffer 0", needle]);
    }
}

#[test]
fn missing_external_buffer() {
    let mut doc = base();
    doc["buffers"][0]["uri"] = json!("missing.bin");
    refused(&doc, &["buffer 0", "missing.bin"]);
    let err = import_gltf_slice(doc.to_string().as_bytes(), None, LABEL).unwrap_err();
    assert!(err.to_string().contains("folder"), "{err}");
}

#[test]
fn hierarchy_cycles_and_shared_children() {
    let mut doc = base();
    doc["nodes"] = json!([{"mesh": 0, "children": [1]}, {"children": [2]}, {"children": [1]}]);
    refused(&doc, &["node", "child of both"]);
    let mut doc = base();
    doc["nodes"] = json!([{"mesh": 0}, {"children": [2]}, {"children": [1]}]);
    refused(&doc, &["cycle"]);
    let mut doc = base();
    doc["nodes"] = json!([{"mesh": 0, "children": [0]}]);
    refused(&doc, &["node 0", "cycle"]);
}

#[test]
fn node_transforms_must_be_finite() {
    let mut doc = base();
    doc["nodes"][0]["translation"] = json!([1e39, 0, 0]);
    refused(&doc, &["node 0", "translation"]);
}

#[test]
fn skin_joints_past_the_skin() {
    // JOINTS_0 (u8) and WEIGHTS_0 (f32) appended to the triangle buffer.
    let mut bytes = triangle_bytes();
    let joints_at = bytes.len();
    bytes.extend_from_slice(&[0, 0, 0, 0, 0, 5, 0, 0, 0, 0, 0, 0]);
    let weights_at = bytes.len();
    for w in [
        [1.0f32, 0.0, 0.0, 0.0],
        [0.5, 0.5, 0.0, 0.0],
        [0.25, 0.25, 0.0, 0.0],
    ] {
        for c in w {
            bytes.extend_from_slice(&c.to_le_bytes());
        }
    }
    let mut doc = base();
    doc["buffers"][0] = json!({"byteLength": bytes.len(), "uri": format!("data:;base64,{}", base64_encode(&bytes))});
    doc["bufferViews"].as_array_mut().unwrap().extend([
        json!({"buffer": 0, "byteOffset": joints_at, "byteLength": 12}),
        json!({"buffer": 0, "byteOffset": weights_at, "byteLength": 48}),
    ]);
    doc["accessors"].as_array_mut().unwrap().extend([
        json!({"bufferView": 2, "componentType": 5121, "count": 3, "type": "VEC4"}),
        json!({"bufferView": 3, "componentType": 5126, "count": 3, "type": "VEC4"}),
    ]);
    doc["meshes"][0]["primitives"][0]["attributes"]["JOINTS_0"] = json!(2);
    doc["meshes"][0]["primitives"][0]["attributes"]["WEIGHTS_0"] = json!(3);
    doc["nodes"] = json!([{"mesh": 0, "skin": 0}, {}, {}]);
    doc["skins"] = json!([{"joints": [1, 2]}]);
    // Vertex 1 gives joint 5 weight 0.5: an error.
    refused(&doc, &["JOINTS_0", "vertex 1", "joint 5", "2 joints"]);
    // With weight 0 the bad index is harmless: clamped and counted; vertex 2 is normalized.
    let mut fixed = bytes.clone();
    let w1 = weights_at + 16;
    fixed[w1..w1 + 8].copy_from_slice(&[1.0f32.to_le_bytes(), 0.0f32.to_le_bytes()].concat());
    doc["buffers"][0]["uri"] = json!(format!("data:;base64,{}", base64_encode(&fixed)));
    let asset = import(&doc).unwrap();
    assert_eq!(asset.report.clamped_joint_indices, 1);
    assert_eq!(asset.report.normalized_skin_weights, 1);
    let skin = asset.meshes[0].primitives[0].skin.as_ref().unwrap();
    assert_eq!(skin.joints[1], [0, 0, 0, 0]);
    assert_eq!(skin.weights[2], [0.5, 0.5, 0.0, 0.0]);
}

#[test]
fn animation_times_must_not_decrease() {
    let mut bytes = triangle_bytes();
    let times_at = bytes.len();
    for t in [0.0f32, 2.0, 1.0] {
        bytes.extend_from_slice(&t.to_le_bytes());
    }
    let mut doc = base();
    doc["buffers"][0] = json!({"byteLength": bytes.len(), "uri": format!("data:;base64,{}", base64_encode(&bytes))});
    doc["bufferViews"]
        .as_array_mut()
        .unwrap()
        .push(json!({"buffer": 0, "byteOffset": times_at, "byteLength": 12}));
    doc["accessors"]
        .as_array_mut()
        .unwrap()
        .push(json!({"bufferView": 2, "componentType": 5126, "count": 3, "type": "SCALAR"}));
    // Output: scale keys reuse the position accessor (3 × VEC3).
    doc["animations"] = json!([{"name": "bad", "channels": [{"sampler": 0, "target": {"node": 0, "path": "scale"}}],
        "samplers": [{"input": 2, "output": 0}]}]);
    refused(
        &doc,
        &["animation 0 \"bad\" channel 0", "decrease at key 2"],
    );
    // Too few output values for the keys.
    doc["animations"][0]["samplers"][0]["interpolation"] = json!("CUBICSPLINE");
    doc["accessors"][2]["count"] = json!(2);
    refused(&doc, &["output of animation 0", "expected 6"]);
}

#[test]
fn sparse_substitutions_are_checked() {
    let mut doc = base();
    // Three substitutions at indices 0, 1, 2 (the u16 index view) with the positions as values.
    doc["accessors"][0]["sparse"] = json!({"count": 3, "indices": {"bufferView": 1, "componentType": 5123},
        "values": {"bufferView": 0}});
    assert!(import(&doc).is_ok());
    // More substitutions than elements.
    doc["accessors"][0]["count"] = json!(2);
    refused(&doc, &["accessor 0", "sparse count 3"]);
    // One substitution at index 2 (the third u16 of the index view) into two elements.
    doc["accessors"][0]["sparse"] = json!({"count": 1, "indices": {"bufferView": 1, "byteOffset": 4, "componentType": 5123},
        "values": {"bufferView": 0}});
    refused(&doc, &["accessor 0", "sparse index 0 is 2"]);
    // Substitution values past their view.
    doc["accessors"][0]["count"] = json!(3);
    doc["accessors"][0]["sparse"] = json!({"count": 1, "indices": {"bufferView": 1, "componentType": 5123},
        "values": {"bufferView": 0, "byteOffset": 30}});
    refused(&doc, &["accessor 0", "sparse values"]);
}

#[test]
fn unsupported_required_extensions() {
    let mut doc = base();
    doc["extensionsRequired"] = json!(["KHR_draco_mesh_compression"]);
    doc["extensionsUsed"] = json!(["KHR_draco_mesh_compression"]);
    refused(&doc, &["KHR_draco_mesh_compression"]);
    let mut doc = base();
    doc["extensionsRequired"] = json!(["KHR_materials_emissive_strength"]);
    doc["extensionsUsed"] = json!(["KHR_materials_emissive_strength"]);
    assert!(
        import(&doc)
            .unwrap()
            .report
            .warnings
            .iter()
            .any(|w| w.contains("KHR_materials"))
    );
}

#[test]
fn strips_fans_and_points() {
    let mut doc = base();
    doc["meshes"][0]["primitives"][0]["mode"] = json!(5);
    let asset = import(&doc).unwrap();
    assert_eq!(asset.meshes[0].primitives[0].indices, [0, 1, 2]);
    doc["meshes"][0]["primitives"][0]["mode"] = json!(6);
    assert_eq!(import(&doc).unwrap().report.converted_primitives, 1);
    doc["meshes"][0]["primitives"][0]["mode"] = json!(0);
    let asset = import(&doc).unwrap();
    assert!(asset.meshes[0].primitives.is_empty());
    assert_eq!(asset.report.skipped_primitives, 1);
    doc["meshes"][0]["primitives"][0]["mode"] = json!(4);
    doc["meshes"][0]["primitives"][0]
        .as_object_mut()
        .unwrap()
        .remove("indices");
    assert_eq!(
        import(&doc).unwrap().meshes[0].primitives[0].indices,
        [0, 1, 2]
    );
}

#[test]
fn broken_containers() {
    for bytes in [
        &b""[..],
        b"glTF",
        b"glTF\x02\0\0\0\x05\0\0\0",
        b"glTF\x02\0\0\0\xff\xff\xff\xff",
        b"{",
        b"\xff\xfe",
    ] {
        let err = import_gltf_slice(bytes, None, LABEL).unwrap_err();
        assert!(err.to_string().starts_with(LABEL), "{err}");
    }
}

#[test]
fn matrix_nodes_names_and_node_weights() {
    let mut doc = base();
    // A morph target (moving vertex 2 by the position of vertex 1) with names in extras.
    doc["meshes"][0]["name"] = json!("");
    doc["meshes"][0]["primitives"][0]["targets"] = json!([{"POSITION": 0}, {"POSITION": 0}]);
    doc["meshes"][0]["extras"] = json!({"targetNames": ["Smile", ""]});
    doc["nodes"] = json!([{"mesh": 0, "weights": [0.25], "matrix":
        [2, 0, 0, 0,  0, 2, 0, 0,  0, 0, 2, 0,  1, 2, 3, 1]}]);
    let asset = import(&doc).unwrap();
    let names: Vec<String> = asset.shapes().into_iter().map(|s| s.name).collect();
    assert_eq!(names, ["mesh0/Smile", "mesh0/target1"]);
    assert_eq!(asset.meshes[0].default_weights, [0.0, 0.0]);
    assert_eq!(
        asset.instances[0].weights.as_deref(),
        Some(&[0.25, 0.0][..])
    );
    assert!(
        asset
            .report
            .warnings
            .iter()
            .any(|w| w.contains("node 0") && w.contains("morph weights"))
    );
    let rest = asset.nodes[0].rest;
    assert_eq!(rest.translation, glam::Vec3::new(1.0, 2.0, 3.0));
    assert!(rest.scale.abs_diff_eq(glam::Vec3::splat(2.0), 1e-6));
    // A sheared matrix is approximated, with a warning.
    doc["nodes"][0]["matrix"] = json!([1, 0, 0, 0, 0.8, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]);
    let asset = import(&doc).unwrap();
    assert!(asset.report.warnings.iter().any(|w| w.contains("shear")));
}
