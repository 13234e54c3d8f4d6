//! The extra views (docs/design.md section 9.3): an occluder that leaves the
//! frame keeps darkening the floor, turning past a wall moves the floor's
//! light smoothly, a surface facing away from the camera sends its bounce,
//! an open floor stays at ρL, and the shader's combination of the views
//! agrees with the CPU port.

mod common;

use common::frame_edge::*;
use common::*;
use glam::Vec3;
use ssdo_render::ssdo::cpu;
use ssdo_render::{Lookup, Resolution, Settings, View, ViewPasses, samples};
use ssdo_scene::{Camera, Environment, Scene};

fn settings(guard_band: f32, extra_views: u32, samples: u32) -> Settings {
    Settings {
        samples,
        radius: 1.0,
        guard_band,
        extra_views,
        // These tests hold `direct` to the views as well as the bounce.
        extra_view_passes: ViewPasses::All,
        // One still frame: the history plays no part.
        temporal: false,
        ..common::without_far_field()
    }
}

/// Mean of `value` over the 8 x 8-pixel square centred on world point `p`
/// seen through `camera`, pixels weighed by the part of them it covers:
/// the square moves continuously with the camera, so a steep gradient
/// (the floor beside a wall) does not jump when its centre crosses into
/// the next pixel.
fn patch(camera: &Camera, p: Vec3, image: &[Vec3], value: impl Fn(Vec3) -> f32) -> f32 {
    let (x, y) = pixel_of(camera, p);
    assert!(
        x >= 4.0 && x + 5.0 <= W as f32 && y >= 4.0 && y + 5.0 <= H as f32,
        "patch at ({x}, {y}) leaves the frame"
    );
    let cover = |pixel: i32, centre: f32| {
        let (lo, hi) = (pixel as f32, pixel as f32 + 1.0);
        (hi.min(centre + 4.0) - lo.max(centre - 4.0)).max(0.0)
    };
    let (x0, y0) = (x.floor() as i32, y.floor() as i32);
    let mut sum = 0.0;
    for py in y0 - 4..=y0 + 4 {
        for px in x0 - 4..=x0 + 4 {
            sum += cover(px, x) * cover(py, y) * value(image[(py * W as i32 + px) as usize]);
        }
    }
    sum / 64.0
}

fn with_camera(s: &Scene, camera: Camera) -> Scene {
    Scene {
        camera,
        ..s.clone()
    }
}

#[test]
fn an_occluder_that_leaves_the_frame_still_darkens_with_the_views() {
    let gpu = gpu();
    let s = wall_scene();
    let beside = s.camera;
    let out_of_view = turned(&beside, turn_to_left_edge(&beside));
    let open = {
        let mut o = s.clone();
        o.objects.truncate(1);
        o
    };
    let change = |band: f32, views: u32| {
        let st = settings(band, views, 32);
        let at = |scene: &Scene, camera: Camera| {
            let f = render(&gpu, &with_camera(scene, camera), &st, W, H, View::Direct);
            patch(&camera, Vec3::ZERO, &f.direct, luminance)
        };
        let (inside, outside) = (at(&s, beside), at(&s, out_of_view));
        let unoccluded = at(&open, out_of_view);
        // The box darkens the patch while in view.
        assert!(inside < 0.95 * unoccluded, "{inside} vs {unoccluded}");
        let change = (outside / inside - 1.0).abs();
        let kept = (unoccluded - outside) / (unoccluded - inside);
        eprintln!(
            "band {band}, {views} extra views: floor patch direct {inside:.4} in view, {outside:.4} out of view, {unoccluded:.4} without the box: change {:.1} %, {:.0} % of the darkening kept",
            100.0 * change,
            100.0 * kept
        );
        (change, kept)
    };
    // The views alone (no band) keep the box's darkening.
    let (without, _) = change(0.0, 0);
    let (views_only, kept_views) = change(0.0, 2);
    let (both, kept_both) = change(0.1, 2);
    assert!(without > 0.05, "with neither: {without}");
    assert!(views_only < 0.05, "with the views alone: {views_only}");
    assert!(kept_views > 0.8, "with the views alone {kept_views} kept");
    assert!(both < 0.05, "with the band and the views: {both}");
    assert!(
        kept_both > 0.8,
        "with the band and the views {kept_both} kept"
    );
}

#[test]
fn turning_past_a_wall_moves_the_floor_patch_smoothly_with_the_views() {
    let gpu = gpu();
    let s = wall_scene();
    // 16 poses 2 degrees apart, ending with the origin's patch at the left
    // edge and the box's face beyond it.
    let first = turn_to_left_edge(&s.camera) + 30.0;
    let jumps = |band: f32, views: u32| {
        let st = settings(band, views, 64);
        let mut h = ssdo_render::Headless::new(&gpu, &s, &st, W, H).unwrap();
        let values: Vec<f32> = (0..16)
            .map(|k| {
                let camera = turned(&s.camera, first - 2.0 * k as f32);
                h.render(&gpu, &camera, View::Direct, ssdo_render::Timing::Off);
                let t = h.renderer.targets();
                let direct: Vec<Vec3> =
                    ssdo_render::readback::read_float_region(&gpu, &t.direct.texture, t.display)
                        .iter()
                        .map(|p| Vec3::new(p[0], p[1], p[2]))
                        .collect();
                patch(&camera, Vec3::ZERO, &direct, luminance)
            })
            .collect();
        let worst = values
            .windows(2)
            .map(|w| (w[1] / w[0] - 1.0).abs())
            .fold(0.0, f32::max);
        eprintln!(
            "band {band}, {views} extra views: patch direct over the turn {values:.4?}, worst step {worst:.3}"
        );
        worst
    };
    let without = jumps(0.0, 0);
    let views_only = jumps(0.0, 2);
    let both = jumps(0.1, 2);
    assert!(
        views_only < 0.05,
        "with the views alone a step of {views_only}"
    );
    assert!(both < 0.05, "with the band and the views a step of {both}");
    assert!(without > 0.05, "with neither a step of {without}");
}

/// A grey floor and a red slab 2 wide, 1 high and 0.6 deep whose faces
/// look along ±Z; the camera looks down at it from +Z, so the slab's -Z
/// face turns away from it, towards the floor behind the slab.
fn panel_scene() -> Scene {
    scene(
        vec![
            floor(Vec3::splat(RHO)),
            cuboid(
                Vec3::new(2.0, 1.0, 0.6),
                Vec3::new(0.0, 0.5, 0.0),
                Vec3::new(0.9, 0.05, 0.05),
            ),
        ],
        Environment::uniform(Vec3::ONE),
        camera(Vec3::new(0.0, 8.0, 2.0), Vec3::new(0.0, 0.0, -1.0)),
        vec![],
    )
}

#[test]
fn a_sender_facing_away_from_the_camera_tints_its_neighbour_with_the_views() {
    let gpu = gpu();
    let s = panel_scene();
    // The floor 0.7 behind the slab's hidden face, seen over the slab.
    let p = Vec3::new(0.0, 0.0, -1.0);
    let red = |views: u32| {
        // Without the estimate of senders the camera does not see, which
        // would stand in for the view here.
        let st = Settings {
            blur: true,
            hidden_senders: false,
            ..settings(0.1, views, 32)
        };
        let f = render(&gpu, &s, &st, W, H, View::Indirect);
        // The patch shows the floor, not the slab.
        let (x, y) = pixel_of(&s.camera, p);
        let i = f.index(x as u32, y as u32);
        assert!(
            f.world_position(i).y.abs() < 1e-2,
            "{}",
            f.world_position(i)
        );
        let r = patch(&s.camera, p, &f.indirect, |c| c.x);
        let g = patch(&s.camera, p, &f.indirect, |c| c.y);
        eprintln!(
            "{views} extra views: the floor behind the slab gets indirect red {r:.4}, green {g:.4}"
        );
        (r, g)
    };
    let (r0, _) = red(0);
    let (r1, g1) = red(1);
    // The slab's red face faces the floor with the radiance ρ_slab ρ L / ... :
    // the floor point sees it over part of its hemisphere, so the bounce is
    // clearly red with the view, and nearly nothing without.
    assert!(r0 < 0.01, "without extra views: red {r0}");
    assert!(r1 > 0.03, "with one extra view: red {r1}");
    assert!(r1 > 4.0 * g1, "the bounce is not red: {r1} vs {g1}");
}

#[test]
fn the_open_floor_stays_at_rho_l_with_the_views() {
    let gpu = gpu();
    let s = furnace_scene();
    for views in [1, 4] {
        let f = render(&gpu, &s, &settings(0.1, views, 16), W, H, View::Direct);
        let (worst, pixels) = open_floor_deviation(&f);
        eprintln!(
            "furnace with {views} extra views: worst deviation {worst:.2e} over {pixels} pixels"
        );
        assert!(worst < 0.01, "{views} views: {worst}");
    }
}

#[test]
fn the_search_over_the_views_agrees_with_the_cpu_port() {
    let gpu = gpu();
    for (s, name) in [
        {
            let s = wall_scene();
            let camera = turned(&s.camera, turn_to_left_edge(&s.camera));
            (with_camera(&s, camera), "wall at the edge")
        },
        (panel_scene(), "slab"),
    ] {
        for (resolution, passes) in [
            (Resolution::Full, ViewPasses::All),
            (Resolution::Half, ViewPasses::All),
            (Resolution::Half, ViewPasses::Bounce),
        ] {
            let st = Settings {
                lookup: Lookup::Map,
                indirect_resolution: resolution,
                blur: false,
                extra_view_passes: passes,
                ..settings(0.0, 2, 16)
            };
            let f = render(&gpu, &s, &st, W, H, View::Final);
            assert_eq!(f.gbuffer.views.len(), 2);
            let sets = samples::sample_sets(st.samples);
            let size = ssdo_render::env::sample_map::MAP_SIZE;
            let g = f.cpu_gbuffer();
            let with_views = cpu::direct_occluded(&g, &f.uniforms, &sets, |d| {
                cpu::sample_map_radiance(&f.sample_map, size, d)
            });
            let alone = cpu::direct_occluded(
                &cpu::CpuGBuffer {
                    views: Vec::new(),
                    ..g.clone()
                },
                &f.uniforms,
                &sets,
                |d| cpu::sample_map_radiance(&f.sample_map, size, d),
            );
            // `direct` searches the views with `all` and the camera's view
            // alone with `bounce`; the other port clearly differs (the
            // views were read, or not).
            let (direct, other) = match passes {
                ViewPasses::All => (&with_views, &alone),
                ViewPasses::Bounce => (&alone, &with_views),
            };
            let (share, mean_rel) = relative_agreement(&f.direct_occluded, direct);
            eprintln!(
                "{name}, views ({passes}), gpu vs cpu direct: {share} within 1e-3, mean rel {mean_rel:.2e}"
            );
            assert!(
                share > 0.995 && mean_rel < 1e-3,
                "direct: {share}, {mean_rel}"
            );
            let (share_other, _) = relative_agreement(&f.direct_occluded, other);
            assert!(
                share_other < 0.99,
                "{passes}: the other port agrees too: {share_other}"
            );
            let stride = resolution.stride();
            let indirect = sampled_area(&cpu::indirect_raw(&g, &f.uniforms, &sets), W, H, stride);
            let gpu_indirect = sampled_area(&f.indirect_raw, W, H, stride);
            assert!(mean(gpu_indirect.iter().map(|c| c.max_element())) > 1e-4);
            let (share, mean_rel) = relative_agreement(&gpu_indirect, &indirect);
            eprintln!(
                "{name}, views, gpu vs cpu indirect at {resolution}: {share} within 1e-3, mean rel {mean_rel:.2e}"
            );
            assert!(
                share > 0.995 && mean_rel < 1e-3,
                "indirect: {share}, {mean_rel}"
            );
        }
    }
}
