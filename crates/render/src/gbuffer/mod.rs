//! Pass 1, geometry: meshes into the G-buffer (depth, view-space normal,
//! albedo).

use crate::recorder::Recorder;
use crate::scene_gpu::{SceneGpu, Vertex};
use crate::targets::{ALBEDO_FORMAT, DEPTH_FORMAT, GBuffer, NORMAL_FORMAT};
use crate::uniforms::CLEAR_DEPTH;
use crate::util;

pub struct GeometryPass {
    pipeline: wgpu::RenderPipeline,
}

impl GeometryPass {
    pub fn new(
        device: &wgpu::Device,
        frame_layout: &wgpu::BindGroupLayout,
        material_layout: &wgpu::BindGroupLayout,
    ) -> Self {
        let module = util::shader(device, "geometry", include_str!("gbuffer.wgsl"));
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("geometry"),
            bind_group_layouts: &[Some(frame_layout), Some(material_layout)],
            ..Default::default()
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("geometry"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: std::mem::size_of::<Vertex>() as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x2],
                })],
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::TriangleList,
                front_face: wgpu::FrontFace::Ccw,
                // Two-sided: open meshes and planes are seen from both sides.
                cull_mode: None,
                ..Default::default()
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(true),
                // Reversed Z: nearer is larger.
                depth_compare: Some(wgpu::CompareFunction::Greater),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &[Some(NORMAL_FORMAT.into()), Some(ALBEDO_FORMAT.into())],
            }),
            multiview_mask: None,
            cache: None,
        });
        GeometryPass { pipeline }
    }

    pub fn record(
        &self,
        rec: &mut Recorder,
        frame: &wgpu::BindGroup,
        scene: &SceneGpu,
        gbuffer: &GBuffer,
    ) {
        let clear = |view| {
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
            "geometry",
            &[clear(&gbuffer.normal.view), clear(&gbuffer.albedo.view)],
            Some(wgpu::RenderPassDepthStencilAttachment {
                view: &gbuffer.depth.view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(CLEAR_DEPTH),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            |pass| {
                pass.set_pipeline(&self.pipeline);
                pass.set_bind_group(0, frame, &[]);
                pass.set_vertex_buffer(0, scene.vertices.slice(..));
                pass.set_index_buffer(scene.indices.slice(..), wgpu::IndexFormat::Uint32);
                for o in &scene.objects {
                    pass.set_bind_group(1, &o.material, &[]);
                    pass.draw_indexed(
                        o.first_index..o.first_index + o.index_count,
                        o.base_vertex,
                        0..1,
                    );
                }
            },
        );
    }
}

#[cfg(test)]
mod tests {
    use crate::scene_gpu::MaterialGpu;
    use crate::util::layout_test::{assert_same_layout, fields};

    #[test]
    fn the_material_uniform_matches_the_wgsl_material() {
        let rust = fields!(MaterialGpu: albedo, specular, shininess, has_texture);
        let source = crate::util::shader_source(&[include_str!("gbuffer.wgsl")]);
        assert_same_layout(&source, "Material", rust, size_of::<MaterialGpu>());
    }
}
