// The `env-shadows` pass (shadows/far_field.rs): the far-field visibility
// factor F of `direct` per pixel, from the K environment directions' maps
// in the shadow atlas. Each map is read from P + r·ω (frame.radius; see
// far_field_seen), so occluders within r, which SSDO already counts, are
// skipped:
//   F = Σ_k V_k E_k / Σ_k E_k per channel, E_k = P_k max(0, n·ω_k),
// over the pixel's set of directions (far_field_set); with more than one
// set the blur that follows averages them.

@group(1) @binding(0) var depth_tex: texture_depth_2d;
@group(1) @binding(1) var normal_tex: texture_2d<f32>;

@fragment
fn main(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(frag.xy);
    let sc = load_screen();
    let depth = textureLoad(depth_tex, p, 0);
    if !has_geometry(sc, depth) {
        return vec4<f32>(1.0);
    }
    let pos = view_position(sc, p, depth);
    let n = textureLoad(normal_tex, p, 0).xyz;
    let world_pos = (frame.world_from_view * vec4<f32>(pos, 1.0)).xyz;
    let world_n = normalize((frame.world_from_view * vec4<f32>(n, 0.0)).xyz);
    return vec4<f32>(far_field_factor(world_pos, world_n, far_field_set(p)), 1.0);
}
