//! The deterministic point-light term against an independent Blinn-Phong
//! evaluation, and its shadows.

mod common;

use std::f32::consts::PI;

use common::*;
use glam::{Mat4, Vec3};
use ssdo_reference::{ReferenceSettings, Term, Visibility, render};
use ssdo_scene::{Camera, Environment, Material, PointLight, primitives};

/// Whether the segment a→b passes through the axis-aligned box (slab test).
fn segment_hits_box(a: Vec3, b: Vec3, min: Vec3, max: Vec3) -> bool {
    let d = b - a;
    let (mut t0, mut t1) = (0.0f32, 1.0f32);
    for k in 0..3 {
        if d[k].abs() < 1e-12 {
            if a[k] < min[k] || a[k] > max[k] {
                return false;
            }
            continue;
        }
        let (mut near, mut far) = ((min[k] - a[k]) / d[k], (max[k] - a[k]) / d[k]);
        if near > far {
            std::mem::swap(&mut near, &mut far);
        }
        t0 = t0.max(near);
        t1 = t1.min(far);
    }
    t0 <= t1
}

#[test]
fn blinn_phong_on_a_plane_and_shadows_of_a_blocker() {
    let albedo = Vec3::new(0.6, 0.5, 0.4);
    let (ks, shininess) = (0.5, 20.0);
    let light = PointLight::new(Vec3::new(0.3, 2.0, 0.4), Vec3::new(1.0, 0.8, 0.6), 5.0);
    let light_scale = 1.5;
    let (box_centre, box_half) = (Vec3::new(0.9, 1.0, 0.6), Vec3::splat(0.15));
    let mut plane = object(primitives::plane(10.0, 10.0), Mat4::IDENTITY, albedo);
    plane.material = Material {
        albedo,
        albedo_texture: None,
        specular: ks,
        shininess,
    };
    let blocker = object(
        primitives::cuboid(box_half * 2.0),
        Mat4::from_translation(box_centre),
        Vec3::splat(0.5),
    );
    let mut scene = scene(
        vec![plane, blocker],
        Environment::uniform(Vec3::ZERO),
        vec![light],
    );
    scene.camera = Camera {
        position: Vec3::new(0.0, 4.0, 4.0),
        look_at: Vec3::new(0.7, 0.0, 0.5),
        fov_y_deg: 45.0,
        ..Camera::default()
    };
    let settings = ReferenceSettings {
        width: 48,
        height: 48,
        spp: 1,
        visibility: Visibility::Full,
        radius: 0.5,
        environment_intensity: 1.0,
        light_intensity: light_scale,
        seed: 0,
        ..ReferenceSettings::default()
    };
    let image = render(&scene, &settings, &|_, _| {}).unwrap();

    let (grow, shrink) = (box_half * 1.02, box_half * 0.98);
    let (mut lit, mut shadowed) = (0, 0);
    for y in 0..settings.height {
        for x in 0..settings.width {
            let (o, d) = scene
                .camera
                .primary_ray(x, y, settings.width, settings.height);
            let t = -o.y / d.y;
            let p = o + d * t;
            if t.is_nan() || t <= 0.0 || p.x.abs() > 4.9 || p.z.abs() > 4.9 {
                continue;
            }
            if segment_hits_box(o, p, box_centre - grow, box_centre + grow) {
                continue; // the blocker is in front of the floor here
            }
            let got = image.at(Term::Light, x, y);
            if segment_hits_box(p, light.position, box_centre - shrink, box_centre + shrink) {
                assert_eq!(got, Vec3::ZERO, "pixel ({x}, {y}) is in the shadow");
                shadowed += 1;
                continue;
            }
            if segment_hits_box(p, light.position, box_centre - grow, box_centre + grow) {
                continue; // penumbra of the test's tolerance
            }
            // Independent evaluation.
            let n = Vec3::Y;
            let to_light = light.position - p;
            let d2 = to_light.dot(to_light);
            let l = to_light / d2.sqrt();
            let v = -d;
            let h = (l + v).normalize();
            let e = light.color * light.intensity * light_scale * n.dot(l) / d2;
            let diffuse = albedo / PI * e;
            let specular =
                ks * (shininess + 8.0) / (8.0 * PI) * n.dot(h).max(0.0).powf(shininess) * e;
            let expected = diffuse + specular;
            let err = (got - expected).abs().max_element();
            assert!(
                err <= 1e-4 * expected.max_element() + 1e-7,
                "pixel ({x}, {y}): {got} vs {expected}"
            );
            lit += 1;
        }
    }
    assert!(lit > 1000, "{lit} lit pixels checked");
    assert!(shadowed > 10, "{shadowed} shadowed pixels checked");
}

#[test]
fn light_below_the_surface_casts_nothing_and_scales_linearly() {
    let albedo = Vec3::splat(0.8);
    let light = PointLight::new(Vec3::new(0.0, -1.0, 0.0), Vec3::ONE, 10.0);
    // Seen from above, the light is behind the plane.
    let s = scene(
        vec![object(primitives::plane(4.0, 4.0), Mat4::IDENTITY, albedo)],
        Environment::uniform(Vec3::ZERO),
        vec![light],
    );
    let camera = looking_down_at(Vec3::ZERO, 2.0);
    assert_eq!(
        shade_point(&s, camera, &settings(1, Visibility::Full, 0.5)).light,
        Vec3::ZERO
    );
    // Seen from below (two-sided), it lights the plane: E = I / d².
    let camera = Camera {
        position: Vec3::new(0.0, -2.0, 0.0),
        look_at: Vec3::ZERO,
        ..Camera::default()
    };
    let mut st = settings(1, Visibility::Full, 0.5);
    let one = shade_point(&s, camera, &st).light;
    st.light_intensity = 3.0;
    let three = shade_point(&s, camera, &st).light;
    let material = Material::default();
    let expected_diffuse = albedo / PI * 10.0;
    let expected_spec = material.specular * (material.shininess + 8.0) / (8.0 * PI) * 10.0;
    assert_close(
        one,
        expected_diffuse + Vec3::splat(expected_spec),
        1e-5,
        "light from below",
    );
    assert_close(three, one * 3.0, 1e-6, "light intensity scale");
}
