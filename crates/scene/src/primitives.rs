//! The scene file's primitive shapes as triangle meshes, in object space.

use std::f32::consts::{PI, TAU};

use glam::{Vec2, Vec3};

use crate::mesh::Mesh;

/// A `w` x `d` rectangle in XZ centred at the origin, facing +Y.
pub fn plane(w: f32, d: f32) -> Mesh {
    let (hw, hd) = (w * 0.5, d * 0.5);
    Mesh {
        positions: vec![
            Vec3::new(-hw, 0.0, -hd),
            Vec3::new(-hw, 0.0, hd),
            Vec3::new(hw, 0.0, hd),
            Vec3::new(hw, 0.0, -hd),
        ],
        normals: vec![Vec3::Y; 4],
        uvs: vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(0.0, 1.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(1.0, 0.0),
        ],
        indices: vec![0, 1, 2, 0, 2, 3],
    }
}

/// An axis-aligned box of the given size centred at the origin, with flat
/// faces (four vertices each).
pub fn cuboid(size: Vec3) -> Mesh {
    let h = size * 0.5;
    let mut mesh = Mesh::default();
    // (normal, tangent u, tangent v) with u × v = normal, so that the corners
    // below wind counter-clockwise seen from outside.
    let faces = [
        (Vec3::X, -Vec3::Z, Vec3::Y),
        (-Vec3::X, Vec3::Z, Vec3::Y),
        (Vec3::Y, Vec3::X, -Vec3::Z),
        (-Vec3::Y, Vec3::X, Vec3::Z),
        (Vec3::Z, Vec3::X, Vec3::Y),
        (-Vec3::Z, -Vec3::X, Vec3::Y),
    ];
    for (n, u, v) in faces {
        let base = mesh.positions.len() as u32;
        for (su, sv) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            mesh.positions.push((n + u * su + v * sv) * h);
            mesh.normals.push(n);
            mesh.uvs.push(Vec2::new((su + 1.0) * 0.5, (1.0 - sv) * 0.5));
        }
        mesh.indices
            .extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
    }
    mesh
}

/// A UV sphere of the given radius centred at the origin, smooth normals.
pub fn sphere(radius: f32, segments: u32) -> Mesh {
    let (slices, stacks) = (segments.max(3), (segments / 2).max(2));
    let mut mesh = Mesh::default();
    for j in 0..=stacks {
        let theta = j as f32 / stacks as f32 * PI;
        for i in 0..=slices {
            let phi = i as f32 / slices as f32 * TAU;
            let n = Vec3::new(
                theta.sin() * phi.cos(),
                theta.cos(),
                -theta.sin() * phi.sin(),
            );
            mesh.positions.push(n * radius);
            mesh.normals.push(n);
            mesh.uvs.push(Vec2::new(
                i as f32 / slices as f32,
                j as f32 / stacks as f32,
            ));
        }
    }
    let row = slices + 1;
    for j in 0..stacks {
        for i in 0..slices {
            let (a, b) = (j * row + i, (j + 1) * row + i);
            // Skip the zero-area triangles at the poles.
            if j != 0 {
                mesh.indices.extend_from_slice(&[a, b, a + 1]);
            }
            if j != stacks - 1 {
                mesh.indices.extend_from_slice(&[a + 1, b, b + 1]);
            }
        }
    }
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_outward(mesh: &Mesh) {
        for t in mesh.indices.chunks_exact(3) {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| mesh.positions[i as usize]);
            let face = (b - a).cross(c - a);
            assert!(face.length() > 0.0);
            let n = mesh.normals[t[0] as usize];
            assert!(
                face.normalize().dot(n) > 0.5,
                "winding disagrees with normal"
            );
        }
    }

    #[test]
    fn primitives_wind_counter_clockwise_towards_their_normals() {
        assert_outward(&plane(2.0, 3.0));
        assert_outward(&cuboid(Vec3::new(1.0, 2.0, 3.0)));
        assert_outward(&sphere(1.0, 16));
    }

    #[test]
    fn sizes_are_as_documented() {
        let b = cuboid(Vec3::new(1.0, 2.0, 3.0)).bounds();
        assert!((b.size() - Vec3::new(1.0, 2.0, 3.0)).length() < 1e-6);
        let b = sphere(0.5, 32).bounds();
        assert!((b.size() - Vec3::splat(1.0)).length() < 1e-3);
        let b = plane(4.0, 2.0).bounds();
        assert!((b.size() - Vec3::new(4.0, 0.0, 2.0)).length() < 1e-6);
    }
}
