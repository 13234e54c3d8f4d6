// The SSAO baseline, replacing passes 3 to 6: the same samples, occlusion
// test and interleaving as SSDO, but only the fraction of unoccluded samples
// survives, times the environment's irradiance around the normal:
//
//   A = 1 − (Σ occlusion_i) / N,   ambient = A · ρ · E(n) / π
//
// Written as what the occluders take, (1 − A) E(n)/π, without ρ: the blur
// filters it and subtracts it from the pixel's own E(n)/π, and multiplies
// ρ in (blur.wgsl). A is in alpha.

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
    return vec4<f32>((1.0 - a) * unoccluded_light(r.n), a);
}

// --method none: nothing occluded, so the blur's modulation leaves the
// unoccluded environment light, E(n) / π (ρ in the blur).
@fragment
fn unoccluded(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    return vec4<f32>(0.0, 0.0, 0.0, 1.0);
}
