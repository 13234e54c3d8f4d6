// Shadow-map lookups (shadows/mod.rs): the fraction of a light that a
// surface point sees, by percentage-closer filtering of the light's tile
// with a penumbra estimated from the blockers (PCSS) and the light's size.
// Prepended to the lighting pass, which binds these as group 2.

// shadows/mod.rs ShadowLightGpu, field for field.
struct ShadowLight {
    // point: world position, w its radius; directional: unit world
    // direction towards the light, w tan(half its angular diameter)
    geometry: vec4<f32>,
    // directional: irradiance rgb, already times the cone's mean cosine
    // factor (1 + cos β)/2; point lights: unused (theirs is in `lights`)
    color: vec4<f32>,
    // first tile of the light (a point light has 6: +X, -X, +Y, -Y, +Z,
    // -Z), NO_TILE when it casts no shadow
    first_tile: u32,
    // 0 point, 1 directional, 2 a far-field environment direction
    // (far_field.wgsl; color: its power)
    kind: u32,
    _pad: vec2<u32>,
};

// shadows/mod.rs ShadowTileGpu, field for field.
struct ShadowTile {
    clip_from_world: mat4x4<f32>,
    rect: vec4<f32>,
    depth: vec4<f32>,
};

// shadows/mod.rs ShadowParamsGpu, field for field.
struct ShadowParams {
    point_count: u32,
    directional_count: u32,
    // shadow_bias, texels
    bias: f32,
    // contact shadows' march length, world units (0: off)
    contact_length: f32,
    // atlas size in texels, and its inverse
    atlas_size: vec2<f32>,
    inv_atlas_size: vec2<f32>,
    // far-field environment directions, after the directional lights
    env_count: u32,
    _pad0: u32,
    _pad1: vec2<u32>,
};

const NO_TILE: u32 = 0xffffffffu;

// Pipeline constants (lighting/mod.rs LightingVariant): some light has
// tiles; some shadowed light has a size (the blocker search and filter).
override SHADOW_MAPS: bool = true;
override SOFT_SHADOWS: bool = true;
// Taps of the blocker search and of the filter.
const SEARCH_TAPS: u32 = 8u;
const FILTER_TAPS: u32 = 16u;
// Largest search and filter radius, texels.
const MAX_KERNEL: f32 = 16.0;

@group(2) @binding(0) var shadow_atlas: texture_depth_2d;
@group(2) @binding(1) var shadow_sampler: sampler_comparison;
@group(2) @binding(2) var<storage, read> shadow_lights: array<ShadowLight>;
@group(2) @binding(3) var<storage, read> shadow_tiles: array<ShadowTile>;
@group(2) @binding(4) var<uniform> shadow_params: ShadowParams;

// Tap i of n on the unit disc (Vogel's spiral: even cover, no pattern).
fn disc_tap(i: u32, n: u32) -> vec2<f32> {
    let r = sqrt((f32(i) + 0.5) / f32(n));
    let a = f32(i) * 2.39996323;
    return r * vec2<f32>(cos(a), sin(a));
}

// Atlas uv (xy) and depth (z) of a world point in a tile.
fn tile_project(t: ShadowTile, p: vec3<f32>) -> vec3<f32> {
    let c = t.clip_from_world * vec4<f32>(p, 1.0);
    let ndc = c.xyz / c.w;
    let uv = vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5);
    return vec3<f32>(t.rect.xy + uv * t.rect.zw, ndc.z);
}

// Distance along the tile's axis of a depth value.
fn tile_distance(t: ShadowTile, depth: f32) -> f32 {
    let near = t.depth.x;
    let far = t.depth.y;
    if t.depth.z > 0.5 {
        return near + depth * (far - near);
    }
    return near * far / (far - depth * (far - near));
}

// The depth value of a distance along the tile's axis (tile_distance's
// inverse).
fn tile_depth(t: ShadowTile, distance: f32) -> f32 {
    let near = t.depth.x;
    let far = t.depth.y;
    if t.depth.z > 0.5 {
        return (distance - near) / (far - near);
    }
    return far * (distance - near) / (max(distance, 1e-6) * (far - near));
}

// A uv kept inside the tile, half a texel from its border.
fn clamp_to_tile(t: ShadowTile, uv: vec2<f32>) -> vec2<f32> {
    let half = 0.5 * shadow_params.inv_atlas_size;
    return clamp(uv, t.rect.xy + half, t.rect.xy + t.rect.zw - half);
}

// The light's tile that holds world point p.
fn light_tile(light: ShadowLight, p: vec3<f32>) -> ShadowTile {
    var index = light.first_tile;
    if light.kind == 0u {
        let v = p - light.geometry.xyz;
        let a = abs(v);
        var face = 0u;
        if a.x >= a.y && a.x >= a.z {
            face = select(0u, 1u, v.x < 0.0);
        } else if a.y >= a.z {
            face = select(2u, 3u, v.y < 0.0);
        } else {
            face = select(4u, 5u, v.z < 0.0);
        }
        index += face;
    }
    return shadow_tiles[index];
}

// The point a lookup is centred on. Across the bilinear tap's reach of one
// texel a plane tilted by θ from the light changes depth by up to
// texel · tan θ: the point moves `bias` times that, three quarters of it
// towards the light (slope-scaled depth bias, which keeps shadow edges in
// place) and a quarter along the normal (normal offset, each unit of which
// is worth 1/cos θ of depth but shifts edges sideways).
fn biased(p: vec3<f32>, n: vec3<f32>, l: vec3<f32>, texel: f32) -> vec3<f32> {
    let cos_t = clamp(dot(n, l), 1e-3, 1.0);
    let sin_t = sqrt(max(1.0 - cos_t * cos_t, 0.0));
    let tan_t = clamp(sin_t / cos_t, 0.5, 10.0);
    let b = shadow_params.bias * texel;
    return p + l * (0.75 * b * tan_t) + n * (0.25 * b * sin_t);
}

// How the receiver's plane (through p, normal n; `at` its projection, `d`
// its distance) moves along the tile's axis per atlas texel of offset:
// (d distance / du, d distance / dv), from the projections of two tangent
// steps of a texel each, at most 10 texels
// of distance per texel (the bias's grazing limit). The taps of the blocker
// search and of the filter compare against that plane, moved towards the
// light by the centre's bias, instead of against the centre's own depth.
fn plane_gradient(t: ShadowTile, p: vec3<f32>, at: vec3<f32>, d: f32, n: vec3<f32>, texel: f32) -> vec2<f32> {
    let helper = select(vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(0.0, 1.0, 0.0), abs(n.x) > 0.9);
    let t1 = normalize(cross(n, helper)) * texel;
    let t2 = cross(n, t1);
    let a = tile_project(t, p + t1);
    let b = tile_project(t, p + t2);
    let du1 = (a.xy - at.xy) * shadow_params.atlas_size;
    let du2 = (b.xy - at.xy) * shadow_params.atlas_size;
    let dd1 = tile_distance(t, a.z) - d;
    let dd2 = tile_distance(t, b.z) - d;
    let det = du1.x * du2.y - du1.y * du2.x;
    let limit = 10.0 * texel;
    if abs(det) < 1e-6 {
        return vec2<f32>(0.0);
    }
    let g = vec2<f32>(dd1 * du2.y - du1.y * dd2, du1.x * dd2 - dd1 * du2.x) / det;
    let m = length(g);
    return select(g, g * (limit / m), m > limit);
}

// Fraction of `light` that world point p (unit normal n, unit direction
// to the light l) sees: 1 lit, 0 in full shadow.
fn shadow_visibility(light: ShadowLight, p: vec3<f32>, n: vec3<f32>, l: vec3<f32>) -> f32 {
    if !SHADOW_MAPS || light.first_tile == NO_TILE {
        return 1.0;
    }
    let t = light_tile(light, p);
    let orthographic = t.depth.z > 0.5;
    let receiver = tile_project(t, p);
    let d_receiver = tile_distance(t, receiver.z);
    // World size of one texel at the receiver.
    let texel = select(t.depth.w * d_receiver, t.depth.w, orthographic);
    let size = light.geometry.w;

    // Blocker search over the region that can hide part of the light: for
    // a sphere light, where a blocker a third of the way from the receiver
    // would cast its penumbra; for a cone, all the way to the near plane.
    var search = 0.0;
    if SOFT_SHADOWS && size > 0.0 {
        if orthographic {
            search = (d_receiver - t.depth.x) * size / texel;
        } else {
            search = 2.0 * size / texel;
        }
        search = min(search, MAX_KERNEL);
    }
    // Each tap, o texels from the centre, compares against the receiver's
    // plane there (moved towards the light by the centre's bias), not
    // against the centre's own depth: a bias that grew with the kernel
    // instead moved the lookup (kernel + 1) times as far, past every
    // blocker that close to the receiver, and under a low sun the floor
    // lost the shadow of a body standing on it.
    let q = tile_project(t, biased(p, n, l, texel));
    let d_centre = tile_distance(t, q.z);
    // Only wide lights search and filter (a filter needs a search first).
    var slope = vec2<f32>(0.0);
    var kernel = search;
    if search >= 0.5 {
        slope = plane_gradient(t, p, receiver, d_receiver, n, texel);
        var sum = 0.0;
        var count = 0.0;
        for (var i = 0u; i < SEARCH_TAPS; i++) {
            let offset = disc_tap(i, SEARCH_TAPS) * search;
            let uv = clamp_to_tile(t, q.xy + offset * shadow_params.inv_atlas_size);
            let texel_at = vec2<i32>(uv * shadow_params.atlas_size);
            let d = tile_distance(t, textureLoad(shadow_atlas, texel_at, 0));
            if d < d_centre + dot(slope, offset) {
                sum += d;
                count += 1.0;
            }
        }
        if count == 0.0 {
            return 1.0;
        }
        let d_blocker = sum / count;
        // Penumbra radius at the receiver, world units, to texels.
        // A cone: (d_r - d_b) tan β; a sphere light: R (d_r - d_b) / d_b.
        var penumbra = (d_receiver - d_blocker) * size;
        if !orthographic {
            penumbra = penumbra / max(d_blocker, 1e-6);
        }
        kernel = min(penumbra / texel, MAX_KERNEL);
    }
    if !SOFT_SHADOWS || kernel < 0.5 {
        return textureSampleCompareLevel(shadow_atlas, shadow_sampler, clamp_to_tile(t, q.xy), q.z);
    }
    var lit = 0.0;
    for (var i = 0u; i < FILTER_TAPS; i++) {
        let offset = disc_tap(i, FILTER_TAPS) * kernel;
        let uv = clamp_to_tile(t, q.xy + offset * shadow_params.inv_atlas_size);
        let z = tile_depth(t, d_centre + dot(slope, offset));
        lit += textureSampleCompareLevel(shadow_atlas, shadow_sampler, uv, z);
    }
    return lit / f32(FILTER_TAPS);
}
