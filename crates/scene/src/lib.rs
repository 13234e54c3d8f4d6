//! Scene description for ssdo: camera, lights, objects, environment, and the
//! loaders that build them from files. Nothing here knows about the GPU; the
//! renderer and the CPU reference both consume these types.

pub mod builtin;
pub mod camera;
pub mod environment;
pub mod error;
pub mod limits;
pub mod loaders;
pub mod mesh;
pub mod primitives;
pub mod scene_file;

/// In-memory entry points to the loaders, for the fuzz targets in `fuzz/`.
/// Not part of the supported interface: use [`Scene::load`] and
/// [`loaders`].
#[doc(hidden)]
pub mod fuzzing {
    use std::path::{Path, PathBuf};

    use crate::{EnvironmentSource, Material, Object, SceneError};

    /// [`crate::loaders::load_mesh_file`] on `bytes` as if read from `path`
    /// (whose extension picks the format); files the mesh refers to (an MTL,
    /// textures, glTF buffers) are still looked up beside `path`.
    pub fn load_mesh(path: &Path, bytes: &[u8]) -> Result<Vec<Object>, SceneError> {
        crate::loaders::load_mesh_bytes(path, bytes, &Material::default())
    }

    /// The objects and camera [`crate::builtin::framed`] makes of a bare
    /// mesh file (without generating its sky).
    pub fn frame(objects: Vec<Object>) -> (Vec<Object>, crate::Camera) {
        crate::builtin::fit(objects)
    }

    /// An `.hdr` or `.exr` panorama, as [`crate::loaders::load_environment`]
    /// decodes it, from `bytes` as if read from `path`.
    pub fn load_panorama(path: &Path, bytes: &[u8]) -> Result<EnvironmentSource, SceneError> {
        crate::loaders::decode_panorama(path, bytes)
    }

    /// A cube-face folder from six (file name, bytes) pairs in the order of
    /// [`crate::environment::CUBE_FACE_NAMES`], as if the files were in `dir`;
    /// each name's extension picks its face's format.
    pub fn load_cube_faces(
        dir: &Path,
        faces: &[(String, Vec<u8>)],
    ) -> Result<EnvironmentSource, SceneError> {
        let files: Vec<PathBuf> = faces.iter().map(|(name, _)| dir.join(name)).collect();
        let mut next = faces.iter().map(|(_, bytes)| bytes.clone());
        crate::loaders::images::decode_cube_faces(dir, &files, &mut |_| {
            Ok(next.next().unwrap_or_default())
        })
    }
}

use std::path::Path;

pub use camera::Camera;
pub use environment::{Environment, EnvironmentSource, HdrImage, IrradianceSh, SkyParams};
pub use error::SceneError;
pub use glam::{Mat4, Vec2, Vec3, Vec4};
pub use mesh::{Aabb, Material, Mesh, Object, Texture};

/// A point light: radiant intensity `intensity * color` (W/sr per unit colour).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointLight {
    pub position: Vec3,
    pub color: Vec3,
    pub intensity: f32,
    /// Radius of the emitting sphere, world units: 0 is a point (hard
    /// shadows), larger gives a penumbra.
    pub radius: f32,
    /// Whether the renderer's shadow maps shadow it (the reference always
    /// traces shadow rays: it is the truth).
    pub shadows: bool,
}

impl PointLight {
    /// A point of radius 0 that casts shadows.
    pub fn new(position: Vec3, color: Vec3, intensity: f32) -> PointLight {
        PointLight {
            position,
            color,
            intensity,
            radius: 0.0,
            shadows: true,
        }
    }

    /// Radiant intensity per colour channel.
    pub fn radiant_intensity(&self) -> Vec3 {
        self.color * self.intensity
    }
}

/// Default angular diameter of a directional light, degrees: the sun's.
pub const DEFAULT_SUN_ANGLE_DEG: f32 = 0.53;

/// A light at infinity, such as the sun: parallel light travelling along
/// `direction` from a disc of angular diameter `angle_deg`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DirectionalLight {
    /// The unit direction the light travels (from the light into the scene).
    pub direction: Vec3,
    pub color: Vec3,
    /// Irradiance on a surface facing the light = `intensity * color`.
    pub intensity: f32,
    /// Angular diameter of the light's disc, degrees (the penumbra).
    pub angle_deg: f32,
    /// Whether the renderer's shadow maps shadow it.
    pub shadows: bool,
}

impl DirectionalLight {
    /// A light travelling along `direction` (normalised here; it must not
    /// be zero) with the sun's angular size, casting shadows.
    pub fn new(direction: Vec3, color: Vec3, intensity: f32) -> DirectionalLight {
        DirectionalLight {
            direction: direction.normalize(),
            color,
            intensity,
            angle_deg: DEFAULT_SUN_ANGLE_DEG,
            shadows: true,
        }
    }

    /// Irradiance per colour channel on a surface facing the light.
    pub fn irradiance(&self) -> Vec3 {
        self.color * self.intensity
    }

    /// The unit direction towards the light.
    pub fn to_light(&self) -> Vec3 {
        -self.direction
    }
}

/// A loaded scene, everything in world space.
#[derive(Debug, Clone)]
pub struct Scene {
    /// A short name: the built-in name or the file stem.
    pub name: String,
    pub camera: Camera,
    pub environment: Environment,
    /// The point lights.
    pub lights: Vec<PointLight>,
    /// The directional lights (`type = "directional"` in a scene file).
    pub directional_lights: Vec<DirectionalLight>,
    pub objects: Vec<Object>,
    /// The `[ssdo]` table as `(key, value)` pairs, values in their TOML text form.
    /// The renderer interprets them; unknown keys are its error to report.
    pub parameters: Vec<(String, String)>,
}

impl Scene {
    /// Loads SCENE as the command line understands it: a built-in name, a
    /// `.toml` scene file, or a bare mesh file framed under the default sky.
    pub fn load(spec: &str) -> Result<Scene, SceneError> {
        if let Some(scene) = builtin::by_name(spec) {
            return Ok(scene);
        }
        let path = Path::new(spec);
        match loaders::extension(path).as_str() {
            "toml" => scene_file::load(path),
            _ if loaders::is_mesh_file(path) => {
                let objects = loaders::load_mesh_file(path, &Material::default())?;
                let scene = builtin::framed(file_stem(path), objects);
                if scene.objects.len() < 2 {
                    // Only the floor is left.
                    return Err(SceneError::invalid(
                        path,
                        "no triangle is left once the mesh is scaled to fit \
                         (its sizes span too many orders of magnitude)",
                    ));
                }
                Ok(scene)
            }
            _ if !path.exists() && !spec.contains(['/', '\\', '.']) => {
                Err(SceneError::UnknownBuiltin {
                    name: spec.to_string(),
                    known: builtin::NAMES.join(", "),
                })
            }
            _ => Err(SceneError::UnsupportedSceneKind(path.to_path_buf())),
        }
    }

    /// Bounds of all geometry.
    pub fn bounds(&self) -> Aabb {
        let mut b = Aabb::empty();
        for o in &self.objects {
            b = b.union(&o.mesh.bounds());
        }
        b
    }

    /// An error for commands that measure geometry (compare, reference,
    /// bench) when the scene has none: `render` and `view` accept a scene
    /// without objects and show its environment.
    pub fn require_objects(&self, command: &str) -> Result<(), String> {
        if self.objects.is_empty() {
            return Err(format!(
                "scene '{}' has no objects: nothing for {command} to measure \
                 (render or view show its environment)",
                self.name
            ));
        }
        Ok(())
    }

    pub fn triangle_count(&self) -> usize {
        self.objects.iter().map(|o| o.mesh.triangle_count()).sum()
    }
}

pub(crate) fn file_stem(path: &Path) -> String {
    path.file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("scene")
        .to_string()
}
