//! The frame uniforms every pass reads (`Frame` in shaders/common.wgsl).

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3};
use ssdo_scene::{Camera, IrradianceSh, PointLight};

use crate::settings::{Method, Settings, View};

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub struct FrameUniforms {
    pub view_from_world: [[f32; 4]; 4],
    pub clip_from_view: [[f32; 4]; 4],
    pub world_from_view: [[f32; 4]; 4],
    pub size: [f32; 4],
    pub proj: [f32; 4],
    pub depth: [f32; 4],
    pub ssdo: [f32; 4],
    pub ssdo2: [f32; 4],
    pub blur: [f32; 4],
    pub scale: [f32; 4],
    pub counts: [u32; 4],
    pub sh: [[f32; 4]; 9],
    pub flags: [u32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub struct PointLightGpu {
    pub position: [f32; 4],
    pub intensity: [f32; 4],
}

/// Everything a frame's uniforms are computed from.
pub struct FrameInputs<'a> {
    pub camera: &'a Camera,
    pub width: u32,
    pub height: u32,
    pub settings: &'a Settings,
    pub view: View,
    pub irradiance: &'a IrradianceSh,
    /// Occluded directions read the sample map (true) or the cube (false).
    pub map_lookup: bool,
    /// Face size of the environment cube's level 0.
    pub env_face_size: u32,
    pub env_mip_levels: u32,
    pub light_count: u32,
    /// Farthest view depth of the scene, for the depth view's display.
    pub max_depth: f32,
    /// The display target is not an sRGB format: encode in the shader.
    pub manual_srgb: bool,
}

/// The depth-buffer value of empty pixels (reversed Z clears to 0).
pub const CLEAR_DEPTH: f32 = 0.0;

impl FrameUniforms {
    pub fn new(f: &FrameInputs) -> FrameUniforms {
        let s = f.settings;
        let aspect = f.width as f32 / f.height as f32;
        let view = f.camera.view_matrix();
        let proj = f.camera.projection(aspect);
        let r = s.radius;
        let n = s.samples as f32;
        let mut sh = [[0.0; 4]; 9];
        for (o, c) in sh.iter_mut().zip(f.irradiance.coefficients) {
            *o = c.extend(0.0).to_array();
        }
        FrameUniforms {
            view_from_world: view.to_cols_array_2d(),
            clip_from_view: proj.to_cols_array_2d(),
            world_from_view: view.inverse().to_cols_array_2d(),
            size: [
                f.width as f32,
                f.height as f32,
                1.0 / f.width as f32,
                1.0 / f.height as f32,
            ],
            proj: [proj.x_axis.x, proj.y_axis.y, proj.z_axis.x, proj.z_axis.y],
            depth: [proj.z_axis.z, proj.w_axis.z, CLEAR_DEPTH, 0.0],
            ssdo: [r, s.bias * r, s.thickness * r, s.distance_clamp * r],
            ssdo2: [
                r * r * s.bounce / n,
                environment_lod(f.env_face_size, f.env_mip_levels, s.samples),
                if s.method == Method::Ssdo && s.indirect {
                    1.0
                } else {
                    0.0
                },
                if f.manual_srgb { 1.0 } else { 0.0 },
            ],
            blur: [s.blur_depth, s.blur_normal, 0.0, 0.0],
            scale: [
                s.environment_intensity,
                s.light_intensity,
                2f32.powf(s.exposure),
                f.max_depth.max(1e-6),
            ],
            counts: [
                s.samples,
                f.light_count,
                f.view.index(),
                method_index(s.method),
            ],
            sh,
            flags: [f.map_lookup as u32, 0, 0, 0],
        }
    }
}

fn method_index(m: Method) -> u32 {
    match m {
        Method::Ssdo => 0,
        Method::Ssao => 1,
        Method::None => 2,
    }
}

/// The cube level whose texel solid angle is about one sample's 2π/N.
/// A level-0 texel of an s x s face spans about 4π / (6 s²); each level
/// quadruples it, so lod = log2(s) + ½ log2(3 / N).
pub fn environment_lod(face_size: u32, mip_levels: u32, samples: u32) -> f32 {
    let lod = (face_size as f32).log2() + 0.5 * (3.0 / samples as f32).log2();
    lod.clamp(0.0, (mip_levels.max(1) - 1) as f32)
}

/// Point lights in view space.
pub fn lights_in_view(lights: &[PointLight], view: Mat4) -> Vec<PointLightGpu> {
    lights
        .iter()
        .map(|l| PointLightGpu {
            position: view.transform_point3(l.position).extend(1.0).to_array(),
            intensity: l.radiant_intensity().extend(0.0).to_array(),
        })
        .collect()
}

/// A placeholder light for scenes without any (storage buffers cannot be
/// empty); the light count stays 0.
pub fn no_light() -> PointLightGpu {
    PointLightGpu {
        position: [0.0; 4],
        intensity: Vec3::ZERO.extend(0.0).to_array(),
    }
}
