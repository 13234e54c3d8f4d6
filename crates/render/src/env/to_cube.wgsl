// Fills level 0 of the environment cube map from an equirectangular
// panorama, bilinear, in the layer layout of CUBE_FACE_NAMES (+X, −X, +Y,
// −Y, +Z, −Z, addressed as OpenGL addresses a cube map). Six cube faces are
// uploaded into level 0 as they are.
//
// The bilinear is the sampler's: it repeats in u (the panorama wraps round)
// and clamps to the edge in v, as HdrImage::bilinear does on the CPU, in one
// fetch instead of four loads with their wrapping arithmetic.

struct Source {
    // unused, unused, unused, cube face size
    dims: vec4<u32>,
};

@group(0) @binding(0) var<uniform> source: Source;
@group(0) @binding(1) var source_tex: texture_2d<f32>;
@group(0) @binding(2) var source_sampler: sampler;
@group(0) @binding(3) var cube_out: texture_storage_2d_array<rgba16float, write>;

const PI: f32 = 3.14159265358979;

// World direction of (s, t) on `face`, inverting the OpenGL / Vulkan
// major-axis selection table.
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
    let size = source.dims.w;
    if id.x >= size || id.y >= size {
        return;
    }
    let s = (f32(id.x) + 0.5) / f32(size);
    let t = (f32(id.y) + 0.5) / f32(size);
    // The texel's world direction to panorama (u, v):
    // u = ½ + atan2(x, −z) / 2π, v = acos(y) / π.
    let d = normalize(cube_dir(id.z, s, t));
    let u = 0.5 + atan2(d.x, -d.z) / (2.0 * PI);
    let v = acos(clamp(d.y, -1.0, 1.0)) / PI;
    let c = textureSampleLevel(source_tex, source_sampler, vec2<f32>(u, v), 0.0).rgb;
    textureStore(cube_out, vec2<i32>(id.xy), id.z, vec4<f32>(c, 1.0));
}
