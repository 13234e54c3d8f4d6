// The environment as one SSDO sample sees it: the cube map's prefiltered
// level for N samples, resampled into an octahedral map over VIEW-space
// directions (rebuilt when the camera turns), so that a sample's lookup is
// one texel read with no rotation to world space.

struct Params {
    // world from view rotation (columns), w unused
    world_from_view: mat3x3<f32>,
    // cube LOD, map size, unused x2
    lod_size: vec4<f32>,
};

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var env_cube: texture_cube<f32>;
@group(0) @binding(2) var env_sampler: sampler;

@vertex
fn fullscreen(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

// Inverse of oct_encode in common.wgsl: a texel centre (in [-1, 1]²) to a
// direction.
fn oct_decode(e: vec2<f32>) -> vec3<f32> {
    var v = vec3<f32>(e, 1.0 - abs(e.x) - abs(e.y));
    if v.z < 0.0 {
        let s = select(vec2<f32>(-1.0), vec2<f32>(1.0), v.xy >= vec2<f32>(0.0));
        v = vec3<f32>((1.0 - abs(v.yx)) * s, v.z);
    }
    return normalize(v);
}

@fragment
fn main(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let e = frag.xy / params.lod_size.y * 2.0 - 1.0;
    let d = params.world_from_view * oct_decode(e);
    // The cube is addressed with the world direction itself, as in OpenGL.
    return vec4<f32>(textureSampleLevel(env_cube, env_sampler, d, params.lod_size.x).rgb, 1.0);
}
