//! Incremental Delaunay triangulation in `k` dimensions (`1 <= k <= 8`).
//!
//! Bowyer–Watson insertion in spatial (Morton) order, with an infinite vertex so that the hull needs no
//! bounding box: every hull facet carries a "ghost" cell. All decisions go through the exact predicates
//! of [`super::predicates`], and exact ties are broken by simulation of simplicity, so the result is a
//! valid triangulation for any input without duplicates: the Delaunay triangulation of the points with
//! infinitesimal, rank-ordered lifting weights. It refines the (unique) Delaunay subdivision; cells of
//! co-spherical points come out split arbitrarily and are merged again by [`super::cells`].

use super::exact::Sign;
use super::predicates::{MAX_ORDER, insphere_perturbed, orient};
use rustc_hash::FxHashMap;
use std::cmp::Ordering;

/// Marks the infinite vertex in a cell, and a missing neighbour in the output.
pub(crate) const NONE: u32 = u32::MAX;

/// A triangulation of the convex hull of a point set.
#[derive(Clone, Debug)]
pub(crate) struct Triangulation {
    /// Dimension `k` of the points.
    pub dim: usize,
    /// `k + 1` point indices per simplex, each simplex positively oriented.
    pub simplices: Vec<u32>,
    /// Per simplex, the neighbour across the facet opposite each vertex, or [`NONE`] on the hull.
    pub neighbors: Vec<u32>,
}

impl Triangulation {
    /// Number of simplices.
    pub fn len(&self) -> usize {
        self.simplices.len() / (self.dim + 1)
    }

    /// The point indices of simplex `s`.
    pub fn simplex(&self, s: usize) -> &[u32] {
        &self.simplices[s * (self.dim + 1)..(s + 1) * (self.dim + 1)]
    }

    /// The neighbours of simplex `s`.
    pub fn neighbors_of(&self, s: usize) -> &[u32] {
        &self.neighbors[s * (self.dim + 1)..(s + 1) * (self.dim + 1)]
    }
}

/// Why a triangulation could not be built; the callers reduce the input so that this does not happen.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum TriangulationError {
    /// No `k + 1` affinely independent points exist.
    Flat,
    /// The internal structure became inconsistent (a bug, reported rather than panicking).
    Internal(&'static str),
}

/// Triangulates `points` (`k` coordinates each, row-major). `priority` is a total order of the points
/// (a permutation of `0..n`) used for tie-breaking; passing an order that depends only on coordinates
/// makes the output independent of the input order.
pub(crate) fn triangulate(
    points: &[f64],
    dim: usize,
    priority: &[u32],
) -> Result<Triangulation, TriangulationError> {
    let n = points.len() / dim;
    let initial = initial_simplex(points, dim).ok_or(TriangulationError::Flat)?;
    let mut builder = Builder::new(points, dim, priority);
    builder.start(&initial)?;
    let mut in_initial = vec![false; n];
    for &v in &initial {
        in_initial[v as usize] = true;
    }
    let order = morton_order(points, dim);
    for v in order {
        if !in_initial[v as usize] {
            builder.insert(v)?;
        }
    }
    Ok(builder.finish())
}

/// Rank of each point in lexicographic order of its coordinates: an order-independent tie-break.
pub(crate) fn lexicographic_priority(points: &[f64], dim: usize) -> Vec<u32> {
    let n = points.len() / dim;
    let mut idx: Vec<u32> = (0..n as u32).collect();
    idx.sort_by(|&a, &b| {
        let pa = &points[a as usize * dim..(a as usize + 1) * dim];
        let pb = &points[b as usize * dim..(b as usize + 1) * dim];
        pa.iter()
            .zip(pb)
            .map(|(x, y)| x.total_cmp(y))
            .find(|o| *o != Ordering::Equal)
            .unwrap_or(Ordering::Equal)
    });
    let mut rank = vec![0u32; n];
    for (r, &i) in idx.iter().enumerate() {
        rank[i as usize] = r as u32;
    }
    rank
}

/// Greedy, well-shaped first simplex: each next vertex is the point farthest from the affine hull of
/// the ones chosen so far. Returns `None` when the points do not span `dim` dimensions.
fn initial_simplex(points: &[f64], dim: usize) -> Option<Vec<u32>> {
    let n = points.len() / dim;
    let p = |i: usize| &points[i * dim..(i + 1) * dim];
    if n < dim + 1 {
        return None;
    }
    let mut chosen = vec![0u32];
    let mut basis: Vec<Vec<f64>> = Vec::new();
    let origin = p(0).to_vec();
    for _ in 0..dim {
        let mut best = (0.0f64, usize::MAX, Vec::new());
        for i in 0..n {
            let mut r: Vec<f64> = p(i).iter().zip(&origin).map(|(a, b)| a - b).collect();
            for b in &basis {
                let dot: f64 = r.iter().zip(b).map(|(x, y)| x * y).sum();
                for (x, y) in r.iter_mut().zip(b) {
                    *x -= dot * y;
                }
            }
            let norm = r.iter().map(|x| x * x).sum::<f64>().sqrt();
            if norm > best.0 {
                best = (norm, i, r);
            }
        }
        if best.1 == usize::MAX || best.0 == 0.0 {
            return None;
        }
        let (norm, i, r) = best;
        basis.push(r.iter().map(|x| x / norm).collect());
        chosen.push(i as u32);
    }
    let refs: Vec<&[f64]> = chosen.iter().map(|&i| p(i as usize)).collect();
    match orient(&refs) {
        Ordering::Equal => None,
        Ordering::Less => {
            chosen.swap(0, 1);
            Some(chosen)
        }
        Ordering::Greater => Some(chosen),
    }
}

/// Indices of the points sorted along a Z-order (Morton) curve, for short walks between insertions.
fn morton_order(points: &[f64], dim: usize) -> Vec<u32> {
    let n = points.len() / dim;
    let bits = (63 / dim).min(20) as u32;
    let mut lo = vec![f64::INFINITY; dim];
    let mut hi = vec![f64::NEG_INFINITY; dim];
    for i in 0..n {
        for c in 0..dim {
            lo[c] = lo[c].min(points[i * dim + c]);
            hi[c] = hi[c].max(points[i * dim + c]);
        }
    }
    let scale = (1u64 << bits) as f64 - 1.0;
    let mut keyed: Vec<(u64, u32)> = (0..n)
        .map(|i| {
            let mut key = 0u64;
            let cells: Vec<u64> = (0..dim)
                .map(|c| {
                    let w = hi[c] - lo[c];
                    let t = if w > 0.0 {
                        (points[i * dim + c] - lo[c]) / w
                    } else {
                        0.0
                    };
                    (t * scale) as u64
                })
                .collect();
            for b in (0..bits).rev() {
                for &cell in &cells {
                    key = (key << 1) | ((cell >> b) & 1);
                }
            }
            (key, i as u32)
        })
        .collect();
    keyed.sort_unstable();
    keyed.into_iter().map(|(_, i)| i).collect()
}

/// A ridge (a facet minus one vertex), sorted, padded with `NONE - 1`.
type RidgeKey = [u32; MAX_ORDER - 1];

struct Builder<'a> {
    points: &'a [f64],
    dim: usize,
    priority: &'a [u32],
    /// `dim + 1` vertices per cell; [`NONE`] is the infinite vertex.
    verts: Vec<u32>,
    nbrs: Vec<u32>,
    alive: Vec<bool>,
    mark: Vec<u32>,
    free: Vec<u32>,
    epoch: u32,
    /// A point strictly inside the hull, which fixes the orientation of the ghost cells.
    inner: Vec<f64>,
    last: u32,
    rng: u64,
    stack: Vec<u32>,
    conflicts: Vec<u32>,
    boundary: Vec<(u32, u32)>,
    ridges: FxHashMap<RidgeKey, (u32, u32)>,
}

impl<'a> Builder<'a> {
    fn new(points: &'a [f64], dim: usize, priority: &'a [u32]) -> Self {
        Self {
            points,
            dim,
            priority,
            verts: Vec::new(),
            nbrs: Vec::new(),
            alive: Vec::new(),
            mark: Vec::new(),
            free: Vec::new(),
            epoch: 0,
            inner: vec![0.0; dim],
            last: 0,
            rng: 0x9E37_79B9_7F4A_7C15,
            stack: Vec::new(),
            conflicts: Vec::new(),
            boundary: Vec::new(),
            ridges: FxHashMap::default(),
        }
    }

    fn point(&self, v: u32) -> &'a [f64] {
        let d = self.dim;
        &self.points[v as usize * d..(v as usize + 1) * d]
    }

    fn cell(&self, c: u32) -> &[u32] {
        let w = self.dim + 1;
        &self.verts[c as usize * w..(c as usize + 1) * w]
    }

    fn neighbor(&self, c: u32, i: usize) -> u32 {
        self.nbrs[c as usize * (self.dim + 1) + i]
    }

    fn set_neighbor(&mut self, c: u32, i: usize, n: u32) {
        self.nbrs[c as usize * (self.dim + 1) + i] = n;
    }

    fn infinite_slot(&self, c: u32) -> Option<usize> {
        self.cell(c).iter().position(|&v| v == NONE)
    }

    fn alloc(&mut self, verts: &[u32]) -> u32 {
        let w = self.dim + 1;
        if let Some(c) = self.free.pop() {
            let at = c as usize * w;
            self.verts[at..at + w].copy_from_slice(verts);
            self.nbrs[at..at + w].fill(NONE);
            self.alive[c as usize] = true;
            self.mark[c as usize] = 0;
            c
        } else {
            let c = self.alive.len() as u32;
            self.verts.extend_from_slice(verts);
            self.nbrs.extend(std::iter::repeat_n(NONE, w));
            self.alive.push(true);
            self.mark.push(0);
            c
        }
    }

    /// Orientation of cell `c` with its vertex in slot `slot` replaced by the point `x`.
    fn orient_with(&self, c: u32, slot: usize, x: &[f64]) -> Sign {
        let mut refs: [&[f64]; MAX_ORDER] = [&[]; MAX_ORDER];
        for (i, &v) in self.cell(c).iter().enumerate() {
            refs[i] = if i == slot { x } else { self.point(v) };
        }
        orient(&refs[..self.dim + 1])
    }

    /// Whether the point `q` lies in the (perturbed) circumsphere of the finite cell `c`.
    fn finite_conflict(&self, c: u32, q: u32) -> bool {
        let mut refs: [&[f64]; MAX_ORDER] = [&[]; MAX_ORDER];
        let mut ranks = [0u32; MAX_ORDER];
        for (i, &v) in self.cell(c).iter().enumerate() {
            refs[i] = self.point(v);
            ranks[i] = self.priority[v as usize];
        }
        let k = self.dim;
        insphere_perturbed(
            &refs[..k + 1],
            &ranks[..k + 1],
            self.point(q),
            self.priority[q as usize],
        )
    }

    /// Whether inserting `q` destroys cell `c`.
    fn conflict(&self, c: u32, q: u32) -> bool {
        match self.infinite_slot(c) {
            None => self.finite_conflict(c, q),
            Some(slot) => match self.orient_with(c, slot, self.point(q)) {
                Ordering::Greater => true,
                Ordering::Less => false,
                // On the hull facet's hyperplane: inside its circumsphere within that hyperplane, which
                // is the in-sphere test of the finite cell across the facet (any sphere through the
                // facet cuts its hyperplane in the same sphere, weights included).
                Ordering::Equal => self.finite_conflict(self.neighbor(c, slot), q),
            },
        }
    }

    fn start(&mut self, initial: &[u32]) -> Result<(), TriangulationError> {
        let k = self.dim;
        for c in 0..k {
            self.inner[c] = initial.iter().map(|&v| self.point(v)[c]).sum::<f64>() / (k + 1) as f64;
        }
        let first = self.alloc(initial);
        let mut ghosts = Vec::with_capacity(k + 1);
        for i in 0..=k {
            let mut verts = initial.to_vec();
            verts[i] = NONE;
            let g = self.alloc(&verts);
            self.orient_ghost(g)?;
            let slot = self
                .infinite_slot(g)
                .ok_or(TriangulationError::Internal("ghost without infinity"))?;
            self.set_neighbor(g, slot, first);
            self.set_neighbor(first, i, g);
            ghosts.push(g);
        }
        self.ridges.clear();
        for &g in &ghosts {
            let slot = self
                .infinite_slot(g)
                .ok_or(TriangulationError::Internal("ghost without infinity"))?;
            self.link_ridges_around(g, slot)?;
        }
        if !self.ridges.is_empty() {
            return Err(TriangulationError::Internal(
                "unmatched ridge in the initial simplex",
            ));
        }
        self.last = first;
        Ok(())
    }

    /// Orders a ghost cell so that putting an outside point in place of infinity gives positive
    /// orientation (and the inner point negative).
    fn orient_ghost(&mut self, g: u32) -> Result<(), TriangulationError> {
        let slot = self
            .infinite_slot(g)
            .ok_or(TriangulationError::Internal("ghost without infinity"))?;
        let inner = std::mem::take(&mut self.inner);
        let o = self.orient_with(g, slot, &inner);
        self.inner = inner;
        match o {
            Ordering::Less => Ok(()),
            Ordering::Greater => {
                let (a, b) = if slot == 0 {
                    (1, 2)
                } else if slot == 1 {
                    (0, 2)
                } else {
                    (0, 1)
                };
                if self.dim == 1 {
                    // Two slots only: move infinity to the other slot.
                    self.swap_slots(g, 0, 1);
                } else {
                    self.swap_slots(g, a, b);
                }
                Ok(())
            }
            Ordering::Equal => Err(TriangulationError::Internal("inner point on a hull facet")),
        }
    }

    fn swap_slots(&mut self, c: u32, a: usize, b: usize) {
        let w = self.dim + 1;
        let at = c as usize * w;
        self.verts.swap(at + a, at + b);
        self.nbrs.swap(at + a, at + b);
    }

    /// Registers (or matches) the facets of cell `c` that contain the vertex in slot `fixed`, keyed by
    /// the ridge they share with the other cells of the same star.
    fn link_ridges_around(&mut self, c: u32, fixed: usize) -> Result<(), TriangulationError> {
        let k = self.dim;
        for m in 0..=k {
            if m == fixed {
                continue;
            }
            let mut key: RidgeKey = [NONE - 1; MAX_ORDER - 1];
            let mut n = 0;
            for (i, &v) in self.cell(c).iter().enumerate() {
                if i != fixed && i != m {
                    key[n] = v;
                    n += 1;
                }
            }
            key[..n].sort_unstable();
            if let Some((other, other_slot)) = self.ridges.remove(&key) {
                self.set_neighbor(c, m, other);
                self.set_neighbor(other, other_slot as usize, c);
            } else {
                self.ridges.insert(key, (c, m as u32));
            }
        }
        Ok(())
    }

    fn next_random(&mut self) -> u64 {
        self.rng ^= self.rng << 13;
        self.rng ^= self.rng >> 7;
        self.rng ^= self.rng << 17;
        self.rng
    }

    /// Finds a cell in conflict with `q` by a stochastic visibility walk from the last new cell, with a
    /// scan of all cells as the fallback should the walk not finish.
    fn locate_conflict(&mut self, q: u32) -> Option<u32> {
        let k = self.dim;
        let mut c = self.last;
        if !self.alive[c as usize] {
            c = self.alive.iter().position(|&a| a)? as u32;
        }
        let max_steps = 4 * self.alive.len() + 16;
        let qp = self.point(q);
        'walk: for _ in 0..max_steps {
            if let Some(slot) = self.infinite_slot(c) {
                if self.conflict(c, q) {
                    return Some(c);
                }
                c = self.neighbor(c, slot);
                continue;
            }
            let offset = (self.next_random() % (k as u64 + 1)) as usize;
            for t in 0..=k {
                let i = (t + offset) % (k + 1);
                if self.orient_with(c, i, qp) == Ordering::Less {
                    c = self.neighbor(c, i);
                    continue 'walk;
                }
            }
            // `q` lies in the closed cell and is not one of its vertices: strictly inside its sphere.
            return Some(c);
        }
        (0..self.alive.len() as u32).find(|&c| self.alive[c as usize] && self.conflict(c, q))
    }

    fn insert(&mut self, q: u32) -> Result<(), TriangulationError> {
        let k = self.dim;
        let start = self.locate_conflict(q).ok_or(TriangulationError::Internal(
            "no cell in conflict with a new point",
        ))?;
        if !self.conflict(start, q) {
            return Err(TriangulationError::Internal("located cell not in conflict"));
        }
        self.epoch = self.epoch.wrapping_add(2);
        if self.epoch < 2 {
            self.mark.fill(0);
            self.epoch = 2;
        }
        let in_conflict = self.epoch;
        let not_in_conflict = self.epoch + 1;
        self.stack.clear();
        self.conflicts.clear();
        self.boundary.clear();
        self.stack.push(start);
        self.conflicts.push(start);
        self.mark[start as usize] = in_conflict;
        while let Some(c) = self.stack.pop() {
            for i in 0..=k {
                let n = self.neighbor(c, i);
                let mark = self.mark[n as usize];
                if mark == in_conflict {
                    continue;
                }
                if mark != not_in_conflict && self.conflict(n, q) {
                    self.mark[n as usize] = in_conflict;
                    self.stack.push(n);
                    self.conflicts.push(n);
                } else {
                    self.mark[n as usize] = not_in_conflict;
                    self.boundary.push((c, i as u32));
                }
            }
        }
        self.ridges.clear();
        let boundary = std::mem::take(&mut self.boundary);
        let mut last_finite = NONE;
        let mut created = Vec::with_capacity(boundary.len());
        for &(c, i) in &boundary {
            let i = i as usize;
            let mut verts = [NONE; MAX_ORDER];
            verts[..=k].copy_from_slice(self.cell(c));
            verts[i] = q;
            let outside = self.neighbor(c, i);
            let new = self.alloc(&verts[..=k]);
            self.set_neighbor(new, i, outside);
            let back = (0..=k)
                .find(|&j| self.neighbor(outside, j) == c)
                .ok_or(TriangulationError::Internal("neighbour without back link"))?;
            self.set_neighbor(outside, back, new);
            if self.infinite_slot(new).is_some() {
                self.orient_ghost(new)?;
            } else {
                last_finite = new;
            }
            created.push(new);
        }
        for &new in &created {
            let slot = self
                .cell(new)
                .iter()
                .position(|&v| v == q)
                .ok_or(TriangulationError::Internal("new cell without its point"))?;
            self.link_ridges_around(new, slot)?;
        }
        if !self.ridges.is_empty() {
            return Err(TriangulationError::Internal(
                "cavity boundary is not closed",
            ));
        }
        for &c in &self.conflicts {
            self.alive[c as usize] = false;
        }
        self.free.extend_from_slice(&self.conflicts);
        self.boundary = boundary;
        self.last = if last_finite != NONE {
            last_finite
        } else {
            created[0]
        };
        Ok(())
    }

    fn finish(self) -> Triangulation {
        let k = self.dim;
        let w = k + 1;
        let mut remap = vec![NONE; self.alive.len()];
        let mut count = 0u32;
        for c in 0..self.alive.len() {
            if self.alive[c] && !self.verts[c * w..(c + 1) * w].contains(&NONE) {
                remap[c] = count;
                count += 1;
            }
        }
        let mut simplices = Vec::with_capacity(count as usize * w);
        let mut neighbors = Vec::with_capacity(count as usize * w);
        for c in 0..self.alive.len() {
            if remap[c] == NONE {
                continue;
            }
            simplices.extend_from_slice(&self.verts[c * w..(c + 1) * w]);
            neighbors.extend(
                self.nbrs[c * w..(c + 1) * w]
                    .iter()
                    .map(|&n| remap[n as usize]),
            );
        }
        Triangulation {
            dim: k,
            simplices,
            neighbors,
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;
    use crate::interp::predicates::insphere_exact;

    fn random_points(n: usize, dim: usize, seed: u64) -> Vec<f64> {
        let mut s = seed;
        (0..n * dim)
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (s >> 11) as f64 / (1u64 << 53) as f64
            })
            .collect()
    }

    /// Every simplex is positive, neighbours are mutual, and every facet is locally Delaunay (which
    /// implies the empty-sphere property globally).
    fn check(t: &Triangulation, points: &[f64]) {
        let k = t.dim;
        let p = |v: u32| &points[v as usize * k..(v as usize + 1) * k];
        for s in 0..t.len() {
            let refs: Vec<&[f64]> = t.simplex(s).iter().map(|&v| p(v)).collect();
            assert_eq!(orient(&refs), Ordering::Greater, "simplex {s} not positive");
            for (i, &n) in t.neighbors_of(s).iter().enumerate() {
                if n == NONE {
                    continue;
                }
                let back = t
                    .neighbors_of(n as usize)
                    .iter()
                    .filter(|&&m| m == s as u32)
                    .count();
                assert_eq!(back, 1, "neighbour link not mutual");
                let shared: Vec<u32> = t
                    .simplex(s)
                    .iter()
                    .enumerate()
                    .filter(|&(j, _)| j != i)
                    .map(|(_, &v)| v)
                    .collect();
                let opposite = t
                    .simplex(n as usize)
                    .iter()
                    .copied()
                    .find(|v| !shared.contains(v));
                let Some(opposite) = opposite else {
                    panic!("neighbours share every vertex")
                };
                assert_ne!(
                    insphere_exact(&refs, p(opposite)),
                    Ordering::Greater,
                    "facet not locally Delaunay"
                );
            }
        }
    }

    fn volume_sum(t: &Triangulation, points: &[f64]) -> f64 {
        let k = t.dim;
        (0..t.len())
            .map(|s| {
                let v = t.simplex(s);
                let mut m: Vec<f64> = Vec::new();
                for j in 1..=k {
                    for c in 0..k {
                        m.push(points[v[j] as usize * k + c] - points[v[0] as usize * k + c]);
                    }
                }
                det(&mut m, k).abs()
            })
            .sum::<f64>()
    }

    fn det(m: &mut [f64], n: usize) -> f64 {
        let mut d = 1.0;
        for c in 0..n {
            let p = (c..n)
                .max_by(|&a, &b| m[a * n + c].abs().total_cmp(&m[b * n + c].abs()))
                .unwrap_or(c);
            if p != c {
                for j in 0..n {
                    m.swap(c * n + j, p * n + j);
                }
                d = -d;
            }
            let piv = m[c * n + c];
            if piv == 0.0 {
                return 0.0;
            }
            d *= piv;
            for r in c + 1..n {
                let f = m[r * n + c] / piv;
                for j in c..n {
                    m[r * n + j] -= f * m[c * n + j];
                }
            }
        }
        d
    }

    #[test]
    fn random_sets_are_delaunay_in_every_dimension() {
        for dim in 1..=6 {
            for &n in &[dim + 1, dim + 5, 40] {
                let pts = random_points(n, dim, (dim * 100 + n) as u64);
                let pr = lexicographic_priority(&pts, dim);
                let t = triangulate(&pts, dim, &pr).unwrap_or_else(|e| panic!("{e:?}"));
                check(&t, &pts);
                assert!(t.len() >= 1);
            }
        }
    }

    #[test]
    fn grids_are_triangulated_validly_and_fill_the_box() {
        for dim in 1..=4 {
            let side: usize = if dim <= 2 { 4 } else { 3 };
            let total = side.pow(dim as u32);
            let mut pts = Vec::new();
            for i in 0..total {
                let mut r = i;
                for _ in 0..dim {
                    pts.push((r % side) as f64 / (side - 1) as f64);
                    r /= side;
                }
            }
            let pr = lexicographic_priority(&pts, dim);
            let t = triangulate(&pts, dim, &pr).unwrap_or_else(|e| panic!("{e:?}"));
            check(&t, &pts);
            let factorial: f64 = (1..=dim).map(|x| x as f64).product();
            let vol = volume_sum(&t, &pts) / factorial;
            assert!((vol - 1.0).abs() < 1e-12, "dim {dim}: volume {vol}");
            let mut used = vec![false; total];
            for &v in &t.simplices {
                used[v as usize] = true;
            }
            assert!(used.iter().all(|&u| u), "every grid point is a vertex");
        }
    }
}
