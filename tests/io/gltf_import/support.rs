//! Finding the shared models and small helpers.

use std::path::PathBuf;

/// The folder with the real test models: `$POSESPACE_SHARED/gltf`, else
/// `<crate>/../shared/gltf`.
pub fn models_dir() -> PathBuf {
    match std::env::var_os("POSESPACE_SHARED") {
        Some(shared) if !shared.is_empty() => PathBuf::from(shared).join("gltf"),
        _ => PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/gltf"),
    }
}

/// The path of model `relative` (e.g. "Fox/Fox.glb"), or `None` with a note when it is
/// missing outside CI. Under `CI=true` a missing model fails the test.
pub fn model(relative: &str) -> Option<PathBuf> {
    let path = models_dir().join(relative);
    if path.is_file() {
        return Some(path);
    }
    let message = format!("test model {} is missing", path.display());
    if std::env::var("CI").is_ok_and(|ci| ci == "true") {
        panic!("{message} (CI=true: shared/gltf must be present)");
    }
    eprintln!("note: {message}; skipping");
    None
}

/// `expected.json`, or `None` (with the same CI rule as [`model`]).
pub fn expected() -> Option<serde_json::Value> {
    let path = model("expected.json")?;
    Some(serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap())
}

/// Every model file listed in `expected.json`, relative to the models folder.
pub fn listed_models() -> Vec<String> {
    expected()
        .map(|e| e.as_object().unwrap().keys().cloned().collect())
        .unwrap_or_default()
}

/// A small deterministic generator (SplitMix64), so fuzz cases are reproducible.
pub struct Rng(posespace::interp::SplitMix64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(posespace::interp::SplitMix64::new(seed))
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0.next_u64()
    }

    /// Uniform in `0..n` (n > 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
}

/// Standard base64 with padding, for writing `data:` URIs in tests.
pub fn base64_encode(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::new();
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = u32::from_be_bytes([0, b[0], b[1], b[2]]);
        for i in 0..4 {
            if i <= chunk.len() {
                out.push(ALPHABET[(n >> (18 - 6 * i) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}
