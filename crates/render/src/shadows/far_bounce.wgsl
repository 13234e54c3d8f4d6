// `far-bounce-maps` (shadows/far_bounce.rs): one cell's map, the scene seen
// from far along the cell's centre direction c, orthographic and fitted to
// the scene's bounds. Only the faces that look back along some direction
// of the cell are drawn, n · c < sin β with β the cell's angular radius:
// those a receiver looking along the cell sees (a floor seen from a wall
// above it, the inside of a room's far wall); the rest would hide them. Each
// texel holds the radiance its face sends, shaded as the extra views shade
// their senders: albedo times, over π, the environment's irradiance around
// its normal, dimmed by the far-field shadows' factor there (1 without
// them), and the lights' (sender_light, shadowed). Follows gbuffer.wgsl,
// shadows/lookup.wgsl, lighting/sender_light.wgsl and
// shadows/far_field_maps.wgsl, prepended.

// shadows/far_bounce.rs FarBounceTargetGpu, field for field.
struct FarBounceTarget {
    // world to the map's clip space, depth reversed (1 nearest its eye)
    clip_from_world: mat4x4<f32>,
    // the cell's unit centre direction c, w sin β of its angular radius β
    toward: vec4<f32>,
    _pad: array<vec4<f32>, 11>,
};

@group(3) @binding(2) var<uniform> this_map: FarBounceTarget;

@vertex
fn far_bounce_vs(v: VertexIn) -> WorldVertexOut {
    return world_vertex(v, this_map.clip_from_world);
}

@fragment
fn far_bounce_fs(in: WorldVertexOut) -> @location(0) vec4<f32> {
    let nw = normalize(in.normal_world);
    if dot(nw, this_map.toward.xyz) >= this_map.toward.w {
        discard;
    }
    let n = normalize((frame.view_from_world * vec4<f32>(nw, 0.0)).xyz);
    let pos = (frame.view_from_world * vec4<f32>(in.world, 1.0)).xyz;
    // F over every set of far-field directions (the blur averages them on
    // screen; here each texel is drawn once).
    let sets = max(far_field.sets, 1u);
    var seen = vec3<f32>(0.0);
    for (var s = 0u; s < sets; s++) {
        seen += far_field_factor(in.world, nw, s);
    }
    let env = irradiance(n) * (seen / f32(sets)) * (frame.environment_intensity / PI);
    return vec4<f32>(surface_albedo(in.uv) * (env + sender_light(pos, n)), 1.0);
}
