//! Method `vb`: directional occlusion of the environment and one bounce with
//! a visibility bitmask (Therrien, Levesque, Gilet 2023), in place of SSDO's
//! passes 3 and 5; the same blurs follow. docs/design.md ("The
//! visibility-bitmask method") gives the estimators, vb.wgsl how they are
//! computed, and `cpu` is a port of the same maths that the tests hold the
//! shaders to.

pub mod cpu;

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
}

impl VbPasses {
    pub fn new(device: &wgpu::Device, frame_layout: &wgpu::BindGroupLayout) -> Self {
        let layout = ssdo::inputs_layout(device, "vb");
        let module = util::shader_from(
            device,
            "vb",
            &[util::OCCLUSION_WGSL, include_str!("vb.wgsl")],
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
        VbPasses {
            layout,
            direct,
            bounce,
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
    /// for them, as SSDO's bounce).
    pub fn record_bounce(
        &self,
        rec: &mut Recorder,
        frame: &wgpu::BindGroup,
        bind: &wgpu::BindGroup,
        layers: u32,
        indirect_raw: &wgpu::TextureView,
        area: DisplayRect,
    ) {
        util::draw_fullscreen_in(
            rec,
            "vb-indirect",
            &[indirect_raw],
            &self.bounce[layer_variant(layers)],
            frame,
            bind,
            Some(area),
        );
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
