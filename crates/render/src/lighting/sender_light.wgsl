// Irradiance over π at a sender's point `pos` (the main camera's view
// space, unit normal n) from the point and directional lights and the
// environment's sun (× `environment_intensity`: environment light, which
// these senders would otherwise miss, their environment light being the
// residual's), each times the fraction of it the shadow maps say the point
// sees (the sun's by one hard tap: the bounce it feeds is a smooth term).
// Layer 2's senders (layers/layer2_light.wgsl) and the extra views'
// (views/geometry.wgsl) are lit by it; shadows/lookup.wgsl comes first.
fn sender_light(pos: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    let world_pos = (frame.world_from_view * vec4<f32>(pos, 1.0)).xyz;
    let world_n = normalize((frame.world_from_view * vec4<f32>(n, 0.0)).xyz);
    var e = vec3<f32>(0.0);
    for (var i = 0u; i < frame.light_count; i++) {
        let to_light = lights[i].position.xyz - pos;
        let d2 = max(dot(to_light, to_light), 1e-8);
        let n_dot_l = dot(n, to_light * inverseSqrt(d2));
        if n_dot_l <= 0.0 {
            continue;
        }
        let sl = shadow_lights[i];
        let seen = shadow_visibility(sl, world_pos, world_n, normalize(sl.geometry.xyz - world_pos));
        e += lights[i].intensity.rgb * frame.light_intensity * (seen * n_dot_l / d2);
    }
    let has_env_sun = env_sun_mapped();
    let suns = shadow_params.directional_count - u32(has_env_sun);
    for (var j = 0u; j < suns; j++) {
        let sl = shadow_lights[shadow_params.point_count + j];
        let l = normalize((frame.view_from_world * vec4<f32>(sl.geometry.xyz, 0.0)).xyz);
        let n_dot_l = dot(n, l);
        if n_dot_l <= 0.0 {
            continue;
        }
        let seen = shadow_visibility(sl, world_pos, world_n, sl.geometry.xyz);
        e += sl.color.rgb * frame.light_intensity * (seen * n_dot_l);
    }
    if has_env_sun {
        var sun = shadow_lights[shadow_params.point_count + suns];
        let n_dot_l = max(dot(n, normalize((frame.view_from_world * vec4<f32>(sun.geometry.xyz, 0.0)).xyz)), 0.0);
        // No size: the single tap, not the search and filter.
        sun.geometry.w = 0.0;
        let seen = shadow_visibility(sun, world_pos, world_n, sun.geometry.xyz);
        e += sun.color.rgb * frame.environment_intensity * (seen * n_dot_l);
    }
    return e / PI;
}

