//! Far-field environment shadows (`env_shadows`, docs/design.md section
//! 9.1): occluders within r are SSDO's alone (the maps are read from
//! P + r·ω), occluders beyond r darken `direct` towards the full-visibility
//! reference, and the GPU's factor matches a CPU port traced with rays.

mod common;

use std::f32::consts::PI;
use std::sync::Arc;

use common::{camera, cuboid, floor, gpu, mean, render, scene};
use glam::Vec3;
use ssdo_reference::{ReferenceSettings, Tracer, Visibility};
use ssdo_render::settings::FarFieldSets;
use ssdo_render::shadows::far_field::{FarFieldDirection, far_field_factor, far_field_set_factor};
use ssdo_render::shadows::{ShadowLayout, ShadowScene};
use ssdo_render::{Headless, Settings, Timing, View, readback};
use ssdo_scene::environment::sun::texel_direction;
use ssdo_scene::{Environment, EnvironmentSource, HdrImage, Scene};

const SIZE: (u32, u32) = (96, 64);
const RADIUS: f32 = 0.5;

fn settings(env_shadows: u32) -> Settings {
    Settings {
        samples: 16,
        radius: RADIUS,
        indirect: false,
        temporal: false,
        env_shadows,
        ..common::without_far_field()
    }
}

/// A panorama of radiance `bright` towards +X below 40° of elevation and
/// `dim` elsewhere: a sky bright on one side.
fn bright_side(bright: f32, dim: f32) -> Environment {
    let (w, h) = (256, 128);
    let sin40 = 40f32.to_radians().sin();
    let pixels = (0..w * h)
        .map(|i| {
            let d = texel_direction(w, h, i % w, i / w);
            let v = if d.x > 0.3 && d.y < sin40 {
                bright
            } else {
                dim
            };
            [v; 3]
        })
        .collect();
    Environment {
        source: EnvironmentSource::Equirect(Arc::new(HdrImage::new(w, h, pixels))),
        sky: None,
        intensity: 1.0,
        description: "bright on +X".into(),
    }
}

/// The floor beside a wall 3r away on the bright side of the sky: screen
/// space (within r) cannot see the wall, which hides most of the floor's
/// light.
fn far_wall_scene() -> Scene {
    let wall = cuboid(
        Vec3::new(0.2, 3.0, 8.0),
        Vec3::new(3.0 * RADIUS + 0.1, 1.5, 0.0),
        Vec3::splat(0.7),
    );
    floor_scene(vec![wall], bright_side(4.0, 0.25))
}

fn floor_scene(objects: Vec<ssdo_scene::Object>, env: Environment) -> Scene {
    let mut all = vec![floor(Vec3::splat(0.7))];
    all.extend(objects);
    scene(
        all,
        env,
        camera(Vec3::new(-2.5, 2.5, 0.0), Vec3::new(0.3, 0.0, 0.0)),
        vec![],
    )
}

/// Mean of `direct` (the composite's view, where the far-field factor is
/// applied) over floor pixels satisfying `keep`.
fn floor_direct(scene: &Scene, s: &Settings, keep: impl Fn(Vec3) -> bool) -> f32 {
    let f = render(&gpu(), scene, s, SIZE.0, SIZE.1, View::Direct);
    let pixels = f.pixels_where(|_, p| p.y.abs() < 1e-3 && keep(p));
    assert!(pixels.len() > 10, "{} pixels", pixels.len());
    mean(pixels.iter().map(|i| f.view[*i].x))
}

#[test]
fn an_occluder_within_r_darkens_the_same_with_and_without() {
    // A 0.2 cube whose every point is within 0.45 of the receivers (r =
    // 0.5): read from P + r·ω, no direction's map sees it.
    let env = bright_side(4.0, 0.5);
    let near = |p: Vec3| {
        let d = Vec3::new(p.x, 0.0, p.z - 0.0).length();
        (0.13..0.25).contains(&d)
    };
    let cube = cuboid(Vec3::splat(0.2), Vec3::new(0.0, 0.1, 0.0), Vec3::splat(0.7));
    let with = floor_scene(vec![cube], env.clone());
    let open = floor_scene(vec![], env);
    let off = floor_direct(&with, &settings(0), near);
    let on = floor_direct(&with, &settings(16), near);
    let unoccluded = floor_direct(&open, &settings(0), near);
    eprintln!("within r: off {off}, on {on}, no occluder {unoccluded}");
    // The cube does darken these pixels (SSDO's part, 5 %) ...
    assert!(off < 0.97 * unoccluded, "{off} vs {unoccluded}");
    // ... and the far-field factor adds nothing to it.
    assert!((on / off - 1.0).abs() < 0.02, "on {on} vs off {off}");
    // An open floor keeps its light with the factor on.
    let open_on = floor_direct(&open, &settings(16), near);
    assert!(
        (open_on / unoccluded - 1.0).abs() < 0.01,
        "{open_on} vs {unoccluded}"
    );
}

/// The full-visibility reference's mean `direct` over floor pixels
/// satisfying `keep`.
fn reference_direct(scene: &Scene, keep: impl Fn(Vec3) -> bool) -> f32 {
    let (w, h) = SIZE;
    let reference = ssdo_reference::render(
        scene,
        &ReferenceSettings {
            width: w,
            height: h,
            spp: 64,
            visibility: Visibility::Full,
            radius: RADIUS,
            environment_intensity: 1.0,
            light_intensity: 1.0,
            seed: 3,
            ..ReferenceSettings::default()
        },
        &|_, _| {},
    )
    .unwrap();
    let tracer = Tracer::new(scene);
    let mut values = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let (o, d, t_min) = ssdo_reference::primary_ray(&scene.camera, x, y, w, h);
            let Some(hit) = tracer.intersect(o, d, t_min, f32::INFINITY) else {
                continue;
            };
            let p = tracer.surface(&hit, d).position;
            if p.y.abs() < 1e-3 && keep(p) {
                values.push(reference.at(ssdo_reference::Term::Direct, x, y).x);
            }
        }
    }
    mean(values)
}

#[test]
fn a_wall_beyond_r_darkens_direct_towards_the_full_reference() {
    // A wall 3r away on the bright side: screen space (within r) cannot
    // see it; it hides most of the floor's light.
    let s = far_wall_scene();
    let patch = |p: Vec3| p.x.abs() < 0.3 && p.z.abs() < 0.5;
    let off = floor_direct(&s, &settings(0), patch);
    let on = floor_direct(&s, &settings(16), patch);
    let truth = reference_direct(&s, patch);
    eprintln!("beyond r: off {off}, on {on}, full reference {truth}");
    // Without the factor the wall is invisible: far above the truth.
    assert!(off > 1.3 * truth, "off {off} vs reference {truth}");
    // With it, darker and within a fifth of the truth.
    assert!(on < 0.85 * off, "on {on} vs off {off}");
    assert!(
        (on / truth - 1.0).abs() < 0.2,
        "on {on} vs reference {truth}"
    );
}

/// One frame's far-field factor as the frame applies it, per displayed
/// pixel, with what the CPU port needs to redo it: each pixel's surface
/// point and geometric normal (traced; `None` for the sky), the directions,
/// and each map's texel (for the lookup's lift along the normal).
struct FactorFrame {
    factor: Vec<Vec3>,
    surfaces: Vec<Option<(Vec3, Vec3)>>,
    directions: Vec<FarFieldDirection>,
    texels: Vec<f32>,
}

fn factor_frame(s: &Scene, settings: &Settings) -> FactorFrame {
    let gpu = gpu();
    let mut h = Headless::new(&gpu, s, settings, SIZE.0, SIZE.1).unwrap();
    h.render(&gpu, &s.camera, View::Direct, Timing::Off);
    let directions = h.renderer.far_field_directions().to_vec();
    let layout = ShadowLayout::new(
        &ShadowScene {
            env: &directions,
            ..ShadowScene::of(s)
        },
        settings,
        8192,
    );
    let texels: Vec<f32> = layout.tiles.iter().map(|t| t.depth[3]).collect();
    assert_eq!(texels.len(), directions.len());
    // The displayed pixels (the targets hold the guard band around them).
    let t = h.renderer.targets();
    let factor = readback::read_float_region(&gpu, &t.far_field.texture, t.display)
        .iter()
        .map(|p| Vec3::new(p[0], p[1], p[2]))
        .collect();
    let tracer = Tracer::new(s);
    let surfaces = (0..SIZE.0 * SIZE.1)
        .map(|i| {
            let (o, d, t_min) =
                ssdo_reference::primary_ray(&s.camera, i % SIZE.0, i / SIZE.0, SIZE.0, SIZE.1);
            let hit = tracer.intersect(o, d, t_min, f32::INFINITY)?;
            let surface = tracer.surface(&hit, d);
            Some((surface.position, surface.geometric_normal))
        })
        .collect();
    FactorFrame {
        factor,
        surfaces,
        directions,
        texels,
    }
}

impl FactorFrame {
    /// Each direction's visibility from surface point p (normal n), traced
    /// as far_field.wgsl far_field_seen looks it up: from P + r·ω, 1.5
    /// texels up n.
    fn seen(&self, tracer: &Tracer, p: Vec3, n: Vec3) -> Vec<f32> {
        self.directions
            .iter()
            .zip(&self.texels)
            .map(|(dir, texel)| {
                let from = p + dir.to_light * RADIUS + n * (1.5 * texel);
                if tracer.occluded(from, dir.to_light, f32::INFINITY) {
                    0.0
                } else {
                    1.0
                }
            })
            .collect()
    }
}

/// A floor by a wall and behind a cube, under a sky bright on the wall's
/// side: shadows beyond r both ways.
fn wall_and_cube_scene() -> Scene {
    let objects = vec![
        cuboid(
            Vec3::new(0.2, 2.0, 3.0),
            Vec3::new(1.6, 1.0, 0.0),
            Vec3::splat(0.7),
        ),
        cuboid(
            Vec3::splat(0.6),
            Vec3::new(0.0, 0.3, -1.2),
            Vec3::splat(0.7),
        ),
    ];
    floor_scene(objects, bright_side(4.0, 0.5))
}

/// [`wall_and_cube_scene`]'s factor with 16 directions a set in `sets`
/// sets (maps of 1024 texels, so that only shadow edges differ from rays),
/// and a tracer of the scene for the CPU port.
fn wall_and_cube_factor(sets: FarFieldSets) -> (FactorFrame, Tracer) {
    let s = wall_and_cube_scene();
    let settings = Settings {
        env_shadow_resolution: 1024,
        env_shadow_sets: sets,
        ..settings(16)
    };
    (factor_frame(&s, &settings), Tracer::new(&s))
}

#[test]
fn the_factor_matches_a_cpu_port_traced_with_rays() {
    // One set: every pixel's factor is its own, unblurred.
    let (f, tracer) = wall_and_cube_factor(FarFieldSets::One);
    assert!(f.directions.len() >= 8, "{} directions", f.directions.len());
    let (mut diff, mut count, mut shadowed) = (0.0f64, 0usize, 0usize);
    for (i, surface) in f.surfaces.iter().enumerate() {
        let Some((p, n)) = *surface else { continue };
        let cpu = far_field_factor(&f.directions, n, &f.seen(&tracer, p, n));
        diff += (f.factor[i] - cpu).abs().x as f64;
        count += 1;
        if cpu.x < 0.9 {
            shadowed += 1;
        }
    }
    let mae = diff / count as f64;
    eprintln!("factor: mean |GPU - CPU| {mae:.4} over {count} pixels, {shadowed} shadowed");
    assert!(shadowed > count / 10, "{shadowed} of {count}");
    // Hard one-tap lookups differ from the rays only along shadow edges.
    assert!(mae < 0.02, "{mae}");
    // The powers sum to the environment's: 4π × the mean radiance.
    let total: f32 = f.directions.iter().map(|d| d.power.x).sum();
    assert!(total > 0.5 * 4.0 * PI && total < 4.0 * 4.0 * PI, "{total}");
}

#[test]
fn in_sets_the_blurred_factor_is_the_mean_of_the_sets_factors() {
    // 4 sets of 16: each pixel of a 2 x 2 tile reads its own 16 maps, and
    // the blur that follows averages the tile, so the factor the frame
    // applies is, away from edges, the CPU port's mean over the 4 sets.
    let (f, tracer) = wall_and_cube_factor(FarFieldSets::Four);
    assert_eq!(f.directions.len(), 64);
    let (mut diff, mut spread, mut count) = (0.0f64, 0.0f64, 0usize);
    for (i, surface) in f.surfaces.iter().enumerate() {
        let Some((p, n)) = *surface else { continue };
        let seen = f.seen(&tracer, p, n);
        let sets: Vec<Vec3> = (0..4)
            .map(|set| far_field_set_factor(&f.directions, n, &seen, 4, set))
            .collect();
        let mean_of_sets = sets.iter().sum::<Vec3>() / 4.0;
        diff += (f.factor[i] - mean_of_sets).abs().x as f64;
        spread += sets
            .iter()
            .map(|v| (*v - mean_of_sets).abs().x)
            .sum::<f32>() as f64
            / 4.0;
        count += 1;
    }
    let (mae, spread) = (diff / count as f64, spread / count as f64);
    eprintln!("sets: mean |GPU - mean of sets| {mae:.4}, sets' own spread {spread:.4}");
    // The sets do differ (a pixel reading one alone would be this far off) ...
    assert!(spread > 0.02, "{spread}");
    // ... and the frame's factor is their mean, up to the blur's reach
    // across shadow edges.
    assert!(
        mae < 0.5 * spread,
        "{mae} against the sets' spread {spread}"
    );
}

/// The fraction of the cosine-weighted sky of a receiver at p facing +Y
/// that the planar polygon `corners` hides: Lambert's contour integral,
/// Σ over its edges of the angle they subtend × the +Y component of the
/// unit normal of the plane through p and the edge, over 2π.
fn hidden_fraction(p: Vec3, corners: &[Vec3]) -> f32 {
    let mut sum = 0.0;
    for (i, c) in corners.iter().enumerate() {
        let a = (*c - p).normalize();
        let b = (corners[(i + 1) % corners.len()] - p).normalize();
        if let Some(plane) = a.cross(b).try_normalize() {
            sum += a.dot(b).clamp(-1.0, 1.0).acos() * plane.y;
        }
    }
    (sum / (2.0 * PI)).abs()
}

#[test]
fn sets_of_directions_bring_a_far_walls_sky_shadow_closer_to_its_closed_form() {
    // The contour integral: a roof over everything hides all the sky, a
    // wall rising straight up beside p the half on its side.
    let roof = [-1e4, 1e4].map(|x| [-1e4, 1e4].map(|z| Vec3::new(x, 1.0, z)));
    let roof = [roof[0][0], roof[0][1], roof[1][1], roof[1][0]];
    assert!((hidden_fraction(Vec3::ZERO, &roof) - 1.0).abs() < 1e-3);
    let beside =
        [(0.0, -1e4), (0.0, 1e4), (1e4, 1e4), (1e4, -1e4)].map(|(y, z)| Vec3::new(1e-3, y, z));
    assert!((hidden_fraction(Vec3::ZERO, &beside) - 0.5).abs() < 1e-3);

    // A uniform sky over a 12 x 12 floor and a wall 3 high and 8 long
    // whose face is 0.7 to 3 from the floor points measured, all beyond r:
    // F = 1 - the face's hidden fraction, a smooth rise away from the
    // wall. 16 directions in one set draw it as a few hard steps; 16 a
    // pixel from 4 sets, blurred, come nearer, as near as 64 in one set.
    let floor = common::object(
        ssdo_scene::primitives::plane(12.0, 12.0),
        glam::Mat4::IDENTITY,
        Vec3::splat(0.7),
    );
    let wall = cuboid(
        Vec3::new(0.2, 3.0, 8.0),
        Vec3::new(1.6, 1.5, 0.0),
        Vec3::splat(0.7),
    );
    let face =
        [(0.0, -4.0), (0.0, 4.0), (3.0, 4.0), (3.0, -4.0)].map(|(y, z)| Vec3::new(1.5, y, z));
    let s = scene(
        vec![floor, wall],
        Environment::uniform(Vec3::ONE),
        camera(Vec3::new(-2.5, 2.5, 0.0), Vec3::new(0.0, 0.0, 0.0)),
        vec![],
    );
    let error = |env_shadows: u32, sets: FarFieldSets| {
        let settings = Settings {
            env_shadow_resolution: 512,
            env_shadow_sets: sets,
            ..settings(env_shadows)
        };
        let f = factor_frame(&s, &settings);
        let (mut diff, mut count) = (0.0f64, 0usize);
        for (i, surface) in f.surfaces.iter().enumerate() {
            let Some((p, _)) = *surface else { continue };
            if p.y.abs() < 1e-3 && (-1.5..0.8).contains(&p.x) && p.z.abs() < 1.5 {
                diff += (f.factor[i].x - (1.0 - hidden_fraction(p, &face))).abs() as f64;
                count += 1;
            }
        }
        assert!(count > 200, "{count} floor pixels");
        diff / count as f64
    };
    let one = error(16, FarFieldSets::One);
    let four = error(16, FarFieldSets::Four);
    let many = error(64, FarFieldSets::One);
    eprintln!("mean |F - closed form|: 16 x 1 {one:.4}, 16 x 4 {four:.4}, 64 x 1 {many:.4}");
    assert!(four < 0.7 * one, "4 sets {four} against one {one}");
    assert!(
        four < 1.3 * many,
        "4 sets {four} against 64 directions {many}"
    );
}

#[test]
fn the_bounces_senders_are_shadowed_by_the_far_field_too() {
    // A roof 4r above the floor hides the bright sky above 30° of elevation
    // from everything under it, and a 0.3 cube on the floor sends the
    // bounce to the floor beside it. The roof is beyond r of every sender,
    // so only the far-field factor knows of it: the senders' `direct`, and
    // with it the bounce they send, must fall by that factor. Black below
    // the horizon, so that the face's factor is the same at every height
    // (the floor, within r of the face's foot, would hide light from below
    // there from SSDO and not from the maps, which skip the first r).
    let sin30 = 30f32.to_radians().sin();
    let env = common::panorama("bright above 30°", |d| match d.y {
        y if y > sin30 => 4.0,
        y if y > 0.0 => 1.0,
        _ => 0.0,
    });
    let roof = cuboid(
        Vec3::new(10.0, 0.2, 10.0),
        Vec3::new(0.0, 4.0 * RADIUS + 0.1, 0.0),
        Vec3::splat(0.7),
    );
    let cube = cuboid(
        Vec3::splat(0.3),
        Vec3::new(0.0, 0.15, 0.0),
        Vec3::splat(0.9),
    );
    let s = scene(
        vec![floor(Vec3::splat(0.7)), roof, cube],
        env,
        camera(Vec3::new(-1.4, 1.2, 0.3), Vec3::new(0.0, 0.1, 0.0)),
        vec![],
    );
    let bounce = |k: u32| Settings {
        indirect: true,
        ..settings(k)
    };
    let gpu = gpu();
    // The composite's `direct` view: `direct` as the frame shows it, the
    // factor applied.
    let off = render(&gpu, &s, &bounce(0), SIZE.0, SIZE.1, View::Direct);
    let on = render(&gpu, &s, &bounce(16), SIZE.0, SIZE.1, View::Direct);
    // The cube's face towards the camera (x = -0.15): the senders.
    let senders = off.pixels_where(|i, p| {
        off.has_geometry(i) && (p.x + 0.15).abs() < 1e-3 && (0.03..0.27).contains(&p.y)
    });
    // The floor in front of that face, within r of it: the receivers.
    let receivers = off.pixels_where(|i, p| {
        off.has_geometry(i) && p.y.abs() < 1e-3 && (-0.4..-0.17).contains(&p.x) && p.z.abs() < 0.1
    });
    assert!(
        senders.len() > 10 && receivers.len() > 10,
        "{} senders, {} receivers",
        senders.len(),
        receivers.len()
    );
    let ratio = |a: &[Vec3], b: &[Vec3], pixels: &[usize]| {
        mean(pixels.iter().map(|i| a[*i].x)) / mean(pixels.iter().map(|i| b[*i].x))
    };
    let senders_factor = ratio(&on.view, &off.view, &senders);
    let bounce_factor = ratio(&on.indirect, &off.indirect, &receivers);
    eprintln!(
        "senders' direct on/off {senders_factor:.4}, receivers' bounce on/off {bounce_factor:.4}"
    );
    // The roof does hide most of the senders' light ...
    assert!(senders_factor < 0.5, "senders' factor {senders_factor}");
    // ... and the bounce they send falls with it (unshadowed senders
    // would leave it at 1).
    assert!(
        (bounce_factor / senders_factor - 1.0).abs() < 0.1,
        "bounce on/off {bounce_factor} against the senders' {senders_factor}"
    );
}

#[test]
fn a_moving_cameras_temporal_blend_keeps_the_far_field_shadow() {
    // While the camera moves the temporal pass clamps its history to this
    // frame's neighbourhood, whose raw estimate is before the factor: the
    // range reaches down to the current (shadowed) `direct`, so the clamp
    // must not lift a far-field shadow back towards the unshadowed light.
    let s = far_wall_scene();
    let gpu = gpu();
    let moving = Settings {
        temporal: true,
        ..settings(16)
    };
    let mut h = Headless::new(&gpu, &s, &moving, SIZE.0, SIZE.1).unwrap();
    let mut camera = s.camera;
    for i in 0..6 {
        let turn = glam::Mat3::from_rotation_y(0.01 * i as f32);
        camera.position = turn * s.camera.position;
        h.render(&gpu, &camera, View::Direct, Timing::Off);
    }
    let blended = h.read_hdr(&gpu);
    let mut still = s.clone();
    still.camera = camera;
    let single = render(&gpu, &still, &settings(16), SIZE.0, SIZE.1, View::Direct);
    let patch = single.pixels_where(|_, p| p.y.abs() < 1e-3 && p.x.abs() < 0.3 && p.z.abs() < 0.5);
    assert!(patch.len() > 10, "{} pixels", patch.len());
    let of = |v: &[Vec3]| mean(patch.iter().map(|i| v[*i].x));
    let blended: Vec<Vec3> = blended
        .iter()
        .map(|p| Vec3::new(p[0], p[1], p[2]))
        .collect();
    let (b, one) = (of(&blended), of(&single.view));
    eprintln!("moving camera, temporal: patch direct {b:.4}, one frame {one:.4}");
    assert!(
        (b / one - 1.0).abs() < 0.1,
        "temporal {b} against one frame {one}"
    );
}
