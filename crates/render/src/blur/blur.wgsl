// Passes 4 and 6, geometry-aware blur. A separable 5-tap box with half
// weights at its ends, [½ 1 1 1 ½]: every phase of the 4-periodic
// interleaving pattern gets the same total weight, so the pattern cancels on
// flat regions, horizontally then vertically. Each tap's weight drops to
// zero when its surface leaves the centre's tangent plane (depth) or turns
// away from its normal, so nothing bleeds across edges. The vertical pass
// multiplies by the albedo the estimators left out.
//
// `direct` is blurred as the light its occluders take, O (every estimator
// writes that), never as the light itself: the vertical pass (BLUR_OCCLUDED)
// gives ρ · max(E(n)/π · intensity − O, 0), the unoccluded light of the
// pixel's own normal less the filtered occlusion. The unoccluded part is
// exact and noiseless, so filtering it would only smear the normals'
// detail (a scanned mesh's scales) across the kernel. The clamp comes after
// the filter: one set's occluded direction towards a bright region may take
// more than E(n)/π, the average of the interleaved sets does not.
//
// A half-resolution bounce is blurred the same way over its own texels
// (texel t weighed by the G-buffer at pixel 2t), then brought back to every
// pixel by `upsample_modulate`.

@group(1) @binding(0) var depth_tex: texture_depth_2d;
@group(1) @binding(1) var normal_tex: texture_2d<f32>;
@group(1) @binding(2) var albedo_tex: texture_2d<f32>;
@group(1) @binding(3) var input_tex: texture_2d<f32>;

// Blurs texel `t` of the input along `axis`; texel t stands for the pixel
// t · stride of the G-buffer (stride 2: half resolution).
fn blur_along(t: vec2<i32>, axis: vec2<i32>, stride: i32) -> vec4<f32> {
    let sc = load_screen();
    let p = t * stride;
    let depth = textureLoad(depth_tex, p, 0);
    if !has_geometry(sc, depth) {
        return vec4<f32>(0.0);
    }
    let pos = view_position(sc, p, depth);
    let n = textureLoad(normal_tex, p, 0).xyz;
    let plane_tolerance = frame.blur_depth * -pos.z;
    let normal_threshold = frame.blur_normal;
    // Only the texels of displayed pixels hold the signal (not the guard
    // band's).
    let shown = load_display();
    let min_texel = shown.min / stride;
    let max_texel = shown.max / stride;
    var sum = textureLoad(input_tex, t, 0);
    var weight = 1.0;
    for (var k = -2; k <= 2; k++) {
        if k == 0 {
            continue;
        }
        let u = t + axis * k;
        if any(u < min_texel) || any(u > max_texel) {
            continue;
        }
        let w = select(1.0, 0.5, abs(k) == 2) * geometry_weight(sc, pos, n, plane_tolerance, normal_threshold, u * stride).x;
        sum += textureLoad(input_tex, u, 0) * w;
        weight += w;
    }
    return sum / weight;
}

// How much the surface at pixel q belongs with the centre's (at pos, normal
// n), in x: 0 once it leaves the tangent plane by the tolerance or its normal
// turns past the threshold, rising linearly to 1. In y its distance from
// that plane (the largest float where q holds no geometry).
fn geometry_weight(sc: Screen, pos: vec3<f32>, n: vec3<f32>, plane_tolerance: f32, normal_threshold: f32, q: vec2<i32>) -> vec2<f32> {
    let q_depth = textureLoad(depth_tex, q, 0);
    if !has_geometry(sc, q_depth) {
        return vec2<f32>(0.0, 3.4e38);
    }
    let plane_distance = abs(dot(n, view_position(sc, q, q_depth) - pos));
    let w_depth = max(1.0 - plane_distance / plane_tolerance, 0.0);
    let cos_n = dot(n, textureLoad(normal_tex, q, 0).xyz);
    let w_normal = clamp((cos_n - normal_threshold) / (1.0 - normal_threshold), 0.0, 1.0);
    return vec2<f32>(w_depth * w_normal, plane_distance);
}

// The variants of one separable blur pass are pipeline constants, folded
// when the pipeline is compiled, so no variant pays for another's branches.
// Along y, else along x.
override BLUR_VERTICAL: bool = false;
// G-buffer pixels per input texel along each axis: 1, or 2 for a
// half-resolution signal (drawn into the top-left quarter of a full-size
// target, or into the half-size one).
override BLUR_STRIDE: i32 = 1;
// Multiply the albedo in (the last pass over a full-resolution signal).
override BLUR_MODULATE: bool = false;
// The signal is the light occluders take from `direct` (see the top).
override BLUR_OCCLUDED: bool = false;

// ρ times the light that a blurred signal `v` stands for at pixel p: with
// BLUR_OCCLUDED, p's unoccluded light less v, clamped at 0.
fn modulated(p: vec2<i32>, v: vec4<f32>) -> vec4<f32> {
    let albedo = textureLoad(albedo_tex, p, 0).rgb;
    if !BLUR_OCCLUDED {
        return vec4<f32>(max(v.rgb, vec3<f32>(0.0)) * albedo, v.a);
    }
    if !has_geometry(load_screen(), textureLoad(depth_tex, p, 0)) {
        return vec4<f32>(0.0);
    }
    let unoccluded = unoccluded_light(textureLoad(normal_tex, p, 0).xyz);
    return vec4<f32>(max(unoccluded - v.rgb, vec3<f32>(0.0)) * albedo, v.a);
}

@fragment
fn blur(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let t = vec2<i32>(frag.xy);
    let axis = select(vec2<i32>(1, 0), vec2<i32>(0, 1), BLUR_VERTICAL);
    let v = blur_along(t, axis, BLUR_STRIDE);
    if BLUR_MODULATE {
        return modulated(t, v);
    }
    return v;
}

// With the blur off: only the albedo is multiplied in (and, for `direct`,
// the occluded light taken from the unoccluded).
@fragment
fn modulate(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(frag.xy);
    return modulated(p, textureLoad(input_tex, p, 0));
}

// Half resolution back to every pixel, times the albedo. Pixel p lies at
// texel coordinate p / 2: its bilinear footprint is texel p / 2 (rounded
// down) and, on odd rows and columns, the next one. Each of those texels
// stands for pixel 2t, so its bilinear weight is scaled by how much 2t's
// surface belongs with p's (geometry_weight), which keeps the bounce of one
// surface off its neighbours. Where no texel does (a surface thinner than
// two pixels), the texel whose surface lies closest to p's tangent plane is
// taken.
@fragment
fn upsample_modulate(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(frag.xy);
    let sc = load_screen();
    let depth = textureLoad(depth_tex, p, 0);
    if !has_geometry(sc, depth) {
        return vec4<f32>(0.0);
    }
    let pos = view_position(sc, p, depth);
    let n = textureLoad(normal_tex, p, 0).xyz;
    let plane_tolerance = frame.blur_depth * -pos.z;
    let normal_threshold = frame.blur_normal;
    let max_texel = load_display().max / 2;
    let t0 = p / 2;
    let odd = p - t0 * 2;
    var sum = vec4<f32>(0.0);
    var weight = 0.0;
    var nearest = t0;
    var nearest_distance = 3.4e38;
    for (var k = 0; k < 4; k++) {
        let step = vec2<i32>(k & 1, k >> 1);
        let t = min(t0 + step * odd, max_texel);
        let bilinear = select(1.0, 0.5, odd.x == 1) * select(1.0, 0.5, odd.y == 1);
        let g = geometry_weight(sc, pos, n, plane_tolerance, normal_threshold, t * 2);
        if g.y < nearest_distance {
            nearest_distance = g.y;
            nearest = t;
        }
        let w = bilinear * g.x;
        sum += textureLoad(input_tex, t, 0) * w;
        weight += w;
    }
    var v = textureLoad(input_tex, nearest, 0);
    if weight > 1e-4 {
        v = sum / weight;
    }
    return modulated(p, v);
}
