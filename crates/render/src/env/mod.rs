//! The environment on the GPU: a cube map with a prefiltered mip chain (the
//! SSDO direct pass reads the level matching one sample's solid angle) and
//! its order-2 SH irradiance (SSAO and `none`).

pub mod sample_map;

use bytemuck::{Pod, Zeroable};
use ssdo_scene::{Environment, EnvironmentSource, HdrImage, IrradianceSh};
use wgpu::util::DeviceExt;

pub const CUBE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// Largest cube face made from a panorama.
pub const MAX_FACE_SIZE: u32 = 1024;

pub struct EnvironmentGpu {
    pub cube: wgpu::Texture,
    /// The whole mip chain as a cube.
    pub view: wgpu::TextureView,
    pub face_size: u32,
    pub mip_levels: u32,
    pub irradiance: IrradianceSh,
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct SourceDims {
    dims: [u32; 4],
}

/// Face size for a panorama `width` wide: a quarter of it (the panorama's
/// angular resolution at the equator), a power of two, at most
/// [`MAX_FACE_SIZE`].
pub fn face_size_for_panorama(width: u32) -> u32 {
    (width / 4).max(8).next_power_of_two().min(MAX_FACE_SIZE)
}

impl EnvironmentGpu {
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue, env: &Environment) -> EnvironmentGpu {
        let uniform_image;
        let shrunk;
        let (layers, face_size): (Vec<&HdrImage>, u32) = match &env.source {
            EnvironmentSource::Uniform(c) => {
                uniform_image = HdrImage::new(1, 1, vec![c.to_array()]);
                (vec![&uniform_image], 8)
            }
            EnvironmentSource::Equirect(img) => {
                shrunk = shrink_panorama(img);
                (
                    vec![shrunk.as_ref().unwrap_or(img)],
                    face_size_for_panorama(img.width),
                )
            }
            EnvironmentSource::CubeFaces(faces) => (faces.iter().collect(), faces[0].width),
        };
        let six_faces = layers.len() == 6;
        let mip_levels = 32 - face_size.leading_zeros();

        // The source as an RGBA32F array texture (read with textureLoad).
        let (sw, sh) = (layers[0].width, layers[0].height);
        let mut texels: Vec<[f32; 4]> = Vec::with_capacity(layers.len() * (sw * sh) as usize);
        for l in &layers {
            texels.extend(l.pixels.iter().map(|p| [p[0], p[1], p[2], 1.0]));
        }
        let source = device.create_texture_with_data(
            queue,
            &wgpu::TextureDescriptor {
                label: Some("environment source"),
                size: wgpu::Extent3d {
                    width: sw,
                    height: sh,
                    depth_or_array_layers: layers.len() as u32,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: wgpu::TextureFormat::Rgba32Float,
                usage: wgpu::TextureUsages::TEXTURE_BINDING,
                view_formats: &[],
            },
            wgpu::util::TextureDataOrder::LayerMajor,
            bytemuck::cast_slice(&texels),
        );
        let source_view = source.create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::D2Array),
            ..Default::default()
        });

        let cube = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("environment cube"),
            size: wgpu::Extent3d {
                width: face_size,
                height: face_size,
                depth_or_array_layers: 6,
            },
            mip_level_count: mip_levels,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: CUBE_FORMAT,
            usage: wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::STORAGE_BINDING
                | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let level_view = |level: u32, dimension| {
            cube.create_view(&wgpu::TextureViewDescriptor {
                dimension: Some(dimension),
                base_mip_level: level,
                mip_level_count: Some(1),
                base_array_layer: 0,
                array_layer_count: Some(6),
                ..Default::default()
            })
        };

        let mut encoder = device.create_command_encoder(&Default::default());
        {
            let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("environment to cube"),
                source: wgpu::ShaderSource::Wgsl(include_str!("to_cube.wgsl").into()),
            });
            let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some("environment to cube"),
                layout: None,
                module: &module,
                entry_point: Some("main"),
                compilation_options: Default::default(),
                cache: None,
            });
            let dims = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("environment source dims"),
                contents: bytemuck::bytes_of(&SourceDims {
                    dims: [sw, sh, six_faces as u32, face_size],
                }),
                usage: wgpu::BufferUsages::UNIFORM,
            });
            let out = level_view(0, wgpu::TextureViewDimension::D2Array);
            let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("environment to cube"),
                layout: &pipeline.get_bind_group_layout(0),
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: dims.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::TextureView(&source_view),
                    },
                    wgpu::BindGroupEntry {
                        binding: 2,
                        resource: wgpu::BindingResource::TextureView(&out),
                    },
                ],
            });
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(&pipeline);
            pass.set_bind_group(0, &bind, &[]);
            pass.dispatch_workgroups(face_size.div_ceil(8), face_size.div_ceil(8), 6);
        }
        {
            let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("environment downsample"),
                source: wgpu::ShaderSource::Wgsl(include_str!("downsample.wgsl").into()),
            });
            let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some("environment downsample"),
                layout: None,
                module: &module,
                entry_point: Some("main"),
                compilation_options: Default::default(),
                cache: None,
            });
            let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
                label: Some("environment downsample"),
                mag_filter: wgpu::FilterMode::Linear,
                min_filter: wgpu::FilterMode::Linear,
                ..Default::default()
            });
            for level in 1..mip_levels {
                let size = (face_size >> level).max(1);
                let size_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("environment level size"),
                    contents: bytemuck::bytes_of(&[size, 0u32, 0, 0]),
                    usage: wgpu::BufferUsages::UNIFORM,
                });
                let src = level_view(level - 1, wgpu::TextureViewDimension::Cube);
                let dst = level_view(level, wgpu::TextureViewDimension::D2Array);
                let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("environment downsample"),
                    layout: &pipeline.get_bind_group_layout(0),
                    entries: &[
                        wgpu::BindGroupEntry {
                            binding: 0,
                            resource: size_buffer.as_entire_binding(),
                        },
                        wgpu::BindGroupEntry {
                            binding: 1,
                            resource: wgpu::BindingResource::TextureView(&src),
                        },
                        wgpu::BindGroupEntry {
                            binding: 2,
                            resource: wgpu::BindingResource::Sampler(&sampler),
                        },
                        wgpu::BindGroupEntry {
                            binding: 3,
                            resource: wgpu::BindingResource::TextureView(&dst),
                        },
                    ],
                });
                // One pass per level: each reads what the previous wrote.
                let mut pass = encoder.begin_compute_pass(&Default::default());
                pass.set_pipeline(&pipeline);
                pass.set_bind_group(0, &bind, &[]);
                pass.dispatch_workgroups(size.div_ceil(8), size.div_ceil(8), 6);
            }
        }
        queue.submit([encoder.finish()]);

        let view = cube.create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::Cube),
            ..Default::default()
        });
        EnvironmentGpu {
            cube,
            view,
            face_size,
            mip_levels,
            irradiance: env.irradiance_sh(),
        }
    }
}

/// Panoramas wider than four faces of [`MAX_FACE_SIZE`] carry detail the cube
/// cannot hold: halve them (box filter, energy kept) until they fit, so the
/// upload stays small. `None` when the image fits as it is.
fn shrink_panorama(img: &HdrImage) -> Option<HdrImage> {
    if img.width <= 4 * MAX_FACE_SIZE {
        return None;
    }
    let mut cur = img.clone();
    while cur.width > 4 * MAX_FACE_SIZE && cur.height >= 2 {
        let (w, h) = (cur.width / 2, cur.height / 2);
        let mut pixels = Vec::with_capacity((w * h) as usize);
        for y in 0..h {
            for x in 0..w {
                let mut acc = glam::Vec3::ZERO;
                for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                    acc += cur.texel(2 * x + dx, 2 * y + dy);
                }
                pixels.push((acc * 0.25).to_array());
            }
        }
        cur = HdrImage::new(w, h, pixels);
    }
    Some(cur)
}
