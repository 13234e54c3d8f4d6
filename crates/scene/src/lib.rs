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
}

impl PointLight {
    /// Radiant intensity per colour channel.
    pub fn radiant_intensity(&self) -> Vec3 {
        self.color * self.intensity
    }
}

/// A loaded scene, everything in world space.
#[derive(Debug, Clone)]
pub struct Scene {
    /// A short name: the built-in name or the file stem.
    pub name: String,
    pub camera: Camera,
    pub environment: Environment,
    pub lights: Vec<PointLight>,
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
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase())
            .unwrap_or_default();
        match ext.as_str() {
            "toml" => scene_file::load(path),
            "obj" | "gltf" | "glb" | "ply" | "off" => {
                let objects = loaders::load_mesh_file(path, &Material::default())?;
                Ok(builtin::framed(file_stem(path), objects))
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
