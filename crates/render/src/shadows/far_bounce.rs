//! The far-field bounce (docs/design.md section 9.1, `far_bounce`):
//! SSDO's bounce finds its senders on screen and within its search, so a
//! wall lit by a floor below the frame, or by floor farther than the
//! search reaches, gets none of that light. The directions of the sphere
//! are split into the cells of a cube's faces, g × g per face (g = 2 or 4:
//! `far_bounce` = 24 or 96 maps), and each cell's centre direction c has a
//! small orthographic map fitted to the scene's bounds, seen from far along
//! c: the depth and the radiance of the faces that look back along the
//! cell (those a receiver looking along it sees), shaded as the extra views
//! shade their senders, with the far-field shadows' factor on their
//! environment light.
//!
//! - Drawn only when the lights, the geometry, the shadow settings, the
//!   environment, the intensities or r change (after the shadow maps,
//!   which the senders' light reads), in one pass, as the square tiles of
//!   an atlas of depth and one of radiance.
//! - Read by `far_bounce_light` (far_bounce_lookup.wgsl) in SSDO's bounce,
//!   from where the search along a direction ended open: the way is
//!   followed through its cell's map as a height field, and the surface it
//!   meets sends its light. The search covers the way up to there and the
//!   map what lies beyond, so no surface sends twice along one way.
//! - [`far_bounce_light`] here is the CPU port of the lookup.

use std::cell::Cell;

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3, Vec4};
use ssdo_scene::Aabb;
use wgpu::util::DeviceExt;

use super::ShadowMaps;
use crate::gbuffer::{GBUFFER_WGSL, cleared, cleared_depth, draw_objects, mesh_pipeline};
use crate::recorder::Recorder;
use crate::scene_gpu::SceneGpu;
use crate::settings::Settings;
use crate::targets::{DEPTH_FORMAT, Target};
use crate::util::HDR_FORMAT;

/// Most cells per cube-face side (`far_bounce = 96`).
pub const MAX_CELLS: u32 = 4;
/// Most maps: 6 g² at g = [`MAX_CELLS`].
pub const MAX_MAPS: usize = (6 * MAX_CELLS * MAX_CELLS) as usize;

/// shadows/far_bounce_lookup.wgsl: the maps' bindings (group 3 of SSDO's
/// bounce) and `far_bounce_light`.
pub const LOOKUP_WGSL: &str = include_str!("far_bounce_lookup.wgsl");
/// shadows/far_bounce_off.wgsl: `far_bounce_light` for the bounce without
/// maps (no bindings, nothing sent).
pub const OFF_WGSL: &str = include_str!("far_bounce_off.wgsl");

/// The direction through the point (u, v) of cell `k`'s face, u and v in
/// the cell's own units: (0, 0) its lower corner, (½, ½) its centre. Faces
/// +X, −X, +Y, −Y, +Z, −Z; on the face of axis a the cell (i, j) spans
/// [−1 + 2i/g, −1 + 2(i + 1)/g] along the first other axis and the same in
/// j along the second (x: y, z; y: x, z; z: x, y). Not normalised.
fn cell_point(k: u32, g: u32, u: f32, v: f32) -> Vec3 {
    let per_face = g * g;
    let face = k / per_face;
    let (i, j) = (k % per_face % g, k % per_face / g);
    let at = |c: u32, t: f32| -1.0 + 2.0 * (c as f32 + t) / g as f32;
    let axis = (face / 2) as usize;
    let (b, c) = other_axes(axis);
    let mut d = Vec3::ZERO;
    d[axis] = if face.is_multiple_of(2) { 1.0 } else { -1.0 };
    d[b] = at(i, u);
    d[c] = at(j, v);
    d
}

/// The unit centre direction of cell `k` of `g` × `g` per cube face
/// ([`cell_point`] says which cell is where).
pub fn cell_direction(k: u32, g: u32) -> Vec3 {
    cell_point(k, g, 0.5, 0.5).normalize()
}

/// The angle from cell `k`'s centre direction to its farthest corner.
pub fn cell_radius(k: u32, g: u32) -> f32 {
    let c = cell_direction(k, g);
    [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)]
        .iter()
        .map(|&(u, v)| c.angle_between(cell_point(k, g, u, v)))
        .fold(0.0, f32::max)
}

fn other_axes(axis: usize) -> (usize, usize) {
    match axis {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    }
}

/// The cell of `g` × `g` per cube face that direction `d` (not zero)
/// points through: its largest component picks the face (x before y
/// before z on ties), the other two over it the cell. far_bounce_lookup.wgsl
/// `far_bounce_cell` is the same arithmetic.
pub fn cell_of(d: Vec3, g: u32) -> u32 {
    let a = d.abs();
    let axis = if a.x >= a.y && a.x >= a.z {
        0
    } else if a.y >= a.z {
        1
    } else {
        2
    };
    let (b, c) = other_axes(axis);
    let face = 2 * axis as u32 + u32::from(d[axis] < 0.0);
    let cell = |u: f32| {
        ((0.5 * (u / a[axis] + 1.0) * g as f32).floor() as i32).clamp(0, g as i32 - 1) as u32
    };
    face * g * g + cell(d[c]) * g + cell(d[b])
}

/// The maps read back, for the CPU port of the bounce: the lookup's
/// uniforms and the two atlases, row-major.
#[derive(Clone)]
pub struct CpuFarBounce {
    pub uniforms: Box<FarBounceGpu>,
    pub width: u32,
    pub height: u32,
    /// Reversed depth (0 where nothing was drawn).
    pub depth: Vec<f32>,
    pub radiance: Vec<Vec3>,
}

/// Lookups per way (`FAR_BOUNCE_STEPS` of far_bounce_lookup.wgsl).
pub const STEPS: u32 = 4;

/// `far_bounce_light` of far_bounce_lookup.wgsl, the same arithmetic: the
/// light sent back towards world point `p` (unit normal `n`) by the surface
/// that the way along world direction `w` meets beyond `start`, as the map
/// of `w`'s cell holds it, followed through the map as a height field;
/// `None` where the way meets nothing (the shader sends 0 there).
pub fn far_bounce_light(m: &CpuFarBounce, p: Vec3, n: Vec3, w: Vec3, start: f32) -> Option<Vec3> {
    let k = cell_of(w, m.uniforms.cells) as usize;
    let map = &m.uniforms.maps[k];
    let toward = Vec4::from_array(map.toward);
    if n.dot(toward.truncate()) <= 0.0 {
        return None;
    }
    let row = |i: usize| Vec4::from_array(map.texel_from_world[i]);
    let rate = row(2).truncate().dot(w);
    let near_enough = 4.0 / 3.0 * toward.w * row(2).truncate().length();
    let mut x = p + w * start + n * toward.w;
    let mut texel = 0;
    let mut last = 0.0;
    let tile = map.tile;
    for i in 0..STEPS {
        let xh = x.extend(1.0);
        let (tx, ty) = (row(0).dot(xh), row(1).dot(xh));
        if tx < tile[0] || ty < tile[1] || tx >= tile[2] || ty >= tile[3] {
            return None;
        }
        texel = ty as usize * m.width as usize + tx as usize;
        let stored = m.depth[texel];
        let depth = row(2).dot(xh);
        let ahead = stored - depth;
        if ahead < near_enough {
            if i > 0 && stored >= last - near_enough {
                break;
            }
            return None;
        }
        last = depth;
        x += w * (ahead / rate.max(1e-6));
    }
    Some(m.radiance[texel])
}

/// `FarBounceMap` of far_bounce_lookup.wgsl: one cell's map as the bounce
/// reads it (an orthographic map is affine: three rows give the texel and
/// the depth of a world point).
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable, Debug, PartialEq)]
pub struct FarBounceMapGpu {
    /// Atlas texel x, texel y and reversed depth (1 nearest the map's eye,
    /// 0 where nothing is) of world point p: row · (p, 1).
    pub texel_from_world: [[f32; 4]; 3],
    /// The tile's corners in atlas texels (x0, y0, x1, y1): x0 ≤ x < x1.
    pub tile: [f32; 4],
    /// The cell's unit centre direction c; w the lift along the receiver's
    /// normal (1.5 texels, world units).
    pub toward: [f32; 4],
}

/// `FarBounce` of far_bounce_lookup.wgsl: the uniform block of the lookup.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub struct FarBounceGpu {
    /// Cells per cube-face side g (6 g² maps).
    pub cells: u32,
    pub _pad0: u32,
    pub _pad1: u32,
    pub _pad2: u32,
    pub maps: [FarBounceMapGpu; MAX_MAPS],
}

/// `FarBounceTarget` of far_bounce.wgsl: the map being drawn. 256 bytes,
/// so each map's entry starts at a uniform-offset boundary.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub struct FarBounceTargetGpu {
    /// World to the map's clip space, depth reversed (1 nearest).
    pub clip_from_world: [[f32; 4]; 4],
    /// The cell's unit centre direction c; w the sine of its angular
    /// radius ([`cell_radius`]).
    pub toward: [f32; 4],
    pub _pad: [[f32; 4]; 11],
}

const TARGET_STRIDE: u64 = std::mem::size_of::<FarBounceTargetGpu>() as u64;

/// One cell's map: the orthographic box looking along −c that holds
/// `bounds`, its depth reversed, and the rows the lookup reads for a tile
/// of `size` texels at atlas texel `corner`.
pub fn cell_map(c: Vec3, bounds: &Aabb, size: u32, corner: [u32; 2]) -> (Mat4, FarBounceMapGpu) {
    let (clip, depth) = super::fitted_box(-c, bounds, size);
    // z' = w − z: the renderer's reversed depth (nearest 1, cleared 0).
    let reverse = Mat4::from_cols(
        Vec4::X,
        Vec4::Y,
        Vec4::new(0.0, 0.0, -1.0, 0.0),
        Vec4::new(0.0, 0.0, 1.0, 1.0),
    );
    let clip = reverse * clip;
    let s = size as f32;
    let (x0, y0) = (corner[0] as f32, corner[1] as f32);
    let [x, y] = super::texel_rows(clip, glam::Vec2::new(x0, y0), glam::Vec2::splat(s));
    let map = FarBounceMapGpu {
        texel_from_world: [x.to_array(), y.to_array(), clip.row(2).to_array()],
        tile: [x0, y0, x0 + s, y0 + s],
        toward: c.extend(1.5 * depth[3]).to_array(),
    };
    (clip, map)
}

fn uniform_entry(
    binding: u32,
    visibility: wgpu::ShaderStages,
    size: usize,
) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: wgpu::BufferSize::new(size as u64),
        },
        count: None,
    }
}

/// Group 3 of SSDO's bounce with the maps: their depth and radiance
/// atlases and [`FarBounceGpu`].
pub fn lookup_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("far-bounce maps"),
        entries: &[
            crate::util::depth_texture(0),
            crate::util::float_texture(1),
            uniform_entry(
                2,
                wgpu::ShaderStages::FRAGMENT,
                std::mem::size_of::<FarBounceGpu>(),
            ),
        ],
    })
}

/// The maps' layouts and pipeline, made once per renderer.
pub struct FarBouncePass {
    /// Group 3 of the maps' render: the far-field maps (their factor dims
    /// the senders' environment light) and the map being drawn.
    target_layout: wgpu::BindGroupLayout,
    /// Group 3 of SSDO's bounce with maps: depth, radiance, uniforms.
    pub lookup_layout: wgpu::BindGroupLayout,
    pipeline: wgpu::RenderPipeline,
}

impl FarBouncePass {
    pub fn new(
        device: &wgpu::Device,
        frame_layout: &wgpu::BindGroupLayout,
        material_layout: &wgpu::BindGroupLayout,
        shadow_layout: &wgpu::BindGroupLayout,
    ) -> FarBouncePass {
        let uniform = uniform_entry;
        let fragment = wgpu::ShaderStages::FRAGMENT;
        let target_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("far-bounce map"),
            entries: &[
                crate::util::depth_texture(0),
                uniform(
                    1,
                    fragment,
                    std::mem::size_of::<super::far_field::FarFieldGpu>(),
                ),
                uniform(
                    2,
                    wgpu::ShaderStages::VERTEX | fragment,
                    std::mem::size_of::<FarBounceTargetGpu>(),
                ),
            ],
        });
        let lookup_layout = lookup_layout(device);
        let module = crate::util::shader_from(
            device,
            "far-bounce maps",
            &[
                GBUFFER_WGSL,
                super::LOOKUP_WGSL,
                crate::lighting::SENDER_LIGHT_WGSL,
                super::far_field::FAR_FIELD_MAPS_WGSL,
                include_str!("far_bounce.wgsl"),
            ],
        );
        let layouts = [
            Some(frame_layout),
            Some(material_layout),
            Some(shadow_layout),
            Some(&target_layout),
        ];
        let pipeline = mesh_pipeline(
            device,
            "far-bounce maps",
            &module,
            &layouts,
            "far_bounce_vs",
            "far_bounce_fs",
            &[Some(HDR_FORMAT.into())],
            None,
        );
        FarBouncePass {
            target_layout,
            lookup_layout,
            pipeline,
        }
    }
}

/// A scene's far-bounce maps, their bind groups, and whether they must be
/// drawn again before the next frame reads them.
pub struct FarBounceMaps {
    /// Cells per cube-face side (0: no maps; the atlases are 1 x 1).
    pub cells: u32,
    /// Each tile's corner and side in atlas texels.
    tiles: Vec<[u32; 3]>,
    depth: Target,
    radiance: Target,
    /// Group 3 of SSDO's bounce with maps.
    pub lookup_group: wgpu::BindGroup,
    lookup: Box<FarBounceGpu>,
    target_groups: Vec<wgpu::BindGroup>,
    stale: Cell<bool>,
}

impl FarBounceMaps {
    /// The maps of `settings.far_bounce` over `bounds`, lit through
    /// `shadows` (whose far-field maps dim the senders' environment light).
    pub fn new(
        device: &wgpu::Device,
        pass: &FarBouncePass,
        shadows: &ShadowMaps,
        bounds: &Aabb,
        settings: &Settings,
    ) -> FarBounceMaps {
        let max = device.limits().max_texture_dimension_2d;
        let cells = if bounds.is_empty() {
            0
        } else {
            settings.far_bounce.cells()
        };
        let count = 6 * cells * cells;
        // Square tiles in rows, shrunk until the atlas fits the adapter.
        let columns = (count as f32).sqrt().ceil().max(1.0) as u32;
        let rows = count.div_ceil(columns).max(1);
        let size = if count == 0 {
            1
        } else {
            settings
                .far_bounce_resolution
                .min(max / columns.max(rows))
                .max(1)
        };
        let tiles: Vec<[u32; 3]> = (0..count)
            .map(|k| [k % columns * size, k / columns * size, size])
            .collect();
        let (width, height) = (columns * size, rows * size);
        let usage = wgpu::TextureUsages::RENDER_ATTACHMENT
            | wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::COPY_SRC;
        let depth = Target::new(
            device,
            "far-bounce depth",
            width,
            height,
            DEPTH_FORMAT,
            usage,
        );
        let radiance = Target::new(
            device,
            "far-bounce radiance",
            width,
            height,
            HDR_FORMAT,
            usage,
        );
        let mut lookup = FarBounceGpu::zeroed();
        lookup.cells = cells;
        let mut targets = Vec::new();
        for (k, [x, y, _]) in tiles.iter().enumerate() {
            let c = cell_direction(k as u32, cells);
            let (clip, map) = cell_map(c, bounds, size, [*x, *y]);
            lookup.maps[k] = map;
            targets.push(FarBounceTargetGpu {
                clip_from_world: clip.to_cols_array_2d(),
                toward: c.extend(cell_radius(k as u32, cells).sin()).to_array(),
                _pad: [[0.0; 4]; 11],
            });
        }
        if targets.is_empty() {
            targets.push(FarBounceTargetGpu::zeroed());
        }
        let lookup_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("far-bounce maps"),
            contents: bytemuck::bytes_of(&lookup),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let target_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("far-bounce targets"),
            contents: bytemuck::cast_slice(&targets),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let lookup_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("far-bounce maps"),
            layout: &pass.lookup_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&depth.view),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&radiance.view),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: lookup_buffer.as_entire_binding(),
                },
            ],
        });
        let target_groups = (0..count as u64)
            .map(|k| {
                device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("far-bounce map"),
                    layout: &pass.target_layout,
                    entries: &[
                        wgpu::BindGroupEntry {
                            binding: 0,
                            resource: wgpu::BindingResource::TextureView(shadows.atlas_view()),
                        },
                        wgpu::BindGroupEntry {
                            binding: 1,
                            resource: shadows.far_field_buffer().as_entire_binding(),
                        },
                        wgpu::BindGroupEntry {
                            binding: 2,
                            resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                                buffer: &target_buffer,
                                offset: k * TARGET_STRIDE,
                                size: wgpu::BufferSize::new(TARGET_STRIDE),
                            }),
                        },
                    ],
                })
            })
            .collect();
        FarBounceMaps {
            cells,
            tiles,
            depth,
            radiance,
            lookup_group,
            lookup: Box::new(lookup),
            target_groups,
            stale: Cell::new(count > 0),
        }
    }

    /// Whether the maps exist (`far_bounce` > 0 and the scene has
    /// geometry).
    pub fn on(&self) -> bool {
        self.cells > 0
    }

    /// Whether the maps are drawn again before the next frame reads them.
    pub fn is_stale(&self) -> bool {
        self.stale.get()
    }

    /// Marks the maps to be drawn again before the next frame.
    pub fn invalidate(&self) {
        self.stale.set(self.on());
    }

    /// Draws every map, `far-bounce-maps`, if they are stale; after the
    /// shadow maps, whose lookups light the senders.
    pub fn record_if_stale(
        &self,
        rec: &mut Recorder,
        pass: &FarBouncePass,
        frame: &wgpu::BindGroup,
        shadow_lookups: &wgpu::BindGroup,
        scene: &SceneGpu,
    ) {
        if !self.stale.replace(false) {
            return;
        }
        rec.render(
            "far-bounce-maps",
            &[cleared(&self.radiance.view, wgpu::Color::TRANSPARENT)],
            cleared_depth(&self.depth.view),
            |rp| {
                rp.set_pipeline(&pass.pipeline);
                rp.set_bind_group(0, frame, &[]);
                rp.set_bind_group(2, shadow_lookups, &[]);
                for (group, [x, y, size]) in self.target_groups.iter().zip(&self.tiles) {
                    let (x, y, size) = (*x as f32, *y as f32, *size as f32);
                    rp.set_viewport(x, y, size, size, 0.0, 1.0);
                    rp.set_bind_group(3, group, &[]);
                    draw_objects(rp, scene);
                }
            },
        );
    }

    /// The lookup's uniforms and the depth and radiance atlases (for
    /// reading them back).
    pub fn parts(&self) -> (&FarBounceGpu, &wgpu::Texture, &wgpu::Texture) {
        (&self.lookup, &self.depth.texture, &self.radiance.texture)
    }

    /// GPU memory of the maps, bytes.
    pub fn bytes(&self) -> u64 {
        self.depth.bytes() + self.radiance.bytes()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::util::layout_test::{assert_same_layout, fields};

    #[test]
    fn the_gpu_structs_match_the_wgsl() {
        let source = crate::util::shader_source(&[LOOKUP_WGSL]);
        let rust = fields!(FarBounceMapGpu: texel_from_world, tile, toward);
        assert_same_layout(&source, "FarBounceMap", rust, size_of::<FarBounceMapGpu>());
        let rust = fields!(FarBounceGpu: cells, _pad0, _pad1, _pad2, maps);
        assert_same_layout(&source, "FarBounce", rust, size_of::<FarBounceGpu>());
        let source = crate::util::shader_source(&[
            GBUFFER_WGSL,
            super::super::LOOKUP_WGSL,
            crate::lighting::SENDER_LIGHT_WGSL,
            super::super::far_field::FAR_FIELD_MAPS_WGSL,
            include_str!("far_bounce.wgsl"),
        ]);
        let rust = fields!(FarBounceTargetGpu: clip_from_world, toward, _pad);
        assert_same_layout(
            &source,
            "FarBounceTarget",
            rust,
            size_of::<FarBounceTargetGpu>(),
        );
        assert_eq!(TARGET_STRIDE, 256);
    }

    /// Unit directions at the centres of a 400 x 200 latitude-longitude
    /// grid (0.9° apart).
    fn grid_directions() -> impl Iterator<Item = Vec3> {
        (0..200).flat_map(|y| {
            (0..400).map(move |x| {
                let theta = (y as f32 + 0.5) / 200.0 * std::f32::consts::PI;
                let phi = (x as f32 + 0.5) / 400.0 * std::f32::consts::TAU;
                Vec3::new(
                    theta.sin() * phi.cos(),
                    theta.cos(),
                    theta.sin() * phi.sin(),
                )
            })
        })
    }

    #[test]
    fn every_cell_centre_lies_in_its_own_cell_and_the_cells_tile_the_sphere() {
        for g in 1..=MAX_CELLS {
            let n = 6 * g * g;
            for k in 0..n {
                assert_eq!(cell_of(cell_direction(k, g), g), k, "g {g}, cell {k}");
            }
            // Directions on a fine latitude-longitude grid land in every
            // cell: no cell is left without directions.
            let mut hits = vec![0u32; n as usize];
            for d in grid_directions() {
                hits[cell_of(d, g) as usize] += 1;
            }
            assert!(hits.iter().all(|h| *h > 0), "g {g}: {hits:?}");
        }
    }

    #[test]
    fn a_cells_radius_holds_every_direction_of_the_cell() {
        // One cell a face: the centre (0, 0, 1) to the corner (1, 1, 1).
        let whole_face = (1.0f32 / 3.0f32.sqrt()).acos();
        for k in 0..6 {
            assert!((cell_radius(k, 1) - whole_face).abs() < 1e-5);
        }
        // Directions on a fine grid lie within their cell's radius of its
        // centre, and some come within 0.02 (the grid's spacing) of it.
        let g = 2;
        let mut widest = [0.0f32; 24];
        for d in grid_directions() {
            let k = cell_of(d, g);
            let a = cell_direction(k, g).angle_between(d);
            assert!(a <= cell_radius(k, g) + 1e-5, "cell {k}: {a}");
            widest[k as usize] = widest[k as usize].max(a);
        }
        for k in 0..24 {
            assert!(widest[k as usize] > cell_radius(k, g) - 0.02, "cell {k}");
        }
    }

    #[test]
    fn the_cell_of_a_direction_is_the_face_its_largest_component_points_at() {
        // The OpenGL cube-map face selection: the major axis picks the face.
        let cases = [
            (Vec3::new(2.0, 1.0, -1.5), 0),
            (Vec3::new(-2.0, 1.0, 1.5), 1),
            (Vec3::new(0.1, 3.0, -0.2), 2),
            (Vec3::new(0.1, -3.0, 0.2), 3),
            (Vec3::new(0.5, -0.2, 1.0), 4),
            (Vec3::new(0.5, 0.2, -1.0), 5),
        ];
        for (d, face) in cases {
            assert_eq!(cell_of(d, 1), face, "{d}");
            assert_eq!(cell_of(d, 3) / 9, face, "{d}");
        }
        // On the +X face with g = 2: y < 0, z < 0 is cell (0, 0); y > 0,
        // z < 0 is (1, 0); y < 0, z > 0 is (0, 1).
        assert_eq!(cell_of(Vec3::new(1.0, -0.5, -0.5), 2), 0);
        assert_eq!(cell_of(Vec3::new(1.0, 0.5, -0.5), 2), 1);
        assert_eq!(cell_of(Vec3::new(1.0, -0.5, 0.5), 2), 2);
    }

    #[test]
    fn a_maps_rows_give_the_texel_and_a_depth_that_grows_towards_its_eye() {
        let bounds = Aabb {
            min: Vec3::new(-2.0, 0.0, -3.0),
            max: Vec3::new(4.0, 2.0, 1.0),
        };
        let c = Vec3::new(0.3, 0.8, -0.52).normalize();
        let (clip, map) = cell_map(c, &bounds, 64, [128, 64]);
        let row = |i: usize| Vec4::from_array(map.texel_from_world[i]);
        let p = Vec3::new(0.5, 1.0, -1.0);
        let ndc = clip.project_point3(p);
        let texel = (row(0).dot(p.extend(1.0)), row(1).dot(p.extend(1.0)));
        assert!((texel.0 - 128.0 - (ndc.x * 0.5 + 0.5) * 64.0).abs() < 1e-3);
        assert!((texel.1 - 64.0 - (0.5 - ndc.y * 0.5) * 64.0).abs() < 1e-3);
        assert_eq!(map.tile, [128.0, 64.0, 192.0, 128.0]);
        // Moving along c brings a point nearer the map's eye: larger depth.
        let d0 = row(2).dot(p.extend(1.0));
        let d1 = row(2).dot((p + c * 0.5).extend(1.0));
        assert!(d1 > d0 && (0.0..=1.0).contains(&d0) && (0.0..=1.0).contains(&d1));
        // The same texel along c.
        let t1 = (
            row(0).dot((p + c).extend(1.0)),
            row(1).dot((p + c).extend(1.0)),
        );
        assert!((t1.0 - texel.0).abs() < 1e-3 && (t1.1 - texel.1).abs() < 1e-3);
        // Every corner of the bounds lies in the map.
        for i in 0..8 {
            let q = Vec3::new(
                if i & 1 == 0 {
                    bounds.min.x
                } else {
                    bounds.max.x
                },
                if i & 2 == 0 {
                    bounds.min.y
                } else {
                    bounds.max.y
                },
                if i & 4 == 0 {
                    bounds.min.z
                } else {
                    bounds.max.z
                },
            );
            let t = (
                row(0).dot(q.extend(1.0)),
                row(1).dot(q.extend(1.0)),
                row(2).dot(q.extend(1.0)),
            );
            assert!(
                t.0 > 128.0 && t.0 < 192.0 && t.1 > 64.0 && t.1 < 128.0,
                "{t:?}"
            );
            assert!(t.2 > 0.0 && t.2 < 1.0, "{t:?}");
        }
    }
}
