//! What the view derives once per pose space: a shared copy for the worker threads, vertex positions
//! and colours, the unique simplex edges, and (lazily, off the UI thread) the RBF baselines.

use super::colors::{blend, shape_color};
use crate::interp::{PoseSpace, Rbf, RbfKernel};
use crate::rig::RegionSpace;
use egui::Color32;
use std::hash::{DefaultHasher, Hash, Hasher};
use std::sync::{Arc, OnceLock};

/// Most unique edges the view collects (and draws); beyond it only the active simplex's are drawn.
pub const MAX_EDGES: usize = 6_000;

/// The Gaussian baseline's shape parameter, in normalised units (ε = 1, as in the scipy comparison).
pub const GAUSSIAN_EPSILON: f64 = 1.0;

/// The RBF baselines of one sample set: one output per shape column.
pub(crate) struct Baselines {
    /// `exp(-(ε r)²)` with a constant term; `None` if its system was singular.
    pub gaussian: Option<Rbf>,
    /// `r² log r` with an affine term; `None` if its system was singular.
    pub thin_plate: Option<Rbf>,
}

/// A region's pose space as the view uses it.
pub(crate) struct Model {
    /// Tells whether the editor's space changed since this model was built.
    pub fingerprint: u64,
    /// A copy the worker threads share.
    pub space: Arc<PoseSpace>,
    /// For each sample, its pose index in the region.
    pub sample_pose: Vec<usize>,
    /// For each sample, its shape column.
    pub sample_shape: Vec<Option<usize>>,
    /// Number of shape columns.
    pub num_shapes: usize,
    /// Normalised coordinates of every vertex of the triangulation: samples, then virtual vertices.
    pub vertices: Vec<Vec<f64>>,
    /// Colour of every vertex (a virtual vertex blends its members).
    pub vertex_colors: Vec<Color32>,
    /// Unique simplex edges (vertex pairs), or `None` past [`MAX_EDGES`] or before first needed.
    edges: OnceLock<Option<Vec<[usize; 2]>>>,
    /// The RBF baselines, built on first use (on the curve worker's thread).
    pub baselines: Arc<OnceLock<Baselines>>,
}

/// A cheap summary of everything the view shows of `space`: samples, normalisation, triangulation size
/// and the shape assignment.
pub(crate) fn fingerprint(space: &RegionSpace, num_shapes: usize) -> u64 {
    let s = &space.space;
    let mut h = DefaultHasher::new();
    (
        s.dim(),
        s.num_samples(),
        s.num_simplices(),
        s.num_virtual_vertices(),
    )
        .hash(&mut h);
    s.extrapolation().name().hash(&mut h);
    for (lo, hi) in s.ranges() {
        (lo.to_bits(), hi.to_bits()).hash(&mut h);
    }
    for i in 0..s.num_samples() {
        for v in s.normalized_sample(i) {
            v.to_bits().hash(&mut h);
        }
    }
    space.sample_pose.hash(&mut h);
    space.sample_shape.hash(&mut h);
    num_shapes.hash(&mut h);
    h.finish()
}

impl Model {
    /// Derives the model of `region` (`num_shapes` shape columns).
    pub fn new(region: &RegionSpace, num_shapes: usize, fingerprint: u64) -> Self {
        let space = &region.space;
        let n = space.num_samples();
        let total = n + space.num_virtual_vertices();
        let vertices: Vec<Vec<f64>> = (0..total).map(|v| space.vertex_normalized(v)).collect();
        let sample_color = |i: usize| shape_color(region.sample_shape.get(i).copied().flatten());
        let vertex_colors = (0..total)
            .map(|v| {
                if v < n {
                    sample_color(v)
                } else {
                    let members: Vec<(Color32, f32)> = space
                        .virtual_vertex(v - n)
                        .iter()
                        .map(|&m| (sample_color(m as usize), 1.0))
                        .collect();
                    blend(&members)
                }
            })
            .collect();
        Self {
            fingerprint,
            space: Arc::new(space.clone()),
            sample_pose: region.sample_pose.clone(),
            sample_shape: region.sample_shape.clone(),
            num_shapes,
            vertices,
            vertex_colors,
            edges: OnceLock::new(),
            baselines: Arc::new(OnceLock::new()),
        }
    }

    /// The unique edges of the triangulation, computed on first use; `None` if there are too many to
    /// draw.
    pub fn edges(&self) -> Option<&[[usize; 2]]> {
        self.edges
            .get_or_init(|| unique_edges(&self.space))
            .as_deref()
    }

    /// The normalised coordinates of sample `i`.
    pub fn sample(&self, i: usize) -> &[f64] {
        &self.vertices[i]
    }
}

fn unique_edges(space: &PoseSpace) -> Option<Vec<[usize; 2]>> {
    let k = space.rank();
    let per = (k + 1) * k / 2;
    if space.num_simplices().saturating_mul(per) > 8 * MAX_EDGES {
        return None;
    }
    let mut edges = Vec::with_capacity(space.num_simplices() * per);
    for s in 0..space.num_simplices() {
        let v = space.simplex(s).vertices;
        for i in 0..v.len() {
            for j in i + 1..v.len() {
                edges.push([v[i].min(v[j]), v[i].max(v[j])]);
            }
        }
    }
    edges.sort_unstable();
    edges.dedup();
    (edges.len() <= MAX_EDGES).then_some(edges)
}

/// Builds the baselines interpolating each sample's shape (one-hot per shape column, samples sharing a
/// shape adding up; samples without one give 0).
pub(crate) fn build_baselines(model: &Model) -> Baselines {
    let n = model.space.num_samples();
    let m = model.num_shapes;
    let mut targets = vec![0.0; n * m];
    for (i, shape) in model.sample_shape.iter().enumerate() {
        if let Some(c) = shape
            && *c < m
        {
            targets[i * m + c] = 1.0;
        }
    }
    let build = |kernel| Rbf::with_targets(&model.space, kernel, &targets, m).ok();
    Baselines {
        gaussian: build(RbfKernel::Gaussian {
            epsilon: GAUSSIAN_EPSILON,
        }),
        thin_plate: build(RbfKernel::ThinPlate),
    }
}
