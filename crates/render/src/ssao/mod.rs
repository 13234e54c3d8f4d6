//! The SSAO baseline (`--method ssao`) and unoccluded environment light
//! (`--method none`), both replacing passes 3 to 6. They write where SSDO
//! writes `direct-raw`, so the same blur and composite follow.

use crate::recorder::Recorder;
use crate::util::{self, HDR_FORMAT};

pub struct AmbientPasses {
    layout: wgpu::BindGroupLayout,
    ssao: wgpu::ComputePipeline,
    unoccluded: wgpu::ComputePipeline,
}

impl AmbientPasses {
    pub fn new(device: &wgpu::Device, frame_layout: &wgpu::BindGroupLayout) -> Self {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("ssao"),
            entries: &[
                util::depth_texture(0),
                util::float_texture(1),
                util::storage_output(2, HDR_FORMAT),
            ],
        });
        let module = util::shader(device, "ssao", include_str!("ssao.wgsl"));
        AmbientPasses {
            ssao: util::compute_pipeline(device, "ssao", &module, "main", frame_layout, &layout),
            unoccluded: util::compute_pipeline(
                device,
                "unoccluded",
                &module,
                "unoccluded",
                frame_layout,
                &layout,
            ),
            layout,
        }
    }

    /// Reads depth and normal, writes `output` (the raw ambient term).
    pub fn bind(
        &self,
        device: &wgpu::Device,
        depth: &wgpu::TextureView,
        normal: &wgpu::TextureView,
        output: &wgpu::TextureView,
    ) -> wgpu::BindGroup {
        util::texture_bind_group(device, "ssao", &self.layout, &[depth, normal, output])
    }

    pub fn record_ssao(
        &self,
        rec: &mut Recorder,
        frame: &wgpu::BindGroup,
        bind: &wgpu::BindGroup,
        (width, height): (u32, u32),
    ) {
        rec.compute("ssao", |pass| {
            pass.set_pipeline(&self.ssao);
            pass.set_bind_group(0, frame, &[]);
            pass.set_bind_group(1, bind, &[]);
            util::dispatch_8x8(pass, width, height);
        });
    }

    pub fn record_unoccluded(
        &self,
        rec: &mut Recorder,
        frame: &wgpu::BindGroup,
        bind: &wgpu::BindGroup,
        (width, height): (u32, u32),
    ) {
        rec.compute("unoccluded", |pass| {
            pass.set_pipeline(&self.unoccluded);
            pass.set_bind_group(0, frame, &[]);
            pass.set_bind_group(1, bind, &[]);
            util::dispatch_8x8(pass, width, height);
        });
    }
}
