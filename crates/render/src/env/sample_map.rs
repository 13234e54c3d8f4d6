//! The environment as occluded SSDO samples read it: the cube's level for
//! 16 N directions (texel solid angle 2π/(16 N), what the 16 interleaved
//! sets hold together: `uniforms::environment_lod`), resampled each frame
//! into a small octahedral map over view-space directions. A lookup is then
//! one texel read, with no rotation to world space, instead of a filtered
//! cube-map read; the map's texels (under 1.6 degrees at 128 x 128) are
//! finer than the prefilter (about 10 degrees across at N = 16, 5 at
//! N = 64), so the nearest texel is exact enough.

use bytemuck::{Pod, Zeroable};

use crate::env::EnvironmentGpu;
use crate::recorder::Recorder;
use crate::uniforms::environment_lod;
use crate::util;

/// Texels along each side of the map.
pub const MAP_SIZE: u32 = 128;
pub const MAP_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Params {
    world_from_view: [[f32; 4]; 3],
    lod_size: [f32; 4],
}

pub struct SampleMap {
    pub texture: wgpu::Texture,
    pub view: wgpu::TextureView,
    pipeline: wgpu::RenderPipeline,
    params: wgpu::Buffer,
    bind: wgpu::BindGroup,
    lod: f32,
}

impl SampleMap {
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        env: &EnvironmentGpu,
        samples: u32,
    ) -> SampleMap {
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("environment sample map"),
            size: wgpu::Extent3d {
                width: MAP_SIZE,
                height: MAP_SIZE,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: MAP_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let view = texture.create_view(&Default::default());
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("environment sample map"),
            source: wgpu::ShaderSource::Wgsl(include_str!("sample_map.wgsl").into()),
        });
        let pipeline = util::fullscreen_pipeline_with(
            device,
            "environment sample map",
            &module,
            "main",
            None,
            &[MAP_FORMAT],
        );
        let params = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("environment sample map"),
            size: std::mem::size_of::<Params>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("environment sample map"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            mipmap_filter: wgpu::MipmapFilterMode::Linear,
            ..Default::default()
        });
        let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("environment sample map"),
            layout: &pipeline.get_bind_group_layout(0),
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: params.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&env.view),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::Sampler(&sampler),
                },
            ],
        });
        let _ = queue;
        SampleMap {
            texture,
            view,
            pipeline,
            params,
            bind,
            lod: environment_lod(env.face_size, env.mip_levels, samples),
        }
    }

    /// Sets the camera rotation for the next [`SampleMap::record`].
    pub fn update(&self, queue: &wgpu::Queue, world_from_view: glam::Mat3) {
        let c = world_from_view.to_cols_array_2d();
        let params = Params {
            world_from_view: c.map(|col| [col[0], col[1], col[2], 0.0]),
            lod_size: [self.lod, MAP_SIZE as f32, 0.0, 0.0],
        };
        queue.write_buffer(&self.params, 0, bytemuck::bytes_of(&params));
    }

    /// Redraws the map (part of pass 3's cost).
    pub fn record(&self, rec: &mut Recorder, name: &'static str) {
        let attachment = Some(wgpu::RenderPassColorAttachment {
            view: &self.view,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                store: wgpu::StoreOp::Store,
            },
        });
        rec.render(name, &[attachment], None, |pass| {
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, &self.bind, &[]);
            pass.draw(0..3, 0..1);
        });
    }
}
