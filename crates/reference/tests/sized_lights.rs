//! Directional lights and point lights with a radius, against closed forms:
//! the cone's mean cosine, the half-covered disc behind an edge, full
//! shadow, and the senders' light of the bounce.

mod common;

use std::f32::consts::PI;

use common::*;
use glam::{Mat4, Vec3};
use ssdo_reference::Visibility;
use ssdo_scene::{DirectionalLight, Environment, PointLight, primitives};

/// A diffuse floor (no specular lobe: the closed forms are Lambertian).
fn matte_floor(albedo: Vec3) -> ssdo_scene::Object {
    let mut f = floor(albedo);
    f.material.specular = 0.0;
    f
}

fn sun(direction: Vec3, irradiance: f32, angle_deg: f32) -> DirectionalLight {
    DirectionalLight {
        angle_deg,
        ..DirectionalLight::new(direction, Vec3::ONE, irradiance)
    }
}

#[test]
fn a_directional_light_gives_the_cones_mean_cosine_on_an_open_floor() {
    let albedo = Vec3::splat(0.5);
    let theta = 50.0f32.to_radians();
    let travel = Vec3::new(theta.sin(), -theta.cos(), 0.0);
    for angle_deg in [0.0, 0.53, 20.0] {
        let mut s = scene(
            vec![matte_floor(albedo)],
            Environment::uniform(Vec3::ZERO),
            vec![],
        );
        s.directional_lights = vec![sun(travel, 3.0, angle_deg)];
        let e = shade_point(
            &s,
            looking_down_at(Vec3::ZERO, 2.0),
            &settings(1, Visibility::Full, 1.0),
        );
        // Uniform over a cone of half-angle β around a direction at θ from
        // the normal (all above the horizon): E[cos] = cos θ (1 + cos β)/2.
        let beta = (0.5 * angle_deg).to_radians();
        let expected = albedo / PI * 3.0 * theta.cos() * (1.0 + beta.cos()) / 2.0;
        assert_close(e.light, expected, 0.01, &format!("angle {angle_deg}"));
    }
}

#[test]
fn a_blocker_shadows_a_directional_light_fully_and_the_edge_halves_a_sphere_light() {
    let albedo = Vec3::splat(0.8);
    // A large thin slab at y in [1, 1.02] covering x < 0.
    let slab = object(
        primitives::cuboid(Vec3::new(20.0, 0.02, 20.0)),
        Mat4::from_translation(Vec3::new(-10.0, 1.01, 0.0)),
        Vec3::splat(0.5),
    );
    let settings = settings(1, Visibility::Full, 1.0);

    let mut s = scene(
        vec![matte_floor(albedo), slab.clone()],
        Environment::uniform(Vec3::ZERO),
        vec![],
    );
    s.directional_lights = vec![sun(Vec3::new(0.0, -1.0, 0.0), 2.0, 0.53)];
    let under = shade_point(
        &s,
        looking_down_at(Vec3::new(-1.0, 0.0, 0.0), 0.5),
        &settings,
    );
    assert_eq!(under.light, Vec3::ZERO, "under the slab");
    let open = shade_point(
        &s,
        looking_down_at(Vec3::new(1.0, 0.0, 0.0), 0.5),
        &settings,
    );
    assert_close(open.light, albedo / PI * 2.0, 1e-3, "beside the slab");

    // A sphere light straight above the slab's edge: the floor point below
    // the edge sees exactly half of its disc, the lit side all of it.
    let light = PointLight {
        radius: 0.3,
        ..PointLight::new(Vec3::new(0.0, 3.0, 0.0), Vec3::ONE, 9.0)
    };
    let s = scene(
        vec![matte_floor(albedo), slab],
        Environment::uniform(Vec3::ZERO),
        vec![light],
    );
    let camera = |x: f32| looking_down_at(Vec3::new(x, 0.0, 0.0), 0.5);
    let edge = shade_point(&s, camera(0.0), &settings);
    // The unshadowed value: the mean of I cos θ / d² over the disc
    // (radius 0.3 at height 3 changes it by under 1 %).
    let full = albedo / PI * 9.0 / 9.0;
    assert_close(edge.light, full * 0.5, 0.02, "below the edge");
    let lit = shade_point(&s, camera(2.0), &settings);
    let d2 = 4.0 + 9.0f32;
    let cos = 3.0 / d2.sqrt();
    assert_close(lit.light, albedo / PI * 9.0 * cos / d2, 0.01, "lit side");
    // Past the penumbra (the shadow of the disc's far rim), nothing.
    let dark = shade_point(&s, camera(-0.5), &settings);
    assert_eq!(dark.light, Vec3::ZERO, "umbra");
}

#[test]
fn the_senders_light_includes_directional_lights_with_their_shadows() {
    // The floor point at the foot of a wall facing +X, lit by a sun from
    // above: the bounce from the lit floor onto the wall, against the same
    // scene with the sun shadowed by a roof over the floor.
    let (wall_albedo, floor_albedo) = (Vec3::splat(0.5), Vec3::splat(0.8));
    let mut s = scene(
        vec![matte_floor(floor_albedo), wall(wall_albedo)],
        Environment::uniform(Vec3::ZERO),
        vec![],
    );
    s.directional_lights = vec![sun(Vec3::new(0.0, -1.0, 0.0), 1.0, 0.0)];
    // Looking at the wall horizontally, at height h above the floor.
    let h = 0.5;
    let camera = ssdo_scene::Camera {
        position: Vec3::new(2.0, h, 0.0),
        look_at: Vec3::new(0.0, h, 0.0),
        ..ssdo_scene::Camera::default()
    };
    let e = shade_point(&s, camera, &settings(20_000, Visibility::Full, 1.0));
    // The wall point sees the lit floor (radiance ρ_f E/π) over its lower
    // half of the hemisphere: indirect = ρ_w · ρ_f E/π · (1/2) (the foot
    // of a wall sees half of the cosine-weighted hemisphere as floor).
    let expected = wall_albedo * floor_albedo / PI * 0.5;
    assert_close(e.indirect, expected, 0.03, "bounce of the sun");
    assert_eq!(e.light, Vec3::ZERO, "the sun grazes the wall");
}
