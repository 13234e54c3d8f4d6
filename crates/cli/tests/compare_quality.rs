//! `ssdo compare` against the CPU reference as measured facts: SSDO's
//! `direct` is closer to the reference than no occlusion on the bundled
//! scenes and closer than SSAO where the sky is bright on one side; the
//! rasteriser's `light` is the reference's wherever no shadow falls; the
//! JSON has every field docs/design.md section 4.4 names.
//!
//! Small images (64 x 48) and modest sample counts, so each test takes
//! seconds on lavapipe; lavapipe and the seeded reference are deterministic,
//! so the numbers are the same on every run.

mod common;

use common::TestDir;
use std::path::Path;
use std::process::Command;

use glam::Vec3;
use serde_json::Value;
use ssdo_reference::{ReferenceSettings, Tracer, Visibility};
use ssdo_render::{Gpu, Headless, Settings, Timing, View};
use ssdo_scene::Scene;

const W: u32 = 64;
const H: u32 = 48;

fn temp_dir(name: &str) -> TestDir {
    TestDir::new("compare", name)
}

/// Runs `ssdo compare SCENE` at W x H and returns its JSON.
fn compare(scene: &str, spp: u32, dir: &Path) -> Value {
    compare_with(scene, spp, dir, &[]).0
}

/// `ssdo compare SCENE` at W x H with more arguments: its JSON and what it
/// wrote to stderr.
fn compare_with(scene: &str, spp: u32, dir: &Path, extra: &[&str]) -> (Value, String) {
    let json = dir.join("compare.json");
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_ssdo"));
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        cmd.env("XDG_RUNTIME_DIR", std::env::temp_dir());
    }
    let out = cmd
        .args(["compare", scene, "--width"])
        .arg(W.to_string())
        .arg("--height")
        .arg(H.to_string())
        .arg("--spp")
        .arg(spp.to_string())
        .arg("--out-dir")
        .arg(dir)
        .arg("--json")
        .arg(&json)
        .arg("--cache-dir")
        .arg(dir.join("cache"))
        .args(extra)
        .current_dir(dir)
        .output()
        .expect("run ssdo");
    assert!(
        out.status.success(),
        "ssdo compare {scene}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&json).expect("compare wrote its JSON");
    (
        serde_json::from_str(&text).expect("the JSON parses"),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Every row's (method, term, FLIP, rel MAE).
fn rows(report: &Value) -> Vec<(String, String, f64, f64)> {
    let results = report["results"].as_array().expect("results is an array");
    results
        .iter()
        .map(|r| {
            (
                r["method"].to_string(),
                r["term"].to_string(),
                r["flip_mean"].as_f64().unwrap(),
                r["rel_mae"].as_f64().unwrap(),
            )
        })
        .collect()
}

/// The settings that turn off every part that sees beyond r, on the
/// command line.
const SCREEN_SPACE_ONLY: [&str; 8] = [
    "--set",
    "sun=off",
    "--set",
    "env_shadows=0",
    "--set",
    "far_bounce=0",
    "--set",
    "bounce_reach=1",
];

#[test]
fn a_near_comparison_measures_the_screen_space_part_alone() {
    let dir = temp_dir("near-screen-space");
    // The default scene has a sun and, by default, the far field on.
    let (plain, said) = compare_with("default", 16, &dir, &[]);
    assert!(
        said.contains("screen-space part alone")
            && ["sun = off", "env_shadows = 0", "far_bounce = 0"]
                .iter()
                .all(|k| said.contains(k)),
        "{said}"
    );
    let (explicit, _) = compare_with("default", 16, &dir, &SCREEN_SPACE_ONLY);
    assert_eq!(rows(&plain), rows(&explicit));
    // The command line keeps a part on, and is told what the reference
    // lacks.
    let (kept, said) = compare_with("default", 16, &dir, &["--set", "env_shadows=16"]);
    assert!(said.contains("env_shadows = 16 still adds"), "{said}");
    assert_ne!(rows(&plain), rows(&kept));
}

#[test]
fn the_far_field_lowers_finals_error_against_the_full_reference() {
    // The defaults' far-field shadows and bounce against the frame without
    // them (its bounce searching to 4 r, its best without the maps).
    let without = [
        "--set",
        "env_shadows=0",
        "--set",
        "far_bounce=0",
        "--set",
        "bounce_reach=4",
    ];
    for scene in ["default", "cornell"] {
        let dir = temp_dir(&format!("far-field-{scene}"));
        let full = ["--visibility", "full"];
        let (on, _) = compare_with(scene, 64, &dir, &full);
        let (off, _) = compare_with(scene, 64, &dir, &[&full[..], &without[..]].concat());
        let (on_flip, on_mae) = error(&on, "ssdo", "final");
        let (off_flip, off_mae) = error(&off, "ssdo", "final");
        eprintln!(
            "{scene}: ssdo final FLIP {off_flip:.4} -> {on_flip:.4}, rel MAE {off_mae:.4} -> {on_mae:.4}"
        );
        assert!(
            on_flip < 0.9 * off_flip && on_mae < 0.9 * off_mae,
            "{scene}: with the far field FLIP {on_flip:.4} rel MAE {on_mae:.4}, without {off_flip:.4} {off_mae:.4}"
        );
    }
}

/// The (flip_mean, rel_mae) of one method and term.
fn error(report: &Value, method: &str, term: &str) -> (f64, f64) {
    let row = report["results"]
        .as_array()
        .expect("results is an array")
        .iter()
        .find(|r| r["method"] == method && r["term"] == term)
        .unwrap_or_else(|| panic!("no row for {method} {term}"));
    (
        row["flip_mean"].as_f64().unwrap(),
        row["rel_mae"].as_f64().unwrap(),
    )
}

#[test]
fn compare_json_has_every_field() {
    let dir = temp_dir("json");
    let r = compare("cornell", 16, &dir);
    assert_eq!(r["scene"], "cornell");
    assert_eq!(r["size"], serde_json::json!([W, H]));
    assert_eq!(r["reference"]["spp"], 16);
    assert_eq!(r["reference"]["visibility"], "near");
    let results = r["results"].as_array().unwrap();
    // Every method and every term, once each.
    assert_eq!(results.len(), 12, "{results:?}");
    for method in ["ssdo", "ssao", "vb", "none"] {
        for term in ["direct", "indirect", "final"] {
            let n = results
                .iter()
                .filter(|x| x["method"] == method && x["term"] == term)
                .count();
            assert_eq!(n, 1, "{method} {term}");
        }
    }
    for row in results {
        for key in ["flip_mean", "rmse", "rel_mae"] {
            let v = row[key]
                .as_f64()
                .unwrap_or_else(|| panic!("{key} missing or not a number in {row}"));
            assert!(v.is_finite() && v >= 0.0, "{key} = {v} in {row}");
        }
        assert!(row["flip_mean"].as_f64().unwrap() <= 1.0, "{row}");
    }
    // The images are there too, and the grid.
    for f in [
        "grid.png",
        "reference-final.png",
        "ssdo-direct.png",
        "flip-ssao-final.png",
    ] {
        assert!(dir.join(f).is_file(), "{f} missing");
    }
}

#[test]
fn ssdo_direct_is_closer_to_the_reference_than_no_occlusion_on_the_bundled_scenes() {
    for scene in ["default", "cornell"] {
        let dir = temp_dir(&format!("none-{scene}"));
        let r = compare(scene, 64, &dir);
        let (ssdo_flip, ssdo_mae) = error(&r, "ssdo", "direct");
        let (none_flip, none_mae) = error(&r, "none", "direct");
        assert!(
            ssdo_flip < none_flip && ssdo_mae < none_mae,
            "{scene}: ssdo direct FLIP {ssdo_flip:.4} rel MAE {ssdo_mae:.4}, none {none_flip:.4} {none_mae:.4}"
        );
    }
}

/// A wall standing on a floor, seen from its sunlit side, under a sky whose
/// sun is low on that side: the directions the wall and floor hide from
/// each other are the dim ones (the sky away from the sun, the ground), so
/// occlusion should take away less light than its solid angle suggests.
const SIDE_LIT: &str = r#"
[camera]
position = [3.2, 1.6, 2.6]
look_at = [0.2, 0.5, -0.2]
fov_y_deg = 45.0

[environment]
sky = { sun_elevation_deg = 25.0, sun_azimuth_deg = 90.0, sun_strength = 1.0 }

[[objects]]
shape = "plane"
size = [10.0, 10.0]
albedo = [0.75, 0.75, 0.75]

[[objects]]
shape = "box"
size = [0.2, 2.0, 4.0]
translate = [0.0, 1.0, 0.0]
albedo = [0.75, 0.75, 0.75]
"#;

#[test]
fn ssdo_direct_is_closer_to_the_reference_than_ssao_under_a_sky_bright_on_one_side() {
    let dir = temp_dir("side");
    std::fs::write(dir.join("side.toml"), SIDE_LIT).unwrap();
    let r = compare("side.toml", 64, &dir);
    let (ssdo_flip, ssdo_mae) = error(&r, "ssdo", "direct");
    let (ssao_flip, ssao_mae) = error(&r, "ssao", "direct");
    assert!(
        ssdo_flip < ssao_flip && ssdo_mae < ssao_mae,
        "ssdo direct FLIP {ssdo_flip:.4} rel MAE {ssdo_mae:.4}, ssao {ssao_flip:.4} {ssao_mae:.4}"
    );
}

/// For each pixel: the primary hit's distance and shading normal, when
/// every light reaches the hit unblocked and above its surface (None
/// otherwise, and on the sky).
fn unshadowed_hits(scene: &Scene) -> Vec<Option<(f32, Vec3)>> {
    let tracer = Tracer::new(scene);
    let mut out = Vec::new();
    for y in 0..H {
        for x in 0..W {
            let (origin, dir, t_min) = ssdo_reference::primary_ray(&scene.camera, x, y, W, H);
            let Some(hit) = tracer.intersect(origin, dir, t_min, f32::INFINITY) else {
                out.push(None);
                continue;
            };
            let s = tracer.surface(&hit, dir);
            let lit = scene.lights.iter().all(|light| {
                let l = light.position - s.position;
                let (d, l) = (l.length(), l.normalize());
                // A light below the geometric surface is blocked by the
                // surface itself in the reference; the rasteriser only sees
                // the shading normal.
                l.dot(s.geometric_normal) > 0.0
                    && !tracer.occluded(tracer.offset_origin(&s, l), l, d)
            });
            out.push(lit.then_some((hit.t, s.shading_normal)));
        }
    }
    out
}

/// The rasteriser's G-buffer holds albedo and specular strength in 8 bits
/// (0.13 % off for a 0.75 albedo, several % of a dark channel) and normals
/// in 16-bit floats: a flat wall's normal is rounded the same way in every
/// pixel, and the shininess-32 lobe of the default material turns that into
/// 0.85 % too little light across the highlight on the default scene's back
/// wall (measured: mean 0.28 %, worst 1.07 %). So each pixel is held to
/// 1.5 % of its brightest channel (0.05 at least), and the mean over the
/// checked pixels to 0.5 %, which a wrong factor (π, an intensity, a
/// distance, a light colour) would exceed many times over.
const PIXEL_TOLERANCE: f32 = 1.5e-2;
const MEAN_TOLERANCE: f32 = 5e-3;

#[test]
fn reference_light_equals_the_rasterisers_light_where_no_shadow_falls() {
    let gpu = Gpu::headless().expect("a GPU adapter (lavapipe: WGPU_BACKEND=vulkan)");
    for name in ["default", "cornell"] {
        let scene = ssdo_scene::builtin::by_name(name).unwrap();
        let settings = Settings::for_scene(&scene).unwrap();
        let mut frame = Headless::new(&gpu, &scene, &settings, W, H).unwrap();
        frame.render(&gpu, &scene.camera, View::Light, Timing::Off);
        let raster = frame.read_hdr(&gpu);
        let reference = ssdo_reference::render(
            &scene,
            &ReferenceSettings {
                width: W,
                height: H,
                spp: 1,
                visibility: Visibility::Full,
                radius: settings.radius,
                environment_intensity: settings.environment_intensity,
                light_intensity: settings.light_intensity,
                seed: 1,
                ..ReferenceSettings::default()
            },
            &|_, _| {},
        )
        .unwrap();
        let hits = unshadowed_hits(&scene);
        // Away from depth edges and creases, where a pixel centre may fall
        // on either side in the two renderers.
        let interior = |x: u32, y: u32| -> bool {
            let Some((t, n)) = hits[(y * W + x) as usize] else {
                return false;
            };
            [(-1i32, 0i32), (1, 0), (0, -1), (0, 1)]
                .iter()
                .all(|(dx, dy)| {
                    let (nx, ny) = (x as i32 + dx, y as i32 + dy);
                    if nx < 0 || ny < 0 || nx >= W as i32 || ny >= H as i32 {
                        return false;
                    }
                    hits[(ny as u32 * W + nx as u32) as usize]
                        .is_some_and(|(tn, nn)| (tn - t).abs() < 0.05 * t && nn.dot(n) > 0.9)
                })
        };
        let (mut checked, mut sum, mut worst, mut brightest) = (0usize, 0.0f32, 0.0f32, 0.0f32);
        for y in 0..H {
            for x in 0..W {
                if !interior(x, y) {
                    continue;
                }
                let i = (y * W + x) as usize;
                let a = Vec3::from_slice(&raster[i][..3]);
                let b = Vec3::from(reference.light[i]);
                brightest = brightest.max(b.max_element());
                let relative = (a - b).abs().max_element() / b.max_element().max(0.05);
                assert!(
                    relative <= PIXEL_TOLERANCE,
                    "{name} pixel ({x}, {y}): raster light {a}, reference {b}"
                );
                worst = worst.max(relative);
                sum += relative;
                checked += 1;
            }
        }
        assert!(
            checked > (W * H / 5) as usize && brightest > 0.1,
            "{name}: only {checked} unshadowed pixels checked (brightest {brightest})"
        );
        let mean = sum / checked as f32;
        eprintln!(
            "{name}: {checked} unshadowed pixels, relative difference mean {mean:.2e}, worst {worst:.2e}"
        );
        assert!(
            mean <= MEAN_TOLERANCE,
            "{name}: mean relative difference {mean}"
        );
    }
}
