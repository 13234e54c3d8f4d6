//! The OFF loader: header variants, the sanitize policy, declared counts.

mod common;

use ssdo_scene::Vec3;
use ssdo_scene::loaders::load_mesh_file;
use tempfile::TempDir;

use common::*;

#[test]
fn off_cube_with_outward_smooth_normals() {
    let dir = TempDir::new().unwrap();
    let path = write(&dir, "cube.off", CUBE_OFF);
    let objects = load(&path);
    assert_eq!(objects.len(), 1);
    let o = &objects[0];
    assert_eq!(o.name, "cube");
    assert_eq!(o.mesh.positions.len(), 8);
    assert_eq!(o.mesh.triangle_count(), 12);
    assert_eq!(o.mesh.positions[6], Vec3::ONE);
    let centre = Vec3::splat(0.5);
    for (p, n) in o.mesh.positions.iter().zip(&o.mesh.normals) {
        assert!(
            n.dot((*p - centre).normalize()) > 0.5,
            "normal {n} at {p} points inwards"
        );
    }
    let b = o.mesh.bounds();
    assert_eq!((b.min, b.max), (Vec3::ZERO, Vec3::ONE));
}

#[test]
fn off_variants_without_header_with_counts_on_the_header_line_and_colours() {
    let dir = TempDir::new().unwrap();
    let bare = write(&dir, "bare.off", "3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    let inline = write(
        &dir,
        "inline.off",
        "OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 255 0 0\n",
    );
    let coff = write(
        &dir,
        "coff.off",
        "COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n3 0 1 2\n",
    );
    let noff = write(
        &dir,
        "noff.off",
        "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n",
    );
    for path in [bare, inline, coff, noff] {
        let o = &load(&path)[0];
        assert_eq!(o.mesh.triangle_count(), 1, "{}", path.display());
        assert_eq!(o.mesh.positions[1], Vec3::X);
        assert!(close(o.mesh.normals[0], Vec3::Z));
    }
    let four = write(&dir, "four.off", "4OFF\n1 0 0\n0 0 0 0\n");
    let msg = assert_one_line_error(load_mesh_file(&four, &default_material()), &four);
    assert!(msg.contains("three-dimensional"), "{msg}");
}

#[test]
fn off_bad_vertices_and_indices_follow_the_sanitize_policy() {
    let dir = TempDir::new().unwrap();
    // One triangle with a NaN corner, one with an index out of range, one good.
    let path = write(
        &dir,
        "mixed.off",
        "OFF\n4 3 0\n0 0 0\n1 0 0\n0 1 0\nnan 0 0\n3 0 1 3\n3 0 1 9\n3 0 1 2\n",
    );
    let o = &load(&path)[0];
    assert_eq!(o.mesh.triangle_count(), 1);
    assert_eq!(o.mesh.indices, vec![0, 1, 2]);
    // Nothing good left: an error.
    let path = write(
        &dir,
        "allbad.off",
        "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n",
    );
    let msg = assert_one_line_error(load_mesh_file(&path, &default_material()), &path);
    assert!(msg.contains("no triangles"), "{msg}");
}

#[test]
fn off_absurd_and_truncated_counts_are_errors() {
    let dir = TempDir::new().unwrap();
    let path = write(
        &dir,
        "claims.off",
        "OFF\n1000000000000 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
    );
    assert_one_line_error(load_mesh_file(&path, &default_material()), &path);
    let path = write(
        &dir,
        "faces.off",
        "OFF\n3 1000000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
    );
    assert_one_line_error(load_mesh_file(&path, &default_material()), &path);
    let path = write(&dir, "cut.off", &CUBE_OFF[..CUBE_OFF.len() - 30]);
    assert_one_line_error(load_mesh_file(&path, &default_material()), &path);
    // A face that claims more corners than it lists.
    let path = write(
        &dir,
        "short_face.off",
        "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4000000000 0 1 2\n",
    );
    assert_one_line_error(load_mesh_file(&path, &default_material()), &path);
    let path = write(&dir, "words.off", "OFF\nthree 1 0\n");
    assert_one_line_error(load_mesh_file(&path, &default_material()), &path);
}
