// Pass 3, SSDO direct: environment light with directional visibility.
//
//   L_dir(P) = ρ/N · Σ_i L_in(ω_i) · V_i        (ω_i cosine-distributed)
//
// Sample S_i = P + λ_i ω_i is projected to the screen; it is occluded when it
// lies behind the surface seen there, which rises above P's tangent plane
// (occlusion_weight in common.wgsl). L_in comes from the prefiltered cube
// level whose texel solid angle matches one sample's 2π/N (sample_radiance).
//
// The sum is evaluated as the unoccluded light minus what the occluders
// take away, with the unoccluded part exact (the SH irradiance E(n)/π, the
// expectation of (1/N) Σ L_in(ω_i) for cosine-distributed ω_i):
//
//   L_dir(P) = ρ · max(E(n)/π − (1/N) Σ_i L_in(ω_i) (1 − V_i), 0)
//
// a control variate: the same expectation, no noise on open surfaces, and
// the environment is read only for occluded samples, so directional
// occlusion costs SSAO's sampling plus one lookup per occluder. With
// `lookup = sh` not even that: L_in is the SH radiance, quadratic in ω, so
// the loop only adds up occlusion-weighted moments of ω_i and the sum is
// evaluated once (sh_radiance_sum). The occluded sum is clamped at 0, which
// SH ringing could undercut, so L_dir stays within [0, E(n)/π]. Written
// without the receiver's albedo ρ: the blur multiplies it in after
// filtering, so texture detail is not blurred.

@group(1) @binding(0) var depth_tex: texture_depth_2d;
@group(1) @binding(1) var normal_tex: texture_2d<f32>;

// `lookup = cube | map`: an environment read per occluded sample.
@fragment
fn main(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    return direct_light(frag, false);
}

// `lookup = sh`: moments only. A separate entry point, not a uniform branch:
// CPU rasterisers run both sides of a branch under a mask, so the per-sample
// read would still be paid.
@fragment
fn main_sh(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    return direct_light(frag, true);
}

fn direct_light(frag: vec4<f32>, sh_lookup: bool) -> vec4<f32> {
    let p = vec2<i32>(frag.xy);
    let sc = load_screen();
    let depth = textureLoad(depth_tex, p, 0);
    if !has_geometry(sc, depth) {
        return vec4<f32>(0.0);
    }
    let pos = view_position(sc, p, depth);
    let n = textureLoad(normal_tex, p, 0).xyz;
    let basis = tangent_frame(n);
    let n_samples = frame.counts.x;
    let first = sample_set(p) * n_samples;
    let radius = frame.ssdo.x;
    let occ = load_occlusion();
    let env = load_sample_environment();

    var taken = vec3<f32>(0.0);
    var moments = DirectionMoments(vec4<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0));
    for (var i = 0u; i < n_samples; i++) {
        let smp = sample_sets[first + i];
        let dir = basis * smp.xyz;
        let s = pos + dir * (smp.w * radius);
        if s.z >= 0.0 {
            continue;
        }
        let qi = project_to_pixel(sc, s);
        if qi.x < 0 {
            continue;
        }
        let q_depth = textureLoad(depth_tex, qi, 0);
        if !has_geometry(sc, q_depth) {
            continue;
        }
        let occlusion = occlusion_weight(occ, pos, n, s, view_position(sc, qi, q_depth));
        if sh_lookup {
            add_moments(&moments, dir, occlusion);
        } else if occlusion > 0.0 {
            taken += sample_radiance(env, dir) * occlusion;
        }
    }
    if sh_lookup {
        taken = sh_radiance_sum(moments);
    }
    taken = max(taken, vec3<f32>(0.0));
    let l_dir = max(irradiance(n) / PI - taken / f32(n_samples), vec3<f32>(0.0)) * frame.scale.x;
    return vec4<f32>(l_dir, 1.0);
}
