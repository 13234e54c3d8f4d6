//! Bad input for every loader: truncated files, wrong magic, random and
//! corrupted bytes, missing files and folders. Each must give a one-line error
//! naming the file, and no decoder may panic.

mod common;

use ssdo_scene::environment::EnvironmentSource;
use ssdo_scene::loaders::{load_environment, load_mesh_file};
use tempfile::TempDir;

use common::*;

#[test]
fn truncated_files_of_each_kind_are_errors() {
    let dir = TempDir::new().unwrap();
    let hdr = dir.path().join("full.hdr");
    write_hdr(&hdr, 16, 8, |x, _| [x as f32, 1.0, 2.0]);
    let exr = dir.path().join("full.exr");
    write_exr(&exr, exr::compression::Compression::ZIP16, 16, 8);
    let glb_bytes = glb(
        &gltf_json(r#"[{"mesh": 0}]"#, r#"{"byteLength": 44}"#),
        &triangle_bin(),
    );
    let obj = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".to_vec();
    let cases: Vec<(&str, Vec<u8>, usize)> = vec![
        ("cut.hdr", std::fs::read(&hdr).unwrap(), 60),
        ("cut.exr", std::fs::read(&exr).unwrap(), 0),
        ("cut.glb", glb_bytes.clone(), 20),
        ("cut.obj", obj.clone(), 30), // the face line is lost
        ("cut.ply", ply_quad("binary_little_endian"), 0),
        ("cut.off", CUBE_OFF.as_bytes().to_vec(), 0),
    ];
    for (name, bytes, keep) in cases {
        let keep = if keep == 0 { bytes.len() * 2 / 3 } else { keep };
        let path = write(&dir, name, &bytes[..keep]);
        let result = if name.ends_with(".hdr") || name.ends_with(".exr") {
            load_environment(&path).map(|_| ())
        } else {
            load_mesh_file(&path, &default_material()).map(|_| ())
        };
        assert_one_line_error(result, &path);
    }
}

#[test]
fn wrong_magic_and_random_bytes_under_every_extension_are_errors() {
    let dir = TempDir::new().unwrap();
    let mut cases: Vec<(String, Vec<u8>)> = vec![
        (
            "magic.ply".into(),
            b"plx\nformat ascii 1.0\nend_header\n".to_vec(),
        ),
        ("magic.glb".into(), b"glTX\x02\0\0\0\x0c\0\0\0".to_vec()),
        (
            "magic.off".into(),
            b"XOFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n".to_vec(),
        ),
        (
            "magic.hdr".into(),
            b"#?RADIANCX\n\n-Y 2 +X 2\nxxxxxxxxxxxxxxxx".to_vec(),
        ),
        ("magic.exr".into(), b"v/1\x02\x02\0\0\0rest".to_vec()),
        ("empty.obj".into(), Vec::new()),
        ("empty.ply".into(), Vec::new()),
        ("empty.off".into(), Vec::new()),
        ("empty.glb".into(), Vec::new()),
        ("empty.hdr".into(), Vec::new()),
        ("empty.exr".into(), Vec::new()),
    ];
    let magics: [(&str, &[u8]); 8] = [
        ("obj", b""),
        ("gltf", b""),
        ("glb", b"glTF\x02\0\0\0"),
        ("ply", b"ply\nformat binary_little_endian 1.0\n"),
        ("off", b"OFF\n"),
        ("hdr", b"#?RADIANCE\n"),
        ("exr", b"\x76\x2f\x31\x01\x02\0\0\0"),
        ("ply", b""),
    ];
    for (k, (ext, magic)) in magics.iter().enumerate() {
        for seed in 0..4u64 {
            let mut bytes = magic.to_vec();
            bytes.extend(noise(3000, seed * 31 + k as u64));
            cases.push((format!("noise{k}_{seed}.{ext}"), bytes));
        }
    }
    for (name, bytes) in cases {
        let path = write(&dir, &name, bytes);
        let result = if name.ends_with(".hdr") || name.ends_with(".exr") {
            load_environment(&path).map(|_| ())
        } else {
            load_mesh_file(&path, &default_material()).map(|_| ())
        };
        assert_one_line_error(result, &path);
    }
}

#[test]
fn missing_files_directories_and_unknown_kinds_are_errors() {
    let dir = TempDir::new().unwrap();
    for name in ["none.obj", "none.glb", "none.ply", "none.off"] {
        let path = dir.path().join(name);
        assert_one_line_error(load_mesh_file(&path, &default_material()), &path);
    }
    for name in ["none.hdr", "none.exr", "no_folder"] {
        let path = dir.path().join(name);
        assert_one_line_error(load_environment(&path), &path);
    }
    let folder = dir.path().join("folder.obj");
    std::fs::create_dir(&folder).unwrap();
    let msg = assert_one_line_error(load_mesh_file(&folder, &default_material()), &folder);
    assert!(msg.contains("directory"), "{msg}");
    // A folder without cube faces.
    let msg = assert_one_line_error(load_environment(&folder), &folder);
    assert!(msg.contains("'right'"), "{msg}");
    let path = write(&dir, "mesh.stl", "solid x");
    assert_one_line_error(load_mesh_file(&path, &default_material()), &path);
    let path = write(&dir, "sky.png", png_bytes(2, 1, [0, 0, 0, 255]));
    assert_one_line_error(load_environment(&path), &path);
}

#[test]
fn a_scene_file_can_name_these_loaders() {
    let dir = TempDir::new().unwrap();
    write(&dir, "cube.off", CUBE_OFF);
    write_faces(&dir, 2);
    let scene = write(
        &dir,
        "s.toml",
        "[environment]\nfile = \".\"\n\n[[objects]]\nshape = \"mesh\"\npath = \"cube.off\"\nalbedo = [0.5, 0.5, 0.5]\n",
    );
    let s = ssdo_scene::Scene::load(scene.to_str().unwrap()).unwrap();
    assert_eq!(s.triangle_count(), 12);
    assert!(matches!(
        s.environment.source,
        EnvironmentSource::CubeFaces(_)
    ));
}

/// Valid files of every kind with bytes overwritten at random: each load
/// gives a mesh or a one-line error, and no decoder ever panics (a caught
/// panic reads "failed on this file").
#[test]
fn corrupted_valid_files_never_panic() {
    let dir = TempDir::new().unwrap();
    let hdr = dir.path().join("src.hdr");
    write_hdr(&hdr, 16, 4, |x, y| [x as f32, y as f32, 0.5]);
    let zip = dir.path().join("src_zip.exr");
    write_exr(&zip, exr::compression::Compression::ZIP16, 16, 4);
    let piz = dir.path().join("src_piz.exr");
    write_exr(&piz, exr::compression::Compression::PIZ, 16, 4);
    let sources: Vec<(&str, Vec<u8>)> = vec![
        (
            "glb",
            glb(
                &gltf_json(PARENT_AND_CHILD, r#"{"byteLength": 44}"#),
                &triangle_bin(),
            ),
        ),
        ("ply", ply_quad("binary_little_endian")),
        ("ply", ply_quad("binary_big_endian")),
        ("ply", ply_quad("ascii")),
        ("off", CUBE_OFF.as_bytes().to_vec()),
        (
            "obj",
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf 1/1/1 2/1/1 3/1/1\n".to_vec(),
        ),
        ("hdr", std::fs::read(&hdr).unwrap()),
        ("exr", std::fs::read(&zip).unwrap()),
        ("exr", std::fs::read(&piz).unwrap()),
    ];
    let mut loaded = 0;
    for (k, (ext, bytes)) in sources.iter().enumerate() {
        for seed in 0..60u64 {
            let r = noise(16, seed * 7919 + k as u64);
            let mut bytes = bytes.clone();
            let flips = 1 + usize::from(r[0] % 4);
            for f in 0..flips {
                let at = (usize::from(r[1 + 2 * f]) << 8 | usize::from(r[2 + 2 * f])) % bytes.len();
                bytes[at] = r[10 + f];
            }
            let path = write(&dir, &format!("m{k}_{seed}.{ext}"), &bytes);
            let result = if *ext == "hdr" || *ext == "exr" {
                load_environment(&path).map(|_| ())
            } else {
                load_mesh_file(&path, &default_material()).map(|_| ())
            };
            match result {
                Ok(()) => loaded += 1,
                Err(e) => {
                    let msg = e.to_string();
                    assert!(!msg.contains('\n'), "not one line: {msg:?}");
                    assert!(
                        !msg.contains("failed on this file"),
                        "a decoder panicked: {msg}"
                    );
                }
            }
        }
    }
    // Many mutations hit bytes that do not matter; some must still load.
    assert!(loaded > 0);
}
