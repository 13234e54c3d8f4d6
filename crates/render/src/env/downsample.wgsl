// Builds cube level l from level l − 1: four bilinear taps at the corners of
// the destination texel, each averaging 2 x 2 source texels, make a tent
// over 4 x 4. The cube sampler filters across face edges, so low levels have
// no seams.

@group(0) @binding(0) var<uniform> level: vec4<u32>; // destination face size
@group(0) @binding(1) var source_cube: texture_cube<f32>;
@group(0) @binding(2) var source_sampler: sampler;
@group(0) @binding(3) var cube_out: texture_storage_2d_array<rgba16float, write>;

// Direction of (s, t) on `face`: the inverse of the cube map's own
// (OpenGL / Vulkan) face selection.
fn cube_dir(face: u32, s: f32, t: f32) -> vec3<f32> {
    let sc = 2.0 * s - 1.0;
    let tc = 2.0 * t - 1.0;
    switch face {
        case 0u: { return vec3<f32>(1.0, -tc, -sc); }
        case 1u: { return vec3<f32>(-1.0, -tc, sc); }
        case 2u: { return vec3<f32>(sc, 1.0, tc); }
        case 3u: { return vec3<f32>(sc, -1.0, -tc); }
        case 4u: { return vec3<f32>(sc, -tc, 1.0); }
        default: { return vec3<f32>(-sc, -tc, -1.0); }
    }
}

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = level.x;
    if id.x >= size || id.y >= size {
        return;
    }
    var c = vec3<f32>(0.0);
    for (var k = 0u; k < 4u; k++) {
        let o = vec2<f32>(f32(k & 1u), f32(k >> 1u));
        let s = (f32(id.x) + o.x) / f32(size);
        let t = (f32(id.y) + o.y) / f32(size);
        c += textureSampleLevel(source_cube, source_sampler, cube_dir(id.z, s, t), 0.0).rgb;
    }
    textureStore(cube_out, vec2<i32>(id.xy), id.z, vec4<f32>(c * 0.25, 1.0));
}
