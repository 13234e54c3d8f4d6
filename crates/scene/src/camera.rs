//! The pinhole camera shared by the rasteriser and the reference: one view
//! matrix, one projection, and primary rays through pixel centres.

use glam::{Mat4, Vec3, Vec4};

/// A perspective camera. Right-handed, +Y up, looking from `position` towards
/// `look_at`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    pub position: Vec3,
    pub look_at: Vec3,
    /// Disambiguates the roll; replaced by -Z or +Z when parallel to the view
    /// direction (a camera looking straight down or up).
    pub up: Vec3,
    /// Vertical field of view in degrees, in (0, 180).
    pub fov_y_deg: f32,
    /// Near clipping distance in world units (> 0). There is no far plane:
    /// the projection is reversed-Z with infinite far.
    pub near: f32,
}

impl Default for Camera {
    fn default() -> Self {
        Camera {
            position: Vec3::new(0.0, 1.5, 4.0),
            look_at: Vec3::new(0.0, 0.5, 0.0),
            up: Vec3::Y,
            fov_y_deg: 45.0,
            near: 0.01,
        }
    }
}

impl Camera {
    /// Orthonormal basis (right, up, back) of the view; `back` points from
    /// the target to the eye (view space looks down -Z).
    pub fn basis(&self) -> (Vec3, Vec3, Vec3) {
        let back = (self.position - self.look_at).normalize_or(Vec3::Z);
        let mut up = self.up.normalize_or(Vec3::Y);
        if back.cross(up).length_squared() < 1e-8 {
            up = if back.y > 0.0 { -Vec3::Z } else { Vec3::Z };
        }
        let right = up.cross(back).normalize();
        let up = back.cross(right);
        (right, up, back)
    }

    /// World to view space.
    pub fn view_matrix(&self) -> Mat4 {
        self.camera_to_world().inverse()
    }

    /// View to world space.
    pub fn camera_to_world(&self) -> Mat4 {
        let (r, u, b) = self.basis();
        Mat4::from_cols(
            r.extend(0.0),
            u.extend(0.0),
            b.extend(0.0),
            self.position.extend(1.0),
        )
    }

    /// Reversed-Z infinite perspective for wgpu's [0, 1] depth range: depth 1
    /// at the near plane, 0 at infinity, so `view_z = -near / depth`.
    pub fn projection(&self, aspect: f32) -> Mat4 {
        let f = 1.0 / (self.fov_y_deg.to_radians() * 0.5).tan();
        Mat4::from_cols(
            Vec4::new(f / aspect, 0.0, 0.0, 0.0),
            Vec4::new(0.0, f, 0.0, 0.0),
            Vec4::new(0.0, 0.0, 0.0, -1.0),
            Vec4::new(0.0, 0.0, self.near, 0.0),
        )
    }

    /// The world-space ray through the centre of pixel (x, y) of a
    /// `width` x `height` image; pixel (0, 0) is the top-left.
    pub fn primary_ray(&self, x: u32, y: u32, width: u32, height: u32) -> (Vec3, Vec3) {
        let aspect = width as f32 / height as f32;
        let t = (self.fov_y_deg.to_radians() * 0.5).tan();
        let ndc_x = (x as f32 + 0.5) / width as f32 * 2.0 - 1.0;
        let ndc_y = 1.0 - (y as f32 + 0.5) / height as f32 * 2.0;
        let (r, u, b) = self.basis();
        let dir = (r * (ndc_x * t * aspect) + u * (ndc_y * t) - b).normalize();
        (self.position, dir)
    }

    /// Checks that the camera can form an image.
    pub fn validate(&self) -> Result<(), String> {
        let finite = self.position.is_finite()
            && self.look_at.is_finite()
            && self.up.is_finite()
            && self.fov_y_deg.is_finite()
            && self.near.is_finite();
        if !finite {
            return Err("camera values must be finite numbers".into());
        }
        if (self.position - self.look_at).length_squared() < 1e-12 {
            return Err("camera position and look_at are the same point".into());
        }
        if !(self.fov_y_deg > 0.5 && self.fov_y_deg < 179.0) {
            return Err(format!(
                "camera fov_y_deg = {} is outside (0.5, 179)",
                self.fov_y_deg
            ));
        }
        if self.near.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return Err(format!("camera near = {} must be > 0", self.near));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centre_ray_hits_the_projection_centre() {
        let cam = Camera::default();
        let (o, d) = cam.primary_ray(50, 50, 101, 101);
        let p = o + d * 3.0;
        let clip = cam.projection(1.0) * cam.view_matrix() * p.extend(1.0);
        assert!((clip.x / clip.w).abs() < 1e-5 && (clip.y / clip.w).abs() < 1e-5);
    }

    #[test]
    fn projection_is_reversed_infinite() {
        let cam = Camera::default();
        let p = cam.projection(1.5);
        let at = |z: f32| {
            let c = p * Vec4::new(0.0, 0.0, z, 1.0);
            c.z / c.w
        };
        assert!((at(-cam.near) - 1.0).abs() < 1e-6);
        assert!((at(-2.0) - cam.near / 2.0).abs() < 1e-7);
        assert!(at(-1e9) < 1e-9);
    }

    #[test]
    fn rays_project_back_to_their_pixel() {
        let cam = Camera {
            position: Vec3::new(1.0, 2.0, 3.0),
            look_at: Vec3::new(-1.0, 0.0, 0.5),
            ..Camera::default()
        };
        let (w, h) = (64, 48);
        let vp = cam.projection(w as f32 / h as f32) * cam.view_matrix();
        for (x, y) in [(0, 0), (63, 0), (10, 47), (31, 20)] {
            let (o, d) = cam.primary_ray(x, y, w, h);
            let c = vp * (o + d * 5.0).extend(1.0);
            let px = (c.x / c.w * 0.5 + 0.5) * w as f32;
            let py = (0.5 - c.y / c.w * 0.5) * h as f32;
            assert!((px - (x as f32 + 0.5)).abs() < 1e-3, "{px} vs {x}");
            assert!((py - (y as f32 + 0.5)).abs() < 1e-3, "{py} vs {y}");
        }
    }

    #[test]
    fn looking_straight_down_has_a_valid_basis() {
        let cam = Camera {
            position: Vec3::new(0.0, 5.0, 0.0),
            look_at: Vec3::ZERO,
            ..Camera::default()
        };
        let (r, u, b) = cam.basis();
        assert!(r.is_finite() && u.is_finite() && b.is_finite());
        assert!(r.dot(u).abs() < 1e-6 && (r.cross(u) - b).length() < 1e-5);
    }
}
