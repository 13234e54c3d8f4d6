//! Method `vb`: directional occlusion of the environment and one bounce with
//! a visibility bitmask (Therrien, Levesque, Gilet 2023), in place of SSDO's
//! passes 3 and 5; the same blurs follow. docs/design.md ("The
//! visibility-bitmask method") gives the estimators, vb.wgsl how they are
//! computed, and `cpu` is a port of the same maths that the tests hold the
//! shaders to.

pub mod cpu;

use std::cell::OnceCell;

use crate::recorder::Recorder;
use crate::settings::Lookup;
use crate::ssdo::{self, SsdoInputs, layer_variant};
use crate::util::{self, HDR_FORMAT};
use crate::views::DisplayRect;

/// The slices S and the steps K along each side of a slice for N depth
/// reads per pixel: S = 2^⌊log2(N) / 2⌋ (about √N), K = max(1, N / 2S), so
/// 2 S K = N wherever 2 S divides N (every power of two from 2 on).
pub fn slices_and_steps(samples: u32) -> (u32, u32) {
    let slices = 1u32 << ((31 - samples.max(1).leading_zeros()) / 2);
    (slices, (samples / (2 * slices)).max(1))
}

pub struct VbPasses {
    layout: wgpu::BindGroupLayout,
    /// The direct pass for each layer count ([`layer_variant`]) and resolved
    /// lookup ([`Lookup::shader_index`]).
    direct: [Vec<wgpu::RenderPipeline>; 2],
    /// The bounce for each layer count.
    bounce: [wgpu::RenderPipeline; 2],
    /// The bounce reading the far-field bounce's maps.
    far: FarBounceVariants,
}

/// The bounce reading the far-field bounce's maps (group 3,
/// [`crate::shadows::far_bounce`]; group 2, SSDO's extra views, stays
/// empty), for each layer count, compiled the first time it is drawn.
struct FarBounceVariants {
    device: wgpu::Device,
    /// The frame's, vb's inputs, the empty group and the maps' lookup.
    layouts: [wgpu::BindGroupLayout; 4],
    no_views: wgpu::BindGroup,
    module: OnceCell<wgpu::ShaderModule>,
    pipelines: [OnceCell<wgpu::RenderPipeline>; 2],
}

impl FarBounceVariants {
    fn pipeline(&self, layers: usize) -> &wgpu::RenderPipeline {
        self.pipelines[layers].get_or_init(|| {
            let module = self.module.get_or_init(|| {
                util::shader_from(
                    &self.device,
                    "vb, far bounce",
                    &[
                        util::OCCLUSION_WGSL,
                        crate::shadows::far_bounce::LOOKUP_WGSL,
                        include_str!("vb.wgsl"),
                    ],
                )
            });
            util::fullscreen_variant_groups(
                &self.device,
                "vb",
                module,
                &util::Variant {
                    entry_point: "bounce",
                    constants: &[("LAYERS", (layers + 1) as f64)],
                },
                &self.layouts.each_ref(),
                &[HDR_FORMAT],
            )
        })
    }
}

impl VbPasses {
    /// `far_bounce_layout`: group 3 of the bounce that reads the far-field
    /// bounce's maps ([`crate::shadows::far_bounce::FarBouncePass`]).
    pub fn new(
        device: &wgpu::Device,
        frame_layout: &wgpu::BindGroupLayout,
        far_bounce_layout: &wgpu::BindGroupLayout,
    ) -> Self {
        let layout = ssdo::inputs_layout(device, "vb");
        let module = util::shader_from(
            device,
            "vb",
            &[
                util::OCCLUSION_WGSL,
                crate::shadows::far_bounce::OFF_WGSL,
                include_str!("vb.wgsl"),
            ],
        );
        let pipeline = |entry_point, constants: &[(&str, f64)]| {
            util::fullscreen_variant(
                device,
                "vb",
                &module,
                &util::Variant {
                    entry_point,
                    constants,
                },
                frame_layout,
                &layout,
                &[HDR_FORMAT],
            )
        };
        let layers = |variant: usize| (variant + 1) as f64;
        let direct = std::array::from_fn(|variant| {
            (0..=Lookup::Sh.shader_index())
                .map(|index| {
                    pipeline(
                        "main",
                        &[("LOOKUP", index as f64), ("LAYERS", layers(variant))],
                    )
                })
                .collect()
        });
        let bounce =
            std::array::from_fn(|variant| pipeline("bounce", &[("LAYERS", layers(variant))]));
        let empty = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("vb, no views"),
            entries: &[],
        });
        let no_views = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("vb, no views"),
            layout: &empty,
            entries: &[],
        });
        let far = FarBounceVariants {
            device: device.clone(),
            layouts: [
                frame_layout.clone(),
                layout.clone(),
                empty,
                far_bounce_layout.clone(),
            ],
            no_views,
            module: OnceCell::new(),
            pipelines: Default::default(),
        };
        VbPasses {
            layout,
            direct,
            bounce,
            far,
        }
    }

    /// Reads what SSDO's passes read ([`SsdoInputs`]) but the extra views:
    /// vb's slices march the main view alone.
    pub fn bind(&self, device: &wgpu::Device, i: &SsdoInputs) -> wgpu::BindGroup {
        ssdo::bind_inputs(device, "vb", &self.layout, i)
    }

    /// G-buffer, environment → `direct_raw`, over the displayed pixels
    /// `area` (the guard band is only read).
    #[allow(clippy::too_many_arguments)]
    pub fn record_direct(
        &self,
        rec: &mut Recorder,
        frame: &wgpu::BindGroup,
        bind: &wgpu::BindGroup,
        lookup: Lookup,
        layers: u32,
        direct_raw: &wgpu::TextureView,
        area: DisplayRect,
    ) {
        util::draw_fullscreen_in(
            rec,
            "vb",
            &[direct_raw],
            &self.direct[layer_variant(layers)][lookup.shader_index() as usize],
            frame,
            bind,
            Some(area),
        );
    }

    /// G-buffer, light + direct → `indirect_raw`, over the texels `area`
    /// (the displayed pixels, or at half resolution the texels that stand
    /// for them, as SSDO's bounce); `far_bounce`: the far-field bounce's
    /// maps (their lookup group), when on.
    #[allow(clippy::too_many_arguments)]
    pub fn record_bounce(
        &self,
        rec: &mut Recorder,
        frame: &wgpu::BindGroup,
        bind: &wgpu::BindGroup,
        layers: u32,
        far_bounce: Option<&wgpu::BindGroup>,
        indirect_raw: &wgpu::TextureView,
        area: DisplayRect,
    ) {
        let l = layer_variant(layers);
        match far_bounce {
            None => util::draw_fullscreen_in(
                rec,
                "vb-indirect",
                &[indirect_raw],
                &self.bounce[l],
                frame,
                bind,
                Some(area),
            ),
            Some(maps) => util::draw_fullscreen_groups(
                rec,
                "vb-indirect",
                &[indirect_raw],
                self.far.pipeline(l),
                &[frame, bind, &self.far.no_views, maps],
                Some(area),
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::slices_and_steps;

    #[test]
    fn slices_times_steps_is_the_depth_reads() {
        for n in [2, 4, 8, 16, 32, 64, 128, 256] {
            let (s, k) = slices_and_steps(n);
            assert_eq!(2 * s * k, n, "N = {n}");
            assert!(s * s <= n && 4 * s * s >= n, "N = {n}: {s} slices");
        }
        assert_eq!(slices_and_steps(16), (4, 2));
        assert_eq!(slices_and_steps(1), (1, 1));
        assert_eq!(slices_and_steps(12), (2, 3));
    }
}
