//! The glTF / GLB loader: node transforms, buffers, materials, graph checks. The
//! GLB files are built by hand: a JSON chunk and a BIN chunk.

mod common;

use ssdo_scene::loaders::load_mesh_file;
use ssdo_scene::{Object, Vec2, Vec3};
use tempfile::TempDir;

use common::*;

fn check_parent_and_child(objects: &[Object]) {
    assert_eq!(objects.len(), 2);
    let parent = &objects[0];
    let child = &objects[1];
    assert_eq!(parent.mesh.triangle_count(), 1);
    // parent: T(0, 2, 0) S(2); child: parent * T(10, 0, 0).
    assert!(
        parent.mesh.positions.contains(&Vec3::new(2.0, 2.0, 0.0)),
        "{:?}",
        parent.mesh.positions
    );
    assert!(
        child.mesh.positions.contains(&Vec3::new(20.0, 2.0, 0.0)),
        "{:?}",
        child.mesh.positions
    );
    assert!(
        child.mesh.positions.contains(&Vec3::new(22.0, 2.0, 0.0)),
        "{:?}",
        child.mesh.positions
    );
    for o in objects {
        assert!(
            close(o.material.albedo, Vec3::new(0.2, 0.4, 0.6)),
            "{}",
            o.material.albedo
        );
        assert_eq!(o.material.specular, default_material().specular);
        assert!(o.material.albedo_texture.is_none());
        // No NORMAL attribute: computed, facing the winding (+Z).
        for n in &o.mesh.normals {
            assert!(close(*n, Vec3::Z), "{n}");
        }
        assert!(face_normal(o, 0).dot(Vec3::Z) > 0.99);
        assert!(o.name.starts_with("scene/tri"), "{}", o.name);
    }
}

#[test]
fn glb_applies_node_transforms_down_the_hierarchy() {
    let dir = TempDir::new().unwrap();
    let json = gltf_json(PARENT_AND_CHILD, r#"{"byteLength": 44}"#);
    let path = write(&dir, "scene.glb", glb(&json, &triangle_bin()));
    check_parent_and_child(&load(&path));
}

#[test]
fn gltf_with_a_data_uri_or_an_external_buffer() {
    let dir = TempDir::new().unwrap();
    let bin = triangle_bin();
    let uri = format!(
        r#"{{"byteLength": 44, "uri": "data:application/octet-stream;base64,{}"}}"#,
        base64(&bin)
    );
    let path = write(&dir, "scene.gltf", gltf_json(PARENT_AND_CHILD, &uri));
    check_parent_and_child(&load(&path));

    let sub = TempDir::new().unwrap();
    std::fs::write(sub.path().join("tri angle.bin"), &bin).unwrap();
    let path = write(
        &sub,
        "scene.gltf",
        gltf_json(
            PARENT_AND_CHILD,
            r#"{"byteLength": 44, "uri": "tri%20angle.bin"}"#,
        ),
    );
    check_parent_and_child(&load(&path));
}

#[test]
fn glb_base_colour_texture_and_texcoords() {
    let dir = TempDir::new().unwrap();
    let mut bin = triangle_bin(); // 44 bytes
    for uv in [[0.0f32, 0.0], [1.0, 0.0], [0.0, 1.0]] {
        for c in uv {
            bin.extend_from_slice(&c.to_le_bytes());
        }
    } // 68
    let png = png_bytes(3, 2, [10, 20, 30, 255]);
    bin.extend_from_slice(&png);
    let json = format!(
        r#"{{"asset": {{"version": "2.0"}},
  "scenes": [{{"nodes": [0]}}],
  "nodes": [{{"mesh": 0}}],
  "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0, "TEXCOORD_0": 2}}, "indices": 1, "material": 0}}]}}],
  "materials": [{{"pbrMetallicRoughness": {{"baseColorTexture": {{"index": 0}}}}}}],
  "textures": [{{"source": 0}}],
  "images": [{{"bufferView": 3, "mimeType": "image/png"}}],
  "buffers": [{{"byteLength": {}}}],
  "bufferViews": [
    {{"buffer": 0, "byteOffset": 0, "byteLength": 36}},
    {{"buffer": 0, "byteOffset": 36, "byteLength": 6}},
    {{"buffer": 0, "byteOffset": 44, "byteLength": 24}},
    {{"buffer": 0, "byteOffset": 68, "byteLength": {}}}
  ],
  "accessors": [
    {{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}},
    {{"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}},
    {{"bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC2"}}
  ]}}"#,
        bin.len(),
        png.len()
    );
    let path = write(&dir, "textured.glb", glb(&json, &bin));
    let objects = load(&path);
    assert_eq!(objects.len(), 1);
    let o = &objects[0];
    // No default scene: every scene's nodes. No base colour factor: white.
    assert!(close(o.material.albedo, Vec3::ONE));
    let tex = o.material.albedo_texture.as_ref().expect("texture");
    assert_eq!((tex.width, tex.height), (3, 2));
    assert_eq!(&tex.rgba8[..4], &[10, 20, 30, 255]);
    // glTF texture coordinates are stored as they are.
    let at = |p: Vec3| o.mesh.positions.iter().position(|&q| close(p, q)).unwrap();
    assert_eq!(
        o.mesh.uvs[at(Vec3::new(0.0, 1.0, 0.0))],
        Vec2::new(0.0, 1.0)
    );
    assert_eq!(o.name, "textured/mesh 0");
}

#[test]
fn gltf_node_cycle_is_an_error() {
    let dir = TempDir::new().unwrap();
    let nodes = r#"[{"children": [1]}, {"mesh": 0, "children": [0]}]"#;
    let path = write(
        &dir,
        "cycle.glb",
        glb(&gltf_json(nodes, r#"{"byteLength": 44}"#), &triangle_bin()),
    );
    let msg = assert_one_line_error(load_mesh_file(&path, &default_material()), &path);
    assert!(msg.contains("cycle"), "{msg}");
}

#[test]
fn gltf_instancing_explosion_is_an_error() {
    let dir = TempDir::new().unwrap();
    // Each node instances the next one twice: 2^21 visits.
    let mut nodes: Vec<String> = (0..20)
        .map(|i| format!(r#"{{"children": [{}, {}]}}"#, i + 1, i + 1))
        .collect();
    nodes.push(r#"{"mesh": 0}"#.to_string());
    let nodes = format!("[{}]", nodes.join(", "));
    let path = write(
        &dir,
        "boom.glb",
        glb(&gltf_json(&nodes, r#"{"byteLength": 44}"#), &triangle_bin()),
    );
    let msg = assert_one_line_error(load_mesh_file(&path, &default_material()), &path);
    assert!(
        msg.contains("visits more than") || msg.contains("triangles"),
        "{msg}"
    );
}

#[test]
fn gltf_bad_accessors_and_buffers_are_errors() {
    let dir = TempDir::new().unwrap();
    let one = r#"[{"mesh": 0}]"#;
    // A buffer that is shorter than it says.
    let path = write(
        &dir,
        "short.glb",
        glb(&gltf_json(one, r#"{"byteLength": 400}"#), &triangle_bin()),
    );
    assert_one_line_error(load_mesh_file(&path, &default_material()), &path);
    // An accessor claiming four billion vertices.
    let json = gltf_json(one, r#"{"byteLength": 44}"#).replace(
        r#""count": 3, "type": "VEC3""#,
        r#""count": 4000000000, "type": "VEC3""#,
    );
    let path = write(&dir, "huge.glb", glb(&json, &triangle_bin()));
    assert_one_line_error(load_mesh_file(&path, &default_material()), &path);
    // An accessor running past its buffer view.
    let json = gltf_json(one, r#"{"byteLength": 44}"#).replace(
        r#""count": 3, "type": "VEC3""#,
        r#""count": 4, "type": "VEC3""#,
    );
    let path = write(&dir, "past.glb", glb(&json, &triangle_bin()));
    assert_one_line_error(load_mesh_file(&path, &default_material()), &path);
    // A missing external buffer.
    let path = write(
        &dir,
        "ext.gltf",
        gltf_json(one, r#"{"byteLength": 44, "uri": "nowhere.bin"}"#),
    );
    let err = load_mesh_file(&path, &default_material())
        .unwrap_err()
        .to_string();
    assert!(err.contains("nowhere.bin") && !err.contains('\n'), "{err}");
}

#[test]
fn a_glb_header_shorter_than_itself_is_an_error() {
    let dir = TempDir::new().unwrap();
    let mut glb = b"glTF".to_vec();
    glb.extend_from_slice(&2u32.to_le_bytes());
    glb.extend_from_slice(&0u32.to_le_bytes());
    glb.extend_from_slice(&[0; 32]);
    let path = write(&dir, "short.glb", glb);
    let msg = load_mesh_file(&path, &Default::default())
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("short.glb") && msg.contains("length of 0 bytes"),
        "{msg}"
    );
}
