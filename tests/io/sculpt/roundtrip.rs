//! The sculpt round trip on the demo, and the demo's reference deformer as the sculptor.

use super::support::{
    POSE, demo, max_distance, posed_positions, scene_pose, sculpt_field, size_of,
};
use glam::Vec3;
use posespace::demo::{SAMPLE_POSES, build_demo};
use posespace::mesh::deform::shape_indices;
use posespace::rig::sculpt::{
    SculptError, SculptOptions, apply_sculpt, find_pose, invert_sculpt, sculpt_from_obj,
};

#[test]
fn a_sculpt_at_a_pose_is_what_the_pose_then_shows() {
    let mut loaded = demo();
    let at = find_pose(&loaded.project, POSE).unwrap();
    let posed = posed_positions(&loaded.project, &loaded.asset, at);
    let (sculpt, moved) = sculpt_field(&posed);
    let before = loaded.asset.meshes[0].primitives[0].targets.clone();
    let outcome = invert_sculpt(
        &loaded.project,
        &loaded.asset,
        at,
        &sculpt,
        &SculptOptions::default(),
    )
    .unwrap();
    assert_eq!(outcome.shape, POSE, "the pose's own shape is replaced");
    assert!(outcome.replaces);
    assert_eq!(outcome.moved, moved.len());
    assert!(outcome.singular.is_empty());
    apply_sculpt(&mut loaded.project, &mut loaded.asset, &outcome);
    let after = posed_positions(&loaded.project, &loaded.asset, at);
    let size = size_of(&posed);
    let error = max_distance(&after, &sculpt);
    eprintln!("round trip at {POSE}: worst {error:e} m on a mesh of {size} m");
    assert!(error <= 1e-5 * size, "{error} > 1e-5 of {size}");
    // Untouched vertices keep the shipped corrective bit for bit (the shape stays sparse).
    let target = loaded.asset.find_shape(POSE).unwrap().target;
    let new = &loaded.asset.meshes[0].primitives[0].targets[target];
    for v in (0..posed.len()).filter(|v| v % 7 != 0) {
        assert_eq!(new.position_deltas[v], before[target].position_deltas[v]);
    }
    // The other shapes are untouched.
    for (t, old) in before.iter().enumerate().filter(|(t, _)| *t != target) {
        assert_eq!(&loaded.asset.meshes[0].primitives[0].targets[t], old);
    }
    // At the pose its shape has weight 1 and every other shape 0.
    let pose = scene_pose(&loaded.project, &loaded.asset, at);
    let column = shape_indices(&loaded.asset)[0][target];
    for (c, w) in pose.weights.iter().enumerate() {
        let expected = if c == column { 1.0 } else { 0.0 };
        assert!((w - expected).abs() <= 1e-6, "shape {c}: weight {w}");
    }
    assert_eq!(loaded.project.sculpted.names(), [POSE]);
}

#[test]
fn a_new_pose_gets_a_new_shape_and_untouched_vertices_stay_zero() {
    let mut loaded = demo();
    let region = &mut loaded.project.regions[0];
    region.poses.push(posespace::rig::Pose {
        name: "abduct_45_elbow_45".into(),
        values: vec![45.0, 0.0, 45.0],
        shape: None,
        enabled: true,
    });
    let at = find_pose(&loaded.project, "arm/abduct_45_elbow_45").unwrap();
    let posed = posed_positions(&loaded.project, &loaded.asset, at);
    let (sculpt, moved) = sculpt_field(&posed);
    let outcome = invert_sculpt(
        &loaded.project,
        &loaded.asset,
        at,
        &sculpt,
        &SculptOptions::default(),
    )
    .unwrap();
    assert_eq!(outcome.shape, "arm/abduct_45_elbow_45");
    assert!(!outcome.replaces);
    assert_eq!(
        outcome.nonzero,
        moved.len(),
        "only sculpted vertices carry deltas"
    );
    apply_sculpt(&mut loaded.project, &mut loaded.asset, &outcome);
    let after = posed_positions(&loaded.project, &loaded.asset, at);
    assert!(max_distance(&after, &sculpt) <= 1e-5 * size_of(&posed));
    posespace::rig::file::check_against_mesh(
        std::path::Path::new("demo"),
        &loaded.project,
        &loaded.asset,
    )
    .unwrap();
}

#[test]
fn the_reference_deformer_as_sculptor_reproduces_the_shipped_correctives() {
    let loaded = demo();
    let character = build_demo();
    let mut worst = 0f32;
    for (name, values) in SAMPLE_POSES.iter().skip(1) {
        let at = find_pose(&loaded.project, &format!("arm/{name}")).unwrap();
        let sculpt = character.reference_positions(values);
        let outcome = invert_sculpt(
            &loaded.project,
            &loaded.asset,
            at,
            &sculpt,
            &SculptOptions::default(),
        )
        .unwrap();
        assert_eq!(outcome.shape, format!("arm/{name}"));
        let target = loaded.asset.find_shape(&outcome.shape).unwrap().target;
        let shipped = &loaded.asset.meshes[0].primitives[0].targets[target].position_deltas;
        let error = max_distance(&outcome.deltas[0].position_deltas, shipped);
        worst = worst.max(error);
        assert!(error <= 1e-5, "{name}: {error}");
    }
    eprintln!("reference as sculptor: worst delta difference {worst:e} m");
}

#[test]
fn bad_sculpts_are_refused_with_the_place() {
    let mut loaded = demo();
    let at = find_pose(&loaded.project, POSE).unwrap();
    let posed = posed_positions(&loaded.project, &loaded.asset, at);
    let options = SculptOptions::default();
    // Wrong count.
    let e = invert_sculpt(&loaded.project, &loaded.asset, at, &posed[1..], &options).unwrap_err();
    assert!(
        matches!(
            e,
            SculptError::VertexCount {
                found: 3409,
                expected: 3410,
                ..
            }
        ),
        "{e}"
    );
    // Unknown names.
    for (text, what) in [
        ("leg/x", "no region \"leg\""),
        ("arm/nope", "has no pose \"nope\""),
        ("arm", "expected REGION/POSE"),
    ] {
        let e = find_pose(&loaded.project, text).unwrap_err().to_string();
        assert!(e.contains(what), "{e}");
    }
    // A disabled pose.
    loaded.project.regions[0].poses[at.1].enabled = false;
    let e = invert_sculpt(&loaded.project, &loaded.asset, at, &posed, &options).unwrap_err();
    assert!(e.to_string().contains("disabled"), "{e}");
    loaded.project.regions[0].poses[at.1].enabled = true;
    // A shape driven by another pose.
    let taken = SculptOptions {
        shape: Some("arm/elbow_90".into()),
        ..SculptOptions::default()
    };
    let e = invert_sculpt(&loaded.project, &loaded.asset, at, &posed, &taken).unwrap_err();
    assert!(e.to_string().contains("already driven"), "{e}");
    let bad = SculptOptions {
        shape: Some("leg/x".into()),
        ..SculptOptions::default()
    };
    let e = invert_sculpt(&loaded.project, &loaded.asset, at, &posed, &bad).unwrap_err();
    assert!(e.to_string().contains("expected MESH/NAME"), "{e}");
    // Faces in another order.
    let mut text = String::new();
    for p in &posed {
        text.push_str(&format!("v {} {} {}\n", p.x, p.y, p.z));
    }
    text.push_str("f 2 1 3\n");
    let obj = posespace::mesh::obj::parse_obj(std::path::Path::new("s.obj"), &text).unwrap();
    let e = sculpt_from_obj(&loaded.asset, &obj)
        .unwrap_err()
        .to_string();
    assert!(e.contains("faces were changed"), "{e}");
    let _ = Vec3::ZERO;
}
