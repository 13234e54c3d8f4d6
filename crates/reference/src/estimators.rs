//! The Monte Carlo estimators of the quantities SSDO approximates, for one
//! primary ray. All directions are cosine-distributed (pdf cos θ / π), so a
//! sample of (ρ/π)∫ X(ω) cos θ dω is simply ρ·X(ω).
//!
//! Per pixel: one primary ray; `light` evaluated once (no sampling); then
//! `spp` samples, each one cosine-distributed ray from P that serves both
//! sampled terms:
//! - it escapes (no hit within the visibility range): a `direct` sample
//!   ρ·L_env(ω) and an `indirect` sample 0;
//! - it hits Q within the range: a `direct` sample 0 and an `indirect` sample
//!   ρ·L_o(Q), with L_o(Q) = ρ_Q/π·(E_lights(Q) + E_env(Q)), the lights'
//!   irradiance with shadow rays and the environment's irradiance from one
//!   cosine-distributed ray at Q (π·L_env(ω')·V).
//!
//! A direction below the geometric surface (a shading normal tilted away
//! from the face) is blocked by the surface itself: both samples are 0. The
//! same rule makes a light below the geometric surface cast no light.

use std::f32::consts::PI;

use glam::Vec3;
use ssdo_scene::{PointLight, Scene};

use crate::sampling::{Pcg32, cosine_direction};
use crate::stats::Accumulator;
use crate::tracer::{Surface, Tracer};
use crate::{ReferenceSettings, Visibility};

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

/// The per-thread state of shading: the scene, the settings in effect and a
/// count of the rays traced (added to the tracer's total by the caller).
pub(crate) struct Shader<'a> {
    pub tracer: &'a Tracer,
    pub scene: &'a Scene,
    pub settings: &'a ReferenceSettings,
    pub rays: u64,
}

impl<'a> Shader<'a> {
    pub fn new(tracer: &'a Tracer, scene: &'a Scene, settings: &'a ReferenceSettings) -> Self {
        Shader {
            tracer,
            scene,
            settings,
            rays: 0,
        }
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

    /// Irradiance from one point light at a surface, with a shadow ray, and
    /// the unit direction to the light; `None` when it casts no light there.
    fn point_light(&mut self, s: &Surface, light: &PointLight) -> Option<(Vec3, Vec3)> {
        let to_light = light.position - s.position;
        let d2 = to_light.length_squared();
        if d2.is_nan() || d2 <= 0.0 {
            return None;
        }
        let l = to_light / d2.sqrt();
        let cos = s.shading_normal.dot(l);
        if cos <= 0.0 || s.geometric_normal.dot(l) <= 0.0 {
            return None;
        }
        let origin = self.tracer.offset_origin(s, l);
        let to_light = light.position - origin;
        let dist = to_light.length();
        self.rays += 1;
        let t_max = dist - self.tracer.epsilon();
        if t_max > 0.0 && self.tracer.any(origin, to_light / dist, t_max) {
            return None;
        }
        let intensity = light.radiant_intensity() * self.settings.light_intensity;
        Some((intensity * (cos / d2), l))
    }

    /// The `light` term at a surface seen along `view` (unit, towards the
    /// eye): energy-normalised Blinn-Phong from every point light, shadowed.
    pub fn light_term(&mut self, s: &Surface, view: Vec3) -> Vec3 {
        let albedo = s.albedo();
        let ks = s.material.specular;
        let shininess = s.material.shininess;
        let mut sum = Vec3::ZERO;
        for light in &self.scene.lights {
            let Some((e, l)) = self.point_light(s, light) else {
                continue;
            };
            let h = (l + view).normalize_or_zero();
            let spec = ks * (shininess + 8.0) / (8.0 * PI)
                * s.shading_normal.dot(h).max(0.0).powf(shininess);
            sum += (albedo / PI + Vec3::splat(spec)) * e;
        }
        sum
    }

    /// Point-light irradiance at a surface, shadowed.
    fn light_irradiance(&mut self, s: &Surface) -> Vec3 {
        let mut e = Vec3::ZERO;
        for light in &self.scene.lights {
            if let Some((irradiance, _)) = self.point_light(s, light) {
                e += irradiance;
            }
        }
        e
    }

    /// One-sample estimate of the environment irradiance at a surface, with
    /// the visibility in effect: π·L_env(ω)·V for the cosine-distributed ω
    /// that `u` (two uniform numbers) picks.
    fn environment_irradiance(&mut self, s: &Surface, u: [f32; 2]) -> Vec3 {
        let w = cosine_direction(s.shading_normal, u);
        if w.dot(s.geometric_normal) <= 0.0 {
            return Vec3::ZERO;
        }
        self.rays += 1;
        if self
            .tracer
            .any(self.tracer.offset_origin(s, w), w, self.range())
        {
            return Vec3::ZERO;
        }
        self.environment(w) * PI
    }

    /// Outgoing diffuse radiance of a sender: ρ_Q/π·(E_lights + E_env).
    fn sender_radiance(&mut self, q: &Surface, u: [f32; 2]) -> Vec3 {
        let e = self.light_irradiance(q) + self.environment_irradiance(q, u);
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
        let light = self.light_term(&p, -dir);

        let spp = self.settings.spp;
        let range = self.range();
        let (mut direct, mut indirect, mut both) = (
            Accumulator::default(),
            Accumulator::default(),
            Accumulator::default(),
        );
        for _ in 0..spp {
            // Four numbers per sample whatever happens to it, so that renders
            // differing only in visibility or radius use the same directions.
            let u = [(); 4].map(|_| rng.next_f32());
            let w = cosine_direction(p.shading_normal, [u[0], u[1]]);
            let (d, i) = if w.dot(p.geometric_normal) <= 0.0 {
                (Vec3::ZERO, Vec3::ZERO)
            } else {
                self.rays += 1;
                let o = self.tracer.offset_origin(&p, w);
                match self.tracer.closest(o, w, 0.0, range) {
                    None => (albedo * self.environment(w), Vec3::ZERO),
                    Some(h) => {
                        let q = self.tracer.surface(&h, w);
                        (Vec3::ZERO, albedo * self.sender_radiance(&q, [u[2], u[3]]))
                    }
                }
            };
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
