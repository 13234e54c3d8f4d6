//! The scene's meshes and materials on the GPU: one vertex and index buffer
//! for all objects, and a material bind group per object.

use bytemuck::{Pod, Zeroable};
use ssdo_scene::{Scene, Texture};
use wgpu::util::DeviceExt;

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub struct Vertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    pub uv: [f32; 2],
}

/// `Material` of gbuffer/gbuffer.wgsl, field for field.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub(crate) struct MaterialGpu {
    /// Linear albedo.
    pub albedo: [f32; 3],
    /// Specular strength.
    pub specular: f32,
    /// Blinn-Phong exponent.
    pub shininess: f32,
    /// 1 when the albedo is multiplied by the texture, else 0.
    pub has_texture: u32,
    /// To the uniform struct's 16-byte size.
    pub _pad: [u32; 2],
}

pub struct DrawObject {
    pub first_index: u32,
    pub index_count: u32,
    pub base_vertex: i32,
    pub material: wgpu::BindGroup,
}

pub struct SceneGpu {
    pub vertices: wgpu::Buffer,
    pub indices: wgpu::Buffer,
    pub objects: Vec<DrawObject>,
}

pub fn material_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("material"),
        entries: &[
            wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: wgpu::BufferSize::new(
                        std::mem::size_of::<MaterialGpu>() as u64
                    ),
                },
                count: None,
            },
            wgpu::BindGroupLayoutEntry {
                binding: 1,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: true },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            },
            wgpu::BindGroupLayoutEntry {
                binding: 2,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                count: None,
            },
        ],
    })
}

impl SceneGpu {
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layout: &wgpu::BindGroupLayout,
        scene: &Scene,
    ) -> SceneGpu {
        let mut vertices: Vec<Vertex> = Vec::new();
        let mut indices: Vec<u32> = Vec::new();
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("albedo"),
            address_mode_u: wgpu::AddressMode::Repeat,
            address_mode_v: wgpu::AddressMode::Repeat,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            mipmap_filter: wgpu::MipmapFilterMode::Linear,
            ..Default::default()
        });
        let white = upload_texture(
            device,
            queue,
            &Texture {
                width: 1,
                height: 1,
                rgba8: vec![255; 4],
            },
        );
        let mut objects = Vec::new();
        for o in &scene.objects {
            let m = &o.mesh;
            let base_vertex = vertices.len() as i32;
            let first_index = indices.len() as u32;
            vertices.extend((0..m.positions.len()).map(|i| Vertex {
                position: m.positions[i].to_array(),
                normal: m.normals[i].to_array(),
                uv: m.uvs.get(i).map(|v| v.to_array()).unwrap_or([0.0; 2]),
            }));
            indices.extend_from_slice(&m.indices);
            let texture_view = match (&o.material.albedo_texture, m.uvs.is_empty()) {
                (Some(t), false) => upload_texture(device, queue, t),
                _ => white.clone(),
            };
            let has_texture = o.material.albedo_texture.is_some() && !m.uvs.is_empty();
            let mat = MaterialGpu {
                albedo: o.material.albedo.to_array(),
                specular: o.material.specular,
                shininess: o.material.shininess,
                has_texture: has_texture as u32,
                _pad: [0; 2],
            };
            let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("material"),
                contents: bytemuck::bytes_of(&mat),
                usage: wgpu::BufferUsages::UNIFORM,
            });
            let material = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("material"),
                layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: buffer.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::TextureView(&texture_view),
                    },
                    wgpu::BindGroupEntry {
                        binding: 2,
                        resource: wgpu::BindingResource::Sampler(&sampler),
                    },
                ],
            });
            objects.push(DrawObject {
                first_index,
                index_count: m.indices.len() as u32,
                base_vertex,
                material,
            });
        }
        // wgpu refuses empty buffers; a scene always has geometry, but keep
        // the buffers valid regardless.
        if vertices.is_empty() {
            vertices.push(Vertex::zeroed());
            indices.extend_from_slice(&[0, 0, 0]);
        }
        let vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("vertices"),
            contents: bytemuck::cast_slice(&vertices),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let indices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("indices"),
            contents: bytemuck::cast_slice(&indices),
            usage: wgpu::BufferUsages::INDEX,
        });
        SceneGpu {
            vertices,
            indices,
            objects,
        }
    }
}

/// Uploads an sRGB texture with a box-filtered mip chain (filtered in
/// linear light). Levels larger than the device allows are left out.
fn upload_texture(device: &wgpu::Device, queue: &wgpu::Queue, t: &Texture) -> wgpu::TextureView {
    let max = device.limits().max_texture_dimension_2d;
    let mut levels = vec![(t.width, t.height, t.rgba8.clone())];
    while let Some((w, h, _)) = levels.last() {
        if *w == 1 && *h == 1 {
            break;
        }
        let next = downsample(levels.last().unwrap());
        levels.push(next);
    }
    let first = levels
        .iter()
        .position(|(w, h, _)| *w <= max && *h <= max)
        .unwrap_or(levels.len() - 1);
    let levels = &levels[first..];
    let (w, h, _) = levels[0];
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("albedo texture"),
        size: wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
        mip_level_count: levels.len() as u32,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8UnormSrgb,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    for (level, (w, h, data)) in levels.iter().enumerate() {
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &texture,
                mip_level: level as u32,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            data,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(4 * w),
                rows_per_image: Some(*h),
            },
            wgpu::Extent3d {
                width: *w,
                height: *h,
                depth_or_array_layers: 1,
            },
        );
    }
    texture.create_view(&Default::default())
}

fn downsample((w, h, data): &(u32, u32, Vec<u8>)) -> (u32, u32, Vec<u8>) {
    let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
    let lin = |v: u8| ssdo_scene::mesh::srgb_to_linear(v);
    let enc = |c: f32| -> u8 {
        let c = c.clamp(0.0, 1.0);
        let s = if c <= 0.003_130_8 {
            c * 12.92
        } else {
            1.055 * c.powf(1.0 / 2.4) - 0.055
        };
        (s * 255.0 + 0.5) as u8
    };
    let mut out = vec![0u8; (nw * nh * 4) as usize];
    for y in 0..nh {
        for x in 0..nw {
            let mut acc = [0.0f32; 4];
            for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                let sx = (2 * x + dx).min(w - 1);
                let sy = (2 * y + dy).min(h - 1);
                let i = ((sy * w + sx) * 4) as usize;
                for c in 0..3 {
                    acc[c] += lin(data[i + c]) * 0.25;
                }
                acc[3] += data[i + 3] as f32 / 255.0 * 0.25;
            }
            let o = ((y * nw + x) * 4) as usize;
            for c in 0..3 {
                out[o + c] = enc(acc[c]);
            }
            out[o + 3] = (acc[3] * 255.0 + 0.5) as u8;
        }
    }
    (nw, nh, out)
}
