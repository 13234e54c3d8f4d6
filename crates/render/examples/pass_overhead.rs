//! Measures what a full-screen pass costs on this adapter as a compute
//! shader and as a fragment shader, for a few output formats.

use std::time::Instant;

use ssdo_render::Gpu;

const COMPUTE: &str = r#"
@group(0) @binding(0) var src: texture_2d<f32>;
@group(0) @binding(1) var dst: texture_storage_2d<FORMAT, write>;
@compute @workgroup_size(WX, WY)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let p = vec2<i32>(id.xy);
    if p.x >= 1280 || p.y >= 720 { return; }
    var acc = vec4<f32>(0.0);
    for (var i = 0; i < TAPS; i++) {
        acc += textureLoad(src, (p + vec2<i32>(i * 3, i)) & vec2<i32>(1023, 511), 0);
    }
    textureStore(dst, p, acc);
}
"#;

const FRAGMENT: &str = r#"
@group(0) @binding(0) var src: texture_2d<f32>;
@vertex fn vs(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}
@fragment fn fs(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(frag.xy);
    var acc = vec4<f32>(0.0);
    for (var i = 0; i < TAPS; i++) {
        acc += textureLoad(src, (p + vec2<i32>(i * 3, i)) & vec2<i32>(1023, 511), 0);
    }
    return acc;
}
"#;

fn main() {
    let gpu = Gpu::headless().unwrap();
    let d = &gpu.device;
    println!("{}", gpu.adapter_description());
    let src = d.create_texture(&wgpu::TextureDescriptor {
        label: None,
        size: wgpu::Extent3d {
            width: 1024,
            height: 512,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba16Float,
        usage: wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    });
    let src_view = src.create_view(&Default::default());
    for taps in [1, 16] {
        for (format, wgsl) in [
            (wgpu::TextureFormat::Rgba32Float, "rgba32float"),
            (wgpu::TextureFormat::Rgba16Float, "rgba16float"),
        ] {
            let dst = d.create_texture(&wgpu::TextureDescriptor {
                label: None,
                size: wgpu::Extent3d {
                    width: 1280,
                    height: 720,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage: wgpu::TextureUsages::STORAGE_BINDING
                    | wgpu::TextureUsages::RENDER_ATTACHMENT,
                view_formats: &[],
            });
            let dst_view = dst.create_view(&Default::default());
            for (wx, wy) in [(8, 8), (16, 16), (64, 1)] {
                let text = COMPUTE
                    .replace("FORMAT", wgsl)
                    .replace("TAPS", &taps.to_string())
                    .replace("WX", &wx.to_string())
                    .replace("WY", &wy.to_string());
                let m = d.create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: None,
                    source: wgpu::ShaderSource::Wgsl(text.into()),
                });
                let p = d.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: None,
                    layout: None,
                    module: &m,
                    entry_point: Some("main"),
                    compilation_options: Default::default(),
                    cache: None,
                });
                let bg = d.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: None,
                    layout: &p.get_bind_group_layout(0),
                    entries: &[
                        wgpu::BindGroupEntry {
                            binding: 0,
                            resource: wgpu::BindingResource::TextureView(&src_view),
                        },
                        wgpu::BindGroupEntry {
                            binding: 1,
                            resource: wgpu::BindingResource::TextureView(&dst_view),
                        },
                    ],
                });
                let t = time(&gpu, |e| {
                    let mut pass = e.begin_compute_pass(&Default::default());
                    pass.set_pipeline(&p);
                    pass.set_bind_group(0, &bg, &[]);
                    pass.dispatch_workgroups(1280u32.div_ceil(wx), 720u32.div_ceil(wy), 1);
                });
                println!("compute  {wx:>2}x{wy:<2} {format:?} taps {taps:>2}: {t:7.2} ms");
            }
            let text = FRAGMENT.replace("TAPS", &taps.to_string());
            let m = d.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: None,
                source: wgpu::ShaderSource::Wgsl(text.into()),
            });
            let p = d.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: None,
                layout: None,
                vertex: wgpu::VertexState {
                    module: &m,
                    entry_point: Some("vs"),
                    compilation_options: Default::default(),
                    buffers: &[],
                },
                primitive: Default::default(),
                depth_stencil: None,
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &m,
                    entry_point: Some("fs"),
                    compilation_options: Default::default(),
                    targets: &[Some(format.into())],
                }),
                multiview_mask: None,
                cache: None,
            });
            let bg = d.create_bind_group(&wgpu::BindGroupDescriptor {
                label: None,
                layout: &p.get_bind_group_layout(0),
                entries: &[wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&src_view),
                }],
            });
            let t = time(&gpu, |e| {
                let mut pass = e.begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: None,
                    color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                        view: &dst_view,
                        depth_slice: None,
                        resolve_target: None,
                        ops: wgpu::Operations {
                            load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                            store: wgpu::StoreOp::Store,
                        },
                    })],
                    ..Default::default()
                });
                pass.set_pipeline(&p);
                pass.set_bind_group(0, &bg, &[]);
                pass.draw(0..3, 0..1);
            });
            println!("fragment       {format:?} taps {taps:>2}: {t:7.2} ms");
        }
    }
}

fn time(gpu: &Gpu, record: impl Fn(&mut wgpu::CommandEncoder)) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..6 {
        let mut e = gpu.device.create_command_encoder(&Default::default());
        record(&mut e);
        let start = Instant::now();
        gpu.queue.submit([e.finish()]);
        gpu.wait();
        best = best.min(start.elapsed().as_secs_f64() * 1e3);
    }
    best
}
