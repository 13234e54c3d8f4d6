//! Shadow maps (docs/design.md section 9.1): the scene's depth seen from
//! every shadowed light, in one depth atlas of square tiles: six per point
//! light (a cube's faces, each a 90° perspective widened by a margin so that
//! filter taps near a face's border stay on it) and one per directional
//! light (an orthographic box fitted to the scene's bounds). All tiles are
//! drawn in one pass, `shadow-maps`, and only when the lights, the geometry
//! or the shadow settings change: a camera moving through a static scene
//! pays for the lookups alone (`shadows/lookup.wgsl`, read by the lighting
//! pass). The far-field environment shadows ([`far_field`]) add one small
//! orthographic tile per environment direction to the same atlas.

pub mod far_bounce;
pub mod far_field;
pub mod sun_shadow;

use std::cell::Cell;

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3};
use ssdo_scene::{Aabb, DirectionalLight, PointLight};
use wgpu::util::DeviceExt;

use crate::lighting::LightingVariant;
use crate::recorder::Recorder;
use crate::scene_gpu::{SceneGpu, Vertex};
use crate::settings::Settings;
use far_field::{FarFieldDirection, FarFieldGpu, FarFieldMapGpu, MAX_MAPS};

/// shadows/lookup.wgsl: prepended to the lighting pass.
pub const LOOKUP_WGSL: &str = include_str!("lookup.wgsl");

/// shadows/contact.wgsl: prepended to the lighting pass after the lookups.
pub const CONTACT_WGSL: &str = include_str!("contact.wgsl");

/// The atlas's format: 32-bit float depth, compared in the lookups.
pub const SHADOW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Texels at each border of a cube face beyond its 90° (see the module
/// comment).
const FACE_MARGIN: f32 = 8.0;

/// "No tile": the light casts no shadow.
const NO_TILE: u32 = u32::MAX;

/// `ShadowLight` of lookup.wgsl, field for field.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable, Debug, PartialEq)]
pub struct ShadowLightGpu {
    /// Point: world position, w its radius. Directional: unit world
    /// direction towards the light, w tan(half its angular diameter).
    pub geometry: [f32; 4],
    /// Directional: irradiance times the cone's mean-cosine factor.
    pub color: [f32; 4],
    pub first_tile: u32,
    /// 0 point, 1 directional, 2 a far-field environment direction
    /// (`color` its power, `first_tile` its map).
    pub kind: u32,
    pub _pad: [u32; 2],
}

/// `ShadowTile` of lookup.wgsl and render.wgsl, field for field.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable, Debug, PartialEq)]
pub struct ShadowTileGpu {
    pub clip_from_world: [[f32; 4]; 4],
    /// Corner and size in atlas uv.
    pub rect: [f32; 4],
    /// near, far, 1 when orthographic, texel world size (orthographic) or
    /// texel size per unit of depth (perspective).
    pub depth: [f32; 4],
}

/// `ShadowParams` of lookup.wgsl, field for field.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable, Debug, PartialEq)]
pub struct ShadowParamsGpu {
    pub point_count: u32,
    pub directional_count: u32,
    pub bias: f32,
    /// Contact shadows' march, world units; 0 turns them off.
    pub contact_length: f32,
    pub atlas_size: [f32; 2],
    pub inv_atlas_size: [f32; 2],
    /// Far-field environment directions, after the directional lights.
    pub env_count: u32,
    pub _pad0: u32,
    pub _pad1: [u32; 2],
}

/// What the shadow maps are made from: a scene's lights and the bounds of
/// its geometry.
#[derive(Debug, Clone, Copy)]
pub struct ShadowScene<'a> {
    pub points: &'a [PointLight],
    pub suns: &'a [DirectionalLight],
    /// The far-field environment directions (`env_shadows`).
    pub env: &'a [FarFieldDirection],
    pub bounds: Aabb,
}

impl<'a> ShadowScene<'a> {
    pub fn of(scene: &'a ssdo_scene::Scene) -> ShadowScene<'a> {
        ShadowScene {
            points: &scene.lights,
            suns: &scene.directional_lights,
            env: &[],
            bounds: scene.bounds(),
        }
    }
}

/// The lights and tiles of a scene under some settings, before upload.
#[derive(Debug, Clone, PartialEq)]
pub struct ShadowLayout {
    pub lights: Vec<ShadowLightGpu>,
    pub tiles: Vec<ShadowTileGpu>,
    /// Texels along a light's tile's side.
    pub tile_size: u32,
    /// Light tiles per atlas row and rows.
    pub columns: u32,
    pub rows: u32,
    /// Each tile's corner and side in atlas texels: the lights' grid, then
    /// the far-field tiles in rows below it.
    pub pixel_rects: Vec<[u32; 3]>,
    /// The atlas's size in texels.
    pub width: u32,
    pub height: u32,
    /// The sets the far-field directions come in (`env_shadow_sets`).
    pub env_sets: u32,
}

impl ShadowLayout {
    /// Lights (point lights first, then directional) and the tiles of the
    /// shadowed ones, for an atlas no wider than `max_dimension`.
    pub fn new(scene: &ShadowScene, settings: &Settings, max_dimension: u32) -> ShadowLayout {
        let shadowed_points: Vec<bool> = scene
            .points
            .iter()
            .map(|l| settings.shadows.applies(l.shadows))
            .collect();
        let shadowed_suns: Vec<bool> = scene
            .suns
            .iter()
            .map(|l| settings.shadows.applies(l.shadows))
            .collect();
        let count = 6 * shadowed_points.iter().filter(|s| **s).count()
            + shadowed_suns.iter().filter(|s| **s).count();
        let columns = (count as f32).sqrt().ceil().max(1.0) as u32;
        let rows = (count as u32).div_ceil(columns).max(1);
        let mut tile_size = settings
            .shadow_resolution
            .min(max_dimension / columns.max(rows))
            .max(1);
        let env_count = if scene.bounds.is_empty() {
            0
        } else {
            scene.env.len() as u32
        };
        let mut env_size = settings.env_shadow_resolution.min(max_dimension).max(1);
        // The far-field tiles fill rows below the lights' grid; both shrink
        // by halves until the atlas fits the adapter.
        let pack = |tile_size: u32, env_size: u32| {
            let grid = if count > 0 {
                (columns * tile_size, rows * tile_size)
            } else {
                (0, 0)
            };
            let env_columns = (env_count as f32).sqrt().ceil().max(1.0) as u32;
            let width = grid.0.max(env_size * env_columns.min(env_count.max(1)));
            let per_row = (width / env_size).max(1);
            let env_rows = env_count.div_ceil(per_row);
            (width, grid.1 + env_rows * env_size, per_row, grid.1)
        };
        let (width, height, per_row, env_top) = loop {
            let (w, h, per_row, top) = pack(tile_size, env_size);
            if (w <= max_dimension && h <= max_dimension) || (tile_size == 1 && env_size == 1) {
                break (w.max(1), h.max(1), per_row, top);
            }
            if env_count > 0 && (env_size >= tile_size || count == 0) {
                env_size = (env_size / 2).max(1);
            } else {
                tile_size = (tile_size / 2).max(1);
            }
        };
        let mut pixel_rects: Vec<[u32; 3]> = (0..count as u32)
            .map(|k| [k % columns * tile_size, k / columns * tile_size, tile_size])
            .collect();
        pixel_rects.extend((0..env_count).map(|k| {
            [
                k % per_row * env_size,
                env_top + k / per_row * env_size,
                env_size,
            ]
        }));
        let (w, h) = (width as f32, height as f32);
        let rect = |k: usize| {
            let [x, y, size] = pixel_rects[k];
            [x as f32 / w, y as f32 / h, size as f32 / w, size as f32 / h]
        };

        let bounds = scene.bounds;
        let mut lights = Vec::new();
        let mut tiles = Vec::new();
        for (l, shadowed) in scene.points.iter().zip(&shadowed_points) {
            let first_tile = if *shadowed && !bounds.is_empty() {
                let first = tiles.len() as u32;
                for clip_from_world in cube_faces(l.position, &bounds, tile_size) {
                    let (clip_from_world, depth) = clip_from_world;
                    tiles.push(ShadowTileGpu {
                        clip_from_world: clip_from_world.to_cols_array_2d(),
                        rect: rect(tiles.len()),
                        depth,
                    });
                }
                first
            } else {
                NO_TILE
            };
            lights.push(ShadowLightGpu {
                geometry: l.position.extend(l.radius).to_array(),
                color: [0.0; 4],
                first_tile,
                kind: 0,
                _pad: [0; 2],
            });
        }
        for (l, shadowed) in scene.suns.iter().zip(&shadowed_suns) {
            let half = (0.5 * l.angle_deg).to_radians();
            let first_tile = if *shadowed && !bounds.is_empty() {
                let (clip_from_world, depth) = fitted_box(l.direction, &bounds, tile_size);
                tiles.push(ShadowTileGpu {
                    clip_from_world: clip_from_world.to_cols_array_2d(),
                    rect: rect(tiles.len()),
                    depth,
                });
                tiles.len() as u32 - 1
            } else {
                NO_TILE
            };
            lights.push(ShadowLightGpu {
                geometry: l.to_light().extend(half.tan()).to_array(),
                // The mean of cos θ over a cone of half-angle β around a
                // direction above the horizon: cos θ (1 + cos β)/2.
                color: (l.irradiance() * (0.5 * (1.0 + half.cos())))
                    .extend(0.0)
                    .to_array(),
                first_tile,
                kind: 1,
                _pad: [0; 2],
            });
        }
        // The far-field directions: an orthographic tile each, fitted as a
        // directional light's, read with one hard tap from P + r·ω.
        for d in scene
            .env
            .iter()
            .take(env_count.min(MAX_MAPS as u32) as usize)
        {
            let (clip_from_world, depth) = fitted_box(-d.to_light, &bounds, env_size);
            tiles.push(ShadowTileGpu {
                clip_from_world: clip_from_world.to_cols_array_2d(),
                rect: rect(tiles.len()),
                depth,
            });
            lights.push(ShadowLightGpu {
                geometry: d.to_light.extend(0.0).to_array(),
                color: d.power.extend(0.0).to_array(),
                first_tile: tiles.len() as u32 - 1,
                kind: 2,
                _pad: [0; 2],
            });
        }
        ShadowLayout {
            lights,
            tiles,
            tile_size,
            columns,
            rows,
            pixel_rects,
            width,
            height,
            env_sets: settings.env_shadow_sets.count(),
        }
    }

    /// How many far-field directions have tiles.
    pub fn env_count(&self) -> u32 {
        self.lights.iter().filter(|l| l.kind == 2).count() as u32
    }

    /// The far-field directions and their tiles as the `env-shadows` pass
    /// reads them.
    pub fn far_field(&self) -> FarFieldGpu {
        let mut out = FarFieldGpu::zeroed();
        out.sets = self.env_sets;
        out.tile = far_field::tile_side(self.env_sets);
        let atlas = self.atlas_size();
        let env = self.lights.iter().filter(|l| l.kind == 2);
        for (slot, l) in out.maps.iter_mut().zip(env) {
            let t = &self.tiles[l.first_tile as usize];
            let direction = FarFieldDirection {
                to_light: Vec3::from_slice(&l.geometry[..3]),
                power: Vec3::from_slice(&l.color[..3]),
            };
            *slot = FarFieldMapGpu::new(
                &direction,
                Mat4::from_cols_array_2d(&t.clip_from_world),
                t.rect,
                t.depth[3],
                atlas,
            );
            out.count += 1;
        }
        out
    }

    fn atlas_size(&self) -> (u32, u32) {
        if self.tiles.is_empty() {
            (1, 1)
        } else {
            (self.width, self.height)
        }
    }
}

/// The six faces of a point light's cube (+X, -X, +Y, -Y, +Z, -Z): each a
/// perspective slightly wider than 90° reaching the farthest corner of
/// `bounds`, with its depth facts for the lookup.
fn cube_faces(position: Vec3, bounds: &Aabb, tile_size: u32) -> Vec<(Mat4, [f32; 4])> {
    let far = corners(bounds)
        .iter()
        .map(|c| (*c - position).abs().max_element())
        .fold(0.0f32, f32::max)
        .max(1e-3)
        * 1.01;
    // Float depth of a perspective loses distance resolution as d²/near:
    // a near plane at 0.2 % of the far keeps it under 1e-5 of the far at
    // the far end; nearer occluders than that to the light cast nothing.
    let near = (far * 2e-3).max(1e-4);
    let size = tile_size as f32;
    let tan_half = size / (size - 2.0 * FACE_MARGIN).max(1.0);
    let fov = 2.0 * tan_half.atan();
    let faces = [
        (Vec3::X, Vec3::NEG_Y),
        (Vec3::NEG_X, Vec3::NEG_Y),
        (Vec3::Y, Vec3::Z),
        (Vec3::NEG_Y, Vec3::NEG_Z),
        (Vec3::Z, Vec3::NEG_Y),
        (Vec3::NEG_Z, Vec3::NEG_Y),
    ];
    faces
        .iter()
        .map(|(dir, up)| {
            let view = look_to(position, *dir, *up);
            let proj = perspective(fov, 1.0, near, far);
            (proj * view, [near, far, 0.0, 2.0 * tan_half / size])
        })
        .collect()
}

/// An orthographic box along `direction` (the way the light travels)
/// holding all of `bounds`, with its depth facts for the lookup.
fn fitted_box(direction: Vec3, bounds: &Aabb, tile_size: u32) -> (Mat4, [f32; 4]) {
    let up = if direction.y.abs() > 0.99 {
        Vec3::Z
    } else {
        Vec3::Y
    };
    let centre = 0.5 * (bounds.min + bounds.max);
    let view = look_to(centre, direction, up);
    let (mut lo, mut hi) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
    for c in corners(bounds) {
        let v = view.transform_point3(c);
        lo = lo.min(v);
        hi = hi.max(v);
    }
    // A square tile: the larger side, and a little room at each end.
    let half = 0.5 * (hi.x - lo.x).max(hi.y - lo.y).max(1e-4) * 1.01;
    let (cx, cy) = (0.5 * (lo.x + hi.x), 0.5 * (lo.y + hi.y));
    let depth_room = 0.01 * (hi.z - lo.z).max(1e-3);
    // View z is negative ahead: near and far are distances along -z.
    let (near, far) = (-hi.z - depth_room, -lo.z + depth_room);
    let proj = orthographic(cx - half, cx + half, cy - half, cy + half, near, far);
    (proj * view, [near, far, 1.0, 2.0 * half / tile_size as f32])
}

/// World to a light's view: at `eye` looking along `dir`, -Z ahead.
fn look_to(eye: Vec3, dir: Vec3, up: Vec3) -> Mat4 {
    let f = dir.normalize();
    let s = f.cross(up).normalize();
    let u = s.cross(f);
    Mat4::from_cols(
        s.extend(0.0),
        u.extend(0.0),
        (-f).extend(0.0),
        eye.extend(1.0),
    )
    .inverse()
}

/// A right-handed perspective of vertical field `fov` (radians) to wgpu's
/// [0, 1] depth: `near` at 0, `far` at 1.
fn perspective(fov: f32, aspect: f32, near: f32, far: f32) -> Mat4 {
    let f = 1.0 / (0.5 * fov).tan();
    let r = far / (near - far);
    Mat4::from_cols(
        glam::Vec4::new(f / aspect, 0.0, 0.0, 0.0),
        glam::Vec4::new(0.0, f, 0.0, 0.0),
        glam::Vec4::new(0.0, 0.0, r, -1.0),
        glam::Vec4::new(0.0, 0.0, r * near, 0.0),
    )
}

/// The affine rows that give the atlas texel (x, y) of a world point seen
/// through the orthographic `clip_from_world` (clip w is 1) drawn into the
/// tile at texel `corner` of `size` texels: texel = corner + (ndc.x / 2 +
/// 1/2, 1/2 − ndc.y / 2) · size.
pub(crate) fn texel_rows(
    clip_from_world: Mat4,
    corner: glam::Vec2,
    size: glam::Vec2,
) -> [glam::Vec4; 2] {
    let w = glam::Vec4::W;
    [
        clip_from_world.row(0) * (0.5 * size.x) + w * (corner.x + 0.5 * size.x),
        clip_from_world.row(1) * (-0.5 * size.y) + w * (corner.y + 0.5 * size.y),
    ]
}

/// A right-handed orthographic box to wgpu's [0, 1] depth.
fn orthographic(left: f32, right: f32, bottom: f32, top: f32, near: f32, far: f32) -> Mat4 {
    let (w, h, d) = (right - left, top - bottom, near - far);
    Mat4::from_cols(
        glam::Vec4::new(2.0 / w, 0.0, 0.0, 0.0),
        glam::Vec4::new(0.0, 2.0 / h, 0.0, 0.0),
        glam::Vec4::new(0.0, 0.0, 1.0 / d, 0.0),
        glam::Vec4::new(-(right + left) / w, -(top + bottom) / h, near / d, 1.0),
    )
}

fn corners(b: &Aabb) -> [Vec3; 8] {
    std::array::from_fn(|i| {
        Vec3::new(
            if i & 1 == 0 { b.min.x } else { b.max.x },
            if i & 2 == 0 { b.min.y } else { b.max.y },
            if i & 4 == 0 { b.min.z } else { b.max.z },
        )
    })
}

/// The pipeline that draws the atlas and the layouts of its bind groups.
pub struct ShadowPass {
    render_layout: wgpu::BindGroupLayout,
    /// Group 2 of the lighting pass.
    pub lookup_layout: wgpu::BindGroupLayout,
    /// Group 2 of the `env-shadows` pass: the atlas and the far-field
    /// directions ([`far_field::FarFieldGpu`]).
    pub far_field_layout: wgpu::BindGroupLayout,
    pipeline: wgpu::RenderPipeline,
    sampler: wgpu::Sampler,
}

fn storage_entry(
    binding: u32,
    stages: wgpu::ShaderStages,
    size: usize,
) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: stages,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only: true },
            has_dynamic_offset: false,
            min_binding_size: wgpu::BufferSize::new(size as u64),
        },
        count: None,
    }
}

impl ShadowPass {
    pub fn new(device: &wgpu::Device) -> ShadowPass {
        let render_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("shadow tiles"),
            entries: &[storage_entry(
                0,
                wgpu::ShaderStages::VERTEX,
                std::mem::size_of::<ShadowTileGpu>(),
            )],
        });
        let fragment = wgpu::ShaderStages::FRAGMENT;
        let lookup_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("shadow lookups"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: fragment,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Depth,
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: fragment,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison),
                    count: None,
                },
                storage_entry(2, fragment, std::mem::size_of::<ShadowLightGpu>()),
                storage_entry(3, fragment, std::mem::size_of::<ShadowTileGpu>()),
                wgpu::BindGroupLayoutEntry {
                    binding: 4,
                    visibility: fragment,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: wgpu::BufferSize::new(
                            std::mem::size_of::<ShadowParamsGpu>() as u64,
                        ),
                    },
                    count: None,
                },
            ],
        });
        let far_field_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("far-field maps"),
            entries: &[
                crate::util::depth_texture(0),
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: fragment,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: wgpu::BufferSize::new(
                            std::mem::size_of::<FarFieldGpu>() as u64
                        ),
                    },
                    count: None,
                },
            ],
        });
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("shadow maps"),
            source: wgpu::ShaderSource::Wgsl(include_str!("render.wgsl").into()),
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("shadow maps"),
            bind_group_layouts: &[Some(&render_layout)],
            ..Default::default()
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("shadow maps"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: std::mem::size_of::<Vertex>() as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &wgpu::vertex_attr_array![0 => Float32x3],
                })],
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::TriangleList,
                // Both sides: planes and open meshes cast shadows too.
                cull_mode: None,
                ..Default::default()
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: SHADOW_FORMAT,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::Less),
                stencil: Default::default(),
                // The bias is the lookup's (world units, slope-scaled).
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: None,
            multiview_mask: None,
            cache: None,
        });
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("shadow compare"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            // Lit where the receiver is no farther than the stored depth.
            compare: Some(wgpu::CompareFunction::LessEqual),
            ..Default::default()
        });
        ShadowPass {
            render_layout,
            lookup_layout,
            far_field_layout,
            pipeline,
            sampler,
        }
    }
}

/// A scene's shadow atlas, its lookup bind group, and whether the atlas
/// must be drawn again before the next frame reads it.
pub struct ShadowMaps {
    layout: ShadowLayout,
    atlas_view: wgpu::TextureView,
    render_group: wgpu::BindGroup,
    pub lookup_group: wgpu::BindGroup,
    /// Group 2 of the `env-shadows` pass.
    pub far_field_group: wgpu::BindGroup,
    far_field_buffer: wgpu::Buffer,
    stale: Cell<bool>,
}

impl ShadowMaps {
    pub fn new(
        device: &wgpu::Device,
        pass: &ShadowPass,
        scene: &ShadowScene,
        settings: &Settings,
    ) -> ShadowMaps {
        let layout = ShadowLayout::new(scene, settings, device.limits().max_texture_dimension_2d);
        let (w, h) = layout.atlas_size();
        let atlas = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("shadow atlas"),
            size: wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: SHADOW_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        let atlas_view = atlas.create_view(&Default::default());
        // Storage buffers cannot be empty: a placeholder element.
        let lights = if layout.lights.is_empty() {
            vec![ShadowLightGpu::zeroed()]
        } else {
            layout.lights.clone()
        };
        let tiles = if layout.tiles.is_empty() {
            vec![ShadowTileGpu::zeroed()]
        } else {
            layout.tiles.clone()
        };
        let buffer = |label, contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage,
            })
        };
        let light_buffer = buffer(
            "shadow lights",
            bytemuck::cast_slice(&lights),
            wgpu::BufferUsages::STORAGE,
        );
        let tile_buffer = buffer(
            "shadow tiles",
            bytemuck::cast_slice(&tiles),
            wgpu::BufferUsages::STORAGE,
        );
        let params = ShadowParamsGpu {
            point_count: scene.points.len() as u32,
            directional_count: scene.suns.len() as u32,
            bias: settings.shadow_bias,
            contact_length: if settings.contact_shadows {
                settings.contact_length * settings.radius
            } else {
                0.0
            },
            atlas_size: [w as f32, h as f32],
            inv_atlas_size: [1.0 / w as f32, 1.0 / h as f32],
            env_count: layout.env_count(),
            _pad0: 0,
            _pad1: [0; 2],
        };
        let params_buffer = buffer(
            "shadow params",
            bytemuck::bytes_of(&params),
            wgpu::BufferUsages::UNIFORM,
        );
        let render_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shadow tiles"),
            layout: &pass.render_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: tile_buffer.as_entire_binding(),
            }],
        });
        let lookup_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shadow lookups"),
            layout: &pass.lookup_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&atlas_view),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Sampler(&pass.sampler),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: light_buffer.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: tile_buffer.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 4,
                    resource: params_buffer.as_entire_binding(),
                },
            ],
        });
        let far_field_buffer = buffer(
            "far-field maps",
            bytemuck::bytes_of(&layout.far_field()),
            wgpu::BufferUsages::UNIFORM,
        );
        let far_field_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("far-field maps"),
            layout: &pass.far_field_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&atlas_view),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: far_field_buffer.as_entire_binding(),
                },
            ],
        });
        ShadowMaps {
            layout,
            atlas_view,
            render_group,
            lookup_group,
            far_field_group,
            far_field_buffer,
            // A fresh atlas holds nothing; one without tiles is never read
            // but is cleared once so that it holds defined values.
            stale: Cell::new(true),
        }
    }

    /// The lighting shader's variant for these lights and `settings`;
    /// `env_sun`: the last directional light is the environment's sun.
    pub fn variant(&self, settings: &Settings, env_sun: bool) -> LightingVariant {
        // The far-field directions are the `env-shadows` pass's, not the
        // lighting pass's.
        let shadowed = |l: &&ShadowLightGpu| l.first_tile != NO_TILE && l.kind != 2;
        let shadow_maps = self.layout.lights.iter().any(|l| shadowed(&l));
        // The environment's sun is filtered by the `sun-shadow` pass
        // (sun_shadow.rs): the lighting pass only upsamples it.
        let env_sun_index = env_sun
            .then(|| self.layout.lights.iter().rposition(|l| l.kind == 1))
            .flatten();
        LightingVariant {
            shadow_maps,
            soft_shadows: self
                .layout
                .lights
                .iter()
                .enumerate()
                .filter(|(i, l)| shadowed(l) && Some(*i) != env_sun_index)
                .any(|(_, l)| l.geometry[3] > 0.0),
            contact_shadows: shadow_maps && settings.contact_shadows,
            directional_lights: self
                .layout
                .lights
                .iter()
                .enumerate()
                .any(|(i, l)| l.kind == 1 && Some(i) != env_sun_index),
            env_sun,
        }
    }

    /// How many far-field environment directions have tiles.
    pub fn env_count(&self) -> u32 {
        self.layout.env_count()
    }

    /// The atlas, as the passes that read it by hand bind it.
    pub fn atlas_view(&self) -> &wgpu::TextureView {
        &self.atlas_view
    }

    /// The far-field directions' uniforms ([`FarFieldGpu`]).
    pub fn far_field_buffer(&self) -> &wgpu::Buffer {
        &self.far_field_buffer
    }

    /// Whether the atlas is drawn again before the next frame reads it.
    pub fn is_stale(&self) -> bool {
        self.stale.get()
    }

    /// Marks the atlas to be drawn again before the next frame (what the
    /// renderer does when lights or geometry change; bench uses it to time
    /// a re-render).
    pub fn invalidate(&self) {
        self.stale.set(true);
    }

    /// Draws every tile, `shadow-maps`, if the atlas is stale.
    pub fn record_if_stale(&self, rec: &mut Recorder, pass: &ShadowPass, scene: &SceneGpu) {
        if !self.stale.replace(false) {
            return;
        }
        rec.render(
            "shadow-maps",
            &[],
            Some(wgpu::RenderPassDepthStencilAttachment {
                view: &self.atlas_view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            |rp| {
                if self.layout.tiles.is_empty() {
                    return;
                }
                rp.set_pipeline(&pass.pipeline);
                rp.set_bind_group(0, &self.render_group, &[]);
                rp.set_vertex_buffer(0, scene.vertices.slice(..));
                rp.set_index_buffer(scene.indices.slice(..), wgpu::IndexFormat::Uint32);
                for (k, [x, y, size]) in self.layout.pixel_rects.iter().enumerate() {
                    let k = k as u32;
                    rp.set_viewport(*x as f32, *y as f32, *size as f32, *size as f32, 0.0, 1.0);
                    for o in &scene.objects {
                        rp.draw_indexed(
                            o.first_index..o.first_index + o.index_count,
                            o.base_vertex,
                            k..k + 1,
                        );
                    }
                }
            },
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::util::layout_test::{assert_same_layout, fields};
    use ssdo_scene::{DirectionalLight, PointLight};

    #[test]
    fn the_gpu_structs_match_the_wgsl() {
        let source = LOOKUP_WGSL;
        let rust = fields!(ShadowLightGpu: geometry, color, first_tile, kind, _pad);
        assert_same_layout(source, "ShadowLight", rust, size_of::<ShadowLightGpu>());
        let rust = fields!(ShadowTileGpu: clip_from_world, rect, depth);
        assert_same_layout(source, "ShadowTile", rust, size_of::<ShadowTileGpu>());
        let rust = fields!(ShadowParamsGpu: point_count, directional_count, bias, contact_length, atlas_size, inv_atlas_size, env_count, _pad0, _pad1);
        assert_same_layout(source, "ShadowParams", rust, size_of::<ShadowParamsGpu>());
    }

    #[test]
    fn the_shadow_map_shader_validates() {
        use wgpu::naga;
        let source = include_str!("render.wgsl");
        let module = naga::front::wgsl::parse_str(source)
            .unwrap_or_else(|e| panic!("{}", e.emit_to_string(source)));
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::default(),
        )
        .validate(&module)
        .unwrap();
    }

    #[test]
    fn tiles_hold_the_scene_and_only_shadowed_lights_get_them() {
        let mut scene = ssdo_scene::builtin::by_name("default").unwrap();
        scene.lights.push(PointLight {
            shadows: false,
            ..PointLight::new(Vec3::new(0.0, 5.0, 0.0), Vec3::ONE, 1.0)
        });
        scene.directional_lights = vec![DirectionalLight::new(
            Vec3::new(0.3, -1.0, 0.2),
            Vec3::ONE,
            2.0,
        )];
        let settings = Settings::default();
        let layout = ShadowLayout::new(&ShadowScene::of(&scene), &settings, 16384);
        assert_eq!(layout.tiles.len(), 7);
        assert_eq!(layout.lights[0].first_tile, 0);
        assert_eq!(layout.lights[1].first_tile, NO_TILE);
        assert_eq!(layout.lights[2].first_tile, 6);
        // Every corner of the scene lands inside the sun's tile and its depth range.
        let sun = &layout.tiles[6];
        let m = Mat4::from_cols_array_2d(&sun.clip_from_world);
        for c in corners(&scene.bounds()) {
            let p = m.project_point3(c);
            assert!(
                p.x.abs() <= 1.0 && p.y.abs() <= 1.0 && (0.0..=1.0).contains(&p.z),
                "{p}"
            );
        }
        // The cube faces of the point light: each corner is inside one face.
        let position = scene.lights[0].position;
        for c in corners(&scene.bounds()) {
            let inside = layout.tiles[..6].iter().any(|t| {
                let p = Mat4::from_cols_array_2d(&t.clip_from_world).project_point3(c);
                let ahead = (Mat4::from_cols_array_2d(&t.clip_from_world) * c.extend(1.0)).w > 0.0;
                ahead && p.x.abs() <= 1.0 && p.y.abs() <= 1.0 && (0.0..=1.0).contains(&p.z)
            });
            assert!(inside, "{c} from {position}");
        }
        let off = Settings {
            shadows: crate::settings::Shadows::Off,
            ..settings
        };
        assert!(
            ShadowLayout::new(&ShadowScene::of(&scene), &off, 16384)
                .tiles
                .is_empty()
        );
        let on = Settings {
            shadows: crate::settings::Shadows::On,
            ..settings
        };
        assert_eq!(
            ShadowLayout::new(&ShadowScene::of(&scene), &on, 16384)
                .tiles
                .len(),
            13
        );
    }
}
