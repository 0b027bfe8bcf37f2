//! The viewport: F frames the posed mesh, not the rest pose; the frame never waits for the GPU, and
//! the draw time it shows comes from finished frames.

use eframe::egui_wgpu;
use egui::Vec2;
use egui_kittest::Harness;
use glam::Vec3;
use posespace::demo::demo_project;
use posespace::gpu::GpuContext;
use posespace::mesh::{MeshAsset, ScenePose, deform};
use posespace::ui::{Backend, Viewport};

struct State {
    viewport: Viewport,
    asset: MeshAsset,
    pose: ScenePose,
}

fn harness(state: State) -> Harness<'static, State> {
    Harness::builder()
        .with_size(Vec2::new(480.0, 360.0))
        .build_ui_state(
            |ui, s: &mut State| {
                s.viewport.ui(ui, &s.asset, &s.pose);
            },
            state,
        )
}

/// The demo arm moved `by` (every root node translated).
fn moved(asset: &MeshAsset, by: Vec3) -> ScenePose {
    let mut pose = ScenePose::rest(asset);
    for (i, node) in asset.nodes.iter().enumerate() {
        if node.parent.is_none() {
            pose.locals[i].translation += by;
        }
    }
    pose
}

#[test]
fn f_frames_the_posed_mesh_not_the_rest_pose() {
    let asset = demo_project().unwrap().asset;
    let rest = deform(&asset, &ScenePose::rest(&asset)).bounds().unwrap();
    let pose = moved(&asset, Vec3::new(4.0, 1.0, 0.0));
    let posed = deform(&asset, &pose).bounds().unwrap();
    assert!(
        posed.center().distance(rest.center()) > 3.0,
        "the pose moves the mesh"
    );
    let mut h = harness(State {
        viewport: Viewport::new(None, &asset),
        asset: asset.clone(),
        pose: ScenePose::rest(&asset),
    });
    h.run_steps(2);
    let target = h.state().viewport.camera.target;
    assert!(
        target.distance(rest.center()) < 1e-4,
        "opens framed at rest: {target}"
    );
    // Posing alone keeps the view where it was ...
    h.state_mut().pose = pose;
    h.run_steps(2);
    assert!(h.state().viewport.camera.target.distance(rest.center()) < 1e-4);
    // ... and F (frame all) frames the posed bounds.
    h.state_mut().viewport.frame_all();
    h.run_steps(2);
    let viewport = &h.state().viewport;
    let framed = viewport.framed_bounds().unwrap();
    assert!(framed.min.distance(posed.min) < 1e-4 && framed.max.distance(posed.max) < 1e-4);
    assert!(
        viewport.camera.target.distance(posed.center()) < 1e-4,
        "F framed {} instead of the posed centre {}",
        viewport.camera.target,
        posed.center()
    );
    // The whole posed mesh is in view.
    for corner in posed.corners() {
        let p = viewport.camera.project(corner, [480, 360]);
        assert!(p.is_some_and(|p| p.x >= 0.0 && p.y >= 0.0 && p.x <= 480.0 && p.y <= 360.0));
    }
}

fn in_ci() -> bool {
    std::env::var("CI").is_ok_and(|ci| ci == "true")
}

#[test]
fn the_viewport_frame_never_waits_for_the_gpu() {
    if let Err(e) = GpuContext::new_headless() {
        assert!(!in_ci(), "no GPU adapter under CI=true: {e}");
        eprintln!("note: no GPU adapter ({e}); skipping");
        return;
    }
    let render_state = egui_kittest::wgpu::create_render_state(
        egui_kittest::wgpu::default_wgpu_setup(),
        egui_wgpu::RendererOptions::default(),
    );
    let device = render_state.device.clone();
    let asset = demo_project().unwrap().asset;
    let mut h = harness(State {
        viewport: Viewport::new(Some(render_state), &asset),
        asset: asset.clone(),
        pose: ScenePose::rest(&asset),
    });
    assert!(
        matches!(h.state().viewport.backend(), Backend::Gpu(_)),
        "{:?}",
        h.state().viewport.backend()
    );
    // Frames that each change the pose, so each renders.
    for i in 0..12 {
        h.state_mut().pose = moved(&asset, Vec3::new(0.01 * i as f32, 0.0, 0.0));
        h.step();
    }
    let viewport = &h.state().viewport;
    assert_eq!(
        viewport.blocking_waits(),
        Some(0),
        "the frame waited for the GPU"
    );
    // The timing only reads completed work, and its own thread collects it without any further
    // frame or wait: the figure arrives by itself.
    let started = std::time::Instant::now();
    while h.state().viewport.timed_frames() == Some(0)
        && started.elapsed() < std::time::Duration::from_secs(30)
    {
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    assert!(
        h.state().viewport.timed_frames().unwrap() >= 1,
        "no frame was timed without polling"
    );
    device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
    h.step();
    let viewport = &h.state().viewport;
    eprintln!(
        "draw time of the latest finished frame: {:.1} ms ({} frames timed)",
        viewport.gpu_ms,
        viewport.timed_frames().unwrap_or(0)
    );
    assert!(viewport.timed_frames().unwrap() >= 1);
    assert!(
        viewport.gpu_ms > 0.0 && viewport.gpu_ms.is_finite(),
        "{}",
        viewport.gpu_ms
    );
    assert_eq!(viewport.blocking_waits(), Some(0));
}

/// Pixels of `image` within `rect` (x0, y0, x1, y1) that `pick` accepts.
fn count(image: &image::RgbaImage, rect: [u32; 4], pick: impl Fn([u8; 4]) -> bool) -> usize {
    let [x0, y0, x1, y1] = rect;
    let mut n = 0;
    for y in y0..y1.min(image.height()) {
        for x in x0..x1.min(image.width()) {
            if pick(image.get_pixel(x, y).0) {
                n += 1;
            }
        }
    }
    n
}

#[test]
fn the_heat_map_shows_a_legend() {
    if let Err(e) = GpuContext::new_headless() {
        assert!(!in_ci(), "no GPU adapter under CI=true: {e}");
        eprintln!("note: no GPU adapter ({e}); skipping");
        return;
    }
    let render_state = egui_kittest::wgpu::create_render_state(
        egui_kittest::wgpu::default_wgpu_setup(),
        egui_wgpu::RendererOptions::default(),
    );
    let asset = demo_project().unwrap().asset;
    let mut pose = ScenePose::rest(&asset);
    pose.weights.iter_mut().for_each(|w| *w = 1.0);
    let mut h = Harness::builder()
        .with_size(Vec2::new(480.0, 360.0))
        .renderer(egui_kittest::wgpu::WgpuTestRenderer::from_render_state(
            render_state.clone(),
        ))
        .build_ui_state(
            |ui, s: &mut State| {
                egui::CentralPanel::default()
                    .frame(egui::Frame::NONE)
                    .show(ui, |ui| s.viewport.ui(ui, &s.asset, &s.pose));
            },
            State {
                viewport: Viewport::new(Some(render_state), &asset),
                asset,
                pose,
            },
        );
    h.run_steps(3);
    let legend = [0, 280, 220, 360];
    let red = |p: [u8; 4]| p[0] > 150 && p[1] < 60 && p[2] < 60;
    let blue = |p: [u8; 4]| p[2] > 150 && p[0] < 60 && p[1] < 60;
    let off = h.render().unwrap();
    assert_eq!(count(&off, legend, red) + count(&off, legend, blue), 0);
    h.state_mut().viewport.view.heatmap = true;
    h.run_steps(3);
    let on = h.render().unwrap();
    if let Some(dir) = std::env::var_os("POSESPACE_TEST_IMAGES") {
        on.save(std::path::Path::new(&dir).join("heat_legend.png"))
            .unwrap();
    }
    // The bar runs blue to red: both ends are there, in the bottom-left corner.
    assert!(count(&on, legend, red) > 40, "no red end of the legend bar");
    assert!(
        count(&on, legend, blue) > 40,
        "no blue end of the legend bar"
    );
}
