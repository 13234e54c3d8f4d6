//! A CPU port of method `vb`, line for line the maths of vb.wgsl, on a
//! read-back G-buffer ([`CpuGBuffer`], one layer or the two of
//! `layers = 2`) with the same frame uniforms and sample sets. The tests
//! hold the shaders to it.

use std::f32::consts::PI;

use glam::{IVec2, Vec2, Vec3, Vec4};

use super::slices_and_steps;
use crate::shadows::far_bounce;
use crate::ssdo::cpu::{CpuGBuffer, screen_sun_light};
use crate::uniforms::FrameUniforms;
use crate::views::DisplayRect;

const SECTORS: f32 = 32.0;
const SECTOR_ANGLE: f32 = PI / 32.0;
/// `VB_FAR_GROUPS` of vb.wgsl.
const FAR_GROUPS: u32 = 4;

/// One texel of the bounce, with what bounds it.
#[derive(Debug, Clone, Copy, Default)]
pub struct BounceTexel {
    /// `indirect-raw` (before albedo).
    pub radiance: Vec3,
    /// The cosine-weighted share of the hemisphere the march found
    /// occluded, and with the far-field bounce the share of the open
    /// sectors whose map sent light.
    pub occluded: f32,
    /// The largest channel of any sender radiance the march or the maps
    /// gave.
    pub brightest_sender: f32,
}

struct Frame<'a> {
    u: &'a FrameUniforms,
    g: &'a CpuGBuffer,
    samples: &'a [Vec4],
}

/// `VbReceiver` of vb.wgsl.
struct Receiver {
    pixel: IVec2,
    pos: Vec3,
    n: Vec3,
    v: Vec3,
    first: usize,
}

/// `VbSlice` of vb.wgsl.
struct Slice {
    v: Vec3,
    d: Vec3,
    reach_px: Vec2,
    gamma: f32,
    np_len: f32,
}

/// `VbStep` of vb.wgsl.
struct Step {
    bits: u32,
    bits2: u32,
    pixel: IVec2,
    q: Vec3,
    q2: Vec3,
}

fn range_bits(lo: u32, hi: u32) -> u32 {
    if hi <= lo {
        return 0;
    }
    let width = hi - lo;
    let ones = if width >= 32 {
        u32::MAX
    } else {
        (1u32 << width) - 1
    };
    ones << lo
}

impl Slice {
    fn hemisphere_weight(&self) -> f32 {
        self.np_len * (self.gamma.cos() + self.gamma * self.gamma.sin())
    }
    fn sector_coord(&self, delta: Vec3) -> f32 {
        let mut rel = delta.dot(self.d).atan2(delta.dot(self.v)) - self.gamma;
        if rel > PI {
            rel -= 2.0 * PI;
        }
        if rel < -PI {
            rel += 2.0 * PI;
        }
        (rel / PI + 0.5).clamp(0.0, 1.0)
    }
    /// Weight and direction of sector k.
    fn sector(&self, k: u32) -> (f32, Vec3) {
        let alpha = (k as f32 + 0.5) * SECTOR_ANGLE;
        let c = (self.gamma + alpha).cos();
        let s = (self.gamma + alpha).sin();
        (
            self.np_len * c.abs() * alpha.sin() * SECTOR_ANGLE,
            s * self.v - c * self.d,
        )
    }
    fn bits_weight(&self, bits: u32) -> f32 {
        set_bits(bits).map(|k| self.sector(k).0).sum()
    }
}

/// The indices of the set bits, lowest first.
fn set_bits(bits: u32) -> impl Iterator<Item = u32> {
    (0..32).filter(move |k| bits & (1 << k) != 0)
}

impl Frame<'_> {
    fn has_geometry(&self, d: f32) -> bool {
        d != self.u.clear_depth
    }
    fn view_position(&self, p: IVec2, d: f32) -> Vec3 {
        let z = -self.u.depth_b / (d + self.u.depth_a);
        let inv = Vec2::from(self.u.inv_size);
        let ndc = Vec2::new(
            (p.x as f32 + 0.5) * inv.x * 2.0 - 1.0,
            1.0 - (p.y as f32 + 0.5) * inv.y * 2.0,
        );
        let xy = (ndc * -z - Vec2::from(self.u.proj_offset) * z) / Vec2::from(self.u.proj_scale);
        xy.extend(z)
    }
    fn receiver(&self, p: IVec2, set_pixel: IVec2) -> Option<Receiver> {
        let i = index(self.g, p);
        let depth = self.g.depth[i];
        if !self.has_geometry(depth) {
            return None;
        }
        let pos = self.view_position(p, depth);
        let set = ((set_pixel.x & 3) + 4 * (set_pixel.y & 3)) as usize;
        Some(Receiver {
            pixel: p,
            pos,
            n: self.g.normal[i],
            v: (-pos).normalize(),
            first: set * self.u.samples as usize,
        })
    }
    fn slice(&self, r: &Receiver, phi: f32) -> Slice {
        let d3 = Vec3::new(phi.cos(), phi.sin(), 0.0);
        let d = (d3 - r.v * d3.dot(r.v)).normalize();
        let nv = r.n.dot(r.v);
        let nd = r.n.dot(d);
        let scale = Vec2::from(self.u.proj_scale);
        let size = Vec2::from(self.u.size);
        Slice {
            v: r.v,
            d,
            reach_px: Vec2::new(d3.x * scale.x * size.x, -d3.y * scale.y * size.y)
                * (0.5 * self.u.radius / -r.pos.z),
            gamma: nd.atan2(nv).clamp(-0.5 * PI, 0.5 * PI),
            np_len: Vec2::new(nv, nd).length(),
        }
    }
    fn slice_angle(&self, r: &Receiver, j: u32, slices: u32) -> f32 {
        let smp = self.samples[r.first];
        let turn = (smp.y.atan2(smp.x) / (2.0 * PI) + 1.0).fract();
        (j as f32 + turn) * PI / slices as f32
    }
    fn step_offset(&self, r: &Receiver, s: &Slice, j: u32, k: u32, steps: u32, sign: f32) -> Vec2 {
        let lambda = self.samples[r.first + j as usize].w;
        let t = (k as f32 + lambda * lambda * lambda) / steps as f32;
        let off = s.reach_px * (sign * t * t);
        off * (1.0 / off.length().max(1e-6)).max(1.0)
    }
    fn interval_bits(&self, s: &Slice, r: &Receiver, front: Vec3, back: Vec3) -> u32 {
        let df = front - r.pos;
        if df.dot(df) > self.u.radius * self.u.radius || r.n.dot(df) <= self.u.bias {
            return 0;
        }
        let xf = s.sector_coord(df);
        let xb = s.sector_coord(back - r.pos);
        let lo = (xf.min(xb) * SECTORS).round() as u32;
        let hi = (xf.max(xb) * SECTORS).round() as u32;
        range_bits(lo, hi)
    }
    fn step(&self, s: &Slice, r: &Receiver, offset: Vec2) -> Step {
        let none = Step {
            bits: 0,
            bits2: 0,
            pixel: IVec2::ZERO,
            q: Vec3::ZERO,
            q2: Vec3::ZERO,
        };
        let at = (r.pixel.as_vec2() + Vec2::splat(0.5) + offset).floor();
        let max_pixel = IVec2::new(self.g.width as i32 - 1, self.g.height as i32 - 1);
        let pixel = at
            .clamp(Vec2::splat(-1.0), Vec2::from(self.u.size))
            .as_ivec2();
        if pixel.cmplt(IVec2::ZERO).any() || pixel.cmpgt(max_pixel).any() {
            return none;
        }
        let i = index(self.g, pixel);
        let depth = self.g.depth[i];
        let thickness = self.u.direct_thickness;
        let q = self.view_position(pixel, depth);
        let mut back = q + q.normalize() * thickness;
        let mut st = Step { pixel, q, ..none };
        if let Some(l) = &self.g.layers {
            if self.has_geometry(l.back_depth[i]) {
                back = self.view_position(pixel, l.back_depth[i]);
            }
            if self.has_geometry(l.depth2[i]) {
                let q2 = self.view_position(pixel, l.depth2[i]);
                st.q2 = q2;
                st.bits2 = self.interval_bits(s, r, q2, q2 + q2.normalize() * thickness);
            }
        }
        if self.has_geometry(depth) {
            st.bits = self.interval_bits(s, r, q, back);
        }
        st
    }
    /// Every step of the receiver's march, slice by slice: `visit(slice,
    /// Some(step))` in the shader's order, then `visit(slice, None)` at the
    /// end of each slice.
    fn march(&self, r: &Receiver, mut visit: impl FnMut(&Slice, Option<&Step>)) {
        let (slices, steps) = slices_and_steps(self.u.samples);
        for j in 0..slices {
            let s = self.slice(r, self.slice_angle(r, j, slices));
            for sign in [1.0, -1.0] {
                for k in 0..steps {
                    let st = self.step(&s, r, self.step_offset(r, &s, j, k, steps, sign));
                    visit(&s, Some(&st));
                }
            }
            visit(&s, None);
        }
    }
}

/// What `vb`'s `direct` pass writes (before albedo): the light its occluded
/// sectors take, max(Σ L_in(ω_k) w_k, 0) / Σ W · intensity, `environment`
/// giving the unscaled radiance towards a view-space direction; 0 where no
/// surface is. The blur takes it from E(n)/π, clamping after filtering.
pub fn direct_occluded(
    g: &CpuGBuffer,
    u: &FrameUniforms,
    samples: &[Vec4],
    environment: impl Fn(Vec3) -> Vec3,
) -> Vec<Vec3> {
    let f = Frame { u, g, samples };
    pixels(g.display)
        .map(|p| {
            let Some(r) = f.receiver(p, p) else {
                return Vec3::ZERO;
            };
            let mut total = 0.0;
            let mut occluded_weight = 0.0;
            let mut taken = Vec3::ZERO;
            let mut mask = 0u32;
            f.march(&r, |s, step| match step {
                Some(st) => mask |= st.bits | st.bits2,
                None => {
                    total += s.hemisphere_weight();
                    for k in set_bits(mask) {
                        let (w, dir) = s.sector(k);
                        occluded_weight += w;
                        taken += environment(dir) * w;
                    }
                    mask = 0;
                }
            });
            let sun = screen_sun_light(u, r.n) * occluded_weight;
            (taken.max(Vec3::ZERO) + sun) * (u.environment_intensity / total.max(1e-20))
        })
        .collect()
}

/// `indirect-raw` of `vb` (before albedo), over the displayed pixels, laid
/// out as the displayed part of the target holds it (at half resolution
/// texel t of the top-left quarter is displayed pixel 2t's, as in
/// `ssdo::cpu::indirect_raw`), with each texel's occluded share and
/// brightest sender; `direct_raw` likewise covers the displayed pixels.
pub fn bounce_raw(g: &CpuGBuffer, u: &FrameUniforms, samples: &[Vec4]) -> Vec<BounceTexel> {
    let f = Frame { u, g, samples };
    let stride = u.bounce_stride as i32;
    let d = g.display;
    let area = (IVec2::new(d.width as i32, d.height as i32) + stride - 1) / stride;
    let corner = IVec2::new(d.x as i32, d.y as i32) / stride;
    let strength = u.bounce_strength;
    pixels(DisplayRect::whole(d.width, d.height))
        .map(|t| {
            if t.cmpge(area).any() {
                return BounceTexel::default();
            }
            let t = t + corner;
            let Some(r) = f.receiver(t * stride, t) else {
                return BounceTexel::default();
            };
            let (mut total, mut occluded) = (0.0, 0.0);
            let mut sum = Vec3::ZERO;
            let mut brightest = 0.0f32;
            let mut mask = 0u32;
            let facing = |n_s: Vec3, l_s: Vec3, q: Vec3| {
                if n_s.dot(r.pos - q) > 0.0 {
                    l_s
                } else {
                    Vec3::ZERO
                }
            };
            let mut slice = 0u32;
            let world_from_view = glam::Mat4::from_cols_array_2d(&u.world_from_view);
            let world_pos = world_from_view.transform_point3(r.pos);
            let world_n = world_from_view.transform_vector3(r.n);
            f.march(&r, |s, step| {
                let Some(st) = step else {
                    total += s.hemisphere_weight();
                    occluded += s.bits_weight(mask);
                    // The open sectors take the far-field bounce's light,
                    // a lookup per group of them along a drawn sector
                    // (vb_far_light).
                    if let Some(m) = &g.far_bounce {
                        let width = 32 / FAR_GROUPS;
                        for group in 0..FAR_GROUPS {
                            let bits = !mask & range_bits(group * width, (group + 1) * width);
                            if bits == 0 {
                                continue;
                            }
                            let weight = s.bits_weight(bits);
                            let draw = (slice * FAR_GROUPS + group) % u.samples;
                            let lambda = f.samples[r.first + draw as usize].w;
                            let drawn = lambda * lambda * lambda * weight;
                            let mut below = 0.0;
                            let mut k = bits.trailing_zeros();
                            for bit in set_bits(bits) {
                                k = bit;
                                below += s.sector(bit).0;
                                if below > drawn {
                                    break;
                                }
                            }
                            let w = world_from_view.transform_vector3(s.sector(k).1);
                            let far =
                                far_bounce::far_bounce_light(m, world_pos, world_n, w, u.radius)
                                    .unwrap_or(Vec3::ZERO);
                            sum += far * weight;
                            if far.max_element() > 0.0 {
                                occluded += weight;
                                brightest = brightest.max(far.max_element());
                            }
                        }
                    }
                    slice += 1;
                    mask = 0;
                    return;
                };
                {
                    let i = index(g, st.pixel);
                    let new1 = st.bits & !mask;
                    mask |= st.bits;
                    let l_s = g.light_diffuse[i] + g.direct[i];
                    if new1 != 0 {
                        brightest = brightest.max(l_s.max_element());
                    }
                    sum += facing(g.normal[i], l_s, st.q) * s.bits_weight(new1);
                    if let Some(l) = &g.layers {
                        let new2 = st.bits2 & !mask;
                        mask |= st.bits2;
                        if new2 != 0 {
                            brightest = brightest.max(l.radiance2[i].max_element());
                        }
                        sum += facing(l.normal2[i], l.radiance2[i], st.q2) * s.bits_weight(new2);
                    }
                }
            });
            let total = f32::max(total, 1e-20);
            BounceTexel {
                radiance: sum * (strength / total),
                occluded: occluded / total,
                brightest_sender: brightest,
            }
        })
        .collect()
}

/// The pixels of `r`, row by row.
fn pixels(r: DisplayRect) -> impl Iterator<Item = IVec2> {
    let (x0, y0) = (r.x as i32, r.y as i32);
    (y0..y0 + r.height as i32)
        .flat_map(move |y| (x0..x0 + r.width as i32).map(move |x| IVec2::new(x, y)))
}

fn index(g: &CpuGBuffer, p: IVec2) -> usize {
    p.y as usize * g.width as usize + p.x as usize
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn range_bits_cover_lo_to_hi() {
        assert_eq!(range_bits(0, 32), u32::MAX);
        assert_eq!(range_bits(3, 3), 0);
        assert_eq!(range_bits(5, 3), 0);
        assert_eq!(range_bits(1, 3), 0b110);
        assert_eq!(range_bits(31, 32), 1 << 31);
    }

    #[test]
    fn sector_weights_sum_to_the_hemisphere_and_follow_the_cosine() {
        // For any γ the midpoint weights add up to the closed form, and a
        // slice's sectors weigh |sin θ| cos(θ − γ): equal halves about the
        // normal when γ = 0.
        for gamma in [-1.2f32, -0.5, 0.0, 0.3, 1.0, 1.5] {
            let s = Slice {
                v: Vec3::Z,
                d: Vec3::X,
                reach_px: Vec2::ZERO,
                gamma,
                np_len: 0.8,
            };
            let sum = s.bits_weight(u32::MAX);
            let exact = s.hemisphere_weight();
            assert!(
                (sum / exact - 1.0).abs() < 2e-3,
                "γ {gamma}: {sum} vs {exact}"
            );
            // Each sector's direction lies in the slice, at θ_k from V.
            let (_, dir) = s.sector(16);
            assert!((dir.length() - 1.0).abs() < 1e-5 && dir.y.abs() < 1e-6);
        }
        let s = Slice {
            v: Vec3::Z,
            d: Vec3::X,
            reach_px: Vec2::ZERO,
            gamma: 0.0,
            np_len: 1.0,
        };
        // γ = 0: the lower 16 sectors are half the hemisphere.
        let low = s.bits_weight(0x0000_ffff);
        assert!((low / s.bits_weight(u32::MAX) - 0.5).abs() < 1e-6);
        // A direction at θ from V lands at (θ − γ)/π + 1/2 of the hemisphere.
        let x = s.sector_coord(Vec3::new(1.0, 0.0, 1.0));
        assert!((x - 0.75).abs() < 1e-6, "{x}");
    }
}
