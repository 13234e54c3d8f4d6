//! Small helpers for the passes: shader assembly, bind-group layout entries,
//! full-screen pipelines and their draws.

use crate::recorder::Recorder;
use crate::settings::{Lookup, View};
use crate::views::DisplayRect;

/// Format of the HDR intermediate targets: 16-bit floats carry 11 bits of
/// mantissa (relative error below 5e-4) over the range of radiance a frame
/// holds, at half the memory traffic of 32-bit floats.
pub const HDR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

/// shaders/common.wgsl: the frame uniforms and the maths every pass shares.
pub const COMMON_WGSL: &str = include_str!("shaders/common.wgsl");

/// shaders/occlusion.wgsl: the occluder search of the passes that sample.
pub const OCCLUSION_WGSL: &str = include_str!("shaders/occlusion.wgsl");

/// The shader constants that mirror Rust enums, generated so they are never
/// written twice: `VIEW_*` (the composite's views, index in [`View::ALL`])
/// and `LOOKUP_*` (the resolved lookups, [`Lookup::shader_index`]).
pub fn shader_constants() -> String {
    let mut out = String::from("// Generated from the Rust enums (util.rs shader_constants).\n");
    let mut constant = |prefix: &str, name: &str, value: u32| {
        let name = name.to_uppercase().replace('-', "_");
        out.push_str(&format!("const {prefix}_{name}: u32 = {value}u;\n"));
    };
    for v in View::ALL {
        constant("VIEW", v.name(), v.index());
    }
    for l in Lookup::ALL.into_iter().filter(|l| *l != Lookup::Auto) {
        constant("LOOKUP", l.name(), l.shader_index());
    }
    out
}

/// A pass's whole shader source: the generated constants, common.wgsl, then
/// `parts` in order (occlusion.wgsl before the pass that samples).
pub fn shader_source(parts: &[&str]) -> String {
    let mut text = shader_constants();
    for part in [COMMON_WGSL].iter().chain(parts) {
        text.push('\n');
        text.push_str(part);
    }
    text
}

/// Compiles a pass's shader with the generated constants and
/// shaders/common.wgsl prepended.
pub fn shader(device: &wgpu::Device, label: &str, source: &str) -> wgpu::ShaderModule {
    shader_from(device, label, &[source])
}

/// Compiles the shader of [`shader_source`]`(parts)`.
pub fn shader_from(device: &wgpu::Device, label: &str, parts: &[&str]) -> wgpu::ShaderModule {
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(shader_source(parts).into()),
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

/// The layout most passes read their inputs through: a depth texture at
/// binding 0, then `floats` float textures at bindings 1 to `floats`
/// (each read with `textureLoad`); [`texture_bind_group`] fills it.
pub fn depth_and_float_textures_layout(
    device: &wgpu::Device,
    label: &str,
    floats: u32,
) -> wgpu::BindGroupLayout {
    let mut entries = vec![depth_texture(0)];
    entries.extend((1..=floats).map(float_texture));
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some(label),
        entries: &entries,
    })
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
    let variant = Variant {
        entry_point,
        constants: &[],
    };
    fullscreen_variant(
        device,
        label,
        module,
        &variant,
        frame_layout,
        pass_layout,
        targets,
    )
}

/// A variant of a full-screen pass: its fragment entry point and the values
/// of the pipeline-overridable constants (WGSL `override`) that select it.
pub struct Variant<'a> {
    pub entry_point: &'a str,
    pub constants: &'a [(&'a str, f64)],
}

/// [`fullscreen_pipeline`] for one [`Variant`]: the constants are set at
/// pipeline creation, so the shader compiler folds them and removes the
/// branches they decide (a CPU rasteriser would otherwise run both sides).
#[allow(clippy::too_many_arguments)]
pub fn fullscreen_variant(
    device: &wgpu::Device,
    label: &str,
    module: &wgpu::ShaderModule,
    variant: &Variant,
    frame_layout: &wgpu::BindGroupLayout,
    pass_layout: &wgpu::BindGroupLayout,
    targets: &[wgpu::TextureFormat],
) -> wgpu::RenderPipeline {
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(label),
        bind_group_layouts: &[Some(frame_layout), Some(pass_layout)],
        ..Default::default()
    });
    create_fullscreen(device, label, module, variant, Some(&layout), targets)
}

/// [`fullscreen_variant`] over the bind group layouts `layouts` (group i
/// at index i).
pub fn fullscreen_variant_groups(
    device: &wgpu::Device,
    label: &str,
    module: &wgpu::ShaderModule,
    variant: &Variant,
    layouts: &[&wgpu::BindGroupLayout],
    targets: &[wgpu::TextureFormat],
) -> wgpu::RenderPipeline {
    let layouts: Vec<_> = layouts.iter().map(|l| Some(*l)).collect();
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(label),
        bind_group_layouts: &layouts,
        ..Default::default()
    });
    create_fullscreen(device, label, module, variant, Some(&layout), targets)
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
    let variant = Variant {
        entry_point,
        constants: &[],
    };
    create_fullscreen(device, label, module, &variant, layout, targets)
}

/// [`fullscreen_variant`] with any pipeline layout.
pub fn fullscreen_variant_with(
    device: &wgpu::Device,
    label: &str,
    module: &wgpu::ShaderModule,
    variant: &Variant,
    layout: &wgpu::PipelineLayout,
    targets: &[wgpu::TextureFormat],
) -> wgpu::RenderPipeline {
    create_fullscreen(device, label, module, variant, Some(layout), targets)
}

fn create_fullscreen(
    device: &wgpu::Device,
    label: &str,
    module: &wgpu::ShaderModule,
    variant: &Variant,
    layout: Option<&wgpu::PipelineLayout>,
    targets: &[wgpu::TextureFormat],
) -> wgpu::RenderPipeline {
    let targets: Vec<Option<wgpu::ColorTargetState>> =
        targets.iter().map(|f| Some((*f).into())).collect();
    fullscreen_with_states(device, label, module, variant, layout, &targets)
}

/// [`fullscreen_variant_with`] whose targets carry their own blend state
/// and write mask (a pass that blends into what a target holds).
pub fn fullscreen_with_states(
    device: &wgpu::Device,
    label: &str,
    module: &wgpu::ShaderModule,
    variant: &Variant,
    layout: Option<&wgpu::PipelineLayout>,
    targets: &[Option<wgpu::ColorTargetState>],
) -> wgpu::RenderPipeline {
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
            entry_point: Some(variant.entry_point),
            compilation_options: wgpu::PipelineCompilationOptions {
                constants: variant.constants,
                ..Default::default()
            },
            targets,
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// A colour target cleared to transparent and stored: what every
/// fullscreen pass writes.
pub fn cleared_attachment(view: &wgpu::TextureView) -> Option<wgpu::RenderPassColorAttachment<'_>> {
    Some(wgpu::RenderPassColorAttachment {
        view,
        depth_slice: None,
        resolve_target: None,
        ops: wgpu::Operations {
            load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
            store: wgpu::StoreOp::Store,
        },
    })
}

/// A colour attachment that keeps what `view` holds where the pass does
/// not draw.
pub fn kept_attachment(view: &wgpu::TextureView) -> Option<wgpu::RenderPassColorAttachment<'_>> {
    Some(wgpu::RenderPassColorAttachment {
        view,
        depth_slice: None,
        resolve_target: None,
        ops: wgpu::Operations {
            load: wgpu::LoadOp::Load,
            store: wgpu::StoreOp::Store,
        },
    })
}

/// Records a full-screen pass named `name` drawing `pipeline` into
/// `targets` (cleared first) with the frame group and the pass's group,
/// shading only the pixels of `area` when given: how the passes after
/// lighting shade the displayed frame alone inside its guard band
/// (views/mod.rs), and how half-resolution images live in full-size
/// targets.
pub fn draw_fullscreen_in(
    rec: &mut Recorder,
    name: &'static str,
    targets: &[&wgpu::TextureView],
    pipeline: &wgpu::RenderPipeline,
    frame: &wgpu::BindGroup,
    bind: &wgpu::BindGroup,
    area: Option<DisplayRect>,
) {
    draw_fullscreen_groups(rec, name, targets, pipeline, &[frame, bind], area);
}

/// [`draw_fullscreen_in`] with the bind groups `groups` (group i at index
/// i): the passes that search bind the extra views as group 2.
pub fn draw_fullscreen_groups(
    rec: &mut Recorder,
    name: &'static str,
    targets: &[&wgpu::TextureView],
    pipeline: &wgpu::RenderPipeline,
    groups: &[&wgpu::BindGroup],
    area: Option<DisplayRect>,
) {
    let attachments: Vec<_> = targets
        .iter()
        .map(|view| cleared_attachment(view))
        .collect();
    draw_fullscreen_into(rec, name, &attachments, pipeline, groups, area);
}

/// [`draw_fullscreen_in`] into one target that keeps what lies outside
/// `area`: the far-field factor's blur leaves the guard band's unblurred
/// factor to the senders there, and `direct` × F writes in place.
pub fn draw_fullscreen_keeping(
    rec: &mut Recorder,
    name: &'static str,
    target: &wgpu::TextureView,
    pipeline: &wgpu::RenderPipeline,
    groups: &[&wgpu::BindGroup],
    area: DisplayRect,
) {
    let attachments = [kept_attachment(target)];
    draw_fullscreen_into(rec, name, &attachments, pipeline, groups, Some(area));
}

fn draw_fullscreen_into(
    rec: &mut Recorder,
    name: &'static str,
    attachments: &[Option<wgpu::RenderPassColorAttachment<'_>>],
    pipeline: &wgpu::RenderPipeline,
    groups: &[&wgpu::BindGroup],
    area: Option<DisplayRect>,
) {
    rec.render(name, attachments, None, |pass| {
        if let Some(r) = area {
            let (x, y, w, h) = (r.x as f32, r.y as f32, r.width as f32, r.height as f32);
            pass.set_viewport(x, y, w, h, 0.0, 1.0);
        }
        pass.set_pipeline(pipeline);
        for (i, group) in groups.iter().enumerate() {
            pass.set_bind_group(i as u32, *group, &[]);
        }
        pass.draw(0..3, 0..1);
    });
}

/// What the tests that hold a Rust struct to its WGSL twin share.
#[cfg(test)]
pub(crate) mod layout_test {
    /// (name, offset) of each named field of a struct, in declaration order.
    macro_rules! fields {
        ($t:ty: $($f:ident),* $(,)?) => {
            vec![$((stringify!($f), std::mem::offset_of!($t, $f))),*]
        };
    }
    pub(crate) use fields;

    /// The members (name, offset) and size of struct `name` in `source`, as
    /// naga lays it out.
    fn wgsl_layout(source: &str, name: &str) -> (Vec<(String, usize)>, usize) {
        let module = wgpu::naga::front::wgsl::parse_str(source).expect("the source parses");
        let (_, ty) = module
            .types
            .iter()
            .find(|(_, t)| t.name.as_deref() == Some(name))
            .unwrap_or_else(|| panic!("no struct {name} in the source"));
        let wgpu::naga::TypeInner::Struct { members, span } = &ty.inner else {
            panic!("{name} is not a struct");
        };
        let members = members
            .iter()
            .map(|m| (m.name.clone().unwrap_or_default(), m.offset as usize))
            .collect();
        (members, *span as usize)
    }

    /// The Rust fields (padding left out, as WGSL leaves it implicit) have
    /// the WGSL members' names and offsets, and the sizes agree.
    pub(crate) fn assert_same_layout(
        source: &str,
        name: &str,
        rust: Vec<(&str, usize)>,
        rust_size: usize,
    ) {
        let (wgsl, wgsl_size) = wgsl_layout(source, name);
        let rust: Vec<(String, usize)> =
            rust.into_iter().map(|(n, o)| (n.to_string(), o)).collect();
        assert_eq!(
            rust, wgsl,
            "{name}: Rust fields vs WGSL members (name, offset)"
        );
        assert_eq!(rust_size, wgsl_size, "{name}: Rust size vs WGSL size");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_generated_constants_follow_the_rust_enums() {
        let c = shader_constants();
        assert!(c.contains("const VIEW_FINAL: u32 = 0u;\n"), "{c}");
        assert!(c.contains("const VIEW_DIRECT_RAW: u32 = 6u;\n"), "{c}");
        assert!(c.contains("const VIEW_SKY: u32 = 10u;\n"), "{c}");
        assert!(c.contains("const LOOKUP_CUBE: u32 = 0u;\n"), "{c}");
        assert!(c.contains("const LOOKUP_MAP: u32 = 1u;\n"), "{c}");
        assert!(c.contains("const LOOKUP_SH: u32 = 2u;\n"), "{c}");
        assert!(
            !c.contains("AUTO"),
            "auto is resolved before the shaders: {c}"
        );
        assert_eq!(c.matches("const VIEW_").count(), View::ALL.len());
    }

    /// Each pass's assembled source parses and validates (what the device
    /// would refuse at pipeline creation).
    #[test]
    fn every_pass_shader_validates() {
        use wgpu::naga;
        let passes: [(&str, &[&str]); 17] = [
            ("geometry", &[include_str!("gbuffer/gbuffer.wgsl")]),
            (
                "layers",
                &[
                    include_str!("gbuffer/gbuffer.wgsl"),
                    include_str!("layers/layers.wgsl"),
                ],
            ),
            (
                "lighting",
                &[
                    crate::shadows::LOOKUP_WGSL,
                    crate::shadows::CONTACT_WGSL,
                    include_str!("lighting/lighting.wgsl"),
                ],
            ),
            (
                "ssdo direct",
                &[OCCLUSION_WGSL, include_str!("ssdo/direct.wgsl")],
            ),
            (
                "ssdo indirect",
                &[
                    OCCLUSION_WGSL,
                    crate::shadows::far_bounce::OFF_WGSL,
                    include_str!("ssdo/indirect.wgsl"),
                ],
            ),
            (
                "ssdo indirect, far bounce",
                &[
                    OCCLUSION_WGSL,
                    crate::shadows::far_bounce::LOOKUP_WGSL,
                    include_str!("ssdo/indirect.wgsl"),
                ],
            ),
            (
                "far-bounce maps",
                &[
                    crate::gbuffer::GBUFFER_WGSL,
                    crate::shadows::LOOKUP_WGSL,
                    crate::lighting::SENDER_LIGHT_WGSL,
                    crate::shadows::far_field::FAR_FIELD_MAPS_WGSL,
                    include_str!("shadows/far_bounce.wgsl"),
                ],
            ),
            ("ssao", &[OCCLUSION_WGSL, include_str!("ssao/ssao.wgsl")]),
            (
                "vb",
                &[
                    OCCLUSION_WGSL,
                    crate::shadows::far_bounce::OFF_WGSL,
                    include_str!("vb/vb.wgsl"),
                ],
            ),
            (
                "vb, far bounce",
                &[
                    OCCLUSION_WGSL,
                    crate::shadows::far_bounce::LOOKUP_WGSL,
                    include_str!("vb/vb.wgsl"),
                ],
            ),
            ("blur", &[include_str!("blur/blur.wgsl")]),
            ("temporal", &[include_str!("temporal/temporal.wgsl")]),
            ("sky", &[include_str!("sky/sky.wgsl")]),
            (
                "env-shadows",
                &[
                    crate::shadows::far_field::FAR_FIELD_MAPS_WGSL,
                    crate::shadows::far_field::FAR_FIELD_WGSL,
                ],
            ),
            (
                "sun-shadow",
                &[
                    crate::shadows::LOOKUP_WGSL,
                    crate::shadows::sun_shadow::SUN_SHADOW_WGSL,
                ],
            ),
            (
                "far-field apply",
                &[crate::shadows::far_field::FAR_FIELD_APPLY_WGSL],
            ),
            ("composite", &[include_str!("composite/composite.wgsl")]),
        ];
        for (name, parts) in passes {
            let source = shader_source(parts);
            let module = naga::front::wgsl::parse_str(&source)
                .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(&source)));
            naga::valid::Validator::new(
                naga::valid::ValidationFlags::all(),
                naga::valid::Capabilities::default(),
            )
            .validate(&module)
            .unwrap_or_else(|e| panic!("{name}: {e:?}"));
        }
    }
}
