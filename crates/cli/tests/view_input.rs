//! The viewer's input handling without a window: orbit and fly maths, key
//! bindings, quality presets and slider ranges. The modules are compiled
//! straight from the viewer's sources.

#![allow(dead_code)]

#[path = "../src/view/camera_control.rs"]
mod camera_control;
#[path = "../src/view/input.rs"]
mod input;
#[path = "../src/view/tuning.rs"]
mod tuning;

use camera_control::{CameraControl, FAST, FLY_SPEED, FlyInput, Mode, ZOOM_PER_STEP};
use glam::Vec3;
use input::{Action, LightMove, Mods, action_for_key, fly_input, is_fly_key};
use ssdo_render::settings::table::Kind;
use ssdo_render::settings::{PARAMS, param};
use ssdo_render::{Lookup, Method, Resolution, Settings};
use ssdo_scene::Camera;
use winit::keyboard::KeyCode;

fn home() -> Camera {
    Camera {
        position: Vec3::new(0.6, 2.4, 5.6),
        look_at: Vec3::new(-0.2, 0.6, -0.6),
        up: Vec3::Y,
        fov_y_deg: 45.0,
        near: 0.05,
    }
}

fn control() -> CameraControl {
    CameraControl::new(home(), 10.0)
}

fn close(a: Vec3, b: Vec3, tol: f32) -> bool {
    (a - b).length() <= tol
}

#[test]
fn the_control_starts_at_the_scene_camera() {
    let c = control();
    assert_eq!(c.camera(), home());
    assert_eq!(c.mode, Mode::Orbit);
}

#[test]
fn rotating_keeps_the_distance_to_the_target_and_the_target() {
    let mut c = control();
    let d = c.distance();
    let target = c.target;
    for (dx, dy) in [(40.0, 0.0), (0.0, 25.0), (-300.0, -80.0), (1000.0, 1000.0)] {
        let before = c.eye;
        c.rotate(dx, dy);
        assert!((c.distance() - d).abs() < 1e-4 * d, "distance changed");
        assert_eq!(c.target, target);
        assert!(!close(c.eye, before, 1e-4), "the eye did not move");
        c.camera().validate().unwrap();
    }
}

#[test]
fn rotating_right_moves_the_eye_left_and_dragging_down_raises_it() {
    let mut c = control();
    let (right, _) = c.view_axes();
    let e0 = c.eye;
    c.rotate(20.0, 0.0);
    assert!((c.eye - e0).dot(right) < 0.0);
    let y0 = c.eye.y;
    c.rotate(0.0, 20.0);
    assert!(c.eye.y > y0);
}

#[test]
fn rotating_stops_short_of_the_poles() {
    let mut c = control();
    for _ in 0..100 {
        c.rotate(0.0, 500.0);
    }
    let up = (c.eye - c.target).normalize();
    assert!(up.dot(Vec3::Y) < 1.0 - 1e-5 && up.dot(Vec3::Y) > 0.99);
    for _ in 0..100 {
        c.rotate(0.0, -500.0);
    }
    let down = (c.eye - c.target).normalize();
    assert!(down.dot(Vec3::Y) > -1.0 + 1e-5 && down.dot(Vec3::Y) < -0.99);
    c.camera().validate().unwrap();
    let (r, u, b) = c.camera().basis();
    assert!(r.is_finite() && u.is_finite() && b.is_finite());
}

#[test]
fn zooming_scales_the_distance_along_the_view_direction() {
    let mut c = control();
    let d = c.distance();
    let forward = c.forward();
    c.zoom(1.0);
    assert!((c.distance() - d * ZOOM_PER_STEP).abs() < 1e-4);
    c.zoom(3.0);
    assert!((c.distance() - d * ZOOM_PER_STEP.powi(4)).abs() < 1e-4);
    c.zoom(-4.0);
    assert!((c.distance() - d).abs() < 1e-4);
    assert!(close(c.forward(), forward, 1e-5), "zoom turned the view");
    assert_eq!(c.target, home().look_at);
    // Never through the target, however far.
    c.zoom(1000.0);
    assert!(c.distance() > 0.0);
    c.camera().validate().unwrap();
}

#[test]
fn panning_moves_target_and_eye_together() {
    let mut c = control();
    let (right, up) = c.view_axes();
    let (e0, t0) = (c.eye, c.target);
    c.pan(30.0, -12.0, 480.0);
    let de = c.eye - e0;
    assert!(close(c.target - t0, de, 1e-5));
    assert!(de.length() > 0.0);
    // The scene follows the cursor: moving the mouse right moves the camera left.
    assert!(de.dot(right) < 0.0);
    assert!(de.dot(up) < 0.0);
    // A drag across the full height moves by the view's height at the target.
    let mut c = control();
    let d = c.distance();
    c.pan(0.0, 480.0, 480.0);
    let expect = 2.0 * d * (45f32.to_radians() * 0.5).tan();
    assert!(((c.target - t0).length() - expect).abs() < 1e-3 * expect);
}

#[test]
fn reset_restores_the_scene_camera() {
    let mut c = control();
    c.rotate(100.0, 50.0);
    c.zoom(3.0);
    c.pan(10.0, 10.0, 100.0);
    c.toggle_mode();
    c.look(30.0, 10.0);
    c.fly(
        FlyInput {
            forward: 1.0,
            ..Default::default()
        },
        0.5,
    );
    assert_ne!(c.camera(), home());
    c.reset();
    assert_eq!(c.camera(), home());
}

#[test]
fn fly_keys_move_along_the_view_axes() {
    let mut c = control();
    c.toggle_mode();
    assert_eq!(c.mode, Mode::Fly);
    let speed = FLY_SPEED * c.scene_size();
    let (right, _) = c.view_axes();
    let forward = c.forward();
    let held = |keys: &[KeyCode], shift: bool| fly_input(Mode::Fly, keys, shift);

    let cases: [(&[KeyCode], Vec3); 6] = [
        (&[KeyCode::KeyW], forward),
        (&[KeyCode::KeyS], -forward),
        (&[KeyCode::KeyD], right),
        (&[KeyCode::KeyA], -right),
        (&[KeyCode::KeyE], Vec3::Y),
        (&[KeyCode::KeyQ], -Vec3::Y),
    ];
    for (keys, dir) in cases {
        let (e0, t0) = (c.eye, c.target);
        assert!(c.fly(held(keys, false), 0.1));
        assert!(close(c.eye - e0, dir * speed * 0.1, 1e-4), "{keys:?}");
        assert!(close(c.target - t0, dir * speed * 0.1, 1e-4), "{keys:?}");
    }
    // Shift is faster.
    let e0 = c.eye;
    c.fly(held(&[KeyCode::KeyW], true), 0.1);
    assert!(((c.eye - e0).length() - speed * FAST * 0.1).abs() < 1e-4);
    // Opposite keys cancel; nothing held moves nothing.
    let e0 = c.eye;
    assert!(!c.fly(held(&[KeyCode::KeyW, KeyCode::KeyS], false), 0.1));
    assert!(!c.fly(held(&[], false), 0.1));
    assert_eq!(c.eye, e0);
    // In orbit mode the fly keys do nothing.
    assert!(fly_input(Mode::Orbit, &[KeyCode::KeyW], false).is_idle());
}

#[test]
fn fly_look_turns_the_view_about_the_eye() {
    let mut c = control();
    c.toggle_mode();
    let (e0, d) = (c.eye, c.distance());
    let f0 = c.forward();
    c.look(50.0, 0.0);
    assert_eq!(c.eye, e0);
    assert!((c.distance() - d).abs() < 1e-4);
    let (right0, _) = CameraControl::new(home(), 10.0).view_axes();
    assert!((c.forward() - f0).dot(right0) > 0.0, "looking right");
    let y0 = c.forward().y;
    c.look(0.0, 40.0);
    assert!(c.forward().y < y0, "dragging down looks down");
}

#[test]
fn keys_map_to_their_actions() {
    let none = Mods::default();
    let shift = Mods {
        shift: true,
        ..none
    };
    let ctrl = Mods { ctrl: true, ..none };
    assert_eq!(action_for_key(KeyCode::KeyF, none), Some(Action::ToggleFly));
    assert_eq!(
        action_for_key(KeyCode::KeyR, none),
        Some(Action::ResetCamera)
    );
    assert_eq!(
        action_for_key(KeyCode::KeyH, none),
        Some(Action::ToggleHelp)
    );
    assert_eq!(action_for_key(KeyCode::F1, none), Some(Action::ToggleHelp));
    assert_eq!(action_for_key(KeyCode::F12, none), Some(Action::Screenshot));
    assert_eq!(
        action_for_key(KeyCode::Tab, none),
        Some(Action::TogglePanel)
    );
    assert_eq!(
        action_for_key(KeyCode::KeyM, none),
        Some(Action::NextMethod)
    );
    assert_eq!(action_for_key(KeyCode::KeyV, none), Some(Action::NextView));
    assert_eq!(
        action_for_key(KeyCode::KeyV, shift),
        Some(Action::PreviousView)
    );
    assert_eq!(
        action_for_key(KeyCode::KeyY, none),
        Some(Action::ToggleVsync)
    );
    assert_eq!(action_for_key(KeyCode::Escape, none), Some(Action::Escape));
    assert_eq!(action_for_key(KeyCode::KeyQ, ctrl), Some(Action::Quit));
    let mv = |right: f32, forward: f32, up: f32, fast: bool| {
        Some(Action::MoveLight(LightMove { right, forward, up }, fast))
    };
    assert_eq!(
        action_for_key(KeyCode::ArrowLeft, none),
        mv(-1.0, 0.0, 0.0, false)
    );
    assert_eq!(
        action_for_key(KeyCode::ArrowRight, none),
        mv(1.0, 0.0, 0.0, false)
    );
    assert_eq!(
        action_for_key(KeyCode::ArrowUp, none),
        mv(0.0, 1.0, 0.0, false)
    );
    assert_eq!(
        action_for_key(KeyCode::ArrowDown, shift),
        mv(0.0, -1.0, 0.0, true)
    );
    assert_eq!(
        action_for_key(KeyCode::PageUp, none),
        mv(0.0, 0.0, 1.0, false)
    );
    assert_eq!(
        action_for_key(KeyCode::PageDown, none),
        mv(0.0, 0.0, -1.0, false)
    );
    // Movement keys are read while held, not as actions.
    for k in [
        KeyCode::KeyW,
        KeyCode::KeyA,
        KeyCode::KeyS,
        KeyCode::KeyD,
        KeyCode::KeyQ,
        KeyCode::KeyE,
    ] {
        assert!(is_fly_key(k));
        assert_eq!(action_for_key(k, none), None, "{k:?}");
    }
    assert!(!is_fly_key(KeyCode::KeyF));
    assert_eq!(action_for_key(KeyCode::KeyZ, none), None);
}

#[test]
fn the_help_lists_every_bound_key() {
    let text: String = input::HELP
        .iter()
        .map(|(k, v)| format!("{k} {v}\n"))
        .collect();
    for needle in [
        "F12",
        "F1",
        "Tab",
        "PageUp",
        "PageDown",
        "arrow",
        "W A S D",
        "Q / E",
        "R",
        "F",
        "M",
        "V",
        "Y",
        "Esc",
        "ctrl + Q",
        "wheel",
        "middle drag",
        "shift + left drag",
        "drop",
    ] {
        assert!(text.contains(needle), "help does not mention {needle}");
    }
}

#[test]
fn the_help_text_has_a_line_per_binding() {
    let text = input::help_text();
    assert_eq!(text.lines().count(), input::HELP.len() + 1);
    assert!(text.contains("F12") && text.contains("PageUp / PageDown"));
}

#[test]
fn presets_set_the_sample_count() {
    let names: Vec<_> = tuning::PRESETS
        .iter()
        .map(|p| (p.name, p.samples))
        .collect();
    assert_eq!(
        names,
        [("Low", 8), ("Medium", 16), ("High", 32), ("Ultra", 64)]
    );
    let mut s = Settings::default();
    for p in tuning::PRESETS {
        p.apply(&mut s);
        assert_eq!(s.samples, p.samples);
        assert_eq!(tuning::Preset::matching(&s), Some(p));
        // Every preset is a valid setting.
        Settings::default()
            .set("samples", &p.samples.to_string())
            .unwrap();
    }
    s.samples = 12;
    assert_eq!(tuning::Preset::matching(&s), None);
}

#[test]
fn every_numeric_setting_has_a_slider_inside_its_valid_range() {
    let mut numeric = 0;
    for p in PARAMS {
        let key = p.key;
        let Some(s) = tuning::slider_for(key) else {
            assert!(!p.kind.is_numeric(), "no slider for {key}");
            assert!(tuning::field(&mut Settings::default(), key).is_none());
            continue;
        };
        numeric += 1;
        assert!(p.kind.is_numeric(), "{key} is not numeric but has a slider");
        assert!(s.min < s.max, "{key}");
        for v in [s.min, s.max, (s.min + s.max) * 0.5] {
            let text = match p.kind {
                Kind::Whole => (v.round() as u32).to_string(),
                _ => v.to_string(),
            };
            let mut settings = Settings::default();
            settings
                .set(key, &text)
                .unwrap_or_else(|e| panic!("slider value out of range: {e}"));
            if p.kind == Kind::Float {
                assert_eq!(*tuning::field(&mut settings, key).unwrap(), v);
            }
        }
    }
    assert!(numeric > 0);
    // The sky's slider edits no setting, inside what the sky accepts.
    let sun = tuning::slider_for("sun_elevation_deg").unwrap();
    assert!(tuning::field(&mut Settings::default(), sun.key).is_none());
    for v in [sun.min, sun.max] {
        let sky = ssdo_scene::SkyParams {
            sun_elevation_deg: v,
            ..Default::default()
        };
        sky.validate().unwrap();
    }
    assert_eq!(tuning::sliders().count(), numeric + 1);
    assert!(tuning::slider_for("radiuss").is_none());
}

#[test]
fn the_occlusion_section_holds_every_setting_not_shown_apart_and_resets_only_those() {
    for key in tuning::SHOWN_APART {
        assert!(param(key).is_ok(), "{key} is shown apart but not a setting");
    }
    let listed: Vec<&str> = tuning::estimator_params().map(|p| p.key).collect();
    assert_eq!(listed.len() + tuning::SHOWN_APART.len(), PARAMS.len());
    for key in ["radius", "bias", "blur", "lookup", "indirect_resolution"] {
        assert!(listed.contains(&key), "{key}");
    }
    let moved = Settings {
        method: Method::Ssao,
        samples: 64,
        radius: 2.0,
        bias: 0.1,
        blur: false,
        lookup: Lookup::Map,
        indirect_resolution: Resolution::Full,
        environment_intensity: 3.0,
        light_intensity: 4.0,
        exposure: 1.5,
        ..Settings::default()
    };
    let mut s = moved;
    tuning::reset_estimator_params(&mut s);
    assert_eq!(
        s,
        Settings {
            method: Method::Ssao,
            samples: 64,
            environment_intensity: 3.0,
            light_intensity: 4.0,
            exposure: 1.5,
            ..Settings::default()
        }
    );
    assert_eq!(
        tuning::label(param("indirect_resolution").unwrap()),
        "indirect resolution"
    );
    assert_eq!(
        tuning::label(param("radius").unwrap()),
        "radius r (world units)"
    );
}

#[test]
fn number_keys_select_views_directly_and_v_still_cycles() {
    let none = Mods::default();
    let shift = Mods {
        shift: true,
        ..none
    };
    let digits = [
        KeyCode::Digit1,
        KeyCode::Digit2,
        KeyCode::Digit3,
        KeyCode::Digit4,
        KeyCode::Digit5,
        KeyCode::Digit6,
        KeyCode::Digit7,
        KeyCode::Digit8,
        KeyCode::Digit9,
        KeyCode::Digit0,
    ];
    for (key, view) in digits.into_iter().zip(ssdo_render::View::ALL) {
        assert_eq!(
            action_for_key(key, none),
            Some(Action::SelectView(view)),
            "{key:?}"
        );
    }
    assert_eq!(
        action_for_key(KeyCode::Digit0, none),
        Some(Action::SelectView(ssdo_render::View::Ambient))
    );
    assert_eq!(action_for_key(KeyCode::KeyV, none), Some(Action::NextView));
    assert_eq!(
        action_for_key(KeyCode::KeyV, shift),
        Some(Action::PreviousView)
    );
    let text = input::help_text();
    assert!(text.contains("1 ... 9, 0"), "{text}");
}
