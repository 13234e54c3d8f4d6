// Method `vb`: directional occlusion and one bounce with a visibility
// bitmask (Therrien, Levesque, Gilet 2023), replacing SSDO's passes 3 and 5.
//
// Directions around P are parametrised by slices, half-planes pairs through
// the view vector V = −P/|P|: slice φ holds ω(θ) = cos θ V + sin θ D, D the
// unit vector in the slice orthogonal to V, θ ∈ (−π, π], and
// dω = |sin θ| dθ dφ over φ ∈ [0, π). The normal's part in the slice is
// n_p = |n_p| (cos γ V + sin γ D), so n · ω = |n_p| cos(θ − γ), and the
// cosine-weighted mean over the hemisphere is
//
//   (1/π) ∫ f(ω) n·ω dω = (1/π) ∫_0^π dφ |n_p| ∫_{γ−π/2}^{γ+π/2} f |sin θ| cos(θ − γ) dθ.
//
// Per slice the hemisphere [γ − π/2, γ + π/2] is cut into 32 sectors of
// equal angle Δ = π/32; sector k's weight is the midpoint rule's
// |n_p| |sin θ_k| cos(θ_k − γ) Δ, and the slice's whole hemisphere weighs
// |n_p| (cos γ + γ sin γ) (the integral in closed form). A pixel marches S
// slices, K steps out along each of a slice's two sides in screen space
// (2 S K = N depth reads: vb_slice_count). The surface Q seen at a step,
// within r of P and above its tangent plane, occludes the sectors between
// the directions to its front face and to its back (Q plus the constant
// thickness along the view ray, `direct_thickness` as for the ambient
// search of the other methods, or with `layers = 2` the measured back
// face; layer 2 adds an interval of its own): one bit per sector, ORed
// into the slice's mask.
//
// direct (entry point `main`): the unoccluded part exactly (E(n)/π, as
// SSDO's control variate) minus the occluded sectors' environment radiance,
//
//   L_dir = E(n)/π − Σ_slices Σ_occluded L_in(ω_k) w_k / Σ_slices W,
//
// W a slice's hemisphere weight: the ratio of the sums, so an open surface
// under a uniform sky gets exactly E(n)/π (white furnace). L_in is read as
// SSDO reads it (`lookup`): with `sh` the occluded sectors' directions only
// add up moments (common.wgsl), with the others one read per occluded
// sector. With `sun = screen` the slices do not hold the sun's direction:
// the sun loses the occluded sectors' share of its light, as SSAO's does.
// Like SSDO's pass it writes only the occluded part, which the blur
// filters and subtracts from the pixel's own E(n)/π, clamping after
// filtering (ssdo/direct.wgsl says why).
//
// indirect (entry point `bounce`): a step's sender lights only the sectors
// it occludes that nearer steps left open (bits & ~mask), with its radiance
// L_s = light (diffuse) + direct there, as SSDO's bounce reads it, where it
// faces P:
//
//   L_ind = bounce · Σ_slices Σ_steps L_s Σ_{new bits} w_k / Σ_slices W.
//
// With `far_bounce` (shadows/far_bounce_lookup.wgsl) the sectors a slice
// leaves open within r take the light of the surface the far-field
// bounce's map holds beyond r, in VB_FAR_GROUPS groups of adjacent sectors
// a slice: each group's open sectors by their summed weight W_g, along
// the direction of one of them drawn with probability w_k / W_g (by a
// sample's λ³, uniform in [0, 1)), so each group's estimate is unbiased
// and the interleaved sets and the blur average the draws. S ·
// VB_FAR_GROUPS lookups a pixel are SSDO's N at N = 16; the direction of
// the group's middle sector instead, the same lookups, gave 0.82 to 1.22
// of the reference beside a tall wall.
//
// Both written without the receiver's albedo ρ (the blur multiplies it in).
// The bounce follows SSDO's half resolution (indirect.wgsl).

// Group 1: bindings 0 to 2, the depth, normals and layer depths, are
// occlusion.wgsl's; then the senders' point light and blurred direct light,
// and layer 2's normal and radiance packed (SSDO's bounce reads the same).
@group(1) @binding(3) var light_diffuse_tex: texture_2d<f32>;
@group(1) @binding(4) var direct_tex: texture_2d<f32>;
@group(1) @binding(5) var sender2_tex: texture_2d<f32>;

const VB_SECTORS: f32 = 32.0;
// Groups of sectors per slice that look up the far-field bounce.
const VB_FAR_GROUPS: u32 = 4u;
const VB_SECTOR_ANGLE: f32 = 0.0981747704246810; // π / 32

// Slices S for N depth reads: 2^⌊log2(N) / 2⌋, about √N.
fn vb_slice_count(n: u32) -> u32 {
    return 1u << (firstLeadingBit(max(n, 1u)) / 2u);
}

// Steps K along each side of a slice: 2 S K = N where 2 S divides N.
fn vb_steps_per_side(n: u32, slices: u32) -> u32 {
    return max(1u, n / (2u * slices));
}

// A receiver of the march: occlusion.wgsl's, its pixel, the unit vector
// towards the camera and the constant thickness.
struct VbReceiver {
    r: Receiver,
    pixel: vec2<i32>,
    v: vec3<f32>,
    thickness: f32,
};

// One slice of a receiver.
struct VbSlice {
    v: vec3<f32>,
    d: vec3<f32>,
    // pixels from P to the screen point of P + r (cos φ, sin φ, 0)
    reach_px: vec2<f32>,
    gamma: f32,
    np_len: f32,
};

fn vb_slice(vr: VbReceiver, phi: f32) -> VbSlice {
    let sc = vr.r.view.screen;
    let d3 = vec3<f32>(cos(phi), sin(phi), 0.0);
    let d = normalize(d3 - vr.v * dot(d3, vr.v));
    let nv = dot(vr.r.n, vr.v);
    let nd = dot(vr.r.n, d);
    let gamma = clamp(atan2(nd, nv), -0.5 * PI, 0.5 * PI);
    let reach_px = vec2<f32>(d3.x * sc.proj_scale.x * sc.size.x, -d3.y * sc.proj_scale.y * sc.size.y)
        * (0.5 * vr.r.radius / -vr.r.pos.z);
    return VbSlice(vr.v, d, reach_px, gamma, length(vec2<f32>(nv, nd)));
}

// The slice's whole hemisphere weight |n_p| (cos γ + γ sin γ).
fn vb_hemisphere_weight(s: VbSlice) -> f32 {
    return s.np_len * (cos(s.gamma) + s.gamma * sin(s.gamma));
}

// Where the direction to `delta` falls across the slice's hemisphere: 0 at
// γ − π/2, 1 at γ + π/2, clamped.
fn vb_sector_coord(s: VbSlice, delta: vec3<f32>) -> f32 {
    var rel = atan2(dot(delta, s.d), dot(delta, s.v)) - s.gamma;
    rel = select(rel, rel - 2.0 * PI, rel > PI);
    rel = select(rel, rel + 2.0 * PI, rel < -PI);
    return clamp(rel / PI + 0.5, 0.0, 1.0);
}

// Bits lo..hi − 1.
fn vb_range_bits(lo: u32, hi: u32) -> u32 {
    let width = hi - lo;
    let ones = select((1u << width) - 1u, 0xffffffffu, width >= 32u);
    return select(0u, ones << lo, hi > lo);
}

// The sectors a solid from `front` to `back` (view space) hides from P:
// none where its front face lies beyond r or not above P's tangent plane.
fn vb_interval_bits(s: VbSlice, vr: VbReceiver, front: vec3<f32>, back: vec3<f32>) -> u32 {
    let df = front - vr.r.pos;
    let within = dot(df, df) <= vr.r.radius * vr.r.radius;
    let above = dot(vr.r.n, df) > vr.r.rule.bias;
    let xf = vb_sector_coord(s, df);
    let xb = vb_sector_coord(s, back - vr.r.pos);
    let lo = u32(round(min(xf, xb) * VB_SECTORS));
    let hi = u32(round(max(xf, xb) * VB_SECTORS));
    return select(0u, vb_range_bits(lo, hi), within && above);
}

// Sector k of a slice: its weight |n_p| |sin θ_k| cos(θ_k − γ) Δ and its
// direction, θ_k = γ − π/2 + α_k, α_k = (k + ½) Δ.
struct VbSector {
    weight: f32,
    dir: vec3<f32>,
};

fn vb_sector(s: VbSlice, k: u32) -> VbSector {
    let alpha = (f32(k) + 0.5) * VB_SECTOR_ANGLE;
    let c = cos(s.gamma + alpha);
    let sn = sin(s.gamma + alpha);
    // cos θ_k = sin(γ + α_k), sin θ_k = −cos(γ + α_k), cos(θ_k − γ) = sin α_k
    return VbSector(s.np_len * abs(c) * sin(alpha) * VB_SECTOR_ANGLE, sn * s.v - c * s.d);
}

// The summed weight of the sectors in `bits`.
fn vb_bits_weight(s: VbSlice, bits: u32) -> f32 {
    var m = bits;
    var w = 0.0;
    while m != 0u {
        let k = firstTrailingBit(m);
        m &= m - 1u;
        w += vb_sector(s, k).weight;
    }
    return w;
}

// What one step of the march sees: the sectors layer 1 and layer 2 hide,
// the pixel read and the two surfaces' points.
struct VbStep {
    bits: u32,
    bits2: u32,
    pixel: vec2<i32>,
    q: vec3<f32>,
    q2: vec3<f32>,
};

// The step `offset_px` pixels from the receiver's pixel centre. Off screen
// or over empty pixels it hides nothing.
fn vb_step(s: VbSlice, vr: VbReceiver, offset_px: vec2<f32>) -> VbStep {
    let sc = vr.r.view.screen;
    let at = floor(vec2<f32>(vr.pixel) + 0.5 + offset_px);
    let q_pixel = vec2<i32>(clamp(at, vec2<f32>(-1.0), sc.size));
    let on_screen = all(q_pixel >= vec2<i32>(0)) && all(q_pixel <= sc.max_pixel);
    let pixel = clamp(q_pixel, vec2<i32>(0), sc.max_pixel);
    if LAYERS == 1u {
        let depth = textureLoad(depth_tex, pixel, 0);
        let q = view_position(sc, pixel, depth);
        let back = q + normalize(q) * vr.thickness;
        let seen = on_screen && has_geometry(sc, depth);
        return VbStep(select(0u, vb_interval_bits(s, vr, q, back), seen), 0u, pixel, q, q);
    }
    let layers = textureLoad(layer_depths_tex, pixel, 0);
    let q = view_position(sc, pixel, layers.r);
    let measured = has_geometry(sc, layers.g);
    let back = select(q + normalize(q) * vr.thickness, view_position(sc, pixel, layers.g), measured);
    let seen = on_screen && has_geometry(sc, layers.r);
    let q2 = view_position(sc, pixel, layers.b);
    let seen2 = on_screen && has_geometry(sc, layers.b);
    let bits = select(0u, vb_interval_bits(s, vr, q, back), seen);
    let bits2 = select(0u, vb_interval_bits(s, vr, q2, q2 + normalize(q2) * vr.thickness), seen2);
    return VbStep(bits, bits2, pixel, q, q2);
}

// The receiver at `pixel` with the interleaved set of `set_pixel`.
fn vb_receiver(pixel: vec2<i32>, set_pixel: vec2<i32>) -> VbReceiver {
    let r = load_receiver(pixel, set_pixel);
    return VbReceiver(r, pixel, normalize(-r.pos), frame.direct_thickness);
}

// Slice j's angle: the slices split [0, π) evenly, all turned by the set's
// first sample's azimuth (a fraction in [0, 1)), so the 16 interleaved sets
// turn them differently and each frame's sets anew.
fn vb_slice_angle(vr: VbReceiver, j: u32, slices: u32) -> f32 {
    let smp = sample_sets[vr.r.first];
    let turn = fract(atan2(smp.y, smp.x) / (2.0 * PI) + 1.0);
    return (f32(j) + turn) * PI / f32(slices);
}

// The offset of step k of K on side `sign` of a slice: the steps spread
// over the projected radius quadratically (denser near P, as XeGTAO's),
// jittered by sample j's distance λ_j (λ³ is uniform in [0, 1)), and at
// least a pixel out.
fn vb_step_offset(vr: VbReceiver, s: VbSlice, j: u32, k: u32, steps: u32, sign: f32) -> vec2<f32> {
    let lambda = sample_sets[vr.r.first + j].w;
    let t = (f32(k) + lambda * lambda * lambda) / f32(steps);
    let off = s.reach_px * (sign * t * t);
    return off * max(1.0, 1.0 / max(length(off), 1e-6));
}

@fragment
fn main(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(frag.xy);
    let vr = vb_receiver(p, p);
    if !vr.r.valid {
        return vec4<f32>(0.0);
    }
    let env = load_sample_environment();
    let slices = vb_slice_count(frame.samples);
    let steps = vb_steps_per_side(frame.samples, slices);
    var total = 0.0;
    var occluded_weight = 0.0;
    var taken = vec3<f32>(0.0);
    var moments = DirectionMoments(vec4<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0));
    for (var j = 0u; j < slices; j++) {
        let s = vb_slice(vr, vb_slice_angle(vr, j, slices));
        var mask = 0u;
        for (var side = 0u; side < 2u; side++) {
            let sign = select(1.0, -1.0, side == 1u);
            for (var k = 0u; k < steps; k++) {
                let st = vb_step(s, vr, vb_step_offset(vr, s, j, k, steps, sign));
                mask |= st.bits | st.bits2;
            }
        }
        total += vb_hemisphere_weight(s);
        while mask != 0u {
            let sector = vb_sector(s, firstTrailingBit(mask));
            mask &= mask - 1u;
            occluded_weight += sector.weight;
            if LOOKUP == LOOKUP_SH {
                add_moments(&moments, sector.dir, sector.weight);
            } else {
                taken += sample_radiance(env, sector.dir) * sector.weight;
            }
        }
    }
    if LOOKUP == LOOKUP_SH {
        taken = sh_radiance_sum(moments);
    }
    let occluded = (max(taken, vec3<f32>(0.0)) + screen_sun_light(vr.r.n) * occluded_weight) / max(total, 1e-20);
    return vec4<f32>(occluded * frame.environment_intensity, 1.0);
}

// The sender of a step's newly hidden sectors: its radiance where it faces
// the receiver, else nothing.
fn vb_sender(vr: VbReceiver, n_s: vec3<f32>, l_s: vec3<f32>, q: vec3<f32>) -> vec3<f32> {
    return select(vec3<f32>(0.0), l_s, dot(n_s, vr.r.pos - q) > 0.0);
}

// The far-field bounce's light over the `open` sectors of slice j, each
// group's by its weight along a drawn sector (see the top of the file);
// `world` is the receiver's world position and normal, as the maps take
// them.
fn vb_far_light(vr: VbReceiver, world: array<vec3<f32>, 2>, s: VbSlice, j: u32, open: u32) -> vec3<f32> {
    let width = 32u / VB_FAR_GROUPS;
    var sum = vec3<f32>(0.0);
    for (var g = 0u; g < VB_FAR_GROUPS; g++) {
        let bits = open & vb_range_bits(g * width, (g + 1u) * width);
        if bits == 0u {
            continue;
        }
        let group_weight = vb_bits_weight(s, bits);
        let lambda = sample_sets[vr.r.first + (j * VB_FAR_GROUPS + g) % frame.samples].w;
        let drawn = lambda * lambda * lambda * group_weight;
        // The sector whose share of the group's weight holds the draw.
        var m = bits;
        var k = firstTrailingBit(m);
        var below = 0.0;
        while m != 0u {
            k = firstTrailingBit(m);
            m &= m - 1u;
            below += vb_sector(s, k).weight;
            if below > drawn {
                break;
            }
        }
        let w = (frame.world_from_view * vec4<f32>(vb_sector(s, k).dir, 0.0)).xyz;
        sum += far_bounce_light(world[0], world[1], w, vr.r.radius) * group_weight;
    }
    return sum;
}

@fragment
fn bounce(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let t = vec2<i32>(frag.xy);
    let vr = vb_receiver(t * i32(frame.bounce_stride), t);
    if !vr.r.valid {
        return vec4<f32>(0.0);
    }
    let slices = vb_slice_count(frame.samples);
    let steps = vb_steps_per_side(frame.samples, slices);
    var total = 0.0;
    var sum = vec3<f32>(0.0);
    // Once a pixel, for the far-field bounce's lookups of every slice.
    let world = array<vec3<f32>, 2>(
        (frame.world_from_view * vec4<f32>(vr.r.pos, 1.0)).xyz,
        (frame.world_from_view * vec4<f32>(vr.r.n, 0.0)).xyz,
    );
    for (var j = 0u; j < slices; j++) {
        let s = vb_slice(vr, vb_slice_angle(vr, j, slices));
        var mask = 0u;
        for (var side = 0u; side < 2u; side++) {
            let sign = select(1.0, -1.0, side == 1u);
            for (var k = 0u; k < steps; k++) {
                let st = vb_step(s, vr, vb_step_offset(vr, s, j, k, steps, sign));
                let new1 = st.bits & ~mask;
                mask |= st.bits;
                let n_s = textureLoad(normal_tex, st.pixel, 0).xyz;
                let l_s = textureLoad(light_diffuse_tex, st.pixel, 0).rgb + textureLoad(direct_tex, st.pixel, 0).rgb;
                sum += vb_sender(vr, n_s, l_s, st.q) * vb_bits_weight(s, new1);
                if LAYERS == 2u {
                    let new2 = st.bits2 & ~mask;
                    mask |= st.bits2;
                    let sender2 = textureLoad(sender2_tex, sender2_texel(st.pixel), 0);
                    sum += vb_sender(vr, decode_normal(sender2.x), sender2.yzw, st.q2) * vb_bits_weight(s, new2);
                }
            }
        }
        if FAR_BOUNCE {
            sum += vb_far_light(vr, world, s, j, ~mask);
        }
        total += vb_hemisphere_weight(s);
    }
    let strength = frame.bounce_strength;
    return vec4<f32>(sum * (strength / max(total, 1e-20)), 1.0);
}
