// Contact shadows (shadows/mod.rs): a short march in screen space from a
// lit pixel towards its light, over the distance the shadow maps' bias and
// resolution hide, so small objects keep the shadow where they touch the
// ground. Prepended to the lighting pass after lookup.wgsl; reads the
// lighting pass's depth (`depth_tex`).

const CONTACT_STEPS: u32 = 8u;

// 0 when a step of the march from view-space `pos` (normal `n`) towards
// the light (unit `l`, at most `max_distance` away) lies behind the
// visible surface by more than a tolerance and less than the march's
// length (a surface in front of it, not one far in front); else 1.
fn contact_visibility(sc: Screen, pos: vec3<f32>, n: vec3<f32>, l: vec3<f32>, max_distance: f32) -> f32 {
    let length = min(shadow_params.contact_length, max_distance);
    if length <= 0.0 {
        return 1.0;
    }
    let step = length / f32(CONTACT_STEPS);
    // Off the receiver by a fraction of a step, so that it does not hide
    // itself; the tolerance covers a pixel's depth range on a tilted plane.
    let start = pos + n * (0.25 * step);
    for (var i = 1u; i <= CONTACT_STEPS; i++) {
        let s = start + l * (step * f32(i));
        if s.z >= -1e-4 {
            break;
        }
        let q = project_to_pixel(sc, s);
        if q.x < 0 {
            break;
        }
        let d = textureLoad(depth_tex, q, 0);
        if !has_geometry(sc, d) {
            continue;
        }
        let gap = view_z_from_depth(sc, d) - s.z;
        let tolerance = 0.25 * step + 0.004 * -s.z;
        if gap > tolerance && gap < length {
            return 0.0;
        }
    }
    return 1.0;
}
