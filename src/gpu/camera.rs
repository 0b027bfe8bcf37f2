//! An orbit camera, the way riggers look at a character: around a target point.

use glam::{Mat4, Vec2, Vec3};

use crate::mesh::Aabb;

/// An orbit camera in a Y-up world (glTF's): it looks at `target` from `distance` away,
/// turned `yaw` around +Y and tilted `pitch` above the horizon.
///
/// Projection is perspective with reversed, infinite depth (near maps to 1, infinity to 0):
/// precise at every distance and no far plane to clip a big scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// The point looked at and orbited around.
    pub target: Vec3,
    /// Rotation around +Y in radians; 0 looks along -Z (from +Z towards the target).
    pub yaw: f32,
    /// Elevation in radians, kept within ±[`Camera::MAX_PITCH`].
    pub pitch: f32,
    /// Distance from the target (> 0).
    pub distance: f32,
    /// Vertical field of view in radians.
    pub fov_y: f32,
}

impl Default for Camera {
    /// Looking at the origin from 3 units along +Z, slightly from above, 40° field of view.
    fn default() -> Self {
        Self {
            target: Vec3::ZERO,
            yaw: 0.0,
            pitch: 0.2,
            distance: 3.0,
            fov_y: 40f32.to_radians(),
        }
    }
}

impl Camera {
    /// The steepest pitch: just short of straight up or down, where the view's up vector
    /// would become undefined.
    pub const MAX_PITCH: f32 = 89.0 * std::f32::consts::PI / 180.0;
    /// The shortest distance kept, so the view matrix stays invertible.
    const MIN_DISTANCE: f32 = 1e-4;

    /// A camera with the default angles framing `bounds` for an image of `aspect`
    /// (width / height).
    pub fn framing(bounds: &Aabb, aspect: f32) -> Self {
        let mut camera = Self::default();
        camera.frame_bounds(bounds, aspect);
        camera
    }

    /// Moves target and distance (keeping the angles) so the sphere around `bounds` fits the
    /// view for an image of `aspect`, with a small margin.
    pub fn frame_bounds(&mut self, bounds: &Aabb, aspect: f32) {
        let radius = bounds.radius().max(1e-3);
        let half_y = self.fov_y.clamp(0.01, 3.1) * 0.5;
        let aspect = if aspect.is_finite() && aspect > 0.0 {
            aspect
        } else {
            1.0
        };
        let half_x = (half_y.tan() * aspect).atan();
        let half = half_x.min(half_y);
        self.target = bounds.center();
        self.distance = radius * 1.1 / half.sin();
    }

    /// Turns the camera around the target; pitch stays within ±[`Camera::MAX_PITCH`].
    pub fn orbit(&mut self, delta_yaw: f32, delta_pitch: f32) {
        self.yaw = (self.yaw + delta_yaw).rem_euclid(std::f32::consts::TAU);
        self.pitch = (self.pitch + delta_pitch).clamp(-Self::MAX_PITCH, Self::MAX_PITCH);
    }

    /// Moves towards (`factor < 1`) or away from (`> 1`) the target.
    pub fn zoom(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 {
            self.distance = (self.distance * factor).max(Self::MIN_DISTANCE);
        }
    }

    /// Zooms by `factor` (as [`Camera::zoom`]) towards the point under the pointer at `pixel` in an
    /// image of `size` pixels (origin top left, +y down), the way a wheel zoom should: the point of the
    /// target's depth plane under the pointer stays under the pointer, so the rigger zooms into the
    /// elbow by pointing at it instead of zooming at the middle and panning after. The angles are
    /// kept; target and eye move along the line through that point. A pointer outside the image or a
    /// degenerate size zooms at the centre.
    pub fn zoom_towards(&mut self, factor: f32, pixel: Vec2, size: [f32; 2]) {
        if !(factor.is_finite() && factor > 0.0) {
            return;
        }
        let before = self.distance.max(Self::MIN_DISTANCE);
        let after = (before * factor).max(Self::MIN_DISTANCE);
        let factor = after / before;
        let pivot = self.depth_plane_point(pixel, size).unwrap_or(self.target);
        self.target = pivot + (self.target - pivot) * factor;
        self.distance = after;
    }

    /// The point of the plane through the target, facing the camera, that lands on `pixel` of an image
    /// of `size` pixels; `None` for a degenerate size or a pixel that is not finite.
    pub fn depth_plane_point(&self, pixel: Vec2, size: [f32; 2]) -> Option<Vec3> {
        let [width, height] = size;
        let usable = width.is_finite() && height.is_finite() && width >= 1.0 && height >= 1.0;
        if !(usable && pixel.is_finite()) {
            return None;
        }
        let x = 2.0 * pixel.x / width - 1.0;
        let y = 1.0 - 2.0 * pixel.y / height;
        let half = (self.fov_y.clamp(0.01, 3.1) * 0.5).tan();
        let distance = self.distance.max(Self::MIN_DISTANCE);
        let in_view = Vec3::new(x * half * width / height, y * half, -1.0) * distance;
        let world = self.view_from_world().inverse().transform_point3(in_view);
        world.is_finite().then_some(world)
    }

    /// The camera's position in world space.
    pub fn eye(&self) -> Vec3 {
        let pitch = self.pitch.clamp(-Self::MAX_PITCH, Self::MAX_PITCH);
        let direction = Vec3::new(
            pitch.cos() * self.yaw.sin(),
            pitch.sin(),
            pitch.cos() * self.yaw.cos(),
        );
        self.target + direction * self.distance.max(Self::MIN_DISTANCE)
    }

    /// View space (camera at the origin looking down -Z, +Y up) from world space.
    pub fn view_from_world(&self) -> Mat4 {
        Mat4::look_at_rh(self.eye(), self.target, Vec3::Y)
    }

    /// Clip space from view space for an image of `aspect` (width / height): reversed,
    /// infinite perspective with the near plane at a thousandth of the distance.
    pub fn clip_from_view(&self, aspect: f32) -> Mat4 {
        let aspect = if aspect.is_finite() && aspect > 0.0 {
            aspect
        } else {
            1.0
        };
        let near = (self.distance.max(Self::MIN_DISTANCE) * 1e-3).max(1e-6);
        Mat4::perspective_infinite_reverse_rh(self.fov_y.clamp(0.01, 3.1), aspect, near)
    }

    /// Clip space from world space.
    pub fn clip_from_world(&self, aspect: f32) -> Mat4 {
        self.clip_from_view(aspect) * self.view_from_world()
    }

    /// Where `point` lands in an image of `size` pixels (origin top left, +y down), or
    /// `None` when it is behind the camera.
    pub fn project(&self, point: Vec3, size: [u32; 2]) -> Option<Vec2> {
        let aspect = size[0] as f32 / size[1].max(1) as f32;
        let clip = self.clip_from_world(aspect) * point.extend(1.0);
        if clip.w <= 0.0 {
            return None;
        }
        let ndc = clip.truncate() / clip.w;
        Some(Vec2::new(
            (ndc.x * 0.5 + 0.5) * size[0] as f32,
            (0.5 - ndc.y * 0.5) * size[1] as f32,
        ))
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn target_projects_to_the_centre() {
        let camera = Camera {
            target: Vec3::new(1.0, 2.0, 3.0),
            yaw: 0.7,
            ..Camera::default()
        };
        let p = camera.project(camera.target, [200, 100]).unwrap();
        assert!(p.abs_diff_eq(Vec2::new(100.0, 50.0), 1e-3));
        assert!((camera.eye().distance(camera.target) - 3.0).abs() < 1e-5);
    }

    #[test]
    fn reversed_depth() {
        let camera = Camera::default();
        let clip = camera.clip_from_world(1.0);
        let near = clip * camera.target.extend(1.0);
        let far = clip * (camera.target - Vec3::Z * 100.0).extend(1.0);
        assert!(near.z / near.w > far.z / far.w);
        assert!(camera.project(camera.eye() + Vec3::Z, [10, 10]).is_none());
    }

    #[test]
    fn framing_fits_the_box() {
        let bounds = Aabb {
            min: Vec3::splat(-1.0),
            max: Vec3::splat(1.0),
        };
        let camera = Camera::framing(&bounds, 0.5);
        for corner in bounds.corners() {
            let p = camera.project(corner, [100, 200]).unwrap();
            assert!(
                p.x >= 0.0 && p.x <= 100.0 && p.y >= 0.0 && p.y <= 200.0,
                "{p}"
            );
        }
    }

    #[test]
    fn zoom_towards_keeps_the_point_under_the_pointer() {
        let size = [320.0, 200.0];
        let pixels = [320, 200];
        for (pixel, factor) in [
            (Vec2::new(40.0, 150.0), 0.8),
            (Vec2::new(300.0, 10.0), 1.25),
            (Vec2::new(160.0, 100.0), 0.5),
        ] {
            let mut camera = Camera {
                target: Vec3::new(0.3, 1.2, -0.4),
                yaw: 0.9,
                pitch: -0.3,
                distance: 4.0,
                ..Camera::default()
            };
            let point = camera.depth_plane_point(pixel, size).unwrap();
            let seen = camera.project(point, pixels).unwrap();
            assert!(seen.abs_diff_eq(pixel, 1e-2), "{seen} vs {pixel}");
            camera.zoom_towards(factor, pixel, size);
            assert!((camera.distance - 4.0 * factor).abs() < 1e-5);
            let after = camera.project(point, pixels).unwrap();
            assert!(
                after.abs_diff_eq(pixel, 1e-2),
                "the point under the pointer moved from {pixel} to {after}"
            );
        }
        // At the centre it is the plain zoom: the target stays.
        let mut camera = Camera::default();
        camera.zoom_towards(0.5, Vec2::new(160.0, 100.0), size);
        assert!(camera.target.abs_diff_eq(Vec3::ZERO, 1e-5));
        // Nonsense changes nothing.
        let before = camera;
        camera.zoom_towards(f32::NAN, Vec2::ZERO, size);
        assert_eq!(camera, before);
        camera.zoom_towards(0.5, Vec2::new(f32::NAN, 0.0), [0.0, 0.0]);
        assert!(camera.target.abs_diff_eq(before.target, 1e-6));
    }

    #[test]
    fn pitch_is_clamped_and_zoom_ignores_nonsense() {
        let mut camera = Camera::default();
        camera.orbit(0.0, 10.0);
        assert_eq!(camera.pitch, Camera::MAX_PITCH);
        camera.zoom(f32::NAN);
        camera.zoom(-1.0);
        assert_eq!(camera.distance, 3.0);
        assert!(camera.view_from_world().is_finite());
    }
}
