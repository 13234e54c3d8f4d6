//! Where the extra views stand (docs/design.md section 9.3): the rule that
//! places `extra_views` cameras so they see what the main camera does not,
//! the far side of objects and the ground around the frame.
//!
//! With F the main camera's focus (`look_at`), D its distance from the eye
//! and h the horizontal direction from F towards the eye (world +Z where the
//! camera looks straight down or up), view k of K (k = 0 .. K − 1) stands
//! on the sphere of radius D around F at
//!
//!   azimuth α_k = 360° (k + 1) / (K + 1) from h, turned towards the main
//!   camera's right, and elevation 45° above F,
//!
//! looks at F with world up, and has a vertical field of view whose
//! half-angle tangent is 1.5 times the main camera's (at most tan 60°):
//! views spread evenly around the focus, none where the main camera is,
//! one view straight opposite it, each framing half again the main view's
//! neighbourhood of F from above. They follow the main camera, so they are
//! rendered every frame.

use glam::Vec3;
use ssdo_scene::Camera;

/// The most extra views (the `extra_views` setting's upper bound).
pub const MAX_EXTRA_VIEWS: usize = 4;

/// Elevation of every extra view above the focus.
pub const ELEVATION_DEG: f32 = 45.0;

/// How much wider (in the tangent of the half-angle) an extra view frames
/// than the main camera.
pub const WIDEN: f32 = 1.5;

/// The `count` extra cameras of `main` by the rule above (at most
/// [`MAX_EXTRA_VIEWS`]).
pub fn extra_cameras(main: &Camera, count: usize) -> Vec<Camera> {
    let count = count.min(MAX_EXTRA_VIEWS);
    let focus = main.look_at;
    let to_eye = main.position - focus;
    let distance = to_eye.length();
    let h = Vec3::new(to_eye.x, 0.0, to_eye.z).normalize_or(Vec3::Z);
    // The main camera's right, horizontal: up × back.
    let side = Vec3::Y.cross(h);
    let elevation = ELEVATION_DEG.to_radians();
    let half = (main.fov_y_deg.to_radians() * 0.5).tan() * WIDEN;
    let fov_y_deg = 2.0 * half.min(60f32.to_radians().tan()).atan().to_degrees();
    (0..count)
        .map(|k| {
            let azimuth = std::f32::consts::TAU * (k + 1) as f32 / (count + 1) as f32;
            let around = h * azimuth.cos() + side * azimuth.sin();
            let dir = around * elevation.cos() + Vec3::Y * elevation.sin();
            Camera {
                position: focus + dir * distance,
                look_at: focus,
                up: Vec3::Y,
                fov_y_deg,
                near: main.near,
            }
        })
        .collect()
}

/// The size of an extra view for a `width` x `height` display at
/// `extra_view_scale`: each side scaled and rounded, at least a pixel.
pub fn view_size(width: u32, height: u32, scale: f32) -> (u32, u32) {
    let side = |l: u32| ((l as f32 * scale).round() as u32).max(1);
    (side(width), side(height))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).abs().max_element() < 1e-4
    }

    #[test]
    fn one_view_stands_opposite_the_camera_at_45_degrees() {
        let main = Camera {
            position: Vec3::new(0.0, 0.0, 4.0),
            look_at: Vec3::ZERO,
            up: Vec3::Y,
            fov_y_deg: 45.0,
            near: 0.01,
        };
        let v = extra_cameras(&main, 1);
        assert_eq!(v.len(), 1);
        let s = 4.0 * std::f32::consts::FRAC_1_SQRT_2;
        assert!(
            close(v[0].position, Vec3::new(0.0, s, -s)),
            "{}",
            v[0].position
        );
        assert_eq!(v[0].look_at, Vec3::ZERO);
        // tan(fov/2) = 1.5 tan 22.5°.
        let half = (v[0].fov_y_deg.to_radians() * 0.5).tan();
        assert!((half - 1.5 * 22.5f32.to_radians().tan()).abs() < 1e-5);
    }

    #[test]
    fn views_spread_evenly_in_azimuth_around_the_focus() {
        // An elevated camera: h is still +Z, the right +X.
        let main = Camera {
            position: Vec3::new(1.0, 7.0, 6.0),
            look_at: Vec3::new(1.0, 1.0, 0.0),
            ..Camera::default()
        };
        let d = (6.0f32 * 6.0 + 6.0 * 6.0).sqrt();
        let c = d * std::f32::consts::FRAC_1_SQRT_2;
        let v = extra_cameras(&main, 3);
        // 90°, 180°, 270° from +Z towards +X.
        let expect = [
            Vec3::new(1.0 + c, 1.0 + c, 0.0),
            Vec3::new(1.0, 1.0 + c, -c),
            Vec3::new(1.0 - c, 1.0 + c, 0.0),
        ];
        for (cam, e) in v.iter().zip(expect) {
            assert!(close(cam.position, e), "{} vs {e}", cam.position);
            assert!(((cam.position - main.look_at).length() - d).abs() < 1e-4);
        }
        assert_eq!(extra_cameras(&main, 9).len(), MAX_EXTRA_VIEWS);
        assert!(extra_cameras(&main, 0).is_empty());
        // A camera looking straight down: h falls back to +Z.
        let down = Camera {
            position: Vec3::new(0.0, 5.0, 0.0),
            look_at: Vec3::ZERO,
            up: Vec3::Z,
            ..Camera::default()
        };
        let s = 5.0 * std::f32::consts::FRAC_1_SQRT_2;
        assert!(close(
            extra_cameras(&down, 1)[0].position,
            Vec3::new(0.0, s, -s)
        ));
        // The field of view is capped at 120°.
        let wide = Camera {
            fov_y_deg: 150.0,
            ..main
        };
        assert!((extra_cameras(&wide, 1)[0].fov_y_deg - 120.0).abs() < 1e-3);
    }

    #[test]
    fn view_sizes_scale_each_side() {
        assert_eq!(view_size(1280, 720, 0.5), (640, 360));
        assert_eq!(view_size(128, 96, 0.25), (32, 24));
        assert_eq!(view_size(3, 1, 0.125), (1, 1));
    }
}
