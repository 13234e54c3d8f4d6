//! Passes 3 and 5: screen-space directional occlusion (direct) and its one
//! diffuse bounce (indirect). DESIGN.md section 2 gives the estimators; the
//! shaders say how they are computed, and `cpu` is a port of the same maths
//! that the tests hold the shaders to.
//!
//! Inputs are plain textures, so an application with its own G-buffer can
//! run these passes: see [`SsdoInputs`].

pub mod cpu;

use crate::recorder::Recorder;
use crate::util::{self, HDR_FORMAT};

/// What the SSDO passes read and write. Depth: any perspective depth buffer
/// (`Depth32Float`, the projection's constants go in the frame uniforms);
/// normal: unit view-space normals in rgb of a float texture; the light and
/// direct inputs of the bounce: linear radiance, rgb.
pub struct SsdoInputs<'a> {
    pub depth: &'a wgpu::TextureView,
    pub normal: &'a wgpu::TextureView,
    /// Pass 3's output, `direct-raw`.
    pub direct_raw: &'a wgpu::TextureView,
    /// Diffuse point-light radiance of the senders.
    pub light_diffuse: &'a wgpu::TextureView,
    /// Blurred direct light with albedo (pass 4's output).
    pub direct: &'a wgpu::TextureView,
    /// Pass 5's output, `indirect-raw`.
    pub indirect_raw: &'a wgpu::TextureView,
}

pub struct SsdoPasses {
    direct_layout: wgpu::BindGroupLayout,
    indirect_layout: wgpu::BindGroupLayout,
    direct: wgpu::ComputePipeline,
    indirect: wgpu::ComputePipeline,
}

pub struct SsdoBindings {
    direct: wgpu::BindGroup,
    indirect: wgpu::BindGroup,
}

impl SsdoPasses {
    pub fn new(device: &wgpu::Device, frame_layout: &wgpu::BindGroupLayout) -> Self {
        let direct_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("ssdo direct"),
            entries: &[
                util::depth_texture(0),
                util::float_texture(1),
                util::storage_output(2, HDR_FORMAT),
            ],
        });
        let indirect_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("ssdo indirect"),
            entries: &[
                util::depth_texture(0),
                util::float_texture(1),
                util::float_texture(2),
                util::float_texture(3),
                util::storage_output(4, HDR_FORMAT),
            ],
        });
        let direct_module = util::shader(device, "ssdo direct", include_str!("direct.wgsl"));
        let indirect_module = util::shader(device, "ssdo indirect", include_str!("indirect.wgsl"));
        SsdoPasses {
            direct: util::compute_pipeline(
                device,
                "ssdo direct",
                &direct_module,
                "main",
                frame_layout,
                &direct_layout,
            ),
            indirect: util::compute_pipeline(
                device,
                "ssdo indirect",
                &indirect_module,
                "main",
                frame_layout,
                &indirect_layout,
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
                &[i.depth, i.normal, i.direct_raw],
            ),
            indirect: util::texture_bind_group(
                device,
                "ssdo indirect",
                &self.indirect_layout,
                &[i.depth, i.normal, i.light_diffuse, i.direct, i.indirect_raw],
            ),
        }
    }

    /// Pass 3 into `direct-raw`.
    pub fn record_direct(
        &self,
        rec: &mut Recorder,
        frame: &wgpu::BindGroup,
        b: &SsdoBindings,
        (width, height): (u32, u32),
    ) {
        rec.compute("ssdo-direct", |pass| {
            pass.set_pipeline(&self.direct);
            pass.set_bind_group(0, frame, &[]);
            pass.set_bind_group(1, &b.direct, &[]);
            util::dispatch_8x8(pass, width, height);
        });
    }

    /// Pass 5 into `indirect-raw`.
    pub fn record_indirect(
        &self,
        rec: &mut Recorder,
        frame: &wgpu::BindGroup,
        b: &SsdoBindings,
        (width, height): (u32, u32),
    ) {
        rec.compute("ssdo-indirect", |pass| {
            pass.set_pipeline(&self.indirect);
            pass.set_bind_group(0, frame, &[]);
            pass.set_bind_group(1, &b.indirect, &[]);
            util::dispatch_8x8(pass, width, height);
        });
    }
}
