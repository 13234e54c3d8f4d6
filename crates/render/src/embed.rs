//! Passes 3 to 6 for an application's own G-buffer: a wgpu program that
//! rasterises depth, normals and albedo itself hands them to [`SsdoEffect`]
//! with its camera's matrices, and the effect records the passes into the
//! program's command encoder; the blurred `direct` and `indirect` textures
//! it leaves hold the same content the full [`crate::Renderer`] puts in its
//! targets of those names. Every parameter is in the plain [`Settings`]
//! struct. See `examples/embed.rs` for a complete program.
//!
//! With `Settings::temporal` on (the default) the temporal pass follows
//! rows 4 and 6 ([`EffectOutputs`], [`SsdoEffect::reset_history`]).
//!
//! The effect owns what the passes need besides the G-buffer: the
//! environment cube and its prefiltered levels, the interleaved sample sets,
//! the environment's sample map, the frame uniforms, its output targets and
//! the bind groups of the application's textures (built when those textures
//! or the size change, not every frame).

use glam::{Mat3, Mat4, Vec4};
use ssdo_scene::{Camera, Environment};

use crate::blur::BlurPass;
use crate::env::EnvironmentGpu;
use crate::env::sample_map::SampleMap;
use crate::frame::{self, EstimatorBindings, EstimatorViews, FrameError};
use crate::recorder::{PassTime, Recorder, Timing};
use crate::settings::{Lookup, MAX_SAMPLES, Resolution, Settings, View};
use crate::shadows::far_field::FarFieldApplyPass;
use crate::shared::{self, FrameBindings};
use crate::ssao::SsaoPasses;
use crate::ssdo::SsdoPasses;
use crate::targets::Target;
use crate::temporal::{FrameCamera, TemporalHistory, TemporalPass, TemporalViews};
use crate::uniforms::{FrameInputs, FrameUniforms};
use crate::util::{self, HDR_FORMAT};
use crate::vb::VbPasses;
use crate::views::DisplayRect;
use crate::views::extra::ExtraViews;

/// How the application's depth buffer orders distances, which fixes the
/// value of pixels without geometry.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DepthConvention {
    /// Depth grows with distance: 0 at the near plane, 1 at the far plane
    /// (or at infinity); cleared to 1, tested `Less`.
    Standard,
    /// Depth falls with distance: 1 at the near plane, 0 at the far plane
    /// (or at infinity); cleared to 0, tested `Greater`. The renderer's own.
    Reversed,
}

impl DepthConvention {
    /// The depth value of pixels without geometry: what the application
    /// clears its depth buffer to.
    pub fn clear_depth(self) -> f32 {
        match self {
            DepthConvention::Standard => 1.0,
            DepthConvention::Reversed => 0.0,
        }
    }

    /// The depth test that keeps the nearest surface.
    pub fn depth_compare(self) -> wgpu::CompareFunction {
        match self {
            DepthConvention::Standard => wgpu::CompareFunction::Less,
            DepthConvention::Reversed => wgpu::CompareFunction::Greater,
        }
    }
}

/// The application's camera of one frame: the matrices its geometry pass
/// drew the G-buffer with and its depth convention.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraMatrices {
    /// World to view space: a rotation and translation (lengths such as
    /// `Settings::radius` are in world units), right-handed, the camera at
    /// the origin looking down -Z, +Y up.
    pub view_from_world: Mat4,
    /// View to clip space (glam's column-major `Mat4`): any perspective
    /// projection with clip w = -z_view and wgpu's [0, 1] depth range,
    /// standard or reversed Z, finite or infinite far plane, off-centre
    /// (jittered) or not. The passes rebuild view z from a depth value d as
    /// z = -P23 / (d + P22) (row, column), which holds for all of these.
    pub clip_from_view: Mat4,
    /// Which way depth runs, and so the value of empty pixels.
    pub depth: DepthConvention,
}

impl CameraMatrices {
    pub fn new(
        view_from_world: Mat4,
        clip_from_view: Mat4,
        depth: DepthConvention,
    ) -> CameraMatrices {
        CameraMatrices {
            view_from_world,
            clip_from_view,
            depth,
        }
    }

    /// The matrices [`crate::Renderer`] draws its G-buffer with for
    /// `camera` at `width` x `height`: reversed Z, infinite far plane.
    pub fn from_camera(
        camera: &Camera,
        width: u32,
        height: u32,
    ) -> Result<CameraMatrices, EffectError> {
        camera.validate().map_err(EffectError::Camera)?;
        Ok(CameraMatrices {
            view_from_world: camera.view_matrix(),
            clip_from_view: camera.projection(width as f32 / height.max(1) as f32),
            depth: DepthConvention::Reversed,
        })
    }

    /// Checks that the depth reconstruction of the passes holds for these
    /// matrices: a rigid view, a perspective projection with clip w =
    /// -z_view whose depth runs the way `depth` says, finite numbers.
    pub fn validate(&self) -> Result<(), EffectError> {
        let fail = |m: String| Err(EffectError::Camera(m));
        let (v, p) = (self.view_from_world, self.clip_from_view);
        if !v.is_finite() {
            return fail("view_from_world has a NaN or infinite entry".into());
        }
        if !p.is_finite() {
            return fail("clip_from_view has a NaN or infinite entry".into());
        }
        // A rotation: orthonormal columns, no mirror; bottom row (0, 0, 0, 1).
        let r = Mat3::from_mat4(v);
        let off_orthonormal = (r.transpose() * r - Mat3::IDENTITY)
            .to_cols_array()
            .iter()
            .fold(0.0f32, |m, x| m.max(x.abs()));
        if off_orthonormal > 1e-3 || r.determinant() < 0.0 || v.row(3) != Vec4::W {
            return fail(
                "view_from_world is not a rotation and translation (the passes measure lengths in world units)"
                    .into(),
            );
        }
        let zero = |x: f32| x.abs() <= 1e-6;
        let w_row = p.row(3);
        if !(zero(w_row.x) && zero(w_row.y) && zero(w_row.z + 1.0) && zero(w_row.w)) {
            return fail(format!(
                "clip_from_view is not a perspective projection with clip w = -z_view: its bottom row is {:?}, not [0, 0, -1, 0]",
                w_row.to_array()
            ));
        }
        let (x_row, y_row, z_row) = (p.row(0), p.row(1), p.row(2));
        let ignored = [x_row.y, x_row.w, y_row.x, y_row.w, z_row.x, z_row.y];
        if !ignored.into_iter().all(zero) {
            return fail(
                "clip_from_view has skew or shear terms the depth reconstruction ignores (only P00, P02, P11, P12, P22, P23 and P32 may be non-zero)"
                    .into(),
            );
        }
        if zero(x_row.x) || zero(y_row.y) {
            return fail("clip_from_view has a zero focal term (P00 or P11)".into());
        }
        // depth = -P22 - P23 / z: with z < 0 it grows with distance when
        // P23 < 0 (standard) and falls when P23 > 0 (reversed).
        let b = z_row.w;
        let (want_positive, name) = match self.depth {
            DepthConvention::Standard => (false, "Standard"),
            DepthConvention::Reversed => (true, "Reversed"),
        };
        if zero(b) {
            return fail("clip_from_view gives every distance the same depth (P23 = 0)".into());
        }
        if (b > 0.0) != want_positive {
            let kind = if b > 0.0 { "reversed" } else { "standard" };
            return fail(format!(
                "clip_from_view is a {kind}-Z projection but the depth convention is {name}"
            ));
        }
        Ok(())
    }
}

/// The application's G-buffer of one frame, all textures of the effect's
/// size, single-sampled, 2-D, with [`wgpu::TextureUsages::TEXTURE_BINDING`];
/// mip level 0 (array layer 0) is read, texel by texel (never filtered).
/// These are the formats the renderer's own geometry pass writes
/// (`Depth32Float`, `Rgba16Float`, `Rgba8Unorm`). The effect keeps its bind
/// groups for these textures (it holds a handle to each) until other
/// textures come or the size changes.
pub struct EffectInputs<'a> {
    /// `Depth32Float` (any format with a depth aspect is accepted, at its
    /// precision), written through `clip_from_view * view_from_world` of the
    /// [`CameraMatrices`] given to [`SsdoEffect::record`], and holding
    /// [`DepthConvention::clear_depth`] exactly where no geometry is.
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
    /// `direct` light. A sun the application takes out of its environment
    /// (as the renderer's `sun = auto` does) belongs here too, shadowed:
    /// the bounce's senders get the environment only through `direct`,
    /// which then lacks it. `None`: no point lights (black).
    pub light_diffuse: Option<&'a wgpu::Texture>,
    /// The layers behind this G-buffer that `layers = 2` reads
    /// (docs/design.md section 9.2). `None`: the search reads one layer
    /// whatever `layers` says.
    pub layers: Option<LayerInputs<'a>>,
    /// The displayed part of these textures, where the G-buffer holds a
    /// guard band around it (docs/design.md section 9.3): drawn through
    /// `clip_from_view` widened beyond the displayed frame (the renderer's
    /// `FrameExtent::widen`, views/mod.rs), so the search also finds
    /// occluders just off screen. The passes shade this rectangle alone;
    /// the outputs hold zero outside it. `None`: all of it is displayed.
    /// (`Settings::guard_band` is the renderer's; the effect takes the
    /// application's band from here.)
    pub displayed: Option<DisplayRect>,
    /// The far-field visibility factor F of the environment light, linear
    /// rgb in [0, 1] of a float-sampled colour texture (`Rgba16Float` in
    /// the renderer): the fraction of the environment's irradiance around
    /// each pixel's normal that reaches it past occluders beyond
    /// `Settings::radius`, which the application computes with its own
    /// shadow maps (the renderer's `env_shadows`, docs/design.md section
    /// 9.1, does it from P + r·ω so occluders within r, SSDO's, are not
    /// counted twice). The effect multiplies `direct` by it right after the
    /// blur, before the bounce reads `direct` as the senders' light, as
    /// the renderer does, and the ambient search takes the slab of
    /// `Settings::env_shadow_thickness` in place of `thickness`, as the
    /// renderer's does with its maps. `None`: no far-field shadows (F = 1).
    /// `Settings::env_shadows` is the renderer's and is not read here; the
    /// effect draws no shadow maps (it has no scene geometry), so the
    /// application's lights and suns are its own too: shadowed in
    /// `light_diffuse`, and a sun's light added to `direct` (and, for the
    /// bounce, to `light_diffuse`) by the application.
    pub far_field: Option<&'a wgpu::Texture>,
}

/// What lies behind the G-buffer at each pixel, for `layers = 2`: the same
/// size and rules as [`EffectInputs`]. The renderer draws these with two
/// more rasterisations of the scene and a full-screen pass (its layers.wgsl
/// and layer2_light.wgsl show how).
#[derive(Clone, Copy)]
pub struct LayerInputs<'a> {
    /// Depth-buffer values, through the same matrices and convention as
    /// `depth`, in a float-sampled colour texture with at least rgb
    /// (`Rgba32Float` in the renderer), so that the search reads the three
    /// in one texel: r the G-buffer's own depth again; g the nearest back
    /// face behind that surface that belongs to the same object, where the
    /// surface faces the camera (the object's measured thickness); b layer
    /// 2, the nearest camera-facing surface at least `layer_separation`
    /// behind it; [`DepthConvention::clear_depth`] where there is none. a:
    /// where g holds a back face, the G-buffer's normal at the pixel as the
    /// integer u · 2048 + v of its octahedral coordinates (u, v) quantised
    /// to 0..=2047 (the renderer's common.wgsl `normal_code`).
    pub depths: &'a wgpu::Texture,
    /// Layer 2 as a sender, `Rgba32Float`: x its unit view-space normal
    /// facing the camera, coded as the a of `depths` is; yzw its outgoing
    /// diffuse radiance, albedo included (what it sends in the bounce; the
    /// renderer's: its lights, shadowed, and environment light, far-field
    /// shadowed where `env_shadows` is on).
    pub sender: &'a wgpu::Texture,
    /// How densely `sender` is lit: `Full`, a texel per pixel; `Half`, a
    /// texel per 2 x 2 block of pixels, texel t for the block from pixel
    /// 2t, in the top-left quarter of the texture (as the renderer lights
    /// its own when the bounce runs at half resolution: only the bounce
    /// reads it). The bounce reads the occluder's texel either way.
    pub sender_resolution: Resolution,
}

impl<'a> EffectInputs<'a> {
    /// The G-buffer alone, without point lights (`light_diffuse: None`).
    pub fn new(
        depth: &'a wgpu::Texture,
        normal: &'a wgpu::Texture,
        albedo: &'a wgpu::Texture,
    ) -> EffectInputs<'a> {
        EffectInputs {
            depth,
            normal,
            albedo,
            light_diffuse: None,
            layers: None,
            displayed: None,
            far_field: None,
        }
    }
}

/// The effect's outputs: `Rgba16Float` textures of the effect's size holding
/// linear radiance in rgb (alpha 1 on geometry, 0 elsewhere), with
/// `TEXTURE_BINDING | RENDER_ATTACHMENT | COPY_SRC | COPY_DST`; the same
/// textures every frame until a resize. `view.texture()` gives the texture.
///
/// With `Settings::temporal` (the default) both hold the temporal pass's
/// accumulation over frames: each frame blended with the previous ones,
/// reprojected through the previous `record`'s [`CameraMatrices`]; the
/// first frame after a reset ([`SsdoEffect::reset_history`]) is the frame
/// alone. Give each frame new sample sets by counting `Settings::frame` up
/// (the history survives that change), or the frames repeat one estimate.
pub struct EffectOutputs<'a> {
    /// Blurred environment light with directional occlusion, albedo
    /// included: pass 4's output (with `method = vb` the visibility
    /// bitmask's, which reads the same inputs; with `method = ssao | none`,
    /// the blurred ambient term that replaces it), accumulated. Zero where
    /// no geometry is.
    pub direct: &'a wgpu::TextureView,
    /// Blurred one-bounce indirect light, albedo included: pass 6's output,
    /// accumulated (with `method = vb` its bitmask bounce); all zero unless
    /// `method = ssdo | vb` and `indirect` is on.
    pub indirect: &'a wgpu::TextureView,
}

/// Why the effect cannot be set up or run; `Display` gives one line.
#[derive(Debug, Clone, PartialEq)]
pub enum EffectError {
    /// A width or height of 0 or beyond the device's limit.
    Size(FrameError),
    /// `Settings::samples` outside [1, [`MAX_SAMPLES`]].
    Samples(u32),
    /// Another setting outside its range (docs/parameters.md), e.g. a NaN
    /// or zero radius.
    Setting(String),
    /// The camera matrices cannot form an image the passes can rebuild.
    Camera(String),
    /// One of [`EffectInputs`] does not fit.
    Input {
        input: &'static str,
        problem: String,
    },
    /// `Timing::Timestamps` on a device without `Features::TIMESTAMP_QUERY`.
    NoTimestamps,
}

impl std::fmt::Display for EffectError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            EffectError::Size(e) => e.fmt(f),
            EffectError::Samples(n) => {
                write!(f, "samples = {n} is outside [1, {MAX_SAMPLES}]")
            }
            EffectError::Camera(e) | EffectError::Setting(e) => f.write_str(e),
            EffectError::Input { input, problem } => {
                write!(f, "SSDO input '{input}': {problem}")
            }
            EffectError::NoTimestamps => f.write_str(
                "Timing::Timestamps needs a device created with Features::TIMESTAMP_QUERY",
            ),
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
    /// Stand-ins bound where no [`LayerInputs`] come (never read).
    no_layers: Option<[Target; 2]>,
}

impl EffectTargets {
    fn new(device: &wgpu::Device, width: u32, height: u32) -> EffectTargets {
        use wgpu::TextureUsages as U;
        // COPY_DST: the temporal pass copies its result into the outputs.
        let usage = U::RENDER_ATTACHMENT | U::TEXTURE_BINDING | U::COPY_SRC | U::COPY_DST;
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
            no_layers: None,
        }
    }
}

/// The bind groups of passes 3 to 6 for one set of application textures,
/// with handles to those textures: wgpu compares textures by identity, and
/// holding them keeps a dropped texture's identity from being reused.
struct BoundInputs {
    depth: wgpu::Texture,
    normal: wgpu::Texture,
    albedo: wgpu::Texture,
    light_diffuse: Option<wgpu::Texture>,
    layers: Option<[wgpu::Texture; 2]>,
    /// [`LayerInputs::sender_resolution`] (`Full` without layers).
    sender_resolution: Resolution,
    /// The far-field factor and what the application of it reads.
    far_field: Option<(wgpu::Texture, wgpu::BindGroup)>,
    binds: EstimatorBindings,
    /// The temporal pass's history over these inputs (reset with them).
    history: TemporalHistory,
}

impl BoundInputs {
    fn holds(&self, i: &EffectInputs) -> bool {
        self.depth == *i.depth
            && self.normal == *i.normal
            && self.albedo == *i.albedo
            && self.light_diffuse.as_ref() == i.light_diffuse
            && match (&self.layers, &i.layers) {
                (None, None) => true,
                (Some([d, s]), Some(l)) => {
                    d == l.depths && s == l.sender && self.sender_resolution == l.sender_resolution
                }
                _ => false,
            }
            && self.far_field.as_ref().map(|(t, _)| t) == i.far_field
    }
}

/// SSDO (passes 3 to 6 of the frame) on an application's G-buffer, recorded
/// into the application's command encoder.
///
/// The effect has no scene geometry, so the settings that draw maps of it
/// (`env_shadows`, `far_bounce`, the lights' shadows) are the renderer's:
/// the application supplies the far-field factor itself
/// ([`EffectInputs::far_field`]), and the bounce finds no senders beyond r
/// but by its own search. Without a far-field bounce, `bounce_reach = 4`
/// (the renderer's best without it, docs/quality.md "The bounce beyond r")
/// finds more of them than the default 1, which leaves them to the maps.
///
/// ```no_run
/// # fn demo(device: &wgpu::Device, queue: &wgpu::Queue, view: glam::Mat4, proj: glam::Mat4,
/// #         depth: &wgpu::Texture, normal: &wgpu::Texture, albedo: &wgpu::Texture)
/// #         -> Result<(), ssdo_render::EffectError> {
/// use ssdo_render::{CameraMatrices, DepthConvention, EffectInputs, Settings, SsdoEffect};
///
/// let env = ssdo_scene::Environment::uniform(glam::Vec3::ONE);
/// let mut effect = SsdoEffect::new(device, queue, &env, &Settings::default(), 1280, 720)?;
/// // Each frame, after recording the G-buffer pass into `encoder`:
/// # let mut encoder = device.create_command_encoder(&Default::default());
/// let camera = CameraMatrices::new(view, proj, DepthConvention::Standard);
/// let inputs = EffectInputs::new(depth, normal, albedo);
/// let out = effect.record(device, queue, &mut encoder, &camera, &inputs)?;
/// // Passes recorded after this into `encoder` may sample out.direct and
/// // out.indirect.
/// queue.submit([encoder.finish()]);
/// # Ok(()) }
/// ```
pub struct SsdoEffect {
    frame_layout: wgpu::BindGroupLayout,
    ssdo: SsdoPasses,
    ssao: SsaoPasses,
    vb: VbPasses,
    blur: BlurPass,
    temporal: TemporalPass,
    far_field: FarFieldApplyPass,
    env: EnvironmentGpu,
    sample_map: SampleMap,
    frame: FrameBindings,
    targets: EffectTargets,
    settings: Settings,
    /// The adapter is a CPU rasteriser (resolves `Lookup::Auto`).
    cpu_adapter: bool,
    /// The bind groups of the last inputs; `None` after a resize.
    bound: Option<BoundInputs>,
    /// The displayed part of the last inputs ([`EffectInputs::displayed`]).
    displayed: DisplayRect,
    /// How many times input bind groups were built.
    input_bindings_built: u64,
    /// The search's extra views: none (`extra_views` must be 0, see
    /// [`SsdoEffect::new`]), bound so the search's group 2 is valid.
    no_extra_views: ExtraViews,
}

impl SsdoEffect {
    /// Uploads `environment` (its cube map, prefiltered levels and SH
    /// irradiance) and builds the passes for `width` x `height` G-buffers.
    /// The environment's radiance is scaled by
    /// `settings.environment_intensity`, not by `environment.intensity`
    /// (`Settings::for_scene` copies one into the other).
    /// `settings.light_intensity` and `exposure` do not apply: the effect
    /// neither lights nor displays. `steps` and `bounce_estimator` apply as
    /// in the renderer (docs/design.md section 9.5) and need no input of
    /// their own: the bounce's senders are `EffectInputs`' light and the
    /// effect's own blurred `direct`. `extra_views` must be 0 (an error
    /// otherwise): the extra views are rendered from the scene's meshes,
    /// which the effect does not have; `guard_band` is the application's
    /// to render ([`EffectInputs::displayed`]).
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        environment: &Environment,
        settings: &Settings,
        width: u32,
        height: u32,
    ) -> Result<SsdoEffect, EffectError> {
        frame::check_size(device, width, height)?;
        check_settings(settings)?;
        let frame_layout = shared::frame_layout(device);
        let env = EnvironmentGpu::new(device, queue, environment);
        let (sample_map, frame) =
            shared::frame_group(device, queue, &frame_layout, &env, settings.samples, &[]);
        // The bounces' far-bounce variants are never drawn here (no maps).
        let far_bounce_layout = crate::shadows::far_bounce::lookup_layout(device);
        Ok(SsdoEffect {
            ssdo: SsdoPasses::new(device, &frame_layout, &far_bounce_layout),
            ssao: SsaoPasses::new(device, &frame_layout),
            vb: VbPasses::new(device, &frame_layout, &far_bounce_layout),
            blur: BlurPass::new(device, &frame_layout),
            temporal: TemporalPass::new(device, &frame_layout),
            far_field: FarFieldApplyPass::new(device, &frame_layout),
            env,
            sample_map,
            frame,
            targets: EffectTargets::new(device, width, height),
            settings: *settings,
            cpu_adapter: device.adapter_info().device_type == wgpu::DeviceType::Cpu,
            frame_layout,
            bound: None,
            displayed: DisplayRect::whole(width, height),
            input_bindings_built: 0,
            no_extra_views: ExtraViews::new(device, 0, 1, 1, 1.0),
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
        check_settings(settings)?;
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
        self.reset_history();
    }

    /// Forgets the temporal history (`Settings::temporal`): the next frame
    /// is its own result. Call it when the scene's geometry, materials or
    /// lights change (while the camera stands still the history of each
    /// pixel is taken untested, as the same surface seen the same way); the
    /// effect resets by itself on a new environment, size, input textures
    /// or setting (other than `frame`, `exposure`, `temporal_blend`), and
    /// never on camera motion: the previous frame's view-projection, the
    /// [`CameraMatrices`] of the previous `record`, reprojects the history.
    pub fn reset_history(&mut self) {
        if let Some(b) = &mut self.bound {
            b.history.reset();
        }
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

    /// Reallocates the outputs for `width` x `height` inputs (the input
    /// bind groups are rebuilt on the next frame).
    pub fn resize(
        &mut self,
        device: &wgpu::Device,
        width: u32,
        height: u32,
    ) -> Result<(), EffectError> {
        frame::check_size(device, width, height)?;
        if (width, height) != self.size() {
            self.targets = EffectTargets::new(device, width, height);
            self.bound = None;
        }
        Ok(())
    }

    /// Records passes 3 to 6 on `inputs`, seen through `camera`, into
    /// `encoder`, after whatever the application recorded there before (such
    /// as its G-buffer); the application submits. Passes it records after
    /// this may read the outputs.
    ///
    /// The frame's constants go through `queue.write_buffer`, which takes
    /// effect at the next submission: record one frame per effect between
    /// two submissions (an effect per view for several views).
    pub fn record(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        camera: &CameraMatrices,
        inputs: &EffectInputs,
    ) -> Result<EffectOutputs<'_>, EffectError> {
        self.prepare(device, queue, camera, inputs)?;
        let mut rec = Recorder::into_encoder(device, queue, encoder);
        self.record_rows(&mut rec);
        rec.finish();
        Ok(self.outputs())
    }

    /// Like [`SsdoEffect::record`], but submits the passes itself, timed by
    /// `timing` as [`crate::Renderer::render`] times its passes, and returns
    /// each pass's time (none with `Timing::Off`): for measuring, not for a
    /// frame loop.
    pub fn time(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        camera: &CameraMatrices,
        inputs: &EffectInputs,
        timing: Timing,
    ) -> Result<Vec<PassTime>, EffectError> {
        let timestamps = device.features().contains(wgpu::Features::TIMESTAMP_QUERY);
        if timing == Timing::Timestamps && !timestamps {
            return Err(EffectError::NoTimestamps);
        }
        self.prepare(device, queue, camera, inputs)?;
        let mut rec = Recorder::new(device, queue, timing);
        self.record_rows(&mut rec);
        Ok(rec.finish())
    }

    /// Checks the camera and inputs, writes the frame's constants and binds
    /// the inputs when they are not the ones already bound.
    fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        camera: &CameraMatrices,
        inputs: &EffectInputs,
    ) -> Result<(), EffectError> {
        camera.validate()?;
        let (width, height) = self.size();
        let displayed = inputs
            .displayed
            .unwrap_or(DisplayRect::whole(width, height));
        if !displayed.fits(width, height)
            || !displayed.x.is_multiple_of(2)
            || !displayed.y.is_multiple_of(2)
        {
            return Err(EffectError::Input {
                input: "displayed",
                problem: format!(
                    "{displayed:?} must be a non-empty rectangle at an even pixel inside the {width}x{height} inputs"
                ),
            });
        }
        if displayed != self.displayed {
            // Another part displayed: the history's pixels moved.
            self.displayed = displayed;
            self.reset_history();
        }
        if !self.bound.as_ref().is_some_and(|b| b.holds(inputs)) {
            self.bound = None;
            self.bind_inputs(device, inputs)?;
        }
        let u = self.frame_uniforms(camera);
        queue.write_buffer(&self.frame.uniforms, 0, bytemuck::bytes_of(&u));
        let s = &self.settings;
        self.frame.use_frame(queue, s.samples, s.frame);
        let history = &mut self.bound.as_mut().expect("inputs bound").history;
        if s.temporal {
            let seen = FrameCamera::new(camera.view_from_world, camera.clip_from_view);
            history.begin_frame(queue, &seen, s);
        } else {
            history.reset();
        }
        // world_from_view's rotation: the transpose of view_from_world's.
        self.sample_map
            .update(queue, Mat3::from_mat4(camera.view_from_world).transpose());
        Ok(())
    }

    /// Checks `inputs` and builds the bind groups of passes 3 to 6 for them.
    fn bind_inputs(
        &mut self,
        device: &wgpu::Device,
        inputs: &EffectInputs,
    ) -> Result<(), EffectError> {
        let size = self.size();
        check_input("depth", inputs.depth, size, true)?;
        check_input("normal", inputs.normal, size, false)?;
        check_input("albedo", inputs.albedo, size, false)?;
        if let Some(light) = inputs.light_diffuse {
            check_input("light_diffuse", light, size, false)?;
        }
        if let Some(l) = &inputs.layers {
            check_texture("layers.depths", l.depths, size, 3)?;
            check_sender("layers.sender", l.sender, size)?;
        }
        if let Some(f) = inputs.far_field {
            check_input("far_field", f, size, false)?;
        }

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
        let [layer_depths, sender2] = match &inputs.layers {
            Some(l) => [l.depths, l.sender].map(|t| view(t, colour)),
            None => {
                let stand_in = |label, format| {
                    Target::new(
                        device,
                        label,
                        1,
                        1,
                        format,
                        wgpu::TextureUsages::TEXTURE_BINDING,
                    )
                };
                let none = self.targets.no_layers.get_or_insert_with(|| {
                    [
                        stand_in("no layer depths", crate::targets::LAYER_DEPTHS_FORMAT),
                        stand_in("no layer 2 sender", crate::targets::SENDER2_FORMAT),
                    ]
                });
                [0, 1].map(|i| none[i].view.clone())
            }
        };
        let far_field = inputs.far_field.map(|f| {
            let bind = self.far_field.bind(device, &view(f, colour));
            (f.clone(), bind)
        });
        let t = &self.targets;
        let binds = frame::bind_estimators(
            device,
            &self.ssdo,
            &self.ssao,
            &self.vb,
            &self.blur,
            &EstimatorViews {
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
                layer_depths: &layer_depths,
                sender2: &sender2,
                views: &self.no_extra_views.search_group,
            },
        );
        let history = self.temporal.bind(
            device,
            t.width,
            t.height,
            &TemporalViews {
                depth: &depth,
                normal: &normal,
                albedo: &albedo,
                direct: &t.direct.view,
                indirect: &t.indirect.view,
                direct_raw: &t.direct_raw.view,
                indirect_raw: &t.indirect_raw.view,
            },
        );
        self.bound = Some(BoundInputs {
            depth: inputs.depth.clone(),
            normal: inputs.normal.clone(),
            albedo: inputs.albedo.clone(),
            light_diffuse: inputs.light_diffuse.cloned(),
            layers: inputs.layers.map(|l| [l.depths.clone(), l.sender.clone()]),
            sender_resolution: inputs
                .layers
                .map_or(Resolution::Full, |l| l.sender_resolution),
            far_field,
            binds,
            history,
        });
        self.input_bindings_built += 1;
        Ok(())
    }

    /// How many times the effect has built bind groups for its inputs: once
    /// for each new set of textures or size, not once a frame.
    pub fn input_bindings_built(&self) -> u64 {
        self.input_bindings_built
    }

    /// The outputs of the last frame recorded.
    pub fn outputs(&self) -> EffectOutputs<'_> {
        EffectOutputs {
            direct: &self.targets.direct.view,
            indirect: &self.targets.indirect.view,
        }
    }

    /// How occluded directions read the environment on this adapter.
    pub fn lookup(&self) -> Lookup {
        self.settings.lookup.resolve(self.cpu_adapter)
    }

    /// The uniforms a frame seen through `camera` gets (those of
    /// [`crate::Renderer::frame_uniforms`] that passes 3 to 6 read).
    pub(crate) fn frame_uniforms(&self, camera: &CameraMatrices) -> FrameUniforms {
        let mut u = FrameUniforms::new(&FrameInputs {
            view_from_world: camera.view_from_world,
            clip_from_view: camera.clip_from_view,
            clear_depth: camera.depth.clear_depth(),
            width: self.targets.width,
            height: self.targets.height,
            display: self.displayed,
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
        });
        if let Some(b) = &self.bound {
            u.sender2_stride = b.sender_resolution.stride();
            // A factor handed in stands for what lies beyond r, as the
            // renderer's maps do: the same slab for the ambient search.
            u.set_far_field(b.far_field.is_some(), &self.settings);
        }
        u
    }

    /// Rows 3 to 6 of the pass table, as [`crate::Renderer`] records them,
    /// on the bound inputs.
    fn record_rows(&self, rec: &mut Recorder) {
        let bound = self.bound.as_ref().expect("inputs bound");
        let b = &bound.binds;
        // Without layer inputs the search has one layer to read.
        let layers = if bound.layers.is_some() {
            self.settings.layers
        } else {
            1
        };
        let (f, s, t) = (&self.frame.bind_group, &self.settings, &self.targets);
        let rows = frame::EstimatorRows {
            sample_map: &self.sample_map,
            ssdo: &self.ssdo,
            ssao: &self.ssao,
            vb: &self.vb,
            blur: &self.blur,
            far_bounce: None,
            far_field: bound
                .far_field
                .as_ref()
                .map(|(_, bind)| frame::FarFieldApply {
                    pass: &self.far_field,
                    bind,
                    direct: &t.direct.view,
                }),
        };
        let out = frame::EstimatorOutputs {
            direct_raw: &t.direct_raw.view,
            indirect_raw: &t.indirect_raw.view,
            area: self.displayed,
        };
        let bounced = rows.record(rec, f, b, s, self.lookup(), layers, &out);
        // The temporal pass after rows 4 and 6, as in the renderer.
        if s.temporal {
            self.temporal
                .record(rec, f, &bound.history, bounced, self.displayed);
        }
        if !bounced {
            // No bounce this frame: `indirect` holds zero, not a stale one.
            clear(rec, "clear-indirect", &t.indirect.view);
        }
    }
}

/// Settings made in code skip [`Settings::set`]'s checks: an out-of-range
/// value (a zero thickness divides by zero in the search) is an error here.
fn check_settings(s: &Settings) -> Result<(), EffectError> {
    if !(1..=MAX_SAMPLES).contains(&s.samples) {
        return Err(EffectError::Samples(s.samples));
    }
    if s.extra_views != 0 {
        return Err(EffectError::Setting(format!(
            "extra_views = {} is not possible in the embedded effect: the extra views are rendered from the scene's meshes, which it does not have (set 0)",
            s.extra_views
        )));
    }
    s.validate().map_err(EffectError::Setting)
}

/// Checks one input texture against what its binding needs, so a misfit is
/// an error line rather than a wgpu validation panic.
fn check_input(
    input: &'static str,
    t: &wgpu::Texture,
    size: (u32, u32),
    depth: bool,
) -> Result<(), EffectError> {
    check_texture(input, t, size, if depth { 0 } else { 3 })
}

/// The packed layer-2 sender: [`crate::targets::SENDER2_FORMAT`] exactly.
fn check_sender(
    input: &'static str,
    t: &wgpu::Texture,
    size: (u32, u32),
) -> Result<(), EffectError> {
    let want = crate::targets::SENDER2_FORMAT;
    if t.format() != want {
        return Err(EffectError::Input {
            input,
            problem: format!("format {:?} is not {want:?}", t.format()),
        });
    }
    check_texture_shape(input, t, size)
}

/// The checks of [`check_input`], for a float-sampled colour input with at
/// least `components` channels; 0 asks for a depth format instead.
fn check_texture(
    input: &'static str,
    t: &wgpu::Texture,
    (width, height): (u32, u32),
    components: u8,
) -> Result<(), EffectError> {
    check_texture_shape(input, t, (width, height))?;
    let depth = components == 0;
    let format = t.format();
    let fits = if depth {
        format.sample_type(Some(wgpu::TextureAspect::DepthOnly), None)
            == Some(wgpu::TextureSampleType::Depth)
    } else {
        matches!(
            format.sample_type(None, None),
            Some(wgpu::TextureSampleType::Float { .. })
        ) && format.components() >= components
    };
    if !fits {
        let fail = |problem: String| Err(EffectError::Input { input, problem });
        let want = match components {
            0 => "a depth format (Depth32Float)",
            _ => "a float-sampled colour format with rgb (such as Rgba16Float)",
        };
        return fail(format!("format {format:?} is not {want}"));
    }
    Ok(())
}

/// The size, dimension, sample count and usage every input needs.
fn check_texture_shape(
    input: &'static str,
    t: &wgpu::Texture,
    (width, height): (u32, u32),
) -> Result<(), EffectError> {
    let fail = |problem: String| Err(EffectError::Input { input, problem });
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
    Ok(())
}

/// A pass that only clears `target` to zero.
fn clear(rec: &mut Recorder, name: &'static str, target: &wgpu::TextureView) {
    rec.render(name, &[util::cleared_attachment(target)], None, |_| {});
}

#[cfg(test)]
mod tests {
    use glam::camera::rh::proj::directx;

    use super::*;

    fn renderers() -> CameraMatrices {
        CameraMatrices::from_camera(&Camera::default(), 16, 9).unwrap()
    }

    #[test]
    fn the_four_perspective_forms_pass() {
        let view = renderers().view_from_world;
        let (fov, aspect, near, far) = (0.8, 1.5, 0.1, 50.0);
        for (proj, depth) in [
            (
                directx::perspective(fov, aspect, near, far),
                DepthConvention::Standard,
            ),
            (
                directx::perspective_infinite(fov, aspect, near),
                DepthConvention::Standard,
            ),
            (
                directx::perspective(fov, aspect, far, near),
                DepthConvention::Reversed,
            ),
            (
                directx::perspective_infinite_reverse(fov, aspect, near),
                DepthConvention::Reversed,
            ),
        ] {
            assert_eq!(CameraMatrices::new(view, proj, depth).validate(), Ok(()));
        }
        assert_eq!(renderers().validate(), Ok(()));
    }

    #[test]
    fn matrices_the_reconstruction_cannot_use_are_one_line_errors() {
        let good = renderers();
        let message = |c: CameraMatrices| match c.validate() {
            Err(e) => e.to_string(),
            Ok(()) => panic!("{c:?} passed"),
        };
        let ortho = directx::orthographic(-1.0, 1.0, -1.0, 1.0, 0.1, 10.0);
        let cases = [
            (
                CameraMatrices {
                    clip_from_view: ortho,
                    ..good
                },
                "not a perspective projection",
            ),
            (
                CameraMatrices {
                    clip_from_view: good.clip_from_view * 2.0,
                    ..good
                },
                "not a perspective projection",
            ),
            (
                CameraMatrices {
                    clip_from_view: Mat4::NAN,
                    ..good
                },
                "clip_from_view has a NaN",
            ),
            (
                CameraMatrices {
                    view_from_world: Mat4::from_scale(glam::Vec3::splat(2.0)),
                    ..good
                },
                "view_from_world is not a rotation",
            ),
            (
                CameraMatrices {
                    view_from_world: Mat4::from_scale(glam::Vec3::new(1.0, 1.0, -1.0)),
                    ..good
                },
                "view_from_world is not a rotation",
            ),
            (
                CameraMatrices {
                    depth: DepthConvention::Standard,
                    ..good
                },
                "reversed-Z projection but the depth convention is Standard",
            ),
            (
                CameraMatrices {
                    clip_from_view: directx::perspective(0.8, 1.0, 0.1, 10.0),
                    ..good
                },
                "standard-Z projection but the depth convention is Reversed",
            ),
        ];
        for (c, needle) in cases {
            let m = message(c);
            assert!(m.contains(needle) && !m.contains('\n'), "{m}");
        }
    }
}
