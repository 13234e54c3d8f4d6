// The `env-shadows` pass (shadows/far_field.rs): the far-field visibility
// factor F of `direct` per pixel, from the K environment directions' maps
// in the shadow atlas. Each map is read from P + r·ω (frame.radius; see
// far_field_seen), so occluders within r, which SSDO already counts, are
// skipped:
//   F = Σ_k V_k E_k / Σ_k E_k per channel, E_k = P_k max(0, n·ω_k).
// Prepended: lookup.wgsl (bind group 2).

@group(1) @binding(0) var depth_tex: texture_depth_2d;
@group(1) @binding(1) var normal_tex: texture_2d<f32>;

// Whether the receiver at world point p (unit normal n) is lit beyond r
// along the direction light `sl` stands for: one bilinear compared tap of
// its orthographic tile at P + r·ω, lifted 1.5 texels along n. The tap
// reads texels up to √2 apart, across which the receiver's own plane, tilted
// by θ from ω, changes depth by √2 · texel · tan θ; lifted r·cos θ + 1.5
// texels off the plane, the point is in front of it by more than that at
// any θ, so the receiver never shadows itself (and the lift along n only
// moves it nearer the light, so occluders within r stay unseen).
fn far_field_seen(sl: ShadowLight, p: vec3<f32>, n: vec3<f32>) -> f32 {
    let t = shadow_tiles[sl.first_tile];
    let q = p + sl.geometry.xyz * frame.radius + n * (1.5 * t.depth.w);
    let c = tile_project(t, q);
    return textureSampleCompareLevel(shadow_atlas, shadow_sampler, clamp_to_tile(t, c.xy), c.z);
}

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
    let first = shadow_params.point_count + shadow_params.directional_count;
    var seen = vec3<f32>(0.0);
    var total = vec3<f32>(0.0);
    for (var k = 0u; k < shadow_params.env_count; k++) {
        let sl = shadow_lights[first + k];
        let w = dot(world_n, sl.geometry.xyz);
        if w <= 0.0 {
            continue;
        }
        let e = sl.color.rgb * w;
        total += e;
        seen += e * far_field_seen(sl, world_pos, world_n);
    }
    return vec4<f32>(select(vec3<f32>(1.0), seen / total, total > vec3<f32>(0.0)), 1.0);
}
