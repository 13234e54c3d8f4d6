//! Passes 4 and 6: the geometry-aware separable blur, which also multiplies
//! in the albedo that the estimators leave out.

use crate::recorder::Recorder;
use crate::util::{self, HDR_FORMAT};

pub struct BlurPass {
    layout: wgpu::BindGroupLayout,
    horizontal: wgpu::RenderPipeline,
    vertical_modulate: wgpu::RenderPipeline,
    modulate: wgpu::RenderPipeline,
}

/// Bind groups and targets of one blurred signal: input → scratch →
/// output, or input → output when only modulating.
pub struct BlurBindings {
    horizontal: wgpu::BindGroup,
    vertical: wgpu::BindGroup,
    scratch: wgpu::TextureView,
    output: wgpu::TextureView,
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
            ],
        });
        let module = util::shader(device, "blur", include_str!("blur.wgsl"));
        let p = |entry| {
            util::fullscreen_pipeline(
                device,
                "blur",
                &module,
                entry,
                frame_layout,
                &layout,
                &[HDR_FORMAT],
            )
        };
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
        let group = |src| {
            util::texture_bind_group(
                device,
                "blur",
                &self.layout,
                &[g.depth, g.normal, g.albedo, src],
            )
        };
        BlurBindings {
            horizontal: group(input),
            vertical: group(scratch),
            scratch: scratch.clone(),
            output: output.clone(),
        }
    }

    /// Blurs (or, with `blur` off, only modulates) as the pass named `name`.
    pub fn record(
        &self,
        rec: &mut Recorder,
        name: &'static str,
        frame: &wgpu::BindGroup,
        b: &BlurBindings,
        blur: bool,
    ) {
        if blur {
            util::draw_fullscreen(
                rec,
                name,
                &[&b.scratch],
                &self.horizontal,
                frame,
                &b.horizontal,
            );
            util::draw_fullscreen(
                rec,
                name,
                &[&b.output],
                &self.vertical_modulate,
                frame,
                &b.vertical,
            );
        } else {
            util::draw_fullscreen(
                rec,
                name,
                &[&b.output],
                &self.modulate,
                frame,
                &b.horizontal,
            );
        }
    }
}
