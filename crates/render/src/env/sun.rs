//! The sun out of the environment on the renderer's side (docs/design.md
//! section 9.1): with `sun = auto` the environment is split
//! ([`ssdo_scene::environment::sun`]); the residual is what gets uploaded
//! (cube, SH, sample map: SSDO, SSAO and `none` see it alone), and the sun
//! becomes the last directional light of the shadow maps. The lighting pass
//! writes its shadowed diffuse light (× albedo / π × `environment_intensity`)
//! to its own target, which composite adds to `direct` after the blur; the
//! sky pass draws its disc over the residual, so the sky shows the original.
//!
//! With `sun = screen` the split and the upload are the same, but the sun
//! stays environment light: no shadow map, no lighting pass. The
//! irradiance lookup adds it back (common.wgsl `irradiance`), and SSDO's
//! and `vb`'s `direct` test its direction with their search, within r
//! (occlusion.wgsl `screen_sun_occluded`).

use std::borrow::Cow;
use std::f32::consts::PI;

use ssdo_scene::{DirectionalLight, Environment};

use crate::settings::SunMode;
use crate::uniforms::FrameUniforms;

/// The sun taken out of the environment, by its part: the shadow maps'
/// last light (`sun = auto`) or environment light the ambient search
/// shadows (`sun = screen`).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TakenSun {
    pub mapped: Option<DirectionalLight>,
    pub screen: Option<DirectionalLight>,
}

/// The environment the renderer uploads, and its sun if one was taken out.
pub fn split(env: &Environment, mode: SunMode) -> (Cow<'_, Environment>, TakenSun) {
    if mode == SunMode::Off {
        return (Cow::Borrowed(env), TakenSun::default());
    }
    match env.split_sun() {
        Some(split) => {
            let sun = Some(split.light);
            let taken = match mode {
                SunMode::Screen => TakenSun {
                    screen: sun,
                    ..TakenSun::default()
                },
                _ => TakenSun {
                    mapped: sun,
                    ..TakenSun::default()
                },
            };
            (Cow::Owned(split.residual), taken)
        }
        None => (Cow::Borrowed(env), TakenSun::default()),
    }
}

/// w of `env_sun_radiance`: what the shaders do with the sun.
pub const SUN_MAPPED: f32 = 1.0;
pub const SUN_SCREEN: f32 = 2.0;

/// Writes the taken sun's fields of the frame uniforms (left zero without
/// one).
pub fn write_uniforms(u: &mut FrameUniforms, sun: TakenSun) {
    let (sun, part) = match (sun.mapped, sun.screen) {
        (Some(s), _) => (s, SUN_MAPPED),
        (None, Some(s)) => (s, SUN_SCREEN),
        (None, None) => return,
    };
    let radius = (0.5 * sun.angle_deg).to_radians().max(1e-4);
    // A uniform disc of the light's power and angular radius.
    let radiance = sun.irradiance() / (2.0 * PI * (1.0 - radius.cos()));
    u.env_sun_direction = sun.to_light().extend(radius.cos()).to_array();
    u.env_sun_radiance = radiance.extend(part).to_array();
}
