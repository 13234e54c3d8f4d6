//! The SSAO baseline (`--method ssao`) and unoccluded environment light
//! (`--method none`), both replacing passes 3 to 6. They write where SSDO
//! writes `direct-raw`, so the same blur and composite follow.

use crate::recorder::Recorder;
use crate::util::{self, HDR_FORMAT};
use crate::views::DisplayRect;

/// The passes that replace SSDO's rows 3 to 6: the SSAO baseline and the
/// unoccluded environment light of `--method none`.
/// What the SSAO baseline reads: depth, normal and the layer depths, and
/// the extra views its search consults as SSDO's does.
pub struct SsaoBindings {
    textures: wgpu::BindGroup,
    views: wgpu::BindGroup,
}

pub struct SsaoPasses {
    layout: wgpu::BindGroupLayout,
    /// By layer count ([`crate::ssdo::layer_variant`]), without and with
    /// the extra views ([`crate::ssdo::views_variant`]).
    ssao: [[wgpu::RenderPipeline; 2]; 2],
    unoccluded: wgpu::RenderPipeline,
}

impl SsaoPasses {
    pub fn new(device: &wgpu::Device, frame_layout: &wgpu::BindGroupLayout) -> Self {
        let layout = util::depth_and_float_textures_layout(device, "ssao", 2);
        let module = util::shader_from(
            device,
            "ssao",
            &[util::OCCLUSION_WGSL, include_str!("ssao.wgsl")],
        );
        let views_layout = crate::views::extra::search_layout(device);
        let pipeline = |entry_point, layers: usize, views: bool, searches: bool| {
            let with_views = [frame_layout, &layout, &views_layout];
            util::fullscreen_variant_groups(
                device,
                "ssao",
                &module,
                &util::Variant {
                    entry_point,
                    constants: &[
                        ("LAYERS", layers as f64),
                        ("VIEWS", f64::from(u8::from(views))),
                    ],
                },
                &with_views[..if searches { 3 } else { 2 }],
                &[HDR_FORMAT],
            )
        };
        SsaoPasses {
            ssao: std::array::from_fn(|variant| {
                std::array::from_fn(|views| pipeline("main", variant + 1, views == 1, true))
            }),
            unoccluded: pipeline("unoccluded", 1, false, false),
            layout,
        }
    }

    /// Reads depth, normal and the layer depths (`layers = 2`), and the
    /// extra views (group 2, as SSDO's search).
    pub fn bind(
        &self,
        device: &wgpu::Device,
        depth: &wgpu::TextureView,
        normal: &wgpu::TextureView,
        layer_depths: &wgpu::TextureView,
        views: &wgpu::BindGroup,
    ) -> SsaoBindings {
        SsaoBindings {
            textures: util::texture_bind_group(
                device,
                "ssao",
                &self.layout,
                &[depth, normal, layer_depths],
            ),
            views: views.clone(),
        }
    }

    /// SSAO × irradiance → `output` (the raw ambient term), over the
    /// displayed pixels `area`; `views`: the search consults the extra
    /// views.
    #[allow(clippy::too_many_arguments)]
    pub fn record_ssao(
        &self,
        rec: &mut Recorder,
        frame: &wgpu::BindGroup,
        bind: &SsaoBindings,
        layers: u32,
        views: bool,
        output: &wgpu::TextureView,
        area: DisplayRect,
    ) {
        let pipeline =
            &self.ssao[crate::ssdo::layer_variant(layers)][crate::ssdo::views_variant(views)];
        let groups = [frame, &bind.textures, &bind.views];
        util::draw_fullscreen_groups(rec, "ssao", &[output], pipeline, &groups, Some(area));
    }

    /// Unoccluded irradiance → `output`, over the displayed pixels `area`.
    pub fn record_unoccluded(
        &self,
        rec: &mut Recorder,
        frame: &wgpu::BindGroup,
        bind: &SsaoBindings,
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
            &bind.textures,
            Some(area),
        );
    }
}
