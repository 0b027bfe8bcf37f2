//! Translation-rotation-scale transforms, the form glTF nodes and animations use.

use glam::{Mat4, Quat, Vec3};
use serde::{Deserialize, Serialize};

/// A node's local transform as translation, rotation and scale (applied scale first).
///
/// Kept as TRS rather than a matrix because animation channels and pose-space DOFs address
/// the three parts separately.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Transform {
    /// Translation in the parent's space.
    pub translation: Vec3,
    /// Rotation as a unit quaternion.
    pub rotation: Quat,
    /// Per-axis scale.
    pub scale: Vec3,
}

impl Transform {
    /// The transform that changes nothing.
    pub const IDENTITY: Self = Self {
        translation: Vec3::ZERO,
        rotation: Quat::IDENTITY,
        scale: Vec3::ONE,
    };

    /// The matrix that maps this transform's child space into its parent space (`T * R * S`).
    pub fn to_mat4(&self) -> Mat4 {
        Mat4::from_scale_rotation_translation(self.scale, self.rotation, self.translation)
    }

    /// Splits an affine matrix into TRS. A matrix with shear cannot be represented exactly;
    /// the result is then the closest TRS glam finds (see [`Transform::reproduces`]). A
    /// singular matrix (some scale 0) keeps its translation and gets the identity rotation
    /// and the lengths of its axes as scale.
    pub fn from_mat4(matrix: &Mat4) -> Self {
        let (scale, rotation, translation) = matrix.to_scale_rotation_translation();
        let rotation = rotation.normalize();
        if rotation.is_finite() && scale.is_finite() {
            return Self {
                translation,
                rotation,
                scale,
            };
        }
        Self {
            translation: matrix.w_axis.truncate(),
            rotation: Quat::IDENTITY,
            scale: Vec3::new(
                matrix.x_axis.truncate().length(),
                matrix.y_axis.truncate().length(),
                matrix.z_axis.truncate().length(),
            ),
        }
    }

    /// Whether this transform turns back into `matrix` within `tolerance` per element, i.e.
    /// whether [`Transform::from_mat4`] lost nothing (no shear, no projection).
    pub fn reproduces(&self, matrix: &Mat4, tolerance: f32) -> bool {
        self.to_mat4().abs_diff_eq(*matrix, tolerance)
    }
}

impl Default for Transform {
    fn default() -> Self {
        Self::IDENTITY
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn mat4_round_trip() {
        let t = Transform {
            translation: Vec3::new(1.0, -2.0, 3.0),
            rotation: Quat::from_euler(glam::EulerRot::XYZ, 0.3, -0.7, 1.1),
            scale: Vec3::new(2.0, 0.5, 1.5),
        };
        let m = t.to_mat4();
        let back = Transform::from_mat4(&m);
        assert!(back.translation.abs_diff_eq(t.translation, 1e-5));
        assert!(back.scale.abs_diff_eq(t.scale, 1e-5));
        assert!(back.rotation.dot(t.rotation).abs() > 1.0 - 1e-6);
        assert!(back.reproduces(&m, 1e-5));
    }

    #[test]
    fn shear_is_detected() {
        let mut m = Mat4::IDENTITY;
        m.y_axis.x = 0.8;
        assert!(!Transform::from_mat4(&m).reproduces(&m, 1e-4));
    }

    #[test]
    fn singular_matrix_stays_finite() {
        let m = Mat4::from_scale_rotation_translation(
            Vec3::new(0.0, 1.0, 1.0),
            Quat::IDENTITY,
            Vec3::new(1.0, 2.0, 3.0),
        );
        let t = Transform::from_mat4(&m);
        assert!(t.rotation.is_finite() && t.scale.is_finite());
        assert_eq!(t.translation, Vec3::new(1.0, 2.0, 3.0));
        assert!(t.reproduces(&m, 1e-6));
        assert!(Transform::from_mat4(&Mat4::ZERO).rotation.is_finite());
    }

    #[test]
    fn identity_is_default() {
        assert_eq!(Transform::default().to_mat4(), Mat4::IDENTITY);
    }
}
