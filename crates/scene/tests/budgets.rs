//! The scene budgets of `limits.rs` hold before memory is spent: small
//! files that ask for many large objects, many instances of a mesh with
//! millions of unused vertices, many objects, or a file that never ends
//! get a one-line error, fast.

mod common;

use std::time::{Duration, Instant};

use ssdo_scene::Scene;
use ssdo_scene::loaders::load_mesh_file;
use tempfile::TempDir;

use common::*;

/// Bounded, not instant: reaching a budget may take the work the budget
/// allows (a second or so here, more on a busy machine), where without the
/// check these inputs would run for minutes or out of memory.
fn fast<T>(f: impl FnOnce() -> T) -> T {
    let start = Instant::now();
    let v = f();
    assert!(
        start.elapsed() < Duration::from_secs(20),
        "took {:?}",
        start.elapsed()
    );
    v
}

#[test]
fn many_large_spheres_are_refused_before_they_are_all_built() {
    let dir = TempDir::new().unwrap();
    // Each sphere is a million triangles; a thousand of them would need
    // tens of gigabytes.
    let text = "[[objects]]\nshape = \"sphere\"\nsegments = 1024\n".repeat(1000);
    let path = write(&dir, "spheres.toml", text);
    let msg = fast(|| assert_one_line_error(Scene::load(path.to_str().unwrap()), &path));
    assert!(msg.contains("triangles"), "{msg}");
    // Seven fit.
    let text = "[[objects]]\nshape = \"sphere\"\nsegments = 1024\n".repeat(7);
    let path = write(&dir, "seven.toml", text);
    let scene = Scene::load(path.to_str().unwrap()).unwrap();
    assert_eq!(scene.objects.len(), 7);
}

#[test]
fn mesh_objects_count_against_the_scene_budget_as_they_are_added() {
    let dir = TempDir::new().unwrap();
    // One triangle a million times over, in binary PLY.
    let faces = 1_000_000;
    let mut ply = format!(
        "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n\
         property float y\nproperty float z\nelement face {faces}\n\
         property list uchar int vertex_indices\nend_header\n"
    )
    .into_bytes();
    for v in [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
        ply.extend_from_slice(&v.to_le_bytes());
    }
    let mut face = vec![3u8];
    for i in [0i32, 1, 2] {
        face.extend_from_slice(&i.to_le_bytes());
    }
    ply.extend(face.repeat(faces));
    write(&dir, "million.ply", ply);
    // Seven large spheres (7.3 million triangles), then the mesh.
    let mut text = "[[objects]]\nshape = \"sphere\"\nsegments = 1024\n".repeat(7);
    text.push_str("[[objects]]\nshape = \"mesh\"\npath = \"million.ply\"\n");
    let path = write(&dir, "mixed.toml", text);
    let msg = assert_one_line_error(Scene::load(path.to_str().unwrap()), &path);
    assert!(msg.contains("triangles"), "{msg}");
}

#[test]
fn files_that_never_end_are_refused() {
    let dir = TempDir::new().unwrap();
    for name in ["zero.toml", "zero.obj", "zero.off"] {
        let path = dir.path().join(name);
        std::os::unix::fs::symlink("/dev/zero", &path).unwrap();
        let msg = fast(|| {
            if name.ends_with(".toml") {
                assert_one_line_error(Scene::load(path.to_str().unwrap()), &path)
            } else {
                assert_one_line_error(load_mesh_file(&path, &default_material()), &path)
            }
        });
        assert!(msg.contains("not a regular file"), "{msg}");
    }
}

/// A glTF whose mesh 0 is one triangle carried by `count` POSITION entries
/// (sparse, no buffer view: all zero but the three sparse ones), instanced
/// by `nodes` nodes, with `meshes` copies of the mesh, and a NORMAL
/// accessor of `normals` entries.
fn sparse_gltf(count: usize, nodes: usize, meshes: usize, normals: usize) -> String {
    let mut bin = Vec::new();
    for i in [0u16, 1, 2, 0] {
        bin.extend_from_slice(&i.to_le_bytes());
    }
    for v in [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
        for c in v {
            bin.extend_from_slice(&c.to_le_bytes());
        }
    }
    let node_list: Vec<String> = (0..nodes)
        .map(|k| format!(r#"{{"mesh": {}}}"#, k % meshes))
        .collect();
    let roots: Vec<String> = (0..nodes).map(|k| k.to_string()).collect();
    let mesh = r#"{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 2}, "indices": 1}]}"#;
    let mesh_list = vec![mesh; meshes].join(", ");
    format!(
        r#"{{"asset": {{"version": "2.0"}}, "scene": 0, "scenes": [{{"nodes": [{roots}]}}],
"nodes": [{nodes}], "meshes": [{mesh_list}],
"buffers": [{{"byteLength": {len}, "uri": "data:application/octet-stream;base64,{data}"}}],
"bufferViews": [{{"buffer": 0, "byteOffset": 0, "byteLength": 6}}, {{"buffer": 0, "byteOffset": 8, "byteLength": 36}}],
"accessors": [
  {{"componentType": 5126, "count": {count}, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0],
    "sparse": {{"count": 3, "indices": {{"bufferView": 0, "componentType": 5123}}, "values": {{"bufferView": 1}}}}}},
  {{"bufferView": 0, "componentType": 5123, "count": 3, "type": "SCALAR"}},
  {{"componentType": 5126, "count": {normals}, "type": "VEC3",
    "sparse": {{"count": 3, "indices": {{"bufferView": 0, "componentType": 5123}}, "values": {{"bufferView": 1}}}}}}
]}}"#,
        roots = roots.join(", "),
        nodes = node_list.join(", "),
        len = bin.len(),
        data = base64(&bin),
    )
}

#[test]
fn gltf_instances_of_a_mesh_with_millions_of_vertices_are_refused() {
    let dir = TempDir::new().unwrap();
    // A thousand instances of one triangle that carries 4 million vertices:
    // 4 billion vertices to copy.
    let path = write(
        &dir,
        "instances.gltf",
        sparse_gltf(4_000_000, 1000, 1, 4_000_000),
    );
    let msg = fast(|| assert_one_line_error(load_mesh_file(&path, &default_material()), &path));
    assert!(msg.contains("vertices"), "{msg}");
    // A thousand such meshes, each decoded once.
    let path = write(
        &dir,
        "meshes.gltf",
        sparse_gltf(4_000_000, 1000, 1000, 4_000_000),
    );
    let msg = fast(|| assert_one_line_error(load_mesh_file(&path, &default_material()), &path));
    assert!(msg.contains("vertices"), "{msg}");
    // One instance loads: the triangle, its unused vertices kept.
    let path = write(&dir, "one.gltf", sparse_gltf(1_000_000, 1, 1, 1_000_000));
    let objects = load(&path);
    assert_eq!(objects.len(), 1);
    assert_eq!(objects[0].mesh.triangle_count(), 1);
}

#[test]
fn gltf_attributes_whose_count_differs_from_position_are_ignored() {
    let dir = TempDir::new().unwrap();
    // Three vertices, but a NORMAL accessor of 8 million.
    let path = write(&dir, "normals.gltf", sparse_gltf(3, 1, 1, 8_000_000));
    let objects = fast(|| load(&path));
    let m = &objects[0].mesh;
    assert_eq!(m.normals.len(), 3);
    // Recomputed from the winding: the triangle faces +Z.
    assert!(close(m.normals[0], ssdo_scene::Vec3::Z), "{}", m.normals[0]);
}

#[test]
fn more_objects_than_the_limit_are_refused() {
    let dir = TempDir::new().unwrap();
    let mut obj = String::from("v 0 0 0\nv 1 0 0\nv 0 1 0\n");
    for k in 0..=ssdo_scene::limits::MAX_OBJECTS {
        obj.push_str(&format!("o part{k}\nf 1 2 3\n"));
    }
    let path = write(&dir, "parts.obj", obj);
    let msg = assert_one_line_error(load_mesh_file(&path, &default_material()), &path);
    assert!(msg.contains("objects"), "{msg}");
}
