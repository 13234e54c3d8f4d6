//! Scenes and helpers shared by the reference's tests.
#![allow(dead_code)]

use std::sync::Arc;

use glam::{Mat4, Vec3};
use ssdo_reference::{PixelEstimate, ReferenceSettings, Tracer, Visibility, shade_pixel};
use ssdo_scene::{
    Camera, Environment, EnvironmentSource, HdrImage, Material, Mesh, Object, PointLight, Scene,
    primitives,
};

pub fn object(mesh: Mesh, transform: Mat4, albedo: Vec3) -> Object {
    Object {
        name: "object".into(),
        mesh: mesh.transformed(transform).sanitized().0,
        material: Material {
            albedo,
            ..Material::default()
        },
    }
}

pub fn scene(objects: Vec<Object>, environment: Environment, lights: Vec<PointLight>) -> Scene {
    Scene {
        name: "test".into(),
        camera: Camera::default(),
        environment,
        lights,
        directional_lights: vec![],
        objects,
        parameters: vec![],
    }
}

/// A camera `height` above `p` looking straight down at it: the single pixel
/// of a 1x1 image sees exactly `p`.
pub fn looking_down_at(p: Vec3, height: f32) -> Camera {
    Camera {
        position: p + Vec3::Y * height,
        look_at: p,
        ..Camera::default()
    }
}

pub fn settings(spp: u32, visibility: Visibility, radius: f32) -> ReferenceSettings {
    ReferenceSettings {
        width: 1,
        height: 1,
        spp,
        visibility,
        radius,
        environment_intensity: 1.0,
        light_intensity: 1.0,
        seed: 1,
        ..ReferenceSettings::default()
    }
}

/// The one pixel of a 1x1 image of `scene` seen by `camera`.
pub fn shade_point(scene: &Scene, camera: Camera, settings: &ReferenceSettings) -> PixelEstimate {
    let mut scene = scene.clone();
    scene.camera = camera;
    let tracer = Tracer::new(&scene);
    shade_pixel(&tracer, &scene, settings, 0, 0).unwrap()
}

/// A large floor (y = 0, 400 x 400) of albedo `floor`.
pub fn floor(albedo: Vec3) -> Object {
    object(primitives::plane(400.0, 400.0), Mat4::IDENTITY, albedo)
}

/// An effectively infinite wall: 200 high, 400 wide, 0.2 thick, occupying
/// x in [-0.2, 0], standing on the floor.
pub fn wall(albedo: Vec3) -> Object {
    object(
        primitives::cuboid(Vec3::new(0.2, 200.0, 400.0)),
        Mat4::from_translation(Vec3::new(-0.1, 100.0, 0.0)),
        albedo,
    )
}

/// An equirectangular environment of radiance `l` above polar angle
/// `rows_lit / rows * 180°` from +Y and black below.
pub fn cap_sky(l: Vec3, rows_lit: u32, rows: u32) -> Environment {
    let width = 8;
    let mut pixels = Vec::with_capacity((width * rows) as usize);
    for y in 0..rows {
        let v = if y < rows_lit { l } else { Vec3::ZERO };
        pixels.extend((0..width).map(|_| v.to_array()));
    }
    Environment {
        source: EnvironmentSource::Equirect(Arc::new(HdrImage::new(width, rows, pixels))),
        sky: None,
        intensity: 1.0,
        description: "cap".into(),
    }
}

pub fn assert_close(actual: Vec3, expected: Vec3, rel: f32, what: &str) {
    let err = (actual - expected).abs().max_element();
    assert!(
        err <= rel * expected.abs().max_element(),
        "{what}: {actual} vs {expected} (relative error {:.4}, allowed {rel})",
        err / expected.abs().max_element()
    );
}
