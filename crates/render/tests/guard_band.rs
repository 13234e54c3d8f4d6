//! The guard band (docs/design.md section 9.3): occluders just beyond the
//! frame's edge keep occluding, the displayed image keeps its size and
//! framing, an open floor stays at ρL, and the shader's search over the
//! band agrees with the CPU port.

mod common;

use common::frame_edge::*;
use common::*;
use glam::Vec3;
use ssdo_render::ssdo::cpu;
use ssdo_render::{Lookup, Resolution, Settings, View, samples};
use ssdo_scene::{Camera, Scene};

/// The band the tests turn on: 16 pixels at 128 x 96, 1.2 radii at the
/// floor point's distance.
const BAND: f32 = 0.1;

fn settings(guard_band: f32, samples: u32) -> Settings {
    Settings {
        samples,
        radius: 1.0,
        guard_band,
        // One still frame: the history plays no part.
        temporal: false,
        ..common::without_far_field()
    }
}

/// Mean luminance of a displayed `direct` seen through `camera` over the
/// 8 x 8 pixels around the origin's pixel.
fn patch_direct(camera: &Camera, direct: &[Vec3]) -> f32 {
    let (x, y) = pixel_of(camera, Vec3::ZERO);
    let (x, y) = (x as i32, y as i32);
    assert!(
        x >= 4 && x + 4 <= W as i32 && y >= 4 && y + 4 <= H as i32,
        "patch at ({x}, {y}) leaves the frame"
    );
    mean((y - 4..y + 4).flat_map(|py| {
        (x - 4..x + 4).map(move |px| luminance(direct[(py * W as i32 + px) as usize]))
    }))
}

#[test]
fn an_occluder_that_leaves_the_frame_still_darkens_with_the_band() {
    let gpu = gpu();
    let s = wall_scene();
    // In view: the origin in the middle of the frame, the box beside it.
    // Out of view: turned right until the origin's patch touches the left
    // edge, the box's face 0.4 (about 6 pixels) beyond it.
    let beside = s.camera;
    let out_of_view = turned(&beside, turn_to_left_edge(&beside));
    let open = {
        let mut o = s.clone();
        o.objects.truncate(1);
        o
    };
    let change = |band: f32| {
        let st = settings(band, 32);
        let at = |scene: &Scene, camera: Camera| {
            let scene = Scene {
                camera,
                ..scene.clone()
            };
            patch_direct(
                &camera,
                &render(&gpu, &scene, &st, W, H, View::Direct).direct,
            )
        };
        let (inside, outside) = (at(&s, beside), at(&s, out_of_view));
        let unoccluded = at(&open, out_of_view);
        eprintln!(
            "guard band {band}: floor patch direct {inside:.4} with the box in view, {outside:.4} out of view, {unoccluded:.4} without the box"
        );
        // The box darkens the patch while in view.
        assert!(inside < 0.95 * unoccluded, "{inside} vs {unoccluded}");
        (
            (outside / inside - 1.0).abs(),
            (unoccluded - outside) / (unoccluded - inside),
        )
    };
    let (without, kept_without) = change(0.0);
    let (with, kept_with) = change(BAND);
    eprintln!(
        "change when the box leaves the frame: {:.1} % without the band ({:.0} % of the darkening kept), {:.1} % with it ({:.0} % kept)",
        100.0 * without,
        100.0 * kept_without,
        100.0 * with,
        100.0 * kept_with
    );
    assert!(without > 0.05, "without the band: {without}");
    assert!(with < 0.05, "with the band: {with}");
    assert!(
        kept_with > 0.8,
        "with the band {kept_with} of the darkening kept"
    );
}

#[test]
fn turning_past_a_wall_moves_the_floor_patch_smoothly_with_the_band() {
    let gpu = gpu();
    let s = wall_scene();
    // 16 poses 2 degrees apart, ending with the origin's patch at the left
    // edge and the box's face beyond it.
    let first = turn_to_left_edge(&s.camera) + 30.0;
    let jumps = |band: f32| {
        let st = settings(band, 64);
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
                patch_direct(&camera, &direct)
            })
            .collect();
        let worst = values
            .windows(2)
            .map(|w| (w[1] / w[0] - 1.0).abs())
            .fold(0.0, f32::max);
        eprintln!(
            "guard band {band}: patch direct over the turn {values:.4?}, worst step {worst:.3}"
        );
        worst
    };
    let without = jumps(0.0);
    let with = jumps(BAND);
    assert!(with < 0.05, "with the band a step of {with}");
    assert!(without > with, "without the band {without}, with {with}");
}

#[test]
fn the_open_floor_stays_at_rho_l_with_the_band() {
    let gpu = gpu();
    let s = furnace_scene();
    for band in [BAND, 0.5] {
        let f = render(&gpu, &s, &settings(band, 16), W, H, View::Direct);
        let (worst, pixels) = open_floor_deviation(&f);
        eprintln!(
            "furnace with guard band {band}: worst deviation {worst:.2e} over {pixels} pixels"
        );
        assert!(worst < 0.01, "band {band}: {worst}");
    }
}

#[test]
fn the_displayed_image_keeps_its_size_and_framing() {
    let gpu = gpu();
    let s = ssdo_scene::builtin::default_scene();
    let plain = common::without_far_field_for(&s);
    let banded = Settings {
        guard_band: 0.25,
        ..plain
    };
    for view in [View::Albedo, View::Depth, View::Sky] {
        let a = render(&gpu, &s, &plain, W, H, view);
        let b = render(&gpu, &s, &banded, W, H, view);
        assert_eq!(
            (a.view.len(), b.view.len()),
            ((W * H) as usize, (W * H) as usize)
        );
        assert_eq!(b.display.len(), (W * H * 4) as usize);
        let same = a
            .view
            .iter()
            .zip(&b.view)
            .filter(|(x, y)| {
                (**x - **y).abs().max_element() <= 1e-3 * x.abs().max_element().max(1.0)
            })
            .count();
        let share = same as f32 / a.view.len() as f32;
        eprintln!("{view}: {share} of the pixels alike with and without the band");
        // Rasterised edges may round the other way at a few pixels.
        assert!(share > 0.995, "{view}: {share}");
    }
    // The band was rendered: the G-buffer is larger than the display.
    let f = render(&gpu, &s, &banded, W, H, View::Final);
    assert_eq!(
        (f.gbuffer.width, f.gbuffer.height),
        (W + 2 * 32, H + 2 * 24)
    );
    assert_eq!((f.gbuffer.display.x, f.gbuffer.display.y), (32, 24));
}

#[test]
fn the_search_over_the_band_agrees_with_the_cpu_port() {
    let gpu = gpu();
    let s = wall_scene();
    // The box just beyond the left edge: the band holds it.
    let camera = turned(&s.camera, turn_to_left_edge(&s.camera));
    let s = Scene { camera, ..s };
    for resolution in [Resolution::Full, Resolution::Half] {
        let st = Settings {
            lookup: Lookup::Map,
            indirect_resolution: resolution,
            blur: false,
            ..settings(BAND, 16)
        };
        let f = render(&gpu, &s, &st, W, H, View::Final);
        let sets = samples::sample_sets(st.samples);
        let size = ssdo_render::env::sample_map::MAP_SIZE;
        let g = f.cpu_gbuffer();
        let direct = cpu::direct_occluded(&g, &f.uniforms, &sets, |d| {
            cpu::sample_map_radiance(&f.sample_map, size, d)
        });
        let (share, mean_rel) = relative_agreement(&f.direct_occluded, &direct);
        eprintln!("band, gpu vs cpu direct: {share} within 1e-3, mean rel {mean_rel:.2e}");
        assert!(
            share > 0.995 && mean_rel < 1e-3,
            "direct: {share}, {mean_rel}"
        );
        // Without the band the answer differs near the edge: it was read.
        let no_band = render(
            &gpu,
            &s,
            &Settings {
                guard_band: 0.0,
                ..st
            },
            W,
            H,
            View::Final,
        );
        let (share_no_band, _) = relative_agreement(&f.direct_occluded, &no_band.direct_raw);
        assert!(
            share_no_band < 0.99,
            "the band changed nothing: {share_no_band}"
        );
        let stride = resolution.stride();
        let indirect = sampled_area(&cpu::indirect_raw(&g, &f.uniforms, &sets), W, H, stride);
        let gpu_indirect = sampled_area(&f.indirect_raw, W, H, stride);
        assert!(mean(gpu_indirect.iter().map(|c| c.max_element())) > 1e-4);
        let (share, mean_rel) = relative_agreement(&gpu_indirect, &indirect);
        eprintln!(
            "band, gpu vs cpu indirect at {resolution}: {share} within 1e-3, mean rel {mean_rel:.2e}"
        );
        assert!(
            share > 0.995 && mean_rel < 1e-3,
            "indirect: {share}, {mean_rel}"
        );
    }
}
