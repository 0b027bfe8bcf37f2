//! The sculpt round trip on a model made by others: RobotExpressive's right hand (skinned, several
//! joints per vertex), bent at a finger joint.

use super::support::{max_distance, posed_positions, shared_model, size_of};
use glam::Vec3;
use posespace::mesh::{import_gltf, mesh_vertex_ranges};
use posespace::rig::sculpt::{SculptOptions, apply_sculpt, invert_sculpt};
use posespace::rig::{Channel, Dof, Pose, Project, Region, RegionSettings, RotationOrder};

#[test]
fn robot_expressive_hand_round_trip() {
    let Some(path) = shared_model("RobotExpressive/RobotExpressive.glb") else {
        return;
    };
    let mut asset = import_gltf(&path).unwrap();
    let pose = |name: &str, v: f64| Pose {
        name: name.into(),
        values: vec![v],
        shape: None,
        enabled: true,
    };
    let dof = |name: &str, joint: &str| Dof {
        name: name.into(),
        joint: joint.into(),
        channel: Channel::RotateX,
        rotation_order: RotationOrder::Xyz,
        min: 0.0,
        max: 90.0,
        default: 0.0,
    };
    let mut project = Project {
        mesh: "RobotExpressive.glb".into(),
        regions: vec![Region {
            name: "hand".into(),
            dofs: vec![dof("middle", "Middle1.R")],
            poses: vec![pose("rest", 0.0), pose("curl", 60.0)],
            settings: RegionSettings::default(),
        }],
        sculpted: Default::default(),
    };
    let at = (0, 1);
    let posed = posed_positions(&project, &asset, at);
    let hand = asset
        .meshes
        .iter()
        .position(|m| m.name == "Hand.R")
        .unwrap();
    let range = mesh_vertex_ranges(&asset)[hand].clone();
    let size = size_of(&posed[range.clone()]);
    let mut sculpt = posed.clone();
    for (k, p) in sculpt[range.clone()].iter_mut().enumerate() {
        let t = k as f32 * 0.37;
        *p += 0.02 * size * Vec3::new(t.sin(), t.cos(), (2.0 * t).sin());
    }
    let outcome = invert_sculpt(&project, &asset, at, &sculpt, &SculptOptions::default()).unwrap();
    assert_eq!(outcome.shape, "Hand.R/curl");
    assert_eq!(outcome.moved, range.len());
    // Several joints per vertex: the inversion is of a real blend, not of one bone.
    let blended = asset.meshes[hand]
        .primitives
        .iter()
        .flat_map(|p| &p.skin.as_ref().unwrap().weights)
        .filter(|w| w.iter().filter(|x| **x > 0.0).count() > 1)
        .count();
    assert!(blended > 100, "{blended} blended vertices");
    apply_sculpt(&mut project, &mut asset, &outcome);
    let after = posed_positions(&project, &asset, at);
    let error = max_distance(&after[range.clone()], &sculpt[range.clone()]);
    eprintln!("RobotExpressive Hand.R: worst {error:e} on a hand of size {size}");
    assert!(error <= 1e-5 * size, "{error} > 1e-5 of {size}");
    // The rest of the robot is where it was.
    assert_eq!(after[..range.start], posed[..range.start]);
    assert_eq!(after[range.end..], posed[range.end..]);
}
