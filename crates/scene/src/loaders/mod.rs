//! Loaders for the files a scene can name: meshes (OBJ, glTF / GLB, PLY,
//! OFF) and environments (Radiance HDR, OpenEXR, a folder of six cube faces).
//! Every loader checks sizes against [`crate::limits`] before allocating and
//! reports problems as one-line [`SceneError`]s.
//!
//! Policy for bad geometry, the same for every format: each object goes
//! through [`Mesh::sanitized`](crate::mesh::Mesh::sanitized) (triangles with
//! an index out of range, a non-finite corner or zero area are dropped;
//! missing or broken normals become smooth normals; broken texture
//! coordinates are dropped). An object with no triangles left is dropped, and
//! a file whose every object is empty is an error.

mod gltf;
mod images;
mod obj;
mod off;
mod ply;

use std::fmt::Display;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;

use crate::SceneError;
use crate::environment::EnvironmentSource;
use crate::limits::{MAX_FILE_BYTES, MAX_TRIANGLES, MAX_VERTICES};
use crate::mesh::{Material, Object};

/// Mesh file extensions [`load_mesh_file`] understands (lower case).
const MESH_EXTENSIONS: &str = ".obj, .gltf, .glb, .ply or .off";

/// Loads a mesh file as objects in the file's own coordinates (glTF node
/// transforms applied). `default_material` is used where the file has none.
///
/// The format follows the extension, case-insensitively: `.obj` (with its MTL
/// when present), `.gltf` / `.glb`, `.ply` (ASCII or binary) and `.off`.
/// Objects are named after the file stem and, where the file names them, the
/// mesh (`stem/name`).
pub fn load_mesh_file(path: &Path, default_material: &Material) -> Result<Vec<Object>, SceneError> {
    let ext = extension(path);
    let objects = match ext.as_str() {
        "obj" => obj::load(path, &read_file(path)?, default_material)?,
        "gltf" | "glb" => gltf::load(path, &read_file(path)?, default_material)?,
        "ply" => ply::load(path, &read_file(path)?, default_material)?,
        "off" => off::load(path, &read_file(path)?, default_material)?,
        _ => {
            return Err(SceneError::invalid(
                path,
                format!("not a mesh file (expected {MESH_EXTENSIONS})"),
            ));
        }
    };
    finish_objects(path, objects)
}

/// Loads an environment: an equirectangular `.hdr` or `.exr` panorama, or a
/// folder holding six cube faces (see [`crate::environment::CUBE_FACE_NAMES`]).
///
/// Cube faces may be `.png`, `.jpg` / `.jpeg` (sRGB, decoded to linear),
/// `.hdr` or `.exr` (linear), matched case-insensitively; they must be square
/// and of one size, and the six together are held to
/// [`MAX_IMAGE_PIXELS`](crate::limits::MAX_IMAGE_PIXELS) like one panorama.
/// Samples that are not finite or are negative become 0.
pub fn load_environment(path: &Path) -> Result<EnvironmentSource, SceneError> {
    let meta = std::fs::metadata(path).map_err(|e| SceneError::io(path, e))?;
    if meta.is_dir() {
        return images::load_cube_folder(path);
    }
    let ext = extension(path);
    match ext.as_str() {
        "hdr" | "exr" => {
            let bytes = read_file(path)?;
            let image = if ext == "hdr" {
                images::decode_hdr(path, &bytes, crate::limits::MAX_IMAGE_PIXELS)?
            } else {
                images::decode_exr(path, &bytes, crate::limits::MAX_IMAGE_PIXELS)?
            };
            Ok(EnvironmentSource::Equirect(std::sync::Arc::new(image)))
        }
        _ => Err(SceneError::invalid(
            path,
            "not an environment (expected an .hdr or .exr panorama, or a folder of six cube faces)",
        )),
    }
}

/// The lower-case extension of `path`, or an empty string.
fn extension(path: &Path) -> String {
    path.extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
        .unwrap_or_default()
}

/// Reads a whole regular file after checking its size against
/// [`MAX_FILE_BYTES`]. Directories, devices and pipes are refused.
pub(crate) fn read_file(path: &Path) -> Result<Vec<u8>, SceneError> {
    let meta = std::fs::metadata(path).map_err(|e| SceneError::io(path, e))?;
    if meta.is_dir() {
        return Err(SceneError::invalid(path, "is a directory, not a file"));
    }
    if !meta.is_file() {
        return Err(SceneError::invalid(path, "is not a regular file"));
    }
    if meta.len() > MAX_FILE_BYTES {
        return Err(SceneError::too_large(
            path,
            format!(
                "file is {} bytes, more than the limit of {MAX_FILE_BYTES}",
                meta.len()
            ),
        ));
    }
    std::fs::read(path).map_err(|e| SceneError::io(path, e))
}

/// A message from a decoder, folded onto one line.
pub(crate) fn one_line(message: impl Display) -> String {
    message
        .to_string()
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
}

/// Runs a third-party decoder so that a panic inside it becomes an error
/// naming `path` instead of unwinding through the caller.
pub(crate) fn guard<T>(
    path: &Path,
    what: &str,
    f: impl FnOnce() -> Result<T, SceneError>,
) -> Result<T, SceneError> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(result) => result,
        Err(payload) => {
            let detail = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "no detail".to_string());
            Err(SceneError::invalid(
                path,
                one_line(format!("the {what} failed on this file ({detail})")),
            ))
        }
    }
}

/// `stem/name`, or the stem alone when the file gives no name.
pub(crate) fn object_name(path: &Path, name: &str) -> String {
    let stem = crate::file_stem(path);
    let name = name.trim();
    if name.is_empty() {
        stem
    } else {
        format!("{stem}/{name}")
    }
}

/// The policy of the module documentation: sanitize every object, drop the
/// empty ones, and enforce the vertex and triangle budgets.
fn finish_objects(path: &Path, objects: Vec<Object>) -> Result<Vec<Object>, SceneError> {
    let mut kept = Vec::with_capacity(objects.len());
    let mut triangles = 0usize;
    for object in objects {
        if object.mesh.positions.len() > MAX_VERTICES {
            return Err(SceneError::too_large(
                path,
                format!(
                    "mesh '{}' has {} vertices, more than the limit of {MAX_VERTICES}",
                    object.name,
                    object.mesh.positions.len()
                ),
            ));
        }
        let (mesh, _report) = object.mesh.sanitized();
        if mesh.triangle_count() == 0 {
            continue;
        }
        triangles = triangles.saturating_add(mesh.triangle_count());
        if triangles > MAX_TRIANGLES {
            return Err(too_many_triangles(path, triangles));
        }
        kept.push(Object {
            name: object.name,
            mesh,
            material: object.material,
        });
    }
    if kept.is_empty() {
        return Err(SceneError::invalid(path, "the file has no triangles"));
    }
    Ok(kept)
}

/// The error for a file over [`MAX_TRIANGLES`].
pub(crate) fn too_many_triangles(path: &Path, count: impl Display) -> SceneError {
    SceneError::too_large(
        path,
        format!("{count} triangles or more, over the limit of {MAX_TRIANGLES}"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_line_folds_whitespace() {
        assert_eq!(one_line("a\n\tb  c\r\n"), "a b c");
    }

    #[test]
    fn guard_turns_a_panic_into_an_error() {
        let r: Result<(), _> = guard(Path::new("x.bin"), "decoder", || panic!("boom"));
        let msg = r.unwrap_err().to_string();
        assert!(msg.contains("x.bin") && msg.contains("boom"), "{msg}");
    }

    #[test]
    fn object_names_join_stem_and_name() {
        assert_eq!(object_name(Path::new("/a/bunny.obj"), "ears"), "bunny/ears");
        assert_eq!(object_name(Path::new("/a/bunny.obj"), " "), "bunny");
    }
}
