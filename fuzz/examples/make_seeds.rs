//! Writes the seed corpora under `fuzz/corpus/<target>/`: a few small valid
//! files of each format, and a few near misses. Run from `fuzz/`:
//! `cargo run --release --example make_seeds`.

use std::path::Path;

use ssdo_fuzz::{CUBE_OFF, TRI_OBJ, hdr_bytes, png_bytes};

fn put(target: &str, name: &str, bytes: impl AsRef<[u8]>) {
    let dir = Path::new("corpus").join(target);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join(format!("seed-{name}")), bytes).unwrap();
}

fn jpeg_bytes(w: u32, h: u32) -> Vec<u8> {
    let img = image::RgbImage::from_fn(w, h, |x, y| image::Rgb([x as u8 * 30, y as u8 * 30, 128]));
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Jpeg).unwrap();
    out.into_inner()
}

fn exr_bytes(
    compression: exr::compression::Compression,
    w: usize,
    h: usize,
    tiles: bool,
) -> Vec<u8> {
    use exr::prelude::*;
    let blocks = if tiles {
        Blocks::Tiles(Vec2(4, 4))
    } else {
        Blocks::ScanLines
    };
    let encoding = Encoding {
        compression,
        blocks,
        line_order: LineOrder::Increasing,
    };
    let layer = Layer::new(
        (w, h),
        LayerAttributes::named("main"),
        encoding,
        SpecificChannels::rgb(|p: Vec2<usize>| (p.x() as f32 * 0.5, p.y() as f32 * 0.25, 1.5f32)),
    );
    let mut out = std::io::Cursor::new(Vec::new());
    Image::from_layer(layer)
        .write()
        .to_buffered(&mut out)
        .unwrap();
    out.into_inner()
}

fn ply(encoding: &str) -> Vec<u8> {
    let verts: [[f32; 6]; 4] = [
        [0.0, 0.0, 0.0, 0.0, 1.0, 0.0],
        [1.0, 0.0, 0.0, 0.0, 1.0, 0.0],
        [1.0, 0.0, -1.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, -1.0, 0.0, 1.0, 0.0],
    ];
    let mut out = format!(
        "ply\nformat {encoding} 1.0\ncomment a quad\nelement vertex 4\nproperty float x\nproperty float y\n\
         property float z\nproperty float nx\nproperty float ny\nproperty float nz\nproperty uchar red\n\
         property uchar green\nproperty uchar blue\nproperty float u\nproperty float v\n\
         element face 2\nproperty list uchar int vertex_indices\nelement edge 1\nproperty int vertex1\n\
         property int vertex2\nend_header\n"
    )
    .into_bytes();
    let big = encoding == "binary_big_endian";
    if encoding == "ascii" {
        for v in verts {
            out.extend_from_slice(
                format!(
                    "{} {} {} {} {} {} 200 100 50 {} {}\n",
                    v[0], v[1], v[2], v[3], v[4], v[5], v[0], -v[2]
                )
                .as_bytes(),
            );
        }
        out.extend_from_slice(b"3 0 1 2\n3 0 2 3\n0 1\n");
        return out;
    }
    let mut put = |b: &[u8]| {
        let mut b = b.to_vec();
        if big {
            b.reverse();
        }
        out.extend_from_slice(&b);
    };
    for v in verts {
        for c in v {
            put(&c.to_le_bytes());
        }
        put(&[200]);
        put(&[100]);
        put(&[50]);
        put(&v[0].to_le_bytes());
        put(&(-v[2]).to_le_bytes());
    }
    for f in [[0i32, 1, 2], [0, 2, 3]] {
        put(&[3]);
        for i in f {
            put(&i.to_le_bytes());
        }
    }
    put(&0i32.to_le_bytes());
    put(&1i32.to_le_bytes());
    out
}

fn base64(bytes: &[u8]) -> String {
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

/// A triangle: positions, normals, uvs (f32), then u16 indices.
fn triangle_bin() -> Vec<u8> {
    let mut b = Vec::new();
    for v in [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
        for c in v {
            b.extend_from_slice(&c.to_le_bytes());
        }
    }
    for _ in 0..3 {
        for c in [0.0f32, 0.0, 1.0] {
            b.extend_from_slice(&c.to_le_bytes());
        }
    }
    for v in [[0.0f32, 0.0], [1.0, 0.0], [0.0, 1.0]] {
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

fn gltf_json(buffer: &str, image: &str) -> String {
    format!(
        r#"{{"asset": {{"version": "2.0"}}, "scene": 0, "scenes": [{{"nodes": [0]}}],
"nodes": [{{"name": "parent", "mesh": 0, "children": [1], "translation": [0, 2, 0], "scale": [2, 2, 2]}},
          {{"name": "child", "mesh": 0, "rotation": [0, 0.7071, 0, 0.7071], "translation": [10, 0, 0]}}],
"meshes": [{{"name": "tri", "primitives": [{{"attributes": {{"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}}, "indices": 3, "material": 0}}]}}],
"materials": [{{"pbrMetallicRoughness": {{"baseColorFactor": [0.2, 0.4, 0.6, 1.0], "baseColorTexture": {{"index": 0}}}}}}],
"textures": [{{"source": 0}}],
"images": [{image}],
"buffers": [{buffer}],
"bufferViews": [{{"buffer": 0, "byteOffset": 0, "byteLength": 36}}, {{"buffer": 0, "byteOffset": 36, "byteLength": 36}},
                {{"buffer": 0, "byteOffset": 72, "byteLength": 24}}, {{"buffer": 0, "byteOffset": 96, "byteLength": 6}}],
"accessors": [
  {{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}},
  {{"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"}},
  {{"bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC2"}},
  {{"bufferView": 3, "componentType": 5123, "count": 3, "type": "SCALAR"}}
]}}"#
    )
}

fn glb(json: &str, bin: &[u8]) -> Vec<u8> {
    let mut j = json.as_bytes().to_vec();
    while !j.len().is_multiple_of(4) {
        j.push(b' ');
    }
    let mut b = bin.to_vec();
    while !b.len().is_multiple_of(4) {
        b.push(0);
    }
    let total = 12 + 8 + j.len() + 8 + b.len();
    let mut out = Vec::new();
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(j.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&j);
    out.extend_from_slice(&(b.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&b);
    out
}

fn main() {
    use exr::compression::Compression;

    // OBJ: a triangle with all attributes; a quad with a material library
    // that is not there; negative (relative) indices and a polygon.
    put("obj", "tri.obj", TRI_OBJ);
    put(
        "obj",
        "quad.obj",
        "mtllib none.mtl\no quad\nv 0 0 0\nv 1 0 0\nv 1 0 -1\nv 0 0 -1\nvn 0 1 0\nusemtl red\nf 1//1 2//1 3//1 4//1\n",
    );
    put(
        "obj",
        "relative.obj",
        "g a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf -4/-3 -3/-2 -2/-1\nf 2 4 3\nl 1 2\np 1\n",
    );

    // PLY in the three encodings.
    put("ply", "quad_ascii.ply", ply("ascii"));
    put("ply", "quad_le.ply", ply("binary_little_endian"));
    put("ply", "quad_be.ply", ply("binary_big_endian"));

    // OFF and its variants.
    put("off", "cube.off", CUBE_OFF);
    put(
        "off",
        "stcnoff.off",
        "STCNOFF 3 1 0\n0 0 0 0 0 1 1 0 0 1 0 0\n1 0 0 0 0 1 0 1 0 1 1 0\n0 1 0 0 0 1 0 0 1 1 0 1\n3 0 1 2 255 0 0\n",
    );
    put(
        "off",
        "bare.off",
        "# no header\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n",
    );

    // glTF: JSON with data URIs, and GLB with a binary chunk holding an image.
    let bin = triangle_bin();
    let png = png_bytes(2, 2);
    let uri = format!("data:application/octet-stream;base64,{}", base64(&bin));
    let image_uri = format!(r#"{{"uri": "data:image/png;base64,{}"}}"#, base64(&png));
    put(
        "gltf",
        "tri.gltf",
        gltf_json(
            &format!(r#"{{"byteLength": {}, "uri": "{uri}"}}"#, bin.len()),
            &image_uri,
        ),
    );
    put(
        "gltf",
        "file_texture.gltf",
        gltf_json(
            &format!(r#"{{"byteLength": {}, "uri": "{uri}"}}"#, bin.len()),
            r#"{"uri": "albedo.png"}"#,
        ),
    );
    let mut glb_bin = bin.clone();
    let image_offset = glb_bin.len();
    glb_bin.extend_from_slice(&png);
    let json = gltf_json(&format!(r#"{{"byteLength": {}}}"#, glb_bin.len()), r#"{"bufferView": 4, "mimeType": "image/png"}"#)
        .replace(
            r#"{"buffer": 0, "byteOffset": 96, "byteLength": 6}]"#,
            &format!(
                r#"{{"buffer": 0, "byteOffset": 96, "byteLength": 6}}, {{"buffer": 0, "byteOffset": {image_offset}, "byteLength": {}}}]"#,
                png.len()
            ),
        );
    put("gltf", "tri.glb", glb(&json, &glb_bin));

    // Panoramas.
    put("hdr", "grad.hdr", hdr_bytes(16, 8));
    put("hdr", "small.hdr", hdr_bytes(3, 2));
    put("hdr", "flat.hdr", b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 2\n\x80\x80\x80\x81\x80\x80\x80\x81\x80\x80\x80\x81\x80\x80\x80\x81");
    put("exr", "zip.exr", exr_bytes(Compression::ZIP16, 8, 4, false));
    put("exr", "piz.exr", exr_bytes(Compression::PIZ, 8, 4, false));
    put("exr", "rle.exr", exr_bytes(Compression::RLE, 8, 4, false));
    put(
        "exr",
        "none.exr",
        exr_bytes(Compression::Uncompressed, 4, 2, false),
    );
    put("exr", "tiles.exr", exr_bytes(Compression::ZIP1, 8, 8, true));
    put("exr", "b44.exr", exr_bytes(Compression::B44, 8, 4, false));

    // Cube faces: six faces split at |FACE|, of mixed formats.
    let sep = b"|FACE|";
    let mut mixed = Vec::new();
    let faces: Vec<Vec<u8>> = vec![
        png_bytes(2, 2),
        png_bytes(2, 2),
        jpeg_bytes(2, 2),
        hdr_bytes(2, 2),
        exr_bytes(Compression::ZIP1, 2, 2, false),
        png_bytes(2, 2),
    ];
    for (k, f) in faces.iter().enumerate() {
        if k > 0 {
            mixed.extend_from_slice(sep);
        }
        mixed.extend_from_slice(f);
    }
    put("cube_faces", "mixed", mixed);
    put("cube_faces", "one_png", png_bytes(4, 4));
    put("cube_faces", "one_jpeg", jpeg_bytes(8, 8));

    // Scene files.
    put(
        "scene_file",
        "full.toml",
        r#"[camera]
position = [0.0, 1.5, 4.0]
look_at = [0.0, 0.5, 0.0]
fov_y_deg = 45.0
up = [0.0, 1.0, 0.0]
near = 0.01

[environment]
uniform = [1.0, 1.0, 1.0]
intensity = 1.0

[[lights]]
type = "point"
position = [2.0, 3.0, 2.0]
color = [1.0, 1.0, 1.0]
intensity = 10.0

[[objects]]
shape = "plane"
size = [10.0, 10.0]
albedo = [0.8, 0.8, 0.8]

[[objects]]
shape = "box"
size = [1.0, 2.0, 1.0]
translate = [0.0, 1.0, 0.0]
rotate_deg = [0.0, 45.0, 0.0]

[[objects]]
shape = "sphere"
radius = 0.5
segments = 8
scale = [1.0, 2.0, 1.0]

[[objects]]
shape = "mesh"
path = "cube.off"
name = "cube"
specular = 0.5
shininess = 16.0

[ssdo]
samples = 16
radius = 0.5
method = "ssdo"
"#,
    );
    put(
        "scene_file",
        "file_env.toml",
        "[environment]\nfile = \"sky.hdr\"\nintensity = 2.0\n\n[[objects]]\nshape = \"mesh\"\npath = \"tri.obj\"\nscale = 2.0\n",
    );
    put(
        "scene_file",
        "sky.toml",
        "[environment]\nsky = { sun_elevation_deg = 30.0, sun_azimuth_deg = 120.0, sun_strength = 1.0 }\n\n[[objects]]\nshape = \"box\"\n",
    );
}
