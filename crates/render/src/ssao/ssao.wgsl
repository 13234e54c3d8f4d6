// The SSAO baseline, replacing passes 3 to 6: the same samples, occlusion
// test and interleaving as SSDO, but only the fraction of unoccluded samples
// survives, times the environment's irradiance around the normal:
//
//   A = 1 − (Σ occlusion_i) / N,   ambient = A · ρ · E(n) / π
//
// Written without ρ (the blur multiplies it in).

@group(1) @binding(0) var depth_tex: texture_depth_2d;
@group(1) @binding(1) var normal_tex: texture_2d<f32>;

@fragment
fn main(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(frag.xy);
    let depth = textureLoad(depth_tex, p, 0);
    if !has_geometry(depth) {
        return vec4<f32>(0.0);
    }
    let pos = view_position(p, depth);
    let n = textureLoad(normal_tex, p, 0).xyz;
    let basis = tangent_frame(n);
    let n_samples = frame.counts.x;
    let first = sample_set(p) * n_samples;
    let radius = frame.ssdo.x;
    let max_pixel = vec2<i32>(frame.size.xy) - 1;

    var occluded = 0.0;
    for (var i = 0u; i < n_samples; i++) {
        let smp = sample_sets[first + i];
        let s = pos + (basis * smp.xyz) * (smp.w * radius);
        if s.z < 0.0 {
            let qi = vec2<i32>(floor(project_to_pixel(s)));
            if all(qi >= vec2<i32>(0)) && all(qi <= max_pixel) {
                let q_depth = textureLoad(depth_tex, qi, 0);
                if has_geometry(q_depth) {
                    occluded += occlusion_weight(pos, n, s, view_position(qi, q_depth));
                }
            }
        }
    }
    let a = 1.0 - occluded / f32(n_samples);
    let ambient = a * irradiance(n) * (frame.scale.x / PI);
    return vec4<f32>(ambient, a);
}

// --method none: unoccluded environment light, E(n) / π (ρ in the blur).
@fragment
fn unoccluded(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(frag.xy);
    let depth = textureLoad(depth_tex, p, 0);
    var ambient = vec3<f32>(0.0);
    if has_geometry(depth) {
        ambient = irradiance(textureLoad(normal_tex, p, 0).xyz) * (frame.scale.x / PI);
    }
    return vec4<f32>(ambient, 1.0);
}
