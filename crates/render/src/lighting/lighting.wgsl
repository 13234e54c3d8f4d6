// Pass 2, lighting: Blinn-Phong from every point and directional light,
// each times the fraction of it the shadow maps say the pixel sees
// (shadows/lookup.wgsl, prepended) and, for a shadowed light, the contact
// shadow's march (shadows/contact.wgsl). Diffuse and specular go to separate
// targets: the bounce pass needs the diffuse part alone as its sender
// radiance, so the senders' light is shadowed too.

@group(1) @binding(0) var depth_tex: texture_depth_2d;
@group(1) @binding(1) var normal_tex: texture_2d<f32>;
@group(1) @binding(2) var albedo_tex: texture_2d<f32>;
// The far-field factor (shadows/far_field.wgsl), drawn before this pass:
// the guard band's stand-in for `direct` is shadowed by it as `direct` is.
@group(1) @binding(3) var far_field_tex: texture_2d<f32>;

// Pipeline constant (mod.rs LightingVariant): the scene has directional
// lights.
override DIRECTIONAL_LIGHTS: bool = true;

struct LightOut {
    @location(0) diffuse: vec4<f32>,
    @location(1) specular: vec4<f32>,
    // The environment's sun (env/sun.rs), diffuse only: environment light,
    // which composite adds to `direct`.
    @location(2) env_sun: vec4<f32>,
};

@fragment
fn main(@builtin(position) frag: vec4<f32>) -> LightOut {
    let p = vec2<i32>(frag.xy);
    let sc = load_screen();
    let depth = textureLoad(depth_tex, p, 0);
    var diffuse = vec3<f32>(0.0);
    var specular = vec3<f32>(0.0);
    var env_sun = vec3<f32>(0.0);
    if has_geometry(sc, depth) {
        let pos = view_position(sc, p, depth);
        let ns = textureLoad(normal_tex, p, 0);
        let n = ns.xyz;
        let shininess = ns.w;
        let albedo = textureLoad(albedo_tex, p, 0);
        let v = normalize(-pos);
        // World space, for the shadow lookups.
        let world_pos = (frame.world_from_view * vec4<f32>(pos, 1.0)).xyz;
        let world_n = normalize((frame.world_from_view * vec4<f32>(n, 0.0)).xyz);
        // Energy-normalised Blinn-Phong lobe.
        let spec_norm = albedo.a * (shininess + 8.0) / (8.0 * PI);
        for (var i = 0u; i < frame.light_count; i++) {
            let to_light = lights[i].position.xyz - pos;
            let d2 = max(dot(to_light, to_light), 1e-8);
            let l = to_light * inverseSqrt(d2);
            let n_dot_l = dot(n, l);
            if n_dot_l <= 0.0 {
                continue;
            }
            let sl = shadow_lights[i];
            let world_l = normalize(sl.geometry.xyz - world_pos);
            var seen = 1.0;
            if SHADOW_MAPS {
                seen = shadow_visibility(sl, world_pos, world_n, world_l);
                if CONTACT_SHADOWS && seen > 0.0 && sl.first_tile != NO_TILE {
                    seen *= contact_visibility(sc, pos, n, l, sqrt(d2));
                }
            }
            if seen <= 0.0 {
                continue;
            }
            let irradiance = lights[i].intensity.rgb * frame.light_intensity * (seen * n_dot_l / d2);
            let h = normalize(l + v);
            diffuse += albedo.rgb / PI * irradiance;
            specular += spec_norm * pow(max(dot(n, h), 0.0), shininess) * irradiance;
        }
        for (var j = 0u; DIRECTIONAL_LIGHTS && j < shadow_params.directional_count; j++) {
            let sl = shadow_lights[shadow_params.point_count + j];
            let l = normalize((frame.view_from_world * vec4<f32>(sl.geometry.xyz, 0.0)).xyz);
            let n_dot_l = dot(n, l);
            if n_dot_l <= 0.0 {
                continue;
            }
            // The environment's sun (env/sun.rs) is the last one: the sky's
            // disc is 5.5° across, its contact shadow is mostly penumbra, so
            // it skips the march.
            let is_env_sun = frame.env_sun_radiance.w > 0.5 && j + 1u == shadow_params.directional_count;
            var seen = 1.0;
            if SHADOW_MAPS {
                seen = shadow_visibility(sl, world_pos, world_n, sl.geometry.xyz);
                if CONTACT_SHADOWS && seen > 0.0 && sl.first_tile != NO_TILE && !is_env_sun {
                    seen *= contact_visibility(sc, pos, n, l, 1e30);
                }
            }
            if seen <= 0.0 {
                continue;
            }
            if is_env_sun {
                env_sun = albedo.rgb / PI * sl.color.rgb * frame.environment_intensity * (seen * n_dot_l);
                continue;
            }
            let irradiance = sl.color.rgb * frame.light_intensity * (seen * n_dot_l);
            let h = normalize(l + v);
            diffuse += albedo.rgb / PI * irradiance;
            specular += spec_norm * pow(max(dot(n, h), 0.0), shininess) * irradiance;
        }
        // In the guard band (views/mod.rs) no later pass computes `direct`,
        // which the bounce adds to a sender's light: the unoccluded
        // environment light stands in for it there, as for layer 2's
        // senders (only the bounce reads the band's light).
        if !is_displayed(load_display(), p) {
            var stand_in = albedo.rgb * irradiance(n) * (frame.environment_intensity / PI);
            if frame.far_field.x != 0u {
                stand_in *= textureLoad(far_field_tex, p, 0).rgb;
            }
            diffuse += stand_in;
        }
    }
    return LightOut(vec4<f32>(diffuse, 1.0), vec4<f32>(specular, 1.0), vec4<f32>(env_sun, 1.0));
}
