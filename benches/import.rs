//! Import cost of real glTF models: `posespace::mesh::import_gltf` on MorphStressTest (8 morph
//! targets on 1,528 vertices) and RobotExpressive (19 primitives, 2 skins, 14 clips, 752 skin weights
//! to normalise), from the file (the OS cache keeps it warm) and from bytes in memory.
//!
//! The models are read from `$POSESPACE_SHARED/gltf`, else `../shared/gltf` beside the checkout; a
//! missing model is skipped with a note.
#![allow(
    clippy::print_stdout,
    clippy::unwrap_used,
    clippy::expect_used,
    missing_docs
)]

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use posespace::mesh::{import_gltf, import_gltf_slice};
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Duration;

const MODELS: [&str; 2] = [
    "MorphStressTest/MorphStressTest.glb",
    "RobotExpressive/RobotExpressive.glb",
];

fn models_dir() -> PathBuf {
    match std::env::var_os("POSESPACE_SHARED") {
        Some(shared) if !shared.is_empty() => PathBuf::from(shared).join("gltf"),
        _ => PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/gltf"),
    }
}

fn import(c: &mut Criterion) {
    let mut group = c.benchmark_group("import");
    group
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    for relative in MODELS {
        let path = models_dir().join(relative);
        let Ok(bytes) = std::fs::read(&path) else {
            println!(
                "note: {} is missing; skipping its import benchmark",
                path.display()
            );
            continue;
        };
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        group.throughput(Throughput::Bytes(bytes.len() as u64));
        group.bench_with_input(BenchmarkId::new("file", &name), &path, |b, path| {
            b.iter(|| import_gltf(black_box(path)).unwrap())
        });
        group.bench_with_input(BenchmarkId::new("memory", &name), &bytes, |b, bytes| {
            b.iter(|| import_gltf_slice(black_box(bytes), None, "model.glb").unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, import);
criterion_main!(benches);
