//! Environment light on unoccluded and half-occluded surfaces, against
//! analytic answers.

mod common;

use common::*;
use glam::{Mat4, Vec3};
use ssdo_reference::{ReferenceSettings, Visibility, render};
use ssdo_scene::{Camera, Environment, primitives};

const RHO: Vec3 = Vec3::new(0.5, 0.7, 0.9);
const L: Vec3 = Vec3::new(2.0, 1.0, 0.5);

#[test]
fn white_furnace_open_plane() {
    let mut scene = scene(
        vec![object(primitives::plane(20.0, 20.0), Mat4::IDENTITY, RHO)],
        Environment::uniform(L),
        vec![],
    );
    scene.camera = Camera {
        position: Vec3::new(0.0, 3.0, 4.0),
        look_at: Vec3::ZERO,
        fov_y_deg: 40.0,
        ..Camera::default()
    };
    for visibility in [Visibility::Near, Visibility::Full] {
        let settings = ReferenceSettings {
            width: 16,
            height: 16,
            spp: 256,
            visibility,
            radius: 0.5,
            environment_intensity: 1.5,
            light_intensity: 1.0,
            seed: 3,
            ..ReferenceSettings::default()
        };
        let image = render(&scene, &settings, &|_, _| {}).unwrap();
        assert!(
            image.geometry.iter().all(|&g| g),
            "the plane fills the view"
        );
        let expected = RHO * L * 1.5;
        for i in 0..image.direct.len() {
            assert_close(Vec3::from(image.direct[i]), expected, 0.01, "direct");
            assert_eq!(image.indirect[i], [0.0; 3], "a lone plane sends nothing");
            assert_eq!(image.light[i], [0.0; 3], "no lights");
            assert_close(Vec3::from(image.final_[i]), expected, 0.01, "final");
        }
    }
}

#[test]
fn white_furnace_top_of_a_sphere() {
    let scene = scene(
        vec![object(primitives::sphere(0.5, 64), Mat4::IDENTITY, RHO)],
        Environment::uniform(L),
        vec![],
    );
    let camera = looking_down_at(Vec3::new(0.0, 0.5, 0.0), 3.0);
    for visibility in [Visibility::Near, Visibility::Full] {
        let p = shade_point(&scene, camera, &settings(1024, visibility, 0.2));
        assert!(p.geometry);
        assert_close(p.direct, RHO * L, 0.01, "direct on the sphere top");
        assert_eq!(p.indirect, Vec3::ZERO, "a convex body does not see itself");
    }
}

/// Radiance only from a polar cap of half-angle 60° around +Y: a horizontal
/// plane receives ρ·L·sin²60° = 0.75 ρL. Uniform instead of
/// cosine-distributed directions would give (1 - cos 60°) ρL = 0.5 ρL.
#[test]
fn cosine_weighting_under_a_polar_cap() {
    let scene = scene(
        vec![object(primitives::plane(20.0, 20.0), Mat4::IDENTITY, RHO)],
        cap_sky(L, 32, 96),
        vec![],
    );
    let p = shade_point(
        &scene,
        looking_down_at(Vec3::new(0.3, 0.0, -0.2), 2.0),
        &settings(65536, Visibility::Full, 0.5),
    );
    assert_close(p.direct, RHO * L * 0.75, 0.01, "direct under the cap");
}

/// At the foot of an infinite wall, half of the cosine-weighted hemisphere
/// sees the wall: direct = ρL/2. The same holds at any distance from an
/// infinite wall; with near visibility, a wall farther than r hides nothing.
#[test]
fn foot_of_a_wall_sees_half_the_sky() {
    let scene = scene(
        vec![floor(RHO), wall(Vec3::splat(0.5))],
        Environment::uniform(L),
        vec![],
    );
    let open = RHO * L;
    for x in [0.002, 1.0] {
        let p = shade_point(
            &scene,
            looking_down_at(Vec3::new(x, 0.0, 0.0), 1.0),
            &settings(65536, Visibility::Full, 0.5),
        );
        assert_close(
            p.direct,
            open * 0.5,
            0.02,
            &format!("direct at {x} from the wall"),
        );
    }
    let near = shade_point(
        &scene,
        looking_down_at(Vec3::new(1.0, 0.0, 0.0), 1.0),
        &settings(4096, Visibility::Near, 0.5),
    );
    assert_close(near.direct, open, 0.01, "near visibility, wall beyond r");
    let near_foot = shade_point(
        &scene,
        looking_down_at(Vec3::new(0.002, 0.0, 0.0), 1.0),
        &settings(65536, Visibility::Near, 0.5),
    );
    // Within r of its foot the wall hides almost all of its half.
    assert!(near_foot.direct.x < open.x * 0.52, "{}", near_foot.direct);
}

/// Near visibility counts a subset of the hits full visibility counts, and
/// both use the same directions: pixel by pixel, near ≥ full.
#[test]
fn near_visibility_never_darkens() {
    let scene = ssdo_scene::Scene::load("default").unwrap();
    let mut settings = ReferenceSettings {
        width: 24,
        height: 16,
        spp: 8,
        visibility: Visibility::Full,
        radius: 0.3,
        environment_intensity: 1.0,
        light_intensity: 1.0,
        seed: 5,
        ..ReferenceSettings::default()
    };
    let full = render(&scene, &settings, &|_, _| {}).unwrap();
    settings.visibility = Visibility::Near;
    let near = render(&scene, &settings, &|_, _| {}).unwrap();
    let mut darker_somewhere = false;
    for i in 0..full.direct.len() {
        for c in 0..3 {
            assert!(near.direct[i][c] >= full.direct[i][c], "pixel {i}");
            darker_somewhere |= near.direct[i][c] > full.direct[i][c] * 1.01;
        }
    }
    assert!(darker_somewhere, "far occluders exist in the default scene");
    assert_eq!(near.light, full.light);
}
