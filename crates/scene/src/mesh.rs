//! Triangle meshes and their materials, in world space once loaded.

use std::sync::Arc;

use glam::{Mat3, Mat4, Vec2, Vec3, Vec4};

/// Axis-aligned bounding box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    pub min: Vec3,
    pub max: Vec3,
}

impl Aabb {
    pub fn empty() -> Self {
        Aabb {
            min: Vec3::splat(f32::INFINITY),
            max: Vec3::splat(f32::NEG_INFINITY),
        }
    }
    pub fn is_empty(&self) -> bool {
        self.min.x > self.max.x
    }
    pub fn grow(&mut self, p: Vec3) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }
    pub fn union(&self, o: &Aabb) -> Aabb {
        Aabb {
            min: self.min.min(o.min),
            max: self.max.max(o.max),
        }
    }
    pub fn center(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }
    pub fn size(&self) -> Vec3 {
        if self.is_empty() {
            Vec3::ZERO
        } else {
            self.max - self.min
        }
    }
    pub fn diagonal(&self) -> f32 {
        self.size().length()
    }
}

/// An RGBA8 texture as stored in the file: colour channels sRGB-encoded.
#[derive(Debug, Clone, PartialEq)]
pub struct Texture {
    pub width: u32,
    pub height: u32,
    /// `width * height * 4` bytes, row 0 at the top.
    pub rgba8: Vec<u8>,
}

impl Texture {
    /// Bilinear lookup with repeat wrapping, decoded to linear RGBA. `uv`
    /// follows glTF: (0, 0) is the top-left of the image.
    pub fn sample_linear(&self, uv: Vec2) -> Vec4 {
        let (w, h) = (self.width as f32, self.height as f32);
        let x = uv.x * w - 0.5;
        let y = uv.y * h - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let texel = |xi: f32, yi: f32| -> Vec4 {
            let xi = (xi as i64).rem_euclid(self.width as i64) as usize;
            let yi = (yi as i64).rem_euclid(self.height as i64) as usize;
            let i = (yi * self.width as usize + xi) * 4;
            let p = &self.rgba8[i..i + 4];
            Vec4::new(
                srgb_to_linear(p[0]),
                srgb_to_linear(p[1]),
                srgb_to_linear(p[2]),
                p[3] as f32 / 255.0,
            )
        };
        let a = texel(x0, y0).lerp(texel(x0 + 1.0, y0), fx);
        let b = texel(x0, y0 + 1.0).lerp(texel(x0 + 1.0, y0 + 1.0), fx);
        a.lerp(b, fy)
    }
}

/// The sRGB transfer function, decoded.
pub fn srgb_to_linear(v: u8) -> f32 {
    let c = v as f32 / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// A surface's material. Diffuse albedo drives every term of the frame; the
/// specular part only enters the point-light `light` term (Blinn-Phong).
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    /// Linear diffuse albedo ρ, each channel in [0, 1].
    pub albedo: Vec3,
    /// Optional texture multiplied into `albedo` (sRGB-encoded texels).
    pub albedo_texture: Option<Arc<Texture>>,
    /// Blinn-Phong specular strength in [0, 1].
    pub specular: f32,
    /// Blinn-Phong exponent, in [1, 4096].
    pub shininess: f32,
}

impl Default for Material {
    fn default() -> Self {
        Material {
            albedo: Vec3::splat(0.8),
            albedo_texture: None,
            specular: 0.2,
            shininess: 32.0,
        }
    }
}

impl Material {
    /// Albedo at a surface point with texture coordinate `uv`.
    pub fn albedo_at(&self, uv: Vec2) -> Vec3 {
        match &self.albedo_texture {
            Some(t) => self.albedo * t.sample_linear(uv).truncate(),
            None => self.albedo,
        }
    }
}

/// An indexed triangle mesh. After [`Mesh::sanitized`] every index is in
/// range, every position and normal is finite, normals are unit length, and
/// `uvs` is either empty or as long as `positions`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mesh {
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    pub uvs: Vec<Vec2>,
    pub indices: Vec<u32>,
}

/// What [`Mesh::sanitized`] did to a mesh, so loaders can report it.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct SanitizeReport {
    pub dropped_triangles: usize,
    /// Vertices that were not finite, zeroed once no triangle used them.
    pub cleared_vertices: usize,
    pub recomputed_normals: bool,
    pub dropped_uvs: bool,
}

impl Mesh {
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    pub fn bounds(&self) -> Aabb {
        let mut b = Aabb::empty();
        for &i in &self.indices {
            b.grow(self.positions[i as usize]);
        }
        b
    }

    /// The documented policy for bad geometry: triangles with an index out of
    /// range, a non-finite corner or zero area are dropped (and non-finite
    /// vertices, then unused, are set to zero); normals that are
    /// missing, of the wrong count, zero or not finite are recomputed as smooth
    /// (area-weighted) vertex normals; texture coordinates of the wrong count
    /// or not finite are dropped. An empty result is an error of the caller's
    /// (`triangle_count() == 0`).
    pub fn sanitized(mut self) -> (Mesh, SanitizeReport) {
        let mut report = SanitizeReport::default();
        let n = self.positions.len();
        let tri_count = self.indices.len() / 3;
        let mut kept = Vec::with_capacity(tri_count * 3);
        for t in self.indices.chunks_exact(3) {
            if t.iter().any(|&i| i as usize >= n) {
                report.dropped_triangles += 1;
                continue;
            }
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| self.positions[i as usize]);
            let area2 = (b - a).cross(c - a).length_squared();
            let usable =
                a.is_finite() && b.is_finite() && c.is_finite() && area2 > 0.0 && area2.is_finite();
            if !usable {
                report.dropped_triangles += 1;
                continue;
            }
            kept.extend_from_slice(t);
        }
        if !self.indices.len().is_multiple_of(3) {
            // A trailing partial triangle.
            report.dropped_triangles += 1;
        }
        self.indices = kept;
        // A vertex that is not finite is no triangle's corner any more; zero
        // it so that every position is finite, as documented.
        for p in &mut self.positions {
            if !p.is_finite() {
                *p = Vec3::ZERO;
                report.cleared_vertices += 1;
            }
        }

        let unit_normals: Option<Vec<Vec3>> = if self.normals.len() == n {
            self.normals.iter().map(|&v| unit(v)).collect()
        } else {
            None
        };
        if let Some(normals) = unit_normals {
            self.normals = normals;
        } else {
            self.normals = smooth_normals(&self.positions, &self.indices);
            report.recomputed_normals = true;
        }
        if !self.uvs.is_empty() && (self.uvs.len() != n || !self.uvs.iter().all(|v| v.is_finite()))
        {
            self.uvs.clear();
            report.dropped_uvs = true;
        }
        (self, report)
    }

    /// A copy in another frame: positions by `m`, normals by its inverse
    /// transpose.
    pub fn transformed(&self, m: Mat4) -> Mesh {
        let normal_matrix = Mat3::from_mat4(m).inverse().transpose();
        let flip = Mat3::from_mat4(m).determinant() < 0.0;
        let mut indices = self.indices.clone();
        if flip {
            // A mirroring transform turns the winding; keep faces front-facing.
            for t in indices.chunks_exact_mut(3) {
                t.swap(1, 2);
            }
        }
        Mesh {
            positions: self
                .positions
                .iter()
                .map(|&p| m.transform_point3(p))
                .collect(),
            normals: self
                .normals
                .iter()
                .map(|&v| unit(normal_matrix * v).unwrap_or(Vec3::Y))
                .collect(),
            uvs: self.uvs.clone(),
            indices,
        }
    }

    /// Appends another mesh's triangles.
    pub fn append(&mut self, other: &Mesh) {
        let base = self.positions.len() as u32;
        let want_uvs = !self.uvs.is_empty() || self.positions.is_empty();
        self.positions.extend_from_slice(&other.positions);
        self.normals.extend_from_slice(&other.normals);
        if want_uvs && other.uvs.len() == other.positions.len() {
            self.uvs.extend_from_slice(&other.uvs);
        } else {
            self.uvs.clear();
        }
        self.indices.extend(other.indices.iter().map(|i| i + base));
    }
}

/// Area-weighted vertex normals: each triangle adds its unnormalised face
/// normal (twice its area) to its three corners. Vertices no triangle uses
/// get +Y.
pub fn smooth_normals(positions: &[Vec3], indices: &[u32]) -> Vec<Vec3> {
    let mut normals = vec![Vec3::ZERO; positions.len()];
    for t in indices.chunks_exact(3) {
        let [a, b, c] = [t[0], t[1], t[2]].map(|i| i as usize);
        let face = (positions[b] - positions[a]).cross(positions[c] - positions[a]);
        normals[a] += face;
        normals[b] += face;
        normals[c] += face;
    }
    normals
        .into_iter()
        .map(|n| unit(n).unwrap_or(Vec3::Y))
        .collect()
}

/// `v` scaled to unit length, or `None` if it is zero or not finite. Scaled
/// by its largest component first, so that the squared length of a large
/// (or tiny) but finite vector cannot overflow (or vanish) on the way.
pub fn unit(v: Vec3) -> Option<Vec3> {
    if !v.is_finite() {
        return None;
    }
    let m = v.abs().max_element();
    if m > 0.0 {
        Some((v / m).normalize())
    } else {
        None
    }
}

/// One drawable object: a world-space mesh with one material.
#[derive(Debug, Clone, PartialEq)]
pub struct Object {
    pub name: String,
    pub mesh: Mesh,
    pub material: Material,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad() -> Mesh {
        Mesh {
            positions: vec![
                Vec3::new(0.0, 0.0, 0.0),
                Vec3::new(1.0, 0.0, 0.0),
                Vec3::new(1.0, 0.0, -1.0),
                Vec3::new(0.0, 0.0, -1.0),
            ],
            normals: vec![],
            uvs: vec![],
            indices: vec![0, 1, 2, 0, 2, 3],
        }
    }

    #[test]
    fn missing_normals_become_smooth_normals_facing_the_winding() {
        let (m, r) = quad().sanitized();
        assert!(r.recomputed_normals);
        for n in &m.normals {
            assert!((*n - Vec3::Y).length() < 1e-6, "{n}");
        }
    }

    #[test]
    fn huge_and_tiny_normals_are_kept_unit_length() {
        let mut m = quad();
        m.normals = vec![
            Vec3::new(0.0, 7.7e34, 0.0),
            Vec3::new(0.0, 1e-30, 0.0),
            Vec3::new(0.0, f32::MAX, f32::MAX),
            Vec3::Y,
        ];
        let (m, r) = m.sanitized();
        assert!(!r.recomputed_normals);
        for n in &m.normals {
            assert!((n.length() - 1.0).abs() < 1e-6, "{n}");
        }
        assert!((m.normals[2] - Vec3::new(0.0, 1.0, 1.0).normalize()).length() < 1e-6);
    }

    #[test]
    fn bad_triangles_are_dropped() {
        let mut m = quad();
        m.indices.extend_from_slice(&[0, 1, 7]); // out of range
        m.indices.extend_from_slice(&[0, 0, 1]); // degenerate
        m.positions.push(Vec3::new(f32::NAN, 0.0, 0.0));
        m.indices.extend_from_slice(&[0, 1, 4]); // NaN corner
        let (m, r) = m.sanitized();
        assert_eq!(r.dropped_triangles, 3);
        assert_eq!(m.triangle_count(), 2);
    }

    #[test]
    fn mirroring_transform_keeps_faces_front_facing() {
        let (m, _) = quad().sanitized();
        let t = m.transformed(Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0)));
        let [a, b, c] = [0, 1, 2].map(|k| t.positions[t.indices[k] as usize]);
        let face = (b - a).cross(c - a).normalize();
        assert!(face.dot(t.normals[t.indices[0] as usize]) > 0.99);
    }
}
