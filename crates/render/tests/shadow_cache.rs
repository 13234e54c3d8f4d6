//! The shadow maps are cached: drawn again only when the lights (or the
//! geometry, or a shadow setting) change, and a light changed in place
//! ([`ssdo_render::Renderer::set_lights`], the viewer's light edits) gives
//! the frame a renderer made with that light from the start gives.

mod common;

use common::{camera, cuboid, floor, gpu, scene};
use glam::Vec3;
use ssdo_render::{Gpu, Headless, Settings, Timing, View};
use ssdo_scene::{DirectionalLight, Environment, PointLight, Scene};

const SIZE: (u32, u32) = (96, 64);

fn lit_scene(travel: Vec3) -> Scene {
    let mut s = scene(
        vec![
            floor(Vec3::splat(0.7)),
            cuboid(
                Vec3::splat(0.5),
                Vec3::new(0.0, 0.25, 0.0),
                Vec3::splat(0.7),
            ),
        ],
        Environment::uniform(Vec3::ZERO),
        camera(Vec3::new(0.0, 3.0, 3.0), Vec3::ZERO),
        vec![PointLight::new(Vec3::new(1.0, 2.0, 1.0), Vec3::ONE, 3.0)],
    );
    s.directional_lights = vec![DirectionalLight::new(travel, Vec3::ONE, 2.0)];
    s
}

fn light(gpu: &Gpu, h: &mut Headless, s: &Scene) -> Vec<[f32; 4]> {
    h.render(gpu, &s.camera, View::Light, Timing::Off);
    h.read_hdr(gpu)
}

#[test]
fn the_maps_are_redrawn_only_when_a_light_changes() {
    let gpu = gpu();
    let settings = Settings {
        indirect: false,
        ..common::without_far_field()
    };
    let before = lit_scene(Vec3::new(1.0, -2.0, 0.5));
    let mut h = Headless::new(&gpu, &before, &settings, SIZE.0, SIZE.1).unwrap();
    assert!(
        h.renderer.shadow_maps_stale(),
        "a new renderer draws its maps"
    );
    let first = light(&gpu, &mut h, &before);
    assert!(!h.renderer.shadow_maps_stale());
    // The same lights and settings again: the maps stay.
    h.renderer.set_settings(&gpu, &settings);
    h.renderer
        .set_lights(&gpu, &before.lights, &before.directional_lights);
    assert!(!h.renderer.shadow_maps_stale());
    assert_eq!(light(&gpu, &mut h, &before), first);
    // The directional light turned: redrawn once, and the frame is the
    // one of a renderer made with the turned light.
    let after = lit_scene(Vec3::new(-1.0, -1.5, -0.5));
    h.renderer
        .set_lights(&gpu, &after.lights, &after.directional_lights);
    assert!(h.renderer.shadow_maps_stale());
    let edited = light(&gpu, &mut h, &after);
    assert!(!h.renderer.shadow_maps_stale());
    let mut fresh = Headless::new(&gpu, &after, &settings, SIZE.0, SIZE.1).unwrap();
    assert_eq!(edited, light(&gpu, &mut fresh, &after));
    let moved = first
        .iter()
        .zip(&edited)
        .filter(|(a, b)| (a[0] - b[0]).abs() > 0.05 * a[0].max(b[0]).max(1e-3))
        .count();
    assert!(moved > 100, "{moved} pixels changed with the light");
    // A point light added: the light buffer grows, the maps are redrawn.
    let mut more = after.lights.clone();
    more.push(PointLight::new(Vec3::new(-1.0, 1.5, 0.5), Vec3::ONE, 2.0));
    h.renderer
        .set_lights(&gpu, &more, &after.directional_lights);
    assert!(h.renderer.shadow_maps_stale());
    let mut with_more = after.clone();
    with_more.lights = more;
    let grown = light(&gpu, &mut h, &with_more);
    let mut fresh = Headless::new(&gpu, &with_more, &settings, SIZE.0, SIZE.1).unwrap();
    assert_eq!(grown, light(&gpu, &mut fresh, &with_more));
}

#[test]
fn the_far_bounce_maps_follow_the_lights_and_nothing_else() {
    // Drawn with a new renderer, kept across frames and across a setting
    // their senders' light does not read (the exposure), drawn again when
    // a light turns: the bounce is then the one of a renderer made with
    // the turned light, which it would not be with the old maps.
    let gpu = gpu();
    // Without temporal accumulation: each frame is its own.
    let settings = Settings {
        temporal: false,
        env_shadows: 8,
        far_bounce: ssdo_render::settings::FarBounce::TwentyFour,
        bounce_reach: 1.0,
        ..common::without_far_field()
    };
    let bounce = |h: &mut Headless, s: &Scene| {
        h.render(&gpu, &s.camera, View::Indirect, Timing::Off);
        h.read_hdr(&gpu)
    };
    let total = |v: &[[f32; 4]]| v.iter().map(|p| p[0] + p[1] + p[2]).sum::<f32>();
    let before = lit_scene(Vec3::new(1.0, -2.0, 0.5));
    let mut h = Headless::new(&gpu, &before, &settings, SIZE.0, SIZE.1).unwrap();
    assert!(
        h.renderer.far_bounce().is_stale(),
        "a new renderer draws them"
    );
    let first = bounce(&mut h, &before);
    assert!(!h.renderer.far_bounce().is_stale());
    let brighter = Settings {
        exposure: settings.exposure + 1.0,
        ..settings
    };
    h.renderer.set_settings(&gpu, &brighter);
    assert!(
        !h.renderer.far_bounce().is_stale(),
        "the exposure leaves them"
    );
    h.renderer.set_settings(&gpu, &settings);
    assert_eq!(bounce(&mut h, &before), first);
    let after = lit_scene(Vec3::new(-1.0, -1.5, -0.5));
    h.renderer
        .set_lights(&gpu, &after.lights, &after.directional_lights);
    assert!(
        h.renderer.far_bounce().is_stale(),
        "a turned light redraws them"
    );
    let edited = bounce(&mut h, &after);
    let mut fresh = Headless::new(&gpu, &after, &settings, SIZE.0, SIZE.1).unwrap();
    let fresh_bounce = bounce(&mut fresh, &after);
    eprintln!(
        "bounce in all: before {}, edited {}, fresh {}",
        total(&first),
        total(&edited),
        total(&fresh_bounce)
    );
    assert!(
        edited == fresh_bounce,
        "the edited frame is not the fresh one's"
    );
    assert!(edited != first, "the bounce follows the light");
    let without = Settings {
        far_bounce: ssdo_render::settings::FarBounce::Off,
        ..settings
    };
    let mut near_only = Headless::new(&gpu, &after, &without, SIZE.0, SIZE.1).unwrap();
    assert!(
        edited != bounce(&mut near_only, &after),
        "the maps send light here"
    );
}
