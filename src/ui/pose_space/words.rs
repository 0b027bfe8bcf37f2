//! Hover explanations of the words the view and the coverage panel use, in one place so the two
//! say the same thing.

/// What "(centre)" (or "centroid") among a simplex's poses means.
pub const CENTRE: &str = "(centre) is not a sculpted pose: where more than d + 1 poses lie on one \
sphere (a square or a cube of poses), the Delaunay cell cannot be split into simplices without \
favouring some of them, so it is split around the centre of its poses instead. That centre's weight \
is shared equally by the poses of the cell.";

/// What "simplex N" means.
pub const SIMPLEX: &str = "A simplex is one piece of the triangulation of the poses (a segment for \
1 DOF, a triangle for 2, a tetrahedron for 3). A pose inside it gets weights only from its corners, \
in proportion to how close it is to each (barycentric coordinates); N is its index, the number the \
slice, the exports and the CLI use for it.";

/// What "sliver" means, with the quality threshold shown.
pub fn sliver(threshold: f64) -> String {
    format!(
        "A sliver is a nearly flat simplex (quality below {threshold}, where 1 is a regular \
simplex and 0 a flat one): its corner poses lie almost on one line or plane, so the weights change \
very fast across it and a small joint motion can swing a shape from off to full. Add a pose that \
breaks it up, or move one of its poses."
    )
}

/// What "interpolating" and "extrapolating" mean.
pub const HULL: &str = "Inside the hull of the poses (the smallest convex shape around them) a \
pose is interpolated from the simplex it falls in; outside it is extrapolated, by the region's \
extrapolation mode, from the nearest simplex.";

/// What "Sculpt next" in the coverage panel suggests, and why.
pub const SCULPT_NEXT: &str = "The pose whose sculpt most lowers the interpolation error to expect: \
it most reduces the squared distance, averaged over the DOF box, from a pose to its nearest sculpted \
pose, weighted by how large the correctives are there. Between sculpted poses the weights are linear, \
so the error grows with that distance.";

/// What "Widest hull" in the coverage panel suggests, and why.
pub const WIDEST_HULL: &str = "The corner of the DOF box that adds the most volume to the hull of the \
sculpted poses: the fewest poses outside the hull. Corners carry the largest correctives, which then \
blend into the poses inside; prefer Sculpt next for the lowest error.";
