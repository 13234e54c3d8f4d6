//! Helpers for the GPU tests: scenes built in code, one frame rendered on
//! the test adapter (lavapipe in CI), every target read back.
#![allow(dead_code)]

pub mod frame_edge;

use glam::{Mat4, Vec3, Vec4};
use ssdo_render::readback;
use ssdo_render::settings::FarBounce;
use ssdo_render::ssdo::cpu::{CpuGBuffer, CpuLayers};
use ssdo_render::uniforms::FrameUniforms;
use ssdo_render::{Gpu, Headless, Settings, Timing, View};
use ssdo_scene::mesh::{Material, Object};
use ssdo_scene::{Camera, Environment, Mesh, PointLight, Scene, primitives};

/// The settings most tests measure: the defaults without the far-field
/// shadows and bounce, and with the bounce's search to 4 r, its best
/// without them. A test's scene is small and its reference sees what
/// screen space can, so the far field's maps would cost time and change
/// nothing it asserts; the far field's own tests turn it on.
pub fn without_far_field() -> Settings {
    far_field_off(Settings::default())
}

/// [`Settings::for_scene`] with the far field off as in
/// [`without_far_field`].
pub fn without_far_field_for(scene: &Scene) -> Settings {
    far_field_off(Settings::for_scene(scene).unwrap_or_else(|e| panic!("{e}")))
}

fn far_field_off(s: Settings) -> Settings {
    Settings {
        env_shadows: 0,
        far_bounce: FarBounce::Off,
        bounce_reach: 4.0,
        ..s
    }
}

pub fn gpu() -> Gpu {
    Gpu::headless().unwrap_or_else(|e| panic!("{e}"))
}

pub fn object(mesh: Mesh, transform: Mat4, albedo: Vec3) -> Object {
    let (mesh, _) = mesh.transformed(transform).sanitized();
    Object {
        name: "test object".into(),
        mesh,
        material: Material {
            albedo,
            specular: 0.0,
            ..Material::default()
        },
    }
}

pub fn floor(albedo: Vec3) -> Object {
    object(primitives::plane(60.0, 60.0), Mat4::IDENTITY, albedo)
}

pub fn cuboid(size: Vec3, center: Vec3, albedo: Vec3) -> Object {
    object(
        primitives::cuboid(size),
        Mat4::from_translation(center),
        albedo,
    )
}

pub fn scene(
    objects: Vec<Object>,
    environment: Environment,
    camera: Camera,
    lights: Vec<PointLight>,
) -> Scene {
    Scene {
        name: "test".into(),
        camera,
        environment,
        lights,
        directional_lights: vec![],
        objects,
        parameters: vec![],
    }
}

pub fn camera(position: Vec3, look_at: Vec3) -> Camera {
    Camera {
        position,
        look_at,
        up: Vec3::Y,
        fov_y_deg: 45.0,
        near: 0.05,
    }
}

/// Everything one frame produced, read back: the displayed frame's pixels,
/// `width` x `height` (without the guard band, which only `gbuffer` holds).
pub struct Frame {
    pub width: u32,
    pub height: u32,
    pub uniforms: FrameUniforms,
    pub depth: Vec<f32>,
    pub normal: Vec<Vec3>,
    pub albedo: Vec<Vec4>,
    /// The senders' light (the lights' diffuse light and the environment
    /// sun's).
    pub light_diffuse: Vec<Vec3>,
    /// The `light` target: the lights' diffuse and specular light.
    pub light: Vec<Vec3>,
    /// The environment sun's shadowed diffuse light (env/sun.rs).
    pub env_sun: Vec<Vec3>,
    /// What the `direct` pass wrote: the light the pixel's occluders take
    /// (blur.wgsl).
    pub direct_occluded: Vec<Vec3>,
    /// The light before the blur: the pixel's unoccluded light less that.
    pub direct_raw: Vec<Vec3>,
    pub direct: Vec<Vec3>,
    pub indirect_raw: Vec<Vec3>,
    pub indirect: Vec<Vec3>,
    pub sky: Vec<Vec3>,
    /// The composite's linear output of the requested view.
    pub view: Vec<Vec3>,
    pub display: Vec<u8>,
    pub camera: Camera,
    /// The environment's sample map (RGBA, row-major).
    pub sample_map: Vec<[f32; 4]>,
    /// The layer targets, read back where `layers = 2`.
    pub layers: Option<LayerFrame>,
    /// What the CPU ports read: the rendered frame's G-buffer, bounce
    /// inputs and layers, guard band included.
    pub gbuffer: CpuGBuffer,
}

/// The layer targets of a `layers = 2` frame, read back.
pub struct LayerFrame {
    /// Layer 1's depth-buffer values as the layer-depth target holds them.
    pub depth1: Vec<f32>,
    /// Depth-buffer values of the back face closing layer 1's object.
    pub back_depth: Vec<f32>,
    /// Depth-buffer values of layer 2.
    pub depth2: Vec<f32>,
    /// Layer 1's normal code where a back face was found.
    pub normal_code: Vec<f32>,
    /// Layer 2 as the bounce reads its sender at each pixel: the texel of
    /// the pixel's 2 x 2 block where layer 2 is lit at half resolution.
    pub normal2: Vec<Vec3>,
    pub radiance2: Vec<Vec3>,
    /// Layer 2's normal as the layer-2 pass wrote it, at every pixel
    /// (meaningful where `depth2` holds a layer).
    pub surface_normal2: Vec<Vec3>,
}

pub fn render(
    gpu: &Gpu,
    scene: &Scene,
    settings: &Settings,
    width: u32,
    height: u32,
    view: View,
) -> Frame {
    let mut h = Headless::new(gpu, scene, settings, width, height).unwrap();
    h.render(gpu, &scene.camera, view, Timing::Off);
    let t = h.renderer.targets();
    let (rw, shown) = (t.width, t.display);
    let full_rgb = |tex: &wgpu::Texture| -> Vec<Vec3> {
        readback::read_float_texture(gpu, tex)
            .iter()
            .map(|p| Vec3::new(p[0], p[1], p[2]))
            .collect()
    };
    let rgb = |tex: &wgpu::Texture| shown.crop(&full_rgb(tex), rw);
    let full_depth = readback::read_depth(gpu, &t.gbuffer.depth.texture);
    let full_normal: Vec<Vec3> = readback::read_float_texture(gpu, &t.gbuffer.normal.texture)
        .iter()
        .map(|p| Vec3::new(p[0], p[1], p[2]))
        .collect();
    let full_layers = (settings.layers == 2).then(|| {
        let l = &t.layers;
        // r layer 1 (the depth again), g the back face, b layer 2.
        let depths = readback::read_float_texture(gpu, &l.depths.texture);
        // targets.rs SENDER2_FORMAT: the normal's code, then the radiance,
        // each pixel's from the texel the bounce reads for it.
        let sender_texels = readback::read_float_texture(gpu, &l.sender2.texture);
        let shift = settings.indirect_resolution.stride() / 2;
        let sender2: Vec<[f32; 4]> = (0..rw * t.height)
            .map(|i| {
                let (x, y) = ((i % rw) >> shift, (i / rw) >> shift);
                sender_texels[(y * rw + x) as usize]
            })
            .collect();
        let surface = readback::read_float_texture(gpu, &l.scratch.texture);
        LayerFrame {
            depth1: depths.iter().map(|p| p[0]).collect(),
            back_depth: depths.iter().map(|p| p[1]).collect(),
            depth2: depths.iter().map(|p| p[2]).collect(),
            normal_code: depths.iter().map(|p| p[3]).collect(),
            normal2: sender2
                .iter()
                .map(|s| ssdo_render::ssdo::cpu::decode_normal(s[0]))
                .collect(),
            radiance2: sender2
                .iter()
                .map(|s| Vec3::new(s[1], s[2], s[3]))
                .collect(),
            surface_normal2: surface
                .iter()
                .map(|s| ssdo_render::ssdo::cpu::decode_normal(s[0]))
                .collect(),
        }
    });
    let albedo: Vec<Vec4> =
        readback::read_texture_bytes(gpu, &t.gbuffer.albedo.texture, wgpu::TextureAspect::All)
            .chunks_exact(4)
            .map(|c| Vec4::new(c[0] as f32, c[1] as f32, c[2] as f32, c[3] as f32) / 255.0)
            .collect();
    let full_light_diffuse = full_rgb(&t.light_diffuse.texture);
    let full_direct = full_rgb(&t.direct.texture);
    // At half resolution the bounce's texels for the displayed pixels start
    // at half the display's corner; moved to the top-left as without a band.
    let stride = settings.indirect_resolution.stride();
    let raw_texels = ssdo_render::DisplayRect {
        x: shown.x / stride,
        y: shown.y / stride,
        ..shown
    };
    let gbuffer = CpuGBuffer {
        width: rw,
        height: t.height,
        display: shown,
        depth: full_depth.clone(),
        normal: full_normal.clone(),
        light_diffuse: full_light_diffuse.clone(),
        direct: full_direct.clone(),
        albedo: albedo.iter().map(|a| a.truncate()).collect(),
        layers: full_layers.as_ref().map(|l| CpuLayers {
            back_depth: l.back_depth.clone(),
            depth2: l.depth2.clone(),
            normal_code: l.normal_code.clone(),
            normal2: l.normal2.clone(),
            radiance2: l.radiance2.clone(),
        }),
        views: read_extra_views(gpu, &h.renderer, &scene.camera),
        irradiance_map: h.renderer.environment().irradiance_map.clone(),
        far_bounce: read_far_bounce(gpu, &h.renderer),
    };
    let crop_f32 = |v: &[f32]| shown.crop(v, rw);
    let crop_v3 = |v: &[Vec3]| shown.crop(v, rw);
    let uniforms = h.renderer.frame_uniforms(&scene.camera, view);
    let direct_occluded = rgb(&t.direct_raw.texture);
    Frame {
        width,
        height,
        uniforms,
        depth: crop_f32(&full_depth),
        normal: crop_v3(&full_normal),
        albedo: shown.crop(&albedo, rw),
        light_diffuse: crop_v3(&full_light_diffuse),
        light: rgb(&t.light.texture),
        env_sun: rgb(&t.env_sun.texture),
        direct_raw: direct_before_blur(
            &uniforms,
            &gbuffer,
            &crop_f32(&full_depth),
            &crop_v3(&full_normal),
            &direct_occluded,
        ),
        direct_occluded,
        direct: crop_v3(&full_direct),
        indirect_raw: raw_texels.crop(&full_rgb(&t.indirect_raw.texture), rw),
        indirect: rgb(&t.indirect.texture),
        sky: rgb(&t.sky.texture),
        view: h
            .read_hdr(gpu)
            .iter()
            .map(|p| Vec3::new(p[0], p[1], p[2]))
            .collect(),
        display: h.read_display(gpu),
        camera: scene.camera,
        sample_map: readback::read_float_texture(gpu, &h.renderer.sample_map().texture),
        layers: full_layers.map(|l| LayerFrame {
            depth1: crop_f32(&l.depth1),
            back_depth: crop_f32(&l.back_depth),
            depth2: crop_f32(&l.depth2),
            normal_code: crop_f32(&l.normal_code),
            normal2: crop_v3(&l.normal2),
            radiance2: crop_v3(&l.radiance2),
            surface_normal2: crop_v3(&l.surface_normal2),
        }),
        gbuffer,
    }
}

/// The far-field bounce's maps, read back for the CPU port (none when
/// off).
/// `direct` before its blur from the raw target, which holds what the
/// occluders take: each displayed pixel's unoccluded light less that (0 where
/// no surface is).
fn direct_before_blur(
    u: &FrameUniforms,
    g: &CpuGBuffer,
    depth: &[f32],
    normal: &[Vec3],
    occluded: &[Vec3],
) -> Vec<Vec3> {
    (0..depth.len())
        .map(|i| {
            if depth[i] == u.clear_depth {
                return Vec3::ZERO;
            }
            ssdo_render::ssdo::cpu::unoccluded_light(u, &g.irradiance_map, normal[i]) - occluded[i]
        })
        .collect()
}

pub fn read_far_bounce(
    gpu: &Gpu,
    renderer: &ssdo_render::Renderer,
) -> Option<ssdo_render::shadows::far_bounce::CpuFarBounce> {
    let maps = renderer.far_bounce();
    if !maps.on() {
        return None;
    }
    let (uniforms, depth, radiance) = maps.parts();
    Some(ssdo_render::shadows::far_bounce::CpuFarBounce {
        uniforms: Box::new(*uniforms),
        width: depth.width(),
        height: depth.height(),
        depth: readback::read_depth_layer(gpu, depth, 0),
        radiance: readback::read_rgba16f_layer(gpu, radiance, 0, 0)
            .iter()
            .map(|p| Vec3::new(p[0], p[1], p[2]))
            .collect(),
    })
}

/// The extra views of the last frame seen by `camera`, read back for the
/// CPU port (their uniforms as the renderer uploads them).
pub fn read_extra_views(
    gpu: &Gpu,
    renderer: &ssdo_render::Renderer,
    camera: &Camera,
) -> Vec<ssdo_render::ssdo::cpu::CpuView> {
    use ssdo_render::views::{cameras, extra};
    let v = renderer.extra_views();
    let cams = cameras::extra_cameras(camera, v.count as usize);
    let u = extra::view_uniforms(camera.view_matrix(), &cams, v.width, v.height);
    let rgb = |texture: &wgpu::Texture, k: u32| -> Vec<Vec3> {
        readback::read_rgba16f_layer(gpu, texture, 0, k)
            .iter()
            .map(|p| Vec3::new(p[0], p[1], p[2]))
            .collect()
    };
    (0..v.count)
        .map(|k| ssdo_render::ssdo::cpu::CpuView {
            uniforms: u[k as usize],
            width: v.width,
            height: v.height,
            depth: readback::read_depth_layer(gpu, &v.depth.texture, k),
            normal: rgb(&v.normal.texture, k),
            radiance: rgb(&v.radiance.texture, k),
        })
        .collect()
}

impl Frame {
    pub fn index(&self, x: u32, y: u32) -> usize {
        (y * self.width + x) as usize
    }

    pub fn has_geometry(&self, i: usize) -> bool {
        self.depth[i] != self.uniforms.clear_depth
    }

    /// World-space position of the surface at pixel i (reconstructed from
    /// depth as the shaders do).
    pub fn world_position(&self, i: usize) -> Vec3 {
        let (x, y) = (i as u32 % self.width, i as u32 / self.width);
        let (o, d) = self.camera.primary_ray(x, y, self.width, self.height);
        let z = self.uniforms.depth_b / (self.depth[i] + self.uniforms.depth_a);
        let forward = (self.camera.look_at - self.camera.position).normalize();
        o + d * (z / d.dot(forward))
    }

    /// World-space normal at pixel i.
    pub fn world_normal(&self, i: usize) -> Vec3 {
        self.camera
            .camera_to_world()
            .transform_vector3(self.normal[i])
    }

    /// What the CPU ports read (the rendered frame, guard band included).
    pub fn cpu_gbuffer(&self) -> CpuGBuffer {
        self.gbuffer.clone()
    }

    /// Indices of pixels whose world position satisfies `keep`.
    pub fn pixels_where(&self, keep: impl Fn(usize, Vec3) -> bool) -> Vec<usize> {
        (0..self.depth.len())
            .filter(|&i| self.has_geometry(i) && keep(i, self.world_position(i)))
            .collect()
    }
}

/// The mean red `indirect` of the reference over about `count` of
/// `pixels` (indices into a frame `width` pixels wide), spread evenly over
/// them: a few hundred reference pixels cost what a whole frame does.
pub fn reference_indirect_mean(
    tracer: &ssdo_reference::Tracer,
    s: &Scene,
    rs: &ssdo_reference::ReferenceSettings,
    width: u32,
    pixels: &[usize],
    count: usize,
) -> f32 {
    let step = pixels.len().div_ceil(count).max(1);
    mean(pixels.iter().step_by(step).map(|&i| {
        let (x, y) = (i as u32 % width, i as u32 / width);
        ssdo_reference::shade_pixel(tracer, s, rs, x, y)
            .unwrap()
            .indirect
            .x
    }))
}

pub fn mean(values: impl IntoIterator<Item = f32>) -> f32 {
    let (mut s, mut n) = (0.0f64, 0usize);
    for v in values {
        s += v as f64;
        n += 1;
    }
    assert!(n > 0, "no pixels selected");
    (s / n as f64) as f32
}

pub fn luminance(c: Vec3) -> f32 {
    0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z
}

/// The share of pixels where the GPU and the CPU port agree within 1e-3
/// (relative, with a floor of 5 % of the mean), and the mean error relative
/// to the mean.
pub fn relative_agreement(gpu_values: &[Vec3], cpu_values: &[Vec3]) -> (f32, f32) {
    let scale = mean(cpu_values.iter().map(|c| c.max_element())).max(1e-6);
    let mut within = 0usize;
    let mut total_err = 0.0f64;
    for (g, c) in gpu_values.iter().zip(cpu_values) {
        let err = (*g - *c).abs().max_element();
        total_err += err as f64;
        if err <= 1e-3 * c.max_element().max(0.05 * scale) {
            within += 1;
        }
    }
    let mean_rel = (total_err / gpu_values.len() as f64) as f32 / scale;
    (within as f32 / gpu_values.len() as f32, mean_rel)
}

/// The texels of the top-left `stride`-th of a `width` x `height` image (the
/// half-resolution bounce's part of indirect-raw).
pub fn sampled_area(values: &[Vec3], width: u32, height: u32, stride: u32) -> Vec<Vec3> {
    let (w, h) = (width.div_ceil(stride), height.div_ceil(stride));
    (0..h)
        .flat_map(|y| (0..w).map(move |x| values[(y * width + x) as usize]))
        .collect()
}

/// A 256 x 128 panorama whose radiance in direction d is `radiance(d)`
/// (grey), each texel taken at its centre: environments given in closed
/// form, independent of the cube-map code under test.
pub fn panorama(description: &str, radiance: impl Fn(Vec3) -> f32) -> Environment {
    let (w, h) = (256, 128);
    let pixels = (0..w * h)
        .map(|i| {
            let uv = glam::Vec2::new(
                ((i % w) as f32 + 0.5) / w as f32,
                ((i / w) as f32 + 0.5) / h as f32,
            );
            [radiance(ssdo_scene::environment::equirect_to_dir(uv)); 3]
        })
        .collect();
    Environment {
        source: ssdo_scene::EnvironmentSource::Equirect(std::sync::Arc::new(
            ssdo_scene::HdrImage::new(w, h, pixels),
        )),
        sky: None,
        intensity: 1.0,
        description: description.into(),
    }
}

/// Radiance `bright` towards +X, `dark` towards -X.
pub fn half_bright(bright: f32, dark: f32) -> Environment {
    panorama(
        "bright towards +X",
        |d| if d.x > 0.0 { bright } else { dark },
    )
}

/// An environment bright only towards +X: 0.05 + 2 max(0, x)².
pub fn bright_towards_x() -> Environment {
    panorama("bright towards +X", |d| 0.05 + 2.0 * d.x.max(0.0).powi(2))
}
