//! The PLY loader: ASCII and both binary byte orders, attributes, declared counts.

mod common;

use ssdo_scene::loaders::load_mesh_file;
use ssdo_scene::mesh::srgb_to_linear;
use ssdo_scene::{Vec2, Vec3};
use tempfile::TempDir;

use common::*;

#[test]
fn ply_ascii_and_both_binaries_give_the_same_mesh() {
    let dir = TempDir::new().unwrap();
    let mut meshes = Vec::new();
    for enc in ["ascii", "binary_little_endian", "binary_big_endian"] {
        let path = write(&dir, &format!("{enc}.ply"), ply_quad(enc));
        let objects = load(&path);
        assert_eq!(objects.len(), 1);
        let o = &objects[0];
        assert_eq!(o.name, enc);
        assert_eq!(o.mesh.positions.len(), 4);
        assert_eq!(o.mesh.triangle_count(), 2);
        assert_eq!(o.mesh.positions[2], Vec3::new(1.0, 0.0, -1.0));
        for n in &o.mesh.normals {
            assert!(close(*n, Vec3::Y), "{n}");
        }
        assert_eq!(o.material, default_material());
        meshes.push(o.mesh.clone());
    }
    assert_eq!(meshes[0], meshes[1]);
    assert_eq!(meshes[0], meshes[2]);
}

#[test]
fn ply_normals_uvs_and_mean_colour() {
    let dir = TempDir::new().unwrap();
    let path = write(
        &dir,
        "attrs.PLY",
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n\
         property float nx\nproperty float ny\nproperty float nz\nproperty float s\nproperty float t\n\
         property uchar red\nproperty uchar green\nproperty uchar blue\n\
         element face 1\nproperty list uchar uint vertex_index\nend_header\n\
         0 0 0 0 0 3 0 0 255 0 0\n1 0 0 0 0 3 1 0 0 0 255\n\n0 1 0 0 0 3 0 1 255 0 0\n3 0 1 2\n",
    );
    let o = &load(&path)[0];
    assert_eq!(o.mesh.triangle_count(), 1);
    for n in &o.mesh.normals {
        assert!(close(*n, Vec3::Z), "{n}");
    }
    assert_eq!(
        o.mesh.uvs,
        vec![
            Vec2::new(0.0, 1.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(0.0, 0.0)
        ]
    );
    let red = srgb_to_linear(255);
    assert!(
        close(
            o.material.albedo,
            Vec3::new(2.0 * red / 3.0, 0.0, red / 3.0)
        ),
        "{}",
        o.material.albedo
    );
}

#[test]
fn ply_declared_counts_beyond_the_file_are_errors() {
    let dir = TempDir::new().unwrap();
    for enc in ["ascii", "binary_little_endian", "binary_big_endian"] {
        let mut bytes = format!(
            "ply\nformat {enc} 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\n\
             property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
        )
        .into_bytes();
        bytes.extend_from_slice(&[b'1'; 40]);
        let path = write(&dir, &format!("claims_{enc}.ply"), bytes);
        assert_one_line_error(load_mesh_file(&path, &default_material()), &path);

        // Truncated: the last bytes of a valid file missing.
        let full = ply_quad(enc);
        let cut = if enc == "ascii" {
            full.len() - 12
        } else {
            full.len() - 9
        };
        let path = write(&dir, &format!("cut_{enc}.ply"), &full[..cut]);
        assert_one_line_error(load_mesh_file(&path, &default_material()), &path);
    }
    // Within the file, but over the vertex budget: the budget is checked
    // before any vertex is read.
    let mut bytes =
        b"ply\nformat binary_little_endian 1.0\nelement vertex 8000001\nproperty uchar x\n\
        element face 0\nproperty list uchar int vertex_indices\nend_header\n"
            .to_vec();
    bytes.resize(bytes.len() + 8_000_001, 0);
    let path = write(&dir, "budget.ply", bytes);
    let msg = assert_one_line_error(load_mesh_file(&path, &default_material()), &path);
    assert!(
        msg.contains("8000001 vertices") && msg.contains("limit"),
        "{msg}"
    );
}

#[test]
fn ply_without_faces_or_coordinates_is_an_error() {
    let dir = TempDir::new().unwrap();
    let path = write(
        &dir,
        "points.ply",
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n",
    );
    let msg = assert_one_line_error(load_mesh_file(&path, &default_material()), &path);
    assert!(msg.contains("faces"), "{msg}");
    let path = write(
        &dir,
        "nox.ply",
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float y\nproperty float z\nelement face 0\n\
         property list uchar int vertex_indices\nend_header\n0 0\n",
    );
    assert_one_line_error(load_mesh_file(&path, &default_material()), &path);
}
