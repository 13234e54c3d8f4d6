//! Cube-face environments on the GPU, from faces written in the test by the
//! OpenGL cube-map table (never by the project's own mapping) and loaded
//! through the normal loader: the sky pass, the sample lookups (cube, map,
//! SH) and the unoccluded SH term return the colour coded for each
//! direction; a seamless skybox stays seamless across every edge of the
//! sky pass; a cube and the panorama of the same function light a scene
//! alike.

mod common;
#[path = "../../scene/tests/common/gl_cube.rs"]
mod gl_cube;

use common::*;
use gl_cube::*;
use glam::{Mat4, Vec3};
use ssdo_render::settings::{Lookup, Method};
use ssdo_render::{Gpu, Settings, View};
use ssdo_scene::loaders::load_environment;
use ssdo_scene::{Camera, Environment, EnvironmentSource, primitives};

/// A camera at the origin looking towards `d`, `fov` degrees high.
fn looking(d: Vec3, fov: f32) -> Camera {
    let up = if d.normalize().y.abs() > 0.9 {
        Vec3::Z
    } else {
        Vec3::Y
    };
    Camera {
        position: Vec3::ZERO,
        look_at: d.normalize(),
        up,
        fov_y_deg: fov,
        near: 0.05,
    }
}

/// The sky pass of an empty scene seen by `camera`, with each pixel's ray.
fn sky(gpu: &Gpu, env: &Environment, camera: Camera, size: u32) -> Vec<(Vec3, Vec3)> {
    let s = scene(vec![], env.clone(), camera, vec![]);
    let f = render(gpu, &s, &common::without_far_field(), size, size, View::Sky);
    (0..size * size)
        .map(|i| {
            let (_, d) = camera.primary_ray(i % size, i / size, size, size);
            (d, f.sky[i as usize])
        })
        .collect()
}

#[test]
fn the_sky_pass_shows_a_direction_coded_cube_as_its_directions() {
    let gpu = gpu();
    let env = load_gl_cube("gpu-coded-sky", 64, direction_colour);
    let mut worst = (0.0f32, Vec3::ZERO);
    // Views centred on every face centre, edge midpoint and corner.
    for d in probe_directions().into_iter().take(26) {
        for (ray, c) in sky(&gpu, &env, looking(d, 30.0), 16) {
            let err = (c - direction_colour(ray)).abs().max_element();
            if err > worst.0 {
                worst = (err, ray);
            }
        }
    }
    println!(
        "direction-coded cube, sky pass: worst error {:.4} at {}",
        worst.0, worst.1
    );
    // Bilinear in 16-bit floats; a mirrored face is off by up to 0.7.
    assert!(worst.0 < 0.01, "worst error {} at {}", worst.0, worst.1);
}

#[test]
fn a_seamless_skybox_has_no_seam_in_the_sky_pass() {
    let gpu = gpu();
    let size = 64;
    let env = load_gl_cube("gpu-seamless-sky", size, smooth_sky);
    // Looking at each edge's midpoint, 8 degrees across: neighbouring pixels
    // (under a fifth of a degree apart) that lie on different faces.
    let mut worst = 0.0f32;
    let mut pairs = 0;
    let face_of = |d: Vec3| {
        let a = d.abs();
        if a.x >= a.y && a.x >= a.z {
            (0, d.x > 0.0)
        } else if a.y >= a.z {
            (1, d.y > 0.0)
        } else {
            (2, d.z > 0.0)
        }
    };
    let n = 48u32;
    for d in probe_directions().into_iter().take(26) {
        if d.abs().max_element() > 0.9 {
            continue; // a face centre
        }
        let px = sky(&gpu, &env, looking(d, 8.0), n);
        for y in 0..n {
            for x in 0..n {
                let (r, c) = px[(y * n + x) as usize];
                for (nx, ny) in [(x + 1, y), (x, y + 1)] {
                    if nx < n && ny < n {
                        let (r2, c2) = px[(ny * n + nx) as usize];
                        if face_of(r) != face_of(r2) {
                            pairs += 1;
                            worst = worst.max((c - c2).abs().max_element());
                        }
                    }
                }
            }
        }
    }
    println!("seamless skybox, sky pass: worst jump across an edge {worst:.4} ({pairs} pairs)");
    assert!(pairs > 500, "{pairs}");
    // The function moves by under 0.03 over a cube texel; a mirrored or
    // misplaced face jumps by tenths.
    assert!(worst < 0.03, "worst jump across an edge {worst}");
}

/// A sphere of albedo 1 around the origin seen from `eye`: convex, so
/// nothing occludes any of its points, and every direction at a point sees
/// the environment.
fn sphere_scene(env: &Environment, eye: Vec3) -> ssdo_scene::Scene {
    let ball = object(primitives::sphere(1.0, 96), Mat4::IDENTITY, Vec3::ONE);
    let mut cam = camera(eye, Vec3::ZERO);
    cam.fov_y_deg = 40.0;
    scene(vec![ball], env.clone(), cam, vec![])
}

/// For each of the six normal directions (±X, ±Y, ±Z, by the largest
/// component), the mean over the sphere's pixels of the `view` value and of
/// the coded irradiance ρ (1/2 + n/3); the worst difference of those means.
fn worst_sphere_error(gpu: &Gpu, env: &Environment, settings: &Settings, view: View) -> f32 {
    let mut sums = [(Vec3::ZERO, Vec3::ZERO, 0u32); 6];
    for eye in [
        Vec3::new(0.0, 0.4, 4.0),
        Vec3::new(0.0, -0.4, -4.0),
        Vec3::new(4.0, 2.0, 0.5),
        Vec3::new(-4.0, -2.0, 0.5),
    ] {
        let s = sphere_scene(env, eye);
        let f = render(gpu, &s, settings, 48, 48, view);
        for i in 0..f.depth.len() {
            if !f.has_geometry(i) {
                continue;
            }
            let n = f.world_normal(i).normalize();
            // Off the silhouette, where screen-space samples have depth.
            let to_eye = (eye - f.world_position(i)).normalize();
            if n.dot(to_eye) < 0.5 {
                continue;
            }
            let a = n.abs();
            let k = if a.x >= a.y && a.x >= a.z {
                usize::from(n.x < 0.0)
            } else if a.y >= a.z {
                2 + usize::from(n.y < 0.0)
            } else {
                4 + usize::from(n.z < 0.0)
            };
            sums[k].0 += f.view[i];
            sums[k].1 += Vec3::splat(0.5) + n / 3.0;
            sums[k].2 += 1;
        }
    }
    let mut worst = 0.0f32;
    for (got, want, count) in sums {
        assert!(count > 20, "{count} pixels");
        worst = worst.max(((got - want) / count as f32).abs().max_element());
    }
    worst
}

#[test]
fn the_sh_lights_a_sphere_from_the_coded_directions() {
    // Nothing occludes a convex sphere, so its direct term is the
    // unoccluded E(n)/π from the SH, with SSDO as without.
    let gpu = gpu();
    let env = load_gl_cube("gpu-coded-light", 64, direction_colour);
    let mut report = Vec::new();
    for method in [Method::None, Method::Ssdo] {
        let settings = Settings {
            method,
            samples: 64,
            indirect: false,
            ..common::without_far_field()
        };
        let worst = worst_sphere_error(&gpu, &env, &settings, View::Direct);
        report.push(format!("{method:?} {worst:.4}"));
        // A mirrored cube is off by up to 0.2 here (n_z / 3, twice).
        assert!(worst < 0.01, "{method:?}: worst error {worst}");
    }
    println!(
        "direction-coded cube, sphere lit by the SH: {}",
        report.join(", ")
    );
}

#[test]
fn the_occluded_lookups_read_the_coded_directions() {
    // Occluded samples read the environment through the lookup (cube or
    // sample map) and take it away from E(n)/π. For the direction-coded
    // cube the SH radiance is the coded colour itself (a linear field), so
    // the `sh` lookup is the truth the cube and map lookups must match
    // on what occlusion takes away.
    let gpu = gpu();
    let env = load_gl_cube("gpu-coded-occluded", 64, direction_colour);
    let objects = vec![
        floor(Vec3::splat(0.8)),
        cuboid(
            Vec3::new(0.6, 2.0, 3.0),
            Vec3::new(-0.7, 1.0, 0.0),
            Vec3::splat(0.8),
        ),
        cuboid(
            Vec3::new(3.0, 2.0, 0.6),
            Vec3::new(0.0, 1.0, -1.2),
            Vec3::splat(0.8),
        ),
    ];
    let mut report = Vec::new();
    for eye in [Vec3::new(1.5, 1.6, 2.5), Vec3::new(2.5, 2.0, -3.0)] {
        let s = scene(
            objects.clone(),
            env.clone(),
            camera(eye, Vec3::new(-0.3, 0.5, -0.5)),
            vec![],
        );
        let direct = |method, lookup| {
            let settings = Settings {
                method,
                lookup,
                samples: 256,
                radius: 1.0,
                indirect: false,
                ..common::without_far_field()
            };
            render(&gpu, &s, &settings, 64, 48, View::Direct).view
        };
        let unoccluded = direct(Method::None, Lookup::Sh);
        let truth = direct(Method::Ssdo, Lookup::Sh);
        let taken: f32 = unoccluded
            .iter()
            .zip(&truth)
            .map(|(u, t)| (*u - *t).abs().element_sum())
            .sum();
        for lookup in [Lookup::Cube, Lookup::Map] {
            let got = direct(Method::Ssdo, lookup);
            let diff: f32 = got
                .iter()
                .zip(&truth)
                .map(|(g, t)| (*g - *t).abs().element_sum())
                .sum();
            let rel = diff / taken;
            report.push(format!("{lookup:?} {rel:.4}"));
            // The prefiltered level blurs by a few degrees; a mirrored cube
            // reads occluders' directions with z (or x) turned round.
            assert!(rel < 0.05, "{lookup:?}: {rel} of what occlusion takes");
        }
        let total: f32 = unoccluded.iter().map(|u| u.element_sum()).sum();
        assert!(
            taken > 0.05 * total,
            "occlusion takes only {}",
            taken / total
        );
    }
    println!(
        "direction-coded cube, occluded lookups against the SH, relative to what occlusion takes: {}",
        report.join(", ")
    );
}

#[test]
fn the_sample_map_holds_the_coded_directions() {
    // The octahedral map over view-space directions, rebuilt from the cube's
    // prefiltered level: at 256 samples that level is a few degrees wide.
    let gpu = gpu();
    let env = load_gl_cube("gpu-coded-map", 64, direction_colour);
    let settings = Settings {
        lookup: Lookup::Map,
        samples: 256,
        ..common::without_far_field()
    };
    let mut worst = 0.0f32;
    for eye in [Vec3::new(0.0, 0.4, 4.0), Vec3::new(3.0, -2.0, -2.0)] {
        let s = sphere_scene(&env, eye);
        let f = render(&gpu, &s, &settings, 16, 16, View::Direct);
        let world_from_view = f.camera.camera_to_world();
        let size = (f.sample_map.len() as f32).sqrt() as u32;
        for ty in 0..size {
            for tx in 0..size {
                // The texel centre back to a direction: the inverse of the
                // octahedral encoding, written out here.
                let e = glam::Vec2::new(
                    (tx as f32 + 0.5) / size as f32 * 2.0 - 1.0,
                    (ty as f32 + 0.5) / size as f32 * 2.0 - 1.0,
                );
                let mut v = Vec3::new(e.x, e.y, 1.0 - e.x.abs() - e.y.abs());
                if v.z < 0.0 {
                    let (sx, sy) = (e.x.signum(), e.y.signum());
                    v = Vec3::new((1.0 - v.y.abs()) * sx, (1.0 - v.x.abs()) * sy, v.z);
                }
                let d = world_from_view.transform_vector3(v.normalize());
                let t = f.sample_map[(ty * size + tx) as usize];
                let got = Vec3::new(t[0], t[1], t[2]);
                worst = worst.max((got - direction_colour(d)).abs().max_element());
            }
        }
    }
    println!("direction-coded cube, sample map: worst error {worst:.4}");
    assert!(worst < 0.03, "worst error {worst}");
}

#[test]
fn a_cube_and_the_panorama_of_the_same_sky_light_a_scene_alike() {
    let gpu = gpu();
    let cube = load_gl_cube("gpu-cube-vs-pano", 128, smooth_sky);
    let dir = ScratchDir::new("gpu-pano");
    let path = dir.path().join("sky.hdr");
    write_equirect_hdr(&path, 1024, 512, smooth_sky);
    let pano = test_environment(load_environment(&path).unwrap());
    // A floor, a box and a sphere: occlusion, every normal direction.
    let objects = vec![
        floor(Vec3::splat(0.7)),
        cuboid(
            Vec3::new(1.0, 1.2, 0.8),
            Vec3::new(-0.8, 0.6, 0.0),
            Vec3::splat(0.6),
        ),
        object(
            primitives::sphere(0.6, 64),
            Mat4::from_translation(Vec3::new(0.9, 0.6, 0.3)),
            Vec3::splat(0.8),
        ),
    ];
    let mut report = Vec::new();
    for (eye, look) in [
        (Vec3::new(0.5, 2.0, 4.0), Vec3::new(0.0, 0.5, 0.0)),
        (Vec3::new(-3.0, 1.5, -3.0), Vec3::new(0.0, 0.5, 0.0)),
    ] {
        for (method, lookup) in [
            (Method::Ssdo, Lookup::Cube),
            (Method::Ssdo, Lookup::Map),
            (Method::Ssao, Lookup::Sh),
        ] {
            let settings = Settings {
                method,
                lookup,
                samples: 64,
                ..common::without_far_field()
            };
            let frame = |env: &Environment| {
                let s = scene(objects.clone(), env.clone(), camera(eye, look), vec![]);
                render(&gpu, &s, &settings, 64, 48, View::Direct).view
            };
            let (a, b) = (frame(&cube), frame(&pano));
            let mean = |v: &[Vec3]| v.iter().map(|c| c.element_sum()).sum::<f32>();
            let diff: f32 = a
                .iter()
                .zip(&b)
                .map(|(x, y)| (*x - *y).abs().element_sum())
                .sum();
            let rel = diff / mean(&b);
            report.push(format!("{method:?}/{lookup:?} {rel:.4}"));
            assert!(
                rel < 0.01,
                "{method:?}, {lookup:?}: relative difference {rel}"
            );
        }
    }
    println!(
        "cube vs panorama, mean relative difference: {}",
        report.join(", ")
    );
}

#[test]
fn faces_over_the_largest_size_are_averaged_down_in_place() {
    // 1100² faces (over MAX_FACE_SIZE) go up as 550², each texel the mean of
    // a 2 x 2 square, every face where the OpenGL table puts it.
    use ssdo_render::env::EnvironmentGpu;
    use ssdo_render::readback;
    use ssdo_scene::HdrImage;
    let n = 1100u32;
    let faces: [HdrImage; 6] = std::array::from_fn(|f| {
        let pixels = (0..n * n)
            .map(|i| {
                let s = ((i % n) as f32 + 0.5) / n as f32;
                let t = ((i / n) as f32 + 0.5) / n as f32;
                direction_colour(gl_direction(f, s, t).normalize()).to_array()
            })
            .collect();
        HdrImage::new(n, n, pixels)
    });
    let env = test_environment(EnvironmentSource::CubeFaces(std::sync::Arc::new(faces)));
    let gpu = gpu();
    let cube = EnvironmentGpu::new(&gpu.device, &gpu.queue, &env);
    assert_eq!(cube.face_size, 550);
    let m = cube.face_size;
    let mut worst = 0.0f32;
    for face in 0..6u32 {
        let texels = readback::read_rgba16f_layer(&gpu, &cube.cube, 0, face);
        for y in (0..m).step_by(7) {
            for x in (0..m).step_by(7) {
                let s = (x as f32 + 0.5) / m as f32;
                let t = (y as f32 + 0.5) / m as f32;
                let want = direction_colour(gl_direction(face as usize, s, t).normalize());
                let got = texels[(y * m + x) as usize];
                worst = worst.max(
                    (Vec3::new(got[0], got[1], got[2]) - want)
                        .abs()
                        .max_element(),
                );
            }
        }
    }
    assert!(worst < 0.005, "worst texel error {worst}");
}
