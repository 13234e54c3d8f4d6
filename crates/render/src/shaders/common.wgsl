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
    // how occluded directions read the environment: 0 cube, 1 sample map,
    // 2 SH polynomial; pixels per bounce sample along each axis (1 full
    // resolution, 2 half); unused x2
    flags: vec4<u32>,
    // the environment's order-2 SH radiance as a quadratic polynomial in the
    // view-space direction (uniforms.rs radiance_polynomial), rgb used
    radiance: array<vec4<f32>, 10>,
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
// The cube level for N samples as an octahedral map over view-space
// directions (env/sample_map.rs).
@group(0) @binding(5) var env_sample_map: texture_2d<f32>;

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

// The frame constants of reconstruction and projection, read from the
// uniform block once per pixel and passed by value: on CPU rasterisers a
// uniform read inside a per-sample loop is a bounds-checked load per sample.
struct Screen {
    // width, height, 1 / width, 1 / height
    size: vec4<f32>,
    // P00, P11, P20, P21
    proj: vec4<f32>,
    // A, B of view z = -B / (depth + A), depth of empty pixels
    depth: vec3<f32>,
    max_pixel: vec2<i32>,
};

fn load_screen() -> Screen {
    return Screen(frame.size, frame.proj, frame.depth.xyz, vec2<i32>(frame.size.xy) - 1);
}

fn has_geometry(sc: Screen, depth: f32) -> bool {
    return depth != sc.depth.z;
}

// View-space z (negative in front of the camera) from a depth-buffer value.
fn view_z_from_depth(sc: Screen, depth: f32) -> f32 {
    return -sc.depth.y / (depth + sc.depth.x);
}

// View-space position of the surface seen at the centre of pixel `p`.
fn view_position(sc: Screen, p: vec2<i32>, depth: f32) -> vec3<f32> {
    let z = view_z_from_depth(sc, depth);
    let ndc = vec2<f32>(
        (f32(p.x) + 0.5) * sc.size.z * 2.0 - 1.0,
        1.0 - (f32(p.y) + 0.5) * sc.size.w * 2.0,
    );
    let x = (ndc.x * -z - sc.proj.z * z) / sc.proj.x;
    let y = (ndc.y * -z - sc.proj.w * z) / sc.proj.y;
    return vec3<f32>(x, y, z);
}

// The pixel holding a view-space point in front of the camera (origin
// top-left), or (-1, -1) when it projects off screen.
fn project_to_pixel(sc: Screen, s: vec3<f32>) -> vec2<i32> {
    let w = -s.z;
    let ndc = vec2<f32>(
        (sc.proj.x * s.x + sc.proj.z * s.z) / w,
        (sc.proj.y * s.y + sc.proj.w * s.z) / w,
    );
    let q = vec2<i32>(floor(vec2<f32>((ndc.x * 0.5 + 0.5) * sc.size.x, (0.5 - ndc.y * 0.5) * sc.size.y)));
    if any(q < vec2<i32>(0)) || any(q > sc.max_pixel) {
        return vec2<i32>(-1);
    }
    return q;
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
// prefiltered level `lod`. The cube map is addressed as OpenGL addresses
// one, with the world direction itself.
fn environment(d_view: vec3<f32>, lod: f32) -> vec3<f32> {
    let w = (frame.world_from_view * vec4<f32>(d_view, 0.0)).xyz;
    return textureSampleLevel(env_cube, env_sampler, w, lod).rgb;
}

// Octahedral map coordinates in [0, 1]² of a unit direction.
fn oct_encode(d: vec3<f32>) -> vec2<f32> {
    var e = d.xy / (abs(d.x) + abs(d.y) + abs(d.z));
    if d.z < 0.0 {
        let s = select(vec2<f32>(-1.0), vec2<f32>(1.0), e >= vec2<f32>(0.0));
        e = (1.0 - abs(e.yx)) * s;
    }
    return e * 0.5 + 0.5;
}

// The environment as occluded SSDO samples read it, with the choice of
// lookup held in locals (see Screen).
struct SampleEnvironment {
    world_from_view: mat3x3<f32>,
    lod: f32,
    lookup: u32,
};

const LOOKUP_MAP: u32 = 1u;

fn load_sample_environment() -> SampleEnvironment {
    let m = frame.world_from_view;
    return SampleEnvironment(mat3x3<f32>(m[0].xyz, m[1].xyz, m[2].xyz), frame.ssdo2.y, frame.flags.x);
}

// Radiance (unscaled) towards view-space `d` at the prefilter of one
// sample: the nearest texel of the view-space sample map, or the filtered
// cube level (`lookup = sh` sums DirectionMoments instead).
fn sample_radiance(e: SampleEnvironment, d_view: vec3<f32>) -> vec3<f32> {
    if e.lookup == LOOKUP_MAP {
        let size = textureDimensions(env_sample_map);
        let t = min(vec2<u32>(oct_encode(d_view) * vec2<f32>(size)), size - 1u);
        return textureLoad(env_sample_map, t, 0).rgb;
    }
    return textureSampleLevel(env_cube, env_sampler, e.world_from_view * d_view, e.lod).rgb;
}

// Occlusion-weighted moments of sample directions, up to second order: the
// SH radiance is quadratic in the direction, so its occlusion-weighted sum
// over the samples is a dot product with these.
struct DirectionMoments {
    // Σ o v (xyz), Σ o (w)
    first: vec4<f32>,
    // Σ o (vx², vy², vz²)
    squares: vec3<f32>,
    // Σ o (vx vy, vx vz, vy vz)
    products: vec3<f32>,
};

fn add_moments(m: ptr<function, DirectionMoments>, v: vec3<f32>, o: f32) {
    let vo = v * o;
    (*m).first += vec4<f32>(vo, o);
    (*m).squares += vo * v;
    (*m).products += vo.xxy * v.yzz;
}

// Σ o_i L_SH(v_i) (unscaled) from the moments.
fn sh_radiance_sum(m: DirectionMoments) -> vec3<f32> {
    let c = frame.radiance;
    return c[0].xyz * m.first.w + c[1].xyz * m.first.x + c[2].xyz * m.first.y + c[3].xyz * m.first.z
        + c[4].xyz * m.squares.x + c[5].xyz * m.squares.y + c[6].xyz * m.squares.z
        + c[7].xyz * m.products.x + c[8].xyz * m.products.y + c[9].xyz * m.products.z;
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

// The occlusion rule's constants, read once per pixel like Screen.
struct Occlusion {
    bias: f32,
    inv_bias: f32,
    inv_thickness: f32,
};

fn load_occlusion() -> Occlusion {
    return Occlusion(frame.ssdo.y, 1.0 / max(frame.ssdo.y, 1e-20), 1.0 / frame.ssdo.z);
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
fn occlusion_weight(o: Occlusion, p: vec3<f32>, n: vec3<f32>, s: vec3<f32>, q: vec3<f32>) -> f32 {
    let gap = q.z - s.z;
    let height = dot(n, q - p);
    let behind = clamp((gap - o.bias) * o.inv_bias, 0.0, 1.0);
    let above = clamp((height - o.bias) * o.inv_bias, 0.0, 1.0);
    let fade_out = clamp(2.0 - gap * o.inv_thickness, 0.0, 1.0);
    return behind * above * fade_out;
}
