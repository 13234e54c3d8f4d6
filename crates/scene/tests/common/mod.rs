//! Files and checks shared by the loader tests.

#![allow(dead_code)] // each test binary uses a different subset

use std::path::{Path, PathBuf};
use std::sync::Arc;

use ssdo_scene::environment::{CUBE_FACE_NAMES, EnvironmentSource, HdrImage};
use ssdo_scene::loaders::load_mesh_file;
use ssdo_scene::{Material, Object, SceneError, Vec3};
use tempfile::TempDir;

pub fn write(dir: &TempDir, name: &str, bytes: impl AsRef<[u8]>) -> PathBuf {
    let path = dir.path().join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

pub fn default_material() -> Material {
    Material {
        albedo: Vec3::new(0.3, 0.35, 0.4),
        ..Material::default()
    }
}

pub fn load(path: &Path) -> Vec<Object> {
    match load_mesh_file(path, &default_material()) {
        Ok(o) => o,
        Err(e) => panic!("{e}"),
    }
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

/// Deterministic noise.
pub fn noise(len: usize, seed: u64) -> Vec<u8> {
    let mut s = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (0..len)
        .map(|_| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 33) as u8
        })
        .collect()
}

pub fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::new();
    for c in bytes.chunks(3) {
        let n = (u32::from(c[0]) << 16)
            | (u32::from(*c.get(1).unwrap_or(&0)) << 8)
            | u32::from(*c.get(2).unwrap_or(&0));
        for k in 0..4 {
            if k <= c.len() {
                out.push(A[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

pub fn png_bytes(w: u32, h: u32, rgba: [u8; 4]) -> Vec<u8> {
    let img = image::RgbaImage::from_pixel(w, h, image::Rgba(rgba));
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png).unwrap();
    out.into_inner()
}

pub fn face_normal(o: &Object, t: usize) -> Vec3 {
    let m = &o.mesh;
    let [a, b, c] = [0, 1, 2].map(|k| m.positions[m.indices[3 * t + k] as usize]);
    (b - a).cross(c - a).normalize()
}

pub fn glb(json: &str, bin: &[u8]) -> Vec<u8> {
    let mut j = json.as_bytes().to_vec();
    while !j.len().is_multiple_of(4) {
        j.push(b' ');
    }
    let mut b = bin.to_vec();
    while !b.len().is_multiple_of(4) {
        b.push(0);
    }
    let total = 12 + 8 + j.len() + if b.is_empty() { 0 } else { 8 + b.len() };
    let mut out = Vec::new();
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(j.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&j);
    if !b.is_empty() {
        out.extend_from_slice(&(b.len() as u32).to_le_bytes());
        out.extend_from_slice(b"BIN\0");
        out.extend_from_slice(&b);
    }
    out
}

/// A triangle in the XY plane facing +Z: 36 bytes of positions, then three
/// u16 indices and 2 bytes of padding.
pub fn triangle_bin() -> Vec<u8> {
    let mut b = Vec::new();
    for v in [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
        for c in v {
            b.extend_from_slice(&c.to_le_bytes());
        }
    }
    for i in [0u16, 1, 2] {
        b.extend_from_slice(&i.to_le_bytes());
    }
    b.extend_from_slice(&[0, 0]);
    b
}

pub const TRIANGLE_ACCESSORS: &str = r#"
  "meshes": [{"name": "tri", "primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}]}],
  "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.4, 0.6, 1.0]}}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
  "accessors": [
    {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
    {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}
  ]"#;

pub fn gltf_json(nodes: &str, buffer: &str) -> String {
    format!(
        r#"{{"asset": {{"version": "2.0"}}, "scene": 0, "scenes": [{{"nodes": [0]}}],
  "nodes": {nodes},
  "buffers": [{buffer}],{TRIANGLE_ACCESSORS}}}"#
    )
}

pub const PARENT_AND_CHILD: &str = r#"[
    {"name": "parent", "mesh": 0, "children": [1], "translation": [0, 2, 0], "scale": [2, 2, 2]},
    {"name": "child", "mesh": 0, "translation": [10, 0, 0]}
  ]"#;

/// A quad facing +Y, written with x as double, y as float and z as int, a
/// quad face, and an extra element after the faces.
pub fn ply_quad(encoding: &str) -> Vec<u8> {
    let verts: [[i32; 3]; 4] = [[0, 0, 0], [1, 0, 0], [1, 0, -1], [0, 0, -1]];
    let mut out = format!(
        "ply\nformat {encoding} 1.0\ncomment a quad\nelement vertex 4\nproperty double x\nproperty float y\n\
         property int z\nelement face 1\nproperty list uchar int vertex_indices\n\
         element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n"
    )
    .into_bytes();
    let big = encoding == "binary_big_endian";
    match encoding {
        "ascii" => {
            for v in verts {
                out.extend_from_slice(format!("{} {} {}\n", v[0], v[1], v[2]).as_bytes());
            }
            out.extend_from_slice(b"4 0 1 2 3\n0 1\n");
        }
        _ => {
            let mut put = |b: &[u8]| {
                let mut b = b.to_vec();
                if big {
                    b.reverse();
                }
                out.extend_from_slice(&b);
            };
            for v in verts {
                put(&f64::from(v[0]).to_le_bytes());
                put(&(v[1] as f32).to_le_bytes());
                put(&v[2].to_le_bytes());
            }
            put(&[4]);
            for i in [0i32, 1, 2, 3] {
                put(&i.to_le_bytes());
            }
            put(&0i32.to_le_bytes());
            put(&1i32.to_le_bytes());
        }
    }
    out
}

pub const CUBE_OFF: &str = "OFF\n# a unit cube\n8 6 12\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n\n\
    4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4   # a comment\n4 2 3 7 6\n4 1 2 6 5\n4 0 4 7 3\n";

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
