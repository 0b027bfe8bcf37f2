//! The sculpt round trip through the GPU deformer (lavapipe in CI): what the viewport draws at the
//! pose is the sculpt.

use super::support::{
    POSE, demo, in_ci, max_distance, posed_positions, scene_pose, sculpt_field, size_of,
};
use posespace::gpu::{GpuContext, Renderer, RendererOptions};
use posespace::rig::sculpt::{SculptOptions, apply_sculpt, find_pose, invert_sculpt};

#[test]
fn the_gpu_deformer_draws_the_sculpt_at_its_pose() {
    let context = match GpuContext::new_headless() {
        Ok(context) => context,
        Err(e) if in_ci() => panic!("no GPU adapter under CI=true: {e}"),
        Err(e) => {
            eprintln!("note: no GPU adapter ({e}); skipping");
            return;
        }
    };
    let mut loaded = demo();
    let at = find_pose(&loaded.project, POSE).unwrap();
    let posed = posed_positions(&loaded.project, &loaded.asset, at);
    let (sculpt, _) = sculpt_field(&posed);
    let outcome = invert_sculpt(
        &loaded.project,
        &loaded.asset,
        at,
        &sculpt,
        &SculptOptions::default(),
    )
    .unwrap();
    apply_sculpt(&mut loaded.project, &mut loaded.asset, &outcome);
    let mut renderer = Renderer::new(
        &context.device,
        &context.queue,
        &loaded.asset,
        RendererOptions::default(),
        [8, 8],
    )
    .unwrap();
    renderer
        .set_pose(&scene_pose(&loaded.project, &loaded.asset, at))
        .unwrap();
    let gpu = renderer.read_deformed().unwrap();
    let size = size_of(&posed);
    let error = max_distance(&gpu.parts[0].positions, &sculpt);
    eprintln!("GPU deformer at {POSE}: worst {error:e} m");
    assert!(error <= 1e-5 * size, "{error}");
    assert!(context.take_errors().is_empty());
}
