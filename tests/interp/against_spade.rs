//! In two dimensions posespace's Delaunay triangulation is checked against spade's, an independent
//! implementation, on random pose sets in general position: the same triangles, and the same
//! barycentric weights at random poses inside the hull.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use posespace::interp::{BuildOptions, PoseSpace, SplitMix64};
use spade::{DelaunayTriangulation, Point2, Triangulation};
use std::collections::BTreeSet;

fn unit_square() -> BuildOptions {
    BuildOptions {
        ranges: Some(vec![(0.0, 1.0); 2]),
        ..BuildOptions::default()
    }
}

fn triangles_of_spade(
    points: &[Vec<f64>],
) -> (DelaunayTriangulation<Point2<f64>>, BTreeSet<[usize; 3]>) {
    let mut spade: DelaunayTriangulation<Point2<f64>> = DelaunayTriangulation::new();
    for (i, p) in points.iter().enumerate() {
        let handle = spade.insert(Point2::new(p[0], p[1])).unwrap();
        assert_eq!(handle.index(), i, "spade keeps insertion order");
    }
    let triangles = spade
        .inner_faces()
        .map(|f| {
            let mut t = f.vertices().map(|v| v.fix().index());
            t.sort_unstable();
            t
        })
        .collect();
    (spade, triangles)
}

#[test]
fn random_2d_sets_triangulate_as_spade_does() {
    let mut rng = SplitMix64::new(20_261_213);
    for (round, n) in [4, 10, 50, 200, 1000].iter().cycle().take(40).enumerate() {
        let points: Vec<Vec<f64>> = (0..*n)
            .map(|_| vec![rng.uniform(), rng.uniform()])
            .collect();
        let space = PoseSpace::build(&points, &unit_square()).unwrap();
        space.sanity_check().unwrap();
        let ours: BTreeSet<[usize; 3]> = (0..space.num_simplices())
            .map(|s| {
                let v = space.simplex(s).vertices;
                let mut t = [v[0], v[1], v[2]];
                t.sort_unstable();
                t
            })
            .collect();
        let (spade, theirs) = triangles_of_spade(&points);
        assert_eq!(
            ours.len(),
            space.num_simplices(),
            "round {round}: repeated simplices"
        );
        assert_eq!(ours, theirs, "round {round}, {n} points");

        // Barycentric weights at random convex combinations of three samples (inside the hull).
        for _ in 0..50 {
            let (a, b, c) = (
                (rng.uniform() * *n as f64) as usize % n,
                (rng.uniform() * *n as f64) as usize % n,
                (rng.uniform() * *n as f64) as usize % n,
            );
            let (s, t) = (rng.uniform(), rng.uniform());
            let (s, t) = if s + t > 1.0 {
                (1.0 - s, 1.0 - t)
            } else {
                (s, t)
            };
            let q: Vec<f64> = (0..2)
                .map(|k| {
                    points[a][k]
                        + s * (points[b][k] - points[a][k])
                        + t * (points[c][k] - points[a][k])
                })
                .collect();
            let weights = space.weights(&q);
            let face = match spade.locate(Point2::new(q[0], q[1])) {
                spade::PositionInTriangulation::OnFace(f) => f,
                // On an edge or a vertex both answers are right; the continuity tests cover them.
                _ => continue,
            };
            let face = spade.face(face);
            let [p0, p1, p2] = face.positions();
            let det = (p1.x - p0.x) * (p2.y - p0.y) - (p2.x - p0.x) * (p1.y - p0.y);
            let l1 = ((q[0] - p0.x) * (p2.y - p0.y) - (p2.x - p0.x) * (q[1] - p0.y)) / det;
            let l2 = ((p1.x - p0.x) * (q[1] - p0.y) - (q[0] - p0.x) * (p1.y - p0.y)) / det;
            let expected = [1.0 - l1 - l2, l1, l2];
            for (vertex, w) in face.vertices().iter().zip(expected) {
                let got = weights.get(vertex.fix().index());
                assert!(
                    (got - w).abs() < 1e-9,
                    "round {round}: weight {got} vs spade's {w}"
                );
            }
        }
    }
}
