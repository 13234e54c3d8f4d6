//! The `sun-shadow` pass: the environment sun's shadow (env/sun.rs) at half
//! resolution. The sky's disc is 5.5° across, so its penumbrae are wide and
//! smooth, and its soft lookup (the blocker search and the filter,
//! lookup.wgsl) is the dearest part of the lighting pass; here it runs once
//! per 2 x 2 block, at the block's top-left pixel, and the lighting pass
//! upsamples it with the bilinear weights of the texels that lie on the
//! pixel's own plane (lighting.wgsl `env_sun_seen`), so the shadow stays
//! sharp across depth edges.

use crate::recorder::Recorder;
use crate::targets::{Target, half_size};
use crate::util;

/// shadows/sun_shadow.wgsl.
pub const SUN_SHADOW_WGSL: &str = include_str!("sun_shadow.wgsl");

/// The target's format: the sun's visibility and the depth-buffer value of
/// the pixel it was computed at (the upsampling's plane test), exactly.
pub const SUN_SHADOW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rg32Float;

/// The half-resolution target of a frame of `width` x `height`.
pub fn sun_shadow_target(device: &wgpu::Device, width: u32, height: u32) -> Target {
    use wgpu::TextureUsages as U;
    let (w, h) = half_size(width, height);
    let usage = U::RENDER_ATTACHMENT | U::TEXTURE_BINDING | U::COPY_SRC;
    Target::new(device, "sun shadow", w, h, SUN_SHADOW_FORMAT, usage)
}

pub struct SunShadowPass {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::RenderPipeline,
}

impl SunShadowPass {
    /// `lookup_layout`: [`super::ShadowPass::lookup_layout`].
    pub fn new(
        device: &wgpu::Device,
        frame_layout: &wgpu::BindGroupLayout,
        lookup_layout: &wgpu::BindGroupLayout,
    ) -> SunShadowPass {
        let layout = util::depth_and_float_textures_layout(device, "sun-shadow", 1);
        let module =
            util::shader_from(device, "sun-shadow", &[super::LOOKUP_WGSL, SUN_SHADOW_WGSL]);
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("sun-shadow"),
            bind_group_layouts: &[Some(frame_layout), Some(&layout), Some(lookup_layout)],
            ..Default::default()
        });
        let pipeline = util::fullscreen_pipeline_with(
            device,
            "sun-shadow",
            &module,
            "main",
            Some(&pipeline_layout),
            &[SUN_SHADOW_FORMAT],
        );
        SunShadowPass { layout, pipeline }
    }

    pub fn bind(
        &self,
        device: &wgpu::Device,
        depth: &wgpu::TextureView,
        normal: &wgpu::TextureView,
    ) -> wgpu::BindGroup {
        util::texture_bind_group(device, "sun-shadow", &self.layout, &[depth, normal])
    }

    /// depth, normal and the shadow lookups (the environment sun is the
    /// last directional light) → `target`, the sun's visibility per 2 x 2
    /// block.
    pub fn record(
        &self,
        rec: &mut Recorder,
        frame: &wgpu::BindGroup,
        bind: &wgpu::BindGroup,
        lookups: &wgpu::BindGroup,
        target: &wgpu::TextureView,
    ) {
        util::draw_fullscreen_groups(
            rec,
            "sun-shadow",
            &[target],
            &self.pipeline,
            &[frame, bind, lookups],
            None,
        );
    }
}
