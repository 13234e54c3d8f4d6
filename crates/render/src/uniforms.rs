//! The frame uniforms every pass reads (`Frame` in shaders/common.wgsl).

use bytemuck::{Pod, Zeroable};
use glam::{Mat3, Mat4, Vec3};
use ssdo_scene::{IrradianceSh, PointLight};

use crate::samples;
use crate::settings::{BounceEstimator, Settings, View};
use crate::views::DisplayRect;

/// `Frame` of shaders/common.wgsl, field for field (a test holds the two
/// layouts together). Uniform layout rules: a `vec2` starts on 8 bytes, an
/// array on 16 with a 16-byte element stride, so the SH arrays are `vec4`s
/// (w unused) and `_pad` takes the struct to the arrays' boundary.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub struct FrameUniforms {
    /// World to view space (right-handed, the camera looks down -Z).
    pub view_from_world: [[f32; 4]; 4],
    /// View to clip space: a perspective projection with clip w = -z_view.
    pub clip_from_view: [[f32; 4]; 4],
    /// View to world space.
    pub world_from_view: [[f32; 4]; 4],
    /// Width and height of the frame, pixels.
    pub size: [f32; 2],
    /// 1 / width, 1 / height.
    pub inv_size: [f32; 2],
    /// The projection's x and y scale: `clip_from_view` `x_axis.x`, `y_axis.y`.
    pub proj_scale: [f32; 2],
    /// The projection's x and y offset: `z_axis.x`, `z_axis.y`.
    pub proj_offset: [f32; 2],
    /// A of view z = -B / (depth + A): `clip_from_view.z_axis.z`.
    pub depth_a: f32,
    /// B of view z = -B / (depth + A): `clip_from_view.w_axis.z`.
    pub depth_b: f32,
    /// The depth value of pixels without geometry.
    pub clear_depth: f32,
    /// Sampling radius r, world units.
    pub radius: f32,
    /// Depth bias of the occlusion test, world units.
    pub bias: f32,
    /// Occluder thickness (the fade-out gap), world units.
    pub thickness: f32,
    /// Lower clamp of the bounce distance, world units.
    pub distance_clamp: f32,
    /// The scale of the bounce's sum: with `patch` the patch-area term
    /// r² · bounce / N (A_s / π), with `gather` bounce / N.
    pub bounce_area: f32,
    /// Cube level whose texel solid angle is one direction's share 2π/(16 N)
    /// of the 16 interleaved sets together (see [`environment_lod`]).
    pub environment_lod: f32,
    /// Blur depth tolerance, as a fraction of the view depth.
    pub blur_depth: f32,
    /// Blur normal threshold: the cosine below which a tap gets weight 0.
    pub blur_normal: f32,
    /// Multiplier of the environment's radiance.
    pub environment_intensity: f32,
    /// Multiplier of the point lights' intensities.
    pub light_intensity: f32,
    /// 2^exposure, applied before tonemapping.
    pub exposure_scale: f32,
    /// Farthest view depth of the scene (the depth view's black), > 0.
    pub max_depth: f32,
    /// Samples N per pixel.
    pub samples: u32,
    /// Point lights in the light buffer that are lit.
    pub light_count: u32,
    /// The view composite shows (`VIEW_*` in the shaders, [`View::ALL`] order).
    pub shown_view: u32,
    /// Full-resolution pixels per bounce sample along each axis (1 or 2).
    pub bounce_stride: u32,
    /// 1 when the bounce ran this frame and composite adds `indirect`, else 0.
    pub indirect: u32,
    /// 1 when composite encodes sRGB itself (the display target is not an
    /// sRGB format), else 0.
    pub encode_srgb: u32,
    pub _pad: [u32; 3],
    /// The environment's order-2 SH radiance as a quadratic polynomial in
    /// the view-space direction ([`radiance_polynomial`]), rgb in xyz.
    pub radiance: [[f32; 4]; 10],
    /// Least distance of layer 2 behind layer 1, world units.
    pub layer_separation: f32,
    /// Full-resolution pixels per texel of layer 2's sender along each axis
    /// (1 or 2): the renderer lights layer 2 at the bounce's resolution
    /// (layers/layer2_light.wgsl); an embedding application's sender is
    /// full resolution.
    pub sender2_stride: u32,
    pub _pad_layers: [u32; 2],
    /// The sun taken out of the environment (env/sun.rs): the world
    /// direction towards it, w the cosine of its angular radius.
    pub env_sun_direction: [f32; 4],
    /// Its disc's radiance (rgb, before `environment_intensity`); w is 1
    /// when the sun is out of the environment as a shadowed light (the
    /// lighting pass writes its light, composite adds it to `direct`, the
    /// sky pass draws its disc), 2 when it is out as environment light
    /// (`sun = screen`: the irradiance lookup adds it, the ambient search
    /// shadows it, the sky pass draws its disc), else 0.
    pub env_sun_radiance: [f32; 4],
    /// x: 1 when the `env-shadows` pass ran, so that `direct` and the
    /// guard band's stand-in for it are multiplied by its far-field factor
    /// (shadows/far_field.rs), else 0.
    pub far_field: [u32; 4],
    /// Points tested along each sample direction (1 to 8).
    pub steps: u32,
    /// The bounce's estimator: 0 patch, 1 gather
    /// ([`BounceEstimator`]).
    pub bounce_estimator: u32,
    /// The bounce strength (`bounce`) itself, for estimators that scale
    /// their sum otherwise (`vb`).
    pub bounce_strength: f32,
    /// How far the bounce searches along each direction, world units
    /// (`bounce_reach` × r; at r itself it stops there).
    pub bounce_reach: f32,
    /// The displayed part of the rendered frame (views/mod.rs): its first
    /// and last pixel, inclusive. The whole frame without a guard band.
    pub display_min: [i32; 2],
    pub display_max: [i32; 2],
    /// Halvings of the stretch in which the bounce found each occluder
    /// (`bounce_refine`, occlusion.wgsl refine_sender).
    pub bounce_refine: u32,
    /// 1: a sender the camera does not see is given an estimate of its
    /// radiance (`hidden_senders`, ssdo/indirect.wgsl), 0: it sends nothing.
    pub hidden_senders: u32,
    /// The occluder thickness of the ambient term's search (SSDO's
    /// `direct`, `ssao`, `vb`), world units: `thickness`, or
    /// `env_shadow_thickness` while the far-field factor applies
    /// ([`FrameUniforms::set_far_field`]).
    pub direct_thickness: f32,
    pub _pad_refine: [u32; 1],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
/// `PointLight` of shaders/common.wgsl.
pub struct PointLightGpu {
    /// View-space position, w = 1.
    pub position: [f32; 4],
    /// Radiant intensity per channel (W/sr), w unused.
    pub intensity: [f32; 4],
}

/// Everything a frame's uniforms are computed from.
pub struct FrameInputs<'a> {
    /// World to view space: right-handed, the camera at the origin looking
    /// down -Z, +Y up.
    pub view_from_world: Mat4,
    /// View to clip space: any perspective projection whose clip w is
    /// -z_view (wgpu's [0, 1] depth range), standard or reversed Z, finite
    /// or infinite far plane. The passes rebuild view z from a depth value d
    /// as z = -B / (d + A) with A = `z_axis.z` and B = `w_axis.z` (glam's
    /// columns), which holds for all of these: d = (A z + B) / -z.
    pub clip_from_view: Mat4,
    /// The depth value of pixels without geometry: 0 for reversed Z (what
    /// the renderer uses, [`CLEAR_DEPTH`]), 1 for standard Z.
    pub clear_depth: f32,
    /// Width and height of the rendered frame (the G-buffer), pixels.
    pub width: u32,
    pub height: u32,
    /// Its displayed part; the rest is the guard band.
    pub display: DisplayRect,
    pub settings: &'a Settings,
    pub view: View,
    pub irradiance: &'a IrradianceSh,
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
        let view = f.view_from_world;
        let proj = f.clip_from_view;
        let r = s.radius;
        let n = s.samples as f32;
        FrameUniforms {
            view_from_world: view.to_cols_array_2d(),
            clip_from_view: proj.to_cols_array_2d(),
            world_from_view: view.inverse().to_cols_array_2d(),
            size: [f.width as f32, f.height as f32],
            inv_size: [1.0 / f.width as f32, 1.0 / f.height as f32],
            proj_scale: [proj.x_axis.x, proj.y_axis.y],
            proj_offset: [proj.z_axis.x, proj.z_axis.y],
            depth_a: proj.z_axis.z,
            depth_b: proj.w_axis.z,
            clear_depth: f.clear_depth,
            radius: r,
            bias: s.bias * r,
            thickness: s.thickness * r,
            distance_clamp: s.distance_clamp * r,
            bounce_area: match s.bounce_estimator {
                BounceEstimator::Patch => r * r * s.bounce / n,
                BounceEstimator::Gather => s.bounce / n,
            },
            environment_lod: environment_lod(f.env_face_size, f.env_mip_levels, s.samples),
            blur_depth: s.blur_depth,
            blur_normal: s.blur_normal,
            environment_intensity: s.environment_intensity,
            light_intensity: s.light_intensity,
            exposure_scale: 2f32.powf(s.exposure),
            max_depth: f.max_depth.max(1e-6),
            samples: s.samples,
            light_count: f.light_count,
            shown_view: f.view.index(),
            bounce_stride: s.indirect_resolution.stride(),
            indirect: (s.method.has_bounce() && s.indirect) as u32,
            encode_srgb: f.manual_srgb as u32,
            _pad: [0; 3],
            radiance: radiance_polynomial(f.irradiance, view.inverse()),
            layer_separation: s.layer_separation * r,
            sender2_stride: 1,
            _pad_layers: [0; 2],
            env_sun_direction: [0.0; 4],
            env_sun_radiance: [0.0; 4],
            far_field: [0; 4],
            steps: s.steps,
            bounce_estimator: match s.bounce_estimator {
                BounceEstimator::Patch => 0,
                BounceEstimator::Gather => 1,
            },
            bounce_strength: s.bounce,
            bounce_reach: s.bounce_reach * r,
            display_min: f.display.min_max().0,
            display_max: f.display.min_max().1,
            bounce_refine: s.bounce_refine,
            hidden_senders: u32::from(s.hidden_senders),
            direct_thickness: s.thickness * r,
            _pad_refine: [0; 1],
        }
    }

    /// Whether composite multiplies `direct` by the far-field factor, and
    /// with it the slab of the ambient term's search: `env_shadow_thickness`
    /// where the maps stand for the occluders beyond r, else `thickness`.
    pub fn set_far_field(&mut self, on: bool, s: &Settings) {
        self.far_field[0] = u32::from(on);
        let thickness = if on {
            s.env_shadow_thickness
        } else {
            s.thickness
        };
        self.direct_thickness = thickness * self.radius;
    }
}

/// The environment's order-2 SH radiance as a quadratic polynomial in the
/// VIEW-space direction v, per colour channel:
///
///   L(v) = c0 + c·v + vᵀ Q v
///
/// packed as [c0, cx, cy, cz, Qxx, Qyy, Qzz, 2Qxy, 2Qxz, 2Qyz] (rgb each), so
/// that Σ_i o_i L(v_i) is the dot product of these with the moments
/// [Σo, Σo v, Σo v², Σo (vx vy, vx vz, vy vz)] (`sh_radiance_sum` in
/// common.wgsl). World direction w = R v with R = world_from_view; in world
/// space c = 0.488603 (l3, l1, l2) and Q holds the band-2 terms. The
/// constant c0 takes the −1 of Y20's 3z² − 1, which assumes unit directions:
/// the sample directions are unit vectors in a frame built from the normal,
/// so a slightly denormalised normal (8-bit input) shifts L by well under 1 %.
pub fn radiance_polynomial(irradiance: &IrradianceSh, world_from_view: Mat4) -> [[f32; 4]; 10] {
    let l = irradiance.radiance_coefficients();
    let r = Mat3::from_mat4(world_from_view);
    let mut out = [[0.0; 4]; 10];
    for ch in 0..3 {
        let k: [f32; 9] = std::array::from_fn(|i| l[i][ch]);
        let c0 = 0.282_095 * k[0] - 0.315_392 * k[6];
        let c = Vec3::new(k[3], k[1], k[2]) * 0.488_603;
        let (diag, off) = (0.546_274 * k[8], 0.546_274);
        let q = Mat3::from_cols(
            Vec3::new(diag, off * k[4], off * k[7]),
            Vec3::new(off * k[4], -diag, off * k[5]),
            Vec3::new(off * k[7], off * k[5], 3.0 * 0.315_392 * k[6]),
        );
        // v-space: c·(R v) = (Rᵀc)·v, (Rv)ᵀQ(Rv) = vᵀ(RᵀQR)v.
        let cv = r.transpose() * c;
        let qv = r.transpose() * q * r;
        let terms = [
            c0,
            cv.x,
            cv.y,
            cv.z,
            qv.x_axis.x,
            qv.y_axis.y,
            qv.z_axis.z,
            2.0 * qv.y_axis.x,
            2.0 * qv.z_axis.x,
            2.0 * qv.z_axis.y,
        ];
        for (o, t) in out.iter_mut().zip(terms) {
            o[ch] = t;
        }
    }
    out
}

/// The cube level an occluded direction reads at N samples per pixel: the
/// one whose texel solid angle is about 2π/(16 N), one direction's share of
/// the 16 interleaved sets together, since the blur's 4 x 4 footprint (and
/// temporal accumulation) averages those 16 N directions. Prefiltering to
/// one pixel's 2π/N instead blurs the environment by the 4 x 4 pattern's
/// worth: a sun's glow is smeared over tens of degrees, and occluders
/// towards it take too little of its light. A level-0 texel of an s x s
/// face spans about 4π / (6 s²) and each level quadruples it, so
/// lod = log2(s) + ½ log2(3 / (16 N)).
pub fn environment_lod(face_size: u32, mip_levels: u32, samples: u32) -> f32 {
    let directions = (samples * samples::SETS) as f32;
    let lod = (face_size as f32).log2() + 0.5 * (3.0 / directions).log2();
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

#[cfg(test)]
mod tests {
    use glam::{Quat, Vec3};
    use ssdo_scene::IrradianceSh;

    use super::*;
    use crate::util::layout_test::{assert_same_layout, fields};

    #[test]
    fn frame_uniforms_match_the_wgsl_frame() {
        // Every field but the padding, which WGSL leaves implicit.
        let rust = fields!(FrameUniforms:
            view_from_world, clip_from_view, world_from_view, size, inv_size,
            proj_scale, proj_offset, depth_a, depth_b, clear_depth, radius, bias,
            thickness, distance_clamp, bounce_area, environment_lod, blur_depth,
            blur_normal, environment_intensity, light_intensity, exposure_scale,
            max_depth, samples, light_count, shown_view, bounce_stride, indirect,
            encode_srgb, radiance, layer_separation, sender2_stride, env_sun_direction, env_sun_radiance,
            far_field,
            steps, bounce_estimator, bounce_strength, bounce_reach,
            display_min, display_max, bounce_refine, hidden_senders,
            direct_thickness,
        );
        let source = crate::util::shader_source(&[]);
        assert_same_layout(&source, "Frame", rust, size_of::<FrameUniforms>());
    }

    #[test]
    fn point_lights_match_the_wgsl_point_light() {
        let rust = fields!(PointLightGpu: position, intensity);
        let source = crate::util::shader_source(&[]);
        assert_same_layout(&source, "PointLight", rust, size_of::<PointLightGpu>());
    }

    #[test]
    fn the_view_space_polynomial_is_the_world_space_sh_radiance() {
        let coefficients: [Vec3; 9] = std::array::from_fn(|i| {
            let t = i as f32;
            Vec3::new(1.0 - 0.1 * t, (0.7 * t).sin(), (1.3 * t).cos())
        });
        let sh = IrradianceSh { coefficients };
        let world_from_view = Mat4::from_rotation_translation(
            Quat::from_euler(glam::EulerRot::YXZ, 0.7, -0.4, 0.2),
            Vec3::new(1.0, 2.0, 3.0),
        );
        let mut u = FrameUniforms::zeroed();
        u.radiance = radiance_polynomial(&sh, world_from_view);
        for i in 0..50 {
            let t = i as f32;
            let v = Vec3::new((2.1 * t).sin(), (3.7 * t).cos(), (0.9 * t).sin() - 0.3).normalize();
            let want = sh.radiance(world_from_view.transform_vector3(v));
            let got = crate::ssdo::cpu::sh_radiance(&u, v);
            assert!(
                (got - want).abs().max_element() < 1e-4,
                "{v}: {got} vs {want}"
            );
        }
    }
}
