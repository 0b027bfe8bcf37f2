//! The math core: pose samples in, triangulation, point location, weights, extrapolation, coverage.
