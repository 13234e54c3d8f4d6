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

// The light sent back towards world point p (unit normal n) by the surface
// that the way along world direction w meets beyond `start`, as the map of
// w's cell holds it: the point X = p + start·w (lifted 1.5 texels along n)
// looks along the cell's direction c through X's texel, and a face stored
// there nearer the map's eye than X lies beyond X and sends its radiance;
// none, or one behind X, sends nothing. A cell whose c lies below the
// receiver's tangent plane would see the receiver's own surface: nothing.
fn far_bounce_light(p: vec3<f32>, n: vec3<f32>, w: vec3<f32>, start: f32) -> vec3<f32> {
    let k = far_bounce_cell(w);
    let m = far_bounce.maps[k];
    if dot(n, m.toward.xyz) <= 0.0 {
        return vec3<f32>(0.0);
    }
    let x = vec4<f32>(p + w * start + n * m.toward.w, 1.0);
    let xy = vec2<f32>(dot(m.texel_from_world[0], x), dot(m.texel_from_world[1], x));
    if any(xy < m.tile.xy) || any(xy >= m.tile.zw) {
        return vec3<f32>(0.0);
    }
    let texel = vec2<i32>(xy);
    if !(textureLoad(far_bounce_depth, texel, 0) > dot(m.texel_from_world[2], x)) {
        return vec3<f32>(0.0);
    }
    return textureLoad(far_bounce_radiance, texel, 0).rgb;
}
