// The SSAO baseline, replacing passes 3 to 6: the same samples, occlusion
// test and interleaving as SSDO, but only the fraction of unoccluded samples
// survives, times the environment's irradiance around the normal:
//
//   A = 1 − (Σ occlusion_i) / N,   ambient = A · ρ · E(n) / π
//
// Written without ρ (the blur multiplies it in).

// Group 1: bindings 0 to 2, the depth, normals and layer depths, are
// occlusion.wgsl's.

@fragment
fn main(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(frag.xy);
    let r = load_ambient_receiver(p);
    if !r.valid {
        return vec4<f32>(0.0);
    }
    let n_samples = frame.samples;
    var occluded = 0.0;
    for (var i = 0u; i < n_samples; i++) {
        occluded += search(r, receiver_sample(r, i)).weight;
    }
    let a = 1.0 - occluded / f32(n_samples);
    let ambient = a * irradiance(r.n) * (frame.environment_intensity / PI);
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
