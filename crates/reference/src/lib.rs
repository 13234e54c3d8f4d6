//! CPU ground truth for ssdo: BVH ray tracing of the quantities that Screen
//! Space Directional Occlusion approximates, from the same camera and the
//! same primary hits as the rasteriser (one ray through each pixel centre).
//!
//! Per pixel whose primary ray hits geometry at P (normal n, albedo ρ):
//! - `light`: energy-normalised Blinn-Phong from the point lights,
//!   ρ/π·E + ks·(s+8)/(8π)·max(n·h, 0)^s·E with E = I·(n·l)/d², where
//!   I = color × intensity × `light_intensity`, and a shadow ray per light.
//!   Deterministic: no sampling.
//! - `direct`: (ρ/π)∫ L_env(ω)·V(P, ω)·cos θ dω.
//! - `indirect`: (ρ/π)∫ L_o(Q)·cos θ dω over the rays from P that hit a
//!   surface Q, with L_o(Q) = ρ_Q/π·(E_lights(Q) + E_env(Q)): exactly one
//!   diffuse bounce.
//! - `final`: light + direct + indirect; where the primary ray misses, the
//!   sky: L_env(ray direction).
//!
//! L_env is [`ssdo_scene::Environment::radiance`] times
//! `environment_intensity`. [`Visibility`] decides which hits occlude (and
//! which surfaces send light): `Near` only those closer than `radius`, as
//! screen-space sampling sees them; `Full` any.
//!
//! Surfaces are two-sided: a hit whose geometric normal faces away from the
//! ray has both its geometric and its shading normal flipped. Secondary rays
//! start [`Tracer::epsilon`] off the surface along the geometric normal. A
//! direction or light below the geometric surface (possible where the shading
//! normal is tilted) is blocked by the surface itself.
//!
//! The estimators are unbiased; every pixel has its own generator seeded from
//! `(seed, pixel index)`, so an image is the same for any number of threads.
//!
//! Sampling: each sample traces one cosine-distributed direction from P and,
//! unless the environment is uniform, one drawn from the environment's
//! luminance ([`env_sampling`]); the two are combined by multiple importance
//! sampling (balance heuristic), and the environment irradiance of the
//! senders the same way (see the estimators' notes in the source).
//! [`Sampling::Cosine`] keeps to cosine-distributed directions, for
//! comparison.
//!
//! Noise: [`TermErrors`] reports the relative standard error of every render;
//! it falls as 1/sqrt(spp). On the default scene (256×144, default sky)
//! `direct` has 0.097 at 64 spp and 0.049 at 256 with full visibility (0.077
//! and 0.039 near, r = 0.5), `final` 0.077 and 0.039 (near: 0.069, 0.034):
//! a quarter of what cosine sampling alone gives (0.37 and 0.29 at 64 spp),
//! for about 2.5 times the time per sample. 1 % on `final` then takes about
//! 4 000 spp instead of 55 000. The sun's edge still costs samples where it
//! is partly hidden, and a one-texel sun more than a wide one (the bilinear
//! lookup spreads it over texels of lower density); uniform and smooth
//! environments converge fastest.
//!
//! Speed: `cargo run --release -p ssdo-reference --example throughput
//! [SCENE] [WxH] [SPP]` reports rays per second and the time to 1 %, and
//! the `noise` example the standard errors above.

pub mod env_sampling;
mod estimators;
pub mod lights;
pub mod sampling;
mod stats;
mod tracer;
mod watertight;

use std::fmt;
use std::str::FromStr;
use std::sync::Mutex;

use glam::Vec3;
use rayon::prelude::*;
use ssdo_scene::{Camera, Scene};

pub use estimators::{PixelEstimate, TermVariances};
pub use stats::relative_standard_error;
pub use tracer::{Hit, Surface, Tracer};

use estimators::Shader;
use sampling::Pcg32;

/// Largest width or height of a reference image.
pub const MAX_DIMENSION: u32 = 16_384;

/// Which hits count as occluders (for `direct`) and senders (for
/// `indirect`, including the sender's own environment visibility).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Visibility {
    /// Only hits closer than the radius: what screen-space sampling within
    /// radius r can see. Isolates the screen-space approximation.
    Near,
    /// Any hit: what a path tracer shows.
    #[default]
    Full,
}

impl FromStr for Visibility {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.to_ascii_lowercase().as_str() {
            "near" => Ok(Visibility::Near),
            "full" => Ok(Visibility::Full),
            _ => Err(format!("unknown visibility '{s}' (expected near or full)")),
        }
    }
}

impl fmt::Display for Visibility {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Visibility::Near => "near",
            Visibility::Full => "full",
        })
    }
}

/// How the environment's light is sampled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Sampling {
    /// Cosine-distributed directions only: simple, and slow to converge
    /// under a small bright source such as a sun.
    Cosine,
    /// Cosine-distributed directions and directions drawn from the
    /// environment's luminance, combined by multiple importance sampling.
    /// The same as `Cosine` for a uniform environment.
    #[default]
    CosineAndEnvironment,
}

impl FromStr for Sampling {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.to_ascii_lowercase().as_str() {
            "cosine" => Ok(Sampling::Cosine),
            "mis" | "cosine+environment" => Ok(Sampling::CosineAndEnvironment),
            _ => Err(format!("unknown sampling '{s}' (expected cosine or mis)")),
        }
    }
}

impl fmt::Display for Sampling {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Sampling::Cosine => "cosine",
            Sampling::CosineAndEnvironment => "mis",
        })
    }
}

/// One of the images a reference render produces.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Term {
    Light,
    Direct,
    Indirect,
    Final,
}

impl FromStr for Term {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.to_ascii_lowercase().as_str() {
            "light" => Ok(Term::Light),
            "direct" => Ok(Term::Direct),
            "indirect" => Ok(Term::Indirect),
            "final" => Ok(Term::Final),
            _ => Err(format!(
                "unknown term '{s}' (expected light, direct, indirect or final)"
            )),
        }
    }
}

impl fmt::Display for Term {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Term::Light => "light",
            Term::Direct => "direct",
            Term::Indirect => "indirect",
            Term::Final => "final",
        })
    }
}

/// What to render and how.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceSettings {
    /// Image size in pixels, each in [1, [`MAX_DIMENSION`]].
    pub width: u32,
    pub height: u32,
    /// Monte Carlo samples per pixel (≥ 1; ≥ 2 for a standard error). Each
    /// sample is one cosine-distributed ray from P and, where the
    /// environment is sampled too, an environment ray from P; when the first
    /// hits a sender Q, a shadow ray per light and the same one or two
    /// environment rays at Q.
    pub spp: u32,
    pub visibility: Visibility,
    /// The radius r of `Near` visibility, world units, > 0.
    pub radius: f32,
    /// Multiplies the environment's radiance (usually the scene's
    /// `environment.intensity`), ≥ 0.
    pub environment_intensity: f32,
    /// Multiplies every point light's intensity, ≥ 0.
    pub light_intensity: f32,
    /// Seed of the per-pixel generators.
    pub seed: u64,
    /// How environment light is sampled.
    pub sampling: Sampling,
}

impl Default for ReferenceSettings {
    fn default() -> Self {
        ReferenceSettings {
            width: 640,
            height: 360,
            spp: 256,
            visibility: Visibility::Full,
            radius: 0.5,
            environment_intensity: 1.0,
            light_intensity: 1.0,
            seed: 0,
            sampling: Sampling::CosineAndEnvironment,
        }
    }
}

impl ReferenceSettings {
    /// Checks every field; the error names the offending one.
    pub fn validate(&self) -> Result<(), String> {
        for (name, v) in [("width", self.width), ("height", self.height)] {
            if !(1..=MAX_DIMENSION).contains(&v) {
                return Err(format!(
                    "reference {name} = {v} is outside [1, {MAX_DIMENSION}]"
                ));
            }
        }
        if self.spp < 1 {
            return Err("reference spp must be at least 1".into());
        }
        if !(self.radius > 0.0 && self.radius.is_finite()) {
            return Err(format!(
                "reference radius = {} must be a finite number > 0",
                self.radius
            ));
        }
        for (name, v) in [
            ("environment intensity", self.environment_intensity),
            ("light intensity", self.light_intensity),
        ] {
            if !(v >= 0.0 && v.is_finite()) {
                return Err(format!(
                    "reference {name} = {v} must be a finite number >= 0"
                ));
            }
        }
        Ok(())
    }
}

/// Relative standard errors of the sampled terms over the geometry pixels:
/// sqrt(mean over pixels and channels of the variance of the pixel mean) /
/// (mean over pixels and channels of the pixel mean) — the RMS standard error
/// as a fraction of the average value. 0 for a term that is 0 everywhere
/// (or with no geometry in view); NaN with `spp` = 1, where a variance cannot
/// be estimated. `light` is not sampled and has none.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TermErrors {
    pub direct: f32,
    pub indirect: f32,
    pub final_: f32,
}

/// A reference render: linear radiance per term, row-major with pixel (0, 0)
/// at the top-left, one entry per pixel. Sky pixels have 0 in `light`,
/// `direct` and `indirect` and the environment in `final_`.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceImage {
    pub width: u32,
    pub height: u32,
    pub light: Vec<[f32; 3]>,
    pub direct: Vec<[f32; 3]>,
    pub indirect: Vec<[f32; 3]>,
    pub final_: Vec<[f32; 3]>,
    /// Whether the pixel's primary ray hit geometry.
    pub geometry: Vec<bool>,
    pub standard_error: TermErrors,
}

impl ReferenceImage {
    pub fn term(&self, term: Term) -> &[[f32; 3]] {
        match term {
            Term::Light => &self.light,
            Term::Direct => &self.direct,
            Term::Indirect => &self.indirect,
            Term::Final => &self.final_,
        }
    }

    /// The value of a term at pixel (x, y).
    pub fn at(&self, term: Term, x: u32, y: u32) -> Vec3 {
        Vec3::from(self.term(term)[(y * self.width + x) as usize])
    }
}

/// The primary ray of pixel (x, y): origin, unit direction, and the distance
/// along it of the camera's near plane (nothing closer is seen, as in the
/// rasteriser).
pub fn primary_ray(camera: &Camera, x: u32, y: u32, width: u32, height: u32) -> (Vec3, Vec3, f32) {
    let (origin, dir) = camera.primary_ray(x, y, width, height);
    let (_, _, back) = camera.basis();
    let t_min = camera.near / dir.dot(-back).max(1e-6);
    (origin, dir, t_min)
}

/// Shades pixel (x, y) of the image `settings` describes, exactly as
/// [`render`] does (the same primary ray, generator and samples).
pub fn shade_pixel(
    tracer: &Tracer,
    scene: &Scene,
    settings: &ReferenceSettings,
    x: u32,
    y: u32,
) -> Result<PixelEstimate, String> {
    settings.validate()?;
    scene.camera.validate()?;
    if x >= settings.width || y >= settings.height {
        return Err(format!(
            "pixel ({x}, {y}) is outside the {}x{} image",
            settings.width, settings.height
        ));
    }
    let mut shader = Shader::new(tracer, scene, settings);
    let estimate = shade(&mut shader, x, y);
    tracer.add_rays(shader.rays);
    Ok(estimate)
}

fn shade(shader: &mut Shader, x: u32, y: u32) -> PixelEstimate {
    let s = shader.settings;
    let (origin, dir, t_min) = primary_ray(&shader.scene.camera, x, y, s.width, s.height);
    let pixel = y as u64 * s.width as u64 + x as u64;
    let mut rng = Pcg32::for_pixel(s.seed, pixel);
    shader.shade(origin, dir, t_min, &mut rng)
}

/// Renders every term of `scene` as `settings` asks, on all threads of the
/// current rayon pool. `progress(done_rows, total_rows)` is called after each
/// row, with `done_rows` increasing from call to call.
pub fn render(
    scene: &Scene,
    settings: &ReferenceSettings,
    progress: &(dyn Fn(u64, u64) + Sync),
) -> Result<ReferenceImage, String> {
    settings.validate()?;
    scene.camera.validate()?;
    let tracer = Tracer::new(scene);
    render_with(&tracer, scene, settings, progress)
}

/// [`render`] with a tracer built beforehand (`Tracer::new(scene)`), whose
/// [`Tracer::rays_traced`] then counts this render's rays.
pub fn render_with(
    tracer: &Tracer,
    scene: &Scene,
    settings: &ReferenceSettings,
    progress: &(dyn Fn(u64, u64) + Sync),
) -> Result<ReferenceImage, String> {
    settings.validate()?;
    scene.camera.validate()?;
    let (width, height) = (settings.width, settings.height);
    let done = Mutex::new(0u64);
    let rows: Vec<Vec<PixelEstimate>> = (0..height)
        .into_par_iter()
        .map(|y| {
            let mut shader = Shader::new(tracer, scene, settings);
            let row = (0..width).map(|x| shade(&mut shader, x, y)).collect();
            tracer.add_rays(shader.rays);
            let mut done = done.lock().unwrap_or_else(|e| e.into_inner());
            *done += 1;
            progress(*done, height as u64);
            row
        })
        .collect();

    let n = width as usize * height as usize;
    let mut image = ReferenceImage {
        width,
        height,
        light: Vec::with_capacity(n),
        direct: Vec::with_capacity(n),
        indirect: Vec::with_capacity(n),
        final_: Vec::with_capacity(n),
        geometry: Vec::with_capacity(n),
        standard_error: TermErrors::default(),
    };
    for p in rows.iter().flatten() {
        image.light.push(p.light.into());
        image.direct.push(p.direct.into());
        image.indirect.push(p.indirect.into());
        image.final_.push(p.final_.into());
        image.geometry.push(p.geometry);
    }
    let on_geometry = || rows.iter().flatten().filter(|p| p.geometry);
    image.standard_error = TermErrors {
        direct: relative_standard_error(on_geometry().map(|p| (p.direct, p.variance.direct))),
        indirect: relative_standard_error(on_geometry().map(|p| (p.indirect, p.variance.indirect))),
        final_: relative_standard_error(on_geometry().map(|p| (p.final_, p.variance.final_))),
    };
    Ok(image)
}
