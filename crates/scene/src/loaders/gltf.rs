//! glTF 2.0, `.gltf` (buffers and images external or in data URIs) and
//! `.glb`, through the `gltf` crate for the document. Buffer data is read
//! here with every offset, stride and count checked against the bytes that
//! are really there.
//!
//! Read: every primitive of mode `TRIANGLES` (others are skipped), indexed or
//! not, with POSITION, NORMAL and the texture coordinates the base colour
//! texture uses (`TEXCOORD_0` by default), sparse accessors included; node
//! transforms down the hierarchy of the default scene (or of every scene, or
//! of every root node when the file has no scene); the base colour factor
//! (linear) and base colour texture (PNG or JPEG, sRGB). Specular terms come
//! from the default material. A node reached again while still on the path
//! from its root is a cycle, and more than [`MAX_GLTF_NODE_VISITS`] node
//! visits in all (deep or heavily instanced graphs) is an error too, and so
//! are files over the scene budgets of [`crate::limits`] (triangles and
//! vertices of all instances, objects, texels of all textures), checked
//! from the accessors' counts and the images' headers before decoding. An
//! attribute whose count differs from POSITION's is ignored as if missing.

use std::borrow::Cow;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use ::gltf::accessor::{DataType, Dimensions};
use ::gltf::mesh::{Mode, Semantic};
use ::gltf::{Accessor, Document, Gltf};
use glam::{Mat4, Vec2, Vec3};

use super::{
    guard, images, object_name, one_line, read_file, too_many_objects, too_many_triangles,
    too_many_vertices,
};
use crate::SceneError;
use crate::limits::{
    MAX_GLTF_NODE_VISITS, MAX_OBJECTS, MAX_SCENE_VERTICES, MAX_TEXTURE_PIXELS, MAX_TRIANGLES,
    MAX_VERTICES,
};
use crate::mesh::{Material, Mesh, Object, Texture};

pub(crate) fn load(
    path: &Path,
    bytes: &[u8],
    default_material: &Material,
) -> Result<Vec<Object>, SceneError> {
    guard(path, "glTF reader", || {
        let gltf = parse(path, bytes)?;
        let mut loader = Loader {
            path,
            dir: path.parent().unwrap_or(Path::new(".")).to_path_buf(),
            doc: &gltf.document,
            buffers: Vec::new(),
            default_material,
            textures: HashMap::new(),
            meshes: HashMap::new(),
            decoded_vertices: 0,
            decoded_indices: 0,
            texture_budget: MAX_TEXTURE_PIXELS,
        };
        loader.buffers = load_buffers(path, &loader.dir, &gltf.document, gltf.blob.as_deref())?;
        loader.walk()
    })
}

/// Parses and validates the document. gltf-json's validation indexes the
/// POSITION accessor without a bounds check, so that index is checked first.
fn parse(path: &Path, bytes: &[u8]) -> Result<Gltf, SceneError> {
    let invalid =
        |e: ::gltf::Error| SceneError::parse(path, one_line(format!("not a valid glTF file: {e}")));
    // A GLB header's length counts the 12 header bytes; gltf subtracts them
    // unchecked (wrapping to a huge length, or panicking in checked builds).
    if let Some(length) = bytes
        .strip_prefix(b"glTF")
        .and_then(|rest| rest.get(4..8))
        .map(|l| u32::from_le_bytes([l[0], l[1], l[2], l[3]]))
        && length < 12
    {
        return Err(SceneError::parse(
            path,
            format!(
                "not a valid GLB file: its header declares a length of {length} bytes, less than the header's 12"
            ),
        ));
    }
    let Gltf { document, blob } = Gltf::from_slice_without_validation(bytes).map_err(invalid)?;
    let json = document.into_json();
    for (m, mesh) in json.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            for (semantic, index) in &primitive.attributes {
                if index.value() >= json.accessors.len() {
                    return Err(SceneError::parse(
                        path,
                        format!(
                            "not a valid glTF file: meshes[{m}].primitives[{p}] attribute {semantic:?} \
                             names accessor {} of {}",
                            index.value(),
                            json.accessors.len()
                        ),
                    ));
                }
            }
        }
    }
    let document = Document::from_json(json).map_err(invalid)?;
    Ok(Gltf { document, blob })
}

/// Everything one load needs, and its caches.
struct Loader<'a> {
    path: &'a Path,
    dir: PathBuf,
    doc: &'a Document,
    buffers: Vec<Cow<'a, [u8]>>,
    default_material: &'a Material,
    /// Decoded base colour textures by image index.
    textures: HashMap<usize, Arc<Texture>>,
    /// Each mesh's triangle primitives in the mesh's own frame, by mesh index.
    meshes: HashMap<usize, Arc<Vec<(Mesh, Material)>>>,
    /// Vertices and indices decoded so far, over all meshes, held to the
    /// scene budgets before each accessor is read.
    decoded_vertices: usize,
    decoded_indices: usize,
    /// Texels the textures decoded so far leave of [`MAX_TEXTURE_PIXELS`].
    texture_budget: u64,
}

fn load_buffers<'a>(
    path: &Path,
    dir: &Path,
    doc: &Document,
    blob: Option<&'a [u8]>,
) -> Result<Vec<Cow<'a, [u8]>>, SceneError> {
    let mut out = Vec::new();
    for buffer in doc.buffers() {
        let i = buffer.index();
        let data: Cow<'a, [u8]> = match buffer.source() {
            ::gltf::buffer::Source::Bin => match blob {
                Some(b) => Cow::Borrowed(b),
                None => {
                    return Err(SceneError::invalid(
                        path,
                        format!("buffer {i} refers to the GLB binary chunk, which the file lacks"),
                    ));
                }
            },
            ::gltf::buffer::Source::Uri(uri) => {
                Cow::Owned(read_uri(path, dir, uri, &format!("buffer {i}"))?)
            }
        };
        if data.len() < buffer.length() {
            return Err(SceneError::invalid(
                path,
                format!(
                    "buffer {i} declares {} bytes but holds {} (truncated?)",
                    buffer.length(),
                    data.len()
                ),
            ));
        }
        out.push(data);
    }
    Ok(out)
}

/// The bytes of a buffer or image URI: a base64 data URI, or a file
/// relative to the glTF file.
fn read_uri(path: &Path, dir: &Path, uri: &str, what: &str) -> Result<Vec<u8>, SceneError> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let Some((meta, data)) = rest.split_once(',') else {
            return Err(SceneError::invalid(
                path,
                format!("{what}: malformed data URI"),
            ));
        };
        if !meta.ends_with(";base64") {
            return Err(SceneError::invalid(
                path,
                format!("{what}: only base64 data URIs are supported"),
            ));
        }
        return decode_base64(data).ok_or_else(|| {
            SceneError::parse(path, format!("{what}: the data URI is not valid base64"))
        });
    }
    if uri.contains("://") {
        return Err(SceneError::invalid(
            path,
            format!("{what}: '{}' is not a relative file path", one_line(uri)),
        ));
    }
    let decoded = percent_decode(uri).ok_or_else(|| {
        SceneError::invalid(path, format!("{what}: malformed URI '{}'", one_line(uri)))
    })?;
    read_file(&dir.join(decoded))
}

/// Standard base64 (padding optional, whitespace ignored).
fn decode_base64(text: &str) -> Option<Vec<u8>> {
    fn value(c: u8) -> Option<u32> {
        Some(match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' | b'-' => 62,
            b'/' | b'_' => 63,
            _ => return None,
        } as u32)
    }
    let digits: Vec<u8> = text.bytes().filter(|b| !b.is_ascii_whitespace()).collect();
    let digits = match digits.iter().position(|&b| b == b'=') {
        Some(p) => {
            if digits[p..].iter().any(|&b| b != b'=') || !digits.len().is_multiple_of(4) {
                return None;
            }
            &digits[..p]
        }
        None => &digits[..],
    };
    if digits.len() % 4 == 1 {
        return None;
    }
    let mut out = Vec::with_capacity(digits.len() / 4 * 3 + 2);
    for chunk in digits.chunks(4) {
        let mut acc = 0u32;
        for &c in chunk {
            acc = (acc << 6) | value(c)?;
        }
        let bits = chunk.len() * 6;
        acc <<= 24 - bits;
        let bytes = acc.to_be_bytes();
        out.extend_from_slice(&bytes[1..1 + bits / 8]);
    }
    Some(out)
}

/// `%XX` escapes decoded; `None` if malformed or not UTF-8.
fn percent_decode(s: &str) -> Option<String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = s.get(i + 1..i + 3)?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

fn component_size(t: DataType) -> usize {
    match t {
        DataType::I8 | DataType::U8 => 1,
        DataType::I16 | DataType::U16 => 2,
        DataType::U32 | DataType::F32 => 4,
    }
}

/// One component at the start of `b` (at least `component_size` long), as
/// stored, without normalisation.
fn component(b: &[u8], t: DataType) -> f64 {
    let at = |n: usize| -> [u8; 4] {
        let mut a = [0u8; 4];
        for (k, slot) in a.iter_mut().take(n).enumerate() {
            *slot = b.get(k).copied().unwrap_or(0);
        }
        a
    };
    match t {
        DataType::I8 => f64::from(at(1)[0] as i8),
        DataType::U8 => f64::from(at(1)[0]),
        DataType::I16 => {
            let a = at(2);
            f64::from(i16::from_le_bytes([a[0], a[1]]))
        }
        DataType::U16 => {
            let a = at(2);
            f64::from(u16::from_le_bytes([a[0], a[1]]))
        }
        DataType::U32 => f64::from(u32::from_le_bytes(at(4))),
        DataType::F32 => f64::from(f32::from_le_bytes(at(4))),
    }
}

/// Normalised integer to float, as glTF defines it.
fn normalize(v: f64, t: DataType) -> f64 {
    match t {
        DataType::I8 => (v / 127.0).max(-1.0),
        DataType::U8 => v / 255.0,
        DataType::I16 => (v / 32767.0).max(-1.0),
        DataType::U16 => v / 65535.0,
        DataType::U32 | DataType::F32 => v,
    }
}

impl<'a> Loader<'a> {
    fn err(&self, message: impl std::fmt::Display) -> SceneError {
        SceneError::invalid(self.path, message)
    }

    /// The bytes of buffer view `view`, checked against its buffer.
    fn view_bytes(&self, view: &::gltf::buffer::View) -> Result<&[u8], SceneError> {
        let data = self
            .buffers
            .get(view.buffer().index())
            .ok_or_else(|| self.err(format!("buffer view {} has no buffer", view.index())))?;
        let end = view.offset().checked_add(view.length());
        end.and_then(|end| data.get(view.offset()..end))
            .ok_or_else(|| {
                self.err(format!(
                    "buffer view {} (bytes {}..+{}) lies outside its buffer of {} bytes",
                    view.index(),
                    view.offset(),
                    view.length(),
                    data.len()
                ))
            })
    }

    /// `count` elements of `dims` components of type `t` from `view` at
    /// `offset`, every bound checked; `f` turns one raw component into `T`.
    #[allow(clippy::too_many_arguments)]
    fn read_elements<T>(
        &self,
        what: &str,
        view: &::gltf::buffer::View,
        offset: usize,
        count: usize,
        t: DataType,
        dims: usize,
        stride: Option<usize>,
        f: &dyn Fn(f64) -> T,
    ) -> Result<Vec<T>, SceneError> {
        let bytes = self.view_bytes(view)?;
        let csize = component_size(t);
        let elem = csize * dims;
        let stride = stride.unwrap_or(elem);
        if stride < elem {
            return Err(self.err(format!(
                "{what}: byte stride {stride} is less than the element size {elem}"
            )));
        }
        if count == 0 {
            return Ok(Vec::new());
        }
        let needed = (count - 1)
            .checked_mul(stride)
            .and_then(|n| n.checked_add(elem))
            .and_then(|n| n.checked_add(offset));
        match needed {
            Some(n) if n <= bytes.len() => {}
            _ => {
                return Err(self.err(format!(
                    "{what}: {count} elements at offset {offset} do not fit in buffer view {} of {} bytes",
                    view.index(),
                    bytes.len()
                )));
            }
        }
        let mut out = Vec::with_capacity(count.saturating_mul(dims));
        for i in 0..count {
            let start = offset + i * stride;
            for c in 0..dims {
                let at = start + c * csize;
                out.push(f(component(bytes.get(at..).unwrap_or(&[]), t)));
            }
        }
        Ok(out)
    }

    /// An accessor's values as flat components, sparse substitution applied.
    fn read_accessor<T: Clone>(
        &self,
        accessor: &Accessor,
        what: &str,
        dims: Dimensions,
        max_count: usize,
        f: &dyn Fn(f64) -> T,
        zero: T,
    ) -> Result<Vec<T>, SceneError> {
        let what = format!("{what} (accessor {})", accessor.index());
        if accessor.dimensions() != dims {
            return Err(self.err(format!(
                "{what} must be {dims:?}, not {:?}",
                accessor.dimensions()
            )));
        }
        let n = dims.multiplicity();
        let count = accessor.count();
        if count > max_count {
            return Err(SceneError::too_large(
                self.path,
                format!("{what} has {count} elements, over the limit of {max_count}"),
            ));
        }
        let t = accessor.data_type();
        let mut values = match accessor.view() {
            Some(view) => self.read_elements(
                &what,
                &view,
                accessor.offset(),
                count,
                t,
                n,
                view.stride(),
                f,
            )?,
            None => {
                if accessor.sparse().is_none() {
                    return Err(self.err(format!(
                        "{what} has neither a buffer view nor sparse values"
                    )));
                }
                vec![zero; count * n]
            }
        };
        if let Some(sparse) = accessor.sparse() {
            let k = sparse.count();
            if k > count {
                return Err(self.err(format!("{what}: {k} sparse values for {count} elements")));
            }
            let it = sparse.indices();
            let it_type = match it.index_type() {
                ::gltf::accessor::sparse::IndexType::U8 => DataType::U8,
                ::gltf::accessor::sparse::IndexType::U16 => DataType::U16,
                ::gltf::accessor::sparse::IndexType::U32 => DataType::U32,
            };
            let idx =
                self.read_elements(&what, &it.view(), it.offset(), k, it_type, 1, None, &|v| {
                    v as usize
                })?;
            let vals = sparse.values();
            let new = self.read_elements(&what, &vals.view(), vals.offset(), k, t, n, None, f)?;
            for (j, &i) in idx.iter().enumerate() {
                if i >= count {
                    return Err(self.err(format!(
                        "{what}: sparse index {i} is out of range ({count} elements)"
                    )));
                }
                for c in 0..n {
                    if let (Some(dst), Some(src)) = (values.get_mut(i * n + c), new.get(j * n + c))
                    {
                        *dst = src.clone();
                    }
                }
            }
        }
        Ok(values)
    }

    /// A float attribute (floats, or normalised integers).
    fn read_floats(
        &self,
        accessor: &Accessor,
        what: &str,
        dims: Dimensions,
    ) -> Result<Vec<f32>, SceneError> {
        let t = accessor.data_type();
        if t != DataType::F32 && (!accessor.normalized() || t == DataType::U32) {
            return Err(self.err(format!(
                "{what} (accessor {}) has component type {t:?}; floats or normalised integers expected",
                accessor.index()
            )));
        }
        self.read_accessor(
            accessor,
            what,
            dims,
            MAX_VERTICES,
            &|v| normalize(v, t) as f32,
            0.0,
        )
    }

    /// The triangle primitives of mesh `index`, decoded once.
    fn mesh(&mut self, mesh: &::gltf::Mesh) -> Result<Arc<Vec<(Mesh, Material)>>, SceneError> {
        if let Some(m) = self.meshes.get(&mesh.index()) {
            return Ok(m.clone());
        }
        let mut out = Vec::new();
        for primitive in mesh.primitives() {
            if primitive.mode() != Mode::Triangles {
                continue;
            }
            let Some(pos) = primitive.get(&Semantic::Positions) else {
                continue;
            };
            self.decoded_vertices = self.decoded_vertices.saturating_add(pos.count());
            if self.decoded_vertices > MAX_SCENE_VERTICES {
                return Err(too_many_vertices(self.path, self.decoded_vertices));
            }
            let p = self.read_floats(&pos, "POSITION", Dimensions::Vec3)?;
            let positions: Vec<Vec3> = p.chunks_exact(3).map(Vec3::from_slice).collect();
            // Every attribute of a primitive has the POSITION count; one that
            // has not is ignored, as if missing (normals are then recomputed).
            let same_count = |a: &Accessor| a.count() == pos.count();
            let normals: Vec<Vec3> = match primitive.get(&Semantic::Normals).filter(same_count) {
                Some(a) => self
                    .read_floats(&a, "NORMAL", Dimensions::Vec3)?
                    .chunks_exact(3)
                    .map(Vec3::from_slice)
                    .collect(),
                None => Vec::new(),
            };
            let material = self.material(&primitive.material())?;
            let set = primitive
                .material()
                .pbr_metallic_roughness()
                .base_color_texture()
                .map(|t| t.tex_coord())
                .unwrap_or(0);
            let uvs: Vec<Vec2> = match primitive.get(&Semantic::TexCoords(set)).filter(same_count) {
                Some(a) => self
                    .read_floats(&a, "TEXCOORD", Dimensions::Vec2)?
                    .chunks_exact(2)
                    .map(Vec2::from_slice)
                    .collect(),
                None => Vec::new(),
            };
            let index_count = primitive.indices().map_or(pos.count(), |a| a.count());
            self.decoded_indices = self.decoded_indices.saturating_add(index_count);
            if self.decoded_indices / 3 > MAX_TRIANGLES {
                return Err(too_many_triangles(self.path, self.decoded_indices / 3));
            }
            let indices: Vec<u32> = match primitive.indices() {
                Some(a) => {
                    if !matches!(a.data_type(), DataType::U8 | DataType::U16 | DataType::U32) {
                        return Err(self.err(format!(
                            "indices (accessor {}) must be unsigned integers, not {:?}",
                            a.index(),
                            a.data_type()
                        )));
                    }
                    self.read_accessor(
                        &a,
                        "indices",
                        Dimensions::Scalar,
                        3 * MAX_TRIANGLES,
                        &|v| v as u32,
                        0,
                    )?
                }
                None => (0..u32::try_from(positions.len()).unwrap_or(u32::MAX)).collect(),
            };
            out.push((
                Mesh {
                    positions,
                    normals,
                    uvs,
                    indices,
                },
                material,
            ));
        }
        let out = Arc::new(out);
        self.meshes.insert(mesh.index(), out.clone());
        Ok(out)
    }

    fn material(&mut self, m: &::gltf::Material) -> Result<Material, SceneError> {
        let mut material = self.default_material.clone();
        if m.index().is_none() {
            return Ok(material);
        }
        let pbr = m.pbr_metallic_roughness();
        let f = pbr.base_color_factor();
        let albedo = Vec3::new(f[0], f[1], f[2]);
        material.albedo = if albedo.is_finite() {
            albedo.clamp(Vec3::ZERO, Vec3::ONE)
        } else {
            Vec3::ONE
        };
        material.albedo_texture = match pbr.base_color_texture() {
            Some(info) => Some(self.texture(info.texture().source().index())?),
            None => None,
        };
        Ok(material)
    }

    fn texture(&mut self, image: usize) -> Result<Arc<Texture>, SceneError> {
        if let Some(t) = self.textures.get(&image) {
            return Ok(t.clone());
        }
        let what = format!("image {image}");
        let json = self
            .doc
            .as_json()
            .images
            .get(image)
            .ok_or_else(|| self.err(format!("{what} does not exist")))?;
        let texture = if let Some(view) = json.buffer_view {
            let view = self
                .doc
                .views()
                .nth(view.value())
                .ok_or_else(|| self.err(format!("{what}: no buffer view {}", view.value())))?;
            let bytes = self.view_bytes(&view)?;
            images::decode_texture(self.path, bytes, self.texture_budget)
                .map_err(|e| self.err(format!("{what}: {}", message_of(&e))))?
        } else if let Some(uri) = &json.uri {
            if uri.starts_with("data:") {
                let bytes = read_uri(self.path, &self.dir, uri, &what)?;
                images::decode_texture(self.path, &bytes, self.texture_budget)
                    .map_err(|e| self.err(format!("{what}: {}", message_of(&e))))?
            } else {
                let file = self.dir.join(
                    percent_decode(uri)
                        .ok_or_else(|| self.err(format!("{what}: malformed URI")))?,
                );
                images::decode_texture(&file, &read_file(&file)?, self.texture_budget)?
            }
        } else {
            return Err(self.err(format!("{what} has neither a URI nor a buffer view")));
        };
        self.texture_budget = self
            .texture_budget
            .saturating_sub(u64::from(texture.width) * u64::from(texture.height));
        let texture = Arc::new(texture);
        self.textures.insert(image, texture.clone());
        Ok(texture)
    }

    /// Depth-first over the node graph with an explicit stack, applying the
    /// transforms on the way down.
    fn walk(&mut self) -> Result<Vec<Object>, SceneError> {
        let doc = self.doc;
        let roots: Vec<usize> = match doc.default_scene() {
            Some(s) => s.nodes().map(|n| n.index()).collect(),
            None if doc.scenes().len() > 0 => doc
                .scenes()
                .flat_map(|s| s.nodes().map(|n| n.index()).collect::<Vec<_>>())
                .collect(),
            None => {
                let mut is_child = vec![false; doc.nodes().len()];
                for n in doc.nodes() {
                    for c in n.children() {
                        if let Some(slot) = is_child.get_mut(c.index()) {
                            *slot = true;
                        }
                    }
                }
                (0..is_child.len()).filter(|&i| !is_child[i]).collect()
            }
        };
        let nodes: Vec<::gltf::Node> = doc.nodes().collect();

        enum Step {
            Enter(usize, Mat4),
            Leave(usize),
        }
        let mut stack: Vec<Step> = roots
            .iter()
            .rev()
            .map(|&i| Step::Enter(i, Mat4::IDENTITY))
            .collect();
        let mut on_path = vec![false; nodes.len()];
        let mut visits = 0usize;
        let mut triangles = 0usize;
        let mut vertices = 0usize;
        let mut objects = Vec::new();
        while let Some(step) = stack.pop() {
            let (index, parent) = match step {
                Step::Leave(i) => {
                    if let Some(slot) = on_path.get_mut(i) {
                        *slot = false;
                    }
                    continue;
                }
                Step::Enter(i, m) => (i, m),
            };
            let Some(node) = nodes.get(index) else {
                return Err(self.err(format!("node {index} does not exist")));
            };
            visits += 1;
            if visits > MAX_GLTF_NODE_VISITS {
                return Err(SceneError::too_large(
                    self.path,
                    format!(
                        "the scene graph visits more than {MAX_GLTF_NODE_VISITS} nodes \
                         (too deep or too heavily instanced)"
                    ),
                ));
            }
            if on_path.get(index).copied().unwrap_or(false) {
                return Err(self.err(format!(
                    "the node hierarchy has a cycle through node {index}"
                )));
            }
            if let Some(slot) = on_path.get_mut(index) {
                *slot = true;
            }
            let world = parent * Mat4::from_cols_array_2d(&node.transform().matrix());

            if let Some(mesh) = node.mesh() {
                let primitives = self.mesh(&mesh)?;
                let base = mesh
                    .name()
                    .or(node.name())
                    .map(str::to_string)
                    .unwrap_or_else(|| format!("mesh {}", mesh.index()));
                for (k, (local, material)) in primitives.iter().enumerate() {
                    if local.indices.len() < 3 {
                        // Nothing to draw: the sanitizer would drop it.
                        continue;
                    }
                    triangles = triangles.saturating_add(local.indices.len() / 3);
                    if triangles > MAX_TRIANGLES {
                        return Err(too_many_triangles(self.path, triangles));
                    }
                    vertices = vertices.saturating_add(local.positions.len());
                    if vertices > MAX_SCENE_VERTICES {
                        return Err(too_many_vertices(self.path, vertices));
                    }
                    if objects.len() == MAX_OBJECTS {
                        return Err(too_many_objects(self.path));
                    }
                    let name = if primitives.len() > 1 {
                        format!("{base} #{k}")
                    } else {
                        base.clone()
                    };
                    objects.push(Object {
                        name: object_name(self.path, &name),
                        mesh: local.transformed(world),
                        material: material.clone(),
                    });
                }
            }

            stack.push(Step::Leave(index));
            let children: Vec<usize> = node.children().map(|c| c.index()).collect();
            for &c in children.iter().rev() {
                stack.push(Step::Enter(c, world));
            }
        }
        Ok(objects)
    }
}

/// The message part of a loader error (without the path it names).
fn message_of(e: &SceneError) -> String {
    match e {
        SceneError::Parse { message, .. }
        | SceneError::Invalid { message, .. }
        | SceneError::TooLarge { message, .. } => message.clone(),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_decodes_with_and_without_padding() {
        assert_eq!(decode_base64("aGVsbG8=").as_deref(), Some(&b"hello"[..]));
        assert_eq!(decode_base64("aGVsbG8").as_deref(), Some(&b"hello"[..]));
        assert_eq!(decode_base64("aGVsbG8h").as_deref(), Some(&b"hello!"[..]));
        assert_eq!(decode_base64("").as_deref(), Some(&b""[..]));
        assert_eq!(decode_base64("a"), None);
        assert_eq!(decode_base64("aG=sbG8="), None);
        assert_eq!(decode_base64("aGVs*G8="), None);
    }

    #[test]
    fn percent_decoding() {
        assert_eq!(
            percent_decode("my%20mesh.bin").as_deref(),
            Some("my mesh.bin")
        );
        assert_eq!(percent_decode("bad%2"), None);
        assert_eq!(percent_decode("bad%zz"), None);
    }

    #[test]
    fn normalised_components() {
        assert_eq!(normalize(255.0, DataType::U8), 1.0);
        assert_eq!(normalize(-128.0, DataType::I8), -1.0);
        assert_eq!(component(&[0, 0, 128, 63], DataType::F32), 1.0);
        assert_eq!(component(&[1], DataType::U16), 1.0);
    }
}
