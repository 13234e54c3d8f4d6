//! Object File Format (`.off`), the course project's mesh format.
//!
//! Accepted: an optional header line `OFF` with the variant prefixes `ST`,
//! `C` and `N` (`COFF`, `NOFF`, `CNOFF`, `STOFF`, ...), which may carry the
//! counts on the same line; the counts `vertices faces [edges]`; one vertex
//! per line (`x y z`, then `nx ny nz` for `N`, colours for `C`, which are
//! ignored, and `s t` last for `ST`); one face per line (`n i0 ... i(n-1)`,
//! anything after the indices, such as a face colour, is ignored). Polygons
//! are fan-triangulated. `#` starts a comment; blank lines are skipped. The
//! four-dimensional variants (`4OFF`, `nOFF`) are refused. Texture
//! coordinates are flipped like OBJ's: v' = 1 - v.

use std::path::Path;

use glam::{Vec2, Vec3};

use super::{object_name, too_many_triangles};
use crate::SceneError;
use crate::limits::{MAX_TRIANGLES, MAX_VERTICES};
use crate::mesh::{Material, Mesh, Object};

#[derive(Default, Clone, Copy)]
struct Variant {
    texcoords: bool,
    colours: bool,
    normals: bool,
}

/// Parses the header keyword, if `token` is one.
fn header_variant(path: &Path, token: &str) -> Result<Option<Variant>, SceneError> {
    let Some(prefix) = token
        .strip_suffix("OFF")
        .or_else(|| token.strip_suffix("off"))
    else {
        return Ok(None);
    };
    let mut v = Variant::default();
    let mut rest = prefix;
    if let Some(r) = rest.strip_prefix("ST") {
        v.texcoords = true;
        rest = r;
    }
    if let Some(r) = rest.strip_prefix('C') {
        v.colours = true;
        rest = r;
    }
    if let Some(r) = rest.strip_prefix('N') {
        v.normals = true;
        rest = r;
    }
    if rest.is_empty() {
        Ok(Some(v))
    } else if rest.ends_with('4') || rest.ends_with('n') {
        Err(SceneError::invalid(
            path,
            format!("'{token}': only three-dimensional OFF files are supported"),
        ))
    } else {
        Err(SceneError::parse(
            path,
            format!("unknown OFF header '{token}'"),
        ))
    }
}

pub(crate) fn load(
    path: &Path,
    bytes: &[u8],
    default_material: &Material,
) -> Result<Vec<Object>, SceneError> {
    let text = std::str::from_utf8(bytes)
        .map_err(|_| SceneError::parse(path, "not an OFF file (not text)"))?;
    // (line number, content without comment), blank lines dropped.
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.split('#').next().unwrap_or("").trim()))
        .filter(|(_, l)| !l.is_empty());

    let Some((first_no, first)) = lines.next() else {
        return Err(SceneError::parse(path, "the file is empty"));
    };
    let mut tokens = first.split_whitespace();
    let head = tokens.next().unwrap_or("");
    let (variant, counts_line, counts_no) = match header_variant(path, head)? {
        Some(v) => {
            let rest: Vec<&str> = tokens.collect();
            if rest.is_empty() {
                let Some((no, l)) = lines.next() else {
                    return Err(SceneError::parse(path, "the file ends after the header"));
                };
                (v, l.split_whitespace().collect::<Vec<_>>(), no)
            } else {
                (v, rest, first_no)
            }
        }
        None => (
            Variant::default(),
            first.split_whitespace().collect(),
            first_no,
        ),
    };
    let count = |k: usize, what: &str| -> Result<u64, SceneError> {
        counts_line
            .get(k)
            .and_then(|t| t.parse::<u64>().ok())
            .ok_or_else(|| {
                SceneError::parse(
                    path,
                    format!(
                        "line {counts_no}: expected 'OFF' or the counts 'vertices faces edges', \
                         found no valid {what} count"
                    ),
                )
            })
    };
    let (nv, nf) = (count(0, "vertex")?, count(1, "face")?);

    // Every vertex and face needs a line of its own: check the declared
    // counts against what the file holds before allocating for them.
    let rest: Vec<(usize, &str)> = lines.collect();
    if nv.saturating_add(nf) > rest.len() as u64 {
        return Err(SceneError::parse(
            path,
            format!(
                "declares {nv} vertices and {nf} faces but only {} lines follow the counts (truncated?)",
                rest.len()
            ),
        ));
    }
    if nv > MAX_VERTICES as u64 {
        return Err(SceneError::too_large(
            path,
            format!("{nv} vertices, over the limit of {MAX_VERTICES}"),
        ));
    }
    if nf > MAX_TRIANGLES as u64 {
        return Err(too_many_triangles(path, nf));
    }
    let (nv, nf) = (nv as usize, nf as usize);

    let number = |no: usize, t: Option<&str>, what: &str| -> Result<f32, SceneError> {
        t.and_then(|t| t.parse::<f32>().ok()).ok_or_else(|| {
            SceneError::parse(path, format!("line {no}: expected a number for the {what}"))
        })
    };
    let mut positions = Vec::with_capacity(nv);
    let mut normals = Vec::with_capacity(if variant.normals { nv } else { 0 });
    let mut uvs = Vec::with_capacity(if variant.texcoords { nv } else { 0 });
    for &(no, line) in &rest[..nv] {
        let t: Vec<&str> = line.split_whitespace().collect();
        let p = Vec3::new(
            number(no, t.first().copied(), "vertex x")?,
            number(no, t.get(1).copied(), "vertex y")?,
            number(no, t.get(2).copied(), "vertex z")?,
        );
        positions.push(p);
        if variant.normals {
            normals.push(Vec3::new(
                number(no, t.get(3).copied(), "normal x")?,
                number(no, t.get(4).copied(), "normal y")?,
                number(no, t.get(5).copied(), "normal z")?,
            ));
        }
        if variant.texcoords {
            let base = if variant.normals { 6 } else { 3 };
            if t.len() < base + 2 {
                return Err(SceneError::parse(
                    path,
                    format!("line {no}: expected texture coordinates s t"),
                ));
            }
            let n = t.len();
            let s = number(no, t.get(n - 2).copied(), "texture s")?;
            let tt = number(no, t.get(n - 1).copied(), "texture t")?;
            uvs.push(Vec2::new(s, 1.0 - tt));
        }
    }

    let mut indices: Vec<u32> = Vec::with_capacity(nf.saturating_mul(3));
    let mut triangles = 0usize;
    let mut corners: Vec<u32> = Vec::new();
    for &(no, line) in &rest[nv..nv + nf] {
        let mut t = line.split_whitespace();
        let n: u64 = t.next().and_then(|s| s.parse().ok()).ok_or_else(|| {
            SceneError::parse(path, format!("line {no}: expected a face's vertex count"))
        })?;
        corners.clear();
        for k in 0..n {
            let Some(tok) = t.next() else {
                return Err(SceneError::parse(
                    path,
                    format!("line {no}: the face lists {k} of its {n} vertex indices"),
                ));
            };
            let i: u64 = tok.parse().map_err(|_| {
                SceneError::parse(path, format!("line {no}: '{tok}' is not a vertex index"))
            })?;
            // Out-of-range indices are kept as such and dropped by the
            // sanitizer with their triangles.
            corners.push(u32::try_from(i).unwrap_or(u32::MAX));
        }
        if corners.len() < 3 {
            continue;
        }
        triangles = triangles.saturating_add(corners.len() - 2);
        if triangles > MAX_TRIANGLES {
            return Err(too_many_triangles(path, triangles));
        }
        for k in 1..corners.len() - 1 {
            indices.extend_from_slice(&[corners[0], corners[k], corners[k + 1]]);
        }
    }

    Ok(vec![Object {
        name: object_name(path, ""),
        mesh: Mesh {
            positions,
            normals,
            uvs,
            indices,
        },
        material: default_material.clone(),
    }])
}
