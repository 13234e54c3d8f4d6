//! Bind group 0, seen by every pass: the frame uniforms, the interleaved
//! sample sets, the point lights, the environment cube, its sample map and
//! its irradiance map.

use wgpu::util::DeviceExt;

use crate::env::EnvironmentGpu;
use crate::env::sample_map::SampleMap;
use crate::samples;
use crate::uniforms::{self, FrameUniforms, PointLightGpu};

pub fn frame_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    let all =
        wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT | wgpu::ShaderStages::COMPUTE;
    // Each buffer's smallest size is its struct's (one element of a storage
    // array), so a mismatch is caught at bind-group creation, not per draw.
    let storage = |binding, element_size: usize| wgpu::BindGroupLayoutEntry {
        binding,
        visibility: all,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only: true },
            has_dynamic_offset: false,
            min_binding_size: wgpu::BufferSize::new(element_size as u64),
        },
        count: None,
    };
    let texel_read = |binding| wgpu::BindGroupLayoutEntry {
        binding,
        visibility: all,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: false },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    };
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("frame"),
        entries: &[
            wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: all,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: wgpu::BufferSize::new(
                        std::mem::size_of::<FrameUniforms>() as u64
                    ),
                },
                count: None,
            },
            storage(1, std::mem::size_of::<glam::Vec4>()),
            storage(2, std::mem::size_of::<PointLightGpu>()),
            wgpu::BindGroupLayoutEntry {
                binding: 3,
                visibility: all,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: true },
                    view_dimension: wgpu::TextureViewDimension::Cube,
                    multisampled: false,
                },
                count: None,
            },
            wgpu::BindGroupLayoutEntry {
                binding: 4,
                visibility: all,
                ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                count: None,
            },
            // The sample map and the irradiance map, read texel by texel.
            texel_read(5),
            texel_read(6),
        ],
    })
}

/// The group-0 buffers written after creation and their bind group (which
/// keeps the sample-set buffer alive).
pub struct FrameBindings {
    pub uniforms: wgpu::Buffer,
    pub lights: wgpu::Buffer,
    /// The interleaved sample sets, rewritten when the frame index changes.
    pub samples: wgpu::Buffer,
    /// The frame whose sample sets `samples` holds.
    pub samples_frame: u32,
    pub bind_group: wgpu::BindGroup,
}

impl FrameBindings {
    pub fn new(
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        env: &EnvironmentGpu,
        sample_map: &SampleMap,
        samples: &[glam::Vec4],
        lights: &[PointLightGpu],
    ) -> FrameBindings {
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("frame uniforms"),
            size: std::mem::size_of::<FrameUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let samples = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("sample sets"),
            contents: bytemuck::cast_slice(samples),
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        });
        let lights = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("point lights"),
            contents: bytemuck::cast_slice(lights),
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        });
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("environment"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            mipmap_filter: wgpu::MipmapFilterMode::Linear,
            ..Default::default()
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("frame"),
            layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: uniforms.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: samples.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: lights.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: wgpu::BindingResource::TextureView(&env.view),
                },
                wgpu::BindGroupEntry {
                    binding: 4,
                    resource: wgpu::BindingResource::Sampler(&sampler),
                },
                wgpu::BindGroupEntry {
                    binding: 5,
                    resource: wgpu::BindingResource::TextureView(&sample_map.view),
                },
                wgpu::BindGroupEntry {
                    binding: 6,
                    resource: wgpu::BindingResource::TextureView(&env.irradiance_view),
                },
            ],
        });
        FrameBindings {
            uniforms,
            lights,
            samples,
            samples_frame: 0,
            bind_group,
        }
    }

    /// Writes the sample sets of `frame` at N = `samples_per_set` (the N
    /// the buffer was made for) unless they are already there.
    pub fn use_frame(&mut self, queue: &wgpu::Queue, samples_per_set: u32, frame: u32) {
        if frame != self.samples_frame {
            let sets = samples::sample_sets_of_frame(samples_per_set, frame);
            queue.write_buffer(&self.samples, 0, bytemuck::cast_slice(&sets));
            self.samples_frame = frame;
        }
    }
}

/// Group 0 for `env` at N = `samples_per_set`: the environment's sample map
/// for N and the frame bindings over it (with frame 0's sample sets), the light buffer sized for `lights`
/// (their view-space positions are written each frame).
pub fn frame_group(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    layout: &wgpu::BindGroupLayout,
    env: &EnvironmentGpu,
    samples_per_set: u32,
    lights: &[ssdo_scene::PointLight],
) -> (SampleMap, FrameBindings) {
    let sample_map = SampleMap::new(device, queue, env, samples_per_set);
    let frame = FrameBindings::new(
        device,
        layout,
        env,
        &sample_map,
        &samples::sample_sets(samples_per_set),
        &light_buffer(lights),
    );
    (sample_map, frame)
}

/// Initial contents of the light buffer (positions are rewritten each frame
/// in view space); never empty, as wgpu refuses empty storage buffers.
fn light_buffer(lights: &[ssdo_scene::PointLight]) -> Vec<PointLightGpu> {
    if lights.is_empty() {
        vec![uniforms::no_light()]
    } else {
        uniforms::lights_in_view(lights, glam::Mat4::IDENTITY)
    }
}
