//! Measures what one texture read costs in a full-screen fragment pass on
//! this adapter, by kind of read (16 reads per pixel at 1280 x 720).

use std::time::Instant;

use ssdo_render::Gpu;

const SHADER: &str = r#"
@group(0) @binding(0) var depth_tex: texture_depth_2d;
@group(0) @binding(1) var r32_tex: texture_2d<f32>;
@group(0) @binding(2) var rgba16_tex: texture_2d<f32>;
@group(0) @binding(3) var cube_tex: texture_cube<f32>;
@group(0) @binding(4) var oct_tex: texture_2d<f32>;
@group(0) @binding(5) var lin: sampler;
struct Coeffs { c: array<vec4<f32>, 16> };
@group(0) @binding(6) var<uniform> coeffs: Coeffs;
fn sh16(d: vec3<f32>) -> vec3<f32> {
    let x = d.x; let y = d.y; let z = d.z;
    var l = coeffs.c[0].xyz * 0.282095;
    l += (coeffs.c[1].xyz * y + coeffs.c[2].xyz * z + coeffs.c[3].xyz * x) * 0.488603;
    l += coeffs.c[4].xyz * (1.092548 * x * y) + coeffs.c[5].xyz * (1.092548 * y * z);
    l += coeffs.c[6].xyz * (0.315392 * (3.0 * z * z - 1.0));
    l += coeffs.c[7].xyz * (1.092548 * x * z) + coeffs.c[8].xyz * (0.546274 * (x * x - y * y));
    let z2 = 5.0 * z * z;
    l += coeffs.c[9].xyz * (0.590044 * y * (3.0 * x * x - y * y));
    l += coeffs.c[10].xyz * (2.890611 * x * y * z);
    l += coeffs.c[11].xyz * (0.457046 * y * (z2 - 1.0));
    l += coeffs.c[12].xyz * (0.373176 * z * (z2 - 3.0));
    l += coeffs.c[13].xyz * (0.457046 * x * (z2 - 1.0));
    l += coeffs.c[14].xyz * (1.445306 * z * (x * x - y * y));
    l += coeffs.c[15].xyz * (0.590044 * x * (x * x - 3.0 * y * y));
    return max(l, vec3<f32>(0.0));
}
@fragment fn sh_uniform(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(frag.xy);
    var acc = vec3<f32>(0.0);
    for (var i = 0; i < 16; i++) { acc += sh16(dir(p, i)); }
    return vec4<f32>(acc, 1.0);
}
fn sh16_local(c: ptr<function, array<vec3<f32>, 16>>, d: vec3<f32>) -> vec3<f32> {
    let x = d.x; let y = d.y; let z = d.z;
    var l = (*c)[0] * 0.282095;
    l += ((*c)[1] * y + (*c)[2] * z + (*c)[3] * x) * 0.488603;
    l += (*c)[4] * (1.092548 * x * y) + (*c)[5] * (1.092548 * y * z);
    l += (*c)[6] * (0.315392 * (3.0 * z * z - 1.0));
    l += (*c)[7] * (1.092548 * x * z) + (*c)[8] * (0.546274 * (x * x - y * y));
    let z2 = 5.0 * z * z;
    l += (*c)[9] * (0.590044 * y * (3.0 * x * x - y * y));
    l += (*c)[10] * (2.890611 * x * y * z);
    l += (*c)[11] * (0.457046 * y * (z2 - 1.0));
    l += (*c)[12] * (0.373176 * z * (z2 - 3.0));
    l += (*c)[13] * (0.457046 * x * (z2 - 1.0));
    l += (*c)[14] * (1.445306 * z * (x * x - y * y));
    l += (*c)[15] * (0.590044 * x * (x * x - 3.0 * y * y));
    return max(l, vec3<f32>(0.0));
}
@fragment fn sh_hoisted(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(frag.xy);
    var c: array<vec3<f32>, 16>;
    for (var k = 0; k < 16; k++) { c[k] = coeffs.c[k].xyz; }
    var acc = vec3<f32>(0.0);
    for (var i = 0; i < 16; i++) { acc += sh16_local(&c, dir(p, i)); }
    return vec4<f32>(acc, 1.0);
}
fn sh16_args(c0: vec3<f32>, c1: vec3<f32>, c2: vec3<f32>, c3: vec3<f32>, d: vec3<f32>) -> vec3<f32> {
    return c0 + c1 * d.y + c2 * d.z + c3 * d.x;
}
@fragment fn sh_band1_hoisted_lets(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(frag.xy);
    let c0 = coeffs.c[0].xyz; let c1 = coeffs.c[1].xyz; let c2 = coeffs.c[2].xyz; let c3 = coeffs.c[3].xyz;
    var acc = vec3<f32>(0.0);
    for (var i = 0; i < 16; i++) { acc += sh16_args(c0, c1, c2, c3, dir(p, i)); }
    return vec4<f32>(acc, 1.0);
}
@fragment fn sh_uniform_branchy(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(frag.xy);
    var acc = vec3<f32>(0.0);
    for (var i = 0; i < 16; i++) { if ((p.x + i) & 3) == 0 { acc += sh16(dir(p, i)); } }
    return vec4<f32>(acc, 1.0);
}
@vertex fn vs(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}
fn offset(p: vec2<i32>, i: i32) -> vec2<i32> {
    return clamp(p + vec2<i32>((i * 37) % 61 - 30, (i * 23) % 41 - 20), vec2<i32>(0), vec2<i32>(1279, 719));
}
fn dir(p: vec2<i32>, i: i32) -> vec3<f32> {
    let a = f32(i) * 0.7 + f32(p.x) * 0.001;
    return normalize(vec3<f32>(cos(a), 0.5 + 0.01 * f32(p.y % 7), sin(a)));
}
@fragment fn none(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(frag.xy);
    var acc = 0.0;
    for (var i = 0; i < 16; i++) { acc += f32(offset(p, i).x) * 1e-3 + dir(p, i).x; }
    return vec4<f32>(acc);
}
@fragment fn depth(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(frag.xy);
    var acc = 0.0;
    for (var i = 0; i < 16; i++) { acc += textureLoad(depth_tex, offset(p, i), 0) + dir(p, i).x; }
    return vec4<f32>(acc);
}
@fragment fn r32(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(frag.xy);
    var acc = 0.0;
    for (var i = 0; i < 16; i++) { acc += textureLoad(r32_tex, offset(p, i), 0).x + dir(p, i).x; }
    return vec4<f32>(acc);
}
fn offset_small(p: vec2<i32>, i: i32) -> vec2<i32> {
    let q = p / 4;
    return clamp(q + vec2<i32>(((i * 37) % 61 - 30) / 4, ((i * 23) % 41 - 20) / 4), vec2<i32>(0), vec2<i32>(319, 179));
}
@fragment fn r32_deinterleaved(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(frag.xy);
    var acc = 0.0;
    for (var i = 0; i < 16; i++) { acc += textureLoad(r32_tex, offset_small(p, i), 0).x + dir(p, i).x; }
    return vec4<f32>(acc);
}
@fragment fn rgba16(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(frag.xy);
    var acc = 0.0;
    for (var i = 0; i < 16; i++) { acc += textureLoad(rgba16_tex, offset(p, i), 0).x + dir(p, i).x; }
    return vec4<f32>(acc);
}
@fragment fn cube_trilinear(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(frag.xy);
    var acc = vec3<f32>(0.0);
    for (var i = 0; i < 16; i++) { acc += textureSampleLevel(cube_tex, lin, dir(p, i), 3.3).rgb; }
    return vec4<f32>(acc, 1.0);
}
@fragment fn cube_one_level(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(frag.xy);
    var acc = vec3<f32>(0.0);
    for (var i = 0; i < 16; i++) { acc += textureSampleLevel(cube_tex, lin, dir(p, i), 3.0).rgb; }
    return vec4<f32>(acc, 1.0);
}
fn oct(d: vec3<f32>) -> vec2<f32> {
    let n = d / (abs(d.x) + abs(d.y) + abs(d.z));
    var e = n.xz;
    if n.y < 0.0 { e = (1.0 - abs(n.zx)) * select(vec2<f32>(-1.0), vec2<f32>(1.0), n.xz >= vec2<f32>(0.0)); }
    return e * 0.5 + 0.5;
}
@fragment fn oct_load(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(frag.xy);
    var acc = vec3<f32>(0.0);
    for (var i = 0; i < 16; i++) { acc += textureLoad(oct_tex, vec2<i32>(oct(dir(p, i)) * 31.99), 0).rgb; }
    return vec4<f32>(acc, 1.0);
}
@fragment fn octahedral(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(frag.xy);
    var acc = vec3<f32>(0.0);
    for (var i = 0; i < 16; i++) { acc += textureSampleLevel(oct_tex, lin, oct(dir(p, i)), 0.0).rgb; }
    return vec4<f32>(acc, 1.0);
}
"#;

fn tex(
    gpu: &Gpu,
    w: u32,
    h: u32,
    layers: u32,
    mips: u32,
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
) -> wgpu::Texture {
    gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: None,
        size: wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: layers,
        },
        mip_level_count: mips,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats: &[],
    })
}

fn main() {
    let gpu = Gpu::headless().unwrap();
    let d = &gpu.device;
    println!("{}", gpu.adapter_description());
    use wgpu::TextureFormat as F;
    use wgpu::TextureUsages as U;
    let depth = tex(&gpu, 1280, 720, 1, 1, F::Depth32Float, U::TEXTURE_BINDING);
    let r32 = tex(&gpu, 1280, 720, 1, 1, F::R32Float, U::TEXTURE_BINDING);
    let rgba16 = tex(&gpu, 1280, 720, 1, 1, F::Rgba16Float, U::TEXTURE_BINDING);
    let cube = tex(&gpu, 256, 256, 6, 9, F::Rgba16Float, U::TEXTURE_BINDING);
    let octt = tex(&gpu, 32, 32, 1, 1, F::Rgba16Float, U::TEXTURE_BINDING);
    let out = tex(&gpu, 1280, 720, 1, 1, F::Rgba16Float, U::RENDER_ATTACHMENT);
    let out_view = out.create_view(&Default::default());
    let sampler = d.create_sampler(&wgpu::SamplerDescriptor {
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        mipmap_filter: wgpu::MipmapFilterMode::Linear,
        ..Default::default()
    });
    let m = d.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: None,
        source: wgpu::ShaderSource::Wgsl(SHADER.into()),
    });
    let cube_view = cube.create_view(&wgpu::TextureViewDescriptor {
        dimension: Some(wgpu::TextureViewDimension::Cube),
        ..Default::default()
    });
    let coeff_buffer = d.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size: 256,
        usage: wgpu::BufferUsages::UNIFORM,
        mapped_at_creation: false,
    });
    for entry in [
        "none",
        "depth",
        "r32",
        "r32_deinterleaved",
        "rgba16",
        "cube_trilinear",
        "cube_one_level",
        "octahedral",
        "oct_load",
        "sh_uniform",
        "sh_uniform_branchy",
        "sh_hoisted",
        "sh_band1_hoisted_lets",
    ] {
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
                entry_point: Some(entry),
                compilation_options: Default::default(),
                targets: &[Some(F::Rgba16Float.into())],
            }),
            multiview_mask: None,
            cache: None,
        });
        let layout = p.get_bind_group_layout(0);
        let views = [
            depth.create_view(&Default::default()),
            r32.create_view(&Default::default()),
            rgba16.create_view(&Default::default()),
            cube_view.clone(),
            octt.create_view(&Default::default()),
        ];
        // Auto layouts only hold what the entry point uses.
        let used: &[u32] = match entry {
            "none" => &[],
            "depth" => &[0],
            "r32" | "r32_deinterleaved" => &[1],
            "oct_load" => &[4],
            "sh_uniform" | "sh_uniform_branchy" | "sh_hoisted" | "sh_band1_hoisted_lets" => &[6],
            "rgba16" => &[2],
            "cube_trilinear" | "cube_one_level" => &[3, 5],
            _ => &[4, 5],
        };
        let entries: Vec<_> = used
            .iter()
            .map(|&b| wgpu::BindGroupEntry {
                binding: b,
                resource: match b {
                    5 => wgpu::BindingResource::Sampler(&sampler),
                    6 => coeff_buffer.as_entire_binding(),
                    _ => wgpu::BindingResource::TextureView(&views[b as usize]),
                },
            })
            .collect();
        let bg = (!used.is_empty()).then(|| {
            d.create_bind_group(&wgpu::BindGroupDescriptor {
                label: None,
                layout: &layout,
                entries: &entries,
            })
        });
        let mut best = f64::INFINITY;
        for _ in 0..8 {
            let mut e = d.create_command_encoder(&Default::default());
            {
                let mut pass = e.begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: None,
                    color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                        view: &out_view,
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
                if let Some(bg) = &bg {
                    pass.set_bind_group(0, bg, &[]);
                }
                pass.draw(0..3, 0..1);
            }
            let start = Instant::now();
            gpu.queue.submit([e.finish()]);
            gpu.wait();
            best = best.min(start.elapsed().as_secs_f64() * 1e3);
        }
        println!(
            "{entry:>15}: {best:7.2} ms  ({:.2} ns per pixel-read)",
            best * 1e6 / (1280.0 * 720.0 * 16.0)
        );
    }
}
