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
//! a file whose every object is empty is an error. A file over a budget of
//! [`crate::limits`] (vertices of one mesh, triangles, vertices and objects
//! of a scene) is an error too.

mod gltf;
pub(crate) mod images;
mod obj;
mod off;
mod ply;

use std::cell::Cell;
use std::fmt::Display;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;
use std::sync::Once;

use crate::SceneError;
use crate::environment::EnvironmentSource;
use crate::limits::{
    MAX_FILE_BYTES, MAX_IMAGE_PIXELS, MAX_OBJECTS, MAX_SCENE_VERTICES, MAX_TRIANGLES, MAX_VERTICES,
};
use crate::mesh::{Material, Object};

/// Mesh file extensions [`load_mesh_file`] understands (lower case, without
/// the dot): the one list the scene loader, the viewer's file drop and the
/// messages read.
pub const MESH_EXTENSIONS: [&str; 5] = ["obj", "gltf", "glb", "ply", "off"];

/// Whether `path` names a mesh file by its extension (case-insensitive).
pub fn is_mesh_file(path: &Path) -> bool {
    MESH_EXTENSIONS.contains(&extension(path).as_str())
}

/// The mesh extensions as a message lists them: ".obj, .gltf, .glb, .ply or .off".
pub fn mesh_extensions_text() -> String {
    let dotted: Vec<String> = MESH_EXTENSIONS.iter().map(|e| format!(".{e}")).collect();
    let (last, rest) = dotted.split_last().expect("the list is not empty");
    format!("{} or {last}", rest.join(", "))
}

/// Loads a mesh file as objects in the file's own coordinates (glTF node
/// transforms applied). `default_material` is used where the file has none.
///
/// The format follows the extension, case-insensitively: `.obj` (with its MTL
/// when present), `.gltf` / `.glb`, `.ply` (ASCII or binary) and `.off`.
/// Objects are named after the file stem and, where the file names them, the
/// mesh (`stem/name`).
pub fn load_mesh_file(path: &Path, default_material: &Material) -> Result<Vec<Object>, SceneError> {
    if !is_mesh_file(path) {
        return Err(SceneError::invalid(
            path,
            format!("not a mesh file (expected {})", mesh_extensions_text()),
        ));
    }
    load_mesh_bytes(path, &read_file(path)?, default_material)
}

/// [`load_mesh_file`] on bytes already read: `path` picks the format, names
/// the file in messages and anchors the files it refers to.
pub(crate) fn load_mesh_bytes(
    path: &Path,
    bytes: &[u8],
    default_material: &Material,
) -> Result<Vec<Object>, SceneError> {
    let objects = match extension(path).as_str() {
        "obj" => obj::load(path, bytes, default_material)?,
        "gltf" | "glb" => gltf::load(path, bytes, default_material)?,
        "ply" => ply::load(path, bytes, default_material)?,
        "off" => off::load(path, bytes, default_material)?,
        _ => {
            return Err(SceneError::invalid(
                path,
                format!("not a mesh file (expected {})", mesh_extensions_text()),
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
    match extension(path).as_str() {
        "hdr" | "exr" => decode_panorama(path, &read_file(path)?),
        _ => Err(SceneError::invalid(
            path,
            "not an environment (expected an .hdr or .exr panorama, or a folder of six cube faces)",
        )),
    }
}

/// An `.hdr` or `.exr` panorama (by the extension of `path`) from its bytes.
pub(crate) fn decode_panorama(path: &Path, bytes: &[u8]) -> Result<EnvironmentSource, SceneError> {
    let image = match extension(path).as_str() {
        "hdr" => images::decode_hdr(path, bytes, MAX_IMAGE_PIXELS)?,
        "exr" => images::decode_exr(path, bytes, MAX_IMAGE_PIXELS)?,
        _ => {
            return Err(SceneError::invalid(
                path,
                "not a panorama (expected .hdr or .exr)",
            ));
        }
    };
    Ok(EnvironmentSource::Equirect(std::sync::Arc::new(image)))
}

/// The lower-case extension of `path`, or an empty string.
pub fn extension(path: &Path) -> String {
    path.extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
        .unwrap_or_default()
}

/// Reads a whole regular file after checking its size against
/// [`MAX_FILE_BYTES`]. Directories, devices and pipes are refused.
pub(crate) fn read_file(path: &Path) -> Result<Vec<u8>, SceneError> {
    read_limited(path, MAX_FILE_BYTES)
}

/// Reads a whole regular file of at most `limit` bytes. The size is checked
/// before reading, and the read stops past `limit` all the same, should the
/// file grow meanwhile. Directories, devices and pipes (which could never
/// end, like `/dev/zero`, or block, like a FIFO) are refused.
pub(crate) fn read_limited(path: &Path, limit: u64) -> Result<Vec<u8>, SceneError> {
    use std::io::Read;

    let meta = std::fs::metadata(path).map_err(|e| SceneError::io(path, e))?;
    if meta.is_dir() {
        return Err(SceneError::invalid(path, "is a directory, not a file"));
    }
    if !meta.is_file() {
        return Err(SceneError::invalid(path, "is not a regular file"));
    }
    let too_large = |len: u64| {
        SceneError::too_large(
            path,
            format!("file is {len} bytes or more, more than the limit of {limit}"),
        )
    };
    if meta.len() > limit {
        return Err(too_large(meta.len()));
    }
    let file = std::fs::File::open(path).map_err(|e| SceneError::io(path, e))?;
    let mut bytes = Vec::with_capacity(usize::try_from(meta.len()).unwrap_or(0));
    file.take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| SceneError::io(path, e))?;
    if bytes.len() as u64 > limit {
        return Err(too_large(bytes.len() as u64));
    }
    Ok(bytes)
}

/// A message from a decoder, folded onto one line.
pub(crate) fn one_line(message: impl Display) -> String {
    message
        .to_string()
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
}

thread_local! {
    /// How many [`guard`]s this thread is inside.
    static GUARDED: Cell<usize> = const { Cell::new(0) };
}

/// Wraps the panic hook, once, so that a panic inside [`guard`] on this
/// thread is not printed: it becomes the one-line error instead. Panics
/// anywhere else still reach the hook that was there before.
fn quiet_panics_in_guards() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if GUARDED.with(Cell::get) == 0 {
                previous(info);
            }
        }));
    });
}

/// Runs a third-party decoder so that a panic inside it becomes an error
/// naming `path` instead of unwinding through the caller (and is not
/// printed, so that the error stays the only line).
pub(crate) fn guard<T>(
    path: &Path,
    what: &str,
    f: impl FnOnce() -> Result<T, SceneError>,
) -> Result<T, SceneError> {
    quiet_panics_in_guards();
    GUARDED.with(|g| g.set(g.get() + 1));
    let result = catch_unwind(AssertUnwindSafe(f));
    GUARDED.with(|g| g.set(g.get() - 1));
    match result {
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
/// empty ones, and enforce the vertex, triangle and object budgets.
fn finish_objects(path: &Path, objects: Vec<Object>) -> Result<Vec<Object>, SceneError> {
    let mut kept = Vec::with_capacity(objects.len().min(MAX_OBJECTS));
    let mut triangles = 0usize;
    let mut vertices = 0usize;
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
        vertices = vertices.saturating_add(mesh.positions.len());
        if vertices > MAX_SCENE_VERTICES {
            return Err(too_many_vertices(path, vertices));
        }
        if kept.len() == MAX_OBJECTS {
            return Err(too_many_objects(path));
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

/// The error for a file over [`MAX_SCENE_VERTICES`].
pub(crate) fn too_many_vertices(path: &Path, count: impl Display) -> SceneError {
    SceneError::too_large(
        path,
        format!(
            "{count} vertices or more in all, over the limit of {MAX_SCENE_VERTICES} for a scene"
        ),
    )
}

/// The error for a file over [`MAX_OBJECTS`].
pub(crate) fn too_many_objects(path: &Path) -> SceneError {
    SceneError::too_large(
        path,
        format!("more than {MAX_OBJECTS} objects, over the limit for a scene"),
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
