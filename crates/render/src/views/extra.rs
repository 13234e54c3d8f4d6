//! The extra views' G-buffers and what the occluder search reads of them
//! (docs/design.md section 9.3): depth, normal and radiance of every extra
//! view in 2D-array textures (one layer per view) at `extra_view_scale` of
//! the displayed size, and their cameras in one uniform buffer. The search
//! (shaders/occlusion.wgsl) binds them as group 2; the `geometry-views`
//! pass ([`super::geometry`]) renders them.

use bytemuck::{Pod, Zeroable};
use glam::Mat4;
use ssdo_scene::Camera;

use super::cameras::{self, MAX_EXTRA_VIEWS};
use crate::targets::{DEPTH_FORMAT, NORMAL_FORMAT};
use crate::util::HDR_FORMAT;

/// `ExtraView` of common.wgsl, field for field: 256 bytes, so view k's
/// entry starts at a uniform-offset boundary (the geometry-views pass binds
/// it alone).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct ExtraViewGpu {
    pub clip_from_world: [[f32; 4]; 4],
    pub view_from_main: [[f32; 4]; 4],
    pub main_from_view: [[f32; 4]; 4],
    pub size: [f32; 2],
    pub inv_size: [f32; 2],
    pub proj_scale: [f32; 2],
    pub proj_offset: [f32; 2],
    pub depth_a: f32,
    pub depth_b: f32,
    pub clear_depth: f32,
    pub count: u32,
    pub _pad: [u32; 4],
}

/// Bytes of one view's entry.
pub const VIEW_STRIDE: u64 = std::mem::size_of::<ExtraViewGpu>() as u64;

/// The uniforms of the extra views of a main camera whose view matrix is
/// `main_view_from_world`: `cameras` (at most [`MAX_EXTRA_VIEWS`]), each
/// `width` x `height`; the unused entries are zero.
pub fn view_uniforms(
    main_view_from_world: Mat4,
    cameras: &[Camera],
    width: u32,
    height: u32,
) -> [ExtraViewGpu; MAX_EXTRA_VIEWS] {
    let mut out = [ExtraViewGpu::zeroed(); MAX_EXTRA_VIEWS];
    let main_from_world = main_view_from_world;
    let world_from_main = main_from_world.inverse();
    for (entry, camera) in out.iter_mut().zip(cameras) {
        let view_from_world = camera.view_matrix();
        let proj = camera.projection(width as f32 / height as f32);
        let view_from_main = view_from_world * world_from_main;
        *entry = ExtraViewGpu {
            clip_from_world: (proj * view_from_world).to_cols_array_2d(),
            view_from_main: view_from_main.to_cols_array_2d(),
            main_from_view: view_from_main.inverse().to_cols_array_2d(),
            size: [width as f32, height as f32],
            inv_size: [1.0 / width as f32, 1.0 / height as f32],
            proj_scale: [proj.x_axis.x, proj.y_axis.y],
            proj_offset: [proj.z_axis.x, proj.z_axis.y],
            depth_a: proj.z_axis.z,
            depth_b: proj.w_axis.z,
            clear_depth: crate::uniforms::CLEAR_DEPTH,
            count: cameras.len().min(MAX_EXTRA_VIEWS) as u32,
            _pad: [0; 4],
        };
    }
    out
}

/// A texture with one layer per view, the view over all layers (what the
/// search binds) and one per layer (what the pass renders into).
pub struct ArrayTarget {
    pub texture: wgpu::Texture,
    pub array: wgpu::TextureView,
    pub layers: Vec<wgpu::TextureView>,
}

impl ArrayTarget {
    fn new(
        device: &wgpu::Device,
        label: &str,
        (width, height, layers): (u32, u32, u32),
        format: wgpu::TextureFormat,
    ) -> ArrayTarget {
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: layers,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let array = texture.create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::D2Array),
            ..Default::default()
        });
        let layers = (0..layers)
            .map(|layer| {
                texture.create_view(&wgpu::TextureViewDescriptor {
                    dimension: Some(wgpu::TextureViewDimension::D2),
                    base_array_layer: layer,
                    array_layer_count: Some(1),
                    ..Default::default()
                })
            })
            .collect();
        ArrayTarget {
            texture,
            array,
            layers,
        }
    }

    fn bytes(&self) -> u64 {
        let s = self.texture.size();
        let bpp = self
            .texture
            .format()
            .block_copy_size(Some(wgpu::TextureAspect::All))
            .or_else(|| {
                self.texture
                    .format()
                    .block_copy_size(Some(wgpu::TextureAspect::DepthOnly))
            })
            .unwrap_or(4);
        s.width as u64 * s.height as u64 * s.depth_or_array_layers as u64 * bpp as u64
    }
}

/// The group-2 layout of the passes that search (shaders/occlusion.wgsl):
/// the views' uniforms, then their depth, normal and radiance arrays.
pub fn search_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    let array = |binding, sample_type| wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT | wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Texture {
            sample_type,
            view_dimension: wgpu::TextureViewDimension::D2Array,
            multisampled: false,
        },
        count: None,
    };
    let float = wgpu::TextureSampleType::Float { filterable: false };
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("extra views"),
        entries: &[
            wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT | wgpu::ShaderStages::COMPUTE,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            },
            array(1, wgpu::TextureSampleType::Depth),
            array(2, float),
            array(3, float),
        ],
    })
}

/// The layout of the one view's uniforms the geometry-views pass reads
/// (group 3 there).
pub fn view_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("extra view"),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        }],
    })
}

/// The extra views of one frame: their targets, uniforms and bind groups.
/// With no views the arrays hold one 1 x 1 layer and the count is 0, so the
/// search's bindings stay valid and it reads nothing.
pub struct ExtraViews {
    /// Views in use (`extra_views`).
    pub count: u32,
    /// Each view's size, pixels.
    pub width: u32,
    pub height: u32,
    pub uniforms: wgpu::Buffer,
    pub depth: ArrayTarget,
    pub normal: ArrayTarget,
    pub radiance: ArrayTarget,
    /// Group 2 of the passes that search.
    pub search_group: wgpu::BindGroup,
    /// Group 3 of the geometry-views pass, one per view.
    pub view_groups: Vec<wgpu::BindGroup>,
}

impl ExtraViews {
    /// `count` views (at most [`MAX_EXTRA_VIEWS`]) of a `width` x `height`
    /// display at `scale` of its size.
    pub fn new(device: &wgpu::Device, count: u32, width: u32, height: u32, scale: f32) -> Self {
        let count = count.min(MAX_EXTRA_VIEWS as u32);
        let (w, h) = if count == 0 {
            (1, 1)
        } else {
            cameras::view_size(width, height, scale)
        };
        let extent = (w, h, count.max(1));
        let depth = ArrayTarget::new(device, "extra views depth", extent, DEPTH_FORMAT);
        let normal = ArrayTarget::new(device, "extra views normal", extent, NORMAL_FORMAT);
        let radiance = ArrayTarget::new(device, "extra views radiance", extent, HDR_FORMAT);
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("extra views"),
            size: VIEW_STRIDE * MAX_EXTRA_VIEWS as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let search_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("extra views"),
            layout: &search_layout(device),
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: uniforms.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&depth.array),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::TextureView(&normal.array),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: wgpu::BindingResource::TextureView(&radiance.array),
                },
            ],
        });
        let layout = view_layout(device);
        let view_groups = (0..count as u64)
            .map(|k| {
                device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("extra view"),
                    layout: &layout,
                    entries: &[wgpu::BindGroupEntry {
                        binding: 0,
                        resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                            buffer: &uniforms,
                            offset: k * VIEW_STRIDE,
                            size: wgpu::BufferSize::new(VIEW_STRIDE),
                        }),
                    }],
                })
            })
            .collect();
        ExtraViews {
            count,
            width: w,
            height: h,
            uniforms,
            depth,
            normal,
            radiance,
            search_group,
            view_groups,
        }
    }

    /// Whether these targets serve `count` views of a `width` x `height`
    /// display at `scale`.
    pub fn fits(&self, count: u32, width: u32, height: u32, scale: f32) -> bool {
        let count = count.min(MAX_EXTRA_VIEWS as u32);
        count == self.count
            && (count == 0 || cameras::view_size(width, height, scale) == (self.width, self.height))
    }

    /// The cameras of `main` and their uniforms, uploaded.
    pub fn update(&self, queue: &wgpu::Queue, main: &Camera) -> Vec<Camera> {
        let cams = cameras::extra_cameras(main, self.count as usize);
        let u = view_uniforms(main.view_matrix(), &cams, self.width, self.height);
        queue.write_buffer(&self.uniforms, 0, bytemuck::cast_slice(&u));
        cams
    }

    /// GPU memory of the targets, bytes.
    pub fn bytes(&self) -> u64 {
        self.depth.bytes() + self.normal.bytes() + self.radiance.bytes()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::util::layout_test::{assert_same_layout, fields};

    #[test]
    fn the_view_uniforms_match_the_wgsl_extra_view() {
        let rust = fields!(ExtraViewGpu: clip_from_world, view_from_main, main_from_view, size, inv_size, proj_scale, proj_offset, depth_a, depth_b, clear_depth, count, _pad);
        let source = crate::util::shader_source(&[]);
        assert_same_layout(&source, "ExtraView", rust, size_of::<ExtraViewGpu>());
        assert_eq!(VIEW_STRIDE, 256);
    }

    #[test]
    fn a_point_seen_by_an_extra_view_maps_back_to_the_main_view() {
        let main = Camera::default();
        let cams = cameras::extra_cameras(&main, 2);
        let u = view_uniforms(main.view_matrix(), &cams, 64, 48);
        let p_world = glam::Vec3::new(0.3, 0.2, -0.4);
        let p_main = main.view_matrix().transform_point3(p_world);
        for (e, cam) in u.iter().zip(&cams) {
            let to = Mat4::from_cols_array_2d(&e.view_from_main);
            let back = Mat4::from_cols_array_2d(&e.main_from_view);
            let p_view = to.transform_point3(p_main);
            assert!((p_view - cam.view_matrix().transform_point3(p_world)).length() < 1e-4);
            assert!((back.transform_point3(p_view) - p_main).length() < 1e-4);
            assert_eq!(e.count, 2);
        }
        assert_eq!(u[2].count, 0);
    }
}
