//! The reference under cube faces written from the OpenGL table in the test
//! (never by the project's own mapping), loaded through the normal loader:
//! a convex sphere, which nothing occludes, is lit from the coded
//! directions, with cosine and with environment sampling; a cube and the
//! panorama of the same sky light a scene alike.

mod common;
#[path = "../../scene/tests/common/gl_cube.rs"]
mod gl_cube;

use common::*;
use gl_cube::*;
use glam::{Mat4, Vec3};
use ssdo_reference::{ReferenceSettings, Sampling, Visibility, render};
use ssdo_scene::loaders::load_environment;
use ssdo_scene::{Camera, Environment, primitives};

#[test]
fn a_sphere_is_lit_from_the_coded_directions() {
    // Radiance (ω + 1)/2 on a unit sphere of albedo ρ: direct ρ (1/2 + n/3)
    // at normal n, for every n.
    let env = load_gl_cube("reference-coded", 32, direction_colour);
    let rho = 0.8;
    let ball = object(
        primitives::sphere(1.0, 256),
        Mat4::IDENTITY,
        Vec3::splat(rho),
    );
    let s = scene(vec![ball], env, vec![]);
    for sampling in [Sampling::Cosine, Sampling::CosineAndEnvironment] {
        let mut settings = settings(4096, Visibility::Full, 1.0);
        settings.sampling = sampling;
        let mut worst = (0.0f32, Vec3::ZERO);
        for n in probe_directions() {
            // Off the tessellation's vertices and seams, where a hit can
            // fall between triangles.
            let n = (n + Vec3::new(0.013, 0.007, -0.011)).normalize();
            let camera = Camera {
                position: n * 3.0,
                look_at: Vec3::ZERO,
                up: if n.y.abs() > 0.9 { Vec3::Z } else { Vec3::Y },
                fov_y_deg: 1.0,
                near: 0.01,
            };
            let p = shade_point(&s, camera, &settings);
            assert!(p.geometry);
            let want = (Vec3::splat(0.5) + n / 3.0) * rho;
            let err = (p.direct - want).abs().max_element();
            if err > worst.0 {
                worst = (err, n);
            }
        }
        println!(
            "direction-coded cube, reference ({sampling:?}): worst error {:.4} at {}",
            worst.0, worst.1
        );
        // 4096 samples: a standard error under 0.004; a mirrored cube is
        // off by up to 0.5 here.
        assert!(
            worst.0 < 0.02,
            "{sampling:?}: worst error {} at {}",
            worst.0,
            worst.1
        );
    }
}

#[test]
fn a_cube_and_the_panorama_of_the_same_sky_light_a_scene_alike() {
    let cube = load_gl_cube("reference-cube-vs-pano", 128, smooth_sky);
    let dir = ScratchDir::new("reference-pano");
    let path = dir.path().join("sky.hdr");
    write_equirect_hdr(&path, 1024, 512, smooth_sky);
    let pano = test_environment(load_environment(&path).unwrap());
    let objects = vec![
        floor(Vec3::splat(0.7)),
        object(
            primitives::cuboid(Vec3::new(1.0, 1.2, 0.8)),
            Mat4::from_translation(Vec3::new(-0.8, 0.6, 0.0)),
            Vec3::splat(0.6),
        ),
        object(
            primitives::sphere(0.6, 64),
            Mat4::from_translation(Vec3::new(0.9, 0.6, 0.3)),
            Vec3::splat(0.8),
        ),
    ];
    let settings = ReferenceSettings {
        width: 32,
        height: 24,
        spp: 64,
        visibility: Visibility::Full,
        radius: 1.0,
        seed: 5,
        // The same directions for both: only the environment differs.
        sampling: Sampling::Cosine,
        ..ReferenceSettings::default()
    };
    for (eye, look) in [
        (Vec3::new(0.5, 2.0, 4.0), Vec3::new(0.0, 0.5, 0.0)),
        (Vec3::new(-3.0, 1.5, -3.0), Vec3::new(0.0, 0.5, 0.0)),
    ] {
        let frame = |env: &Environment| {
            let mut s = scene(objects.clone(), env.clone(), vec![]);
            s.camera = Camera {
                position: eye,
                look_at: look,
                ..Camera::default()
            };
            render(&s, &settings, &|_, _| {}).unwrap()
        };
        let (a, b) = (frame(&cube), frame(&pano));
        for (name, x, y) in [
            ("direct", &a.direct, &b.direct),
            ("indirect", &a.indirect, &b.indirect),
            ("final", &a.final_, &b.final_),
        ] {
            let diff: f32 = x
                .iter()
                .zip(y.iter())
                .map(|(p, q)| (Vec3::from(*p) - Vec3::from(*q)).abs().element_sum())
                .sum();
            let total: f32 = y.iter().map(|q| Vec3::from(*q).element_sum()).sum();
            let rel = diff / total;
            println!("cube vs panorama, reference {name} from {eye}: {rel:.4}");
            assert!(rel < 0.01, "{name}: relative difference {rel}");
        }
    }
}
