//! Wavefront OBJ through `tobj`, polygons triangulated and attributes
//! re-indexed to one index per corner.
//!
//! Materials: an MTL's `Kd` becomes the albedo and its `map_Kd` (PNG or JPEG,
//! looked up relative to the OBJ's folder) the albedo texture; everything
//! else comes from the default material. A missing MTL or texture file is not
//! an error (the default material, or no texture, is used); a malformed one
//! is. Texture coordinates are flipped to the glTF convention the renderer
//! uses ((0, 0) at the image's top-left): v' = 1 - v.

use std::cell::RefCell;
use std::collections::HashMap;
use std::io::Cursor;
use std::path::Path;
use std::sync::Arc;

use glam::{Vec2, Vec3};

use super::{guard, images, object_name, one_line, read_file};
use crate::SceneError;
use crate::limits::MAX_TEXTURE_PIXELS;
use crate::mesh::{Material, Mesh, Object, Texture};

/// Holds every face index to an element that exists: a relative (negative)
/// index to one defined before its line, an absolute one to one in the file.
/// `tobj` turns an index beyond them into an offset that overflows, so it
/// reads another element's data (or panics where overflow is checked).
fn check_face_indices(bytes: &[u8]) -> Result<(), String> {
    const KINDS: [(&str, &str); 3] = [
        ("v", "vertex"),
        ("vt", "texture coordinate"),
        ("vn", "normal"),
    ];
    let lines = || {
        bytes
            .split(|&b| b == b'\n')
            .map(|l| std::str::from_utf8(l).unwrap_or(""))
    };
    let kind_of = |line: &str| {
        let first = line.split_whitespace().next()?;
        KINDS.iter().position(|(k, _)| *k == first)
    };
    let mut total = [0i64; 3];
    for line in lines() {
        if let Some(k) = kind_of(line) {
            total[k] += 1;
        }
    }
    let mut before = [0i64; 3];
    for (number, line) in lines().enumerate() {
        if let Some(k) = kind_of(line) {
            before[k] += 1;
            continue;
        }
        let mut words = line.split_whitespace();
        if !matches!(words.next(), Some("f" | "l")) {
            continue;
        }
        for corner in words {
            for (k, index) in corner.split('/').take(3).enumerate() {
                let Ok(x) = index.parse::<i64>() else {
                    continue;
                };
                let (available, which) = if x < 0 {
                    (before[k], "before it")
                } else {
                    (total[k], "in the file")
                };
                if x.unsigned_abs() > available as u64 {
                    return Err(format!(
                        "line {}: a face refers to {} {x}, but there are {available} {which}",
                        number + 1,
                        KINDS[k].1
                    ));
                }
            }
        }
    }
    Ok(())
}

pub(crate) fn load(
    path: &Path,
    bytes: &[u8],
    default_material: &Material,
) -> Result<Vec<Object>, SceneError> {
    let dir = path.parent().unwrap_or(Path::new("."));
    // `..Default::default()` stays for the fields tobj's optional features add.
    #[allow(clippy::needless_update)]
    let options = tobj::LoadOptions {
        single_index: true,
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
        ..Default::default()
    };

    // A malformed MTL is reported; a missing one only means default materials.
    let mtl_error: RefCell<Option<SceneError>> = RefCell::new(None);
    let load_mtl = |name: &Path| -> tobj::MTLLoadResult {
        let mtl_path = dir.join(name);
        if !mtl_path.is_file() {
            return Err(tobj::LoadError::OpenFileFailed);
        }
        let result = read_file(&mtl_path).and_then(|b| {
            tobj::load_mtl_buf(&mut Cursor::new(b)).map_err(|e| {
                SceneError::parse(&mtl_path, format!("cannot read the material library: {e}"))
            })
        });
        result.map_err(|e| {
            mtl_error.borrow_mut().get_or_insert(e);
            tobj::LoadError::GenericFailure
        })
    };
    check_face_indices(bytes).map_err(|e| SceneError::parse(path, e))?;
    let (models, materials) = guard(path, "OBJ parser", || {
        tobj::load_obj_buf(&mut Cursor::new(bytes), &options, load_mtl)
            .map_err(|e| SceneError::parse(path, one_line(format!("not a valid OBJ file: {e}"))))
    })?;
    if let Some(e) = mtl_error.into_inner() {
        return Err(e);
    }
    let materials = materials.unwrap_or_default();

    let mut textures = Textures {
        by_name: HashMap::new(),
        budget: MAX_TEXTURE_PIXELS,
    };
    let mut resolved: Vec<Option<Material>> = vec![None; materials.len()];
    let mut objects = Vec::with_capacity(models.len());
    for model in models {
        let m = model.mesh;
        let positions: Vec<Vec3> = m
            .positions
            .chunks_exact(3)
            .map(|p| Vec3::new(p[0], p[1], p[2]))
            .collect();
        let normals: Vec<Vec3> = m
            .normals
            .chunks_exact(3)
            .map(|n| Vec3::new(n[0], n[1], n[2]))
            .collect();
        let uvs: Vec<Vec2> = m
            .texcoords
            .chunks_exact(2)
            .map(|t| Vec2::new(t[0], 1.0 - t[1]))
            .collect();
        let material = match m
            .material_id
            .and_then(|id| materials.get(id).map(|mat| (id, mat)))
        {
            None => default_material.clone(),
            Some((id, mtl)) => match resolved.get(id).cloned().flatten() {
                Some(done) => done,
                None => {
                    let done = convert_material(dir, mtl, default_material, &mut textures)?;
                    if let Some(slot) = resolved.get_mut(id) {
                        *slot = Some(done.clone());
                    }
                    done
                }
            },
        };
        objects.push(Object {
            name: object_name(path, &model.name),
            mesh: Mesh {
                positions,
                normals,
                uvs,
                indices: m.indices,
            },
            material,
        });
    }
    Ok(objects)
}

/// The textures decoded so far (`None` for a file that is not there), and
/// the texels they leave of [`MAX_TEXTURE_PIXELS`].
struct Textures {
    by_name: HashMap<String, Option<Arc<Texture>>>,
    budget: u64,
}

/// An MTL material on top of the default one: `Kd` and `map_Kd`.
fn convert_material(
    dir: &Path,
    mtl: &tobj::Material,
    default_material: &Material,
    textures: &mut Textures,
) -> Result<Material, SceneError> {
    let mut material = default_material.clone();
    if let Some(kd) = mtl.diffuse {
        let kd = Vec3::from(kd);
        if kd.is_finite() {
            material.albedo = kd.clamp(Vec3::ZERO, Vec3::ONE);
        }
    }
    if let Some(name) = mtl
        .diffuse_texture
        .as_deref()
        .map(str::trim)
        .filter(|n| !n.is_empty())
    {
        let texture = match textures.by_name.get(name) {
            Some(t) => t.clone(),
            None => {
                let file = dir.join(name);
                let t = if file.is_file() {
                    let t = images::decode_texture(&file, &read_file(&file)?, textures.budget)?;
                    textures.budget = textures
                        .budget
                        .saturating_sub(u64::from(t.width) * u64::from(t.height));
                    Some(Arc::new(t))
                } else {
                    None
                };
                textures.by_name.insert(name.to_string(), t.clone());
                t
            }
        };
        if texture.is_some() {
            material.albedo_texture = texture;
        }
    }
    Ok(material)
}
