//! The embedding API against the full renderer: `SsdoEffect` fed with the
//! renderer's own G-buffer must give the renderer's `direct` and `indirect`.

mod common;

use common::*;
use glam::Vec3;
use ssdo_render::embed::{EffectError, EffectInputs, SsdoEffect};
use ssdo_render::targets::FrameTargets;
use ssdo_render::{Gpu, Headless, Lookup, Method, Resolution, Settings, Timing, View, readback};

const W: u32 = 96;
const H: u32 = 64;

fn rgb(gpu: &Gpu, t: &wgpu::Texture) -> Vec<Vec3> {
    readback::read_float_texture(gpu, t)
        .iter()
        .map(|p| Vec3::new(p[0], p[1], p[2]))
        .collect()
}

fn inputs(t: &FrameTargets) -> EffectInputs<'_> {
    EffectInputs {
        depth: &t.gbuffer.depth.texture,
        normal: &t.gbuffer.normal.texture,
        albedo: &t.gbuffer.albedo.texture,
        light_diffuse: Some(&t.light_diffuse.texture),
    }
}

/// The largest difference beyond float tolerance (relative 1e-3 of the
/// value, at least 1e-4), with the pixel it is at.
fn worst_difference(a: &[Vec3], b: &[Vec3]) -> (f32, usize) {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .enumerate()
        .map(|(i, (x, y))| {
            let tolerance = (1e-3 * x.abs().max(y.abs())).max(Vec3::splat(1e-4));
            (((*x - *y).abs() - tolerance).max_element(), i)
        })
        .fold((f32::MIN, 0), |m, d| if d.0 > m.0 { d } else { m })
}

fn assert_agree(term: &str, settings: &Settings, renderer: &[Vec3], effect: &[Vec3]) {
    let (excess, i) = worst_difference(renderer, effect);
    assert!(
        excess <= 0.0,
        "{term} differs at pixel ({}, {}) with {settings:?}: renderer {}, effect {}",
        i as u32 % W,
        i as u32 / W,
        renderer[i],
        effect[i]
    );
}

fn mean_luminance(v: &[Vec3]) -> f32 {
    mean(v.iter().map(|c| luminance(*c)))
}

#[test]
fn effect_on_the_renderers_gbuffer_gives_the_renderers_direct_and_indirect() {
    let gpu = gpu();
    let scene = ssdo_scene::builtin::default_scene();
    let base = Settings::for_scene(&scene).unwrap();
    let mut h = Headless::new(&gpu, &scene, &base, W, H).unwrap();
    let mut effect =
        SsdoEffect::new(&gpu.device, &gpu.queue, &scene.environment, &base, W, H).unwrap();

    let variants = [
        base,
        Settings {
            lookup: Lookup::Cube,
            samples: 8,
            ..base
        },
        Settings {
            lookup: Lookup::Map,
            blur: false,
            radius: 0.8,
            ..base
        },
        Settings {
            indirect_resolution: Resolution::Full,
            ..base
        },
        Settings {
            method: Method::Ssao,
            ..base
        },
    ];
    for settings in variants {
        h.renderer.set_settings(&gpu, &settings);
        h.render(&gpu, &scene.camera, View::Final, Timing::Off);
        let t = h.renderer.targets();
        let (direct, indirect) = (rgb(&gpu, &t.direct.texture), rgb(&gpu, &t.indirect.texture));

        effect
            .set_settings(&gpu.device, &gpu.queue, &settings)
            .unwrap();
        let out = effect
            .render(&gpu.device, &gpu.queue, &scene.camera, &inputs(t))
            .unwrap();
        let (e_direct, e_indirect) = (
            rgb(&gpu, &out.direct.texture),
            rgb(&gpu, &out.indirect.texture),
        );

        // Real signal, so two black images cannot agree by accident.
        assert!(mean_luminance(&direct) > 0.05, "{settings:?}");
        assert_agree("direct", &settings, &direct, &e_direct);
        if settings.method == Method::Ssdo {
            assert!(mean_luminance(&indirect) > 1e-3, "{settings:?}");
            assert_agree("indirect", &settings, &indirect, &e_indirect);
        } else {
            // The renderer leaves its indirect target alone; the effect
            // clears its own.
            assert!(e_indirect.iter().all(|c| *c == Vec3::ZERO));
        }
    }
}

#[test]
fn the_comparison_sees_a_changed_parameter() {
    // The agreement above means something only if a small change in the
    // estimator shows up beyond the tolerance.
    let gpu = gpu();
    let scene = ssdo_scene::builtin::default_scene();
    let settings = Settings::for_scene(&scene).unwrap();
    let h = {
        let mut h = Headless::new(&gpu, &scene, &settings, W, H).unwrap();
        h.render(&gpu, &scene.camera, View::Final, Timing::Off);
        h
    };
    let t = h.renderer.targets();
    let direct = rgb(&gpu, &t.direct.texture);
    let other = Settings {
        radius: settings.radius * 1.1,
        ..settings
    };
    let mut effect =
        SsdoEffect::new(&gpu.device, &gpu.queue, &scene.environment, &other, W, H).unwrap();
    let out = effect
        .render(&gpu.device, &gpu.queue, &scene.camera, &inputs(t))
        .unwrap();
    let (excess, _) = worst_difference(&direct, &rgb(&gpu, &out.direct.texture));
    assert!(excess > 1e-3, "a 10 % larger radius went unseen: {excess}");
}

#[test]
fn without_point_lights_the_bounce_sends_direct_light_only() {
    // A scene without lights: the renderer's light target is black, so
    // `light_diffuse: None` must give the same frame.
    let gpu = gpu();
    let mut scene = ssdo_scene::builtin::default_scene();
    scene.lights.clear();
    let settings = Settings::for_scene(&scene).unwrap();
    let mut h = Headless::new(&gpu, &scene, &settings, W, H).unwrap();
    h.render(&gpu, &scene.camera, View::Final, Timing::Off);
    let t = h.renderer.targets();
    let mut effect =
        SsdoEffect::new(&gpu.device, &gpu.queue, &scene.environment, &settings, W, H).unwrap();
    let out = effect
        .render(
            &gpu.device,
            &gpu.queue,
            &scene.camera,
            &EffectInputs {
                light_diffuse: None,
                ..inputs(t)
            },
        )
        .unwrap();
    let indirect = rgb(&gpu, &t.indirect.texture);
    assert!(mean_luminance(&indirect) > 1e-4);
    assert_agree(
        "indirect",
        &settings,
        &indirect,
        &rgb(&gpu, &out.indirect.texture),
    );
}

#[test]
fn bad_sizes_and_inputs_are_one_line_errors() {
    let gpu = gpu();
    let (d, q) = (&gpu.device, &gpu.queue);
    let env = ssdo_scene::Environment::uniform(Vec3::ONE);
    let s = Settings::default();
    let one_line = |e: EffectError, needle: &str| {
        let m = e.to_string();
        assert!(!m.contains('\n') && m.contains(needle), "{m}");
    };

    for (w, h) in [(0, 64), (96, 0), (u32::MAX, 4)] {
        let e = SsdoEffect::new(d, q, &env, &s, w, h).err().unwrap();
        one_line(e, &format!("{w}x{h}"));
    }
    let bad_samples = Settings { samples: 0, ..s };
    one_line(
        SsdoEffect::new(d, q, &env, &bad_samples, W, H)
            .err()
            .unwrap(),
        "samples = 0",
    );

    let mut effect = SsdoEffect::new(d, q, &env, &s, W, H).unwrap();
    one_line(effect.resize(d, 0, 0).unwrap_err(), "0x0");
    assert_eq!(effect.size(), (W, H));

    let small = FrameTargets::new(d, 32, 32);
    let right = FrameTargets::new(d, W, H);
    let cam = ssdo_scene::Camera::default();
    one_line(
        effect.render(d, q, &cam, &inputs(&small)).err().unwrap(),
        "'depth': size 32x32 differs from the effect's 96x64",
    );
    let swapped = EffectInputs {
        normal: &right.gbuffer.depth.texture,
        ..inputs(&right)
    };
    one_line(
        effect.render(d, q, &cam, &swapped).err().unwrap(),
        "'normal': format Depth32Float",
    );
    let not_bindable = EffectInputs {
        albedo: &right.hdr.texture,
        ..inputs(&right)
    };
    one_line(
        effect.render(d, q, &cam, &not_bindable).err().unwrap(),
        "'albedo': needs TextureUsages::TEXTURE_BINDING",
    );
    let blind = ssdo_scene::Camera {
        look_at: cam.position,
        ..cam
    };
    one_line(
        effect.render(d, q, &blind, &inputs(&right)).err().unwrap(),
        "same point",
    );

    // After a resize the same effect takes the other size.
    effect.resize(d, 32, 32).unwrap();
    assert!(effect.render(d, q, &cam, &inputs(&small)).is_ok());
}
