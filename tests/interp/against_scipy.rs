//! Agreement with `scipy.spatial.Delaunay` and its barycentric weights (as `LinearNDInterpolator`
//! computes them) on point sets in general position, read from fixtures generated once by
//! `tests/fixtures/make_scipy_fixtures.py`.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use posespace::interp::{BuildOptions, PoseSpace};
use serde::Deserialize;
use std::path::PathBuf;

#[derive(Deserialize)]
struct Fixture {
    d: usize,
    points: Vec<Vec<f64>>,
    simplices: Vec<Vec<usize>>,
    queries: Vec<Vec<f64>>,
    query_weights: Vec<Vec<(usize, f64)>>,
}

fn fixtures() -> Vec<(String, Fixture)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/scipy");
    let mut out = Vec::new();
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "json") {
            let text = std::fs::read_to_string(&path).unwrap();
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            out.push((name, serde_json::from_str(&text).unwrap()));
        }
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    assert!(out.len() >= 13, "fixtures missing from {}", dir.display());
    out
}

fn unit_box(d: usize) -> BuildOptions {
    BuildOptions {
        ranges: Some(vec![(0.0, 1.0); d]),
        ..BuildOptions::default()
    }
}

#[test]
fn simplices_equal_scipy() {
    for (name, f) in fixtures() {
        let space = PoseSpace::build(&f.points, &unit_box(f.d)).unwrap();
        space.sanity_check().unwrap();
        assert_eq!(
            space.num_virtual_vertices(),
            0,
            "{name}: general position has no co-spherical cell"
        );
        let mut ours: Vec<Vec<usize>> = (0..space.num_simplices())
            .map(|s| {
                let mut v = space.simplex(s).vertices;
                v.sort_unstable();
                v
            })
            .collect();
        ours.sort();
        assert_eq!(ours, f.simplices, "{name}: simplices differ from scipy's");
    }
}

#[test]
fn weights_equal_scipy_barycentric_coordinates() {
    for (name, f) in fixtures() {
        let space = PoseSpace::build(&f.points, &unit_box(f.d)).unwrap();
        let mut worst = 0.0f64;
        for (q, expected) in f.queries.iter().zip(&f.query_weights) {
            let ours = space.weights(q).to_dense(f.points.len());
            let mut theirs = vec![0.0; f.points.len()];
            for &(s, w) in expected {
                theirs[s] = w;
            }
            for (a, b) in ours.iter().zip(&theirs) {
                worst = worst.max((a - b).abs());
            }
        }
        assert!(
            worst <= 1e-9,
            "{name}: weights differ from scipy's by {worst:e}"
        );
    }
}
