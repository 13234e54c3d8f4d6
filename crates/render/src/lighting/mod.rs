//! Pass 2, lighting: Blinn-Phong from the point and directional lights into
//! `light`, and their diffuse part with the environment sun's into the
//! senders' light the bounce reads, shadowed by the shadow maps
//! ([`crate::shadows`], bind group 2; the environment sun's shadow by the
//! `sun-shadow` pass, [`crate::shadows::sun_shadow`]).

use crate::recorder::Recorder;
use crate::shadows;
use crate::targets::FrameTargets;
use crate::util::{self, HDR_FORMAT};

/// sender_light.wgsl: the lights' diffuse irradiance at a sender the main
/// lighting pass does not shade (layer 2's, the extra views'), shadowed.
pub const SENDER_LIGHT_WGSL: &str = include_str!("sender_light.wgsl");

/// What the lighting shader must do for a scene's lights and settings: each
/// flag a pipeline constant of lighting.wgsl, so that a CPU rasteriser
/// (which runs both sides of a branch) runs only the code in use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LightingVariant {
    /// Some light has shadow-map tiles.
    pub shadow_maps: bool,
    /// Some shadowed light has a size: the blocker search and the filter.
    pub soft_shadows: bool,
    /// Contact shadows are on (and some light is shadowed).
    pub contact_shadows: bool,
    /// The scene has directional lights (the environment's sun aside).
    pub directional_lights: bool,
    /// The environment's sun was taken out (`sun = auto`): its light from
    /// the `sun-shadow` target.
    pub env_sun: bool,
}

impl LightingVariant {
    fn constants(self) -> [(&'static str, f64); 5] {
        let flag = |on: bool| if on { 1.0 } else { 0.0 };
        [
            ("SHADOW_MAPS", flag(self.shadow_maps)),
            ("SOFT_SHADOWS", flag(self.soft_shadows)),
            ("CONTACT_SHADOWS", flag(self.contact_shadows)),
            ("DIRECTIONAL_LIGHTS", flag(self.directional_lights)),
            ("ENV_SUN", flag(self.env_sun)),
        ]
    }
}

pub struct LightingPass {
    layout: wgpu::BindGroupLayout,
    pipeline_layout: wgpu::PipelineLayout,
    module: wgpu::ShaderModule,
    /// The variants compiled so far; the last one selected is in use.
    pipelines: Vec<(LightingVariant, wgpu::RenderPipeline)>,
    current: usize,
}

impl LightingPass {
    pub fn new(
        device: &wgpu::Device,
        frame_layout: &wgpu::BindGroupLayout,
        shadow_layout: &wgpu::BindGroupLayout,
        variant: LightingVariant,
    ) -> Self {
        let layout = util::depth_and_float_textures_layout(device, "lighting", 4);
        let module = util::shader_from(
            device,
            "lighting",
            &[
                shadows::LOOKUP_WGSL,
                shadows::CONTACT_WGSL,
                include_str!("lighting.wgsl"),
            ],
        );
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("lighting"),
            bind_group_layouts: &[Some(frame_layout), Some(&layout), Some(shadow_layout)],
            ..Default::default()
        });
        let mut pass = LightingPass {
            layout,
            pipeline_layout,
            module,
            pipelines: Vec::new(),
            current: 0,
        };
        pass.select(device, variant);
        pass
    }

    /// Uses `variant` from now on, compiling it the first time.
    pub fn select(&mut self, device: &wgpu::Device, variant: LightingVariant) {
        if let Some(i) = self.pipelines.iter().position(|(v, _)| *v == variant) {
            self.current = i;
            return;
        }
        let constants = variant.constants();
        let pipeline = util::fullscreen_variant_with(
            device,
            "lighting",
            &self.module,
            &util::Variant {
                entry_point: "main",
                constants: &constants,
            },
            &self.pipeline_layout,
            &[HDR_FORMAT, HDR_FORMAT, HDR_FORMAT],
        );
        self.pipelines.push((variant, pipeline));
        self.current = self.pipelines.len() - 1;
    }

    pub fn bind(&self, device: &wgpu::Device, t: &FrameTargets) -> wgpu::BindGroup {
        let g = &t.gbuffer;
        util::texture_bind_group(
            device,
            "lighting",
            &self.layout,
            &[
                &g.depth.view,
                &g.normal.view,
                &g.albedo.view,
                &t.far_field.view,
                &t.sun_shadow.view,
            ],
        )
    }

    /// G-buffer (and the `sun-shadow` target) → the senders' light,
    /// `light` and the environment's sun.
    pub fn record(
        &self,
        rec: &mut Recorder,
        frame: &wgpu::BindGroup,
        bind: &wgpu::BindGroup,
        shadow_lookups: &wgpu::BindGroup,
        t: &FrameTargets,
    ) {
        rec.render(
            "lighting",
            &[
                util::cleared_attachment(&t.light_diffuse.view),
                util::cleared_attachment(&t.light.view),
                util::cleared_attachment(&t.env_sun.view),
            ],
            None,
            |pass| {
                pass.set_pipeline(&self.pipelines[self.current].1);
                pass.set_bind_group(0, frame, &[]);
                pass.set_bind_group(1, bind, &[]);
                pass.set_bind_group(2, shadow_lookups, &[]);
                pass.draw(0..3, 0..1);
            },
        );
    }
}
