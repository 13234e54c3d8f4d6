// `layer2-light`, after the layer passes: the diffuse radiance layer 2
// sends in the bounce, once per pixel. Albedo times, over π, the
// irradiance of the unoccluded environment (the SH; its occlusion is what
// screen space cannot see behind layer 1) and of the point and directional
// lights, each times the fraction of it the shadow maps say the point sees
// (shadows/lookup.wgsl, prepended, with SOFT_SHADOWS off: one filtered tap
// per light, no blocker search; the bounce it feeds is a smooth term). The
// environment's sun, where one is split off, is left out as it is from
// layer 1's senders (it joins `direct` only in the composite).

// The layer-depth target (b: layer 2) and layer 2's surface as the layer-2
// pass left it (x its normal_code, yzw its albedo).
@group(1) @binding(0) var layer_depths: texture_2d<f32>;
@group(1) @binding(1) var layer2_surface: texture_2d<f32>;

// targets.rs SENDER2_FORMAT: x the normal's code, yzw the radiance; 0
// where there is no layer 2.
@fragment
fn main(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(frag.xy);
    let sc = load_screen();
    let depth = textureLoad(layer_depths, p, 0).b;
    if !has_geometry(sc, depth) {
        return vec4<f32>(0.0);
    }
    let surface = textureLoad(layer2_surface, p, 0);
    let n = decode_normal(surface.x);
    let pos = view_position(sc, p, depth);
    let e = irradiance(n) * (frame.environment_intensity / PI) + sender_light(pos, n);
    return vec4<f32>(surface.x, surface.yzw * e);
}
