//! Pass 7, sky: environment radiance where no geometry is.

use crate::recorder::Recorder;
use crate::util::{self, HDR_FORMAT};
use crate::views::DisplayRect;

pub struct SkyPass {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::RenderPipeline,
}

impl SkyPass {
    pub fn new(device: &wgpu::Device, frame_layout: &wgpu::BindGroupLayout) -> Self {
        let layout = util::depth_and_float_textures_layout(device, "sky", 0);
        let module = util::shader(device, "sky", include_str!("sky.wgsl"));
        let pipeline = util::fullscreen_pipeline(
            device,
            "sky",
            &module,
            "main",
            frame_layout,
            &layout,
            &[HDR_FORMAT],
        );
        SkyPass { layout, pipeline }
    }

    pub fn bind(&self, device: &wgpu::Device, depth: &wgpu::TextureView) -> wgpu::BindGroup {
        util::texture_bind_group(device, "sky", &self.layout, &[depth])
    }

    /// Depth, environment → `sky`, over the displayed pixels `area`.
    pub fn record(
        &self,
        rec: &mut Recorder,
        frame: &wgpu::BindGroup,
        bind: &wgpu::BindGroup,
        sky: &wgpu::TextureView,
        area: DisplayRect,
    ) {
        let pipeline = &self.pipeline;
        util::draw_fullscreen_in(rec, "sky", &[sky], pipeline, frame, bind, Some(area));
    }
}
