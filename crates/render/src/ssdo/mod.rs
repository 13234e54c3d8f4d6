//! Passes 3 and 5: screen-space directional occlusion (direct) and its one
//! diffuse bounce (indirect). docs/design.md section 2 gives the estimators; the
//! shaders say how they are computed, and `cpu` is a port of the same maths
//! that the tests hold the shaders to.
//!
//! Inputs are plain textures, so an application with its own G-buffer can
//! run these passes: [`crate::embed::SsdoEffect`] wires them with the
//! environment, sample sets and blur they need (`examples/embed.rs`).

pub mod cpu;

use crate::recorder::Recorder;
use crate::settings::Lookup;
use crate::util::{self, HDR_FORMAT};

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
}

pub struct SsdoPasses {
    direct_layout: wgpu::BindGroupLayout,
    indirect_layout: wgpu::BindGroupLayout,
    /// Pass 3 for each resolved lookup, by [`Lookup::shader_index`]: the
    /// pipeline constant `LOOKUP` compiles only that lookup in.
    direct: Vec<wgpu::RenderPipeline>,
    indirect: wgpu::RenderPipeline,
}

pub struct SsdoBindings {
    direct: wgpu::BindGroup,
    indirect: wgpu::BindGroup,
}

impl SsdoPasses {
    pub fn new(device: &wgpu::Device, frame_layout: &wgpu::BindGroupLayout) -> Self {
        let direct_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("ssdo direct"),
            entries: &[util::depth_texture(0), util::float_texture(1)],
        });
        let indirect_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("ssdo indirect"),
            entries: &[
                util::depth_texture(0),
                util::float_texture(1),
                util::float_texture(2),
                util::float_texture(3),
            ],
        });
        let direct_module = util::shader_from(
            device,
            "ssdo direct",
            &[util::OCCLUSION_WGSL, include_str!("direct.wgsl")],
        );
        let indirect_module = util::shader_from(
            device,
            "ssdo indirect",
            &[util::OCCLUSION_WGSL, include_str!("indirect.wgsl")],
        );
        let direct = (0..=Lookup::Sh.shader_index())
            .map(|index| {
                util::fullscreen_variant(
                    device,
                    "ssdo direct",
                    &direct_module,
                    &util::Variant {
                        entry_point: "main",
                        constants: &[("LOOKUP", index as f64)],
                    },
                    frame_layout,
                    &direct_layout,
                    &[HDR_FORMAT],
                )
            })
            .collect();
        SsdoPasses {
            direct,
            indirect: util::fullscreen_pipeline(
                device,
                "ssdo indirect",
                &indirect_module,
                "main",
                frame_layout,
                &indirect_layout,
                &[HDR_FORMAT],
            ),
            direct_layout,
            indirect_layout,
        }
    }

    pub fn bind(&self, device: &wgpu::Device, i: &SsdoInputs) -> SsdoBindings {
        SsdoBindings {
            direct: util::texture_bind_group(
                device,
                "ssdo direct",
                &self.direct_layout,
                &[i.depth, i.normal],
            ),
            indirect: util::texture_bind_group(
                device,
                "ssdo indirect",
                &self.indirect_layout,
                &[i.depth, i.normal, i.light_diffuse, i.direct],
            ),
        }
    }

    /// Pass 3: G-buffer, environment → `direct_raw`.
    pub fn record_direct(
        &self,
        rec: &mut Recorder,
        frame: &wgpu::BindGroup,
        b: &SsdoBindings,
        lookup: Lookup,
        direct_raw: &wgpu::TextureView,
    ) {
        util::draw_fullscreen(
            rec,
            "ssdo-direct",
            &[direct_raw],
            &self.direct[lookup.shader_index() as usize],
            frame,
            &b.direct,
        );
    }

    /// Pass 5: G-buffer, light + direct → `indirect_raw` (into its top-left
    /// `area` at half resolution).
    pub fn record_indirect(
        &self,
        rec: &mut Recorder,
        frame: &wgpu::BindGroup,
        b: &SsdoBindings,
        indirect_raw: &wgpu::TextureView,
        area: Option<(u32, u32)>,
    ) {
        util::draw_fullscreen_in(
            rec,
            "ssdo-indirect",
            &[indirect_raw],
            &self.indirect,
            frame,
            &b.indirect,
            area,
        );
    }
}
