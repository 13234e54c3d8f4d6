//! Passes 3 to 6 for an application's own G-buffer: a wgpu program that
//! rasterises depth, normals and albedo itself hands them to [`SsdoEffect`]
//! and gets the blurred `direct` and `indirect` textures back, the same
//! content the full [`crate::Renderer`] puts in its targets of those names.
//! Every parameter is in the plain [`Settings`] struct. See
//! `examples/embed.rs` for a complete program.
//!
//! The effect owns what the passes need besides the G-buffer: the
//! environment cube and its prefiltered levels, the interleaved sample sets,
//! the environment's sample map, the frame uniforms and its output targets.

use ssdo_scene::{Camera, Environment};

use crate::blur::BlurPass;
use crate::env::EnvironmentGpu;
use crate::env::sample_map::SampleMap;
use crate::frame::{self, AmbientBindings, AmbientViews, FrameError};
use crate::recorder::{Recorder, Timing};
use crate::settings::{Lookup, MAX_SAMPLES, Settings, View};
use crate::shared::{self, FrameBindings};
use crate::ssao::SsaoPasses;
use crate::ssdo::SsdoPasses;
use crate::targets::Target;
use crate::uniforms::{FrameInputs, FrameUniforms};
use crate::util::HDR_FORMAT;

/// The application's G-buffer of one frame, all textures of the effect's
/// size, single-sampled, 2-D, with [`wgpu::TextureUsages::TEXTURE_BINDING`];
/// mip level 0 (array layer 0) is read, texel by texel (never filtered).
/// These are the formats the renderer's own geometry pass writes
/// (`targets::DEPTH_FORMAT`, `NORMAL_FORMAT`, `ALBEDO_FORMAT`).
pub struct EffectInputs<'a> {
    /// `Depth32Float` (any format with a depth aspect is accepted, at its
    /// precision), written through `camera.projection(width / height) *
    /// camera.view_matrix()` of the [`Camera`] given to
    /// [`SsdoEffect::render`]: reversed Z with an infinite far plane, so the
    /// depth value is `near / distance along the view axis` (1 at the near
    /// plane, towards 0 far away), and pixels without geometry hold exactly
    /// 0.0 (clear to 0, compare `Greater`).
    pub depth: &'a wgpu::Texture,
    /// The unit surface normal in view space (right-handed, the camera looks
    /// down -Z, +Y up), facing the camera, in rgb of a float-sampled colour
    /// texture: `Rgba16Float` in the renderer (its alpha, the shininess, is
    /// not read); `Rgba32Float` or `Rgba8Snorm` work too.
    pub normal: &'a wgpu::Texture,
    /// Linear diffuse albedo ρ in rgb of a float-sampled colour texture:
    /// `Rgba8Unorm` in the renderer (values stored linear; an `...Srgb`
    /// format is decoded to linear when read). Alpha is not read.
    pub albedo: &'a wgpu::Texture,
    /// Outgoing diffuse radiance of each pixel's surface under the
    /// application's point lights, albedo included (ρ/π · irradiance), linear
    /// rgb in the environment's radiance units, float-sampled (`Rgba16Float`
    /// in the renderer): what an occluder sends in the bounce besides its own
    /// `direct` light. `None`: no point lights (black).
    pub light_diffuse: Option<&'a wgpu::Texture>,
}

/// The effect's outputs after [`SsdoEffect::render`]: `Rgba16Float` targets
/// of the effect's size holding linear radiance in rgb (alpha 1 on geometry,
/// 0 elsewhere), with `TEXTURE_BINDING | RENDER_ATTACHMENT | COPY_SRC`.
pub struct EffectOutputs<'a> {
    /// Blurred environment light with directional occlusion, albedo
    /// included: pass 4's output (or, with `method = ssao | none`, the
    /// blurred ambient term that replaces it). Zero where no geometry is.
    pub direct: &'a Target,
    /// Blurred one-bounce indirect light, albedo included: pass 6's output;
    /// all zero unless `method = ssdo` and `indirect` is on.
    pub indirect: &'a Target,
}

/// Why the effect cannot be set up or run; `Display` gives one line.
#[derive(Debug, Clone, PartialEq)]
pub enum EffectError {
    /// A width or height of 0 or beyond the device's limit.
    Size(FrameError),
    /// `Settings::samples` outside [1, [`MAX_SAMPLES`]].
    Samples(u32),
    /// The camera cannot form an image.
    Camera(String),
    /// One of [`EffectInputs`] does not fit.
    Input {
        input: &'static str,
        problem: String,
    },
}

impl std::fmt::Display for EffectError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            EffectError::Size(e) => e.fmt(f),
            EffectError::Samples(n) => {
                write!(f, "samples = {n} is outside [1, {MAX_SAMPLES}]")
            }
            EffectError::Camera(e) => f.write_str(e),
            EffectError::Input { input, problem } => {
                write!(f, "SSDO input '{input}': {problem}")
            }
        }
    }
}

impl std::error::Error for EffectError {}

impl From<FrameError> for EffectError {
    fn from(e: FrameError) -> Self {
        EffectError::Size(e)
    }
}

/// The targets passes 3 to 6 write, as the renderer names them.
struct EffectTargets {
    width: u32,
    height: u32,
    direct_raw: Target,
    direct: Target,
    indirect_raw: Target,
    indirect: Target,
    blur_scratch: Target,
    indirect_half: Target,
    /// Black sender light for applications without point lights; made on
    /// first use.
    no_light: Option<Target>,
}

impl EffectTargets {
    fn new(device: &wgpu::Device, width: u32, height: u32) -> EffectTargets {
        use wgpu::TextureUsages as U;
        let usage = U::RENDER_ATTACHMENT | U::TEXTURE_BINDING | U::COPY_SRC;
        let t = |label| Target::new(device, label, width, height, HDR_FORMAT, usage);
        EffectTargets {
            width,
            height,
            direct_raw: t("direct-raw"),
            direct: t("direct"),
            indirect_raw: t("indirect-raw"),
            indirect: t("indirect"),
            blur_scratch: t("blur scratch"),
            indirect_half: crate::targets::half_target(device, "indirect half", width, height),
            no_light: None,
        }
    }
}

/// SSDO (passes 3 to 6 of the frame) on an application's G-buffer.
///
/// ```no_run
/// # fn demo(device: &wgpu::Device, queue: &wgpu::Queue, camera: &ssdo_scene::Camera,
/// #         depth: &wgpu::Texture, normal: &wgpu::Texture, albedo: &wgpu::Texture)
/// #         -> Result<(), ssdo_render::embed::EffectError> {
/// use ssdo_render::Settings;
/// use ssdo_render::embed::{EffectInputs, SsdoEffect};
///
/// let env = ssdo_scene::Environment::uniform(glam::Vec3::ONE);
/// let mut effect = SsdoEffect::new(device, queue, &env, &Settings::default(), 1280, 720)?;
/// // Each frame, after submitting the G-buffer:
/// let out = effect.render(device, queue, camera, &EffectInputs {
///     depth, normal, albedo, light_diffuse: None,
/// })?;
/// // out.direct.view and out.indirect.view are ready to sample.
/// # Ok(()) }
/// ```
pub struct SsdoEffect {
    frame_layout: wgpu::BindGroupLayout,
    ssdo: SsdoPasses,
    ambient: SsaoPasses,
    blur: BlurPass,
    env: EnvironmentGpu,
    sample_map: SampleMap,
    frame: FrameBindings,
    targets: EffectTargets,
    settings: Settings,
    /// The adapter is a CPU rasteriser (resolves `Lookup::Auto`).
    cpu_adapter: bool,
}

impl SsdoEffect {
    /// Uploads `environment` (its cube map, prefiltered levels and SH
    /// irradiance) and builds the passes for `width` x `height` G-buffers.
    /// The environment's radiance is scaled by
    /// `settings.environment_intensity`, not by `environment.intensity`
    /// (`Settings::for_scene` copies one into the other).
    /// `settings.light_intensity` and `exposure` do not apply: the effect
    /// neither lights nor displays.
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        environment: &Environment,
        settings: &Settings,
        width: u32,
        height: u32,
    ) -> Result<SsdoEffect, EffectError> {
        frame::check_size(device, width, height)?;
        check_samples(settings)?;
        let frame_layout = shared::frame_layout(device);
        let env = EnvironmentGpu::new(device, queue, environment);
        let (sample_map, frame) =
            shared::frame_group(device, queue, &frame_layout, &env, settings.samples, &[]);
        Ok(SsdoEffect {
            ssdo: SsdoPasses::new(device, &frame_layout),
            ambient: SsaoPasses::new(device, &frame_layout),
            blur: BlurPass::new(device, &frame_layout),
            env,
            sample_map,
            frame,
            targets: EffectTargets::new(device, width, height),
            settings: *settings,
            cpu_adapter: device.adapter_info().device_type == wgpu::DeviceType::Cpu,
            frame_layout,
        })
    }

    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// Width and height of the inputs it takes and the outputs it gives.
    pub fn size(&self) -> (u32, u32) {
        (self.targets.width, self.targets.height)
    }

    /// Changes parameters for the next frame; the sample sets and sample
    /// map are rebuilt when N changes.
    pub fn set_settings(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        settings: &Settings,
    ) -> Result<(), EffectError> {
        check_samples(settings)?;
        let rebuild = settings.samples != self.settings.samples;
        self.settings = *settings;
        if rebuild {
            self.rebuild_frame_group(device, queue);
        }
        Ok(())
    }

    /// Replaces the environment.
    pub fn set_environment(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        environment: &Environment,
    ) {
        self.env = EnvironmentGpu::new(device, queue, environment);
        self.rebuild_frame_group(device, queue);
    }

    fn rebuild_frame_group(&mut self, device: &wgpu::Device, queue: &wgpu::Queue) {
        (self.sample_map, self.frame) = shared::frame_group(
            device,
            queue,
            &self.frame_layout,
            &self.env,
            self.settings.samples,
            &[],
        );
    }

    /// Reallocates the outputs for `width` x `height` inputs.
    pub fn resize(
        &mut self,
        device: &wgpu::Device,
        width: u32,
        height: u32,
    ) -> Result<(), EffectError> {
        frame::check_size(device, width, height)?;
        if (width, height) != self.size() {
            self.targets = EffectTargets::new(device, width, height);
        }
        Ok(())
    }

    /// Runs passes 3 to 6 on `inputs`, seen by `camera`, and submits them on
    /// `queue` as one command buffer (so after the application's earlier
    /// submissions, such as its G-buffer). Binds the inputs anew each call,
    /// so they may be different textures every frame.
    pub fn render(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        camera: &Camera,
        inputs: &EffectInputs,
    ) -> Result<EffectOutputs<'_>, EffectError> {
        camera.validate().map_err(EffectError::Camera)?;
        let size = self.size();
        check_input("depth", inputs.depth, size, true)?;
        check_input("normal", inputs.normal, size, false)?;
        check_input("albedo", inputs.albedo, size, false)?;
        if let Some(light) = inputs.light_diffuse {
            check_input("light_diffuse", light, size, false)?;
        }

        let u = self.frame_uniforms(camera);
        queue.write_buffer(&self.frame.uniforms, 0, bytemuck::bytes_of(&u));
        self.sample_map
            .update(queue, glam::Mat3::from_mat4(camera.camera_to_world()));

        let view = |t: &wgpu::Texture, aspect| {
            t.create_view(&wgpu::TextureViewDescriptor {
                aspect,
                base_mip_level: 0,
                mip_level_count: Some(1),
                base_array_layer: 0,
                array_layer_count: Some(1),
                dimension: Some(wgpu::TextureViewDimension::D2),
                ..Default::default()
            })
        };
        let colour = wgpu::TextureAspect::All;
        let depth = view(inputs.depth, wgpu::TextureAspect::DepthOnly);
        let normal = view(inputs.normal, colour);
        let albedo = view(inputs.albedo, colour);
        let light_diffuse = match inputs.light_diffuse {
            Some(t) => view(t, colour),
            None => {
                let t = &mut self.targets;
                let black = t.no_light.get_or_insert_with(|| {
                    // wgpu zero-fills new textures: black, never written.
                    Target::new(
                        device,
                        "no point light",
                        t.width,
                        t.height,
                        HDR_FORMAT,
                        wgpu::TextureUsages::TEXTURE_BINDING,
                    )
                });
                black.view.clone()
            }
        };
        let t = &self.targets;
        let binds = frame::bind_ambient(
            device,
            &self.ssdo,
            &self.ambient,
            &self.blur,
            &AmbientViews {
                depth: &depth,
                normal: &normal,
                albedo: &albedo,
                light_diffuse: &light_diffuse,
                direct_raw: &t.direct_raw.view,
                direct: &t.direct.view,
                indirect_raw: &t.indirect_raw.view,
                indirect: &t.indirect.view,
                blur_scratch: &t.blur_scratch.view,
                indirect_half: &t.indirect_half.view,
            },
        );
        let mut rec = Recorder::new(device, queue, Timing::Off);
        self.record(&mut rec, &binds);
        rec.finish();
        Ok(self.outputs())
    }

    /// The outputs of the last [`SsdoEffect::render`].
    pub fn outputs(&self) -> EffectOutputs<'_> {
        EffectOutputs {
            direct: &self.targets.direct,
            indirect: &self.targets.indirect,
        }
    }

    /// How occluded directions read the environment on this adapter.
    pub fn lookup(&self) -> Lookup {
        self.settings.lookup.resolve(self.cpu_adapter)
    }

    /// The uniforms a frame seen by `camera` gets (those of
    /// [`crate::Renderer::frame_uniforms`] that passes 3 to 6 read).
    pub fn frame_uniforms(&self, camera: &Camera) -> FrameUniforms {
        let aspect = self.targets.width as f32 / self.targets.height as f32;
        FrameUniforms::new(&FrameInputs {
            view_from_world: camera.view_matrix(),
            clip_from_view: camera.projection(aspect),
            clear_depth: crate::uniforms::CLEAR_DEPTH,
            width: self.targets.width,
            height: self.targets.height,
            settings: &self.settings,
            // The view, light count, depth range and sRGB flag are for the
            // lighting and composite passes, which the effect does not run.
            view: View::Direct,
            irradiance: &self.env.irradiance,
            env_face_size: self.env.face_size,
            env_mip_levels: self.env.mip_levels,
            light_count: 0,
            max_depth: 1.0,
            manual_srgb: false,
        })
    }

    /// Rows 3 to 6 of the pass table, as [`crate::Renderer`] records them.
    fn record(&self, rec: &mut Recorder, b: &AmbientBindings) {
        let (f, s, t) = (&self.frame.bind_group, &self.settings, &self.targets);
        let rows = frame::EstimatorRows {
            sample_map: &self.sample_map,
            ssdo: &self.ssdo,
            ssao: &self.ambient,
            blur: &self.blur,
        };
        let out = frame::AmbientOutputs {
            direct_raw: &t.direct_raw.view,
            indirect_raw: &t.indirect_raw.view,
            size: (t.width, t.height),
        };
        let bounced = rows.record(rec, f, b, s, self.lookup(), &out);
        if !bounced {
            // No bounce this frame: `indirect` holds zero, not a stale one.
            clear(rec, "clear-indirect", &t.indirect.view);
        }
    }
}

fn check_samples(s: &Settings) -> Result<(), EffectError> {
    if !(1..=MAX_SAMPLES).contains(&s.samples) {
        return Err(EffectError::Samples(s.samples));
    }
    Ok(())
}

/// Checks one input texture against what its binding needs, so a misfit is
/// an error line rather than a wgpu validation panic.
fn check_input(
    input: &'static str,
    t: &wgpu::Texture,
    (width, height): (u32, u32),
    depth: bool,
) -> Result<(), EffectError> {
    let fail = |problem: String| Err(EffectError::Input { input, problem });
    let format = t.format();
    if (t.width(), t.height()) != (width, height) {
        return fail(format!(
            "size {}x{} differs from the effect's {width}x{height} (call resize)",
            t.width(),
            t.height()
        ));
    }
    if t.dimension() != wgpu::TextureDimension::D2 || t.sample_count() != 1 {
        return fail(format!(
            "must be a single-sampled 2-D texture (is {:?}, {} samples)",
            t.dimension(),
            t.sample_count()
        ));
    }
    if !t.usage().contains(wgpu::TextureUsages::TEXTURE_BINDING) {
        return fail("needs TextureUsages::TEXTURE_BINDING".into());
    }
    let fits = if depth {
        format.sample_type(Some(wgpu::TextureAspect::DepthOnly), None)
            == Some(wgpu::TextureSampleType::Depth)
    } else {
        matches!(
            format.sample_type(None, None),
            Some(wgpu::TextureSampleType::Float { .. })
        ) && format.components() >= 3
    };
    if !fits {
        let want = if depth {
            "a depth format (Depth32Float)"
        } else {
            "a float-sampled colour format with rgb (such as Rgba16Float)"
        };
        return fail(format!("format {format:?} is not {want}"));
    }
    Ok(())
}

/// A pass that only clears `target` to zero.
fn clear(rec: &mut Recorder, name: &'static str, target: &wgpu::TextureView) {
    let attachment = Some(wgpu::RenderPassColorAttachment {
        view: target,
        depth_slice: None,
        resolve_target: None,
        ops: wgpu::Operations {
            load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
            store: wgpu::StoreOp::Store,
        },
    });
    rec.render(name, &[attachment], None, |_| {});
}
