//! The environment on the GPU: a cube map with a prefiltered mip chain (the
//! SSDO direct pass reads the level matching one sample's solid angle) and
//! its order-2 SH irradiance (SSAO and `none`).

pub mod sample_map;

use std::time::{Duration, Instant};

use bytemuck::{Pod, Zeroable};
use ssdo_scene::{Environment, EnvironmentSource, HdrImage, IrradianceSh};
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
    pub irradiance: IrradianceSh,
    /// Where [`EnvironmentGpu::new`] spent its time.
    pub timings: EnvironmentTimings,
}

/// The CPU time of making an environment's GPU form, for `render -v`.
#[derive(Debug, Clone, Copy, Default)]
pub struct EnvironmentTimings {
    /// The SH projection.
    pub sh: Duration,
    /// Preparing and handing the texels to the GPU (conversion, upload).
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
        let irradiance = env.irradiance_sh();
        timings.sh = start.elapsed();

        let start = Instant::now();
        // Six faces go straight into the cube's level 0 as half floats; a
        // panorama (or a uniform colour) is resampled into it on the GPU.
        let uniform_image;
        let (face_size, panorama): (u32, Option<&HdrImage>) = match &env.source {
            EnvironmentSource::Uniform(c) => {
                uniform_image = HdrImage::new(1, 1, vec![c.to_array()]);
                (8, Some(&uniform_image))
            }
            EnvironmentSource::Equirect(img) => (face_size_for_panorama(img.width), Some(img)),
            EnvironmentSource::CubeFaces(faces) => (face_size_for_faces(faces[0].width), None),
        };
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
        if let EnvironmentSource::CubeFaces(faces) = &env.source {
            upload_faces(queue, &cube, faces.as_ref(), face_size);
        }
        timings.upload = start.elapsed();

        let start = Instant::now();
        let mut panorama_upload = Duration::ZERO;
        let mut encoder = device.create_command_encoder(&Default::default());
        if let Some(img) = panorama {
            let upload = Instant::now();
            // Panoramas wider than four faces of MAX_FACE_SIZE carry detail
            // the cube cannot hold: box-filtered down by a power of two until
            // they fit (energy kept), as half floats, so the upload stays small.
            let mut k = 1u32;
            while img.width / k > 4 * MAX_FACE_SIZE && img.height / k >= 2 {
                k *= 2;
            }
            let (sw, sh) = (img.width / k, img.height / k);
            let texels = box_filter_to_f16(img, k, sw, sh);
            let source_texture = device.create_texture_with_data(
                queue,
                &wgpu::TextureDescriptor {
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
                    usage: wgpu::TextureUsages::TEXTURE_BINDING,
                    view_formats: &[],
                },
                wgpu::util::TextureDataOrder::LayerMajor,
                bytemuck::cast_slice(&texels),
            );
            drop(texels);
            panorama_upload = upload.elapsed();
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
        timings.prefilter = start.elapsed().saturating_sub(panorama_upload);
        timings.upload += panorama_upload;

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
            timings,
        }
    }
}

/// Six faces into level 0 of `cube`, `size` texels a side, as RGBA16F,
/// one face at a time so that only one face's half-float copy is held.
fn upload_faces(queue: &wgpu::Queue, cube: &wgpu::Texture, faces: &[HdrImage; 6], size: u32) {
    let k = faces[0].width / size;
    for (layer, face) in faces.iter().enumerate() {
        let texels = box_filter_to_f16(face, k, size, size);
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: cube,
                mip_level: 0,
                origin: wgpu::Origin3d {
                    x: 0,
                    y: 0,
                    z: layer as u32,
                },
                aspect: wgpu::TextureAspect::All,
            },
            bytemuck::cast_slice(&texels),
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(size * 8),
                rows_per_image: Some(size),
            },
            wgpu::Extent3d {
                width: size,
                height: size,
                depth_or_array_layers: 1,
            },
        );
    }
}

/// `img` as RGBA16F texels, `width` x `height` of them, each the mean of the
/// `k` x `k` square of source texels it covers (k = 1: a plain conversion).
/// Rows are shared among the CPU's threads.
fn box_filter_to_f16(img: &HdrImage, k: u32, width: u32, height: u32) -> Vec<[u16; 4]> {
    let (k, w, src_w) = (k as usize, width as usize, img.width as usize);
    let one = f32_to_f16(1.0);
    let scale = 1.0 / (k * k) as f32;
    let mut texels = vec![[0u16; 4]; w * height as usize];
    let threads = std::thread::available_parallelism().map_or(1, |t| t.get());
    let rows_per_thread = (height as usize).div_ceil(threads).max(1);
    std::thread::scope(|scope| {
        for (chunk_index, chunk) in texels.chunks_mut(rows_per_thread * w).enumerate() {
            scope.spawn(move || {
                for (row_in_chunk, out) in chunk.chunks_mut(w).enumerate() {
                    let y = chunk_index * rows_per_thread + row_in_chunk;
                    for (x, t) in out.iter_mut().enumerate() {
                        let mut sum = [0.0f32; 3];
                        for sy in y * k..(y + 1) * k {
                            let row = &img.pixels[sy * src_w..(sy + 1) * src_w];
                            for p in &row[x * k..(x + 1) * k] {
                                sum[0] += p[0];
                                sum[1] += p[1];
                                sum[2] += p[2];
                            }
                        }
                        *t = [
                            f32_to_f16(sum[0] * scale),
                            f32_to_f16(sum[1] * scale),
                            f32_to_f16(sum[2] * scale),
                            one,
                        ];
                    }
                }
            });
        }
    });
    texels
}

/// The IEEE half float nearest to `v` (ties to even), as its bits. Radiance
/// above the largest half (65504) is held at it rather than made infinite.
pub fn f32_to_f16(v: f32) -> u16 {
    let sign = ((v.to_bits() >> 16) & 0x8000) as u16;
    if v.is_nan() {
        return sign | 0x7e00;
    }
    let a = v.abs().min(65504.0);
    if a < 6.103_515_6e-5 {
        // Subnormal (or zero): a multiple of 2^-24.
        return sign | (a * 16_777_216.0).round_ties_even() as u16;
    }
    let bits = a.to_bits();
    let exponent = (bits >> 23) as i32 - 127 + 15;
    let mantissa = bits & 0x7f_ffff;
    let mut h = ((exponent as u32) << 10) | (mantissa >> 13);
    let rest = mantissa & 0x1fff;
    if rest > 0x1000 || (rest == 0x1000 && h & 1 == 1) {
        // A carry out of the mantissa steps the exponent, as it should.
        h += 1;
    }
    sign | h as u16
}

#[cfg(test)]
mod tests {
    use super::*;

    fn f16_to_f32(h: u16) -> f32 {
        let sign = if h & 0x8000 != 0 { -1.0 } else { 1.0 };
        let e = i32::from((h >> 10) & 0x1f);
        let m = f32::from(h & 0x3ff);
        sign * match e {
            0 => m * 2f32.powi(-24),
            31 => f32::INFINITY,
            _ => (1.0 + m / 1024.0) * 2f32.powi(e - 15),
        }
    }

    #[test]
    fn box_filtering_averages_whole_squares() {
        let img = HdrImage::new(
            4,
            2,
            (0..8).map(|i| [i as f32, 1.0, 2.0 * i as f32]).collect(),
        );
        let same = box_filter_to_f16(&img, 1, 4, 2);
        assert_eq!(
            same[5],
            [
                f32_to_f16(5.0),
                f32_to_f16(1.0),
                f32_to_f16(10.0),
                f32_to_f16(1.0)
            ]
        );
        let down = box_filter_to_f16(&img, 2, 2, 1);
        // Texels 0, 1, 4, 5 and 2, 3, 6, 7.
        assert_eq!(down[0][0], f32_to_f16(2.5));
        assert_eq!(down[1][0], f32_to_f16(4.5));
        assert_eq!(down[1][2], f32_to_f16(9.0));
    }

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

    #[test]
    fn half_floats_round_to_nearest() {
        for (v, h) in [
            (0.0, 0x0000),
            (1.0, 0x3c00),
            (0.5, 0x3800),
            (-2.0, 0xc000),
            (65504.0, 0x7bff),
            (1e9, 0x7bff),
            (2f32.powi(-24), 0x0001),
            (2f32.powi(-14), 0x0400),
            (0.1, 0x2e66),
            // Halfway between 1 and the next half: ties to even (1).
            (1.0 + 2f32.powi(-11), 0x3c00),
            (1.0 + 3.0 * 2f32.powi(-11), 0x3c02),
        ] {
            assert_eq!(f32_to_f16(v), h, "{v}");
        }
        let mut x = 1.0e-6f32;
        while x < 6.0e4 {
            let back = f16_to_f32(f32_to_f16(x));
            let tolerance = (x * 2f32.powi(-11)).max(2f32.powi(-25));
            assert!((back - x).abs() <= tolerance, "{x} -> {back}");
            x *= 1.037;
        }
    }
}
