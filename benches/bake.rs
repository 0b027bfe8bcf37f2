//! Bake throughput: frames of DOF values to frames of shape weights, for a synthetic project of three
//! 6-DOF regions (21 poses each: rest, ±extremes, combination poses, random ones) along smooth
//! 10,000-frame animations: `wide` (±85° on every DOF, almost always outside the hull, as real
//! animation mostly is at 6 DOFs) and `narrow` (±25°, partly inside). Measures the engine and the
//! baker, not CSV parsing. Throughput is in frames (all three regions) per second.
//!
//! Afterwards a summary prints frames per second from interleaved rounds, fastest run of each (the
//! least disturbed estimate on a shared machine); `POSESPACE_BENCH_SUMMARY_ONLY=1` prints only that.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::print_stderr,
    clippy::print_stdout,
    missing_docs
)]

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use posespace::interp::{Location, Locator};
use posespace::rig::{
    Baker, Channel, Dof, ExtrapolationSetting, Pose, Project, Region, RegionSettings, RigEvaluator,
};
use std::hint::black_box;
use std::time::{Duration, Instant};

const REGIONS: usize = 3;
const DOFS: usize = 6;
const FRAMES: usize = 10_000;

/// A seeded splitmix64 stream of numbers in `[0, 1)`.
struct Random(u64);

impl Random {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut x = self.0;
        x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        x ^= x >> 31;
        (x >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Rest, ±80° on every axis, four two-axis combinations and four random poses: 21 poses.
fn region(r: usize, extrapolation: ExtrapolationSetting) -> Region {
    let channels = [
        Channel::SwingY,
        Channel::SwingZ,
        Channel::TwistX,
        Channel::RotateX,
        Channel::RotateY,
        Channel::RotateZ,
    ];
    let dofs = (0..DOFS)
        .map(|d| Dof {
            name: format!("d{d}"),
            joint: format!("r{r}_j{}", d / 3),
            channel: channels[d],
            rotation_order: Default::default(),
            min: -90.0,
            max: 90.0,
            default: 0.0,
        })
        .collect();
    let mut values: Vec<Vec<f64>> = vec![vec![0.0; DOFS]];
    for d in 0..DOFS {
        for sign in [1.0, -1.0] {
            let mut v = vec![0.0; DOFS];
            v[d] = 80.0 * sign;
            values.push(v);
        }
    }
    for (a, b, sa, sb) in [
        (0, 1, 1.0, 1.0),
        (0, 1, -1.0, 1.0),
        (2, 3, 1.0, -1.0),
        (4, 5, 1.0, 1.0),
    ] {
        let mut v = vec![0.0; DOFS];
        v[a] = 60.0 * sa;
        v[b] = 60.0 * sb;
        values.push(v);
    }
    let mut random = Random(17 + r as u64);
    for _ in 0..4 {
        values.push((0..DOFS).map(|_| 120.0 * random.next() - 60.0).collect());
    }
    let poses = values
        .into_iter()
        .enumerate()
        .map(|(i, values)| Pose {
            name: if i == 0 {
                "rest".into()
            } else {
                format!("p{i}")
            },
            values,
            shape: (i > 0).then(|| format!("m/r{r}_p{i}")),
            enabled: true,
        })
        .collect();
    Region {
        name: format!("region{r}"),
        dofs,
        poses,
        settings: RegionSettings {
            ranges: None,
            extrapolation,
            rest_pose: Some("rest".into()),
        },
    }
}

fn project(extrapolation: ExtrapolationSetting) -> Project {
    Project {
        mesh: "synthetic.glb".into(),
        sculpted: Default::default(),
        regions: (0..REGIONS).map(|r| region(r, extrapolation)).collect(),
    }
}

/// A smooth animation: every DOF a sine of its own frequency and phase with amplitude `amplitude`
/// (degrees), at most about `amplitude / 55` degrees per frame.
fn animation(amplitude: f64) -> Vec<f64> {
    let width = REGIONS * DOFS;
    let mut frames = Vec::with_capacity(FRAMES * width);
    for f in 0..FRAMES {
        let t = f as f64 / 30.0;
        for j in 0..width {
            let omega = 0.3 + 0.05 * j as f64;
            frames.push(amplitude * (omega * t + 0.7 * j as f64).sin());
        }
    }
    frames
}

/// The share of region queries outside the hull, in percent.
fn outside_percent(project: &Project, frames: &[f64]) -> f64 {
    let evaluator = RigEvaluator::new(project, project.driven_shapes()).unwrap();
    let width = REGIONS * DOFS;
    let (mut outside, mut total) = (0usize, 0usize);
    for frame in frames.chunks_exact(width) {
        for (r, region) in evaluator.regions.iter().enumerate() {
            let pose = &frame[r * DOFS..(r + 1) * DOFS];
            let e = region
                .space
                .evaluate(pose, &mut Locator::default())
                .unwrap();
            outside += usize::from(matches!(e.location, Location::Outside { .. }));
            total += 1;
        }
    }
    100.0 * outside as f64 / total as f64
}

/// The same frames with a fresh locator per query (each starts from the start grid), to show what
/// keeping one locator per region across frames buys.
fn bake_fresh(evaluator: &RigEvaluator, frames: &[f64], out: &mut [f64]) {
    let width = REGIONS * DOFS;
    for frame in frames.chunks_exact(width) {
        out.fill(0.0);
        for (r, region) in evaluator.regions.iter().enumerate() {
            let pose = &frame[r * DOFS..(r + 1) * DOFS];
            let e = region
                .space
                .evaluate(pose, &mut Locator::default())
                .unwrap();
            for &(s, w) in e.weights.entries() {
                if let Some(col) = region.sample_shape[s] {
                    out[col] += w;
                }
            }
        }
        black_box(&out);
    }
}

const CASES: [(&str, ExtrapolationSetting, usize); 4] = [
    ("clamp", ExtrapolationSetting::Clamp, 0),
    ("clamp", ExtrapolationSetting::Clamp, 1),
    ("fade", ExtrapolationSetting::Fade { radius: 0.3 }, 0),
    ("radial", ExtrapolationSetting::Radial, 0),
];

fn animations() -> [(&'static str, Vec<f64>); 2] {
    [("wide", animation(85.0)), ("narrow", animation(25.0))]
}

/// Frames per second of every case and of the fresh-locator variant, fastest of interleaved rounds.
fn summary() {
    let animations = animations();
    let clamp = project(ExtrapolationSetting::Clamp);
    let evaluator = RigEvaluator::new(&clamp, clamp.driven_shapes()).unwrap();
    let mut out = vec![0.0f64; evaluator.shapes.len()];
    let mut bakers: Vec<Baker> = CASES
        .iter()
        .map(|&(_, setting, _)| Baker::new(&project(setting)).unwrap())
        .collect();
    let mut best = vec![Duration::MAX; CASES.len() + animations.len()];
    for _round in 0..10 {
        for (k, baker) in bakers.iter_mut().enumerate() {
            let frames = &animations[CASES[k].2].1;
            let start = Instant::now();
            baker.reset();
            black_box(baker.bake(frames).unwrap());
            best[k] = best[k].min(start.elapsed());
        }
        for (a, (_, frames)) in animations.iter().enumerate() {
            let start = Instant::now();
            bake_fresh(&evaluator, frames, &mut out);
            best[CASES.len() + a] = best[CASES.len() + a].min(start.elapsed());
        }
    }
    println!(
        "\nbake summary ({FRAMES} frames, {REGIONS} regions x {DOFS} DOFs, fastest of 10 interleaved rounds):"
    );
    let mut rows: Vec<String> = CASES
        .iter()
        .map(|(name, _, a)| format!("{name}/{}", animations[*a].0))
        .collect();
    rows.extend(
        animations
            .iter()
            .map(|(a, _)| format!("clamp_fresh_locator/{a}")),
    );
    for (row, time) in rows.iter().zip(&best) {
        let seconds = time.as_secs_f64();
        println!(
            "  {row:<28} {:>8.1} ms  {:>9.0} frames/s  {:>6.2} µs/frame",
            seconds * 1e3,
            FRAMES as f64 / seconds,
            seconds * 1e6 / FRAMES as f64
        );
    }
}

fn bake(c: &mut Criterion) {
    if std::env::var("POSESPACE_BENCH_SUMMARY_ONLY").is_ok_and(|v| v == "1") {
        summary();
        return;
    }
    let clamp = project(ExtrapolationSetting::Clamp);
    let animations = animations();
    for (name, frames) in &animations {
        eprintln!(
            "bake: {REGIONS} regions x {DOFS} DOFs, {} poses each, {FRAMES} frames ({name}): {:.1} % of region queries outside the hull",
            clamp.regions[0].poses.len(),
            outside_percent(&clamp, frames)
        );
    }
    let mut group = c.benchmark_group("bake");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(8))
        .throughput(Throughput::Elements(FRAMES as u64));
    for (name, setting, a) in CASES {
        let (animation, frames) = &animations[a];
        let mut baker = Baker::new(&project(setting)).unwrap();
        group.bench_function(format!("{name}/{animation}"), |b| {
            b.iter(|| {
                baker.reset();
                black_box(baker.bake(black_box(frames)).unwrap())
            })
        });
    }
    let evaluator = RigEvaluator::new(&clamp, clamp.driven_shapes()).unwrap();
    let mut out = vec![0.0f64; evaluator.shapes.len()];
    for (animation, frames) in &animations {
        group.bench_function(format!("clamp_fresh_locator/{animation}"), |b| {
            b.iter(|| bake_fresh(&evaluator, black_box(frames), &mut out))
        });
    }
    group.finish();
    summary();
}

criterion_group!(benches, bake);
criterion_main!(benches);
