// `geometry-views`: the scene rasterised from one extra view (views/
// cameras.rs) into its layer of the views' G-buffer: depth, the normal in
// the main camera's view space (facing this view's camera: surfaces are
// two-sided) and the radiance the surface sends in the bounce, a cheap
// forward shading matching what the main frame gives its senders: albedo
// times, over π, the unoccluded environment's irradiance (the SH) and the
// lights' (sender_light, shadowed as the shadow maps say). Follows
// gbuffer.wgsl (material, vertex layout) and shadows/lookup.wgsl and
// lighting/sender_light.wgsl, prepended.

// The view being rendered (views/extra.rs, its entry of the views' uniforms).
@group(3) @binding(0) var<uniform> this_view: ExtraView;

@vertex
fn views_vs(v: VertexIn) -> WorldVertexOut {
    return world_vertex(v, this_view.clip_from_world);
}

struct ViewOut {
    // unit normal, the main camera's view space
    @location(0) normal: vec4<f32>,
    // outgoing diffuse radiance
    @location(1) radiance: vec4<f32>,
};

@fragment
fn views_fs(in: WorldVertexOut, @builtin(front_facing) front: bool) -> ViewOut {
    let nw = normalize(in.normal_world);
    let n = normalize((frame.view_from_world * vec4<f32>(select(-nw, nw, front), 0.0)).xyz);
    let pos = (frame.view_from_world * vec4<f32>(in.world, 1.0)).xyz;
    let e = irradiance(n) * (frame.environment_intensity / PI) + sender_light(pos, n);
    return ViewOut(vec4<f32>(n, 1.0), vec4<f32>(surface_albedo(in.uv) * e, 1.0));
}
