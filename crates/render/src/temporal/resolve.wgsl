// The second half of the temporal pass (temporal.wgsl): the accumulated
// terms into `direct` and `indirect`, alpha 1 on geometry and 0 elsewhere as
// the blur leaves them.

@group(1) @binding(0) var accumulated_direct: texture_2d<f32>;
@group(1) @binding(1) var accumulated_indirect: texture_2d<f32>;
@group(1) @binding(2) var accumulated_geometry: texture_2d<f32>;

struct Resolved {
    @location(0) direct: vec4<f32>,
    @location(1) indirect: vec4<f32>,
};

fn coverage(p: vec2<i32>) -> f32 {
    return select(0.0, 1.0, textureLoad(accumulated_geometry, p, 0).w > 0.0);
}

@fragment
fn resolve(@builtin(position) frag: vec4<f32>) -> Resolved {
    let p = vec2<i32>(frag.xy);
    let a = coverage(p);
    return Resolved(
        vec4<f32>(textureLoad(accumulated_direct, p, 0).rgb, a),
        vec4<f32>(textureLoad(accumulated_indirect, p, 0).rgb, a),
    );
}

@fragment
fn resolve_direct(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(frag.xy);
    return vec4<f32>(textureLoad(accumulated_direct, p, 0).rgb, coverage(p));
}
