//! The rasteriser's shadow maps against geometry and against the reference:
//! a box's shadow polygon under a directional light, a sphere's shadow disc
//! under a point light, no acne on a plane lit at a grazing angle, and the
//! shadowed `light` term of both light types against `ssdo reference`.
//! Each pixel's truth comes from the reference's tracer: the primary hit
//! through the pixel centre and a segment test towards the light.

use std::f32::consts::PI;

use glam::{Mat4, Vec3};
use ssdo_reference::{ReferenceSettings, Tracer, Visibility};
use ssdo_render::{Gpu, Headless, Settings, Timing, View};
use ssdo_scene::{
    Camera, DirectionalLight, Environment, Material, Object, PointLight, Scene, primitives,
};

fn object(mesh: ssdo_scene::Mesh, transform: Mat4, albedo: Vec3) -> Object {
    Object {
        name: "object".into(),
        mesh: mesh.transformed(transform).sanitized().0,
        material: Material {
            albedo,
            specular: 0.0,
            ..Material::default()
        },
    }
}

fn floor() -> Object {
    object(
        primitives::plane(12.0, 12.0),
        Mat4::IDENTITY,
        Vec3::splat(0.8),
    )
}

fn scene(objects: Vec<Object>, camera: Camera) -> Scene {
    Scene {
        name: "shadow test".into(),
        camera,
        environment: Environment::uniform(Vec3::ZERO),
        lights: vec![],
        directional_lights: vec![],
        objects,
        parameters: vec![],
    }
}

/// The raster `light` view (linear) of `scene` at `w` x `h`.
fn raster_light(gpu: &Gpu, scene: &Scene, settings: &Settings, w: u32, h: u32) -> Vec<Vec3> {
    let mut frame = Headless::new(gpu, scene, settings, w, h).unwrap();
    frame.render(gpu, &scene.camera, View::Light, Timing::Off);
    frame
        .read_hdr(gpu)
        .iter()
        .map(|p| Vec3::new(p[0], p[1], p[2]))
        .collect()
}

/// Per pixel: the world point the pixel centre sees on the floor (y = 0,
/// facing up), or None where it sees something else or nothing.
fn floor_points(scene: &Scene, w: u32, h: u32) -> Vec<Option<Vec3>> {
    let tracer = Tracer::new(scene);
    let mut out = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let (origin, dir, t_min) = ssdo_reference::primary_ray(&scene.camera, x, y, w, h);
            let hit = tracer
                .intersect(origin, dir, t_min, f32::INFINITY)
                .and_then(|hit| {
                    let s = tracer.surface(&hit, dir);
                    (s.position.y.abs() < 1e-4 && s.geometric_normal.y > 0.99).then_some(s.position)
                });
            out.push(hit);
        }
    }
    out
}

/// Whether the segment from `p` (lifted off the floor) along `l` for
/// `distance` hits anything.
fn blocked(tracer: &Tracer, p: Vec3, l: Vec3, distance: f32) -> bool {
    let origin = p + Vec3::Y * 1e-4;
    tracer.occluded(origin, l, distance)
}

/// Pixels within one pixel of the shadow polygon's edge: a neighbour (of
/// the 8) whose truth differs, or that is not floor (the box's foot, where
/// the polygon's outline meets the box).
fn near_edge(truth: &[Option<bool>], w: u32, h: u32, x: u32, y: u32) -> bool {
    within(truth, w, h, x, y, 1)
}

/// Pixels within `reach` pixels of the shadow polygon's edge (as
/// [`near_edge`]).
fn within(truth: &[Option<bool>], w: u32, h: u32, x: u32, y: u32, reach: i32) -> bool {
    let here = truth[(y * w + x) as usize];
    for dy in -reach..=reach {
        for dx in -reach..=reach {
            let (nx, ny) = (x as i32 + dx, y as i32 + dy);
            if nx < 0 || ny < 0 || nx >= w as i32 || ny >= h as i32 {
                continue;
            }
            let there = truth[(ny as u32 * w + nx as u32) as usize];
            if there != here {
                return true;
            }
        }
    }
    false
}

fn top_down(at: Vec3, height: f32) -> Camera {
    Camera {
        position: at + Vec3::new(0.0, height, 0.01),
        look_at: at,
        up: Vec3::Y,
        fov_y_deg: 40.0,
        near: 0.05,
    }
}

#[test]
fn a_boxs_shadow_polygon_matches_its_projection_within_a_pixel() {
    let gpu = Gpu::headless().expect("a GPU adapter (lavapipe: WGPU_BACKEND=vulkan)");
    let (w, h) = (256, 256);
    let the_box = object(
        primitives::cuboid(Vec3::new(0.6, 0.8, 0.5)),
        Mat4::from_translation(Vec3::new(-0.3, 0.4, 0.0)) * Mat4::from_rotation_y(0.4),
        Vec3::splat(0.5),
    );
    let mut s = scene(
        vec![floor(), the_box],
        top_down(Vec3::new(0.4, 0.0, 0.0), 4.0),
    );
    let sun = DirectionalLight::new(Vec3::new(1.0, -1.2, 0.4), Vec3::ONE, 3.0);
    s.directional_lights = vec![sun];
    let light = raster_light(&gpu, &s, &Settings::default(), w, h);

    let tracer = Tracer::new(&s);
    let points = floor_points(&s, w, h);
    let l = sun.to_light();
    let truth: Vec<Option<bool>> = points
        .iter()
        .map(|p| p.map(|p| blocked(&tracer, p, l, f32::INFINITY)))
        .collect();
    let lit = 0.8 / PI * 3.0 * l.y * 0.5 * (1.0 + 0.265f32.to_radians().cos());
    let (mut shadowed, mut wrong) = (0, 0);
    for y in 0..h {
        for x in 0..w {
            let i = (y * w + x) as usize;
            let Some(in_shadow) = truth[i] else { continue };
            let value = light[i].x;
            if in_shadow {
                shadowed += 1;
            }
            if (value < 0.5 * lit) != in_shadow && !near_edge(&truth, w, h, x, y) {
                wrong += 1;
                eprintln!("pixel ({x}, {y}): light {value}, lit {lit}, shadow {in_shadow}");
            }
            // The filter spreads an edge over about a texel of the map (1.2
            // px here at the default resolution) on each side of the 50 %
            // level: the interior starts 2 px from the edge.
            if !within(&truth, w, h, x, y, 2) {
                if in_shadow {
                    assert!(value < 0.05 * lit, "({x}, {y}): {value} inside the shadow");
                } else {
                    assert!(
                        (value - lit).abs() < 0.01 * lit,
                        "({x}, {y}): {value} lit, expected {lit}"
                    );
                }
            }
        }
    }
    assert!(shadowed > 2000, "the shadow covers {shadowed} pixels");
    assert_eq!(wrong, 0, "pixels more than 1 px off the shadow's edge");
}

#[test]
fn a_low_wide_suns_shadow_reaches_the_foot_of_a_thin_wall() {
    // A thin wall (0.5 high, 0.05 thick) on the 12 x 12 floor under a sun
    // 20° high behind it with a 5.5° disc (the procedural sky's), at the
    // default shadow resolution. Behind the wall, from 0.05 to 1.0 away,
    // every direction of the disc is blocked (the shadow of its lowest
    // edge reaches 0.5 / tan 22.75° ≈ 1.19): the umbra. From 2.0 to 3.0 the
    // whole disc is seen.
    let gpu = Gpu::headless().expect("a GPU adapter (lavapipe: WGPU_BACKEND=vulkan)");
    let (w, h) = (160, 160);
    let wall = object(
        primitives::cuboid(Vec3::new(2.0, 0.5, 0.05)),
        Mat4::from_translation(Vec3::new(0.0, 0.25, 0.0)),
        Vec3::splat(0.5),
    );
    let mut s = scene(
        vec![floor(), wall],
        top_down(Vec3::new(0.0, 0.0, -1.5), 5.0),
    );
    let e = 20.0f32.to_radians();
    let mut sun = DirectionalLight::new(Vec3::new(0.0, -e.sin(), -e.cos()), Vec3::ONE, 3.0);
    sun.angle_deg = 5.5;
    s.directional_lights = vec![sun];
    let light = raster_light(&gpu, &s, &Settings::default(), w, h);
    let off = Settings {
        shadows: ssdo_render::settings::Shadows::Off,
        ..Settings::default()
    };
    let unshadowed = raster_light(&gpu, &s, &off, w, h);
    let points = floor_points(&s, w, h);
    let (mut umbra, mut open) = (0, 0);
    let mut brightest_umbra = 0.0f32;
    for (i, p) in points.iter().enumerate() {
        let Some(p) = p else { continue };
        if p.x.abs() > 0.8 {
            continue;
        }
        let behind = -0.025 - p.z;
        let ratio = light[i].x / unshadowed[i].x;
        if (0.05..1.0).contains(&behind) {
            umbra += 1;
            brightest_umbra = brightest_umbra.max(ratio);
        } else if (2.0..3.0).contains(&behind) {
            open += 1;
            assert!(
                ratio > 0.98,
                "floor {behind} behind the wall: {ratio} of its light"
            );
        }
    }
    eprintln!("umbra: {umbra} pixels, at most {brightest_umbra:.4} of the unshadowed light");
    assert!(
        umbra > 300 && open > 300,
        "{umbra} umbra and {open} open pixels"
    );
    assert!(
        brightest_umbra < 0.05,
        "the umbra keeps {brightest_umbra} of the light"
    );
}

#[test]
fn a_spheres_shadow_disc_has_the_analytic_radius() {
    let gpu = Gpu::headless().expect("a GPU adapter (lavapipe: WGPU_BACKEND=vulkan)");
    let (w, h) = (256, 256);
    let (centre, radius, light_y) = (Vec3::new(0.0, 1.0, 0.0), 0.5, 2.5);
    let sphere = object(
        primitives::sphere(radius, 96),
        Mat4::from_translation(centre),
        Vec3::splat(0.5),
    );
    // Seen from the side and above, so most of the disc shows.
    let camera = Camera {
        position: Vec3::new(0.0, 4.5, 2.6),
        look_at: Vec3::new(0.0, 0.0, 0.3),
        up: Vec3::Y,
        fov_y_deg: 45.0,
        near: 0.05,
    };
    let mut s = scene(vec![floor(), sphere], camera);
    s.lights = vec![PointLight::new(
        Vec3::new(0.0, light_y, 0.0),
        Vec3::ONE,
        5.0,
    )];
    let light = raster_light(&gpu, &s, &Settings::default(), w, h);
    let points = floor_points(&s, w, h);
    // The analytic disc: the cone from the light tangent to the sphere.
    let half_angle = (radius / (light_y - centre.y)).asin();
    let disc = light_y * half_angle.tan();
    // Each visible floor pixel's world area, from its neighbours.
    let (mut measured, mut analytic) = (0.0f64, 0.0f64);
    for y in 0..h - 1 {
        for x in 0..w - 1 {
            let i = (y * w + x) as usize;
            let (Some(p), Some(px), Some(py)) = (points[i], points[i + 1], points[i + w as usize])
            else {
                continue;
            };
            let area = (px - p).cross(py - p).length() as f64;
            let to_light = Vec3::new(0.0, light_y, 0.0) - p;
            let unshadowed = 0.8 / PI * 5.0 * to_light.normalize().y / to_light.length_squared();
            if light[i].x < 0.5 * unshadowed {
                measured += area;
            }
            if Vec3::new(p.x, 0.0, p.z).length() < disc {
                analytic += area;
            }
        }
    }
    let ratio = (measured / analytic).sqrt();
    eprintln!("shadow disc radius: measured / analytic = {ratio:.4} (analytic {disc:.4})");
    assert!(analytic > 0.5, "visible disc area {analytic}");
    assert!((ratio - 1.0).abs() < 0.02, "radius ratio {ratio}");
}

#[test]
fn a_plane_lit_at_80_degrees_has_no_acne() {
    let gpu = Gpu::headless().expect("a GPU adapter (lavapipe: WGPU_BACKEND=vulkan)");
    let (w, h) = (160, 120);
    let theta = 80.0f32.to_radians();
    let camera = Camera {
        position: Vec3::new(0.0, 3.0, 3.0),
        look_at: Vec3::ZERO,
        up: Vec3::Y,
        fov_y_deg: 50.0,
        near: 0.05,
    };
    let travel = Vec3::new(theta.sin(), -theta.cos(), 0.0);
    let mut sun_scene = scene(vec![floor()], camera);
    sun_scene.directional_lights = vec![DirectionalLight::new(travel, Vec3::ONE, 2.0)];
    // A point light 80° off the normal at the floor's centre.
    let mut lamp_scene = scene(vec![floor()], camera);
    lamp_scene.lights = vec![PointLight::new(
        Vec3::new(-3.0 * theta.sin(), 3.0 * theta.cos(), 0.0),
        Vec3::ONE,
        5.0,
    )];
    // Wide lights: their penumbra search and filter span more texels of the
    // tilted plane, so each tap's allowance has to grow with its offset
    // (not only with the slope) for the plane to stay unshadowed.
    let mut wide_sun_scene = sun_scene.clone();
    wide_sun_scene.directional_lights[0].angle_deg = 30.0;
    let mut wide_lamp_scene = lamp_scene.clone();
    wide_lamp_scene.lights[0].radius = 1.0;
    for (name, s) in [
        ("directional", sun_scene),
        ("point", lamp_scene),
        ("directional of 30°", wide_sun_scene),
        ("point of radius 1", wide_lamp_scene),
    ] {
        let shadowed = raster_light(&gpu, &s, &Settings::default(), w, h);
        let off = Settings {
            shadows: ssdo_render::settings::Shadows::Off,
            ..Settings::default()
        };
        let unshadowed = raster_light(&gpu, &s, &off, w, h);
        let mut checked = 0;
        let mut lowest = f32::INFINITY;
        for (a, b) in shadowed.iter().zip(&unshadowed) {
            if b.x > 1e-4 {
                lowest = lowest.min(a.x / b.x);
            }
        }
        eprintln!("{name}: lowest shadowed / unshadowed light {lowest:.4}");
        for (i, (a, b)) in shadowed.iter().zip(&unshadowed).enumerate() {
            if b.x <= 1e-4 {
                continue;
            }
            checked += 1;
            assert!(
                a.x >= 0.95 * b.x,
                "{name}: pixel {i}: {} of the unshadowed {}",
                a.x,
                b.x
            );
        }
        assert!(checked > (w * h / 2) as usize, "{name}: {checked} pixels");
    }
}

#[test]
fn shadowed_light_of_both_types_matches_the_reference() {
    let gpu = Gpu::headless().expect("a GPU adapter (lavapipe: WGPU_BACKEND=vulkan)");
    let (w, h) = (128, 96);
    let objects = vec![
        floor(),
        object(
            primitives::cuboid(Vec3::new(0.6, 0.9, 0.6)),
            Mat4::from_translation(Vec3::new(-0.6, 0.45, -0.2)) * Mat4::from_rotation_y(0.5),
            Vec3::new(0.7, 0.3, 0.2),
        ),
        object(
            primitives::sphere(0.35, 64),
            Mat4::from_translation(Vec3::new(0.5, 0.35, 0.3)),
            Vec3::new(0.2, 0.4, 0.7),
        ),
    ];
    let camera = Camera {
        position: Vec3::new(0.5, 2.6, 3.4),
        look_at: Vec3::new(0.0, 0.2, 0.0),
        up: Vec3::Y,
        fov_y_deg: 45.0,
        near: 0.05,
    };
    let mut s = scene(objects, camera);
    s.lights = vec![PointLight {
        radius: 0.1,
        ..PointLight::new(Vec3::new(1.5, 2.5, 1.0), Vec3::new(1.0, 0.9, 0.8), 6.0)
    }];
    s.directional_lights = vec![DirectionalLight {
        angle_deg: 2.0,
        ..DirectionalLight::new(Vec3::new(-0.5, -1.0, -0.6), Vec3::new(0.8, 0.9, 1.0), 1.5)
    }];
    for (name, keep_point, keep_sun) in [
        ("point", true, false),
        ("directional", false, true),
        ("both", true, true),
    ] {
        let mut s = s.clone();
        if !keep_point {
            s.lights.clear();
        }
        if !keep_sun {
            s.directional_lights.clear();
        }
        let settings = Settings::default();
        let raster = raster_light(&gpu, &s, &settings, w, h);
        let reference = ssdo_reference::render(
            &s,
            &ReferenceSettings {
                width: w,
                height: h,
                spp: 1,
                visibility: Visibility::Full,
                radius: settings.radius,
                environment_intensity: 1.0,
                light_intensity: 1.0,
                seed: 1,
                ..ReferenceSettings::default()
            },
            &|_, _| {},
        )
        .unwrap();
        let (mut diff, mut total) = (0.0f64, 0.0f64);
        for (i, r) in raster.iter().enumerate() {
            if !reference.geometry[i] {
                continue;
            }
            let b = Vec3::from(reference.light[i]);
            diff += (*r - b).abs().element_sum() as f64;
            total += b.abs().element_sum() as f64;
        }
        let rel_mae = diff / total;
        eprintln!("{name}: light rel MAE against the reference {rel_mae:.4}");
        assert!(rel_mae <= 0.05, "{name}: rel MAE {rel_mae}");
    }
}

#[test]
fn contact_shadows_bring_a_thin_posts_shadow_back_to_its_foot() {
    let gpu = Gpu::headless().expect("a GPU adapter (lavapipe: WGPU_BACKEND=vulkan)");
    let (w, h) = (256, 256);
    let half_width = 0.04;
    let post = object(
        primitives::cuboid(Vec3::new(2.0 * half_width, 1.0, 2.0 * half_width)),
        Mat4::from_translation(Vec3::new(0.0, 0.5, 0.0)),
        Vec3::splat(0.5),
    );
    let small_floor = object(
        primitives::plane(4.0, 4.0),
        Mat4::IDENTITY,
        Vec3::splat(0.8),
    );
    // Seen from the front and above, so the march meets the post's side.
    let camera = Camera {
        position: Vec3::new(0.3, 2.0, 3.0),
        look_at: Vec3::new(0.3, 0.0, 0.0),
        up: Vec3::Y,
        fov_y_deg: 40.0,
        near: 0.05,
    };
    let mut s = scene(vec![small_floor, post], camera);
    let theta = 60.0f32.to_radians();
    s.directional_lights = vec![DirectionalLight::new(
        Vec3::new(theta.sin(), -theta.cos(), 0.0),
        Vec3::ONE,
        2.0,
    )];
    let points = floor_points(&s, w, h);
    // The floor pixels on the shadow's centre line, nearest the foot first.
    // A pixel's width at the foot.
    let foot = Vec3::new(half_width, 0.0, 0.0);
    let pixel = (camera.position - foot).length() * 2.0 * 20.0f32.to_radians().tan() / h as f32;
    let mut line: Vec<(f32, usize)> = points
        .iter()
        .enumerate()
        .filter_map(|(i, p)| {
            p.filter(|p| p.z.abs() < pixel && p.x > half_width)
                .map(|p| (p.x - half_width, i))
        })
        .collect();
    line.sort_by(|a, b| a.0.total_cmp(&b.0));
    assert!(
        line[0].0 < pixel,
        "the first floor pixel past the foot is {}",
        line[0].0
    );
    assert!(2.0 * half_width / pixel >= 3.0, "the post spans 3 px");
    let lit = 0.8 / PI * 2.0 * theta.cos();
    // Where the shadow starts: the distance from the foot of the first
    // centre-line pixel below half the lit value. A coarse map and a bias
    // of 10 texels (a rough or curved receiver's), which hide the foot:
    // at the default bias the maps alone bring this shadow within a pixel
    // of the foot since each tap compares against the receiver's plane.
    let start = |contact: bool| -> f32 {
        let settings = Settings {
            shadow_resolution: 256,
            shadow_bias: 10.0,
            contact_shadows: contact,
            contact_length: 0.3,
            ..Settings::default()
        };
        let light = raster_light(&gpu, &s, &settings, w, h);
        line.iter()
            .find(|(_, i)| light[*i].x < 0.5 * lit)
            .map(|(d, _)| *d)
            .unwrap_or(f32::INFINITY)
    };
    let (with, without) = (start(true), start(false));
    eprintln!(
        "shadow starts {:.2} px from the foot with contact shadows, {:.2} px without",
        with / pixel,
        without / pixel
    );
    assert!(with <= pixel, "with contact shadows: {} px", with / pixel);
    assert!(without >= 3.0 * pixel, "without: {} px", without / pixel);
}

/// rel MAE of the raster `light` of `scene` under `settings` against the
/// reference's, over the pixels that hold geometry.
fn light_rel_mae(gpu: &Gpu, s: &Scene, settings: &Settings, w: u32, h: u32) -> f64 {
    let raster = raster_light(gpu, s, settings, w, h);
    let reference = ssdo_reference::render(
        s,
        &ReferenceSettings {
            width: w,
            height: h,
            spp: 1,
            visibility: Visibility::Full,
            radius: settings.radius,
            environment_intensity: settings.environment_intensity,
            light_intensity: settings.light_intensity,
            seed: 1,
            ..ReferenceSettings::default()
        },
        &|_, _| {},
    )
    .unwrap();
    let (mut diff, mut total) = (0.0f64, 0.0f64);
    for (i, r) in raster.iter().enumerate() {
        if reference.geometry[i] {
            let b = Vec3::from(reference.light[i]);
            diff += (*r - b).abs().element_sum() as f64;
            total += b.abs().element_sum() as f64;
        }
    }
    diff / total
}

#[test]
fn the_built_in_scenes_light_matches_the_reference_once_shadowed() {
    let gpu = Gpu::headless().expect("a GPU adapter (lavapipe: WGPU_BACKEND=vulkan)");
    for name in ["default", "cornell"] {
        let s = ssdo_scene::builtin::by_name(name).unwrap();
        let on = Settings::for_scene(&s).unwrap();
        let off = Settings {
            shadows: ssdo_render::settings::Shadows::Off,
            ..on
        };
        let (with, without) = (
            light_rel_mae(&gpu, &s, &on, 128, 96),
            light_rel_mae(&gpu, &s, &off, 128, 96),
        );
        eprintln!("{name}: light rel MAE {with:.4} with shadows, {without:.4} without");
        assert!(with <= 0.05, "{name}: {with}");
        assert!(with < without, "{name}: shadows do not help");
    }
}
