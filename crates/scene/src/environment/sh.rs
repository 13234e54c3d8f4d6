//! Order-2 spherical harmonics (9 coefficients) of environment irradiance.

use std::f32::consts::PI;

use glam::{Vec2, Vec3};
use rayon::prelude::*;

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

/// Radiance SH coefficients (not yet convolved), summed in f64.
type Sums = [[f64; 3]; 9];

/// Adds radiance-times-solid-angle `lw` (summed over a block of texels)
/// seen from direction `d`.
fn add_block(sums: &mut Sums, d: Vec3, lw: [f64; 3]) {
    for (c, b) in sums.iter_mut().zip(sh9_basis(d)) {
        let b = f64::from(b);
        c[0] += lw[0] * b;
        c[1] += lw[1] * b;
        c[2] += lw[2] * b;
    }
}

/// The radiance SH sums of a part of an environment (a band of rows, say),
/// to be added up and turned into irradiance once all parts are in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShSums(Sums);

impl ShSums {
    pub const ZERO: ShSums = ShSums([[0.0; 3]; 9]);

    /// The irradiance of the whole environment, once every part is added.
    pub fn irradiance(self) -> IrradianceSh {
        let mut coefficients = self
            .0
            .map(|c| Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32));
        for (c, w) in coefficients.iter_mut().zip(BAND_WEIGHT) {
            *c *= w;
        }
        IrradianceSh { coefficients }
    }
}

impl std::ops::Add for ShSums {
    type Output = ShSums;

    /// The sums of both parts.
    fn add(mut self, other: ShSums) -> ShSums {
        for (x, y) in self.0.iter_mut().zip(other.0) {
            for k in 0..3 {
                x[k] += y[k];
            }
        }
        self
    }
}

/// Texels along a side of the blocks the projection evaluates the basis
/// once for: about `target` blocks across an image `size` texels wide.
/// The order-2 basis barely changes over a block of a thousandth of a
/// turn, so the result is that of texel-by-texel projection to about 1e-5,
/// and a large image costs one read and multiply-add per texel.
fn block_size(size: u32, target: u32) -> usize {
    (size / target).max(1) as usize
}

/// The SH projection of an equirectangular panorama, a band of rows at a
/// time, for a caller that makes or visits the rows itself (the GPU upload
/// projects the rows it has just box-filtered). Every texel is weighted by
/// its exact solid angle; the basis is evaluated once per block.
#[derive(Debug, Clone, Copy)]
pub struct PanoramaProjection {
    width: usize,
    height: usize,
    block: usize,
}

impl PanoramaProjection {
    /// For a `width` x `height` panorama, in blocks of about a thousandth
    /// of a turn.
    pub fn new(width: u32, height: u32) -> Self {
        Self::with_blocks(width, height, 1024)
    }

    fn with_blocks(width: u32, height: u32, blocks_across: u32) -> Self {
        PanoramaProjection {
            width: width as usize,
            height: height as usize,
            block: block_size(width, blocks_across),
        }
    }

    /// Rows in each band (the last may have fewer).
    pub fn band_rows(&self) -> usize {
        self.block
    }

    /// How many bands cover the panorama.
    pub fn bands(&self) -> usize {
        self.height.div_ceil(self.block)
    }

    /// The sums of band `band`, its rows (`band * band_rows()` on, at most
    /// `band_rows()` of them) one after another in `rows`.
    pub fn band(&self, band: usize, rows: &[[f32; 3]]) -> ShSums {
        let (w, h, bs) = (self.width, self.height, self.block);
        let first = band * bs;
        let count = rows.len() / w;
        let mut sums = [[0.0; 3]; 9];
        // Per block: Σ L ω over its texels, the basis at its centre.
        let mut blocks = vec![[0.0f64; 3]; w.div_ceil(bs)];
        for (i, row) in rows.chunks_exact(w).enumerate() {
            // Exact solid angle of a row's texels: (2π / w)(cos θ0 − cos θ1).
            let y = first + i;
            let t0 = y as f64 / h as f64 * std::f64::consts::PI;
            let t1 = (y + 1) as f64 / h as f64 * std::f64::consts::PI;
            let omega = (t0.cos() - t1.cos()) * std::f64::consts::TAU / w as f64;
            for (block, texels) in blocks.iter_mut().zip(row.chunks(bs)) {
                let mut l = [0.0f32; 3];
                for p in texels {
                    l[0] += p[0];
                    l[1] += p[1];
                    l[2] += p[2];
                }
                for k in 0..3 {
                    block[k] += f64::from(l[k]) * omega;
                }
            }
        }
        let v = (2 * first + count) as f32 * 0.5 / h as f32;
        for (bx, lw) in blocks.iter().enumerate() {
            let x0 = bx * bs;
            let x1 = ((bx + 1) * bs).min(w);
            let u = (x0 + x1) as f32 * 0.5 / w as f32;
            add_block(&mut sums, equirect_to_dir(Vec2::new(u, v)), *lw);
        }
        ShSums(sums)
    }
}

/// The SH projection of six square cube faces (in the layout of
/// [`super::CUBE_FACE_NAMES`]), a band of rows of all six at a time, as
/// [`PanoramaProjection`] does for a panorama. The faces share their
/// texels' solid angles, each exact (from the corners' solid-angle
/// function) and computed once, for one quadrant.
#[derive(Debug, Clone)]
pub struct CubeProjection {
    size: usize,
    block: usize,
    /// Texel solid angles of a face's first quadrant, `half` x `half`,
    /// row by row (see [`Self::solid_angles`]).
    quadrant: Vec<f32>,
    half: usize,
}

impl CubeProjection {
    /// For faces `size` texels a side, in blocks of about 1/256 of a side.
    pub fn new(size: u32) -> Self {
        Self::with_blocks(size, 256)
    }

    fn with_blocks(size: u32, blocks_across: u32) -> Self {
        let n = size as usize;
        // A face's texel solid angles are symmetric about its centre lines:
        // texel x and texel n − 1 − x have the same. One quadrant (rows and
        // columns 0 to ⌈n/2⌉ − 1, the corner's) is computed, a row of
        // corners at a time, and read back mirrored.
        let half = n.div_ceil(2);
        let corner = |x: usize, y: usize| {
            let s = |k: usize| 2.0 * k as f64 / n as f64 - 1.0;
            let (u, v) = (s(x), s(y));
            (u * v).atan2((u * u + v * v + 1.0).sqrt())
        };
        let mut quadrant = vec![0.0f32; half * half];
        quadrant
            .par_chunks_mut(half)
            .enumerate()
            .for_each(|(y, row)| {
                let above: Vec<f64> = (0..=half).map(|x| corner(x, y)).collect();
                let below: Vec<f64> = (0..=half).map(|x| corner(x, y + 1)).collect();
                for (x, w) in row.iter_mut().enumerate() {
                    *w = ((below[x + 1] - below[x]) - (above[x + 1] - above[x])) as f32;
                }
            });
        CubeProjection {
            size: n,
            block: block_size(size, blocks_across),
            quadrant,
            half,
        }
    }

    /// The solid angles of row `y`'s texels into `omega` (n of them).
    fn solid_angles(&self, y: usize, omega: &mut [f32]) {
        let (n, half) = (self.size, self.half);
        let row = &self.quadrant[y.min(n - 1 - y) * half..][..half];
        let (near, far) = omega.split_at_mut(half);
        near.copy_from_slice(row);
        for (w, mirrored) in far.iter_mut().rev().zip(row) {
            *w = *mirrored;
        }
    }

    /// Rows in each band (the last may have fewer).
    pub fn band_rows(&self) -> usize {
        self.block
    }

    /// How many bands cover a face.
    pub fn bands(&self) -> usize {
        self.size.div_ceil(self.block)
    }

    /// The sums of band `band`: `rows[f]` holds face f's rows of the band
    /// (`band * band_rows()` on) one after another.
    pub fn band(&self, band: usize, rows: [&[[f32; 3]]; 6]) -> ShSums {
        let (n, bs) = (self.size, self.block);
        let first = band * bs;
        let count = rows[0].len() / n;
        let blocks_per_side = n.div_ceil(bs);
        let mut blocks = vec![[[0.0f64; 3]; 6]; blocks_per_side];
        let mut omega = vec![0.0f32; n];
        for i in 0..count {
            self.solid_angles(first + i, &mut omega);
            for (f, face_rows) in rows.iter().enumerate() {
                let row = &face_rows[i * n..(i + 1) * n];
                for ((block, texels), ws) in
                    blocks.iter_mut().zip(row.chunks(bs)).zip(omega.chunks(bs))
                {
                    let mut l = [0.0f32; 3];
                    for (p, w) in texels.iter().zip(ws) {
                        l[0] += p[0] * w;
                        l[1] += p[1] * w;
                        l[2] += p[2] * w;
                    }
                    for k in 0..3 {
                        block[f][k] += f64::from(l[k]);
                    }
                }
            }
        }
        let mut sums = [[0.0; 3]; 9];
        let v = (2 * first + count) as f32 * 0.5 / n as f32;
        for (bx, per_face) in blocks.iter().enumerate() {
            let x0 = bx * bs;
            let x1 = ((bx + 1) * bs).min(n);
            let u = (x0 + x1) as f32 * 0.5 / n as f32;
            for (f, lw) in per_face.iter().enumerate() {
                add_block(&mut sums, cube_to_dir(f, Vec2::new(u, v)).normalize(), *lw);
            }
        }
        ShSums(sums)
    }
}

pub(super) fn project(env: &Environment) -> IrradianceSh {
    project_in_blocks(env, 1024, 256)
}

/// The projection with blocks sized for panoramas about `panorama_blocks`
/// and cube faces about `face_blocks` blocks across; bands of rows are
/// summed in parallel.
fn project_in_blocks(env: &Environment, panorama_blocks: u32, face_blocks: u32) -> IrradianceSh {
    match &env.source {
        EnvironmentSource::Uniform(c) => {
            let mut sums = [[0.0; 3]; 9];
            let c = c.as_dvec3() * (4.0 * std::f64::consts::PI);
            add_block(&mut sums, Vec3::Y, c.to_array());
            let mut sh = ShSums(sums).irradiance();
            // Only the constant band is non-zero; the sample direction above
            // set band 1 and 2 terms that a uniform field does not have.
            for c in sh.coefficients.iter_mut().skip(1) {
                *c = Vec3::ZERO;
            }
            sh
        }
        EnvironmentSource::Equirect(img) => {
            let p = PanoramaProjection::with_blocks(img.width, img.height, panorama_blocks);
            let band_texels = p.band_rows() * img.width as usize;
            img.pixels
                .par_chunks(band_texels)
                .enumerate()
                .map(|(band, rows)| p.band(band, rows))
                .reduce(|| ShSums::ZERO, |a, b| a + b)
                .irradiance()
        }
        EnvironmentSource::CubeFaces(faces) => {
            let p = CubeProjection::with_blocks(faces[0].width, face_blocks);
            let n = faces[0].width as usize;
            let band_texels = p.band_rows() * n;
            (0..p.bands())
                .into_par_iter()
                .map(|band| {
                    let texels = band * band_texels..((band + 1) * band_texels).min(n * n);
                    p.band(
                        band,
                        std::array::from_fn(|f| &faces[f].pixels[texels.clone()]),
                    )
                })
                .reduce(|| ShSums::ZERO, |a, b| a + b)
                .irradiance()
        }
    }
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
    fn projecting_in_blocks_matches_texel_by_texel() {
        // Smooth content with a sharp spot, on a panorama and faces large
        // enough to be blocked.
        let radiance = |d: Vec3| {
            let spot = if d.dot(Vec3::new(0.6, 0.7, -0.4).normalize()) > 0.995 {
                20.0
            } else {
                0.0
            };
            [
                1.0 + d.x * d.y + spot,
                0.5 + 0.4 * (3.0 * d.z).sin(),
                1.0 + d.z * d.z,
            ]
        };
        let (w, h) = (4096u32, 2048u32);
        let pixels = (0..w * h)
            .map(|i| {
                let uv = Vec2::new(
                    ((i % w) as f32 + 0.5) / w as f32,
                    ((i / w) as f32 + 0.5) / h as f32,
                );
                radiance(equirect_to_dir(uv))
            })
            .collect();
        let pano = env(EnvironmentSource::Equirect(Arc::new(HdrImage::new(
            w, h, pixels,
        ))));
        let n = 1024u32;
        let faces: [HdrImage; 6] = std::array::from_fn(|f| {
            let pixels = (0..n * n)
                .map(|i| {
                    let uv = Vec2::new(
                        ((i % n) as f32 + 0.5) / n as f32,
                        ((i / n) as f32 + 0.5) / n as f32,
                    );
                    radiance(super::super::cube_to_dir(f, uv).normalize())
                })
                .collect();
            HdrImage::new(n, n, pixels)
        });
        let cube = env(EnvironmentSource::CubeFaces(Arc::new(faces)));
        for e in [pano, cube] {
            let fast = e.irradiance_sh();
            let exact = project_in_blocks(&e, u32::MAX, u32::MAX);
            let scale = exact.coefficients[0].max_element();
            for (a, b) in fast.coefficients.iter().zip(exact.coefficients) {
                assert!((*a - b).abs().max_element() < 1e-4 * scale, "{a} vs {b}");
            }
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
