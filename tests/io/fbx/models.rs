//! Every shared FBX model: the counts ufbx's Python binding read (manifest.json).

use posespace::mesh::import_fbx;

use super::support::{manifest_models, shared};

#[test]
fn counts_equal_the_manifest() {
    for model in manifest_models() {
        let file = model["file"].as_str().unwrap();
        let Some(path) = shared(file) else { continue };
        let asset = import_fbx(&path).unwrap_or_else(|e| panic!("{e}"));
        let meshes = model["meshes"].as_array().unwrap();
        assert_eq!(asset.meshes.len(), meshes.len(), "{file}: meshes");
        for (m, want) in meshes.iter().enumerate() {
            let mesh = &asset.meshes[m];
            let map = asset
                .source
                .control_points
                .iter()
                .find(|c| c.mesh == m)
                .unwrap();
            let what = format!("{file} mesh {m} {:?}", mesh.name);
            assert_eq!(
                map.count,
                want["vertices"].as_u64().unwrap() as usize,
                "{what}: vertices"
            );
            assert_eq!(
                map.polygons.len(),
                want["faces"].as_u64().unwrap() as usize,
                "{what}: faces"
            );
            let corners: usize = map.polygons.iter().map(Vec::len).sum();
            assert_eq!(
                corners,
                want["indices"].as_u64().unwrap() as usize,
                "{what}: indices"
            );
            let triangles: usize = mesh.primitives.iter().map(|p| p.triangle_count()).sum();
            assert_eq!(
                triangles,
                want["triangles"].as_u64().unwrap() as usize,
                "{what}: triangles"
            );
            // Every vertex maps back to a control point, and each used control point is there.
            for (p, primitive) in mesh.primitives.iter().enumerate() {
                let cps = &map.vertex_control_points[p];
                assert_eq!(cps.len(), primitive.vertex_count(), "{what}");
                assert!(cps.iter().all(|&c| (c as usize) < map.count), "{what}");
            }
            let clusters = want["skin_clusters"].as_u64().unwrap() as usize;
            let skin = asset
                .instances
                .iter()
                .find(|i| i.mesh == m)
                .and_then(|i| i.skin)
                .map(|s| &asset.skins[s]);
            match skin {
                // A skin may carry one extra joint: the mesh's node, for unweighted points.
                Some(skin) => assert!(
                    skin.joints.len() == clusters || skin.joints.len() == clusters + 1,
                    "{what}: {} joints for {clusters} clusters",
                    skin.joints.len()
                ),
                None => assert_eq!(clusters, 0, "{what}: skin"),
            }
            let channels = want["blend_channels"].as_array().unwrap();
            let shapes: Vec<_> = asset.shapes().into_iter().filter(|s| s.mesh == m).collect();
            assert_eq!(shapes.len(), channels.len(), "{what}: blend channels");
            let mut targets = 0;
            for (shape, channel) in shapes.iter().zip(channels) {
                let name = channel["name"].as_str().unwrap();
                assert_eq!(shape.name, format!("{}/{name}", mesh.name), "{what}");
                targets += channel["shapes"].as_u64().unwrap() as usize;
            }
            assert_eq!(
                mesh.target_names.len(),
                targets,
                "{what}: targets incl. in-betweens"
            );
        }
        let stacks: Vec<&str> = model["anim_stacks"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["name"].as_str().unwrap())
            .collect();
        let clips: Vec<&str> = asset.animations.iter().map(|a| a.name.as_str()).collect();
        assert_eq!(clips, stacks, "{file}: clips");
        for bone in model["bones"].as_array().unwrap() {
            let bone = bone.as_str().unwrap();
            assert!(
                asset.nodes.iter().any(|n| n.name == bone),
                "{file}: bone {bone}"
            );
        }
        let unit = model["unit_meters"].as_f64().unwrap();
        let got = asset.source.unit_meters.unwrap();
        assert!((got - unit).abs() < 1e-9, "{file}: unit {got} != {unit}");
    }
}

#[test]
fn inbetween_channel_is_one_shape_of_three_targets() {
    let Some(path) = shared("maya_blend_inbetween_7500_binary.fbx") else {
        return;
    };
    let asset = import_fbx(&path).unwrap();
    let channel = asset
        .source
        .channels
        .iter()
        .find(|c| asset.meshes[c.mesh].target_names[c.shape_target] == "KeyBlend.MoveToSide")
        .expect("MoveToSide has in-betweens");
    assert_eq!(channel.keys.len(), 3);
    assert!(channel.keys.windows(2).all(|w| w[0].1 < w[1].1));
    assert_eq!(channel.keys.last().unwrap().0, channel.shape_target);
}
