//! Method `vb` (the visibility bitmask) against physical facts and against
//! its CPU port (docs/design.md, "The visibility-bitmask method"), on the
//! test adapter at small sizes.

mod common;

use common::*;
use glam::{Mat4, Vec2, Vec3};
use ssdo_render::settings::FarBounce;
use ssdo_render::ssdo::cpu as ssdo_cpu;
use ssdo_render::ssdo::cpu::CpuGBuffer;
use ssdo_render::vb::cpu;
use ssdo_render::{Lookup, Method, Resolution, Settings, View, samples};
use ssdo_scene::{Environment, PointLight, primitives};

const RHO: f32 = 0.6; // exactly 153/255 in the albedo target
const L: f32 = 1.0;

fn settings(samples: u32) -> Settings {
    Settings {
        method: Method::Vb,
        samples,
        radius: 0.5,
        ..common::without_far_field()
    }
}

#[test]
fn white_furnace_open_surfaces_get_rho_l() {
    // A floor and a sphere floating above it, out of each other's reach.
    let gpu = gpu();
    let sphere = object(
        primitives::sphere(0.5, 48),
        Mat4::from_translation(Vec3::new(0.0, 1.5, 0.0)),
        Vec3::splat(RHO),
    );
    let s = scene(
        vec![floor(Vec3::splat(RHO)), sphere],
        Environment::uniform(Vec3::splat(L)),
        camera(Vec3::new(0.0, 3.0, 5.0), Vec3::new(0.0, 0.8, 0.0)),
        vec![],
    );
    for n in [8, 16, 32] {
        let f = render(&gpu, &s, &settings(n), 128, 96, View::Direct);
        let centre = Vec3::new(0.0, 1.5, 0.0);
        let to_cam = (s.camera.position - centre).normalize();
        let open: Vec<usize> = f
            .pixels_where(|_, p| p.y.abs() < 1e-3 && Vec2::new(p.x, p.z).length() > 2.0)
            .into_iter()
            .chain(f.pixels_where(|_, p| {
                (p - centre).length() < 0.51 && (p - centre).normalize().dot(to_cam) > 0.8
            }))
            .collect();
        assert!(open.len() > 1000, "{} open pixels", open.len());
        let worst = open
            .iter()
            .map(|&i| (f.direct[i] / (RHO * L) - Vec3::ONE).abs().max_element())
            .fold(0.0, f32::max);
        eprintln!(
            "vb furnace N={n}: worst relative deviation {worst:.2e} over {} pixels",
            open.len()
        );
        assert!(worst < 0.01, "N={n}: {worst}");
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
fn wall_foot_gets_half_the_cosine_hemisphere() {
    // The wall hides exactly the half of the floor's hemisphere on its
    // side: the cosine-weighted half, 0.5 ρL, at the foot.
    let gpu = gpu();
    let s = wall_scene();
    let r = 1.0;
    let st = Settings {
        radius: r,
        ..settings(16)
    };
    let f = render(&gpu, &s, &st, 384, 384, View::Direct);
    let open = RHO * L;
    let floor_at = |lo: f32, hi: f32| {
        let px =
            f.pixels_where(|_, p| p.y.abs() < 1e-3 && p.x.abs() < 0.5 && p.z >= lo && p.z < hi);
        mean(px.iter().map(|&i| f.direct[i].x))
    };
    let foot = floor_at(0.0, 0.017);
    eprintln!("vb wall foot: {:.3} of the open value", foot / open);
    assert!((foot / open - 0.5).abs() < 0.05, "foot {foot} vs {open}");
    let beyond = floor_at(1.05 * r, 1.5 * r);
    assert!((beyond / open - 1.0).abs() < 0.01, "beyond r: {beyond}");
    let steps: Vec<f32> = (0..5)
        .map(|k| floor_at(0.1 * r * (2 * k + 1) as f32, 0.1 * r * (2 * k + 2) as f32))
        .collect();
    eprintln!("vb in front of the wall: {steps:?}");
    for w in steps.windows(2) {
        assert!(w[1] > w[0] - 0.005, "not rising: {steps:?}");
    }
}

/// A white floor beside a low wall of the given albedo (the wall's face at
/// z = 0, facing +Z), uniform sky and a point light.
fn bounce_scene(wall_albedo: Vec3) -> ssdo_scene::Scene {
    let wall = cuboid(
        Vec3::new(6.0, 0.6, 0.2),
        Vec3::new(0.0, 0.3, -0.1),
        wall_albedo,
    );
    scene(
        vec![floor(Vec3::splat(0.8)), wall],
        Environment::uniform(Vec3::splat(1.0)),
        camera(Vec3::new(0.5, 1.6, 3.0), Vec3::new(0.0, 0.3, 0.0)),
        vec![PointLight::new(Vec3::new(0.0, 1.5, 2.0), Vec3::ONE, 4.0)],
    )
}

fn floor_near_wall(f: &Frame) -> Vec<usize> {
    f.pixels_where(|_, p| p.y.abs() < 1e-3 && p.x.abs() < 2.0 && p.z > 0.0 && p.z < 0.3)
}

#[test]
fn black_senders_give_no_bounce_and_a_red_wall_bleeds_red() {
    let gpu = gpu();
    let black = render(
        &gpu,
        &bounce_scene(Vec3::ZERO),
        &settings(16),
        128,
        96,
        View::Indirect,
    );
    assert!(floor_near_wall(&black).len() > 100);
    let max = black
        .indirect
        .iter()
        .map(|c| c.max_element())
        .fold(0.0, f32::max);
    assert!(max < 1e-6, "indirect {max} from black senders");
    // The same wall in red: the bounce is there, and red.
    let red = render(
        &gpu,
        &bounce_scene(Vec3::new(0.8, 0.05, 0.05)),
        &settings(16),
        128,
        96,
        View::Indirect,
    );
    let near = floor_near_wall(&red);
    let c = near.iter().fold(Vec3::ZERO, |a, &i| a + red.indirect[i]) / near.len() as f32;
    eprintln!("vb: floor beside a red wall: indirect {c}");
    assert!(c.x > 0.01 && c.x > 4.0 * c.y && c.x > 4.0 * c.z, "{c}");
}

#[test]
fn directional_occlusion_sees_which_side_the_light_comes_from() {
    // A box on the floor: beside its -X face it hides the bright +X sky,
    // beside its +X face only the dim -X sky; mirrored cameras.
    let gpu = gpu();
    let side = |sign: f32| {
        let s = scene(
            vec![
                floor(Vec3::splat(RHO)),
                cuboid(Vec3::ONE, Vec3::new(0.0, 0.5, 0.0), Vec3::splat(RHO)),
            ],
            bright_towards_x(),
            camera(
                Vec3::new(sign * 2.5, 2.5, 2.0),
                Vec3::new(sign * 0.5, 0.2, 0.0),
            ),
            vec![],
        );
        let f = render(&gpu, &s, &settings(16), 160, 120, View::Direct);
        let px = f.pixels_where(|_, p| {
            p.y.abs() < 1e-3 && p.z.abs() < 0.3 && sign * p.x > 0.5 && sign * p.x < 0.6
        });
        assert!(px.len() > 20, "{} floor pixels beside the box", px.len());
        mean(px.iter().map(|&i| f.direct[i].x))
    };
    let (minus, plus) = (side(-1.0), side(1.0));
    eprintln!("vb beside the box: -X side {minus}, +X side {plus}");
    assert!(minus < 0.8 * plus, "-X side {minus}, +X side {plus}");
}

#[test]
fn direct_agrees_with_the_cpu_port() {
    let gpu = gpu();
    // SH lookups under the default sky, and cube lookups under a uniform
    // environment (whose every prefiltered read the port knows exactly).
    let sky = ssdo_scene::builtin::default_scene();
    let mut uniform = sky.clone();
    uniform.environment = Environment::uniform(Vec3::splat(L));
    for (s, lookup) in [(&sky, Lookup::Sh), (&uniform, Lookup::Cube)] {
        for layers in [1, 2] {
            let st = Settings {
                lookup,
                layers,
                ..settings(16)
            };
            let f = render(&gpu, s, &st, 128, 80, View::Final);
            let u = f.uniforms;
            let want = cpu::direct_occluded(&f.cpu_gbuffer(), &u, &samples::sample_sets(16), |d| {
                match lookup {
                    Lookup::Sh => ssdo_cpu::sh_radiance(&u, d),
                    _ => Vec3::splat(L),
                }
            });
            let (share, mean_rel) = relative_agreement(&f.direct_occluded, &want);
            eprintln!(
                "vb gpu vs cpu direct, {lookup} lookups, {layers} layer(s): {share} within 1e-3, mean relative error {mean_rel:.2e}"
            );
            assert!(share > 0.99 && mean_rel < 2e-3, "{share} {mean_rel}");
            let open: Vec<Vec3> = f
                .normal
                .iter()
                .map(|n| {
                    ssdo_cpu::irradiance(&u, &f.gbuffer.irradiance_map, *n) / std::f32::consts::PI
                })
                .collect();
            let occluded = want
                .iter()
                .zip(&open)
                .filter(|(d, o)| d.max_element() < 0.8 * o.max_element())
                .count();
            assert!(occluded > 50, "{occluded} occluded pixels");
        }
    }
}

#[test]
fn bounce_agrees_with_the_cpu_port_and_stays_within_its_energy_bound() {
    // A white wall lit by a point light beside a floor, and the default
    // scene; full and half resolution, one and two layers, and with the
    // far-field shadows and bounce (their maps read back for the port).
    let gpu = gpu();
    let wall = bounce_scene(Vec3::splat(0.8));
    let default = ssdo_scene::builtin::default_scene();
    for (name, s) in [("wall", &wall), ("default", &default)] {
        for (resolution, layers, far_bounce) in [
            (Resolution::Full, 1, FarBounce::Off),
            (Resolution::Half, 1, FarBounce::Off),
            (Resolution::Full, 2, FarBounce::Off),
            (Resolution::Half, 1, FarBounce::NinetySix),
        ] {
            let far = far_bounce != FarBounce::Off;
            let st = Settings {
                indirect_resolution: resolution,
                layers,
                far_bounce,
                env_shadows: if far { 16 } else { 0 },
                ..settings(16)
            };
            let f = render(&gpu, s, &st, 128, 96, View::Final);
            let stride = resolution.stride();
            let texels = cpu::bounce_raw(&f.cpu_gbuffer(), &f.uniforms, &samples::sample_sets(16));
            let area = |v: &[Vec3]| sampled_area(v, f.width, f.height, stride);
            let want: Vec<Vec3> = texels.iter().map(|t| t.radiance).collect();
            let (share, mean_rel) = relative_agreement(&area(&f.indirect_raw), &area(&want));
            eprintln!(
                "vb gpu vs cpu bounce, {name}, {resolution}, {layers} layer(s), far_bounce {far_bounce}: {share} within 1e-3, mean relative error {mean_rel:.2e}"
            );
            assert!(share > 0.99 && mean_rel < 2e-3, "{share} {mean_rel}");
            if far {
                // Without the maps the port is clearly another.
                let g = CpuGBuffer {
                    far_bounce: None,
                    ..f.cpu_gbuffer()
                };
                let other: Vec<Vec3> = cpu::bounce_raw(&g, &f.uniforms, &samples::sample_sets(16))
                    .iter()
                    .map(|t| t.radiance)
                    .collect();
                let (share, _) = relative_agreement(&area(&f.indirect_raw), &area(&other));
                eprintln!("vb gpu vs cpu bounce without the far-field bounce: {share} within 1e-3");
                assert!(share < 0.95, "{share} of texels agree without the maps");
            }
            // Energy: no texel sends more than its brightest sender over its
            // occluded share of the cosine-weighted hemisphere (ρ comes in
            // the blur), and the bound is reached closely somewhere.
            let mut lit = 0;
            let mut tightest = 0.0f32;
            for t in &texels {
                let bound = t.brightest_sender * t.occluded;
                assert!(
                    t.radiance.max_element() <= bound * 1.0001 + 1e-7,
                    "{name}: bounce {} above {} × {}",
                    t.radiance,
                    t.brightest_sender,
                    t.occluded
                );
                if t.radiance.max_element() > 1e-3 {
                    lit += 1;
                    tightest = tightest.max(t.radiance.max_element() / bound);
                }
            }
            eprintln!(
                "vb bounce {name}: {lit} lit texels, highest share of the bound {tightest:.3}"
            );
            assert!(lit > 100 && tightest > 0.3, "{lit} {tightest}");
        }
    }
}
