//! What users and files can throw at the renderer: bad sizes, empty assets, broken poses,
//! unsupported options. Errors, never panics.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::print_stderr)]

use crate::support;

use glam::Vec3;
use posespace::gpu::{
    Camera, DeformPath, GpuError, MAX_PIXELS, Renderer, RendererOptions, ViewOptions,
};
use posespace::mesh::{
    Mesh, MeshAsset, MeshInstance, Node, Primitive, ScenePose, Transform, deform,
};
use support::{context, load, max_errors};

fn renderer(asset: &MeshAsset, size: [u32; 2]) -> Option<Result<Renderer, GpuError>> {
    let context = context()?;
    Some(Renderer::new(
        &context.device,
        &context.queue,
        asset,
        context.renderer_options(),
        size,
    ))
}

#[test]
fn bad_sizes_are_errors() {
    let Some(context) = context() else { return };
    let max = context.device.limits().max_texture_dimension_2d;
    let asset = MeshAsset::default();
    for size in [[0, 16], [16, 0], [0, 0], [max + 1, 1], [u32::MAX, u32::MAX]] {
        let result = Renderer::new(
            &context.device,
            &context.queue,
            &asset,
            RendererOptions::default(),
            size,
        );
        assert!(
            matches!(result, Err(GpuError::InvalidSize { .. })),
            "{size:?}"
        );
    }
    let mut renderer = renderer(&asset, [32, 24]).unwrap().unwrap();
    let generation = renderer.target_generation();
    for (w, h) in [(0, 0), (1, 0), (max + 1, 8), (u32::MAX, 1)] {
        assert!(
            matches!(renderer.resize(w, h), Err(GpuError::InvalidSize { .. })),
            "{w}x{h}"
        );
    }
    // Within the side limit but too many pixels.
    let side = (MAX_PIXELS as f64).sqrt() as u32 + 1;
    if side <= max {
        assert!(matches!(
            renderer.resize(side, side),
            Err(GpuError::InvalidSize { .. })
        ));
    }
    // The failed resizes kept the old targets, which still work.
    assert_eq!(renderer.size(), [32, 24]);
    assert_eq!(renderer.target_generation(), generation);
    renderer
        .render(&Camera::default(), &ViewOptions::default())
        .unwrap();
    assert_eq!(renderer.read_image().unwrap().dimensions(), (32, 24));
    // A good resize works and says so.
    renderer.resize(1, 300).unwrap();
    assert_ne!(renderer.target_generation(), generation);
    renderer
        .render(&Camera::default(), &ViewOptions::default())
        .unwrap();
    assert_eq!(renderer.read_image().unwrap().dimensions(), (1, 300));
    assert!(context.take_errors().is_empty());
}

fn assert_only_background(image: &image::RgbaImage) {
    let first = image[(0, 0)];
    assert!(image.pixels().all(|p| *p == first), "something was drawn");
}

#[test]
fn assets_without_geometry_render_empty_frames() {
    let node = Node {
        name: "n".into(),
        parent: None,
        children: Vec::new(),
        rest: Transform::IDENTITY,
    };
    let no_primitives = MeshAsset {
        nodes: vec![node.clone()],
        meshes: vec![Mesh {
            name: "empty".into(),
            ..Mesh::default()
        }],
        instances: vec![MeshInstance {
            node: 0,
            mesh: 0,
            skin: None,
            weights: None,
        }],
        ..MeshAsset::default()
    };
    let mut empty_primitive = no_primitives.clone();
    empty_primitive.meshes[0]
        .primitives
        .push(Primitive::default());
    let mut dangling = no_primitives.clone();
    dangling.instances[0].mesh = 7;
    let view = ViewOptions {
        wireframe: true,
        heatmap: true,
        skeleton: true,
        ..ViewOptions::default()
    };
    for asset in [
        MeshAsset::default(),
        no_primitives,
        empty_primitive,
        dangling,
    ] {
        let Some(renderer) = renderer(&asset, [16, 16]) else {
            return;
        };
        let mut renderer = renderer.unwrap();
        renderer.set_pose(&ScenePose::rest(&asset)).unwrap();
        renderer.render(&Camera::default(), &view).unwrap();
        assert_only_background(&renderer.read_image().unwrap());
        let deformed = renderer.read_deformed().unwrap();
        assert_eq!(deformed.vertex_count(), 0);
    }
}

#[test]
fn broken_poses_match_the_cpu_and_stay_finite() {
    let Some(asset) = load("RobotExpressive/RobotExpressive.glb") else {
        return;
    };
    let Some(renderer) = renderer(&asset, [16, 16]) else {
        return;
    };
    let mut renderer = renderer.unwrap();
    let rest = ScenePose::rest(&asset);
    let poses = [
        ScenePose::default(),
        ScenePose {
            weights: vec![f32::NAN, f32::INFINITY, 0.5],
            locals: rest.locals.clone(),
        },
        ScenePose {
            weights: vec![1.0; 50],
            locals: rest.locals[..3].to_vec(),
        },
    ];
    for pose in &poses {
        renderer.set_pose(pose).unwrap();
        let gpu = renderer.read_deformed().unwrap();
        let cpu = deform(&asset, pose);
        let (dp, dn, dd) = max_errors(&cpu, &gpu);
        assert!(dp <= 1e-5 && dn <= 1e-5 && dd <= 1e-5, "{dp} {dn} {dd}");
        assert!(
            gpu.parts
                .iter()
                .all(|p| p.positions.iter().all(|v| v.is_finite()))
        );
        renderer
            .render(&Camera::default(), &ViewOptions::default())
            .unwrap();
    }
}

#[test]
fn unsupported_options_are_errors() {
    let Some(context) = context() else { return };
    for sample_count in [0, 2, 3, 8] {
        let result = Renderer::new(
            &context.device,
            &context.queue,
            &MeshAsset::default(),
            RendererOptions {
                sample_count,
                ..RendererOptions::default()
            },
            [8, 8],
        );
        assert!(
            matches!(result, Err(GpuError::Unsupported(_))),
            "{sample_count}"
        );
    }
}

#[test]
fn degenerate_cameras_and_views_do_not_panic() {
    let Some(asset) = load("MorphStressTest/MorphStressTest.glb") else {
        return;
    };
    let Some(renderer) = renderer(&asset, [16, 16]) else {
        return;
    };
    let mut renderer = renderer.unwrap();
    renderer.set_pose(&ScenePose::rest(&asset)).unwrap();
    let cameras = [
        Camera {
            distance: 0.0,
            fov_y: 0.0,
            ..Camera::default()
        },
        Camera {
            target: Vec3::splat(f32::NAN),
            pitch: f32::INFINITY,
            ..Camera::default()
        },
    ];
    let view = ViewOptions {
        heat_scale: Some(-1.0),
        joint_size: f32::NAN,
        heatmap: true,
        skeleton: true,
        ..ViewOptions::default()
    };
    for camera in &cameras {
        renderer.render(camera, &view).unwrap();
        renderer.read_image().unwrap();
    }
}

#[test]
fn render_png_finds_its_own_device() {
    if context().is_none() {
        return;
    }
    let Some(asset) = load("SimpleSkin/SimpleSkin.gltf") else {
        return;
    };
    let pose = ScenePose::rest(&asset);
    let camera = Camera::framing(&deform(&asset, &pose).bounds().unwrap(), 2.0);
    let image =
        posespace::gpu::render_png(&asset, &pose, &camera, [64, 32], &ViewOptions::default())
            .unwrap();
    assert_eq!(image.dimensions(), (64, 32));
    let background = image[(0, 0)];
    assert!(image.pixels().any(|p| *p != background), "nothing drawn");
    assert!(matches!(
        posespace::gpu::render_png(&asset, &pose, &camera, [0, 32], &ViewOptions::default()),
        Err(GpuError::InvalidSize { .. })
    ));
}

/// A device opened the way eframe 0.37 opens its own (WebGPU default limits, 8192 texture
/// side), not by `GpuContext`: the editor's case.
#[test]
fn works_on_a_device_with_eframes_limits() {
    let Some(shared) = context() else { return };
    let Some(asset) = load("RobotExpressive/RobotExpressive.glb") else {
        return;
    };
    let adapter = &shared.adapter;
    let base = if adapter.get_info().backend == wgpu::Backend::Gl {
        wgpu::Limits::downlevel_webgl2_defaults()
    } else {
        wgpu::Limits::default()
    };
    let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("like eframe"),
        required_limits: wgpu::Limits {
            max_texture_dimension_2d: 8192,
            ..base
        },
        ..Default::default()
    }))
    .unwrap();
    let options = RendererOptions::for_adapter(adapter, &device);
    let mut renderer = Renderer::new(&device, &queue, &asset, options, [64, 64]).unwrap();
    // WebGL2 limits (eframe on GL) allow no storage buffers: the CPU path takes over.
    let expected = if adapter.get_info().backend == wgpu::Backend::Gl {
        DeformPath::Cpu
    } else {
        DeformPath::Gpu
    };
    assert_eq!(renderer.deform_path(), expected);
    let pose = ScenePose::rest(&asset);
    renderer.set_pose(&pose).unwrap();
    renderer
        .render(&Camera::default(), &ViewOptions::default())
        .unwrap();
    let (dp, _, _) = max_errors(&deform(&asset, &pose), &renderer.read_deformed().unwrap());
    assert!(dp <= 1e-5);
    assert!(matches!(
        renderer.resize(8193, 8),
        Err(GpuError::InvalidSize { max: 8192, .. })
    ));
}
