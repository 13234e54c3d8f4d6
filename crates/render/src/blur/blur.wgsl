// Passes 4 and 6, geometry-aware blur. A separable 5-tap box with half
// weights at its ends, [½ 1 1 1 ½]: every phase of the 4-periodic
// interleaving pattern gets the same total weight, so the pattern cancels on
// flat regions, horizontally then vertically. Each tap's weight drops to
// zero when its surface leaves the centre's tangent plane (depth) or turns
// away from its normal, so nothing bleeds across edges. The vertical pass
// multiplies by the albedo the estimators left out.

@group(1) @binding(0) var depth_tex: texture_depth_2d;
@group(1) @binding(1) var normal_tex: texture_2d<f32>;
@group(1) @binding(2) var albedo_tex: texture_2d<f32>;
@group(1) @binding(3) var input_tex: texture_2d<f32>;

fn blur_along(p: vec2<i32>, axis: vec2<i32>) -> vec4<f32> {
    let sc = load_screen();
    let depth = textureLoad(depth_tex, p, 0);
    if !has_geometry(sc, depth) {
        return vec4<f32>(0.0);
    }
    let pos = view_position(sc, p, depth);
    let n = textureLoad(normal_tex, p, 0).xyz;
    let plane_tolerance = frame.blur.x * -pos.z;
    let normal_threshold = frame.blur.y;
    let max_pixel = sc.max_pixel;
    var sum = textureLoad(input_tex, p, 0);
    var weight = 1.0;
    for (var k = -2; k <= 2; k++) {
        if k == 0 {
            continue;
        }
        let q = p + axis * k;
        if any(q < vec2<i32>(0)) || any(q > max_pixel) {
            continue;
        }
        let q_depth = textureLoad(depth_tex, q, 0);
        if !has_geometry(sc, q_depth) {
            continue;
        }
        let plane_distance = abs(dot(n, view_position(sc, q, q_depth) - pos));
        let w_depth = max(1.0 - plane_distance / plane_tolerance, 0.0);
        let cos_n = dot(n, textureLoad(normal_tex, q, 0).xyz);
        let w_normal = clamp((cos_n - normal_threshold) / (1.0 - normal_threshold), 0.0, 1.0);
        let w = select(1.0, 0.5, abs(k) == 2) * w_depth * w_normal;
        sum += textureLoad(input_tex, q, 0) * w;
        weight += w;
    }
    return sum / weight;
}

@fragment
fn horizontal(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    return blur_along(vec2<i32>(frag.xy), vec2<i32>(1, 0));
}

@fragment
fn vertical_modulate(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(frag.xy);
    let albedo = textureLoad(albedo_tex, p, 0).rgb;
    let v = blur_along(p, vec2<i32>(0, 1));
    return vec4<f32>(v.rgb * albedo, v.a);
}

// With the blur off: only the albedo is multiplied in.
@fragment
fn modulate(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(frag.xy);
    let albedo = textureLoad(albedo_tex, p, 0).rgb;
    let v = textureLoad(input_tex, p, 0);
    return vec4<f32>(v.rgb * albedo, v.a);
}
