//! The foundation of the frame on the test adapter: G-buffer contents,
//! the Blinn-Phong lighting pass, the environment cube, determinism.

mod common;

use std::f32::consts::PI;
use std::sync::Arc;

use common::*;
use glam::{Vec2, Vec3};
use ssdo_render::env::EnvironmentGpu;
use ssdo_render::{Settings, View, readback};
use ssdo_scene::environment::{cube_to_dir, dir_to_equirect, equirect_to_dir};
use ssdo_scene::{Environment, EnvironmentSource, HdrImage, PointLight};

fn facing_wall_scene(distance: f32) -> ssdo_scene::Scene {
    // A large wall at z = 0 facing +Z, the camera on the axis looking at it.
    let wall = cuboid(
        Vec3::new(40.0, 40.0, 0.1),
        Vec3::new(0.0, 0.0, -0.05),
        Vec3::splat(0.6),
    );
    scene(
        vec![wall],
        Environment::uniform(Vec3::ONE),
        camera(Vec3::new(0.0, 0.0, distance), Vec3::ZERO),
        vec![PointLight::new(
            Vec3::new(1.0, 2.0, 1.5),
            Vec3::new(1.0, 0.5, 0.25),
            4.0,
        )],
    )
}

#[test]
fn gbuffer_holds_the_normal_and_depth_of_a_plane_facing_the_camera() {
    let gpu = gpu();
    let s = facing_wall_scene(3.0);
    let f = render(&gpu, &s, &common::without_far_field(), 64, 48, View::Final);
    for i in 0..f.depth.len() {
        assert!(f.has_geometry(i));
        // View space: the wall faces the camera, +Z.
        assert!(
            (f.normal[i] - Vec3::Z).length() < 1e-3,
            "normal {}",
            f.normal[i]
        );
        // Depth reconstructs to the view distance 3 for every pixel.
        let z = f.uniforms.depth_b / (f.depth[i] + f.uniforms.depth_a);
        assert!((z - 3.0).abs() < 1e-4, "view depth {z}");
        // Albedo 0.6 = 153/255 exactly.
        assert!((f.albedo[i].truncate() - Vec3::splat(0.6)).length() < 1e-6);
    }
    // The world position of the centre pixel lies on the wall.
    let p = f.world_position(f.index(32, 24));
    assert!(
        p.z.abs() < 1e-4 && p.x.abs() < 0.1 && p.y.abs() < 0.1,
        "{p}"
    );
}

#[test]
fn lighting_matches_analytic_blinn_phong() {
    let gpu = gpu();
    let mut s = facing_wall_scene(3.0);
    s.objects[0].material.specular = 0.5;
    s.objects[0].material.shininess = 20.0;
    let (w, h) = (64, 48);
    let f = render(&gpu, &s, &common::without_far_field(), w, h, View::Light);
    let light = s.lights[0];
    let mut checked = 0;
    for (x, y) in [(10, 10), (32, 24), (50, 40), (5, 44)] {
        let i = f.index(x, y);
        let p = f.world_position(i);
        let n = Vec3::Z;
        let to_light = light.position - p;
        let d2 = to_light.length_squared();
        let l = to_light / d2.sqrt();
        let v = (s.camera.position - p).normalize();
        let e = light.radiant_intensity() * n.dot(l).max(0.0) / d2;
        let rho = Vec3::splat(0.6);
        let ks = 128.0 / 255.0; // 0.5 stored in 8 bits
        let hv = (l + v).normalize();
        let spec = ks * (20.0 + 8.0) / (8.0 * PI) * n.dot(hv).max(0.0).powf(20.0);
        let expected = rho / PI * e + e * spec;
        let got = f.view[i];
        let rel = (got - expected).length() / expected.length();
        assert!(rel < 2e-3, "pixel ({x},{y}): {got} vs {expected}");
        checked += 1;
    }
    assert_eq!(checked, 4);
}

#[test]
fn panoramas_land_on_the_right_cube_faces() {
    // Each panorama texel is coloured by its direction: (d + 1) / 2.
    let (w, h) = (256, 128);
    let pixels = (0..w * h)
        .map(|i| {
            let uv = Vec2::new(
                ((i % w) as f32 + 0.5) / w as f32,
                ((i / w) as f32 + 0.5) / h as f32,
            );
            ((equirect_to_dir(uv) + 1.0) * 0.5).to_array()
        })
        .collect();
    let env = Environment {
        source: EnvironmentSource::Equirect(Arc::new(HdrImage::new(w, h, pixels))),
        sky: None,
        intensity: 1.0,
        description: "direction-coloured panorama".into(),
    };
    let gpu = gpu();
    let cube = EnvironmentGpu::new(&gpu.device, &gpu.queue, &env);
    assert_eq!(cube.face_size, 64);
    let n = cube.face_size;
    let mut worst = 0.0f32;
    for face in 0..6 {
        let texels = readback::read_rgba16f_layer(&gpu, &cube.cube, 0, face);
        for y in (0..n).step_by(5) {
            for x in (0..n).step_by(5) {
                let uv = Vec2::new((x as f32 + 0.5) / n as f32, (y as f32 + 0.5) / n as f32);
                let d = cube_to_dir(face as usize, uv).normalize();
                // Skip the seam column of the panorama (u wraps at +Z).
                let u = dir_to_equirect(d).x;
                if !(0.02..=0.98).contains(&u) {
                    continue;
                }
                let expected = (d + 1.0) * 0.5;
                let t = texels[(y * n + x) as usize];
                worst = worst.max((Vec3::new(t[0], t[1], t[2]) - expected).abs().max_element());
            }
        }
    }
    // Bilinear over a 1.4-degree texel, stored in 16-bit floats.
    assert!(worst < 0.02, "worst texel error {worst}");
}

#[test]
fn cube_faces_keep_their_layer_and_mips_average_them() {
    let colours = [
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 1.0],
        [1.0, 0.0, 1.0],
    ];
    let faces: [HdrImage; 6] =
        std::array::from_fn(|f| HdrImage::new(16, 16, vec![colours[f]; 256]));
    let env = Environment {
        source: EnvironmentSource::CubeFaces(Arc::new(faces)),
        sky: None,
        intensity: 1.0,
        description: "coloured faces".into(),
    };
    let gpu = gpu();
    let cube = EnvironmentGpu::new(&gpu.device, &gpu.queue, &env);
    assert_eq!(cube.mip_levels, 5);
    for (face, c) in colours.iter().enumerate() {
        let texels = readback::read_rgba16f_layer(&gpu, &cube.cube, 0, face as u32);
        let centre = texels[8 * 16 + 8];
        assert_eq!(&centre[..3], c, "face {face}");
    }
    // The 1x1 level of +X (red) mixes it with its four neighbours through
    // seamless filtering at the face corners, never with -X (green). Each
    // corner averages +X with one of ±Y (blue, yellow) and one of ±Z (cyan,
    // magenta): red (1 + ½ + ½) / 3, green (0 + ½ + ½) / 3, blue (0 + ½ + 1) / 3.
    let last = readback::read_rgba16f_layer(&gpu, &cube.cube, 4, 0)[0];
    let expected = [2.0 / 3.0, 1.0 / 3.0, 0.5];
    for c in 0..3 {
        assert!((last[c] - expected[c]).abs() < 0.01, "{last:?}");
    }
}

#[test]
fn two_renders_are_bit_identical() {
    let gpu = gpu();
    let s = ssdo_scene::builtin::default_scene();
    let a = render(&gpu, &s, &common::without_far_field(), 96, 64, View::Final);
    let b = render(&gpu, &s, &common::without_far_field(), 96, 64, View::Final);
    assert_eq!(a.display, b.display);
    assert!(
        a.view
            .iter()
            .zip(&b.view)
            .all(|(x, y)| x.to_array().map(f32::to_bits) == y.to_array().map(f32::to_bits))
    );
}

/// The reference and `compare` tonemap CPU images with `display_srgb8`;
/// it must be the composite pass's transform, or errors would be measured
/// between two display curves.
#[test]
fn the_cpu_display_transform_is_the_composite_pass() {
    let gpu = gpu();
    let s = ssdo_scene::builtin::default_scene();
    for exposure in [-1.5, 0.0, 1.0] {
        let settings = Settings {
            exposure,
            ..common::without_far_field()
        };
        let f = render(&gpu, &s, &settings, 96, 64, View::Final);
        let mut worst = 0;
        let mut bright = 0;
        for (i, p) in f.view.iter().enumerate() {
            let cpu = ssdo_render::composite::display_srgb8(p.to_array(), exposure);
            let gpu_bytes = &f.display[i * 4..i * 4 + 3];
            for (a, b) in cpu.iter().zip(gpu_bytes) {
                worst = worst.max(a.abs_diff(*b));
            }
            bright += usize::from(cpu[1] > 128);
        }
        // One step of 8-bit rounding between float paths.
        assert!(worst <= 1, "exposure {exposure}: off by {worst}");
        assert!(bright > 0, "exposure {exposure}: a test of black pixels");
    }
}

#[test]
fn sky_pixels_show_the_environment_and_geometry_pixels_do_not() {
    let gpu = gpu();
    let mut s = ssdo_scene::builtin::default_scene();
    s.environment = Environment::uniform(Vec3::new(0.25, 0.5, 1.0));
    let f = render(&gpu, &s, &common::without_far_field(), 96, 64, View::Final);
    let mut sky_pixels = 0;
    for i in 0..f.depth.len() {
        if f.has_geometry(i) {
            assert_eq!(f.sky[i], Vec3::ZERO);
        } else {
            sky_pixels += 1;
            assert!((f.view[i] - Vec3::new(0.25, 0.5, 1.0)).length() < 1e-3);
        }
    }
    assert!(sky_pixels > 100);
}
