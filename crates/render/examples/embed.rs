//! A wgpu application that keeps its own device, geometry and G-buffer and
//! uses ssdo only for SSDO: it rasterises a floor and two boxes with its own
//! shader (`embed/gbuffer.wgsl`), hands depth, normal and albedo to
//! `SsdoEffect`, reads back the blurred `direct` light and writes a PNG.
//!
//! ```text
//! cargo run --release -p ssdo-render --example embed [-- OUT.png]
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use glam::Vec3;
use ssdo_render::{EffectInputs, Settings, SsdoEffect, readback};
use ssdo_scene::{Camera, Environment, SkyParams};
use wgpu::util::DeviceExt;

const WIDTH: u32 = 480;
const HEIGHT: u32 = 320;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Vertex {
    position: [f32; 3],
    normal: [f32; 3],
    albedo: [f32; 3],
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("embed: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| std::env::temp_dir().join("ssdo-embed.png"));

    // The application's own device: the effect needs nothing but a device
    // and a queue (no special features or limits).
    let instance =
        wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
    let adapter = pollster::block_on(wgpu::util::initialize_adapter_from_env_or_default(
        &instance, None,
    ))?;
    let (device, queue) = pollster::block_on(adapter.request_device(&Default::default()))?;

    let camera = Camera {
        position: Vec3::new(3.2, 2.4, 4.2),
        look_at: Vec3::new(0.0, 0.5, 0.0),
        up: Vec3::Y,
        fov_y_deg: 45.0,
        near: 0.05,
    };
    let (depth, normal, albedo) = draw_gbuffer(&device, &queue, &camera);

    // Hand the G-buffer over; the effect owns the environment and settings.
    let environment = Environment::sky(SkyParams::default());
    // Every parameter in one plain struct; a wider radius than the default
    // for boxes a metre across.
    let settings = Settings {
        radius: 1.0,
        ..Settings::default()
    };
    let mut effect = SsdoEffect::new(&device, &queue, &environment, &settings, WIDTH, HEIGHT)?;
    let outputs = effect.render(
        &device,
        &queue,
        &camera,
        &EffectInputs {
            depth: &depth,
            normal: &normal,
            albedo: &albedo,
            // No point lights here: the bounce sends environment light only.
            light_diffuse: None,
        },
    )?;

    let direct = read_rgba16f(&device, &queue, &outputs.direct.texture);
    // Linear radiance to PNG bytes: clipped to [0, 1] (this sky lights the
    // scene below 1) and sRGB-encoded.
    let srgb = |v: f32| {
        let x = v.clamp(0.0, 1.0);
        let e = if x <= 0.003_130_8 {
            12.92 * x
        } else {
            1.055 * x.powf(1.0 / 2.4) - 0.055
        };
        (e * 255.0 + 0.5) as u8
    };
    let pixels: Vec<u8> = direct
        .iter()
        .flat_map(|p| [srgb(p[0]), srgb(p[1]), srgb(p[2])])
        .collect();
    image::save_buffer(&out, &pixels, WIDTH, HEIGHT, image::ExtendedColorType::Rgb8)?;
    println!(
        "wrote {} ({WIDTH}x{HEIGHT}: SSDO direct light on this program's own G-buffer, {})",
        out.display(),
        adapter.get_info().name
    );
    Ok(())
}

/// The application's geometry pass: a floor and two boxes into depth
/// (`Depth32Float`, reversed Z), view-space normal (`Rgba16Float`) and
/// linear albedo (`Rgba8Unorm`), the formats `EffectInputs` documents.
fn draw_gbuffer(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    camera: &Camera,
) -> (wgpu::Texture, wgpu::Texture, wgpu::Texture) {
    let texture = |label, format| {
        device.create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d {
                width: WIDTH,
                height: HEIGHT,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            // Drawn here, read by the effect.
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        })
    };
    let depth = texture("depth", wgpu::TextureFormat::Depth32Float);
    let normal = texture("normal", wgpu::TextureFormat::Rgba16Float);
    let albedo = texture("albedo", wgpu::TextureFormat::Rgba8Unorm);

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

    // The projection the effect reconstructs positions with: the camera's
    // own, at the G-buffer's aspect ratio.
    let view = camera.view_matrix();
    let clip = camera.projection(WIDTH as f32 / HEIGHT as f32) * view;
    let matrices = [clip.to_cols_array(), view.to_cols_array()];
    let uniforms = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("camera"),
        contents: bytemuck::cast_slice(&matrices),
        usage: wgpu::BufferUsages::UNIFORM,
    });

    let module = device.create_shader_module(wgpu::include_wgsl!("embed/gbuffer.wgsl"));
    let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("gbuffer"),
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
            targets: &[
                Some(wgpu::TextureFormat::Rgba16Float.into()),
                Some(wgpu::TextureFormat::Rgba8Unorm.into()),
            ],
        }),
        multiview_mask: None,
        cache: None,
    });
    let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("camera"),
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: uniforms.as_entire_binding(),
        }],
    });

    let normal_view = normal.create_view(&Default::default());
    let albedo_view = albedo.create_view(&Default::default());
    let depth_view = depth.create_view(&Default::default());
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
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("gbuffer"),
            color_attachments: &[colour(&normal_view), colour(&albedo_view)],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &depth_view,
                depth_ops: Some(wgpu::Operations {
                    // Empty pixels must hold 0 (infinitely far).
                    load: wgpu::LoadOp::Clear(0.0),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            ..Default::default()
        });
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bind_group, &[]);
        pass.set_vertex_buffer(0, vertex_buffer.slice(..));
        pass.draw(0..vertices.len() as u32, 0..1);
    }
    queue.submit([encoder.finish()]);
    (depth, normal, albedo)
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

/// Copies an `Rgba16Float` texture to the CPU as f32 texels, row 0 at the
/// top (rows padded to wgpu's copy alignment on the way).
fn read_rgba16f(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
) -> Vec<[f32; 4]> {
    let (w, h) = (texture.width(), texture.height());
    let row = (w * 8).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: (row * h) as u64,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(row),
                rows_per_image: Some(h),
            },
        },
        texture.size(),
    );
    queue.submit([encoder.finish()]);
    buffer.slice(..).map_async(wgpu::MapMode::Read, |_| {});
    let _ = device.poll(wgpu::PollType::wait_indefinitely());
    let data = buffer
        .slice(..)
        .get_mapped_range()
        .expect("mapped readback buffer");
    data.chunks_exact(row as usize)
        .flat_map(|r| r[..(w * 8) as usize].chunks_exact(8))
        .map(|t| {
            std::array::from_fn(|c| {
                readback::f16_to_f32(u16::from_le_bytes([t[2 * c], t[2 * c + 1]]))
            })
        })
        .collect()
}
