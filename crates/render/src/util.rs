//! Small helpers for the passes: shader assembly, bind-group layout entries,
//! full-screen pipelines and their draws.

use crate::recorder::Recorder;

/// Format of the HDR intermediate targets: 16-bit floats carry 11 bits of
/// mantissa (relative error below 5e-4) over the range of radiance a frame
/// holds, at half the memory traffic of 32-bit floats.
pub const HDR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

/// Compiles a pass's shader with shaders/common.wgsl prepended.
pub fn shader(device: &wgpu::Device, label: &str, source: &str) -> wgpu::ShaderModule {
    let text = format!("{}\n{}", include_str!("shaders/common.wgsl"), source);
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(text.into()),
    })
}

pub fn depth_texture(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE | wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Depth,
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    }
}

/// A float texture read with `textureLoad` only.
pub fn float_texture(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE | wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: false },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    }
}

/// A bind group whose entries are texture views in binding order.
pub fn texture_bind_group(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::BindGroupLayout,
    views: &[&wgpu::TextureView],
) -> wgpu::BindGroup {
    let entries: Vec<_> = views
        .iter()
        .enumerate()
        .map(|(i, v)| wgpu::BindGroupEntry {
            binding: i as u32,
            resource: wgpu::BindingResource::TextureView(v),
        })
        .collect();
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(label),
        layout,
        entries: &entries,
    })
}

/// A full-screen pipeline over the frame bind group (0) and a pass group
/// (1): the shared `fullscreen` vertex shader and the pass's fragment
/// `entry_point`, writing one target per format.
pub fn fullscreen_pipeline(
    device: &wgpu::Device,
    label: &str,
    module: &wgpu::ShaderModule,
    entry_point: &str,
    frame_layout: &wgpu::BindGroupLayout,
    pass_layout: &wgpu::BindGroupLayout,
    targets: &[wgpu::TextureFormat],
) -> wgpu::RenderPipeline {
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(label),
        bind_group_layouts: &[Some(frame_layout), Some(pass_layout)],
        ..Default::default()
    });
    fullscreen_pipeline_with(device, label, module, entry_point, Some(&layout), targets)
}

/// [`fullscreen_pipeline`] with any pipeline layout (`None`: derived from
/// the shader), for passes outside the frame's bind groups.
pub fn fullscreen_pipeline_with(
    device: &wgpu::Device,
    label: &str,
    module: &wgpu::ShaderModule,
    entry_point: &str,
    layout: Option<&wgpu::PipelineLayout>,
    targets: &[wgpu::TextureFormat],
) -> wgpu::RenderPipeline {
    let targets: Vec<Option<wgpu::ColorTargetState>> =
        targets.iter().map(|f| Some((*f).into())).collect();
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout,
        vertex: wgpu::VertexState {
            module,
            entry_point: Some("fullscreen"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: Default::default(),
        depth_stencil: None,
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some(entry_point),
            compilation_options: Default::default(),
            targets: &targets,
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// Records a full-screen pass named `name` drawing `pipeline` into
/// `targets` (cleared first) with the frame group and the pass's group.
pub fn draw_fullscreen(
    rec: &mut Recorder,
    name: &'static str,
    targets: &[&wgpu::TextureView],
    pipeline: &wgpu::RenderPipeline,
    frame: &wgpu::BindGroup,
    bind: &wgpu::BindGroup,
) {
    draw_fullscreen_in(rec, name, targets, pipeline, frame, bind, None);
}

/// [`draw_fullscreen`] shading only the top-left `area` (width, height) of
/// the targets, when given: how half-resolution images live in full-size
/// targets.
pub fn draw_fullscreen_in(
    rec: &mut Recorder,
    name: &'static str,
    targets: &[&wgpu::TextureView],
    pipeline: &wgpu::RenderPipeline,
    frame: &wgpu::BindGroup,
    bind: &wgpu::BindGroup,
    area: Option<(u32, u32)>,
) {
    let attachments: Vec<_> = targets
        .iter()
        .map(|view| {
            Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                    store: wgpu::StoreOp::Store,
                },
            })
        })
        .collect();
    rec.render(name, &attachments, None, |pass| {
        if let Some((w, h)) = area {
            pass.set_viewport(0.0, 0.0, w as f32, h as f32, 0.0, 1.0);
        }
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, frame, &[]);
        pass.set_bind_group(1, bind, &[]);
        pass.draw(0..3, 0..1);
    });
}
