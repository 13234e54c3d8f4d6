//! The `temporal` pass: accumulation of `direct` and `indirect` over frames
//! (docs/design.md section 9.4). It runs after the blurs (rows 4 and 6), on
//! what composite reads: the blurred terms are smooth, so a reprojected
//! history of them needs no second blur, and the blur's 4 x 4 footprint has
//! already averaged the interleaving pattern that changes with every frame's
//! sample sets (crate::samples). temporal.wgsl says what one pixel does.
//!
//! [`TemporalHistory`] holds two sets of history targets (this frame writes
//! one while reading the other), the previous frame's camera and the
//! settings the history was made with: the history resets when the settings
//! change (other than the frame index, the exposure and the blend weight),
//! and whoever owns it resets it when the scene, the lights or the
//! environment change; camera motion never resets it.

use glam::Mat4;

use crate::recorder::Recorder;
use crate::settings::Settings;
use crate::targets::Target;
use crate::util::{self, HDR_FORMAT};
use crate::views::DisplayRect;

/// The accumulated terms (alpha: frames accumulated) and the geometry they
/// were seen on: world-space normal and view distance, 0 without geometry.
const HISTORY_FORMAT: wgpu::TextureFormat = HDR_FORMAT;

/// `Temporal` of temporal.wgsl.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct TemporalUniforms {
    prev_clip_from_world: [[f32; 4]; 4],
    prev_world_from_view: [[f32; 4]; 4],
    prev_proj_scale: [f32; 2],
    prev_proj_offset: [f32; 2],
    min_weight: f32,
    has_history: u32,
    frame_index: u32,
    max_arc: f32,
}

/// The camera of one frame, as the passes saw it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameCamera {
    pub view_from_world: Mat4,
    pub clip_from_view: Mat4,
}

impl FrameCamera {
    pub fn new(view_from_world: Mat4, clip_from_view: Mat4) -> FrameCamera {
        FrameCamera {
            view_from_world,
            clip_from_view,
        }
    }
}

/// The pipelines of the pass.
pub struct TemporalPass {
    accumulate_layout: wgpu::BindGroupLayout,
    /// By [`Mode`], then with the bounce (1) or direct alone (0).
    accumulate: [[wgpu::RenderPipeline; 2]; 3],
}

/// What the host knows of a frame (temporal.wgsl's `MODE_*`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mode {
    /// After a reset: the frame alone.
    Reset = 0,
    /// The camera did not move: no reprojection, no tests, no clamp.
    Still = 1,
    /// The camera moved.
    Moved = 2,
}

/// What the pass reads of the frame and writes: the G-buffer, the blurred
/// terms (read, then overwritten with the accumulated ones) and their raw
/// estimates.
pub struct TemporalViews<'a> {
    pub depth: &'a wgpu::TextureView,
    pub normal: &'a wgpu::TextureView,
    pub albedo: &'a wgpu::TextureView,
    pub direct: &'a wgpu::TextureView,
    pub indirect: &'a wgpu::TextureView,
    pub direct_raw: &'a wgpu::TextureView,
    pub indirect_raw: &'a wgpu::TextureView,
}

struct HistoryTargets {
    direct: Target,
    indirect: Target,
    geometry: Target,
}

/// The state of the accumulation at one frame size.
pub struct TemporalHistory {
    targets: [HistoryTargets; 2],
    uniforms: wgpu::Buffer,
    /// Set i: writes targets[i], reads targets[1 - i].
    accumulate: [wgpu::BindGroup; 2],
    /// Where the accumulated terms are copied to.
    direct: wgpu::Texture,
    indirect: wgpu::Texture,
    /// The set this frame writes.
    current: usize,
    /// What this frame is.
    mode: Mode,
    /// The last frame's camera and history key; `None` after a reset.
    previous: Option<(FrameCamera, Settings)>,
}

/// The settings a history depends on: all but the frame index (which only
/// picks new samples of the same estimate), the exposure and the blend's
/// weight and arc.
fn history_key(s: &Settings) -> Settings {
    Settings {
        frame: 0,
        exposure: 0.0,
        temporal_blend: 1.0,
        temporal_arc: 1.0,
        ..*s
    }
}

impl TemporalPass {
    pub fn new(device: &wgpu::Device, frame_layout: &wgpu::BindGroupLayout) -> TemporalPass {
        let mut entries = vec![wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: wgpu::BufferSize::new(size_of::<TemporalUniforms>() as u64),
            },
            count: None,
        }];
        entries.push(util::depth_texture(1));
        entries.extend((2..=10).map(util::float_texture));
        let accumulate_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("temporal"),
            entries: &entries,
        });
        let module = util::shader(device, "temporal", include_str!("temporal.wgsl"));
        let accumulate = |mode: u32, with_indirect: bool| {
            util::fullscreen_variant(
                device,
                "temporal",
                &module,
                &util::Variant {
                    entry_point: "accumulate",
                    constants: &[
                        ("MODE", mode as f64),
                        ("WITH_INDIRECT", with_indirect as u32 as f64),
                    ],
                },
                frame_layout,
                &accumulate_layout,
                &[HISTORY_FORMAT; 3],
            )
        };
        TemporalPass {
            accumulate: std::array::from_fn(|mode| {
                [
                    accumulate(mode as u32, false),
                    accumulate(mode as u32, true),
                ]
            }),
            accumulate_layout,
        }
    }

    /// A reset history for `width` x `height` frames over `v`.
    pub fn bind(
        &self,
        device: &wgpu::Device,
        width: u32,
        height: u32,
        v: &TemporalViews,
    ) -> TemporalHistory {
        use wgpu::TextureUsages as U;
        let usage = U::RENDER_ATTACHMENT | U::TEXTURE_BINDING | U::COPY_SRC;
        let target = |label| Target::new(device, label, width, height, HISTORY_FORMAT, usage);
        let set = || HistoryTargets {
            direct: target("temporal direct"),
            indirect: target("temporal indirect"),
            geometry: target("temporal geometry"),
        };
        let targets = [set(), set()];
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("temporal uniforms"),
            size: size_of::<TemporalUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let accumulate = |i: usize| {
            let read = &targets[1 - i];
            let views = [
                v.depth,
                v.normal,
                v.albedo,
                v.direct,
                v.indirect,
                v.direct_raw,
                v.indirect_raw,
                &read.direct.view,
                &read.indirect.view,
                &read.geometry.view,
            ];
            let mut entries = vec![wgpu::BindGroupEntry {
                binding: 0,
                resource: uniforms.as_entire_binding(),
            }];
            entries.extend(
                views
                    .iter()
                    .enumerate()
                    .map(|(k, view)| wgpu::BindGroupEntry {
                        binding: k as u32 + 1,
                        resource: wgpu::BindingResource::TextureView(view),
                    }),
            );
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("temporal"),
                layout: &self.accumulate_layout,
                entries: &entries,
            })
        };
        TemporalHistory {
            accumulate: [accumulate(0), accumulate(1)],
            uniforms,
            targets,
            direct: v.direct.texture().clone(),
            indirect: v.indirect.texture().clone(),
            current: 0,
            mode: Mode::Reset,
            previous: None,
        }
    }

    /// Records the pass for the frame [`TemporalHistory::begin_frame`]
    /// prepared: the accumulated terms into the history, then copied into
    /// `direct` (and `indirect` when `with_indirect`). The copies are
    /// recorded after the draw, outside any render pass: a wall-clock
    /// timing counts them in the next pass (a few memory copies against a
    /// full-screen pass).
    /// It shades the displayed pixels `area` alone.
    pub fn record(
        &self,
        rec: &mut Recorder,
        frame: &wgpu::BindGroup,
        history: &TemporalHistory,
        with_indirect: bool,
        area: DisplayRect,
    ) {
        let i = history.current;
        let t = &history.targets[i];
        let accumulate = &self.accumulate[history.mode as usize][with_indirect as usize];
        util::draw_fullscreen_in(
            rec,
            "temporal",
            &[&t.direct.view, &t.indirect.view, &t.geometry.view],
            accumulate,
            frame,
            &history.accumulate[i],
            Some(area),
        );
        let encoder = rec.encoder();
        let copy = |encoder: &mut wgpu::CommandEncoder, from: &Target, to: &wgpu::Texture| {
            encoder.copy_texture_to_texture(
                from.texture.as_image_copy(),
                to.as_image_copy(),
                from.texture.size(),
            );
        };
        copy(encoder, &t.direct, &history.direct);
        if with_indirect {
            copy(encoder, &t.indirect, &history.indirect);
        }
    }
}

impl TemporalHistory {
    /// GPU memory of the history targets, bytes.
    pub fn bytes(&self) -> u64 {
        self.targets
            .iter()
            .flat_map(|t| [&t.direct, &t.indirect, &t.geometry])
            .map(|t| t.bytes())
            .sum()
    }

    /// Forgets the history: the next frame is its own result.
    pub fn reset(&mut self) {
        self.previous = None;
    }

    /// Whether the next frame under `settings` blends with a history.
    pub fn has_history(&self, settings: &Settings) -> bool {
        self.previous
            .as_ref()
            .is_some_and(|(_, key)| *key == history_key(settings))
    }

    /// Prepares the next frame, seen by `camera` under `settings`: writes the
    /// previous camera and the blend weight, and picks the history set it
    /// writes. Call once per recorded frame, before recording it.
    pub fn begin_frame(&mut self, queue: &wgpu::Queue, camera: &FrameCamera, settings: &Settings) {
        let has_history = self.has_history(settings);
        let prev = match &self.previous {
            Some((c, _)) if has_history => *c,
            _ => *camera,
        };
        let p = prev.clip_from_view;
        let u = TemporalUniforms {
            prev_clip_from_world: (p * prev.view_from_world).to_cols_array_2d(),
            prev_world_from_view: prev.view_from_world.inverse().to_cols_array_2d(),
            prev_proj_scale: [p.x_axis.x, p.y_axis.y],
            prev_proj_offset: [p.z_axis.x, p.z_axis.y],
            min_weight: settings.temporal_blend,
            has_history: has_history as u32,
            frame_index: settings.frame,
            max_arc: settings.temporal_arc.to_radians(),
        };
        queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&u));
        self.mode = match &self.previous {
            _ if !has_history => Mode::Reset,
            Some((c, _)) if c == camera => Mode::Still,
            _ => Mode::Moved,
        };
        self.current = 1 - self.current;
        self.previous = Some((*camera, history_key(settings)));
    }
}

/// The weight of the current frame in the k-th frame since a reset (k ≥ 1),
/// as temporal.wgsl computes it.
#[cfg(test)]
fn blend_weight(k: u32, temporal_blend: f32) -> f32 {
    (1.0 / k.max(1) as f32).max(temporal_blend)
}

/// The frames a moving pixel's history keeps (before this frame is added)
/// when its view direction turned `turned` (the sine of the angle) since
/// the previous frame, as temporal.wgsl computes it.
#[cfg(test)]
fn kept_frames(history: f32, max_arc: f32, turned: f32) -> f32 {
    history.min(max_arc / turned.max(1e-6))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::settings::Method;
    use crate::util::layout_test::{assert_same_layout, fields};

    #[test]
    fn uniforms_match_the_wgsl_struct() {
        let rust = fields!(TemporalUniforms:
            prev_clip_from_world, prev_world_from_view, prev_proj_scale,
            prev_proj_offset, min_weight, has_history, frame_index, max_arc,
        );
        let source = crate::util::shader_source(&[include_str!("temporal.wgsl")]);
        assert_same_layout(&source, "Temporal", rust, size_of::<TemporalUniforms>());
    }

    #[test]
    fn the_history_resets_on_settings_but_not_on_frame_or_exposure() {
        let s = Settings::default();
        let key = history_key(&s);
        let moved = |f: &dyn Fn(&mut Settings)| {
            let mut t = s;
            f(&mut t);
            history_key(&t) != key
        };
        assert!(!moved(&|t| t.frame = 7));
        assert!(!moved(&|t| t.exposure = 2.0));
        assert!(!moved(&|t| t.temporal_blend = 0.5));
        assert!(!moved(&|t| t.temporal_arc = 20.0));
        assert!(moved(&|t| t.radius = 0.3));
        assert!(moved(&|t| t.samples = 8));
        assert!(moved(&|t| t.method = Method::Ssao));
        assert!(moved(&|t| t.environment_intensity = 2.0));
    }

    #[test]
    fn a_steady_turn_keeps_the_arc_over_the_turn_per_frame() {
        // A turn of θ per frame: the kept count settles where k = arc/θ, so
        // the current frame's weight is 1/(arc/θ + 1) = θ/(arc + θ).
        let (arc, theta) = (0.5f32.to_radians(), 1.3f32.to_radians());
        let mut count = 1.0;
        for _ in 0..50 {
            count = kept_frames(count, arc, theta.sin()) + 1.0;
        }
        let w = 1.0 / count;
        let expected = theta.sin() / (arc + theta.sin());
        assert!((w - expected).abs() < 1e-6, "{w} {expected}");
        // A camera turning slowly keeps the still's count.
        assert_eq!(kept_frames(10.0, arc, 1e-4), 10.0);
    }

    #[test]
    fn a_still_averages_its_first_frames_equally_then_keeps_the_floor() {
        assert_eq!(blend_weight(1, 0.05), 1.0);
        assert_eq!(blend_weight(4, 0.05), 0.25);
        assert_eq!(blend_weight(100, 0.05), 0.05);
        // Equal weights: the running blend of k values is their mean.
        let values = [3.0f32, 1.0, 4.0, 1.0, 5.0];
        let mut acc = 0.0;
        for (k, v) in values.iter().enumerate() {
            let w = blend_weight(k as u32 + 1, 0.01);
            acc = acc * (1.0 - w) + v * w;
        }
        assert!((acc - 2.8).abs() < 1e-5, "{acc}");
    }
}
