//! Pass 7, sky: environment radiance where no geometry is.

use crate::recorder::Recorder;
use crate::util::{self, HDR_FORMAT};

pub struct SkyPass {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::ComputePipeline,
}

impl SkyPass {
    pub fn new(device: &wgpu::Device, frame_layout: &wgpu::BindGroupLayout) -> Self {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("sky"),
            entries: &[util::depth_texture(0), util::storage_output(1, HDR_FORMAT)],
        });
        let module = util::shader(device, "sky", include_str!("sky.wgsl"));
        let pipeline =
            util::compute_pipeline(device, "sky", &module, "main", frame_layout, &layout);
        SkyPass { layout, pipeline }
    }

    pub fn bind(
        &self,
        device: &wgpu::Device,
        depth: &wgpu::TextureView,
        sky: &wgpu::TextureView,
    ) -> wgpu::BindGroup {
        util::texture_bind_group(device, "sky", &self.layout, &[depth, sky])
    }

    pub fn record(
        &self,
        rec: &mut Recorder,
        frame: &wgpu::BindGroup,
        bind: &wgpu::BindGroup,
        (width, height): (u32, u32),
    ) {
        rec.compute("sky", |pass| {
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, frame, &[]);
            pass.set_bind_group(1, bind, &[]);
            util::dispatch_8x8(pass, width, height);
        });
    }
}
