//! From a Delaunay triangulation with arbitrary tie-breaks to the symmetric subdivision.
//!
//! Co-spherical poses (a square, a grid, a cube of combination poses) have no unique Delaunay
//! triangulation; any diagonal the triangulator picks makes the weights depend on the input order and
//! breaks mirror symmetry. This module merges the simplices of each co-spherical group back into its
//! Delaunay *cell* (a convex polytope), then splits every non-simplicial cell canonically: each
//! non-simplicial face, lowest dimension first, is coned from the centroid of its vertices, and the cell
//! from its own centroid. A centroid is a *virtual vertex*: its weight is shared equally by the vertices
//! of its face, so `Σ w_i x_i = q` still holds and every weight stays in `[0, 1]`. A face shared by two
//! cells is split once and identically for both, so the weights agree across it.

use super::complex::fill_affine_maps;
use super::delaunay::{NONE, Triangulation};
use super::network::sort_ids;
use super::parallel;
use super::predicates::{MAX_ORDER, larger};
use rustc_hash::FxHashMap;

/// Relative tolerance below which a lifted determinant counts as "co-spherical".
const COSPHERICAL_TOLERANCE: f64 = 1e-10;

/// Relative distance below which a point counts as lying in an affine hull.
const FLAT_TOLERANCE: f64 = 1e-9;

/// Sorted lists of sample ids, one per Delaunay cell, in one array: a `Vec` per cell cost an
/// allocation (and a free) per simplex of every build.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub(crate) struct CellList {
    /// Where each cell starts in `members`, and one past the last cell's end.
    offsets: Vec<u32>,
    members: Vec<u32>,
}

impl CellList {
    /// An empty list with room for `cells` cells of `members` ids in all.
    pub fn with_capacity(cells: usize, members: usize) -> Self {
        let mut offsets = Vec::with_capacity(cells + 1);
        offsets.push(0);
        Self {
            offsets,
            members: Vec::with_capacity(members),
        }
    }

    /// Appends a cell of the ids `ids`, sorted and without repeats.
    pub fn push_sorted(&mut self, ids: impl IntoIterator<Item = u32>) {
        let start = self.members.len();
        self.members.extend(ids);
        let cell = &mut self.members[start..];
        sort_ids(cell);
        let mut kept = 0;
        for i in 0..cell.len() {
            if i == 0 || cell[i] != cell[kept - 1] {
                cell[kept] = cell[i];
                kept += 1;
            }
        }
        self.members.truncate(start + kept);
        self.offsets.push(self.members.len() as u32);
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// The cells in order.
    pub fn iter(&self) -> impl Iterator<Item = &[u32]> {
        self.offsets
            .windows(2)
            .map(|w| &self.members[w[0] as usize..w[1] as usize])
    }
}

/// The symmetric simplicial subdivision, before its geometry is precomputed.
#[derive(Clone, Debug, Default)]
pub(crate) struct Subdivision {
    /// `dim + 1` vertex ids per simplex: ids below the sample count are samples, the rest virtual.
    pub simplices: Vec<u32>,
    /// For each virtual vertex (id `samples + i`), the samples whose centroid it is.
    pub virtual_members: Vec<Vec<u32>>,
    /// The Delaunay cells: the sample ids of each cell (simplicial or not), sorted.
    pub cells: CellList,
    /// Cell index of each simplex of `simplices`.
    pub cell_of_simplex: Vec<u32>,
}

/// Per simplex of a triangulation, a bit per neighbour slot of a later neighbour whose vertices are
/// co-spherical with it: what [`symmetric_subdivision`] merges.
pub(crate) struct Screen(Vec<u16>);

/// The [`Screen`] bit of a simplex whose barycentric map is too ill-conditioned to trust for its
/// circumsphere: the only simplices that can be flat (see [`super::flat_hull`]). Above every
/// neighbour slot's bit.
const ILL_CONDITIONED: u16 = 1 << 15;

impl Screen {
    /// The simplices marked [`ILL_CONDITIONED`].
    pub fn ill_conditioned(&self) -> Vec<usize> {
        (0..self.0.len())
            .filter(|&s| self.0[s] & ILL_CONDITIONED != 0)
            .collect()
    }
}

/// The barycentric maps of `tri` (see [`super::complex::affine_maps`]) and its co-spherical
/// [`Screen`], in one parallel pass: each core computes the maps of its share of the simplices and
/// then screens the same simplices with them, while they are in its cache, so the build starts one
/// thread for both. `points` holds the `tri.dim` coordinates of each sample.
pub(crate) fn maps_and_screen(tri: &Triangulation, points: &[f64]) -> (Vec<f64>, Screen) {
    let k = tri.dim;
    let stride = k + k * k;
    let mut affine = vec![0.0; tri.len() * stride];
    let mut cospherical = vec![0u16; tri.len()];
    parallel::fill_chunks2(
        &mut affine,
        stride,
        &mut cospherical,
        1,
        |first, maps, bits| {
            fill_affine_maps(points, k, &tri.simplices, first, maps);
            screen_share(tri, points, first, maps, bits);
        },
    );
    (affine, Screen(cospherical))
}

/// Merges co-spherical simplices of `tri` into cells and splits the non-simplicial ones symmetrically.
/// `points` holds the `tri.dim` coordinates of each sample; `screen` comes from [`maps_and_screen`].
pub(crate) fn symmetric_subdivision(
    tri: &Triangulation,
    points: &[f64],
    screen: Screen,
) -> Subdivision {
    let k = tri.dim;
    let n_samples = (points.len() / k) as u32;
    let groups = cospherical_groups(tri, screen);
    let mut splitter = Splitter {
        dim: k,
        points,
        n_samples,
        virtual_index: FxHashMap::default(),
        virtual_members: Vec::new(),
        memo: FxHashMap::default(),
    };
    let mut out = Subdivision::default();
    out.simplices.reserve(tri.simplices.len());
    out.cell_of_simplex.reserve(tri.len());
    out.cells = CellList::with_capacity(groups.offsets.len() - 1, tri.simplices.len());
    for group in groups.iter() {
        let cell_id = out.cells.len() as u32;
        out.cells.push_sorted(
            group
                .iter()
                .flat_map(|&s| tri.simplex(s as usize).iter().copied()),
        );
        if group.len() == 1 {
            out.simplices
                .extend_from_slice(tri.simplex(group[0] as usize));
            out.cell_of_simplex.push(cell_id);
        } else {
            let pieces: Vec<Vec<u32>> = group
                .iter()
                .map(|&s| {
                    let mut v = tri.simplex(s as usize).to_vec();
                    sort_ids(&mut v);
                    v
                })
                .collect();
            for simplex in splitter.split(&pieces, k) {
                out.simplices.extend_from_slice(&simplex);
                out.cell_of_simplex.push(cell_id);
            }
        }
    }
    out.virtual_members = splitter.virtual_members;
    out
}

/// Circumspheres of the simplices `first..` (as many as `out` holds) from their barycentric maps
/// `affine` (those simplices' only): `k` center coordinates, the squared radius, and 1 or 0 for
/// whether the map is well-conditioned enough to trust (stride `k + 2`).
fn circumspheres(
    tri: &Triangulation,
    points: &[f64],
    affine: &[f64],
    first: usize,
    out: &mut [f64],
) {
    match tri.dim {
        1 => circumspheres_k::<1>(tri, points, affine, first, out),
        2 => circumspheres_k::<2>(tri, points, affine, first, out),
        3 => circumspheres_k::<3>(tri, points, affine, first, out),
        4 => circumspheres_k::<4>(tri, points, affine, first, out),
        5 => circumspheres_k::<5>(tri, points, affine, first, out),
        6 => circumspheres_k::<6>(tri, points, affine, first, out),
        7 => circumspheres_k::<7>(tri, points, affine, first, out),
        _ => circumspheres_k::<8>(tri, points, affine, first, out),
    }
}

/// [`circumspheres`] in `K` dimensions: constant loop bounds, the same operations in the same order
/// as a loop over the dimension would do (so the same bits).
fn circumspheres_k<const K: usize>(
    tri: &Triangulation,
    points: &[f64],
    affine: &[f64],
    first: usize,
    spheres: &mut [f64],
) {
    let stride = K + K * K;
    let mut r = [0.0f64; K];
    for (i, out) in spheres.chunks_exact_mut(K + 2).enumerate() {
        let block = &affine[i * stride..(i + 1) * stride];
        let (origin, inv) = block.split_at(K);
        let v = tri.simplex(first + i);
        // 2 E^T x = r with r_j = |v_j - v_0|^2, so x = E^-T r / 2.
        let mut edge_max = 0.0f64;
        for j in 1..=K {
            let p = &points[v[j] as usize * K..(v[j] as usize + 1) * K];
            let mut norm2 = 0.0;
            for c in 0..K {
                let e = p[c] - origin[c];
                norm2 += e * e;
                edge_max = larger(edge_max, e.abs());
            }
            r[j - 1] = norm2;
        }
        let mut r2 = 0.0;
        for c in 0..K {
            let x: f64 = (0..K).map(|j| inv[j * K + c] * r[j]).sum::<f64>() * 0.5;
            out[c] = origin[c] + x;
            r2 += x * x;
        }
        out[K] = r2;
        // `larger`, not `f64::max`: the maps were checked finite, so no NaN needs handling.
        let inv_max = inv.iter().fold(0.0f64, |m, x| larger(m, x.abs()));
        let condition = edge_max * inv_max * K as f64;
        out[K + 1] = if condition.is_finite() && condition < 1e6 && r2 > 0.0 {
            1.0
        } else {
            0.0
        };
    }
}

/// The [`Screen`] bits of the simplices `first..` of `tri` (as many as `share` holds) from their
/// barycentric maps `affine` (those simplices' only). The test is independent per pair, so each core
/// screens its own share; a share computes the circumspheres of its own simplices, the only ones it
/// screens with.
fn screen_share(
    tri: &Triangulation,
    points: &[f64],
    first: usize,
    affine: &[f64],
    share: &mut [u16],
) {
    let k = tri.dim;
    let p = |v: u32| &points[v as usize * k..(v as usize + 1) * k];
    let mut spheres = vec![0.0; share.len() * (k + 2)];
    circumspheres(tri, points, affine, first, &mut spheres);
    let mut refs: [&[f64]; MAX_ORDER] = [&[]; MAX_ORDER];
    for (i, bits) in share.iter_mut().enumerate() {
        let s = first + i;
        if spheres[i * (k + 2) + k + 1] != 1.0 {
            *bits |= ILL_CONDITIONED;
        }
        for (slot, &t) in tri.neighbors_of(s).iter().enumerate() {
            if t == NONE || (t as usize) < s {
                continue;
            }
            let simplex = tri.simplex(s);
            let Some(back) = tri
                .neighbors_of(t as usize)
                .iter()
                .position(|&x| x == s as u32)
            else {
                continue;
            };
            let opposite = tri.simplex(t as usize)[back];
            // Cheap screen: clearly off the circumsphere of a well-shaped simplex.
            let sphere = &spheres[i * (k + 2)..(i + 1) * (k + 2)];
            if sphere[k + 1] == 1.0 {
                let q = p(opposite);
                let d2: f64 = (0..k).map(|c| (q[c] - sphere[c]).powi(2)).sum();
                let r2 = sphere[k];
                if (d2 - r2).abs() > 1e-6 * r2 {
                    continue;
                }
            }
            for (j, &v) in simplex.iter().enumerate() {
                refs[j] = p(v);
            }
            if relative_lifted_det(&refs[..=k], p(opposite)) <= COSPHERICAL_TOLERANCE {
                *bits |= 1 << slot;
            }
        }
    }
}

/// Groups the simplices of `tri` into Delaunay cells: neighbours whose vertices are co-spherical, as
/// `screen` marks them (merged in sequence).
fn cospherical_groups(tri: &Triangulation, screen: Screen) -> Groups {
    let cospherical = screen.0;
    let mut parent: Vec<u32> = (0..tri.len() as u32).collect();
    fn find(parent: &mut [u32], mut x: u32) -> u32 {
        while parent[x as usize] != x {
            parent[x as usize] = parent[parent[x as usize] as usize];
            x = parent[x as usize];
        }
        x
    }
    for (s, &bits) in cospherical.iter().enumerate() {
        if bits == 0 {
            continue;
        }
        for (slot, &t) in tri.neighbors_of(s).iter().enumerate() {
            if bits & (1 << slot) != 0 {
                let a = find(&mut parent, s as u32);
                let b = find(&mut parent, t);
                if a != b {
                    parent[a.max(b) as usize] = a.min(b);
                }
            }
        }
    }
    // Groups numbered in order of their first simplex, members in increasing order, all in one array
    // (a counting sort; a `Vec` per group cost an allocation per simplex).
    let mut slot = vec![NONE; tri.len()];
    let mut group_of = vec![0u32; tri.len()];
    let mut sizes: Vec<u32> = Vec::new();
    for s in 0..tri.len() as u32 {
        let r = find(&mut parent, s) as usize;
        if slot[r] == NONE {
            slot[r] = sizes.len() as u32;
            sizes.push(0);
        }
        group_of[s as usize] = slot[r];
        sizes[slot[r] as usize] += 1;
    }
    let mut offsets = Vec::with_capacity(sizes.len() + 1);
    offsets.push(0u32);
    for &size in &sizes {
        offsets.push(offsets[offsets.len() - 1] + size);
    }
    let mut fill: Vec<u32> = offsets[..sizes.len()].to_vec();
    let mut members = vec![0u32; tri.len()];
    for (s, &g) in group_of.iter().enumerate() {
        members[fill[g as usize] as usize] = s as u32;
        fill[g as usize] += 1;
    }
    Groups { members, offsets }
}

/// Simplex indices grouped by Delaunay cell: group `g` is `members[offsets[g]..offsets[g + 1]]`.
struct Groups {
    members: Vec<u32>,
    offsets: Vec<u32>,
}

impl Groups {
    fn iter(&self) -> impl Iterator<Item = &[u32]> {
        self.offsets
            .windows(2)
            .map(|w| &self.members[w[0] as usize..w[1] as usize])
    }
}

/// `|det [y_i - q, |y_i - q|^2]| / prod_i |row_i|`: zero exactly when `q` is on the circumsphere.
fn relative_lifted_det(simplex: &[&[f64]], q: &[f64]) -> f64 {
    let k = q.len();
    let n = k + 1;
    let mut m = [0.0f64; MAX_ORDER * MAX_ORDER];
    let mut scale = 1.0f64;
    for (i, y) in simplex.iter().enumerate() {
        let mut norm2 = 0.0;
        for c in 0..k {
            let v = y[c] - q[c];
            m[i * n + c] = v;
            norm2 += v * v;
        }
        m[i * n + k] = norm2;
        scale *= (norm2 + norm2 * norm2).sqrt();
    }
    if scale == 0.0 {
        return 0.0;
    }
    (determinant(&mut m[..n * n], n) / scale).abs()
}

/// Determinant by Gaussian elimination with partial pivoting (destroys `m`).
pub(crate) fn determinant(m: &mut [f64], n: usize) -> f64 {
    let mut det = 1.0;
    for c in 0..n {
        let mut pivot_row = c;
        for r in c + 1..n {
            if m[r * n + c].abs() > m[pivot_row * n + c].abs() {
                pivot_row = r;
            }
        }
        if m[pivot_row * n + c] == 0.0 {
            return 0.0;
        }
        if pivot_row != c {
            for j in 0..n {
                m.swap(c * n + j, pivot_row * n + j);
            }
            det = -det;
        }
        let pivot = m[c * n + c];
        det *= pivot;
        for r in c + 1..n {
            let f = m[r * n + c] / pivot;
            for j in c + 1..n {
                m[r * n + j] -= f * m[c * n + j];
            }
        }
    }
    det
}

/// Distance of `q` from the affine hull of `base`, relative to the spread of the points.
pub(crate) fn relative_distance_to_affine_hull(base: &[&[f64]], q: &[f64]) -> f64 {
    let k = q.len();
    let origin = base[0];
    let mut basis: Vec<Vec<f64>> = Vec::with_capacity(base.len());
    let mut scale = 0.0f64;
    for p in &base[1..] {
        let mut r: Vec<f64> = (0..k).map(|c| p[c] - origin[c]).collect();
        scale = scale.max(r.iter().map(|x| x * x).sum::<f64>().sqrt());
        for b in &basis {
            let dot: f64 = r.iter().zip(b).map(|(x, y)| x * y).sum();
            r.iter_mut().zip(b).for_each(|(x, y)| *x -= dot * y);
        }
        let norm = r.iter().map(|x| x * x).sum::<f64>().sqrt();
        if norm > 0.0 {
            basis.push(r.iter().map(|x| x / norm).collect());
        }
    }
    let mut r: Vec<f64> = (0..k).map(|c| q[c] - origin[c]).collect();
    scale = scale.max(r.iter().map(|x| x * x).sum::<f64>().sqrt());
    for b in &basis {
        let dot: f64 = r.iter().zip(b).map(|(x, y)| x * y).sum();
        r.iter_mut().zip(b).for_each(|(x, y)| *x -= dot * y);
    }
    if scale == 0.0 {
        return 0.0;
    }
    r.iter().map(|x| x * x).sum::<f64>().sqrt() / scale
}

struct Splitter<'a> {
    dim: usize,
    points: &'a [f64],
    n_samples: u32,
    /// Virtual vertex id of each non-simplicial face, keyed by its sorted sample ids.
    virtual_index: FxHashMap<Vec<u32>, u32>,
    virtual_members: Vec<Vec<u32>>,
    /// The split of each face already computed, keyed like `virtual_index`.
    memo: FxHashMap<Vec<u32>, Vec<Vec<u32>>>,
}

impl Splitter<'_> {
    fn point(&self, v: u32) -> &[f64] {
        &self.points[v as usize * self.dim..(v as usize + 1) * self.dim]
    }

    /// Splits the `m`-polytope tiled by `pieces` (each `m + 1` sorted sample ids) into simplices.
    fn split(&mut self, pieces: &[Vec<u32>], m: usize) -> Vec<Vec<u32>> {
        if pieces.len() == 1 {
            return pieces.to_vec();
        }
        let mut key: Vec<u32> = pieces.iter().flatten().copied().collect();
        key.sort_unstable();
        key.dedup();
        if let Some(done) = self.memo.get(&key) {
            return done.clone();
        }
        let center = match self.virtual_index.get(&key) {
            Some(&id) => id,
            None => {
                let id = self.n_samples + self.virtual_members.len() as u32;
                self.virtual_members.push(key.clone());
                self.virtual_index.insert(key.clone(), id);
                id
            }
        };
        let mut result = Vec::new();
        for facet in self.facets(pieces, m) {
            for simplex in self.split(&facet, m - 1) {
                let mut s = Vec::with_capacity(m + 1);
                s.push(center);
                s.extend_from_slice(&simplex);
                result.push(s);
            }
        }
        self.memo.insert(key, result.clone());
        result
    }

    /// The facets of the polytope tiled by `pieces`, each as the list of boundary pieces lying in it.
    fn facets(&self, pieces: &[Vec<u32>], m: usize) -> Vec<Vec<Vec<u32>>> {
        // Boundary (m-1)-faces: faces of exactly one piece.
        let mut count: FxHashMap<Vec<u32>, u32> = FxHashMap::default();
        for piece in pieces {
            for drop in 0..=m {
                let face: Vec<u32> = piece
                    .iter()
                    .enumerate()
                    .filter(|&(i, _)| i != drop)
                    .map(|(_, &v)| v)
                    .collect();
                *count.entry(face).or_default() += 1;
            }
        }
        let mut boundary: Vec<Vec<u32>> = count
            .into_iter()
            .filter(|&(_, c)| c == 1)
            .map(|(f, _)| f)
            .collect();
        boundary.sort_unstable();
        // Join boundary faces that share an (m-2)-face and lie in one hyperplane of the polytope.
        let mut parent: Vec<usize> = (0..boundary.len()).collect();
        fn find(parent: &mut [usize], mut x: usize) -> usize {
            while parent[x] != x {
                parent[x] = parent[parent[x]];
                x = parent[x];
            }
            x
        }
        if m >= 2 {
            let mut by_ridge: FxHashMap<Vec<u32>, Vec<usize>> = FxHashMap::default();
            for (f, face) in boundary.iter().enumerate() {
                for drop in 0..face.len() {
                    let ridge: Vec<u32> = face
                        .iter()
                        .enumerate()
                        .filter(|&(i, _)| i != drop)
                        .map(|(_, &v)| v)
                        .collect();
                    by_ridge.entry(ridge).or_default().push(f);
                }
            }
            let mut ridges: Vec<(Vec<u32>, Vec<usize>)> = by_ridge.into_iter().collect();
            ridges.sort_unstable();
            for (_, faces) in ridges {
                for a in 0..faces.len() {
                    for b in a + 1..faces.len() {
                        let (fa, fb) = (faces[a].min(faces[b]), faces[a].max(faces[b]));
                        let base: Vec<&[f64]> =
                            boundary[fa].iter().map(|&v| self.point(v)).collect();
                        let Some(&extra) = boundary[fb].iter().find(|v| !boundary[fa].contains(v))
                        else {
                            continue;
                        };
                        if relative_distance_to_affine_hull(&base, self.point(extra))
                            <= FLAT_TOLERANCE
                        {
                            let ra = find(&mut parent, fa);
                            let rb = find(&mut parent, fb);
                            if ra != rb {
                                parent[ra.max(rb)] = ra.min(rb);
                            }
                        }
                    }
                }
            }
        }
        let mut groups: Vec<Vec<Vec<u32>>> = Vec::new();
        let mut slot: FxHashMap<usize, usize> = FxHashMap::default();
        for f in 0..boundary.len() {
            let r = find(&mut parent, f);
            let g = *slot.entry(r).or_insert_with(|| {
                groups.push(Vec::new());
                groups.len() - 1
            });
            groups[g].push(boundary[f].clone());
        }
        groups
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn a_cell_list_keeps_each_cell_sorted_without_repeats_in_order() {
        let mut cells = CellList::with_capacity(3, 8);
        assert_eq!(cells.len(), 0);
        assert_eq!(cells.iter().count(), 0);
        cells.push_sorted([5, 1, 3]);
        cells.push_sorted([2, 9, 2, 7, 9, 2]);
        cells.push_sorted([]);
        cells.push_sorted([4]);
        assert_eq!(cells.len(), 4);
        let listed: Vec<&[u32]> = cells.iter().collect();
        assert_eq!(listed, vec![&[1, 3, 5][..], &[2, 7, 9], &[], &[4]]);
        assert_eq!(CellList::default().len(), 0);
    }
    use crate::interp::delaunay::{lexicographic_priority, triangulate};

    fn subdivide(points: &[f64], dim: usize) -> Subdivision {
        let pr = lexicographic_priority(points, dim);
        let tri = triangulate(points, dim, &pr).unwrap_or_else(|e| panic!("{e:?}"));
        let (_, screen) = maps_and_screen(&tri, points);
        symmetric_subdivision(&tri, points, screen)
    }

    #[test]
    fn a_square_is_one_cell_coned_from_its_center() {
        let pts = [0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 1.0];
        let sub = subdivide(&pts, 2);
        assert_eq!(
            sub.cells.iter().collect::<Vec<_>>(),
            vec![&[0, 1, 2, 3][..]]
        );
        assert_eq!(sub.virtual_members, vec![vec![0, 1, 2, 3]]);
        assert_eq!(
            sub.simplices.len() / 3,
            4,
            "four triangles around the center"
        );
        assert!(sub.simplices.chunks(3).all(|s| s.contains(&4)));
    }

    #[test]
    fn a_cube_splits_its_square_faces_then_itself() {
        let mut pts = Vec::new();
        for i in 0..8 {
            pts.extend([(i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64]);
        }
        let sub = subdivide(&pts, 3);
        assert_eq!(sub.cells.len(), 1);
        // Six square faces and the cube: seven centroids; 6 faces x 4 edges = 24 tetrahedra.
        assert_eq!(sub.virtual_members.len(), 7);
        assert_eq!(sub.simplices.len() / 4, 24);
    }

    #[test]
    fn a_lattice_large_enough_for_two_threads_merges_every_cube() {
        // 12^3 lattice points, about 8,000 Delaunay tetrahedra: the co-spherical screen runs in two
        // shares, each with its own circumspheres, and every unit cube must still come out as one
        // cell of its 8 corners.
        let side = 12;
        let mut pts = Vec::new();
        for z in 0..side {
            for y in 0..side {
                for x in 0..side {
                    pts.extend([x as f64, y as f64, z as f64]);
                }
            }
        }
        let pr = lexicographic_priority(&pts, 3);
        let tri = triangulate(&pts, 3, &pr).unwrap_or_else(|e| panic!("{e:?}"));
        assert!(
            tri.len() >= parallel::MIN_PARALLEL_ITEMS,
            "{} simplices",
            tri.len()
        );
        let (_, screen) = maps_and_screen(&tri, &pts);
        let sub = symmetric_subdivision(&tri, &pts, screen);
        assert_eq!(sub.cells.len(), (side - 1) * (side - 1) * (side - 1));
        assert!(sub.cells.iter().all(|cell| cell.len() == 8));
    }

    #[test]
    fn a_grid_shares_its_split_faces_between_cells() {
        // 3 x 3 x 2 grid: 4 cubes; every shared square face gets one centroid.
        let mut pts = Vec::new();
        for z in 0..2 {
            for y in 0..3 {
                for x in 0..3 {
                    pts.extend([x as f64, y as f64, z as f64]);
                }
            }
        }
        let sub = subdivide(&pts, 3);
        assert_eq!(sub.cells.len(), 4);
        // Faces: 4 cubes x 6 = 24, minus 4 shared = 20 distinct squares; plus 4 cube centers.
        assert_eq!(sub.virtual_members.len(), 24);
        assert_eq!(sub.simplices.len() / 4, 4 * 24);
    }

    #[test]
    fn general_position_needs_no_virtual_vertices() {
        let pts = [0.0, 0.0, 1.0, 0.1, 0.2, 1.0, 0.9, 0.8, 0.45, 0.35];
        let sub = subdivide(&pts, 2);
        assert!(sub.virtual_members.is_empty());
        assert_eq!(sub.cells.len(), sub.simplices.len() / 3);
    }
}
