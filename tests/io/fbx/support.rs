//! Finding the shared FBX files, reading the manifest and the reference OBJ frames.

use std::path::PathBuf;

use glam::Vec3;
use posespace::mesh::{Animation, MeshAsset};

/// `$POSESPACE_SHARED/fbx`, else `<crate>/../shared/fbx`.
pub fn fbx_dir() -> PathBuf {
    match std::env::var_os("POSESPACE_SHARED") {
        Some(shared) if !shared.is_empty() => PathBuf::from(shared).join("fbx"),
        _ => PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/fbx"),
    }
}

/// The path of `relative` in the FBX folder, or `None` with a note when it is missing outside
/// CI. Under `CI=true` a missing file fails the test.
pub fn shared(relative: &str) -> Option<PathBuf> {
    let path = fbx_dir().join(relative);
    if path.is_file() {
        return Some(path);
    }
    let message = format!("shared FBX file {} is missing", path.display());
    if std::env::var("CI").is_ok_and(|ci| ci == "true") {
        panic!("{message} (CI=true: shared/fbx must be present)");
    }
    eprintln!("note: {message}; skipping");
    None
}

/// `manifest.json`'s models, or an empty list (with the same CI rule as [`shared`]).
pub fn manifest_models() -> Vec<serde_json::Value> {
    let Some(path) = shared("manifest.json") else {
        return Vec::new();
    };
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    manifest["models"].as_array().unwrap().clone()
}

/// The `v` lines of an OBJ file.
pub fn obj_positions(path: &std::path::Path) -> Vec<Vec3> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter_map(|line| line.strip_prefix("v "))
        .map(|rest| {
            let c: Vec<f32> = rest
                .split_whitespace()
                .map(|x| x.parse().unwrap())
                .collect();
            Vec3::new(c[0], c[1], c[2])
        })
        .collect()
}

/// The clip a manifest frame names: a substring of the stack name, or the only (first) stack.
pub fn clip<'a>(asset: &'a MeshAsset, stack: Option<&str>) -> &'a Animation {
    match stack {
        Some(part) => asset
            .animations
            .iter()
            .find(|a| a.name.contains(part))
            .unwrap_or_else(|| panic!("no clip named like {part:?}")),
        None => asset.animations.first().expect("the file has a clip"),
    }
}

/// The largest distance between matching points, over the diagonal of `reference`'s box.
pub fn relative_error(posed: &[Vec3], reference: &[Vec3]) -> f64 {
    assert_eq!(posed.len(), reference.len());
    let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    for p in reference {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    let diagonal = f64::from((hi - lo).length());
    let worst = posed
        .iter()
        .zip(reference)
        .map(|(a, b)| f64::from(a.distance(*b)))
        .fold(0.0, f64::max);
    worst / diagonal
}

/// A small deterministic generator (SplitMix64), so fuzz cases are reproducible.
pub struct Rng(posespace::interp::SplitMix64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(posespace::interp::SplitMix64::new(seed))
    }

    /// Uniform in `0..n` (n > 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.0.next_u64() % n as u64) as usize
    }
}
