//! Axis-aligned bounding boxes, for framing a camera and placing overlays.

use glam::{Mat4, Vec3};

/// An axis-aligned box, `min <= max` on every axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// The smallest corner.
    pub min: Vec3,
    /// The largest corner.
    pub max: Vec3,
}

impl Aabb {
    /// The smallest box holding every finite point of `points`, or `None` when there is none.
    pub fn from_points(points: impl IntoIterator<Item = Vec3>) -> Option<Self> {
        points
            .into_iter()
            .filter(|p| p.is_finite())
            .fold(None, |bounds: Option<Self>, p| {
                Some(match bounds {
                    Some(b) => Self {
                        min: b.min.min(p),
                        max: b.max.max(p),
                    },
                    None => Self { min: p, max: p },
                })
            })
    }

    /// The box holding both boxes.
    pub fn union(self, other: Self) -> Self {
        Self {
            min: self.min.min(other.min),
            max: self.max.max(other.max),
        }
    }

    /// The middle of the box.
    pub fn center(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }

    /// The edge lengths.
    pub fn size(&self) -> Vec3 {
        self.max - self.min
    }

    /// Half the diagonal: the radius of a sphere around [`Aabb::center`] that holds the box.
    pub fn radius(&self) -> f32 {
        self.size().length() * 0.5
    }

    /// The eight corners.
    pub fn corners(&self) -> [Vec3; 8] {
        let (a, b) = (self.min, self.max);
        [
            Vec3::new(a.x, a.y, a.z),
            Vec3::new(b.x, a.y, a.z),
            Vec3::new(a.x, b.y, a.z),
            Vec3::new(b.x, b.y, a.z),
            Vec3::new(a.x, a.y, b.z),
            Vec3::new(b.x, a.y, b.z),
            Vec3::new(a.x, b.y, b.z),
            Vec3::new(b.x, b.y, b.z),
        ]
    }

    /// The box around this box's corners after `matrix` (an affine transform).
    pub fn transformed(&self, matrix: &Mat4) -> Self {
        let corners = self.corners().map(|c| matrix.transform_point3(c));
        Self::from_points(corners).unwrap_or(*self)
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn from_points_skips_non_finite() {
        let b = Aabb::from_points([Vec3::ONE, Vec3::NAN, -Vec3::ONE]).unwrap();
        assert_eq!(b.min, -Vec3::ONE);
        assert_eq!(b.max, Vec3::ONE);
        assert_eq!(b.center(), Vec3::ZERO);
        assert!((b.radius() - 3f32.sqrt()).abs() < 1e-6);
        assert!(Aabb::from_points([]).is_none());
    }

    #[test]
    fn transformed_moves_the_box() {
        let b = Aabb::from_points([Vec3::ZERO, Vec3::ONE]).unwrap();
        let t = b.transformed(&Mat4::from_translation(Vec3::X));
        assert_eq!(t.min, Vec3::X);
        assert_eq!(t.union(b).min, Vec3::ZERO);
    }
}
