//! The environment's GPU form against closed forms written here, not the
//! code under test: a panorama's cube (level 0) holds, texel by texel, the
//! bilinear lookup of the panorama at the texel's direction, wrapping round
//! in u and clamped in v; six large faces go up box-filtered and their SH is
//! the closed-form irradiance of a direction-coded sky.

#[path = "../../scene/tests/common/gl_cube.rs"]
mod gl_cube;

use std::f32::consts::{PI, TAU};
use std::sync::Arc;

use gl_cube::*;
use glam::Vec3;
use ssdo_render::Gpu;
use ssdo_render::env::EnvironmentGpu;
use ssdo_render::readback;
use ssdo_scene::{EnvironmentSource, HdrImage};

fn gpu() -> Gpu {
    Gpu::headless().unwrap_or_else(|e| panic!("{e}"))
}

/// A value in [0, 1) from a texel's coordinates, with no smoothness: a
/// lookup half a texel off, or wrapped where it should clamp, misses it by
/// a large fraction of the range.
fn noise(x: u32, y: u32, channel: u32) -> f32 {
    let mut h = x
        .wrapping_mul(0x9e37_79b1)
        .wrapping_add(y.wrapping_mul(0x85eb_ca77))
        .wrapping_add(channel.wrapping_mul(0xc2b2_ae3d));
    h ^= h >> 15;
    h = h.wrapping_mul(0x2c1b_3c6d);
    h ^= h >> 12;
    (h & 0xffff) as f32 / 65536.0
}

/// Bilinear at panorama coordinates (u, v), texel centres at (i + ½)/size,
/// repeating in u and clamped to the edge rows in v.
fn panorama_bilinear(img: &HdrImage, u: f32, v: f32) -> Vec3 {
    let (w, h) = (img.width as i64, img.height as i64);
    let x = u * w as f32 - 0.5;
    let y = (v * h as f32 - 0.5).clamp(0.0, (h - 1) as f32);
    let (x0, y0) = (x.floor(), y.floor());
    let (ax, ay) = (x - x0, y - y0);
    let texel = |xi: i64, yi: i64| {
        let p = img.pixels[(yi.min(h - 1) * w + xi.rem_euclid(w)) as usize];
        Vec3::from(p)
    };
    let (x0, y0) = (x0 as i64, y0 as i64);
    let top = texel(x0, y0) * (1.0 - ax) + texel(x0 + 1, y0) * ax;
    let bottom = texel(x0, y0 + 1) * (1.0 - ax) + texel(x0 + 1, y0 + 1) * ax;
    top * (1.0 - ay) + bottom * ay
}

/// The worst and mean difference between the cube `EnvironmentGpu` makes
/// of a `w` x `h` noise panorama and the bilinear lookups at its texels'
/// directions.
fn panorama_cube_error(gpu: &Gpu, w: u32, h: u32) -> (f32, f32) {
    let pixels = (0..w * h)
        .map(|i| {
            let (x, y) = (i % w, i / w);
            [noise(x, y, 0), noise(x, y, 1), noise(x, y, 2)]
        })
        .collect();
    let img = HdrImage::new(w, h, pixels);
    let env = test_environment(EnvironmentSource::Equirect(Arc::new(img.clone())));
    let cube = EnvironmentGpu::new(&gpu.device, &gpu.queue, &env);
    let n = cube.face_size;
    let (mut worst, mut sum) = (0.0f32, 0.0f32);
    for face in 0..6u32 {
        let texels = readback::read_rgba16f_layer(gpu, &cube.cube, 0, face);
        for y in 0..n {
            for x in 0..n {
                let s = (x as f32 + 0.5) / n as f32;
                let t = (y as f32 + 0.5) / n as f32;
                let d = gl_direction(face as usize, s, t).normalize();
                // u = ½ at −Z, ¾ at +X; v = 0 at +Y.
                let u = 0.5 + d.x.atan2(-d.z) / TAU;
                let v = d.y.clamp(-1.0, 1.0).acos() / PI;
                let want = panorama_bilinear(&img, u, v);
                let got = texels[(y * n + x) as usize];
                let err = (Vec3::new(got[0], got[1], got[2]) - want)
                    .abs()
                    .max_element();
                worst = worst.max(err);
                sum += err;
            }
        }
    }
    (worst, sum / (6 * n * n) as f32)
}

#[test]
fn a_panorama_becomes_the_cube_of_its_bilinear_lookups() {
    let gpu = gpu();
    // 256 x 128 makes faces of 64 that sample it inside; 12 x 6 makes faces
    // of 8, whose texels by +Z's centre column read across the u = 0 / 1
    // seam and whose texels by the poles read the clamped first and last
    // rows.
    for (w, h) in [(256, 128), (12, 6)] {
        let (worst, mean) = panorama_cube_error(&gpu, w, h);
        println!("{w} x {h} panorama to cube: worst texel error {worst:.4}, mean {mean:.5}");
        // Half floats hold [0, 1) to 2^-11; the GPU's atan2 and acos, and
        // a filtering unit's weights (as coarse as 1/256 of a texel), add
        // a little more towards the poles, where u turns fastest.
        assert!(worst < 0.02, "{w} x {h}: worst texel error {worst}");
        assert!(mean < 0.003, "{w} x {h}: mean texel error {mean}");
    }
}

/// Six `n`-sided faces of `radiance`, written by the OpenGL table.
fn gl_faces(n: u32, radiance: impl Fn(Vec3) -> Vec3 + Sync) -> EnvironmentSource {
    let faces: [HdrImage; 6] = std::array::from_fn(|f| {
        let pixels = (0..n * n)
            .map(|i| {
                let s = ((i % n) as f32 + 0.5) / n as f32;
                let t = ((i / n) as f32 + 0.5) / n as f32;
                radiance(gl_direction(f, s, t).normalize()).to_array()
            })
            .collect();
        HdrImage::new(n, n, pixels)
    });
    EnvironmentSource::CubeFaces(Arc::new(faces))
}

/// A `w` x `h` panorama of `radiance`: −Z at the centre column, +X at
/// three quarters, +Y along the top row.
fn panorama(w: u32, h: u32, radiance: impl Fn(Vec3) -> Vec3) -> EnvironmentSource {
    let pixels = (0..w * h)
        .map(|i| {
            let phi = (((i % w) as f32 + 0.5) / w as f32 - 0.5) * TAU;
            let theta = ((i / w) as f32 + 0.5) / h as f32 * PI;
            let d = Vec3::new(
                theta.sin() * phi.sin(),
                theta.cos(),
                -theta.sin() * phi.cos(),
            );
            radiance(d).to_array()
        })
        .collect();
    EnvironmentSource::Equirect(Arc::new(HdrImage::new(w, h, pixels)))
}

/// `smooth_sky` with a small bright spot, which a box filter spreads.
fn sky_with_a_spot(d: Vec3) -> Vec3 {
    let spot = if d.dot(Vec3::new(0.6, 0.7, -0.4).normalize()) > 0.998 {
        20.0
    } else {
        0.0
    };
    smooth_sky(d) + Vec3::splat(spot)
}

#[test]
fn the_sh_of_box_filtered_faces_is_the_closed_form_and_the_full_resolution_one() {
    // 1100² faces go up as 550², and the SH is projected from those.
    let gpu = gpu();
    let coded = test_environment(gl_faces(1100, direction_colour));
    let cube = EnvironmentGpu::new(&gpu.device, &gpu.queue, &coded);
    assert_eq!(cube.face_size, 550);
    // Radiance (d + 1)/2 gives E(n) = π/2 + (π/3) n in each channel, which
    // an order-2 SH holds exactly.
    let mut worst = 0.0f32;
    for d in probe_directions() {
        let n = d.normalize();
        let want = Vec3::splat(PI / 2.0) + n * (PI / 3.0);
        worst = worst.max((cube.irradiance.irradiance(n) - want).abs().max_element());
    }
    println!("box-filtered coded faces: worst SH irradiance error {worst:.6}");
    assert!(worst < 1e-4, "worst irradiance error {worst}");
    // Against the projection of the full-resolution faces.
    for source in [
        gl_faces(1100, sky_with_a_spot),
        panorama(4100, 2050, sky_with_a_spot),
    ] {
        let env = test_environment(source);
        let full = env.irradiance_sh();
        let filtered = EnvironmentGpu::new(&gpu.device, &gpu.queue, &env).irradiance;
        let scale = full.coefficients[0].max_element();
        let worst = full
            .coefficients
            .iter()
            .zip(filtered.coefficients)
            .map(|(a, b)| (*a - b).abs().max_element())
            .fold(0.0f32, f32::max);
        println!(
            "SH from the filtered texels: worst coefficient difference {:.2e} of the first",
            worst / scale
        );
        assert!(
            worst < 1e-5 * scale,
            "worst coefficient difference {worst} (first {scale})"
        );
    }
}
