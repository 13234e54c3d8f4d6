//! The layer passes behind layer 1 (`layers = 2`, docs/design.md section
//! 9.2): after pass 1, the scene is rasterised twice more against layer 1's
//! depth and object ids (which pass 1 wrote into the layer-depth target),
//! its back faces alone for the back face closing each visible object (its
//! measured thickness) and its front faces alone for layer 2, the nearest
//! camera-facing surface at least `layer_separation` behind layer 1; then a
//! full-screen pass lights layer 2 for the bounce at the bounce's
//! resolution, its lights shadowed by the shadow maps and its environment
//! light by the far-field maps (`env_shadows`). layers.wgsl and
//! layer2_light.wgsl say how; the occluder search (shaders/occlusion.wgsl)
//! reads the result.

use crate::gbuffer::{self, GBUFFER_WGSL};
use crate::recorder::Recorder;
use crate::scene_gpu::SceneGpu;
use crate::shadows;
use crate::targets::{GBuffer, LAYER_DEPTHS_FORMAT, LayerTargets, SENDER2_FORMAT};
use crate::util;
use crate::views::DisplayRect;

pub struct LayerPasses {
    back_layout: wgpu::BindGroupLayout,
    layer2_layout: wgpu::BindGroupLayout,
    light_layout: wgpu::BindGroupLayout,
    back: wgpu::RenderPipeline,
    layer2: wgpu::RenderPipeline,
    /// `layer2-light` without and with the far-field factor.
    light: [wgpu::RenderPipeline; 2],
}

/// How `layer2-light` runs this frame.
pub struct Layer2Light<'a> {
    /// The shadow maps' lookup group (group 2).
    pub shadow_lookups: &'a wgpu::BindGroup,
    /// The far-field maps (group 3), read where `far_field` is on.
    pub far_field_maps: &'a wgpu::BindGroup,
    pub far_field: bool,
    /// Full-resolution pixels per texel (frame.sender2_stride): 2 lights
    /// the top-left quarter of the target, a texel per 2 x 2 block.
    pub stride: u32,
}

/// What each layer pass reads (group 2 of the raster passes, 1 of
/// `layer2-light`).
pub struct LayerBinds {
    back: wgpu::BindGroup,
    layer2: wgpu::BindGroup,
    light: wgpu::BindGroup,
}

impl LayerPasses {
    pub fn new(
        device: &wgpu::Device,
        frame_layout: &wgpu::BindGroupLayout,
        material_layout: &wgpu::BindGroupLayout,
        shadow_layout: &wgpu::BindGroupLayout,
        far_field_layout: &wgpu::BindGroupLayout,
    ) -> Self {
        let back_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("geometry-back"),
            entries: &[util::float_texture(0), util::float_texture(1)],
        });
        let layer2_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("geometry-layer2"),
            entries: &[util::depth_texture(2)],
        });
        let light_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("layer2-light"),
            entries: &[util::float_texture(0), util::float_texture(1)],
        });
        let module = util::shader_from(
            device,
            "layers",
            &[GBUFFER_WGSL, include_str!("layers.wgsl")],
        );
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
            &[
                Some(frame_layout),
                Some(material_layout),
                Some(&back_layout),
            ],
            "vs_main",
            "fs_back",
            &[channel(wgpu::ColorWrites::GREEN | wgpu::ColorWrites::ALPHA)],
            // Back faces only: the rasteriser drops the front faces before
            // any fragment is shaded.
            Some(wgpu::Face::Front),
        );
        let layer2 = gbuffer::mesh_pipeline(
            device,
            "geometry-layer2",
            &module,
            &[
                Some(frame_layout),
                Some(material_layout),
                Some(&layer2_layout),
            ],
            "vs_main",
            "fs_layer2",
            &[
                channel(wgpu::ColorWrites::BLUE),
                Some(LAYER_DEPTHS_FORMAT.into()),
            ],
            // Camera-facing surfaces only.
            Some(wgpu::Face::Back),
        );
        let light_module = util::shader_from(
            device,
            "layer2-light",
            &[
                shadows::LOOKUP_WGSL,
                crate::lighting::SENDER_LIGHT_WGSL,
                shadows::far_field::FAR_FIELD_MAPS_WGSL,
                include_str!("layer2_light.wgsl"),
            ],
        );
        let light_pipeline_layout =
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("layer2-light"),
                bind_group_layouts: &[
                    Some(frame_layout),
                    Some(&light_layout),
                    Some(shadow_layout),
                    Some(far_field_layout),
                ],
                ..Default::default()
            });
        let light = [0.0, 1.0].map(|far_field| {
            util::fullscreen_variant_with(
                device,
                "layer2-light",
                &light_module,
                &util::Variant {
                    entry_point: "main",
                    // One filtered shadow-map tap per light.
                    constants: &[("SOFT_SHADOWS", 0.0), ("FAR_FIELD", far_field)],
                },
                &light_pipeline_layout,
                &[SENDER2_FORMAT],
            )
        });
        LayerPasses {
            back_layout,
            layer2_layout,
            light_layout,
            back,
            layer2,
            light,
        }
    }

    /// The back-face pass reads layer 1's depth and objects (the copy of
    /// the layer-depth target the passes make first) and its normals; the
    /// layer-2 pass layer 1's depth; `layer2-light` the layer depths and
    /// layer 2's surface (left in that copy's place).
    pub fn bind(
        &self,
        device: &wgpu::Device,
        gbuffer: &GBuffer,
        layers: &LayerTargets,
    ) -> LayerBinds {
        LayerBinds {
            back: util::texture_bind_group(
                device,
                "geometry-back",
                &self.back_layout,
                &[&layers.scratch.view, &gbuffer.normal.view],
            ),
            layer2: device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("geometry-layer2"),
                layout: &self.layer2_layout,
                entries: &[wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::TextureView(&gbuffer.depth.view),
                }],
            }),
            light: util::texture_bind_group(
                device,
                "layer2-light",
                &self.light_layout,
                &[&layers.depths.view, &layers.scratch.view],
            ),
        }
    }

    /// The back-face pass (timed with the copy of layer 1's depth and
    /// objects it reads), layer 2, and its light → `layers`.
    pub fn record(
        &self,
        rec: &mut Recorder,
        frame: &wgpu::BindGroup,
        binds: &LayerBinds,
        light: &Layer2Light,
        scene: &SceneGpu,
        layers: &LayerTargets,
    ) {
        // The geometry pass wrote layer 1's depth into the layer-depth
        // target and cleared the rest to the empty depth: each raster pass
        // here fills its own channel.
        let keep = || util::kept_attachment(&layers.depths.view);
        let texture = &layers.depths.texture;
        rec.encoder().copy_texture_to_texture(
            texture.as_image_copy(),
            layers.scratch.texture.as_image_copy(),
            texture.size(),
        );
        rec.render(
            "geometry-back",
            &[keep()],
            gbuffer::cleared_depth(&layers.peel_depth.view),
            |pass| {
                pass.set_pipeline(&self.back);
                pass.set_bind_group(0, frame, &[]);
                pass.set_bind_group(2, &binds.back, &[]);
                gbuffer::draw_objects(pass, scene);
            },
        );
        // Layer 2's surface overwrites the copy, which only the back faces
        // read. Not cleared: `layer2-light` reads it only where layer 2 is.
        let surface = util::kept_attachment(&layers.scratch.view);
        rec.render(
            "geometry-layer2",
            &[keep(), surface],
            gbuffer::cleared_depth(&layers.peel_depth.view),
            |pass| {
                pass.set_pipeline(&self.layer2);
                pass.set_bind_group(0, frame, &[]);
                pass.set_bind_group(2, &binds.layer2, &[]);
                gbuffer::draw_objects(pass, scene);
            },
        );
        let size = layers.sender2.texture.size();
        let whole = DisplayRect::whole(size.width, size.height);
        let texels = if light.stride == 2 {
            whole.half()
        } else {
            whole
        };
        util::draw_fullscreen_groups(
            rec,
            "layer2-light",
            &[&layers.sender2.view],
            &self.light[light.far_field as usize],
            &[
                frame,
                &binds.light,
                light.shadow_lookups,
                light.far_field_maps,
            ],
            Some(texels),
        );
    }
}
