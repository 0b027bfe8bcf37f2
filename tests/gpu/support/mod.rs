//! Shared helpers of the GPU tests: the device, the shared models, random poses.
#![allow(dead_code, clippy::print_stderr)]

pub mod golden;

use std::path::PathBuf;
use std::sync::OnceLock;

use glam::{Quat, Vec3};
use posespace::gpu::GpuContext;
use posespace::mesh::{DeformedScene, MeshAsset, ScenePose, import_gltf};

/// Whether this run is CI (`CI=true`), where nothing may be skipped.
pub fn in_ci() -> bool {
    std::env::var("CI").is_ok_and(|ci| ci == "true")
}

/// The shared headless device, or `None` (with a note) when there is no adapter outside CI.
/// Under `CI=true` a missing adapter fails the test: CI installs lavapipe.
pub fn context() -> Option<&'static GpuContext> {
    static CONTEXT: OnceLock<Result<GpuContext, String>> = OnceLock::new();
    match CONTEXT.get_or_init(|| GpuContext::new_headless().map_err(|e| e.to_string())) {
        Ok(context) => Some(context),
        Err(error) if in_ci() => panic!("no GPU adapter under CI=true: {error}"),
        Err(error) => {
            eprintln!("note: no GPU adapter ({error}); skipping");
            None
        }
    }
}

/// The folder with the real test models: `$POSESPACE_SHARED/gltf`, else
/// `<crate>/../shared/gltf`.
pub fn models_dir() -> PathBuf {
    match std::env::var_os("POSESPACE_SHARED") {
        Some(shared) if !shared.is_empty() => PathBuf::from(shared).join("gltf"),
        _ => PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/gltf"),
    }
}

/// Model `relative` (e.g. "Fox/Fox.glb") imported, or `None` with a note when the file is
/// missing outside CI. Under `CI=true` a missing model fails the test.
pub fn load(relative: &str) -> Option<MeshAsset> {
    let path = models_dir().join(relative);
    if !path.is_file() {
        let message = format!("test model {} is missing", path.display());
        if in_ci() {
            panic!("{message} (CI=true: shared/gltf must be present)");
        }
        eprintln!("note: {message}; skipping");
        return None;
    }
    Some(import_gltf(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display())))
}

/// A small deterministic generator (SplitMix64).
pub struct Rng(posespace::interp::SplitMix64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(posespace::interp::SplitMix64::new(seed))
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0.next_u64()
    }

    /// Uniform in `[0, 1)`.
    pub fn unit(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 / (1u64 << 24) as f32
    }

    /// Uniform in `[lo, hi)`.
    pub fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.unit()
    }
}

/// A random pose: about a third of the shapes at 0, the rest in `[-0.25, 1.25)`; every
/// node rotated up to ~0.6 rad, nudged, and scaled (non-uniformly, up to ±20%) from `base`.
pub fn random_pose(asset: &MeshAsset, base: &ScenePose, rng: &mut Rng) -> ScenePose {
    let mut pose = base.clone();
    for w in &mut pose.weights {
        *w = if rng.unit() < 0.33 {
            0.0
        } else {
            rng.range(-0.25, 1.25)
        };
    }
    let extent = posespace::mesh::deform(asset, base)
        .bounds()
        .map_or(1.0, |b| b.radius());
    for local in &mut pose.locals {
        let axis = Vec3::new(
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
        );
        let turn = Quat::from_axis_angle(axis.normalize_or(Vec3::Y), rng.range(-0.6, 0.6));
        local.rotation = (turn * local.rotation).normalize();
        local.translation += Vec3::new(
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
        ) * (0.02 * extent);
        local.scale *= Vec3::new(
            rng.range(0.8, 1.2),
            rng.range(0.8, 1.2),
            rng.range(0.8, 1.2),
        );
    }
    pose
}

/// The largest differences between two deformed scenes, relative to the scene's size for
/// positions: (position error / max(1, radius), normal error, displacement error / max(1, radius)).
pub fn max_errors(cpu: &DeformedScene, gpu: &DeformedScene) -> (f32, f32, f32) {
    assert_eq!(cpu.parts.len(), gpu.parts.len(), "part count");
    let scale = cpu.bounds().map_or(1.0, |b| b.radius().max(1.0));
    let (mut dp, mut dn, mut dd) = (0f32, 0f32, 0f32);
    for (a, b) in cpu.parts.iter().zip(&gpu.parts) {
        assert_eq!(a.part, b.part);
        assert_eq!(
            a.positions.len(),
            b.positions.len(),
            "vertex count of {:?}",
            a.part
        );
        for (p, q) in a.positions.iter().zip(&b.positions) {
            dp = dp.max((*p - *q).abs().max_element());
        }
        for (n, m) in a.normals.iter().zip(&b.normals) {
            dn = dn.max((*n - *m).abs().max_element());
        }
        for (x, y) in a.displacement.iter().zip(&b.displacement) {
            dd = dd.max((x - y).abs());
        }
    }
    (dp / scale, dn, dd / scale)
}

/// Side of golden images: small enough to commit, big enough to see a face.
pub const GOLDEN_SIZE: u32 = 256;

/// Renders a golden image: [`GOLDEN_SIZE`]², the context's best options (4× MSAA on
/// lavapipe). The one function every golden test (and the project's demo character) uses.
pub fn golden_render(
    context: &GpuContext,
    asset: &MeshAsset,
    pose: &ScenePose,
    camera: &posespace::gpu::Camera,
    view: &posespace::gpu::ViewOptions,
) -> image::RgbaImage {
    posespace::gpu::render_image(
        context,
        asset,
        pose,
        camera,
        [GOLDEN_SIZE, GOLDEN_SIZE],
        view,
    )
    .unwrap()
}
