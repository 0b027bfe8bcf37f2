//! The GPU deformer (lavapipe in CI) on the reference frames: the same 1e-4 of the diagonal as
//! the CPU, with in-between targets weighted on the GPU side of the upload.

use posespace::gpu::{GpuContext, Renderer, RendererOptions};
use posespace::mesh::{ScenePose, control_points_of, import_fbx};

use super::frames::TOLERANCE;
use super::support::{clip, manifest_models, obj_positions, relative_error, shared};

fn context() -> Option<GpuContext> {
    match GpuContext::new_headless() {
        Ok(context) => Some(context),
        Err(e) if std::env::var("CI").is_ok_and(|ci| ci == "true") => {
            panic!("no GPU adapter under CI=true: {e}")
        }
        Err(e) => {
            eprintln!("note: no GPU adapter ({e}); skipping");
            None
        }
    }
}

#[test]
fn gpu_deformation_lands_on_every_reference_frame() {
    let Some(context) = context() else { return };
    let mut table = Vec::new();
    for model in manifest_models() {
        let file = model["file"].as_str().unwrap();
        let frames = model["frames"].as_array().unwrap();
        if frames.is_empty() {
            continue;
        }
        let Some(path) = shared(file) else { continue };
        let asset = import_fbx(&path).unwrap();
        let mut renderer = Renderer::new(
            &context.device,
            &context.queue,
            &asset,
            RendererOptions::default(),
            [8, 8],
        )
        .unwrap();
        let mut worst: f64 = 0.0;
        for frame in frames {
            let obj = frame["obj"].as_str().unwrap();
            let Some(obj_path) = shared(obj) else {
                continue;
            };
            let reference = obj_positions(&obj_path);
            let pose = match frame["time_s"].as_f64() {
                Some(t) => ScenePose::from_animation(
                    &asset,
                    clip(&asset, frame["stack"].as_str()),
                    t as f32,
                ),
                None => ScenePose::rest(&asset),
            };
            renderer.set_pose(&pose).unwrap();
            let deformed = renderer.read_deformed().unwrap();
            let posed = control_points_of(&asset, &deformed);
            let instance = posed
                .iter()
                .find(|p| p.positions.len() == reference.len())
                .unwrap();
            let error = relative_error(&instance.positions, &reference);
            eprintln!("GPU {obj}: error {error:.3e} of the diagonal");
            assert!(error < TOLERANCE, "GPU {obj}: {error:e} of the diagonal");
            worst = worst.max(error);
        }
        table.push(format!("{file}: worst {worst:.2e}"));
    }
    eprintln!("GPU worst error per file:\n{}", table.join("\n"));
    assert!(context.take_errors().is_empty());
}
