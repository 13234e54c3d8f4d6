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
        ..common::without_far_field()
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
    assert!(on.light.iter().all(|c| *c == Vec3::ZERO));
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

#[test]
fn sun_screen_keeps_the_sun_out_of_the_lighting_and_in_direct() {
    // With `sun = screen` the sun is out of the environment as with auto
    // (the same sky, disc drawn over the residual), but no pass lights with
    // it: `light` and the lighting pass's sun target are off's, and the open
    // floor's `direct` holds the sun's light, as auto's `direct` and sun
    // target together do.
    let scene = floor_scene(vec![]);
    let (auto, screen, off) = (
        settings(SunMode::Auto),
        settings(SunMode::Screen),
        settings(SunMode::Off),
    );
    assert_eq!(
        view(&scene, &screen, View::Sky),
        view(&scene, &auto, View::Sky)
    );
    assert_eq!(
        view(&scene, &screen, View::Light),
        view(&scene, &off, View::Light)
    );
    let gpu = gpu();
    let f = |s: &Settings| render(&gpu, &scene, s, SIZE.0, SIZE.1, View::Direct);
    let (a, s) = (f(&auto), f(&screen));
    assert!(
        s.env_sun.iter().all(|c| *c == Vec3::ZERO),
        "the lighting pass lit with the sun"
    );
    let open = s.pixels_where(|_, p| p.y.abs() < 1e-3);
    assert!(open.len() > 1000, "{} floor pixels", open.len());
    let mean = |v: &[Vec3]| open.iter().map(|&i| v[i].x).sum::<f32>() / open.len() as f32;
    let auto_direct = mean(&a.direct) + mean(&a.env_sun);
    let screen_direct = mean(&s.direct);
    eprintln!("open floor: auto direct + sun {auto_direct:.4}, screen direct {screen_direct:.4}");
    assert!(
        (screen_direct / auto_direct - 1.0).abs() < 0.01,
        "open floor: screen {screen_direct}, auto {auto_direct}"
    );
}

#[test]
fn a_sun_lit_red_wall_tints_the_floor_as_much_with_the_sun_out_of_the_sky() {
    // The sun due +z (azimuth 180°), 25° up; a red wall facing it, the
    // floor in front of it within the bounce's reach. The bounce's senders
    // get the environment's light through `direct`; with the sun taken
    // out, its light must reach them by the senders' light instead.
    let environment = Environment::sky(SkyParams {
        sun_elevation_deg: 25.0,
        sun_azimuth_deg: 180.0,
        sun_strength: 3.0,
    });
    let to_sun = environment.sky.unwrap().sun_direction();
    assert!(to_sun.z > 0.9 && to_sun.x.abs() < 1e-4, "{to_sun}");
    let red = Vec3::new(0.8, 0.05, 0.05);
    let scene = scene(
        vec![
            floor(Vec3::splat(0.7)),
            cuboid(Vec3::new(3.0, 1.5, 0.2), Vec3::new(0.0, 0.75, 0.0), red),
        ],
        environment,
        camera(Vec3::new(0.0, 2.5, 4.0), Vec3::new(0.0, 0.3, 0.5)),
        vec![],
    );
    let s = |sun| Settings {
        indirect: true,
        ..settings(sun)
    };
    let frame = |sun| render(&gpu(), &scene, &s(sun), SIZE.0, SIZE.1, View::Indirect);
    let (on, off) = (frame(SunMode::Auto), frame(SunMode::Off));
    // The floor from the wall's face (z = 0.1) to r = 0.5 in front of it,
    // away from the wall's ends.
    let (mut red_on, mut red_off, mut n) = (0.0, 0.0, 0);
    for i in 0..on.view.len() {
        let p = on.world_position(i);
        if on.has_geometry(i) && p.y < 0.01 && p.z > 0.15 && p.z < 0.6 && p.x.abs() < 1.0 {
            red_on += on.view[i].x;
            red_off += off.view[i].x;
            n += 1;
        }
    }
    assert!(n > 20, "{n} floor pixels");
    assert!(red_off > 0.0);
    // The split conserves the light, so the tint must not change (measured
    // 0.9998); without the sun among the senders' light it drops to 0.915.
    let ratio = red_on / red_off;
    assert!(
        (ratio - 1.0).abs() < 0.03,
        "the floor's red bounce with / without the sun out of the sky: {ratio} ({n} pixels)"
    );
}

#[test]
fn the_half_resolution_sun_shadow_leaves_a_lit_face_at_a_depth_edge_lit() {
    // A box in the sun (due +z, 25° up) seen from above on the sun's side:
    // the far edge of its top borders, in the image, the floor behind it,
    // which lies in its shadow. Every point of the top sees the whole sun
    // (the box is convex and alone), so the sun's light over albedo · n·l
    // is the same there as on the open floor; a shadow upsampled across
    // the depth edge halves it on the edge's pixels (measured 0.47 with
    // plain bilinear weights).
    let environment = Environment::sky(SkyParams {
        sun_elevation_deg: 25.0,
        sun_azimuth_deg: 180.0,
        sun_strength: 3.0,
    });
    let to_sun = environment.sky.unwrap().sun_direction();
    let scene = scene(
        vec![
            floor(Vec3::splat(0.7)),
            cuboid(
                Vec3::new(1.0, 0.8, 1.0),
                Vec3::new(0.0, 0.4, 0.0),
                Vec3::splat(0.5),
            ),
        ],
        environment,
        camera(Vec3::new(1.2, 5.0, 2.0), Vec3::new(0.0, 0.3, -0.6)),
        vec![],
    );
    // The bias lowered as in the test above, so that the floor behind the
    // box is in its shadow at this grazing angle; the top, as grazing,
    // then loses up to 7 % to the lookup itself (at full resolution too).
    let s = Settings {
        shadow_bias: 0.5,
        ..settings(SunMode::Auto)
    };
    let f = render(&gpu(), &scene, &s, 192, 128, View::Direct);
    let per_cosine = |i: usize| {
        let n_dot_l = f.world_normal(i).dot(to_sun);
        f.env_sun[i].x / (f.albedo[i].x * n_dot_l)
    };
    // The open floor, well away from the box and its shadow.
    let mut open: Vec<f32> = (0..f.view.len())
        .filter(|&i| {
            let p = f.world_position(i);
            f.has_geometry(i) && p.y < 0.01 && (p.z > 1.2 || p.x.abs() > 1.5)
        })
        .map(per_cosine)
        .collect();
    assert!(open.len() > 100, "{} open floor pixels", open.len());
    open.sort_by(f32::total_cmp);
    let lit = open[open.len() / 2];
    assert!(lit > 0.0);
    let (mut top, mut worst) = (0, 1.0f32);
    for i in 0..f.view.len() {
        if f.has_geometry(i) && f.world_position(i).y > 0.79 && f.world_normal(i).y > 0.99 {
            top += 1;
            worst = worst.min(per_cosine(i) / lit);
        }
    }
    assert!(top > 200, "{top} pixels of the top");
    assert!(
        worst > 0.9,
        "darkest pixel of the top: {worst} of the open floor's"
    );
}
