//! The environment's irradiance E(n) around every normal, for the
//! unoccluded part of every ambient term (docs/design.md section 2.1, "The
//! irradiance map").
//!
//! Order-2 SH cannot hold a compact bright region: the procedural sky's
//! cos²⁴ glow, which stays in the residual when its disc becomes the sun,
//! came out 16 % too bright on surfaces facing away from it and 12 % too dark
//! on ones facing the ground. So E(n) is integrated on the CPU, once per
//! environment, from the power grid the far-field shadows already bin
//! ([`FarFieldGrid`]: ∫ L dω per bin and its power-weighted mean
//! direction), into a latitude-longitude map the shaders read with bilinear
//! weights (`irradiance` in shaders/common.wgsl, [`IrradianceMap::lookup`]
//! here, the same arithmetic).
//!
//! - Each bin is a point source at its mean direction: exact for a source
//!   smaller than a bin, and the cosine is smooth over a bin's 5.6° for the
//!   rest.
//! - The sum is divided by the same sum over a uniform environment of
//!   radiance 1 (π for the exact integral), which cancels the bins'
//!   quadrature error: a uniform environment gives exactly πL (the white
//!   furnace).

use std::f32::consts::PI;
use std::sync::OnceLock;

use glam::{Vec2, Vec3};
use ssdo_scene::Environment;
use ssdo_scene::environment::{dir_to_equirect, equirect_to_dir};

use crate::shadows::far_field::FarFieldGrid;

/// Texels of the map along the longitude and the latitude, 2.8° apart, so
/// bilinear weights leave at most about 1 % of a point source's power at
/// its terminator, where order-2 SH leaves 9 %. Columns are centred in
/// their 1/`WIDTH` of the longitude; rows run from the north pole (row 0)
/// to the south pole (row `HEIGHT` − 1), so a normal at a pole reads one
/// value whatever its longitude comes out as.
pub const WIDTH: u32 = 128;
pub const HEIGHT: u32 = 65;
/// The map's texture format: full floats, so the shaders read what the
/// CPU port reads.
pub const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;

/// E(n) (unscaled: before `environment_intensity`) at every texel of a
/// `WIDTH` x `HEIGHT` latitude-longitude map, row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct IrradianceMap {
    pub texels: Vec<Vec3>,
}

/// The unit normal of texel (x, y).
fn texel_normal(x: u32, y: u32) -> Vec3 {
    equirect_to_dir(Vec2::new(
        (x as f32 + 0.5) / WIDTH as f32,
        y as f32 / (HEIGHT - 1) as f32,
    ))
}

/// Σ_b P_b max(0, n · ω_b) over the grid's bins, per texel.
fn bin_sums(grid: &FarFieldGrid) -> Vec<Vec3> {
    let bins: Vec<(Vec3, Vec3)> = grid
        .direction
        .iter()
        .zip(&grid.power)
        .filter(|(_, p)| p.max_element() > 0.0)
        .map(|(d, p)| (*d, *p))
        .collect();
    (0..WIDTH * HEIGHT)
        .map(|i| {
            let n = texel_normal(i % WIDTH, i / WIDTH);
            bins.iter()
                .fold(Vec3::ZERO, |e, (d, p)| e + *p * n.dot(*d).max(0.0))
        })
        .collect()
}

/// The bins' sum for a uniform environment of radiance 1, per texel: π
/// where the bins were exact.
fn uniform_sums() -> &'static [f32] {
    static SUMS: OnceLock<Vec<f32>> = OnceLock::new();
    SUMS.get_or_init(|| {
        let grid = FarFieldGrid::new(&Environment::uniform(Vec3::ONE));
        bin_sums(&grid).iter().map(|e| e.x).collect()
    })
}

impl IrradianceMap {
    /// The map of the environment whose power grid is `grid`.
    pub fn new(grid: &FarFieldGrid) -> IrradianceMap {
        let texels = bin_sums(grid)
            .into_iter()
            .zip(uniform_sums())
            .map(|(e, u)| e * (PI / u))
            .collect();
        IrradianceMap { texels }
    }

    /// E(n) around world-space normal `n`: the bilinear weights of the four
    /// texels around it, wrapping in longitude, as `irradiance` in
    /// shaders/common.wgsl. `n` is normalised first: a G-buffer normal a
    /// few 1e-4 short of unit length would otherwise read as tilted by
    /// degrees near a pole.
    pub fn lookup(&self, n: Vec3) -> Vec3 {
        let uv = dir_to_equirect(n / n.length_squared().max(1e-20).sqrt());
        let p = Vec2::new(uv.x * WIDTH as f32 - 0.5, uv.y * (HEIGHT - 1) as f32);
        let x0 = p.x.floor();
        let y0 = p.y.floor().clamp(0.0, (HEIGHT - 2) as f32);
        let f = p - Vec2::new(x0, y0);
        let (x0, y0) = (x0 as i32, y0 as u32);
        let column = |x: i32| x.rem_euclid(WIDTH as i32) as u32;
        let at = |x: i32, y: u32| self.texels[(y * WIDTH + column(x)) as usize];
        let top = at(x0, y0).lerp(at(x0 + 1, y0), f.x);
        let bottom = at(x0, y0 + 1).lerp(at(x0 + 1, y0 + 1), f.x);
        top.lerp(bottom, f.y)
    }

    /// The texels as the GPU reads them (rgb, w = 1).
    pub fn rgba(&self) -> Vec<[f32; 4]> {
        self.texels
            .iter()
            .map(|e| e.extend(1.0).to_array())
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ssdo_scene::{EnvironmentSource, HdrImage, SkyParams};
    use std::sync::Arc;

    /// E(n) of `radiance` by a midpoint rule over a fine (θ, φ) grid: an
    /// integral of its own, independent of the bins.
    fn integrated(radiance: impl Fn(Vec3) -> Vec3, n: Vec3) -> Vec3 {
        let (rows, cols) = (720, 1440);
        let mut e = Vec3::ZERO;
        for y in 0..rows {
            let theta = (y as f32 + 0.5) / rows as f32 * PI;
            let dw = theta.sin() * (PI / rows as f32) * (2.0 * PI / cols as f32);
            for x in 0..cols {
                let phi = (x as f32 + 0.5) / cols as f32 * 2.0 * PI;
                let d = Vec3::new(
                    theta.sin() * phi.cos(),
                    theta.cos(),
                    theta.sin() * phi.sin(),
                );
                let c = n.dot(d);
                if c > 0.0 {
                    e += radiance(d) * (c * dw);
                }
            }
        }
        e
    }

    /// 64 unit normals spread over the sphere (a Fibonacci lattice).
    fn normals() -> Vec<Vec3> {
        (0..64)
            .map(|i| {
                let z = 1.0 - (i as f32 + 0.5) / 32.0;
                let phi = i as f32 * PI * (3.0 - 5f32.sqrt());
                let s = (1.0 - z * z).sqrt();
                Vec3::new(s * phi.cos(), z, s * phi.sin())
            })
            .collect()
    }

    /// An environment of a `w` x `h` panorama.
    fn panorama(w: u32, h: u32, pixels: Vec<[f32; 3]>) -> Environment {
        Environment {
            source: EnvironmentSource::Equirect(Arc::new(HdrImage::new(w, h, pixels))),
            ..Environment::uniform(Vec3::ZERO)
        }
    }

    fn map_of(env: &Environment) -> IrradianceMap {
        IrradianceMap::new(&FarFieldGrid::new(env))
    }

    #[test]
    fn a_uniform_environment_gives_pi_l_everywhere() {
        let l = Vec3::new(1.0, 0.5, 2.0);
        let map = map_of(&Environment::uniform(l));
        for n in normals() {
            let e = map.lookup(n);
            // Up to float rounding: the division cancels the bins' error.
            assert!(
                (e - PI * l).abs().max_element() < 1e-4 * PI * 2.0,
                "{n} {e}"
            );
        }
    }

    #[test]
    fn a_normal_at_a_pole_reads_one_value_whatever_its_longitude() {
        // Bright towards +X: texels a little off the pole differ with their
        // longitude, the pole's own row does not.
        let (w, h) = (256, 128);
        let pixels = (0..w * h)
            .map(|i| {
                let d = ssdo_scene::environment::sun::texel_direction(w, h, i % w, i / w);
                [0.05 + 2.0 * d.x.max(0.0).powi(2); 3]
            })
            .collect();
        let env = panorama(w, h, pixels);
        let map = map_of(&env);
        for pole in [1.0f32, -1.0] {
            let at = |x: f32, z: f32| map.lookup(Vec3::new(x, pole, z).normalize()).x;
            // The last two: G-buffer normals 4e-4 short of unit length.
            let short = |x: f32| map.lookup(Vec3::new(x, 0.9996 * pole, 0.0)).x;
            let values = [
                at(1e-4, 0.0),
                at(-1e-4, 0.0),
                at(0.0, 1e-4),
                at(0.0, -1e-4),
                short(2e-5),
                short(-2e-5),
            ];
            for v in values {
                assert!(
                    (v / values[0] - 1.0).abs() < 1e-4,
                    "pole {pole}: {values:?}"
                );
            }
        }
    }

    #[test]
    fn a_compact_source_gives_its_power_times_the_cosine() {
        // A panorama black but for a 2 x 2 texel spot: E(n) = P max(0, n·ω)
        // in closed form, P the spot's power.
        let (w, h) = (512, 256);
        let mut pixels = vec![[0.0f32; 3]; (w * h) as usize];
        let (sx, sy) = (300, 70);
        let mut power = 0.0;
        let mut towards = Vec3::ZERO;
        for y in sy..sy + 2 {
            for x in sx..sx + 2 {
                pixels[(y * w + x) as usize] = [50.0; 3];
                let dw = ssdo_scene::environment::sun::texel_solid_angle(w, h, y);
                power += 50.0 * dw;
                towards += ssdo_scene::environment::sun::texel_direction(w, h, x, y);
            }
        }
        let towards = towards.normalize();
        let env = panorama(w, h, pixels);
        let map = map_of(&env);
        let mut worst = 0.0f32;
        for n in normals() {
            let want = power * n.dot(towards).max(0.0);
            let got = map.lookup(n).x;
            worst = worst.max((got - want).abs() / power);
            // Bilinear weights across the terminator's kink leave up to a
            // quarter of a texel's angle times P.
            assert!(
                (got - want).abs() < 0.015 * power,
                "{n}: {got} against {want}"
            );
        }
        eprintln!("compact source: worst error {worst:.4} of its power");
    }

    #[test]
    fn the_procedural_sky_within_one_percent_where_order_2_sh_is_not() {
        // The sky whose glow stays in the residual: its disc taken out as
        // `sun = auto` does.
        let sky = SkyParams {
            sun_elevation_deg: 20.0,
            sun_azimuth_deg: 140.0,
            sun_strength: 3.0,
        };
        let env = Environment::sky(sky)
            .split_sun()
            .expect("the sky has a sun")
            .residual;
        let residual = |d: Vec3| sky.radiance_without_disc(d);
        let map = map_of(&env);
        let sh = env.irradiance_sh();
        let (mut worst, mut worst_sh) = (0.0f32, 0.0f32);
        for n in normals() {
            let want = integrated(residual, n);
            let got = map.lookup(n);
            let rel = ((got - want).abs() / want).max_element();
            worst = worst.max(rel);
            assert!(rel < 0.01, "{n}: {got} against {want}");
            worst_sh = worst_sh.max(((sh.irradiance(n) - want).abs() / want).max_element());
        }
        eprintln!("residual sky: map worst {worst:.4}, order-2 SH worst {worst_sh:.4}");
        // What the map is for: the SH of the same sky is off by far more.
        assert!(worst_sh > 0.1, "order-2 SH worst {worst_sh}");
    }
}
