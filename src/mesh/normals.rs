//! Vertex normals for meshes that come without them.

use glam::Vec3;

/// Area-weighted vertex normals of a triangle list: each vertex gets the normalized sum of
/// the (unnormalized) face normals of the triangles around it, so big faces count more.
/// On an unindexed mesh this gives flat shading, as glTF asks for missing normals. Vertices
/// in no (or only degenerate) triangles get +Z. Indices out of range are ignored.
pub fn area_weighted_normals(positions: &[Vec3], indices: &[u32]) -> Vec<Vec3> {
    let mut sums = vec![Vec3::ZERO; positions.len()];
    for triangle in indices.chunks_exact(3) {
        let corners = [triangle[0], triangle[1], triangle[2]].map(|i| i as usize);
        let (Some(&a), Some(&b), Some(&c)) = (
            positions.get(corners[0]),
            positions.get(corners[1]),
            positions.get(corners[2]),
        ) else {
            continue;
        };
        // Twice the triangle's area, along its normal.
        let face = (b - a).cross(c - a);
        for corner in corners {
            sums[corner] += face;
        }
    }
    sums.into_iter()
        .map(|sum| sum.try_normalize().unwrap_or(Vec3::Z))
        .collect()
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn bigger_faces_weigh_more() {
        // A vertex shared by a large triangle in the XY plane and a small one in the XZ plane.
        let positions = [
            Vec3::ZERO,
            Vec3::new(4.0, 0.0, 0.0),
            Vec3::new(0.0, 4.0, 0.0),
            Vec3::new(0.0, 0.0, -1.0),
            Vec3::new(1.0, 0.0, 0.0),
        ];
        let normals = area_weighted_normals(&positions, &[0, 1, 2, 0, 3, 4]);
        // Face normals scaled by twice the area: +Z * 16 for the big one, -Y * 1 for the small.
        let expected = (Vec3::new(0.0, 0.0, 16.0) + Vec3::new(0.0, -1.0, 0.0)).normalize();
        assert!(normals[0].abs_diff_eq(expected, 1e-6), "{:?}", normals[0]);
        assert!(normals[1].abs_diff_eq(Vec3::Z, 1e-6));
        assert!(normals[3].abs_diff_eq(Vec3::NEG_Y, 1e-6));
    }

    #[test]
    fn lonely_and_degenerate_vertices_get_z() {
        let positions = [Vec3::ZERO, Vec3::X, Vec3::X * 2.0, Vec3::Y];
        let normals = area_weighted_normals(&positions, &[0, 1, 2, 0, 1, 99]);
        assert!(normals.iter().all(|n| *n == Vec3::Z));
    }
}
