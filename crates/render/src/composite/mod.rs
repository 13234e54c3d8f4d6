//! Pass 8, composite: the chosen view, linear (for EXR) and tonemapped for
//! display.
//!
//! Two pipeline families share one bind group: the layer views (depth2,
//! depth-back, normal2) are drawn by a shader of their own, so that the
//! other views, the ones a frame shows with `layers = 1`, run a shader that
//! neither reads the layer textures nor branches over them (lavapipe pays for
//! untaken branches; docs/performance.md, the layers section).

use crate::recorder::Recorder;
use crate::settings::View;
use crate::targets::{FrameTargets, HDR_OUTPUT_FORMAT};
use crate::util;

pub struct CompositePass {
    layout: wgpu::BindGroupLayout,
    display: wgpu::RenderPipeline,
    display_hdr: wgpu::RenderPipeline,
    layer_display: wgpu::RenderPipeline,
    layer_display_hdr: wgpu::RenderPipeline,
    pub display_format: wgpu::TextureFormat,
}

impl CompositePass {
    pub fn new(
        device: &wgpu::Device,
        frame_layout: &wgpu::BindGroupLayout,
        display_format: wgpu::TextureFormat,
    ) -> Self {
        let layout = util::depth_and_float_textures_layout(device, "composite", 11);
        let module = util::shader(device, "composite", include_str!("composite.wgsl"));
        let pipeline = |entry: &str, targets: &[wgpu::TextureFormat]| {
            util::fullscreen_pipeline(
                device,
                "composite",
                &module,
                entry,
                frame_layout,
                &layout,
                targets,
            )
        };
        CompositePass {
            display: pipeline("fs_display", &[display_format]),
            display_hdr: pipeline("fs_display_hdr", &[display_format, HDR_OUTPUT_FORMAT]),
            layer_display: pipeline("fs_layer_display", &[display_format]),
            layer_display_hdr: pipeline(
                "fs_layer_display_hdr",
                &[display_format, HDR_OUTPUT_FORMAT],
            ),
            layout,
            display_format,
        }
    }

    pub fn bind(&self, device: &wgpu::Device, t: &FrameTargets) -> wgpu::BindGroup {
        let g = &t.gbuffer;
        util::texture_bind_group(
            device,
            "composite",
            &self.layout,
            &[
                &g.depth.view,
                &g.normal.view,
                &g.albedo.view,
                &t.light.view,
                &t.direct_raw.view,
                &t.direct.view,
                &t.indirect_raw.view,
                &t.indirect.view,
                &t.sky.view,
                &t.layers.depths.view,
                &t.layers.scratch.view,
                &t.env_sun.view,
            ],
        )
    }

    /// Draws `view` (the one the frame uniforms name) into `display` (and
    /// the linear value into `hdr`).
    pub fn record(
        &self,
        rec: &mut Recorder,
        view: View,
        frame: &wgpu::BindGroup,
        bind: &wgpu::BindGroup,
        display: &wgpu::TextureView,
        hdr: Option<&wgpu::TextureView>,
    ) {
        let attach = |view| {
            Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Store,
                },
            })
        };
        let mut targets = vec![attach(display)];
        if let Some(h) = hdr {
            targets.push(attach(h));
        }
        let pipeline = match (is_layer_view(view), hdr.is_some()) {
            (false, false) => &self.display,
            (false, true) => &self.display_hdr,
            (true, false) => &self.layer_display,
            (true, true) => &self.layer_display_hdr,
        };
        rec.render("composite", &targets, None, |pass| {
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, frame, &[]);
            pass.set_bind_group(1, bind, &[]);
            pass.draw(0..3, 0..1);
        });
    }
}

/// The views that read the layer textures, drawn by `fs_layer_*`.
fn is_layer_view(view: View) -> bool {
    matches!(view, View::Depth2 | View::DepthBack | View::Normal2)
}

/// The display transform of composite.wgsl on the CPU: exposure (stops),
/// the ACES fit, then sRGB encoding to bytes. Images made on the CPU (the
/// reference) go through this so they compare with the GPU's on equal terms.
pub fn display_srgb8(linear: [f32; 3], exposure: f32) -> [u8; 3] {
    let scale = 2f32.powf(exposure);
    linear.map(|c| {
        let x = (c * scale).max(0.0);
        let t = ((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14)).clamp(0.0, 1.0);
        let s = if t <= 0.003_130_8 {
            t * 12.92
        } else {
            1.055 * t.powf(1.0 / 2.4) - 0.055
        };
        (s * 255.0 + 0.5) as u8
    })
}
