//! The embedding API against the full renderer and against itself:
//! `SsdoEffect` fed with the renderer's own G-buffer must give the
//! renderer's `direct` and `indirect`; a host G-buffer drawn with standard
//! or reversed Z, finite or infinite far plane, must give the same SSDO; and
//! the effect binds a set of input textures once, not every frame.

mod common;
#[path = "../examples/embed/host.rs"]
mod host;

use common::*;
use glam::camera::rh::{proj::directx, view::look_at_mat4};
use glam::{Mat4, Vec3};
use host::HostGBuffer;
use ssdo_render::settings::SunMode;
use ssdo_render::{
    CameraMatrices, DepthConvention, DisplayRect, EffectError, EffectInputs, FrameExtent,
    FrameTargets, Gpu, Headless, LayerInputs, Lookup, Method, Resolution, Settings, SsdoEffect,
    Timing, View, readback,
};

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
        // The renderer sizes its layer targets to the frame only while
        // `layers = 2` uses them.
        layers: (t.layers.depths.texture.width() == t.width).then_some(LayerInputs {
            depths: &t.layers.depths.texture,
            sender: &t.layers.sender2.texture,
            // The renderer lights it at its bounce's resolution: where
            // that is half, the caller says so.
            sender_resolution: Resolution::Full,
        }),
        displayed: Some(t.display),
        far_field: None,
    }
}

fn host_inputs(g: &HostGBuffer) -> EffectInputs<'_> {
    EffectInputs::new(&g.depth, &g.normal, &g.albedo)
}

/// One frame of the effect recorded into an encoder of the test's own and
/// submitted, as a host does; the `direct` and `indirect` read back.
fn run(
    gpu: &Gpu,
    effect: &mut SsdoEffect,
    camera: &CameraMatrices,
    inputs: &EffectInputs,
) -> Result<(Vec<Vec3>, Vec<Vec3>), EffectError> {
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    effect.record(&gpu.device, &gpu.queue, &mut encoder, camera, inputs)?;
    gpu.queue.submit([encoder.finish()]);
    let out = effect.outputs();
    Ok((
        rgb(gpu, out.direct.texture()),
        rgb(gpu, out.indirect.texture()),
    ))
}

/// The renderer's camera matrices for `camera` at the test size.
fn matrices(camera: &ssdo_scene::Camera) -> CameraMatrices {
    CameraMatrices::from_camera(camera, W, H).unwrap()
}

/// The matrices `h` renders `camera` with (its projection widened over
/// the guard band).
fn renderer_matrices(h: &Headless, camera: &ssdo_scene::Camera) -> CameraMatrices {
    CameraMatrices::new(
        camera.view_matrix(),
        h.renderer.projection(camera),
        DepthConvention::Reversed,
    )
}

/// An effect of the size of `h`'s rendered frame (its guard band included),
/// lit by the environment the renderer uploads for `s`: with `sun = auto`
/// its residual, as an application that takes the sun out itself hands
/// the effect (the sun's light is then in the renderer's `light_diffuse`,
/// which the tests pass on).
fn effect_for(gpu: &Gpu, h: &Headless, env: &ssdo_scene::Environment, s: &Settings) -> SsdoEffect {
    let t = h.renderer.targets();
    let (uploaded, _) = ssdo_render::env::sun::split(env, s.sun);
    SsdoEffect::new(&gpu.device, &gpu.queue, &uploaded, s, t.width, t.height).unwrap()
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

/// Mean absolute luminance difference relative to the mean luminance of
/// `reference`.
fn relative_mean_difference(reference: &[Vec3], other: &[Vec3]) -> f32 {
    let d = mean(
        reference
            .iter()
            .zip(other)
            .map(|(a, b)| (luminance(*a) - luminance(*b)).abs()),
    );
    d / mean_luminance(reference)
}

#[test]
fn effect_on_the_renderers_gbuffer_gives_the_renderers_direct_and_indirect() {
    let gpu = gpu();
    let scene = ssdo_scene::builtin::default_scene();
    let base = common::without_far_field_for(&scene);
    let mut h = Headless::new(&gpu, &scene, &base, W, H).unwrap();
    let mut effect = effect_for(&gpu, &h, &scene.environment, &base);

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
        Settings { layers: 2, ..base },
        Settings {
            layers: 2,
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
        effect.resize(&gpu.device, t.width, t.height).unwrap();
        let camera = renderer_matrices(&h, &scene.camera);
        // The renderer's layer-2 sender, lit at its bounce's resolution.
        let given = EffectInputs {
            layers: inputs(t).layers.map(|l| LayerInputs {
                sender_resolution: settings.indirect_resolution,
                ..l
            }),
            ..inputs(t)
        };
        let (e_direct, e_indirect) =
            run(&gpu, &mut effect, &camera, &given).unwrap_or_else(|e| panic!("{e}"));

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
    // The same textures all along (the settings changed, not the inputs),
    // but for the layer targets `layers = 2` brought: bound twice.
    assert_eq!(effect.input_bindings_built(), 2);
}

#[test]
fn with_the_renderers_far_field_factor_the_effect_gives_its_shadowed_direct_and_bounce() {
    // `env_shadows` on: the renderer multiplies `direct` by its far-field
    // factor before the bounce; the effect, handed that factor, must give
    // the same `direct` and `indirect`, and without it differ.
    let gpu = gpu();
    let scene = ssdo_scene::builtin::default_scene();
    let settings = Settings {
        env_shadows: 16,
        ..common::without_far_field_for(&scene)
    };
    let mut h = Headless::new(&gpu, &scene, &settings, W, H).unwrap();
    h.render(&gpu, &scene.camera, View::Final, Timing::Off);
    let t = h.renderer.targets();
    let (direct, indirect) = (rgb(&gpu, &t.direct.texture), rgb(&gpu, &t.indirect.texture));
    let camera = renderer_matrices(&h, &scene.camera);
    let mut effect = effect_for(&gpu, &h, &scene.environment, &settings);
    let shadowed = EffectInputs {
        far_field: Some(&t.far_field.texture),
        ..inputs(t)
    };
    let (e_direct, e_indirect) =
        run(&gpu, &mut effect, &camera, &shadowed).unwrap_or_else(|e| panic!("{e}"));
    assert!(mean_luminance(&indirect) > 1e-3);
    assert_agree("direct", &settings, &direct, &e_direct);
    assert_agree("indirect", &settings, &indirect, &e_indirect);
    // Without the factor the effect's `direct` and bounce are brighter.
    effect.reset_history();
    let (open_direct, open_indirect) =
        run(&gpu, &mut effect, &camera, &inputs(t)).unwrap_or_else(|e| panic!("{e}"));
    let gain = |a: &[Vec3], b: &[Vec3]| mean_luminance(a) / mean_luminance(b);
    eprintln!(
        "without the factor: direct x{:.3}, indirect x{:.3}",
        gain(&open_direct, &direct),
        gain(&open_indirect, &indirect)
    );
    assert!(gain(&open_direct, &direct) > 1.05);
    assert!(gain(&open_indirect, &indirect) > 1.02);
}

#[test]
fn the_comparison_sees_a_changed_parameter() {
    // The agreement above means something only if a small change in the
    // estimator shows up beyond the tolerance.
    let gpu = gpu();
    let scene = ssdo_scene::builtin::default_scene();
    let settings = common::without_far_field_for(&scene);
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
    let mut effect = effect_for(&gpu, &h, &scene.environment, &other);
    let camera = renderer_matrices(&h, &scene.camera);
    let (e_direct, _) = run(&gpu, &mut effect, &camera, &inputs(t)).unwrap();
    let (excess, _) = worst_difference(&direct, &e_direct);
    assert!(excess > 1e-3, "a 10 % larger radius went unseen: {excess}");
}

#[test]
fn without_point_lights_the_bounce_sends_direct_light_only() {
    // A scene without lights: the renderer's light target is black, so
    // `light_diffuse: None` must give the same frame.
    let gpu = gpu();
    let mut scene = ssdo_scene::builtin::default_scene();
    scene.lights.clear();
    // Without a guard band, whose senders' light holds their environment
    // light (docs/design.md section 9.3), and with the sky's sun left in
    // the environment (`sun = auto` makes it a light of the senders).
    let settings = Settings {
        guard_band: 0.0,
        sun: SunMode::Off,
        ..common::without_far_field_for(&scene)
    };
    let mut h = Headless::new(&gpu, &scene, &settings, W, H).unwrap();
    h.render(&gpu, &scene.camera, View::Final, Timing::Off);
    let t = h.renderer.targets();
    let mut effect = effect_for(&gpu, &h, &scene.environment, &settings);
    let no_light = EffectInputs {
        light_diffuse: None,
        ..inputs(t)
    };
    let camera = renderer_matrices(&h, &scene.camera);
    let (_, e_indirect) = run(&gpu, &mut effect, &camera, &no_light).unwrap();
    let indirect = rgb(&gpu, &t.indirect.texture);
    assert!(mean_luminance(&indirect) > 1e-4);
    assert_agree("indirect", &settings, &indirect, &e_indirect);
}

/// The host camera of the example's scene.
fn host_view() -> Mat4 {
    look_at_mat4(Vec3::new(3.2, 2.4, 4.2), Vec3::new(0.0, 0.5, 0.0), Vec3::Y)
}

const FOV: f32 = std::f32::consts::FRAC_PI_4;
const NEAR: f32 = 0.05;
const FAR: f32 = 50.0;

/// The host's G-buffer drawn through `clip_from_view` in `convention`, and
/// the effect's `direct` and `indirect` on it.
fn host_frame(
    gpu: &Gpu,
    effect: &mut SsdoEffect,
    clip_from_view: Mat4,
    convention: DepthConvention,
) -> (Vec<Vec3>, Vec<Vec3>) {
    let g = HostGBuffer::new(&gpu.device, W, H, convention);
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    g.draw(&gpu.queue, &mut encoder, host_view(), clip_from_view);
    gpu.queue.submit([encoder.finish()]);
    let camera = CameraMatrices::new(host_view(), clip_from_view, convention);
    run(gpu, effect, &camera, &host_inputs(&g)).unwrap_or_else(|e| panic!("{e}"))
}

fn host_settings() -> Settings {
    Settings {
        radius: 1.0,
        ..common::without_far_field()
    }
}

/// How far the SSDO of one projection form may be from another's: mean
/// absolute luminance change relative to the mean, and the worst pixel
/// beyond [`worst_difference`]'s float tolerance.
const DIRECT_MEAN: f32 = 1e-4;
const INDIRECT_MEAN: f32 = 1e-3;
const DIRECT_WORST: f32 = 1e-3;

#[test]
fn standard_and_reversed_z_finite_and_infinite_give_the_same_ssdo() {
    let gpu = gpu();
    let env = ssdo_scene::Environment::sky(ssdo_scene::SkyParams::default());
    let mut effect =
        SsdoEffect::new(&gpu.device, &gpu.queue, &env, &host_settings(), W, H).unwrap();
    let aspect = W as f32 / H as f32;
    use DepthConvention::{Reversed, Standard};

    // The renderer's form as the reference: reversed Z, infinite far plane.
    let reversed_infinite = directx::perspective_infinite_reverse(FOV, aspect, NEAR);
    let (direct, indirect) = host_frame(&gpu, &mut effect, reversed_infinite, Reversed);
    assert!(mean_luminance(&direct) > 0.05);
    assert!(mean_luminance(&indirect) > 1e-3);

    let others = [
        (
            "standard, finite",
            directx::perspective(FOV, aspect, NEAR, FAR),
            Standard,
        ),
        (
            "standard, infinite",
            directx::perspective_infinite(FOV, aspect, NEAR),
            Standard,
        ),
        (
            "reversed, finite",
            directx::perspective(FOV, aspect, FAR, NEAR),
            Reversed,
        ),
    ];
    for (name, proj, convention) in others {
        let (d, i) = host_frame(&gpu, &mut effect, proj, convention);
        let (direct_change, indirect_change) = (
            relative_mean_difference(&direct, &d),
            relative_mean_difference(&indirect, &i),
        );
        let (excess, _) = worst_difference(&direct, &d);
        println!(
            "{name}: direct {direct_change:.2e}, indirect {indirect_change:.2e} mean relative change, worst direct excess {excess:.2e}"
        );
        // Measured on lavapipe: below 1e-5, 2e-4 and 7e-5; the depth
        // values differ, so the rebuilt positions differ by rounding.
        assert!(
            direct_change < DIRECT_MEAN && indirect_change < INDIRECT_MEAN && excess < DIRECT_WORST,
            "{name}: direct {direct_change}, indirect {indirect_change}, worst {excess}"
        );
    }

    // The tolerance above is tight enough to see a wrong projection: the
    // standard G-buffer rebuilt with a near plane 10 % off.
    let g = HostGBuffer::new(&gpu.device, W, H, Standard);
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    g.draw(
        &gpu.queue,
        &mut encoder,
        host_view(),
        directx::perspective(FOV, aspect, NEAR, FAR),
    );
    gpu.queue.submit([encoder.finish()]);
    let wrong = CameraMatrices::new(
        host_view(),
        directx::perspective(FOV, aspect, NEAR * 1.1, FAR),
        Standard,
    );
    let (d, _) = run(&gpu, &mut effect, &wrong, &host_inputs(&g)).unwrap();
    let change = relative_mean_difference(&direct, &d);
    let (excess, _) = worst_difference(&direct, &d);
    println!("near 10 % off: direct {change:.2e} mean relative change, worst excess {excess:.2e}");
    assert!(
        change > 10.0 * DIRECT_MEAN && excess > 10.0 * DIRECT_WORST,
        "a wrong near plane went unseen: {change}, worst {excess}"
    );
}

#[test]
fn input_bind_groups_are_built_once_per_set_of_textures() {
    let gpu = gpu();
    let (d, q) = (&gpu.device, &gpu.queue);
    let env = ssdo_scene::Environment::sky(ssdo_scene::SkyParams::default());
    let mut effect = SsdoEffect::new(d, q, &env, &host_settings(), W, H).unwrap();
    let aspect = W as f32 / H as f32;
    let proj = directx::perspective_infinite_reverse(FOV, aspect, NEAR);
    let camera = CameraMatrices::new(host_view(), proj, DepthConvention::Reversed);

    // Two host G-buffers of different content: the second seen from
    // elsewhere.
    let draw = |view: Mat4| {
        let g = HostGBuffer::new(d, W, H, DepthConvention::Reversed);
        let mut encoder = d.create_command_encoder(&Default::default());
        g.draw(q, &mut encoder, view, proj);
        q.submit([encoder.finish()]);
        g
    };
    let other_view = look_at_mat4(Vec3::new(-3.0, 2.0, 3.5), Vec3::new(0.0, 0.5, 0.0), Vec3::Y);
    let (a, b) = (draw(host_view()), draw(other_view));
    let other_camera = CameraMatrices {
        view_from_world: other_view,
        ..camera
    };
    assert_eq!(effect.input_bindings_built(), 0);

    let (first, _) = run(&gpu, &mut effect, &camera, &host_inputs(&a)).unwrap();
    for _ in 0..3 {
        let (again, _) = run(&gpu, &mut effect, &camera, &host_inputs(&a)).unwrap();
        assert_eq!(again, first);
    }
    assert_eq!(effect.input_bindings_built(), 1, "same textures, rebound");

    // Other textures: bound anew, and the output is theirs, not the first
    // G-buffer's.
    let (from_b, _) = run(&gpu, &mut effect, &other_camera, &host_inputs(&b)).unwrap();
    assert_eq!(effect.input_bindings_built(), 2);
    let mut fresh = SsdoEffect::new(d, q, &env, &host_settings(), W, H).unwrap();
    let (want_b, _) = run(&gpu, &mut fresh, &other_camera, &host_inputs(&b)).unwrap();
    assert_eq!(from_b, want_b);
    assert!(relative_mean_difference(&first, &from_b) > 1e-2);

    // One input swapped (a point-light texture added) is a new set too.
    let light = d.create_texture(&wgpu::TextureDescriptor {
        label: Some("host light"),
        size: wgpu::Extent3d {
            width: W,
            height: H,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba16Float,
        usage: wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    });
    let lit = EffectInputs {
        light_diffuse: Some(&light),
        ..host_inputs(&b)
    };
    run(&gpu, &mut effect, &other_camera, &lit).unwrap();
    run(&gpu, &mut effect, &other_camera, &lit).unwrap();
    assert_eq!(effect.input_bindings_built(), 3);

    // A resize drops the bind groups; the next frame binds again.
    effect.resize(d, W, H).unwrap();
    run(&gpu, &mut effect, &other_camera, &lit).unwrap();
    assert_eq!(
        effect.input_bindings_built(),
        3,
        "a resize to the same size"
    );
    effect.resize(d, W / 2, H).unwrap();
    effect.resize(d, W, H).unwrap();
    let (back, _) = run(&gpu, &mut effect, &camera, &host_inputs(&a)).unwrap();
    assert_eq!(effect.input_bindings_built(), 4);
    assert_eq!(back, first);
}

#[test]
fn timing_names_the_passes_and_records_nothing_extra() {
    let gpu = gpu();
    let env = ssdo_scene::Environment::sky(ssdo_scene::SkyParams::default());
    let mut effect =
        SsdoEffect::new(&gpu.device, &gpu.queue, &env, &host_settings(), W, H).unwrap();
    let aspect = W as f32 / H as f32;
    let proj = directx::perspective_infinite_reverse(FOV, aspect, NEAR);
    let g = HostGBuffer::new(&gpu.device, W, H, DepthConvention::Reversed);
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    g.draw(&gpu.queue, &mut encoder, host_view(), proj);
    gpu.queue.submit([encoder.finish()]);
    let camera = CameraMatrices::new(host_view(), proj, DepthConvention::Reversed);

    let times = effect
        .time(
            &gpu.device,
            &gpu.queue,
            &camera,
            &host_inputs(&g),
            Timing::WallClock,
        )
        .unwrap();
    let names: Vec<_> = times.iter().map(|t| t.name).collect();
    assert_eq!(
        names,
        [
            "ssdo-direct",
            "blur-direct",
            "ssdo-indirect",
            "blur-indirect",
            "temporal"
        ]
    );
    assert!(times.iter().all(|t| t.ms > 0.0), "{times:?}");
    // Timestamps where the device has them; an error, not a wgpu panic,
    // where it does not.
    let stamped = effect.time(
        &gpu.device,
        &gpu.queue,
        &camera,
        &host_inputs(&g),
        Timing::Timestamps,
    );
    let has_timestamps = gpu
        .device
        .features()
        .contains(wgpu::Features::TIMESTAMP_QUERY);
    match stamped {
        Ok(times) => {
            assert!(has_timestamps);
            assert_eq!(times.iter().map(|t| t.name).collect::<Vec<_>>(), names);
        }
        Err(e) => {
            assert!(!has_timestamps);
            assert!(e.to_string().contains("TIMESTAMP_QUERY"), "{e}");
        }
    }
    // The timed frame is the same frame.
    let timed = rgb(&gpu, effect.outputs().direct.texture());
    let (recorded, _) = run(&gpu, &mut effect, &camera, &host_inputs(&g)).unwrap();
    assert_eq!(timed, recorded);
}

#[test]
fn bad_sizes_inputs_and_matrices_are_one_line_errors() {
    let gpu = gpu();
    let (d, q) = (&gpu.device, &gpu.queue);
    let env = ssdo_scene::Environment::uniform(Vec3::ONE);
    let s = common::without_far_field();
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
    // Settings built in code skip `Settings::set`: every range is checked.
    for (bad, named) in [
        (
            Settings {
                radius: f32::NAN,
                ..s
            },
            "radius",
        ),
        (
            Settings {
                thickness: 0.0,
                ..s
            },
            "thickness",
        ),
        (
            Settings {
                blur_normal: 1.0,
                ..s
            },
            "blur_normal",
        ),
    ] {
        one_line(
            SsdoEffect::new(d, q, &env, &bad, W, H).err().unwrap(),
            named,
        );
    }

    let mut effect = SsdoEffect::new(d, q, &env, &s, W, H).unwrap();
    let zero_radius = Settings { radius: 0.0, ..s };
    one_line(
        effect.set_settings(d, q, &zero_radius).unwrap_err(),
        "radius",
    );
    assert_eq!(
        effect.settings().radius,
        s.radius,
        "a rejected setting was kept"
    );
    one_line(effect.resize(d, 0, 0).unwrap_err(), "0x0");
    assert_eq!(effect.size(), (W, H));

    let small = FrameTargets::new(d, &FrameExtent::whole(32, 32), true);
    let right = FrameTargets::new(d, &FrameExtent::whole(W, H), true);
    let cam = matrices(&ssdo_scene::Camera::default());
    let fails = |effect: &mut SsdoEffect, camera: &CameraMatrices, inputs: &EffectInputs| {
        run(&gpu, effect, camera, inputs).err().unwrap()
    };
    one_line(
        fails(&mut effect, &cam, &inputs(&small)),
        "'depth': size 32x32 differs from the effect's 96x64",
    );
    let swapped = EffectInputs {
        normal: &right.gbuffer.depth.texture,
        ..inputs(&right)
    };
    one_line(
        fails(&mut effect, &cam, &swapped),
        "'normal': format Depth32Float",
    );
    let not_bindable = EffectInputs {
        albedo: &right.hdr.texture,
        ..inputs(&right)
    };
    one_line(
        fails(&mut effect, &cam, &not_bindable),
        "'albedo': needs TextureUsages::TEXTURE_BINDING",
    );
    let depth_as_layers = EffectInputs {
        layers: Some(LayerInputs {
            depths: &right.gbuffer.depth.texture,
            ..inputs(&right).layers.unwrap()
        }),
        ..inputs(&right)
    };
    one_line(
        fails(&mut effect, &cam, &depth_as_layers),
        "'layers.depths': format Depth32Float",
    );
    for displayed in [
        DisplayRect {
            x: 8,
            y: 0,
            width: W,
            height: H,
        },
        DisplayRect {
            x: 1,
            y: 2,
            width: 8,
            height: 8,
        },
        DisplayRect {
            x: 0,
            y: 0,
            width: 0,
            height: 8,
        },
    ] {
        let off = EffectInputs {
            displayed: Some(displayed),
            far_field: None,
            ..inputs(&right)
        };
        one_line(fails(&mut effect, &cam, &off), "'displayed'");
    }
    let camera = ssdo_scene::Camera::default();
    let blind = ssdo_scene::Camera {
        look_at: camera.position,
        ..camera
    };
    one_line(
        CameraMatrices::from_camera(&blind, W, H).unwrap_err(),
        "same point",
    );
    let nan = CameraMatrices {
        clip_from_view: Mat4::NAN,
        ..cam
    };
    one_line(
        fails(&mut effect, &nan, &inputs(&right)),
        "clip_from_view has a NaN",
    );
    let flat = CameraMatrices {
        clip_from_view: directx::orthographic(-1.0, 1.0, -1.0, 1.0, 0.1, 10.0),
        ..cam
    };
    one_line(
        fails(&mut effect, &flat, &inputs(&right)),
        "not a perspective projection",
    );
    // A failed frame leaves the effect usable.
    assert!(run(&gpu, &mut effect, &cam, &inputs(&right)).is_ok());

    // After a resize the same effect takes the other size.
    effect.resize(d, 32, 32).unwrap();
    let cam = CameraMatrices::from_camera(&camera, 32, 32).unwrap();
    assert!(run(&gpu, &mut effect, &cam, &inputs(&small)).is_ok());
}

#[test]
fn the_readme_shows_the_examples_per_frame_lines() {
    // The README's snippet compiles because it is the example's own code.
    let root = env!("CARGO_MANIFEST_DIR");
    let example = std::fs::read_to_string(format!("{root}/examples/embed.rs")).unwrap();
    let readme = std::fs::read_to_string(format!("{root}/../../README.md")).unwrap();
    let start = example.find("// [per-frame]\n").expect("start marker") + 15;
    let end = example.find("// [per-frame end]").expect("end marker");
    let block = &example[start..example[..end].rfind('\n').unwrap() + 1];
    let indent = block
        .lines()
        .map(|l| l.len() - l.trim_start().len())
        .min()
        .unwrap();
    let snippet: String = block
        .lines()
        .map(|l| format!("{}\n", &l[indent.min(l.len())..]))
        .collect();
    assert!(snippet.lines().count() >= 5, "{snippet}");
    assert!(
        readme.contains(&format!("```rust\n{snippet}```")),
        "README.md's embedding snippet differs from examples/embed.rs:\n{snippet}"
    );
}
