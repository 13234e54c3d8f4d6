//! Cube faces and panoramas addressed as OpenGL addresses them, checked
//! against files written from the OpenGL table and the panorama convention
//! in the test (never from the project's own mapping), loaded through the
//! normal loader path: the CPU lookup and the SH return the colour coded for
//! each direction, a seamless skybox stays seamless across every edge, and
//! the procedural sky's sun lies where its azimuth says.

#[path = "common/gl_cube.rs"]
mod gl_cube;

use std::f32::consts::PI;

use gl_cube::*;
use ssdo_scene::environment::{Environment, EnvironmentSource};
use ssdo_scene::loaders::load_environment;
use ssdo_scene::{SkyParams, Vec3};

/// Largest channel difference between the lookup and `truth` over the probe
/// directions, with the worst direction.
fn worst_error(env: &Environment, truth: impl Fn(Vec3) -> Vec3) -> (f32, Vec3) {
    probe_directions()
        .into_iter()
        .map(|d| ((env.radiance(d) - truth(d)).abs().max_element(), d))
        .fold((0.0, Vec3::ZERO), |a, b| if b.0 > a.0 { b } else { a })
}

#[test]
fn a_direction_coded_cube_reads_back_the_direction_everywhere() {
    let env = load_gl_cube("coded-cube", 64, direction_colour);
    let (worst, at) = worst_error(&env, direction_colour);
    println!("direction-coded cube, CPU lookup: worst error {worst:.4} at {at}");
    // Bilinear, clamped at a face's edge: half a texel of a gradient of ½.
    assert!(worst < 0.01, "worst error {worst} at {at}");
}

#[test]
fn the_sh_of_a_direction_coded_cube_is_its_linear_field() {
    // L(ω) = (ω + 1)/2 per channel: E(n) = π/2 + (π/3) n exactly, and the
    // order-2 projection of L is L itself.
    let env = load_gl_cube("coded-sh", 32, direction_colour);
    let sh = env.irradiance_sh();
    let mut worst = 0.0f32;
    for n in probe_directions() {
        let e = sh.irradiance(n);
        let want = Vec3::splat(PI / 2.0) + n * (PI / 3.0);
        worst = worst.max((e - want).abs().max_element() / PI);
        let l = sh.radiance(n);
        worst = worst.max((l - direction_colour(n)).abs().max_element());
    }
    println!("direction-coded cube, SH: worst error {worst:.5}");
    assert!(worst < 2e-3, "worst error {worst}");
}

/// Points along each of the cube's twelve edges, each as the pair of
/// directions `across` apart on either side of it (first on the face of
/// `axis a`, second on the face of `axis b`).
fn edge_pairs(across: f32) -> Vec<(Vec3, Vec3)> {
    let axes = [Vec3::X, Vec3::Y, Vec3::Z];
    let mut pairs = Vec::new();
    for a in 0..3 {
        for b in a + 1..3 {
            let c = 3 - a - b;
            for sa in [-1.0f32, 1.0] {
                for sb in [-1.0f32, 1.0] {
                    for k in -4..=4 {
                        let along = k as f32 * 0.2;
                        let p = axes[a] * sa + axes[b] * sb + axes[c] * along;
                        let step = (axes[a] * sa - axes[b] * sb) * (across / 2.0);
                        pairs.push(((p + step).normalize(), (p - step).normalize()));
                    }
                }
            }
        }
    }
    pairs
}

#[test]
fn a_seamless_skybox_is_continuous_across_every_edge() {
    let size = 64;
    let env = load_gl_cube("seamless", size, smooth_sky);
    // Half a texel apart (face coordinates span 2 over `size` texels).
    let pairs = edge_pairs(1.0 / size as f32);
    assert_eq!(pairs.len(), 12 * 9);
    let mut worst = 0.0f32;
    for (d1, d2) in pairs {
        let (c1, c2) = (env.radiance(d1), env.radiance(d2));
        worst = worst.max((c1 - c2).abs().max_element());
    }
    println!("seamless skybox, CPU lookup: worst jump across an edge {worst:.4}");
    // Clamped bilinear reads each side half a texel inside its face, where
    // the function differs by under 0.02; a mirrored or misplaced face
    // breaks by tenths.
    assert!(worst < 0.03, "worst jump across an edge {worst}");
    let (err, at) = worst_error(&env, smooth_sky);
    assert!(err < 0.03, "worst error {err} at {at}");
}

#[test]
fn a_direction_coded_panorama_has_minus_z_in_the_middle_and_plus_x_at_three_quarters() {
    let dir = ScratchDir::new("coded-panorama");
    let path = dir.path().join("coded.hdr");
    write_equirect_hdr(&path, 512, 256, direction_colour);
    let env = test_environment(load_environment(&path).unwrap());
    let (worst, at) = worst_error(&env, direction_colour);
    println!("direction-coded panorama, CPU lookup: worst error {worst:.4} at {at}");
    // Shared-exponent RGB keeps about 1/256 of the largest channel.
    assert!(worst < 0.01, "worst error {worst} at {at}");
    // The landmarks, by the texels themselves.
    let EnvironmentSource::Equirect(img) = &env.source else {
        panic!()
    };
    let at_uv = |u: f32, v: f32| {
        img.texel(
            (u * img.width as f32) as u32,
            ((v * img.height as f32) as u32).min(img.height - 1),
        )
    };
    let close = |a: Vec3, b: Vec3| (a - b).abs().max_element() < 0.02;
    assert!(close(at_uv(0.5, 0.5), direction_colour(-Vec3::Z)));
    assert!(close(at_uv(0.75, 0.5), direction_colour(Vec3::X)));
    assert!(close(at_uv(0.25, 0.5), direction_colour(-Vec3::X)));
    assert!(close(at_uv(0.3, 0.0), direction_colour(Vec3::Y)));
}

#[test]
fn the_sun_lies_where_its_elevation_and_azimuth_say() {
    // Azimuth is a compass bearing: 0 towards -Z, 90 towards +X; the
    // bearing of a direction is atan2(x, -z).
    for (elevation, azimuth) in [
        (30.0f32, 120.0f32),
        (10.0, 0.0),
        (45.0, 90.0),
        (20.0, -60.0),
    ] {
        let sky = SkyParams {
            sun_elevation_deg: elevation,
            sun_azimuth_deg: azimuth,
            sun_strength: 1.0,
        };
        let env = Environment::sky(sky);
        let EnvironmentSource::Equirect(img) = &env.source else {
            panic!()
        };
        let brightest = (0..img.width * img.height)
            .max_by(|&a, &b| {
                let l = |i: u32| img.pixels[i as usize][0];
                l(a).total_cmp(&l(b))
            })
            .unwrap();
        let (x, y) = (brightest % img.width, brightest / img.width);
        // Back to a direction by the convention, written out here.
        let phi = ((x as f32 + 0.5) / img.width as f32 - 0.5) * 2.0 * PI;
        let theta = (y as f32 + 0.5) / img.height as f32 * PI;
        let d = Vec3::new(
            theta.sin() * phi.sin(),
            theta.cos(),
            -theta.sin() * phi.cos(),
        );
        let bearing = d.x.atan2(-d.z).to_degrees();
        let wrapped = (bearing - azimuth + 540.0).rem_euclid(360.0) - 180.0;
        let height = d.y.asin().to_degrees();
        assert!(wrapped.abs() < 1.0, "azimuth {azimuth}: bearing {bearing}");
        assert!(
            (height - elevation).abs() < 1.0,
            "elevation {elevation}: {height}"
        );
        assert!(d.dot(sky.sun_direction()) > 0.999);
    }
}
