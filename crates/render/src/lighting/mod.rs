//! Pass 2, lighting: Blinn-Phong from the point and directional lights into
//! `light` (diffuse and specular kept apart), shadowed by the shadow maps
//! ([`crate::shadows`], bind group 2).

use crate::recorder::Recorder;
use crate::shadows;
use crate::targets::FrameTargets;
use crate::util::{self, HDR_FORMAT};

pub struct LightingPass {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::RenderPipeline,
}

impl LightingPass {
    pub fn new(
        device: &wgpu::Device,
        frame_layout: &wgpu::BindGroupLayout,
        shadow_layout: &wgpu::BindGroupLayout,
    ) -> Self {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("lighting"),
            entries: &[
                util::depth_texture(0),
                util::float_texture(1),
                util::float_texture(2),
            ],
        });
        let module = util::shader_from(
            device,
            "lighting",
            &[
                shadows::LOOKUP_WGSL,
                shadows::CONTACT_WGSL,
                include_str!("lighting.wgsl"),
            ],
        );
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("lighting"),
            bind_group_layouts: &[Some(frame_layout), Some(&layout), Some(shadow_layout)],
            ..Default::default()
        });
        let pipeline = util::fullscreen_pipeline_with(
            device,
            "lighting",
            &module,
            "main",
            Some(&pipeline_layout),
            &[HDR_FORMAT, HDR_FORMAT],
        );
        LightingPass { layout, pipeline }
    }

    pub fn bind(&self, device: &wgpu::Device, t: &FrameTargets) -> wgpu::BindGroup {
        let g = &t.gbuffer;
        util::texture_bind_group(
            device,
            "lighting",
            &self.layout,
            &[&g.depth.view, &g.normal.view, &g.albedo.view],
        )
    }

    /// G-buffer → `light` (diffuse, specular).
    pub fn record(
        &self,
        rec: &mut Recorder,
        frame: &wgpu::BindGroup,
        bind: &wgpu::BindGroup,
        shadow_lookups: &wgpu::BindGroup,
        t: &FrameTargets,
    ) {
        let attachment = |view| {
            Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                    store: wgpu::StoreOp::Store,
                },
            })
        };
        rec.render(
            "lighting",
            &[
                attachment(&t.light_diffuse.view),
                attachment(&t.light_specular.view),
            ],
            None,
            |pass| {
                pass.set_pipeline(&self.pipeline);
                pass.set_bind_group(0, frame, &[]);
                pass.set_bind_group(1, bind, &[]);
                pass.set_bind_group(2, shadow_lookups, &[]);
                pass.draw(0..3, 0..1);
            },
        );
    }
}
