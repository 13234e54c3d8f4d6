//! Pass 1, geometry: meshes into the G-buffer (depth, view-space normal,
//! albedo).

use crate::recorder::Recorder;
use crate::scene_gpu::{SceneGpu, Vertex};
use crate::targets::{
    ALBEDO_FORMAT, DEPTH_FORMAT, GBuffer, LAYER_DEPTHS_FORMAT, LayerTargets, NORMAL_FORMAT,
};
use crate::uniforms::CLEAR_DEPTH;
use crate::util;

/// The WGSL of the geometry pass: its vertex shader, material and surface
/// functions, which the layer passes are built on.
pub const GBUFFER_WGSL: &str = include_str!("gbuffer.wgsl");

pub struct GeometryPass {
    pipeline: wgpu::RenderPipeline,
    /// The same with the layer-depth target (`layers = 2`).
    pipeline_ids: wgpu::RenderPipeline,
}

/// A pipeline rasterising the scene's meshes with groups 0 (frame) and 1
/// (material) and the nearest-wins reversed-Z depth test: entry points
/// `vertex` and `fragment` of `module` into `targets`. `cull` is `None`
/// (two-sided: open meshes and planes are seen from both sides) but for a
/// pass that keeps only one side.
#[allow(clippy::too_many_arguments)]
pub(crate) fn mesh_pipeline(
    device: &wgpu::Device,
    label: &str,
    module: &wgpu::ShaderModule,
    layouts: &[Option<&wgpu::BindGroupLayout>],
    vertex: &str,
    fragment: &str,
    targets: &[Option<wgpu::ColorTargetState>],
    cull: Option<wgpu::Face>,
) -> wgpu::RenderPipeline {
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(label),
        bind_group_layouts: layouts,
        ..Default::default()
    });
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(&layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some(vertex),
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
            cull_mode: cull,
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
            module,
            entry_point: Some(fragment),
            compilation_options: Default::default(),
            targets,
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// Draws every object of `scene` as instance <its index> (the object id of
/// gbuffer.wgsl), its material in group 1.
pub(crate) fn draw_objects(pass: &mut wgpu::RenderPass<'_>, scene: &SceneGpu) {
    pass.set_vertex_buffer(0, scene.vertices.slice(..));
    pass.set_index_buffer(scene.indices.slice(..), wgpu::IndexFormat::Uint32);
    for (i, o) in scene.objects.iter().enumerate() {
        let i = i as u32;
        pass.set_bind_group(1, &o.material, &[]);
        pass.draw_indexed(
            o.first_index..o.first_index + o.index_count,
            o.base_vertex,
            i..i + 1,
        );
    }
}

/// A colour attachment cleared to `colour` and stored.
pub(crate) fn cleared(
    view: &wgpu::TextureView,
    colour: wgpu::Color,
) -> Option<wgpu::RenderPassColorAttachment<'_>> {
    Some(wgpu::RenderPassColorAttachment {
        view,
        depth_slice: None,
        resolve_target: None,
        ops: wgpu::Operations {
            load: wgpu::LoadOp::Clear(colour),
            store: wgpu::StoreOp::Store,
        },
    })
}

/// A depth attachment cleared to the empty depth and stored.
pub(crate) fn cleared_depth(
    view: &wgpu::TextureView,
) -> Option<wgpu::RenderPassDepthStencilAttachment<'_>> {
    Some(wgpu::RenderPassDepthStencilAttachment {
        view,
        depth_ops: Some(wgpu::Operations {
            load: wgpu::LoadOp::Clear(CLEAR_DEPTH),
            store: wgpu::StoreOp::Store,
        }),
        stencil_ops: None,
    })
}

impl GeometryPass {
    pub fn new(
        device: &wgpu::Device,
        frame_layout: &wgpu::BindGroupLayout,
        material_layout: &wgpu::BindGroupLayout,
    ) -> Self {
        let module = util::shader(device, "geometry", GBUFFER_WGSL);
        let layouts = [Some(frame_layout), Some(material_layout)];
        let gbuffer = [Some(NORMAL_FORMAT.into()), Some(ALBEDO_FORMAT.into())];
        let with_ids = [
            Some(NORMAL_FORMAT.into()),
            Some(ALBEDO_FORMAT.into()),
            Some(LAYER_DEPTHS_FORMAT.into()),
        ];
        GeometryPass {
            pipeline: mesh_pipeline(
                device, "geometry", &module, &layouts, "vs_main", "fs_main", &gbuffer, None,
            ),
            pipeline_ids: mesh_pipeline(
                device,
                "geometry",
                &module,
                &layouts,
                "vs_main",
                "fs_main_ids",
                &with_ids,
                None,
            ),
        }
    }

    /// Pass 1; with `layers`, also layer 1's depth and object in the
    /// layer-depth target (whose other channels it clears to the empty
    /// depth, 0).
    pub fn record(
        &self,
        rec: &mut Recorder,
        frame: &wgpu::BindGroup,
        scene: &SceneGpu,
        gbuffer: &GBuffer,
        layers: Option<&LayerTargets>,
    ) {
        let clear = wgpu::Color::TRANSPARENT;
        let mut colour = vec![
            cleared(&gbuffer.normal.view, clear),
            cleared(&gbuffer.albedo.view, clear),
        ];
        colour.extend(layers.map(|l| cleared(&l.depths.view, clear)));
        let pipeline = match layers {
            Some(_) => &self.pipeline_ids,
            None => &self.pipeline,
        };
        rec.render(
            "geometry",
            &colour,
            cleared_depth(&gbuffer.depth.view),
            |pass| {
                pass.set_pipeline(pipeline);
                pass.set_bind_group(0, frame, &[]);
                draw_objects(pass, scene);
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
