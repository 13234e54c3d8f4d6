// The `sun-shadow` pass (shadows/sun_shadow.rs): the environment sun's
// visibility at the top-left pixel of each 2 x 2 block (r), with that
// pixel's depth-buffer value (g) for the lighting pass's upsampling.
// shadows/lookup.wgsl comes first.

@group(1) @binding(0) var depth_tex: texture_depth_2d;
@group(1) @binding(1) var normal_tex: texture_2d<f32>;

@fragment
fn main(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let sc = load_screen();
    let p = min(2 * vec2<i32>(frag.xy), vec2<i32>(sc.size) - 1);
    let depth = textureLoad(depth_tex, p, 0);
    if !has_geometry(sc, depth) {
        return vec4<f32>(1.0, depth, 0.0, 0.0);
    }
    let pos = view_position(sc, p, depth);
    let n = textureLoad(normal_tex, p, 0).xyz;
    let world_pos = (frame.world_from_view * vec4<f32>(pos, 1.0)).xyz;
    let world_n = normalize((frame.world_from_view * vec4<f32>(n, 0.0)).xyz);
    let sun = shadow_lights[shadow_params.point_count + shadow_params.directional_count - 1u];
    var seen = 1.0;
    // Facing away, the pixel gets none of the sun whatever the map says.
    if dot(world_n, sun.geometry.xyz) > 0.0 {
        seen = shadow_visibility(sun, world_pos, world_n, sun.geometry.xyz);
    }
    return vec4<f32>(seen, depth, 0.0, 0.0);
}
