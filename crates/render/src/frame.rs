//! The frame: every GPU resource of a scene at one size, and
//! [`Renderer::record_frame`], which records the pass table of docs/design.md section 1.

use glam::Vec3;
use ssdo_scene::{Camera, Environment, Scene};

use crate::blur::{BlurBindings, BlurGeometry, BlurPass, HalfBindings, Signal};
use crate::composite::CompositePass;
use crate::device::Gpu;
use crate::env::EnvironmentGpu;
use crate::env::sample_map::SampleMap;
use crate::env::sun::{self as env_sun, TakenSun};
use crate::gbuffer::GeometryPass;
use crate::layers::{Layer2Light, LayerBinds, LayerPasses};
use crate::lighting::LightingPass;
use crate::recorder::{PassTime, Recorder, Timing};
use crate::scene_gpu::{self, SceneGpu};
use crate::settings::{Lookup, Method, Resolution, Settings, View, ViewPasses};
use crate::shadows::far_bounce::{FarBounceMaps, FarBouncePass};
use crate::shadows::far_field::{FarFieldApplyPass, FarFieldDirection, FarFieldPass};
use crate::shadows::sun_shadow::SunShadowPass;
use crate::shadows::{ShadowMaps, ShadowPass, ShadowScene};
use crate::shared::{self, FrameBindings};
use crate::sky::SkyPass;
use crate::ssao::{SsaoBindings, SsaoPasses};
use crate::ssdo::{SsdoBindings, SsdoInputs, SsdoPasses};
use crate::targets::{FrameTargets, LayerTargets};
use crate::temporal::{FrameCamera, TemporalHistory, TemporalPass, TemporalViews};
use crate::uniforms::{self, FrameInputs, FrameUniforms};
use crate::vb::VbPasses;
use crate::views::extra::ExtraViews;
use crate::views::geometry::GeometryViewsPass;
use crate::views::{DisplayRect, FrameExtent};

/// Why a frame cannot be set up.
#[derive(Debug, Clone, PartialEq)]
pub enum FrameError {
    Size { width: u32, height: u32, max: u32 },
}

impl std::fmt::Display for FrameError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FrameError::Size { width, height, max } => write!(
                f,
                "image size {width}x{height} is not possible: width and height must be between 1 and {max} on this adapter"
            ),
        }
    }
}

impl std::error::Error for FrameError {}

/// Checks a frame size against the adapter's limits.
pub fn check_size(device: &wgpu::Device, width: u32, height: u32) -> Result<(), FrameError> {
    let max = device.limits().max_texture_dimension_2d;
    if width == 0 || height == 0 || width > max || height > max {
        return Err(FrameError::Size { width, height, max });
    }
    Ok(())
}

/// The rendered frame of a `width` x `height` display (checked against
/// the adapter's limits) under `settings`' guard band, the band narrowed
/// where the adapter's textures cannot hold it (displays wider or taller
/// than half the largest texture).
pub fn frame_extent(
    device: &wgpu::Device,
    width: u32,
    height: u32,
    settings: &Settings,
) -> Result<FrameExtent, FrameError> {
    check_size(device, width, height)?;
    let max = device.limits().max_texture_dimension_2d;
    Ok(FrameExtent::new(width, height, settings.guard_band).within(max))
}

/// Per-size bind groups of the passes.
struct PassBindings {
    /// What the layer passes read.
    layers: LayerBinds,
    lighting: wgpu::BindGroup,
    sun_shadow: wgpu::BindGroup,
    far_field: wgpu::BindGroup,
    /// The factor's blur over the tile of sets, in place through the blur's
    /// scratch target.
    far_field_blur: BlurBindings,
    /// What `direct` × F reads (the factor).
    far_field_apply: wgpu::BindGroup,
    estimators: EstimatorBindings,
    sky: wgpu::BindGroup,
    composite: wgpu::BindGroup,
}

pub struct Renderer {
    frame_layout: wgpu::BindGroupLayout,
    material_layout: wgpu::BindGroupLayout,
    geometry: GeometryPass,
    layers: LayerPasses,
    lighting: LightingPass,
    ssdo: SsdoPasses,
    ssao_passes: SsaoPasses,
    vb: VbPasses,
    blur: BlurPass,
    sky: SkyPass,
    composite: CompositePass,
    shadow_pass: ShadowPass,
    shadow_maps: ShadowMaps,
    /// The far-field bounce's maps (`far_bounce`), drawn with the shadow
    /// maps.
    far_bounce_pass: FarBouncePass,
    far_bounce: FarBounceMaps,
    far_field_pass: FarFieldPass,
    /// The environment sun's shadow at half resolution (`sun = auto`).
    sun_shadow_pass: SunShadowPass,
    /// The far-field shadows' directions (`env_shadows` × `env_shadow_sets`
    /// of them at most, drawn from the uploaded environment).
    far_field: Vec<FarFieldDirection>,
    scene: SceneGpu,
    env: EnvironmentGpu,
    sample_map: SampleMap,
    frame: FrameBindings,
    targets: FrameTargets,
    binds: PassBindings,
    /// The extra views' G-buffers (`extra_views`, docs/design.md 9.3).
    extra_views: ExtraViews,
    geometry_views: GeometryViewsPass,
    temporal: TemporalPass,
    history: TemporalHistory,
    settings: Settings,
    lights: Vec<ssdo_scene::PointLight>,
    directional_lights: Vec<ssdo_scene::DirectionalLight>,
    bounds: ssdo_scene::Aabb,
    /// The environment as given (`env` may hold its residual); `None` after
    /// [`Renderer::set_environment_gpu`], which uploads one as it is.
    environment: Option<Environment>,
    /// The sun taken out of `environment`, as a shadowed light (`sun =
    /// auto`) or as environment light (`sun = screen`; env/sun.rs).
    sun: TakenSun,
    /// The sun the shadow maps were last made with.
    maps_env_sun: Option<ssdo_scene::DirectionalLight>,
    /// The adapter is a CPU rasteriser (resolves `Lookup::Auto`).
    cpu_adapter: bool,
}

impl Renderer {
    /// Uploads `scene` and builds every pass for `width` x `height` frames
    /// displayed in `display_format`.
    pub fn new(
        gpu: &Gpu,
        scene: &Scene,
        settings: &Settings,
        width: u32,
        height: u32,
        display_format: wgpu::TextureFormat,
    ) -> Result<Renderer, FrameError> {
        let device = &gpu.device;
        let extent = frame_extent(device, width, height, settings)?;
        let frame_layout = shared::frame_layout(device);
        let material_layout = scene_gpu::material_layout(device);
        let (uploaded, taken_sun) = env_sun::split(&scene.environment, settings.sun);
        let env_sun = taken_sun.mapped;
        let env = EnvironmentGpu::new(device, &gpu.queue, &uploaded);
        drop(uploaded);
        let (sample_map, frame) = shared::frame_group(
            device,
            &gpu.queue,
            &frame_layout,
            &env,
            settings.samples,
            &scene.lights,
        );
        let targets = FrameTargets::new(device, &extent, settings.layers >= 2);
        let shadow_pass = ShadowPass::new(device);
        let suns = with_env_sun(&scene.directional_lights, env_sun);
        let far_field = env.far_field.directions(settings.far_field_maps());
        let shadow_maps = ShadowMaps::new(
            device,
            &shadow_pass,
            &ShadowScene {
                suns: &suns,
                env: &far_field,
                ..ShadowScene::of(scene)
            },
            settings,
        );
        let far_field_pass =
            FarFieldPass::new(device, &frame_layout, &shadow_pass.far_field_layout);
        let sun_shadow_pass = SunShadowPass::new(device, &frame_layout, &shadow_pass.lookup_layout);
        let lighting = LightingPass::new(
            device,
            &frame_layout,
            &shadow_pass.lookup_layout,
            shadow_maps.variant(settings, env_sun.is_some()),
        );
        let far_bounce_pass = FarBouncePass::new(
            device,
            &frame_layout,
            &material_layout,
            &shadow_pass.lookup_layout,
        );
        let far_bounce = FarBounceMaps::new(
            device,
            &far_bounce_pass,
            &shadow_maps,
            &scene.bounds(),
            settings,
        );
        let ssdo = SsdoPasses::new(device, &frame_layout, &far_bounce_pass.lookup_layout);
        let ssao_passes = SsaoPasses::new(device, &frame_layout);
        let vb = VbPasses::new(device, &frame_layout, &far_bounce_pass.lookup_layout);
        let blur = BlurPass::new(device, &frame_layout);
        let sky = SkyPass::new(device, &frame_layout);
        let composite = CompositePass::new(device, &frame_layout, display_format);
        let temporal = TemporalPass::new(device, &frame_layout);
        let history = bind_history(device, &targets, &temporal);
        let layers = LayerPasses::new(
            device,
            &frame_layout,
            &material_layout,
            &shadow_pass.lookup_layout,
            &shadow_pass.far_field_layout,
        );
        let extra_views = new_extra_views(device, &extent, settings);
        let geometry_views = GeometryViewsPass::new(
            device,
            &frame_layout,
            &material_layout,
            &shadow_pass.lookup_layout,
        );
        let binds = bind_passes(
            device,
            &targets,
            &extra_views,
            &layers,
            &lighting,
            &sun_shadow_pass,
            &far_field_pass,
            &ssdo,
            &ssao_passes,
            &vb,
            &blur,
            &sky,
            &composite,
        );
        Ok(Renderer {
            geometry: GeometryPass::new(device, &frame_layout, &material_layout),
            layers,
            scene: SceneGpu::new(device, &gpu.queue, &material_layout, scene),
            lighting,
            ssdo,
            ssao_passes,
            vb,
            blur,
            sky,
            composite,
            shadow_pass,
            shadow_maps,
            far_bounce_pass,
            far_bounce,
            far_field_pass,
            sun_shadow_pass,
            far_field,
            env,
            sample_map,
            frame,
            targets,
            binds,
            extra_views,
            geometry_views,
            temporal,
            history,
            settings: *settings,
            lights: scene.lights.clone(),
            directional_lights: scene.directional_lights.clone(),
            bounds: scene.bounds(),
            environment: Some(scene.environment.clone()),
            sun: taken_sun,
            maps_env_sun: env_sun,
            cpu_adapter: gpu.is_cpu(),
            frame_layout,
            material_layout,
        })
    }

    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    pub fn targets(&self) -> &FrameTargets {
        &self.targets
    }

    pub fn environment(&self) -> &EnvironmentGpu {
        &self.env
    }

    /// Changes parameters; the sample sets are rebuilt when N changes, the
    /// layer targets when `layers` turns them on or off, every target when
    /// `guard_band` changes the rendered frame, the shadow maps when a
    /// shadow setting does. The temporal history resets when a setting
    /// other than `frame`, `exposure` or `temporal_blend` changes.
    pub fn set_settings(&mut self, gpu: &Gpu, settings: &Settings) {
        let display = self.targets.display;
        let max = gpu.device.limits().max_texture_dimension_2d;
        let extent =
            FrameExtent::new(display.width, display.height, settings.guard_band).within(max);
        let rebuild = settings.samples != self.settings.samples;
        let relayer = (settings.layers >= 2) != (self.settings.layers >= 2);
        let shadows = |s: &Settings| {
            (
                s.shadows,
                s.shadow_resolution,
                s.shadow_bias,
                s.contact_shadows,
                s.contact_length * s.radius,
                s.env_shadows,
                s.env_shadow_sets,
                s.env_shadow_resolution,
                s.far_bounce,
                s.far_bounce_resolution,
            )
        };
        // What the far-field bounce's senders are lit with besides the
        // shadow maps: the intensities, and r, from which their far-field
        // factor looks.
        let sender_light = |s: &Settings| (s.environment_intensity, s.light_intensity, s.radius);
        // A new `sun`: the environment split again (or not) and uploaded.
        let resplit = match &self.environment {
            Some(env) if settings.sun != self.settings.sun => {
                let (uploaded, sun) = env_sun::split(env, settings.sun);
                self.sun = sun;
                Some(EnvironmentGpu::new(&gpu.device, &gpu.queue, &uploaded))
            }
            _ => None,
        };
        if let Some(env) = &resplit {
            self.far_field = env.far_field.directions(settings.far_field_maps());
        } else if settings.far_field_maps() != self.settings.far_field_maps() {
            self.far_field = self.env.far_field.directions(settings.far_field_maps());
        }
        if shadows(settings) != shadows(&self.settings) || resplit.is_some() {
            self.rebuild_shadow_maps(gpu, settings);
        } else if sender_light(settings) != sender_light(&self.settings) {
            self.far_bounce.invalidate();
        }
        self.settings = *settings;
        self.select_lighting(gpu);
        if let Some(env) = resplit {
            self.env = env;
            self.rebuild_frame_bindings(gpu);
            self.history.reset();
        }
        if rebuild {
            self.rebuild_frame_bindings(gpu);
        }
        if extent != self.targets.extent() {
            self.retarget(gpu, &extent);
        } else if !self.extra_views_fit() {
            self.extra_views = new_extra_views(&gpu.device, &extent, settings);
            self.rebind(gpu);
        } else if relayer {
            let device = &gpu.device;
            let t = &mut self.targets;
            t.layers = LayerTargets::new(device, t.width, t.height, settings.layers >= 2);
            self.rebind(gpu);
        }
    }

    /// New shadow maps for the current lights (the environment's sun last).
    fn rebuild_shadow_maps(&mut self, gpu: &Gpu, settings: &Settings) {
        self.maps_env_sun = self.sun.mapped;
        let suns = with_env_sun(&self.directional_lights, self.sun.mapped);
        self.shadow_maps = ShadowMaps::new(
            &gpu.device,
            &self.shadow_pass,
            &ShadowScene {
                points: &self.lights,
                suns: &suns,
                env: &self.far_field,
                bounds: self.bounds,
            },
            settings,
        );
        self.far_bounce = FarBounceMaps::new(
            &gpu.device,
            &self.far_bounce_pass,
            &self.shadow_maps,
            &self.bounds,
            settings,
        );
    }

    /// Rebuilds the per-size bind groups for the current targets.
    fn rebind(&mut self, gpu: &Gpu) {
        self.binds = bind_passes(
            &gpu.device,
            &self.targets,
            &self.extra_views,
            &self.layers,
            &self.lighting,
            &self.sun_shadow_pass,
            &self.far_field_pass,
            &self.ssdo,
            &self.ssao_passes,
            &self.vb,
            &self.blur,
            &self.sky,
            &self.composite,
        );
    }

    /// Replaces the environment (cube map, mips, sample map and SH), its
    /// sun taken out as `sun` says.
    pub fn set_environment(&mut self, gpu: &Gpu, env: &Environment) {
        let (uploaded, sun) = env_sun::split(env, self.settings.sun);
        let gpu_env = EnvironmentGpu::new(&gpu.device, &gpu.queue, &uploaded);
        drop(uploaded);
        self.environment = Some(env.clone());
        self.sun = sun;
        self.replace_environment_gpu(gpu, gpu_env);
    }

    /// Replaces the environment with one already on the GPU (made on
    /// another thread, say, so that a window stays responsive meanwhile),
    /// as it is: no sun is taken out of it.
    pub fn set_environment_gpu(&mut self, gpu: &Gpu, env: EnvironmentGpu) {
        self.environment = None;
        self.sun = TakenSun::default();
        self.replace_environment_gpu(gpu, env);
    }

    /// Uploads `env` and redraws the shadow maps when the sun or the
    /// far-field directions it brings differ from the current ones.
    fn replace_environment_gpu(&mut self, gpu: &Gpu, env: EnvironmentGpu) {
        let far_field = env.far_field.directions(self.settings.far_field_maps());
        if far_field != self.far_field || self.sun.mapped != self.maps_env_sun {
            self.far_field = far_field;
            let settings = self.settings;
            self.rebuild_shadow_maps(gpu, &settings);
            self.select_lighting(gpu);
        }
        // The far-field bounce's senders are lit by the environment.
        self.far_bounce.invalidate();
        self.env = env;
        self.rebuild_frame_bindings(gpu);
        self.history.reset();
    }

    /// Forgets the temporal history: the next frame is its own result. For
    /// changes the renderer cannot see (it resets itself on a new scene,
    /// environment, size or setting, never on camera motion).
    pub fn reset_history(&mut self) {
        self.history.reset();
    }

    /// The environment's sample map for the current N.
    pub fn sample_map(&self) -> &SampleMap {
        &self.sample_map
    }

    /// Replaces the scene's geometry, lights and environment.
    pub fn set_scene(&mut self, gpu: &Gpu, scene: &Scene) {
        self.scene = SceneGpu::new(&gpu.device, &gpu.queue, &self.material_layout, scene);
        self.lights = scene.lights.clone();
        self.directional_lights = scene.directional_lights.clone();
        self.bounds = scene.bounds();
        self.sun = env_sun::split(&scene.environment, self.settings.sun).1;
        let settings = self.settings;
        self.rebuild_shadow_maps(gpu, &settings);
        self.select_lighting(gpu);
        self.set_environment(gpu, &scene.environment);
    }

    /// Replaces the scene's lights alone (the viewer's light edits): the
    /// geometry stays on the GPU, and the shadow maps are drawn again (next
    /// frame) only when a light differs from the current ones.
    pub fn set_lights(
        &mut self,
        gpu: &Gpu,
        points: &[ssdo_scene::PointLight],
        directionals: &[ssdo_scene::DirectionalLight],
    ) {
        if points == self.lights.as_slice() && directionals == self.directional_lights.as_slice() {
            return;
        }
        let resized = points.len() != self.lights.len();
        self.lights = points.to_vec();
        self.directional_lights = directionals.to_vec();
        if resized {
            // The light buffer of group 0 is sized for the lights.
            self.rebuild_frame_bindings(gpu);
        }
        let settings = self.settings;
        self.rebuild_shadow_maps(gpu, &settings);
        self.select_lighting(gpu);
    }

    /// Whether the next frame draws the shadow maps again (`shadow-maps`):
    /// after a change of lights, geometry or shadow settings only.
    pub fn shadow_maps_stale(&self) -> bool {
        self.shadow_maps.is_stale()
    }

    /// Rebuilds what depends on N and the environment: the sample sets, the
    /// sample map and group 0.
    fn rebuild_frame_bindings(&mut self, gpu: &Gpu) {
        (self.sample_map, self.frame) = shared::frame_group(
            &gpu.device,
            &gpu.queue,
            &self.frame_layout,
            &self.env,
            self.settings.samples,
            &self.lights,
        );
    }

    /// Resizes every target for a `width` x `height` display.
    pub fn resize(&mut self, gpu: &Gpu, width: u32, height: u32) -> Result<(), FrameError> {
        let extent = frame_extent(&gpu.device, width, height, &self.settings)?;
        if extent != self.targets.extent() {
            self.retarget(gpu, &extent);
        }
        Ok(())
    }

    /// New targets for the rendered frame `extent`, and what binds them.
    fn retarget(&mut self, gpu: &Gpu, extent: &FrameExtent) {
        self.targets = FrameTargets::new(&gpu.device, extent, self.settings.layers >= 2);
        if !self.extra_views_fit() {
            self.extra_views = new_extra_views(&gpu.device, extent, &self.settings);
        }
        self.history = bind_history(&gpu.device, &self.targets, &self.temporal);
        self.rebind(gpu);
    }

    /// Whether the extra views' targets serve the settings and display.
    fn extra_views_fit(&self) -> bool {
        let d = self.targets.display;
        let s = &self.settings;
        self.extra_views
            .fits(s.extra_views, d.width, d.height, s.extra_view_scale)
    }

    /// The far-field bounce's maps (`far_bounce`).
    pub fn far_bounce(&self) -> &FarBounceMaps {
        &self.far_bounce
    }

    /// The extra views' G-buffers and cameras (`extra_views`).
    pub fn extra_views(&self) -> &ExtraViews {
        &self.extra_views
    }

    /// The displayed frame's size, pixels.
    pub fn display_size(&self) -> (u32, u32) {
        (self.targets.display.width, self.targets.display.height)
    }

    /// The projection the frame is rendered with for `camera`: its own for
    /// the displayed frame, widened over the guard band.
    pub fn projection(&self, camera: &Camera) -> glam::Mat4 {
        let (w, h) = self.display_size();
        self.targets
            .extent()
            .widen(camera.projection(w as f32 / h as f32))
    }

    /// Renders one frame seen by `camera` into `display` (a texture of the
    /// display format and the frame's size) and, with `hdr`, the linear view
    /// into `targets().hdr`. Returns the pass times when timing.
    pub fn render(
        &mut self,
        gpu: &Gpu,
        camera: &Camera,
        view: View,
        display: &wgpu::TextureView,
        hdr: bool,
        timing: Timing,
    ) -> Vec<PassTime> {
        self.upload_frame_uniforms(gpu, camera, view);
        self.extra_views.update(&gpu.queue, camera);
        let s = &self.settings;
        self.frame.use_frame(&gpu.queue, s.samples, s.frame);
        if s.temporal {
            let seen = FrameCamera::new(camera.view_matrix(), self.projection(camera));
            self.history.begin_frame(&gpu.queue, &seen, s);
        } else {
            self.history.reset();
        }
        let mut rec = Recorder::new(&gpu.device, &gpu.queue, timing);
        let hdr_view = hdr.then_some(&self.targets.hdr.view);
        self.record_frame(&mut rec, view, display, hdr_view);
        rec.finish()
    }

    fn upload_frame_uniforms(&self, gpu: &Gpu, camera: &Camera, view: View) {
        let u = self.frame_uniforms(camera, view);
        gpu.queue
            .write_buffer(&self.frame.uniforms, 0, bytemuck::bytes_of(&u));
        self.sample_map
            .update(&gpu.queue, glam::Mat3::from_mat4(camera.camera_to_world()));
        if !self.lights.is_empty() {
            let lights = uniforms::lights_in_view(&self.lights, camera.view_matrix());
            gpu.queue
                .write_buffer(&self.frame.lights, 0, bytemuck::cast_slice(&lights));
        }
    }

    fn estimator_rows(&self) -> EstimatorRows<'_> {
        EstimatorRows {
            sample_map: &self.sample_map,
            ssdo: &self.ssdo,
            ssao: &self.ssao_passes,
            vb: &self.vb,
            blur: &self.blur,
            far_bounce: self
                .far_bounce
                .on()
                .then_some(&self.far_bounce.lookup_group),
            far_field: self.far_field_on().then_some(FarFieldApply {
                pass: &self.far_field_pass.apply,
                bind: &self.binds.far_field_apply,
                direct: &self.targets.direct.view,
            }),
        }
    }

    /// Whether the frame runs a bounce (rows 5 and 6), whose senders read
    /// `light` and `direct` in the guard band too.
    fn bounce_runs(&self) -> bool {
        let s = &self.settings;
        s.indirect && matches!(s.method, Method::Ssdo | Method::Vb)
    }

    /// How occluded directions read the environment on this adapter.
    pub fn lookup(&self) -> Lookup {
        self.settings.lookup.resolve(self.cpu_adapter)
    }

    /// The uniforms a frame seen by `camera` gets (for CPU ports of passes).
    pub fn frame_uniforms(&self, camera: &Camera, view: View) -> FrameUniforms {
        let view_matrix = camera.view_matrix();
        let max_depth = bounds_corners(&self.bounds)
            .map(|c| -view_matrix.transform_point3(c).z)
            .into_iter()
            .fold(camera.near, f32::max);
        let mut u = FrameUniforms::new(&FrameInputs {
            view_from_world: view_matrix,
            clip_from_view: self.projection(camera),
            clear_depth: uniforms::CLEAR_DEPTH,
            width: self.targets.width,
            height: self.targets.height,
            display: self.targets.display,
            settings: &self.settings,
            view,
            irradiance: &self.env.irradiance,
            env_face_size: self.env.face_size,
            env_mip_levels: self.env.mip_levels,
            light_count: self.lights.len() as u32,
            max_depth,
            manual_srgb: !self.composite.display_format.is_srgb(),
        });
        env_sun::write_uniforms(&mut u, self.sun);
        u.set_far_field(self.far_field_on(), &self.settings);
        u.sender2_stride = self.sender2_stride();
        u
    }

    /// The lighting pass's variant for the current settings, shadow maps
    /// and environment sun (compiled once per variant).
    fn select_lighting(&mut self, gpu: &Gpu) {
        let variant = self
            .shadow_maps
            .variant(&self.settings, self.sun.mapped.is_some());
        self.lighting.select(&gpu.device, variant);
    }

    /// Full-resolution pixels per texel of layer 2's sender: layer 2 is
    /// lit at the bounce's resolution, for the bounce alone reads it.
    fn sender2_stride(&self) -> u32 {
        self.settings.indirect_resolution.stride()
    }

    /// Whether the frame runs the `env-shadows` pass: `env_shadows` > 0 and
    /// the environment has light to draw directions from.
    fn far_field_on(&self) -> bool {
        self.shadow_maps.env_count() > 0
    }

    /// The far-field shadows' directions in use, every set's (set k mod
    /// `env_shadow_sets` for direction k).
    pub fn far_field_directions(&self) -> &[FarFieldDirection] {
        &self.far_field
    }

    /// The sun taken out of the environment, if any (`sun = auto`).
    pub fn environment_sun(&self) -> Option<&ssdo_scene::DirectionalLight> {
        self.sun.mapped.as_ref()
    }

    /// The pass table of docs/design.md section 1, in order.
    fn record_frame(
        &self,
        rec: &mut Recorder,
        view: View,
        display: &wgpu::TextureView,
        hdr: Option<&wgpu::TextureView>,
    ) {
        let (f, b, s, t) = (
            &self.frame.bind_group,
            &self.binds,
            &self.settings,
            &self.targets,
        );

        // 1 geometry: meshes → depth, normal, albedo (and the object ids)
        let two_layers = s.layers >= 2;
        let layers = two_layers.then_some(&t.layers);
        self.geometry
            .record(rec, f, &self.scene, &t.gbuffer, layers);
        // The shadow maps, drawn again only when the lights or the geometry
        // changed: layer 2's light and pass 2 read them.
        self.shadow_maps
            .record_if_stale(rec, &self.shadow_pass, &self.scene);
        let shadow_lookups = &self.shadow_maps.lookup_group;
        // 1d far-bounce-maps, drawn again only with the shadow maps (and
        // when what their senders' light reads changes: the environment,
        // the intensities, r): meshes, lights, shadow maps → each cell's
        // depth and radiance
        self.far_bounce
            .record_if_stale(rec, &self.far_bounce_pass, f, shadow_lookups, &self.scene);
        // 1c geometry-views: meshes, lights → each extra view's depth,
        // normal and radiance (every frame: the views follow the camera)
        self.geometry_views
            .record(rec, f, shadow_lookups, &self.scene, &self.extra_views);
        // 1b with two layers: the back faces and layer 2 behind layer 1,
        // and layer 2's light at the bounce's resolution
        if two_layers {
            let light = Layer2Light {
                shadow_lookups,
                far_field_maps: &self.shadow_maps.far_field_group,
                far_field: self.far_field_on(),
                stride: self.sender2_stride(),
            };
            self.layers
                .record(rec, f, &b.layers, &light, &self.scene, &t.layers);
        }
        // 2b env-shadows: G-buffer, the far-field directions' maps → the
        // far-field factor F, which multiplies `direct` after its blur and
        // the guard band's stand-in for it in pass 2. The band's F is read
        // only by the bounce's senders there, so without a bounce the pass
        // shades the displayed pixels alone. Each pixel reads its own set
        // of directions; with more than one set a blur averages them.
        if self.far_field_on() {
            let area = (!self.bounce_runs()).then_some(t.display);
            self.far_field_pass.record(
                rec,
                f,
                &b.far_field,
                &self.shadow_maps.far_field_group,
                &t.far_field.view,
                area,
            );
            if s.env_shadow_sets.count() > 1 {
                self.blur
                    .record_unmodulated(rec, "env-shadows", f, &b.far_field_blur, t.display);
            }
        }
        // 2a sun-shadow with the environment's sun: G-buffer, its shadow
        // map → its visibility at half resolution
        if self.sun.mapped.is_some() {
            self.sun_shadow_pass
                .record(rec, f, &b.sun_shadow, shadow_lookups, &t.sun_shadow.view);
        }
        // 2 lighting: G-buffer, lights, shadow maps, the sun's visibility
        // (and F in the band) → light, the senders' light, the sun's light
        self.lighting.record(rec, f, &b.lighting, shadow_lookups, t);
        // 3-6 SSDO direct and indirect, each blurred (or their SSAO /
        // unoccluded replacement) → direct, indirect
        let bounce = self.estimator_rows().record(
            rec,
            f,
            &b.estimators,
            s,
            self.lookup(),
            s.layers,
            &EstimatorOutputs {
                direct_raw: &t.direct_raw.view,
                indirect_raw: &t.indirect_raw.view,
                area: t.display,
            },
        );
        // 6b temporal: direct, indirect and their history → direct, indirect
        if s.temporal {
            self.temporal
                .record(rec, f, &self.history, bounce, t.display);
        }
        // 7 sky: environment where no geometry is → sky
        self.sky.record(rec, f, &b.sky, &t.sky.view, t.display);
        // 8 composite: everything → the chosen view, HDR and display
        self.composite
            .record(rec, view, f, &b.composite, display, hdr);
    }

    /// Has the shadow maps drawn again before the next frame, as when the
    /// lights or the geometry change (for timing a re-render).
    pub fn invalidate_shadow_maps(&self) {
        self.shadow_maps.invalidate();
        self.far_bounce.invalidate();
    }

    /// GPU memory of the frame's render targets and the temporal history,
    /// bytes.
    pub fn target_bytes(&self) -> u64 {
        self.targets.bytes() + self.history.bytes() + self.extra_views.bytes()
    }
}

/// The scene's directional lights and, last, the environment's sun.
fn with_env_sun(
    lights: &[ssdo_scene::DirectionalLight],
    sun: Option<ssdo_scene::DirectionalLight>,
) -> Vec<ssdo_scene::DirectionalLight> {
    lights.iter().copied().chain(sun).collect()
}

/// A reset temporal history over the frame's targets.
fn bind_history(
    device: &wgpu::Device,
    t: &FrameTargets,
    temporal: &TemporalPass,
) -> TemporalHistory {
    let g = &t.gbuffer;
    temporal.bind(
        device,
        t.width,
        t.height,
        &TemporalViews {
            depth: &g.depth.view,
            normal: &g.normal.view,
            albedo: &g.albedo.view,
            direct: &t.direct.view,
            indirect: &t.indirect.view,
            direct_raw: &t.direct_raw.view,
            indirect_raw: &t.indirect_raw.view,
        },
    )
}

/// The extra views of `settings` for the display of `extent`.
fn new_extra_views(device: &wgpu::Device, extent: &FrameExtent, settings: &Settings) -> ExtraViews {
    let d = extent.display;
    ExtraViews::new(
        device,
        settings.extra_views,
        d.width,
        d.height,
        settings.extra_view_scale,
    )
}

#[allow(clippy::too_many_arguments)]
fn bind_passes(
    device: &wgpu::Device,
    t: &FrameTargets,
    extra_views: &ExtraViews,
    layers: &LayerPasses,
    lighting: &LightingPass,
    sun_shadow: &SunShadowPass,
    far_field: &FarFieldPass,
    ssdo: &SsdoPasses,
    ssao: &SsaoPasses,
    vb: &VbPasses,
    blur: &BlurPass,
    sky: &SkyPass,
    composite: &CompositePass,
) -> PassBindings {
    let g = &t.gbuffer;
    let estimators = bind_estimators(
        device,
        ssdo,
        ssao,
        vb,
        blur,
        &EstimatorViews {
            depth: &g.depth.view,
            normal: &g.normal.view,
            albedo: &g.albedo.view,
            light_diffuse: &t.light_diffuse.view,
            direct_raw: &t.direct_raw.view,
            direct: &t.direct.view,
            indirect_raw: &t.indirect_raw.view,
            indirect: &t.indirect.view,
            blur_scratch: &t.blur_scratch.view,
            indirect_half: &t.indirect_half.view,
            layer_depths: &t.layers.depths.view,
            sender2: &t.layers.sender2.view,
            views: &extra_views.search_group,
        },
    );
    PassBindings {
        layers: layers.bind(device, g, &t.layers),
        lighting: lighting.bind(device, t),
        sun_shadow: sun_shadow.bind(device, &g.depth.view, &g.normal.view),
        far_field: far_field.bind(device, &g.depth.view, &g.normal.view),
        far_field_blur: blur.bind(
            device,
            &BlurGeometry {
                depth: &g.depth.view,
                normal: &g.normal.view,
                albedo: &g.albedo.view,
            },
            &t.far_field.view,
            &t.blur_scratch.view,
            &t.far_field.view,
        ),
        far_field_apply: far_field.apply.bind(device, &t.far_field.view),
        estimators,
        sky: sky.bind(device, &g.depth.view),
        composite: composite.bind(device, t),
    }
}

/// What passes 3 to 6 read (the G-buffer and the senders' point light) and
/// write; the renderer's targets or an embedding application's
/// ([`crate::embed::SsdoEffect`]).
pub(crate) struct EstimatorViews<'a> {
    pub depth: &'a wgpu::TextureView,
    pub normal: &'a wgpu::TextureView,
    pub albedo: &'a wgpu::TextureView,
    pub light_diffuse: &'a wgpu::TextureView,
    pub direct_raw: &'a wgpu::TextureView,
    pub direct: &'a wgpu::TextureView,
    pub indirect_raw: &'a wgpu::TextureView,
    pub indirect: &'a wgpu::TextureView,
    pub blur_scratch: &'a wgpu::TextureView,
    /// The blurred bounce at half resolution ([`crate::targets::half_size`]).
    pub indirect_half: &'a wgpu::TextureView,
    /// What the `layers = 2` search and bounce read behind layer 1
    /// ([`crate::ssdo::SsdoInputs`]).
    pub layer_depths: &'a wgpu::TextureView,
    pub sender2: &'a wgpu::TextureView,
    /// The extra views' group ([`crate::views::extra::ExtraViews`]).
    pub views: &'a wgpu::BindGroup,
}

/// The bind groups of passes 3 to 6: SSDO direct and indirect, their SSAO /
/// unoccluded / visibility-bitmask replacement, and both blurs.
pub(crate) struct EstimatorBindings {
    pub ssdo: SsdoBindings,
    pub ssao: SsaoBindings,
    pub vb: wgpu::BindGroup,
    pub blur_direct: BlurBindings,
    pub blur_indirect: BlurBindings,
    pub blur_indirect_half: HalfBindings,
}

pub(crate) fn bind_estimators(
    device: &wgpu::Device,
    ssdo: &SsdoPasses,
    ssao: &SsaoPasses,
    vb: &VbPasses,
    blur: &BlurPass,
    v: &EstimatorViews,
) -> EstimatorBindings {
    let geometry = BlurGeometry {
        depth: v.depth,
        normal: v.normal,
        albedo: v.albedo,
    };
    let inputs = SsdoInputs {
        depth: v.depth,
        normal: v.normal,
        light_diffuse: v.light_diffuse,
        direct: v.direct,
        layer_depths: v.layer_depths,
        sender2: v.sender2,
        albedo: v.albedo,
        views: v.views,
    };
    EstimatorBindings {
        ssdo: ssdo.bind(device, &inputs),
        ssao: ssao.bind(device, v.depth, v.normal, v.layer_depths, v.views),
        vb: vb.bind(device, &inputs),
        blur_direct: blur.bind(device, &geometry, v.direct_raw, v.blur_scratch, v.direct),
        blur_indirect: blur.bind(
            device,
            &geometry,
            v.indirect_raw,
            v.blur_scratch,
            v.indirect,
        ),
        blur_indirect_half: blur.bind_half(device, &geometry, v.indirect_half),
    }
}

/// The passes of rows 3 to 6 of the pass table, the ambient estimators (SSDO
/// direct and bounce, or SSAO / unoccluded light) and their blurs: the
/// renderer's or the embedded effect's.
pub(crate) struct EstimatorRows<'a> {
    pub sample_map: &'a SampleMap,
    pub ssdo: &'a SsdoPasses,
    pub ssao: &'a SsaoPasses,
    pub vb: &'a VbPasses,
    pub blur: &'a BlurPass,
    /// The far-field bounce's maps SSDO's and `vb`'s bounces read, when
    /// `far_bounce` is on (the embedded effect has none).
    pub far_bounce: Option<&'a wgpu::BindGroup>,
    /// `direct` × the far-field factor after `direct`'s blur, when
    /// `env_shadows` is on (the embedded effect has none).
    pub far_field: Option<FarFieldApply<'a>>,
}

/// The far-field factor's application to `direct` (shadows/far_field.rs).
pub(crate) struct FarFieldApply<'a> {
    pub pass: &'a FarFieldApplyPass,
    pub bind: &'a wgpu::BindGroup,
    pub direct: &'a wgpu::TextureView,
}

/// Where rows 3 to 6 draw before their blurs (which write `direct` and
/// `indirect` through their bindings), and the displayed pixels they shade
/// (the rest of the targets is the guard band, which they only read).
pub(crate) struct EstimatorOutputs<'a> {
    pub direct_raw: &'a wgpu::TextureView,
    pub indirect_raw: &'a wgpu::TextureView,
    pub area: DisplayRect,
}

impl EstimatorRows<'_> {
    /// Rows 3 to 6 of the pass table for the method in `s`, searching
    /// `layers` depth layers (1 or 2); returns whether the bounce ran
    /// (otherwise `indirect` was not written).
    #[allow(clippy::too_many_arguments)]
    pub fn record(
        &self,
        rec: &mut Recorder,
        f: &wgpu::BindGroup,
        b: &EstimatorBindings,
        s: &Settings,
        lookup: Lookup,
        layers: u32,
        out: &EstimatorOutputs,
    ) -> bool {
        // Which searches consult the extra views (`extra_view_passes`).
        let bounce_views = s.extra_views > 0;
        let direct_views = bounce_views && s.extra_view_passes == ViewPasses::All;
        match s.method {
            Method::Ssdo => {
                // 3 SSDO direct: G-buffer, environment → direct-raw
                if lookup == Lookup::Map {
                    self.sample_map.record(rec, "ssdo-direct");
                }
                self.ssdo.record_direct(
                    rec,
                    f,
                    &b.ssdo,
                    lookup,
                    layers,
                    direct_views,
                    out.direct_raw,
                    out.area,
                );
                // 4 blur direct: direct-raw, G-buffer → direct
                self.blur_direct(rec, "blur-direct", f, b, s.blur, out.area);
                // 4b direct × F, so the senders' `direct` is far-field
                // shadowed as the receivers' is
                self.apply_far_field(rec, f, out.area);
                if !s.indirect {
                    return false;
                }
                // 5 SSDO indirect: G-buffer, light + direct → indirect-raw,
                // at half resolution into the texels standing for the
                // displayed pixels (texel t for pixel 2t)
                let texels = self.bounce_texels(s, out);
                self.ssdo.record_indirect(
                    rec,
                    f,
                    &b.ssdo,
                    layers,
                    bounce_views,
                    s.bounce_reach,
                    s.hidden_senders,
                    self.far_bounce,
                    out.indirect_raw,
                    texels,
                );
                // 6 blur indirect: indirect-raw, G-buffer → indirect
                self.blur_bounce(rec, "blur-indirect", f, b, s, out.area);
                true
            }
            Method::Vb => {
                // 3 vb direct: G-buffer, environment → direct-raw
                if lookup == Lookup::Map {
                    self.sample_map.record(rec, "vb");
                }
                self.vb
                    .record_direct(rec, f, &b.vb, lookup, layers, out.direct_raw, out.area);
                // 4 blur direct: direct-raw, G-buffer → direct
                self.blur_direct(rec, "blur-vb", f, b, s.blur, out.area);
                self.apply_far_field(rec, f, out.area);
                if !s.indirect {
                    return false;
                }
                // 5 vb bounce: G-buffer, light + direct → indirect-raw
                let texels = self.bounce_texels(s, out);
                self.vb.record_bounce(
                    rec,
                    f,
                    &b.vb,
                    layers,
                    self.far_bounce,
                    out.indirect_raw,
                    texels,
                );
                // 6 blur indirect: indirect-raw, G-buffer → indirect
                self.blur_bounce(rec, "blur-vb-indirect", f, b, s, out.area);
                true
            }
            Method::Ssao => {
                // 3-6 replaced: the light SSAO's occlusion takes → direct-raw,
                // blurred and taken from E(n)/π → direct
                self.ssao.record_ssao(
                    rec,
                    f,
                    &b.ssao,
                    layers,
                    direct_views,
                    out.direct_raw,
                    out.area,
                );
                self.blur_direct(rec, "blur-ssao", f, b, s.blur, out.area);
                self.apply_far_field(rec, f, out.area);
                false
            }
            Method::None => {
                // 3-6 replaced: nothing occluded → direct-raw, E(n)/π → direct
                self.ssao
                    .record_unoccluded(rec, f, &b.ssao, out.direct_raw, out.area);
                self.blur_direct(rec, "modulate", f, b, false, out.area);
                self.apply_far_field(rec, f, out.area);
                false
            }
        }
    }
}

impl EstimatorRows<'_> {
    /// Row 4 (or its replacement) as the pass named `name`: `direct-raw`,
    /// the light the occluders take, blurred (with `blur` on) and taken
    /// from each pixel's unoccluded light → `direct`.
    fn blur_direct(
        &self,
        rec: &mut Recorder,
        name: &'static str,
        f: &wgpu::BindGroup,
        b: &EstimatorBindings,
        blur: bool,
        area: DisplayRect,
    ) {
        self.blur
            .record(rec, name, f, &b.blur_direct, Signal::Occluded, blur, area);
    }

    /// `direct` × F over `area` when the far-field shadows are on.
    fn apply_far_field(&self, rec: &mut Recorder, f: &wgpu::BindGroup, area: DisplayRect) {
        if let Some(a) = &self.far_field {
            a.pass.record(rec, f, a.bind, a.direct, area);
        }
    }

    /// The texels the bounce shades: the displayed pixels, or at half
    /// resolution the texels that stand for them.
    fn bounce_texels(&self, s: &Settings, out: &EstimatorOutputs) -> DisplayRect {
        if s.indirect_resolution == Resolution::Half {
            out.area.half()
        } else {
            out.area
        }
    }

    /// Row 6: the bounce's blur over the displayed pixels `area`, at the
    /// resolution it was sampled at.
    fn blur_bounce(
        &self,
        rec: &mut Recorder,
        name: &'static str,
        f: &wgpu::BindGroup,
        b: &EstimatorBindings,
        s: &Settings,
        area: DisplayRect,
    ) {
        if s.indirect_resolution == Resolution::Half {
            self.blur.record_half(
                rec,
                name,
                f,
                &b.blur_indirect,
                &b.blur_indirect_half,
                area,
                s.blur,
            )
        } else {
            self.blur
                .record(rec, name, f, &b.blur_indirect, Signal::Light, s.blur, area)
        }
    }
}

fn bounds_corners(b: &ssdo_scene::Aabb) -> [Vec3; 8] {
    std::array::from_fn(|i| {
        Vec3::new(
            if i & 1 == 0 { b.min.x } else { b.max.x },
            if i & 2 == 0 { b.min.y } else { b.max.y },
            if i & 4 == 0 { b.min.z } else { b.max.z },
        )
    })
}
