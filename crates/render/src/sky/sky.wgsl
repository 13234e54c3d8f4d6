// Pass 7, sky: the full-resolution environment where no geometry is.

@group(1) @binding(0) var depth_tex: texture_depth_2d;
@group(1) @binding(1) var sky_out: texture_storage_2d<rgba32float, write>;

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let p = vec2<i32>(id.xy);
    if f32(p.x) >= frame.size.x || f32(p.y) >= frame.size.y {
        return;
    }
    var sky = vec3<f32>(0.0);
    if !has_geometry(textureLoad(depth_tex, p, 0)) {
        // The view ray through the pixel centre, at view depth 1.
        let dir = normalize(view_position(p, frame.depth.y - frame.depth.x));
        sky = environment(dir, 0.0) * frame.scale.x;
    }
    textureStore(sky_out, p, vec4<f32>(sky, 1.0));
}
