// Contact shadows (shadows/mod.rs): a short march in screen space from a
// lit pixel towards its light, over the distance the shadow maps' bias and
// resolution hide, so small objects keep the shadow where they touch the
// ground. Prepended to the lighting pass after lookup.wgsl; reads the
// lighting pass's depth (`depth_tex`).

const CONTACT_STEPS: u32 = 8u;

// Pipeline constant (lighting/mod.rs LightingVariant): contact shadows on.
override CONTACT_SHADOWS: bool = true;

// 0 when a step of the march from view-space `pos` (normal `n`) towards
// the light (unit `l`, at most `max_distance` away) lies behind the
// visible surface by more than a tolerance and less than the march's
// length (a surface in front of it, not one far in front); else 1. The
// march's ends are projected once and the steps interpolated on screen,
// with the view depth perspective-correct (1/z linear on screen).
fn contact_visibility(sc: Screen, pos: vec3<f32>, n: vec3<f32>, l: vec3<f32>, max_distance: f32) -> f32 {
    let march = min(shadow_params.contact_length, max_distance);
    if !CONTACT_SHADOWS || march <= 0.0 {
        return 1.0;
    }
    let step = march / f32(CONTACT_STEPS);
    // Off the receiver by a quarter step, so that it does not hide itself;
    // the tolerance covers a pixel's depth range on a tilted plane.
    let start = pos + n * (0.25 * step);
    let end = start + l * march;
    if end.z >= -1e-3 {
        // The march leaves the view towards the camera.
        return 1.0;
    }
    let screen = vec2<f32>(0.5, -0.5) * sc.size;
    let ndc0 = (sc.proj_scale * start.xy + sc.proj_offset * start.z) / -start.z;
    let ndc1 = (sc.proj_scale * end.xy + sc.proj_offset * end.z) / -end.z;
    let px0 = ndc0 * screen + 0.5 * sc.size;
    let px1 = ndc1 * screen + 0.5 * sc.size;
    let inv_z0 = 1.0 / start.z;
    let inv_z1 = 1.0 / end.z;
    // A pixel's width at the receiver, and the depth the receiver's own
    // plane spans across 1.5 of them (its slope seen from the camera): a
    // step that lands on a neighbouring pixel of the same surface is not
    // an occluder.
    let pixel = -pos.z * 2.0 / (sc.proj_scale.y * sc.size.y);
    let slope = min(length(n.xy) / max(abs(n.z), 1e-3), 8.0);
    let surface = 1.5 * pixel * slope;
    var seen = 1.0;
    for (var i = 1u; i <= CONTACT_STEPS; i++) {
        let t = f32(i) / f32(CONTACT_STEPS);
        let q = vec2<i32>(floor(mix(px0, px1, t)));
        let inside = all(q >= vec2<i32>(0)) && all(q <= sc.max_pixel);
        let d = textureLoad(depth_tex, clamp(q, vec2<i32>(0), sc.max_pixel), 0);
        let z = 1.0 / mix(inv_z0, inv_z1, t);
        let gap = view_z_from_depth(sc, d) - z;
        let tolerance = 0.25 * step + 0.004 * -z + surface;
        if inside && has_geometry(sc, d) && gap > tolerance && gap < march {
            seen = 0.0;
        }
    }
    return seen;
}
