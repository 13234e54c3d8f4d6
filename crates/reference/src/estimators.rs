//! The Monte Carlo estimators of the quantities SSDO approximates, for one
//! primary ray.
//!
//! Per pixel: one primary ray; `light` evaluated once (no sampling); then
//! `spp` samples. Each sample traces one cosine-distributed ray from P
//! (density p_c = cos θ / π) that serves both sampled terms, and, where the
//! environment has a sampling distribution ([`Sampling::CosineAndEnvironment`]
//! and a non-uniform environment), one ray towards a direction drawn from
//! the environment's luminance (density p_e, see [`crate::env_sampling`]).
//!
//! `direct`, (ρ/π)∫ L_env(ω)·V(P, ω)·cos θ dω, combines the two directions
//! by multiple importance sampling with the balance heuristic,
//! w_c = p_c/(p_c + p_e) and w_e = p_e/(p_c + p_e), both densities evaluated
//! at the same direction (p_e by [`EnvironmentDistribution::pdf`], the
//! texel containing it), so the weights of every direction sum to one and
//! the estimate stays unbiased. Each ray then contributes f/(p_c + p_e)
//! with f = (ρ/π)·L_env·V·cos θ:
//! - the cosine ray escapes (no hit within the visibility range):
//!   w_c·ρ·L_env(ω_c); it hits something: 0;
//! - the environment ray lies above both the geometric and the shading
//!   surface and nothing blocks it within the range (an any-hit query):
//!   (ρ/π)·L_env(ω_e)·cos θ_e/(p_c + p_e); otherwise 0.
//!
//! The cosine strategy covers the whole hemisphere, so texels the
//! environment never samples (p_e = 0: dark, or bright only through the
//! bilinear lookup's spill) are still reached, with w_c = 1. The power
//! heuristic (β = 2) did slightly worse on the default scene, where
//! occlusion often defeats the environment strategy.
//!
//! Where the environment has no distribution, w_c = 1 and there is no
//! environment ray: the cosine-only estimator, ρ·L_env(ω_c) per sample,
//! exactly as with [`Sampling::Cosine`].
//!
//! `indirect` uses the cosine ray alone: where it hits Q within the range,
//! ρ·L_o(Q) with L_o(Q) = ρ_Q/π·(E_lights(Q) + E_env(Q)), the lights'
//! irradiance with shadow rays and the environment's irradiance
//! ∫ L_env·V·cos θ dω at Q estimated as at P, from one cosine ray and one
//! environment ray at Q under the same weights: π·w_c·L_env·V and
//! L_env·V·cos θ/(p_c + p_e). (Choosing one of the two per sample, one-sample
//! MIS, saves a ray at Q but was noisier per unit of time.)
//!
//! Every sample draws the same count of uniform numbers whatever happens to
//! it, so that renders differing only in visibility or radius use the same
//! directions: 4 without a distribution (the cosine directions at P and Q)
//! and 12 with one (then also 4 for each environment direction), and in a
//! scene with lights of some size 2 more per sample (the senders' light
//! sample) and 2 per pixel (the shift of the `light` term's grid, see
//! [`crate::lights`]).
//!
//! A direction below the geometric surface (a shading normal tilted away
//! from the face) is blocked by the surface itself: both samples are 0. The
//! same rule makes a light below the geometric surface cast no light.

use std::f32::consts::PI;

use glam::Vec3;
use ssdo_scene::Scene;

use crate::env_sampling::EnvironmentDistribution;
use crate::lights::{self, LightSample};
use crate::sampling::{Pcg32, cosine_direction};
use crate::stats::Accumulator;
use crate::tracer::{Surface, Tracer};
use crate::{ReferenceSettings, Sampling, Visibility};

/// Multiple importance sampling weight of a cosine-distributed direction of
/// density `pc` where the environment distribution has density `pe`: the
/// balance heuristic; 1 where the environment cannot sample it.
fn cosine_weight(pc: f32, pe: f32) -> f32 {
    if pe > 0.0 { pc / (pc + pe) } else { 1.0 }
}

/// w_e/p_e for an environment direction of density `pe` where the cosine
/// density is `pc` > 0: 1/(p_c + p_e), the factor of L·V·cos θ in the
/// environment sample. Zero for a zero density.
fn environment_factor(pc: f32, pe: f32) -> f32 {
    if pe > 0.0 { 1.0 / (pc + pe) } else { 0.0 }
}

/// Variances of a pixel's means, per channel (NaN with one sample).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TermVariances {
    pub direct: Vec3,
    pub indirect: Vec3,
    pub final_: Vec3,
}

/// Everything the reference knows about one pixel.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PixelEstimate {
    /// Whether the primary ray hit geometry (otherwise: sky).
    pub geometry: bool,
    pub light: Vec3,
    pub direct: Vec3,
    pub indirect: Vec3,
    /// light + direct + indirect on geometry, the environment on sky.
    pub final_: Vec3,
    /// Variance of each estimate (of the mean over the pixel's samples).
    pub variance: TermVariances,
}

/// The per-thread state of shading: the scene, the settings in effect, the
/// environment distribution in use and a count of the rays traced (added to
/// the tracer's total by the caller).
pub(crate) struct Shader<'a> {
    pub tracer: &'a Tracer,
    pub scene: &'a Scene,
    pub settings: &'a ReferenceSettings,
    /// `None`: cosine-distributed directions only.
    distribution: Option<&'a EnvironmentDistribution>,
    pub rays: u64,
}

impl<'a> Shader<'a> {
    pub fn new(tracer: &'a Tracer, scene: &'a Scene, settings: &'a ReferenceSettings) -> Self {
        let distribution = match settings.sampling {
            Sampling::Cosine => None,
            Sampling::CosineAndEnvironment => tracer.environment_distribution(),
        };
        Shader {
            tracer,
            scene,
            settings,
            distribution,
            rays: 0,
        }
    }

    /// The MIS weight of the cosine-distributed direction `w` at `s`.
    fn cosine_weight(&self, s: &Surface, w: Vec3) -> f32 {
        match self.distribution {
            None => 1.0,
            Some(d) => cosine_weight(w.dot(s.shading_normal).max(0.0) / PI, d.pdf(w)),
        }
    }

    /// The environment half of the MIS estimate of ∫ L_env·V·cos θ dω at a
    /// surface, for the direction the distribution draws from `u`: with the
    /// visibility in effect, L_env·V·cos θ/(p_c + p_e). Zero without a
    /// distribution, and for a direction below either surface.
    fn environment_sample(&mut self, s: &Surface, u: [f32; 4]) -> Vec3 {
        let Some(distribution) = self.distribution else {
            return Vec3::ZERO;
        };
        let (w, pe) = distribution.sample(u);
        let cos = w.dot(s.shading_normal);
        if pe <= 0.0 || cos <= 0.0 || w.dot(s.geometric_normal) <= 0.0 {
            return Vec3::ZERO;
        }
        self.rays += 1;
        if self
            .tracer
            .any(self.tracer.offset_origin(s, w), w, self.range())
        {
            return Vec3::ZERO;
        }
        self.environment(w) * (cos * environment_factor(cos / PI, pe))
    }

    /// Environment radiance with the intensity in effect.
    fn environment(&self, dir: Vec3) -> Vec3 {
        self.scene.environment.radiance(dir) * self.settings.environment_intensity
    }

    /// How far a hit may be and still count as occluding (or sending).
    fn range(&self) -> f32 {
        match self.settings.visibility {
            Visibility::Near => self.settings.radius,
            Visibility::Full => f32::INFINITY,
        }
    }

    /// Irradiance from one light sample at a surface, with a shadow ray, and
    /// the unit direction to the sample; `None` when it casts no light there.
    fn lit_by(&mut self, s: &Surface, sample: Option<LightSample>) -> Option<(Vec3, Vec3)> {
        let sample = sample?;
        let l = sample.direction;
        let cos = s.shading_normal.dot(l);
        if cos <= 0.0 || s.geometric_normal.dot(l) <= 0.0 {
            return None;
        }
        let origin = self.tracer.offset_origin(s, l);
        self.rays += 1;
        let blocked = if sample.distance.is_finite() {
            let to_light = s.position + l * sample.distance - origin;
            let dist = to_light.length();
            let t_max = dist - self.tracer.epsilon();
            t_max > 0.0 && self.tracer.any(origin, to_light / dist, t_max)
        } else {
            self.tracer.any(origin, l, f32::INFINITY)
        };
        if blocked {
            return None;
        }
        Some((sample.irradiance * (cos * self.settings.light_intensity), l))
    }

    /// The sample of the scene's `k`-th light (point lights, then
    /// directional ones) seen from `s`, from two uniform numbers.
    fn light_sample(&self, s: &Surface, k: usize, u: [f32; 2]) -> Option<LightSample> {
        let points = &self.scene.lights;
        match points.get(k) {
            Some(l) => lights::sample_point(l, s.position, u),
            None => Some(lights::sample_directional(
                &self.scene.directional_lights[k - points.len()],
                u,
            )),
        }
    }

    /// Whether the scene's `k`-th light has a size (takes several samples).
    fn has_size(&self, k: usize) -> bool {
        let points = &self.scene.lights;
        match points.get(k) {
            Some(l) => l.radius > 0.0,
            None => self.scene.directional_lights[k - points.len()].angle_deg > 0.0,
        }
    }

    fn light_count(&self) -> usize {
        self.scene.lights.len() + self.scene.directional_lights.len()
    }

    /// The `light` term at a surface seen along `view` (unit, towards the
    /// eye): energy-normalised Blinn-Phong from every light, shadowed. A
    /// light with a size is the mean of [`lights::AREA_SAMPLES_SIDE`]²
    /// stratified samples shifted by `offset`; a point or a single
    /// direction is one.
    pub fn light_term(&mut self, s: &Surface, view: Vec3, offset: [f32; 2]) -> Vec3 {
        let albedo = s.albedo();
        let ks = s.material.specular;
        let shininess = s.material.shininess;
        let mut sum = Vec3::ZERO;
        for k in 0..self.light_count() {
            let n = if self.has_size(k) {
                lights::AREA_SAMPLES_SIDE * lights::AREA_SAMPLES_SIDE
            } else {
                1
            };
            let mut light = Vec3::ZERO;
            for j in 0..n {
                let sample = self.light_sample(s, k, lights::stratified(j, offset));
                let Some((e, l)) = self.lit_by(s, sample) else {
                    continue;
                };
                let h = (l + view).normalize_or_zero();
                let spec = ks * (shininess + 8.0) / (8.0 * PI)
                    * s.shading_normal.dot(h).max(0.0).powf(shininess);
                light += (albedo / PI + Vec3::splat(spec)) * e;
            }
            sum += light / n as f32;
        }
        sum
    }

    /// Irradiance from every light at a surface, shadowed: one sample of
    /// each, drawn from `u`.
    fn light_irradiance(&mut self, s: &Surface, u: [f32; 2]) -> Vec3 {
        let mut e = Vec3::ZERO;
        for k in 0..self.light_count() {
            let sample = self.light_sample(s, k, u);
            if let Some((irradiance, _)) = self.lit_by(s, sample) {
                e += irradiance;
            }
        }
        e
    }

    /// Estimate of the environment irradiance at a surface, with the
    /// visibility in effect: π·w_c·L_env(ω)·V for the cosine-distributed ω
    /// that `u_cosine` picks, plus the environment sample `u_environment`
    /// picks (nothing without a distribution).
    fn environment_irradiance(
        &mut self,
        s: &Surface,
        u_cosine: [f32; 2],
        u_environment: [f32; 4],
    ) -> Vec3 {
        let from_environment = self.environment_sample(s, u_environment);
        let w = cosine_direction(s.shading_normal, u_cosine);
        if w.dot(s.geometric_normal) <= 0.0 {
            return from_environment;
        }
        self.rays += 1;
        if self
            .tracer
            .any(self.tracer.offset_origin(s, w), w, self.range())
        {
            return from_environment;
        }
        self.environment(w) * (PI * self.cosine_weight(s, w)) + from_environment
    }

    /// Outgoing diffuse radiance of a sender: ρ_Q/π·(E_lights + E_env).
    fn sender_radiance(
        &mut self,
        q: &Surface,
        u_cosine: [f32; 2],
        u_env: [f32; 4],
        u_light: [f32; 2],
    ) -> Vec3 {
        let e = self.light_irradiance(q, u_light) + self.environment_irradiance(q, u_cosine, u_env);
        q.albedo() / PI * e
    }

    /// Shades a primary ray: `t_min` is where the view starts (the camera's
    /// near plane), `rng` the pixel's generator.
    pub fn shade(&mut self, origin: Vec3, dir: Vec3, t_min: f32, rng: &mut Pcg32) -> PixelEstimate {
        self.rays += 1;
        let Some(hit) = self.tracer.closest(origin, dir, t_min, f32::INFINITY) else {
            return PixelEstimate {
                final_: self.environment(dir),
                ..PixelEstimate::default()
            };
        };
        let p = self.tracer.surface(&hit, dir);
        let albedo = p.albedo();
        // The shift of the area lights' sample grid: drawn only in scenes
        // that have such lights, the same count for every pixel.
        let area_lights = lights::has_area_lights(self.scene);
        let offset = if area_lights {
            [rng.next_f32(), rng.next_f32()]
        } else {
            [0.5; 2]
        };
        let light = self.light_term(&p, -dir, offset);

        let spp = self.settings.spp;
        let range = self.range();
        let (mut direct, mut indirect, mut both) = (
            Accumulator::default(),
            Accumulator::default(),
            Accumulator::default(),
        );
        // A fixed count of numbers per sample whatever happens to it, so that
        // renders differing only in visibility or radius use the same
        // directions: the cosine directions at P and Q, then (with a
        // distribution) the environment directions at P and Q.
        let count = if self.distribution.is_some() { 12 } else { 4 };
        let mut u = [0.0f32; 12];
        for _ in 0..spp {
            for x in &mut u[..count] {
                *x = rng.next_f32();
            }
            // The senders' light sample, after the others so that scenes
            // without area lights keep their sequences.
            let u_light = if area_lights {
                [rng.next_f32(), rng.next_f32()]
            } else {
                [0.5; 2]
            };
            let [c0, c1, c2, c3, e @ ..] = u;
            let [p0, p1, p2, p3, q0, q1, q2, q3] = e;
            let w = cosine_direction(p.shading_normal, [c0, c1]);
            let (mut d, i) = if w.dot(p.geometric_normal) <= 0.0 {
                (Vec3::ZERO, Vec3::ZERO)
            } else {
                self.rays += 1;
                let o = self.tracer.offset_origin(&p, w);
                match self.tracer.closest(o, w, 0.0, range) {
                    None => (
                        albedo * self.environment(w) * self.cosine_weight(&p, w),
                        Vec3::ZERO,
                    ),
                    Some(h) => {
                        let q = self.tracer.surface(&h, w);
                        let l_o = self.sender_radiance(&q, [c2, c3], [q0, q1, q2, q3], u_light);
                        (Vec3::ZERO, albedo * l_o)
                    }
                }
            };
            d += albedo / PI * self.environment_sample(&p, [p0, p1, p2, p3]);
            direct.add(d);
            indirect.add(i);
            both.add(d + i);
        }
        let (direct_mean, indirect_mean) = (direct.mean(spp), indirect.mean(spp));
        PixelEstimate {
            geometry: true,
            light,
            direct: direct_mean,
            indirect: indirect_mean,
            final_: light + direct_mean + indirect_mean,
            variance: TermVariances {
                direct: direct.variance_of_mean(spp),
                indirect: indirect.variance_of_mean(spp),
                final_: both.variance_of_mean(spp),
            },
        }
    }
}
