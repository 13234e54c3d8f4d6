//! Order-2 spherical harmonics (9 coefficients) of environment irradiance.

use std::f32::consts::PI;

use glam::{Vec2, Vec3};

use super::{Environment, EnvironmentSource, cube_to_dir, equirect_to_dir};

/// The 9 real SH basis functions at unit direction `d`, in the order
/// (0,0), (1,-1), (1,0), (1,1), (2,-2), (2,-1), (2,0), (2,1), (2,2).
pub fn sh9_basis(d: Vec3) -> [f32; 9] {
    let (x, y, z) = (d.x, d.y, d.z);
    [
        0.282_095,
        0.488_603 * y,
        0.488_603 * z,
        0.488_603 * x,
        1.092_548 * x * y,
        1.092_548 * y * z,
        0.315_392 * (3.0 * z * z - 1.0),
        1.092_548 * x * z,
        0.546_274 * (x * x - y * y),
    ]
}

/// Irradiance as SH coefficients already convolved with the clamped cosine
/// (Ramamoorthi & Hanrahan 2001), so `E(n) = Σ c_i Y_i(n)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IrradianceSh {
    pub coefficients: [Vec3; 9],
}

impl IrradianceSh {
    /// Irradiance E(n) (W/m² per unit radiance) around unit normal `n`.
    pub fn irradiance(&self, n: Vec3) -> Vec3 {
        let y = sh9_basis(n);
        self.coefficients
            .iter()
            .zip(y)
            .fold(Vec3::ZERO, |acc, (c, b)| acc + *c * b)
    }

    /// The radiance's own order-2 projection, `L(ω) ≈ Σ l_i Y_i(ω)`: the
    /// coefficients with the cosine convolution undone. Its cosine-weighted
    /// mean over the hemisphere around n is exactly E(n)/π.
    pub fn radiance_coefficients(&self) -> [Vec3; 9] {
        let mut l = self.coefficients;
        for (c, w) in l.iter_mut().zip(BAND_WEIGHT) {
            *c /= w;
        }
        l
    }

    /// Radiance towards unit direction `d` from [`Self::radiance_coefficients`].
    pub fn radiance(&self, d: Vec3) -> Vec3 {
        self.radiance_coefficients()
            .iter()
            .zip(sh9_basis(d))
            .fold(Vec3::ZERO, |acc, (c, b)| acc + *c * b)
    }
}

/// Cosine-lobe convolution weights per band.
const BAND_WEIGHT: [f32; 9] = [
    PI,
    2.0 * PI / 3.0,
    2.0 * PI / 3.0,
    2.0 * PI / 3.0,
    PI / 4.0,
    PI / 4.0,
    PI / 4.0,
    PI / 4.0,
    PI / 4.0,
];

pub(super) fn project(env: &Environment) -> IrradianceSh {
    let mut radiance_sh = [Vec3::ZERO; 9];
    let mut add = |d: Vec3, l: Vec3, solid_angle: f32| {
        for (c, b) in radiance_sh.iter_mut().zip(sh9_basis(d)) {
            *c += l * (b * solid_angle);
        }
    };
    match &env.source {
        EnvironmentSource::Uniform(c) => add(Vec3::Y, *c, 4.0 * PI),
        EnvironmentSource::Equirect(img) => {
            let (w, h) = (img.width, img.height);
            for y in 0..h {
                // Exact solid angle of a row's texels: (2π / w)(cos θ0 − cos θ1).
                let t0 = y as f32 / h as f32 * PI;
                let t1 = (y + 1) as f32 / h as f32 * PI;
                let solid_angle = (t0.cos() - t1.cos()) * std::f32::consts::TAU / w as f32;
                for x in 0..w {
                    let uv = Vec2::new((x as f32 + 0.5) / w as f32, (y as f32 + 0.5) / h as f32);
                    add(equirect_to_dir(uv), img.texel(x, y), solid_angle);
                }
            }
        }
        EnvironmentSource::CubeFaces(faces) => {
            for (f, img) in faces.iter().enumerate() {
                let n = img.width;
                for y in 0..n {
                    for x in 0..n {
                        let uv =
                            Vec2::new((x as f32 + 0.5) / n as f32, (y as f32 + 0.5) / n as f32);
                        let solid_angle = cube_texel_solid_angle(x, y, n);
                        add(cube_to_dir(f, uv).normalize(), img.texel(x, y), solid_angle);
                    }
                }
            }
        }
    }
    let mut coefficients = radiance_sh;
    for (c, w) in coefficients.iter_mut().zip(BAND_WEIGHT) {
        *c *= w;
    }
    if let EnvironmentSource::Uniform(_) = env.source {
        // Only the constant band is non-zero; the sample direction above set
        // band 1 and 2 terms that a uniform field does not have.
        for c in coefficients.iter_mut().skip(1) {
            *c = Vec3::ZERO;
        }
    }
    IrradianceSh { coefficients }
}

/// Exact solid angle of texel (x, y) of an n x n cube face.
fn cube_texel_solid_angle(x: u32, y: u32, n: u32) -> f32 {
    let corner = |u: f32, v: f32| (u * v).atan2((u * u + v * v + 1.0).sqrt());
    let s = |i: u32| 2.0 * i as f32 / n as f32 - 1.0;
    let (u0, u1, v0, v1) = (s(x), s(x + 1), s(y), s(y + 1));
    corner(u1, v1) - corner(u0, v1) - corner(u1, v0) + corner(u0, v0)
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::super::{CUBE_FACE_NAMES, EnvironmentSource, HdrImage};
    use super::*;

    fn env(source: EnvironmentSource) -> Environment {
        Environment {
            source,
            sky: None,
            intensity: 1.0,
            description: String::new(),
        }
    }

    #[test]
    fn sh_radiance_averages_to_the_irradiance_over_the_cosine_lobe() {
        // A panorama coloured by direction plus a quadratic term: the
        // cosine-weighted hemisphere mean of the projected radiance is E(n)/π.
        let (w, h) = (128, 64);
        let pixels = (0..w * h)
            .map(|i| {
                let uv = Vec2::new(
                    ((i % w) as f32 + 0.5) / w as f32,
                    ((i / w) as f32 + 0.5) / h as f32,
                );
                let d = equirect_to_dir(uv);
                [1.0 + d.x, 1.0 + d.y * d.z, 1.0 + d.z * d.z]
            })
            .collect();
        let sh = env(EnvironmentSource::Equirect(Arc::new(HdrImage::new(
            w, h, pixels,
        ))))
        .irradiance_sh();
        for n in [Vec3::Y, Vec3::X, Vec3::new(0.3, -0.5, 0.8).normalize()] {
            // Midpoint quadrature over the hemisphere in (cos θ, φ).
            let t = if n.z.abs() < 0.9 { Vec3::Z } else { Vec3::X };
            let (t, b) = (n.cross(t).normalize(), n.cross(n.cross(t).normalize()));
            let (nu, nphi) = (200, 400);
            let mut sum = Vec3::ZERO;
            for i in 0..nu {
                let mu = (i as f32 + 0.5) / nu as f32;
                let st = (1.0 - mu * mu).sqrt();
                for j in 0..nphi {
                    let phi = (j as f32 + 0.5) / nphi as f32 * std::f32::consts::TAU;
                    let d = n * mu + t * (st * phi.cos()) + b * (st * phi.sin());
                    sum += sh.radiance(d) * mu;
                }
            }
            let mean = sum * (std::f32::consts::TAU / (nu * nphi) as f32) / PI;
            let e = sh.irradiance(n) / PI;
            assert!(
                (mean - e).abs().max_element() < 1e-3 * e.max_element(),
                "{n}: {mean} vs {e}"
            );
        }
    }

    #[test]
    fn uniform_radiance_gives_pi_l_irradiance() {
        let sh = Environment::uniform(Vec3::new(1.0, 0.5, 2.0)).irradiance_sh();
        for n in [Vec3::Y, Vec3::X, -Vec3::Z] {
            let e = sh.irradiance(n);
            assert!((e - Vec3::new(1.0, 0.5, 2.0) * PI).length() < 1e-4, "{e}");
        }
    }

    #[test]
    fn a_uniform_panorama_and_uniform_faces_agree_with_the_uniform_field() {
        let pano = HdrImage::new(64, 32, vec![[2.0; 3]; 64 * 32]);
        let e = env(EnvironmentSource::Equirect(Arc::new(pano))).irradiance_sh();
        // Texel-centre quadrature: exact up to ~1e-3 relative at this size.
        assert!((e.irradiance(Vec3::Y).x / (2.0 * PI) - 1.0).abs() < 1e-3);
        assert!((e.irradiance(Vec3::new(0.6, 0.0, 0.8)).x / (2.0 * PI) - 1.0).abs() < 1e-3);
        let face = HdrImage::new(8, 8, vec![[2.0; 3]; 64]);
        let faces: [HdrImage; 6] = std::array::from_fn(|_| face.clone());
        let e = env(EnvironmentSource::CubeFaces(Arc::new(faces))).irradiance_sh();
        assert_eq!(CUBE_FACE_NAMES.len(), 6);
        assert!((e.irradiance(Vec3::Y).x / (2.0 * PI) - 1.0).abs() < 1e-3);
    }

    #[test]
    fn upper_hemisphere_light_gives_pi_above_and_little_below() {
        // Radiance 1 above the horizon, 0 below: E(+Y) = π, E(-Y) = 0,
        // E(horizontal) = π/2. Order-2 SH is accurate to a few percent here.
        let (w, h) = (256, 128);
        let pixels = (0..w * h)
            .map(|i| if (i / w) < h / 2 { [1.0; 3] } else { [0.0; 3] })
            .collect();
        let e = env(EnvironmentSource::Equirect(Arc::new(HdrImage::new(
            w, h, pixels,
        ))))
        .irradiance_sh();
        assert!((e.irradiance(Vec3::Y).x - PI).abs() < 0.1 * PI);
        assert!(e.irradiance(-Vec3::Y).x.abs() < 0.1 * PI);
        assert!((e.irradiance(Vec3::X).x - PI / 2.0).abs() < 0.02);
    }
}
