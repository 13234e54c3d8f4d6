//! What the fuzz targets share: a private working folder, and the checks
//! every result must pass (an error is one line naming the file; a mesh
//! keeps the invariants of `Mesh::sanitized`; an image has as many pixels as
//! its size says, all finite and non-negative).

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use ssdo_scene::environment::{EnvironmentSource, HdrImage};
use ssdo_scene::limits::{MAX_IMAGE_DIMENSION, MAX_IMAGE_PIXELS, MAX_TRIANGLES};
use ssdo_scene::{Object, SceneError};

/// A folder of this process's own, under /dev/shm when there is one, made
/// the current directory on first use, so that relative paths a fuzzed file
/// names resolve inside it. It holds a few small valid files a fuzzed scene
/// or mesh may refer to: `cube.off`, `tri.obj`, `sky.hdr`, `albedo.png`.
pub fn workdir() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let base = if Path::new("/dev/shm").is_dir() {
            PathBuf::from("/dev/shm")
        } else {
            std::env::temp_dir()
        };
        let dir = base.join(format!("ssdo-fuzz-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("create the fuzz working folder");
        std::fs::write(dir.join("cube.off"), CUBE_OFF).unwrap();
        std::fs::write(dir.join("tri.obj"), TRI_OBJ).unwrap();
        std::fs::write(dir.join("sky.hdr"), hdr_bytes(8, 4)).unwrap();
        std::fs::write(dir.join("albedo.png"), png_bytes(2, 2)).unwrap();
        std::env::set_current_dir(&dir).expect("enter the fuzz working folder");
        dir
    })
}

pub const CUBE_OFF: &str = "OFF\n8 6 12\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n\
    4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 2 3 7 6\n4 1 2 6 5\n4 0 4 7 3\n";

pub const TRI_OBJ: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf 1/1/1 2/1/1 3/1/1\n";

/// A `w` x `h` Radiance HDR image with a gradient.
pub fn hdr_bytes(w: usize, h: usize) -> Vec<u8> {
    let pixels: Vec<image::Rgb<f32>> = (0..w * h)
        .map(|i| image::Rgb([(i % w) as f32 * 0.25, 0.5, 1.0]))
        .collect();
    let mut out = Vec::new();
    image::codecs::hdr::HdrEncoder::new(&mut out)
        .encode(&pixels, w, h)
        .unwrap();
    out
}

/// A `w` x `h` RGBA PNG.
pub fn png_bytes(w: u32, h: u32) -> Vec<u8> {
    let img = image::RgbaImage::from_fn(w, h, |x, y| {
        image::Rgba([x as u8 * 60, y as u8 * 60, 90, 255])
    });
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png).unwrap();
    out.into_inner()
}

/// An error must be one line that names `file` (a file name, or any file
/// when `None`).
pub fn check_error(e: &SceneError, file: Option<&str>) {
    let msg = e.to_string();
    assert!(
        !msg.contains('\n') && !msg.contains('\r'),
        "not one line: {msg:?}"
    );
    assert!(!msg.trim().is_empty(), "empty message");
    // A panic the loaders caught (the guard around third-party decoders
    // keeps it quiet, so look for its message): still a bug to find.
    assert!(
        !msg.contains("failed on this file"),
        "a caught panic: {msg}"
    );
    if let Some(name) = file {
        assert!(msg.contains(name), "does not name {name}: {msg}");
    }
}

/// The invariants of a loaded mesh file: at least one object, each with
/// triangles, every index in range, finite positions, unit normals, one per
/// vertex, uvs empty or one per vertex, and the budgets held.
pub fn check_objects(objects: &[Object]) {
    assert!(!objects.is_empty(), "loaded, but no objects");
    let mut triangles = 0usize;
    for o in objects {
        let m = &o.mesh;
        assert!(m.triangle_count() > 0, "{}: an empty object", o.name);
        assert_eq!(m.indices.len() % 3, 0, "{}: a partial triangle", o.name);
        let n = m.positions.len();
        assert!(
            m.indices.iter().all(|&i| (i as usize) < n),
            "{}: index out of range",
            o.name
        );
        assert!(
            m.positions.iter().all(|p| p.is_finite()),
            "{}: non-finite position",
            o.name
        );
        assert_eq!(m.normals.len(), n, "{}: normals", o.name);
        assert!(
            m.normals
                .iter()
                .all(|v| v.is_finite() && (v.length() - 1.0).abs() < 1e-3),
            "{}: a normal that is not unit length",
            o.name
        );
        assert!(m.uvs.is_empty() || m.uvs.len() == n, "{}: uvs", o.name);
        assert!(
            m.uvs.iter().all(|v| v.is_finite()),
            "{}: non-finite uv",
            o.name
        );
        let a = o.material.albedo;
        assert!(
            a.is_finite() && a.min_element() >= 0.0 && a.max_element() <= 1.0,
            "{}: albedo {a}",
            o.name
        );
        if let Some(t) = &o.material.albedo_texture {
            assert_eq!(t.rgba8.len(), t.width as usize * t.height as usize * 4);
            assert!(
                t.width > 0
                    && t.height > 0
                    && t.width <= MAX_IMAGE_DIMENSION
                    && t.height <= MAX_IMAGE_DIMENSION
            );
        }
        triangles += m.triangle_count();
    }
    assert!(triangles <= MAX_TRIANGLES, "{triangles} triangles");
}

fn check_image(img: &HdrImage) {
    assert!(img.width > 0 && img.height > 0, "empty image");
    assert!(img.width <= MAX_IMAGE_DIMENSION && img.height <= MAX_IMAGE_DIMENSION);
    assert!(u64::from(img.width) * u64::from(img.height) <= MAX_IMAGE_PIXELS);
    assert_eq!(img.pixels.len(), img.width as usize * img.height as usize);
    assert!(
        img.pixels
            .iter()
            .flatten()
            .all(|v| v.is_finite() && *v >= 0.0),
        "a sample that is not radiance"
    );
}

/// The invariants of a loaded environment.
pub fn check_environment(env: &EnvironmentSource) {
    match env {
        EnvironmentSource::Uniform(c) => assert!(c.is_finite() && c.min_element() >= 0.0),
        EnvironmentSource::Equirect(img) => check_image(img),
        EnvironmentSource::CubeFaces(faces) => {
            let mut pixels = 0u64;
            for f in faces.iter() {
                check_image(f);
                assert_eq!(f.width, f.height, "a cube face that is not square");
                assert_eq!(f.width, faces[0].width, "cube faces of different sizes");
                pixels += u64::from(f.width) * u64::from(f.height);
            }
            assert!(pixels <= MAX_IMAGE_PIXELS);
        }
    }
}

/// A mesh target's whole check: load `bytes` as `name` in the working folder.
pub fn fuzz_mesh(name: &str, bytes: &[u8]) {
    let path = workdir().join(name);
    match ssdo_scene::fuzzing::load_mesh(&path, bytes) {
        Ok(objects) => {
            check_objects(&objects);
            // As `Scene::load` frames a bare mesh file: scaled to fit, the
            // floor added; still finite, with a valid camera.
            let (objects, camera) = ssdo_scene::fuzzing::frame(objects);
            check_objects(&objects);
            assert!(camera.validate().is_ok(), "{camera:?}");
        }
        // A referenced file (an MTL, a texture, a buffer) may be the one named.
        Err(e) => check_error(&e, None),
    }
}

/// A panorama target's whole check.
pub fn fuzz_panorama(name: &str, bytes: &[u8]) {
    let path = workdir().join(name);
    match ssdo_scene::fuzzing::load_panorama(&path, bytes) {
        Ok(env) => check_environment(&env),
        Err(e) => check_error(&e, Some(name)),
    }
}
