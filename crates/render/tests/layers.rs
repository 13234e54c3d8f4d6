//! `layers = 2` (docs/design.md section 9.2): the measured thickness of each
//! visible object and the second layer, against the near-visibility
//! reference, against the one-layer search, and against the CPU port.

mod common;

use common::*;
use glam::Vec3;
use ssdo_reference::{ReferenceSettings, Tracer, Visibility};
use ssdo_render::ssdo::cpu;
use ssdo_render::{Lookup, Method, Resolution, Settings, View, samples};
use ssdo_scene::{Camera, Environment, PointLight, Scene};

const RHO: f32 = 0.6;
/// The sampling radius of these scenes: every length below is in r.
const R: f32 = 1.0;

fn settings(layers: u32) -> Settings {
    Settings {
        samples: 32,
        radius: R,
        layers,
        indirect: false,
        ..common::without_far_field()
    }
}

fn looking_down(at: Vec3, height: f32) -> Camera {
    Camera {
        position: at + Vec3::Y * height,
        look_at: at,
        up: -Vec3::Z,
        fov_y_deg: 45.0,
        near: 0.05,
    }
}

/// The near-visibility reference's `direct` (red channel) averaged over
/// up to 8 of `pixels`, spread over the list.
fn near_reference(s: &Scene, f: &Frame, pixels: &[usize]) -> f32 {
    let tracer = Tracer::new(s);
    let rs = ReferenceSettings {
        width: f.width,
        height: f.height,
        spp: 4096,
        visibility: Visibility::Near,
        radius: R,
        environment_intensity: s.environment.intensity,
        ..ReferenceSettings::default()
    };
    let step = pixels.len().div_ceil(8).max(1);
    mean(pixels.iter().step_by(step).map(|&i| {
        let (x, y) = (i as u32 % f.width, i as u32 / f.width);
        let e = ssdo_reference::shade_pixel(&tracer, s, &rs, x, y).unwrap();
        assert!(e.geometry);
        e.direct.x
    }))
}

fn direct_over(f: &Frame, pixels: &[usize]) -> f32 {
    mean(pixels.iter().map(|&i| f.direct[i].x))
}

/// A floor and a long wall along X (`thickness` deep in Z, 2 r high), its
/// face towards +Z at z = 0. At least r thick, a sample that enters it
/// from the floor in front cannot leave it within r: the views differ only
/// in how the search sees the wall.
fn wall_scene(thickness: f32, environment: Environment, camera: Camera) -> Scene {
    let wall = cuboid(
        Vec3::new(40.0, 2.0 * R, thickness),
        Vec3::new(0.0, R, -0.5 * thickness),
        Vec3::splat(RHO),
    );
    scene(
        vec![floor(Vec3::splat(RHO)), wall],
        environment,
        camera,
        vec![],
    )
}

/// Floor pixels whose distance in front of the wall's face (z) lies in
/// [lo, hi), near x = 0.
fn floor_in_front(f: &Frame, lo: f32, hi: f32) -> Vec<usize> {
    f.pixels_where(|_, p| p.y.abs() < 1e-3 && p.x.abs() < 0.5 && p.z >= lo && p.z < hi)
}

#[test]
fn a_wall_occludes_its_foot_alike_from_above_and_from_the_side() {
    let gpu = gpu();
    let sky = || Environment::uniform(Vec3::ONE);
    let above = wall_scene(R, sky(), looking_down(Vec3::new(0.0, 0.0, 0.3), 5.0));
    let side = wall_scene(
        R,
        sky(),
        camera(Vec3::new(0.0, 1.6, 3.2), Vec3::new(0.0, 0.0, 0.8)),
    );
    let at_foot_with = |s: &Scene, st: &Settings| {
        let f = render(&gpu, s, st, 320, 320, View::Direct);
        let px = floor_in_front(&f, 0.08 * R, 0.12 * R);
        assert!(px.len() > 20, "{} floor pixels by the foot", px.len());
        (direct_over(&f, &px), f, px)
    };
    let at_foot = |s: &Scene, layers: u32| at_foot_with(s, &settings(layers));
    let (top, top_frame, top_px) = at_foot(&above, 2);
    let (front, _, _) = at_foot(&side, 2);
    let reference = near_reference(&above, &top_frame, &top_px);
    let (top1, _, _) = at_foot(&above, 1);
    let (front1, _, _) = at_foot(&side, 1);
    eprintln!(
        "wall foot, 0.1 r out: from above {top:.3} (one layer {top1:.3}), from the side \
         {front:.3} (one layer {front1:.3}), near reference {reference:.3}"
    );
    assert!(
        (top / front - 1.0).abs() < 0.10,
        "from above {top} vs from the side {front}"
    );
    for (view, v) in [("above", top), ("side", front)] {
        assert!(
            (v / reference - 1.0).abs() < 0.15,
            "from the {view}: {v} vs the near reference {reference}"
        );
    }
    // The SSAO baseline searches the same way.
    let ssao = Settings {
        method: Method::Ssao,
        ..settings(2)
    };
    let (top, _, _) = at_foot_with(&above, &ssao);
    let (front, _, _) = at_foot_with(&side, &ssao);
    eprintln!("ssao at the wall foot: from above {top:.3}, from the side {front:.3}");
    assert!(
        (top / front - 1.0).abs() < 0.10,
        "ssao from above {top} vs from the side {front}"
    );
}

#[test]
fn a_thin_wall_seen_from_above_keeps_the_side_of_the_light() {
    // A wall 0.4 r thick and 2 r high along Z; the sky is bright towards
    // +X. The floor 0.2 r from its +X face sees the bright half open, the
    // floor 0.2 r from its -X face has it hidden. Seen from far above
    // through a narrow field of view, so that what the wall's top hides
    // from the camera is its interior: the largest thickness then takes the
    // interior as solid. (From 5 r above, the top hides a cone reaching
    // 0.03 r beyond each face at the floor, which that thickness takes as
    // solid too and the measured interval rightly does not.)
    let gpu = gpu();
    let wall = cuboid(
        Vec3::new(0.4 * R, 2.0 * R, 40.0),
        Vec3::new(0.0, R, 0.0),
        Vec3::splat(RHO),
    );
    let s = scene(
        vec![floor(Vec3::splat(RHO)), wall],
        half_bright(2.0, 0.1),
        Camera {
            fov_y_deg: 0.5,
            ..looking_down(Vec3::ZERO, 400.0)
        },
        vec![],
    );
    let asymmetry = |st: &Settings| {
        let f = render(&gpu, &s, st, 320, 320, View::Direct);
        let side = |sign: f32| {
            let px = f.pixels_where(|_, p| {
                p.y.abs() < 1e-3 && p.z.abs() < 0.5 && (sign * p.x - 0.4 * R).abs() < 0.02 * R
            });
            assert!(px.len() > 10, "{} floor pixels", px.len());
            direct_over(&f, &px)
        };
        let (bright, dark) = (side(1.0), side(-1.0));
        (bright - dark) / (bright + dark)
    };
    let two = asymmetry(&settings(2));
    let one = asymmetry(&settings(1));
    let solid = asymmetry(&Settings {
        thickness: 100.0,
        ..settings(1)
    });
    eprintln!(
        "thin wall from above: asymmetry {two:.3} with two layers, {one:.3} with one, \
         {solid:.3} with one and the largest thickness"
    );
    // The measured interval is the wall's interior, which is what the
    // largest thickness takes as solid here (nothing lies below the floor):
    // the same samples occlude, up to rounding.
    assert!(two >= solid - 0.005, "two layers {two} vs solid {solid}");
    assert!(two >= 2.0 * one, "two layers {two} vs one {one}");
}

/// A plank 0.05 r thick, 2 r deep (z in [-r, r]), 0.5 r above the floor,
/// seen from 45 degrees over its far edge (z = -r).
fn plank_scene() -> Scene {
    let plank = cuboid(
        Vec3::new(6.0, 0.05 * R, 2.0 * R),
        Vec3::new(0.0, 0.5 * R, 0.0),
        Vec3::splat(RHO),
    );
    scene(
        vec![floor(Vec3::splat(RHO)), plank],
        Environment::uniform(Vec3::ONE),
        camera(
            Vec3::new(0.0, 5.5 * R, 4.0 * R),
            Vec3::new(0.0, 0.0, -1.5 * R),
        ),
        vec![],
    )
}

#[test]
fn a_thin_plank_casts_no_halo_behind_it() {
    // The floor appears from behind the plank 0.5 r beyond its far edge:
    // with one layer the samples above that floor project onto the plank
    // and fall within `thickness` behind it (a halo).
    let gpu = gpu();
    let s = plank_scene();
    let f1 = render(&gpu, &s, &settings(1), 320, 240, View::Direct);
    let f2 = render(&gpu, &s, &settings(2), 320, 240, View::Direct);
    let beyond = |f: &Frame| {
        f.pixels_where(|_, p| {
            p.y.abs() < 1e-3 && p.x.abs() < 1.0 && p.z > -1.58 * R && p.z < -1.52 * R
        })
    };
    let px = beyond(&f2);
    assert!(px.len() > 10, "{} floor pixels beyond the plank", px.len());
    assert_eq!(px, beyond(&f1));
    let reference = near_reference(&s, &f2, &px);
    let (one, two) = (direct_over(&f1, &px), direct_over(&f2, &px));
    eprintln!(
        "plank: beyond its far edge {two:.3} with two layers, {one:.3} with one, near reference \
         {reference:.3}"
    );
    assert!(
        two > 0.9 * reference,
        "halo: {two} vs the near reference {reference}"
    );
    assert!(
        one < two - 0.02,
        "one layer {one} vs two {two}: no halo to remove"
    );
}

#[test]
fn the_floor_under_a_thin_plank_keeps_its_occlusion() {
    let gpu = gpu();
    let s = plank_scene();
    let f1 = render(&gpu, &s, &settings(1), 320, 240, View::Direct);
    let f2 = render(&gpu, &s, &settings(2), 320, 240, View::Direct);
    // Under the plank, 0.25 r inside its near edge (seen through the gap).
    let under = f2.pixels_where(|_, p| {
        p.y.abs() < 1e-3 && p.x.abs() < 1.0 && (p.z - 0.75 * R).abs() < 0.05 * R
    });
    assert!(
        under.len() > 10,
        "{} floor pixels under the plank",
        under.len()
    );
    let reference = near_reference(&s, &f2, &under);
    let (one, two) = (direct_over(&f1, &under), direct_over(&f2, &under));
    eprintln!(
        "under the plank: {two:.3} with two layers, {one:.3} with one, near reference \
         {reference:.3}, open {RHO}"
    );
    // Held to the near reference, not to one layer: one layer over-occludes
    // here (its constant thickness takes the free air under the plank as
    // solid, 0.182 against the reference's 0.239), so "as dark as one
    // layer" would ask for the wrong answer. Without the plane-crossing
    // test (the straddle test alone) two layers gave 0.383, 60 % above it.
    assert!(
        (two / reference - 1.0).abs() < 0.15,
        "two layers {two} vs the near reference {reference} (one layer {one})"
    );
}

/// A red panel right behind a white pillar, hidden by it from the camera;
/// the floor beside the pillar at the panel's depth is seen. Its bounce
/// from the panel comes only through layer 2. `more`: objects added.
fn hidden_sender_scene(environment: Environment, more: Vec<ssdo_scene::Object>) -> Scene {
    let pillar = cuboid(
        Vec3::new(0.8 * R, 1.5 * R, 0.3 * R),
        Vec3::new(0.0, 0.75 * R, 0.3 * R),
        Vec3::splat(0.8),
    );
    let panel = cuboid(
        Vec3::new(0.5 * R, 0.8 * R, 0.2 * R),
        Vec3::new(0.0, 0.4 * R, -0.2 * R),
        Vec3::new(0.9, 0.05, 0.05),
    );
    let mut objects = vec![floor(Vec3::splat(0.8)), pillar, panel];
    objects.extend(more);
    scene(
        objects,
        environment,
        camera(Vec3::new(0.0, 1.2, 4.0), Vec3::new(0.0, 0.3, 0.0)),
        vec![],
    )
}

/// The hidden panel's tint of the floor beside the pillar: the mean
/// `indirect` red − green there (only the red panel sends more red than
/// green), and the red.
fn red_excess(f: &Frame) -> (f32, f32) {
    let albedo_red = f.albedo.iter().filter(|a| a.x > 0.5 && a.y < 0.2).count();
    assert_eq!(albedo_red, 0, "the red panel is in view");
    let px = f.pixels_where(|_, p| {
        p.y.abs() < 1e-3 && (p.x.abs() - 0.5 * R).abs() < 0.1 * R && (p.z + 0.2 * R).abs() < 0.2 * R
    });
    assert!(px.len() > 10, "{} floor pixels beside the pillar", px.len());
    let red = mean(px.iter().map(|&i| f.indirect[i].x));
    let green = mean(px.iter().map(|&i| f.indirect[i].y));
    (red - green, red)
}

#[test]
fn a_sender_hidden_behind_an_occluder_still_lights_the_floor() {
    let gpu = gpu();
    let s = hidden_sender_scene(Environment::uniform(Vec3::ONE), vec![]);
    let st = |layers| Settings {
        indirect: true,
        indirect_resolution: Resolution::Full,
        ..settings(layers)
    };
    let (one, one_red) = red_excess(&render(&gpu, &s, &st(1), 256, 192, View::Indirect));
    let (two, two_red) = red_excess(&render(&gpu, &s, &st(2), 256, 192, View::Indirect));
    eprintln!(
        "floor beside the pillar: indirect red - green {one:.4} with one layer, {two:.4} with two \
         (red {one_red:.4}, {two_red:.4})"
    );
    assert!(
        one.abs() < 1e-3,
        "one layer already sees the red panel: {one}"
    );
    assert!(two > 1e-3, "two layers: red excess {two}");
}

#[test]
fn a_hidden_senders_sky_is_shadowed_by_the_far_field() {
    // The hidden-sender scene under a sky bright above 30° of elevation,
    // with a roof 4 r above the floor and 8 r wide hiding most of that sky
    // from everything under it (but not from the camera's view). The roof
    // is beyond r of the panel, so only the far-field factor knows of it:
    // with `env_shadows` on, the light the hidden panel sends (layer 2's,
    // the environment its whole light here) must fall as layer 1's
    // senders' does, and the tint it gives the floor with it. Without the
    // factor on layer 2, both would stay as they are with it off (1).
    let gpu = gpu();
    let sin30 = 30f32.to_radians().sin();
    let env = panorama("bright above 30°", |d| if d.y > sin30 { 4.0 } else { 0.1 });
    let roof = cuboid(
        Vec3::new(8.0 * R, 0.2 * R, 8.0 * R),
        Vec3::new(0.0, 4.1 * R, 0.0),
        Vec3::splat(0.7),
    );
    let s = hidden_sender_scene(env, vec![roof]);
    let st = |env_shadows| Settings {
        indirect: true,
        env_shadows,
        ..settings(2)
    };
    let off = render(&gpu, &s, &st(0), 256, 192, View::Indirect);
    let on = render(&gpu, &s, &st(16), 256, 192, View::Indirect);
    // Layer 2 on the red panel: where its sender is red.
    let l_off = off.layers.as_ref().unwrap();
    let l_on = on.layers.as_ref().unwrap();
    let panel: Vec<usize> = (0..l_off.radiance2.len())
        .filter(|&i| {
            l_off.radiance2[i].x > 0.01 && l_off.radiance2[i].x > 4.0 * l_off.radiance2[i].y
        })
        .collect();
    assert!(
        panel.len() > 20,
        "{} pixels with the panel as layer 2",
        panel.len()
    );
    let sender_factor = mean(panel.iter().map(|&i| l_on.radiance2[i].x))
        / mean(panel.iter().map(|&i| l_off.radiance2[i].x));
    let (excess_off, _) = red_excess(&off);
    let (excess_on, _) = red_excess(&on);
    let bounce_factor = excess_on / excess_off;
    eprintln!(
        "hidden panel under a roof: its sender's light on/off {sender_factor:.4}, the floor's \
         red excess {excess_off:.4} -> {excess_on:.4} ({bounce_factor:.4})"
    );
    assert!(
        sender_factor < 0.5,
        "the roof does not shade the hidden sender: {sender_factor}"
    );
    // The tint falls with it (the part of the panel that tints the floor,
    // its foot, is not the whole panel's average: no closer match).
    assert!(
        bounce_factor < 0.6,
        "the tint on/off {bounce_factor} against the sender's {sender_factor}"
    );
}

#[test]
fn layer_two_sends_the_light_its_point_sees() {
    // A slab held 1 r above the floor hides the floor under it from a camera
    // straight above, so layer 2 there is the floor (albedo RHO, normal up,
    // under a uniform sky of radiance 1: ρ · 1 of unoccluded environment
    // light). A point light above the slab leaves that floor in the slab's
    // shadow: the environment alone. A light between slab and floor lights
    // it: ρ (1 + I cos θ / (π d²)) at each point.
    let gpu = gpu();
    let slab = cuboid(
        Vec3::new(2.0 * R, 0.1 * R, 2.0 * R),
        Vec3::new(0.0, 1.05 * R, 0.0),
        Vec3::splat(0.5),
    );
    let height = 4.0 * R;
    let camera = looking_down(Vec3::ZERO, height);
    let with_light = |light: PointLight| {
        let s = scene(
            vec![floor(Vec3::splat(RHO)), slab.clone()],
            Environment::uniform(Vec3::ONE),
            camera,
            vec![light],
        );
        let f = render(&gpu, &s, &settings(2), 160, 160, View::Direct);
        // The floor point behind each pixel of the slab's top, well inside
        // the shadow of a light above it.
        let eye = camera.position;
        let under: Vec<(usize, Vec3)> = f
            .pixels_where(|_, p| (p.y - 1.1 * R).abs() < 1e-3)
            .into_iter()
            .map(|i| {
                let p = f.world_position(i);
                (i, eye + (p - eye) * (height / (height - p.y)))
            })
            .filter(|(_, q)| q.x.abs() < 0.5 * R && q.z.abs() < 0.5 * R)
            .collect();
        assert!(
            under.len() > 50,
            "{} pixels over the hidden floor",
            under.len()
        );
        let l = f.layers.unwrap();
        under
            .into_iter()
            .map(|(i, q)| (l.radiance2[i].x, q))
            .collect::<Vec<_>>()
    };
    let above = with_light(PointLight::new(
        Vec3::new(0.0, 3.0 * R, 0.0),
        Vec3::ONE,
        20.0,
    ));
    let shadowed = mean(above.iter().map(|(l, _)| *l));
    // Unshadowed, the light above would add ρ I / (π 3²) = 0.42 at the centre.
    assert!(
        (shadowed / RHO - 1.0).abs() < 0.03,
        "layer 2 in the slab's shadow sends {shadowed}, the environment alone {RHO}"
    );
    let light = Vec3::new(0.0, 0.5 * R, 0.0);
    let below = with_light(PointLight::new(light, Vec3::ONE, 1.0));
    let expected = |q: Vec3| {
        let d = light - q;
        RHO * (1.0 + d.y / d.length() / (std::f32::consts::PI * d.length_squared()))
    };
    let lit = mean(below.iter().map(|(l, _)| *l));
    let want = mean(below.iter().map(|(_, q)| expected(*q)));
    let worst = below
        .iter()
        .map(|(l, q)| (l / expected(*q) - 1.0).abs())
        .fold(0.0, f32::max);
    eprintln!(
        "layer 2's radiance under the slab: light above {shadowed:.4} (environment alone {RHO}), \
         light below {lit:.4} (closed form {want:.4}, worst pixel {worst:.3})"
    );
    assert!(worst < 0.05, "lit layer 2: worst relative error {worst}");
}

#[test]
fn the_two_layer_shaders_agree_with_the_cpu_port() {
    // The default scene has back faces and a layer 2 behind most objects.
    let gpu = gpu();
    let s = ssdo_scene::builtin::default_scene();
    for (resolution, (w, h)) in [(Resolution::Full, (128, 80)), (Resolution::Half, (97, 61))] {
        let st = Settings {
            lookup: Lookup::Map,
            method: Method::Ssdo,
            samples: 16,
            radius: 0.5,
            layers: 2,
            indirect_resolution: resolution,
            ..common::without_far_field()
        };
        let f = render(&gpu, &s, &st, w, h, View::Final);
        let l = f.layers.as_ref().unwrap();
        // The search reads layer 1 from the layer-depth target.
        assert!(
            l.depth1 == f.depth,
            "the layer-depth target's r is not the depth"
        );
        let with = |v: &[f32]| v.iter().filter(|&&d| d != f.uniforms.clear_depth).count();
        assert!(
            with(&l.back_depth) > (w * h / 4) as usize && with(&l.depth2) > (w * h / 8) as usize,
            "back faces at {}, layer 2 at {} of {} pixels",
            with(&l.back_depth),
            with(&l.depth2),
            w * h
        );
        let sets = samples::sample_sets(st.samples);
        let g = f.cpu_gbuffer();
        let size = ssdo_render::env::sample_map::MAP_SIZE;
        let map = &f.sample_map;
        let direct = cpu::direct_occluded(&g, &f.uniforms, &sets, |d| {
            cpu::sample_map_radiance(map, size, d)
        });
        let (share, mean_rel) = relative_agreement(&f.direct_occluded, &direct);
        eprintln!("two layers, gpu vs cpu direct: {share} within 1e-3, mean rel {mean_rel:.2e}");
        assert!(
            share > 0.995 && mean_rel < 1e-3,
            "direct: {share}, {mean_rel}"
        );
        // The port with one layer differs: the layers change the answer.
        let one_layer = cpu::direct_occluded(
            &ssdo_render::ssdo::cpu::CpuGBuffer {
                layers: None,
                ..f.cpu_gbuffer()
            },
            &f.uniforms,
            &sets,
            |d| cpu::sample_map_radiance(map, size, d),
        );
        let (share_one, _) = relative_agreement(&f.direct_occluded, &one_layer);
        assert!(share_one < 0.98, "one layer agrees as well: {share_one}");
        let stride = resolution.stride();
        let indirect = sampled_area(&cpu::indirect_raw(&g, &f.uniforms, &sets), w, h, stride);
        let gpu_indirect = sampled_area(&f.indirect_raw, w, h, stride);
        let (share, mean_rel) = relative_agreement(&gpu_indirect, &indirect);
        eprintln!(
            "two layers, gpu vs cpu indirect at {resolution}: {share} within 1e-3, mean rel {mean_rel:.2e}"
        );
        assert!(
            share > 0.995 && mean_rel < 1e-3,
            "indirect: {share}, {mean_rel}"
        );
    }
}

#[test]
fn the_plane_crossing_test_agrees_with_the_cpu_port() {
    // Under the thin plank the ways between consecutive points cross it
    // where neither point's pixel sees it between them: only the
    // plane-crossing test (docs/design.md section 9.2) finds those.
    let gpu = gpu();
    let s = plank_scene();
    let st = Settings {
        lookup: Lookup::Map,
        ..settings(2)
    };
    let f = render(&gpu, &s, &st, 320, 240, View::Direct);
    let sets = samples::sample_sets(st.samples);
    let size = ssdo_render::env::sample_map::MAP_SIZE;
    let lookup = |d| cpu::sample_map_radiance(&f.sample_map, size, d);
    let occluded = cpu::direct_occluded(&f.cpu_gbuffer(), &f.uniforms, &sets, lookup);
    let direct = cpu::direct_raw(&f.cpu_gbuffer(), &f.uniforms, &sets, lookup);
    let (share, mean_rel) = relative_agreement(&f.direct_occluded, &occluded);
    let under = f.pixels_where(|_, p| {
        p.y.abs() < 1e-3 && p.x.abs() < 1.0 && (p.z - 0.75 * R).abs() < 0.05 * R
    });
    assert!(
        under.len() > 10,
        "{} floor pixels under the plank",
        under.len()
    );
    // The raw estimate is before the albedo (RHO everywhere here).
    let (gpu_under, cpu_under) = (
        direct_over(&f, &under),
        RHO * mean(under.iter().map(|&i| direct[i].x)),
    );
    let (share_under, _) = relative_agreement(
        &under
            .iter()
            .map(|&i| f.direct_occluded[i])
            .collect::<Vec<_>>(),
        &under.iter().map(|&i| occluded[i]).collect::<Vec<_>>(),
    );
    eprintln!(
        "plank, gpu vs cpu direct: {share} within 1e-3, mean rel {mean_rel:.2e}; under the \
         plank {share_under} within 1e-3, cpu {cpu_under:.3}, gpu {gpu_under:.3}"
    );
    assert!(
        share > 0.995 && mean_rel < 1e-3,
        "direct: {share}, {mean_rel}"
    );
    assert!(share_under > 0.99, "under the plank: {share_under}");
    // The rule fires there: the straddle test alone left 0.383 (open 0.6,
    // near reference 0.239).
    assert!(
        cpu_under < 0.32,
        "under the plank the port gives {cpu_under}"
    );
}

#[test]
fn one_layer_frames_do_not_change() {
    // The default stays the one-layer search: the port without layers
    // matches it.
    let gpu = gpu();
    let s = ssdo_scene::builtin::default_scene();
    let st = Settings {
        lookup: Lookup::Map,
        radius: 0.5,
        ..common::without_far_field()
    };
    assert_eq!(st.layers, 1);
    let f = render(&gpu, &s, &st, 96, 64, View::Final);
    let sets = samples::sample_sets(st.samples);
    let map = &f.sample_map;
    let size = ssdo_render::env::sample_map::MAP_SIZE;
    let direct = cpu::direct_occluded(&f.cpu_gbuffer(), &f.uniforms, &sets, |d| {
        cpu::sample_map_radiance(map, size, d)
    });
    let (share, _) = relative_agreement(&f.direct_occluded, &direct);
    assert!(share > 0.995, "{share}");
}
