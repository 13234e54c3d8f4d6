//! The layer passes behind layer 1 (`layers = 2`, docs/design.md section
//! 9.2): after pass 1, the scene is rasterised twice more against layer 1's
//! depth and object ids (which pass 1 wrote into the layer-depth target),
//! once for the back face closing each visible object (its
//! measured thickness) and once for layer 2, the nearest camera-facing
//! surface at least `layer_separation` behind layer 1, with its normal and
//! the radiance it sends in the bounce. layers.wgsl says how; the occluder
//! search (shaders/occlusion.wgsl) reads the result.

use crate::gbuffer::{self, GBUFFER_WGSL};
use crate::recorder::Recorder;
use crate::scene_gpu::SceneGpu;
use crate::targets::{GBuffer, LAYER_DEPTHS_FORMAT, LayerTargets, SENDER2_FORMAT};
use crate::util;

pub struct LayerPasses {
    layout: wgpu::BindGroupLayout,
    back: wgpu::RenderPipeline,
    layer2: wgpu::RenderPipeline,
}

impl LayerPasses {
    pub fn new(
        device: &wgpu::Device,
        frame_layout: &wgpu::BindGroupLayout,
        material_layout: &wgpu::BindGroupLayout,
    ) -> Self {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("layer 1"),
            entries: &[util::float_texture(0), util::float_texture(1)],
        });
        let module = util::shader_from(
            device,
            "layers",
            &[GBUFFER_WGSL, include_str!("layers.wgsl")],
        );
        let layouts = [Some(frame_layout), Some(material_layout), Some(&layout)];
        let channel = |write_mask| {
            Some(wgpu::ColorTargetState {
                format: LAYER_DEPTHS_FORMAT,
                blend: None,
                write_mask,
            })
        };
        let back = gbuffer::mesh_pipeline(
            device,
            "geometry-back",
            &module,
            &layouts,
            "vs_main",
            "fs_back",
            &[channel(wgpu::ColorWrites::GREEN | wgpu::ColorWrites::ALPHA)],
        );
        let layer2 = gbuffer::mesh_pipeline(
            device,
            "geometry-layer2",
            &module,
            &layouts,
            "vs_layer2",
            "fs_layer2",
            &[
                channel(wgpu::ColorWrites::BLUE),
                Some(SENDER2_FORMAT.into()),
            ],
        );
        LayerPasses {
            layout,
            back,
            layer2,
        }
    }

    /// Reads layer 1's depth and objects (the copy of the layer-depth
    /// target the passes make first) and its normals.
    pub fn bind(
        &self,
        device: &wgpu::Device,
        gbuffer: &GBuffer,
        layers: &LayerTargets,
    ) -> wgpu::BindGroup {
        util::texture_bind_group(
            device,
            "layer 1",
            &self.layout,
            &[&layers.layer1.view, &gbuffer.normal.view],
        )
    }

    /// The back-face pass, then layer 2 → `layers`. Timed with the first,
    /// a copy of layer 1's depth and objects for both to read.
    pub fn record(
        &self,
        rec: &mut Recorder,
        frame: &wgpu::BindGroup,
        layer1: &wgpu::BindGroup,
        scene: &SceneGpu,
        layers: &LayerTargets,
    ) {
        let none = wgpu::Color::TRANSPARENT;
        // The geometry pass wrote layer 1's depth into the layer-depth
        // target and cleared the rest to the empty depth: each pass here
        // fills its own channel.
        let keep = || {
            Some(wgpu::RenderPassColorAttachment {
                view: &layers.depths.view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Load,
                    store: wgpu::StoreOp::Store,
                },
            })
        };
        let texture = &layers.depths.texture;
        rec.encoder().copy_texture_to_texture(
            texture.as_image_copy(),
            layers.layer1.texture.as_image_copy(),
            texture.size(),
        );
        rec.render(
            "geometry-back",
            &[keep()],
            gbuffer::cleared_depth(&layers.peel_depth.view),
            |pass| {
                pass.set_pipeline(&self.back);
                pass.set_bind_group(0, frame, &[]);
                pass.set_bind_group(2, layer1, &[]);
                gbuffer::draw_objects(pass, scene);
            },
        );
        rec.render(
            "geometry-layer2",
            &[keep(), gbuffer::cleared(&layers.sender2.view, none)],
            gbuffer::cleared_depth(&layers.peel_depth.view),
            |pass| {
                pass.set_pipeline(&self.layer2);
                pass.set_bind_group(0, frame, &[]);
                pass.set_bind_group(2, layer1, &[]);
                gbuffer::draw_objects(pass, scene);
            },
        );
    }
}
