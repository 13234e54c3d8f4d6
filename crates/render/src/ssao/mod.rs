//! The SSAO baseline (`--method ssao`) and unoccluded environment light
//! (`--method none`), both replacing passes 3 to 6. They write where SSDO
//! writes `direct-raw`, so the same blur and composite follow.

use crate::recorder::Recorder;
use crate::util::{self, HDR_FORMAT};

/// The passes that replace SSDO's rows 3 to 6: the SSAO baseline and the
/// unoccluded environment light of `--method none`.
pub struct SsaoPasses {
    layout: wgpu::BindGroupLayout,
    ssao: wgpu::RenderPipeline,
    unoccluded: wgpu::RenderPipeline,
}

impl SsaoPasses {
    pub fn new(device: &wgpu::Device, frame_layout: &wgpu::BindGroupLayout) -> Self {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("ssao"),
            entries: &[util::depth_texture(0), util::float_texture(1)],
        });
        let module = util::shader_from(
            device,
            "ssao",
            &[util::OCCLUSION_WGSL, include_str!("ssao.wgsl")],
        );
        let pipeline = |entry| {
            util::fullscreen_pipeline(
                device,
                "ssao",
                &module,
                entry,
                frame_layout,
                &layout,
                &[HDR_FORMAT],
            )
        };
        SsaoPasses {
            ssao: pipeline("main"),
            unoccluded: pipeline("unoccluded"),
            layout,
        }
    }

    /// Reads depth and normal.
    pub fn bind(
        &self,
        device: &wgpu::Device,
        depth: &wgpu::TextureView,
        normal: &wgpu::TextureView,
    ) -> wgpu::BindGroup {
        util::texture_bind_group(device, "ssao", &self.layout, &[depth, normal])
    }

    /// SSAO × irradiance → `output` (the raw ambient term).
    pub fn record_ssao(
        &self,
        rec: &mut Recorder,
        frame: &wgpu::BindGroup,
        bind: &wgpu::BindGroup,
        output: &wgpu::TextureView,
    ) {
        util::draw_fullscreen(rec, "ssao", &[output], &self.ssao, frame, bind);
    }

    /// Unoccluded irradiance → `output`.
    pub fn record_unoccluded(
        &self,
        rec: &mut Recorder,
        frame: &wgpu::BindGroup,
        bind: &wgpu::BindGroup,
        output: &wgpu::TextureView,
    ) {
        util::draw_fullscreen(rec, "unoccluded", &[output], &self.unoccluded, frame, bind);
    }
}
