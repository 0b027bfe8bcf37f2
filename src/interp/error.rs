//! Errors of the interpolation engine.

use thiserror::Error;

/// Why a [`super::PoseSpace`] could not be built from a set of sample poses.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum BuildError {
    /// No sample poses were given.
    #[error("no sample poses")]
    NoSamples,
    /// The samples have zero DOFs.
    #[error("the poses have no degrees of freedom")]
    NoDimensions,
    /// More DOFs than the engine supports.
    #[error("{dim} degrees of freedom; at most {max} are supported")]
    TooManyDimensions {
        /// DOFs given.
        dim: usize,
        /// The limit.
        max: usize,
    },
    /// A sample has a different number of values than the first one.
    #[error("sample {sample} has {found} values, expected {expected}")]
    RaggedSample {
        /// Index of the offending sample.
        sample: usize,
        /// Values the first sample has.
        expected: usize,
        /// Values this sample has.
        found: usize,
    },
    /// A sample value is NaN or infinite.
    #[error("sample {sample}, DOF {dof}: value {value} is not a finite number")]
    NonFinite {
        /// Index of the sample.
        sample: usize,
        /// Index of the DOF.
        dof: usize,
        /// The value.
        value: f64,
    },
    /// A sample lies so far outside its normalisation range that the arithmetic would overflow.
    #[error(
        "sample {sample}, DOF {dof}: value {value} is more than {limit} range widths outside the DOF's range"
    )]
    OutOfRange {
        /// Index of the sample.
        sample: usize,
        /// Index of the DOF.
        dof: usize,
        /// The value.
        value: f64,
        /// The limit, in range widths ([`super::MAX_NORMALISED`]).
        limit: f64,
    },
    /// Two samples are the same pose (equal after normalisation, within the tolerance).
    #[error("samples {first} and {second} are the same pose")]
    DuplicatePoses {
        /// The lower index.
        first: usize,
        /// The higher index.
        second: usize,
    },
    /// The number of normalisation ranges differs from the number of DOFs.
    #[error("{found} normalisation ranges for {expected} DOFs")]
    RangeCount {
        /// DOFs.
        expected: usize,
        /// Ranges given.
        found: usize,
    },
    /// A normalisation range is empty, reversed or not finite.
    #[error("DOF {dof}: range {min}..{max} is not a valid interval")]
    BadRange {
        /// Index of the DOF.
        dof: usize,
        /// Lower end.
        min: f64,
        /// Upper end.
        max: f64,
    },
    /// The extrapolation mode needs a rest pose and none was given, or the index is out of range.
    #[error("the {mode} extrapolation needs a rest pose among the samples")]
    MissingRest {
        /// The mode's name.
        mode: &'static str,
    },
    /// Radial extrapolation needs the rest pose strictly inside the hull of the samples.
    #[error("radial extrapolation needs the rest pose strictly inside the hull of the samples")]
    RestOnHull,
    /// An extrapolation parameter is out of range (e.g. a fade radius that is not positive).
    #[error("bad extrapolation parameter: {0}")]
    BadExtrapolation(String),
    /// Some samples are so nearly flat (a pose a denormal distance from the line or plane through
    /// others) that the simplex they make cannot be inverted in floating point.
    #[error(
        "samples {samples:?} are so nearly flat that a pose between them cannot be located; move or remove one"
    )]
    Degenerate {
        /// The samples of the flat simplex.
        samples: Vec<usize>,
    },
    /// The triangulation failed; this is a bug, reported instead of a panic.
    #[error("internal error while triangulating: {0}")]
    Internal(String),
}

/// Why a pose could not be evaluated.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum QueryError {
    /// The pose has a different number of values than the samples.
    #[error("the pose has {found} values, the samples have {expected}")]
    WrongLength {
        /// DOFs of the pose space.
        expected: usize,
        /// Values given.
        found: usize,
    },
    /// A value is NaN or infinite.
    #[error("DOF {dof}: value {value} is not a finite number")]
    NonFinite {
        /// Index of the DOF.
        dof: usize,
        /// The value.
        value: f64,
    },
}
