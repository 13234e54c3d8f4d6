// The `env-shadows` pass (shadows/far_field.rs): the far-field visibility
// factor F of `direct` per pixel, from the K environment directions' maps
// in the shadow atlas. Each map is read from P + r·ω (frame.radius; see
// far_field_seen), so occluders within r, which SSDO already counts, are
// skipped:
//   F = Σ_k V_k E_k / Σ_k E_k per channel, E_k = P_k max(0, n·ω_k).

@group(1) @binding(0) var depth_tex: texture_depth_2d;
@group(1) @binding(1) var normal_tex: texture_2d<f32>;

// shadows/far_field.rs FarFieldMapGpu, field for field.
struct FarFieldMap {
    // atlas texel x, texel y and depth of world point p: row · (p, 1)
    texel_from_world: array<vec4<f32>, 3>,
    // the tile's first and last texel centre
    texel_range: vec4<f32>,
    // unit world direction towards the region, w the lift along n
    to_light: vec4<f32>,
    // the region's power (rgb)
    power: vec4<f32>,
};

// shadows/far_field.rs FarFieldGpu, field for field.
struct FarField {
    count: u32,
    maps: array<FarFieldMap, 64>,
};

@group(2) @binding(0) var far_atlas: texture_depth_2d;
@group(2) @binding(1) var<uniform> far_field: FarField;

// Whether the receiver at world point p (unit normal n) is lit beyond r
// along direction k: the nearest texel of its orthographic tile at
// P + r·ω, lifted 1.5 texels along n, compared by hand (a plain texel
// read and uniform data: on a CPU rasteriser a compared tap through the
// lookups' storage buffers costs several times more). The texel's centre
// is up to √2/2 texel from the point, across which the receiver's own
// plane, tilted by θ from ω, changes depth by √2/2 · texel · tan θ; lifted
// r·cos θ + 1.5 texels off the plane, the point is in front of it by more
// than that at any θ, so the receiver never shadows itself (and the lift
// along n only moves it nearer the light, so occluders within r stay
// unseen).
fn far_field_seen(m: FarFieldMap, p: vec3<f32>, n: vec3<f32>) -> f32 {
    let q = vec4<f32>(p + m.to_light.xyz * frame.radius + n * m.to_light.w, 1.0);
    let xy = vec2<f32>(dot(m.texel_from_world[0], q), dot(m.texel_from_world[1], q));
    let texel = vec2<i32>(clamp(xy, m.texel_range.xy, m.texel_range.zw));
    return select(0.0, 1.0, dot(m.texel_from_world[2], q) <= textureLoad(far_atlas, texel, 0));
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
    var seen = vec3<f32>(0.0);
    var total = vec3<f32>(0.0);
    for (var k = 0u; k < far_field.count; k++) {
        let m = far_field.maps[k];
        let w = dot(world_n, m.to_light.xyz);
        if w <= 0.0 {
            continue;
        }
        let e = m.power.rgb * w;
        total += e;
        seen += e * far_field_seen(m, world_pos, world_n);
    }
    return vec4<f32>(select(vec3<f32>(1.0), seen / total, total > vec3<f32>(0.0)), 1.0);
}
