// Fills level 0 of the environment cube map from an equirectangular
// panorama, bilinear, in the layer layout of CUBE_FACE_NAMES (+X, −X, +Y,
// −Y, +Z, −Z, addressed as OpenGL addresses a cube map). Six cube faces are
// uploaded into level 0 as they are.

struct Source {
    // source width, height, unused, cube face size
    dims: vec4<u32>,
};

@group(0) @binding(0) var<uniform> source: Source;
@group(0) @binding(1) var source_tex: texture_2d_array<f32>;
@group(0) @binding(2) var cube_out: texture_storage_2d_array<rgba16float, write>;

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

// Bilinear at continuous texel coordinates, wrapping in x for panoramas.
fn bilinear(x: f32, y: f32, layer: u32, wrap: bool) -> vec3<f32> {
    let w = i32(source.dims.x);
    let h = i32(source.dims.y);
    let fx = x - 0.5;
    let fy = clamp(y - 0.5, 0.0, f32(h - 1));
    let x0 = i32(floor(fx));
    let y0 = i32(floor(fy));
    let ax = fx - f32(x0);
    let ay = fy - f32(y0);
    var xa = x0;
    var xb = x0 + 1;
    if wrap {
        xa = ((xa % w) + w) % w;
        xb = ((xb % w) + w) % w;
    } else {
        xa = clamp(xa, 0, w - 1);
        xb = clamp(xb, 0, w - 1);
    }
    let yb = min(y0 + 1, h - 1);
    let c00 = textureLoad(source_tex, vec2<i32>(xa, y0), layer, 0).rgb;
    let c10 = textureLoad(source_tex, vec2<i32>(xb, y0), layer, 0).rgb;
    let c01 = textureLoad(source_tex, vec2<i32>(xa, yb), layer, 0).rgb;
    let c11 = textureLoad(source_tex, vec2<i32>(xb, yb), layer, 0).rgb;
    return mix(mix(c00, c10, ax), mix(c01, c11, ax), ay);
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
    let c = bilinear(u * f32(source.dims.x), v * f32(source.dims.y), 0u, true);
    textureStore(cube_out, vec2<i32>(id.xy), id.z, vec4<f32>(c, 1.0));
}
