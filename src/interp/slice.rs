//! A 2-D slice of a pose space: the plane through a pose spanned by two DOF axes, the other DOFs held.
//!
//! When a region has more than two DOFs, projecting its simplices onto two axes overlaps them into a
//! tangle; the slice is the honest picture. Each cell of an `N × M` grid on the plane is classified
//! ([`Location`]: the simplex holding it, or outside at some distance from the hull), walking the grid
//! row by row in a serpentine with one [`Locator`] so each cell costs a step or two from its neighbour.
//! [`hull_section`] gives the exact intersection of the hull boundary with the plane as segments.

use super::locate::Locator;
use super::pose_space::{Location, POSE_TOLERANCE, PoseSpace};
use thiserror::Error;

/// Which plane to slice and how finely.
#[derive(Clone, Debug, PartialEq)]
pub struct SliceSpec {
    /// The pose the plane passes through, in normalised coordinates (`dim` values): the DOFs other than
    /// the two axes are held at its values.
    pub origin: Vec<f64>,
    /// The DOFs along the grid's columns (`axes[0]`, x) and rows (`axes[1]`, y).
    pub axes: [usize; 2],
    /// The window along each axis, normalised: `(low, high)`. `(0, 1)` is the normalisation box.
    pub window: [(f64, f64); 2],
    /// Number of columns and rows.
    pub size: [usize; 2],
}

/// Why a [`SliceSpec`] does not fit a pose space.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum SliceError {
    /// The origin has the wrong number of values or a non-finite one.
    #[error("the slice origin must have {expected} finite values")]
    BadOrigin {
        /// The pose space's dimension.
        expected: usize,
    },
    /// The axes are equal or not DOFs of the space.
    #[error("slice axes {0:?} must be two different DOFs below {1}")]
    BadAxes([usize; 2], usize),
    /// A window is empty, reversed or not finite, or the grid has no cells.
    #[error("the slice window and grid must be non-empty and finite")]
    BadWindow,
}

impl SliceSpec {
    /// Normalised coordinates, along the two axes, of the centre of cell `(col, row)`. Row 0 is at the
    /// low end of `axes[1]` (an image shows it at the bottom).
    pub fn cell_center(&self, col: usize, row: usize) -> [f64; 2] {
        let at =
            |i: usize, n: usize, (lo, hi): (f64, f64)| lo + (i as f64 + 0.5) / n as f64 * (hi - lo);
        [
            at(col, self.size[0], self.window[0]),
            at(row, self.size[1], self.window[1]),
        ]
    }

    /// The full normalised pose at the centre of cell `(col, row)`.
    pub fn cell_pose(&self, col: usize, row: usize) -> Vec<f64> {
        let mut u = self.origin.clone();
        let [x, y] = self.cell_center(col, row);
        u[self.axes[0]] = x;
        u[self.axes[1]] = y;
        u
    }

    /// Checks the spec against a pose space of dimension `dim`.
    pub fn check(&self, dim: usize) -> Result<(), SliceError> {
        if self.origin.len() != dim || !self.origin.iter().all(|v| v.is_finite()) {
            return Err(SliceError::BadOrigin { expected: dim });
        }
        let [a, b] = self.axes;
        if a == b || a >= dim || b >= dim {
            return Err(SliceError::BadAxes(self.axes, dim));
        }
        let good = |(lo, hi): (f64, f64)| lo.is_finite() && hi.is_finite() && hi > lo;
        if !(good(self.window[0]) && good(self.window[1]) && self.size[0] > 0 && self.size[1] > 0) {
            return Err(SliceError::BadWindow);
        }
        Ok(())
    }
}

/// A classified (or partly classified) slice grid.
///
/// Build it with [`Slice::new`] and fill it row by row with [`Slice::advance`] (to spread the work over
/// frames, or stop early when the pose moved on), or all at once with [`Slice::classify`]. Use it with
/// the pose space it was made for.
#[derive(Clone, Debug)]
pub struct Slice {
    spec: SliceSpec,
    cells: Vec<Location>,
    rows_done: usize,
    locator: Locator,
    pose: Vec<f64>,
}

impl Slice {
    /// An empty slice of `space` (no rows classified yet).
    pub fn new(space: &PoseSpace, spec: SliceSpec) -> Result<Self, SliceError> {
        spec.check(space.dim())?;
        let pose = spec.origin.clone();
        Ok(Self {
            cells: vec![Location::Single; spec.size[0] * spec.size[1]],
            spec,
            rows_done: 0,
            locator: Locator::default(),
            pose,
        })
    }

    /// Classifies every cell of `spec` in `space`.
    pub fn classify(space: &PoseSpace, spec: SliceSpec) -> Result<Self, SliceError> {
        let mut slice = Self::new(space, spec)?;
        while slice.advance(space, usize::MAX) {}
        Ok(slice)
    }

    /// Classifies up to `rows` more rows; returns whether rows remain. Even rows run left to right, odd
    /// rows right to left, so consecutive cells are always neighbours and the walk stays short.
    pub fn advance(&mut self, space: &PoseSpace, rows: usize) -> bool {
        let [cols, total] = self.spec.size;
        let [a, b] = self.spec.axes;
        let end = self.rows_done.saturating_add(rows).min(total);
        for row in self.rows_done..end {
            let [_, y] = self.spec.cell_center(0, row);
            self.pose[b] = y;
            for i in 0..cols {
                let col = if row % 2 == 0 { i } else { cols - 1 - i };
                self.pose[a] = self.spec.cell_center(col, row)[0];
                self.cells[row * cols + col] =
                    space.locate_normalized(&self.pose, &mut self.locator);
            }
        }
        self.rows_done = end;
        self.rows_done < total
    }

    /// What the slice shows.
    pub fn spec(&self) -> &SliceSpec {
        &self.spec
    }

    /// How many rows (from row 0) are classified.
    pub fn rows_done(&self) -> usize {
        self.rows_done
    }

    /// Whether every row is classified.
    pub fn is_complete(&self) -> bool {
        self.rows_done == self.spec.size[1]
    }

    /// The location of cell `(col, row)`, or `None` outside the grid or before its row is classified.
    pub fn cell(&self, col: usize, row: usize) -> Option<Location> {
        let [cols, _] = self.spec.size;
        (col < cols && row < self.rows_done).then(|| self.cells[row * cols + col])
    }

    /// Every cell, row-major from row 0 (rows not yet classified hold [`Location::Single`]).
    pub fn cells(&self) -> &[Location] {
        &self.cells
    }
}

/// A segment in the slice plane: two points, each in normalised coordinates along the two axes.
pub type Segment = [[f64; 2]; 2];

/// The intersection of the boundary of the samples' hull with the plane through `origin` (normalised)
/// spanned by DOFs `axes`: segments in the plane's normalised coordinates (`[x along axes[0], y along
/// axes[1]]`). Where hull facets lie in the plane (a slice through the face of a box of samples) it
/// gives the outline of that face, not its triangulation. Empty if the plane misses the hull or the
/// arguments do not fit `space`.
pub fn hull_section(space: &PoseSpace, origin: &[f64], axes: [usize; 2]) -> Vec<Segment> {
    face_section(space, &space.hull_facets(), origin, axes)
}

/// The outline, in the plane through `origin` spanned by `axes`, of simplex `s`'s section: where the
/// slice crosses the simplex (the cells it colours), for highlighting the active one.
pub fn simplex_section(
    space: &PoseSpace,
    s: usize,
    origin: &[f64],
    axes: [usize; 2],
) -> Vec<Segment> {
    if s >= space.num_simplices() {
        return Vec::new();
    }
    let vertices = space.simplex(s).vertices;
    let faces: Vec<Vec<usize>> = (0..vertices.len())
        .map(|skip| {
            let mut f = vertices.clone();
            f.remove(skip);
            f
        })
        .collect();
    face_section(space, &faces, origin, axes)
}

/// The section of a closed set of faces (vertex ids of the triangulation, `rank()` each) with the
/// plane, as [`hull_section`] computes it for the hull facets.
fn face_section(
    space: &PoseSpace,
    faces: &[Vec<usize>],
    origin: &[f64],
    axes: [usize; 2],
) -> Vec<Segment> {
    let dim = space.dim();
    let [a, b] = axes;
    if origin.len() != dim || a == b || a >= dim || b >= dim {
        return Vec::new();
    }
    let total = space.num_samples() + space.num_virtual_vertices();
    let mut vertices: Vec<Vec<f64>> = vec![Vec::new(); total];
    for &v in faces.iter().flatten() {
        if v < total && vertices[v].is_empty() {
            vertices[v] = space.vertex_normalized(v);
        }
    }
    let plane = Plane { origin, axes };
    // Segments keyed by the face they come from; faces met from two in-plane facets are interior.
    let mut found: Vec<(Vec<usize>, Segment, usize)> = Vec::new();
    for (facet, ids) in faces.iter().enumerate() {
        if ids.iter().any(|&v| v >= total) {
            continue;
        }
        let mut local = Vec::new();
        plane.section(ids, &vertices, &mut local);
        local.sort_by(|x, y| x.0.cmp(&y.0));
        local.dedup_by(|x, y| x.0 == y.0);
        for (key, segment) in local {
            match found.iter_mut().find(|f| f.0 == key) {
                Some(f) if f.2 != facet => f.2 = usize::MAX,
                Some(_) => {}
                None => found.push((key, segment, facet)),
            }
        }
    }
    // A facet touching the plane along an edge of an in-plane face repeats that edge: drop repeats.
    let quantise = |p: [f64; 2]| p.map(|v| (v / POSE_TOLERANCE).round() as i64);
    let mut segments: Vec<([[i64; 2]; 2], Segment)> = found
        .into_iter()
        .filter(|f| f.2 != usize::MAX)
        .map(|f| {
            let (p, q) = (quantise(f.1[0]), quantise(f.1[1]));
            (if p <= q { [p, q] } else { [q, p] }, f.1)
        })
        .collect();
    segments.sort_unstable_by_key(|s| s.0);
    segments.dedup_by_key(|s| s.0);
    segments.into_iter().map(|s| s.1).collect()
}

struct Plane<'a> {
    origin: &'a [f64],
    axes: [usize; 2],
}

impl Plane<'_> {
    /// The section of the simplex with vertex ids `ids` with the plane, as keyed segments: a segment
    /// where the simplex's affine hull crosses the plane in a line, its faces' sections where it meets
    /// the plane in an area.
    fn section(&self, ids: &[usize], vertices: &[Vec<f64>], out: &mut Vec<(Vec<usize>, Segment)>) {
        let nv = ids.len();
        if nv < 2 {
            return;
        }
        let dim = self.origin.len();
        // Most facets lie wholly on one side of a held coordinate: a cheap reject.
        for c in (0..dim).filter(|c| !self.axes.contains(c)) {
            let (lo, hi) = ids
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                    (lo.min(vertices[v][c]), hi.max(vertices[v][c]))
                });
            if self.origin[c] < lo - POSE_TOLERANCE || self.origin[c] > hi + POSE_TOLERANCE {
                return;
            }
        }
        // λ (one per vertex) with Σ λ_j v_j = origin off the two axes, and Σ λ_j = 1.
        let mut rows: Vec<Vec<f64>> = Vec::with_capacity(dim - 1);
        for c in (0..dim).filter(|c| !self.axes.contains(c)) {
            let mut row: Vec<f64> = ids.iter().map(|&v| vertices[v][c]).collect();
            row.push(self.origin[c]);
            rows.push(row);
        }
        rows.push(vec![1.0; nv + 1]);
        let Some((particular, null)) = affine_solutions(rows, nv) else {
            return;
        };
        match null.len() {
            1 => {
                if let Some(segment) = self.clip(ids, vertices, &particular, &null[0]) {
                    let mut key = ids.to_vec();
                    key.sort_unstable();
                    out.push((key, segment));
                }
            }
            2 if nv >= 3 => {
                for skip in 0..nv {
                    let face: Vec<usize> = (0..nv).filter(|&j| j != skip).map(|j| ids[j]).collect();
                    self.section(&face, vertices, out);
                }
            }
            _ => {}
        }
    }

    /// The part of the line `λ = p + τ n` with every `λ_j ≥ 0`, mapped to the plane.
    fn clip(&self, ids: &[usize], vertices: &[Vec<f64>], p: &[f64], n: &[f64]) -> Option<Segment> {
        let eps = POSE_TOLERANCE;
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        for (&pj, &nj) in p.iter().zip(n) {
            if nj.abs() <= 1e-14 {
                if pj < -eps {
                    return None;
                }
            } else {
                let t = -pj / nj;
                if nj > 0.0 {
                    lo = lo.max(t);
                } else {
                    hi = hi.min(t);
                }
            }
        }
        if !(lo.is_finite() && hi.is_finite()) || hi < lo {
            return None;
        }
        let point = |t: f64| {
            let mut xy = [0.0; 2];
            for (j, &v) in ids.iter().enumerate() {
                let l = p[j] + t * n[j];
                xy[0] += l * vertices[v][self.axes[0]];
                xy[1] += l * vertices[v][self.axes[1]];
            }
            xy
        };
        let (s, e) = (point(lo), point(hi));
        let length = (s[0] - e[0]).hypot(s[1] - e[1]);
        (length > eps).then_some([s, e])
    }
}

/// The solutions of the augmented system `rows` (each `unknowns` coefficients then the right-hand
/// side): a particular solution and a basis of the null space, or `None` if inconsistent.
fn affine_solutions(mut rows: Vec<Vec<f64>>, unknowns: usize) -> Option<(Vec<f64>, Vec<Vec<f64>>)> {
    let scale = rows
        .iter()
        .flat_map(|r| r[..unknowns].iter())
        .fold(0.0f64, |s, v| s.max(v.abs()))
        .max(1.0);
    let tolerance = 1e-10 * scale;
    let mut pivots: Vec<usize> = Vec::new();
    let mut r = 0;
    for c in 0..unknowns {
        if r == rows.len() {
            break;
        }
        let best =
            (r..rows.len()).max_by(|&i, &j| rows[i][c].abs().total_cmp(&rows[j][c].abs()))?;
        if rows[best][c].abs() <= tolerance {
            continue;
        }
        rows.swap(r, best);
        let d = rows[r][c];
        rows[r].iter_mut().for_each(|v| *v /= d);
        let pivot_row = rows[r].clone();
        for (i, row) in rows.iter_mut().enumerate() {
            if i != r && row[c] != 0.0 {
                let f = row[c];
                row.iter_mut()
                    .zip(&pivot_row)
                    .for_each(|(v, p)| *v -= f * p);
            }
        }
        pivots.push(c);
        r += 1;
    }
    if rows[r..].iter().any(|row| row[unknowns].abs() > tolerance) {
        return None;
    }
    let mut particular = vec![0.0; unknowns];
    for (i, &c) in pivots.iter().enumerate() {
        particular[c] = rows[i][unknowns];
    }
    let null = (0..unknowns)
        .filter(|c| !pivots.contains(c))
        .map(|free| {
            let mut n = vec![0.0; unknowns];
            n[free] = 1.0;
            for (i, &c) in pivots.iter().enumerate() {
                n[c] = -rows[i][free];
            }
            n
        })
        .collect();
    Some((particular, null))
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;
    use crate::interp::BuildOptions;

    fn unit(d: usize) -> BuildOptions {
        BuildOptions {
            ranges: Some(vec![(0.0, 1.0); d]),
            ..BuildOptions::default()
        }
    }

    fn has(segments: &[Segment], a: [f64; 2], b: [f64; 2]) -> bool {
        let near = |p: [f64; 2], q: [f64; 2]| (p[0] - q[0]).hypot(p[1] - q[1]) < 1e-9;
        segments
            .iter()
            .any(|s| (near(s[0], a) && near(s[1], b)) || (near(s[0], b) && near(s[1], a)))
    }

    #[test]
    fn a_2d_section_is_the_hull_outline() {
        let space = PoseSpace::build(
            &[[0.1, 0.1], [0.9, 0.1], [0.9, 0.9], [0.1, 0.9], [0.5, 0.5]],
            &unit(2),
        )
        .unwrap();
        let s = hull_section(&space, &[0.3, 0.3], [0, 1]);
        assert_eq!(s.len(), 4, "{s:?}");
        assert!(has(&s, [0.1, 0.1], [0.9, 0.1]));
        // Swapped axes swap the coordinates.
        let t = hull_section(&space, &[0.3, 0.3], [1, 0]);
        assert!(has(&t, [0.1, 0.9], [0.1, 0.1]));
    }

    #[test]
    fn a_plane_through_a_tetrahedron_cuts_a_triangle() {
        let space = PoseSpace::build(
            &[
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [0.0, 0.0, 1.0],
            ],
            &unit(3),
        )
        .unwrap();
        let s = hull_section(&space, &[0.0, 0.0, 0.5], [0, 1]);
        assert_eq!(s.len(), 3, "{s:?}");
        assert!(has(&s, [0.5, 0.0], [0.0, 0.5]));
        assert!(has(&s, [0.0, 0.0], [0.5, 0.0]));
        // Through the bottom face: its outline (the face lies in the plane).
        let bottom = hull_section(&space, &[0.2, 0.2, 0.0], [0, 1]);
        assert_eq!(bottom.len(), 3, "{bottom:?}");
        assert!(has(&bottom, [1.0, 0.0], [0.0, 1.0]));
        // Above the apex: nothing.
        assert!(hull_section(&space, &[0.0, 0.0, 1.5], [0, 1]).is_empty());
    }

    #[test]
    fn a_simplex_section_outlines_the_simplex() {
        let space =
            PoseSpace::build(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]], &unit(2)).unwrap();
        for s in 0..space.num_simplices() {
            let outline = simplex_section(&space, s, &[0.5, 0.5], [0, 1]);
            assert_eq!(outline.len(), 3, "{outline:?}");
        }
        assert!(simplex_section(&space, 99, &[0.5, 0.5], [0, 1]).is_empty());
        // A tetrahedron cut through its middle: a triangle.
        let tet = PoseSpace::build(
            &[
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [0.0, 0.0, 1.0],
            ],
            &unit(3),
        )
        .unwrap();
        assert_eq!(simplex_section(&tet, 0, &[0.0, 0.0, 0.25], [0, 1]).len(), 3);
    }

    #[test]
    fn a_bad_spec_is_rejected() {
        let space = PoseSpace::build(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], &unit(2)).unwrap();
        let spec = SliceSpec {
            origin: vec![0.0, 0.0],
            axes: [0, 1],
            window: [(0.0, 1.0), (0.0, 1.0)],
            size: [4, 4],
        };
        assert!(Slice::new(&space, spec.clone()).is_ok());
        let bad_axes = SliceSpec {
            axes: [1, 1],
            ..spec.clone()
        };
        assert!(matches!(
            Slice::new(&space, bad_axes),
            Err(SliceError::BadAxes(..))
        ));
        let bad_window = SliceSpec {
            window: [(0.0, 0.0), (0.0, 1.0)],
            ..spec.clone()
        };
        assert_eq!(
            Slice::new(&space, bad_window).err(),
            Some(SliceError::BadWindow)
        );
        let bad_origin = SliceSpec {
            origin: vec![f64::NAN, 0.0],
            ..spec
        };
        assert!(matches!(
            Slice::new(&space, bad_origin),
            Err(SliceError::BadOrigin { .. })
        ));
    }

    #[test]
    fn advance_fills_rows_in_order() {
        let space = PoseSpace::build(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], &unit(2)).unwrap();
        let spec = SliceSpec {
            origin: vec![0.0, 0.0],
            axes: [0, 1],
            window: [(0.0, 1.0), (0.0, 1.0)],
            size: [8, 5],
        };
        let mut slice = Slice::new(&space, spec).unwrap();
        assert!(slice.advance(&space, 2));
        assert_eq!(slice.rows_done(), 2);
        assert!(slice.cell(0, 1).is_some() && slice.cell(0, 2).is_none());
        assert!(!slice.advance(&space, 10));
        assert!(slice.is_complete());
        // Cell (0, 0) is near the origin corner: inside; (7, 4) is beyond the hypotenuse: outside.
        assert!(matches!(slice.cell(0, 0), Some(Location::Inside { .. })));
        assert!(matches!(slice.cell(7, 4), Some(Location::Outside { .. })));
    }
}
