// The far-field maps as the passes that read them see them (shadows/
// far_field.rs): the directions' tiles in the shadow atlas, group 3, and
// the factor F at a point. The `env-shadows` pass (far_field.wgsl) and
// layer 2's light (layers/layer2_light.wgsl) read them.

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
    // directions with maps, in all
    count: u32,
    // the sets they come in: direction k belongs to set k mod sets
    sets: u32,
    // pixels along a side of the tile of sets (1, 2 or 4)
    tile: u32,
    maps: array<FarFieldMap, 256>,
};

@group(3) @binding(0) var far_atlas: texture_depth_2d;
@group(3) @binding(1) var<uniform> far_field: FarField;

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

// The set of directions pixel `pixel` reads: its place in the tile of
// sets. The blur's [½ 1 1 1 ½] weights give every place in a 2 x 2 or
// 4 x 4 tile the same total, so the blurred factor averages the sets.
fn far_field_set(pixel: vec2<i32>) -> u32 {
    let t = i32(far_field.tile);
    let q = ((pixel % t) + t) % t;
    return u32(q.x + t * q.y);
}

// F at world point p (unit normal n) from the directions of set `first`
// (its first direction; every `sets`-th after it is in it too):
// Σ_k V_k E_k / Σ_k E_k per channel, E_k = P_k max(0, n·ω_k); 1 where no
// direction lights the point.
fn far_field_factor(p: vec3<f32>, n: vec3<f32>, first: u32) -> vec3<f32> {
    var seen = vec3<f32>(0.0);
    var total = vec3<f32>(0.0);
    for (var k = first; k < far_field.count; k += far_field.sets) {
        let m = far_field.maps[k];
        let w = dot(n, m.to_light.xyz);
        if w <= 0.0 {
            continue;
        }
        let e = m.power.rgb * w;
        total += e;
        seen += e * far_field_seen(m, p, n);
    }
    return select(vec3<f32>(1.0), seen / total, total > vec3<f32>(0.0));
}
