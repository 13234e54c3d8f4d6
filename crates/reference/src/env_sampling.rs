//! Importance sampling of the environment: a piecewise-constant distribution
//! over the texels of a panorama or of six cube faces, in proportion to the
//! luminance each texel shows times its solid angle.
//!
//! A texel's weight is the luminance of the radiance that
//! [`Environment::radiance`] returns inside it, averaged over the texel: the
//! bilinear lookup spreads a texel's value over its neighbours, so the
//! average is the separable filter [1/8, 3/4, 1/8] of the texel luminances
//! (edges wrap or clamp as the lookup does). A bright texel's neighbours thus
//! keep some of its weight, and a one-texel sun is still sampled where its
//! light actually arrives.
//!
//! Sampling picks a row from the marginal distribution and a texel from that
//! row's conditional one, by binary search, then a point inside the texel:
//! uniform in solid angle for a panorama (uniform in azimuth and in cos θ),
//! uniform in face coordinates for a cube face. The probabilities are stored
//! as integer cumulative tables in units of 2⁻²⁴, the resolution of the
//! uniform numbers, so each texel is chosen with exactly the probability its
//! density says. [`EnvironmentDistribution::pdf`] finds the texel containing
//! a direction (the texel itself, not the bilinear footprint) and returns the
//! density there, so the density of a direction reached by another strategy
//! is the one this sampler would have produced for it.
//!
//! Uniform environments, and images without any light, get no distribution:
//! cosine-distributed directions already sample them as well as anything.

use std::f64::consts::{PI, TAU};

use glam::{Vec2, Vec3};
use rayon::prelude::*;
use ssdo_scene::environment::{cube_to_dir, dir_to_cube, dir_to_equirect};
use ssdo_scene::{Environment, EnvironmentSource, HdrImage};

/// Total of an integer probability table: the resolution of a uniform
/// number from [`crate::sampling::Pcg32::next_f32`].
const ONE: u32 = 1 << 24;

/// Rec. 709 luminance; non-finite or negative values weigh nothing.
fn luminance(c: [f32; 3]) -> f64 {
    let y = 0.2126 * c[0] as f64 + 0.7152 * c[1] as f64 + 0.0722 * c[2] as f64;
    if y.is_finite() { y.max(0.0) } else { 0.0 }
}

/// The average over each texel of the bilinear interpolation of `lum`
/// (width × height, row-major): the filter [1/8, 3/4, 1/8] along both axes,
/// rows wrapping when `wrap_x`, everything else clamping.
fn texel_averages(lum: &[f64], width: usize, height: usize, wrap_x: bool) -> Vec<f64> {
    let filter = |a: f64, b: f64, c: f64| 0.125 * a + 0.75 * b + 0.125 * c;
    let mut rows = Vec::with_capacity(lum.len());
    for row in lum.chunks_exact(width) {
        let (first, last) = (row[0], row[width - 1]);
        let (before, after) = if wrap_x { (last, first) } else { (first, last) };
        if width == 1 {
            rows.push(filter(before, first, after));
            continue;
        }
        rows.push(filter(before, first, row[1]));
        rows.extend(row.windows(3).map(|w| filter(w[0], w[1], w[2])));
        rows.push(filter(row[width - 2], last, after));
    }
    let mut out = Vec::with_capacity(lum.len());
    for y in 0..height {
        let (up, down) = (y.saturating_sub(1), (y + 1).min(height - 1));
        let (a, b, c) = (
            &rows[up * width..(up + 1) * width],
            &rows[y * width..(y + 1) * width],
            &rows[down * width..(down + 1) * width],
        );
        out.extend((0..width).map(|x| filter(a[x], b[x], c[x])));
    }
    out
}

/// Cumulative integer table of `weights`: entry k is the rounded share of
/// the first k weights in units of 1/[`ONE`], from 0 up to exactly `ONE`. An
/// entry of zero weight gets zero probability.
fn cumulative(weights: &[f64]) -> Vec<u32> {
    let scale = ONE as f64 / weights.iter().sum::<f64>();
    let mut table = Vec::with_capacity(weights.len() + 1);
    table.push(0);
    let mut sum = 0.0;
    for &w in weights {
        sum += w;
        // Rounded to the nearest quantum; never past the total.
        table.push((sum * scale + 0.5).min(ONE as f64) as u32);
    }
    *table.last_mut().expect("at least one entry") = ONE;
    table
}

/// The entry of a cumulative table that the integer `k` in [0, ONE) falls
/// in: the last k' with table[k'] ≤ k, whose probability is never zero.
fn search(table: &[u32], k: u32) -> usize {
    table.partition_point(|&c| c <= k) - 1
}

/// A uniform number in [0, 1) as an integer in [0, ONE): exact for the
/// generator's numbers, a floor for any other.
fn quantum(u: f32) -> u32 {
    ((u * ONE as f32) as u32).min(ONE - 1)
}

/// Entries of a row's cumulative table per entry of its coarse table: a
/// search first finds the block in the coarse table (small, and shared by
/// the whole row), then the entry in one block (a cache line or two).
const BLOCK: usize = 16;

/// The coarse table of a cumulative table: every [`BLOCK`]-th entry, then
/// the last one.
fn coarse(table: &[u32]) -> impl Iterator<Item = u32> + '_ {
    let n = table.len() - 1;
    (0..n)
        .step_by(BLOCK)
        .map(|k| table[k])
        .chain(std::iter::once(table[n]))
}

/// [`search`] in `table` through its coarse table `top`.
fn search_blocked(top: &[u32], table: &[u32], k: u32) -> usize {
    let lo = search(top, k) * BLOCK;
    let hi = (lo + BLOCK).min(table.len() - 1);
    lo + search(&table[lo..=hi], k)
}

/// How texels sit on the sphere.
#[derive(Debug, Clone)]
enum Layout {
    /// Rows from +Y down; `z[j]` = cos(π j / height), the top of row j.
    Equirect {
        width: u32,
        height: u32,
        z: Vec<f32>,
    },
    /// Each face's size, in the layer order of
    /// [`ssdo_scene::environment::CUBE_FACE_NAMES`]; `first_texel[f]` is
    /// where face f starts among the texels.
    Cube {
        sizes: [(u32, u32); 6],
        first_texel: [u32; 7],
    },
}

/// One row of texels in the tables.
#[derive(Debug, Clone, Copy)]
struct Row {
    /// Index of its first texel.
    texel: u32,
    width: u32,
    /// Where its cumulative table (`width + 1` entries) and its coarse table
    /// start.
    table: u32,
    top: u32,
    /// The cube face (0 for a panorama) and the row's index in its image.
    face: u32,
    y: u32,
    /// Every texel's measure: solid angle (panorama) or area in face
    /// coordinates, [-1, 1]² over a face (cube).
    measure: f64,
}

/// A piecewise-constant distribution of directions over an environment's
/// texels: density ∝ luminance for a panorama; for a cube face, texel
/// probability ∝ luminance × solid angle, uniform in face coordinates
/// inside the texel.
#[derive(Debug, Clone)]
pub struct EnvironmentDistribution {
    layout: Layout,
    rows: Vec<Row>,
    /// Cumulative probabilities of the rows (rows + 1 entries).
    marginal: Vec<u32>,
    /// Cumulative probabilities within each row, and their coarse tables.
    conditional: Vec<u32>,
    coarse: Vec<u32>,
    /// Per texel: its probability divided by its measure; for a cube, the
    /// density per steradian is this times the Jacobian (1 + s² + t²)^(3/2).
    density: Vec<f32>,
}

impl EnvironmentDistribution {
    /// The distribution of an environment, or `None` where it has none: a
    /// uniform environment, or an image with no positive luminance.
    pub fn new(environment: &Environment) -> Option<Self> {
        match &environment.source {
            EnvironmentSource::Uniform(_) => None,
            EnvironmentSource::Equirect(image) => Self::equirect(image),
            EnvironmentSource::CubeFaces(faces) => Self::cube(faces),
        }
    }

    fn equirect(image: &HdrImage) -> Option<Self> {
        let (width, height) = (image.width as usize, image.height as usize);
        if width == 0 || height == 0 {
            return None;
        }
        let lum: Vec<f64> = image.pixels.iter().map(|&p| luminance(p)).collect();
        let average = texel_averages(&lum, width, height, true);
        // The row edges as the sampler and the lookup use them.
        let z: Vec<f32> = (0..=height)
            .map(|j| (PI * j as f64 / height as f64).cos() as f32)
            .collect();
        let rows = (0..height)
            .map(|j| Row {
                texel: (j * width) as u32,
                width: width as u32,
                table: 0,
                top: 0,
                face: 0,
                y: j as u32,
                // Exact for those edges: (2π / width)(cos θ_top − cos θ_bottom).
                measure: (z[j] as f64 - z[j + 1] as f64) * TAU / width as f64,
            })
            .collect();
        let layout = Layout::Equirect {
            width: image.width,
            height: image.height,
            z,
        };
        Self::from_rows(layout, rows, |row, x| {
            average[(row.texel + x) as usize] * row.measure
        })
    }

    fn cube(faces: &[HdrImage; 6]) -> Option<Self> {
        let mut rows = Vec::new();
        let mut averages = Vec::new();
        let mut sizes = [(0, 0); 6];
        let mut first_texel = [0u32; 7];
        for (f, image) in faces.iter().enumerate() {
            let (width, height) = (image.width as usize, image.height as usize);
            sizes[f] = (image.width, image.height);
            first_texel[f] = averages.len() as u32;
            if width == 0 || height == 0 {
                continue;
            }
            let lum: Vec<f64> = image.pixels.iter().map(|&p| luminance(p)).collect();
            let start = averages.len();
            averages.extend(texel_averages(&lum, width, height, false));
            let measure = 4.0 / (width as f64 * height as f64);
            rows.extend((0..height).map(|y| Row {
                texel: (start + y * width) as u32,
                width: width as u32,
                table: 0,
                top: 0,
                face: f as u32,
                y: y as u32,
                measure,
            }));
        }
        first_texel[6] = averages.len() as u32;
        let layout = Layout::Cube { sizes, first_texel };
        Self::from_rows(layout, rows, |row, x| {
            let (w, h) = sizes[row.face as usize];
            let omega = cube_texel_solid_angle(x as usize, row.y as usize, w as usize, h as usize);
            averages[(row.texel + x) as usize] * omega
        })
    }

    /// The tables for texels of weight `weight(row, x)`, rows in parallel.
    fn from_rows(
        layout: Layout,
        mut rows: Vec<Row>,
        weight: impl Fn(&Row, u32) -> f64 + Sync,
    ) -> Option<Self> {
        let weights: Vec<Vec<f64>> = rows
            .par_iter()
            .map(|row| (0..row.width).map(|x| weight(row, x)).collect())
            .collect();
        let row_weights: Vec<f64> = weights.iter().map(|w| w.iter().sum()).collect();
        let total: f64 = row_weights.iter().sum();
        if !(total > 0.0 && total.is_finite()) {
            return None;
        }
        let tables: Vec<Vec<u32>> = weights
            .par_iter()
            .zip(&row_weights)
            .map(|(w, &sum)| {
                if sum > 0.0 {
                    cumulative(w)
                } else {
                    // Never chosen; any valid table will do.
                    cumulative(&vec![1.0; w.len()])
                }
            })
            .collect();
        let texels = weights.iter().map(Vec::len).sum::<usize>();
        let mut d = EnvironmentDistribution {
            layout,
            rows: Vec::new(),
            marginal: cumulative(&row_weights),
            conditional: Vec::with_capacity(texels + rows.len()),
            coarse: Vec::new(),
            density: Vec::new(),
        };
        for (row, table) in rows.iter_mut().zip(&tables) {
            row.table = d.conditional.len() as u32;
            row.top = d.coarse.len() as u32;
            d.coarse.extend(coarse(table));
            d.conditional.extend_from_slice(table);
        }
        d.rows = rows;
        let density: Vec<Vec<f32>> = (0..d.rows.len())
            .into_par_iter()
            .map(|r| {
                let factor = d.row_factor(r);
                let table = d.row_table(r);
                table
                    .windows(2)
                    .map(|q| ((q[1] - q[0]) as f64 * factor) as f32)
                    .collect()
            })
            .collect();
        d.density = density.concat();
        Some(d)
    }

    /// The cumulative table of row `r`.
    fn row_table(&self, r: usize) -> &[u32] {
        let row = &self.rows[r];
        &self.conditional[row.table as usize..=(row.table + row.width) as usize]
    }

    /// What turns a texel's quanta in row `r` into its density: the row's
    /// probability / [`ONE`] / the texel measure.
    fn row_factor(&self, r: usize) -> f64 {
        let row_quanta = (self.marginal[r + 1] - self.marginal[r]) as f64;
        row_quanta / (ONE as f64 * ONE as f64) / self.rows[r].measure
    }

    /// Number of texels the distribution covers.
    pub fn texel_count(&self) -> usize {
        self.density.len()
    }

    /// Probability density, per steradian, of `dir` (unit) under
    /// [`EnvironmentDistribution::sample`]: that of the texel containing it.
    pub fn pdf(&self, dir: Vec3) -> f32 {
        match &self.layout {
            Layout::Equirect { width, height, z } => {
                let (x, y) = equirect_texel(*width, *height, z, dir);
                self.density[(y * width + x) as usize]
            }
            Layout::Cube { sizes, first_texel } => {
                let (face, uv) = dir_to_cube(dir);
                let (w, h) = sizes[face];
                if w == 0 || h == 0 {
                    return 0.0;
                }
                let x = ((uv.x * w as f32) as u32).min(w - 1);
                let y = ((uv.y * h as f32) as u32).min(h - 1);
                let density = self.density[(first_texel[face] + y * w + x) as usize];
                density * cube_jacobian(uv)
            }
        }
    }

    /// A direction drawn from the distribution, from four uniform numbers
    /// in [0, 1) (row, texel in the row, and the point inside the texel),
    /// with its density per steradian: that of the texel drawn, which is
    /// [`EnvironmentDistribution::pdf`] of the direction.
    pub fn sample(&self, u: [f32; 4]) -> (Vec3, f32) {
        let r = search(&self.marginal, quantum(u[0]));
        let row = &self.rows[r];
        let table = self.row_table(r);
        let n = row.width as usize;
        let top = &self.coarse[row.top as usize..][..n.div_ceil(BLOCK) + 1];
        let x = search_blocked(top, table, quantum(u[1]));
        // Exactly the value `density` holds for the texel.
        let density = ((table[x + 1] - table[x]) as f64 * self.row_factor(r)) as f32;
        match &self.layout {
            Layout::Equirect { width, z, .. } => {
                let phi = ((x as f32 + u[2]) / *width as f32 - 0.5) * std::f32::consts::TAU;
                let (top, bottom) = (z[r], z[r + 1]);
                // Inside (bottom, top], where `pdf` looks for this row.
                let cos_theta = (top - u[3] * (top - bottom)).max(bottom.next_up());
                let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
                let (s, c) = phi.sin_cos();
                let dir = Vec3::new(sin_theta * s, cos_theta, -sin_theta * c);
                (dir, density)
            }
            Layout::Cube { sizes, .. } => {
                let (w, h) = sizes[row.face as usize];
                let uv = Vec2::new(
                    (x as f32 + u[2]) / w as f32,
                    (row.y as f32 + u[3]) / h as f32,
                );
                let dir = cube_to_dir(row.face as usize, uv).normalize();
                (dir, density * cube_jacobian(uv))
            }
        }
    }
}

/// dA/dω at face coordinates `uv` of a cube face: (1 + s² + t²)^(3/2) with
/// (s, t) = 2 uv − 1.
fn cube_jacobian(uv: Vec2) -> f32 {
    let (s, t) = (2.0 * uv.x - 1.0, 2.0 * uv.y - 1.0);
    let r2 = 1.0 + s * s + t * t;
    r2 * r2.sqrt()
}

/// The panorama texel (column, row) containing `dir`: the row from the
/// exact cos θ edges the sampler uses, the column from the azimuth.
fn equirect_texel(width: u32, height: u32, z: &[f32], dir: Vec3) -> (u32, u32) {
    // Rows are (z[j + 1], z[j]]; z decreases with j.
    let y = (z[1..].partition_point(|&edge| edge >= dir.y) as u32).min(height - 1);
    let u = dir_to_equirect(dir).x;
    let x = (u * width as f32) as u32 % width;
    (x, y)
}

/// Exact solid angle of texel (x, y) of a width × height cube face.
fn cube_texel_solid_angle(x: usize, y: usize, width: usize, height: usize) -> f64 {
    let corner = |s: f64, t: f64| (s * t).atan2((s * s + t * t + 1.0).sqrt());
    let s = |i: usize| 2.0 * i as f64 / width as f64 - 1.0;
    let t = |i: usize| 2.0 * i as f64 / height as f64 - 1.0;
    let (s0, s1, t0, t1) = (s(x), s(x + 1), t(y), t(y + 1));
    corner(s1, t1) - corner(s0, t1) - corner(s1, t0) + corner(s0, t0)
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;
    use std::sync::Arc;

    use super::*;
    use crate::sampling::Pcg32;
    use ssdo_scene::environment;

    fn environment(source: EnvironmentSource) -> Environment {
        Environment {
            source,
            sky: None,
            intensity: 1.0,
            description: "test".into(),
        }
    }

    /// A width × height image of positive pseudo-random colours with a few
    /// bright texels.
    fn image(width: u32, height: u32, seed: u64) -> HdrImage {
        let mut rng = Pcg32::new(seed, 1);
        let pixels = (0..width * height)
            .map(|i| {
                let bright = if i % 37 == 5 { 50.0 } else { 1.0 };
                [(); 3].map(|_| (0.05 + rng.next_f32()) * bright)
            })
            .collect();
        HdrImage::new(width, height, pixels)
    }

    fn panorama() -> Environment {
        environment(EnvironmentSource::Equirect(Arc::new(image(32, 16, 3))))
    }

    fn cube() -> Environment {
        let faces = [0, 1, 2, 3, 4, 5].map(|f| image(6 + f % 2, 6, f as u64));
        environment(EnvironmentSource::CubeFaces(Arc::new(faces)))
    }

    /// Σ pdf·dω over a grid finer than the texels: 1.
    #[test]
    fn densities_integrate_to_one_over_the_sphere() {
        // Panorama: cells uniform in azimuth and cos θ, 8 × 8 per texel, so
        // each cell lies inside one texel and has an exact solid angle.
        let d = EnvironmentDistribution::new(&panorama()).unwrap();
        let (nx, nz) = (32 * 8, 16 * 8);
        let mut sum = 0.0;
        for j in 0..nz {
            for i in 0..nx {
                let phi = ((i as f64 + 0.5) / nx as f64 - 0.5) * 2.0 * PI;
                // Rows of equal θ span, subdivided evenly in θ.
                let (t0, t1) = (j as f64 / nz as f64 * PI, (j + 1) as f64 / nz as f64 * PI);
                let theta = 0.5 * (t0 + t1);
                let dir = Vec3::new(
                    (theta.sin() * phi.sin()) as f32,
                    theta.cos() as f32,
                    (-theta.sin() * phi.cos()) as f32,
                );
                let omega = (t0.cos() - t1.cos()) * 2.0 * PI / nx as f64;
                sum += d.pdf(dir) as f64 * omega;
            }
        }
        assert!((sum - 1.0).abs() < 1e-5, "panorama: {sum}");

        // Cube: midpoint rule in face coordinates, dω = dA / (1 + s² + t²)^(3/2).
        let d = EnvironmentDistribution::new(&cube()).unwrap();
        let n = 420;
        let mut sum = 0.0;
        for face in 0..6 {
            for y in 0..n {
                for x in 0..n {
                    let uv = Vec2::new((x as f32 + 0.5) / n as f32, (y as f32 + 0.5) / n as f32);
                    let dir = cube_to_dir(face, uv).normalize();
                    let area = 4.0 / (n * n) as f64;
                    sum += d.pdf(dir) as f64 * area / cube_jacobian(uv) as f64;
                }
            }
        }
        assert!((sum - 1.0).abs() < 1e-4, "cube: {sum}");
    }

    /// Samples come with the density of the texel they fall in (all but a
    /// few on a texel's edge, where rounding may find its neighbour), texels are
    /// drawn as often as their probability says, and E[1/p] is the solid
    /// angle of the sphere (every texel has some light here).
    #[test]
    fn samples_follow_their_density() {
        for (name, env) in [("panorama", panorama()), ("cube", cube())] {
            let d = EnvironmentDistribution::new(&env).unwrap();
            let texel_of = |dir: Vec3| match &d.layout {
                Layout::Equirect { width, height, z } => {
                    let (x, y) = equirect_texel(*width, *height, z, dir);
                    (y * width + x) as usize
                }
                Layout::Cube { sizes, first_texel } => {
                    let (face, uv) = dir_to_cube(dir);
                    let (w, h) = sizes[face];
                    let x = ((uv.x * w as f32) as u32).min(w - 1);
                    let y = ((uv.y * h as f32) as u32).min(h - 1);
                    (first_texel[face] + y * w + x) as usize
                }
            };
            // Each texel's probability: its density times its measure.
            let mut probability = vec![0.0f64; d.texel_count()];
            for (r, row) in d.rows.iter().enumerate() {
                let table = d.row_table(r);
                for x in 0..row.width as usize {
                    probability[row.texel as usize + x] = (table[x + 1] - table[x]) as f64
                        * (d.marginal[r + 1] - d.marginal[r]) as f64
                        / (ONE as f64 * ONE as f64);
                }
            }
            assert!((probability.iter().sum::<f64>() - 1.0).abs() < 1e-9);

            let mut rng = Pcg32::new(9, 2);
            let n = 400_000;
            let mut counts = vec![0u32; d.texel_count()];
            let (mut inverse, mut elsewhere) = (0.0f64, 0);
            for _ in 0..n {
                let u = [(); 4].map(|_| rng.next_f32());
                let (dir, pdf) = d.sample(u);
                assert!(pdf > 0.0 && (dir.length() - 1.0).abs() < 1e-5, "{name}");
                // The same up to rounding (a cube's Jacobian is evaluated
                // at the sampled coordinates, not those found again).
                if (d.pdf(dir) / pdf - 1.0).abs() > 1e-5 {
                    elsewhere += 1;
                }
                counts[texel_of(dir)] += 1;
                inverse += 1.0 / pdf as f64;
            }
            assert!(
                elsewhere <= n / 10_000,
                "{name}: {elsewhere} off their texel"
            );
            let solid_angle = inverse / n as f64;
            assert!(
                (solid_angle / (4.0 * PI) - 1.0).abs() < 0.01,
                "{name}: E[1/p] = {solid_angle}"
            );
            for (t, (&count, &p)) in counts.iter().zip(&probability).enumerate() {
                let expected = p * n as f64;
                let sigma = expected.sqrt().max(1.0);
                assert!(
                    (count as f64 - expected).abs() < 5.0 * sigma,
                    "{name}: texel {t} drawn {count} times, expected {expected}"
                );
            }
        }
    }

    /// A constant panorama has density 1/4π everywhere; a constant cube
    /// about that (exactly so at the face centres, per unit of face area).
    #[test]
    fn constant_images_sample_the_sphere_uniformly() {
        let flat = |w, h| HdrImage::new(w, h, vec![[0.5, 1.0, 2.0]; (w * h) as usize]);
        let d = EnvironmentDistribution::new(&environment(EnvironmentSource::Equirect(Arc::new(
            flat(64, 32),
        ))))
        .unwrap();
        let mut rng = Pcg32::new(1, 1);
        let uniform = 1.0 / (4.0 * std::f32::consts::PI);
        for _ in 0..1000 {
            let dir = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 2.0 - 1.0;
            let dir = dir.normalize();
            assert!((d.pdf(dir) / uniform - 1.0).abs() < 1e-4, "{dir}");
        }
        let d = EnvironmentDistribution::new(&environment(EnvironmentSource::CubeFaces(Arc::new(
            [(); 6].map(|_| flat(32, 32)),
        ))))
        .unwrap();
        for _ in 0..1000 {
            let dir = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 2.0 - 1.0;
            let dir = dir.normalize();
            // Within a texel the density follows the face's Jacobian.
            assert!((d.pdf(dir) / uniform - 1.0).abs() < 0.1, "{dir}");
        }
    }

    /// Dark texels are never drawn and have density 0; uniform and black
    /// environments have no distribution.
    #[test]
    fn dark_texels_and_dark_environments() {
        let (w, h) = (16, 8);
        let mut pixels = vec![[0.0; 3]; (w * h) as usize];
        // One lit texel; its filter spreads weight to its 8 neighbours.
        pixels[(3 * w + 5) as usize] = [1.0, 2.0, 3.0];
        pixels[(6 * w + 12) as usize] = [f32::NAN, -1.0, f32::INFINITY];
        let env = environment(EnvironmentSource::Equirect(Arc::new(HdrImage::new(
            w, h, pixels,
        ))));
        let d = EnvironmentDistribution::new(&env).unwrap();
        let mut rng = Pcg32::new(5, 5);
        for _ in 0..10_000 {
            let (dir, pdf) = d.sample([(); 4].map(|_| rng.next_f32()));
            let uv = dir_to_equirect(dir);
            let (x, y) = ((uv.x * w as f32) as i32, (uv.y * h as f32) as i32);
            assert!((x - 5).abs() <= 1 && (y - 3).abs() <= 1, "({x}, {y})");
            assert!(pdf > 0.0);
        }
        let far = environment::equirect_to_dir(Vec2::new(0.9, 0.8));
        assert_eq!(d.pdf(far), 0.0);

        assert!(EnvironmentDistribution::new(&Environment::uniform(Vec3::ONE)).is_none());
        let black = HdrImage::new(4, 2, vec![[0.0; 3]; 8]);
        let env = environment(EnvironmentSource::Equirect(Arc::new(black)));
        assert!(EnvironmentDistribution::new(&env).is_none());
    }
}
