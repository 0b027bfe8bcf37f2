//! The math core: pose samples in, triangulation, point location, weights, extrapolation, coverage.
//!
//! Pure computation: this module reads no files and knows nothing of meshes, GPUs or widgets (a test
//! checks its imports). [`PoseSpace::build`] triangulates the sample poses once; [`PoseSpace::weights`]
//! and [`PoseSpace::evaluate`] turn a pose into blendshape weights by simplicial interpolation;
//! [`Slice`] classifies a plane of the space for the view, and [`Rbf`] is the radial-basis baseline it
//! is compared with.

mod affine;
mod batch;
mod blend;
mod cells;
mod complex;
mod coverage;
mod delaunay;
mod error;
mod exact;
mod fill;
mod flat_hull;
mod grid;
mod locate;
mod nearest;
mod network;
mod options;
mod parallel;
mod pose_space;
mod predicates;
mod quality;
mod radial;
mod random;
mod rbf;
mod sanity;
mod slice;
mod weights;

pub use coverage::{
    Coverage, Suggestion, WorstPoint, coverage, suggest_next_pose, wilson_interval,
};
pub use error::{BuildError, QueryError};
pub use fill::{
    FillSuggestion, SCULPT_NEXT_POINTS, SCULPT_NEXT_SEED, sculpt_next, suggest_fill_pose,
};
pub use locate::Locator;
pub use options::{BuildOptions, Extrapolation};
pub use pose_space::{
    Evaluation, Location, MAX_DOFS, MAX_NORMALISED, POSE_TOLERANCE, PoseSpace, SimplexInfo,
};
pub use quality::{Sliver, simplex_quality, slivers};
pub use random::SplitMix64;
pub use rbf::{Rbf, RbfError, RbfKernel};
pub use slice::{Segment, Slice, SliceError, SliceSpec, hull_section, simplex_section};
pub use weights::{BatchWeights, Weights};
