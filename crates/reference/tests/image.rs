//! Whole images: determinism across runs and thread counts, the standard
//! error estimate, the sky, progress reports and settings validation.

mod common;

use std::sync::Mutex;

use common::*;
use glam::{Mat4, Vec3};
use ssdo_reference::{ReferenceImage, ReferenceSettings, Sampling, Term, Visibility, render};
use ssdo_scene::{Camera, Environment, Scene, SkyParams, primitives};

fn small(spp: u32, seed: u64) -> ReferenceSettings {
    ReferenceSettings {
        width: 24,
        height: 16,
        spp,
        visibility: Visibility::Full,
        radius: 0.5,
        environment_intensity: 1.0,
        light_intensity: 1.0,
        seed,
        ..ReferenceSettings::default()
    }
}

fn render_on(threads: usize, scene: &Scene, settings: &ReferenceSettings) -> ReferenceImage {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(|| render(scene, settings, &|_, _| {}).unwrap())
}

#[test]
fn renders_are_deterministic_for_any_thread_count() {
    let scene = Scene::load("default").unwrap();
    let settings = small(4, 7);
    let a = render(&scene, &settings, &|_, _| {}).unwrap();
    let b = render(&scene, &settings, &|_, _| {}).unwrap();
    assert_eq!(a, b, "same seed, same image");
    let one = render_on(1, &scene, &settings);
    let two = render_on(2, &scene, &settings);
    let three = render_on(3, &scene, &settings);
    assert_eq!(one, two, "1 thread vs 2");
    assert_eq!(one, three, "1 thread vs 3");
    assert_eq!(a, one);
    let other = render(&scene, &small(4, 8), &|_, _| {}).unwrap();
    assert_ne!(a.direct, other.direct, "another seed, other samples");
    assert_eq!(a.light, other.light, "light is not sampled");
    assert!(a.geometry.iter().any(|&g| g) && a.geometry.iter().any(|&g| !g));
}

#[test]
fn standard_error_shrinks_as_one_over_sqrt_spp() {
    let scene = Scene::load("default").unwrap();
    let coarse = render(&scene, &small(16, 1), &|_, _| {})
        .unwrap()
        .standard_error;
    let fine = render(&scene, &small(64, 1), &|_, _| {})
        .unwrap()
        .standard_error;
    for (name, c, f) in [
        ("direct", coarse.direct, fine.direct),
        ("indirect", coarse.indirect, fine.indirect),
        ("final", coarse.final_, fine.final_),
    ] {
        assert!(c > 0.0 && f > 0.0, "{name}: {c} {f}");
        let ratio = c / f;
        assert!(
            (1.6..2.5).contains(&ratio),
            "{name}: 4x spp gives {ratio}x less error"
        );
    }
    let single = render(&scene, &small(1, 1), &|_, _| {})
        .unwrap()
        .standard_error;
    assert!(single.direct.is_nan(), "no variance from one sample");
}

/// The error estimate means what it says: over independent renders, the
/// pixel values scatter around their mean by about the estimated standard
/// error.
#[test]
fn standard_error_matches_the_scatter_between_seeds() {
    let scene = Scene::load("cornell").unwrap();
    let mut settings = small(16, 0);
    settings.width = 12;
    settings.height = 12;
    let renders: Vec<_> = (0..8)
        .map(|seed| {
            settings.seed = seed;
            render(&scene, &settings, &|_, _| {}).unwrap()
        })
        .collect();
    let estimated = renders.iter().map(|r| r.standard_error.direct).sum::<f32>() / 8.0;
    let (mut var, mut mean, mut count) = (0.0f64, 0.0f64, 0.0f64);
    for i in 0..renders[0].direct.len() {
        if !renders[0].geometry[i] {
            continue;
        }
        for c in 0..3 {
            let v: Vec<f64> = renders.iter().map(|r| r.direct[i][c] as f64).collect();
            let m = v.iter().sum::<f64>() / 8.0;
            var += v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / 7.0;
            mean += m;
            count += 1.0;
        }
    }
    let observed = ((var / count).sqrt() / (mean / count)) as f32;
    let ratio = observed / estimated;
    assert!(
        (0.8..1.25).contains(&ratio),
        "observed {observed} vs estimated {estimated}"
    );
}

#[test]
fn sky_pixels_show_the_environment() {
    let env = Environment::sky(SkyParams::default());
    let mut s = scene(
        vec![object(
            primitives::plane(4.0, 4.0),
            Mat4::IDENTITY,
            Vec3::splat(0.5),
        )],
        env.clone(),
        vec![],
    );
    s.camera = Camera {
        position: Vec3::new(0.0, 1.0, 3.0),
        look_at: Vec3::new(0.0, 1.5, 0.0),
        ..Camera::default()
    };
    let mut settings = small(2, 0);
    settings.environment_intensity = 0.7;
    let image = render(&s, &settings, &|_, _| {}).unwrap();
    let mut sky = 0;
    for y in 0..settings.height {
        for x in 0..settings.width {
            let i = (y * settings.width + x) as usize;
            if image.geometry[i] {
                continue;
            }
            sky += 1;
            let (_, d) = s.camera.primary_ray(x, y, settings.width, settings.height);
            assert_eq!(image.at(Term::Final, x, y), env.radiance(d) * 0.7);
            for t in [Term::Light, Term::Direct, Term::Indirect] {
                assert_eq!(image.at(t, x, y), Vec3::ZERO);
            }
        }
    }
    assert!(sky > 100 && sky < 24 * 16, "{sky} sky pixels");
}

#[test]
fn progress_counts_every_row_in_order() {
    let scene = Scene::load("cornell").unwrap();
    let calls = Mutex::new(Vec::new());
    render(&scene, &small(1, 0), &|done, total| {
        calls.lock().unwrap().push((done, total));
    })
    .unwrap();
    let calls = calls.into_inner().unwrap();
    let expected: Vec<(u64, u64)> = (1..=16).map(|d| (d, 16)).collect();
    assert_eq!(calls, expected);
}

#[test]
fn impossible_settings_are_errors() {
    let scene = Scene::load("cornell").unwrap();
    let good = small(1, 0);
    let bad = [
        ReferenceSettings { spp: 0, ..good },
        ReferenceSettings { width: 0, ..good },
        ReferenceSettings { height: 0, ..good },
        ReferenceSettings {
            width: 100_000,
            ..good
        },
        ReferenceSettings {
            radius: 0.0,
            ..good
        },
        ReferenceSettings {
            radius: -1.0,
            ..good
        },
        ReferenceSettings {
            radius: f32::NAN,
            ..good
        },
        ReferenceSettings {
            environment_intensity: -1.0,
            ..good
        },
        ReferenceSettings {
            light_intensity: f32::INFINITY,
            ..good
        },
    ];
    for settings in bad {
        let err = render(&scene, &settings, &|_, _| {}).unwrap_err();
        assert!(err.starts_with("reference "), "{err}");
    }
    let mut broken = scene.clone();
    broken.camera.fov_y_deg = 0.0;
    assert!(render(&broken, &good, &|_, _| {}).is_err());
    assert_eq!("near".parse(), Ok(Visibility::Near));
    assert_eq!("Full".parse(), Ok(Visibility::Full));
    assert!("far".parse::<Visibility>().is_err());
    assert_eq!("indirect".parse(), Ok(Term::Indirect));
    assert_eq!("mis".parse(), Ok(Sampling::CosineAndEnvironment));
    assert_eq!("Cosine".parse(), Ok(Sampling::Cosine));
    assert!("uniform".parse::<Sampling>().is_err());
    assert_eq!(Sampling::default().to_string(), "mis");
}
