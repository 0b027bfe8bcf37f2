//! A `.gltf` whose buffers live in external files beside it.

use std::path::Path;

use posespace::mesh::{MeshAsset, import_gltf};
use serde_json::Value;

use super::support::model;

/// Decodes a test `data:` URI with the importer itself (through a one-buffer glTF would be
/// circular), so: a tiny independent decoder.
fn decode_data_uri(uri: &str) -> Vec<u8> {
    let payload = uri.split_once(',').unwrap().1;
    let value = |c: u8| match c {
        b'A'..=b'Z' => c - b'A',
        b'a'..=b'z' => c - b'a' + 26,
        b'0'..=b'9' => c - b'0' + 52,
        b'+' => 62,
        _ => 63,
    };
    let digits: Vec<u8> = payload.bytes().filter(|&c| c != b'=').map(value).collect();
    let mut out = Vec::new();
    for chunk in digits.chunks(4) {
        let n = chunk
            .iter()
            .enumerate()
            .fold(0u32, |n, (i, &d)| n | u32::from(d) << (18 - 6 * i));
        out.extend_from_slice(&n.to_be_bytes()[1..chunk.len()]);
    }
    out
}

/// Writes `doc` as `model.gltf` into `folder` with each buffer moved to `names[i]`.
fn externalize(mut doc: Value, folder: &Path, names: &[&str]) -> std::path::PathBuf {
    for (buffer, name) in doc["buffers"].as_array_mut().unwrap().iter_mut().zip(names) {
        let bytes = decode_data_uri(buffer["uri"].as_str().unwrap());
        let file = folder.join(name.replace("%20", " "));
        std::fs::create_dir_all(file.parent().unwrap()).unwrap();
        std::fs::write(&file, bytes).unwrap();
        buffer["uri"] = Value::String((*name).to_owned());
    }
    let path = folder.join("model.gltf");
    std::fs::write(&path, serde_json::to_vec_pretty(&doc).unwrap()).unwrap();
    path
}

fn same_geometry(a: &MeshAsset, b: &MeshAsset) {
    assert_eq!(a.meshes.len(), b.meshes.len());
    for (ma, mb) in a.meshes.iter().zip(&b.meshes) {
        for (pa, pb) in ma.primitives.iter().zip(&mb.primitives) {
            assert_eq!(pa.positions, pb.positions);
            assert_eq!(pa.indices, pb.indices);
            assert_eq!(pa.skin, pb.skin);
        }
    }
    assert_eq!(a.skins, b.skins);
    assert_eq!(a.animations, b.animations);
}

#[test]
fn simple_skin_with_external_buffers_loads() {
    let Some(path) = model("SimpleSkin/SimpleSkin.gltf") else {
        return;
    };
    let embedded = import_gltf(&path).unwrap();
    let doc: Value = serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    assert_eq!(doc["buffers"].as_array().unwrap().len(), 4);
    let folder = tempfile::tempdir().unwrap();
    let names = [
        "geometry.bin",
        "data/skin%20weights.bin",
        "data/ibm.bin",
        "./anim.bin",
    ];
    let gltf = externalize(doc.clone(), folder.path(), &names);
    let external = import_gltf(&gltf).unwrap();
    same_geometry(&embedded, &external);
    assert_eq!(external.name, "model");

    // The same file refuses to load once a buffer file is gone, and names it.
    std::fs::remove_file(folder.path().join("data/ibm.bin")).unwrap();
    let err = import_gltf(&gltf).unwrap_err().to_string();
    assert!(
        err.contains("model.gltf") && err.contains("buffer 2") && err.contains("ibm.bin"),
        "{err}"
    );

    // A buffer file shorter than its byteLength.
    std::fs::write(folder.path().join("data/ibm.bin"), [0u8; 10]).unwrap();
    let err = import_gltf(&gltf).unwrap_err().to_string();
    assert!(
        err.contains("buffer 2") && err.contains("holds only 10 bytes"),
        "{err}"
    );
}

#[test]
fn a_missing_model_file_is_an_io_error() {
    let folder = tempfile::tempdir().unwrap();
    let path = folder.path().join("nothing.glb");
    let err = import_gltf(&path).unwrap_err();
    assert!(matches!(
        err.kind,
        posespace::mesh::ImportErrorKind::Io { .. }
    ));
    assert!(err.to_string().contains("nothing.glb"));
}
