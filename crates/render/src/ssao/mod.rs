//! The SSAO baseline (`--method ssao`) and unoccluded environment light
//! (`--method none`), both replacing passes 3 to 6. They write where SSDO
//! writes `direct-raw`, so the same blur and composite follow.

use crate::recorder::Recorder;
use crate::util::{self, HDR_FORMAT};
use crate::views::DisplayRect;

/// The passes that replace SSDO's rows 3 to 6: the SSAO baseline and the
/// unoccluded environment light of `--method none`.
pub struct SsaoPasses {
    layout: wgpu::BindGroupLayout,
    /// By layer count ([`crate::ssdo::layer_variant`]).
    ssao: [wgpu::RenderPipeline; 2],
    unoccluded: wgpu::RenderPipeline,
}

impl SsaoPasses {
    pub fn new(device: &wgpu::Device, frame_layout: &wgpu::BindGroupLayout) -> Self {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("ssao"),
            entries: &[
                util::depth_texture(0),
                util::float_texture(1),
                util::float_texture(2),
            ],
        });
        let module = util::shader_from(
            device,
            "ssao",
            &[util::OCCLUSION_WGSL, include_str!("ssao.wgsl")],
        );
        let pipeline = |entry_point, layers: usize| {
            util::fullscreen_variant(
                device,
                "ssao",
                &module,
                &util::Variant {
                    entry_point,
                    constants: &[("LAYERS", layers as f64)],
                },
                frame_layout,
                &layout,
                &[HDR_FORMAT],
            )
        };
        SsaoPasses {
            ssao: [pipeline("main", 1), pipeline("main", 2)],
            unoccluded: pipeline("unoccluded", 1),
            layout,
        }
    }

    /// Reads depth, normal and the layer depths (`layers = 2`).
    pub fn bind(
        &self,
        device: &wgpu::Device,
        depth: &wgpu::TextureView,
        normal: &wgpu::TextureView,
        layer_depths: &wgpu::TextureView,
    ) -> wgpu::BindGroup {
        util::texture_bind_group(device, "ssao", &self.layout, &[depth, normal, layer_depths])
    }

    /// SSAO × irradiance → `output` (the raw ambient term), over the
    /// displayed pixels `area`.
    pub fn record_ssao(
        &self,
        rec: &mut Recorder,
        frame: &wgpu::BindGroup,
        bind: &wgpu::BindGroup,
        layers: u32,
        output: &wgpu::TextureView,
        area: DisplayRect,
    ) {
        let pipeline = &self.ssao[crate::ssdo::layer_variant(layers)];
        util::draw_fullscreen_in(rec, "ssao", &[output], pipeline, frame, bind, Some(area));
    }

    /// Unoccluded irradiance → `output`, over the displayed pixels `area`.
    pub fn record_unoccluded(
        &self,
        rec: &mut Recorder,
        frame: &wgpu::BindGroup,
        bind: &wgpu::BindGroup,
        output: &wgpu::TextureView,
        area: DisplayRect,
    ) {
        let pipeline = &self.unoccluded;
        util::draw_fullscreen_in(
            rec,
            "unoccluded",
            &[output],
            pipeline,
            frame,
            bind,
            Some(area),
        );
    }
}
