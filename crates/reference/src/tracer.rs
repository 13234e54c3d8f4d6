//! Ray queries over every triangle of a scene: an eight-wide compressed BVH
//! (`obvhs`'s CWBVH) for traversal, a watertight two-sided test per triangle
//! ([`crate::watertight`]: no ray slips between triangles sharing an edge), and
//! the surface data (two-sided normals, texture coordinates, material) of a
//! hit; and the scene environment's sampling distribution.

use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Duration;

use glam::{Vec2, Vec3, Vec3A};
use obvhs::{
    Boundable, BvhBuildParams,
    aabb::Aabb,
    cwbvh::{CwBvh, builder::build_cwbvh},
    ray::{Ray, RayHit},
    triangle::Triangle,
};
use ssdo_scene::{Material, Scene};

use crate::env_sampling::EnvironmentDistribution;
use crate::watertight::ShearedRay;

/// One triangle's corners, exactly as the mesh gives them: the watertight
/// test needs triangles that share a corner to see the same point.
type TriGeometry = [Vec3; 3];

/// How far each triangle's box is grown on every side, as a fraction of the
/// scene's size: 2^-18, 64 float steps at that size. The traversal's slab
/// test of a node rounds, and a ray through a corner or along an edge that
/// lies exactly on a node's box (common: a child's box often shares the
/// parent's faces) could otherwise be judged outside the box, and the
/// triangles inside it never tested. 64 steps cover the slab test's few
/// roundings for rays that start within several scene sizes of the
/// geometry. Growing boxes changes no result, only the nodes visited.
const BOX_PADDING: f32 = 1.0 / 262_144.0;

/// A triangle whose bounds are grown by `padding` on every side.
struct PaddedTriangle {
    triangle: Triangle,
    padding: f32,
}

impl Boundable for PaddedTriangle {
    fn aabb(&self) -> Aabb {
        let b = self.triangle.aabb();
        let pad = Vec3A::splat(self.padding);
        Aabb::new(b.min - pad, b.max + pad)
    }
}

/// An `obvhs` ray. Negative zeros in the direction become positive: the
/// traversal picks a child order from `direction < 0` and slabs from the
/// sign of `1 / direction`, which disagree on -0.0 and then miss the node.
#[inline(always)]
fn make_ray(origin: Vec3, dir: Vec3, t_min: f32, t_max: f32) -> Ray {
    Ray::new(origin.into(), Vec3A::from(dir) + Vec3A::ZERO, t_min, t_max)
}

/// What the shading needs of one triangle besides its geometry.
#[derive(Debug, Clone, Copy)]
struct TriShading {
    /// Unit normal of the winding, (v1 - v0) × (v2 - v0).
    geometric_normal: Vec3,
    normals: [Vec3; 3],
    uvs: [Vec2; 3],
    material: u32,
    /// Index of the triangle in scene order (objects in order, then their
    /// triangles in index order).
    scene_index: u32,
}

/// A ray's closest hit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    /// Distance along the (unit) ray direction.
    pub t: f32,
    /// The triangle's slot in the tracer (use [`Tracer::surface`]).
    pub slot: u32,
    /// Barycentric weights of the second and third corner.
    pub barycentric: Vec2,
}

/// A surface point as the estimators see it, two-sided: both normals face
/// the side the ray came from.
#[derive(Debug, Clone, Copy)]
pub struct Surface<'a> {
    pub position: Vec3,
    /// Unit normal of the triangle's plane, flipped to face the ray origin.
    pub geometric_normal: Vec3,
    /// Interpolated and normalised vertex normal, flipped together with the
    /// geometric normal.
    pub shading_normal: Vec3,
    pub uv: Vec2,
    pub material: &'a Material,
    /// Index of the triangle in scene order.
    pub triangle: u32,
}

impl Surface<'_> {
    pub fn albedo(&self) -> Vec3 {
        self.material.albedo_at(self.uv)
    }
}

/// The scene's triangles in a BVH, the distribution that samples its
/// environment, and a count of the rays traced.
pub struct Tracer {
    bvh: Option<CwBvh>,
    /// Geometry and shading data in the BVH's primitive order.
    geometry: Vec<TriGeometry>,
    shading: Vec<TriShading>,
    materials: Vec<Material>,
    triangle_count: usize,
    epsilon: f32,
    environment: Option<EnvironmentDistribution>,
    rays: AtomicU64,
}

impl Tracer {
    /// Builds the BVH over all triangles of all objects (world space) and
    /// the environment's sampling distribution.
    pub fn new(scene: &Scene) -> Tracer {
        let environment = EnvironmentDistribution::new(&scene.environment);
        let mut triangles = Vec::with_capacity(scene.triangle_count());
        let mut shading = Vec::with_capacity(scene.triangle_count());
        let mut materials = Vec::with_capacity(scene.objects.len());
        for (object_index, object) in scene.objects.iter().enumerate() {
            materials.push(object.material.clone());
            let mesh = &object.mesh;
            let n = mesh.positions.len();
            for corners in mesh.indices.chunks_exact(3) {
                let idx = [corners[0], corners[1], corners[2]].map(|i| i as usize);
                if idx.iter().any(|&i| i >= n) {
                    continue;
                }
                let [a, b, c] = idx.map(|i| mesh.positions[i]);
                let face = (b - a).cross(c - a);
                let area2 = face.length_squared();
                if !area2.is_finite() || area2 <= 0.0 {
                    continue;
                }
                let geometric_normal = face.normalize();
                let normals = idx.map(|i| {
                    mesh.normals
                        .get(i)
                        .copied()
                        .filter(|v| v.is_finite())
                        .unwrap_or(geometric_normal)
                });
                let uvs = if mesh.uvs.len() == n {
                    idx.map(|i| mesh.uvs[i])
                } else {
                    [Vec2::ZERO; 3]
                };
                shading.push(TriShading {
                    geometric_normal,
                    normals,
                    uvs,
                    material: object_index as u32,
                    scene_index: triangles.len() as u32,
                });
                triangles.push(Triangle {
                    v0: a.into(),
                    v1: b.into(),
                    v2: c.into(),
                });
            }
        }

        let bounds = scene.bounds();
        let scale = if bounds.is_empty() {
            1.0
        } else {
            bounds
                .diagonal()
                .max(bounds.min.abs().max_element())
                .max(bounds.max.abs().max_element())
        };
        // Far above the rounding error of a hit point (about 1e-7 of the
        // coordinates), far below any feature of a scene.
        let epsilon = (scale * 1e-5).max(1e-7);

        let triangle_count = triangles.len();
        if triangles.is_empty() {
            return Tracer {
                bvh: None,
                geometry: Vec::new(),
                shading: Vec::new(),
                materials,
                triangle_count,
                epsilon,
                environment,
                rays: AtomicU64::new(0),
            };
        }

        let padding = scale * BOX_PADDING;
        let padded: Vec<PaddedTriangle> = triangles
            .iter()
            .map(|&triangle| PaddedTriangle { triangle, padding })
            .collect();
        let bvh = build_cwbvh(
            &padded,
            BvhBuildParams::medium_build(),
            &mut Duration::default(),
        );
        let geometry = bvh
            .primitive_indices
            .iter()
            .map(|&i| {
                let t = &triangles[i as usize];
                [t.v0, t.v1, t.v2].map(Vec3::from)
            })
            .collect();
        let shading = bvh
            .primitive_indices
            .iter()
            .map(|&i| shading[i as usize])
            .collect();
        Tracer {
            bvh: Some(bvh),
            geometry,
            shading,
            materials,
            triangle_count,
            epsilon,
            environment,
            rays: AtomicU64::new(0),
        }
    }

    /// Number of triangles traced (the scene's, less any degenerate ones).
    pub fn triangle_count(&self) -> usize {
        self.triangle_count
    }

    /// The distance secondary rays start off their surface, along the
    /// geometric normal: 1e-5 of the scene's size.
    pub fn epsilon(&self) -> f32 {
        self.epsilon
    }

    /// The distribution that samples the scene's environment; `None` for a
    /// uniform or black one.
    pub fn environment_distribution(&self) -> Option<&EnvironmentDistribution> {
        self.environment.as_ref()
    }

    /// Rays traced through this tracer so far: by [`Tracer::intersect`],
    /// [`Tracer::occluded`] and every render that used it.
    pub fn rays_traced(&self) -> u64 {
        self.rays.load(Ordering::Relaxed)
    }

    pub(crate) fn add_rays(&self, n: u64) {
        self.rays.fetch_add(n, Ordering::Relaxed);
    }

    /// The closest hit along `origin + t dir`, `t` in `(t_min, t_max)`;
    /// `dir` must be unit length for `t` to be a distance. Counted.
    pub fn intersect(&self, origin: Vec3, dir: Vec3, t_min: f32, t_max: f32) -> Option<Hit> {
        self.add_rays(1);
        self.closest(origin, dir, t_min, t_max)
    }

    /// Whether anything lies along `origin + t dir`, `t` in `(0, t_max)`.
    /// Counted.
    pub fn occluded(&self, origin: Vec3, dir: Vec3, t_max: f32) -> bool {
        self.add_rays(1);
        self.any(origin, dir, t_max)
    }

    /// [`Tracer::intersect`] without counting (the estimators count per row).
    pub(crate) fn closest(&self, origin: Vec3, dir: Vec3, t_min: f32, t_max: f32) -> Option<Hit> {
        let bvh = self.bvh.as_ref()?;
        let ray = make_ray(origin, dir, t_min, t_max);
        let sheared = ShearedRay::new(origin, Vec3::from(ray.direction));
        let mut hit = RayHit::none();
        let mut barycentric = Vec2::ZERO;
        let found = bvh.ray_traverse(ray, &mut hit, |ray, slot| {
            match sheared.intersect(&self.geometry[slot], ray.tmin, ray.tmax) {
                // Only hits closer than the current one reach here (the
                // traversal shortens `ray.tmax`), so this one is taken.
                Some((t, u, v)) => {
                    barycentric = Vec2::new(u, v);
                    t
                }
                None => f32::INFINITY,
            }
        });
        found.then_some(Hit {
            t: hit.t,
            slot: hit.primitive_id,
            barycentric,
        })
    }

    /// [`Tracer::occluded`] without counting.
    pub(crate) fn any(&self, origin: Vec3, dir: Vec3, t_max: f32) -> bool {
        let Some(bvh) = self.bvh.as_ref() else {
            return false;
        };
        let ray = make_ray(origin, dir, 0.0, t_max);
        let sheared = ShearedRay::new(origin, Vec3::from(ray.direction));
        !bvh.ray_traverse_miss(ray, |ray, slot| {
            sheared
                .intersect(&self.geometry[slot], ray.tmin, ray.tmax)
                .map_or(f32::INFINITY, |(t, _, _)| t)
        })
    }

    /// The surface at a hit of a ray with direction `dir`. Two-sided: when
    /// the geometric normal faces away from the ray origin, both normals are
    /// flipped.
    pub fn surface(&self, hit: &Hit, dir: Vec3) -> Surface<'_> {
        let [v0, v1, v2] = self.geometry[hit.slot as usize];
        let s = &self.shading[hit.slot as usize];
        let (u, v) = (hit.barycentric.x, hit.barycentric.y);
        let w = 1.0 - u - v;
        let position = v0 + (v1 - v0) * u + (v2 - v0) * v;
        let interpolated = s.normals[0] * w + s.normals[1] * u + s.normals[2] * v;
        let mut geometric_normal = s.geometric_normal;
        let mut shading_normal = interpolated.try_normalize().unwrap_or(geometric_normal);
        if geometric_normal.dot(dir) > 0.0 {
            geometric_normal = -geometric_normal;
            shading_normal = -shading_normal;
        }
        Surface {
            position,
            geometric_normal,
            shading_normal,
            uv: s.uvs[0] * w + s.uvs[1] * u + s.uvs[2] * v,
            material: &self.materials[s.material as usize],
            triangle: s.scene_index,
        }
    }

    /// The origin of a ray leaving `surface` in direction `dir`: offset by
    /// [`Tracer::epsilon`] along the geometric normal, to the side `dir`
    /// goes.
    pub fn offset_origin(&self, surface: &Surface, dir: Vec3) -> Vec3 {
        let n = surface.geometric_normal;
        let side = if n.dot(dir) >= 0.0 { 1.0 } else { -1.0 };
        surface.position + n * (side * self.epsilon)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ssdo_scene::{Camera, Environment, Mesh, Object};

    fn scene_of(meshes: Vec<Mesh>) -> Scene {
        Scene {
            name: "test".into(),
            camera: Camera::default(),
            environment: Environment::uniform(Vec3::ONE),
            lights: vec![],
            directional_lights: vec![],
            objects: meshes
                .into_iter()
                .enumerate()
                .map(|(i, mesh)| Object {
                    name: format!("object {i}"),
                    mesh: mesh.sanitized().0,
                    material: Material::default(),
                })
                .collect(),
            parameters: vec![],
        }
    }

    fn triangle() -> Mesh {
        Mesh {
            positions: vec![
                Vec3::new(0.0, 0.0, 0.0),
                Vec3::new(2.0, 0.0, 0.0),
                Vec3::new(0.0, 2.0, 0.0),
            ],
            normals: vec![
                Vec3::Z,
                Vec3::new(1.0, 0.0, 1.0).normalize(),
                Vec3::new(0.0, 1.0, 1.0).normalize(),
            ],
            uvs: vec![Vec2::ZERO, Vec2::X, Vec2::Y],
            indices: vec![0, 1, 2],
        }
    }

    #[test]
    fn hits_interpolate_position_normal_and_uv() {
        let tracer = Tracer::new(&scene_of(vec![triangle()]));
        let origin = Vec3::new(0.5, 0.25, 3.0);
        let hit = tracer
            .intersect(origin, -Vec3::Z, 0.0, f32::INFINITY)
            .unwrap();
        assert!((hit.t - 3.0).abs() < 1e-6);
        let s = tracer.surface(&hit, -Vec3::Z);
        assert!((s.position - Vec3::new(0.5, 0.25, 0.0)).length() < 1e-6);
        assert!((s.uv - Vec2::new(0.25, 0.125)).length() < 1e-6);
        let n = (Vec3::Z * 0.625
            + Vec3::new(1.0, 0.0, 1.0).normalize() * 0.25
            + Vec3::new(0.0, 1.0, 1.0).normalize() * 0.125)
            .normalize();
        assert!((s.shading_normal - n).length() < 1e-5);
        assert_eq!(s.geometric_normal, Vec3::Z);
        assert_eq!(tracer.rays_traced(), 1);
    }

    #[test]
    fn surfaces_are_two_sided() {
        let tracer = Tracer::new(&scene_of(vec![triangle()]));
        let origin = Vec3::new(0.5, 0.25, -3.0);
        let hit = tracer
            .intersect(origin, Vec3::Z, 0.0, f32::INFINITY)
            .unwrap();
        let s = tracer.surface(&hit, Vec3::Z);
        assert_eq!(s.geometric_normal, -Vec3::Z);
        assert!(s.shading_normal.z < -0.9);
    }

    #[test]
    fn closest_of_several_and_ranges() {
        let mut far = triangle();
        for p in &mut far.positions {
            p.z -= 1.0;
        }
        let tracer = Tracer::new(&scene_of(vec![far, triangle()]));
        let o = Vec3::new(0.3, 0.3, 2.0);
        let hit = tracer.intersect(o, -Vec3::Z, 0.0, f32::INFINITY).unwrap();
        assert!((hit.t - 2.0).abs() < 1e-6);
        assert_eq!(tracer.surface(&hit, -Vec3::Z).triangle, 1);
        assert!(tracer.occluded(o, -Vec3::Z, 2.5));
        assert!(!tracer.occluded(o, -Vec3::Z, 1.5));
        assert!(tracer.intersect(o, -Vec3::Z, 0.0, 1.5).is_none());
        // Missing beside the triangles.
        assert!(!tracer.occluded(Vec3::new(3.0, 3.0, 2.0), -Vec3::Z, f32::INFINITY));
        assert_eq!(tracer.triangle_count(), 2);
    }

    #[test]
    fn the_shared_edge_of_a_quad_does_not_leak() {
        let tracer = Tracer::new(&scene_of(vec![ssdo_scene::primitives::plane(2.0, 2.0)]));
        // The diagonal from (-1, -1) to (1, 1) in XZ.
        for k in -8..=8 {
            let x = k as f32 / 9.0;
            assert!(tracer.occluded(Vec3::new(x, 1.0, x), -Vec3::Y, 2.0), "{x}");
        }
    }

    #[test]
    fn axis_aligned_rays_with_negative_zeros_hit() {
        let tracer = Tracer::new(&scene_of(vec![ssdo_scene::primitives::cuboid(Vec3::ONE)]));
        for axis in [Vec3::X, Vec3::Y, Vec3::Z] {
            for dir in [axis, -axis, axis * -1.0 + Vec3::splat(-0.0)] {
                let hit = tracer.intersect(Vec3::ZERO, dir, 0.0, f32::INFINITY);
                assert!(hit.is_some_and(|h| (h.t - 0.5).abs() < 1e-6), "{dir:?}");
            }
        }
    }

    #[test]
    fn an_empty_scene_misses_everything() {
        let tracer = Tracer::new(&scene_of(vec![]));
        assert!(
            tracer
                .intersect(Vec3::ZERO, Vec3::X, 0.0, f32::INFINITY)
                .is_none()
        );
        assert!(!tracer.occluded(Vec3::ZERO, Vec3::X, f32::INFINITY));
    }
}
