//! The sun out of the environment on the renderer's side (docs/design.md
//! section 9.1): with `sun = auto` the environment is split
//! ([`ssdo_scene::environment::sun`]); the residual is what gets uploaded
//! (cube, SH, sample map: SSDO, SSAO and `none` see it alone), and the sun
//! becomes the last directional light of the shadow maps. The lighting pass
//! writes its shadowed diffuse light (× albedo / π × `environment_intensity`)
//! to its own target, which composite adds to `direct` after the blur; the
//! sky pass draws its disc over the residual, so the sky shows the original.

use std::borrow::Cow;
use std::f32::consts::PI;

use ssdo_scene::{DirectionalLight, Environment};

use crate::settings::SunMode;
use crate::uniforms::FrameUniforms;

/// The environment the renderer uploads, and its sun if one was taken out.
pub fn split(env: &Environment, mode: SunMode) -> (Cow<'_, Environment>, Option<DirectionalLight>) {
    if mode == SunMode::Off {
        return (Cow::Borrowed(env), None);
    }
    match env.split_sun() {
        Some(split) => (Cow::Owned(split.residual), Some(split.light)),
        None => (Cow::Borrowed(env), None),
    }
}

/// Writes `sun`'s fields of the frame uniforms (left zero without one).
pub fn write_uniforms(u: &mut FrameUniforms, sun: Option<&DirectionalLight>) {
    let Some(sun) = sun else {
        return;
    };
    let radius = (0.5 * sun.angle_deg).to_radians().max(1e-4);
    // A uniform disc of the light's power and angular radius.
    let radiance = sun.irradiance() / (2.0 * PI * (1.0 - radius.cos()));
    u.env_sun_direction = sun.to_light().extend(radius.cos()).to_array();
    u.env_sun_radiance = radiance.extend(1.0).to_array();
}
