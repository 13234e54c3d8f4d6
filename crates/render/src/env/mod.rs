//! The environment on the GPU: a cube map with a prefiltered mip chain (the
//! SSDO direct pass reads the level matching one sample's solid angle), its
//! irradiance map (the unoccluded light of every ambient term) and its
//! order-2 SH (the `sh` lookup's radiance polynomial).

pub mod irradiance;
pub mod sample_map;
pub mod sun;
pub mod texels;

pub use texels::f32_to_f16;

use std::sync::Arc;
use std::time::{Duration, Instant};

use bytemuck::{Pod, Zeroable};
use ssdo_scene::{Environment, EnvironmentSource, IrradianceSh};
use texels::Prepared;

use crate::shadows::far_field::FarFieldGrid;
use irradiance::IrradianceMap;
use wgpu::util::DeviceExt;

pub const CUBE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// Largest cube face: a panorama is resampled to at most this, larger cube
/// faces are box-filtered down to it. The SSDO
/// lookups read levels far coarser; only the sky behind the scene would
/// show more, at four times the upload and prefiltering.
pub const MAX_FACE_SIZE: u32 = 1024;

/// The size six `source`-sized faces are uploaded at: at most
/// [`MAX_FACE_SIZE`], each texel the mean of a whole k x k square of source
/// texels (k the smallest factor that fits). Where k does not divide the
/// source, the last source rows and columns (fewer than k, under 0.1 % of
/// the face) are left out.
pub fn face_size_for_faces(source: u32) -> u32 {
    if source <= MAX_FACE_SIZE {
        return source;
    }
    source / source.div_ceil(MAX_FACE_SIZE)
}

pub struct EnvironmentGpu {
    pub cube: wgpu::Texture,
    /// The whole mip chain as a cube.
    pub view: wgpu::TextureView,
    pub face_size: u32,
    pub mip_levels: u32,
    /// Order-2 SH of the radiance, for the `sh` lookup's polynomial.
    pub irradiance: IrradianceSh,
    /// E(n) around every normal (env/irradiance.rs), and its texture
    /// (group 0, binding 6).
    pub irradiance_map: Arc<IrradianceMap>,
    pub irradiance_view: wgpu::TextureView,
    /// Its power on a latitude-longitude grid, from which the far-field
    /// shadows draw their directions (shadows/far_field.rs).
    pub far_field: FarFieldGrid,
    /// Where [`EnvironmentGpu::new`] spent its time.
    pub timings: EnvironmentTimings,
}

/// The CPU time of making an environment's GPU form, for `render -v`.
#[derive(Debug, Clone, Copy, Default)]
pub struct EnvironmentTimings {
    /// Box-filtering the source to the size uploaded, converting it to half
    /// floats and projecting it onto the SH: one pass over the texels;
    /// binning its power for the far-field shadows: another; and the
    /// irradiance map from those bins.
    pub prepare: Duration,
    /// Handing the half floats to the GPU and waiting for the copy.
    pub upload: Duration,
    /// Recording and submitting the cube's level 0 (panoramas) and its
    /// prefiltered mip chain, and waiting for the GPU to finish them.
    pub prefilter: Duration,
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
        let mut timings = EnvironmentTimings::default();
        let start = Instant::now();
        // Six faces go straight into the cube's level 0 as half floats; a
        // panorama (or a uniform colour) is resampled into it on the GPU.
        // Panoramas wider than four faces of MAX_FACE_SIZE carry detail the
        // cube cannot hold: box-filtered down by a power of two until they
        // fit (energy kept), so the upload stays small.
        let (face_size, panorama_size, prepared) = match &env.source {
            EnvironmentSource::Uniform(c) => {
                let prepared = Prepared {
                    texels: vec![[c.x, c.y, c.z, 1.0].map(f32_to_f16)],
                    irradiance: env.irradiance_sh(),
                };
                (8, Some((1, 1)), prepared)
            }
            EnvironmentSource::Equirect(img) => {
                let mut k = 1u32;
                while img.width / k > 4 * MAX_FACE_SIZE && img.height / k >= 2 {
                    k *= 2;
                }
                let (w, h) = (img.width / k, img.height / k);
                let prepared = texels::prepare_panorama(img, k, w, h);
                (face_size_for_panorama(img.width), Some((w, h)), prepared)
            }
            EnvironmentSource::CubeFaces(faces) => {
                let size = face_size_for_faces(faces[0].width);
                (size, None, texels::prepare_faces(faces, size))
            }
        };
        let Prepared { texels, irradiance } = prepared;
        let far_field = FarFieldGrid::new(env);
        let irradiance_map = Arc::new(IrradianceMap::new(&far_field));
        timings.prepare = start.elapsed();

        let start = Instant::now();
        let mip_levels = 32 - face_size.leading_zeros();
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
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        let source_texture = match panorama_size {
            None => {
                write_layers(queue, &cube, &texels, face_size, 6);
                None
            }
            Some((sw, sh)) => {
                let source = device.create_texture(&wgpu::TextureDescriptor {
                    label: Some("environment source"),
                    size: wgpu::Extent3d {
                        width: sw,
                        height: sh,
                        depth_or_array_layers: 1,
                    },
                    mip_level_count: 1,
                    sample_count: 1,
                    dimension: wgpu::TextureDimension::D2,
                    format: wgpu::TextureFormat::Rgba16Float,
                    usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                    view_formats: &[],
                });
                write_layers(queue, &source, &texels, sh, 1);
                Some(source)
            }
        };
        drop(texels);
        let irradiance_texture = device.create_texture_with_data(
            queue,
            &wgpu::TextureDescriptor {
                label: Some("environment irradiance"),
                size: wgpu::Extent3d {
                    width: irradiance::WIDTH,
                    height: irradiance::HEIGHT,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: irradiance::FORMAT,
                usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                view_formats: &[],
            },
            wgpu::util::TextureDataOrder::LayerMajor,
            bytemuck::cast_slice(&irradiance_map.rgba()),
        );
        let irradiance_view = irradiance_texture.create_view(&Default::default());
        // The copy runs at the next submission: wait for it here, so its
        // time is counted as upload.
        queue.submit([]);
        let _ = device.poll(wgpu::PollType::wait_indefinitely());
        timings.upload = start.elapsed();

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
        let start = Instant::now();
        let mut encoder = device.create_command_encoder(&Default::default());
        if let Some(source_texture) = &source_texture {
            let source_view = source_texture.create_view(&Default::default());
            let source_sampler = device.create_sampler(&wgpu::SamplerDescriptor {
                label: Some("environment source"),
                address_mode_u: wgpu::AddressMode::Repeat,
                address_mode_v: wgpu::AddressMode::ClampToEdge,
                mag_filter: wgpu::FilterMode::Linear,
                min_filter: wgpu::FilterMode::Linear,
                ..Default::default()
            });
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
                    dims: [0, 0, 0, face_size],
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
                        resource: wgpu::BindingResource::Sampler(&source_sampler),
                    },
                    wgpu::BindGroupEntry {
                        binding: 3,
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
        // Wait here, so the time is counted where it is spent (the first
        // frame would wait for it otherwise).
        let _ = device.poll(wgpu::PollType::wait_indefinitely());
        timings.prefilter = start.elapsed();

        let view = cube.create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::Cube),
            ..Default::default()
        });
        EnvironmentGpu {
            cube,
            view,
            face_size,
            mip_levels,
            irradiance,
            irradiance_map,
            irradiance_view,
            far_field,
            timings,
        }
    }
}

/// `texels` into level 0 of `texture`, `layers` layers of `rows` rows
/// each, RGBA16F.
fn write_layers(
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
    texels: &[[u16; 4]],
    rows: u32,
    layers: u32,
) {
    let width = texture.width();
    queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        bytemuck::cast_slice(texels),
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(width * 8),
            rows_per_image: Some(rows),
        },
        wgpu::Extent3d {
            width,
            height: rows,
            depth_or_array_layers: layers,
        },
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn faces_over_the_largest_size_are_halved_to_it() {
        assert_eq!(face_size_for_faces(2048), 1024);
        assert_eq!(face_size_for_faces(4096), 1024);
        assert_eq!(face_size_for_faces(1024), 1024);
        assert_eq!(face_size_for_faces(600), 600);
        assert_eq!(face_size_for_faces(3000), 1000);
        // Never over the cap, and the upload's factor source / size is the k
        // the size was made with.
        for source in [1025, 2050, 3001, 4701, 8191] {
            let size = face_size_for_faces(source);
            let k = source / size;
            assert!(size <= MAX_FACE_SIZE, "{source}: {size}");
            assert_eq!(size, source / k, "{source}");
            assert!(source - k * size < k, "{source}: more than k - 1 left out");
        }
    }
}
