//! Cube faces written from the OpenGL cube-map table itself, not from the
//! project's own mapping, so that a test built on them cannot agree with a
//! wrong mapping by construction. Shared by the scene, render and reference
//! tests (`#[path]`), it needs only `glam`, `image`, the standard library and
//! the scene crate's loader.
#![allow(dead_code)] // each test binary uses a different subset

use std::path::{Path, PathBuf};

use glam::Vec3;
use ssdo_scene::environment::{Environment, EnvironmentSource};
use ssdo_scene::loaders::load_environment;

/// File names of the six faces, in the order a course program lists and
/// uploads them: right, left, top, bottom, back, front to +X, −X, +Y, −Y,
/// +Z, −Z.
pub const GL_FACES: [&str; 6] = ["right", "left", "top", "bottom", "back", "front"];

/// The direction (not normalised) of face coordinates (s, t) in [0, 1]² on
/// `face` of [`GL_FACES`], s rightwards and t downwards in the image as
/// stored, by the OpenGL major-axis table (OpenGL 4.6 core, table 8.19):
///
/// | face | sc  | tc  | ma  |
/// |------|-----|-----|-----|
/// | +X   | −rz | −ry | rx  |
/// | −X   | +rz | −ry | rx  |
/// | +Y   | +rx | +rz | ry  |
/// | −Y   | +rx | −rz | ry  |
/// | +Z   | +rx | −ry | rz  |
/// | −Z   | −rx | −ry | rz  |
///
/// with s = (sc/|ma| + 1)/2, t = (tc/|ma| + 1)/2, solved for r at |ma| = 1.
pub fn gl_direction(face: usize, s: f32, t: f32) -> Vec3 {
    let (sc, tc) = (2.0 * s - 1.0, 2.0 * t - 1.0);
    match face {
        0 => Vec3::new(1.0, -tc, -sc),
        1 => Vec3::new(-1.0, -tc, sc),
        2 => Vec3::new(sc, 1.0, tc),
        3 => Vec3::new(sc, -1.0, -tc),
        4 => Vec3::new(sc, -tc, 1.0),
        5 => Vec3::new(-sc, -tc, -1.0),
        _ => panic!("no face {face}"),
    }
}

/// The colour a direction-coded cube holds towards unit `d`: (d + 1)/2,
/// linear in d, so that even an order-2 SH reproduces it.
pub fn direction_colour(d: Vec3) -> Vec3 {
    (d + 1.0) * 0.5
}

/// A smooth function of direction in (0, 1) with detail at every scale the
/// tests look at: a seamless skybox when written through [`GL_FACES`], and
/// one whose faces, taken mirrored or in another order, break at the edges.
pub fn smooth_sky(d: Vec3) -> Vec3 {
    let d = d.normalize();
    Vec3::new(
        0.5 + 0.4 * (2.3 * d.x + 1.1 * d.y - 0.7 * d.z + 0.4).sin(),
        0.5 + 0.4 * (1.7 * d.z - 2.1 * d.x * d.y + 0.3).cos(),
        0.5 + 0.3 * d.y + 0.15 * (3.1 * d.x + 2.5 * d.z).sin(),
    )
}

/// The sRGB encoding of a linear value in [0, 1].
pub fn srgb_encode(c: f32) -> f32 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.003_130_8 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// A folder in the system's temporary directory, removed on drop.
pub struct ScratchDir(pub PathBuf);

impl ScratchDir {
    pub fn new(name: &str) -> ScratchDir {
        let path = std::env::temp_dir().join(format!(
            "ssdo-{name}-{}-{:?}",
            std::process::id(),
            std::thread::current().id()
        ));
        let _ = std::fs::remove_dir_all(&path);
        std::fs::create_dir_all(&path).unwrap();
        ScratchDir(path)
    }

    pub fn path(&self) -> &Path {
        &self.0
    }
}

impl Drop for ScratchDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Writes six `size`² faces of `radiance` (linear, in [0, 1]) into `dir` as
/// 16-bit PNGs named after [`GL_FACES`], each texel the radiance towards its
/// centre by [`gl_direction`]. PNG faces are read as sRGB, so they are
/// written sRGB-encoded; 16 bits keep the round trip within 1e-4.
pub fn write_gl_faces(dir: &Path, size: u32, radiance: impl Fn(Vec3) -> Vec3) {
    for (face, name) in GL_FACES.iter().enumerate() {
        let img = image::ImageBuffer::<image::Rgb<u16>, Vec<u16>>::from_fn(size, size, |x, y| {
            let s = (x as f32 + 0.5) / size as f32;
            let t = (y as f32 + 0.5) / size as f32;
            let c = radiance(gl_direction(face, s, t).normalize());
            image::Rgb(
                c.to_array()
                    .map(|v| (srgb_encode(v) * 65535.0).round() as u16),
            )
        });
        img.save(dir.join(format!("{name}.png"))).unwrap();
    }
}

/// Writes an equirectangular panorama of `radiance` as a Radiance `.hdr`
/// (shared-exponent RGB, within 0.4 % of the largest channel): column
/// u = ½ + atan2(x, −z)/2π (−Z at the centre, +X at three quarters), row
/// v = acos(y)/π (+Y along the top), written out here from the convention
/// rather than taken from the project.
pub fn write_equirect_hdr(
    path: &Path,
    width: usize,
    height: usize,
    radiance: impl Fn(Vec3) -> Vec3,
) {
    let pixels: Vec<image::Rgb<f32>> = (0..width * height)
        .map(|i| {
            let u = ((i % width) as f32 + 0.5) / width as f32;
            let v = ((i / width) as f32 + 0.5) / height as f32;
            let phi = (u - 0.5) * std::f32::consts::TAU;
            let theta = v * std::f32::consts::PI;
            let d = Vec3::new(
                theta.sin() * phi.sin(),
                theta.cos(),
                -theta.sin() * phi.cos(),
            );
            image::Rgb(radiance(d).to_array())
        })
        .collect();
    let file = std::fs::File::create(path).unwrap();
    image::codecs::hdr::HdrEncoder::new(std::io::BufWriter::new(file))
        .encode(&pixels, width, height)
        .unwrap();
}

/// Directions across the whole cube: the six face centres, the twelve edge
/// midpoints, the eight corners, and points on every edge and in every
/// face away from the middle.
pub fn probe_directions() -> Vec<Vec3> {
    let mut dirs = Vec::new();
    for x in [-1.0f32, 0.0, 1.0] {
        for y in [-1.0f32, 0.0, 1.0] {
            for z in [-1.0f32, 0.0, 1.0] {
                if (x, y, z) != (0.0, 0.0, 0.0) {
                    dirs.push(Vec3::new(x, y, z));
                }
            }
        }
    }
    for face in 0..6 {
        for (s, t) in [
            (0.2, 0.3),
            (0.75, 0.6),
            (0.05, 0.5),
            (0.5, 0.97),
            (0.9, 0.1),
        ] {
            dirs.push(gl_direction(face, s, t));
        }
    }
    dirs.into_iter().map(Vec3::normalize).collect()
}

/// An environment of `source` at intensity 1, as a scene holds it.
pub fn test_environment(source: EnvironmentSource) -> Environment {
    Environment {
        source,
        sky: None,
        intensity: 1.0,
        description: "test".into(),
    }
}

/// Faces of `radiance` written by the OpenGL table into a scratch folder
/// `name`, loaded through the normal loader as cube faces.
pub fn load_gl_cube(name: &str, size: u32, radiance: impl Fn(Vec3) -> Vec3) -> Environment {
    let dir = ScratchDir::new(name);
    write_gl_faces(dir.path(), size, radiance);
    let source = load_environment(dir.path()).unwrap_or_else(|e| panic!("{e}"));
    assert!(matches!(source, EnvironmentSource::CubeFaces(_)));
    test_environment(source)
}
