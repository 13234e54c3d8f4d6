//! "Save scene…" of the viewer: the written file loads back with
//! `Scene::load` and holds the viewer's camera, environment, lights and
//! settings, with the original objects. Compiled from the viewer's sources.

#![allow(dead_code)]

mod common;

#[path = "../src/view/save.rs"]
mod save;

use common::TestDir;
use std::path::{Path, PathBuf};

use glam::Vec3;
use save::{EnvChoice, SaveInput, SceneSource, relative_to, scene_toml};
use ssdo_render::settings::PARAMS;
use ssdo_render::settings::table::{Kind, Value};
use ssdo_render::{Method, Settings};
use ssdo_scene::{Camera, DirectionalLight, PointLight, Scene, SkyParams};

fn temp_dir(name: &str) -> TestDir {
    TestDir::new("save", name)
}

const ORIGINAL: &str = r#"
[camera]
position = [0.0, 1.5, 4.0]
look_at = [0.0, 0.5, 0.0]

[environment]
uniform = [1.0, 0.9, 0.8]
intensity = 2.0

[[lights]]
type = "point"
position = [2.0, 3.0, 2.0]
intensity = 10.0

[[objects]]
shape = "plane"
size = [10.0, 10.0]
albedo = [0.8, 0.8, 0.8]

[[objects]]
shape = "box"
name = "crate"
size = [1.0, 2.0, 1.0]
translate = [0.0, 1.0, 0.0]
rotate_deg = [0.0, 30.0, 0.0]
specular = 0.2

[[objects]]
shape = "sphere"
radius = 0.5
segments = 24
scale = [1.0, 2.0, 1.0]
translate = [2.0, 1.0, 0.0]

[ssdo]
samples = 8
"#;

/// `p` with `..` and `.` resolved lexically.
fn normalised(p: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in p.components() {
        match c {
            std::path::Component::ParentDir => {
                out.pop();
            }
            std::path::Component::CurDir => {}
            c => out.push(c),
        }
    }
    out
}

fn tuned_settings() -> Settings {
    Settings {
        method: Method::Ssao,
        samples: 32,
        radius: 0.75,
        thickness: 2.5,
        bounce: 1.5,
        distance_clamp: 0.2,
        blur_depth: 0.03,
        blur_normal: 0.7,
        blur: false,
        indirect: false,
        environment_intensity: 1.7,
        light_intensity: 3.0,
        exposure: -0.5,
        lookup: ssdo_render::Lookup::Cube,
        indirect_resolution: ssdo_render::Resolution::Full,
        ..Settings::default()
    }
}

#[test]
fn a_saved_scene_file_loads_back_with_the_viewers_state_and_its_objects() {
    let src_dir = temp_dir("src");
    let out_dir = temp_dir("out");
    let original = src_dir.join("room.toml");
    std::fs::write(&original, ORIGINAL).unwrap();
    let before = Scene::load(original.to_str().unwrap()).unwrap();

    let camera = Camera {
        position: Vec3::new(3.0, 2.0, 1.0),
        look_at: Vec3::new(0.1, 0.2, 0.3),
        up: Vec3::Y,
        fov_y_deg: 50.0,
        near: 0.02,
    };
    let lights = [
        PointLight::new(Vec3::new(-1.0, 4.0, 0.5), Vec3::new(1.0, 0.5, 0.25), 7.0),
        PointLight {
            radius: 0.25,
            shadows: false,
            ..PointLight::new(Vec3::new(2.0, 1.0, 0.0), Vec3::ONE, 3.0)
        },
    ];
    let suns = [DirectionalLight {
        angle_deg: 2.5,
        shadows: false,
        ..DirectionalLight::new(Vec3::new(0.3, -1.0, 0.2), Vec3::new(1.0, 0.9, 0.8), 2.0)
    }];
    let sky = SkyParams {
        sun_elevation_deg: 12.5,
        sun_azimuth_deg: 200.0,
        sun_strength: 1.5,
    };
    let settings = tuned_settings();
    let source = SceneSource::of(original.to_str().unwrap());
    assert_eq!(source, SceneSource::File(original.clone()));
    let env = EnvChoice::Sky(sky);
    let input = SaveInput {
        camera,
        environment: &env,
        lights: &lights,
        directional_lights: &suns,
        settings: &settings,
        source: &source,
    };
    let target = out_dir.join("saved.toml");
    let text = scene_toml(&input, &target).unwrap();
    std::fs::write(&target, &text).unwrap();

    let after = Scene::load(target.to_str().unwrap()).unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert_eq!(after.camera, camera);
    assert_eq!(after.lights, lights);
    assert_eq!(after.directional_lights, suns);
    assert_eq!(after.environment.sky, Some(sky));
    assert_eq!(after.environment.intensity, settings.environment_intensity);
    assert_eq!(Settings::for_scene(&after).unwrap(), settings, "{text}");
    // The objects are those of the original file.
    assert_eq!(after.objects.len(), before.objects.len());
    for (a, b) in after.objects.iter().zip(&before.objects) {
        assert_eq!(a.name, b.name);
        assert_eq!(a.material.albedo, b.material.albedo);
        assert_eq!(a.material.specular, b.material.specular);
        assert_eq!(a.mesh.triangle_count(), b.mesh.triangle_count());
        let (ba, bb) = (a.mesh.bounds(), b.mesh.bounds());
        assert!((ba.min - bb.min).length() < 1e-5 && (ba.max - bb.max).length() < 1e-5);
    }

    // Uniform and file environments are written too.
    for env in [
        EnvChoice::Uniform(Vec3::new(0.5, 0.25, 2.0)),
        EnvChoice::File(src_dir.join("sky.hdr")),
    ] {
        let input = SaveInput {
            environment: &env,
            ..input
        };
        let text = scene_toml(&input, &target).unwrap();
        let doc: toml::Table = toml::from_str(&text).unwrap();
        let e = doc["environment"].as_table().unwrap();
        match &env {
            EnvChoice::Uniform(_) => {
                std::fs::write(&target, &text).unwrap();
                let s = Scene::load(target.to_str().unwrap()).unwrap();
                assert_eq!(
                    s.environment.source,
                    ssdo_scene::EnvironmentSource::Uniform(Vec3::new(0.5, 0.25, 2.0))
                );
            }
            EnvChoice::File(f) => {
                let written = Path::new(e["file"].as_str().unwrap());
                assert!(written.is_relative(), "{text}");
                assert_eq!(normalised(&out_dir.join(written)), *f);
            }
            EnvChoice::Sky(_) => unreachable!(),
        }
    }
}

#[test]
fn relative_object_paths_are_re_anchored_at_the_new_file() {
    let src_dir = temp_dir("paths");
    std::fs::create_dir_all(src_dir.join("meshes")).unwrap();
    let original = src_dir.join("scene.toml");
    std::fs::write(
        &original,
        "[[objects]]\nshape = \"mesh\"\npath = \"meshes/bunny.obj\"\nalbedo = [0.5, 0.5, 0.5]\n\n\
         [[objects]]\nshape = \"mesh\"\npath = \"/abs/teapot.obj\"\n",
    )
    .unwrap();
    let out_dir = src_dir.join("out").join("deeper");
    std::fs::create_dir_all(&out_dir).unwrap();
    let settings = Settings::default();
    let source = SceneSource::File(original.clone());
    let env = EnvChoice::Uniform(Vec3::ONE);
    let input = SaveInput {
        camera: Camera::default(),
        environment: &env,
        lights: &[],
        directional_lights: &[],
        settings: &settings,
        source: &source,
    };
    let text = scene_toml(&input, &out_dir.join("s.toml")).unwrap();
    let doc: toml::Table = toml::from_str(&text).unwrap();
    let objects = doc["objects"].as_array().unwrap();
    assert_eq!(objects.len(), 2);
    assert_eq!(objects[0]["path"].as_str(), Some("../../meshes/bunny.obj"));
    assert_eq!(objects[0]["albedo"].as_array().unwrap().len(), 3);
    let teapot = Path::new(objects[1]["path"].as_str().unwrap());
    assert_eq!(
        normalised(&out_dir.join(teapot)),
        Path::new("/abs/teapot.obj")
    );
    // Saved next to the original, paths stay as they were.
    let text = scene_toml(&input, &src_dir.join("copy.toml")).unwrap();
    let doc: toml::Table = toml::from_str(&text).unwrap();
    assert_eq!(doc["objects"][0]["path"].as_str(), Some("meshes/bunny.obj"));
}

#[test]
fn built_in_scenes_are_saved_as_the_primitives_they_are_made_of() {
    let dir = temp_dir("builtin");
    for name in ssdo_scene::builtin::NAMES {
        let builtin = Scene::load(name).unwrap();
        let settings = Settings::for_scene(&builtin).unwrap();
        let source = SceneSource::of(name);
        assert_eq!(source, SceneSource::Builtin(name.into()));
        assert_eq!(source.unsavable(), None);
        let env = EnvChoice::Sky(SkyParams::default());
        let input = SaveInput {
            camera: builtin.camera,
            environment: &env,
            lights: &builtin.lights,
            directional_lights: &builtin.directional_lights,
            settings: &settings,
            source: &source,
        };
        let target = dir.join(format!("{name}.toml"));
        let text = scene_toml(&input, &target).unwrap();
        std::fs::write(&target, &text).unwrap();
        let saved = Scene::load(target.to_str().unwrap()).unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(saved.camera, builtin.camera);
        assert_eq!(saved.lights, builtin.lights);
        save::same_objects(&saved.objects, &builtin.objects, 1e-5).unwrap();
        // Vertex for vertex, once degenerate triangles are dropped.
        for (a, b) in saved.objects.iter().zip(&builtin.objects) {
            assert_eq!(a.name, b.name);
            let (ma, mb) = (a.mesh.clone().sanitized().0, b.mesh.clone().sanitized().0);
            assert_eq!(ma.indices, mb.indices, "{name}: {}", a.name);
            for (p, q) in ma.positions.iter().zip(&mb.positions) {
                assert!((*p - *q).length() < 1e-5, "{name}: {}: {p} vs {q}", a.name);
            }
        }
    }
    // A name without a file form is refused with the reason.
    let source = SceneSource::Builtin("elsewhere".into());
    let settings = Settings::default();
    let env = EnvChoice::Uniform(Vec3::ONE);
    let input = SaveInput {
        camera: Camera::default(),
        environment: &env,
        lights: &[],
        directional_lights: &[],
        settings: &settings,
        source: &source,
    };
    let e = scene_toml(&input, Path::new("x.toml")).unwrap_err();
    assert!(e.contains("cannot be saved"), "{e}");
}

#[test]
fn a_changed_object_is_caught_before_saving() {
    let a = Scene::load("default").unwrap();
    let mut b = a.clone();
    save::same_objects(&a.objects, &b.objects, 1e-5).unwrap();
    b.objects[3].material.albedo = Vec3::ONE;
    assert!(save::same_objects(&a.objects, &b.objects, 1e-5).is_err());
    let mut c = a.clone();
    c.objects.pop();
    assert!(save::same_objects(&a.objects, &c.objects, 1e-5).is_err());
    let mut d = a.clone();
    d.objects[0].mesh = d.objects[0]
        .mesh
        .transformed(glam::Mat4::from_translation(Vec3::X));
    assert!(save::same_objects(&a.objects, &d.objects, 1e-5).is_err());
}

#[test]
fn a_mesh_file_is_saved_framed_as_opening_it_frames_it() {
    let dir = temp_dir("mesh");
    let mesh = dir.join("tri.obj");
    std::fs::write(
        &mesh,
        "v 0 0 0\nv 4 0 0\nv 0 3 1\nv 4 3 1\nf 1 2 3\nf 2 4 3\n",
    )
    .unwrap();
    let spec = mesh.to_str().unwrap();
    let opened = match Scene::load(spec) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("note: skipped, this build cannot load meshes: {e}");
            return;
        }
    };
    let settings = Settings::default();
    let source = SceneSource::of(spec);
    assert_eq!(source, SceneSource::Mesh(mesh.clone()));
    let env = EnvChoice::Sky(SkyParams::default());
    let input = SaveInput {
        camera: opened.camera,
        environment: &env,
        lights: &opened.lights,
        directional_lights: &opened.directional_lights,
        settings: &settings,
        source: &source,
    };
    let target = dir.join("framed.toml");
    std::fs::write(&target, scene_toml(&input, &target).unwrap()).unwrap();
    let saved = Scene::load(target.to_str().unwrap()).unwrap();
    assert_eq!(saved.objects.len(), opened.objects.len());
    let (a, b) = (saved.bounds(), opened.bounds());
    assert!((a.min - b.min).length() < 1e-4 && (a.max - b.max).length() < 1e-4);
    for (x, y) in saved.objects.iter().zip(&opened.objects) {
        let (a, b) = (x.mesh.bounds(), y.mesh.bounds());
        assert!((a.min - b.min).length() < 1e-4 && (a.max - b.max).length() < 1e-4);
    }
}

#[test]
fn relative_paths_between_folders() {
    let r = |p: &str, d: &str| relative_to(Path::new(p), Path::new(d)).unwrap();
    assert_eq!(r("/a/b/c.obj", "/a/b"), PathBuf::from("c.obj"));
    assert_eq!(r("/a/b/c.obj", "/a/x/y"), PathBuf::from("../../b/c.obj"));
    assert_eq!(r("/a/b/c.obj", "/"), PathBuf::from("a/b/c.obj"));
    assert_eq!(r("/a", "/a"), PathBuf::from("."));
}

/// A valid value of each setting other than its default, from the table.
fn moved(p: &ssdo_render::settings::table::Param) -> Value {
    let d = p.default_value();
    match p.kind {
        Kind::Bool => Value::Bool(d == Value::Bool(false)),
        Kind::Enum(names) => {
            Value::Name(names.iter().copied().find(|n| Value::Name(n) != d).unwrap())
        }
        Kind::Whole => {
            // A whole number inside the slider, away from the default.
            let s = p.slider.unwrap();
            let v = (s.min + (s.max - s.min) * 0.3712947).round() as u32;
            Value::Whole(if Value::Whole(v) == d {
                s.max as u32
            } else {
                v
            })
        }
        Kind::Float => {
            let s = p.slider.unwrap();
            // An awkward decimal inside the slider, so it must come back bit
            // for bit.
            let v = s.min + (s.max - s.min) * 0.3712947;
            Value::Float(if Value::Float(v) == d { s.max } else { v })
        }
    }
}

#[test]
fn every_setting_that_differs_from_its_default_is_saved_and_loads_back() {
    let dir = temp_dir("every");
    let source = SceneSource::of("cornell");
    let env = EnvChoice::Sky(SkyParams::default());
    let target = dir.join("s.toml");
    let save_and_load = |settings: &Settings| {
        let input = SaveInput {
            camera: Camera::default(),
            environment: &env,
            lights: &[],
            directional_lights: &[],
            settings,
            source: &source,
        };
        let text = scene_toml(&input, &target).unwrap();
        std::fs::write(&target, &text).unwrap();
        let back = Scene::load(target.to_str().unwrap()).unwrap_or_else(|e| panic!("{e}\n{text}"));
        (text, Settings::for_scene(&back).unwrap())
    };
    // Defaults only: no [ssdo] table at all.
    let (text, back) = save_and_load(&Settings::default());
    assert!(!text.contains("[ssdo]"), "{text}");
    assert_eq!(back, Settings::default());

    let mut all = Settings::default();
    for p in PARAMS {
        let mut one = Settings::default();
        one.set_value(p.key, moved(p)).unwrap();
        all.set_value(p.key, moved(p)).unwrap();
        let (text, back) = save_and_load(&one);
        assert_eq!(back, one, "{}:\n{text}", p.key);
        let table = save::settings_table(&one).unwrap();
        let keys: Vec<&String> = table.keys().collect();
        if p.key == "environment_intensity" {
            // Written as [environment] intensity instead.
            assert!(keys.is_empty(), "{keys:?}");
        } else {
            assert_eq!(keys, [p.key], "only the changed setting is written");
        }
    }
    let (text, back) = save_and_load(&all);
    assert_eq!(back, all, "{text}");
    assert_eq!(save::settings_table(&all).unwrap().len(), PARAMS.len() - 1);
}
