//! The simplicial complex that queries run on: vertices (samples and virtual centroids), simplices
//! with their precomputed barycentric maps, adjacency, and the hull boundary.

use super::blend::slot_orders;
use super::cells::{CellList, Subdivision, determinant};
use super::delaunay::{NONE, Triangulation};
use super::grid::StartGrid;
use super::locate::MAX_DIM;
use super::nearest::HullPoints;
use super::network::sort_ids;
use super::parallel;
use rustc_hash::FxHashMap;

/// The triangulated pose space in its working coordinates (normalised, reduced to the affine rank).
#[derive(Clone, Debug)]
pub(crate) struct Complex {
    /// Working dimension `k` (the affine rank of the samples), at least 1.
    pub dim: usize,
    /// Number of real samples; vertex ids at or above this are virtual.
    pub n_samples: usize,
    /// `dim` coordinates per vertex, samples first, then virtual centroids.
    pub coords: Vec<f64>,
    /// Samples whose centroid each virtual vertex is.
    pub virtual_members: Vec<Vec<u32>>,
    /// `dim + 1` vertex ids per simplex.
    pub simplices: Vec<u32>,
    /// Neighbour across the facet opposite each vertex, or `NONE` on the hull.
    pub neighbors: Vec<u32>,
    /// Per simplex: its first vertex (`dim` values), then the `dim × dim` inverse of its edge matrix.
    affine: Vec<f64>,
    /// Delaunay cell (index into `cells`) of each simplex.
    pub cell_of_simplex: Vec<u32>,
    /// Sample ids of each Delaunay cell.
    pub cells: CellList,
    /// The hull boundary.
    pub hull: Hull,
    /// Whether co-spherical cells were split symmetrically (false only if that split failed).
    pub symmetric: bool,
    /// Start simplices for unrelated queries.
    pub grid: StartGrid,
    /// Per simplex: a bound above which a smallest barycentric coordinate certifies that no other
    /// simplex holds the point within the walk's tolerance ([`unique_bounds`]).
    pub unique: Vec<f64>,
    /// Per simplex: its vertex slots in increasing order of vertex id, four bits each
    /// ([`slot_orders`]), the order a query lists its weights in.
    pub slot_order: Vec<u64>,
}

/// The boundary of the triangulated region: facets of simplices with no neighbour.
#[derive(Clone, Debug, Default)]
pub(crate) struct Hull {
    /// `(simplex, slot)`: the facet of `simplex` opposite its vertex in `slot`.
    pub facets: Vec<(u32, u32)>,
    /// Per facet, `dim` neighbouring facets: the one across the ridge that omits each vertex slot of the
    /// simplex other than `slot`, in slot order (the entry for `slot` itself is `NONE`). Stored with
    /// stride `dim + 1`.
    pub ridge_neighbors: Vec<u32>,
    /// Outward unit normal per facet (`dim` values).
    pub normals: Vec<f64>,
    /// `normal · x` for points `x` of the facet's hyperplane.
    pub offsets: Vec<f64>,
    /// Per facet, `c_j = (∇λ_j · ∇λ_slot) / |∇λ_slot|^2` for each slot `j` (stride `dim + 1`): the
    /// barycentric coordinates of the orthogonal projection onto the facet are `λ_j - λ_slot * c_j`.
    pub projection: Vec<f64>,
    /// Samples that are vertices of the hull.
    pub samples: Vec<u32>,
    /// Their coordinates, in both layouts Wolfe's method reads.
    pub sample_points: HullPoints,
    /// Hull facet incident to each vertex (`NONE` for interior vertices).
    pub vertex_facet: Vec<u32>,
}

/// Each simplex of `tri` as a cell: its vertex ids, sorted.
fn sorted_simplices(tri: &Triangulation) -> CellList {
    let mut cells = CellList::with_capacity(tri.len(), tri.simplices.len());
    for s in 0..tri.len() {
        cells.push_sorted(tri.simplex(s).iter().copied());
    }
    cells
}

/// Why the symmetric subdivision was rejected (the plain triangulation is used instead).
#[derive(Debug)]
pub(crate) struct Inconsistent;

impl Complex {
    /// Builds the query structure from the symmetric subdivision, or from the plain triangulation if the
    /// subdivision is not a valid complex (possible only for nearly, not exactly, co-spherical input).
    /// `tri_affine` holds the barycentric maps of `tri`'s simplices ([`affine_maps`]).
    pub fn new(
        points: &[f64],
        dim: usize,
        tri: &Triangulation,
        tri_affine: Vec<f64>,
        sub: Subdivision,
    ) -> Self {
        let n_samples = points.len() / dim;
        if sub.virtual_members.is_empty() {
            // No co-spherical cell: the triangulation is already the answer, adjacency included, and
            // every cell is one simplex, in order (a merged cell would have been split from a centroid).
            let cells = if sub.cells.len() == tri.len() {
                sub.cells
            } else {
                sorted_simplices(tri)
            };
            return Self::assemble(
                points.to_vec(),
                n_samples,
                dim,
                Vec::new(),
                tri.simplices.clone(),
                tri.neighbors.clone(),
                (0..tri.len() as u32).collect(),
                cells,
                true,
                Some(tri_affine),
            );
        }
        let mut coords = points.to_vec();
        for members in &sub.virtual_members {
            for c in 0..dim {
                let mean = members
                    .iter()
                    .map(|&v| points[v as usize * dim + c])
                    .sum::<f64>()
                    / members.len() as f64;
                coords.push(mean);
            }
        }
        match facet_adjacency(&sub.simplices, dim) {
            Ok(neighbors) if same_volume(&coords, &sub.simplices, points, tri, dim) => {
                Self::assemble(
                    coords,
                    n_samples,
                    dim,
                    sub.virtual_members,
                    sub.simplices,
                    neighbors,
                    sub.cell_of_simplex,
                    sub.cells,
                    true,
                    None,
                )
            }
            _ => {
                let cells = sorted_simplices(tri);
                Self::assemble(
                    points.to_vec(),
                    n_samples,
                    dim,
                    Vec::new(),
                    tri.simplices.clone(),
                    tri.neighbors.clone(),
                    (0..tri.len() as u32).collect(),
                    cells,
                    false,
                    Some(tri_affine),
                )
            }
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn assemble(
        coords: Vec<f64>,
        n_samples: usize,
        dim: usize,
        virtual_members: Vec<Vec<u32>>,
        simplices: Vec<u32>,
        neighbors: Vec<u32>,
        cell_of_simplex: Vec<u32>,
        cells: CellList,
        symmetric: bool,
        affine: Option<Vec<f64>>,
    ) -> Self {
        let affine = affine.unwrap_or_else(|| affine_maps(&coords, dim, &simplices));
        let mut complex = Self {
            dim,
            n_samples,
            coords,
            virtual_members,
            simplices,
            neighbors,
            affine,
            cell_of_simplex,
            cells,
            hull: Hull::default(),
            symmetric,
            grid: StartGrid::default(),
            unique: Vec::new(),
            slot_order: Vec::new(),
        };
        // For a large complex the hull is built on a second core while this one builds the start
        // grid, bounds the unique landings and sorts each simplex's slots (timed at d = 6, N = 50:
        // hull 1.0-1.1 ms; grid 1.0-1.2 ms before its fill lost its branches, unique bounds
        // 0.15 ms, slot orders 0.06 ms).
        let concurrently = parallel::threads_for(complex.len()) > 1;
        let (hull, (grid, unique, slot_order)) = parallel::join(
            concurrently,
            || complex.build_hull(),
            || {
                let unique = unique_bounds(&complex.coords, dim, &complex.affine);
                let orders = slot_orders(&complex.simplices, dim + 1);
                (complex.build_grid(), unique, orders)
            },
        );
        complex.unique = unique;
        complex.hull = hull;
        complex.grid = grid;
        complex.slot_order = slot_order;
        complex
    }

    /// Number of simplices.
    pub fn len(&self) -> usize {
        self.simplices.len() / (self.dim + 1)
    }

    /// Vertex ids of simplex `s`.
    pub fn simplex(&self, s: usize) -> &[u32] {
        let w = self.dim + 1;
        &self.simplices[s * w..(s + 1) * w]
    }

    /// Neighbour of simplex `s` across the facet opposite slot `i`.
    pub fn neighbor(&self, s: usize, i: usize) -> u32 {
        self.neighbors[s * (self.dim + 1) + i]
    }

    /// Coordinates of vertex `v`.
    pub fn vertex(&self, v: u32) -> &[f64] {
        &self.coords[v as usize * self.dim..(v as usize + 1) * self.dim]
    }

    /// The barycentric map of simplex `s`: its first vertex, then its inverse edge matrix.
    #[inline]
    pub fn affine_block(&self, s: usize) -> &[f64] {
        let stride = self.dim + self.dim * self.dim;
        &self.affine[s * stride..(s + 1) * stride]
    }

    fn build_grid(&self) -> StartGrid {
        let k = self.dim;
        let mut lower = vec![f64::INFINITY; k];
        let mut upper = vec![f64::NEG_INFINITY; k];
        for v in 0..self.n_samples {
            for c in 0..k {
                lower[c] = lower[c].min(self.coords[v * k + c]);
                upper[c] = upper[c].max(self.coords[v * k + c]);
            }
        }
        StartGrid::build(&lower, &upper, 4 * self.len() + 16, self.len(), |s, out| {
            out.fill(0.0);
            let verts = self.simplex(s);
            for &v in verts {
                for (o, x) in out.iter_mut().zip(self.vertex(v)) {
                    *o += x;
                }
            }
            let n = verts.len() as f64;
            out.iter_mut().for_each(|o| *o /= n);
        })
    }

    fn affine_of(&self, s: usize) -> (&[f64], &[f64]) {
        let stride = self.dim + self.dim * self.dim;
        let block = &self.affine[s * stride..(s + 1) * stride];
        block.split_at(self.dim)
    }

    /// Barycentric coordinates of `z` in simplex `s`, written to `out[..dim + 1]`.
    #[inline]
    pub fn barycentric(&self, s: usize, z: &[f64], out: &mut [f64]) {
        let k = self.dim;
        let (origin, inv) = self.affine_of(s);
        let mut rest = 1.0;
        for j in 0..k {
            let row = &inv[j * k..(j + 1) * k];
            let mut acc = 0.0;
            for c in 0..k {
                acc += row[c] * (z[c] - origin[c]);
            }
            out[j + 1] = acc;
            rest -= acc;
        }
        out[0] = rest;
    }

    /// Gradient of barycentric coordinate `slot` of simplex `s`, written to `out[..dim]`.
    pub fn barycentric_gradient(&self, s: usize, slot: usize, out: &mut [f64]) {
        let k = self.dim;
        let (_, inv) = self.affine_of(s);
        if slot == 0 {
            for c in 0..k {
                out[c] = -(0..k).map(|j| inv[j * k + c]).sum::<f64>();
            }
        } else {
            out[..k].copy_from_slice(&inv[(slot - 1) * k..slot * k]);
        }
    }

    fn build_hull(&self) -> Hull {
        let k = self.dim;
        let w = k + 1;
        let mut hull = Hull {
            vertex_facet: vec![NONE; self.coords.len() / k],
            ..Hull::default()
        };
        // Room for every facet up front: growing the four arrays facet by facet copied them over
        // and over.
        let facets = self.neighbors.iter().filter(|&&n| n == NONE).count();
        hull.facets.reserve_exact(facets);
        hull.normals.reserve_exact(facets * k);
        hull.offsets.reserve_exact(facets);
        hull.projection.reserve_exact(facets * w);
        let mut grad = vec![0.0; k];
        let mut grad_j = vec![0.0; k];
        for s in 0..self.len() {
            for slot in 0..w {
                if self.neighbor(s, slot) != NONE {
                    continue;
                }
                let f = hull.facets.len() as u32;
                hull.facets.push((s as u32, slot as u32));
                self.barycentric_gradient(s, slot, &mut grad);
                let g2: f64 = grad.iter().map(|x| x * x).sum();
                let g = g2.sqrt();
                // λ_slot decreases outwards, so the outward normal is -∇λ_slot.
                let v = self.simplex(s)[(slot + 1) % w];
                let on_facet = self.vertex(v);
                let mut offset = 0.0;
                for c in 0..k {
                    let n = -grad[c] / g;
                    hull.normals.push(n);
                    offset += n * on_facet[c];
                }
                hull.offsets.push(offset);
                for j in 0..w {
                    self.barycentric_gradient(s, j, &mut grad_j);
                    let dot: f64 = grad_j.iter().zip(&grad).map(|(a, b)| a * b).sum();
                    hull.projection.push(if j == slot { 1.0 } else { dot / g2 });
                }
                for (j, &vertex) in self.simplex(s).iter().enumerate() {
                    if j != slot && hull.vertex_facet[vertex as usize] == NONE {
                        hull.vertex_facet[vertex as usize] = f;
                    }
                }
            }
        }
        let mut samples: Vec<u32> = (0..self.n_samples as u32)
            .filter(|&v| hull.vertex_facet[v as usize] != NONE)
            .collect();
        samples.sort_unstable();
        hull.sample_points = HullPoints::new(
            samples
                .iter()
                .flat_map(|&v| self.vertex(v).iter().copied())
                .collect(),
            k,
        );
        hull.samples = samples;
        // Ridge adjacency between hull facets.
        hull.ridge_neighbors = vec![NONE; hull.facets.len() * w];
        // A ridge has `k - 1 <= MAX_DIM - 1` vertices: a fixed-size key (padded with `NONE`) needs no
        // allocation per ridge.
        let mut open: FxHashMap<[u32; MAX_DIM - 1], (u32, u32)> = FxHashMap::default();
        open.reserve(hull.facets.len() * k / 2);
        for (f, &(s, slot)) in hull.facets.iter().enumerate() {
            let verts = self.simplex(s as usize);
            for j in 0..w {
                if j == slot as usize {
                    continue;
                }
                let mut ridge = [NONE; MAX_DIM - 1];
                let mut len = 0;
                for (i, &v) in verts.iter().enumerate() {
                    if i != j && i != slot as usize {
                        ridge[len] = v;
                        len += 1;
                    }
                }
                sort_ids(&mut ridge[..len]);
                if let Some((g, gj)) = open.remove(&ridge) {
                    hull.ridge_neighbors[f * w + j] = g;
                    hull.ridge_neighbors[g as usize * w + gj as usize] = f as u32;
                } else {
                    open.insert(ridge, (f as u32, j as u32));
                }
            }
        }
        hull
    }

    /// Vertex ids of hull facet `f` and the slot of the simplex it omits.
    pub fn hull_facet(&self, f: usize) -> (usize, usize) {
        let (s, slot) = self.hull.facets[f];
        (s as usize, slot as usize)
    }

    /// Spreads weights given on complex vertices onto samples (virtual vertices share theirs equally).
    pub fn spread(&self, vertex: u32, weight: f64, out: &mut impl FnMut(u32, f64)) {
        if (vertex as usize) < self.n_samples {
            out(vertex, weight);
        } else {
            let members = &self.virtual_members[vertex as usize - self.n_samples];
            let share = weight / members.len() as f64;
            for &m in members {
                out(m, share);
            }
        }
    }
}

/// Per simplex: its first vertex (`dim` values) and the row-major inverse of its edge matrix (columns
/// `v_j - v_0`), so that barycentric coordinate `j >= 1` of `z` is row `j - 1` times `z - v_0`.
pub(crate) fn affine_maps(coords: &[f64], dim: usize, simplices: &[u32]) -> Vec<f64> {
    let stride = dim + dim * dim;
    let mut affine = vec![0.0; simplices.len() / (dim + 1) * stride];
    parallel::fill_chunks(&mut affine, stride, |first, share| {
        fill_affine_maps(coords, dim, simplices, first, share);
    });
    affine
}

/// The barycentric maps of the simplices `first..` of `simplices` (as many as `share` holds, laid out
/// as in [`affine_maps`]): one core's share of them.
pub(crate) fn fill_affine_maps(
    coords: &[f64],
    dim: usize,
    simplices: &[u32],
    first: usize,
    share: &mut [f64],
) {
    match dim {
        1 => fill_affine_maps_k::<1>(coords, simplices, first, share),
        2 => fill_affine_maps_k::<2>(coords, simplices, first, share),
        3 => fill_affine_maps_k::<3>(coords, simplices, first, share),
        4 => fill_affine_maps_k::<4>(coords, simplices, first, share),
        5 => fill_affine_maps_k::<5>(coords, simplices, first, share),
        6 => fill_affine_maps_k::<6>(coords, simplices, first, share),
        7 => fill_affine_maps_k::<7>(coords, simplices, first, share),
        _ => fill_affine_maps_k::<8>(coords, simplices, first, share),
    }
}

fn fill_affine_maps_k<const K: usize>(
    coords: &[f64],
    simplices: &[u32],
    first: usize,
    share: &mut [f64],
) {
    let stride = K + K * K;
    let vertices = simplices.chunks_exact(K + 1).skip(first);
    for (block, v) in share.chunks_exact_mut(stride).zip(vertices) {
        let origin = &coords[v[0] as usize * K..(v[0] as usize + 1) * K];
        let (head, inverse) = block.split_at_mut(K);
        head.copy_from_slice(origin);
        let mut e = [[0.0f64; K]; K];
        for j in 1..=K {
            let p = &coords[v[j] as usize * K..(v[j] as usize + 1) * K];
            for c in 0..K {
                e[c][j - 1] = p[c] - origin[c];
            }
        }
        for (out, row) in inverse.chunks_exact_mut(K).zip(invert(e)) {
            out.copy_from_slice(&row);
        }
    }
}

/// Per simplex, the bound [`Complex::unique`]: `G_s · D · (1e-9 + 1e-10 · G · D)`, with `D` the diagonal
/// of the vertices' bounding box, `G_s` the largest barycentric gradient of the simplex and `G` the
/// largest of all.
///
/// Why it certifies: all barycentric coordinates of `z` in `s` at least `m` put `z` at least `m / G_s`
/// inside `s`, so at that distance from every other simplex `n` (the simplices tile without overlap). A
/// walk accepts `n` when its computed coordinates are all at least `-1e-12`; the exact ones are then
/// at least `-1e-12 - e` with a rounding error `e` below `1e-13 · G · D`, which puts `z` within
/// `4 (k + 1) (1e-12 + e) D < 1e-9 · D · (1 + 0.1 · G · D)` of `n`. So `m` above the bound means no
/// other simplex can be accepted, and a walk from anywhere ends in `s`.
fn unique_bounds(coords: &[f64], dim: usize, affine: &[f64]) -> Vec<f64> {
    let k = dim;
    let mut lower = [f64::INFINITY; MAX_DIM];
    let mut upper = [f64::NEG_INFINITY; MAX_DIM];
    for p in coords.chunks_exact(k) {
        for c in 0..k {
            lower[c] = lower[c].min(p[c]);
            upper[c] = upper[c].max(p[c]);
        }
    }
    let diagonal = (0..k)
        .map(|c| (upper[c] - lower[c]).powi(2))
        .sum::<f64>()
        .sqrt();
    let stride = k + k * k;
    let gradients: Vec<f64> = affine
        .chunks_exact(stride)
        .map(|block| {
            let inv = &block[k..];
            let mut first = [0.0f64; MAX_DIM];
            let mut largest = 0.0f64;
            for row in inv.chunks_exact(k) {
                largest = largest.max(row.iter().map(|x| x * x).sum::<f64>());
                for c in 0..k {
                    first[c] -= row[c];
                }
            }
            largest
                .max(first[..k].iter().map(|x| x * x).sum::<f64>())
                .sqrt()
        })
        .collect();
    let overall = gradients.iter().copied().fold(0.0f64, f64::max);
    let scale = diagonal * (1e-9 + 1e-10 * overall * diagonal);
    gradients
        .into_iter()
        .map(|g| {
            let bound = g * scale;
            // A simplex whose bound is not a number (overflow) never certifies anything.
            if bound.is_finite() {
                bound
            } else {
                f64::INFINITY
            }
        })
        .collect()
}

/// Inverse of a `K × K` matrix by Gauss–Jordan elimination with partial pivoting; a singular matrix
/// yields zeros (its simplex then never reports containing a point).
fn invert<const K: usize>(mut a: [[f64; K]; K]) -> [[f64; K]; K] {
    let mut inv = [[0.0f64; K]; K];
    for (r, row) in inv.iter_mut().enumerate() {
        row[r] = 1.0;
    }
    for c in 0..K {
        let mut p = c;
        for r in c + 1..K {
            if a[r][c].abs() > a[p][c].abs() {
                p = r;
            }
        }
        if a[p][c] == 0.0 {
            return [[0.0; K]; K];
        }
        a.swap(c, p);
        inv.swap(c, p);
        let pivot = a[c][c];
        for j in 0..K {
            a[c][j] /= pivot;
            inv[c][j] /= pivot;
        }
        let (pivot_a, pivot_inv) = (a[c], inv[c]);
        for r in 0..K {
            if r != c {
                let f = a[r][c];
                if f != 0.0 {
                    for j in 0..K {
                        a[r][j] -= f * pivot_a[j];
                        inv[r][j] -= f * pivot_inv[j];
                    }
                }
            }
        }
    }
    inv
}

/// Neighbours by matching facets; fails if a facet is shared by more than two simplices.
pub(crate) fn facet_adjacency(simplices: &[u32], dim: usize) -> Result<Vec<u32>, Inconsistent> {
    let w = dim + 1;
    let count = simplices.len() / w;
    let mut neighbors = vec![NONE; simplices.len()];
    let mut open: FxHashMap<Vec<u32>, (u32, u32)> = FxHashMap::default();
    for s in 0..count {
        let v = &simplices[s * w..(s + 1) * w];
        for i in 0..w {
            let mut facet: Vec<u32> = (0..w).filter(|&j| j != i).map(|j| v[j]).collect();
            sort_ids(&mut facet);
            if let Some((t, ti)) = open.remove(&facet) {
                if neighbors[t as usize * w + ti as usize] != NONE {
                    return Err(Inconsistent);
                }
                neighbors[s * w + i] = t;
                neighbors[t as usize * w + ti as usize] = s as u32;
            } else {
                open.insert(facet, (s as u32, i as u32));
            }
        }
    }
    Ok(neighbors)
}

/// The summed and the smallest volume (up to the factor `1/k!`) of `simplices` (`dim + 1` ids each)
/// over `coords` (`dim` values per vertex).
pub(crate) fn volumes(coords: &[f64], dim: usize, simplices: &[u32]) -> (f64, f64) {
    let w = dim + 1;
    let mut total = 0.0;
    let mut smallest = f64::INFINITY;
    let mut e = vec![0.0; dim * dim];
    for v in simplices.chunks(w) {
        for j in 1..=dim {
            for c in 0..dim {
                e[(j - 1) * dim + c] =
                    coords[v[j] as usize * dim + c] - coords[v[0] as usize * dim + c];
            }
        }
        let vol = determinant(&mut e, dim).abs();
        total += vol;
        smallest = smallest.min(vol);
    }
    (total, smallest)
}

/// Whether the subdivision tiles the same volume as the triangulation with no overlap.
fn same_volume(
    coords: &[f64],
    simplices: &[u32],
    points: &[f64],
    tri: &Triangulation,
    dim: usize,
) -> bool {
    let (sub_volume, smallest) = volumes(coords, dim, simplices);
    let (tri_volume, _) = volumes(points, dim, &tri.simplices);
    smallest > 0.0 && (sub_volume - tri_volume).abs() <= 1e-9 * tri_volume
}
