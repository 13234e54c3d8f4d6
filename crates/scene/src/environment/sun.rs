//! The sun out of the environment (docs/design.md section 9.1): the bright
//! compact source of an environment is taken out of it and becomes a
//! shadowed directional light of the same direction, power and angular
//! size; what is left (the residual) lights the scene as before.
//!
//! - The procedural sky: its disc (radius 2.5°, fading out by 3°) becomes
//!   the light; its wide cos^24 glow stays in the residual, where the
//!   renderer's irradiance map and prefiltered lookups represent it (it
//!   spans tens of degrees, no sharp shadow comes from it).
//! - A panorama: its brightest texel, grown into the connected region of
//!   texels brighter than the geometric mean of that peak and the
//!   panorama's mean, is the sun when that region is compact (within
//!   [`MAX_SUN_RADIUS_DEG`] of the peak) and carries at least
//!   [`MIN_SUN_SHARE`] of the irradiance on a surface facing it. The region
//!   is filled with the mean of the texels bordering it.
//! - Uniform colours and cube faces have no sun taken out.
//!
//! Both splits conserve energy texel by texel: the light's power is the sum
//! of what was taken out, times each texel's solid angle.

use std::collections::VecDeque;
use std::f32::consts::PI;
use std::sync::Arc;

use glam::{Vec2, Vec3};

use super::{Environment, EnvironmentSource, HdrImage, SkyParams, equirect_to_dir};
use crate::DirectionalLight;

/// A region reaching farther than this from its peak is not a sun.
pub const MAX_SUN_RADIUS_DEG: f32 = 8.0;
/// Least share of the irradiance on a surface facing the sun that the
/// region must carry to be taken out.
pub const MIN_SUN_SHARE: f32 = 0.2;
/// The peak must be this many times the panorama's mean radiance.
const MIN_PEAK_OVER_MEAN: f32 = 50.0;

/// An environment with its sun taken out.
#[derive(Debug, Clone)]
pub struct SunSplit {
    /// The sun: `intensity * color` is its power ∫ L dω (unscaled by the
    /// environment's intensity), `angle_deg` the diameter of the disc of
    /// the same spread.
    pub light: DirectionalLight,
    /// The environment without it.
    pub residual: Environment,
}

fn luminance(c: Vec3) -> f32 {
    c.dot(Vec3::new(0.2126, 0.7152, 0.0722))
}

/// Solid angle of a texel of row `y` of an equirectangular image.
pub fn texel_solid_angle(width: u32, height: u32, y: u32) -> f32 {
    let theta = (y as f32 + 0.5) / height as f32 * PI;
    (2.0 * PI / width as f32) * (PI / height as f32) * theta.sin()
}

impl Environment {
    /// The environment's sun and its residual, or `None` when it has no sun
    /// to take out (see the module comment).
    pub fn split_sun(&self) -> Option<SunSplit> {
        let EnvironmentSource::Equirect(img) = &self.source else {
            return None;
        };
        let residual_img = match &self.sky {
            Some(sky) => sky_residual(sky, img.width, img.height),
            None => panorama_residual(img)?,
        };
        let light = light_from_difference(img, &residual_img)?;
        let residual = Environment {
            source: EnvironmentSource::Equirect(Arc::new(residual_img)),
            sky: None,
            intensity: self.intensity,
            description: format!("{} without its sun", self.description),
        };
        Some(SunSplit { light, residual })
    }
}

/// The procedural sky without its disc, texel for texel as
/// [`SkyParams::to_equirect`] makes it.
fn sky_residual(sky: &SkyParams, width: u32, height: u32) -> HdrImage {
    let pixels = (0..width * height)
        .map(|i| {
            let (x, y) = (i % width, i / width);
            let uv = Vec2::new(
                (x as f32 + 0.5) / width as f32,
                (y as f32 + 0.5) / height as f32,
            );
            sky.radiance_without_disc(equirect_to_dir(uv)).to_array()
        })
        .collect();
    HdrImage::new(width, height, pixels)
}

/// The panorama with its sun region filled, or `None` without a sun.
fn panorama_residual(img: &HdrImage) -> Option<HdrImage> {
    let (w, h) = (img.width, img.height);
    if w < 4 || h < 2 {
        return None;
    }
    let lum: Vec<f32> = img
        .pixels
        .iter()
        .map(|p| luminance(Vec3::from(*p)))
        .collect();
    let (peak_index, peak) =
        lum.iter().enumerate().fold(
            (0, f32::MIN),
            |best, (i, l)| if *l > best.1 { (i, *l) } else { best },
        );
    let mut total = 0.0f64;
    for y in 0..h {
        let dw = texel_solid_angle(w, h, y) as f64;
        for x in 0..w {
            total += lum[(y * w + x) as usize].max(0.0) as f64 * dw;
        }
    }
    let mean = (total / (4.0 * std::f64::consts::PI)) as f32;
    if !(peak.is_finite() && peak > 0.0 && peak > MIN_PEAK_OVER_MEAN * mean) {
        return None;
    }
    let threshold = (peak * mean.max(0.0)).sqrt();
    let dir_of = |i: usize| {
        let (x, y) = (i as u32 % w, i as u32 / w);
        equirect_to_dir(Vec2::new(
            (x as f32 + 0.5) / w as f32,
            (y as f32 + 0.5) / h as f32,
        ))
    };
    let peak_dir = dir_of(peak_index);
    let max_cos = MAX_SUN_RADIUS_DEG.to_radians().cos();
    // Flood fill over 4-neighbours (wrapping in u; across a pole, the row's
    // opposite texel) of the texels above the threshold.
    let mut inside = vec![false; lum.len()];
    let mut border = Vec::new();
    let mut queue = VecDeque::from([peak_index]);
    inside[peak_index] = true;
    while let Some(i) = queue.pop_front() {
        if dir_of(i).dot(peak_dir) < max_cos {
            return None;
        }
        let (x, y) = (i as u32 % w, i as u32 / w);
        let mut neighbours = vec![(x + 1) % w, (x + w - 1) % w]
            .into_iter()
            .map(|nx| y * w + nx)
            .collect::<Vec<_>>();
        let opposite = (x + w / 2) % w;
        neighbours.push(if y > 0 { (y - 1) * w + x } else { opposite });
        neighbours.push(if y + 1 < h {
            (y + 1) * w + x
        } else {
            (h - 1) * w + opposite
        });
        for n in neighbours {
            let n = n as usize;
            if inside[n] {
                continue;
            }
            if lum[n] > threshold {
                inside[n] = true;
                queue.push_back(n);
            } else {
                border.push(n);
            }
        }
    }
    border.sort_unstable();
    border.dedup();
    let border: Vec<usize> = border.into_iter().filter(|i| !inside[*i]).collect();
    let fill = border
        .iter()
        .map(|i| Vec3::from(img.pixels[*i]))
        .sum::<Vec3>()
        / border.len().max(1) as f32;
    let mut pixels = img.pixels.clone();
    for (i, p) in pixels.iter_mut().enumerate() {
        if inside[i] {
            // Never above the original, so nothing is added.
            *p = Vec3::from(*p).min(fill).max(Vec3::ZERO).to_array();
        }
    }
    let residual = HdrImage::new(w, h, pixels);
    // A sun only when it carries a sizeable share of the light on a surface
    // facing it.
    let mut sun = 0.0f64;
    let mut facing = 0.0f64;
    for y in 0..h {
        let dw = texel_solid_angle(w, h, y) as f64;
        for x in 0..w {
            let i = (y * w + x) as usize;
            let cos = dir_of(i).dot(peak_dir).max(0.0) as f64;
            facing += lum[i].max(0.0) as f64 * cos * dw;
            if inside[i] {
                let taken = luminance(Vec3::from(img.pixels[i]) - Vec3::from(residual.pixels[i]));
                sun += taken as f64 * cos * dw;
            }
        }
    }
    (sun >= MIN_SUN_SHARE as f64 * facing).then_some(residual)
}

/// The directional light carrying `original - residual`: its power the sum
/// of the difference times solid angle, its direction the difference's
/// luminance-weighted mean direction, its angular radius from the
/// difference's spread about it (a uniform disc of radius ρ has a mean
/// squared angle ρ²/2).
fn light_from_difference(original: &HdrImage, residual: &HdrImage) -> Option<DirectionalLight> {
    let (w, h) = (original.width, original.height);
    let mut power = Vec3::ZERO;
    let mut weighted = Vec3::ZERO;
    let mut taken = Vec::new();
    for y in 0..h {
        let dw = texel_solid_angle(w, h, y);
        for x in 0..w {
            let i = (y * w + x) as usize;
            let d = Vec3::from(original.pixels[i]) - Vec3::from(residual.pixels[i]);
            if d.max_element() <= 0.0 {
                continue;
            }
            let dir = equirect_to_dir(Vec2::new(
                (x as f32 + 0.5) / w as f32,
                (y as f32 + 0.5) / h as f32,
            ));
            power += d * dw;
            let l = luminance(d) * dw;
            weighted += dir * l;
            taken.push((dir, l));
        }
    }
    let to_sun = weighted.try_normalize()?;
    let weight: f32 = taken.iter().map(|t| t.1).sum();
    if !(weight > 0.0 && power.max_element() > 0.0) {
        return None;
    }
    let mean_sq: f32 = taken
        .iter()
        .map(|(d, l)| d.dot(to_sun).clamp(-1.0, 1.0).acos().powi(2) * l)
        .sum::<f32>()
        / weight;
    let radius = (2.0 * mean_sq).sqrt();
    let intensity = power.max_element();
    Some(DirectionalLight {
        direction: -to_sun,
        color: power / intensity,
        intensity,
        angle_deg: 2.0 * radius.to_degrees(),
        shadows: true,
    })
}

/// The renderer's cosine term of a directional light at unit normal `n`:
/// its power times the mean cosine over its disc, (1 + cos β)/2 · cos θ.
pub fn sun_cosine_term(light: &DirectionalLight, n: Vec3) -> Vec3 {
    let half = (0.5 * light.angle_deg).to_radians();
    light.color * light.intensity * (0.5 * (1.0 + half.cos())) * n.dot(light.to_light()).max(0.0)
}

/// Irradiance at unit normal `n` from an equirectangular image, one term
/// per texel (the quadrature the tests compare both sides of a split by).
pub fn equirect_irradiance(img: &HdrImage, n: Vec3) -> Vec3 {
    let (w, h) = (img.width, img.height);
    let mut e = Vec3::ZERO;
    for y in 0..h {
        let dw = texel_solid_angle(w, h, y);
        for x in 0..w {
            let dir = equirect_to_dir(Vec2::new(
                (x as f32 + 0.5) / w as f32,
                (y as f32 + 0.5) / h as f32,
            ));
            let c = dir.dot(n);
            if c > 0.0 {
                e += img.texel(x, y) * (c * dw);
            }
        }
    }
    e
}

/// Direction of a panorama texel (x, y).
pub fn texel_direction(width: u32, height: u32, x: u32, y: u32) -> Vec3 {
    equirect_to_dir(Vec2::new(
        (x as f32 + 0.5) / width as f32,
        (y as f32 + 0.5) / height as f32,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Quat;

    /// 64 unit normals spread over the sphere (a Fibonacci lattice).
    fn normals() -> Vec<Vec3> {
        let golden = PI * (3.0 - 5f32.sqrt());
        (0..64)
            .map(|i| {
                let y = 1.0 - (i as f32 + 0.5) / 32.0;
                let r = (1.0 - y * y).sqrt();
                let phi = golden * i as f32;
                Vec3::new(r * phi.cos(), y, r * phi.sin())
            })
            .collect()
    }

    fn image(env: &Environment) -> &HdrImage {
        match &env.source {
            EnvironmentSource::Equirect(img) => img,
            _ => panic!("not a panorama"),
        }
    }

    /// Residual irradiance + the sun's cosine term = the original's, both
    /// sides summed over the same texels, within 1 %.
    fn assert_energy_kept(original: &Environment, split: &SunSplit) {
        let (orig, res) = (image(original), image(&split.residual));
        for n in normals() {
            let before = equirect_irradiance(orig, n);
            let after = equirect_irradiance(res, n) + sun_cosine_term(&split.light, n);
            let err = ((after - before).abs() / before.max(Vec3::splat(1e-6))).max_element();
            assert!(err < 0.01, "n = {n}: {after} vs {before} ({err})");
        }
    }

    #[test]
    fn the_sky_split_keeps_the_energy_and_the_glow() {
        for elevation in [30.0, 8.0] {
            let sky = SkyParams {
                sun_elevation_deg: elevation,
                sun_azimuth_deg: 120.0,
                sun_strength: 2.0,
            };
            let env = Environment::sky(sky);
            let split = env.split_sun().expect("the sky has a sun");
            assert_energy_kept(&env, &split);
            let to_sun = split.light.to_light();
            assert!(
                to_sun.angle_between(sky.sun_direction()).to_degrees() < 0.2,
                "{to_sun} vs {}",
                sky.sun_direction()
            );
            // The disc's diameter (2 × 2.5° to 2 × 3°), not the glow's.
            assert!(
                (4.5..6.5).contains(&split.light.angle_deg),
                "{}",
                split.light.angle_deg
            );
            // The glow is left: the residual just beside the disc is still
            // well above the sky away from the sun.
            let beside = Quat::from_axis_angle(Vec3::Y, 5f32.to_radians()) * to_sun;
            let res = &split.residual;
            assert!(res.radiance(beside).x > 3.0 * res.radiance(-to_sun).x);
            assert!(res.radiance(to_sun).x < 0.5 * env.radiance(to_sun).x);
        }
    }

    /// A smooth background and a uniform disc of angular radius `radius`
    /// and power `power` towards `to_sun`, each texel's coverage from 4 x 4
    /// samples.
    fn sun_panorama(to_sun: Vec3, radius: f32, power: f32) -> HdrImage {
        let (w, h) = (1024, 512);
        let disc = power / (2.0 * PI * (1.0 - radius.cos()));
        let cos_r = radius.cos();
        let mut pixels = Vec::new();
        for y in 0..h {
            for x in 0..w {
                let d = texel_direction(w, h, x, y);
                let background = Vec3::new(0.4, 0.5, 0.6) * (1.0 + 0.5 * d.y) + 0.1 * d.x;
                let mut covered = 0.0;
                for s in 0..16 {
                    let uv = Vec2::new(
                        (x as f32 + (s % 4) as f32 / 4.0 + 0.125) / w as f32,
                        (y as f32 + (s / 4) as f32 / 4.0 + 0.125) / h as f32,
                    );
                    if equirect_to_dir(uv).dot(to_sun) > cos_r {
                        covered += 1.0 / 16.0;
                    }
                }
                pixels.push((background + Vec3::new(1.0, 0.9, 0.7) * disc * covered).to_array());
            }
        }
        HdrImage::new(w, h, pixels)
    }

    fn panorama(img: HdrImage) -> Environment {
        Environment {
            source: EnvironmentSource::Equirect(Arc::new(img)),
            sky: None,
            intensity: 1.0,
            description: "test".into(),
        }
    }

    #[test]
    fn a_compact_sun_in_a_panorama_is_found_with_its_direction_power_and_size() {
        let to_sun = Vec3::new(-0.5, 0.45, 0.6).normalize();
        // At the terminator a disc's cosine term differs from a directional
        // light's by about its radius times its power: 1° keeps that in 1 %.
        let radius = 1f32.to_radians();
        let power = 4.0;
        let env = panorama(sun_panorama(to_sun, radius, power));
        let split = env.split_sun().expect("a sun");
        assert_energy_kept(&env, &split);
        let l = split.light;
        let angle = l.to_light().angle_between(to_sun).to_degrees();
        assert!(angle < 0.1, "direction off by {angle} deg");
        let got = l.color * l.intensity;
        let want = Vec3::new(1.0, 0.9, 0.7) * power;
        let err = ((got - want).abs() / want).max_element();
        assert!(err < 0.02, "power {got} vs {want}");
        assert!((l.angle_deg - 2.0).abs() < 0.15, "diameter {}", l.angle_deg);
    }

    #[test]
    fn a_panorama_without_a_compact_bright_region_keeps_its_light() {
        // No sun at all.
        let env = panorama(sun_panorama(Vec3::Y, 0.0, 0.0));
        assert!(env.split_sun().is_none());
        // A bright patch 30° across is not compact.
        let env = panorama(sun_panorama(Vec3::X, 15f32.to_radians(), 40.0));
        assert!(env.split_sun().is_none());
        // A faint sun carries too small a share.
        let env = panorama(sun_panorama(Vec3::X, 0.5f32.to_radians(), 0.05));
        assert!(env.split_sun().is_none());
        // Uniform colours and cube faces have none to take out.
        assert!(Environment::uniform(Vec3::ONE).split_sun().is_none());
    }
}
