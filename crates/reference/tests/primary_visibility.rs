//! The reference's primary rays see what the rasteriser sees: no ray through
//! a pixel centre slips between triangles that share an edge or a vertex.
//! Meshes built so that many rays pass exactly through shared vertices and
//! along shared edges, where a test that is not watertight leaks, and the
//! fetched dragon against a CPU rasterisation of its triangles.

mod common;

use std::path::Path;

use common::*;
use glam::{DVec2, DVec3, DVec4, Mat4, Vec3};
use ssdo_reference::{Tracer, primary_ray};
use ssdo_scene::{Camera, Environment, Mesh, Scene};

fn mesh_scene(mesh: Mesh, camera: Camera) -> Scene {
    let mut s = scene(
        vec![object(mesh, Mat4::IDENTITY, Vec3::splat(0.5))],
        Environment::uniform(Vec3::ONE),
        vec![],
    );
    s.camera = camera;
    s
}

/// Pixels of a `width` x `height` image where `covered(x, y)` says the
/// geometry covers the pixel centre and the reference's primary ray finds
/// no hit.
fn misses(
    scene: &Scene,
    width: u32,
    height: u32,
    covered: impl Fn(u32, u32) -> bool,
) -> (usize, usize, Vec<(u32, u32)>) {
    let tracer = Tracer::new(scene);
    let (mut count, mut missed) = (0, Vec::new());
    for y in 0..height {
        for x in 0..width {
            if !covered(x, y) {
                continue;
            }
            count += 1;
            let (o, d, t_min) = primary_ray(&scene.camera, x, y, width, height);
            if tracer.intersect(o, d, t_min, f32::INFINITY).is_none() {
                missed.push((x, y));
            }
        }
    }
    (missed.len(), count, missed)
}

fn assert_no_misses(what: &str, (missed, covered, at): (usize, usize, Vec<(u32, u32)>)) {
    assert!(covered > 1000, "{what}: only {covered} pixels covered");
    assert_eq!(
        missed,
        0,
        "{what}: {missed} of {covered} covered pixels missed by the primary ray, first at {:?}",
        &at[..at.len().min(8)]
    );
}

/// Where the primary ray of pixel (x, y) meets the plane through `p0` with
/// normal `n`, in single precision as the ray itself is.
fn on_plane(camera: &Camera, x: u32, y: u32, w: u32, h: u32, p0: Vec3, n: Vec3) -> Vec3 {
    let (o, d) = camera.primary_ray(x, y, w, h);
    o + d * ((p0 - o).dot(n) / d.dot(n))
}

/// A grid whose vertices are where the rays through the centres of pixels
/// [x0, x1] x [y0, y1] meet a tilted plane, split into triangles along
/// alternating diagonals: every ray inside the grid passes through a vertex
/// shared by four to eight triangles. Rays of pixels strictly inside the
/// grid's range are covered.
#[test]
fn rays_through_shared_vertices_of_a_tilted_grid_hit() {
    let (w, h) = (96u32, 64u32);
    let camera = Camera {
        position: Vec3::new(0.3, 0.2, 3.0),
        look_at: Vec3::new(0.0, 0.0, 0.0),
        ..Camera::default()
    };
    let (p0, n) = (Vec3::ZERO, Vec3::new(0.3, -0.2, 1.0).normalize());
    let (x0, x1, y0, y1) = (4u32, w - 5, 3u32, h - 4);
    let cols = x1 - x0 + 1;
    let mut mesh = Mesh::default();
    for y in y0..=y1 {
        for x in x0..=x1 {
            mesh.positions.push(on_plane(&camera, x, y, w, h, p0, n));
        }
    }
    for j in 0..(y1 - y0) {
        for i in 0..(cols - 1) {
            let a = j * cols + i;
            let (b, c, d) = (a + 1, a + cols, a + cols + 1);
            if (i + j) % 2 == 0 {
                mesh.indices.extend_from_slice(&[a, b, d, a, d, c]);
            } else {
                mesh.indices.extend_from_slice(&[a, b, c, b, d, c]);
            }
        }
    }
    let scene = mesh_scene(mesh.sanitized().0, camera);
    assert_no_misses(
        "tilted grid",
        misses(&scene, w, h, |x, y| x > x0 && x < x1 && y > y0 && y < y1),
    );
}

/// A fan of thin slivers around a centre vertex on the central pixel's ray,
/// seen head-on, with its rim vertices placed on pixel rays too: many rays
/// run along the slivers' shared edges and through the shared centre. The
/// fan covers the disk inscribed in its rim polygon.
#[test]
fn rays_along_the_edges_of_a_fan_of_slivers_hit() {
    let (w, h) = (129u32, 129u32);
    let camera = Camera {
        position: Vec3::new(0.0, 0.0, 2.5),
        look_at: Vec3::ZERO,
        ..Camera::default()
    };
    let (p0, n) = (Vec3::ZERO, Vec3::Z);
    // Rim vertices: the pixel rays of a square ring of pixels, 60 from the
    // centre pixel (64, 64), so spokes run along rows, columns and
    // diagonals of pixel centres.
    let (c, r) = (64i32, 60i32);
    let mut ring = Vec::new();
    for k in -r..r {
        ring.push((c + k, c - r));
    }
    for k in -r..r {
        ring.push((c + r, c + k));
    }
    for k in -r..r {
        ring.push((c - k, c + r));
    }
    for k in -r..r {
        ring.push((c - r, c - k));
    }
    let mut mesh = Mesh::default();
    mesh.positions
        .push(on_plane(&camera, c as u32, c as u32, w, h, p0, n));
    for &(x, y) in &ring {
        mesh.positions
            .push(on_plane(&camera, x as u32, y as u32, w, h, p0, n));
    }
    let m = ring.len() as u32;
    for i in 0..m {
        mesh.indices.extend_from_slice(&[0, 1 + i, 1 + (i + 1) % m]);
    }
    // The square ring of pixel rays on the plane: a convex polygon (up to
    // rounding) containing the pixels strictly inside the ring.
    let scene = mesh_scene(mesh.sanitized().0, camera);
    assert_no_misses(
        "fan of slivers",
        misses(&scene, w, h, |x, y| {
            let (dx, dy) = (x as i32 - c, y as i32 - c);
            dx.abs() < r && dy.abs() < r
        }),
    );
}

/// A finely tessellated sphere seen from above its pole, where hundreds of
/// slivers meet at one vertex on the central pixel's ray. Covered: rays
/// passing closer to the centre than the smallest distance from the centre
/// to a face plane (the polyhedron contains that ball), less a margin.
#[test]
fn rays_at_the_pole_of_a_fine_sphere_hit() {
    let (w, h) = (161u32, 161u32);
    let camera = Camera {
        position: Vec3::new(0.0, 3.0, 0.0),
        look_at: Vec3::ZERO,
        fov_y_deg: 40.0,
        ..Camera::default()
    };
    let mesh = ssdo_scene::primitives::sphere(1.0, 720).sanitized().0;
    let inscribed = mesh
        .indices
        .chunks_exact(3)
        .map(|t| {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| mesh.positions[i as usize].as_dvec3());
            let n = (b - a).cross(c - a).normalize();
            n.dot(a).abs()
        })
        .fold(f64::INFINITY, f64::min);
    assert!(inscribed > 0.99, "inscribed radius {inscribed}");
    let scene = mesh_scene(mesh, camera);
    let cam = scene.camera;
    assert_no_misses(
        "sphere pole",
        misses(&scene, w, h, |x, y| {
            let (o, d) = cam.primary_ray(x, y, w, h);
            let (o, d) = (o.as_dvec3(), d.as_dvec3().normalize());
            let closest = o - d * o.dot(d);
            closest.length() < inscribed * (1.0 - 1e-4)
        }),
    );
}

/// Pixel centres of a `width` x `height` image covered by at least one
/// triangle of `scene`, as a rasteriser with the scene's camera sees them:
/// corners to view space, clipped at the near plane, projected, then an
/// inclusive edge-function test of every pixel centre in a triangle's
/// bounds, in double precision, either winding (two-sided, as the
/// rasteriser draws).
fn raster_coverage(scene: &Scene, width: u32, height: u32) -> Vec<bool> {
    let view = scene.camera.view_matrix().as_dmat4();
    let aspect = width as f64 / height as f64;
    let f = 1.0 / ((scene.camera.fov_y_deg as f64).to_radians() * 0.5).tan();
    let near = scene.camera.near as f64;
    let mut covered = vec![false; (width * height) as usize];
    let to_pixel = |p: DVec3| {
        // View space looks down -Z; NDC x = f/aspect · x / -z.
        let ndc = DVec2::new(f / aspect * p.x / -p.z, f * p.y / -p.z);
        DVec2::new(
            (ndc.x + 1.0) * 0.5 * width as f64,
            (1.0 - ndc.y) * 0.5 * height as f64,
        )
    };
    for object in &scene.objects {
        let mesh = &object.mesh;
        for t in mesh.indices.chunks_exact(3) {
            let corners: Vec<DVec3> = t
                .iter()
                .map(|&i| {
                    let p = mesh.positions[i as usize].as_dvec3();
                    (view * DVec4::new(p.x, p.y, p.z, 1.0)).truncate()
                })
                .collect();
            // Sutherland–Hodgman against z = -near (keep z <= -near).
            let mut poly = Vec::with_capacity(4);
            for k in 0..3 {
                let (a, b) = (corners[k], corners[(k + 1) % 3]);
                let (ina, inb) = (a.z <= -near, b.z <= -near);
                if ina {
                    poly.push(a);
                }
                if ina != inb {
                    let s = (-near - a.z) / (b.z - a.z);
                    poly.push(a + (b - a) * s);
                }
            }
            if poly.len() < 3 {
                continue;
            }
            let pts: Vec<DVec2> = poly.iter().map(|&p| to_pixel(p)).collect();
            for k in 1..pts.len() - 1 {
                rasterise(&mut covered, width, height, [pts[0], pts[k], pts[k + 1]]);
            }
        }
    }
    covered
}

fn rasterise(covered: &mut [bool], width: u32, height: u32, [a, b, c]: [DVec2; 3]) {
    let edge = |p: DVec2, q: DVec2, s: DVec2| (q.x - p.x) * (s.y - p.y) - (q.y - p.y) * (s.x - p.x);
    let area = edge(a, b, c);
    if area == 0.0 || !area.is_finite() {
        return;
    }
    let lo = a.min(b).min(c);
    let hi = a.max(b).max(c);
    let x0 = (lo.x - 0.5).ceil().max(0.0) as u32;
    let y0 = (lo.y - 0.5).ceil().max(0.0) as u32;
    let x1 = ((hi.x - 0.5).floor().min(width as f64 - 1.0)).max(-1.0);
    let y1 = ((hi.y - 0.5).floor().min(height as f64 - 1.0)).max(-1.0);
    if x1 < 0.0 || y1 < 0.0 {
        return;
    }
    let sign = area.signum();
    for y in y0..=y1 as u32 {
        for x in x0..=x1 as u32 {
            let s = DVec2::new(x as f64 + 0.5, y as f64 + 0.5);
            let inside = [edge(a, b, s), edge(b, c, s), edge(c, a, s)]
                .iter()
                .all(|&e| e * sign >= 0.0);
            if inside {
                covered[(y * width + x) as usize] = true;
            }
        }
    }
}

/// The fetched Stanford dragon (`scripts/fetch-assets.sh`), at its scene's
/// camera and framed as a bare mesh file: every pixel the rasteriser covers
/// has a primary hit.
#[test]
fn the_dragon_has_no_holes() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    if !root.join("assets/downloaded/dragon.ply").exists() {
        eprintln!("skipped: assets/downloaded/dragon.ply is missing (run scripts/fetch-assets.sh)");
        return;
    }
    for spec in ["assets/scenes/dragon.toml", "assets/downloaded/dragon.ply"] {
        let scene = Scene::load(root.join(spec).to_str().unwrap()).unwrap();
        let (w, h) = (1280u32, 720u32);
        let covered = raster_coverage(&scene, w, h);
        let result = misses(&scene, w, h, |x, y| covered[(y * w + x) as usize]);
        eprintln!("{spec}: {} misses of {} covered pixels", result.0, result.1);
        assert_no_misses(spec, result);
    }
}
