//! Sampling the scene's lights as the reference sees them.
//!
//! A point light of radius R > 0 is a sphere; seen from a receiver P it
//! covers a disc of radius R around its centre, facing P. A sample is a
//! point drawn uniformly by area on that disc, carrying the light's whole
//! radiant intensity: the average over samples of I·cos θ·V/d² is the
//! sphere's irradiance with the fraction of its disc that P sees (exact as
//! R/d → 0, where the disc is the sphere's silhouette). A directional light
//! of angular diameter α is a cone of directions of half-angle α/2 around
//! the direction towards it, sampled uniformly by solid angle, each sample
//! carrying the whole irradiance E. Radius 0 and angle 0 are the point and
//! the single direction.

use std::f32::consts::TAU;

use glam::Vec3;
use ssdo_scene::{DirectionalLight, PointLight, Scene};

use crate::sampling::Frame;

/// One point of a light seen from a receiver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LightSample {
    /// Unit direction from the receiver towards the sample.
    pub direction: Vec3,
    /// Distance to the sample (infinite for a directional light).
    pub distance: f32,
    /// Irradiance the sample brings to a surface facing it.
    pub irradiance: Vec3,
}

/// A sample of a point light seen from `p`, from two uniform numbers;
/// `None` where `p` is at the sample itself.
pub fn sample_point(light: &PointLight, p: Vec3, u: [f32; 2]) -> Option<LightSample> {
    let mut target = light.position;
    if light.radius > 0.0 {
        let axis = (p - light.position).normalize_or_zero();
        if axis != Vec3::ZERO {
            let frame = Frame::from_normal(axis);
            let r = light.radius * u[0].sqrt();
            let (s, c) = (TAU * u[1]).sin_cos();
            target += frame.t * (r * c) + frame.b * (r * s);
        }
    }
    let to = target - p;
    let d2 = to.length_squared();
    if !(d2.is_finite() && d2 > 0.0) {
        return None;
    }
    let distance = d2.sqrt();
    Some(LightSample {
        direction: to / distance,
        distance,
        irradiance: light.radiant_intensity() / d2,
    })
}

/// A sample of a directional light, from two uniform numbers.
pub fn sample_directional(light: &DirectionalLight, u: [f32; 2]) -> LightSample {
    let axis = light.to_light();
    let half = (0.5 * light.angle_deg).to_radians();
    let direction = if half > 0.0 {
        let cos_z = 1.0 - u[0] * (1.0 - half.cos());
        let sin_z = (1.0 - cos_z * cos_z).max(0.0).sqrt();
        let (s, c) = (TAU * u[1]).sin_cos();
        Frame::from_normal(axis)
            .to_world(Vec3::new(sin_z * c, sin_z * s, cos_z))
            .normalize()
    } else {
        axis
    };
    LightSample {
        direction,
        distance: f32::INFINITY,
        irradiance: light.irradiance(),
    }
}

/// Whether some light of the scene has a size (radius or angle), so that
/// shading it takes more than one sample.
pub fn has_area_lights(scene: &Scene) -> bool {
    scene.lights.iter().any(|l| l.radius > 0.0)
        || scene.directional_lights.iter().any(|l| l.angle_deg > 0.0)
}

/// Samples per light of the `light` term for a light with a size: an 8 × 8
/// stratified grid, shifted per pixel.
pub const AREA_SAMPLES_SIDE: usize = 8;

/// The `k`-th point of the stratified grid shifted by `offset`, wrapped.
pub fn stratified(k: usize, offset: [f32; 2]) -> [f32; 2] {
    let n = AREA_SAMPLES_SIDE;
    let cell = |i: usize, o: f32| ((i as f32 + 0.5) / n as f32 + o).fract();
    [cell(k % n, offset[0]), cell(k / n, offset[1])]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_disc_sample_lies_on_the_disc_facing_the_receiver() {
        let mut l = PointLight::new(Vec3::new(0.0, 3.0, 0.0), Vec3::ONE, 2.0);
        l.radius = 0.5;
        let p = Vec3::new(1.0, 0.0, 0.5);
        for k in 0..64 {
            let s = sample_point(&l, p, stratified(k, [0.3, 0.7])).unwrap();
            let q = p + s.direction * s.distance;
            let off = q - l.position;
            assert!(off.length() <= 0.5 + 1e-5);
            assert!(off.dot((p - l.position).normalize()).abs() < 1e-5);
        }
    }

    #[test]
    fn cone_samples_stay_within_half_the_angle() {
        let mut l = DirectionalLight::new(Vec3::new(0.2, -1.0, 0.1), Vec3::ONE, 1.0);
        l.angle_deg = 4.0;
        let limit = 2.0f32.to_radians().cos() - 1e-6;
        let mut mean = Vec3::ZERO;
        for k in 0..64 {
            let s = sample_directional(&l, stratified(k, [0.1, 0.9]));
            assert!(s.direction.dot(l.to_light()) >= limit);
            mean += s.direction;
        }
        assert!(mean.normalize().dot(l.to_light()) > 0.99999);
    }
}
