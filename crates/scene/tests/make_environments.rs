//! Writes large environments for measuring load times, and the seamless
//! stand-in skybox of the README's picture, into the folder named by
//! `SSDO_ENV_OUT`. Not part of the suite (they are `#[ignore]`d):
//!
//! ```sh
//! SSDO_ENV_OUT=/tmp/envs cargo test --release -p ssdo-scene \
//!     --test make_environments -- --ignored
//! ```
//!
//! `docs/images/skybox-edges.png` is the stand-in seen by four empty scenes,
//! `[camera] position = [0, 0, 0]`, `fov_y_deg = 90`, `look_at` (1, 0, −1),
//! (−1, 1, −1), (−1, 0, 1) and (1, −1, 1), `[environment] file =
//! "/tmp/envs/standin"`, each `ssdo render --width 320 --height 240`, joined
//! 2 x 2 with ImageMagick's `montage`.

#[path = "common/gl_cube.rs"]
mod gl_cube;

use std::path::PathBuf;

use gl_cube::*;
use glam::Vec3;

fn out_dir(sub: &str) -> PathBuf {
    let root = std::env::var_os("SSDO_ENV_OUT").expect("set SSDO_ENV_OUT to a folder");
    let dir = PathBuf::from(root).join(sub);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The stand-in's radiance: the smooth test sky under a grid of meridians
/// every 30 degrees and parallels every 15, so that a seam, a mirrored face
/// or a face in the wrong place shows as a broken line.
fn gridded_sky(d: Vec3) -> Vec3 {
    let d = d.normalize();
    let bearing = d.x.atan2(-d.z).to_degrees();
    let height = d.y.clamp(-1.0, 1.0).asin().to_degrees();
    let near = |v: f32, step: f32| {
        let r = v.rem_euclid(step);
        r.min(step - r)
    };
    // Meridians thin out towards the poles as the angle between them does.
    let meridian = near(bearing, 30.0) * height.to_radians().cos();
    let line = meridian.min(near(height, 15.0));
    let shade = 0.25 + 0.75 * (line / 0.6).clamp(0.0, 1.0);
    // North (−Z, bearing 0) marked by a warm band above the horizon.
    let mark = if bearing.abs() < 8.0 && (5.0..25.0).contains(&height) {
        Vec3::new(0.4, 0.1, -0.3)
    } else {
        Vec3::ZERO
    };
    ((smooth_sky(d) + mark) * shade).clamp(Vec3::ZERO, Vec3::ONE)
}

fn write_jpeg_faces(dir: &std::path::Path, size: u32, radiance: impl Fn(Vec3) -> Vec3 + Sync) {
    for (face, name) in GL_FACES.iter().enumerate() {
        let img = image::RgbImage::from_fn(size, size, |x, y| {
            let s = (x as f32 + 0.5) / size as f32;
            let t = (y as f32 + 0.5) / size as f32;
            let c = radiance(gl_direction(face, s, t).normalize());
            image::Rgb(c.to_array().map(|v| (srgb_encode(v) * 255.0).round() as u8))
        });
        let file = std::fs::File::create(dir.join(format!("{name}.jpg"))).unwrap();
        let mut w = std::io::BufWriter::new(file);
        image::codecs::jpeg::JpegEncoder::new_with_quality(&mut w, 90)
            .encode_image(&img)
            .unwrap();
    }
}

/// The seamless stand-in for a course skybox: six 512² JPEGs.
#[test]
#[ignore]
fn stand_in_skybox() {
    write_jpeg_faces(&out_dir("standin"), 512, gridded_sky);
}

/// A course-sized skybox: six 2048² JPEGs.
#[test]
#[ignore]
fn large_skybox() {
    write_jpeg_faces(&out_dir("skybox2048"), 2048, gridded_sky);
}

/// An 8192 x 4096 panorama as a ZIP-compressed half-float OpenEXR.
#[test]
#[ignore]
fn large_panorama() {
    use exr::prelude::*;
    let (w, h) = (8192usize, 4096usize);
    let channels = SpecificChannels::rgb(|p: Vec2<usize>| {
        let u = (p.x() as f32 + 0.5) / w as f32;
        let v = (p.y() as f32 + 0.5) / h as f32;
        let phi = (u - 0.5) * std::f32::consts::TAU;
        let theta = v * std::f32::consts::PI;
        let d = Vec3::new(
            theta.sin() * phi.sin(),
            theta.cos(),
            -theta.sin() * phi.cos(),
        );
        let c = gridded_sky(d) * 2.0;
        (f16::from_f32(c.x), f16::from_f32(c.y), f16::from_f32(c.z))
    });
    let encoding = Encoding {
        compression: Compression::ZIP16,
        blocks: Blocks::ScanLines,
        line_order: LineOrder::Increasing,
    };
    let layer = Layer::new((w, h), LayerAttributes::named("rgb"), encoding, channels);
    Image::from_layer(layer)
        .write()
        .to_file(out_dir("panorama").join("panorama8k.exr"))
        .unwrap();
}
