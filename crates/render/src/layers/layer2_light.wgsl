// `layer2-light`, after the layer passes: the diffuse radiance layer 2
// sends in the bounce, once per texel of the bounce's resolution. Albedo
// times, over π, the irradiance of the environment (the SH; screen space
// cannot see its occlusion behind layer 1, so the far-field factor F of
// shadows/far_field_maps.wgsl is all of it, when `env_shadows` is on, as
// layer 1's senders get F on `direct`) and of the point and directional
// lights, each times the fraction of it the shadow maps say the point sees
// (shadows/lookup.wgsl, prepended, with SOFT_SHADOWS off: one filtered tap
// per light, no blocker search; the bounce it feeds is a smooth term). The
// environment's sun, where one is split off, is among those lights
// (sender_light.wgsl), as it is among layer 1's senders' light.
//
// At half resolution (frame.sender2_stride = 2, the bounce's
// `indirect_resolution = half`) texel t stands for the 2 x 2 block of
// pixels from 2t: the bounce reads its sender at pixel q from texel q / 2.
// It lights the first pixel of the block that has a layer 2 (a sender the
// search finds at q has one at q, so its block is never empty): a quarter
// of the lookups, for a sender read at most one pixel off.

// The far-field factor: compiled in only where `env_shadows` is on.
override FAR_FIELD: bool = false;

// The layer-depth target (b: layer 2) and layer 2's surface as the layer-2
// pass left it (x its normal_code, yzw its albedo).
@group(1) @binding(0) var layer_depths: texture_2d<f32>;
@group(1) @binding(1) var layer2_surface: texture_2d<f32>;

// targets.rs SENDER2_FORMAT: x the normal's code, yzw the radiance; 0
// where there is no layer 2.
@fragment
fn main(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let sc = load_screen();
    let stride = i32(frame.sender2_stride);
    let last = vec2<i32>(frame.size) - 1;
    var p = vec2<i32>(frag.xy) * stride;
    var depth = textureLoad(layer_depths, p, 0).b;
    for (var k = 1; k < stride * stride && !has_geometry(sc, depth); k++) {
        let q = min(p + vec2<i32>(k & 1, k >> 1u), last);
        let d = textureLoad(layer_depths, q, 0).b;
        if has_geometry(sc, d) {
            p = q;
            depth = d;
        }
    }
    if !has_geometry(sc, depth) {
        return vec4<f32>(0.0);
    }
    let surface = textureLoad(layer2_surface, p, 0);
    let n = decode_normal(surface.x);
    let pos = view_position(sc, p, depth);
    var sky = irradiance(n) * (frame.environment_intensity / PI);
    if FAR_FIELD {
        let world_pos = (frame.world_from_view * vec4<f32>(pos, 1.0)).xyz;
        let world_n = normalize((frame.world_from_view * vec4<f32>(n, 0.0)).xyz);
        // By the texel's own place (pixel 2t would give one set at stride
        // 2): the bounce's reads mix the texels' sets.
        sky *= far_field_factor(world_pos, world_n, far_field_set(vec2<i32>(frag.xy)));
    }
    return vec4<f32>(surface.x, surface.yzw * (sky + sender_light(pos, n)));
}
