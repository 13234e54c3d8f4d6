//! A procedural clear sky with a sun, generated in code. It is meant to have
//! one clear bright direction (what directional occlusion shows and SSAO
//! cannot) while staying smooth enough for a cosine-weighted Monte Carlo
//! reference to converge: the sun is a broad glow around a small soft disc.

use glam::{Vec2, Vec3};
use rayon::prelude::*;

use super::{HdrImage, equirect_to_dir};

/// Parameters of the procedural sky.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SkyParams {
    /// Height of the sun above the horizon, degrees in [-90, 90].
    pub sun_elevation_deg: f32,
    /// Compass direction of the sun, degrees: 0 towards -Z, 90 towards +X.
    pub sun_azimuth_deg: f32,
    /// Scale of the sun's glow and disc (1 = about as much irradiance on a
    /// surface facing the sun as from the whole blue sky).
    pub sun_strength: f32,
}

impl Default for SkyParams {
    fn default() -> Self {
        SkyParams {
            sun_elevation_deg: 30.0,
            sun_azimuth_deg: 120.0,
            sun_strength: 1.0,
        }
    }
}

const ZENITH: Vec3 = Vec3::new(0.20, 0.38, 0.85);
const HORIZON: Vec3 = Vec3::new(0.75, 0.82, 0.95);
const GROUND: Vec3 = Vec3::new(0.22, 0.20, 0.18);
const SUN_COLOR: Vec3 = Vec3::new(1.0, 0.93, 0.82);
/// Angular radius of the disc, degrees.
const SUN_DISC_DEG: f32 = 2.5;
/// Exponent of the cos^k glow around the sun.
const SUN_GLOW_EXPONENT: f32 = 24.0;

impl SkyParams {
    /// Unit vector towards the sun.
    pub fn sun_direction(&self) -> Vec3 {
        let (e, a) = (
            self.sun_elevation_deg.to_radians(),
            self.sun_azimuth_deg.to_radians(),
        );
        Vec3::new(e.cos() * a.sin(), e.sin(), -e.cos() * a.cos())
    }

    /// Radiance towards unit direction `d`.
    pub fn radiance(&self, d: Vec3) -> Vec3 {
        self.radiance_parts(d, true)
    }

    /// Radiance towards `d` without the sun's disc (its glow kept): the
    /// residual once the disc is a directional light (environment/sun.rs).
    pub fn radiance_without_disc(&self, d: Vec3) -> Vec3 {
        self.radiance_parts(d, false)
    }

    fn radiance_parts(&self, d: Vec3, with_disc: bool) -> Vec3 {
        // Sky gradient above the horizon, a dim ground below, blended over a
        // couple of degrees so the horizon does not alias.
        let up = d.y;
        let sky = HORIZON.lerp(ZENITH, up.max(0.0).sqrt());
        let blend = ((up + 0.03) / 0.06).clamp(0.0, 1.0);
        let base = GROUND.lerp(sky, blend);
        let cos_gamma = d.dot(self.sun_direction()).clamp(-1.0, 1.0);
        let glow = 12.0 * cos_gamma.max(0.0).powf(SUN_GLOW_EXPONENT);
        let gamma_deg = cos_gamma.acos().to_degrees();
        let disc = if with_disc {
            40.0 * (1.0 - ((gamma_deg - SUN_DISC_DEG) / 0.5).clamp(0.0, 1.0))
        } else {
            0.0
        };
        // The sun sets behind the ground like everything else.
        base + SUN_COLOR * ((glow + disc) * self.sun_strength * blend)
    }

    /// The sky as an equirectangular panorama.
    pub fn to_equirect(&self, width: u32, height: u32) -> HdrImage {
        let pixels = (0..width * height)
            .into_par_iter()
            .map(|i| {
                let (x, y) = (i % width, i / width);
                let uv = Vec2::new(
                    (x as f32 + 0.5) / width as f32,
                    (y as f32 + 0.5) / height as f32,
                );
                self.radiance(equirect_to_dir(uv)).to_array()
            })
            .collect();
        HdrImage::new(width, height, pixels)
    }

    pub fn validate(&self) -> Result<(), String> {
        if !(self.sun_elevation_deg.is_finite() && (-90.0..=90.0).contains(&self.sun_elevation_deg))
        {
            return Err(format!(
                "sky sun_elevation_deg = {} is outside [-90, 90]",
                self.sun_elevation_deg
            ));
        }
        if !self.sun_azimuth_deg.is_finite() {
            return Err("sky sun_azimuth_deg must be a finite number".into());
        }
        if !(self.sun_strength.is_finite() && self.sun_strength >= 0.0) {
            return Err(format!(
                "sky sun_strength = {} must be >= 0",
                self.sun_strength
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sun_is_the_brightest_direction() {
        let p = SkyParams::default();
        let sun = p.radiance(p.sun_direction()).x;
        assert!(sun > 10.0 * p.radiance(Vec3::Y).x);
        assert!(sun > 10.0 * p.radiance(-p.sun_direction()).x);
        let sd = p.sun_direction();
        assert!((sd.y - 0.5).abs() < 1e-5 && sd.x > 0.0);
    }

    #[test]
    fn ground_is_darker_than_sky() {
        let p = SkyParams::default();
        assert!(p.radiance(-Vec3::Y).length() < p.radiance(Vec3::Y).length());
    }
}
