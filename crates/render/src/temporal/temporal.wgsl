// The temporal pass: each frame's blurred `direct` and `indirect` blended
// with the previous frames', reprojected. For every pixel with geometry:
//   1. its world-space point goes through the previous frame's
//      view-projection to a position in the previous image;
//   2. the four history texels around that position are weighed
//      bilinearly, each only where the surface it saw lies in this pixel's
//      tangent plane and faces its way (the blur's tolerances, blur_depth and
//      blur_normal): a disocclusion finds no texel and starts afresh;
//   3. unless the camera stood still (MODE_STILL), the history is clamped to the range of this frame's raw estimates at the pixel
//      and its four edge neighbours (times this pixel's albedo, as the blur
//      multiplies it), so a history that no longer fits is pulled back;
//   4. the k-th frame since that pixel's reset weighs max(1/k, min_weight).
// The accumulated values (alpha 1 on geometry, 0 elsewhere, as the blur
// leaves them) and the geometry they were seen on (with k) go to the history
// targets, which are then copied to `direct` and `indirect`, what composite
// and the application read.
//
// The history is half floats: an update of a few tenths of a percent (the
// 32nd frame's share of a 3 % noise) is below half a unit in the last place,
// and plain rounding would drop it, so that a still stops converging after
// some 20 frames (or drift, where the conversion truncates). The written
// values are rounded stochastically to half floats instead, which keeps
// every update in expectation.

struct Temporal {
    // the previous frame's world to clip space
    prev_clip_from_world: mat4x4<f32>,
    // the previous frame's view to world space
    prev_world_from_view: mat4x4<f32>,
    // the previous projection's x and y scale and offset (Frame's proj_*)
    prev_proj_scale: vec2<f32>,
    prev_proj_offset: vec2<f32>,
    // smallest weight of the current frame (temporal_blend)
    min_weight: f32,
    // 0 right after a reset: the frame alone
    has_history: u32,
    // the frame index, seeding the stochastic rounding
    frame_index: u32,
    // temporal_arc, radians: the span of view directions a moving history
    // keeps
    max_arc: f32,
};

@group(1) @binding(0) var<uniform> temporal: Temporal;
@group(1) @binding(1) var depth_tex: texture_depth_2d;
@group(1) @binding(2) var normal_tex: texture_2d<f32>;
@group(1) @binding(3) var albedo_tex: texture_2d<f32>;
// this frame's blurred terms and their raw estimates
@group(1) @binding(4) var direct_tex: texture_2d<f32>;
@group(1) @binding(5) var indirect_tex: texture_2d<f32>;
@group(1) @binding(6) var direct_raw_tex: texture_2d<f32>;
@group(1) @binding(7) var indirect_raw_tex: texture_2d<f32>;
// the previous frame's accumulated terms and the geometry they were seen on:
// the world normal octahedrally encoded (xy), the view distance (z, 0 where
// no geometry is) and the frames accumulated (w)
@group(1) @binding(8) var history_direct: texture_2d<f32>;
@group(1) @binding(9) var history_indirect: texture_2d<f32>;
@group(1) @binding(10) var history_geometry: texture_2d<f32>;

// The bounce ran this frame (a pipeline constant: without it the indirect
// reads are compiled out).
override WITH_INDIRECT: bool = true;

// What the host knows of the frame, a pipeline constant because CPU
// rasterisers run both sides of every branch under a mask: a branch not
// taken costs as much as one taken unless it is compiled out.
// After a reset: the frame alone.
const MODE_RESET: u32 = 0u;
// The camera has not moved since the previous frame: each pixel's history
// is its own texel, seen the same way (a still camera sees the same
// geometry: the scene is static between resets), so neither reprojection,
// nor the geometry tests, nor the clamp is needed.
const MODE_STILL: u32 = 1u;
// The camera moved: everything above.
const MODE_MOVED: u32 = 2u;
override MODE: u32 = MODE_MOVED;

// Largest frame count kept: beyond 1 / min_weight it no longer matters.
const MAX_COUNT: f32 = 2048.0;

struct Accumulated {
    @location(0) direct: vec4<f32>,
    @location(1) indirect: vec4<f32>,
    @location(2) geometry: vec4<f32>,
};

// View-space point of the previous frame at the centre of texel t, at view
// distance d (view_position with the previous projection).
fn previous_view_position(sc: Screen, t: vec2<i32>, d: f32) -> vec3<f32> {
    let ndc = vec2<f32>(
        (f32(t.x) + 0.5) * sc.inv_size.x * 2.0 - 1.0,
        1.0 - (f32(t.y) + 0.5) * sc.inv_size.y * 2.0,
    );
    let xy = (ndc * d + temporal.prev_proj_offset * d) / temporal.prev_proj_scale;
    return vec3<f32>(xy, -d);
}

// min (in the first) and max (in the second) of a raw estimate over texel
// t and its four edge neighbours (texel t stands for pixel t · stride): a
// plus rather than the 3 x 3 square, for five texture reads instead of nine
// (the four interleaved sets it holds spread about as wide).
fn raw_range(tex: texture_2d<f32>, t: vec2<i32>, min_texel: vec2<i32>, max_texel: vec2<i32>) -> array<vec3<f32>, 2> {
    var lo = textureLoad(tex, t, 0).rgb;
    var hi = lo;
    let offsets = array<vec2<i32>, 4>(vec2<i32>(-1, 0), vec2<i32>(1, 0), vec2<i32>(0, -1), vec2<i32>(0, 1));
    for (var k = 0; k < 4; k++) {
        let u = clamp(t + offsets[k], min_texel, max_texel);
        let v = textureLoad(tex, u, 0).rgb;
        lo = min(lo, v);
        hi = max(hi, v);
    }
    return array<vec3<f32>, 2>(lo, hi);
}

// A hash of three integers to [0, 1)^3 (PCG-style mixing).
fn hash3(v: vec3<u32>) -> vec3<f32> {
    var x = v * 1664525u + 1013904223u;
    x.x += x.y * x.z;
    x.y += x.z * x.x;
    x.z += x.x * x.y;
    x ^= x >> vec3<u32>(16u);
    x.x += x.y * x.z;
    x.y += x.z * x.x;
    x.z += x.x * x.y;
    return vec3<f32>(x >> vec3<u32>(8u)) * (1.0 / 16777216.0);
}

// `v` (≥ 0) rounded stochastically to a neighbouring half float: down or
// up with the probabilities that keep its expectation, `u` uniform in
// [0, 1). The result is exactly representable, so the target's own
// conversion (which rounds to nearest on some adapters and truncates on
// others, lavapipe among them) leaves it as it is. The half float's unit in
// the last place is 2^-10 of v's power of two, read off v's exponent bits
// (2^-14, half's smallest normal, at least: below it the spacing is that of
// the subnormals), and its inverse from the negated exponent: bit
// operations and exact multiplies, not a logarithm and a power.
fn dither_to_half(v: vec3<f32>, u: vec3<f32>) -> vec3<f32> {
    let exponent = bitcast<vec3<u32>>(max(v, vec3<f32>(6.1035156e-5))) & vec3<u32>(0x7f800000u);
    let ulp = bitcast<vec3<f32>>(exponent) * (1.0 / 1024.0);
    // bits(2^e) = (127 + e) << 23, so bits(2^-e) = (254 << 23) - bits(2^e)
    let inv_ulp = bitcast<vec3<f32>>(vec3<u32>(0x7f000000u) - exponent) * 1024.0;
    return floor(v * inv_ulp + u) * ulp;
}

// A second uniform variate from `u`, for the other term's rounding: the
// shift by one half modulo 1 keeps each component uniform, and one hash a
// pixel is enough (the two terms' roundings need not be independent for
// each to keep its expectation).
fn other_half(u: vec3<f32>) -> vec3<f32> {
    return fract(u + 0.5);
}

fn blend(current: vec3<f32>, history: vec3<f32>, range: array<vec3<f32>, 2>, albedo: vec3<f32>, w: f32) -> vec3<f32> {
    let lo = min(range[0] * albedo, current);
    let hi = max(range[1] * albedo, current);
    return mix(clamp(history, lo, hi), current, w);
}

// MODE_STILL: the history at the pixel itself, blended with weight
// max(1/k, min_weight), never clamped, so a still converges to the mean of
// its frames.
fn accumulate_still(p: vec2<i32>) -> Accumulated {
    var out: Accumulated;
    let g = textureLoad(history_geometry, p, 0);
    let a = select(0.0, 1.0, g.z > 0.0);
    let count = min(g.w + 1.0, MAX_COUNT);
    let w = max(1.0 / count, temporal.min_weight);
    out.geometry = vec4<f32>(g.xyz, count * a);
    let seed = vec3<u32>(vec2<u32>(p), temporal.frame_index);
    let d = mix(textureLoad(history_direct, p, 0).rgb, textureLoad(direct_tex, p, 0).rgb, w);
    let u = hash3(seed);
    out.direct = vec4<f32>(dither_to_half(d, u), a);
    out.indirect = vec4<f32>(0.0);
    if WITH_INDIRECT {
        let i = mix(textureLoad(history_indirect, p, 0).rgb, textureLoad(indirect_tex, p, 0).rgb, w);
        out.indirect = vec4<f32>(dither_to_half(i, other_half(u)), a);
    }
    return out;
}

@fragment
fn accumulate(@builtin(position) frag: vec4<f32>) -> Accumulated {
    let p = vec2<i32>(frag.xy);
    if MODE == MODE_STILL {
        return accumulate_still(p);
    }
    let sc = load_screen();
    var out: Accumulated;
    out.direct = vec4<f32>(0.0);
    out.indirect = vec4<f32>(0.0);
    out.geometry = vec4<f32>(0.0);
    let depth = textureLoad(depth_tex, p, 0);
    if !has_geometry(sc, depth) {
        return out;
    }
    let pos = view_position(sc, p, depth);
    let m = frame.world_from_view;
    let n = normalize(mat3x3<f32>(m[0].xyz, m[1].xyz, m[2].xyz) * textureLoad(normal_tex, p, 0).xyz);
    let world = (m * vec4<f32>(pos, 1.0)).xyz;
    let distance = -pos.z;
    out.geometry = vec4<f32>(oct_encode(n), distance, 1.0);

    let current_direct = textureLoad(direct_tex, p, 0).rgb;
    var current_indirect = vec3<f32>(0.0);
    if WITH_INDIRECT {
        current_indirect = textureLoad(indirect_tex, p, 0).rgb;
    }
    out.direct = vec4<f32>(current_direct, 1.0);
    out.indirect = vec4<f32>(current_indirect, 1.0);
    if MODE == MODE_RESET {
        return out;
    }

    // 1-2: reproject, and weigh the four texels around the previous position
    let clip = temporal.prev_clip_from_world * vec4<f32>(world, 1.0);
    if clip.w <= 0.0 {
        return out;
    }
    let ndc = clip.xy / clip.w;
    let at = vec2<f32>((ndc.x * 0.5 + 0.5) * sc.size.x, (0.5 - ndc.y * 0.5) * sc.size.y) - 0.5;
    let t0 = vec2<i32>(floor(at));
    let f = at - floor(at);
    // The plane test of a texel t at previous view distance g.z: the point
    // it saw, g.z · ray(t) in the previous view, lies within tolerance of
    // this pixel's tangent plane. In the previous view that distance is
    // g.z · dot(n', ray(t)) + dot(n, eye' - world), with n' this normal
    // turned into the previous view, and ray(t) is linear in t: a slope
    // per axis replaces a matrix product per texel.
    let r = temporal.prev_world_from_view;
    let n_prev = vec3<f32>(dot(n, r[0].xyz), dot(n, r[1].xyz), dot(n, r[2].xyz));
    let ray0 = previous_view_position(sc, t0, 1.0);
    let slope = vec2<f32>(
        n_prev.x * 2.0 * sc.inv_size.x / temporal.prev_proj_scale.x,
        -n_prev.y * 2.0 * sc.inv_size.y / temporal.prev_proj_scale.y,
    );
    let ray_dot0 = dot(n_prev, ray0);
    let offset = dot(n, r[3].xyz - world);
    let plane_tolerance = frame.blur_depth * distance;
    // The history holds the displayed pixels alone (not the guard band).
    let shown = load_display();
    // All four texels are read and weighed (0 where a test fails) rather
    // than skipped: a CPU rasteriser runs a skipped read under a mask at
    // the same cost, and the loop without exits runs unrolled.
    var history_d = vec4<f32>(0.0);
    var history_i = vec4<f32>(0.0);
    var weight = 0.0;
    for (var k = 0; k < 4; k++) {
        let step = vec2<i32>(k & 1, k >> 1);
        let t = t0 + step;
        let inside = is_displayed(shown, t);
        let tc = clamp(t, shown.min, shown.max);
        let bilinear = select(1.0 - f.x, f.x, step.x == 1) * select(1.0 - f.y, f.y, step.y == 1);
        let g = textureLoad(history_geometry, tc, 0);
        let ray_dot = ray_dot0 + f32(step.x) * slope.x + f32(step.y) * slope.y;
        let on_plane = abs(g.z * ray_dot + offset) <= plane_tolerance;
        let faces = dot(n, oct_decode(g.xy)) >= frame.blur_normal;
        let seen = inside && g.z > 0.0 && on_plane && faces && bilinear > 1e-4;
        let b = select(0.0, bilinear, seen);
        history_d += b * vec4<f32>(textureLoad(history_direct, tc, 0).rgb, g.w);
        if WITH_INDIRECT {
            history_i += b * textureLoad(history_indirect, tc, 0);
        }
        weight += b;
    }
    if weight < 0.01 {
        return out;
    }
    history_d /= weight;
    history_i /= weight;

    // 3-4: clamp to this frame's neighbourhood and blend. The history
    // keeps at most max_arc / (the angle this point's view direction turned
    // since the previous frame) frames: the estimate depends on the view,
    // and a history averaged over a wider arc holds what other poses saw
    // (a halo of an object's occlusion where another pose put it), which
    // the clamp to the noisy raw range does not catch. The sine of the
    // angle stands for it (the turns between frames are small).
    let turned = length(cross(normalize(world - m[3].xyz), normalize(world - r[3].xyz)));
    let kept = min(history_d.a, temporal.max_arc / max(turned, 1e-6));
    let count = min(kept + 1.0, MAX_COUNT);
    let w = max(1.0 / count, temporal.min_weight);
    out.geometry.w = count;
    // Seen from another pose, the screen-space estimate may differ: the
    // clamp bounds it.
    let albedo = textureLoad(albedo_tex, p, 0).rgb;
    let range_d = raw_range(direct_raw_tex, p, shown.min, shown.max);
    let d = blend(current_direct, history_d.rgb, range_d, albedo, w);
    var i = vec3<f32>(0.0);
    if WITH_INDIRECT {
        // bounce_stride is 1 or 2: a shift rather than an integer
        // division, which CPU rasterisers run one lane at a time
        let shift = vec2<u32>(frame.bounce_stride >> 1u);
        let range_i = raw_range(indirect_raw_tex, p >> shift, shown.min >> shift, shown.max >> shift);
        i = blend(current_indirect, history_i.rgb, range_i, albedo, w);
    }
    let seed = vec3<u32>(vec2<u32>(p), temporal.frame_index);
    let u = hash3(seed);
    out.direct = vec4<f32>(dither_to_half(d, u), 1.0);
    if WITH_INDIRECT {
        out.indirect = vec4<f32>(dither_to_half(i, other_half(u)), 1.0);
    }
    return out;
}
