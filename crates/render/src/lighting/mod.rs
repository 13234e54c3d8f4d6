//! Pass 2, lighting: Blinn-Phong from the point lights into `light`
//! (diffuse and specular kept apart).

use crate::recorder::Recorder;
use crate::targets::FrameTargets;
use crate::util::{self, HDR_FORMAT};

pub struct LightingPass {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::ComputePipeline,
}

impl LightingPass {
    pub fn new(device: &wgpu::Device, frame_layout: &wgpu::BindGroupLayout) -> Self {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("lighting"),
            entries: &[
                util::depth_texture(0),
                util::float_texture(1),
                util::float_texture(2),
                util::storage_output(3, HDR_FORMAT),
                util::storage_output(4, HDR_FORMAT),
            ],
        });
        let module = util::shader(device, "lighting", include_str!("lighting.wgsl"));
        let pipeline =
            util::compute_pipeline(device, "lighting", &module, "main", frame_layout, &layout);
        LightingPass { layout, pipeline }
    }

    pub fn bind(&self, device: &wgpu::Device, t: &FrameTargets) -> wgpu::BindGroup {
        let g = &t.gbuffer;
        util::texture_bind_group(
            device,
            "lighting",
            &self.layout,
            &[
                &g.depth.view,
                &g.normal.view,
                &g.albedo.view,
                &t.light_diffuse.view,
                &t.light_specular.view,
            ],
        )
    }

    pub fn record(
        &self,
        rec: &mut Recorder,
        frame: &wgpu::BindGroup,
        bind: &wgpu::BindGroup,
        (width, height): (u32, u32),
    ) {
        rec.compute("lighting", |pass| {
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, frame, &[]);
            pass.set_bind_group(1, bind, &[]);
            util::dispatch_8x8(pass, width, height);
        });
    }
}
