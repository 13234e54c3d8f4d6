//! The scenes and camera turns the guard band's and the extra views' tests
//! share: a box just beside a floor point that the camera turns away from,
//! and the furnace.

use super::{Frame, camera, cuboid, floor, scene};
use glam::{Mat3, Vec3};
use ssdo_scene::{Camera, Environment, Scene};

pub const W: u32 = 128;
pub const H: u32 = 96;
/// Exactly 204/255 in the albedo target.
pub const RHO: f32 = 0.8;

/// A floor under a uniform sky and a box 3 high whose right face stands
/// 0.4 to the left of the floor point at the origin.
pub fn wall_scene() -> Scene {
    scene(
        vec![
            floor(Vec3::splat(RHO)),
            cuboid(
                Vec3::new(1.0, 3.0, 3.0),
                Vec3::new(-0.9, 1.5, 0.0),
                Vec3::splat(RHO),
            ),
        ],
        Environment::uniform(Vec3::ONE),
        camera(Vec3::new(0.0, 6.0, 6.0), Vec3::ZERO),
        vec![],
    )
}

/// A floor and a cube above it under a uniform sky (the furnace).
pub fn furnace_scene() -> Scene {
    scene(
        vec![
            floor(Vec3::splat(RHO)),
            cuboid(Vec3::splat(1.0), Vec3::new(0.0, 1.5, 0.0), Vec3::splat(RHO)),
        ],
        Environment::uniform(Vec3::ONE),
        camera(Vec3::new(0.0, 3.0, 5.0), Vec3::new(0.0, 0.8, 0.0)),
        vec![],
    )
}

/// `camera` turned by `degrees` about the world's up axis through its
/// position (positive: counter-clockwise seen from above, to the left).
pub fn turned(camera: &Camera, degrees: f32) -> Camera {
    let r = Mat3::from_rotation_y(degrees.to_radians());
    Camera {
        look_at: camera.position + r * (camera.look_at - camera.position),
        ..*camera
    }
}

/// The pixel (fractional) where a world point lands through `camera` in a
/// W x H frame.
pub fn pixel_of(camera: &Camera, p: Vec3) -> (f32, f32) {
    let view = camera.view_matrix().transform_point3(p);
    let clip = camera.projection(W as f32 / H as f32) * view.extend(1.0);
    (
        (clip.x / clip.w * 0.5 + 0.5) * W as f32,
        (0.5 - clip.y / clip.w * 0.5) * H as f32,
    )
}

/// The turn to the right (negative) that first puts the origin at pixel
/// column 4.5 or left of it: its 8 x 8 patch touches the left edge, the
/// box's face 0.4 (about 6 pixels) beyond it.
pub fn turn_to_left_edge(camera: &Camera) -> f32 {
    (0..=4000)
        .map(|i| -(i as f32) * 0.01)
        .find(|&d| pixel_of(&turned(camera, d), Vec3::ZERO).0 <= 4.5)
        .expect("a turn that puts the origin at the edge")
}

/// The furnace's open floor (beyond 2.5 of the cube's axis) in a frame of
/// [`furnace_scene`]: the largest relative deviation of `direct` from ρL
/// (L = 1), and how many pixels it was taken over.
pub fn open_floor_deviation(f: &Frame) -> (f32, usize) {
    let open = f.pixels_where(|_, p| p.y.abs() < 1e-3 && glam::Vec2::new(p.x, p.z).length() > 2.5);
    assert!(open.len() > 1500, "{} open floor pixels", open.len());
    let worst = open
        .iter()
        .map(|&i| (f.direct[i] / RHO - Vec3::ONE).abs().max_element())
        .fold(0.0, f32::max);
    (worst, open.len())
}
