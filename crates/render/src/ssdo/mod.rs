//! Passes 3 and 5: screen-space directional occlusion (direct) and its one
//! diffuse bounce (indirect). docs/design.md section 2 gives the estimators; the
//! shaders say how they are computed, and `cpu` is a port of the same maths
//! that the tests hold the shaders to.
//!
//! Inputs are plain textures, so an application with its own G-buffer can
//! run these passes: [`crate::embed::SsdoEffect`] wires them with the
//! environment, sample sets and blur they need (`examples/embed.rs`).

pub mod cpu;

use std::cell::OnceCell;

use crate::recorder::Recorder;
use crate::settings::Lookup;
use crate::util::{self, HDR_FORMAT};
use crate::views::DisplayRect;

/// What the SSDO passes read. Depth: a perspective depth buffer
/// (`Depth32Float`; the projection's constants go in the frame uniforms);
/// normal: unit view-space normals in rgb of a float texture; the bounce's
/// inputs: linear radiance in rgb.
pub struct SsdoInputs<'a> {
    pub depth: &'a wgpu::TextureView,
    pub normal: &'a wgpu::TextureView,
    /// Diffuse point-light radiance of the senders.
    pub light_diffuse: &'a wgpu::TextureView,
    /// Blurred direct light with albedo (pass 4's output).
    pub direct: &'a wgpu::TextureView,
    /// The layers ([`crate::targets::LayerTargets`]): the layer-1,
    /// back-face and layer-2 depths in one `Rgba32Float`, layer 2's normal
    /// and outgoing radiance packed ([`crate::targets::SENDER2_FORMAT`]).
    /// Read only by the `layers = 2` pipelines.
    pub layer_depths: &'a wgpu::TextureView,
    pub sender2: &'a wgpu::TextureView,
    /// Linear diffuse albedo in rgb: a sender hidden behind the surface
    /// the camera sees is given that surface's albedo.
    pub albedo: &'a wgpu::TextureView,
    /// The extra views the search consults (group 2,
    /// [`crate::views::extra::ExtraViews::search_group`]; one with no
    /// views where there are none).
    pub views: &'a wgpu::BindGroup,
}

/// The layout of the seven textures of [`SsdoInputs`] in binding order
/// (depth, normal, layer depths, light, direct, layer 2's sender, albedo): group 1
/// of the passes that search and bounce (SSDO's indirect, vb's).
pub(crate) fn inputs_layout(device: &wgpu::Device, label: &str) -> wgpu::BindGroupLayout {
    util::depth_and_float_textures_layout(device, label, 6)
}

/// The bind group of [`inputs_layout`] over `i`.
pub(crate) fn bind_inputs(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::BindGroupLayout,
    i: &SsdoInputs,
) -> wgpu::BindGroup {
    util::texture_bind_group(
        device,
        label,
        layout,
        &[
            i.depth,
            i.normal,
            i.layer_depths,
            i.light_diffuse,
            i.direct,
            i.sender2,
            i.albedo,
        ],
    )
}

/// The `LAYERS` pipeline constant of occlusion.wgsl for a layer count
/// (1 or 2), and the index of its pipeline variant.
pub(crate) fn layer_variant(layers: u32) -> usize {
    if layers >= 2 { 1 } else { 0 }
}

/// The `BEYOND` pipeline constant of ssdo/indirect.wgsl as an index: 1
/// where `bounce_reach` searches beyond r.
pub(crate) fn beyond_variant(bounce_reach: f32) -> usize {
    usize::from(bounce_reach > 1.0)
}

/// The `HIDDEN` pipeline constant of ssdo/indirect.wgsl as an index: 1
/// where `hidden_senders` estimates the senders the camera does not see.
pub(crate) fn hidden_variant(hidden_senders: bool) -> usize {
    usize::from(hidden_senders)
}

/// The `VIEWS` pipeline constant of occlusion.wgsl as an index: 1 where
/// the pass's search consults the extra views.
pub(crate) fn views_variant(views: bool) -> usize {
    usize::from(views)
}

pub struct SsdoPasses {
    direct_layout: wgpu::BindGroupLayout,
    indirect_layout: wgpu::BindGroupLayout,
    /// What the variants with the far-field bounce are made from, once
    /// one is first drawn.
    far: FarBounceVariants,
    /// Pass 3 for each layer count ([`layer_variant`]), without and with
    /// the extra views ([`views_variant`]) and for each resolved lookup
    /// ([`Lookup::shader_index`]): the pipeline constants `LAYERS`, `VIEWS`
    /// and `LOOKUP` compile only that search and lookup in.
    direct: [[Vec<wgpu::RenderPipeline>; 2]; 2],
    /// Pass 5 for each layer count, without and with the extra views,
    /// without and with the search beyond r (the pipeline constant
    /// `BEYOND`, [`beyond_variant`]) and without and with the estimate of
    /// the senders the camera does not see (`HIDDEN`, [`hidden_variant`]).
    indirect: [[[[wgpu::RenderPipeline; 2]; 2]; 2]; 2],
}

/// Pass 5 reading the far-field bounce's maps (group 3,
/// [`crate::shadows::far_bounce`]): the same variants as without, each
/// compiled the first time it is drawn (most frames never read the maps).
struct FarBounceVariants {
    device: wgpu::Device,
    layouts: [wgpu::BindGroupLayout; 4],
    module: OnceCell<wgpu::ShaderModule>,
    pipelines: [[[[OnceCell<wgpu::RenderPipeline>; 2]; 2]; 2]; 2],
}

impl FarBounceVariants {
    fn pipeline(
        &self,
        layers: usize,
        views: usize,
        beyond: usize,
        hidden: usize,
    ) -> &wgpu::RenderPipeline {
        self.pipelines[layers][views][beyond][hidden].get_or_init(|| {
            let module = self.module.get_or_init(|| {
                util::shader_from(
                    &self.device,
                    "ssdo indirect, far bounce",
                    &[
                        util::OCCLUSION_WGSL,
                        crate::shadows::far_bounce::LOOKUP_WGSL,
                        include_str!("indirect.wgsl"),
                    ],
                )
            });
            indirect_variant(
                &self.device,
                module,
                &self.layouts.each_ref(),
                [layers, views, beyond, hidden],
            )
        })
    }
}

/// Pass 5's pipeline for the variant indices [layers, views, beyond,
/// hidden] over the bind group layouts `layouts`.
fn indirect_variant(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    layouts: &[&wgpu::BindGroupLayout],
    [layers, views, beyond, hidden]: [usize; 4],
) -> wgpu::RenderPipeline {
    util::fullscreen_variant_groups(
        device,
        "ssdo indirect",
        module,
        &util::Variant {
            entry_point: "main",
            constants: &[
                ("LAYERS", (layers + 1) as f64),
                ("VIEWS", views as f64),
                ("BEYOND", beyond as f64),
                ("HIDDEN", hidden as f64),
            ],
        },
        layouts,
        &[HDR_FORMAT],
    )
}

pub struct SsdoBindings {
    direct: wgpu::BindGroup,
    indirect: wgpu::BindGroup,
    views: wgpu::BindGroup,
}

impl SsdoPasses {
    /// `far_bounce_layout`: group 3 of the bounce that reads the far-field
    /// bounce's maps ([`crate::shadows::far_bounce::FarBouncePass`]).
    pub fn new(
        device: &wgpu::Device,
        frame_layout: &wgpu::BindGroupLayout,
        far_bounce_layout: &wgpu::BindGroupLayout,
    ) -> Self {
        let direct_layout = util::depth_and_float_textures_layout(device, "ssdo direct", 2);
        let indirect_layout = inputs_layout(device, "ssdo indirect");
        let views_layout = crate::views::extra::search_layout(device);
        let direct_module = util::shader_from(
            device,
            "ssdo direct",
            &[util::OCCLUSION_WGSL, include_str!("direct.wgsl")],
        );
        let indirect_module = util::shader_from(
            device,
            "ssdo indirect",
            &[
                util::OCCLUSION_WGSL,
                crate::shadows::far_bounce::OFF_WGSL,
                include_str!("indirect.wgsl"),
            ],
        );
        let layers = |variant: usize| (variant + 1) as f64;
        let direct = std::array::from_fn(|variant| {
            std::array::from_fn(|views| {
                (0..=Lookup::Sh.shader_index())
                    .map(|index| {
                        util::fullscreen_variant_groups(
                            device,
                            "ssdo direct",
                            &direct_module,
                            &util::Variant {
                                entry_point: "main",
                                constants: &[
                                    ("LOOKUP", index as f64),
                                    ("LAYERS", layers(variant)),
                                    ("VIEWS", views as f64),
                                ],
                            },
                            &[frame_layout, &direct_layout, &views_layout],
                            &[HDR_FORMAT],
                        )
                    })
                    .collect()
            })
        });
        let indirect = std::array::from_fn(|layers| {
            std::array::from_fn(|views| {
                std::array::from_fn(|beyond| {
                    std::array::from_fn(|hidden| {
                        indirect_variant(
                            device,
                            &indirect_module,
                            &[frame_layout, &indirect_layout, &views_layout],
                            [layers, views, beyond, hidden],
                        )
                    })
                })
            })
        });
        let far = FarBounceVariants {
            device: device.clone(),
            layouts: [
                frame_layout.clone(),
                indirect_layout.clone(),
                views_layout.clone(),
                far_bounce_layout.clone(),
            ],
            module: OnceCell::new(),
            pipelines: Default::default(),
        };
        SsdoPasses {
            direct,
            indirect,
            direct_layout,
            indirect_layout,
            far,
        }
    }

    pub fn bind(&self, device: &wgpu::Device, i: &SsdoInputs) -> SsdoBindings {
        SsdoBindings {
            direct: util::texture_bind_group(
                device,
                "ssdo direct",
                &self.direct_layout,
                &[i.depth, i.normal, i.layer_depths],
            ),
            indirect: bind_inputs(device, "ssdo indirect", &self.indirect_layout, i),
            views: i.views.clone(),
        }
    }

    /// Pass 3: G-buffer, environment → `direct_raw`, over the displayed
    /// pixels `area`; `views`: the search consults the extra views.
    #[allow(clippy::too_many_arguments)]
    pub fn record_direct(
        &self,
        rec: &mut Recorder,
        frame: &wgpu::BindGroup,
        b: &SsdoBindings,
        lookup: Lookup,
        layers: u32,
        views: bool,
        direct_raw: &wgpu::TextureView,
        area: DisplayRect,
    ) {
        let pipelines = &self.direct[layer_variant(layers)][views_variant(views)];
        util::draw_fullscreen_groups(
            rec,
            "ssdo-direct",
            &[direct_raw],
            &pipelines[lookup.shader_index() as usize],
            &[frame, &b.direct, &b.views],
            Some(area),
        );
    }

    /// Pass 5: G-buffer, light + direct → `indirect_raw`, over the texels
    /// `area` (the displayed pixels, or at half resolution the texels that
    /// stand for them, [`DisplayRect::half`]); `views`: the search consults
    /// the extra views; `bounce_reach` and `hidden_senders` the settings;
    /// `far_bounce`: the far-field bounce's maps (their lookup group), when
    /// on.
    #[allow(clippy::too_many_arguments)]
    pub fn record_indirect(
        &self,
        rec: &mut Recorder,
        frame: &wgpu::BindGroup,
        b: &SsdoBindings,
        layers: u32,
        views: bool,
        bounce_reach: f32,
        hidden_senders: bool,
        far_bounce: Option<&wgpu::BindGroup>,
        indirect_raw: &wgpu::TextureView,
        area: DisplayRect,
    ) {
        let (l, v, bey, h) = (
            layer_variant(layers),
            views_variant(views),
            beyond_variant(bounce_reach),
            hidden_variant(hidden_senders),
        );
        match far_bounce {
            None => util::draw_fullscreen_groups(
                rec,
                "ssdo-indirect",
                &[indirect_raw],
                &self.indirect[l][v][bey][h],
                &[frame, &b.indirect, &b.views],
                Some(area),
            ),
            Some(maps) => util::draw_fullscreen_groups(
                rec,
                "ssdo-indirect",
                &[indirect_raw],
                self.far.pipeline(l, v, bey, h),
                &[frame, &b.indirect, &b.views, maps],
                Some(area),
            ),
        }
    }
}
