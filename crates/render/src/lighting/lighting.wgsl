// Pass 2, lighting: Blinn-Phong from every point and directional light,
// each times the fraction of it the shadow maps say the pixel sees
// (shadows/lookup.wgsl, prepended) and, for a shadowed light, the contact
// shadow's march (shadows/contact.wgsl). Three targets: `light` (diffuse
// and specular, the view), the senders' light the bounce reads (the
// diffuse part alone, shadowed, and the environment sun's diffuse light:
// the sun lights senders as the rest of the environment does through
// `direct`), and the environment sun's diffuse light alone, which
// composite adds to `direct`.

@group(1) @binding(0) var depth_tex: texture_depth_2d;
@group(1) @binding(1) var normal_tex: texture_2d<f32>;
@group(1) @binding(2) var albedo_tex: texture_2d<f32>;
// The far-field factor (shadows/far_field.wgsl), drawn before this pass:
// the guard band's stand-in for `direct` is shadowed by it as `direct` is.
@group(1) @binding(3) var far_field_tex: texture_2d<f32>;
// The environment sun's visibility per 2 x 2 block and the depth it was
// computed at (shadows/sun_shadow.rs), drawn before this pass.
@group(1) @binding(4) var sun_shadow_tex: texture_2d<f32>;

// Pipeline constants (mod.rs LightingVariant): the scene has directional
// lights (the environment's sun aside); the environment's sun was taken
// out.
override DIRECTIONAL_LIGHTS: bool = true;
override ENV_SUN: bool = true;

struct LightOut {
    // The senders' light: the lights' diffuse light and the environment
    // sun's.
    @location(0) senders: vec4<f32>,
    // The `light` view: the lights' diffuse and specular light.
    @location(1) light: vec4<f32>,
    // The environment's sun (env/sun.rs), diffuse only: environment light,
    // which composite adds to `direct`.
    @location(2) env_sun: vec4<f32>,
};

// The environment sun's visibility at pixel p (view position pos, unit
// normal n), upsampled from the `sun-shadow` target: the bilinear weights
// of the four block texels around p, each kept only where the pixel the
// texel was computed at lies on p's plane (within 1 % of p's depth), so the
// shadow does not leak across depth edges. A pixel at a block's top-left
// corner reads its own value.
fn env_sun_seen(sc: Screen, p: vec2<i32>, pos: vec3<f32>, n: vec3<f32>) -> f32 {
    let last = vec2<i32>(textureDimensions(sun_shadow_tex)) - 1;
    let base = p / 2;
    let f = vec2<f32>(p - base * 2) * 0.5;
    let tolerance = 0.01 * abs(pos.z);
    var sum = 0.0;
    var total = 0.0;
    for (var k = 0; k < 4; k++) {
        let o = vec2<i32>(k & 1, k >> 1u);
        let h = min(base + o, last);
        let s = textureLoad(sun_shadow_tex, h, 0);
        let w = select(1.0 - f.x, f.x, o.x == 1) * select(1.0 - f.y, f.y, o.y == 1);
        let q = view_position(sc, 2 * h, s.y);
        let on_plane = has_geometry(sc, s.y) && abs(dot(q - pos, n)) <= tolerance;
        let kept = select(0.0, w, on_plane);
        sum += kept * s.x;
        total += kept;
    }
    if total <= 0.0 {
        // No texel on p's plane (a sliver narrower than a block): the
        // block's own.
        return textureLoad(sun_shadow_tex, min(base, last), 0).x;
    }
    return sum / total;
}

@fragment
fn main(@builtin(position) frag: vec4<f32>) -> LightOut {
    let p = vec2<i32>(frag.xy);
    let sc = load_screen();
    let depth = textureLoad(depth_tex, p, 0);
    var diffuse = vec3<f32>(0.0);
    var specular = vec3<f32>(0.0);
    var env_sun = vec3<f32>(0.0);
    // The guard band's stand-in for `direct`, the senders' alone.
    var stand_in = vec3<f32>(0.0);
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
        // The environment's sun (env/sun.rs) is the last directional light.
        let has_env_sun = env_sun_mapped();
        let suns = shadow_params.directional_count - u32(has_env_sun);
        for (var j = 0u; DIRECTIONAL_LIGHTS && j < suns; j++) {
            let sl = shadow_lights[shadow_params.point_count + j];
            let l = normalize((frame.view_from_world * vec4<f32>(sl.geometry.xyz, 0.0)).xyz);
            let n_dot_l = dot(n, l);
            if n_dot_l <= 0.0 {
                continue;
            }
            var seen = 1.0;
            if SHADOW_MAPS {
                seen = shadow_visibility(sl, world_pos, world_n, sl.geometry.xyz);
                if CONTACT_SHADOWS && seen > 0.0 && sl.first_tile != NO_TILE {
                    seen *= contact_visibility(sc, pos, n, l, 1e30);
                }
            }
            if seen <= 0.0 {
                continue;
            }
            let irradiance = sl.color.rgb * frame.light_intensity * (seen * n_dot_l);
            let h = normalize(l + v);
            diffuse += albedo.rgb / PI * irradiance;
            specular += spec_norm * pow(max(dot(n, h), 0.0), shininess) * irradiance;
        }
        // The sky's disc is 5.5° across: its shadow comes filtered from the
        // `sun-shadow` pass, and its contact shadow, mostly penumbra, is
        // left out.
        if ENV_SUN && has_env_sun {
            let sl = shadow_lights[shadow_params.point_count + suns];
            let l = normalize((frame.view_from_world * vec4<f32>(sl.geometry.xyz, 0.0)).xyz);
            let n_dot_l = max(dot(n, l), 0.0);
            var seen = 1.0;
            if SHADOW_MAPS && sl.first_tile != NO_TILE {
                seen = env_sun_seen(sc, p, pos, n);
            }
            env_sun = albedo.rgb / PI * sl.color.rgb * frame.environment_intensity * (seen * n_dot_l);
        }
        // In the guard band (views/mod.rs) no later pass computes `direct`,
        // which the bounce adds to a sender's light: the unoccluded
        // environment light stands in for it there, as for layer 2's
        // senders (only the bounce reads the band's light).
        if !is_displayed(load_display(), p) {
            stand_in = albedo.rgb * irradiance(n) * (frame.environment_intensity / PI);
            if frame.far_field.x != 0u {
                stand_in *= textureLoad(far_field_tex, p, 0).rgb;
            }
        }
    }
    let senders = diffuse + env_sun + stand_in;
    return LightOut(vec4<f32>(senders, 1.0), vec4<f32>(diffuse + specular, 1.0), vec4<f32>(env_sun, 1.0));
}
