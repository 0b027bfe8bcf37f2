//! Incremental Delaunay triangulation in `k` dimensions (`1 <= k <= 8`).
//!
//! Bowyer–Watson insertion in spatial (Morton) order, with an infinite vertex so that the hull needs no
//! bounding box: every hull facet carries a "ghost" cell. All decisions go through the exact predicates
//! of [`super::predicates`], and exact ties are broken by simulation of simplicity, so the result is a
//! valid triangulation for any input without duplicates: the Delaunay triangulation of the points with
//! infinitesimal, rank-ordered lifting weights. It refines the (unique) Delaunay subdivision; cells of
//! co-spherical points come out split arbitrarily and are merged again by [`super::cells`].

use super::exact::Sign;
use super::predicates::{
    insphere_filtered, insphere_filtered_pair, insphere_perturbed, orient, orient_replaced_pair,
};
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
    let initial = initial_simplex(points, dim).ok_or(TriangulationError::Flat)?;
    let order = brio_order(points, dim);
    match dim {
        1 => Builder::<1, 2>::new(points, priority).run(&initial, &order),
        2 => Builder::<2, 3>::new(points, priority).run(&initial, &order),
        3 => Builder::<3, 4>::new(points, priority).run(&initial, &order),
        4 => Builder::<4, 5>::new(points, priority).run(&initial, &order),
        5 => Builder::<5, 6>::new(points, priority).run(&initial, &order),
        6 => Builder::<6, 7>::new(points, priority).run(&initial, &order),
        7 => Builder::<7, 8>::new(points, priority).run(&initial, &order),
        8 => Builder::<8, 9>::new(points, priority).run(&initial, &order),
        _ => Err(TriangulationError::Internal("dimension out of range")),
    }
}

/// Rank of each point in lexicographic order of its coordinates: an order-independent tie-break.
///
/// The order of a stable sort by `f64::total_cmp` coordinate after coordinate, computed as a sort of
/// `(first coordinate's key, index)` pairs (no comparator reaching into the point array) and then,
/// within each run of equal first coordinates, a stable sort by the rest.
pub(crate) fn lexicographic_priority(points: &[f64], dim: usize) -> Vec<u32> {
    let n = points.len() / dim;
    let keyed = order_by_first_coordinate(points, dim);
    let mut idx: Vec<u32> = keyed.iter().map(|e| e.1).collect();
    let point = |i: u32| &points[i as usize * dim..(i as usize + 1) * dim];
    let mut at = 0;
    while at < n {
        let end = at
            + keyed[at..]
                .iter()
                .take_while(|e| e.0 == keyed[at].0)
                .count();
        if end - at > 1 {
            idx[at..end].sort_by(|&a, &b| {
                point(a)
                    .iter()
                    .zip(point(b))
                    .map(|(x, y)| x.total_cmp(y))
                    .find(|o| *o != Ordering::Equal)
                    .unwrap_or(Ordering::Equal)
            });
        }
        at = end;
    }
    let mut rank = vec![0u32; n];
    for (r, &i) in idx.iter().enumerate() {
        rank[i as usize] = r as u32;
    }
    rank
}

/// The points (`dim` coordinates each) as `(key, index)` pairs sorted by their first coordinate in
/// `f64::total_cmp` order, ties by index: the order of a stable sort by that coordinate. The key is
/// the coordinate's bits mapped so that unsigned order is `total_cmp`'s.
pub(crate) fn order_by_first_coordinate(points: &[f64], dim: usize) -> Vec<(u64, u32)> {
    let mut keyed: Vec<(u64, u32)> = points
        .chunks_exact(dim)
        .enumerate()
        .map(|(i, p)| (total_order_key(p[0]), i as u32))
        .collect();
    keyed.sort_unstable();
    keyed
}

/// `x`'s bits mapped so that comparing them as unsigned integers is `f64::total_cmp`: negative
/// values have every bit flipped, the others only the sign bit.
#[inline]
fn total_order_key(x: f64) -> u64 {
    let bits = x.to_bits();
    if bits >> 63 == 1 {
        !bits
    } else {
        bits | (1 << 63)
    }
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

/// Biased randomised insertion order (Amenta, Choi, Rote): rounds of doubling size drawn at random, each
/// sorted along a Z-order curve, so that walks between insertions are short and the work stays that of
/// a random order. The shuffle is seeded: the same input always gives the same order.
fn brio_order(points: &[f64], dim: usize) -> Vec<u32> {
    let n = points.len() / dim;
    let mut order: Vec<u32> = (0..n as u32).collect();
    let mut state = 0x2545_F491_4F6C_DD1Du64;
    for i in (1..n).rev() {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        order.swap(i, (state % (i as u64 + 1)) as usize);
    }
    let mut rounds: Vec<Vec<u32>> = Vec::new();
    let mut end = n;
    while end > 0 {
        let start = end / 2;
        let round = &order[start..end];
        let coords: Vec<f64> = round
            .iter()
            .flat_map(|&v| {
                points[v as usize * dim..(v as usize + 1) * dim]
                    .iter()
                    .copied()
            })
            .collect();
        rounds.push(
            morton_order(&coords, dim)
                .iter()
                .map(|&i| round[i as usize])
                .collect(),
        );
        end = start;
    }
    rounds.reverse();
    rounds.concat()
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

/// One cell: `W = dim + 1` vertices ([`NONE`] is the infinite vertex) and the neighbour across the
/// facet opposite each.
#[derive(Clone, Copy)]
struct Cell<const W: usize> {
    verts: [u32; W],
    nbrs: [u32; W],
}

/// The slots of `ids` holding `id`, one bit each (slot `j` is bit `j`), computed without branches.
#[inline(always)]
fn slots_holding<const W: usize>(ids: &[u32; W], id: u32) -> u32 {
    let mut mask = 0u32;
    for (j, &x) in ids.iter().enumerate() {
        mask |= u32::from(x == id) << j;
    }
    mask
}

/// The first slot of `ids` holding `id`, or `W` when none does.
///
/// Without branches: the slot of a vertex or neighbour is as good as random, so the early exit of
/// `position` mispredicted on most of the ridge rotation's searches, its hottest loop. The lowest bit
/// of [`slots_holding`] is the first slot, the same answer as `position`.
#[inline(always)]
fn first_slot<const W: usize>(ids: &[u32; W], id: u32) -> usize {
    (slots_holding(ids, id).trailing_zeros() as usize).min(W)
}

impl<const W: usize> Cell<W> {
    #[inline]
    fn infinite_slot(&self) -> Option<usize> {
        let slot = first_slot(&self.verts, NONE);
        (slot < W).then_some(slot)
    }

    #[inline]
    fn slot_of(&self, v: u32) -> Result<usize, TriangulationError> {
        match first_slot(&self.verts, v) {
            slot if slot < W => Ok(slot),
            _ => Err(TriangulationError::Internal("vertex not in its cell")),
        }
    }

    #[inline]
    fn slot_towards(&self, n: u32) -> Result<usize, TriangulationError> {
        match first_slot(&self.nbrs, n) {
            slot if slot < W => Ok(slot),
            _ => Err(TriangulationError::Internal("neighbour without back link")),
        }
    }
}

/// The triangulation under construction, in `K = dim` dimensions with cells of width `W = K + 1`
/// (both, because the two-lane orientation test works on `K × K` matrices).
struct Builder<'a, const K: usize, const W: usize> {
    points: &'a [f64],
    priority: &'a [u32],
    cells: Vec<Cell<W>>,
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
    created: Vec<(u32, u32, u32)>,
}

impl<'a, const K: usize, const W: usize> Builder<'a, K, W> {
    const DIM: usize = {
        assert!(K + 1 == W, "a cell has one vertex more than the dimension");
        K
    };

    fn new(points: &'a [f64], priority: &'a [u32]) -> Self {
        Self {
            points,
            priority,
            cells: Vec::new(),
            alive: Vec::new(),
            mark: Vec::new(),
            free: Vec::new(),
            epoch: 0,
            inner: vec![0.0; W - 1],
            last: 0,
            rng: 0x9E37_79B9_7F4A_7C15,
            stack: Vec::new(),
            conflicts: Vec::new(),
            boundary: Vec::new(),
            created: Vec::new(),
        }
    }

    fn run(mut self, initial: &[u32], order: &[u32]) -> Result<Triangulation, TriangulationError> {
        self.start(initial)?;
        let n = self.points.len() / Self::DIM;
        let mut in_initial = vec![false; n];
        for &v in initial {
            in_initial[v as usize] = true;
        }
        for &v in order {
            if !in_initial[v as usize] {
                self.insert(v)?;
            }
        }
        Ok(self.finish())
    }

    #[inline]
    fn point(&self, v: u32) -> &'a [f64] {
        let d = Self::DIM;
        &self.points[v as usize * d..(v as usize + 1) * d]
    }

    fn alloc(&mut self, verts: [u32; W]) -> u32 {
        let cell = Cell {
            verts,
            nbrs: [NONE; W],
        };
        if let Some(c) = self.free.pop() {
            self.cells[c as usize] = cell;
            self.alive[c as usize] = true;
            self.mark[c as usize] = 0;
            c
        } else {
            let c = self.cells.len() as u32;
            self.cells.push(cell);
            self.alive.push(true);
            self.mark.push(0);
            c
        }
    }

    /// Orientation of cell `c` with its vertex in slot `slot` replaced by the point `x`.
    fn orient_with(&self, c: u32, slot: usize, x: &[f64]) -> Sign {
        let mut refs: [&[f64]; W] = [&[]; W];
        for (i, &v) in self.cells[c as usize].verts.iter().enumerate() {
            refs[i] = if i == slot { x } else { self.point(v) };
        }
        orient(&refs)
    }

    /// Whether the point `q` lies in the (perturbed) circumsphere of the finite cell `c`.
    fn finite_conflict(&self, c: u32, q: u32) -> bool {
        let verts = &self.cells[c as usize].verts;
        match insphere_filtered(self.points, verts, self.point(q)) {
            Some(Ordering::Greater) => return true,
            Some(Ordering::Less) => return false,
            _ => {}
        }
        let mut refs: [&[f64]; W] = [&[]; W];
        let mut ranks = [0u32; W];
        for (i, &v) in self.cells[c as usize].verts.iter().enumerate() {
            refs[i] = self.point(v);
            ranks[i] = self.priority[v as usize];
        }
        insphere_perturbed(&refs, &ranks, self.point(q), self.priority[q as usize])
    }

    /// Whether inserting `q` destroys cell `c`.
    fn conflict(&self, c: u32, q: u32) -> bool {
        let cell = &self.cells[c as usize];
        match cell.infinite_slot() {
            None => self.finite_conflict(c, q),
            Some(slot) => match self.orient_with(c, slot, self.point(q)) {
                Ordering::Greater => true,
                Ordering::Less => false,
                // On the hull facet's hyperplane: inside its circumsphere within that hyperplane, which
                // is the in-sphere test of the finite cell across the facet (any sphere through the
                // facet cuts its hyperplane in the same sphere, weights included).
                Ordering::Equal => self.finite_conflict(cell.nbrs[slot], q),
            },
        }
    }

    /// The conflict tests of the untested cells among `nbrs` that the two-lane filters decide, two
    /// finite cells ([`insphere_filtered_pair`]) or two ghost cells ([`orient_replaced_pair`]) at a
    /// time; `None` for the rest, which the caller tests one by one in slot order as before, so the
    /// cavity grows in the same order either way.
    fn pair_conflicts(
        &self,
        nbrs: &[u32; W],
        q: u32,
        in_conflict: u32,
        not_in_conflict: u32,
    ) -> [Option<bool>; W] {
        let mut known = [None; W];
        if W < 6 {
            return known;
        }
        // The finite cells waiting for a partner in the in-sphere test, the ghost cells in the
        // orientation test (their conflict: `q` strictly beyond their hull facet).
        let (mut finite, mut ghost): (Option<usize>, Option<(usize, usize)>) = (None, None);
        let qp = self.point(q);
        for (i, &n) in nbrs.iter().enumerate() {
            let mark = self.mark[n as usize];
            if mark == in_conflict || mark == not_in_conflict {
                continue;
            }
            let cell = &self.cells[n as usize];
            match cell.infinite_slot() {
                None => match finite.take() {
                    None => finite = Some(i),
                    Some(first) => {
                        let pair = [&self.cells[nbrs[first] as usize].verts, &cell.verts];
                        let signs = insphere_filtered_pair(self.points, pair, qp);
                        for (slot, sign) in [first, i].into_iter().zip(signs) {
                            known[slot] = sign.map(|s| s == Ordering::Greater);
                        }
                    }
                },
                Some(infinite) => match ghost.take() {
                    None => ghost = Some((i, infinite)),
                    Some((first, first_infinite)) => {
                        let pair = [&self.cells[nbrs[first] as usize].verts, &cell.verts];
                        let signs = orient_replaced_pair::<K, W>(
                            self.points,
                            pair,
                            [first_infinite, infinite],
                            qp,
                        );
                        // `Equal` (on the facet's hyperplane) is left to `conflict`.
                        for (slot, sign) in [first, i].into_iter().zip(signs) {
                            known[slot] = match sign {
                                Some(Ordering::Greater) => Some(true),
                                Some(Ordering::Less) => Some(false),
                                _ => None,
                            };
                        }
                    }
                },
            }
        }
        known
    }

    fn start(&mut self, initial: &[u32]) -> Result<(), TriangulationError> {
        let k = Self::DIM;
        for c in 0..k {
            self.inner[c] = initial.iter().map(|&v| self.point(v)[c]).sum::<f64>() / W as f64;
        }
        let mut verts = [NONE; W];
        verts.copy_from_slice(initial);
        let first = self.alloc(verts);
        let mut ghosts = [NONE; W];
        for (i, ghost) in ghosts.iter_mut().enumerate() {
            let mut g = verts;
            g[i] = NONE;
            *ghost = self.alloc(g);
            self.cells[*ghost as usize].nbrs[i] = first;
            self.cells[first as usize].nbrs[i] = *ghost;
        }
        // Ghosts i and j share the facet without vertices i and j: slot j of ghost i and slot i of j.
        for i in 0..W {
            for j in 0..W {
                if i != j {
                    self.cells[ghosts[i] as usize].nbrs[j] = ghosts[j];
                }
            }
        }
        for &g in &ghosts {
            self.orient_ghost(g)?;
        }
        self.last = first;
        Ok(())
    }

    /// Orders a ghost cell so that putting an outside point in place of infinity gives positive
    /// orientation (and the inner point negative).
    fn orient_ghost(&mut self, g: u32) -> Result<(), TriangulationError> {
        let slot = self.cells[g as usize]
            .infinite_slot()
            .ok_or(TriangulationError::Internal("ghost without infinity"))?;
        let inner = std::mem::take(&mut self.inner);
        let o = self.orient_with(g, slot, &inner);
        self.inner = inner;
        match o {
            Ordering::Less => Ok(()),
            Ordering::Greater => {
                // Swap two slots (for one dimension, the only two: infinity moves).
                let (a, b) = if W == 2 {
                    (0, 1)
                } else if slot == 0 {
                    (1, 2)
                } else if slot == 1 {
                    (0, 2)
                } else {
                    (0, 1)
                };
                let cell = &mut self.cells[g as usize];
                cell.verts.swap(a, b);
                cell.nbrs.swap(a, b);
                Ok(())
            }
            Ordering::Equal => Err(TriangulationError::Internal("inner point on a hull facet")),
        }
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
        let mut c = self.last;
        if !self.alive[c as usize] {
            c = self.alive.iter().position(|&a| a)? as u32;
        }
        let max_steps = 4 * self.alive.len() + 16;
        let qp = self.point(q);
        // The finite cell the walk just left through a facet with `q` strictly beyond it: seen from
        // this cell, `q` lies strictly on the inner side of that facet (both cells are positively
        // oriented and lie on opposite sides of it), so its test would say `Greater` and is skipped.
        let mut came_from = NONE;
        'walk: for _ in 0..max_steps {
            let cell = self.cells[c as usize];
            if let Some(slot) = cell.infinite_slot() {
                if self.conflict(c, q) {
                    return Some(c);
                }
                c = cell.nbrs[slot];
                came_from = NONE;
                continue;
            }
            let offset = (self.next_random() % W as u64) as usize;
            for t in 0..W {
                let i = (t + offset) % W;
                if cell.nbrs[i] != came_from && self.orient_with(c, i, qp) == Ordering::Less {
                    came_from = c;
                    c = cell.nbrs[i];
                    continue 'walk;
                }
            }
            // `q` lies in the closed cell and is not one of its vertices: strictly inside its sphere.
            return Some(c);
        }
        (0..self.alive.len() as u32).find(|&c| self.alive[c as usize] && self.conflict(c, q))
    }

    fn insert(&mut self, q: u32) -> Result<(), TriangulationError> {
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
            let nbrs = self.cells[c as usize].nbrs;
            let known = self.pair_conflicts(&nbrs, q, in_conflict, not_in_conflict);
            for (i, &n) in nbrs.iter().enumerate() {
                let mark = self.mark[n as usize];
                if mark == in_conflict {
                    continue;
                }
                if mark != not_in_conflict && known[i].unwrap_or_else(|| self.conflict(n, q)) {
                    self.mark[n as usize] = in_conflict;
                    self.stack.push(n);
                    self.conflicts.push(n);
                } else {
                    self.mark[n as usize] = not_in_conflict;
                    self.boundary.push((c, i as u32));
                }
            }
        }
        // One new cell on each boundary facet, joined to the cell outside.
        let boundary = std::mem::take(&mut self.boundary);
        let mut created = std::mem::take(&mut self.created);
        created.clear();
        for &(c, i) in &boundary {
            let i = i as usize;
            let old = self.cells[c as usize];
            let mut verts = old.verts;
            verts[i] = q;
            let outside = old.nbrs[i];
            let new = self.alloc(verts);
            self.cells[new as usize].nbrs[i] = outside;
            let back = self.cells[outside as usize].slot_towards(c)?;
            self.cells[outside as usize].nbrs[back] = new;
            // The dying cell now points across its boundary facet to the new cell rather than the
            // old neighbour outside: the ridge rotation below stops at a neighbour not in conflict
            // (a new cell's mark is never the cavity's) and takes it as the cell it links.
            self.cells[c as usize].nbrs[i] = new;
            created.push((new, c, i as u32));
        }
        // Join the new cells to each other: the neighbour across the facet of a new cell that omits
        // slot m lies around the ridge they share; rotate about that ridge through the cavity until a
        // boundary facet is reached. New cells keep the slot layout of their old cell until oriented.
        for &(new, c, i) in &created {
            let i = i as usize;
            // The facets not yet linked, lowest slot first. During this cell's turn only its own
            // rotations link its facets, so the set is known up front (a test per slot mispredicted
            // on about half of them); the test inside stays, and is all but always false.
            let mut unlinked = slots_holding(&self.cells[new as usize].nbrs, NONE) & !(1 << i);
            while unlinked != 0 {
                let m = unlinked.trailing_zeros() as usize;
                unlinked &= unlinked - 1;
                if self.cells[new as usize].nbrs[m] != NONE {
                    continue;
                }
                // The ridge is the current cell's vertices but the two in `slot_e` and `slot_f`;
                // each step crosses the facet opposite `slot_e`. The rotation carries those two
                // slots rather than their vertices: in the first cell they are `m` and `i`; in the
                // next, the vertex of `slot_f` is the one to cross (its slot is searched) and the
                // cell's own vertex off the ridge sits in the slot facing the cell left behind. So a
                // step searches one vertex slot and one neighbour slot, and a rotation that ends in
                // its first cell searches none.
                let (mut cur, mut slot_e, mut slot_f) = (c, m, i);
                let mut steps = 0;
                loop {
                    // By reference, not copied: the loop only reads cells until it links the pair.
                    let cell = &self.cells[cur as usize];
                    let next = cell.nbrs[slot_e];
                    if self.mark[next as usize] != in_conflict {
                        // The new cell on this boundary facet (see above).
                        self.cells[new as usize].nbrs[m] = next;
                        self.cells[next as usize].nbrs[slot_f] = new;
                        break;
                    }
                    let f = cell.verts[slot_f];
                    let next_cell = &self.cells[next as usize];
                    (slot_e, slot_f) = (next_cell.slot_of(f)?, next_cell.slot_towards(cur)?);
                    cur = next;
                    steps += 1;
                    if steps > self.alive.len() {
                        return Err(TriangulationError::Internal("ridge rotation does not end"));
                    }
                }
            }
        }
        // Each new cell has `q` in the slot of the vertex it replaces, so it keeps its old cell's
        // orientation: the cavity is a ball of the (finite and ghost) cells, and coning its boundary
        // from `q` slot for slot orients every new cell like the cell it came from. Ghosts need no
        // test (debug builds check it).
        let mut last_finite = NONE;
        for &(new, _, _) in &created {
            match self.cells[new as usize].infinite_slot() {
                Some(slot) => debug_assert_eq!(
                    self.orient_with(new, slot, &self.inner),
                    Ordering::Less,
                    "a new ghost cell is oriented like its old cell"
                ),
                None => last_finite = new,
            }
        }
        for &c in &self.conflicts {
            self.alive[c as usize] = false;
        }
        self.free.extend_from_slice(&self.conflicts);
        self.last = if last_finite != NONE {
            last_finite
        } else {
            created.first().map_or(self.last, |c| c.0)
        };
        self.boundary = boundary;
        self.created = created;
        Ok(())
    }

    fn finish(self) -> Triangulation {
        let mut remap = vec![NONE; self.cells.len()];
        let mut count = 0u32;
        for (c, cell) in self.cells.iter().enumerate() {
            if self.alive[c] && cell.infinite_slot().is_none() {
                remap[c] = count;
                count += 1;
            }
        }
        let mut simplices = Vec::with_capacity(count as usize * W);
        let mut neighbors = Vec::with_capacity(count as usize * W);
        for (c, cell) in self.cells.iter().enumerate() {
            if remap[c] == NONE {
                continue;
            }
            simplices.extend_from_slice(&cell.verts);
            neighbors.extend(
                cell.nbrs
                    .iter()
                    .map(|&n| remap.get(n as usize).copied().unwrap_or(NONE)),
            );
        }
        Triangulation {
            dim: Self::DIM,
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

    #[test]
    fn the_priority_is_the_rank_of_a_stable_lexicographic_sort() {
        // Coordinates from a few values (many ties, both zeros, negatives, infinities), so that runs
        // of equal first coordinates and whole duplicate points occur.
        let values = [-1.5, -0.0, 0.0, 0.25, 1.0, f64::INFINITY, f64::NEG_INFINITY];
        let mut s = 5u64;
        for dim in 1..=4 {
            let points: Vec<f64> = (0..300 * dim)
                .map(|_| {
                    s = s
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    values[(s >> 33) as usize % values.len()]
                })
                .collect();
            let mut idx: Vec<u32> = (0..300).collect();
            idx.sort_by(|&a, &b| {
                let (pa, pb) = (
                    &points[a as usize * dim..][..dim],
                    &points[b as usize * dim..][..dim],
                );
                pa.iter()
                    .zip(pb)
                    .map(|(x, y)| x.total_cmp(y))
                    .find(|o| o.is_ne())
                    .unwrap_or(Ordering::Equal)
            });
            let mut expected = vec![0u32; 300];
            for (r, &i) in idx.iter().enumerate() {
                expected[i as usize] = r as u32;
            }
            assert_eq!(lexicographic_priority(&points, dim), expected, "dim {dim}");
        }
    }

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
