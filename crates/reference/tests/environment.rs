//! Importance sampling of the environment: a small bright sun over an open
//! plane against its exact integral, the noise cosine sampling alone would
//! have there, and agreement of the two samplings where geometry occludes.

mod common;

use std::f64::consts::PI;
use std::sync::Arc;

use common::*;
use glam::Vec3;
use ssdo_reference::{ReferenceSettings, Sampling, Visibility, render};
use ssdo_scene::{Environment, EnvironmentSource, HdrImage, SkyParams, environment};

const RHO: f32 = 0.6;
/// Panorama size: texels of 0.5° × 0.5°.
const W: u32 = 720;
const H: u32 = 360;
/// The sun: one texel, 40.25° from the zenith.
const SUN: (u32, u32) = (500, 80);
const SUN_RADIANCE: f32 = 1000.0;
const BACKGROUND: f32 = 0.05;

fn sun_sky() -> Environment {
    let mut pixels = vec![[BACKGROUND; 3]; (W * H) as usize];
    pixels[(SUN.1 * W + SUN.0) as usize] = [SUN_RADIANCE; 3];
    Environment {
        source: EnvironmentSource::Equirect(Arc::new(HdrImage::new(W, H, pixels))),
        sky: None,
        intensity: 1.0,
        description: "sun".into(),
    }
}

/// The bilinear lookup of the sun texel's weight at texel coordinates
/// (dx, dy) from its centre: the tent (1 - |dx|)(1 - |dy|).
fn tent(dx: f64, dy: f64) -> f64 {
    (1.0 - dx.abs()).max(0.0) * (1.0 - dy.abs()).max(0.0)
}

/// ∫ tent·cos θ dω and ∫ tent²·cos θ dω over the sun's footprint (2 × 2
/// texels around its centre), by the midpoint rule. Everything else of the
/// panorama is the background: L(ω) = b + (S - b)·tent(ω).
fn sun_integrals() -> (f64, f64) {
    let n = 400;
    let step = 2.0 / n as f64;
    let texel = (PI / H as f64) * (2.0 * PI / W as f64);
    let (mut t1, mut t2) = (0.0, 0.0);
    for a in 0..n {
        let dy = -1.0 + (a as f64 + 0.5) * step;
        let theta = (SUN.1 as f64 + 0.5 + dy) / H as f64 * PI;
        for b in 0..n {
            let dx = -1.0 + (b as f64 + 0.5) * step;
            let t = tent(dx, dy);
            let d_omega = theta.sin() * texel * step * step;
            t1 += t * theta.cos() * d_omega;
            t2 += t * t * theta.cos() * d_omega;
        }
    }
    (t1, t2)
}

/// The environment is what the integrals assume.
#[test]
fn the_sun_sky_is_a_tent_on_a_background() {
    let env = sun_sky();
    for (dx, dy) in [(0.0, 0.0), (0.3, -0.6), (-0.9, 0.2), (1.2, 0.0)] {
        let uv = glam::Vec2::new(
            (SUN.0 as f32 + 0.5 + dx) / W as f32,
            (SUN.1 as f32 + 0.5 + dy) / H as f32,
        );
        let l = env.radiance(environment::equirect_to_dir(uv)).x as f64;
        let expected =
            BACKGROUND as f64 + (SUN_RADIANCE - BACKGROUND) as f64 * tent(dx as f64, dy as f64);
        assert!((l - expected).abs() < 1e-3 * expected, "{l} vs {expected}");
    }
}

/// An open plane under a 0.5° sun of radiance 1000 that brings about a
/// fifth of the irradiance. Every pixel of a 32 × 32 image estimates the
/// same value from 256 samples; their mean must be within 1 % of the exact
/// direct term, whose standard error is far below 1 %. Cosine sampling
/// alone, at the same samples, would be tens of times noisier: it finds the
/// sun about once in 80 000 rays.
#[test]
fn a_small_sun_over_an_open_plane() {
    let mut scene = scene(vec![floor(Vec3::splat(RHO))], sun_sky(), vec![]);
    scene.camera = looking_down_at(Vec3::ZERO, 2.0);
    let (t1, t2) = sun_integrals();
    let (b, s, rho) = (BACKGROUND as f64, SUN_RADIANCE as f64, RHO as f64);
    let exact = rho / PI * (b * PI + (s - b) * t1);
    let sun_share = (s - b) * t1 / (b * PI + (s - b) * t1);
    assert!((0.1..0.3).contains(&sun_share), "sun share {sun_share}");

    // One cosine-distributed sample is ρ·L(ω): its relative standard
    // deviation from the moments of L under cos θ / π.
    let m1 = rho * (b + (s - b) * t1 / PI);
    let m2 = rho * rho * (b * b + 2.0 * b * (s - b) * t1 / PI + (s - b).powi(2) * t2 / PI);
    assert!((m1 - exact).abs() < 1e-9 * exact);
    let cosine_deviation = (m2 - m1 * m1).sqrt() / m1;

    let spp = 256;
    let settings = |visibility, sampling| ReferenceSettings {
        width: 32,
        height: 32,
        spp,
        visibility,
        radius: 0.5,
        seed: 11,
        sampling,
        ..ReferenceSettings::default()
    };
    let mean_of =
        |values: &[[f32; 3]]| values.iter().map(|v| v[0] as f64).sum::<f64>() / values.len() as f64;
    let pixels = 32.0 * 32.0f64;
    for visibility in [Visibility::Near, Visibility::Full] {
        let image = render(
            &scene,
            &settings(visibility, Sampling::CosineAndEnvironment),
            &|_, _| {},
        )
        .unwrap();
        assert!(image.geometry.iter().all(|&g| g));
        let per_pixel = image.standard_error.direct as f64;
        // Independent pixels of one value: the error of their mean.
        let of_mean = per_pixel / pixels.sqrt();
        let mean = mean_of(&image.direct);
        let err = (mean - exact).abs() / exact;
        println!(
            "{visibility}: direct {mean:.5} vs {exact:.5} (error {err:.4}), standard error \
             {of_mean:.4} of the mean, {per_pixel:.4} per pixel; cosine alone {:.4} per pixel",
            cosine_deviation / (spp as f64).sqrt()
        );
        assert!(err < 0.01, "{visibility}: {mean} vs {exact}");
        assert!(of_mean < 0.01, "{visibility}: standard error {of_mean}");
        assert!(
            err < 4.0 * of_mean,
            "{visibility}: error {err} vs {of_mean}"
        );
        assert!(
            per_pixel * 5.0 < cosine_deviation / (spp as f64).sqrt(),
            "{visibility}: MIS {per_pixel} per pixel vs cosine {}",
            cosine_deviation / (spp as f64).sqrt()
        );
        assert!(image.indirect.iter().all(|v| *v == [0.0; 3]));

        // Cosine sampling alone, the same samples: it misses the sun (a
        // fifth low) or hits it a few times (far too high, and noisy).
        let cosine = render(&scene, &settings(visibility, Sampling::Cosine), &|_, _| {}).unwrap();
        let cosine_err = (mean_of(&cosine.direct) - exact).abs() / exact;
        let cosine_of_mean = cosine.standard_error.direct as f64 / pixels.sqrt();
        println!("{visibility}: cosine error {cosine_err:.4}, standard error {cosine_of_mean:.4}");
        assert!(cosine_err.max(cosine_of_mean) > 5.0 * of_mean);
    }
}

/// A uniform environment has nothing to importance-sample: both samplings
/// render the same image, sample for sample.
#[test]
fn uniform_environments_render_as_with_cosine_sampling() {
    let scene = ssdo_scene::Scene::load("cornell").unwrap();
    let mut settings = ReferenceSettings {
        width: 16,
        height: 12,
        spp: 8,
        seed: 4,
        ..ReferenceSettings::default()
    };
    let mis = render(&scene, &settings, &|_, _| {}).unwrap();
    settings.sampling = Sampling::Cosine;
    let cosine = render(&scene, &settings, &|_, _| {}).unwrap();
    assert_eq!(mis, cosine);
}

/// Where geometry hides part of the sky, both samplings estimate the same
/// terms: a point beside a red wall under the procedural sky, its sun
/// behind the wall or in front of it, with near and full visibility. With
/// the sun in view, sampling the environment is much less noisy; with the
/// sun hidden it gains nothing (its rays towards the sun are blocked).
#[test]
fn environment_sampling_agrees_with_cosine_sampling_beside_a_wall() {
    let red = Vec3::new(0.9, 0.2, 0.1);
    for azimuth in [-90.0, 90.0] {
        let sky = Environment::sky(SkyParams {
            sun_elevation_deg: 35.0,
            sun_azimuth_deg: azimuth,
            sun_strength: 1.0,
        });
        let s = scene(vec![floor(Vec3::splat(0.8)), wall(red)], sky, vec![]);
        let camera = looking_down_at(Vec3::new(0.3, 0.0, 0.0), 1.0);
        for visibility in [Visibility::Near, Visibility::Full] {
            let mut st = settings(65536, visibility, 0.5);
            let mis = shade_point(&s, camera, &st);
            st.sampling = Sampling::Cosine;
            let cosine = shade_point(&s, camera, &st);
            for (term, a, b, va, vb) in [
                (
                    "direct",
                    mis.direct,
                    cosine.direct,
                    mis.variance.direct,
                    cosine.variance.direct,
                ),
                (
                    "indirect",
                    mis.indirect,
                    cosine.indirect,
                    mis.variance.indirect,
                    cosine.variance.indirect,
                ),
            ] {
                let sigma = (va + vb).powf(0.5);
                let z = ((a - b).abs() / sigma).max_element();
                println!(
                    "azimuth {azimuth} {visibility} {term}: {a} ± {} vs {b} ± {} ({z:.2} σ)",
                    va.powf(0.5),
                    vb.powf(0.5)
                );
                assert!(a.x > 0.0, "{term} lit");
                assert!(z < 4.5, "{term}: {a} vs {b}, {z} σ");
                if term == "direct" && azimuth > 0.0 {
                    assert!(
                        va.x * 4.0 < vb.x,
                        "environment sampling helps: {va} vs {vb}"
                    );
                }
            }
        }
    }
}
