//! Camera navigation of the viewer, as plain maths on an eye and a target
//! (no window, no GPU), so it can be tested on its own.
//!
//! Orbit mode turns the eye around the target (left drag), zooms along the
//! view direction (wheel) and pans eye and target together (middle drag or
//! shift + left drag). Fly mode turns the view direction about the eye (drag)
//! and moves eye and target together along the view axes (WASD, Q/E). Both
//! keep the eye-to-target distance except zoom, so switching modes is
//! seamless: fly mode orbits again around the point it was looking at.

use glam::{Quat, Vec3};
use ssdo_scene::Camera;

/// How mouse and keys move the camera.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    Orbit,
    Fly,
}

/// Radians of rotation per pixel of mouse motion.
pub const ROTATE_PER_PIXEL: f32 = 0.005;
/// Distance factor per wheel step: one step towards the target is 10 % closer.
pub const ZOOM_PER_STEP: f32 = 0.9;
/// Fly speed in scene sizes per second; shift multiplies it by [`FAST`].
pub const FLY_SPEED: f32 = 0.25;
pub const FAST: f32 = 4.0;
/// The view direction stays this far (radians) from the up axis.
const POLE_MARGIN: f32 = 0.01;

/// Which way the fly keys push, each component in {-1, 0, 1}: `forward`
/// along the view direction, `right` along the view's right, `up` along the
/// world up axis.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FlyInput {
    pub forward: f32,
    pub right: f32,
    pub up: f32,
    pub fast: bool,
}

impl FlyInput {
    pub fn is_idle(&self) -> bool {
        self.forward == 0.0 && self.right == 0.0 && self.up == 0.0
    }
}

#[derive(Debug, Clone)]
pub struct CameraControl {
    pub mode: Mode,
    pub eye: Vec3,
    pub target: Vec3,
    /// The world's up axis for orbiting and for Q/E (the scene camera's up).
    pub up: Vec3,
    pub fov_y_deg: f32,
    pub near: f32,
    /// The scene's own camera, restored by [`CameraControl::reset`].
    home: Camera,
    /// Size of the scene in world units: sets fly speed and zoom limits.
    scene_size: f32,
}

impl CameraControl {
    pub fn new(home: Camera, scene_size: f32) -> CameraControl {
        let mut c = CameraControl {
            mode: Mode::Orbit,
            eye: home.position,
            target: home.look_at,
            up: Vec3::Y,
            fov_y_deg: home.fov_y_deg,
            near: home.near,
            home,
            scene_size: if scene_size.is_finite() && scene_size > 0.0 {
                scene_size
            } else {
                1.0
            },
        };
        c.reset();
        c
    }

    /// Back to the scene's camera (the mode stays).
    pub fn reset(&mut self) {
        self.eye = self.home.position;
        self.target = self.home.look_at;
        self.up = self.home.up.normalize_or(Vec3::Y);
        self.fov_y_deg = self.home.fov_y_deg;
        self.near = self.home.near;
    }

    pub fn scene_size(&self) -> f32 {
        self.scene_size
    }

    /// The camera to render with.
    pub fn camera(&self) -> Camera {
        Camera {
            position: self.eye,
            look_at: self.target,
            up: self.up,
            fov_y_deg: self.fov_y_deg,
            near: self.near,
        }
    }

    pub fn distance(&self) -> f32 {
        (self.eye - self.target).length()
    }

    /// Unit vector from the eye towards the target.
    pub fn forward(&self) -> Vec3 {
        (self.target - self.eye).normalize_or(-Vec3::Z)
    }

    /// (right, up) of the current view.
    pub fn view_axes(&self) -> (Vec3, Vec3) {
        let (r, u, _) = self.camera().basis();
        (r, u)
    }

    pub fn toggle_mode(&mut self) {
        self.mode = match self.mode {
            Mode::Orbit => Mode::Fly,
            Mode::Fly => Mode::Orbit,
        };
    }

    /// Turns the direction `dir` by `yaw` about the up axis and `pitch` about
    /// the horizontal axis, never past the poles.
    fn turn(&self, dir: Vec3, yaw: f32, pitch: f32) -> Vec3 {
        let up = self.up;
        let dir = Quat::from_axis_angle(up, yaw) * dir;
        let len = dir.length();
        let unit = dir / len;
        let angle = unit.dot(up).clamp(-1.0, 1.0).acos();
        let pitch = pitch.clamp(
            POLE_MARGIN - angle,
            std::f32::consts::PI - POLE_MARGIN - angle,
        );
        let axis = unit.cross(up);
        if axis.length_squared() < 1e-12 {
            return dir;
        }
        Quat::from_axis_angle(axis.normalize(), -pitch) * dir
    }

    /// Orbit: the mouse moved by (dx, dy) pixels with the rotate button held.
    /// The eye turns around the target; the distance stays.
    pub fn rotate(&mut self, dx: f32, dy: f32) {
        let offset = self.eye - self.target;
        // Dragging right turns the scene right (the eye goes left); dragging
        // down tilts the view down onto the scene (the eye goes up).
        let offset = self.turn(offset, -dx * ROTATE_PER_PIXEL, -dy * ROTATE_PER_PIXEL);
        self.eye = self.target + offset;
    }

    /// Orbit: `steps` wheel steps, positive towards the target.
    pub fn zoom(&mut self, steps: f32) {
        let d = self.distance();
        let lo = self.scene_size * 1e-3;
        let hi = self.scene_size * 100.0;
        let new = (d * ZOOM_PER_STEP.powf(steps)).clamp(lo.min(d), hi.max(d));
        self.eye = self.target - self.forward() * new;
    }

    /// Pan: the mouse moved by (dx, dy) pixels in a viewport `height` pixels
    /// tall. Eye and target move together so the point at the target's depth
    /// follows the cursor.
    pub fn pan(&mut self, dx: f32, dy: f32, height: f32) {
        let (right, up) = self.view_axes();
        let per_pixel =
            2.0 * self.distance() * (self.fov_y_deg.to_radians() * 0.5).tan() / height.max(1.0);
        let shift = (-right * dx + up * dy) * per_pixel;
        self.eye += shift;
        self.target += shift;
    }

    /// Fly: mouse look by (dx, dy) pixels; the eye stays, the target turns
    /// around it.
    pub fn look(&mut self, dx: f32, dy: f32) {
        let dir = self.target - self.eye;
        let dir = self.turn(dir, -dx * ROTATE_PER_PIXEL, dy * ROTATE_PER_PIXEL);
        self.target = self.eye + dir;
    }

    /// Fly: moves eye and target together for `dt` seconds of `input`.
    /// Returns whether anything moved.
    pub fn fly(&mut self, input: FlyInput, dt: f32) -> bool {
        if input.is_idle() || dt <= 0.0 {
            return false;
        }
        let (right, _) = self.view_axes();
        let speed = FLY_SPEED * self.scene_size * if input.fast { FAST } else { 1.0 };
        let step = (self.forward() * input.forward + right * input.right + self.up * input.up)
            * (speed * dt);
        self.eye += step;
        self.target += step;
        true
    }
}
