//! The orbit camera: yaw and pitch about a target point, a distance, and an
//! optional follow mode that keeps the target on the walker's centre of mass.
//! World frame: y up, walking along +z, x to the subject's left.

use glam::{Mat4, Vec3, Vec4};

/// Vertical field of view, rad.
const FOV_Y: f32 = 0.7;
/// Distance limits, m.
const DISTANCE: (f32, f32) = (0.5, 30.0);

/// Right-handed perspective projection onto wgpu's clip space (depth 0 at `near`, 1 at `far`).
fn perspective(fov_y: f32, aspect: f32, near: f32, far: f32) -> Mat4 {
    let f = 1.0 / (0.5 * fov_y).tan();
    let r = far / (near - far);
    Mat4::from_cols(
        Vec4::new(f / aspect, 0.0, 0.0, 0.0),
        Vec4::new(0.0, f, 0.0, 0.0),
        Vec4::new(0.0, 0.0, r, -1.0),
        Vec4::new(0.0, 0.0, r * near, 0.0),
    )
}

/// World → view transform of an eye looking at `target` with +y up (view looks along −z).
fn look_at(eye: Vec3, target: Vec3) -> Mat4 {
    let f = (target - eye).normalize();
    let s = f.cross(Vec3::Y).normalize();
    let u = s.cross(f);
    Mat4::from_cols(
        Vec4::new(s.x, u.x, -f.x, 0.0),
        Vec4::new(s.y, u.y, -f.y, 0.0),
        Vec4::new(s.z, u.z, -f.z, 0.0),
        Vec4::new(-s.dot(eye), -u.dot(eye), f.dot(eye), 1.0),
    )
}

/// An orbit camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Point looked at, m.
    pub target: Vec3,
    /// Azimuth about +y, rad: 0 looks from the subject's left (+x), π/2 from the front (+z), π from the right.
    pub yaw: f32,
    /// Elevation above the horizontal, rad (−1.5 … 1.5).
    pub pitch: f32,
    /// Distance from the target, m.
    pub distance: f32,
    /// Keep the target on the centre of mass (horizontally; at `target.y` height).
    pub follow: bool,
}

impl Default for Camera {
    /// A three-quarter view from the subject's front right (walking to the screen's right), following.
    fn default() -> Self {
        Camera {
            target: Vec3::new(0.0, 0.9, 0.0),
            yaw: 2.5,
            pitch: 0.18,
            distance: 3.6,
            follow: true,
        }
    }
}

impl Camera {
    /// Eye position, m.
    pub fn eye(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        self.target + self.distance * Vec3::new(cp * cy, sp, cp * sy)
    }

    /// World → clip transform for an image of `aspect` = width / height (depth 0…1).
    pub fn view_proj(&self, aspect: f32) -> Mat4 {
        perspective(FOV_Y, aspect.max(1e-3), 0.05, 100.0) * look_at(self.eye(), self.target)
    }

    /// Follows the walker: moves the target horizontally onto `com`.
    pub fn track(&mut self, com: Vec3) {
        if self.follow {
            self.target.x = com.x;
            self.target.z = com.z;
        }
    }

    /// Orbits by a pointer drag of (`dx`, `dy`) pixels.
    pub fn orbit(&mut self, dx: f32, dy: f32) {
        self.yaw += dx * 0.01;
        self.pitch = (self.pitch + dy * 0.01).clamp(-1.5, 1.5);
    }

    /// Pans the target in the view plane by a drag of (`dx`, `dy`) pixels on an image `height` pixels high.
    pub fn pan(&mut self, dx: f32, dy: f32, height: f32) {
        let forward = (self.target - self.eye()).normalize();
        let right = forward.cross(Vec3::Y).normalize();
        let up = right.cross(forward);
        let metres_per_pixel = 2.0 * self.distance * (FOV_Y / 2.0).tan() / height.max(1.0);
        self.target += (-dx * right + dy * up) * metres_per_pixel;
    }

    /// Zooms by `steps` (positive: closer), each 10 %.
    pub fn zoom(&mut self, steps: f32) {
        self.distance = (self.distance * 0.9f32.powf(steps)).clamp(DISTANCE.0, DISTANCE.1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_target_projects_to_the_centre_and_up_is_up() {
        let c = Camera {
            target: Vec3::new(1.0, 0.9, 2.0),
            ..Camera::default()
        };
        let m = c.view_proj(16.0 / 9.0);
        let ndc = |p: Vec3| {
            let h = m * p.extend(1.0);
            h.truncate() / h.w
        };
        let centre = ndc(c.target);
        assert!(centre.x.abs() < 1e-5 && centre.y.abs() < 1e-5 && (0.0..1.0).contains(&centre.z));
        assert!(ndc(c.target + Vec3::Y * 0.5).y > 0.1);
        // Seen from the default three-quarter view (right side, front), walking direction +z points to the screen's right.
        assert!(ndc(c.target + Vec3::Z * 0.5).x > 0.05);
    }

    #[test]
    fn pan_zoom_and_follow_move_the_view() {
        let mut c = Camera::default();
        let d = c.distance;
        c.zoom(2.0);
        assert!((c.distance - d * 0.81).abs() < 1e-5);
        let t = c.target;
        c.pan(100.0, 0.0, 720.0);
        assert!((c.target - t).length() > 0.05 && (c.target.y - t.y).abs() < 1e-5);
        c.track(Vec3::new(3.0, 0.5, 4.0));
        assert_eq!((c.target.x, c.target.z), (3.0, 4.0));
        c.follow = false;
        c.track(Vec3::ZERO);
        assert_eq!(c.target.x, 3.0);
    }
}
