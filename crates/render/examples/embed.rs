//! A wgpu application that keeps its own device, camera, geometry and
//! G-buffer and uses ssdo only for SSDO: each frame it records its own
//! geometry pass (`embed/host.rs`, standard Z with a finite far plane) and
//! then the effect's passes into one command encoder, and submits it. After
//! a few frames of a small camera orbit it writes the blurred `direct` light
//! to a PNG.
//!
//! ```text
//! cargo run --release -p ssdo-render --example embed [-- OUT.png]
//! ```

#[path = "embed/host.rs"]
mod host;

use std::path::PathBuf;
use std::process::ExitCode;

use glam::camera::rh::{proj::directx, view::look_at_mat4};
use glam::{Quat, Vec3};
use host::HostGBuffer;
use ssdo_render::{CameraMatrices, DepthConvention, EffectInputs, Settings, SsdoEffect, readback};
use ssdo_scene::{Environment, SkyParams};

const WIDTH: u32 = 480;
const HEIGHT: u32 = 320;
const FRAMES: u32 = 3;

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

    // The application's G-buffer and projection: standard Z, near 0.05, far
    // 50 (the effect takes reversed Z or an infinite far plane as well).
    let convention = DepthConvention::Standard;
    let gbuffer = HostGBuffer::new(&device, WIDTH, HEIGHT, convention);
    let aspect = WIDTH as f32 / HEIGHT as f32;
    let clip_from_view = directx::perspective(45f32.to_radians(), aspect, 0.05, 50.0);

    // The effect owns the environment and settings: every parameter in one
    // plain struct, here a wider radius than the default for boxes a metre
    // across, and the bounce's search to 4 r, as there is no far-field
    // bounce here to find the senders beyond r.
    let environment = Environment::sky(SkyParams::default());
    let settings = Settings {
        radius: 1.0,
        bounce_reach: 4.0,
        ..Settings::default()
    };
    let mut effect = SsdoEffect::new(&device, &queue, &environment, &settings, WIDTH, HEIGHT)?;
    let readback = Readback::new(&device, WIDTH, HEIGHT);

    for frame in 0..FRAMES {
        // A slow orbit about the vertical axis through the boxes.
        let turn = Quat::from_rotation_y(0.05 * frame as f32);
        let eye = turn * Vec3::new(3.2, 2.4, 4.2);
        let view_from_world = look_at_mat4(eye, Vec3::new(0.0, 0.5, 0.0), Vec3::Y);

        // [per-frame]
        let mut encoder = device.create_command_encoder(&Default::default());
        gbuffer.draw(&queue, &mut encoder, view_from_world, clip_from_view);
        let camera = CameraMatrices::new(view_from_world, clip_from_view, convention);
        // No point lights here (`light_diffuse: None`): the bounce sends sky light only.
        let inputs = EffectInputs::new(&gbuffer.depth, &gbuffer.normal, &gbuffer.albedo);
        let out = effect.record(&device, &queue, &mut encoder, &camera, &inputs)?;
        readback.copy(&mut encoder, out.direct.texture()); // the host's use of the result
        queue.submit([encoder.finish()]);
        // [per-frame end]
    }

    let direct = readback.read(&device);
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
        "wrote {} ({WIDTH}x{HEIGHT}: SSDO direct light on this program's own G-buffer after {FRAMES} frames, input bind groups built {} time(s), {})",
        out.display(),
        effect.input_bindings_built(),
        adapter.get_info().name
    );
    Ok(())
}

/// A buffer the host copies an `Rgba16Float` output into, in the frame's
/// own encoder, and maps afterwards.
struct Readback {
    buffer: wgpu::Buffer,
    /// Bytes per row, padded to wgpu's copy alignment.
    row: u32,
    width: u32,
    height: u32,
}

impl Readback {
    fn new(device: &wgpu::Device, width: u32, height: u32) -> Readback {
        let row = (width * 8).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: (row * height) as u64,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        Readback {
            buffer,
            row,
            width,
            height,
        }
    }

    fn copy(&self, encoder: &mut wgpu::CommandEncoder, texture: &wgpu::Texture) {
        encoder.copy_texture_to_buffer(
            texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &self.buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(self.row),
                    rows_per_image: Some(self.height),
                },
            },
            texture.size(),
        );
    }

    /// The last copy as f32 texels, row 0 at the top.
    fn read(&self, device: &wgpu::Device) -> Vec<[f32; 4]> {
        self.buffer.slice(..).map_async(wgpu::MapMode::Read, |_| {});
        let _ = device.poll(wgpu::PollType::wait_indefinitely());
        let data = self
            .buffer
            .slice(..)
            .get_mapped_range()
            .expect("mapped readback buffer");
        data.chunks_exact(self.row as usize)
            .flat_map(|r| r[..(self.width * 8) as usize].chunks_exact(8))
            .map(|t| {
                std::array::from_fn(|c| {
                    readback::f16_to_f32(u16::from_le_bytes([t[2 * c], t[2 * c + 1]]))
                })
            })
            .collect()
    }
}
