// The far-field bounce's maps as SSDO's bounce reads them (shadows/
// far_bounce.rs): group 3, and the light the surface beyond a point sends
// back along a way.

// Whether the bounce reads the maps (far_bounce_off.wgsl: false).
const FAR_BOUNCE: bool = true;

// shadows/far_bounce.rs FarBounceMapGpu, field for field.
struct FarBounceMap {
    // atlas texel x, texel y and reversed depth of world point p: row · (p, 1)
    texel_from_world: array<vec4<f32>, 3>,
    // the tile's corners in atlas texels (x0, y0, x1, y1)
    tile: vec4<f32>,
    // the cell's unit centre direction c, w the lift along n
    toward: vec4<f32>,
};

// shadows/far_bounce.rs FarBounceGpu, field for field.
struct FarBounce {
    // cells per cube-face side g (6 g² maps)
    cells: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
    maps: array<FarBounceMap, 96>,
};

@group(3) @binding(0) var far_bounce_depth: texture_depth_2d;
@group(3) @binding(1) var far_bounce_radiance: texture_2d<f32>;
@group(3) @binding(2) var<uniform> far_bounce: FarBounce;

// The cell world direction d points through (shadows/far_bounce.rs
// cell_of, the same arithmetic): the largest component picks the face
// (x before y before z on ties), the other two over it the cell.
fn far_bounce_cell(d: vec3<f32>) -> u32 {
    let a = abs(d);
    var axis = 2u;
    var uv = d.xy / a.z;
    if a.x >= a.y && a.x >= a.z {
        axis = 0u;
        uv = d.yz / a.x;
    } else if a.y >= a.z {
        axis = 1u;
        uv = d.xz / a.y;
    }
    let g = far_bounce.cells;
    let face = 2u * axis + select(0u, 1u, d[axis] < 0.0);
    let cell = vec2<u32>(clamp(floor(0.5 * (uv + 1.0) * f32(g)), vec2<f32>(0.0), vec2<f32>(f32(g - 1u))));
    return (face * g + cell.y) * g + cell.x;
}

// Lookups per way (the iterations of far_bounce_light).
const FAR_BOUNCE_STEPS: u32 = 4u;

// The light sent back towards world point p (unit normal n) by the surface
// that the way along world direction w meets beyond `start`, as the map of
// w's cell holds it. The map sees along the cell's direction c, not along
// w, so the way is followed through it as a height field seen from its
// eye: from X = p + start·w (lifted 1.5 texels along n), the surface stored
// at X's texel lies a depth Δ nearer the eye, and X moves on along w by the
// distance that covers Δ (FAR_BOUNCE_STEPS lookups). The way meets a
// surface where X comes level with or in front of the one stored at its
// texel and that surface lies within the last step's depth (it crossed
// it), or where one is still ahead after the last step; it sends that
// texel's radiance. Nothing ahead of the first X, a surface behind the last
// step (the way passed a silhouette: the top of a wall it clears), or X
// leaving the map: nothing. A cell whose c lies below the receiver's
// tangent plane would see the receiver's own surface: nothing.
fn far_bounce_light(p: vec3<f32>, n: vec3<f32>, w: vec3<f32>, start: f32) -> vec3<f32> {
    let k = far_bounce_cell(w);
    let m = far_bounce.maps[k];
    if dot(n, m.toward.xyz) <= 0.0 {
        return vec3<f32>(0.0);
    }
    let rows = m.texel_from_world;
    // Depth per unit along w (w lies within the cell, so towards the eye).
    let rate = dot(rows[2].xyz, w);
    let near_enough = 4.0 / 3.0 * m.toward.w * length(rows[2].xyz);
    var x = p + w * start + n * m.toward.w;
    var texel = vec2<i32>(0);
    var last = 0.0;
    for (var i = 0u; i < FAR_BOUNCE_STEPS; i++) {
        let xh = vec4<f32>(x, 1.0);
        let xy = vec2<f32>(dot(rows[0], xh), dot(rows[1], xh));
        if any(xy < m.tile.xy) || any(xy >= m.tile.zw) {
            return vec3<f32>(0.0);
        }
        texel = vec2<i32>(xy);
        let stored = textureLoad(far_bounce_depth, texel, 0);
        let depth = dot(rows[2], xh);
        let ahead = stored - depth;
        if ahead < near_enough {
            if i > 0u && stored >= last - near_enough {
                break;
            }
            return vec3<f32>(0.0);
        }
        last = depth;
        x += w * (ahead / max(rate, 1e-6));
    }
    return textureLoad(far_bounce_radiance, texel, 0).rgb;
}
