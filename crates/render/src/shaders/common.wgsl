// Shared by every pass: the frame uniforms, the environment, and the maths
// of view-space reconstruction and projection. Prepended to each pass's
// shader source.

struct Frame {
    view_from_world: mat4x4<f32>,
    clip_from_view: mat4x4<f32>,
    world_from_view: mat4x4<f32>,
    // width, height, 1 / width, 1 / height
    size: vec4<f32>,
    // P00, P11, P20, P21 of clip_from_view (column, row): projection scale and offset
    proj: vec4<f32>,
    // A, B with view z = -B / (depth + A); the depth value of empty pixels; unused
    depth: vec4<f32>,
    // radius r, bias, thickness, distance clamp (all world units)
    ssdo: vec4<f32>,
    // bounce area term r² · bounce / N, environment LOD for one sample's solid angle, unused, unused
    ssdo2: vec4<f32>,
    // blur depth tolerance, blur normal cosine threshold, unused, unused
    blur: vec4<f32>,
    // environment intensity, light intensity, exposure multiplier, max depth for display
    scale: vec4<f32>,
    // samples N, point lights, view index, method (0 ssdo, 1 ssao, 2 none)
    counts: vec4<u32>,
    // order-2 SH irradiance of the environment (unscaled), xyz used
    sh: array<vec4<f32>, 9>,
};

struct PointLight {
    // view-space position, w unused
    position: vec4<f32>,
    // radiant intensity per channel, w unused
    intensity: vec4<f32>,
};

@group(0) @binding(0) var<uniform> frame: Frame;
// Interleaved sample sets: set k's samples at [k · N, (k + 1) · N): xyz a
// cosine-distributed direction in the tangent frame (z along the normal),
// w the sample's distance as a fraction of the radius, in (0, 1].
@group(0) @binding(1) var<storage, read> sample_sets: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> lights: array<PointLight>;
@group(0) @binding(3) var env_cube: texture_cube<f32>;
@group(0) @binding(4) var env_sampler: sampler;

const PI: f32 = 3.14159265358979;

// One triangle covering the screen: every full-screen pass draws this and
// shades each pixel once in its fragment shader (on CPU rasterisers such as
// lavapipe, fragment shading is much cheaper than compute with storage
// writes).
@vertex
fn fullscreen(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

fn has_geometry(depth: f32) -> bool {
    return depth != frame.depth.z;
}

// View-space z (negative in front of the camera) from a depth-buffer value.
fn view_z_from_depth(depth: f32) -> f32 {
    return -frame.depth.y / (depth + frame.depth.x);
}

// View-space position of the surface seen at the centre of pixel `p`.
fn view_position(p: vec2<i32>, depth: f32) -> vec3<f32> {
    let z = view_z_from_depth(depth);
    let ndc = vec2<f32>(
        (f32(p.x) + 0.5) * frame.size.z * 2.0 - 1.0,
        1.0 - (f32(p.y) + 0.5) * frame.size.w * 2.0,
    );
    let x = (ndc.x * -z - frame.proj.z * z) / frame.proj.x;
    let y = (ndc.y * -z - frame.proj.w * z) / frame.proj.y;
    return vec3<f32>(x, y, z);
}

// Pixel coordinates (continuous, origin top-left) of a view-space point in
// front of the camera.
fn project_to_pixel(s: vec3<f32>) -> vec2<f32> {
    let w = -s.z;
    let ndc = vec2<f32>(
        (frame.proj.x * s.x + frame.proj.z * s.z) / w,
        (frame.proj.y * s.y + frame.proj.w * s.z) / w,
    );
    return vec2<f32>((ndc.x * 0.5 + 0.5) * frame.size.x, (0.5 - ndc.y * 0.5) * frame.size.y);
}

// Orthonormal tangent frame around unit `n` without a branch on a threshold
// (Duff et al. 2017): columns t, b, n.
fn tangent_frame(n: vec3<f32>) -> mat3x3<f32> {
    let s = select(-1.0, 1.0, n.z >= 0.0);
    let a = -1.0 / (s + n.z);
    let b = n.x * n.y * a;
    let t = vec3<f32>(1.0 + s * n.x * n.x * a, s * b, -s * n.x);
    let bt = vec3<f32>(b, s + n.y * n.y * a, -n.y);
    return mat3x3<f32>(t, bt, n);
}

// Index of the interleaved sample set of pixel `p`: (x mod 4, y mod 4).
fn sample_set(p: vec2<i32>) -> u32 {
    return u32(p.x & 3) + 4u * u32(p.y & 3);
}

// Environment radiance (unscaled) towards view-space direction `d`, from the
// prefiltered level `lod`. The cube map holds skybox faces as a left-handed
// cube map, so world z is negated for the lookup.
fn environment(d_view: vec3<f32>, lod: f32) -> vec3<f32> {
    let w = (frame.world_from_view * vec4<f32>(d_view, 0.0)).xyz;
    return textureSampleLevel(env_cube, env_sampler, vec3<f32>(w.x, w.y, -w.z), lod).rgb;
}

// Irradiance E(n) (unscaled) around view-space normal `n`, from SH.
fn irradiance(n_view: vec3<f32>) -> vec3<f32> {
    let n = (frame.world_from_view * vec4<f32>(n_view, 0.0)).xyz;
    var e = frame.sh[0].xyz * 0.282095;
    e += frame.sh[1].xyz * (0.488603 * n.y);
    e += frame.sh[2].xyz * (0.488603 * n.z);
    e += frame.sh[3].xyz * (0.488603 * n.x);
    e += frame.sh[4].xyz * (1.092548 * n.x * n.y);
    e += frame.sh[5].xyz * (1.092548 * n.y * n.z);
    e += frame.sh[6].xyz * (0.315392 * (3.0 * n.z * n.z - 1.0));
    e += frame.sh[7].xyz * (1.092548 * n.x * n.z);
    e += frame.sh[8].xyz * (0.546274 * (n.x * n.x - n.y * n.y));
    return max(e, vec3<f32>(0.0));
}

// Occlusion weight of sample S for the receiver at P (normal n), given the
// surface point Q seen at S's pixel (all view space). S occludes when it lies
// behind Q (gap along the view axis) and Q rises above P's tangent plane;
// both tests ramp in linearly over one bias length beyond the bias, so tiny
// depth or normal differences never flip a sample. The tangent-plane test
// keeps a flat surface from occluding itself at grazing angles, where the
// depth at a pixel's centre can lie far in front of a sample projected near
// the pixel's edge. A surface far in front of S is a separate foreground
// object, not an occluder (no halos): the weight fades linearly from 1 at a
// gap of `thickness` to 0 at twice that.
fn occlusion_weight(p: vec3<f32>, n: vec3<f32>, s: vec3<f32>, q: vec3<f32>) -> f32 {
    let bias = frame.ssdo.y;
    let thickness = frame.ssdo.z;
    let inv_bias = 1.0 / max(bias, 1e-20);
    let gap = q.z - s.z;
    let height = dot(n, q - p);
    let behind = clamp((gap - bias) * inv_bias, 0.0, 1.0);
    let above = clamp((height - bias) * inv_bias, 0.0, 1.0);
    let fade_out = clamp(2.0 - gap / thickness, 0.0, 1.0);
    return behind * above * fade_out;
}
