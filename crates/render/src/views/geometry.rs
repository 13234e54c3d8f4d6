//! The `geometry-views` pass: every extra view's depth, normal and
//! radiance ([`super::extra::ExtraViews`]), rendered every frame (the views
//! follow the main camera). geometry.wgsl says what each texel holds.

use super::extra::{ExtraViews, view_layout};
use crate::gbuffer::{GBUFFER_WGSL, cleared, cleared_depth, draw_objects, mesh_pipeline};
use crate::recorder::Recorder;
use crate::scene_gpu::SceneGpu;
use crate::targets::NORMAL_FORMAT;
use crate::util::{self, HDR_FORMAT};

pub struct GeometryViewsPass {
    pipeline: wgpu::RenderPipeline,
}

impl GeometryViewsPass {
    pub fn new(
        device: &wgpu::Device,
        frame_layout: &wgpu::BindGroupLayout,
        material_layout: &wgpu::BindGroupLayout,
        shadow_layout: &wgpu::BindGroupLayout,
    ) -> Self {
        let module = util::shader_from(
            device,
            "geometry-views",
            &[
                GBUFFER_WGSL,
                crate::shadows::LOOKUP_WGSL,
                crate::lighting::SENDER_LIGHT_WGSL,
                include_str!("geometry.wgsl"),
            ],
        );
        let view = view_layout(device);
        let layouts = [
            Some(frame_layout),
            Some(material_layout),
            Some(shadow_layout),
            Some(&view),
        ];
        let targets = [Some(NORMAL_FORMAT.into()), Some(HDR_FORMAT.into())];
        GeometryViewsPass {
            pipeline: mesh_pipeline(
                device,
                "geometry-views",
                &module,
                &layouts,
                "views_vs",
                "views_fs",
                &targets,
                None,
            ),
        }
    }

    /// Renders every view of `views` (nothing with none).
    pub fn record(
        &self,
        rec: &mut Recorder,
        frame: &wgpu::BindGroup,
        shadow_lookups: &wgpu::BindGroup,
        scene: &SceneGpu,
        views: &ExtraViews,
    ) {
        let clear = wgpu::Color::TRANSPARENT;
        for (k, group) in views.view_groups.iter().enumerate() {
            rec.render(
                "geometry-views",
                &[
                    cleared(&views.normal.layers[k], clear),
                    cleared(&views.radiance.layers[k], clear),
                ],
                cleared_depth(&views.depth.layers[k]),
                |pass| {
                    pass.set_pipeline(&self.pipeline);
                    pass.set_bind_group(0, frame, &[]);
                    pass.set_bind_group(2, shadow_lookups, &[]);
                    pass.set_bind_group(3, group, &[]);
                    draw_objects(pass, scene);
                },
            );
        }
    }
}
