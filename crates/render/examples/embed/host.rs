//! The host application's own geometry pass: a floor and two boxes drawn
//! with its own shader (`gbuffer.wgsl`) into depth (`Depth32Float`),
//! view-space normal (`Rgba16Float`) and linear albedo (`Rgba8Unorm`), the
//! formats `EffectInputs` documents, through whatever view and projection
//! matrices and depth convention the host uses. Shared by the example and
//! the embedding test (`tests/embed.rs`).

use glam::{Mat4, Vec3};
use ssdo_render::DepthConvention;
use wgpu::util::DeviceExt;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Vertex {
    position: [f32; 3],
    normal: [f32; 3],
    albedo: [f32; 3],
}

pub struct HostGBuffer {
    pub depth: wgpu::Texture,
    pub normal: wgpu::Texture,
    pub albedo: wgpu::Texture,
    convention: DepthConvention,
    pipeline: wgpu::RenderPipeline,
    bind_group: wgpu::BindGroup,
    uniforms: wgpu::Buffer,
    vertices: wgpu::Buffer,
    vertex_count: u32,
}

impl HostGBuffer {
    /// The textures at `width` x `height` and a pipeline whose depth test
    /// follows `convention`.
    pub fn new(
        device: &wgpu::Device,
        width: u32,
        height: u32,
        convention: DepthConvention,
    ) -> HostGBuffer {
        let texture = |label, format| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d {
                    width,
                    height,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                // Drawn here, read by the effect.
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                    | wgpu::TextureUsages::TEXTURE_BINDING,
                view_formats: &[],
            })
        };

        let mut vertices = Vec::new();
        let floor = [0.75, 0.75, 0.72];
        quad(
            &mut vertices,
            Vec3::ZERO,
            Vec3::Z * 6.0,
            Vec3::X * 6.0,
            floor,
        );
        cuboid(
            &mut vertices,
            Vec3::new(-0.6, 0.5, 0.0),
            Vec3::splat(0.5),
            [0.8, 0.15, 0.1],
        );
        let tall = Vec3::new(0.3, 0.8, 0.3);
        cuboid(
            &mut vertices,
            Vec3::new(0.75, 0.8, -0.5),
            tall,
            [0.2, 0.35, 0.8],
        );
        let vertex_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("vertices"),
            contents: bytemuck::cast_slice(&vertices),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("host camera"),
            size: 2 * 64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });

        let module = device.create_shader_module(wgpu::include_wgsl!("gbuffer.wgsl"));
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("host gbuffer"),
            layout: None,
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: std::mem::size_of::<Vertex>() as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x3],
                })],
            },
            primitive: Default::default(),
            depth_stencil: Some(wgpu::DepthStencilState {
                format: wgpu::TextureFormat::Depth32Float,
                depth_write_enabled: Some(true),
                depth_compare: Some(convention.depth_compare()),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &[
                    Some(wgpu::TextureFormat::Rgba16Float.into()),
                    Some(wgpu::TextureFormat::Rgba8Unorm.into()),
                ],
            }),
            multiview_mask: None,
            cache: None,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("host camera"),
            layout: &pipeline.get_bind_group_layout(0),
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: uniforms.as_entire_binding(),
            }],
        });
        HostGBuffer {
            depth: texture("depth", wgpu::TextureFormat::Depth32Float),
            normal: texture("normal", wgpu::TextureFormat::Rgba16Float),
            albedo: texture("albedo", wgpu::TextureFormat::Rgba8Unorm),
            convention,
            pipeline,
            bind_group,
            uniforms,
            vertices: vertex_buffer,
            vertex_count: vertices.len() as u32,
        }
    }

    /// Records the geometry pass through `clip_from_view * view_from_world`
    /// into `encoder` (the matrices reach the GPU at the next submission).
    pub fn draw(
        &self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        view_from_world: Mat4,
        clip_from_view: Mat4,
    ) {
        let clip_from_world = clip_from_view * view_from_world;
        let matrices = [
            clip_from_world.to_cols_array(),
            view_from_world.to_cols_array(),
        ];
        queue.write_buffer(&self.uniforms, 0, bytemuck::cast_slice(&matrices));

        let normal_view = self.normal.create_view(&Default::default());
        let albedo_view = self.albedo.create_view(&Default::default());
        let depth_view = self.depth.create_view(&Default::default());
        let colour = |view| {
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
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("host gbuffer"),
            color_attachments: &[colour(&normal_view), colour(&albedo_view)],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &depth_view,
                depth_ops: Some(wgpu::Operations {
                    // Empty pixels hold exactly the convention's clear depth.
                    load: wgpu::LoadOp::Clear(self.convention.clear_depth()),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            ..Default::default()
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.set_vertex_buffer(0, self.vertices.slice(..));
        pass.draw(0..self.vertex_count, 0..1);
    }
}

/// Two triangles spanning `center ± u ± v`, facing `u × v`.
fn quad(out: &mut Vec<Vertex>, center: Vec3, u: Vec3, v: Vec3, albedo: [f32; 3]) {
    let normal = u.cross(v).normalize().to_array();
    let corner = |a: f32, b: f32| Vertex {
        position: (center + u * a + v * b).to_array(),
        normal,
        albedo,
    };
    let [p, q, r, s] = [
        corner(-1.0, -1.0),
        corner(1.0, -1.0),
        corner(1.0, 1.0),
        corner(-1.0, 1.0),
    ];
    out.extend([p, q, r, p, r, s]);
}

/// A box of half-extents `half` around `center`: six outward quads.
fn cuboid(out: &mut Vec<Vertex>, center: Vec3, half: Vec3, albedo: [f32; 3]) {
    let axes = [Vec3::X, Vec3::Y, Vec3::Z];
    for i in 0..3 {
        let (n, u, v) = (axes[i], axes[(i + 1) % 3], axes[(i + 2) % 3]);
        for s in [1.0, -1.0] {
            // u × v = n, so flipping v turns the quad to face -n.
            let (u, v) = (u * half, v * half * s);
            quad(out, center + n * half * s, u, v, albedo);
        }
    }
}
