//! The render targets of one frame size: the G-buffer and every pass's
//! output, named as the views of docs/design.md section 4.3.

use crate::shadows::sun_shadow::sun_shadow_target;
use crate::util::HDR_FORMAT;
use crate::views::{DisplayRect, FrameExtent};

pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// View-space normal (xyz) and shininess (w).
pub const NORMAL_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// Linear albedo (rgb) and specular strength (a).
pub const ALBEDO_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// The depth-buffer values of the layers at each pixel, so that the search
/// reads all three in one texel: r layer 1 (a copy of `depth`), g the back
/// face closing layer 1's object, b layer 2 (the clear depth where none);
/// a layer 1's object (gbuffer.wgsl `object_code`, exact as a float; 0
/// where no geometry is).
pub const LAYER_DEPTHS_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;
/// Layer 2 as the bounce reads a sender, in one texel: x its unit
/// view-space normal (facing the camera) as common.wgsl `normal_code`, yzw
/// its outgoing diffuse radiance (its albedo times, over π, the irradiance
/// of the lights, shadowed, and of the environment, far-field shadowed
/// where `env_shadows` is on). At the bounce's resolution: with a
/// half-resolution bounce a texel per 2 x 2 block, in the top-left quarter
/// (common.wgsl `sender2_texel`).
pub const SENDER2_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;
/// Linear HDR copy of the displayed view, for EXR output.
pub const HDR_OUTPUT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;

pub struct Target {
    pub texture: wgpu::Texture,
    pub view: wgpu::TextureView,
}

impl Target {
    pub fn new(
        device: &wgpu::Device,
        label: &str,
        width: u32,
        height: u32,
        format: wgpu::TextureFormat,
        usage: wgpu::TextureUsages,
    ) -> Target {
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage,
            view_formats: &[],
        });
        let view = texture.create_view(&Default::default());
        Target { texture, view }
    }

    /// Bytes of GPU memory it occupies.
    pub fn bytes(&self) -> u64 {
        let s = self.texture.size();
        let bpp = self.texture.format().block_copy_size(None).unwrap_or(4) as u64;
        s.width as u64 * s.height as u64 * bpp
    }
}

/// The G-buffer of pass 1: what an application embedding the SSDO passes
/// hands over.
pub struct GBuffer {
    pub depth: Target,
    pub normal: Target,
    pub albedo: Target,
}

/// What `layers = 2` writes besides the G-buffer: the three layers' depths
/// and layer 1's object ids (layer 1's from the geometry pass, the back
/// face's and layer 2's from the layer passes), layer 2's normal and the
/// radiance it sends, and the depth buffer each peel tests against.
pub struct LayerTargets {
    pub depths: Target,
    /// `depths` as the geometry pass left it, what the back-face pass
    /// reads while it writes `depths`; then layer 2's surface (x its normal
    /// as common.wgsl `normal_code`, yzw its albedo) for `layer2-light`.
    pub scratch: Target,
    /// Layer 2 as a sender ([`SENDER2_FORMAT`]).
    pub sender2: Target,
    /// The depth test of the back-face and the layer-2 pass (not read).
    pub peel_depth: Target,
}

impl LayerTargets {
    /// The targets at the frame's size, or at 1 x 1 where `layers = 1`
    /// never writes or reads them (they are bound all the same).
    pub fn new(device: &wgpu::Device, width: u32, height: u32, in_use: bool) -> LayerTargets {
        let (width, height) = if in_use { (width, height) } else { (1, 1) };
        use wgpu::TextureUsages as U;
        let attach = U::RENDER_ATTACHMENT | U::TEXTURE_BINDING | U::COPY_SRC;
        let t = |label, format, usage| Target::new(device, label, width, height, format, usage);
        LayerTargets {
            depths: t("layer depths", LAYER_DEPTHS_FORMAT, attach),
            scratch: t(
                "layer 1 depth and object, then layer 2 surface",
                LAYER_DEPTHS_FORMAT,
                U::COPY_DST | U::TEXTURE_BINDING | U::RENDER_ATTACHMENT | U::COPY_SRC,
            ),
            sender2: t("sender2", SENDER2_FORMAT, attach),
            peel_depth: t("peel depth", DEPTH_FORMAT, U::RENDER_ATTACHMENT),
        }
    }

    fn all(&self) -> [&Target; 4] {
        [&self.depths, &self.scratch, &self.sender2, &self.peel_depth]
    }
}

/// Size of a half-resolution image: one texel per 2 x 2 block of pixels,
/// partial blocks at the right and bottom included.
pub fn half_size(width: u32, height: u32) -> (u32, u32) {
    (width.div_ceil(2), height.div_ceil(2))
}

/// An HDR target of [`half_size`]. The half-resolution bounce itself is drawn
/// into the top-left corner of the full-size `indirect-raw` (one target for
/// both resolutions, so switching needs no new bind groups).
pub fn half_target(device: &wgpu::Device, label: &str, width: u32, height: u32) -> Target {
    use wgpu::TextureUsages as U;
    let (w, h) = half_size(width, height);
    let usage = U::RENDER_ATTACHMENT | U::TEXTURE_BINDING | U::COPY_SRC;
    Target::new(device, label, w, h, HDR_FORMAT, usage)
}

/// All targets of a frame. Every one but `hdr` covers the rendered frame,
/// the displayed frame and its guard band ([`FrameExtent`]); `hdr` and
/// the display cover the displayed frame alone.
pub struct FrameTargets {
    /// Width and height of the rendered frame, pixels.
    pub width: u32,
    pub height: u32,
    /// The displayed part of it.
    pub display: DisplayRect,
    pub gbuffer: GBuffer,
    /// The senders' light the bounce reads: the lights' diffuse light and
    /// that of the sun taken out of the environment (env/sun.rs).
    pub light_diffuse: Target,
    /// The `light` view: the lights' diffuse and specular light.
    pub light: Target,
    /// The diffuse light of the sun taken out of the environment (env/sun.rs).
    pub env_sun: Target,
    /// That sun's visibility at half resolution (shadows/sun_shadow.rs).
    pub sun_shadow: Target,
    /// The far-field visibility factor of `direct` (shadows/far_field.rs).
    pub far_field: Target,
    pub direct_raw: Target,
    pub direct: Target,
    pub indirect_raw: Target,
    pub indirect: Target,
    /// Between the horizontal and the vertical blur.
    pub blur_scratch: Target,
    /// The blurred bounce at half resolution, before its upsampling.
    pub indirect_half: Target,
    pub sky: Target,
    pub hdr: Target,
    pub layers: LayerTargets,
}

impl FrameTargets {
    /// All targets of a frame of `extent`, the layer targets at its size
    /// only with `layers` (otherwise 1 x 1 stand-ins).
    pub fn new(device: &wgpu::Device, extent: &FrameExtent, layers: bool) -> FrameTargets {
        let (width, height) = (extent.width, extent.height);
        let display = extent.display;
        use wgpu::TextureUsages as U;
        let attach = U::RENDER_ATTACHMENT | U::TEXTURE_BINDING | U::COPY_SRC;
        // COPY_DST: the temporal pass copies its result into `direct` and
        // `indirect`.
        let intermediate = U::RENDER_ATTACHMENT | U::TEXTURE_BINDING | U::COPY_SRC | U::COPY_DST;
        let t = |label, format, usage| Target::new(device, label, width, height, format, usage);
        FrameTargets {
            width,
            height,
            display,
            gbuffer: GBuffer {
                depth: t("depth", DEPTH_FORMAT, attach),
                normal: t("normal", NORMAL_FORMAT, attach),
                albedo: t("albedo", ALBEDO_FORMAT, attach),
            },
            light_diffuse: t("light diffuse", HDR_FORMAT, intermediate),
            light: t("light", HDR_FORMAT, intermediate),
            env_sun: t("environment sun", HDR_FORMAT, intermediate),
            sun_shadow: sun_shadow_target(device, width, height),
            far_field: t("far-field visibility", HDR_FORMAT, attach),
            direct_raw: t("direct-raw", HDR_FORMAT, intermediate),
            direct: t("direct", HDR_FORMAT, intermediate),
            indirect_raw: t("indirect-raw", HDR_FORMAT, intermediate),
            indirect: t("indirect", HDR_FORMAT, intermediate),
            blur_scratch: t("blur scratch", HDR_FORMAT, intermediate),
            indirect_half: half_target(device, "indirect half", width, height),
            sky: t("sky", HDR_FORMAT, intermediate),
            hdr: Target::new(
                device,
                "hdr output",
                display.width,
                display.height,
                HDR_OUTPUT_FORMAT,
                U::RENDER_ATTACHMENT | U::COPY_SRC,
            ),
            layers: LayerTargets::new(device, width, height, layers),
        }
    }

    /// The rendered frame: its size and displayed part.
    pub fn extent(&self) -> FrameExtent {
        FrameExtent {
            width: self.width,
            height: self.height,
            display: self.display,
        }
    }

    /// GPU memory of all targets, bytes.
    pub fn bytes(&self) -> u64 {
        [
            &self.gbuffer.depth,
            &self.gbuffer.normal,
            &self.gbuffer.albedo,
            &self.light_diffuse,
            &self.light,
            &self.env_sun,
            &self.sun_shadow,
            &self.far_field,
            &self.direct_raw,
            &self.direct,
            &self.indirect_raw,
            &self.indirect,
            &self.blur_scratch,
            &self.indirect_half,
            &self.sky,
            &self.hdr,
        ]
        .iter()
        .chain(self.layers.all().iter())
        .map(|t| t.bytes())
        .sum()
    }
}
