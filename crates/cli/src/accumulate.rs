//! `--accumulate K` and `--orbit DEG` (docs/design.md section 9.4): K frames
//! through the temporal pass, the camera optionally orbiting, and the last
//! one kept, as a viewer user sees it.

use anyhow::{Result, bail};
use clap::Args;
use glam::{Quat, Vec3};
use ssdo_render::{Gpu, Headless, Settings, Timing, View};
use ssdo_scene::Camera;

/// Largest `--accumulate`.
pub const MAX_FRAMES: u32 = 4096;

#[derive(Args, Debug, Clone, Copy)]
pub struct AccumulateArgs {
    /// Frames to accumulate (the temporal pass; each frame takes the next
    /// sample sets, from `frame` on) before the one written. 1: a single
    /// frame.
    #[arg(long, default_value_t = 1)]
    pub accumulate: u32,
    /// Turn the camera this many degrees about the world up axis through its
    /// look-at point over the frames (positive: counter-clockwise seen from
    /// above); the scene's camera is the first frame's, the last frame's is
    /// the one written (with one frame, the turned pose alone).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub orbit: f32,
}

impl Default for AccumulateArgs {
    fn default() -> Self {
        AccumulateArgs {
            accumulate: 1,
            orbit: 0.0,
        }
    }
}

impl AccumulateArgs {
    pub fn validate(&self) -> Result<()> {
        if !(1..=MAX_FRAMES).contains(&self.accumulate) {
            bail!(
                "--accumulate {} is outside [1, {MAX_FRAMES}]",
                self.accumulate
            );
        }
        if !self.orbit.is_finite() {
            bail!("--orbit {} is not a finite number of degrees", self.orbit);
        }
        Ok(())
    }

    /// The camera of frame `i` (0-based) of the K.
    pub fn camera(&self, start: &Camera, i: u32) -> Camera {
        let k = self.accumulate;
        let t = if k <= 1 {
            1.0
        } else {
            i as f32 / (k - 1) as f32
        };
        orbit(start, self.orbit * t)
    }

    /// The camera of the frame written.
    pub fn last_camera(&self, start: &Camera) -> Camera {
        self.camera(start, self.accumulate.saturating_sub(1))
    }
}

/// `camera` turned `degrees` about +Y through its look-at point
/// (counter-clockwise seen from above for positive angles).
pub fn orbit(camera: &Camera, degrees: f32) -> Camera {
    if degrees == 0.0 {
        return *camera;
    }
    let q = Quat::from_axis_angle(Vec3::Y, degrees.to_radians());
    Camera {
        position: camera.look_at + q * (camera.position - camera.look_at),
        up: q * camera.up,
        ..*camera
    }
}

/// Renders the K frames of `acc` from a fresh history, frame i with the
/// sample sets of `settings.frame + i`, and leaves the last one in `frame`.
pub fn render(
    frame: &mut Headless,
    gpu: &Gpu,
    start: &Camera,
    settings: &Settings,
    view: View,
    acc: &AccumulateArgs,
) {
    frame.renderer.reset_history();
    for i in 0..acc.accumulate {
        let s = Settings {
            frame: settings.frame.wrapping_add(i),
            ..*settings
        };
        frame.renderer.set_settings(gpu, &s);
        frame.render(gpu, &acc.camera(start, i), view, Timing::Off);
    }
    frame.renderer.set_settings(gpu, settings);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_orbit_turns_counter_clockwise_seen_from_above_and_ends_on_its_angle() {
        let start = Camera {
            position: Vec3::new(0.0, 1.0, 4.0),
            look_at: Vec3::new(0.0, 1.0, 0.0),
            ..Camera::default()
        };
        let acc = AccumulateArgs {
            accumulate: 3,
            orbit: 90.0,
        };
        assert_eq!(acc.camera(&start, 0).position, start.position);
        // +Z turned a quarter counter-clockwise seen from +Y is +X.
        let end = acc.last_camera(&start).position;
        assert!((end - Vec3::new(4.0, 1.0, 0.0)).length() < 1e-5, "{end}");
        let mid = acc.camera(&start, 1).position;
        assert!((mid.x - mid.z).abs() < 1e-5 && mid.x > 0.0, "{mid}");
        let one = AccumulateArgs {
            accumulate: 1,
            orbit: 90.0,
        };
        assert!((one.last_camera(&start).position - end).length() < 1e-5);
        assert!(
            AccumulateArgs {
                accumulate: 0,
                orbit: 0.0
            }
            .validate()
            .is_err()
        );
        assert!(
            AccumulateArgs {
                accumulate: 2,
                orbit: f32::NAN
            }
            .validate()
            .is_err()
        );
    }
}
