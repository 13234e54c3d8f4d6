//! A CPU port of the SSDO direct and indirect estimators, line for line the
//! maths of direct.wgsl, indirect.wgsl (both bounce estimators) and the
//! occluder search they share (occlusion.wgsl, its steps along each
//! direction included), run on a read-back G-buffer with
//! the same frame uniforms and sample sets, with one depth layer or (given
//! [`CpuLayers`]) the two of `layers = 2`, and with the extra views
//! ([`CpuView`]) the combination of every view's verdict. The tests hold the shaders to it;
//! it is also the readable reference for embedding the method elsewhere.

use std::sync::Arc;

use glam::{IVec2, Mat3, Vec2, Vec3, Vec4};

use crate::env::irradiance::IrradianceMap;
use crate::shadows::far_bounce::{self, CpuFarBounce};
use crate::uniforms::FrameUniforms;
use crate::views::DisplayRect;
use crate::views::extra::ExtraViewGpu;

/// A read-back G-buffer plus the bounce inputs, row-major, row 0 at the top,
/// over the rendered frame: the displayed frame and its guard band.
#[derive(Clone)]
pub struct CpuGBuffer {
    /// The rendered frame's size (of every image here).
    pub width: u32,
    pub height: u32,
    /// Its displayed part, the pixels the estimators shade (the whole
    /// frame without a guard band).
    pub display: DisplayRect,
    pub depth: Vec<f32>,
    pub normal: Vec<Vec3>,
    /// Diffuse point-light radiance (for the bounce).
    pub light_diffuse: Vec<Vec3>,
    /// Blurred direct light with albedo (for the bounce).
    pub direct: Vec<Vec3>,
    /// Linear albedo (the bounce's senders the camera does not see).
    pub albedo: Vec<Vec3>,
    /// The layers behind layer 1: with them the search is the `layers = 2`
    /// one.
    pub layers: Option<CpuLayers>,
    /// The extra views the search consults (none: view 0 alone).
    pub views: Vec<CpuView>,
    /// The environment's irradiance map (E(n) of the unoccluded light).
    pub irradiance_map: Arc<IrradianceMap>,
    /// The far-field bounce's maps (`far_bounce`), when on.
    pub far_bounce: Option<CpuFarBounce>,
}

/// One extra view read back (views/extra.rs): its uniforms and its layer of
/// the views' depth, normal (main view space) and radiance, row-major.
#[derive(Clone)]
pub struct CpuView {
    pub uniforms: ExtraViewGpu,
    pub width: u32,
    pub height: u32,
    pub depth: Vec<f32>,
    pub normal: Vec<Vec3>,
    pub radiance: Vec<Vec3>,
}

/// `ViewSurface` of occlusion.wgsl: S as an extra view sees it.
struct ViewSurface {
    s: Vec3,
    index: usize,
    contains: bool,
    seen: bool,
    q: Vec3,
}

impl CpuView {
    fn m(a: &[[f32; 4]; 4]) -> glam::Mat4 {
        glam::Mat4::from_cols_array_2d(a)
    }
    /// S (main view space) to this view's space.
    fn to_view(&self, s: Vec3) -> Vec3 {
        Self::m(&self.uniforms.view_from_main).transform_point3(s)
    }
    /// A point of this view's space to the main view's.
    fn to_main(&self, q: Vec3) -> Vec3 {
        Self::m(&self.uniforms.main_from_view).transform_point3(q)
    }
    /// `extra_surface` of occlusion.wgsl.
    fn surface(&self, s_main: Vec3) -> ViewSurface {
        let u = &self.uniforms;
        let s = self.to_view(s_main);
        let in_front = s.z < 0.0;
        let w = if in_front { -s.z } else { 1.0 };
        let ndc = (Vec2::from(u.proj_scale) * s.truncate() + Vec2::from(u.proj_offset) * s.z) / w;
        let size = Vec2::from(u.size);
        let at = Vec2::new((ndc.x * 0.5 + 0.5) * size.x, (0.5 - ndc.y * 0.5) * size.y).floor();
        let max_pixel = IVec2::new(self.width as i32 - 1, self.height as i32 - 1);
        let q_pixel = at.clamp(Vec2::splat(-1.0), size).as_ivec2();
        let contains =
            in_front && q_pixel.cmpge(IVec2::ZERO).all() && q_pixel.cmple(max_pixel).all();
        let pixel = q_pixel.clamp(IVec2::ZERO, max_pixel);
        let index = pixel.y as usize * self.width as usize + pixel.x as usize;
        let depth = self.depth[index];
        let z = -u.depth_b / (depth + u.depth_a);
        let inv = Vec2::from(u.inv_size);
        let pndc = Vec2::new(
            (pixel.x as f32 + 0.5) * inv.x * 2.0 - 1.0,
            1.0 - (pixel.y as f32 + 0.5) * inv.y * 2.0,
        );
        let q = ((pndc * -z - Vec2::from(u.proj_offset) * z) / Vec2::from(u.proj_scale)).extend(z);
        ViewSurface {
            s,
            index,
            contains,
            seen: contains && depth != u.clear_depth,
            q,
        }
    }
}

/// A view's verdict on S (`Vote` of occlusion.wgsl).
#[derive(Clone, Copy)]
struct Vote {
    contains: bool,
    behind: f32,
    weight: f32,
}

/// The read-back layer targets ([`crate::targets::LayerTargets`]).
#[derive(Clone)]
pub struct CpuLayers {
    /// Depth-buffer value of the back face closing layer 1's object.
    pub back_depth: Vec<f32>,
    /// Depth-buffer value of layer 2.
    pub depth2: Vec<f32>,
    /// Layer 1's normal as `normal_code` (common.wgsl) holds it, where a
    /// back face was found.
    pub normal_code: Vec<f32>,
    pub normal2: Vec<Vec3>,
    /// Layer 2's outgoing diffuse radiance.
    pub radiance2: Vec<Vec3>,
}

/// The frame constants the estimators use, from the same uniforms the GPU
/// gets, and the G-buffer the occluder search reads (view 0's depth).
struct Frame<'a> {
    u: &'a FrameUniforms,
    g: &'a CpuGBuffer,
    samples: &'a [Vec4],
}

/// What `find_occluder` in occlusion.wgsl finds along one sample direction.
#[derive(Clone, Copy)]
struct Occluder {
    weight: f32,
    /// The occluding pixel of view 0 (where `weight` > 0).
    pixel: IVec2,
    /// Its surface point Q, view space.
    point: Vec3,
    /// Q lies on layer 2.
    layer2: bool,
    /// The views that found S behind a surface: bit 0 view 0, bit k + 1
    /// extra view k.
    votes: u32,
    /// The sample point S, main view space.
    sample: Vec3,
    /// The previous point's distance from P (0: P itself): S was found in
    /// the stretch between it and S.
    prev_reach: f32,
    /// View 0's solid at S's pixel: layer 1's front and back view z
    /// (`NO_BACK` where none closes it), for the next point's straddle test.
    interval: (f32, f32),
    /// The plane of layer 1's face at S's pixel where a back face closes
    /// it, its normal n and n · Q (zero where none), the next point's
    /// witness for the plane-crossing test.
    plane: Vec4,
}

/// `NO_BACK` of occlusion.wgsl: nothing lies behind it.
const NO_BACK: f32 = -3.0e38;

/// The previous point along a direction, as the straddle and
/// plane-crossing tests read it (`prev_reach`, `prev_interval` and
/// `prev_plane` of occlusion.wgsl's `find_occluder`).
struct Previous {
    /// Its distance from P (0: P itself).
    reach: f32,
    /// What its pixel showed: layer 1's interval and plane.
    interval: (f32, f32),
    plane: Vec4,
}

impl Previous {
    /// P itself, before the first point: nothing there hides it.
    fn receiver(r: &Receiver) -> Self {
        Previous {
            reach: 0.0,
            interval: (r.pos.z, NO_BACK),
            plane: Vec4::ZERO,
        }
    }
}

impl Frame<'_> {
    fn has_geometry(&self, d: f32) -> bool {
        d != self.u.clear_depth
    }
    fn view_z(&self, d: f32) -> f32 {
        -self.u.depth_b / (d + self.u.depth_a)
    }
    fn view_position(&self, p: IVec2, d: f32) -> Vec3 {
        let z = self.view_z(d);
        let inv = Vec2::from(self.u.inv_size);
        let ndc = Vec2::new(
            (p.x as f32 + 0.5) * inv.x * 2.0 - 1.0,
            1.0 - (p.y as f32 + 0.5) * inv.y * 2.0,
        );
        let xy = (ndc * -z - Vec2::from(self.u.proj_offset) * z) / Vec2::from(self.u.proj_scale);
        xy.extend(z)
    }
    /// The pixel holding `s`, or None off screen.
    fn project_to_pixel(&self, s: Vec3) -> Option<IVec2> {
        let ndc = (Vec2::from(self.u.proj_scale) * s.truncate()
            + Vec2::from(self.u.proj_offset) * s.z)
            / -s.z;
        let size = Vec2::from(self.u.size);
        let q = Vec2::new((ndc.x * 0.5 + 0.5) * size.x, (0.5 - ndc.y * 0.5) * size.y)
            .floor()
            .as_ivec2();
        let max_pixel = IVec2::new(self.g.width as i32 - 1, self.g.height as i32 - 1);
        (q.cmpge(IVec2::ZERO).all() && q.cmple(max_pixel).all()).then_some(q)
    }
    fn inv_bias(&self) -> f32 {
        1.0 / self.u.bias.max(1e-20)
    }
    /// Behind Q and Q above P's tangent plane, before the far-side fade.
    fn occlusion_weight(&self, p: Vec3, n: Vec3, s: Vec3, q: Vec3) -> f32 {
        let bias = self.u.bias;
        let gap = q.z - s.z;
        let height = n.dot(q - p);
        let behind = ((gap - bias) * self.inv_bias()).clamp(0.0, 1.0);
        let above = ((height - bias) * self.inv_bias()).clamp(0.0, 1.0);
        behind * above
    }
    /// `thickness_fade`: the far side of a solid of unknown depth.
    fn thickness_fade(&self, gap: f32) -> f32 {
        (2.0 - gap / self.u.thickness).clamp(0.0, 1.0)
    }
    /// `interval_fade`: the far side of a solid `depth` deep.
    fn interval_fade(&self, gap: f32, depth: f32) -> f32 {
        ((depth - gap) * self.inv_bias() + 1.0).clamp(0.0, 1.0)
    }
    /// The ramp of `occlusion_weight` along the view axis: 0 where S lies
    /// in front of the surface (`gap` ≤ bias), 1 from twice the bias.
    fn behind(&self, gap: f32) -> f32 {
        ((gap - self.u.bias) * self.inv_bias()).clamp(0.0, 1.0)
    }
    /// `extra_vote` of occlusion.wgsl.
    fn extra_vote(&self, v: &CpuView, p: Vec3, n: Vec3, s: Vec3) -> Vote {
        let vs = v.surface(s);
        let gap = vs.q.z - vs.s.z;
        let q_main = v.to_main(vs.q);
        let height = n.dot(q_main - p);
        let behind = if vs.seen { self.behind(gap) } else { 0.0 };
        let above = ((height - self.u.bias) * self.inv_bias()).clamp(0.0, 1.0);
        Vote {
            contains: vs.contains,
            behind,
            weight: behind * above * self.thickness_fade(gap),
        }
    }
    /// `find_occluder` of occlusion.wgsl: view 0's test of the sample
    /// p + dir · reach, then the extra views' (`combine_views`): the least
    /// `behind` of the views that contain S times their largest weight, or
    /// view 0's weight where no extra view contains S.
    fn find_occluder(
        &self,
        p: Vec3,
        n: Vec3,
        dir: Vec3,
        reach: f32,
        previous: &Previous,
    ) -> Occluder {
        let s = p + dir * reach;
        let prev = p + dir * previous.reach;
        let (mut found, view0) = self.view0(p, n, s, prev, previous);
        let mut open = if view0.contains { view0.behind } else { 1.0 };
        let mut weight = if view0.contains { view0.weight } else { 0.0 };
        let mut votes = u32::from(view0.contains && view0.weight > 0.0);
        let mut seen = false;
        for (k, v) in self.g.views.iter().enumerate() {
            let e = self.extra_vote(v, p, n, s);
            if e.contains {
                open = open.min(e.behind);
                weight = weight.max(e.weight);
                seen = true;
                if e.weight > 0.0 {
                    votes |= 2 << k;
                }
            }
        }
        found.weight = if seen { open * weight } else { view0.weight };
        found.votes = votes;
        found.sample = s;
        found.prev_reach = previous.reach;
        found
    }
    /// View 0's test of sample `s` of the receiver at p (normal n) against
    /// the surfaces seen at its pixel: layer 1 and its constant thickness,
    /// or, with the layers, the solid intervals of layer 1 (to its back
    /// face) and layer 2, and the straddle and plane-crossing tests of the
    /// previous point `prev` along the direction (its pixel's solid and
    /// plane in `previous`); and view 0's vote.
    fn view0(
        &self,
        p: Vec3,
        n: Vec3,
        s: Vec3,
        prev: Vec3,
        previous: &Previous,
    ) -> (Occluder, Vote) {
        let (prev_z, prev_interval, prev_plane) = (prev.z, previous.interval, previous.plane);
        let none = Occluder {
            weight: 0.0,
            pixel: IVec2::splat(-1),
            point: Vec3::ZERO,
            layer2: false,
            votes: 0,
            sample: s,
            prev_reach: 0.0,
            interval: (0.0, NO_BACK),
            plane: Vec4::ZERO,
        };
        let outside = Vote {
            contains: false,
            behind: 0.0,
            weight: 0.0,
        };
        if s.z >= 0.0 {
            return (none, outside);
        }
        let Some(pixel) = self.project_to_pixel(s) else {
            return (none, outside);
        };
        let i = index(self.g, pixel);
        let depth = self.g.depth[i];
        let point = self.view_position(pixel, depth);
        let gap = point.z - s.z;
        let seen = self.has_geometry(depth);
        let mut straddle = 0.0;
        let mut interval = (point.z, NO_BACK);
        let mut plane = Vec4::ZERO;
        let w1 = if seen {
            let fade = match &self.g.layers {
                Some(l) if self.has_geometry(l.back_depth[i]) => {
                    let back_z = self.view_z(l.back_depth[i]);
                    interval.1 = back_z;
                    let n_q = decode_normal(l.normal_code[i]);
                    plane = n_q.extend(n_q.dot(point));
                    let inside = self.interval_fade(gap, point.z - back_z);
                    let crosses = n_q.dot(p - point) > self.u.bias;
                    inside.max(if crosses {
                        self.thickness_fade(gap)
                    } else {
                        0.0
                    })
                }
                _ => self.thickness_fade(gap),
            };
            if self.g.layers.is_some() {
                // The straddle test, at S's pixel and at the previous point's.
                let here = if interval.1 > NO_BACK {
                    self.behind(interval.1 - prev_z) * (1.0 - self.behind(gap))
                } else {
                    0.0
                };
                let there =
                    self.behind(prev_interval.1 - prev_z) * self.behind(s.z - prev_interval.0);
                // The plane-crossing test: S in front of the plane of Q's
                // face, the previous point behind the back face's plane,
                // and the previous point's pixel saw the same plane.
                let plane_crossing = if interval.1 > NO_BACK {
                    let n_q = plane.truncate();
                    let slab = n_q.dot(point) * (1.0 - interval.1 / point.z);
                    let witness = if prev_plane.truncate().dot(n_q) > 0.99 {
                        1.0 - self.behind((prev_plane.truncate().dot(point) - prev_plane.w).abs())
                    } else {
                        0.0
                    };
                    self.behind(n_q.dot(s - point))
                        * self.behind(-n_q.dot(prev - point) - slab)
                        * witness
                } else {
                    0.0
                };
                let above = ((n.dot(point - p) - self.u.bias) * self.inv_bias()).clamp(0.0, 1.0);
                straddle = here.max(there).max(plane_crossing) * above;
            }
            (self.occlusion_weight(p, n, s, point) * fade).max(straddle)
        } else {
            0.0
        };
        let layer1 = Occluder {
            weight: w1,
            pixel,
            point,
            interval,
            plane,
            ..none
        };
        // S in front of layer 1 proves it open.
        let behind = if seen {
            self.behind(gap).max(straddle)
        } else {
            0.0
        };
        let votes = |w: f32| Vote {
            contains: true,
            behind,
            weight: w,
        };
        let Some(l) = &self.g.layers else {
            return (layer1, votes(w1));
        };
        if w1 > 0.0 || !self.has_geometry(l.depth2[i]) {
            return (layer1, votes(w1));
        }
        let q2 = self.view_position(pixel, l.depth2[i]);
        let w2 = self.occlusion_weight(p, n, s, q2) * self.thickness_fade(q2.z - s.z);
        if w2 > 0.0 {
            let on2 = Occluder {
                weight: w2,
                pixel,
                point: q2,
                layer2: true,
                interval,
                plane,
                ..none
            };
            (on2, votes(w2))
        } else {
            (layer1, votes(w1))
        }
    }
    fn set(&self, p: IVec2) -> usize {
        ((p.x & 3) + 4 * (p.y & 3)) as usize
    }
    fn n(&self) -> usize {
        self.u.samples as usize
    }
    /// `load_receiver` of occlusion.wgsl: the surface at pixel `p` with the
    /// sample set of `set_pixel`, or `None` over an empty pixel.
    fn receiver(&self, p: IVec2, set_pixel: IVec2) -> Option<Receiver> {
        let i = index(self.g, p);
        let depth = self.g.depth[i];
        if !self.has_geometry(depth) {
            return None;
        }
        let n = self.g.normal[i];
        Some(Receiver {
            pos: self.view_position(p, depth),
            n,
            basis: tangent_frame(n),
            first: self.set(set_pixel) * self.n(),
        })
    }
    /// `receiver_sample` for every sample of the receiver's set: the
    /// view-space direction ω_i and the reach λ_i.
    fn sample_rays<'r>(&'r self, r: &'r Receiver) -> impl Iterator<Item = (Vec3, f32)> + 'r {
        self.samples[r.first..r.first + self.n()]
            .iter()
            .map(|smp| (r.basis * smp.truncate(), smp.w * self.u.radius))
    }
    /// `screen_sun_occluded` of occlusion.wgsl: with `sun = screen`, the
    /// sun's light that occluders take, along the set's direction of the
    /// disc (`screen_sun_ray`, a Vogel spiral over the 16 sets).
    fn screen_sun_occluded(&self, r: &Receiver) -> Vec3 {
        let light = screen_sun_light(self.u, r.n);
        if light == Vec3::ZERO {
            return Vec3::ZERO;
        }
        let l = sun_direction_view(self.u);
        let k = (r.first / self.n()) as f32;
        let cos_radius = self.u.env_sun_direction[3];
        let spread = ((k + 0.5) / 16.0).sqrt() * (1.0 - cos_radius * cos_radius).max(0.0).sqrt();
        let angle = k * 2.399_963_2;
        let around = tangent_frame(l);
        let dir =
            (l + spread * (angle.cos() * around.x_axis + angle.sin() * around.y_axis)).normalize();
        if r.n.dot(dir) <= 0.0 {
            return Vec3::ZERO;
        }
        light
            * self
                .search(r, dir, self.samples[r.first].w * self.u.radius)
                .weight
    }
    /// `search` of occlusion.wgsl: the nearest occluding one of `steps`
    /// points along the direction: λ_i alone with one step; with k > 1,
    /// point j < k − 1 at (λ_i + j r) / k and the last at r.
    fn search(&self, r: &Receiver, dir: Vec3, reach: f32) -> Occluder {
        let steps = self.u.steps;
        let inv_steps = 1.0 / steps as f32;
        let mut prev = reach * inv_steps;
        // P is the surface seen at its own pixel: nothing there hides it.
        let mut found = self.find_occluder(r.pos, r.n, dir, prev, &Previous::receiver(r));
        let mut j = 1;
        while j < steps && found.weight <= 0.0 {
            let at = if j + 1 == steps {
                self.u.radius
            } else {
                (reach + j as f32 * self.u.radius) * inv_steps
            };
            let previous = Previous {
                reach: prev,
                interval: found.interval,
                plane: found.plane,
            };
            found = self.find_occluder(r.pos, r.n, dir, at, &previous);
            prev = at;
            j += 1;
        }
        found
    }
    /// `search_beyond` of occlusion.wgsl: a direction `search` left open
    /// (or partly so, `near`) goes on over (r, far] with `steps` points,
    /// point j < k − 1 at r + (far − r)(λ_i / r + j) / k and the last at
    /// far, each with the thickness plus the view depth the way spans
    /// since the previous point; the nearest occluding one.
    fn search_beyond(
        &self,
        r: &Receiver,
        dir: Vec3,
        reach: f32,
        far: f32,
        near: Occluder,
    ) -> Occluder {
        let steps = self.u.steps;
        let radius = self.u.radius;
        let span = (far - radius) / steps as f32;
        let jitter = reach / radius;
        let mut prev = if steps > 1 { radius } else { reach };
        let mut found = near;
        for j in 0..steps {
            let at = if j + 1 == steps {
                far
            } else {
                radius + (jitter + j as f32) * span
            };
            let previous = Previous {
                reach: prev,
                interval: found.interval,
                plane: found.plane,
            };
            found = self.find_occluder_widened(r, dir, at, &previous);
            if found.weight > 0.0 {
                break;
            }
            prev = at;
        }
        found
    }
    /// `find_occluder` with `widened_rule` of occlusion.wgsl, beyond r: the
    /// thickness plus the view depth the way spans since the previous point.
    fn find_occluder_widened(
        &self,
        r: &Receiver,
        dir: Vec3,
        reach: f32,
        previous: &Previous,
    ) -> Occluder {
        let mut u = *self.u;
        u.thickness = self.u.thickness + dir.z.abs() * (reach - previous.reach);
        let wide = Frame {
            u: &u,
            g: self.g,
            samples: self.samples,
        };
        wide.find_occluder(r.pos, r.n, dir, reach, previous)
    }
    /// `refine_sender` of occlusion.wgsl: `bounce_refine` halvings of
    /// the stretch in which `found` was found, each midpoint tested as a
    /// first point, the occluded ones moving the sender towards the way's
    /// entry into the solid; the weight stays `found`'s. Beyond r
    /// (`beyond`) each midpoint takes the thickness widened over the half
    /// stretch, as in `search_beyond`.
    fn refine_sender(&self, r: &Receiver, dir: Vec3, found: Occluder, beyond: bool) -> Occluder {
        let (mut lo, mut hi) = (found.prev_reach, (found.sample - r.pos).length());
        let weight = found.weight;
        let mut sender = found;
        for _ in 0..self.u.bounce_refine {
            let mid = 0.5 * (lo + hi);
            let previous = Previous {
                reach: lo,
                ..Previous::receiver(r)
            };
            let m = if beyond {
                self.find_occluder_widened(r, dir, mid, &previous)
            } else {
                self.find_occluder(r.pos, r.n, dir, mid, &previous)
            };
            if m.weight > 0.0 {
                hi = mid;
                sender = m;
            } else {
                lo = mid;
            }
        }
        sender.weight = weight;
        sender
    }
}

/// A receiver of the sample loop (`Receiver` in occlusion.wgsl).
struct Receiver {
    pos: Vec3,
    n: Vec3,
    basis: Mat3,
    first: usize,
}

/// `decode_normal` of common.wgsl: a unit normal from its octahedral code.
pub fn decode_normal(code: f32) -> Vec3 {
    let u = (code / 2048.0).floor();
    let f = Vec2::new(u, code - u * 2048.0) / 2047.0 * 2.0 - Vec2::ONE;
    let mut n = Vec3::new(f.x, f.y, 1.0 - f.x.abs() - f.y.abs());
    if n.z < 0.0 {
        let sign = |x: f32| if x >= 0.0 { 1.0 } else { -1.0 };
        n = Vec3::new(
            (1.0 - n.y.abs()) * sign(n.x),
            (1.0 - n.x.abs()) * sign(n.y),
            n.z,
        );
    }
    n.normalize()
}

/// Duff et al.'s branchless tangent frame, as in common.wgsl.
pub fn tangent_frame(n: Vec3) -> Mat3 {
    let s = if n.z >= 0.0 { 1.0 } else { -1.0 };
    let a = -1.0 / (s + n.z);
    let b = n.x * n.y * a;
    let t = Vec3::new(1.0 + s * n.x * n.x * a, s * b, -s * n.x);
    let bt = Vec3::new(b, s + n.y * n.y * a, -n.y);
    Mat3::from_cols(t, bt, n)
}

/// Irradiance E(n) (unscaled) around view-space normal `n` from the
/// environment's irradiance map, with the sun added under `sun = screen`,
/// as `irradiance` in common.wgsl.
pub fn irradiance(u: &FrameUniforms, map: &IrradianceMap, n_view: Vec3) -> Vec3 {
    let w = glam::Mat4::from_cols_array_2d(&u.world_from_view).transform_vector3(n_view);
    let w = w.normalize_or_zero();
    let mut e = map.lookup(w).max(Vec3::ZERO);
    if screen_sun(u) {
        e += sun_irradiance(u) * w.dot(Vec3::from_slice(&u.env_sun_direction[..3])).max(0.0);
    }
    e
}

/// `env_sun_screen` of common.wgsl: the sun is out as environment light.
fn screen_sun(u: &FrameUniforms) -> bool {
    u.env_sun_radiance[3] == crate::env::sun::SUN_SCREEN
}

/// `env_sun_irradiance` of common.wgsl: the disc's irradiance facing it.
fn sun_irradiance(u: &FrameUniforms) -> Vec3 {
    Vec3::from_slice(&u.env_sun_radiance[..3])
        * (2.0 * std::f32::consts::PI * (1.0 - u.env_sun_direction[3]))
}

/// The view-space direction towards the environment's sun.
fn sun_direction_view(u: &FrameUniforms) -> Vec3 {
    glam::Mat4::from_cols_array_2d(&u.view_from_world)
        .transform_vector3(Vec3::from_slice(&u.env_sun_direction[..3]))
        .normalize()
}

/// `screen_sun_light` of common.wgsl: with `sun = screen`, the sun's share
/// of the unoccluded light before the intensity, E_sun max(n·l, 0)/π.
pub fn screen_sun_light(u: &FrameUniforms, n_view: Vec3) -> Vec3 {
    if !screen_sun(u) {
        return Vec3::ZERO;
    }
    sun_irradiance(u) * (n_view.dot(sun_direction_view(u)).max(0.0) / std::f32::consts::PI)
}

/// The light an open surface of view-space normal `n` receives before its
/// albedo, E(n)/π · intensity, as `unoccluded_light` in common.wgsl.
pub fn unoccluded_light(u: &FrameUniforms, map: &IrradianceMap, n_view: Vec3) -> Vec3 {
    irradiance(u, map, n_view) * (u.environment_intensity / std::f32::consts::PI)
}

/// The nearest-texel lookup of `sample_radiance` in common.wgsl (sample-map
/// mode), in a read-back `size` x `size` map, towards view-space `d`.
pub fn sample_map_radiance(map: &[[f32; 4]], size: u32, d: Vec3) -> Vec3 {
    let mut e = Vec2::new(d.x, d.y) / (d.x.abs() + d.y.abs() + d.z.abs());
    if d.z < 0.0 {
        let s = Vec2::new(
            if e.x >= 0.0 { 1.0 } else { -1.0 },
            if e.y >= 0.0 { 1.0 } else { -1.0 },
        );
        e = (Vec2::ONE - Vec2::new(e.y, e.x).abs()) * s;
    }
    let e = e * 0.5 + Vec2::splat(0.5);
    let t = (e * size as f32)
        .as_ivec2()
        .min(IVec2::splat(size as i32 - 1));
    let texel = map[(t.y as u32 * size + t.x as u32) as usize];
    Vec3::new(texel[0], texel[1], texel[2])
}

/// The order-2 SH radiance (unscaled) towards view-space `d` from the
/// uniforms' polynomial (`lookup = sh`). The shader sums the same polynomial
/// over the occluded samples through their moments, which is the same sum
/// rearranged.
pub fn sh_radiance(u: &FrameUniforms, d: Vec3) -> Vec3 {
    let monomials = [
        1.0,
        d.x,
        d.y,
        d.z,
        d.x * d.x,
        d.y * d.y,
        d.z * d.z,
        d.x * d.y,
        d.x * d.z,
        d.y * d.z,
    ];
    u.radiance
        .iter()
        .zip(monomials)
        .fold(Vec3::ZERO, |acc, (c, m)| {
            acc + Vec3::new(c[0], c[1], c[2]) * m
        })
}

/// What the `direct` pass writes (before albedo): the light the occluders
/// take, max((1/N) Σ L_in(ω_i) (1 − V_i), 0) · intensity, where
/// `environment` gives the unscaled radiance towards a view-space direction;
/// over the displayed pixels, row-major (the search reads the guard band
/// too), 0 where no surface is. Its slab is `direct_thickness`
/// (`load_ambient_receiver`).
pub fn direct_occluded(
    g: &CpuGBuffer,
    u: &FrameUniforms,
    samples: &[Vec4],
    environment: impl Fn(Vec3) -> Vec3,
) -> Vec<Vec3> {
    direct_pixels(g, u, samples, environment)
        .into_iter()
        .map(|p| p.map_or(Vec3::ZERO, |(_, occluded)| occluded))
        .collect()
}

/// `direct` before the blur (before albedo): [`unoccluded_light`] less
/// [`direct_occluded`], the light the pixel's own set estimates; below 0
/// where occluded directions take more than E(n)/π (the blur clamps after
/// filtering).
pub fn direct_raw(
    g: &CpuGBuffer,
    u: &FrameUniforms,
    samples: &[Vec4],
    environment: impl Fn(Vec3) -> Vec3,
) -> Vec<Vec3> {
    direct_pixels(g, u, samples, environment)
        .into_iter()
        .map(|p| {
            p.map_or(Vec3::ZERO, |(n, occluded)| {
                unoccluded_light(u, &g.irradiance_map, n) - occluded
            })
        })
        .collect()
}

/// Each displayed pixel's normal and occluded light, `None` where no
/// surface is.
fn direct_pixels(
    g: &CpuGBuffer,
    u: &FrameUniforms,
    samples: &[Vec4],
    environment: impl Fn(Vec3) -> Vec3,
) -> Vec<Option<(Vec3, Vec3)>> {
    let u = &FrameUniforms {
        thickness: u.direct_thickness,
        ..*u
    };
    let f = Frame { u, g, samples };
    pixels(g.display)
        .map(|p| {
            let r = f.receiver(p, p)?;
            let mut taken = Vec3::ZERO;
            for (dir, reach) in f.sample_rays(&r) {
                let occluder = f.search(&r, dir, reach);
                if occluder.weight > 0.0 {
                    taken += environment(dir) * occluder.weight;
                }
            }
            let occluded = taken.max(Vec3::ZERO) / f.n() as f32 + f.screen_sun_occluded(&r);
            Some((r.n, occluded * u.environment_intensity))
        })
        .collect()
}

/// `indirect-raw` (before albedo): the bounce of indirect.wgsl with the
/// estimator the uniforms name, over the displayed pixels, row-major, laid
/// out as the displayed part of the target holds it. At half resolution
/// (stride 2 in the uniforms) texel t of the top-left quarter stands for
/// displayed pixel 2t: it is the rendered frame's texel T = t + (the
/// display's corner) / 2, pixel 2T's bounce with T's sample set; the rest
/// is 0.
pub fn indirect_raw(g: &CpuGBuffer, u: &FrameUniforms, samples: &[Vec4]) -> Vec<Vec3> {
    bounce_reads(g, u, samples)
        .into_iter()
        .map(|b| b.bounce)
        .collect()
}

/// One texel of the bounce and what it was made of.
#[derive(Clone, Copy, Debug, Default)]
pub struct BounceReads {
    /// The `indirect-raw` value (before albedo).
    pub bounce: Vec3,
    /// The largest sender radiance L_s read (per channel; 0 where no
    /// direction was occluded), the far-field bounce's included.
    pub brightest: Vec3,
    /// The occluded fraction Σ_i (1 − V_i) / N of the directions, with the
    /// share of each open one whose way meets a far-field bounce sender.
    pub occluded: f32,
}

/// [`indirect_raw`] with, per texel, the largest sender radiance it read
/// and its occluded fraction: the inputs of the bounce's energy bound.
pub fn bounce_reads(g: &CpuGBuffer, u: &FrameUniforms, samples: &[Vec4]) -> Vec<BounceReads> {
    let f = Frame { u, g, samples };
    let stride = u.bounce_stride as i32;
    let d = g.display;
    let area = (IVec2::new(d.width as i32, d.height as i32) + stride - 1) / stride;
    let corner = IVec2::new(d.x as i32, d.y as i32) / stride;
    let gather = u.bounce_estimator == BOUNCE_GATHER;
    pixels(DisplayRect::whole(d.width, d.height))
        .map(|t| {
            if t.cmpge(area).any() {
                return BounceReads::default();
            }
            let t = t + corner;
            let Some(r) = f.receiver(t * stride, t) else {
                return BounceReads::default();
            };
            let mut sum = Vec3::ZERO;
            let mut occluded = 0.0;
            let mut brightest = Vec3::ZERO;
            let far = u.bounce_reach;
            let mut sum_beyond = Vec3::ZERO;
            let (mut occluded_beyond, mut brightest_beyond) = (0.0, Vec3::ZERO);
            // The far-field bounce's light, the beyond directions' share
            // included (indirect.wgsl adds that to `sum_beyond`), looked up
            // in world space as its maps are.
            let mut sum_far = Vec3::ZERO;
            let world_from_view = glam::Mat4::from_cols_array_2d(&u.world_from_view);
            let world_pos = world_from_view.transform_point3(r.pos);
            let world_n = world_from_view.transform_vector3(r.n);
            let (mut occluded_far, mut brightest_far) = (0.0, Vec3::ZERO);
            let far_light = |dir: Vec3, start: f32| {
                let m = g.far_bounce.as_ref()?;
                let w = world_from_view.transform_vector3(dir);
                far_bounce::far_bounce_light(m, world_pos, world_n, w, start)
            };
            for (i, (dir, reach)) in f.sample_rays(&r).enumerate() {
                let occluder = f.search(&r, dir, reach);
                let near_weight = occluder.weight;
                // The share of the way the far-field bounce takes, and where
                // its lookup starts.
                let mut open_far = (0.0, 0.0);
                if occluder.weight > 0.0 {
                    let hit = f.refine_sender(&r, dir, occluder, false);
                    let (n_s, l_s, q) = f.sender(&r, &hit);
                    let to_receiver = r.pos - q;
                    let dist = to_receiver.length();
                    let w = to_receiver / dist.max(1e-20);
                    let cos_s = n_s.dot(w).max(0.0);
                    let cos_r = r.n.dot(-w).max(0.0);
                    let d = dist.max(u.distance_clamp);
                    let weight = if gather {
                        if cos_s > 0.0 { 1.0 } else { 0.0 }
                    } else {
                        cos_s * cos_r / (d * d)
                    };
                    sum += l_s * (occluder.weight * weight);
                    occluded += occluder.weight;
                    brightest = brightest.max(l_s);
                }
                // The rest of the direction's weight goes on beyond r, for
                // every other direction at twice the gather weight.
                if far > u.radius && i % 2 == 0 && near_weight < 1.0 {
                    let beyond = f.search_beyond(&r, dir, reach, far, occluder);
                    let share = 2.0 * (1.0 - near_weight) * beyond.weight;
                    if share > 0.0 {
                        let hit = f.refine_sender(&r, dir, beyond, true);
                        let (n_s, l_s, q) = f.sender(&r, &hit);
                        if n_s.dot(r.pos - q) > 0.0 {
                            sum_beyond += l_s * share;
                        }
                        occluded_beyond += share;
                        brightest_beyond = brightest_beyond.max(l_s);
                    }
                    // What the way left open beyond `far` takes the
                    // far-field bounce's light, by the same weight.
                    open_far = (2.0 * (1.0 - near_weight) * (1.0 - beyond.weight), far);
                }
                // Without the search beyond r, from r on.
                if far <= u.radius {
                    open_far = (1.0 - near_weight, u.radius);
                }
                let (open, start) = open_far;
                if open > 0.0
                    && let Some(l) = far_light(dir, start)
                {
                    sum_far += open * l;
                    occluded_far += open;
                    brightest_far = brightest_far.max(l);
                }
            }
            let cap_scale = if gather {
                1.0
            } else {
                1.0 / (u.radius * u.radius)
            };
            let sum = sum.min(brightest * (occluded * cap_scale));
            let n = f.n() as f32;
            BounceReads {
                bounce: sum * u.bounce_area + (sum_beyond + sum_far) * (u.bounce_strength / n),
                brightest: brightest.max(brightest_beyond).max(brightest_far),
                occluded: (occluded + occluded_beyond + occluded_far) / n,
            }
        })
        .collect()
}

impl Frame<'_> {
    /// The sender of an occluded direction (`sender_of` in indirect.wgsl):
    /// view 0's surface at the occluder's pixel (layer 2's where the search
    /// found it there); where view 0 did not find S occluded, its surface
    /// faces away from P or (with `hidden_senders`) the way does not
    /// visibly enter its face, the first extra view that found S occluded
    /// and sees a surface facing P, or else the first that found S
    /// occluded; with `hidden_senders`, where none faces P,
    /// [`Self::hidden_sender`]. Its normal, radiance and point.
    fn sender(&self, r: &Receiver, o: &Occluder) -> (Vec3, Vec3, Vec3) {
        let g = self.g;
        let (mut n_s, mut l_s, mut q) = if o.pixel.x >= 0 {
            let i = index(g, o.pixel);
            match &g.layers {
                Some(l) if o.layer2 => (l.normal2[i], l.radiance2[i], o.point),
                _ => (g.normal[i], g.light_diffuse[i] + g.direct[i], o.point),
            }
        } else {
            (Vec3::ZERO, Vec3::ZERO, o.point)
        };
        let hidden = self.u.hidden_senders != 0;
        let mut chosen = o.votes & 1 != 0;
        let mut facing = chosen && n_s.dot(r.pos - q) > 0.0;
        if hidden && facing && !(g.layers.is_some() && o.layer2) {
            facing = self.entry_seen(r, o, n_s);
        }
        for (k, v) in g.views.iter().enumerate() {
            if facing {
                break;
            }
            if (o.votes >> (k + 1)) & 1 == 0 {
                continue;
            }
            let vs = v.surface(o.sample);
            let qk = v.to_main(vs.q);
            let nk = v.normal[vs.index];
            let faces = nk.dot(r.pos - qk) > 0.0;
            if !chosen || faces {
                (n_s, l_s, q) = (nk, v.radiance[vs.index], qk);
                chosen = true;
                facing = faces;
            }
        }
        if hidden && !facing {
            return self.hidden_sender(r, o.sample);
        }
        (n_s, l_s, q)
    }

    /// `surface_curvature` of indirect.wgsl: the curvature at pixel `qi`
    /// (depth q.z, normal `n`), estimated as the normal's change
    /// to the neighbouring pixel over a pixel's width at that depth, on
    /// each axis from its smoother side, the larger of the two axes.
    fn surface_curvature(&self, qi: IVec2, q: Vec3, n: Vec3) -> f32 {
        let max_pixel = IVec2::new(self.g.width as i32 - 1, self.g.height as i32 - 1);
        let mut turn = 0.0f32;
        for axis in [IVec2::X, IVec2::Y] {
            let mut smoothest = 2.0f32;
            for side in [-1, 1] {
                let p = (qi + axis * side).clamp(IVec2::ZERO, max_pixel);
                if p == qi {
                    continue;
                }
                smoothest = smoothest.min((self.g.normal[index(self.g, p)] - n).length());
            }
            turn = turn.max(smoothest);
        }
        let pixel = -q.z * 2.0 / (self.u.proj_scale[1] * self.u.size[1]);
        turn / pixel.max(1e-20)
    }

    /// `entry_seen` of indirect.wgsl: whether the way from P enters the
    /// face of view 0's sender (normal `n_s`) where the camera sees it: its
    /// crossing X of the face's plane, between the last open point and S,
    /// lies no more than 1.5 bias + min(κ |X − Q|²/2, |X − Q|/2) in front of
    /// the surface seen at its pixel (κ the curvature at Q's pixel,
    /// `surface_curvature`);
    /// a last open point already behind the plane lies there by no more
    /// than 1.5 bias + κ l²/2, l its distance from Q along the plane.
    fn entry_seen(&self, r: &Receiver, o: &Occluder, n_s: Vec3) -> bool {
        let (q, b) = (o.point, o.sample);
        let a = r.pos + (b - r.pos) * (o.prev_reach / (b - r.pos).length().max(1e-20));
        let (above_a, above_b) = (n_s.dot(a - q), n_s.dot(b - q));
        if at_most(above_a, 0.0) {
            let along = a - q - n_s * above_a;
            let behind = -above_a - 1.5 * self.u.bias;
            return self.curvature_explains(o, n_s, behind, along.dot(along));
        }
        if above_b >= 0.0 {
            return true;
        }
        let x = a + (b - a) * (above_a / (above_a - above_b));
        if x.z.is_nan() || x.z >= 0.0 {
            return true;
        }
        let Some(pixel) = self.project_to_pixel(x) else {
            return true;
        };
        let i = index(self.g, pixel);
        let depth = self.g.depth[i];
        if !self.has_geometry(depth) {
            return false;
        }
        let seen = self.view_position(pixel, depth);
        let in_front = self.g.normal[i].dot(x - seen) - 1.5 * self.u.bias;
        let d = (x - q).length();
        if in_front > 0.5 * d {
            return false;
        }
        self.curvature_explains(o, n_s, in_front, d * d)
    }

    /// `curvature_explains` of indirect.wgsl: an offset `excess` beyond the
    /// bias off the sender face's tangent plane, at squared distance `d2`
    /// from Q, is at most κ d2 / 2 (κ read only where `excess` > 0).
    fn curvature_explains(&self, o: &Occluder, n_s: Vec3, excess: f32, d2: f32) -> bool {
        if at_most(excess, 0.0) {
            return true;
        }
        at_most(
            excess,
            0.5 * self.surface_curvature(o.pixel, o.point, n_s) * d2,
        )
    }

    /// `hidden_sender` of indirect.wgsl: a surface the camera does not see,
    /// hit by the way at `s`, facing back along it (normal w from s towards
    /// P), of the albedo seen at s's pixel, lit by the environment's unoccluded
    /// irradiance around w times the share (1 + w · n) / 2 of its
    /// hemisphere above P's tangent plane, over π; nothing where s lies
    /// outside the frame.
    fn hidden_sender(&self, r: &Receiver, s: Vec3) -> (Vec3, Vec3, Vec3) {
        let w = (r.pos - s) / (r.pos - s).length().max(1e-20);
        let above = 0.5 * (1.0 + w.dot(r.n));
        let pixel = (s.z < 0.0).then(|| self.project_to_pixel(s)).flatten();
        let albedo = pixel.map_or(Vec3::ZERO, |p| self.g.albedo[index(self.g, p)]);
        let l = albedo
            * irradiance(self.u, &self.g.irradiance_map, w)
            * (above * self.u.environment_intensity / std::f32::consts::PI);
        (w, l, s)
    }
}

/// WGSL's `!(x > limit)`: x is at most `limit`, or either is NaN.
fn at_most(x: f32, limit: f32) -> bool {
    x.partial_cmp(&limit) != Some(std::cmp::Ordering::Greater)
}

/// `BOUNCE_GATHER` of indirect.wgsl: the uniforms' `bounce_estimator` of
/// the gather estimator.
const BOUNCE_GATHER: u32 = 1;

/// The pixels of `r`, row by row.
fn pixels(r: DisplayRect) -> impl Iterator<Item = IVec2> {
    let (x0, y0) = (r.x as i32, r.y as i32);
    (y0..y0 + r.height as i32)
        .flat_map(move |y| (x0..x0 + r.width as i32).map(move |x| IVec2::new(x, y)))
}

fn index(g: &CpuGBuffer, p: IVec2) -> usize {
    p.y as usize * g.width as usize + p.x as usize
}
