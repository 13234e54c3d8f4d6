//! One diffuse bounce: black senders, coloured senders, the near range, and
//! light bounced off a ceiling, against analytic answers.

mod common;

use std::f32::consts::PI;

use common::*;
use glam::{Mat4, Vec3};
use ssdo_reference::Visibility;
use ssdo_scene::{Environment, PointLight, primitives};

const FLOOR: Vec3 = Vec3::new(0.8, 0.8, 0.8);

fn lamp() -> PointLight {
    PointLight::new(Vec3::new(2.0, 3.0, 0.5), Vec3::ONE, 10.0)
}

#[test]
fn black_walls_send_nothing() {
    let s = scene(
        vec![floor(FLOOR), wall(Vec3::ZERO)],
        Environment::uniform(Vec3::ONE),
        vec![lamp()],
    );
    for visibility in [Visibility::Near, Visibility::Full] {
        let p = shade_point(
            &s,
            looking_down_at(Vec3::new(0.3, 0.0, 0.0), 1.0),
            &settings(1024, visibility, 1.0),
        );
        assert_eq!(p.indirect, Vec3::ZERO);
        assert!(p.direct.x > 0.0 && p.light.x > 0.0);
    }
}

/// Under a uniform sky L, every point of an infinite wall on an infinite
/// floor sees half the sky: E_env = πL/2, L_o = ρ_w L/2. The floor sees the
/// wall over half its cosine-weighted hemisphere: indirect = ρ_f ρ_w L/4.
#[test]
fn a_red_wall_tints_the_floor() {
    let red = Vec3::new(0.9, 0.2, 0.1);
    let l = Vec3::splat(1.2);
    let s = scene(
        vec![floor(FLOOR), wall(red)],
        Environment::uniform(l),
        vec![],
    );
    let p = shade_point(
        &s,
        looking_down_at(Vec3::new(0.3, 0.0, 0.0), 1.0),
        &settings(65536, Visibility::Full, 0.5),
    );
    assert_close(
        p.indirect,
        FLOOR * red * l / 4.0,
        0.03,
        "indirect from the red wall",
    );
    assert!(p.indirect.x > 3.0 * p.indirect.y && p.indirect.x > 3.0 * p.indirect.z);
    assert_close(p.direct, FLOOR * l / 2.0, 0.02, "direct beside the wall");
}

#[test]
fn senders_beyond_the_near_radius_send_nothing() {
    let s = scene(
        vec![floor(FLOOR), wall(Vec3::new(0.9, 0.2, 0.1))],
        Environment::uniform(Vec3::ONE),
        vec![lamp()],
    );
    let camera = looking_down_at(Vec3::new(1.0, 0.0, 0.0), 1.0);
    let beyond = shade_point(&s, camera, &settings(4096, Visibility::Near, 0.5));
    assert_eq!(beyond.indirect, Vec3::ZERO);
    let within = shade_point(&s, camera, &settings(4096, Visibility::Near, 2.0));
    assert!(within.indirect.x > 0.0);
}

/// A point light between an infinite floor and an infinite ceiling at
/// height H, directly above P. Black sky, so all indirect light is the
/// light's, bounced once off the ceiling:
/// indirect(P) = ρ_f ρ_c / π² ∫ I h' / d_LQ³ · H² / |PQ|⁴ dA
/// with h' the light's distance below the ceiling; radially symmetric, so a
/// 1-D integral over the distance ρ from the axis, dA = 2πρ dρ.
#[test]
fn light_bounced_off_a_ceiling() {
    let (height, light_y, intensity) = (1.0f32, 0.5f32, 2.0f32);
    let ceiling_albedo = Vec3::new(0.9, 0.6, 0.3);
    let ceiling = object(
        primitives::plane(400.0, 400.0),
        Mat4::from_translation(Vec3::Y * height),
        ceiling_albedo,
    );
    let light = PointLight::new(Vec3::new(0.0, light_y, 0.0), Vec3::ONE, intensity);
    let s = scene(
        vec![floor(FLOOR), ceiling],
        Environment::uniform(Vec3::ZERO),
        vec![light],
    );
    let p = shade_point(
        &s,
        looking_down_at(Vec3::ZERO, 0.9),
        &settings(65536, Visibility::Full, 0.5),
    );

    let h = (height - light_y) as f64;
    let hh = height as f64;
    let f = |r: f64| {
        let d_lq = (r * r + h * h).sqrt();
        let d_pq2 = r * r + hh * hh;
        intensity as f64 * h / d_lq.powi(3) * hh * hh / (d_pq2 * d_pq2)
            * 2.0
            * std::f64::consts::PI
            * r
    };
    // Simpson's rule on [0, 200].
    let (n, b) = (200_000, 200.0);
    let step = b / n as f64;
    let mut integral = f(0.0) + f(b);
    for i in 1..n {
        integral += f(i as f64 * step) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    integral *= step / 3.0;
    let expected = FLOOR * ceiling_albedo * (integral / (PI as f64 * PI as f64)) as f32;
    assert_close(p.indirect, expected, 0.03, "light bounced off the ceiling");
}

/// Geometry farther than r from P and from every sender changes nothing
/// under near visibility, not even the senders' own sky: a black roof 50
/// above a red wall on the floor leaves a near render (r = 10) unchanged,
/// sample for sample, while it darkens a full one.
#[test]
fn near_visibility_applies_to_the_senders_sky_too() {
    let red = Vec3::new(0.9, 0.2, 0.1);
    let roof = object(
        primitives::plane(400.0, 400.0),
        Mat4::from_translation(Vec3::Y * 50.0),
        Vec3::ZERO,
    );
    let open = scene(
        vec![floor(FLOOR), wall(red)],
        Environment::uniform(Vec3::ONE),
        vec![],
    );
    let mut roofed = open.clone();
    roofed.objects.push(roof);
    let camera = looking_down_at(Vec3::new(0.3, 0.0, 0.0), 1.0);
    let near = settings(4096, Visibility::Near, 10.0);
    let full = settings(4096, Visibility::Full, 10.0);
    let (near_open, near_roofed) = (
        shade_point(&open, camera, &near),
        shade_point(&roofed, camera, &near),
    );
    assert!(near_open.indirect.x > 0.1);
    assert_eq!(near_open, near_roofed);
    let (full_open, full_roofed) = (
        shade_point(&open, camera, &full),
        shade_point(&roofed, camera, &full),
    );
    assert!(full_roofed.indirect.x < 0.5 * full_open.indirect.x);
    assert!(full_roofed.direct.x < 0.5 * full_open.direct.x);
}
