//! Every input the fuzz targets (`fuzz/`) found crashing, hanging or running
//! out of memory, loaded the way a user's file is: written to a file (or,
//! for `cube_faces`, split into six faces in a folder) and opened through
//! the public loaders. Each must give a one-line error naming the file, or
//! a sane result, in bounded time.
//!
//! The inputs live in `tests/data/fuzz-regressions/<target>/`; the file name
//! says what the bug was.

mod common;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use ssdo_scene::environment::{CUBE_FACE_NAMES, EnvironmentSource};
use ssdo_scene::loaders::{load_environment, load_mesh_file};
use ssdo_scene::{Scene, SceneError};
use tempfile::TempDir;

use common::*;

/// Generous: the slowest of these loads in milliseconds.
const TIME_LIMIT: Duration = Duration::from_secs(10);

fn inputs(target: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/fuzz-regressions")
        .join(target);
    let mut files: Vec<PathBuf> = match std::fs::read_dir(&dir) {
        Ok(entries) => entries.map(|e| e.unwrap().path()).collect(),
        Err(_) => Vec::new(),
    };
    files.sort();
    files
}

/// A sane outcome: a one-line error that names `file` (or any file of
/// `dir` when the input refers to others), or a result that passes `ok`.
fn check<T>(input: &Path, result: Result<T, SceneError>, names: &[&str], ok: impl FnOnce(T)) {
    match result {
        Ok(v) => ok(v),
        Err(e) => {
            let msg = e.to_string();
            assert!(
                !msg.contains('\n'),
                "{}: not one line: {msg:?}",
                input.display()
            );
            assert!(
                names.iter().any(|n| msg.contains(n)),
                "{}: names none of {names:?}: {msg}",
                input.display()
            );
            assert!(
                !msg.contains("failed on this file"),
                "{}: a decoder panicked: {msg}",
                input.display()
            );
        }
    }
}

fn timed(input: &Path, f: impl FnOnce()) {
    let start = Instant::now();
    f();
    let took = start.elapsed();
    assert!(took < TIME_LIMIT, "{}: took {took:?}", input.display());
}

fn mesh_ok(objects: Vec<ssdo_scene::Object>) {
    assert!(!objects.is_empty());
    for o in &objects {
        let m = &o.mesh;
        assert!(m.triangle_count() > 0);
        assert!(m.indices.iter().all(|&i| (i as usize) < m.positions.len()));
        assert!(m.positions.iter().all(|p| p.is_finite()));
        assert_eq!(m.normals.len(), m.positions.len());
        assert!(
            m.normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-4),
            "a normal that is not unit length"
        );
    }
}

#[test]
fn the_inputs_are_there() {
    let all: usize = [
        "scene_file",
        "obj",
        "ply",
        "gltf",
        "off",
        "hdr",
        "exr",
        "cube_faces",
    ]
    .iter()
    .map(|t| inputs(t).len())
    .sum();
    assert!(all > 0, "no regression inputs found");
}

fn env_ok(env: EnvironmentSource) {
    let check = |img: &ssdo_scene::HdrImage| {
        assert_eq!(img.pixels.len(), img.width as usize * img.height as usize);
        assert!(
            img.pixels
                .iter()
                .flatten()
                .all(|v| v.is_finite() && *v >= 0.0)
        );
    };
    match env {
        EnvironmentSource::Equirect(img) => check(&img),
        EnvironmentSource::CubeFaces(faces) => faces.iter().for_each(check),
        EnvironmentSource::Uniform(_) => {}
    }
}

fn mesh_target(target: &str, ext_of: impl Fn(&[u8]) -> &'static str) {
    let dir = TempDir::new().unwrap();
    for input in inputs(target) {
        let bytes = std::fs::read(&input).unwrap();
        let path = write(&dir, &format!("input.{}", ext_of(&bytes)), &bytes);
        let name = path.file_name().unwrap().to_str().unwrap().to_string();
        timed(&input, || {
            check(
                &input,
                load_mesh_file(&path, &default_material()),
                &[&name, "input"],
                mesh_ok,
            )
        });
    }
}

fn panorama_target(target: &str) {
    let dir = TempDir::new().unwrap();
    for input in inputs(target) {
        let bytes = std::fs::read(&input).unwrap();
        let path = write(&dir, &format!("input.{target}"), &bytes);
        let name = format!("input.{target}");
        timed(&input, || {
            check(&input, load_environment(&path), &[&name], env_ok)
        });
    }
}

#[test]
fn obj_regressions() {
    mesh_target("obj", |_| "obj");
}

#[test]
fn ply_regressions() {
    mesh_target("ply", |_| "ply");
}

#[test]
fn off_regressions() {
    mesh_target("off", |_| "off");
}

#[test]
fn gltf_regressions() {
    mesh_target("gltf", |b| {
        if b.starts_with(b"glTF") {
            "glb"
        } else {
            "gltf"
        }
    });
}

#[test]
fn hdr_regressions() {
    panorama_target("hdr");
}

#[test]
fn exr_regressions() {
    panorama_target("exr");
}

/// As the `cube_faces` target splits its input: at each `|FACE|`, missing
/// faces repeating the last, each face's format by its magic.
#[test]
fn cube_faces_regressions() {
    for input in inputs("cube_faces") {
        let bytes = std::fs::read(&input).unwrap();
        let mut parts: Vec<&[u8]> = Vec::new();
        let mut rest = &bytes[..];
        while parts.len() < 5 {
            match rest.windows(6).position(|w| w == b"|FACE|") {
                Some(at) => {
                    parts.push(&rest[..at]);
                    rest = &rest[at + 6..];
                }
                None => break,
            }
        }
        parts.push(rest);
        while parts.len() < 6 {
            parts.push(parts[parts.len() - 1]);
        }
        let dir = TempDir::new().unwrap();
        let mut names = Vec::new();
        for (face, part) in CUBE_FACE_NAMES.iter().zip(&parts) {
            let ext = if part.starts_with(b"#?") {
                "hdr"
            } else if part.starts_with(&[0x76, 0x2f, 0x31, 0x01]) {
                "exr"
            } else if part.starts_with(&[0xff, 0xd8]) {
                "jpg"
            } else {
                "png"
            };
            let name = format!("{face}.{ext}");
            write(&dir, &name, part);
            names.push(name);
        }
        let mut named: Vec<&str> = names.iter().map(String::as_str).collect();
        let folder = dir
            .path()
            .file_name()
            .unwrap()
            .to_str()
            .unwrap()
            .to_string();
        named.push(&folder);
        timed(&input, || {
            check(&input, load_environment(dir.path()), &named, env_ok)
        });
    }
}

/// Scene files, in a folder that holds the files the fuzz target's working
/// folder holds.
#[test]
fn scene_file_regressions() {
    for input in inputs("scene_file") {
        let dir = TempDir::new().unwrap();
        write(&dir, "cube.off", CUBE_OFF);
        write(
            &dir,
            "tri.obj",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf 1/1/1 2/1/1 3/1/1\n",
        );
        write_hdr(&dir.path().join("sky.hdr"), 8, 4, |x, _| {
            [x as f32 * 0.25, 0.5, 1.0]
        });
        write(&dir, "albedo.png", png_bytes(2, 2, [60, 60, 90, 255]));
        let bytes = std::fs::read(&input).unwrap();
        let path = write(&dir, "scene.toml", &bytes);
        let names = ["scene.toml", "cube.off", "tri.obj", "sky.hdr", "albedo.png"];
        timed(&input, || {
            check(&input, Scene::load(path.to_str().unwrap()), &names, |s| {
                mesh_ok(s.objects);
            })
        });
    }
}
