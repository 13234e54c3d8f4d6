//! Stanford PLY, ASCII and binary (either byte order), through `ply-rs-bw`.
//!
//! Read: the `vertex` element's `x y z` (any scalar type), `nx ny nz` when
//! all three are present, texture coordinates as `u v`, `s t` or
//! `texture_u texture_v` (flipped like OBJ's, v' = 1 - v), and the `face`
//! element's `vertex_indices` (or `vertex_index`) list, fan-triangulated.
//! Other elements are read past and ignored.
//!
//! Vertex colours (`red green blue`): if the vertex element declares all
//! three, the mean colour, decoded from sRGB to linear, becomes the albedo;
//! one material per object is all the renderer has, so per-vertex variation
//! is lost. Integer colours are scaled by their type's maximum, float colours
//! are taken as [0, 1].
//!
//! Before anything is allocated for them, the element counts of the header
//! are checked against what the rest of the file can hold (in binary, count x
//! the smallest size of one element; in ASCII, one non-blank line each) and
//! against [`MAX_VERTICES`] and [`MAX_TRIANGLES`].

use std::io::{BufRead, Cursor};
use std::path::Path;

use glam::{Vec2, Vec3};
use ply_rs_bw::parser::{Parser, Reader};
use ply_rs_bw::ply::{
    ElementDef, Encoding, Header, Property, PropertyAccess, PropertyAccessResult, PropertyType,
    ScalarType,
};

use super::{guard, object_name, one_line, too_many_triangles};
use crate::SceneError;
use crate::limits::{MAX_TRIANGLES, MAX_VERTICES};
use crate::mesh::{Material, Mesh, Object, srgb_to_linear};

fn scalar_size(t: &ScalarType) -> u64 {
    match t {
        ScalarType::Char | ScalarType::UChar => 1,
        ScalarType::Short | ScalarType::UShort => 2,
        ScalarType::Int | ScalarType::UInt | ScalarType::Float => 4,
        ScalarType::Double => 8,
    }
}

/// The fewest bytes one element can take in a binary file (lists empty),
/// at least 1 so that a count is never free.
fn min_binary_size(e: &ElementDef) -> u64 {
    let size: u64 = e
        .properties
        .values()
        .map(|p| match &p.data_type {
            PropertyType::Scalar(t) => scalar_size(t),
            PropertyType::List(count, _) => scalar_size(count),
        })
        .sum();
    size.max(1)
}

/// One vertex, with flags for what it had.
#[derive(Default)]
struct Vertex {
    p: [f32; 3],
    n: [f32; 3],
    uv: [f32; 2],
    rgb: [f32; 3],
}

fn colour_value(p: &Property) -> Option<f32> {
    match *p {
        Property::UChar(v) => Some(f32::from(v) / 255.0),
        Property::UShort(v) => Some(f32::from(v) / 65535.0),
        Property::Float(v) => Some(v),
        Property::Double(v) => Some(v as f32),
        _ => p.to_f32_lossy().map(|v| v / 255.0),
    }
}

impl PropertyAccess for Vertex {
    fn new() -> Self {
        Vertex::default()
    }
    fn set_property(&mut self, name: &str, property: Property) -> PropertyAccessResult {
        let slot = match name {
            "x" => &mut self.p[0],
            "y" => &mut self.p[1],
            "z" => &mut self.p[2],
            "nx" => &mut self.n[0],
            "ny" => &mut self.n[1],
            "nz" => &mut self.n[2],
            "u" | "s" | "texture_u" | "texture_s" => &mut self.uv[0],
            "v" | "t" | "texture_v" | "texture_t" => &mut self.uv[1],
            "red" | "green" | "blue" => {
                let k = match name {
                    "red" => 0,
                    "green" => 1,
                    _ => 2,
                };
                if let Some(v) = colour_value(&property) {
                    self.rgb[k] = v;
                }
                return PropertyAccessResult::Set;
            }
            _ => return PropertyAccessResult::Ignored,
        };
        if let Some(v) = property.to_f32_lossy() {
            *slot = v;
        }
        PropertyAccessResult::Set
    }
}

/// One face: its vertex indices, or `None` if they were not unsigned integers.
#[derive(Default)]
struct Face {
    indices: Option<Vec<u32>>,
}

impl PropertyAccess for Face {
    fn new() -> Self {
        Face::default()
    }
    fn set_property(&mut self, name: &str, property: Property) -> PropertyAccessResult {
        if name == "vertex_indices" || name == "vertex_index" {
            self.indices = property.to_u32_list();
            PropertyAccessResult::Set
        } else {
            PropertyAccessResult::Ignored
        }
    }
}

/// Any other element: read past, kept nowhere.
struct Skip;

impl PropertyAccess for Skip {
    fn new() -> Self {
        Skip
    }
}

/// Which vertex properties the header declares as scalars.
struct Layout {
    normals: bool,
    uvs: bool,
    colours: bool,
}

fn has_scalar(e: &ElementDef, names: &[&str]) -> bool {
    names.iter().all(|n| {
        e.properties
            .get(*n)
            .is_some_and(|p| matches!(p.data_type, PropertyType::Scalar(_)))
    })
}

fn vertex_layout(path: &Path, e: &ElementDef) -> Result<Layout, SceneError> {
    if !has_scalar(e, &["x", "y", "z"]) {
        return Err(SceneError::invalid(
            path,
            "the vertex element has no scalar x, y and z properties",
        ));
    }
    let uvs = [
        ["u", "v"],
        ["s", "t"],
        ["texture_u", "texture_v"],
        ["texture_s", "texture_t"],
    ]
    .iter()
    .any(|pair| has_scalar(e, pair));
    Ok(Layout {
        normals: has_scalar(e, &["nx", "ny", "nz"]),
        uvs,
        colours: has_scalar(e, &["red", "green", "blue"]),
    })
}

/// Checks the declared counts against the bytes after the header and the
/// budgets, before any element is read.
fn check_counts(path: &Path, header: &Header, payload: &[u8]) -> Result<(), SceneError> {
    let have = match header.encoding {
        Encoding::Ascii => payload
            .split(|&b| b == b'\n')
            .filter(|l| l.iter().any(|b| !b.is_ascii_whitespace()))
            .count() as u64,
        _ => payload.len() as u64,
    };
    let mut need: u64 = 0;
    for e in header.elements.values() {
        let count = e.count as u64;
        let (unit, what) = match header.encoding {
            Encoding::Ascii => (1, "lines"),
            _ => (min_binary_size(e), "bytes"),
        };
        need = need.saturating_add(count.saturating_mul(unit));
        if need > have {
            return Err(SceneError::parse(
                path,
                format!(
                    "the header declares {} '{}' elements (with those before, at least {need} {what}) \
                     but only {have} {what} follow it (truncated?)",
                    e.count, e.name
                ),
            ));
        }
    }
    if let Some(v) = header.elements.get("vertex")
        && v.count > MAX_VERTICES
    {
        return Err(SceneError::too_large(
            path,
            format!("{} vertices, over the limit of {MAX_VERTICES}", v.count),
        ));
    }
    if let Some(f) = header.elements.get("face")
        && f.count > MAX_TRIANGLES
    {
        return Err(too_many_triangles(path, f.count));
    }
    Ok(())
}

/// The crate's message on one line, without its dump of the grammar's
/// expectations.
fn brief(e: &ply_rs_bw::parser::ParseError) -> String {
    let text = e.to_string();
    one_line(text.split("\tError: ParseError").next().unwrap_or(&text))
}

pub(crate) fn load(
    path: &Path,
    bytes: &[u8],
    default_material: &Material,
) -> Result<Vec<Object>, SceneError> {
    guard(path, "PLY parser", || read(path, bytes, default_material))
}

fn read(path: &Path, bytes: &[u8], default_material: &Material) -> Result<Vec<Object>, SceneError> {
    let bad = |e: ply_rs_bw::parser::ParseError| {
        SceneError::parse(path, format!("not a valid PLY file: {}", brief(&e)))
    };
    if !bytes.starts_with(b"ply") {
        return Err(SceneError::parse(
            path,
            "not a PLY file (it does not start with 'ply')",
        ));
    }
    let mut reader = Reader::new(Cursor::new(bytes));
    let header = Parser::<Skip>::new()
        .read_header(&mut reader)
        .map_err(bad)?;
    let start = usize::try_from(reader.get_ref().position()).unwrap_or(usize::MAX);
    let payload = bytes.get(start..).unwrap_or(&[]);
    check_counts(path, &header, payload)?;

    let Some(vertex_def) = header.elements.get("vertex") else {
        return Err(SceneError::invalid(path, "the file has no vertex element"));
    };
    let layout = vertex_layout(path, vertex_def)?;
    match header.elements.get("face") {
        Some(f)
            if f.properties
                .get("vertex_indices")
                .or_else(|| f.properties.get("vertex_index"))
                .is_some() => {}
        Some(_) => {
            return Err(SceneError::invalid(
                path,
                "the face element has no vertex_indices list",
            ));
        }
        None => {
            return Err(SceneError::invalid(
                path,
                "the file has no faces (a point cloud?)",
            ));
        }
    }

    let mut mesh = Mesh::default();
    let mut colour_sum = [0.0f64; 3];
    let mut triangles = 0usize;
    let mut line = String::new();
    let vertex_parser = Parser::<Vertex>::new();
    let face_parser = Parser::<Face>::new();
    let skip_parser = Parser::<Skip>::new();

    for def in header.elements.values() {
        // Elements are read one by one, straight into the mesh.
        let is_vertex = def.name == "vertex";
        let is_face = def.name == "face";
        if is_vertex {
            mesh.positions.reserve_exact(def.count);
            if layout.normals {
                mesh.normals.reserve_exact(def.count);
            }
            if layout.uvs {
                mesh.uvs.reserve_exact(def.count);
            }
        }
        for i in 0..def.count {
            let truncated = || {
                SceneError::parse(
                    path,
                    format!(
                        "the file ends inside element '{}' {i} of {}",
                        def.name, def.count
                    ),
                )
            };
            macro_rules! element {
                ($parser:expr) => {
                    match header.encoding {
                        Encoding::Ascii => {
                            loop {
                                line.clear();
                                let n = reader.get_mut().read_line(&mut line).map_err(|e| {
                                    SceneError::parse(
                                        path,
                                        format!("bad text in element '{}' {i}: {e}", def.name),
                                    )
                                })?;
                                if n == 0 {
                                    return Err(truncated());
                                }
                                if !line.trim().is_empty() {
                                    break;
                                }
                            }
                            $parser.read_ascii_element(&line, def)
                        }
                        Encoding::BinaryLittleEndian => {
                            $parser.read_little_endian_element(reader.get_mut(), def)
                        }
                        Encoding::BinaryBigEndian => {
                            $parser.read_big_endian_element(reader.get_mut(), def)
                        }
                    }
                    .map_err(|e| {
                        if e.kind() == std::io::ErrorKind::UnexpectedEof {
                            truncated()
                        } else {
                            SceneError::parse(
                                path,
                                format!("element '{}' {i}: {}", def.name, brief(&e)),
                            )
                        }
                    })?
                };
            }
            if is_vertex {
                let v = element!(vertex_parser);
                mesh.positions.push(Vec3::from(v.p));
                if layout.normals {
                    mesh.normals.push(Vec3::from(v.n));
                }
                if layout.uvs {
                    mesh.uvs.push(Vec2::new(v.uv[0], 1.0 - v.uv[1]));
                }
                for (sum, c) in colour_sum.iter_mut().zip(v.rgb) {
                    let c = (c.clamp(0.0, 1.0) * 255.0).round() as u8;
                    *sum += f64::from(srgb_to_linear(c));
                }
            } else if is_face {
                let f = element!(face_parser);
                let corners = f.indices.unwrap_or_else(|| vec![u32::MAX; 3]);
                if corners.len() < 3 {
                    continue;
                }
                triangles = triangles.saturating_add(corners.len() - 2);
                if triangles > MAX_TRIANGLES {
                    return Err(too_many_triangles(path, triangles));
                }
                for k in 1..corners.len() - 1 {
                    mesh.indices
                        .extend_from_slice(&[corners[0], corners[k], corners[k + 1]]);
                }
            } else {
                let _: Skip = element!(skip_parser);
            }
        }
    }

    let mut material = default_material.clone();
    if layout.colours && !mesh.positions.is_empty() {
        let n = mesh.positions.len() as f64;
        material.albedo = Vec3::new(
            (colour_sum[0] / n) as f32,
            (colour_sum[1] / n) as f32,
            (colour_sum[2] / n) as f32,
        );
    }
    Ok(vec![Object {
        name: object_name(path, ""),
        mesh,
        material,
    }])
}
