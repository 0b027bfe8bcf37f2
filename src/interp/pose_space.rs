//! [`PoseSpace`]: sample poses in, blendshape weights out.

use super::affine::AffineFrame;
use super::blend::Blend;
use super::cells::{maps_and_screen, symmetric_subdivision};
use super::complex::Complex;
use super::delaunay::{
    NONE, TriangulationError, lexicographic_priority, order_by_first_coordinate, triangulate,
};
use super::error::{BuildError, QueryError};
use super::flat_hull::fold_hull_slivers;
use super::locate::{Landing, Locator, MAX_DIM};
use super::options::{BuildOptions, Extrapolation};
use super::weights::{Row, Weights};

/// Most DOFs a pose space may have.
pub const MAX_DOFS: usize = MAX_DIM;

/// Normalised distance below which two poses are the same, and a direction counts as flat.
pub const POSE_TOLERANCE: f64 = 1e-9;

/// Largest magnitude of a sample's normalised coordinate (its distance from the normalisation range's
/// low end, in range widths). Past it the triangulation's arithmetic would overflow (a pose value of
/// 1e308 over a range of 145); [`PoseSpace::build`] refuses such samples with
/// [`BuildError::OutOfRange`].
pub const MAX_NORMALISED: f64 = 1e6;

/// How far (as a multiple of the samples' own extent, at least 1) a query's coordinate may lie from
/// the samples' centre before it is clamped there. Every ordinary query is nearer and is evaluated
/// exactly as given; a query of 1e300 would otherwise lose all precision in the nearest-hull-point
/// arithmetic (weights of 0 or NaN).
const FAR_QUERY: f64 = 1e6;

/// The box far queries are clamped to: the centre of the samples' bounding box and the half-width,
/// in every coordinate, beyond which a coordinate counts as far.
#[derive(Clone, Debug)]
struct FarQueries {
    /// The centre, `dim` values (a fixed array, so the near test needs no bounds check).
    centre: [f64; MAX_DIM],
    limit: f64,
}

impl FarQueries {
    fn new(normalized: &[f64], dim: usize) -> Self {
        let mut lo = vec![f64::INFINITY; dim];
        let mut hi = vec![f64::NEG_INFINITY; dim];
        for p in normalized.chunks_exact(dim) {
            for c in 0..dim {
                lo[c] = lo[c].min(p[c]);
                hi[c] = hi[c].max(p[c]);
            }
        }
        let mut centre = [0.0; MAX_DIM];
        for (c, (l, h)) in centre.iter_mut().zip(lo.iter().zip(&hi)) {
            *c = 0.5 * (l + h);
        }
        let extent = lo.iter().zip(&hi).map(|(l, h)| h - l).fold(0.0, f64::max);
        Self {
            centre,
            limit: FAR_QUERY * extent.max(1.0),
        }
    }

    /// `u` itself when it is near; otherwise `u` with each far coordinate clamped to the box (written
    /// to `pulled`), and how far it moved (0 when near). Near coordinates are kept as they are, so the
    /// nearest hull point of the clamped query is that of `u` to within `extent / limit`; the distance
    /// to the hull is about the clamped one plus the move.
    #[inline]
    fn pull<'a>(&self, u: &'a [f64], pulled: &'a mut [f64; MAX_DIM]) -> (&'a [f64], f64) {
        // Every coordinate is tested (no early exit): a branch per coordinate costs more than the
        // test, and nearly every query is near.
        let mut far = false;
        for (a, c) in u.iter().zip(&self.centre) {
            far |= (a - c).abs() > self.limit;
        }
        if !far {
            return (u, 0.0);
        }
        let dim = u.len().min(MAX_DIM);
        let mut moved = 0.0f64;
        for c in 0..dim {
            let (lo, hi) = (self.centre[c] - self.limit, self.centre[c] + self.limit);
            pulled[c] = u[c].clamp(lo, hi);
            moved = moved.hypot(u[c] - pulled[c]);
        }
        (&pulled[..dim], moved)
    }
}

/// The triangulated pose space of one body region: its samples, their Delaunay triangulation (split
/// symmetrically where co-spherical) and everything a query needs.
///
/// Built once per region; each query finds the simplex holding the normalised pose and returns its
/// barycentric coordinates as blendshape weights (simplicial interpolation).
#[derive(Clone, Debug)]
pub struct PoseSpace {
    dim: usize,
    n_samples: usize,
    lower: Vec<f64>,
    width: Vec<f64>,
    normalized: Vec<f64>,
    far: FarQueries,
    frame: AffineFrame,
    complex: Option<Complex>,
    extrapolation: Extrapolation,
    rest: Option<usize>,
}

/// Where a pose landed, the way `spade`'s `locate` answers.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Location {
    /// There is a single sample pose; it carries all the weight.
    #[default]
    Single,
    /// Inside (or on the boundary of) a simplex of the triangulation.
    Inside {
        /// Index of the simplex (see [`PoseSpace::simplex`]).
        simplex: usize,
    },
    /// Outside the hull of the samples.
    Outside {
        /// Index of the simplex holding the nearest hull point.
        simplex: usize,
        /// Distance from the pose to the hull, in normalised units.
        distance: f64,
    },
}

/// Weights of a pose and where they came from. The default is no weights at the single sample, what
/// [`PoseSpace::evaluate_into`] overwrites.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Evaluation {
    /// The blendshape weights.
    pub weights: Weights,
    /// Where the pose landed.
    pub location: Location,
}

/// A simplex of the triangulation, for drawing and export.
#[derive(Clone, Debug, PartialEq)]
pub struct SimplexInfo {
    /// Its vertices: samples (`< num_samples()`) or virtual centroids (see [`PoseSpace::virtual_vertex`]).
    pub vertices: Vec<usize>,
    /// Index of the Delaunay cell it belongs to (see [`PoseSpace::cells`]).
    pub cell: usize,
}

impl PoseSpace {
    /// Builds the pose space of `samples` (one slice of DOF values per sample pose).
    pub fn build<S: AsRef<[f64]>>(
        samples: &[S],
        options: &BuildOptions,
    ) -> Result<Self, BuildError> {
        let n = samples.len();
        if n == 0 {
            return Err(BuildError::NoSamples);
        }
        let dim = samples[0].as_ref().len();
        if dim == 0 {
            return Err(BuildError::NoDimensions);
        }
        if dim > MAX_DOFS {
            return Err(BuildError::TooManyDimensions { dim, max: MAX_DOFS });
        }
        for (i, s) in samples.iter().enumerate() {
            let s = s.as_ref();
            if s.len() != dim {
                return Err(BuildError::RaggedSample {
                    sample: i,
                    expected: dim,
                    found: s.len(),
                });
            }
            if let Some((dof, &value)) = s.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                return Err(BuildError::NonFinite {
                    sample: i,
                    dof,
                    value,
                });
            }
        }
        let (lower, width) = normalisation(samples, dim, options.ranges.as_deref())?;
        let mut normalized = Vec::with_capacity(n * dim);
        for s in samples {
            for (c, v) in s.as_ref().iter().enumerate() {
                normalized.push((v - lower[c]) / width[c]);
            }
        }
        if let Some(at) = normalized
            .iter()
            .position(|u| !(u.is_finite() && u.abs() <= MAX_NORMALISED))
        {
            return Err(BuildError::OutOfRange {
                sample: at / dim,
                dof: at % dim,
                value: samples[at / dim].as_ref()[at % dim],
                limit: MAX_NORMALISED,
            });
        }
        find_duplicate(&normalized, dim)?;
        let far = FarQueries::new(&normalized, dim);
        let frame = AffineFrame::fit(&normalized, dim, POSE_TOLERANCE);
        let k = frame.rank();
        let complex = if k == 0 {
            None
        } else {
            let mut working = vec![0.0; n * k];
            for i in 0..n {
                frame.project(
                    &normalized[i * dim..(i + 1) * dim],
                    &mut working[i * k..(i + 1) * k],
                );
            }
            let priority = lexicographic_priority(&working, k);
            let tri = triangulate(&working, k, &priority).map_err(|e| match e {
                TriangulationError::Flat => {
                    BuildError::Internal("samples unexpectedly flat".into())
                }
                TriangulationError::Internal(what) => BuildError::Internal(what.into()),
            })?;
            let (affine, screen) = maps_and_screen(&tri, &working);
            // Hull slivers left by rounding (poses on a line of the boundary) are folded away; a set
            // in general position has none and keeps its triangulation.
            let (tri, affine, screen) =
                match fold_hull_slivers(&tri, &working, &priority, &screen.ill_conditioned()) {
                    Some(folded) => {
                        let (affine, screen) = maps_and_screen(&folded, &working);
                        (folded, affine, screen)
                    }
                    None => (tri, affine, screen),
                };
            let map = k + k * k;
            if let Some(bad) = affine
                .chunks_exact(map)
                .position(|m| !m.iter().all(|v| v.is_finite()))
            {
                let mut samples: Vec<usize> = tri.simplices[bad * (k + 1)..(bad + 1) * (k + 1)]
                    .iter()
                    .map(|&v| v as usize)
                    .collect();
                samples.sort_unstable();
                return Err(BuildError::Degenerate { samples });
            }
            let sub = symmetric_subdivision(&tri, &working, screen);
            Some(Complex::new(&working, k, &tri, affine, sub))
        };
        let space = Self {
            dim,
            n_samples: n,
            lower,
            width,
            normalized,
            far,
            frame,
            complex,
            extrapolation: options.extrapolation,
            rest: options.rest,
        };
        space.check_extrapolation()?;
        Ok(space)
    }

    fn check_extrapolation(&self) -> Result<(), BuildError> {
        let needs_rest = |mode| match self.rest {
            Some(r) if r < self.n_samples => Ok(r),
            _ => Err(BuildError::MissingRest { mode }),
        };
        match self.extrapolation {
            Extrapolation::Clamp => Ok(()),
            Extrapolation::Fade { radius } => {
                needs_rest("fade")?;
                if radius.is_finite() && radius > 0.0 {
                    Ok(())
                } else {
                    Err(BuildError::BadExtrapolation(format!(
                        "fade radius {radius} must be positive"
                    )))
                }
            }
            Extrapolation::Radial => {
                let rest = needs_rest("radial")?;
                match &self.complex {
                    Some(c) if c.hull.vertex_facet[rest] == NONE => Ok(()),
                    _ => Err(BuildError::RestOnHull),
                }
            }
        }
    }

    /// Number of DOFs `d`.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Dimension `k` of the affine hull of the samples (`k < d` for flat or few samples).
    pub fn rank(&self) -> usize {
        self.frame.rank()
    }

    /// Number of sample poses.
    pub fn num_samples(&self) -> usize {
        self.n_samples
    }

    /// The extrapolation mode.
    pub fn extrapolation(&self) -> Extrapolation {
        self.extrapolation
    }

    /// The rest pose, if one was given.
    pub fn rest(&self) -> Option<usize> {
        self.rest
    }

    /// The normalisation of each DOF as `(min, max)`: `min` maps to 0 and `max` to 1.
    pub fn ranges(&self) -> Vec<(f64, f64)> {
        self.lower
            .iter()
            .zip(&self.width)
            .map(|(&l, &w)| (l, l + w))
            .collect()
    }

    /// Maps a pose to normalised coordinates.
    pub fn normalize(&self, pose: &[f64]) -> Vec<f64> {
        pose.iter()
            .zip(self.lower.iter().zip(&self.width))
            .map(|(v, (l, w))| (v - l) / w)
            .collect()
    }

    /// Maps normalised coordinates back to a pose.
    pub fn denormalize(&self, u: &[f64]) -> Vec<f64> {
        u.iter()
            .zip(self.lower.iter().zip(&self.width))
            .map(|(v, (l, w))| l + v * w)
            .collect()
    }

    /// Normalised coordinates of sample `i`.
    pub fn normalized_sample(&self, i: usize) -> &[f64] {
        &self.normalized[i * self.dim..(i + 1) * self.dim]
    }

    /// The weights of `pose` (values in the DOFs' units). An invalid pose (wrong length, NaN) gives
    /// empty weights: no shape on.
    pub fn weights(&self, pose: &[f64]) -> Weights {
        self.evaluate(pose, &mut Locator::default())
            .map(|e| e.weights)
            .unwrap_or_default()
    }

    /// Weights and location of `pose`, starting the search where `locator` last landed.
    pub fn evaluate(&self, pose: &[f64], locator: &mut Locator) -> Result<Evaluation, QueryError> {
        let mut evaluation = Evaluation::default();
        self.evaluate_into(pose, locator, &mut evaluation)?;
        Ok(evaluation)
    }

    /// [`Self::evaluate`] into a result the caller keeps from one query to the next (a drag, a bake,
    /// a driver): written in place, so nothing is copied out, and its heap room (more than nine
    /// samples on) is reused. On an error `out` is left as it was.
    pub fn evaluate_into(
        &self,
        pose: &[f64],
        locator: &mut Locator,
        out: &mut Evaluation,
    ) -> Result<(), QueryError> {
        if pose.len() != self.dim {
            return Err(QueryError::WrongLength {
                expected: self.dim,
                found: pose.len(),
            });
        }
        // One test over every value (no branch per value); the error looks for the first bad one.
        if !pose.iter().fold(true, |finite, v| finite & v.is_finite()) {
            return Err(Self::non_finite(pose));
        }
        let mut u = [0.0; MAX_DOFS];
        self.normalize_into(pose, &mut u[..self.dim]);
        self.evaluate_normalized_into(&u[..self.dim], locator, out);
        Ok(())
    }

    /// The error for a pose with a non-finite value: the first one.
    #[cold]
    fn non_finite(pose: &[f64]) -> QueryError {
        let (dof, value) = pose
            .iter()
            .copied()
            .enumerate()
            .find(|(_, v)| !v.is_finite())
            .unwrap_or((0, f64::NAN));
        QueryError::NonFinite { dof, value }
    }

    /// Weights and location of a pose given in normalised coordinates (finite, `dim` values).
    pub fn evaluate_normalized(&self, u: &[f64], locator: &mut Locator) -> Evaluation {
        let mut evaluation = Evaluation::default();
        self.evaluate_normalized_into(u, locator, &mut evaluation);
        evaluation
    }

    /// [`Self::evaluate_normalized`] into a kept result, as [`Self::evaluate_into`].
    #[inline]
    pub fn evaluate_normalized_into(&self, u: &[f64], locator: &mut Locator, out: &mut Evaluation) {
        // The general row (192 bytes to clear) only where the plain path refuses the blend.
        let mut row = match &self.complex {
            Some(complex) => {
                let (blend, location) = self.blend(complex, u, locator);
                out.location = location;
                if out.weights.finish_plain(&blend, complex) {
                    return;
                }
                let mut row = Row::default();
                blend.emit(complex, &mut |s, w| row.push(s, w));
                row
            }
            None => {
                let mut row = Row::default();
                out.location = self.single(u, &mut |s, w| row.push(s, w));
                row
            }
        };
        self.finish_row(u, &mut row, out);
    }

    /// The weights of a general row into `out`: merged and renormalised, or the nearest sample's
    /// where they are not a partition of unity.
    fn finish_row(&self, u: &[f64], row: &mut Row, out: &mut Evaluation) {
        if !is_partition(row.as_slice().iter().map(|p| p.1)) {
            row.clear();
            out.location = self.nearest_sample(u, &mut |s, w| row.push(s, w));
        }
        out.weights.assign_row(row);
    }

    /// Where a normalised pose (finite, `dim` values) lands, without computing its weights: the
    /// [`Location`] that [`Self::evaluate_normalized`] would report, for classifying many poses (a slice
    /// of the space) cheaply.
    pub fn locate_normalized(&self, u: &[f64], locator: &mut Locator) -> Location {
        let Some(complex) = &self.complex else {
            return Location::Single;
        };
        let k = complex.dim;
        let mut pulled = [0.0; MAX_DIM];
        let (u, moved) = self.far.pull(u, &mut pulled);
        let mut working = [0.0; MAX_DIM];
        let (z, off_subspace) = self.frame.working(u, &mut working[..k]);
        let off_subspace = off_subspace.sqrt();
        let landing = complex.locate(z, locator);
        let distance = off_subspace.hypot(landing.outside.map_or(0.0, |(_, d)| d)) + moved;
        if distance <= POSE_TOLERANCE {
            Location::Inside {
                simplex: landing.simplex as usize,
            }
        } else {
            Location::Outside {
                simplex: landing.simplex as usize,
                distance,
            }
        }
    }

    /// The pose space in working coordinates (`None` for a single sample).
    pub(super) fn complex(&self) -> Option<&Complex> {
        self.complex.as_ref()
    }

    /// Normalised coordinates of `pose` into `u` (`dim` values each), the arithmetic every query uses.
    #[inline]
    pub(super) fn normalize_into(&self, pose: &[f64], u: &mut [f64]) {
        for c in 0..self.dim {
            u[c] = (pose[c] - self.lower[c]) / self.width[c];
        }
    }

    /// [`Self::normalize_into`] for `K` DOFs known at compile time (the pose space's own number).
    #[inline(always)]
    pub(super) fn normalize_k<const K: usize>(&self, pose: &[f64; K]) -> Option<[f64; K]> {
        let (lower, width) = (
            self.lower.first_chunk::<K>()?,
            self.width.first_chunk::<K>()?,
        );
        let mut u = [0.0; K];
        for c in 0..K {
            u[c] = (pose[c] - lower[c]) / width[c];
        }
        Some(u)
    }

    /// Whether a query's working coordinates are its normalised ones (a full-rank space), so that
    /// a batch may locate with the working dimension known at compile time.
    pub(super) fn is_full_rank(&self) -> bool {
        self.frame.is_identity() && self.complex.as_ref().is_some_and(|c| c.dim == self.dim)
    }

    /// Working coordinates of a normalised point (its orthogonal projection onto the samples' subspace).
    #[inline]
    pub(super) fn project_working(&self, u: &[f64], z: &mut [f64]) {
        self.frame.project(u, z);
    }

    /// Locates a normalised pose and says how its weights are made: the landing, faded or moved to
    /// the radial exit as the extrapolation asks outside the hull. Inlined into its two callers, so
    /// the blend is built where it is used instead of copied out.
    #[inline(always)]
    pub(super) fn blend(
        &self,
        complex: &Complex,
        u: &[f64],
        locator: &mut Locator,
    ) -> (Blend, Location) {
        self.blend_with(complex, u, |z| complex.locate(z, locator))
    }

    /// [`Self::blend`] with the point location `locate` of working coordinates (the complex's own,
    /// or one for a working dimension known at compile time).
    #[inline(always)]
    pub(super) fn blend_with(
        &self,
        complex: &Complex,
        u: &[f64],
        locate: impl FnOnce(&[f64]) -> Landing,
    ) -> (Blend, Location) {
        let k = complex.dim;
        // A query far outside is clamped to a box a million times the samples' size first (its
        // nearest hull point barely moves, and the arithmetic stays exact enough for the weights to
        // sum to 1); the distance the clamp moved it is added back.
        let mut pulled = [0.0; MAX_DIM];
        let (u, moved) = self.far.pull(u, &mut pulled);
        let mut working = [0.0; MAX_DIM];
        let (z, off_subspace) = self.frame.working(u, &mut working[..k]);
        let off_subspace = off_subspace.sqrt();
        let mut landing = locate(z);
        let in_subspace_distance = landing.outside.map_or(0.0, |(_, d)| d);
        let distance = exact_hypot(off_subspace, in_subspace_distance) + moved;
        if distance <= POSE_TOLERANCE {
            let location = Location::Inside {
                simplex: landing.simplex as usize,
            };
            return (Blend::full(landing), location);
        }
        let location = Location::Outside {
            simplex: landing.simplex as usize,
            distance,
        };
        let blend = match self.extrapolation {
            Extrapolation::Clamp => Blend::full(landing),
            Extrapolation::Fade { radius } => {
                let t = (distance / radius).min(1.0);
                let fade = t * t * (3.0 - 2.0 * t);
                Blend {
                    landing,
                    scale: 1.0 - fade,
                    rest: self.rest.map(|rest| (rest as u32, fade)),
                }
            }
            Extrapolation::Radial => {
                if let Some(rest) = self.rest
                    && let Some((near, _)) = landing.outside
                {
                    let mut r = [0.0; MAX_DIM];
                    r[..k].copy_from_slice(complex.vertex(rest as u32));
                    if let Some(exit) = complex.radial_exit(&r[..k], z, near) {
                        landing = exit;
                    }
                }
                Blend::full(landing)
            }
        };
        (blend, location)
    }

    /// The safety net when the located weights are not a partition of unity (a far query against a
    /// hull with slivers thinner than the rounding of its projection): the nearest sample pose alone,
    /// faded to the rest pose in [`Extrapolation::Fade`] by its distance. Never reached for ordinary
    /// inputs; keeps the promise that weights are in `[0, 1]` and sum to 1.
    #[cold]
    pub(super) fn nearest_sample(&self, u: &[f64], emit: &mut impl FnMut(u32, f64)) -> Location {
        let mut pulled = [0.0; MAX_DIM];
        let (u, moved) = self.far.pull(u, &mut pulled);
        let (nearest, squared) = (0..self.n_samples)
            .map(|i| {
                let d2: f64 = u
                    .iter()
                    .zip(self.normalized_sample(i))
                    .map(|(a, b)| (a - b).powi(2))
                    .sum();
                (i, d2)
            })
            .fold(
                (0, f64::INFINITY),
                |best, x| if x.1 < best.1 { x } else { best },
            );
        let distance = squared.sqrt() + moved;
        match (self.extrapolation, self.rest) {
            (Extrapolation::Fade { radius }, Some(rest)) if distance > 0.0 => {
                let t = (distance / radius).min(1.0);
                let fade = if t.is_finite() {
                    t * t * (3.0 - 2.0 * t)
                } else {
                    1.0
                };
                emit(nearest as u32, 1.0 - fade);
                emit(rest as u32, fade);
            }
            _ => emit(nearest as u32, 1.0),
        }
        Location::Outside {
            simplex: 0,
            distance,
        }
    }

    /// The weights of a pose space of one sample (no complex): all on it, faded to the rest pose in
    /// [`Extrapolation::Fade`] by the pose's distance from it.
    pub(super) fn single(&self, u: &[f64], emit: &mut impl FnMut(u32, f64)) -> Location {
        let mut pulled = [0.0; MAX_DIM];
        let (u, moved) = self.far.pull(u, &mut pulled);
        let distance = moved
            + u.iter()
                .zip(self.normalized_sample(0))
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                .sqrt();
        match self.extrapolation {
            Extrapolation::Fade { radius } if distance > 0.0 => {
                let t = (distance / radius).min(1.0);
                let fade = t * t * (3.0 - 2.0 * t);
                emit(0, 1.0 - fade);
                if let Some(rest) = self.rest {
                    emit(rest as u32, fade);
                }
            }
            _ => emit(0, 1.0),
        }
        Location::Single
    }

    /// Number of simplices of the triangulation (0 for a single sample).
    pub fn num_simplices(&self) -> usize {
        self.complex.as_ref().map_or(0, Complex::len)
    }

    /// Simplex `s` of the triangulation.
    pub fn simplex(&self, s: usize) -> SimplexInfo {
        match &self.complex {
            Some(c) => SimplexInfo {
                vertices: c.simplex(s).iter().map(|&v| v as usize).collect(),
                cell: c.cell_of_simplex[s] as usize,
            },
            None => SimplexInfo {
                vertices: vec![0],
                cell: 0,
            },
        }
    }

    /// The Delaunay cells: sample indices of each (more than `k + 1` where co-spherical).
    pub fn cells(&self) -> Vec<Vec<usize>> {
        match &self.complex {
            Some(c) => c
                .cells
                .iter()
                .map(|cell| cell.iter().map(|&v| v as usize).collect())
                .collect(),
            None => vec![vec![0]],
        }
    }

    /// Number of virtual vertices (centroids of split co-spherical faces).
    pub fn num_virtual_vertices(&self) -> usize {
        self.complex.as_ref().map_or(0, |c| c.virtual_members.len())
    }

    /// The samples whose centroid virtual vertex `num_samples() + i` is; it shares its weight equally.
    pub fn virtual_vertex(&self, i: usize) -> &[u32] {
        self.complex
            .as_ref()
            .map_or(&[], |c| c.virtual_members[i].as_slice())
    }

    /// Normalised coordinates of a vertex of the triangulation (sample or virtual).
    pub fn vertex_normalized(&self, v: usize) -> Vec<f64> {
        match &self.complex {
            Some(c) => self.frame.unproject(c.vertex(v as u32)),
            None => self.normalized_sample(0).to_vec(),
        }
    }

    /// The working frame: queries are normalised, then reduced to `rank()` coordinates `z_r = b_r · (u - o)`;
    /// returns `(o, [b_r])`. For a full-rank pose space that is the identity.
    pub fn working_frame(&self) -> (Vec<f64>, Vec<Vec<f64>>) {
        (self.frame.origin().to_vec(), self.frame.basis_rows())
    }

    /// Working coordinates of a vertex of the triangulation (sample or virtual); see [`Self::working_frame`].
    pub fn vertex_working(&self, v: usize) -> Vec<f64> {
        match &self.complex {
            Some(c) => c.vertex(v as u32).to_vec(),
            None => Vec::new(),
        }
    }

    /// The hull facets as vertex lists (each `k` vertices of the triangulation), for drawing and export.
    pub fn hull_facets(&self) -> Vec<Vec<usize>> {
        let Some(c) = &self.complex else {
            return Vec::new();
        };
        (0..c.hull.facets.len())
            .map(|f| {
                let (s, slot) = c.hull_facet(f);
                c.simplex(s)
                    .iter()
                    .enumerate()
                    .filter(|&(j, _)| j != slot)
                    .map(|(_, &v)| v as usize)
                    .collect()
            })
            .collect()
    }

    /// Whether co-spherical cells were split symmetrically (always, unless the input was so nearly
    /// co-spherical that the split could not be made consistent; then the plain triangulation is used).
    pub fn is_symmetric(&self) -> bool {
        self.complex.as_ref().is_none_or(|c| c.symmetric)
    }

    /// Checks the invariants of the structure; returns a description of the first violation.
    pub fn sanity_check(&self) -> Result<(), String> {
        super::sanity::check(self.complex.as_ref(), self.n_samples)
    }
}

/// `x.hypot(y)` for the non-negative distances of a query, without the library call when one is 0
/// (`hypot(x, 0)` is exactly `x`, so the bits are the same): a pose inside the hull of a full-rank
/// space is 0 and 0.
#[inline]
fn exact_hypot(x: f64, y: f64) -> f64 {
    if y == 0.0 {
        x
    } else if x == 0.0 {
        y
    } else {
        x.hypot(y)
    }
}

/// Whether `weights` are finite, in `[0, 1]` and sum to 1 (to 1e-9), as every evaluation promises.
pub(super) fn is_partition(weights: impl Iterator<Item = f64>) -> bool {
    let mut total = 0.0;
    for w in weights {
        if !(w.is_finite() && (0.0..=1.0 + 1e-9).contains(&w)) {
            return false;
        }
        total += w;
    }
    (total - 1.0).abs() <= 1e-9
}

fn normalisation<S: AsRef<[f64]>>(
    samples: &[S],
    dim: usize,
    ranges: Option<&[(f64, f64)]>,
) -> Result<(Vec<f64>, Vec<f64>), BuildError> {
    match ranges {
        Some(r) => {
            if r.len() != dim {
                return Err(BuildError::RangeCount {
                    expected: dim,
                    found: r.len(),
                });
            }
            let mut lower = Vec::with_capacity(dim);
            let mut width = Vec::with_capacity(dim);
            for (dof, &(min, max)) in r.iter().enumerate() {
                if !(min.is_finite() && max.is_finite() && max > min) {
                    return Err(BuildError::BadRange { dof, min, max });
                }
                lower.push(min);
                width.push(max - min);
            }
            Ok((lower, width))
        }
        None => {
            let mut lower = vec![f64::INFINITY; dim];
            let mut upper = vec![f64::NEG_INFINITY; dim];
            for s in samples {
                for (c, &v) in s.as_ref().iter().enumerate() {
                    lower[c] = lower[c].min(v);
                    upper[c] = upper[c].max(v);
                }
            }
            // A DOF on which all samples agree gets unit width: it is flat and dropped anyway.
            let width = lower
                .iter()
                .zip(&upper)
                .map(|(l, u)| if u > l { u - l } else { 1.0 })
                .collect();
            Ok((lower, width))
        }
    }
}

/// Rejects two normalised samples closer than [`POSE_TOLERANCE`] in every coordinate.
fn find_duplicate(normalized: &[f64], dim: usize) -> Result<(), BuildError> {
    let p = |i: usize| &normalized[i * dim..(i + 1) * dim];
    let order: Vec<usize> = order_by_first_coordinate(normalized, dim)
        .into_iter()
        .map(|e| e.1 as usize)
        .collect();
    for (at, &i) in order.iter().enumerate() {
        for &j in &order[at + 1..] {
            if p(j)[0] - p(i)[0] > POSE_TOLERANCE {
                break;
            }
            if p(i)
                .iter()
                .zip(p(j))
                .all(|(a, b)| (a - b).abs() <= POSE_TOLERANCE)
            {
                return Err(BuildError::DuplicatePoses {
                    first: i.min(j),
                    second: i.max(j),
                });
            }
        }
    }
    Ok(())
}
