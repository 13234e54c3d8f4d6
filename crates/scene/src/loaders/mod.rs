//! Loaders for the files a scene can name: meshes (OBJ, glTF / GLB, PLY,
//! OFF) and environments (Radiance HDR, OpenEXR, a folder of six cube faces).
//! Every loader checks sizes against [`crate::limits`] before allocating and
//! reports problems as one-line [`SceneError`]s.

use std::path::Path;

use crate::SceneError;
use crate::environment::EnvironmentSource;
use crate::mesh::{Material, Object};

/// Loads a mesh file as objects in the file's own coordinates (glTF node
/// transforms applied). `default_material` is used where the file has none.
pub fn load_mesh_file(path: &Path, default_material: &Material) -> Result<Vec<Object>, SceneError> {
    let _ = default_material;
    Err(SceneError::invalid(
        path,
        "mesh loading is not available yet",
    ))
}

/// Loads an environment: an equirectangular `.hdr` or `.exr` panorama, or a
/// folder holding six cube faces (see [`crate::environment::CUBE_FACE_NAMES`]).
pub fn load_environment(path: &Path) -> Result<EnvironmentSource, SceneError> {
    Err(SceneError::invalid(
        path,
        "environment loading is not available yet",
    ))
}
