//! A scene with no objects: `render` and `view` show its environment (a
//! quick look at a panorama or skybox); `compare`, `reference` and `bench`
//! refuse it with one line, a non-zero exit and no output.

#[path = "../../scene/tests/common/gl_cube.rs"]
mod gl_cube;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use gl_cube::*;
use glam::Vec3;

fn ssdo(args: &[&str], dir: &Path) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_ssdo"));
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        cmd.env("XDG_RUNTIME_DIR", std::env::temp_dir());
    }
    cmd.args(args).current_dir(dir).output().expect("run ssdo")
}

fn succeed(out: &Output, what: &str) -> String {
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(out.status.success(), "{what} failed: {err}");
    err
}

fn read_exr(path: &Path) -> (usize, Vec<[f32; 3]>) {
    let img = exr::prelude::read_first_rgba_layer_from_file(
        path,
        |res, _| (res.width(), vec![[0.0f32; 3]; res.width() * res.height()]),
        |(w, px): &mut (usize, Vec<[f32; 3]>), p, (r, g, b, _a): (f32, f32, f32, f32)| {
            px[p.y() * *w + p.x()] = [r, g, b]
        },
    )
    .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    img.layer_data.channel_data.pixels
}

/// A scene file holding only an environment, and the folder it is in.
fn empty_scene(dir: &ScratchDir, environment: &str, camera: &str) -> PathBuf {
    let path = dir.path().join("empty.toml");
    std::fs::write(&path, format!("{camera}\n[environment]\n{environment}\n")).unwrap();
    path
}

#[test]
fn render_shows_the_environment_of_an_empty_scene() {
    let dir = ScratchDir::new("cli-empty-uniform");
    let scene = empty_scene(&dir, "uniform = [0.25, 0.5, 0.75]", "");
    let scene = scene.to_str().unwrap();
    let log = succeed(
        &ssdo(
            &[
                "render", scene, "--width", "32", "--height", "24", "-o", "a.png",
            ],
            dir.path(),
        ),
        "render",
    );
    assert!(log.contains("wrote a.png"), "{log}");
    let png = image::open(dir.path().join("a.png")).unwrap().to_rgb8();
    assert_eq!(png.dimensions(), (32, 24));
    succeed(
        &ssdo(
            &[
                "render", scene, "--width", "32", "--height", "24", "--view", "sky", "-o",
                "sky.exr",
            ],
            dir.path(),
        ),
        "render --view sky",
    );
    let (_, sky) = read_exr(&dir.path().join("sky.exr"));
    for p in sky {
        assert!(
            (Vec3::from(p) - Vec3::new(0.25, 0.5, 0.75))
                .abs()
                .max_element()
                < 1e-3,
            "{p:?}"
        );
    }
}

#[test]
fn render_shows_a_skybox_folder_as_opengl_addresses_it() {
    // Faces written by the OpenGL table, coded by direction; the camera
    // looks down -Z (at `front`), +X to its right, +Y up.
    let dir = ScratchDir::new("cli-empty-cube");
    let faces = dir.path().join("sky");
    std::fs::create_dir_all(&faces).unwrap();
    write_gl_faces(&faces, 32, direction_colour);
    let scene = empty_scene(
        &dir,
        "file = \"sky\"",
        "[camera]\nposition = [0, 0, 0]\nlook_at = [0, 0, -1]\nfov_y_deg = 90",
    );
    let (w, h) = (33u32, 33u32);
    succeed(
        &ssdo(
            &[
                "render",
                scene.to_str().unwrap(),
                "--width",
                &w.to_string(),
                "--height",
                &h.to_string(),
                "--view",
                "sky",
                "-o",
                "sky.exr",
            ],
            dir.path(),
        ),
        "render of the skybox",
    );
    let (_, sky) = read_exr(&dir.path().join("sky.exr"));
    let at = |x: u32, y: u32| Vec3::from(sky[(y * w + x) as usize]);
    // Pixel centres at the middle and near the four corners of a 90-degree
    // view: directions (u, v, -1) with u rightwards, v upwards.
    for (x, y) in [
        (16, 16),
        (1, 1),
        (31, 1),
        (1, 31),
        (31, 31),
        (16, 1),
        (31, 16),
    ] {
        let u = ((x as f32 + 0.5) / w as f32) * 2.0 - 1.0;
        let v = 1.0 - ((y as f32 + 0.5) / h as f32) * 2.0;
        let d = Vec3::new(u, v, -1.0).normalize();
        let want = direction_colour(d);
        assert!(
            (at(x, y) - want).abs().max_element() < 0.02,
            "pixel ({x}, {y}) towards {d}: {} vs {want}",
            at(x, y)
        );
    }
}

#[test]
fn commands_that_measure_refuse_an_empty_scene() {
    let dir = ScratchDir::new("cli-empty-refused");
    let scene = empty_scene(&dir, "uniform = [1, 1, 1]", "");
    let scene = scene.to_str().unwrap();
    for (command, args) in [
        ("compare", vec!["compare", scene, "--out-dir", "cmp"]),
        ("reference", vec!["reference", scene, "-o", "ref.exr"]),
        ("bench", vec!["bench", scene, "--json", "bench.json"]),
        ("tune", vec!["tune", scene, "--json", "tune.json"]),
    ] {
        let out = ssdo(&args, dir.path());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{command} accepted an empty scene");
        assert_eq!(err.trim().lines().count(), 1, "{command}: {err}");
        assert!(
            err.contains("no objects") && err.contains(command),
            "{command}: {err}"
        );
    }
    for made in ["cmp", "ref.exr", "bench.json", "tune.json"] {
        assert!(!dir.path().join(made).exists(), "{made} was written");
    }
}

#[test]
fn view_opens_an_empty_scene() {
    let set = |v: &str| std::env::var_os(v).is_some_and(|s| !s.is_empty());
    if !(set("DISPLAY") || set("WAYLAND_DISPLAY")) {
        eprintln!("note: skipped, no DISPLAY or WAYLAND_DISPLAY (run under Xvfb)");
        return;
    }
    let dir = ScratchDir::new("cli-empty-view");
    let scene = empty_scene(&dir, "uniform = [0.25, 0.5, 0.75]", "");
    let log = succeed(
        &ssdo(
            &[
                "view",
                scene.to_str().unwrap(),
                "--frames",
                "2",
                "--width",
                "64",
                "--height",
                "48",
                "--screenshot",
                "view.png",
                "--save-scene",
                "saved.toml",
            ],
            dir.path(),
        ),
        "view",
    );
    assert!(log.contains("2 frames"), "{log}");
    // Saved as it was opened: an environment and no objects.
    let saved = std::fs::read_to_string(dir.path().join("saved.toml")).unwrap();
    assert!(!saved.contains("[[objects]]"), "{saved}");
    assert!(saved.contains("uniform"), "{saved}");
    let png = image::open(dir.path().join("view.png")).unwrap().to_rgb8();
    // Every pixel shows the environment: one colour.
    let first = *png.get_pixel(0, 0);
    assert!(png.pixels().all(|p| p == &first), "not one colour");
}
