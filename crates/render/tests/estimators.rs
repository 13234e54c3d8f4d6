//! The estimators against physical facts and against the CPU port
//! (docs/design.md sections 2 and 5), on the test adapter at small sizes.

mod common;

use std::sync::Arc;

use common::*;
use glam::{Mat4, Vec2, Vec3};
use ssdo_render::settings::FarBounce;
use ssdo_render::ssdo::cpu::{self, CpuGBuffer};
use ssdo_render::uniforms::FrameUniforms;
use ssdo_render::{Method, Resolution, Settings, View, samples};
use ssdo_scene::environment::equirect_to_dir;
use ssdo_scene::{Environment, EnvironmentSource, HdrImage, PointLight, primitives};

const RHO: f32 = 0.6; // exactly 153/255 in the albedo target
const L: f32 = 1.0;

fn settings(method: Method, samples: u32) -> Settings {
    Settings {
        method,
        samples,
        radius: 0.5,
        ..common::without_far_field()
    }
}

/// A floor and a sphere floating above it, under a uniform environment.
fn furnace_scene() -> ssdo_scene::Scene {
    let sphere = object(
        primitives::sphere(0.5, 48),
        Mat4::from_translation(Vec3::new(0.0, 1.5, 0.0)),
        Vec3::splat(RHO),
    );
    scene(
        vec![floor(Vec3::splat(RHO)), sphere],
        Environment::uniform(Vec3::splat(L)),
        camera(Vec3::new(0.0, 3.0, 5.0), Vec3::new(0.0, 0.8, 0.0)),
        vec![],
    )
}

#[test]
fn white_furnace_open_surfaces_get_rho_l_for_every_method() {
    let gpu = gpu();
    let s = furnace_scene();
    for (method, n) in [
        (Method::Ssdo, 8),
        (Method::Ssdo, 16),
        (Method::Ssao, 8),
        (Method::Ssao, 16),
        (Method::None, 16),
    ] {
        let f = render(&gpu, &s, &settings(method, n), 128, 96, View::Direct);
        let centre = Vec3::new(0.0, 1.5, 0.0);
        // The open floor, well away from the sphere's shadow region, and the
        // part of the sphere facing the camera.
        let open_floor =
            f.pixels_where(|_, p| p.y.abs() < 1e-3 && Vec2::new(p.x, p.z).length() > 2.0);
        let to_cam = (s.camera.position - centre).normalize();
        let sphere_front = f.pixels_where(|_, p| {
            (p - centre).length() < 0.51 && (p - centre).normalize().dot(to_cam) > 0.8
        });
        assert!(open_floor.len() > 1000 && sphere_front.len() > 50);
        let worst = open_floor
            .iter()
            .chain(&sphere_front)
            .map(|&i| (f.direct[i].x / (RHO * L) - 1.0).abs())
            .fold(0.0, f32::max);
        eprintln!(
            "furnace {method} N={n}: worst relative deviation {worst:.2e} over {} pixels",
            open_floor.len() + sphere_front.len()
        );
        for set in [&open_floor, &sphere_front] {
            for &i in set.iter() {
                let d = f.direct[i];
                assert!(
                    (d - Vec3::splat(RHO * L)).abs().max_element() < 0.02 * RHO * L,
                    "{method} N={n}: direct {d} at {}",
                    f.world_position(i)
                );
            }
        }
    }
}

/// A floor meeting a tall, wide wall at z = 0 (wall on the -Z side).
fn wall_scene() -> ssdo_scene::Scene {
    let wall = cuboid(
        Vec3::new(40.0, 10.0, 1.0),
        Vec3::new(0.0, 5.0, -0.5),
        Vec3::splat(RHO),
    );
    scene(
        vec![floor(Vec3::splat(RHO)), wall],
        Environment::uniform(Vec3::splat(L)),
        camera(Vec3::new(0.0, 1.6, 3.2), Vec3::new(0.0, 0.0, 0.8)),
        vec![],
    )
}

#[test]
fn wall_foot_gets_half_the_open_value_rising_to_it_beyond_r() {
    let gpu = gpu();
    let s = wall_scene();
    let r = 1.0;
    let settings = Settings {
        samples: 16,
        radius: r,
        ..common::without_far_field()
    };
    // Fine enough that the foot row of floor pixels lies about r / 100 from
    // the wall and the blur's footprint there spans a few hundredths of r.
    let f = render(&gpu, &s, &settings, 384, 384, View::Direct);
    let open = RHO * L;
    let floor_at = |lo: f32, hi: f32| {
        let px =
            f.pixels_where(|_, p| p.y.abs() < 1e-3 && p.x.abs() < 0.5 && p.z >= lo && p.z < hi);
        mean(px.iter().map(|&i| f.direct[i].x))
    };
    // The row of floor pixels touching the wall.
    let foot = floor_at(0.0, 0.017);
    eprintln!(
        "wall foot: {foot} = {:.3} of the open value {open}",
        foot / open
    );
    assert!(
        (foot / open - 0.5).abs() < 0.05,
        "foot {foot} vs open {open}"
    );
    // Beyond r the wall is out of reach.
    let beyond = floor_at(1.05 * r, 1.5 * r);
    assert!((beyond / open - 1.0).abs() < 0.01, "beyond r: {beyond}");
    // In between, the value rises with distance.
    let steps: Vec<f32> = (0..5)
        .map(|k| floor_at(0.1 * r * (2 * k + 1) as f32, 0.1 * r * (2 * k + 2) as f32))
        .collect();
    for w in steps.windows(2) {
        assert!(w[1] > w[0] - 0.005, "not rising: {steps:?}");
    }
    assert!(steps[0] < steps[4] - 0.05, "{steps:?}");
}

#[test]
fn occlusion_never_adds_energy() {
    let gpu = gpu();
    let mut s = ssdo_scene::builtin::default_scene();
    s.environment = Environment::uniform(Vec3::splat(L));
    for method in [Method::Ssdo, Method::Ssao] {
        for view in [View::DirectRaw, View::Direct] {
            let f = render(&gpu, &s, &settings(method, 16), 128, 80, view);
            let mut occluded = 0;
            for i in 0..f.depth.len() {
                if !f.has_geometry(i) {
                    continue;
                }
                let unoccluded = f.albedo[i].truncate() * L;
                let v = f.view[i];
                assert!(
                    v.cmple(unoccluded * 1.0001 + 1e-6).all(),
                    "{method} {view}: {v} > {unoccluded}"
                );
                if v.x < 0.95 * unoccluded.x {
                    occluded += 1;
                }
            }
            assert!(
                occluded > 100,
                "{method} {view}: the scene has creases, yet nothing is occluded"
            );
        }
    }
}

/// A white floor beside a low wall of the given albedo (the wall's face at
/// z = 0, facing +Z), uniform sky and a point light.
fn bounce_scene(wall_albedo: Vec3, camera_pos: Vec3) -> ssdo_scene::Scene {
    let wall = cuboid(
        Vec3::new(6.0, 0.6, 0.2),
        Vec3::new(0.0, 0.3, -0.1),
        wall_albedo,
    );
    scene(
        vec![floor(Vec3::splat(0.8)), wall],
        Environment::uniform(Vec3::splat(1.0)),
        camera(camera_pos, Vec3::new(0.0, 0.3, 0.0)),
        vec![PointLight::new(Vec3::new(0.0, 1.5, 2.0), Vec3::ONE, 4.0)],
    )
}

fn floor_near_wall(f: &Frame, front: bool) -> Vec<usize> {
    f.pixels_where(|_, p| {
        let z = if front { p.z } else { -p.z - 0.2 };
        p.y.abs() < 1e-3 && p.x.abs() < 2.0 && z > 0.0 && z < 0.3
    })
}

#[test]
fn black_senders_give_no_bounce() {
    let gpu = gpu();
    let s = bounce_scene(Vec3::ZERO, Vec3::new(0.5, 1.6, 3.0));
    let f = render(
        &gpu,
        &s,
        &settings(Method::Ssdo, 16),
        128,
        96,
        View::Indirect,
    );
    let near = floor_near_wall(&f, true);
    assert!(near.len() > 100);
    let max = f
        .indirect
        .iter()
        .map(|c| c.max_element())
        .fold(0.0, f32::max);
    assert!(max < 1e-6, "indirect {max} from black senders");
}

#[test]
fn a_red_wall_bleeds_red_onto_a_white_floor() {
    let gpu = gpu();
    let s = bounce_scene(Vec3::new(0.8, 0.05, 0.05), Vec3::new(0.5, 1.6, 3.0));
    let f = render(
        &gpu,
        &s,
        &settings(Method::Ssdo, 16),
        128,
        96,
        View::Indirect,
    );
    let near = floor_near_wall(&f, true);
    let r = mean(near.iter().map(|&i| f.indirect[i].x));
    let g = mean(near.iter().map(|&i| f.indirect[i].y));
    let b = mean(near.iter().map(|&i| f.indirect[i].z));
    eprintln!("floor beside a red wall: indirect rgb {r} {g} {b}");
    assert!(r > 0.01, "no bounce: {r}");
    assert!(r > 4.0 * g && r > 4.0 * b, "not red-dominant: {r} {g} {b}");
}

#[test]
fn a_sender_the_camera_does_not_see_is_estimated_or_with_hidden_senders_off_gives_nothing() {
    // Seen from behind the wall, the wall's visible face turns away from the
    // floor in front of it; the face that lights that floor is hidden. With
    // `hidden_senders` off those floor pixels get no bounce from it. With it
    // on each occluded direction sends the estimate of the hidden face: the
    // wall's albedo ρ_w times the sky's irradiance π, times the share
    // (1 + w · n) / 2 of the face's hemisphere above the floor (w from the
    // face to the floor point), over π: ρ_w (1 + w · n) / 2 under a uniform
    // sky of radiance 1, at most ρ_w / 2 since the face lies above the
    // floor point. `direct-raw` under that sky is 1 − the occluded share of
    // the same directions (the same search), so per pixel the raw bounce
    // lies between 0 and (1 − direct-raw) ρ_w / 2, and it is red.
    let gpu = gpu();
    let red = Vec3::new(0.8, 0.05, 0.05);
    let behind = bounce_scene(red, Vec3::new(0.3, 6.0, -2.0));
    let render_with = |hidden_senders: bool| {
        // The point light off: the estimate leaves the lights out.
        let st = Settings {
            light_intensity: 0.0,
            hidden_senders,
            indirect_resolution: Resolution::Full,
            ..settings(Method::Ssdo, 16)
        };
        render(&gpu, &behind, &st, 128, 96, View::Indirect)
    };
    let off = render_with(false);
    let front_floor = floor_near_wall(&off, true);
    assert!(
        front_floor.len() > 50,
        "the camera sees the floor over the wall"
    );
    let dropped = front_floor
        .iter()
        .map(|&i| off.indirect[i].max_element())
        .fold(0.0, f32::max);
    assert!(dropped < 1e-6, "bounce {dropped} from a back-facing sender");

    let on = render_with(true);
    let front_floor = floor_near_wall(&on, true);
    let (mut bounce, mut bound) = (Vec3::ZERO, 0.0);
    for &i in &front_floor {
        let most = (1.0 - on.direct_raw[i].x).max(0.0) * red * 0.5;
        let b = on.indirect_raw[i];
        assert!(
            b.cmple(most * 1.01 + Vec3::splat(1e-4)).all(),
            "pixel {i}: bounce {b} above (1 - direct-raw) rho_w / 2 = {most}"
        );
        bounce += b;
        bound += most.x;
    }
    eprintln!(
        "floor in front of the wall, seen from behind: bounce {bounce}, (1 - direct-raw) rho_w / 2 {bound}"
    );
    assert!(
        bounce.x > 4.0 * bounce.y && bounce.x > 4.0 * bounce.z,
        "not the wall's red: {bounce}"
    );
    assert!(
        bounce.x > 0.1 * bound,
        "the hidden face sends almost nothing: {} of at most {bound}",
        bounce.x
    );
}

#[test]
fn a_box_top_does_not_light_the_wall_through_the_gap_behind_the_box() {
    // A box stands a little in front of a wall, its top lit by a light
    // shining straight down, under a black sky, on a black floor: the top
    // is the only surface that sends light. The camera looks down over the
    // box, so the gap between box and wall is hidden. From the wall just
    // above the top's height, ways that cross the top's plane over the gap
    // go on into the gap and meet the box's unlit back face or the floor;
    // their later points land behind the top as the camera sees it, but
    // the way crossed the top's plane where the camera sees the wall, or
    // was below the plane before it got there, and cannot have entered the
    // top from above. The top is flat, so no curvature excuses either.
    // Only the ways that cross the plane over the top itself bring its
    // light, and the near reference, which traces them, is what the band
    // on the wall should get (the rule before the curvature gave 2.8 times
    // it; the curvature for the last open point alone, with a crossing
    // still allowed half its distance from Q in front, 1.5).
    let gpu = gpu();
    let r = 0.5;
    let mut s = scene(
        vec![
            floor(Vec3::ZERO),
            cuboid(
                Vec3::new(6.0, 3.0, 1.0),
                Vec3::new(0.0, 1.5, -0.5),
                Vec3::splat(0.8),
            ),
            cuboid(
                Vec3::new(1.0, 0.6, 0.5),
                Vec3::new(0.0, 0.3, 0.15 + 0.25),
                Vec3::splat(0.8),
            ),
        ],
        Environment::uniform(Vec3::ZERO),
        camera(Vec3::new(0.0, 1.6, 3.0), Vec3::new(0.0, 0.5, 0.3)),
        vec![],
    );
    s.directional_lights = vec![ssdo_scene::DirectionalLight::new(
        Vec3::new(0.0, -1.0, 0.0),
        Vec3::ONE,
        3.0,
    )];
    let st = Settings {
        samples: 64,
        radius: r,
        bounce_reach: 1.0,
        indirect_resolution: Resolution::Full,
        ..common::without_far_field()
    };
    let f = render(&gpu, &s, &st, 256, 256, View::Indirect);
    let band =
        f.pixels_where(|_, p| p.z.abs() < 1e-3 && p.x.abs() < 0.4 && p.y > 0.6 && p.y < 0.75);
    assert!(band.len() > 100, "{} wall pixels above the box", band.len());
    let got = mean(band.iter().map(|&i| f.indirect[i].x));
    let tracer = ssdo_reference::Tracer::new(&s);
    let rs = ssdo_reference::ReferenceSettings {
        width: f.width,
        height: f.height,
        spp: 1024,
        visibility: ssdo_reference::Visibility::Near,
        radius: r,
        environment_intensity: s.environment.intensity,
        ..ssdo_reference::ReferenceSettings::default()
    };
    let reference = reference_indirect_mean(&tracer, &s, &rs, f.width, &band, 24);
    eprintln!(
        "wall above the box: bounce {got:.4}, near reference {reference:.4} ({:.3} of it)",
        got / reference
    );
    assert!(reference > 0.01, "the top lights the wall: {reference}");
    assert!(
        (got / reference - 1.0).abs() < 0.2,
        "the wall above the box gets {got} against the near reference {reference}"
    );
}

#[test]
fn directional_occlusion_sees_which_side_the_light_comes_from_and_ssao_does_not() {
    // A box on the floor. Beside its -X face the box hides the bright +X
    // sky; beside its +X face it only hides the dim -X sky. Each side is
    // seen by a camera on that side, the two cameras mirror images.
    let gpu = gpu();
    let box_scene = |sign: f32| {
        scene(
            vec![
                floor(Vec3::splat(RHO)),
                cuboid(
                    Vec3::new(1.0, 1.0, 1.0),
                    Vec3::new(0.0, 0.5, 0.0),
                    Vec3::splat(RHO),
                ),
            ],
            bright_towards_x(),
            camera(
                Vec3::new(sign * 2.5, 2.5, 2.0),
                Vec3::new(sign * 0.5, 0.2, 0.0),
            ),
            vec![],
        )
    };
    let side = |method: Method, sign: f32| {
        let f = render(
            &gpu,
            &box_scene(sign),
            &settings(method, 16),
            160,
            120,
            View::Direct,
        );
        let px = f.pixels_where(|_, p| {
            p.y.abs() < 1e-3 && p.z.abs() < 0.3 && sign * p.x > 0.5 && sign * p.x < 0.6
        });
        assert!(px.len() > 20, "{} floor pixels beside the box", px.len());
        mean(px.iter().map(|&i| f.direct[i].x))
    };
    let (minus, plus) = (side(Method::Ssdo, -1.0), side(Method::Ssdo, 1.0));
    eprintln!("ssdo beside the box: -X side {minus}, +X side {plus}");
    assert!(minus < 0.8 * plus, "ssdo: -X side {minus}, +X side {plus}");
    let (minus, plus) = (side(Method::Ssao, -1.0), side(Method::Ssao, 1.0));
    eprintln!("ssao beside the box: -X side {minus}, +X side {plus}");
    assert!(
        (minus / plus - 1.0).abs() < 0.03,
        "ssao: -X side {minus}, +X side {plus}"
    );
}

/// A convex ball of flat facets, `stacks` x `slices` of a latitude-longitude
/// grid (quads, whose corners are coplanar, and triangles at the poles),
/// each facet with its own vertices and outward normal.
fn faceted_ball(radius: f32, stacks: u32, slices: u32) -> ssdo_scene::Mesh {
    let corner = |i: u32, j: u32| {
        let (theta, phi) = (
            std::f32::consts::PI * i as f32 / stacks as f32,
            std::f32::consts::TAU * j as f32 / slices as f32,
        );
        radius
            * Vec3::new(
                theta.sin() * phi.cos(),
                theta.cos(),
                theta.sin() * phi.sin(),
            )
    };
    let mut mesh = ssdo_scene::Mesh::default();
    let mut triangle = |a: Vec3, b: Vec3, c: Vec3| {
        let mut n = (b - a).cross(c - a).normalize();
        let (b, c) = if n.dot(a + b + c) < 0.0 {
            n = -n;
            (c, b)
        } else {
            (b, c)
        };
        let first = mesh.positions.len() as u32;
        mesh.positions.extend([a, b, c]);
        mesh.normals.extend([n; 3]);
        mesh.indices.extend([first, first + 1, first + 2]);
    };
    for i in 0..stacks {
        for j in 0..slices {
            let (a, b) = (corner(i, j), corner(i, j + 1));
            let (c, d) = (corner(i + 1, j + 1), corner(i + 1, j));
            if i > 0 {
                triangle(a, b, c);
            }
            if i + 1 < stacks {
                triangle(a, c, d);
            }
        }
    }
    mesh
}

#[test]
fn the_blur_keeps_every_facets_own_unoccluded_light() {
    // A convex object occludes none of its own samples (each facet's
    // hemisphere and the camera lie on the same side of its plane, and the
    // whole object behind it), so `direct` is ρ E(n)/π at every pixel.
    // Under L(ω) = 1 + ω_y the irradiance is π (1 + 2/3 n_y) in closed form
    // (∫ ω (ω·n) dω over n's hemisphere is 2π/3 n), and neighbouring facets
    // differ by up to 20 %: a blur of the light itself would mix them along
    // every edge.
    let gpu = gpu();
    let ball = object(faceted_ball(0.8, 8, 12), Mat4::IDENTITY, Vec3::splat(RHO));
    let s = scene(
        vec![ball],
        panorama("1 + y", |d| 1.0 + d.y),
        camera(Vec3::new(0.4, 1.0, 3.0), Vec3::ZERO),
        vec![],
    );
    for method in [Method::Ssdo, Method::Ssao, Method::Vb, Method::None] {
        let f = render(&gpu, &s, &settings(method, 16), 128, 96, View::Direct);
        let px = f.pixels_where(|_, _| true);
        assert!(px.len() > 2000, "{} pixels of the ball", px.len());
        let errors: Vec<f32> = px
            .iter()
            .map(|&i| {
                let truth = RHO * (1.0 + 2.0 / 3.0 * f.world_normal(i).y);
                (f.direct[i].x / truth - 1.0).abs()
            })
            .collect();
        let off = errors.iter().filter(|&&e| e > 0.02).count() as f32 / px.len() as f32;
        let worst = errors.iter().fold(0.0f32, |a, &e| a.max(e));
        eprintln!(
            "{method:?}: {:.2} % of pixels off by more than 2 %, worst {worst:.4}",
            100.0 * off
        );
        assert!(
            off <= 0.01,
            "{method:?}: {:.2} % of pixels off by more than 2 %",
            100.0 * off
        );
    }
}

/// Strength of the interleaving pattern: the RMS second difference along x
/// and y (a pixel against the mean of its two neighbours), relative to the
/// mean. Smooth shading, gradients included, scores near 0; the raw buffer,
/// whose neighbouring pixels use different sample sets, scores high.
fn pattern_strength(f: &Frame, px: &[usize], value: impl Fn(usize) -> f32) -> f32 {
    let inside: std::collections::HashSet<usize> = px.iter().copied().collect();
    let w = f.width as usize;
    let (mut sq, mut total, mut n) = (0.0f64, 0.0f64, 0usize);
    for &i in px {
        let neighbours = [i - 1, i + 1, i - w, i + w];
        if !neighbours.iter().all(|j| inside.contains(j)) {
            continue;
        }
        let v = |j: usize| value(j) as f64;
        let dx = v(i) - 0.5 * (v(i - 1) + v(i + 1));
        let dy = v(i) - 0.5 * (v(i - w) + v(i + w));
        sq += dx * dx + dy * dy;
        total += v(i);
        n += 1;
    }
    assert!(n >= 100, "too few interior pixels: {n}");
    ((sq / n as f64).sqrt() / (total / n as f64)) as f32
}

#[test]
fn the_blur_removes_the_interleaving_pattern_on_flat_regions() {
    // The floor in front of a wall, within reach of it: each 4x4 phase's
    // sample set finds a different share of the wall.
    let gpu = gpu();
    let s = wall_scene();
    let f = render(&gpu, &s, &settings(Method::Ssdo, 8), 160, 160, View::Direct);
    let flat = f.pixels_where(|_, p| p.y.abs() < 1e-3 && p.x.abs() < 1.0 && p.z > 0.1 && p.z < 0.3);
    assert!(flat.len() > 300, "{} pixels", flat.len());
    let raw = pattern_strength(&f, &flat, |i| f.direct_raw[i].x);
    let blurred = pattern_strength(&f, &flat, |i| f.direct[i].x);
    eprintln!("4x4 pattern on the floor by a wall: raw {raw:.2e}, blurred {blurred:.2e}");
    assert!(
        raw > 0.01,
        "the raw buffer should show the 4x4 pattern: {raw}"
    );
    assert!(blurred < raw / 10.0, "blurred {blurred} vs raw {raw}");
    // The raw pattern repeats every 4 pixels: pixels 4 apart (same sample
    // set) differ much less than neighbours.
    let rms_step = |k: usize| {
        let set: std::collections::HashSet<usize> = flat.iter().copied().collect();
        let d: Vec<f32> = flat
            .iter()
            .filter(|&&i| set.contains(&(i + k)))
            .map(|&i| (f.direct_raw[i + k].x - f.direct_raw[i].x).powi(2))
            .collect();
        mean(d).sqrt()
    };
    let (one, four) = (rms_step(1), rms_step(4));
    eprintln!("raw differences: neighbours {one:.3e}, 4 apart {four:.3e}");
    assert!(four < 0.5 * one, "no period of 4: {four} vs {one}");
}

#[test]
fn the_blur_does_not_leak_across_a_depth_edge() {
    // A box face facing the camera in front of a distant floor: their raw
    // values differ (different normals under the sky).
    let gpu = gpu();
    let s = scene(
        vec![
            floor(Vec3::splat(RHO)),
            cuboid(
                Vec3::new(2.0, 2.0, 0.5),
                Vec3::new(0.0, 2.0, 0.0),
                Vec3::splat(RHO),
            ),
        ],
        Environment::sky(ssdo_scene::SkyParams::default()),
        camera(Vec3::new(0.0, 2.0, 4.0), Vec3::new(0.0, 2.0, 0.0)),
        vec![],
    );
    let mut st = settings(Method::Ssdo, 16);
    st.indirect = false;
    let f = render(&gpu, &s, &st, 128, 96, View::Direct);
    let is_face = |i: usize| f.has_geometry(i) && (f.world_position(i).z - 0.25).abs() < 1e-3;
    // Walk along the middle row: find the face's left edge.
    let y = f.height / 2;
    let xs: Vec<u32> = (1..f.width)
        .filter(|&x| is_face(f.index(x, y)) && !is_face(f.index(x - 1, y)))
        .collect();
    assert_eq!(xs.len(), 1, "one left edge of the face");
    let edge = xs[0];
    // Raw (with albedo) means away from the edge on each side.
    let face_mean = mean((edge + 4..edge + 12).map(|x| f.direct_raw[f.index(x, y)].x * RHO));
    let bg_mean = mean((edge - 12..edge - 4).map(|x| f.direct_raw[f.index(x, y)].x * RHO));
    let jump = (face_mean - bg_mean).abs();
    assert!(
        jump > 0.05,
        "the two sides should differ: {face_mean} {bg_mean}"
    );
    // Every blurred pixel within 3 of the edge stays with its own side.
    for k in 0..3 {
        let inside = f.direct[f.index(edge + k, y)].x;
        let outside = f.direct[f.index(edge - 1 - k, y)].x;
        assert!(
            (inside - face_mean).abs() < 0.2 * jump,
            "face pixel {k} from the edge: {inside} vs {face_mean}"
        );
        assert!(
            (outside - bg_mean).abs() < 0.2 * jump,
            "background pixel {k} from the edge: {outside} vs {bg_mean}"
        );
    }
}

#[test]
fn the_shaders_agree_with_the_cpu_port_of_the_estimators() {
    // Under the default sky with sample-map lookups, the CPU port reads the
    // same texels from the read-back map. The bounce at both resolutions,
    // and at half resolution on an odd size too (the last row and column of
    // sampled pixels cover one pixel, not two). And the bounce without the
    // estimate of the senders the camera does not see, a pipeline of its
    // own. And with the far-field maps on, where `direct`'s search takes
    // `env_shadow_thickness` (here 0.3 r) and the bounce's keeps `thickness`.
    // And with the far-field bounce's maps read back, from r on and from
    // beyond the search past r.
    let gpu = gpu();
    let s = ssdo_scene::builtin::default_scene();
    for (resolution, (w, h), hidden_senders, env_shadows, far_bounce, bounce_reach) in [
        (Resolution::Full, (128, 80), true, 0, FarBounce::Off, 4.0),
        (Resolution::Half, (128, 80), true, 0, FarBounce::Off, 4.0),
        (Resolution::Half, (97, 61), true, 0, FarBounce::Off, 4.0),
        (Resolution::Full, (128, 80), false, 0, FarBounce::Off, 4.0),
        (Resolution::Full, (128, 80), true, 16, FarBounce::Off, 4.0),
        (
            Resolution::Half,
            (128, 80),
            true,
            16,
            FarBounce::TwentyFour,
            1.0,
        ),
        (
            Resolution::Full,
            (128, 80),
            true,
            0,
            FarBounce::NinetySix,
            4.0,
        ),
    ] {
        let st = Settings {
            lookup: ssdo_render::Lookup::Map,
            indirect_resolution: resolution,
            hidden_senders,
            env_shadows,
            env_shadow_thickness: 0.3,
            far_bounce,
            bounce_reach,
            ..settings(Method::Ssdo, 16)
        };
        let f = render(&gpu, &s, &st, w, h, View::Final);
        let sets = samples::sample_sets(st.samples);
        let g = f.cpu_gbuffer();
        let u = f.uniforms;
        let size = ssdo_render::env::sample_map::MAP_SIZE;
        let map = &f.sample_map;
        let direct =
            cpu::direct_occluded(&g, &u, &sets, |d| cpu::sample_map_radiance(map, size, d));
        let (share, mean_rel) = relative_agreement(&f.direct_occluded, &direct);
        eprintln!(
            "gpu vs cpu direct: {share} of pixels within 1e-3, mean relative error {mean_rel:.2e}"
        );
        assert!(
            share > 0.995 && mean_rel < 1e-3,
            "direct: {share} of pixels within 1e-3, mean relative error {mean_rel}"
        );
        if env_shadows > 0 {
            // The slab does change `direct` here: with `thickness` in its
            // place the port is clearly another.
            assert_eq!(u.far_field[0], 1, "the far field is on");
            let deep = FrameUniforms {
                direct_thickness: u.thickness,
                ..u
            };
            let other =
                cpu::direct_occluded(&g, &deep, &sets, |d| cpu::sample_map_radiance(map, size, d));
            let (share, _) = relative_agreement(&f.direct_occluded, &other);
            eprintln!("gpu vs cpu direct with the slab of `thickness`: {share} within 1e-3");
            assert!(share < 0.95, "{share} of pixels agree with the deeper slab");
        }
        let stride = resolution.stride();
        let indirect = sampled_area(&cpu::indirect_raw(&g, &f.uniforms, &sets), w, h, stride);
        let gpu_indirect = sampled_area(&f.indirect_raw, w, h, stride);
        let (share, mean_rel) = relative_agreement(&gpu_indirect, &indirect);
        eprintln!(
            "gpu vs cpu indirect at {resolution} resolution, hidden_senders {hidden_senders}, env_shadows {env_shadows}, far_bounce {far_bounce}: {share} of pixels within 1e-3, mean relative error {mean_rel:.2e}"
        );
        assert!(
            share > 0.995 && mean_rel < 1e-3,
            "indirect at {resolution} resolution: {share} of pixels within 1e-3, mean relative error {mean_rel}"
        );
        assert!(
            indirect.iter().any(|c| c.max_element() > 1e-3),
            "the scene has a bounce"
        );
        if far_bounce != FarBounce::Off {
            // Without the maps the port is clearly another.
            let without = CpuGBuffer {
                far_bounce: None,
                ..g.clone()
            };
            let other = sampled_area(
                &cpu::indirect_raw(&without, &f.uniforms, &sets),
                w,
                h,
                stride,
            );
            let (share, _) = relative_agreement(&gpu_indirect, &other);
            eprintln!("gpu vs cpu indirect without the far-field bounce: {share} within 1e-3");
            assert!(
                share < 0.8,
                "{share} of pixels agree without the far bounce"
            );
        }
    }
}

#[test]
fn the_half_resolution_bounce_matches_the_full_one_after_filtering() {
    // A quarter of the samples, blurred and upsampled by geometry, against
    // the full-resolution bounce: the same red light on the floor beside the
    // red wall and the same total on the default scene, and none of it
    // spilled onto pixels the full-resolution bounce leaves dark.
    let gpu = gpu();
    let at = |scene: &ssdo_scene::Scene, resolution, w, h| {
        let st = Settings {
            indirect_resolution: resolution,
            ..settings(Method::Ssdo, 16)
        };
        render(&gpu, scene, &st, w, h, View::Indirect)
    };
    // At 256 x 192: the half-resolution blur spans twice the pixels, so next
    // to the crease, where the bounce falls off within a few pixels, it
    // averages over more of the dimmer floor (-17 % in this strip at
    // 128 x 96, -4 % here).
    let wall = bounce_scene(Vec3::new(0.8, 0.05, 0.05), Vec3::new(0.5, 1.6, 3.0));
    let (full, half) = (
        at(&wall, Resolution::Full, 256, 192),
        at(&wall, Resolution::Half, 256, 192),
    );
    let near = floor_near_wall(&full, true);
    let red = |f: &Frame| mean(near.iter().map(|&i| f.indirect[i].x));
    let green = |f: &Frame| mean(near.iter().map(|&i| f.indirect[i].y));
    eprintln!(
        "floor beside a red wall: red {} at full, {} at half resolution",
        red(&full),
        red(&half)
    );
    assert!(red(&full) > 0.01, "no bounce");
    assert!((red(&half) / red(&full) - 1.0).abs() < 0.1);
    assert!(red(&half) > 4.0 * green(&half));

    let s = ssdo_scene::builtin::default_scene();
    let (full, half) = (
        at(&s, Resolution::Full, 192, 120).indirect,
        at(&s, Resolution::Half, 192, 120).indirect,
    );
    let total = |v: &[Vec3]| v.iter().map(|c| c.element_sum()).sum::<f32>();
    let energy = total(&half) / total(&full);
    eprintln!("default scene: half / full resolution bounce {energy:.3}");
    assert!(total(&full) > 1.0, "the scene has a bounce");
    assert!((energy - 1.0).abs() < 0.1, "energy ratio {energy}");
    let peak = full.iter().map(|c| c.max_element()).fold(0.0, f32::max);
    let spilled = full
        .iter()
        .zip(&half)
        .filter(|(a, b)| a.max_element() < 1e-4 && b.max_element() > 0.2 * peak)
        .count();
    assert_eq!(
        spilled, 0,
        "bright half-resolution bounce where the full one has none"
    );
}

#[test]
fn sh_lookups_agree_with_the_cpu_port_per_sample() {
    // The shader sums the SH polynomial through occlusion-weighted moments;
    // the CPU port evaluates it per sample, under the default sky.
    let gpu = gpu();
    let s = ssdo_scene::builtin::default_scene();
    let st = Settings {
        lookup: ssdo_render::Lookup::Sh,
        ..settings(Method::Ssdo, 16)
    };
    let f = render(&gpu, &s, &st, 128, 80, View::Final);
    let u = f.uniforms;
    let direct = cpu::direct_occluded(&f.cpu_gbuffer(), &u, &samples::sample_sets(16), |d| {
        cpu::sh_radiance(&u, d)
    });
    let (share, mean_rel) = relative_agreement(&f.direct_occluded, &direct);
    eprintln!(
        "gpu vs cpu direct, sh lookups: {share} of pixels within 1e-3, mean relative error {mean_rel:.2e}"
    );
    assert!(share > 0.995 && mean_rel < 1e-3, "{share} {mean_rel}");
    // Occlusion takes light away: somewhere the result is well below E(n)/π.
    let open: Vec<Vec3> = f
        .normal
        .iter()
        .map(|n| cpu::irradiance(&u, &f.gbuffer.irradiance_map, *n) / std::f32::consts::PI)
        .collect();
    assert!(
        direct
            .iter()
            .zip(&open)
            .any(|(d, o)| d.max_element() < 0.8 * o.max_element()),
        "no pixel is occluded"
    );
}

#[test]
fn cube_lookups_agree_with_the_cpu_port_under_a_uniform_environment() {
    // A uniform environment fills every cube texel with the same radiance,
    // so the CPU port knows each prefiltered cube read exactly.
    let gpu = gpu();
    let mut s = ssdo_scene::builtin::default_scene();
    s.environment = Environment::uniform(Vec3::splat(L));
    let st = Settings {
        lookup: ssdo_render::Lookup::Cube,
        ..settings(Method::Ssdo, 16)
    };
    let f = render(&gpu, &s, &st, 128, 80, View::Final);
    let direct = cpu::direct_occluded(
        &f.cpu_gbuffer(),
        &f.uniforms,
        &samples::sample_sets(16),
        |_| Vec3::splat(L),
    );
    let (share, mean_rel) = relative_agreement(&f.direct_occluded, &direct);
    eprintln!(
        "gpu vs cpu direct, cube lookups: {share} of pixels within 1e-3, mean relative error {mean_rel:.2e}"
    );
    assert!(share > 0.995 && mean_rel < 1e-3, "{share} {mean_rel}");
}

#[test]
fn the_sample_map_holds_the_prefiltered_environment_in_view_space() {
    // A panorama coloured by direction, (d + 1) / 2: prefiltering keeps it
    // linear in d, so the map's opposite texels differ along each world axis.
    let (w, h) = (256, 128);
    let pixels = (0..w * h)
        .map(|i| {
            let uv = Vec2::new(
                ((i % w) as f32 + 0.5) / w as f32,
                ((i / w) as f32 + 0.5) / h as f32,
            );
            ((equirect_to_dir(uv) + 1.0) * 0.5).to_array()
        })
        .collect();
    let mut s = ssdo_scene::builtin::default_scene();
    s.environment = Environment {
        source: EnvironmentSource::Equirect(Arc::new(HdrImage::new(w, h, pixels))),
        sky: None,
        intensity: 1.0,
        description: "direction-coloured".into(),
    };
    let gpu = gpu();
    let st = Settings {
        lookup: ssdo_render::Lookup::Map,
        ..settings(Method::Ssdo, 16)
    };
    let f = render(&gpu, &s, &st, 64, 48, View::Final);
    let view_from_world = glam::Mat3::from_mat4(s.camera.view_matrix());
    let size = ssdo_render::env::sample_map::MAP_SIZE;
    for (axis, channel) in [(Vec3::X, 0), (Vec3::Y, 1), (Vec3::Z, 2)] {
        let plus = cpu::sample_map_radiance(&f.sample_map, size, view_from_world * axis);
        let minus = cpu::sample_map_radiance(&f.sample_map, size, view_from_world * -axis);
        let d = plus - minus;
        for c in 0..3 {
            if c == channel {
                assert!(d[c] > 0.5, "axis {axis}: {d}");
            } else {
                assert!(d[c].abs() < 0.1, "axis {axis}: {d}");
            }
        }
    }
}
