// Pass 3, SSDO direct: environment light with directional visibility.
//
//   L_dir(P) = ρ/N · Σ_i L_in(ω_i) · V_i        (ω_i cosine-distributed)
//
// Sample S_i = P + λ_i ω_i is projected to the screen; it is occluded when it
// lies behind the surface seen there, which rises above P's tangent plane
// (find_occluder in occlusion.wgsl). L_in comes from the prefiltered cube
// level whose texel solid angle is 2π/(16 N), one direction's share of the 16
// interleaved sets the blur combines (sample_radiance).
//
// The sum is evaluated as the unoccluded light minus what the occluders
// take away, with the unoccluded part exact (the irradiance E(n)/π, the
// expectation of (1/N) Σ L_in(ω_i) for cosine-distributed ω_i):
//
//   L_dir(P) = ρ · (E(n)/π − (1/N) Σ_i L_in(ω_i) (1 − V_i))
//
// a control variate: the same expectation, no noise on open surfaces, and
// the environment is read only for occluded samples, so directional
// occlusion costs SSAO's sampling plus one lookup per occluder. With
// `lookup = sh` not even that: L_in is the SH radiance, quadratic in ω, so
// the loop only adds up occlusion-weighted moments of ω_i and the sum is
// evaluated once (sh_radiance_sum). The occluded sum is clamped at 0, which
// SH ringing could undercut, so L_dir never exceeds E(n)/π.
//
// The pass writes only what the occluders take, (1/N) Σ_i L_in(ω_i) (1 − V_i)
// · intensity: the blur filters that and subtracts it from the pixel's own
// E(n)/π after filtering (blur.wgsl), so the exact part keeps every
// normal's detail, and the clamp at 0 (one set's occluded direction towards
// a sun's glow can take more than a pixel's E(n)/π) applies to the average
// of the 16 interleaved sets. Written without the receiver's albedo ρ: the
// blur multiplies it in after filtering, so texture detail is not blurred.
// With `sun = screen` the sun is out of the environment the directions
// read and in E(n), and the pass adds what occluders take from it along
// its own direction (screen_sun_occluded in occlusion.wgsl).

// Group 1: bindings 0 to 2, the depth, normals and layer depths, are
// occlusion.wgsl's.

// The lookup is the pipeline constant LOOKUP (common.wgsl): with
// LOOKUP_SH the environment read per occluded sample compiles away, and
// with the others the moments do.
@fragment
fn main(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(frag.xy);
    let r = load_ambient_receiver(p);
    if !r.valid {
        return vec4<f32>(0.0);
    }
    let n_samples = frame.samples;
    let env = load_sample_environment();

    var taken = vec3<f32>(0.0);
    var moments = DirectionMoments(vec4<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0));
    for (var i = 0u; i < n_samples; i++) {
        let ray = receiver_sample(r, i);
        let occluder = search(r, ray);
        if LOOKUP == LOOKUP_SH {
            add_moments(&moments, ray.dir, occluder.weight);
        } else if occluder.weight > 0.0 {
            taken += sample_radiance(env, ray.dir) * occluder.weight;
        }
    }
    if LOOKUP == LOOKUP_SH {
        taken = sh_radiance_sum(moments);
    }
    let occluded = max(taken, vec3<f32>(0.0)) / f32(n_samples) + screen_sun_occluded(r);
    return vec4<f32>(occluded * frame.environment_intensity, 1.0);
}
