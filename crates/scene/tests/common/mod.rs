//! Files and checks shared by the loader tests.

#![allow(dead_code)] // each test binary uses a different subset

use std::path::{Path, PathBuf};
use std::sync::Arc;

use ssdo_scene::environment::{CUBE_FACE_NAMES, EnvironmentSource, HdrImage};
use ssdo_scene::{SceneError, Vec3};
use tempfile::TempDir;

pub fn write(dir: &TempDir, name: &str, bytes: impl AsRef<[u8]>) -> PathBuf {
    let path = dir.path().join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

/// The error must be one line that names the file.
pub fn assert_one_line_error<T: std::fmt::Debug>(
    result: Result<T, SceneError>,
    path: &Path,
) -> String {
    let err = match result {
        Ok(v) => panic!("{} loaded, but should not: {v:?}", path.display()),
        Err(e) => e,
    };
    let msg = err.to_string();
    assert!(!msg.contains('\n'), "not one line: {msg:?}");
    let name = path.file_name().unwrap().to_str().unwrap();
    assert!(msg.contains(name), "does not name {name}: {msg}");
    msg
}

pub fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).length() < 1e-5
}

pub fn png_bytes(w: u32, h: u32, rgba: [u8; 4]) -> Vec<u8> {
    let img = image::RgbaImage::from_pixel(w, h, image::Rgba(rgba));
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png).unwrap();
    out.into_inner()
}

pub fn equirect(source: EnvironmentSource) -> Arc<HdrImage> {
    match source {
        EnvironmentSource::Equirect(img) => img,
        other => panic!("expected a panorama, got {other:?}"),
    }
}

pub fn write_hdr(path: &Path, w: usize, h: usize, f: impl Fn(usize, usize) -> [f32; 3]) {
    let pixels: Vec<image::Rgb<f32>> = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| image::Rgb(f(x, y)))
        .collect();
    let file = std::fs::File::create(path).unwrap();
    image::codecs::hdr::HdrEncoder::new(std::io::BufWriter::new(file))
        .encode(&pixels, w, h)
        .unwrap();
}

pub fn write_exr(path: &Path, compression: exr::compression::Compression, w: usize, h: usize) {
    use exr::prelude::*;
    let encoding = Encoding {
        compression,
        blocks: Blocks::ScanLines,
        line_order: LineOrder::Increasing,
    };
    let layer = Layer::new(
        (w, h),
        LayerAttributes::named("main"),
        encoding,
        SpecificChannels::rgb(|p: Vec2<usize>| (p.x() as f32 * 0.5, p.y() as f32 * 0.25, 1.5f32)),
    );
    Image::from_layer(layer).write().to_file(path).unwrap();
}

pub fn find(bytes: &[u8], what: &[u8]) -> usize {
    bytes
        .windows(what.len())
        .position(|w| w == what)
        .expect("attribute present")
}

pub const FACE_COLOURS: [[u8; 3]; 6] = [
    [255, 0, 0],
    [0, 255, 0],
    [0, 0, 255],
    [255, 255, 0],
    [0, 255, 255],
    [255, 0, 255],
];

pub fn write_faces(dir: &TempDir, size: u32) {
    for (name, c) in CUBE_FACE_NAMES.iter().zip(FACE_COLOURS) {
        // Mixed case and extensions: matched case-insensitively.
        let file = match *name {
            "top" => "Top.PNG".to_string(),
            "back" => "back.hdr".to_string(),
            n => format!("{n}.png"),
        };
        if *name == "back" {
            write_hdr(
                &dir.path().join(file),
                size as usize,
                size as usize,
                |_, _| [0.5, 0.25, 2.0],
            );
        } else {
            write(dir, &file, png_bytes(size, size, [c[0], c[1], c[2], 255]));
        }
    }
}
