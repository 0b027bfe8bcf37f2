//! posespace's deformation of each sampled clip against the OBJ frames Maya and Blender
//! exported (OBJ vertex i is FBX control point i), within 1e-4 of the box diagonal.

use posespace::mesh::{import_fbx, posed_control_points};

use super::support::{clip, manifest_models, obj_positions, relative_error, shared};

/// The tolerance, relative to the reference frame's bounding-box diagonal.
pub const TOLERANCE: f64 = 1e-4;

#[test]
fn cpu_deformation_lands_on_every_reference_frame() {
    let mut table = Vec::new();
    for model in manifest_models() {
        let file = model["file"].as_str().unwrap();
        let frames = model["frames"].as_array().unwrap();
        if frames.is_empty() {
            continue;
        }
        let Some(path) = shared(file) else { continue };
        let asset = import_fbx(&path).unwrap_or_else(|e| panic!("{e}"));
        let mut worst: f64 = 0.0;
        for frame in frames {
            let obj = frame["obj"].as_str().unwrap();
            let Some(obj_path) = shared(obj) else {
                continue;
            };
            let reference = obj_positions(&obj_path);
            let posed = match frame["time_s"].as_f64() {
                Some(t) => {
                    let clip = clip(&asset, frame["stack"].as_str());
                    posed_control_points(&asset, Some(clip), t as f32)
                }
                None => posed_control_points(&asset, None, 0.0),
            };
            let instance = posed
                .iter()
                .find(|p| p.positions.len() == reference.len())
                .unwrap_or_else(|| panic!("{obj}: no mesh of {} control points", reference.len()));
            let error = relative_error(&instance.positions, &reference);
            eprintln!("{obj}: error {error:.3e} of the diagonal");
            assert!(error < TOLERANCE, "{obj}: {error:e} of the diagonal");
            worst = worst.max(error);
        }
        table.push(format!("{file}: worst {worst:.2e}"));
    }
    eprintln!("CPU worst error per file:\n{}", table.join("\n"));
}

#[test]
fn without_the_inbetween_rule_the_maya_frames_are_missed() {
    let Some(path) = shared("maya_blend_inbetween_7500_binary.fbx") else {
        return;
    };
    let mut linear = import_fbx(&path).unwrap();
    assert!(!linear.source.channels.is_empty());
    // Forget the channels: the main targets then act linearly, the in-betweens not at all.
    linear.source.channels.clear();
    let clip = linear.animations[0].clone();
    let mut worst: f64 = 0.0;
    for (obj, t) in [
        ("maya_blend_inbetween_30.obj", 1.25),
        ("maya_blend_inbetween_65.obj", 2.708_333_3),
    ] {
        let Some(obj_path) = shared(obj) else {
            continue;
        };
        let reference = obj_positions(&obj_path);
        let posed = posed_control_points(&linear, Some(&clip), t);
        worst = worst.max(relative_error(&posed[0].positions, &reference));
    }
    assert!(
        worst > 100.0 * TOLERANCE,
        "in-betweens made no difference: {worst:e}"
    );
}
