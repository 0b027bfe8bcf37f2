//! Hull slivers left by rounding, and how they are folded away.
//!
//! Poses on a line or a plane of the region's boundary (poses every 0.1 along a diagonal, a lattice on
//! the plane of two linearly dependent DOFs) are collinear or coplanar only as far as the arithmetic
//! lets them be: after rounding (or the projection onto a working plane) one of them sits 1e-17
//! outside or inside the others' line. The exact Delaunay triangulation of the rounded points then
//! keeps a *sliver* on the hull, a simplex whose height is a rounding error, and the barycentric map
//! of such a simplex is rounding noise: a pose exactly at one of its vertices could get 0.75 of its
//! own shape. [`fold_hull_slivers`] removes those simplices, as a triangulation of the unrounded poses
//! would have:
//!
//! - a vertex `v` of the sliver that lies (within [`FLAT_TOLERANCE`]) on a face `G` of the opposite
//!   facet, inside it, is *starred* into `G`: each simplex holding `G` but not `v` is split into the
//!   simplices with one vertex of `G` replaced by `v`, and the slivers holding both `G` and `v` go
//!   (three poses on a hull edge: the sliver and its neighbour become two good triangles);
//! - a sliver with no such vertex (four coplanar poses of a hull face in convex position) is peeled
//!   off the hull, which leaves its lower facets as hull facets.
//!
//! Every change is checked before it is kept: each new simplex positively oriented (exact predicate),
//! no pose orphaned, and at the end each facet shared at most twice, each ridge of the hull shared by
//! two hull facets, the volume unchanged to 1e-9. A triangulation without flat hull simplices (any set
//! in general position) is returned as it came, so its every output stays the same.

use super::cells::relative_distance_to_affine_hull;
use super::complex::{facet_adjacency, volumes};
use super::delaunay::{NONE, Triangulation};
use super::locate::MAX_DIM;
use super::network::sort_ids;
use super::predicates::orient;
use rustc_hash::FxHashMap;
use std::cmp::Ordering;

/// Relative height below which a simplex counts as flat: far above rounding (1e-16) and far below
/// any pose set a rigger means (a millionth of a degree over a 90 degree range is 1e-8).
const FLAT_TOLERANCE: f64 = 1e-9;

/// Rounds of folding; each folds every sliver it can (one change around a vertex per round), and a
/// sliver uncovered by a peel is folded in the next. A rotated 20 x 20 lattice needs 10 rounds, an
/// 8 x 8 x 8 one 53. After the last round what was folded is kept only if it passes the final checks,
/// so the cost stays bounded and the result is never invalid.
const MAX_ROUNDS: usize = 64;

/// `tri` with its flat hull simplices folded away, or `None` when it has none (or when folding them
/// would not give a valid triangulation, which keeps the original). `points` holds `tri.dim`
/// coordinates per sample, `priority` the samples' tie-breaking order (so that the slivers are folded
/// in an order that does not depend on the input's), and `suspects` the simplices whose barycentric
/// maps are ill-conditioned: only they can be flat, so a set in general position costs nothing here.
pub(crate) fn fold_hull_slivers(
    tri: &Triangulation,
    points: &[f64],
    priority: &[u32],
    suspects: &[usize],
) -> Option<Triangulation> {
    let k = tri.dim;
    let folder = Folder { k, points };
    let any = suspects.iter().any(|&s| {
        tri.neighbors_of(s).contains(&NONE) && folder.flat_vertex(tri.simplex(s)).is_some()
    });
    if !any {
        return None;
    }
    let (before, _) = volumes(points, k, &tri.simplices);
    let mut cells = tri.simplices.clone();
    let mut seen: Vec<u64> = vec![fingerprint(&cells, k)];
    for _ in 0..MAX_ROUNDS {
        let Some(next) = folder.round(&cells, priority) else {
            break;
        };
        cells = next;
        // A round may uncover as many slivers as it folds (a peel exposes the one below), so the
        // count of slivers need not fall; a triangulation seen before means folding goes in a circle.
        let print = fingerprint(&cells, k);
        if seen.contains(&print) {
            return None;
        }
        seen.push(print);
    }
    // Only the starting triangulation seen: no round changed anything.
    if seen.len() == 1 {
        return None;
    }
    let neighbors = facet_adjacency(&cells, k).ok()?;
    let (after, _) = volumes(points, k, &cells);
    let all_used = {
        let mut used = vec![false; points.len() / k];
        for &v in &cells {
            if let Some(u) = used.get_mut(v as usize) {
                *u = true;
            }
        }
        used.iter().all(|&u| u)
    };
    let valid = all_used
        && (after - before).abs() <= 1e-9 * before
        && hull_is_closed(&cells, &neighbors, k);
    valid.then_some(Triangulation {
        dim: k,
        simplices: cells,
        neighbors,
    })
}

/// What folding one sliver does: the simplices it removes and the ones it adds.
struct Change {
    removed: Vec<usize>,
    added: Vec<u32>,
}

struct Folder<'a> {
    k: usize,
    points: &'a [f64],
}

impl Folder<'_> {
    fn point(&self, v: u32) -> &[f64] {
        &self.points[v as usize * self.k..(v as usize + 1) * self.k]
    }

    /// One round over the flat hull simplices of `cells`, in the order of their vertices' priorities;
    /// `None` when it changes nothing.
    fn round(&self, cells: &[u32], priority: &[u32]) -> Option<Vec<u32>> {
        let w = self.k + 1;
        let neighbors = facet_adjacency(cells, self.k).ok()?;
        let count = cells.len() / w;
        let mut slivers: Vec<(Vec<u32>, usize)> = (0..count)
            .filter(|&s| neighbors[s * w..(s + 1) * w].contains(&NONE))
            .filter(|&s| self.flat_vertex(&cells[s * w..(s + 1) * w]).is_some())
            .map(|s| {
                let mut key: Vec<u32> = cells[s * w..(s + 1) * w]
                    .iter()
                    .map(|&v| priority.get(v as usize).copied().unwrap_or(u32::MAX))
                    .collect();
                key.sort_unstable();
                (key, s)
            })
            .collect();
        if slivers.is_empty() {
            return None;
        }
        // The simplices around each vertex, so that a fold looks only at its own neighbourhood.
        let mut incident: Vec<Vec<u32>> = vec![Vec::new(); self.points.len() / self.k];
        for (s, cell) in cells.chunks_exact(w).enumerate() {
            for &v in cell {
                if let Some(list) = incident.get_mut(v as usize) {
                    list.push(s as u32);
                }
            }
        }
        slivers.sort_unstable();
        let mut touched = vec![false; count];
        let mut added: Vec<u32> = Vec::new();
        let mut moved: Vec<u32> = Vec::new();
        for &(_, s) in &slivers {
            if touched[s] {
                continue;
            }
            let Some(change) = self
                .star(cells, &incident, s, priority)
                .or_else(|| Some(Self::peel(s)))
            else {
                continue;
            };
            // One change per simplex and per vertex a round: a second change around a vertex
            // already starred would miss the simplices the first one added.
            let vertices = || {
                change
                    .removed
                    .iter()
                    .flat_map(|&r| &cells[r * w..(r + 1) * w])
            };
            if change.removed.iter().any(|&r| touched[r]) || vertices().any(|v| moved.contains(v)) {
                continue;
            }
            if !keeps_every_vertex(cells, w, &incident, &touched, &change) {
                continue;
            }
            for &r in &change.removed {
                touched[r] = true;
            }
            moved.extend(vertices());
            added.extend_from_slice(&change.added);
        }
        if !touched.iter().any(|&t| t) {
            return None;
        }
        let mut next: Vec<u32> = Vec::with_capacity(cells.len() + added.len());
        for (s, cell) in cells.chunks_exact(w).enumerate() {
            if !touched[s] {
                next.extend_from_slice(cell);
            }
        }
        next.extend_from_slice(&added);
        Some(next)
    }

    /// Stars a vertex of sliver `s` into the face of its opposite facet that it lies on, if one does.
    fn star(
        &self,
        cells: &[u32],
        incident: &[Vec<u32>],
        s: usize,
        priority: &[u32],
    ) -> Option<Change> {
        let w = self.k + 1;
        let sliver = &cells[s * w..(s + 1) * w];
        let mut order: Vec<usize> = (0..w).collect();
        order.sort_by_key(|&j| priority.get(sliver[j] as usize).copied());
        for j in order {
            let v = sliver[j];
            let facet: Vec<u32> = sliver.iter().copied().filter(|&x| x != v).collect();
            let Some(beta) = self.facet_coordinates(&facet, v) else {
                continue;
            };
            if beta.iter().any(|&b| b < -FLAT_TOLERANCE) {
                continue;
            }
            let face: Vec<u32> = facet
                .iter()
                .zip(&beta)
                .filter(|&(_, &b)| b > FLAT_TOLERANCE)
                .map(|(&g, _)| g)
                .collect();
            if face.len() < 2 {
                continue;
            }
            if let Some(change) = self.star_into(cells, incident, v, &face) {
                return Some(change);
            }
        }
        None
    }

    /// The change that puts `v` into `face`, or `None` if a simplex holding both is not flat or a
    /// split one would not be positively oriented.
    fn star_into(
        &self,
        cells: &[u32],
        incident: &[Vec<u32>],
        v: u32,
        face: &[u32],
    ) -> Option<Change> {
        let w = self.k + 1;
        let mut change = Change {
            removed: Vec::new(),
            added: Vec::new(),
        };
        for &u in incident.get(face[0] as usize)? {
            let u = u as usize;
            let cell = &cells[u * w..(u + 1) * w];
            if !face.iter().all(|g| cell.contains(g)) {
                continue;
            }
            change.removed.push(u);
            if cell.contains(&v) {
                self.flat_vertex(cell)?;
                continue;
            }
            for g in face {
                let start = change.added.len();
                change
                    .added
                    .extend(cell.iter().map(|&x| if x == *g { v } else { x }));
                if !self.positive(&change.added[start..]) {
                    return None;
                }
            }
        }
        Some(change)
    }

    /// Removes sliver `s` from the hull; always possible (the final checks reject a pinched hull).
    fn peel(s: usize) -> Change {
        Change {
            removed: vec![s],
            added: Vec::new(),
        }
    }

    /// A vertex of `cell` that lies within [`FLAT_TOLERANCE`] (relative) of the affine hull of the
    /// others, if the simplex is flat.
    fn flat_vertex(&self, cell: &[u32]) -> Option<u32> {
        let mut refs: [&[f64]; MAX_DIM + 1] = [&[]; MAX_DIM + 1];
        cell.iter().copied().find(|&v| {
            let mut n = 0;
            for &x in cell.iter().filter(|&&x| x != v) {
                refs[n] = self.point(x);
                n += 1;
            }
            relative_distance_to_affine_hull(&refs[..n], self.point(v)) <= FLAT_TOLERANCE
        })
    }

    /// The barycentric coordinates, in `facet`, of the orthogonal projection of `v` onto the facet's
    /// affine hull, if `v` lies within [`FLAT_TOLERANCE`] of it and the facet itself is not flat.
    fn facet_coordinates(&self, facet: &[u32], v: u32) -> Option<Vec<f64>> {
        let k = self.k;
        let origin = self.point(facet[0]);
        let edges: Vec<Vec<f64>> = facet[1..]
            .iter()
            .map(|&f| (0..k).map(|c| self.point(f)[c] - origin[c]).collect())
            .collect();
        let target: Vec<f64> = (0..k).map(|c| self.point(v)[c] - origin[c]).collect();
        let scale = edges
            .iter()
            .chain(std::iter::once(&target))
            .map(|e| norm(e))
            .fold(0.0, f64::max);
        // Modified Gram-Schmidt: edges = Q R, so the projection's coordinates c solve R c = Q^T t.
        let m = edges.len();
        let mut q: Vec<Vec<f64>> = Vec::with_capacity(m);
        let mut r = vec![0.0; m * m];
        for (i, e) in edges.iter().enumerate() {
            let mut u = e.clone();
            for (j, b) in q.iter().enumerate() {
                let dot = dot(&u, b);
                r[j * m + i] = dot;
                u.iter_mut().zip(b).for_each(|(x, y)| *x -= dot * y);
            }
            let len = norm(&u);
            if len.is_nan() || len <= FLAT_TOLERANCE * scale {
                return None;
            }
            r[i * m + i] = len;
            q.push(u.iter().map(|x| x / len).collect());
        }
        let mut rest = target.clone();
        let mut qt = vec![0.0; m];
        for (j, b) in q.iter().enumerate() {
            qt[j] = dot(&rest, b);
            rest.iter_mut().zip(b).for_each(|(x, y)| *x -= qt[j] * y);
        }
        if norm(&rest) > FLAT_TOLERANCE * scale {
            return None;
        }
        let mut c = vec![0.0; m];
        for i in (0..m).rev() {
            let tail: f64 = (i + 1..m).map(|j| r[i * m + j] * c[j]).sum();
            c[i] = (qt[i] - tail) / r[i * m + i];
        }
        let mut beta = Vec::with_capacity(m + 1);
        beta.push(1.0 - c.iter().sum::<f64>());
        beta.extend_from_slice(&c);
        Some(beta)
    }

    /// Whether the simplex `cell` is positively oriented, as every simplex of a triangulation is.
    fn positive(&self, cell: &[u32]) -> bool {
        let mut refs: [&[f64]; MAX_DIM + 1] = [&[]; MAX_DIM + 1];
        for (i, &v) in cell.iter().enumerate() {
            refs[i] = self.point(v);
        }
        orient(&refs[..cell.len()]) == Ordering::Greater
    }
}

/// Whether every vertex of the simplices `change` removes from `cells` (`w` ids each, `incident`
/// listing them around each vertex) is still a vertex after it and this round's earlier changes
/// (`touched`).
fn keeps_every_vertex(
    cells: &[u32],
    w: usize,
    incident: &[Vec<u32>],
    touched: &[bool],
    change: &Change,
) -> bool {
    change.removed.iter().all(|&r| {
        cells[r * w..(r + 1) * w].iter().all(|v| {
            change.added.contains(v)
                || incident.get(*v as usize).is_some_and(|around| {
                    around
                        .iter()
                        .any(|&u| !touched[u as usize] && !change.removed.contains(&(u as usize)))
                })
        })
    })
}

/// Whether every ridge of the hull (a `(k - 2)`-face of a facet with no neighbour) lies in exactly two
/// hull facets: the boundary of the triangulated region is closed and not pinched along a ridge.
fn hull_is_closed(cells: &[u32], neighbors: &[u32], k: usize) -> bool {
    if k < 2 {
        return true;
    }
    let w = k + 1;
    let mut ridges: FxHashMap<Vec<u32>, u32> = FxHashMap::default();
    for (s, cell) in cells.chunks_exact(w).enumerate() {
        for slot in 0..w {
            if neighbors[s * w + slot] != NONE {
                continue;
            }
            for drop in (0..w).filter(|&d| d != slot) {
                let mut ridge: Vec<u32> = (0..w)
                    .filter(|&i| i != slot && i != drop)
                    .map(|i| cell[i])
                    .collect();
                sort_ids(&mut ridge);
                *ridges.entry(ridge).or_default() += 1;
            }
        }
    }
    ridges.values().all(|&c| c == 2)
}

/// A hash of the set of simplices `cells` (`k + 1` ids each), whatever their order and slot order.
fn fingerprint(cells: &[u32], k: usize) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut sorted: Vec<Vec<u32>> = cells
        .chunks_exact(k + 1)
        .map(|c| {
            let mut c = c.to_vec();
            sort_ids(&mut c);
            c
        })
        .collect();
    sorted.sort_unstable();
    let mut hasher = rustc_hash::FxHasher::default();
    sorted.hash(&mut hasher);
    hasher.finish()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;
    use crate::interp::cells::maps_and_screen;
    use crate::interp::delaunay::{lexicographic_priority, triangulate};
    use crate::interp::random::SplitMix64;

    fn fold(
        points: &[f64],
        k: usize,
        every_suspect: bool,
    ) -> (Triangulation, Option<Triangulation>) {
        let priority = lexicographic_priority(points, k);
        let tri = triangulate(points, k, &priority).unwrap();
        let (_, screen) = maps_and_screen(&tri, points);
        let suspects = if every_suspect {
            (0..tri.len()).collect()
        } else {
            screen.ill_conditioned()
        };
        let folded = fold_hull_slivers(&tri, points, &priority, &suspects);
        (tri, folded)
    }

    #[test]
    fn a_pose_a_rounding_error_inside_a_hull_edge_loses_its_sliver() {
        // (0.5, 1e-17) is inside the triangle by a rounding error: the exact triangulation has three
        // triangles, one of them of height 1e-17; folded, the two good ones remain, with the same area.
        let points = [0.0, 0.0, 1.0, 0.0, 0.5, 1.0, 0.5, 1e-17];
        let (tri, folded) = fold(&points, 2, false);
        assert_eq!(tri.len(), 3);
        let folded = folded.expect("the sliver is folded");
        assert_eq!(folded.len(), 2);
        let folder = Folder {
            k: 2,
            points: &points,
        };
        assert!(
            (volumes(&points, 2, &folded.simplices).0 - volumes(&points, 2, &tri.simplices).0)
                .abs()
                < 1e-15
        );
        for cell in folded.simplices.chunks_exact(3) {
            assert!(folder.positive(cell) && folder.flat_vertex(cell).is_none());
            assert!(
                cell.contains(&3),
                "the middle pose is a vertex of both: {cell:?}"
            );
        }
        assert_eq!(folded.neighbors.iter().filter(|&&n| n == NONE).count(), 4);
    }

    #[test]
    fn sets_in_general_position_are_left_as_they_are() {
        // Even with every simplex a suspect, random sets in every dimension have no flat hull simplex.
        let mut rng = SplitMix64::new(5);
        for k in 1..=6 {
            for n in [k + 1, 3 * k + 4, 40] {
                let points: Vec<f64> = (0..n * k).map(|_| rng.uniform()).collect();
                let (_, folded) = fold(&points, k, true);
                assert!(folded.is_none(), "k = {k}, n = {n}");
            }
        }
    }
}
