// The temporal pass: each frame's blurred `direct` and `indirect` blended
// with the previous frames', reprojected. For every pixel with geometry:
//   1. its world-space point goes through the previous frame's
//      view-projection to a position in the previous image;
//   2. the four history texels around that position are weighed
//      bilinearly, each only where the surface it saw lies in this pixel's
//      tangent plane and faces its way (the blur's tolerances, blur_depth and
//      blur_normal): a disocclusion finds no texel and starts afresh;
//   3. the history is clamped to the range of this frame's raw estimates in
//      the 3 x 3 neighbourhood (times this pixel's albedo, as the blur
//      multiplies it), so a history that no longer fits is pulled back;
//   4. the k-th frame since that pixel's reset weighs max(1/k, min_weight).
// The accumulated values (alpha: k) and the geometry they were seen on go to
// the history targets; `resolve` copies the values to `direct` and
// `indirect`, which composite and the application read.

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
// the previous frame's accumulated terms (alpha: frames accumulated) and
// the geometry they were seen on (world normal, view distance; 0: none)
@group(1) @binding(8) var history_direct: texture_2d<f32>;
@group(1) @binding(9) var history_indirect: texture_2d<f32>;
@group(1) @binding(10) var history_geometry: texture_2d<f32>;

// The bounce ran this frame (a pipeline constant: without it the indirect
// reads are compiled out).
override WITH_INDIRECT: bool = true;

// Largest frame count kept: beyond 1 / min_weight it no longer matters.
const MAX_COUNT: f32 = 4096.0;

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

// min (in the first) and max (in the second) of a raw estimate over the
// 3 x 3 texels around t (texel t stands for pixel t · stride).
fn raw_range(tex: texture_2d<f32>, t: vec2<i32>, max_texel: vec2<i32>) -> array<vec3<f32>, 2> {
    var lo = vec3<f32>(3.4e38);
    var hi = vec3<f32>(0.0);
    for (var dy = -1; dy <= 1; dy++) {
        for (var dx = -1; dx <= 1; dx++) {
            let u = clamp(t + vec2<i32>(dx, dy), vec2<i32>(0), max_texel);
            let v = textureLoad(tex, u, 0).rgb;
            lo = min(lo, v);
            hi = max(hi, v);
        }
    }
    return array<vec3<f32>, 2>(lo, hi);
}

fn blend(current: vec3<f32>, history: vec3<f32>, range: array<vec3<f32>, 2>, albedo: vec3<f32>, w: f32) -> vec3<f32> {
    let lo = min(range[0] * albedo, current);
    let hi = max(range[1] * albedo, current);
    return mix(clamp(history, lo, hi), current, w);
}

@fragment
fn accumulate(@builtin(position) frag: vec4<f32>) -> Accumulated {
    let p = vec2<i32>(frag.xy);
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
    out.geometry = vec4<f32>(n, distance);

    let current_direct = textureLoad(direct_tex, p, 0).rgb;
    var current_indirect = vec3<f32>(0.0);
    if WITH_INDIRECT {
        current_indirect = textureLoad(indirect_tex, p, 0).rgb;
    }
    out.direct = vec4<f32>(current_direct, 1.0);
    out.indirect = vec4<f32>(current_indirect, 1.0);
    if temporal.has_history == 0u {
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
    let plane_tolerance = frame.blur_depth * distance;
    var history_d = vec4<f32>(0.0);
    var history_i = vec4<f32>(0.0);
    var weight = 0.0;
    for (var k = 0; k < 4; k++) {
        let step = vec2<i32>(k & 1, k >> 1);
        let t = t0 + step;
        let bilinear = select(1.0 - f.x, f.x, step.x == 1) * select(1.0 - f.y, f.y, step.y == 1);
        if bilinear <= 1e-4 || any(t < vec2<i32>(0)) || any(t > sc.max_pixel) {
            continue;
        }
        let g = textureLoad(history_geometry, t, 0);
        if g.w <= 0.0 {
            continue;
        }
        let q = (temporal.prev_world_from_view * vec4<f32>(previous_view_position(sc, t, g.w), 1.0)).xyz;
        if abs(dot(n, q - world)) > plane_tolerance || dot(n, g.xyz) < frame.blur_normal {
            continue;
        }
        history_d += bilinear * textureLoad(history_direct, t, 0);
        if WITH_INDIRECT {
            history_i += bilinear * textureLoad(history_indirect, t, 0);
        }
        weight += bilinear;
    }
    if weight < 0.01 {
        return out;
    }
    history_d /= weight;
    history_i /= weight;

    // 3-4: clamp to this frame's neighbourhood and blend
    let count = min(history_d.a + 1.0, MAX_COUNT);
    let w = max(1.0 / count, temporal.min_weight);
    let albedo = textureLoad(albedo_tex, p, 0).rgb;
    let range_d = raw_range(direct_raw_tex, p, sc.max_pixel);
    out.direct = vec4<f32>(blend(current_direct, history_d.rgb, range_d, albedo, w), count);
    if WITH_INDIRECT {
        let stride = i32(frame.bounce_stride);
        let range_i = raw_range(indirect_raw_tex, p / stride, sc.max_pixel / stride);
        out.indirect = vec4<f32>(blend(current_indirect, history_i.rgb, range_i, albedo, w), count);
    }
    return out;
}
