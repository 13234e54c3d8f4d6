//! Environment loaders: Radiance HDR and OpenEXR panoramas, cube-face folders.

mod common;

use ssdo_scene::Vec3;
use ssdo_scene::environment::{CUBE_FACE_NAMES, EnvironmentSource};
use ssdo_scene::loaders::load_environment;
use ssdo_scene::mesh::srgb_to_linear;
use tempfile::TempDir;

use common::*;

#[test]
fn hdr_panorama_texels() {
    let dir = TempDir::new().unwrap();
    let path = dir.path().join("sky.HDR");
    // Values an RGBE pixel holds exactly; wide enough for run-length lines.
    write_hdr(&path, 16, 8, |x, y| {
        if (x, y) == (3, 5) {
            [4.0, 2.0, 1.0]
        } else {
            [1.0, 0.5, 0.25]
        }
    });
    let img = equirect(load_environment(&path).unwrap());
    assert_eq!((img.width, img.height), (16, 8));
    assert_eq!(img.texel(3, 5), Vec3::new(4.0, 2.0, 1.0));
    assert_eq!(img.texel(0, 0), Vec3::new(1.0, 0.5, 0.25));
    assert_eq!(img.texel(15, 7), Vec3::new(1.0, 0.5, 0.25));
}

#[test]
fn exr_panoramas_with_zip_piz_and_rle() {
    use exr::compression::Compression;
    let dir = TempDir::new().unwrap();
    for (name, c) in [
        ("zip", Compression::ZIP16),
        ("zip1", Compression::ZIP1),
        ("piz", Compression::PIZ),
        ("rle", Compression::RLE),
        ("none", Compression::Uncompressed),
    ] {
        let path = dir.path().join(format!("{name}.exr"));
        write_exr(&path, c, 40, 20);
        let img = equirect(load_environment(&path).unwrap());
        assert_eq!((img.width, img.height), (40, 20), "{name}");
        assert_eq!(img.texel(7, 3), Vec3::new(3.5, 0.75, 1.5), "{name}");
        assert_eq!(img.texel(39, 19), Vec3::new(19.5, 4.75, 1.5), "{name}");
    }
}

#[test]
fn exr_with_an_undecodable_compression_or_a_huge_window_is_an_error() {
    use exr::compression::Compression;
    let dir = TempDir::new().unwrap();
    let path = dir.path().join("plain.exr");
    write_exr(&path, Compression::Uncompressed, 4, 2);
    let bytes = std::fs::read(&path).unwrap();

    // The writer cannot encode HTJ2K (nor DWAA / DWAB, which it can only
    // decode); mark a file as HTJ2K-compressed by its header attribute.
    let mut htj2k = bytes.clone();
    let at = find(&htj2k, b"compression\0compression\0") + 24 + 4;
    htj2k[at] = 11; // HTJ2K32
    let path = write(&dir, "htj2k.exr", &htj2k);
    let msg = assert_one_line_error(load_environment(&path), &path);
    assert!(msg.contains("HTJ2K32"), "{msg}");

    // An unknown compression code.
    let mut unknown = bytes.clone();
    unknown[at] = 42;
    let path = write(&dir, "unknown.exr", &unknown);
    assert_one_line_error(load_environment(&path), &path);

    // A data window of 100000 x 100000 on a file of a few hundred bytes.
    let mut huge = bytes.clone();
    let at = find(&huge, b"dataWindow\0box2i\0") + 17 + 4;
    huge[at + 8..at + 12].copy_from_slice(&99_999i32.to_le_bytes());
    huge[at + 12..at + 16].copy_from_slice(&99_999i32.to_le_bytes());
    let path = write(&dir, "huge.exr", &huge);
    let msg = assert_one_line_error(load_environment(&path), &path);
    assert!(msg.contains("limit"), "{msg}");
}

#[test]
fn cube_face_folder_in_layer_order_srgb_decoded() {
    let dir = TempDir::new().unwrap();
    write_faces(&dir, 4);
    write(&dir, "notes.txt", "not a face");
    let faces = match load_environment(dir.path()).unwrap() {
        EnvironmentSource::CubeFaces(f) => f,
        other => panic!("expected cube faces, got {other:?}"),
    };
    for (k, face) in faces.iter().enumerate() {
        assert_eq!((face.width, face.height), (4, 4));
        let want = if CUBE_FACE_NAMES[k] == "back" {
            Vec3::new(0.5, 0.25, 2.0)
        } else {
            Vec3::from(FACE_COLOURS[k].map(srgb_to_linear))
        };
        assert!(
            close(face.texel(1, 2), want),
            "{}: {} vs {want}",
            CUBE_FACE_NAMES[k],
            face.texel(1, 2)
        );
    }
    // A mid-grey checks the decoding curve, not just 0 and 1.
    let grey = TempDir::new().unwrap();
    write_faces(&grey, 2);
    write(&grey, "right.png", png_bytes(2, 2, [128, 128, 128, 255]));
    let EnvironmentSource::CubeFaces(f) = load_environment(grey.path()).unwrap() else {
        panic!()
    };
    assert!(
        (f[0].texel(0, 0).x - 0.21586).abs() < 1e-4,
        "{}",
        f[0].texel(0, 0)
    );
}

#[test]
fn cube_face_folder_errors_name_the_face() {
    // Not square.
    let dir = TempDir::new().unwrap();
    write_faces(&dir, 4);
    let left = write(&dir, "left.png", png_bytes(4, 2, [1, 2, 3, 255]));
    let msg = assert_one_line_error(load_environment(dir.path()), &left);
    assert!(msg.contains("'left'") && msg.contains("square"), "{msg}");
    // Sizes differ.
    let dir = TempDir::new().unwrap();
    write_faces(&dir, 4);
    let bottom = write(&dir, "bottom.png", png_bytes(8, 8, [1, 2, 3, 255]));
    let msg = assert_one_line_error(load_environment(dir.path()), &bottom);
    assert!(msg.contains("'bottom'"), "{msg}");
    // Missing.
    let dir = TempDir::new().unwrap();
    write_faces(&dir, 4);
    std::fs::remove_file(dir.path().join("front.png")).unwrap();
    let msg = load_environment(dir.path()).unwrap_err().to_string();
    assert!(msg.contains("'front'") && !msg.contains('\n'), "{msg}");
    // Twice.
    let dir = TempDir::new().unwrap();
    write_faces(&dir, 4);
    write(&dir, "right.jpg", b"x");
    let msg = load_environment(dir.path()).unwrap_err().to_string();
    assert!(msg.contains("'right'") && !msg.contains('\n'), "{msg}");
    // A broken face.
    let dir = TempDir::new().unwrap();
    write_faces(&dir, 4);
    let right = write(&dir, "right.png", &png_bytes(4, 4, [0, 0, 0, 255])[..40]);
    assert_one_line_error(load_environment(dir.path()), &right);
}

#[test]
fn hdr_header_claiming_100000_squared_is_an_error_before_decoding() {
    let dir = TempDir::new().unwrap();
    let mut bytes = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 100000 +X 100000\n".to_vec();
    bytes.extend_from_slice(&[2, 2, 0, 16, 1, 2, 3, 4]);
    let path = write(&dir, "huge.hdr", bytes);
    let msg = assert_one_line_error(load_environment(&path), &path);
    assert!(msg.contains("limit"), "{msg}");
    let path = write(
        &dir,
        "empty.hdr",
        b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 0 +X 16\n",
    );
    assert_one_line_error(load_environment(&path), &path);
}
