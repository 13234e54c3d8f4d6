//! The composite's layer views (depth2, depth-back, normal2), drawn by a
//! pipeline of their own: each still shows what the layer targets hold,
//! checked against those targets read back, and the other views still come
//! from their own targets.

mod common;

use common::*;
use glam::Vec3;
use ssdo_render::{Settings, View};

fn two_layers() -> Settings {
    Settings {
        layers: 2,
        samples: 8,
        ..common::without_far_field()
    }
}

/// The view-space distance of a depth-buffer value, 0 where it is the clear
/// value (the shader's `layer_distance`).
fn distance(f: &Frame, depth: f32) -> f32 {
    if depth == f.uniforms.clear_depth {
        0.0
    } else {
        f.uniforms.depth_b / (depth + f.uniforms.depth_a)
    }
}

/// Asserts the composite's linear output matches `expected` at every pixel,
/// and that enough pixels are non-zero for the comparison to mean something.
fn assert_view(f: &Frame, name: &str, expected: impl Fn(usize) -> Vec3) {
    let mut shown = 0;
    for i in 0..f.view.len() {
        let e = expected(i);
        let got = f.view[i];
        assert!(
            (got - e).abs().max_element() <= 1e-4 * e.abs().max_element().max(1.0),
            "{name}: pixel {i} shows {got}, the targets say {e}"
        );
        shown += (e != Vec3::ZERO) as usize;
    }
    assert!(
        shown > f.view.len() / 8,
        "{name}: only {shown} of {} pixels non-zero",
        f.view.len()
    );
}

#[test]
fn each_layer_view_shows_its_layer_target() {
    let gpu = gpu();
    let s = ssdo_scene::builtin::default_scene();
    let (w, h) = (96, 64);

    let f = render(&gpu, &s, &two_layers(), w, h, View::Depth2);
    let l = f.layers.as_ref().unwrap();
    assert_view(&f, "depth2", |i| {
        if f.has_geometry(i) {
            Vec3::splat(distance(&f, l.depth2[i]))
        } else {
            Vec3::ZERO
        }
    });
    // The display: near white, the far end black, then sRGB-encoded.
    for (i, v) in f.view.iter().enumerate() {
        let g = if v.x > 0.0 {
            (1.0 - v.x / f.uniforms.max_depth).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let byte = f.display[4 * i];
        assert!(
            (byte as f32 - g * 255.0).abs() <= 1.0,
            "depth2 display: pixel {i} is {byte}, expected {}",
            g * 255.0
        );
    }

    let f = render(&gpu, &s, &two_layers(), w, h, View::DepthBack);
    let l = f.layers.as_ref().unwrap();
    assert_view(&f, "depth-back", |i| {
        if f.has_geometry(i) {
            Vec3::splat(distance(&f, l.back_depth[i]))
        } else {
            Vec3::ZERO
        }
    });

    let f = render(&gpu, &s, &two_layers(), w, h, View::Normal2);
    let l = f.layers.as_ref().unwrap();
    assert_view(&f, "normal2", |i| {
        // Layer 2's own normal (full resolution, not its sender's), empty
        // where there is no layer 2.
        if f.has_geometry(i) && l.depth2[i] != f.uniforms.clear_depth {
            l.surface_normal2[i]
        } else {
            Vec3::ZERO
        }
    });
}

#[test]
fn the_other_views_still_show_their_targets() {
    let gpu = gpu();
    let s = ssdo_scene::builtin::default_scene();
    let (w, h) = (96, 64);
    for settings in [common::without_far_field(), two_layers()] {
        let f = render(&gpu, &s, &settings, w, h, View::Depth);
        assert_view(&f, "depth", |i| Vec3::splat(distance(&f, f.depth[i])));
        let f = render(&gpu, &s, &settings, w, h, View::Normal);
        assert_view(&f, "normal", |i| {
            if f.has_geometry(i) {
                f.normal[i]
            } else {
                Vec3::ZERO
            }
        });
        let f = render(&gpu, &s, &settings, w, h, View::Light);
        assert_view(&f, "light", |i| {
            if f.has_geometry(i) {
                f.light[i]
            } else {
                Vec3::ZERO
            }
        });
    }
}
