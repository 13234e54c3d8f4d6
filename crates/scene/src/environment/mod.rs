//! Environment light: where it comes from (a colour, a panorama, six cube
//! faces, a procedural sky) and the CPU lookups the reference renderer and the
//! GPU upload both start from.

mod sh;
mod sky;
pub mod sun;

use std::sync::Arc;

use glam::{Vec2, Vec3};

pub use sh::{CubeProjection, IrradianceSh, PanoramaProjection, ShSums, sh9_basis};
pub use sky::SkyParams;
pub use sun::SunSplit;

/// A linear RGB float image, row 0 at the top.
#[derive(Debug, Clone, PartialEq)]
pub struct HdrImage {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<[f32; 3]>,
}

impl HdrImage {
    pub fn new(width: u32, height: u32, pixels: Vec<[f32; 3]>) -> Self {
        assert_eq!(pixels.len(), width as usize * height as usize);
        HdrImage {
            width,
            height,
            pixels,
        }
    }

    pub fn texel(&self, x: u32, y: u32) -> Vec3 {
        Vec3::from(self.pixels[(y * self.width + x) as usize])
    }

    /// Bilinear lookup at `uv` in [0, 1]² (texel centres at (i + 0.5) / size);
    /// `wrap_u` repeats horizontally (panoramas), otherwise edges clamp.
    pub fn bilinear(&self, uv: Vec2, wrap_u: bool) -> Vec3 {
        let x = uv.x * self.width as f32 - 0.5;
        let y = (uv.y * self.height as f32 - 0.5).clamp(0.0, self.height as f32 - 1.0);
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let w = self.width as i64;
        let col = |xi: i64| -> u32 {
            if wrap_u {
                xi.rem_euclid(w) as u32
            } else {
                xi.clamp(0, w - 1) as u32
            }
        };
        let (xa, xb) = (col(x0 as i64), col(x0 as i64 + 1));
        let ya = y0 as u32;
        let yb = (ya + 1).min(self.height - 1);
        let top = self.texel(xa, ya).lerp(self.texel(xb, ya), fx);
        let bottom = self.texel(xa, yb).lerp(self.texel(xb, yb), fx);
        top.lerp(bottom, fy)
    }
}

/// The six cube faces in layer order, +X, −X, +Y, −Y, +Z, −Z, addressed as
/// OpenGL and Vulkan address a cube map: the major-axis selection table
/// applied to the world direction itself (see [`dir_to_cube`]). `front` is
/// what a camera looking down −Z sees, as OpenGL stores it; `back` is +Z.
pub const CUBE_FACE_NAMES: [&str; 6] = ["right", "left", "top", "bottom", "back", "front"];

/// Where environment radiance comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum EnvironmentSource {
    /// The same radiance from every direction.
    Uniform(Vec3),
    /// An equirectangular panorama: -Z at the centre column, +X at three
    /// quarters, +Y along the top row.
    Equirect(Arc<HdrImage>),
    /// Six square faces in the layer order and orientation of
    /// [`CUBE_FACE_NAMES`].
    CubeFaces(Arc<[HdrImage; 6]>),
}

/// The environment of a scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Environment {
    pub source: EnvironmentSource,
    /// The procedural sky this environment was generated from, if any.
    pub sky: Option<SkyParams>,
    /// Radiance scale the scene file asks for (`[environment] intensity`).
    /// [`Environment::radiance`] does not apply it: the renderer and the
    /// reference multiply by the intensity in effect, which a user may change.
    pub intensity: f32,
    /// Where it came from, for messages and cache keys.
    pub description: String,
}

impl Environment {
    pub fn uniform(color: Vec3) -> Self {
        Environment {
            source: EnvironmentSource::Uniform(color),
            sky: None,
            intensity: 1.0,
            description: format!("uniform [{}, {}, {}]", color.x, color.y, color.z),
        }
    }

    pub fn sky(params: SkyParams) -> Self {
        Environment {
            source: EnvironmentSource::Equirect(Arc::new(params.to_equirect(1024, 512))),
            sky: Some(params),
            intensity: 1.0,
            description: format!(
                "sky (sun elevation {} deg, azimuth {} deg)",
                params.sun_elevation_deg, params.sun_azimuth_deg
            ),
        }
    }

    /// Radiance arriving from direction `dir` (unit, world space), at full
    /// resolution (bilinear in the source image), before `intensity`.
    pub fn radiance(&self, dir: Vec3) -> Vec3 {
        match &self.source {
            EnvironmentSource::Uniform(c) => *c,
            EnvironmentSource::Equirect(img) => img.bilinear(dir_to_equirect(dir), true),
            EnvironmentSource::CubeFaces(faces) => {
                let (face, uv) = dir_to_cube(dir);
                faces[face].bilinear(uv, false)
            }
        }
    }

    /// Spherical-harmonic (order 2) irradiance of the unscaled radiance.
    pub fn irradiance_sh(&self) -> IrradianceSh {
        sh::project(self)
    }

    /// Largest radiance anywhere in the source, before `intensity`.
    pub fn max_radiance(&self) -> f32 {
        let max3 = |p: &[f32; 3]| p[0].max(p[1]).max(p[2]);
        match &self.source {
            EnvironmentSource::Uniform(c) => c.max_element(),
            EnvironmentSource::Equirect(img) => img.pixels.iter().map(max3).fold(0.0, f32::max),
            EnvironmentSource::CubeFaces(f) => f
                .iter()
                .flat_map(|i| i.pixels.iter())
                .map(max3)
                .fold(0.0, f32::max),
        }
    }
}

/// Direction to equirectangular coordinates in [0, 1]²: u = 0.5 at -Z,
/// 0.75 at +X; v = 0 at +Y.
pub fn dir_to_equirect(d: Vec3) -> Vec2 {
    let u = 0.5 + d.x.atan2(-d.z) / std::f32::consts::TAU;
    let v = d.y.clamp(-1.0, 1.0).acos() / std::f32::consts::PI;
    Vec2::new(u, v)
}

/// Inverse of [`dir_to_equirect`].
pub fn equirect_to_dir(uv: Vec2) -> Vec3 {
    let phi = (uv.x - 0.5) * std::f32::consts::TAU;
    let theta = uv.y * std::f32::consts::PI;
    Vec3::new(
        theta.sin() * phi.sin(),
        theta.cos(),
        -theta.sin() * phi.cos(),
    )
}

/// World direction to (layer, uv) of a cube map laid out as
/// [`CUBE_FACE_NAMES`]: the OpenGL / Vulkan major-axis selection table
/// (face, sc, tc, ma) applied to the direction itself, s = (sc/|ma| + 1)/2
/// rightwards and t = (tc/|ma| + 1)/2 downwards in the image as stored
/// (first row at the top).
pub fn dir_to_cube(d: Vec3) -> (usize, Vec2) {
    let a = d.abs();
    let (face, sc, tc, ma) = if a.x >= a.y && a.x >= a.z {
        if d.x >= 0.0 {
            (0, -d.z, -d.y, a.x)
        } else {
            (1, d.z, -d.y, a.x)
        }
    } else if a.y >= a.z {
        if d.y >= 0.0 {
            (2, d.x, d.z, a.y)
        } else {
            (3, d.x, -d.z, a.y)
        }
    } else if d.z >= 0.0 {
        (4, d.x, -d.y, a.z)
    } else {
        (5, -d.x, -d.y, a.z)
    };
    let ma = ma.max(1e-30);
    (
        face,
        Vec2::new(0.5 * (sc / ma + 1.0), 0.5 * (tc / ma + 1.0)),
    )
}

/// Inverse of [`dir_to_cube`] (not normalised).
pub fn cube_to_dir(face: usize, uv: Vec2) -> Vec3 {
    let sc = 2.0 * uv.x - 1.0;
    let tc = 2.0 * uv.y - 1.0;
    match face {
        0 => Vec3::new(1.0, -tc, -sc),
        1 => Vec3::new(-1.0, -tc, sc),
        2 => Vec3::new(sc, 1.0, tc),
        3 => Vec3::new(sc, -1.0, -tc),
        4 => Vec3::new(sc, -tc, 1.0),
        _ => Vec3::new(-sc, -tc, -1.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equirect_mapping_round_trips_and_has_its_landmarks() {
        assert!((dir_to_equirect(-Vec3::Z) - Vec2::new(0.5, 0.5)).length() < 1e-6);
        assert!((dir_to_equirect(Vec3::X) - Vec2::new(0.75, 0.5)).length() < 1e-6);
        assert!(dir_to_equirect(Vec3::Y).y < 1e-6);
        for d in [Vec3::new(0.3, 0.5, -0.8), Vec3::new(-0.9, -0.1, 0.4)] {
            let d = d.normalize();
            assert!((equirect_to_dir(dir_to_equirect(d)) - d).length() < 1e-5);
        }
    }

    #[test]
    fn cube_mapping_round_trips_and_picks_the_major_axis() {
        let axes = [Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z];
        for (i, a) in axes.iter().enumerate() {
            let (f, uv) = dir_to_cube(*a);
            assert_eq!(f, i);
            assert!((uv - Vec2::splat(0.5)).length() < 1e-6);
        }
        for d in [
            Vec3::new(0.3, 0.5, -0.8),
            Vec3::new(-0.9, -0.1, 0.4),
            Vec3::new(0.1, -0.9, 0.2),
        ] {
            let d = d.normalize();
            let (f, uv) = dir_to_cube(d);
            assert!((cube_to_dir(f, uv).normalize() - d).length() < 1e-5);
        }
        // The OpenGL table, corner by corner: the top-left texel (s, t) =
        // (0, 0) of each face lies where sc = tc = -1 of its row says.
        let top_left = [
            Vec3::new(1.0, 1.0, 1.0),   // +X: sc = -z, tc = -y
            Vec3::new(-1.0, 1.0, -1.0), // -X: sc = +z, tc = -y
            Vec3::new(-1.0, 1.0, -1.0), // +Y: sc = +x, tc = +z
            Vec3::new(-1.0, -1.0, 1.0), // -Y: sc = +x, tc = -z
            Vec3::new(-1.0, 1.0, 1.0),  // +Z: sc = +x, tc = -y
            Vec3::new(1.0, 1.0, -1.0),  // -Z: sc = -x, tc = -y
        ];
        for (f, want) in top_left.iter().enumerate() {
            let d = cube_to_dir(f, Vec2::ZERO);
            assert!((d - *want).length() < 1e-6, "face {f}: {d} vs {want}");
        }
        // `front` (-Z) as OpenGL stores it: a camera looking down -Z with +X
        // to its right finds the image's first column on its right, the
        // first row at the top.
        assert_eq!(CUBE_FACE_NAMES[5], "front");
        let (f, uv) = dir_to_cube(Vec3::new(0.5, 0.5, -1.0).normalize());
        assert_eq!(f, 5);
        assert!(uv.x < 0.5 && uv.y < 0.5, "{uv}");
        // The bottom edge of the top image meets the back image (+Z).
        let d = cube_to_dir(2, Vec2::new(0.5, 1.0));
        assert!(d.z > 0.0 && d.y > 0.0);
    }
}
