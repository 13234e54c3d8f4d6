// Shared by every pass: the frame uniforms, the environment, and the maths
// of view-space reconstruction and projection. Prepended to each pass's
// shader source, after the constants generated from the Rust enums
// (VIEW_*, LOOKUP_*: util.rs shader_constants).

// The frame uniforms (uniforms.rs FrameUniforms, field for field). Lengths
// are world units; flags are u32, 0 or 1.
struct Frame {
    // world to view space (right-handed, the camera looks down -Z)
    view_from_world: mat4x4<f32>,
    // view to clip space: a perspective projection with clip w = -z_view
    clip_from_view: mat4x4<f32>,
    // view to world space
    world_from_view: mat4x4<f32>,
    // width and height of the frame in pixels, and their inverses
    size: vec2<f32>,
    inv_size: vec2<f32>,
    // the projection's x and y scale (clip_from_view[0].x, [1].y) and
    // offset ([2].x, [2].y)
    proj_scale: vec2<f32>,
    proj_offset: vec2<f32>,
    // A and B of view z = -B / (depth + A): clip_from_view[2].z, [3].z
    depth_a: f32,
    depth_b: f32,
    // the depth value of pixels without geometry
    clear_depth: f32,
    // sampling radius r
    radius: f32,
    // depth bias of the occlusion test
    bias: f32,
    // occluder thickness: the gap at which an occluder starts to fade out
    thickness: f32,
    // lower clamp of the bounce's sender distance
    distance_clamp: f32,
    // the scale of the bounce's sum: r² · bounce / N (patch, A_s / π) or
    // bounce / N (gather)
    bounce_area: f32,
    // cube level whose texel solid angle is 2π/(16 N) (uniforms::environment_lod)
    environment_lod: f32,
    // blur depth tolerance (fraction of the view depth) and normal cosine
    // threshold
    blur_depth: f32,
    blur_normal: f32,
    // multipliers of the environment and the point lights
    environment_intensity: f32,
    light_intensity: f32,
    // 2^exposure, applied before tonemapping
    exposure_scale: f32,
    // farthest view depth of the scene, for the depth view
    max_depth: f32,
    // samples N per pixel
    samples: u32,
    // lit point lights in `lights`
    light_count: u32,
    // the view composite shows (VIEW_*)
    shown_view: u32,
    // full-resolution pixels per bounce sample along each axis (1 or 2)
    bounce_stride: u32,
    // the bounce ran: composite adds `indirect`
    indirect: u32,
    // the display target is not sRGB: composite encodes it
    encode_srgb: u32,
    // the environment's order-2 SH radiance as a quadratic polynomial in the
    // view-space direction (uniforms.rs radiance_polynomial), rgb in xyz
    radiance: array<vec4<f32>, 10>,
    // least distance of layer 2 behind layer 1 (layers.wgsl)
    layer_separation: f32,
    // full-resolution pixels per texel of layer 2's sender (1 or 2;
    // layers/layer2_light.wgsl)
    sender2_stride: u32,
    // the sun taken out of the environment (env/sun.rs): world direction
    // towards it, w the cosine of its angular radius
    env_sun_direction: vec4<f32>,
    // its disc's radiance (before environment_intensity); w = 1 when the sun
    // is out of the environment as a shadowed light, 2 when it is out as
    // environment light (`sun = screen`), else 0
    env_sun_radiance: vec4<f32>,
    // x = 1 when composite multiplies `direct` by the far-field factor of
    // the `env-shadows` pass (shadows/far_field.rs)
    far_field: vec4<u32>,
    // points tested along each sample direction (occlusion.wgsl search)
    steps: u32,
    // the bounce's estimator: BOUNCE_PATCH or BOUNCE_GATHER (indirect.wgsl)
    bounce_estimator: u32,
    // the bounce strength (`bounce`) itself (vb.wgsl)
    bounce_strength: f32,
    // how far the bounce searches along each direction (world units; at
    // `radius` it stops there: occlusion.wgsl search_beyond)
    bounce_reach: f32,
    // the displayed part of the rendered frame (views/mod.rs): its first
    // and last pixel; the rest is the guard band, which only the geometry
    // and lighting passes shade and the search reads
    display_min: vec2<i32>,
    display_max: vec2<i32>,
    // halvings of the stretch in which the bounce found each occluder
    // (occlusion.wgsl refine_sender)
    bounce_refine: u32,
    // 1: a sender the camera does not see gets an estimate of its radiance
    // (`hidden_senders`; the CPU port reads it, ssdo/indirect.wgsl has the
    // pipeline constant HIDDEN)
    hidden_senders: u32,
    // the occluder thickness of the ambient term's search (ssdo's direct,
    // ssao, vb): `thickness`, or `env_shadow_thickness` while far_field.x
    // is 1 (uniforms.rs set_far_field)
    direct_thickness: f32,
};

struct PointLight {
    // view-space position, w = 1
    position: vec4<f32>,
    // radiant intensity per channel, w unused
    intensity: vec4<f32>,
};

// One extra view of the occluder search (views/extra.rs ExtraViewGpu,
// field for field): a camera around the main camera's focus whose
// low-resolution depth, normal and radiance the search and the bounce read
// beside the main camera's (docs/design.md section 9.3).
struct ExtraView {
    // world to this view's clip space (the geometry-views pass)
    clip_from_world: mat4x4<f32>,
    // the main camera's view space to this view's, and back
    view_from_main: mat4x4<f32>,
    main_from_view: mat4x4<f32>,
    // its size in pixels and the inverse
    size: vec2<f32>,
    inv_size: vec2<f32>,
    // its projection's x and y scale and offset, as Frame's
    proj_scale: vec2<f32>,
    proj_offset: vec2<f32>,
    // view z = -depth_b / (depth + depth_a), as Frame's
    depth_a: f32,
    depth_b: f32,
    clear_depth: f32,
    // the number of extra views in use (the same in every entry)
    count: u32,
    _pad: vec4<u32>,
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
// E(n) (unscaled) at the texel centres of a latitude-longitude map over
// world-space normals (env/irradiance.rs).
@group(0) @binding(6) var env_irradiance: texture_2d<f32>;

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

// A camera's screen: the constants of reconstruction and projection, read
// from the uniform block once per pixel and passed by value: on CPU
// rasterisers a uniform read inside a per-sample loop is a bounds-checked
// load per sample.
struct Screen {
    size: vec2<f32>,
    inv_size: vec2<f32>,
    proj_scale: vec2<f32>,
    proj_offset: vec2<f32>,
    depth_a: f32,
    depth_b: f32,
    clear_depth: f32,
    max_pixel: vec2<i32>,
};

// The main camera's screen.
fn load_screen() -> Screen {
    return Screen(
        frame.size,
        frame.inv_size,
        frame.proj_scale,
        frame.proj_offset,
        frame.depth_a,
        frame.depth_b,
        frame.clear_depth,
        vec2<i32>(frame.size) - 1,
    );
}

// The displayed pixels, first and last (inclusive): the passes after
// lighting shade these alone, so their neighbourhood reads stay inside.
struct DisplayRect {
    min: vec2<i32>,
    max: vec2<i32>,
};

fn load_display() -> DisplayRect {
    return DisplayRect(frame.display_min, frame.display_max);
}

// Whether pixel `p` is displayed (outside: the guard band).
fn is_displayed(d: DisplayRect, p: vec2<i32>) -> bool {
    return all(p >= d.min) && all(p <= d.max);
}

fn has_geometry(sc: Screen, depth: f32) -> bool {
    return depth != sc.clear_depth;
}

// View-space z (negative in front of the camera) from a depth-buffer value.
fn view_z_from_depth(sc: Screen, depth: f32) -> f32 {
    return -sc.depth_b / (depth + sc.depth_a);
}

// View-space position of the surface seen at the centre of pixel `p`.
fn view_position(sc: Screen, p: vec2<i32>, depth: f32) -> vec3<f32> {
    let z = view_z_from_depth(sc, depth);
    let ndc = vec2<f32>(
        (f32(p.x) + 0.5) * sc.inv_size.x * 2.0 - 1.0,
        1.0 - (f32(p.y) + 0.5) * sc.inv_size.y * 2.0,
    );
    let xy = (ndc * -z - sc.proj_offset * z) / sc.proj_scale;
    return vec3<f32>(xy, z);
}

// The pixel holding a view-space point in front of the camera (origin
// top-left), or (-1, -1) when it projects off screen.
fn project_to_pixel(sc: Screen, s: vec3<f32>) -> vec2<i32> {
    let ndc = (sc.proj_scale * s.xy + sc.proj_offset * s.z) / -s.z;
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

// A unit vector from oct_encode's square.
fn oct_decode(e: vec2<f32>) -> vec3<f32> {
    let f = e * 2.0 - 1.0;
    var n = vec3<f32>(f, 1.0 - abs(f.x) - abs(f.y));
    if n.z < 0.0 {
        let s = select(vec2<f32>(-1.0), vec2<f32>(1.0), n.xy >= vec2<f32>(0.0));
        n = vec3<f32>((1.0 - abs(n.yx)) * s, n.z);
    }
    return normalize(n);
}

// A unit normal as one float holding an integer below 2^22 (exact in f32):
// its octahedral coordinates, 11 bits each.
fn normal_code(n: vec3<f32>) -> f32 {
    let q = round(clamp(oct_encode(n), vec2<f32>(0.0), vec2<f32>(1.0)) * 2047.0);
    return q.x * 2048.0 + q.y;
}

fn decode_normal(code: f32) -> vec3<f32> {
    let u = floor(code / 2048.0);
    return oct_decode(vec2<f32>(u, code - u * 2048.0) / 2047.0);
}

// The texel of layer 2's sender (targets.rs SENDER2_FORMAT) standing for
// pixel q: q itself, or at half resolution (frame.sender2_stride = 2) that
// of q's 2 x 2 block (layers/layer2_light.wgsl). A shift: the stride is 1
// or 2.
fn sender2_texel(q: vec2<i32>) -> vec2<i32> {
    return q >> vec2<u32>(frame.sender2_stride >> 1u);
}

// The environment as occluded SSDO samples read it, held in locals (see
// Screen); `lookup` is the pipeline constant LOOKUP.
struct SampleEnvironment {
    world_from_view: mat3x3<f32>,
    lod: f32,
    lookup: u32,
};

// How occluded directions read the environment (LOOKUP_*, never auto): a
// pipeline constant, so each pipeline compiles only its own lookup (CPU
// rasterisers run both sides of a uniform branch under a mask).
override LOOKUP: u32 = LOOKUP_CUBE;

fn load_sample_environment() -> SampleEnvironment {
    let m = frame.world_from_view;
    return SampleEnvironment(mat3x3<f32>(m[0].xyz, m[1].xyz, m[2].xyz), frame.environment_lod, LOOKUP);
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

// The environment's sun is out of it as a light the shadow maps shadow and
// the lighting pass adds (`sun = auto`).
fn env_sun_mapped() -> bool {
    return frame.env_sun_radiance.w == 1.0;
}

// The environment's sun is out of it as environment light (`sun = screen`):
// `irradiance` adds it, and SSDO's and `vb`'s search tests its direction.
fn env_sun_screen() -> bool {
    return frame.env_sun_radiance.w == 2.0;
}

// The irradiance (unscaled) of the sun's disc on a plane facing it.
fn env_sun_irradiance() -> vec3<f32> {
    return frame.env_sun_radiance.rgb * (2.0 * PI * (1.0 - frame.env_sun_direction.w));
}

// With `sun = screen`, the sun's share of `unoccluded_light` before the
// intensity, E_sun max(n·l, 0)/π, at view-space normal n (0 otherwise).
fn screen_sun_light(n_view: vec3<f32>) -> vec3<f32> {
    if !env_sun_screen() {
        return vec3<f32>(0.0);
    }
    let l = (frame.view_from_world * vec4<f32>(frame.env_sun_direction.xyz, 0.0)).xyz;
    return env_sun_irradiance() * (max(dot(n_view, normalize(l)), 0.0) / PI);
}

// Irradiance E(n) (unscaled) around view-space normal `n`: the irradiance
// map's bilinear weights around the world normal, wrapping in longitude;
// its first and last rows are the poles (IrradianceMap::lookup, the same
// arithmetic). Normalised first: a normal a few 1e-4 short of unit length
// reads as tilted by degrees near a pole. With `sun = screen` the map is
// the residual's, and the sun, a directional light of the disc's power, is
// added.
fn irradiance(n_view: vec3<f32>) -> vec3<f32> {
    let m = (frame.world_from_view * vec4<f32>(n_view, 0.0)).xyz;
    let n = m * inverseSqrt(max(dot(m, m), 1e-20));
    let size = vec2<i32>(textureDimensions(env_irradiance));
    // u = ½ + atan2(x, −z) / 2π, v = acos(y) / π (env/to_cube.wgsl).
    let uv = vec2<f32>(0.5 + atan2(n.x, -n.z) / (2.0 * PI), acos(clamp(n.y, -1.0, 1.0)) / PI);
    let p = vec2<f32>(uv.x * f32(size.x) - 0.5, uv.y * f32(size.y - 1));
    let corner = vec2<f32>(floor(p.x), clamp(floor(p.y), 0.0, f32(size.y - 2)));
    let f = p - corner;
    let x0 = i32(corner.x);
    let xa = ((x0 % size.x) + size.x) % size.x;
    let xb = ((x0 + 1) % size.x + size.x) % size.x;
    let ya = i32(corner.y);
    let top = mix(textureLoad(env_irradiance, vec2<i32>(xa, ya), 0).xyz,
        textureLoad(env_irradiance, vec2<i32>(xb, ya), 0).xyz, f.x);
    let bottom = mix(textureLoad(env_irradiance, vec2<i32>(xa, ya + 1), 0).xyz,
        textureLoad(env_irradiance, vec2<i32>(xb, ya + 1), 0).xyz, f.x);
    var e = max(mix(top, bottom, f.y), vec3<f32>(0.0));
    if env_sun_screen() {
        e += env_sun_irradiance() * max(dot(n, frame.env_sun_direction.xyz), 0.0);
    }
    return e;
}

// The environment light a surface of view-space normal n receives with
// nothing in the way, before its albedo: E(n)/π · intensity. `direct` is
// this less what the occluders take (blur.wgsl).
fn unoccluded_light(n_view: vec3<f32>) -> vec3<f32> {
    return irradiance(n_view) * (frame.environment_intensity / PI);
}
