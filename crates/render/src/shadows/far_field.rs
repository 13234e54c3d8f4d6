//! Far-field environment shadows (docs/design.md section 9.1,
//! `env_shadows = K`): SSDO sees occluders within r only, so the residual
//! environment's light is split into K regions, each stood for by one
//! direction with a small orthographic shadow map in the shadow atlas, and
//! the `env-shadows` pass turns those maps into a per-pixel far-field
//! visibility factor that `direct` is multiplied by right after its blur,
//! before the bounce reads it as the senders' light.
//!
//! - Directions: the environment's power binned on a 64 x 32 latitude-
//!   longitude grid ([`FarFieldGrid`], made once per environment), K
//!   directions drawn from it stratified by power (importance sampling:
//!   more of them where the light is), then refined by a few rounds of
//!   power-weighted k-means on the sphere, so that each direction is the
//!   power-weighted mean direction of the bins nearest to it and carries
//!   their power ([`FarFieldDirection`]).
//! - Visibility: each direction's map is looked up from P + r·ω, so an
//!   occluder within r of P along ω (SSDO's) is never counted again.
//! - Combination: `direct` × F, F = Σ_k V_k E_k(n) / Σ_k E_k(n) per colour
//!   channel, E_k(n) = P_k max(0, n·ω_k) the irradiance around n from
//!   region k (see the design document for when that is exact).

use std::f32::consts::PI;

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec2, Vec3};
use ssdo_scene::{Environment, EnvironmentSource, environment::equirect_to_dir};

use crate::recorder::Recorder;
use crate::util;
use crate::views::DisplayRect;

/// Bins of the power grid along the longitude and the latitude.
pub const GRID_WIDTH: u32 = 64;
pub const GRID_HEIGHT: u32 = 32;
/// Rounds of k-means refining the drawn directions.
const REFINE_ROUNDS: usize = 8;

/// shadows/far_field_maps.wgsl: the maps' bindings (group 3) and the factor
/// F at a point, for the passes that read them.
pub const FAR_FIELD_MAPS_WGSL: &str = include_str!("far_field_maps.wgsl");
/// shadows/far_field.wgsl: the `env-shadows` pass (after
/// [`FAR_FIELD_MAPS_WGSL`]).
pub const FAR_FIELD_WGSL: &str = include_str!("far_field.wgsl");
/// shadows/far_field_apply.wgsl: `direct` × F in place.
pub const FAR_FIELD_APPLY_WGSL: &str = include_str!("far_field_apply.wgsl");

/// Most directions with maps (`env_shadows` × `env_shadow_sets`): the size
/// of the pass's uniform array (96 bytes each, well inside the 64 KiB a
/// uniform binding may hold everywhere).
pub const MAX_MAPS: usize = 256;

/// `FarFieldMap` of far_field.wgsl: one direction and its tile, reduced to
/// what the pass reads (an orthographic tile is affine: three rows give the
/// atlas texel and the depth of a world point).
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable, Debug, PartialEq)]
pub struct FarFieldMapGpu {
    /// Atlas texel x, texel y and depth of world point p: row · (p, 1).
    pub texel_from_world: [[f32; 4]; 3],
    /// The tile's first and last texel centre (x0, y0, x1, y1).
    pub texel_range: [f32; 4],
    /// Unit world direction towards the region, w the lift along the
    /// normal (1.5 texels, world units).
    pub to_light: [f32; 4],
    /// The region's power (rgb), the weight of its irradiance.
    pub power: [f32; 4],
}

/// `FarField` of far_field.wgsl: the uniform block of the pass.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub struct FarFieldGpu {
    /// Directions with maps, in all.
    pub count: u32,
    /// Sets they come in: direction k belongs to set k mod `sets`.
    pub sets: u32,
    /// Pixels along a side of the tile of sets (1, 2 or 4).
    pub tile: u32,
    pub _pad: u32,
    pub maps: [FarFieldMapGpu; MAX_MAPS],
}

impl FarFieldMapGpu {
    /// The map of a direction whose orthographic tile has `clip_from_world`
    /// and `rect` (atlas uv) in an atlas of `atlas` texels.
    pub fn new(
        direction: &FarFieldDirection,
        clip_from_world: Mat4,
        rect: [f32; 4],
        texel_world: f32,
        atlas: (u32, u32),
    ) -> FarFieldMapGpu {
        let (w, h) = (atlas.0 as f32, atlas.1 as f32);
        let [x, y] = super::texel_rows(
            clip_from_world,
            Vec2::new(rect[0] * w, rect[1] * h),
            Vec2::new(rect[2] * w, rect[3] * h),
        );
        FarFieldMapGpu {
            texel_from_world: [
                x.to_array(),
                y.to_array(),
                clip_from_world.row(2).to_array(),
            ],
            texel_range: [
                rect[0] * w + 0.5,
                rect[1] * h + 0.5,
                (rect[0] + rect[2]) * w - 0.5,
                (rect[1] + rect[3]) * h - 0.5,
            ],
            to_light: direction.to_light.extend(1.5 * texel_world).to_array(),
            power: direction.power.extend(0.0).to_array(),
        }
    }
}

/// One region of the environment: the power-weighted mean direction
/// towards it and its power ∫ L dω (rgb, before `environment_intensity`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FarFieldDirection {
    pub to_light: Vec3,
    pub power: Vec3,
}

/// The environment's power on a latitude-longitude grid: per bin, ∫ L dω
/// over it and the unit power-weighted mean direction in it.
#[derive(Debug, Clone, PartialEq)]
pub struct FarFieldGrid {
    pub power: Vec<Vec3>,
    pub direction: Vec<Vec3>,
}

fn luminance(c: Vec3) -> f32 {
    c.dot(Vec3::new(0.2126, 0.7152, 0.0722))
}

/// Solid angle of a bin of grid row `y`.
fn bin_solid_angle(y: u32) -> f32 {
    let t0 = y as f32 / GRID_HEIGHT as f32 * PI;
    let t1 = (y + 1) as f32 / GRID_HEIGHT as f32 * PI;
    2.0 * PI / GRID_WIDTH as f32 * (t0.cos() - t1.cos())
}

fn bin_centre(x: u32, y: u32) -> Vec3 {
    equirect_to_dir(Vec2::new(
        (x as f32 + 0.5) / GRID_WIDTH as f32,
        (y as f32 + 0.5) / GRID_HEIGHT as f32,
    ))
}

impl FarFieldGrid {
    /// The grid of `env` (its radiance before `intensity`): a panorama's
    /// texels summed into their bins (each times its solid angle), other
    /// sources sampled 4 x 4 times per bin.
    pub fn new(env: &Environment) -> FarFieldGrid {
        let bins = (GRID_WIDTH * GRID_HEIGHT) as usize;
        let mut power = vec![Vec3::ZERO; bins];
        let mut weighted = vec![Vec3::ZERO; bins];
        match &env.source {
            EnvironmentSource::Equirect(img) if img.width >= GRID_WIDTH => {
                let (w, h) = (img.width, img.height);
                for y in 0..h {
                    let dw = ssdo_scene::environment::sun::texel_solid_angle(w, h, y);
                    let by = (y * GRID_HEIGHT / h).min(GRID_HEIGHT - 1);
                    for x in 0..w {
                        let bx = (x * GRID_WIDTH / w).min(GRID_WIDTH - 1);
                        let b = (by * GRID_WIDTH + bx) as usize;
                        let p = img.texel(x, y).max(Vec3::ZERO) * dw;
                        power[b] += p;
                        weighted[b] += ssdo_scene::environment::sun::texel_direction(w, h, x, y)
                            * luminance(p);
                    }
                }
            }
            _ => {
                const SUB: u32 = 4;
                for by in 0..GRID_HEIGHT {
                    for bx in 0..GRID_WIDTH {
                        let b = (by * GRID_WIDTH + bx) as usize;
                        for s in 0..SUB * SUB {
                            let uv = Vec2::new(
                                (bx as f32 + ((s % SUB) as f32 + 0.5) / SUB as f32)
                                    / GRID_WIDTH as f32,
                                (by as f32 + ((s / SUB) as f32 + 0.5) / SUB as f32)
                                    / GRID_HEIGHT as f32,
                            );
                            let d = equirect_to_dir(uv);
                            // Sub-bins of a row share its solid angle up to
                            // their sin θ: weighted by it.
                            let sin_t = (uv.y * PI).sin();
                            let p = env.radiance(d).max(Vec3::ZERO) * sin_t;
                            power[b] += p;
                            weighted[b] += d * luminance(p);
                        }
                        let sum_sin: f32 = (0..SUB * SUB)
                            .map(|s| {
                                ((by as f32 + ((s / SUB) as f32 + 0.5) / SUB as f32)
                                    / GRID_HEIGHT as f32
                                    * PI)
                                    .sin()
                            })
                            .sum();
                        power[b] *= bin_solid_angle(by) / sum_sin.max(1e-12);
                    }
                }
            }
        }
        let direction = weighted
            .iter()
            .enumerate()
            .map(|(b, d)| {
                d.try_normalize()
                    .unwrap_or_else(|| bin_centre(b as u32 % GRID_WIDTH, b as u32 / GRID_WIDTH))
            })
            .collect();
        FarFieldGrid { power, direction }
    }

    /// Total power, rgb.
    pub fn total(&self) -> Vec3 {
        self.power.iter().sum()
    }

    /// At most `k` directions standing for the whole grid (see the module
    /// comment); their powers sum to the grid's. Empty for `k` = 0 or a
    /// black environment.
    pub fn directions(&self, k: u32) -> Vec<FarFieldDirection> {
        let lum: Vec<f32> = self.power.iter().map(|p| luminance(*p)).collect();
        let total: f32 = lum.iter().sum();
        if k == 0 || !(total > 0.0 && total.is_finite()) {
            return Vec::new();
        }
        // Stratified draws from the power's distribution over the bins.
        let mut centres = Vec::with_capacity(k as usize);
        let mut cumulative = 0.0;
        let mut next = 0u32;
        for (b, l) in lum.iter().enumerate() {
            cumulative += l;
            while next < k && cumulative >= (next as f32 + 0.5) / k as f32 * total {
                centres.push(self.direction[b]);
                next += 1;
            }
        }
        while centres.len() < k as usize {
            centres.push(*self.direction.last().unwrap());
        }
        centres.dedup_by(|a, b| a.dot(*b) > 1.0 - 1e-6);
        // Power-weighted k-means on the sphere.
        let mut assignment = vec![0usize; lum.len()];
        for _ in 0..REFINE_ROUNDS {
            for (b, a) in assignment.iter_mut().enumerate() {
                *a = nearest(&centres, self.direction[b]);
            }
            let mut sums = vec![Vec3::ZERO; centres.len()];
            for (b, a) in assignment.iter().enumerate() {
                sums[*a] += self.direction[b] * lum[b];
            }
            for (c, s) in centres.iter_mut().zip(&sums) {
                if let Some(d) = s.try_normalize() {
                    *c = d;
                }
            }
        }
        for (b, a) in assignment.iter_mut().enumerate() {
            *a = nearest(&centres, self.direction[b]);
        }
        let mut powers = vec![Vec3::ZERO; centres.len()];
        let mut lums = vec![0.0f32; centres.len()];
        for (b, a) in assignment.iter().enumerate() {
            powers[*a] += self.power[b];
            lums[*a] += lum[b];
        }
        centres
            .into_iter()
            .zip(powers)
            .zip(lums)
            .filter(|(_, l)| *l > 0.0)
            .map(|((to_light, power), _)| FarFieldDirection { to_light, power })
            .collect()
    }
}

fn nearest(centres: &[Vec3], d: Vec3) -> usize {
    let mut best = (0, f32::MIN);
    for (i, c) in centres.iter().enumerate() {
        let dot = c.dot(d);
        if dot > best.1 {
            best = (i, dot);
        }
    }
    best.0
}

/// The far-field factor of docs/design.md section 9.1 on the CPU, for the
/// tests: Σ_k V_k P_k max(0, n·ω_k) / Σ_k P_k max(0, n·ω_k) per channel,
/// 1 where no direction is above the tangent plane.
pub fn far_field_factor(directions: &[FarFieldDirection], n: Vec3, seen: &[f32]) -> Vec3 {
    let (mut num, mut den) = (Vec3::ZERO, Vec3::ZERO);
    for (d, v) in directions.iter().zip(seen) {
        let e = d.power * n.dot(d.to_light).max(0.0);
        num += e * *v;
        den += e;
    }
    Vec3::select(den.cmpgt(Vec3::ZERO), num / den, Vec3::ONE)
}

/// Pixels along a side of the square tile of `sets` (1, 4 or 16) sets.
pub fn tile_side(sets: u32) -> u32 {
    (sets as f32).sqrt().round() as u32
}

/// far_field_maps.wgsl `far_field_set` on the CPU: the set of `sets` (1, 4
/// or 16) that pixel (x, y) reads, its place in the square tile of sets.
pub fn far_field_set(x: i32, y: i32, sets: u32) -> u32 {
    let tile = tile_side(sets) as i32;
    (x.rem_euclid(tile) + tile * y.rem_euclid(tile)) as u32
}

/// [`far_field_factor`] over set `set` of `sets`: the directions every
/// `sets`-th from the `set`-th, as far_field_maps.wgsl walks them.
pub fn far_field_set_factor(
    directions: &[FarFieldDirection],
    n: Vec3,
    seen: &[f32],
    sets: u32,
    set: u32,
) -> Vec3 {
    let in_set = |i: &usize| *i as u32 % sets == set;
    let dirs: Vec<FarFieldDirection> = (0..directions.len())
        .filter(in_set)
        .map(|i| directions[i])
        .collect();
    let seen: Vec<f32> = (0..seen.len()).filter(in_set).map(|i| seen[i]).collect();
    far_field_factor(&dirs, n, &seen)
}

/// The `env-shadows` pass: depth and normal → the far-field visibility
/// factor per pixel (rgb); and its application ([`FarFieldApplyPass`]).
pub struct FarFieldPass {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::RenderPipeline,
    pub apply: FarFieldApplyPass,
}

impl FarFieldPass {
    /// `maps_layout`: [`super::ShadowPass::far_field_layout`].
    pub fn new(
        device: &wgpu::Device,
        frame_layout: &wgpu::BindGroupLayout,
        maps_layout: &wgpu::BindGroupLayout,
    ) -> FarFieldPass {
        let layout = util::depth_and_float_textures_layout(device, "env-shadows", 1);
        let module = util::shader_from(
            device,
            "env-shadows",
            &[FAR_FIELD_MAPS_WGSL, FAR_FIELD_WGSL],
        );
        // The maps are group 3 wherever they are read (group 2 is the
        // shadow lookups' in the passes that read both).
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("env-shadows"),
            bind_group_layouts: &[Some(frame_layout), Some(&layout), None, Some(maps_layout)],
            ..Default::default()
        });
        let pipeline = util::fullscreen_pipeline_with(
            device,
            "env-shadows",
            &module,
            "main",
            Some(&pipeline_layout),
            &[util::HDR_FORMAT],
        );
        FarFieldPass {
            layout,
            pipeline,
            apply: FarFieldApplyPass::new(device, frame_layout),
        }
    }

    pub fn bind(
        &self,
        device: &wgpu::Device,
        depth: &wgpu::TextureView,
        normal: &wgpu::TextureView,
    ) -> wgpu::BindGroup {
        util::texture_bind_group(device, "env-shadows", &self.layout, &[depth, normal])
    }

    /// depth, normal, the shadow atlas and the directions (`maps`, the
    /// shadow maps' far-field group) → `target` (the factor F), over the
    /// pixels of `area` (all of them when `None`).
    pub fn record(
        &self,
        rec: &mut Recorder,
        frame: &wgpu::BindGroup,
        bind: &wgpu::BindGroup,
        maps: &wgpu::BindGroup,
        target: &wgpu::TextureView,
        area: Option<DisplayRect>,
    ) {
        rec.render(
            "env-shadows",
            &[util::cleared_attachment(target)],
            None,
            |pass| {
                if let Some(r) = area {
                    let (x, y, w, h) = (r.x as f32, r.y as f32, r.width as f32, r.height as f32);
                    pass.set_viewport(x, y, w, h, 0.0, 1.0);
                }
                pass.set_pipeline(&self.pipeline);
                pass.set_bind_group(0, frame, &[]);
                pass.set_bind_group(1, bind, &[]);
                pass.set_bind_group(3, maps, &[]);
                pass.draw(0..3, 0..1);
            },
        );
    }
}

/// `direct` × F in place, right after `direct`'s blur and before the
/// bounce, whose senders read `direct`: the renderer's factor, or the one
/// an embedding application hands to [`crate::embed::SsdoEffect`].
pub struct FarFieldApplyPass {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::RenderPipeline,
}

impl FarFieldApplyPass {
    pub fn new(device: &wgpu::Device, frame_layout: &wgpu::BindGroupLayout) -> FarFieldApplyPass {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("far-field apply"),
            entries: &[util::float_texture(0)],
        });
        let module = util::shader_from(device, "far-field apply", &[FAR_FIELD_APPLY_WGSL]);
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("far-field apply"),
            bind_group_layouts: &[Some(frame_layout), Some(&layout)],
            ..Default::default()
        });
        // destination × source: `direct` × F, without reading `direct` in
        // the shader (a target cannot be read and written in one pass).
        let multiply = wgpu::BlendComponent {
            src_factor: wgpu::BlendFactor::Zero,
            dst_factor: wgpu::BlendFactor::Src,
            operation: wgpu::BlendOperation::Add,
        };
        let target = wgpu::ColorTargetState {
            format: util::HDR_FORMAT,
            blend: Some(wgpu::BlendState {
                color: multiply,
                alpha: wgpu::BlendComponent::REPLACE,
            }),
            write_mask: wgpu::ColorWrites::ALL,
        };
        let variant = util::Variant {
            entry_point: "apply_far_field",
            constants: &[],
        };
        let pipeline = util::fullscreen_with_states(
            device,
            "far-field apply",
            &module,
            &variant,
            Some(&pipeline_layout),
            &[Some(target)],
        );
        FarFieldApplyPass { layout, pipeline }
    }

    /// What the application reads: the factor F.
    pub fn bind(&self, device: &wgpu::Device, factor: &wgpu::TextureView) -> wgpu::BindGroup {
        util::texture_bind_group(device, "far-field apply", &self.layout, &[factor])
    }

    /// `direct` × F (`bind`: [`FarFieldApplyPass::bind`]) in place over the
    /// pixels of `area`, timed as `far-field-apply`.
    pub fn record(
        &self,
        rec: &mut Recorder,
        frame: &wgpu::BindGroup,
        bind: &wgpu::BindGroup,
        direct: &wgpu::TextureView,
        area: DisplayRect,
    ) {
        util::draw_fullscreen_keeping(
            rec,
            "far-field-apply",
            direct,
            &self.pipeline,
            &[frame, bind],
            area,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::util::layout_test::{assert_same_layout, fields};
    use ssdo_scene::HdrImage;

    #[test]
    fn the_gpu_structs_match_the_wgsl() {
        let source = crate::util::shader_source(&[FAR_FIELD_MAPS_WGSL]);
        let rust = fields!(FarFieldMapGpu: texel_from_world, texel_range, to_light, power);
        assert_same_layout(&source, "FarFieldMap", rust, size_of::<FarFieldMapGpu>());
        let rust = fields!(FarFieldGpu: count, sets, tile, maps);
        assert_same_layout(&source, "FarField", rust, size_of::<FarFieldGpu>());
    }

    #[test]
    fn a_maps_rows_give_the_texel_and_depth_the_tile_projection_gives() {
        let d = FarFieldDirection {
            to_light: Vec3::new(0.3, 0.8, -0.2).normalize(),
            power: Vec3::ONE,
        };
        let m = super::super::orthographic(-2.0, 3.0, -1.0, 4.0, 0.5, 9.0)
            * super::super::look_to(Vec3::ZERO, -d.to_light, Vec3::Y);
        let rect = [0.25, 0.5, 0.25, 0.125];
        let gpu = FarFieldMapGpu::new(&d, m, rect, 0.01, (1024, 2048));
        let p = Vec3::new(0.4, -0.3, 1.1);
        let ndc = m.project_point3(p);
        let uv = Vec2::new(
            rect[0] + (0.5 * ndc.x + 0.5) * rect[2],
            rect[1] + (0.5 - 0.5 * ndc.y) * rect[3],
        );
        let row = |i: usize| glam::Vec4::from(gpu.texel_from_world[i]).dot(p.extend(1.0));
        assert!(
            (row(0) - uv.x * 1024.0).abs() < 1e-3,
            "{} {}",
            row(0),
            uv.x * 1024.0
        );
        assert!(
            (row(1) - uv.y * 2048.0).abs() < 1e-3,
            "{} {}",
            row(1),
            uv.y * 2048.0
        );
        assert!((row(2) - ndc.z).abs() < 1e-5);
    }

    /// A panorama black but for a uniform band of directions.
    fn band(keep: impl Fn(Vec3) -> bool, w: u32, h: u32) -> Environment {
        let pixels = (0..w * h)
            .map(|i| {
                let d = ssdo_scene::environment::sun::texel_direction(w, h, i % w, i / w);
                if keep(d) { [2.0, 1.0, 0.5] } else { [0.0; 3] }
            })
            .collect();
        Environment {
            source: EnvironmentSource::Equirect(std::sync::Arc::new(HdrImage::new(w, h, pixels))),
            sky: None,
            intensity: 1.0,
            description: "band".into(),
        }
    }

    #[test]
    fn a_uniform_environment_has_4_pi_of_power_and_directions_all_round() {
        let grid = FarFieldGrid::new(&Environment::uniform(Vec3::ONE));
        let total = grid.total();
        assert!((total.x - 4.0 * PI).abs() < 1e-3 * 4.0 * PI, "{total}");
        let dirs = grid.directions(8);
        assert_eq!(dirs.len(), 8);
        let sum: Vec3 = dirs.iter().map(|d| d.power).sum();
        assert!((sum - total).abs().max_element() < 1e-3);
        // Spread over the sphere: their power-weighted mean is near zero
        // and each carries about an eighth.
        let mean: Vec3 = dirs.iter().map(|d| d.to_light * d.power.x).sum::<Vec3>() / total.x;
        assert!(mean.length() < 0.1, "{mean}");
        for d in &dirs {
            assert!((d.power.x / total.x - 0.125).abs() < 0.05, "{d:?}");
        }
    }

    #[test]
    fn every_set_of_a_uniform_environment_gives_its_share_of_the_irradiance() {
        // Uniform radiance 1: E(n) = π for every n. Each of 4 sets of 16
        // directions must stand for the whole sphere with a quarter of the
        // power, so its irradiance around any n is near π / 4; sets taken
        // as runs of neighbouring directions instead would each light one
        // part of the sky.
        let grid = FarFieldGrid::new(&Environment::uniform(Vec3::ONE));
        let dirs = grid.directions(64);
        assert_eq!(dirs.len(), 64);
        let normals = [
            Vec3::Y,
            -Vec3::Y,
            Vec3::X,
            -Vec3::Z,
            Vec3::new(1.0, 1.0, 1.0).normalize(),
            Vec3::new(-0.3, -0.8, 0.5).normalize(),
        ];
        for set in 0..4 {
            for n in normals {
                let e: f32 = (0..dirs.len())
                    .filter(|i| i % 4 == set)
                    .map(|i| dirs[i].power.x * n.dot(dirs[i].to_light).max(0.0))
                    .sum();
                // 16 directions a set: within a quarter (runs of 16
                // neighbours give 0 to 3 times it).
                assert!((e / (PI / 4.0) - 1.0).abs() < 0.25, "set {set}, n {n}: {e}");
            }
        }
    }

    #[test]
    fn the_tile_of_sets_gives_each_pixel_of_it_its_own_set() {
        // 2 x 2: the four places, row by row; the pattern repeats, also to
        // the left of and above the origin (the guard band's pixels).
        let places: Vec<u32> = [(0, 0), (1, 0), (0, 1), (1, 1), (2, 2), (-1, -1), (-2, 3)]
            .iter()
            .map(|(x, y)| far_field_set(*x, *y, 4))
            .collect();
        assert_eq!(places, [0, 1, 2, 3, 0, 3, 2]);
        let mut seen = [false; 16];
        for y in 4..8 {
            for x in -4..0 {
                seen[far_field_set(x, y, 16) as usize] = true;
            }
        }
        assert!(seen.iter().all(|s| *s));
        assert_eq!(far_field_set(5, -7, 1), 0);
        // A set's factor is the factor of its directions alone.
        let dirs = [(Vec3::Y, 1.0), (Vec3::X, 1.0)].map(|(to_light, p)| FarFieldDirection {
            to_light,
            power: Vec3::splat(p),
        });
        let n = Vec3::new(1.0, 1.0, 0.0).normalize();
        assert_eq!(
            far_field_set_factor(&dirs, n, &[0.5, 0.0], 2, 0),
            Vec3::splat(0.5)
        );
        assert_eq!(
            far_field_set_factor(&dirs, n, &[0.5, 0.0], 2, 1),
            Vec3::ZERO
        );
        assert!((far_field_set_factor(&dirs, n, &[0.5, 0.0], 1, 0).x - 0.25).abs() < 1e-6);
    }

    #[test]
    fn directions_go_where_the_light_is() {
        // Light only within 30° of +X: every direction is there, and the
        // power is the band's, ∫ dω = 2π (1 - cos 30°) times its colour.
        let cos30 = 30f32.to_radians().cos();
        let env = band(|d| d.x > cos30, 1024, 512);
        let grid = FarFieldGrid::new(&env);
        let dirs = grid.directions(4);
        assert!(!dirs.is_empty());
        for d in &dirs {
            assert!(d.to_light.x > cos30 - 0.05, "{d:?}");
        }
        let expected = 2.0 * PI * (1.0 - cos30) * 2.0;
        let sum: f32 = dirs.iter().map(|d| d.power.x).sum();
        assert!((sum / expected - 1.0).abs() < 0.02, "{sum} vs {expected}");
        assert!(grid.directions(0).is_empty());
        assert!(
            FarFieldGrid::new(&Environment::uniform(Vec3::ZERO))
                .directions(4)
                .is_empty()
        );
    }

    #[test]
    fn the_factor_weights_each_direction_by_its_irradiance_around_n() {
        let dirs = [
            FarFieldDirection {
                to_light: Vec3::Y,
                power: Vec3::ONE,
            },
            FarFieldDirection {
                to_light: Vec3::X,
                power: Vec3::splat(3.0),
            },
        ];
        // n = +Y sees only the first: its visibility alone.
        assert_eq!(
            far_field_factor(&dirs, Vec3::Y, &[0.25, 0.0]),
            Vec3::splat(0.25)
        );
        // n between them: cosines equal, weights 1 : 3.
        let n = Vec3::new(1.0, 1.0, 0.0).normalize();
        let f = far_field_factor(&dirs, n, &[1.0, 0.0]);
        assert!((f.x - 0.25).abs() < 1e-6, "{f}");
        // Facing away from both: unchanged.
        assert_eq!(
            far_field_factor(&dirs, -Vec3::Y - Vec3::X, &[0.0, 0.0]),
            Vec3::ONE
        );
    }
}
