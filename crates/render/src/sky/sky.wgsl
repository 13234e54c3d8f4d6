// Pass 7, sky: the full-resolution environment where no geometry is.

@group(1) @binding(0) var depth_tex: texture_depth_2d;

@fragment
fn main(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(frag.xy);
    var sky = vec3<f32>(0.0);
    let sc = load_screen();
    if !has_geometry(sc, textureLoad(depth_tex, p, 0)) {
        // The view ray through the pixel centre, at view depth 1.
        let dir = normalize(view_position(sc, p, sc.depth_b - sc.depth_a));
        sky = environment(dir, 0.0);
        // The sun taken out of the environment (env/sun.rs), drawn back as
        // a uniform disc of its power and size.
        let world_dir = (frame.world_from_view * vec4<f32>(dir, 0.0)).xyz;
        if frame.env_sun_radiance.w > 0.5 && dot(world_dir, frame.env_sun_direction.xyz) > frame.env_sun_direction.w {
            sky += frame.env_sun_radiance.rgb;
        }
        sky *= frame.environment_intensity;
    }
    return vec4<f32>(sky, 1.0);
}
