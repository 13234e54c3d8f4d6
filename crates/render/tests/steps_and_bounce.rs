//! The estimators of docs/design.md section 9.5: points along each sample
//! direction (`steps`) and the bounce's two estimators (`bounce_estimator`),
//! against the near-visibility reference, against the energy bound of a
//! bounce, and against the CPU port; and the prefilter of the environment
//! the occluded directions read (section 2.1), against the same reference.

mod common;

use common::*;
use glam::Vec3;
use ssdo_reference::{PixelEstimate, ReferenceSettings, Tracer, Visibility};
use ssdo_render::settings::{FarBounce, SunMode};
use ssdo_render::ssdo::cpu;
use ssdo_render::{BounceEstimator, Lookup, Method, Resolution, Settings, View, samples};
use ssdo_scene::{Environment, Scene};

/// The sampling radius of these scenes: every length below is in r.
const R: f32 = 1.0;

/// The near-visibility reference at up to `count` of `pixels`, spread
/// over the list, averaged.
fn near_reference(s: &Scene, f: &Frame, pixels: &[usize], spp: u32, count: usize) -> PixelEstimate {
    let tracer = Tracer::new(s);
    let rs = ReferenceSettings {
        width: f.width,
        height: f.height,
        spp,
        visibility: Visibility::Near,
        radius: R,
        environment_intensity: s.environment.intensity,
        ..ReferenceSettings::default()
    };
    let step = pixels.len().div_ceil(count).max(1);
    let estimates: Vec<PixelEstimate> = pixels
        .iter()
        .step_by(step)
        .map(|&i| {
            let (x, y) = (i as u32 % f.width, i as u32 / f.width);
            let e = ssdo_reference::shade_pixel(&tracer, s, &rs, x, y).unwrap();
            assert!(e.geometry);
            e
        })
        .collect();
    let n = estimates.len() as f32;
    let mut m = estimates[0];
    m.direct = estimates.iter().map(|e| e.direct).sum::<Vec3>() / n;
    m.indirect = estimates.iter().map(|e| e.indirect).sum::<Vec3>() / n;
    m
}

#[test]
fn more_steps_halve_the_error_beside_a_thin_wall() {
    // A wall 0.2 r thick and 2 r high along Z under a sky bright towards
    // +X. The floor 0.2 r from its +X face sees the bright half open and the
    // dark half hidden, the floor 0.2 r from its -X face the reverse; each
    // side is seen by a camera on its own side (mirror images). With one
    // point per direction, a direction whose point falls short of the wall
    // counts as open.
    let gpu = gpu();
    let rho = 0.6;
    let thickness = 0.2 * R;
    let wall_scene = |sign: f32| {
        scene(
            vec![
                floor(Vec3::splat(rho)),
                cuboid(
                    Vec3::new(thickness, 2.0 * R, 40.0),
                    Vec3::new(0.0, R, 0.0),
                    Vec3::splat(rho),
                ),
            ],
            half_bright(2.0, 0.1),
            camera(
                Vec3::new(sign * 2.5 * R, 2.0 * R, 1.5 * R),
                Vec3::new(sign * 0.3 * R, 0.0, 0.0),
            ),
            vec![],
        )
    };
    let strip = |f: &Frame, sign: f32| {
        f.pixels_where(|_, p| {
            p.y.abs() < 1e-3
                && p.z.abs() < 0.3 * R
                && (sign * p.x - 0.5 * thickness - 0.2 * R).abs() < 0.02 * R
        })
    };
    let sides = [1.0f32, -1.0];
    let scenes = sides.map(wall_scene);
    let reference: Vec<f32> = sides
        .iter()
        .zip(&scenes)
        .map(|(&sign, s)| {
            let f = render(
                &gpu,
                s,
                &common::without_far_field(),
                192,
                144,
                View::Direct,
            );
            let px = strip(&f, sign);
            near_reference(s, &f, &px, 4096, 8).direct.x
        })
        .collect();
    let estimate = |steps: u32, method: Method| -> Vec<f32> {
        let st = Settings {
            method,
            samples: 256,
            radius: R,
            steps,
            indirect: false,
            // The cube level's radiance per direction: the SH lookup's
            // 90-degree lobes would blur the sky's edge into the error.
            lookup: Lookup::Cube,
            ..common::without_far_field()
        };
        sides
            .iter()
            .zip(&scenes)
            .map(|(&sign, s)| {
                let f = render(&gpu, s, &st, 192, 144, View::Direct);
                let px = strip(&f, sign);
                assert!(px.len() > 10, "{} floor pixels", px.len());
                mean(px.iter().map(|&i| f.direct[i].x))
            })
            .collect()
    };
    let error = |v: &[f32]| {
        v.iter()
            .zip(&reference)
            .map(|(e, r)| (e / r - 1.0).abs())
            .sum::<f32>()
            / v.len() as f32
    };
    let one = estimate(1, Method::Ssdo);
    let e1 = error(&one);
    eprintln!(
        "thin wall, floor 0.2 r out: near reference bright {:.3} dark {:.3}; steps = 1: {:.3} \
         {:.3}, mean relative error {e1:.3}",
        reference[0], reference[1], one[0], one[1]
    );
    for steps in [4, 8] {
        let v = estimate(steps, Method::Ssdo);
        let e = error(&v);
        eprintln!(
            "steps = {steps}: {:.3} {:.3}, mean relative error {e:.3}",
            v[0], v[1]
        );
        assert!(
            e <= 0.5 * e1,
            "steps = {steps}: error {e} against {e1} with one step"
        );
    }
    // The SSAO baseline takes the same steps: it finds more occlusion too.
    let (ssao1, ssao4) = (estimate(1, Method::Ssao), estimate(4, Method::Ssao));
    eprintln!("ssao: steps = 1 {ssao1:?}, steps = 4 {ssao4:?}");
    assert!(ssao4[0] < ssao1[0] - 0.01 && ssao4[1] < ssao1[1] - 0.01);
}

/// A floor and a wall 2 r high and r thick along Z, its -X face at
/// x = -0.5 r, both of albedo `rho`, under `sky`, seen from the wall's -X
/// side: the wall hides, within r, the sky towards +X from the floor beside
/// that face.
fn wall_hiding_the_sky(sky: Environment, rho: f32) -> Scene {
    scene(
        vec![
            floor(Vec3::splat(rho)),
            cuboid(
                Vec3::new(R, 2.0 * R, 40.0),
                Vec3::new(0.0, R, 0.0),
                Vec3::splat(rho),
            ),
        ],
        sky,
        camera(
            Vec3::new(-2.5 * R, 2.0 * R, 1.5 * R),
            Vec3::new(-0.8 * R, 0.0, 0.0),
        ),
        vec![],
    )
}

#[test]
fn a_wall_hiding_a_glow_takes_its_light_at_the_default_samples() {
    // A wall 2 r high and r thick hides, within r, everything towards +X
    // from the floor 0.2 r from its -X face. Two skies: 0.1 with a glow
    // 5 (d · s)^24 about s, 25 degrees up towards +X (13.6 degrees to half
    // its peak, like the procedural sky's; about 60 % of the open floor's
    // light), and 1 towards +X, 0.1 towards -X. At the default N = 16 the
    // hidden floor gets what the near reference gets only if
    // - the occluded directions read the environment no wider than the
    //   16 N directions of the interleaved sets resolve: prefiltered to one
    //   pixel's 2π/N (about 40 degrees) the glow and the sky's edge spread
    //   into directions no sample reads, and the shadow keeps their light;
    // - a pixel's raw estimate may go below 0: one direction towards the
    //   glow takes more than a pixel's E(n)/π, and clamping each pixel
    //   before the blur averages the sets cuts that direction short.
    // Six frames (6 x 256 directions) average out the quadrature of the
    // glow (±25 % between single frames).
    let gpu = gpu();
    let rho = 0.6;
    let s_dir = Vec3::new(25f32.to_radians().cos(), 25f32.to_radians().sin(), 0.0);
    let glow = panorama("a glow 25 degrees up towards +X", move |d| {
        0.1 + 5.0 * d.dot(s_dir).max(0.0).powi(24)
    });
    let hidden = |f: &Frame| {
        f.pixels_where(|_, p| {
            p.y.abs() < 1e-3 && p.z.abs() < 0.3 * R && (p.x + 0.7 * R).abs() < 0.02 * R
        })
    };
    // The glow's tolerance: its prefiltered light blurs over the floor's
    // horizon, where no sample reads it, so the shadow keeps 1.25 times the
    // reference's light at the default prefilter now that the open part,
    // E(n), is exact (1.12 with order-2 SH, whose E(n) was 2 % low and hid
    // half of it). Prefiltering 4 and 16 times narrower gives 1.13 and
    // 1.09, but costs the real scenes more in noise (docs/quality.md, "The
    // irradiance map"); 2π/N gave 1.9 with SH.
    for (name, sky, tolerance) in [
        ("glow", glow, 0.3),
        ("half-bright sky", half_bright(1.0, 0.1), 0.15),
    ] {
        let s = wall_hiding_the_sky(sky, rho);
        let first = render(
            &gpu,
            &s,
            &common::without_far_field(),
            192,
            144,
            View::Direct,
        );
        let px = hidden(&first);
        assert!(px.len() > 10, "{} floor pixels", px.len());
        let reference = near_reference(&s, &first, &px, 4096, 8).direct.x;
        for lookup in [Lookup::Cube, Lookup::Map, Lookup::Sh] {
            let value = mean((0..6).map(|frame| {
                let st = Settings {
                    radius: R,
                    indirect: false,
                    lookup,
                    frame,
                    // The glow would be taken out as a sun, shadowed by a map.
                    sun: SunMode::Off,
                    ..common::without_far_field()
                };
                let f = render(&gpu, &s, &st, 192, 144, View::Direct);
                mean(hidden(&f).iter().map(|&i| f.direct[i].x))
            }));
            eprintln!("{name}, {lookup:?}: hidden floor {value:.4}, near reference {reference:.4}");
            if lookup == Lookup::Sh {
                // Order-2 SH holds neither: measured, not held.
                continue;
            }
            assert!(
                (value / reference - 1.0).abs() < tolerance,
                "{name}, {lookup:?}: hidden floor {value} against {reference}"
            );
        }
    }
}

#[test]
fn with_sun_screen_the_search_shadows_a_panoramas_sun_within_r() {
    // The wall above under a sky of 0.2 with a sun: a disc of 3 degrees'
    // radius and radiance 290 (irradiance 2.5 facing it), 25 degrees up
    // towards +X. From the floor 0.2 r from the wall's -X face the disc's
    // way meets the wall 0.09 r up: the near reference has the floor in the
    // sun's shadow. `sun = off` leaves the disc in the environment, where
    // 16 directions a pixel find it about once a tile; `sun = screen` takes
    // it out and tests its own direction.
    let gpu = gpu();
    let rho = 0.6;
    let s_dir = Vec3::new(25f32.to_radians().cos(), 25f32.to_radians().sin(), 0.0);
    let cos_disc = 3f32.to_radians().cos();
    let sky = panorama("a sun 25 degrees up towards +X", move |d| {
        if d.dot(s_dir) > cos_disc { 290.2 } else { 0.2 }
    });
    let s = wall_hiding_the_sky(sky, rho);
    let strip = |f: &Frame, x: f32| {
        f.pixels_where(|_, p| p.y.abs() < 1e-3 && p.z.abs() < 0.3 * R && (p.x - x).abs() < 0.02 * R)
    };
    let (hidden, open) = (-0.7 * R, -1.9 * R);
    let first = render(
        &gpu,
        &s,
        &common::without_far_field(),
        192,
        144,
        View::Direct,
    );
    let (hidden_px, open_px) = (strip(&first, hidden), strip(&first, open));
    assert!(
        hidden_px.len() > 10 && open_px.len() > 10,
        "{} and {} floor pixels",
        hidden_px.len(),
        open_px.len()
    );
    let reference = |px: &[usize]| near_reference(&s, &first, px, 4096, 8).direct.x;
    let (hidden_ref, open_ref) = (reference(&hidden_px), reference(&open_px));
    let settings = |sun, frame| Settings {
        radius: R,
        indirect: false,
        lookup: Lookup::Map,
        frame,
        sun,
        ..common::without_far_field()
    };
    // Over six frames (6 x 256 directions a tile), as the glow test does.
    let at = |sun, x: f32| {
        mean((0..6).map(|frame| {
            let f = render(&gpu, &s, &settings(sun, frame), 192, 144, View::Direct);
            mean(strip(&f, x).iter().map(|&i| f.direct[i].x))
        }))
    };
    let (off, screen) = (at(SunMode::Off, hidden), at(SunMode::Screen, hidden));
    let open_screen = at(SunMode::Screen, open);
    eprintln!(
        "hidden floor: off {off:.4}, screen {screen:.4}, near reference {hidden_ref:.4}; \
         open floor: screen {open_screen:.4}, reference {open_ref:.4}"
    );
    assert!(
        (screen / hidden_ref - 1.0).abs() < 0.1,
        "screen: hidden floor {screen} against {hidden_ref}"
    );
    assert!(
        (screen - hidden_ref).abs() < 0.5 * (off - hidden_ref).abs(),
        "screen {screen}, off {off}, reference {hidden_ref}"
    );
    assert!(
        (open_screen / open_ref - 1.0).abs() < 0.03,
        "screen: open floor {open_screen} against {open_ref}"
    );

    // The shaders against the CPU port, SSDO's and vb's.
    for method in [Method::Ssdo, Method::Vb] {
        let st = Settings {
            method,
            ..settings(SunMode::Screen, 0)
        };
        let f = render(&gpu, &s, &st, 192, 144, View::Direct);
        assert_eq!(
            f.uniforms.env_sun_radiance[3], 2.0,
            "the sun is out as environment light"
        );
        let sets = samples::sample_sets(st.samples);
        let size = ssdo_render::env::sample_map::MAP_SIZE;
        let lookup = |d| cpu::sample_map_radiance(&f.sample_map, size, d);
        let want = match method {
            Method::Vb => {
                ssdo_render::vb::cpu::direct_occluded(&f.cpu_gbuffer(), &f.uniforms, &sets, lookup)
            }
            _ => cpu::direct_occluded(&f.cpu_gbuffer(), &f.uniforms, &sets, lookup),
        };
        let (share, rel) = relative_agreement(&f.direct_occluded, &want);
        eprintln!("{method:?}, sun = screen: gpu vs cpu direct {share} within 1e-3, {rel:.2e}");
        assert!(share > 0.995 && rel < 1e-3, "{method:?}: {share} {rel}");
    }
}

/// A floor (albedo 0.8) beside a long wall (albedo ρ_w, 2 r high and r
/// thick, its face at z = 0 towards +Z) under a uniform sky, seen from the
/// side, in front of the wall.
fn bounce_wall_scene(wall_albedo: Vec3) -> Scene {
    scene(
        vec![
            floor(Vec3::splat(0.8)),
            cuboid(
                Vec3::new(40.0, 2.0 * R, R),
                Vec3::new(0.0, R, -0.5 * R),
                wall_albedo,
            ),
        ],
        Environment::uniform(Vec3::ONE),
        camera(
            Vec3::new(0.0, 1.6 * R, 3.2 * R),
            Vec3::new(0.0, 0.0, 0.8 * R),
        ),
        vec![],
    )
}

#[test]
fn the_default_bounce_beside_a_wall_is_within_ten_percent_of_the_near_reference() {
    let gpu = gpu();
    let s = bounce_wall_scene(Vec3::new(0.9, 0.5, 0.2));
    // The near reference has no senders beyond r: the bounce stops there.
    let st = Settings {
        samples: 64,
        radius: R,
        bounce_reach: 1.0,
        ..common::without_far_field()
    };
    let f = render(&gpu, &s, &st, 256, 256, View::Indirect);
    for d in [0.1, 0.3, 0.6] {
        let px = f.pixels_where(|_, p| {
            p.y.abs() < 1e-3 && p.x.abs() < 0.5 && (p.z - d * R).abs() < 0.02 * R
        });
        assert!(px.len() > 10, "{} floor pixels at {d} r", px.len());
        let got = mean(px.iter().map(|&i| f.indirect[i].x));
        let reference = near_reference(&s, &f, &px, 4096, 8).indirect.x;
        eprintln!(
            "bounce {d} r from the wall's foot: {got:.4}, near reference {reference:.4} \
             ({:.3} of it)",
            got / reference
        );
        assert!(
            (got / reference - 1.0).abs() < 0.10,
            "{d} r from the foot: {got} vs the near reference {reference}"
        );
    }
}

#[test]
fn the_bounce_sends_from_where_the_way_enters_the_wall() {
    // The wall of the test above, dark (albedo 0.05) up to 0.25 r and
    // bright (0.9) above. A direction from the floor that enters the dark
    // band is found occluded up to r / steps inside the wall, and the
    // camera, above and in front, sees the face at that point's pixel
    // higher up, on the bright part: without the refinement the bounce
    // takes the bright part's light for the dark band's.
    let gpu = gpu();
    let band = 0.25 * R;
    let s = scene(
        vec![
            floor(Vec3::splat(0.8)),
            cuboid(
                Vec3::new(40.0, band, R),
                Vec3::new(0.0, 0.5 * band, -0.5 * R),
                Vec3::splat(0.05),
            ),
            cuboid(
                Vec3::new(40.0, 2.0 * R - band, R),
                Vec3::new(0.0, R + 0.5 * band, -0.5 * R),
                Vec3::splat(0.9),
            ),
        ],
        Environment::uniform(Vec3::ONE),
        camera(
            Vec3::new(0.0, 1.6 * R, 3.2 * R),
            Vec3::new(0.0, 0.0, 0.8 * R),
        ),
        vec![],
    );
    let estimate = |bounce_refine: u32| {
        let st = Settings {
            samples: 64,
            radius: R,
            bounce_reach: 1.0,
            bounce_refine,
            ..common::without_far_field()
        };
        render(&gpu, &s, &st, 256, 256, View::Indirect)
    };
    let (unrefined, refined) = (
        estimate(0),
        estimate(common::without_far_field().bounce_refine),
    );
    for d in [0.1, 0.3, 0.6] {
        let px = refined.pixels_where(|_, p| {
            p.y.abs() < 1e-3 && p.x.abs() < 0.5 && (p.z - d * R).abs() < 0.02 * R
        });
        assert!(px.len() > 10, "{} floor pixels at {d} r", px.len());
        let at = |f: &Frame| mean(px.iter().map(|&i| f.indirect[i].x));
        let (before, got) = (at(&unrefined), at(&refined));
        let reference = near_reference(&s, &refined, &px, 4096, 8).indirect.x;
        eprintln!(
            "{d} r from the foot: bounce {got:.4} ({:.3} of the near reference {reference:.4}), \
             unrefined {before:.4} ({:.3})",
            got / reference,
            before / reference
        );
        let (error, unrefined_error) = (
            (got / reference - 1.0).abs(),
            (before / reference - 1.0).abs(),
        );
        assert!(
            error < 0.10,
            "{d} r from the foot: {got} vs the near reference {reference}"
        );
        // The test tells the two apart: without the refinement the error
        // is more than twice as large.
        assert!(
            unrefined_error > 2.0 * error,
            "{d} r from the foot: unrefined {before}, refined {got}, reference {reference}"
        );
    }
}

#[test]
fn the_bounce_beyond_r_matches_the_near_reference_of_its_reach() {
    // The floor 1.5 r and 2.5 r in front of a wall 2 r high and 3 r wide:
    // every sender lies beyond r, so the bounce within r is dark there.
    // Searching on to 4 r (`bounce_reach`) it must match the near reference
    // of radius 4 r, which counts the senders within 4 r. The wall's face is
    // lit by a light travelling along -Z (the floor gets none), under a
    // black sky, so the senders' radiance is the same in both however far
    // they see; and the whole wall is in the frame, which is all screen
    // space can see.
    let gpu = gpu();
    let mut s = scene(
        vec![
            floor(Vec3::splat(0.8)),
            cuboid(
                Vec3::new(3.0 * R, 2.0 * R, R),
                Vec3::new(0.0, R, -0.5 * R),
                Vec3::splat(0.9),
            ),
        ],
        Environment::uniform(Vec3::ZERO),
        camera(
            Vec3::new(0.0, 2.5 * R, 6.0 * R),
            Vec3::new(0.0, 0.5 * R, 1.0 * R),
        ),
        vec![],
    );
    s.directional_lights = vec![ssdo_scene::DirectionalLight::new(
        Vec3::new(0.0, 0.0, -1.0),
        Vec3::ONE,
        3.0,
    )];
    let reach = 4.0;
    let estimate = |bounce_reach: f32, steps: u32| {
        let st = Settings {
            samples: 64,
            radius: R,
            steps,
            bounce_reach,
            ..common::without_far_field()
        };
        render(&gpu, &s, &st, 256, 256, View::Indirect)
    };
    let within_r = estimate(1.0, 4);
    let (beyond, beyond8) = (estimate(reach, 4), estimate(reach, 8));
    let tracer = Tracer::new(&s);
    let rs = ReferenceSettings {
        width: beyond.width,
        height: beyond.height,
        spp: 2048,
        visibility: Visibility::Near,
        radius: reach * R,
        environment_intensity: s.environment.intensity,
        ..ReferenceSettings::default()
    };
    for d in [1.5, 2.5] {
        let px = beyond.pixels_where(|_, p| {
            p.y.abs() < 1e-3 && p.x.abs() < 0.25 * R && (p.z - d * R).abs() < 0.02 * R
        });
        assert!(px.len() > 10, "{} floor pixels at {d} r", px.len());
        let at = |f: &Frame| mean(px.iter().map(|&i| f.indirect[i].x));
        let (dark, got, got8) = (at(&within_r), at(&beyond), at(&beyond8));
        let reference = reference_indirect_mean(&tracer, &s, &rs, beyond.width, &px, 8);
        eprintln!(
            "{d} r from the foot: bounce within r {dark:.4}; to {reach} r {got:.4} with 4 steps \
             ({:.3} of the reference), {got8:.4} with 8 ({:.3}); near reference of radius \
             {reach} r {reference:.4}",
            got / reference,
            got8 / reference
        );
        assert!(reference > 0.02, "the reference has a bounce: {reference}");
        assert!(
            dark < 0.05 * reference,
            "within r: {dark} against {reference}"
        );
        assert!(
            (got / reference - 1.0).abs() < 0.3,
            "{d} r from the foot: {got} vs the near reference {reference}"
        );
        // Four points over 3 r lie 0.75 r apart and step over the wall's
        // top edge (docs/quality.md); twice as many step over less.
        assert!(
            (got8 / reference - 1.0).abs() < (got / reference - 1.0).abs(),
            "8 steps {got8} no nearer the reference {reference} than 4 ({got})"
        );
    }
}

/// The estimators under test: every bounce estimator with one and several
/// steps, and with several steps searching on to 3 r (`bounce_reach`).
fn variants() -> Vec<(BounceEstimator, u32, f32)> {
    BounceEstimator::ALL
        .iter()
        .flat_map(|&e| [(e, 1, 1.0), (e, 3, 1.0), (e, 3, 3.0)])
        .collect()
}

#[test]
fn no_bounce_exceeds_its_brightest_sender_times_its_occluded_fraction() {
    // Per texel: the bounce (before albedo) is at most the largest sender
    // radiance it read times the share of its directions that found a
    // sender: a bounce of strength 1 cannot send more than its senders
    // have, over the part of the hemisphere they fill. Close senders push
    // the form factor's 1/d² far above that.
    let gpu = gpu();
    let scenes = [
        ssdo_scene::builtin::default_scene(),
        bounce_wall_scene(Vec3::new(0.9, 0.5, 0.2)),
    ];
    // The far-field bounce's senders count in both: with its maps on, at
    // every reach.
    let far = [
        (BounceEstimator::Gather, 3, 1.0),
        (BounceEstimator::Gather, 3, 3.0),
    ]
    .map(|v| (v, FarBounce::TwentyFour));
    let cases: Vec<_> = variants()
        .into_iter()
        .map(|v| (v, FarBounce::Off))
        .chain(far)
        .collect();
    for s in &scenes {
        for ((estimator, steps, reach), far_bounce) in cases.iter().copied() {
            let st = Settings {
                samples: 16,
                radius: 0.5,
                steps,
                bounce_estimator: estimator,
                bounce_reach: reach,
                far_bounce,
                indirect_resolution: Resolution::Full,
                lookup: Lookup::Map,
                ..common::without_far_field()
            };
            let f = render(&gpu, s, &st, 128, 96, View::Final);
            let reads = cpu::bounce_reads(&f.cpu_gbuffer(), &f.uniforms, &samples::sample_sets(16));
            let (mut bounced, mut worst, mut gpu_above) = (0, 0.0f32, 0);
            for (i, b) in reads.iter().enumerate() {
                let bound = b.brightest * b.occluded;
                let within = |v: Vec3| v.cmple(bound * 1.001 + 1e-5).all();
                assert!(
                    within(b.bounce),
                    "{} {estimator} steps = {steps} reach {reach} far bounce {far_bounce}: bounce {} above {bound} \
                     (brightest sender {}, occluded {})",
                    s.name,
                    b.bounce,
                    b.brightest,
                    b.occluded
                );
                // The bound is the port's: the GPU's bounce is held to it
                // where the two agree on which directions meet a sender.
                // A far-field bounce map's texel or depth comparison can
                // come out the other way at a boundary in the GPU's float
                // arithmetic, a whole direction more or less.
                if !within(f.indirect_raw[i]) {
                    gpu_above += 1;
                }
                if b.bounce.max_element() > 1e-3 {
                    bounced += 1;
                    worst = worst.max((b.bounce / bound.max(Vec3::splat(1e-9))).max_element());
                }
            }
            eprintln!(
                "{} {estimator} steps = {steps} reach {reach} far bounce {far_bounce}: {bounced} texels bounce, the largest at {worst:.3} \
                 of its bound; the GPU's above the port's bound at {gpu_above}",
                s.name
            );
            assert!(bounced > 100, "the scene has a bounce");
            let allowed = if far_bounce == FarBounce::Off {
                0
            } else {
                reads.len() / 1000
            };
            assert!(
                gpu_above <= allowed,
                "{} {estimator} steps = {steps} reach {reach} far bounce {far_bounce}: the GPU's bounce above the bound at {gpu_above} texels",
                s.name
            );
        }
    }
}

#[test]
fn steps_and_both_estimators_agree_with_the_cpu_port() {
    let gpu = gpu();
    let s = ssdo_scene::builtin::default_scene();
    for (estimator, steps, reach) in variants() {
        for resolution in [Resolution::Full, Resolution::Half] {
            let st = Settings {
                samples: 16,
                radius: 0.5,
                steps,
                bounce_estimator: estimator,
                bounce_reach: reach,
                indirect_resolution: resolution,
                lookup: Lookup::Map,
                ..common::without_far_field()
            };
            let (w, h) = (128, 80);
            let f = render(&gpu, &s, &st, w, h, View::Final);
            let sets = samples::sample_sets(16);
            let g = f.cpu_gbuffer();
            let size = ssdo_render::env::sample_map::MAP_SIZE;
            let map = &f.sample_map;
            let direct = cpu::direct_occluded(&g, &f.uniforms, &sets, |d| {
                cpu::sample_map_radiance(map, size, d)
            });
            let (share, rel) = relative_agreement(&f.direct_occluded, &direct);
            eprintln!(
                "{estimator} steps = {steps} reach {reach} {resolution}: direct {share} within 1e-3, {rel:.2e}"
            );
            assert!(share > 0.995 && rel < 1e-3, "direct: {share} {rel}");
            let stride = resolution.stride();
            let cpu_indirect =
                sampled_area(&cpu::indirect_raw(&g, &f.uniforms, &sets), w, h, stride);
            let gpu_indirect = sampled_area(&f.indirect_raw, w, h, stride);
            let (share, rel) = relative_agreement(&gpu_indirect, &cpu_indirect);
            eprintln!(
                "{estimator} steps = {steps} reach {reach} {resolution}: indirect {share} within 1e-3, {rel:.2e}"
            );
            assert!(share > 0.995 && rel < 1e-3, "indirect: {share} {rel}");
            assert!(cpu_indirect.iter().any(|c| c.max_element() > 1e-3));
            if reach > 1.0 {
                // The agreement covers the senders beyond r: without them
                // the port's bounce is clearly darker.
                let mut within_r = f.uniforms;
                within_r.bounce_reach = within_r.radius;
                let near_only = cpu::indirect_raw(&g, &within_r, &sets);
                let total = |v: &[Vec3]| v.iter().map(|c| c.x + c.y + c.z).sum::<f32>();
                let (all, near) = (
                    total(&cpu::indirect_raw(&g, &f.uniforms, &sets)),
                    total(&near_only),
                );
                eprintln!("reach {reach}: the port's bounce {all:.1}, within r alone {near:.1}");
                assert!(all > 1.1 * near, "beyond r adds {all} against {near}");
            }
            // The agreement covers the refinement of the senders: without
            // it the port's bounce is clearly another.
            let mut unrefined = f.uniforms;
            unrefined.bounce_refine = 0;
            let without = sampled_area(&cpu::indirect_raw(&g, &unrefined, &sets), w, h, stride);
            let (share, rel) = relative_agreement(&gpu_indirect, &without);
            eprintln!(
                "{estimator} steps = {steps} reach {reach} {resolution}: unrefined port {share} within 1e-3, {rel:.2e}"
            );
            assert!(
                rel > 1e-2,
                "without the refinement: {share} within 1e-3, {rel}"
            );
        }
    }
}

#[test]
#[ignore = "a measurement, not a check: prints which factor of the bounce loses energy \
            (docs/quality.md); run with --ignored --nocapture"]
fn measure_the_bounce_beside_a_wall_factor_by_factor() {
    // The raster bounce over the near reference's at three distances from
    // the wall's foot, N = 64, one factor changed at a time from the
    // former defaults (patch, one step, half resolution, blurred).
    let gpu = gpu();
    let s = bounce_wall_scene(Vec3::new(0.9, 0.5, 0.2));
    let base = Settings {
        samples: 64,
        radius: R,
        steps: 1,
        bounce_estimator: BounceEstimator::Patch,
        bounce_reach: 1.0,
        ..common::without_far_field()
    };
    let distances = [0.1f32, 0.3, 0.6];
    let strip = |f: &Frame, d: f32| {
        f.pixels_where(|_, p| p.y.abs() < 1e-3 && p.x.abs() < 0.5 && (p.z - d * R).abs() < 0.02 * R)
    };
    let probe = render(&gpu, &s, &base, 256, 256, View::Indirect);
    let reference: Vec<PixelEstimate> = distances
        .iter()
        .map(|&d| near_reference(&s, &probe, &strip(&probe, d), 4096, 8))
        .collect();
    // The senders' radiance: the wall's direct light, raster against the
    // near reference, 0.1 r to 0.6 r up the wall.
    let wall =
        probe.pixels_where(|_, p| p.z.abs() < 1e-3 && p.x.abs() < 0.5 && p.y > 0.1 && p.y < 0.6);
    let wall_reference = near_reference(&s, &probe, &wall, 4096, 8).direct.x;
    let wall_raster = mean(wall.iter().map(|&i| probe.direct[i].x));
    eprintln!(
        "sender radiance (the wall's direct, 0.1-0.6 r up): raster {wall_raster:.4}, near \
         reference {wall_reference:.4}, ratio {:.3}",
        wall_raster / wall_reference
    );
    let variants: Vec<(&str, Settings)> = vec![
        ("former defaults", base),
        (
            "no blur",
            Settings {
                blur: false,
                ..base
            },
        ),
        (
            "full resolution",
            Settings {
                indirect_resolution: Resolution::Full,
                ..base
            },
        ),
        (
            "distance clamp 0.01 r",
            Settings {
                distance_clamp: 0.01,
                ..base
            },
        ),
        (
            "thickness 4 r",
            Settings {
                thickness: 4.0,
                ..base
            },
        ),
        ("steps 4", Settings { steps: 4, ..base }),
        ("steps 8", Settings { steps: 8, ..base }),
        (
            "gather",
            Settings {
                bounce_estimator: BounceEstimator::Gather,
                ..base
            },
        ),
        (
            "gather, steps 2",
            Settings {
                bounce_estimator: BounceEstimator::Gather,
                steps: 2,
                ..base
            },
        ),
        (
            "gather, steps 3",
            Settings {
                bounce_estimator: BounceEstimator::Gather,
                steps: 3,
                ..base
            },
        ),
        (
            "gather, steps 4",
            Settings {
                bounce_estimator: BounceEstimator::Gather,
                steps: 4,
                ..base
            },
        ),
        (
            "gather, steps 8",
            Settings {
                bounce_estimator: BounceEstimator::Gather,
                steps: 8,
                ..base
            },
        ),
        (
            "gather, steps 8, full resolution",
            Settings {
                bounce_estimator: BounceEstimator::Gather,
                steps: 8,
                indirect_resolution: Resolution::Full,
                ..base
            },
        ),
    ];
    for (name, st) in variants {
        let f = render(&gpu, &s, &st, 256, 256, View::Indirect);
        let ratios: Vec<String> = distances
            .iter()
            .zip(&reference)
            .map(|(&d, r)| {
                let px = strip(&f, d);
                format!(
                    "{:.3}",
                    mean(px.iter().map(|&i| f.indirect[i].x)) / r.indirect.x
                )
            })
            .collect();
        eprintln!("| {name} | {} |", ratios.join(" | "));
    }
}
