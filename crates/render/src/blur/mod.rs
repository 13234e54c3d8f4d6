//! Passes 4 and 6: the geometry-aware separable blur, which also multiplies
//! in the albedo that the estimators leave out.

use crate::recorder::Recorder;
use crate::util::{self, HDR_FORMAT};

pub struct BlurPass {
    layout: wgpu::BindGroupLayout,
    horizontal: wgpu::ComputePipeline,
    vertical_modulate: wgpu::ComputePipeline,
    modulate: wgpu::ComputePipeline,
}

/// Bind groups for one blurred signal: input → scratch → output, and
/// input → output when only modulating.
pub struct BlurBindings {
    horizontal: wgpu::BindGroup,
    vertical: wgpu::BindGroup,
    modulate_only: wgpu::BindGroup,
}

/// The G-buffer views the blur weighs by.
pub struct BlurGeometry<'a> {
    pub depth: &'a wgpu::TextureView,
    pub normal: &'a wgpu::TextureView,
    pub albedo: &'a wgpu::TextureView,
}

impl BlurPass {
    pub fn new(device: &wgpu::Device, frame_layout: &wgpu::BindGroupLayout) -> Self {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("blur"),
            entries: &[
                util::depth_texture(0),
                util::float_texture(1),
                util::float_texture(2),
                util::float_texture(3),
                util::storage_output(4, HDR_FORMAT),
            ],
        });
        let module = util::shader(device, "blur", include_str!("blur.wgsl"));
        let p =
            |entry| util::compute_pipeline(device, "blur", &module, entry, frame_layout, &layout);
        BlurPass {
            horizontal: p("horizontal"),
            vertical_modulate: p("vertical_modulate"),
            modulate: p("modulate"),
            layout,
        }
    }

    pub fn bind(
        &self,
        device: &wgpu::Device,
        g: &BlurGeometry,
        input: &wgpu::TextureView,
        scratch: &wgpu::TextureView,
        output: &wgpu::TextureView,
    ) -> BlurBindings {
        let group = |src, dst| {
            util::texture_bind_group(
                device,
                "blur",
                &self.layout,
                &[g.depth, g.normal, g.albedo, src, dst],
            )
        };
        BlurBindings {
            horizontal: group(input, scratch),
            vertical: group(scratch, output),
            modulate_only: group(input, output),
        }
    }

    /// Blurs (or, with `blur` off, only modulates) in one pass named `name`.
    pub fn record(
        &self,
        rec: &mut Recorder,
        name: &'static str,
        frame: &wgpu::BindGroup,
        b: &BlurBindings,
        blur: bool,
        (width, height): (u32, u32),
    ) {
        rec.compute(name, |pass| {
            pass.set_bind_group(0, frame, &[]);
            if blur {
                pass.set_pipeline(&self.horizontal);
                pass.set_bind_group(1, &b.horizontal, &[]);
                util::dispatch_8x8(pass, width, height);
                pass.set_pipeline(&self.vertical_modulate);
                pass.set_bind_group(1, &b.vertical, &[]);
                util::dispatch_8x8(pass, width, height);
            } else {
                pass.set_pipeline(&self.modulate);
                pass.set_bind_group(1, &b.modulate_only, &[]);
                util::dispatch_8x8(pass, width, height);
            }
        });
    }
}
