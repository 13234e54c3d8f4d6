//! The sun out of the environment (docs/design.md section 9.1) in frames:
//! with `sun = auto` the sky's disc is a shadowed directional light whose
//! diffuse light joins `direct`; with `sun = off` nothing changes.

mod common;

use common::{camera, cuboid, floor, gpu, render, scene};
use glam::Vec3;
use ssdo_render::settings::SunMode;
use ssdo_render::{Headless, Settings, Timing, View};
use ssdo_scene::{Environment, SkyParams};

const SIZE: (u32, u32) = (96, 64);

fn settings(sun: SunMode) -> Settings {
    Settings {
        samples: 16,
        indirect: false,
        sun,
        ..Settings::default()
    }
}

fn sky() -> Environment {
    Environment::sky(SkyParams {
        sun_elevation_deg: 25.0,
        sun_azimuth_deg: 60.0,
        sun_strength: 3.0,
    })
}

fn floor_scene(objects: Vec<ssdo_scene::Object>) -> ssdo_scene::Scene {
    let mut all = vec![floor(Vec3::splat(0.7))];
    all.extend(objects);
    scene(
        all,
        sky(),
        camera(Vec3::new(0.0, 4.0, 3.0), Vec3::ZERO),
        vec![],
    )
}

fn view(scene: &ssdo_scene::Scene, s: &Settings, v: View) -> Vec<[f32; 4]> {
    let gpu = gpu();
    let mut h = Headless::new(&gpu, scene, s, SIZE.0, SIZE.1).unwrap();
    h.render(&gpu, &scene.camera, v, Timing::Off);
    h.read_hdr(&gpu)
}

#[test]
fn an_open_floor_gets_the_same_direct_light_with_the_sun_out_of_the_sky() {
    let scene = floor_scene(vec![]);
    let on = render(
        &gpu(),
        &scene,
        &settings(SunMode::Auto),
        SIZE.0,
        SIZE.1,
        View::Direct,
    );
    let off = render(
        &gpu(),
        &scene,
        &settings(SunMode::Off),
        SIZE.0,
        SIZE.1,
        View::Direct,
    );
    let (mut sum_on, mut sum_off) = (0.0, 0.0);
    for i in 0..on.view.len() {
        if on.has_geometry(i) {
            sum_on += on.view[i].x;
            sum_off += off.view[i].x;
        }
    }
    // The disc carries about 7 % of this floor's light: leaving it out
    // would fail this.
    let ratio = sum_on / sum_off;
    assert!(
        (ratio - 1.0).abs() < 0.015,
        "direct with / without: {ratio}"
    );
    assert!(on.uniforms.env_sun_radiance[3] == 1.0);
    assert!(off.uniforms.env_sun_radiance[3] == 0.0);
}

#[test]
fn the_sun_casts_a_shadow_beyond_the_radius_into_direct_only() {
    // A tall box: its sun shadow reaches far beyond r = 0.5 of SSDO.
    let scene = floor_scene(vec![cuboid(
        Vec3::new(0.4, 3.0, 0.4),
        Vec3::new(0.0, 1.5, 0.0),
        Vec3::splat(0.7),
    )]);
    // The sky's disc is 5.5° across: at the default bias the lookups move
    // a receiver this grazing (65° from the sun) past the box's shadow
    // (the bias grows with the penumbra's kernel), so the bias is lowered.
    let s = |sun| Settings {
        shadow_bias: 0.5,
        ..settings(sun)
    };
    let on = render(
        &gpu(),
        &scene,
        &s(SunMode::Auto),
        SIZE.0,
        SIZE.1,
        View::Direct,
    );
    let off = render(
        &gpu(),
        &scene,
        &s(SunMode::Off),
        SIZE.0,
        SIZE.1,
        View::Direct,
    );
    let to_sun = sky().sky.unwrap().sun_direction();
    let mut shadowed = 0;
    for i in 0..on.view.len() {
        let p = on.world_position(i);
        if !on.has_geometry(i) || p.y > 0.01 {
            continue;
        }
        // Floor pixels at least 1.5 from the box, whose shadow they lie in.
        let to_box = Vec3::new(-p.x, 0.0, -p.z);
        let along = to_box.dot(Vec3::new(to_sun.x, 0.0, to_sun.z).normalize());
        let across = (to_box - along * Vec3::new(to_sun.x, 0.0, to_sun.z).normalize()).length();
        if along > 1.5 && along < 4.0 && across < 0.1 {
            shadowed += 1;
            assert!(
                on.view[i].x < 0.97 * off.view[i].x,
                "pixel {i} at {p}: {} vs {}",
                on.view[i].x,
                off.view[i].x
            );
        }
    }
    assert!(shadowed > 3, "{shadowed} pixels in the shadow");
    // `light` stays the scene's own lights (none here).
    assert!(on.light_diffuse.iter().all(|c| *c == Vec3::ZERO));
}

#[test]
fn sun_off_changes_nothing_and_auto_leaves_light_and_the_sky_alone() {
    let scene = floor_scene(vec![cuboid(
        Vec3::splat(0.5),
        Vec3::new(0.0, 0.25, 0.0),
        Vec3::splat(0.7),
    )]);
    // Without a sun to take out, auto is off bit for bit.
    let mut uniform = scene.clone();
    uniform.environment = Environment::uniform(Vec3::new(0.4, 0.5, 0.6));
    for v in [View::Final, View::Direct, View::Sky] {
        assert_eq!(
            view(&uniform, &settings(SunMode::Auto), v),
            view(&uniform, &settings(SunMode::Off), v),
            "{v:?}"
        );
    }
    // Switching auto → off on a live renderer gives off's own frame.
    let gpu = gpu();
    let mut h = Headless::new(&gpu, &scene, &settings(SunMode::Auto), SIZE.0, SIZE.1).unwrap();
    h.render(&gpu, &scene.camera, View::Final, Timing::Off);
    let auto_final = h.read_hdr(&gpu);
    h.renderer.set_settings(&gpu, &settings(SunMode::Off));
    h.render(&gpu, &scene.camera, View::Final, Timing::Off);
    let switched = h.read_hdr(&gpu);
    assert_eq!(switched, view(&scene, &settings(SunMode::Off), View::Final));
    assert_ne!(switched, auto_final);
    // `light` is the same either way; the sky differs only on the disc.
    assert_eq!(
        view(&scene, &settings(SunMode::Auto), View::Light),
        view(&scene, &settings(SunMode::Off), View::Light)
    );
}
