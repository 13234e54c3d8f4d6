// The SSAO baseline, replacing passes 3 to 6: the same samples, occlusion
// test and interleaving as SSDO, but only the fraction of unoccluded samples
// survives, times the environment's irradiance around the normal:
//
//   A = 1 − (Σ occlusion_i) / N,   ambient = A · ρ · E(n) / π
//
// Written without ρ (the blur multiplies it in).

// Group 1: binding 0 the depth (occlusion.wgsl), 1 the normals.
@group(1) @binding(1) var normal_tex: texture_2d<f32>;

@fragment
fn main(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(frag.xy);
    let sc = load_screen();
    let depth = textureLoad(depth_tex, p, 0);
    if !has_geometry(sc, depth) {
        return vec4<f32>(0.0);
    }
    let pos = view_position(sc, p, depth);
    let n = textureLoad(normal_tex, p, 0).xyz;
    let basis = tangent_frame(n);
    let n_samples = frame.samples;
    let first = sample_set(p) * n_samples;
    let radius = frame.radius;
    let view = camera_view(sc);
    let occ = load_occlusion();

    var occluded = 0.0;
    for (var i = 0u; i < n_samples; i++) {
        let smp = sample_sets[first + i];
        occluded += find_occluder(view, occ, pos, n, basis * smp.xyz, smp.w * radius).weight;
    }
    let a = 1.0 - occluded / f32(n_samples);
    let ambient = a * irradiance(n) * (frame.environment_intensity / PI);
    return vec4<f32>(ambient, a);
}

// --method none: unoccluded environment light, E(n) / π (ρ in the blur).
@fragment
fn unoccluded(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(frag.xy);
    var ambient = vec3<f32>(0.0);
    if has_geometry(load_screen(), textureLoad(depth_tex, p, 0)) {
        ambient = irradiance(textureLoad(normal_tex, p, 0).xyz) * (frame.environment_intensity / PI);
    }
    return vec4<f32>(ambient, 1.0);
}
