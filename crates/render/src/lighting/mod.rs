//! Pass 2, lighting: Blinn-Phong from the point lights into `light`
//! (diffuse and specular kept apart).

use crate::recorder::Recorder;
use crate::targets::FrameTargets;
use crate::util::{self, HDR_FORMAT};

pub struct LightingPass {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::RenderPipeline,
}

impl LightingPass {
    pub fn new(device: &wgpu::Device, frame_layout: &wgpu::BindGroupLayout) -> Self {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("lighting"),
            entries: &[
                util::depth_texture(0),
                util::float_texture(1),
                util::float_texture(2),
            ],
        });
        let module = util::shader(device, "lighting", include_str!("lighting.wgsl"));
        let pipeline = util::fullscreen_pipeline(
            device,
            "lighting",
            &module,
            "main",
            frame_layout,
            &layout,
            &[HDR_FORMAT, HDR_FORMAT],
        );
        LightingPass { layout, pipeline }
    }

    pub fn bind(&self, device: &wgpu::Device, t: &FrameTargets) -> wgpu::BindGroup {
        let g = &t.gbuffer;
        util::texture_bind_group(
            device,
            "lighting",
            &self.layout,
            &[&g.depth.view, &g.normal.view, &g.albedo.view],
        )
    }

    /// G-buffer → `light` (diffuse, specular).
    pub fn record(
        &self,
        rec: &mut Recorder,
        frame: &wgpu::BindGroup,
        bind: &wgpu::BindGroup,
        t: &FrameTargets,
    ) {
        util::draw_fullscreen(
            rec,
            "lighting",
            &[&t.light_diffuse.view, &t.light_specular.view],
            &self.pipeline,
            frame,
            bind,
        );
    }
}
