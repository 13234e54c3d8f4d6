//! Scenes generated in code, so `ssdo render` works with no files at all.

use glam::{Mat4, Vec3};

use crate::mesh::{Material, Object};
use crate::primitives;
use crate::{Camera, Environment, PointLight, Scene, SkyParams};

/// Names accepted as SCENE.
pub const NAMES: [&str; 2] = ["default", "cornell"];

pub fn by_name(name: &str) -> Option<Scene> {
    match name {
        "default" => Some(default_scene()),
        "cornell" => Some(cornell_box()),
        _ => None,
    }
}

fn object(name: &str, mesh: crate::Mesh, transform: Mat4, albedo: Vec3) -> Object {
    let (mesh, _) = mesh.transformed(transform).sanitized();
    Object {
        name: name.to_string(),
        mesh,
        material: Material {
            albedo,
            ..Material::default()
        },
    }
}

fn at(x: f32, y: f32, z: f32) -> Mat4 {
    Mat4::from_translation(Vec3::new(x, y, z))
}

/// What directional occlusion is for: a corner where two walls meet the
/// floor, a red wall and a green block that bleed onto white surfaces, boxes
/// and a sphere resting on the floor (creases and contact), a staircase, and
/// a sky whose sun comes clearly from the right.
pub fn default_scene() -> Scene {
    let white = Vec3::new(0.75, 0.75, 0.72);
    let red = Vec3::new(0.80, 0.12, 0.08);
    let green = Vec3::new(0.12, 0.65, 0.15);
    let blue = Vec3::new(0.20, 0.30, 0.75);
    let objects = vec![
        object(
            "floor",
            primitives::plane(14.0, 14.0),
            Mat4::IDENTITY,
            white,
        ),
        object(
            "back wall",
            primitives::cuboid(Vec3::new(7.0, 3.0, 0.2)),
            at(0.0, 1.5, -2.6),
            white,
        ),
        object(
            "red wall",
            primitives::cuboid(Vec3::new(0.2, 3.0, 5.0)),
            at(-3.2, 1.5, -0.2),
            red,
        ),
        object(
            "green block",
            primitives::cuboid(Vec3::new(0.9, 1.6, 0.9)),
            at(1.9, 0.8, -1.6) * Mat4::from_rotation_y(0.35),
            green,
        ),
        object(
            "box",
            primitives::cuboid(Vec3::new(0.9, 0.9, 0.9)),
            at(-1.9, 0.45, -1.7) * Mat4::from_rotation_y(-0.3),
            white,
        ),
        object(
            "sphere",
            primitives::sphere(0.55, 64),
            at(-0.4, 0.55, 0.2),
            blue,
        ),
        object(
            "step 1",
            primitives::cuboid(Vec3::new(1.2, 0.3, 0.9)),
            at(0.9, 0.15, 0.9),
            white,
        ),
        object(
            "step 2",
            primitives::cuboid(Vec3::new(0.8, 0.3, 0.9)),
            at(1.1, 0.45, 0.9),
            white,
        ),
        object(
            "step 3",
            primitives::cuboid(Vec3::new(0.4, 0.3, 0.9)),
            at(1.3, 0.75, 0.9),
            white,
        ),
    ];
    let mut environment = Environment::sky(SkyParams {
        sun_elevation_deg: 35.0,
        sun_azimuth_deg: 110.0,
        sun_strength: 1.0,
    });
    environment.intensity = 1.0;
    Scene {
        name: "default".into(),
        camera: Camera {
            position: Vec3::new(0.6, 2.4, 5.6),
            look_at: Vec3::new(-0.2, 0.6, -0.6),
            up: Vec3::Y,
            fov_y_deg: 45.0,
            near: 0.05,
        },
        environment,
        lights: vec![PointLight::new(
            Vec3::new(1.2, 2.8, 2.2),
            Vec3::new(1.0, 0.95, 0.88),
            6.0,
        )],
        directional_lights: vec![],
        objects,
        // The sky is bright everywhere; a stop down keeps the creases and
        // the bleeding visible instead of tonemapped towards white.
        parameters: vec![("exposure".into(), "-1.0".into())],
    }
}

/// A Cornell-style box, open at the front to a uniform white environment,
/// with a point light under the ceiling.
pub fn cornell_box() -> Scene {
    let white = Vec3::splat(0.73);
    let red = Vec3::new(0.63, 0.065, 0.05);
    let green = Vec3::new(0.14, 0.45, 0.091);
    let wall =
        |size: Vec3, pos: Vec3| primitives::cuboid(size).transformed(Mat4::from_translation(pos));
    let t = 0.1;
    let objects = vec![
        object(
            "floor",
            wall(
                Vec3::new(2.0 + 2.0 * t, t, 2.0),
                Vec3::new(0.0, -t / 2.0, 0.0),
            ),
            Mat4::IDENTITY,
            white,
        ),
        object(
            "ceiling",
            wall(
                Vec3::new(2.0 + 2.0 * t, t, 2.0),
                Vec3::new(0.0, 2.0 + t / 2.0, 0.0),
            ),
            Mat4::IDENTITY,
            white,
        ),
        object(
            "back",
            wall(
                Vec3::new(2.0 + 2.0 * t, 2.0 + 2.0 * t, t),
                Vec3::new(0.0, 1.0, -1.0 - t / 2.0),
            ),
            Mat4::IDENTITY,
            white,
        ),
        object(
            "left",
            wall(Vec3::new(t, 2.0, 2.0), Vec3::new(-1.0 - t / 2.0, 1.0, 0.0)),
            Mat4::IDENTITY,
            red,
        ),
        object(
            "right",
            wall(Vec3::new(t, 2.0, 2.0), Vec3::new(1.0 + t / 2.0, 1.0, 0.0)),
            Mat4::IDENTITY,
            green,
        ),
        object(
            "tall box",
            primitives::cuboid(Vec3::new(0.6, 1.2, 0.6)),
            at(-0.35, 0.6, -0.35) * Mat4::from_rotation_y(0.3),
            white,
        ),
        object(
            "short box",
            primitives::cuboid(Vec3::new(0.6, 0.6, 0.6)),
            at(0.35, 0.3, 0.3) * Mat4::from_rotation_y(-0.3),
            white,
        ),
    ];
    Scene {
        name: "cornell".into(),
        camera: Camera {
            position: Vec3::new(0.0, 1.0, 3.9),
            look_at: Vec3::new(0.0, 1.0, 0.0),
            up: Vec3::Y,
            fov_y_deg: 38.0,
            near: 0.05,
        },
        environment: Environment::uniform(Vec3::splat(1.0)),
        lights: vec![PointLight::new(
            Vec3::new(0.0, 1.85, 0.0),
            Vec3::new(1.0, 0.9, 0.75),
            2.0,
        )],
        directional_lights: vec![],
        objects,
        parameters: vec![],
    }
}

/// A bare mesh file as a scene: scaled to fit a 2-unit cube, standing on a
/// large floor at y = 0, under the default sky, framed by the camera.
/// Triangles that the scaling makes degenerate are dropped, and objects left
/// empty with them; the floor is always the last object.
pub fn framed(name: String, objects: Vec<Object>) -> Scene {
    let (objects, camera) = fit(objects);
    Scene {
        name,
        camera,
        environment: Environment::sky(SkyParams::default()),
        lights: vec![PointLight::new(Vec3::new(2.0, 3.5, 2.5), Vec3::ONE, 8.0)],
        directional_lights: vec![],
        objects,
        parameters: vec![],
    }
}

/// The geometry of [`framed`]: the objects fitted, the floor added, and the
/// camera that frames them.
pub(crate) fn fit(mut objects: Vec<Object>) -> (Vec<Object>, Camera) {
    let mut bounds = crate::Aabb::empty();
    for o in &objects {
        bounds = bounds.union(&o.mesh.bounds());
    }
    // Halves, so that neither the size nor the centre of a mesh spanning
    // most of the float range overflows; the scale is applied before the
    // (scaled) offset for the same reason.
    let half = bounds.max * 0.5 - bounds.min * 0.5;
    let center = bounds.max * 0.5 + bounds.min * 0.5;
    let scale = 1.0 / half.max_element().max(1e-20);
    let offset = Vec3::new(-center.x, -bounds.min.y, -center.z) * scale;
    let fit = Mat4::from_translation(offset) * Mat4::from_scale(Vec3::splat(scale));
    for o in &mut objects {
        // Triangles far smaller than the whole may collapse to nothing
        // once scaled; the sanitizer drops them (and then empty objects).
        o.mesh = o.mesh.transformed(fit).sanitized().0;
    }
    objects.retain(|o| o.mesh.triangle_count() > 0);
    let height = half.y * scale * 2.0;
    let radius = (half * scale * 2.0).length() * 0.5;
    objects.push(object(
        "floor",
        primitives::plane(40.0, 40.0),
        Mat4::IDENTITY,
        Vec3::splat(0.75),
    ));
    let camera = Camera {
        look_at: Vec3::new(0.0, height * 0.45, 0.0),
        position: Vec3::new(0.0, height * 0.45, 0.0)
            + Vec3::new(0.45, 0.35, 1.0).normalize()
                * (radius * 1.25 / (22.5f32.to_radians().tan())),
        up: Vec3::Y,
        fov_y_deg: 45.0,
        near: 0.02,
    };
    (objects, camera)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn built_ins_are_valid() {
        for name in NAMES {
            let s = by_name(name).unwrap();
            s.camera.validate().unwrap();
            assert!(s.triangle_count() > 10);
            for o in &s.objects {
                assert!(o.mesh.triangle_count() > 0, "{}", o.name);
            }
        }
    }

    #[test]
    fn framing_puts_the_mesh_on_the_floor_inside_a_2_unit_cube() {
        let m = primitives::sphere(10.0, 16)
            .transformed(Mat4::from_translation(Vec3::new(5.0, 5.0, 5.0)));
        let s = framed(
            "ball".into(),
            vec![Object {
                name: "ball".into(),
                mesh: m,
                material: Material::default(),
            }],
        );
        let b = s.objects[0].mesh.bounds();
        assert!(b.min.y.abs() < 1e-4 && (b.size().max_element() - 2.0).abs() < 1e-4);
    }
}
