//! The OBJ loader: MTL colours and textures, UV convention, objects.

mod common;

use ssdo_scene::loaders::load_mesh_file;
use ssdo_scene::{Vec2, Vec3};
use tempfile::TempDir;

use common::*;

#[test]
fn obj_with_mtl_colour_texture_and_flipped_uvs() {
    let dir = TempDir::new().unwrap();
    write(&dir, "tex.png", png_bytes(2, 1, [200, 100, 50, 255]));
    write(
        &dir,
        "quad.mtl",
        "newmtl red\nKd 0.9 0.1 0.2\nmap_Kd tex.png\n",
    );
    let path = write(
        &dir,
        "quad.obj",
        "mtllib quad.mtl\no floor\nv 0 0 0\nv 1 0 0\nv 1 0 -1\nv 0 0 -1\n\
         vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl red\nf 1/1 2/2 3/3 4/4\n",
    );
    let objects = load(&path);
    assert_eq!(objects.len(), 1);
    let o = &objects[0];
    assert_eq!(o.name, "quad/floor");
    assert_eq!(o.mesh.triangle_count(), 2);
    assert_eq!(o.mesh.positions.len(), 4);
    assert!(
        close(o.material.albedo, Vec3::new(0.9, 0.1, 0.2)),
        "{}",
        o.material.albedo
    );
    let tex = o.material.albedo_texture.as_ref().expect("map_Kd loaded");
    assert_eq!((tex.width, tex.height), (2, 1));
    assert_eq!(&tex.rgba8[..4], &[200, 100, 50, 255]);
    // No normals in the file: smooth normals, facing the winding (+Y).
    for n in &o.mesh.normals {
        assert!(close(*n, Vec3::Y), "{n}");
    }
    // OBJ's v runs up the image; stored with (0, 0) at the top-left.
    let at = |p: Vec3| o.mesh.positions.iter().position(|&q| close(p, q)).unwrap();
    assert_eq!(o.mesh.uvs[at(Vec3::ZERO)], Vec2::new(0.0, 1.0));
    assert_eq!(
        o.mesh.uvs[at(Vec3::new(1.0, 0.0, -1.0))],
        Vec2::new(1.0, 0.0)
    );
}

#[test]
fn obj_without_its_mtl_uses_the_default_material_and_keeps_normals() {
    let dir = TempDir::new().unwrap();
    let path = write(
        &dir,
        "Tri.OBJ",
        "mtllib missing.mtl\nusemtl nothing\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 2\nf 1//1 2//1 3//1\n",
    );
    let objects = load(&path);
    assert_eq!(objects.len(), 1);
    assert_eq!(objects[0].material, default_material());
    for n in &objects[0].mesh.normals {
        assert!(
            close(*n, Vec3::Z),
            "given normals are kept, normalised: {n}"
        );
    }
}

#[test]
fn obj_objects_are_named_and_polygons_triangulated() {
    let dir = TempDir::new().unwrap();
    let path = write(
        &dir,
        "two.obj",
        "o first\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 1.5 0\nf 1 2 3 5 4\n\
         o second\nv 5 0 0\nv 6 0 0\nv 5 1 0\nf 6 7 8\n",
    );
    let objects = load(&path);
    let names: Vec<&str> = objects.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(names, ["two/first", "two/second"]);
    assert_eq!(objects[0].mesh.triangle_count(), 3);
    assert_eq!(objects[1].mesh.triangle_count(), 1);
    assert!(
        objects[1]
            .mesh
            .positions
            .contains(&Vec3::new(6.0, 0.0, 0.0))
    );
}

#[test]
fn obj_with_a_broken_mtl_is_an_error_naming_the_mtl() {
    let dir = TempDir::new().unwrap();
    let mtl = write(&dir, "bad.mtl", "newmtl a\nKd 1 zero 1\n");
    let path = write(
        &dir,
        "m.obj",
        "mtllib bad.mtl\nusemtl a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    );
    assert_one_line_error(load_mesh_file(&path, &default_material()), &mtl);
}

#[test]
fn face_indices_beyond_the_elements_are_errors_not_other_elements_data() {
    let dir = TempDir::new().unwrap();
    let head = "v 0 0 0\nv 1 0 0\nv 0 0 -1\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 1 0\n";
    // Relative and absolute indices within range load.
    let ok = write(
        &dir,
        "ok.obj",
        format!("{head}f -3/-3/-1 -2/-2/-1 -1/-1/-1\nf 1/1/1 2/2/1 3/3/1\n"),
    );
    assert_eq!(load(&ok)[0].mesh.triangle_count(), 2);
    // An index whose offset overflows in tobj (2^63 / 3 wraps to a small
    // offset) must not load some other element's data.
    for (name, face, what) in [
        (
            "rel.obj",
            "f 1/-9223372036854775807 2/2 3/3",
            "texture coordinate",
        ),
        ("abs.obj", "f 1//6148914691236517206 2//1 3//1", "normal"),
        ("early.obj", "f -4 -2 -1", "vertex"),
    ] {
        let path = write(&dir, name, format!("{head}{face}\n"));
        let msg = load_mesh_file(&path, &Default::default())
            .unwrap_err()
            .to_string();
        assert!(msg.contains(name) && msg.contains(what), "{msg}");
    }
}
