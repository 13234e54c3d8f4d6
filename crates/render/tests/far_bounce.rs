//! The far-field bounce (`far_bounce`, docs/design.md section 9.1): the
//! light of surfaces beyond the bounce's search, against the full-
//! visibility reference beside a wall far taller and wider than r, where
//! screen space alone sends nothing; and occluders within r, which the
//! search finds, sending the same with the maps on and off.

mod common;

use common::*;
use glam::Vec3;
use ssdo_reference::{ReferenceSettings, Tracer, Visibility};
use ssdo_render::settings::FarBounce;
use ssdo_render::{Method, Settings, View};
use ssdo_scene::{Environment, Scene};

/// The sampling radius of these scenes: every length below is in r.
const R: f32 = 1.0;

/// A floor (albedo 0.8) before a wall 40 r high and 80 r wide (albedo
/// ρ_w, its face at z = 0 towards +Z) under a uniform sky of radiance 1,
/// seen from in front of the wall and above the floor.
fn tall_wall_scene(wall_albedo: Vec3) -> Scene {
    scene(
        vec![
            floor(Vec3::splat(0.8)),
            cuboid(
                Vec3::new(80.0 * R, 40.0 * R, R),
                Vec3::new(0.0, 20.0 * R, -0.5 * R),
                wall_albedo,
            ),
        ],
        Environment::uniform(Vec3::ONE),
        camera(
            Vec3::new(0.0, 4.0 * R, 13.0 * R),
            Vec3::new(0.0, 0.0, 4.0 * R),
        ),
        vec![],
    )
}

#[test]
fn the_far_bounce_brings_a_tall_walls_light_to_the_floor_far_from_it() {
    // Where the wall lies beyond r the bounce's search finds nothing: the
    // floor's bounce is the far bounce alone. An infinite wall would fill
    // half the floor's cosine-weighted hemisphere and, the floor hiding
    // half of its own, send ρ_w / 2: the bounce ρ_f ρ_w / 4 at every
    // distance (docs/quality.md). This wall is finite, and so is the
    // floor, so the full-visibility reference at the same pixels is the
    // truth. The senders' light takes the far-field shadows' factor.
    // `vb`'s bounce reads the same maps for the sectors its march leaves
    // open.
    let gpu = gpu();
    let s = tall_wall_scene(Vec3::new(0.9, 0.5, 0.2));
    let estimate = |method: Method, far_bounce: FarBounce| {
        let st = Settings {
            method,
            samples: 32,
            radius: R,
            bounce_reach: 1.0,
            env_shadows: 16,
            far_bounce,
            ..common::without_far_field()
        };
        render(&gpu, &s, &st, 192, 192, View::Indirect)
    };
    let without = estimate(Method::Ssdo, FarBounce::Off);
    let vb_without = estimate(Method::Vb, FarBounce::Off);
    let with = [
        (
            "ssdo, 24 maps",
            estimate(Method::Ssdo, FarBounce::TwentyFour),
            0.2,
        ),
        (
            "ssdo, 96 maps",
            estimate(Method::Ssdo, FarBounce::NinetySix),
            0.1,
        ),
        (
            "vb, 96 maps",
            estimate(Method::Vb, FarBounce::NinetySix),
            0.1,
        ),
    ];
    let tracer = Tracer::new(&s);
    let rs = ReferenceSettings {
        width: without.width,
        height: without.height,
        spp: 2048,
        visibility: Visibility::Full,
        radius: R,
        environment_intensity: s.environment.intensity,
        ..ReferenceSettings::default()
    };
    for d in [2.0, 4.0, 8.0] {
        let px = without.pixels_where(|_, p| {
            p.y.abs() < 1e-3 && p.x.abs() < R && (p.z - d * R).abs() < 0.15 * R
        });
        assert!(px.len() > 10, "{} floor pixels at {d} r", px.len());
        let at = |f: &Frame| mean(px.iter().map(|&i| f.indirect[i].x));
        let reference = reference_indirect_mean(&tracer, &s, &rs, without.width, &px, 8);
        let dark = at(&without);
        eprintln!(
            "{d} r from the foot: the reference {reference:.4} (ρ_f ρ_w / 4 = {:.4}), the \
             bounce without the maps {dark:.4}",
            0.8 * 0.9 / 4.0
        );
        assert!(reference > 0.1, "the reference has a bounce: {reference}");
        let vb_dark = at(&vb_without);
        assert!(
            dark < 0.05 * reference && vb_dark < 0.05 * reference,
            "without the maps: ssdo {dark}, vb {vb_dark} against {reference}"
        );
        for (maps, f, tolerance) in &with {
            let got = at(f);
            eprintln!(
                "  with {maps}: {got:.4} ({:.3} of the reference)",
                got / reference
            );
            assert!(
                (got / reference - 1.0).abs() < *tolerance,
                "{d} r from the foot, {maps}: {got} vs the reference {reference}"
            );
        }
    }
}

#[test]
fn an_occluder_within_r_sends_the_same_with_the_far_bounce_on() {
    // A box 0.4 r on a side beside the floor points, lit by a sun, under a
    // black sky: every point of the box lies within r of them, so the
    // search finds it along the directions towards it, and the maps (which
    // hold the box too) must not send it again; beyond it nothing stands.
    let gpu = gpu();
    let mut s = scene(
        vec![
            floor(Vec3::splat(0.8)),
            cuboid(
                Vec3::splat(0.4 * R),
                Vec3::new(0.0, 0.2 * R, -0.2 * R),
                Vec3::splat(0.9),
            ),
        ],
        Environment::uniform(Vec3::ZERO),
        camera(
            Vec3::new(0.0, 1.2 * R, 1.6 * R),
            Vec3::new(0.0, 0.0, 0.2 * R),
        ),
        vec![],
    );
    s.directional_lights = vec![ssdo_scene::DirectionalLight::new(
        Vec3::new(0.0, -0.5, -1.0),
        Vec3::ONE,
        3.0,
    )];
    let estimate = |far_bounce: FarBounce| {
        let st = Settings {
            samples: 32,
            radius: R,
            bounce_reach: 1.0,
            far_bounce,
            ..common::without_far_field()
        };
        render(&gpu, &s, &st, 160, 160, View::Indirect)
    };
    let (off, on) = (estimate(FarBounce::Off), estimate(FarBounce::NinetySix));
    for d in [0.1, 0.25] {
        let px = on.pixels_where(|_, p| {
            p.y.abs() < 1e-3 && p.x.abs() < 0.15 * R && (p.z - d * R).abs() < 0.02 * R
        });
        assert!(px.len() > 10, "{} floor pixels at {d} r", px.len());
        let at = |f: &Frame| mean(px.iter().map(|&i| f.indirect[i].x));
        let (a, b) = (at(&off), at(&on));
        eprintln!("{d} r from the box: bounce {a:.4} without the maps, {b:.4} with");
        assert!(a > 0.02, "the box sends light: {a}");
        assert!(
            (b / a - 1.0).abs() < 0.02,
            "{d} r from the box: {b} with the maps against {a} without"
        );
    }
}
