// The occluder search of SSDO direct, its bounce and the SSAO baseline: how
// one sample direction of a receiver is tested against what the views saw.
// Prepended (after common.wgsl) to the passes that sample, which leave
// group 1 bindings 0 to 2 and group 2 (the extra views) to it. Every caller
// starts from `load_receiver` (`load_searching_receiver` where it searches
// the extra views too) and tests its samples with `search`, so a
// refinement of the search (points along the direction, a second depth
// layer, another view) changes this file only.

// The G-buffer of view 0, the camera's: depth and unit view-space normals.
@group(1) @binding(0) var depth_tex: texture_depth_2d;
@group(1) @binding(1) var normal_tex: texture_2d<f32>;
// With LAYERS = 2, the depth-buffer values of the layers (layers/), read
// in one texel instead of depth_tex: r layer 1, g the back face closing
// layer 1's object, b layer 2, the clear depth where none; and, where g
// holds a back face, a layer 1's normal (common.wgsl normal_code).
@group(1) @binding(2) var layer_depths_tex: texture_2d<f32>;

// The depth layers the search reads (the `layers` setting), a pipeline
// constant so each pipeline compiles only its own test: 1, the visible
// surface with the constant thickness behind it; 2, the solid intervals
// of the layers behind it too.
override LAYERS: u32 = 1u;

// The extra views (views/extra.rs): their cameras, then depth, the normal
// in the main camera's view space and the radiance each surface sends, one
// layer per view. Only the passes that call `search` bind them.
@group(2) @binding(0) var<uniform> extra_views: array<ExtraView, 4>;
@group(2) @binding(1) var view_depth_tex: texture_depth_2d_array;
@group(2) @binding(2) var view_normal_tex: texture_2d_array<f32>;
@group(2) @binding(3) var view_radiance_tex: texture_2d_array<f32>;

// Whether the search consults the extra views, a pipeline constant: a
// pass recorded without views compiles none of their code, which a CPU
// rasteriser otherwise runs in every search even with no views bound
// (docs/performance.md, "The views compiled out").
override VIEWS: bool = false;

// The views the search looks through: view 0, the camera's (`depth_tex`),
// and `extra` extra views (0 with `extra_views = 0`, and for callers that
// do not bind group 2).
struct OccluderView {
    screen: Screen,
    extra: u32,
};

fn camera_view(sc: Screen) -> OccluderView {
    return OccluderView(sc, 0u);
}

// What the search finds along one sample direction.
struct Occluder {
    // occlusion weight in [0, 1] (0: nothing occludes, or nothing was seen)
    weight: f32,
    // the pixel of view 0 whose surface occludes (read only where
    // weight > 0): the bounce's sender
    pixel: vec2<i32>,
    // that surface's view-space point Q
    point: vec3<f32>,
    // Q lies on layer 2 (LAYERS = 2): the sender is layer 2's surface
    layer2: bool,
    // the views that found S behind a surface: bit 0 view 0 (then `pixel`
    // and `point` are its sender), bit k + 1 extra view k
    votes: u32,
    // the sample point S (main view space), where the bounce looks for a
    // sender in the extra views
    sample: vec3<f32>,
    // the previous point's distance from P (0: P itself): S was found in
    // the stretch between it and S, which refine_sender halves
    prev_reach: f32,
    // view 0's solid at S's pixel: layer 1's front and back view z (the
    // back NO_BACK where none closes it), for the next point's straddle test
    interval: vec2<f32>,
    // the plane of layer 1's front face at S's pixel, where a back face
    // closes it: its normal n and n · Q (all 0 where none, which no normal
    // agrees with), the next point's witness for the plane-crossing test
    plane: vec4<f32>,
};

// The back face's view z where none is known: nothing lies behind it.
const NO_BACK: f32 = -3.0e38;

// A point S (main view space) as extra view k sees it: S in that view's
// space, the pixel it projects to (clamped), whether the view contains S
// (in front of its camera, inside its frame) and the surface Q seen there
// in that view's space (depth the clear depth where there is none).
struct ViewSurface {
    s: vec3<f32>,
    pixel: vec2<i32>,
    contains: bool,
    seen: bool,
    q: vec3<f32>,
};

fn extra_surface(k: u32, s_main: vec3<f32>) -> ViewSurface {
    let ev = extra_views[k];
    let s = (ev.view_from_main * vec4<f32>(s_main, 1.0)).xyz;
    let in_front = s.z < 0.0;
    let w = select(1.0, -s.z, in_front);
    let ndc = (ev.proj_scale * s.xy + ev.proj_offset * s.z) / w;
    let at = floor(vec2<f32>((ndc.x * 0.5 + 0.5) * ev.size.x, (0.5 - ndc.y * 0.5) * ev.size.y));
    let max_pixel = vec2<i32>(ev.size) - 1;
    let q_pixel = vec2<i32>(clamp(at, vec2<f32>(-1.0), ev.size));
    let contains = in_front && all(q_pixel >= vec2<i32>(0)) && all(q_pixel <= max_pixel);
    let pixel = clamp(q_pixel, vec2<i32>(0), max_pixel);
    let depth = textureLoad(view_depth_tex, pixel, i32(k), 0);
    let z = -ev.depth_b / (depth + ev.depth_a);
    let pndc = vec2<f32>(
        (f32(pixel.x) + 0.5) * ev.inv_size.x * 2.0 - 1.0,
        1.0 - (f32(pixel.y) + 0.5) * ev.inv_size.y * 2.0,
    );
    let q = vec3<f32>((pndc * -z - ev.proj_offset * z) / ev.proj_scale, z);
    return ViewSurface(s, pixel, contains, contains && depth != ev.clear_depth, q);
}

// A view's verdict on S: whether it contains S (in front of its camera,
// inside its frame), how far S lies behind its surface (`behind`, the
// ramp of occlusion_weight: 0 where S lies in front of the surface or
// over an empty pixel, which proves S open) and its occlusion weight (S
// behind the surface within the thickness rule, the surface above P's
// tangent plane).
struct Vote {
    contains: bool,
    behind: f32,
    weight: f32,
};

// Extra view k's verdict on S for the receiver at p (normal n): the test
// of one layer (occlusion_weight, thickness_fade) along that view's axis.
fn extra_vote(k: u32, o: Occlusion, p: vec3<f32>, n: vec3<f32>, s_main: vec3<f32>) -> Vote {
    let vs = extra_surface(k, s_main);
    let gap = vs.q.z - vs.s.z;
    let q_main = (extra_views[k].main_from_view * vec4<f32>(vs.q, 1.0)).xyz;
    let height = dot(n, q_main - p);
    let behind = select(0.0, clamp((gap - o.bias) * o.inv_bias, 0.0, 1.0), vs.seen);
    let above = clamp((height - o.bias) * o.inv_bias, 0.0, 1.0);
    return Vote(vs.contains, behind, behind * above * thickness_fade(o, gap));
}

// The views' combined verdict on S (docs/design.md section 9.3). A view
// that sees S in front of its surface proves it open, so S is occluded
// only as far as every view that contains it finds it behind a surface
// (the least `behind`); and then as much as the surest view says, the
// largest weight: a view that sees S far behind its surface cannot tell
// a solid from a separate object in front (the thickness rule's guess),
// and one that sees S just behind a surface can. Where no extra view
// contains S, view 0's own test (as without extra views). Where view 0
// sees S in front of its surface (contained, `behind` and weight 0) S is
// open whatever the others say, so they are not asked: in an open scene
// most points, which would otherwise pay a projection and a depth read
// per view.
fn combine_views(v: OccluderView, o: Occlusion, p: vec3<f32>, n: vec3<f32>, s: vec3<f32>, view0: Vote, found: Occluder) -> Occluder {
    var out = found;
    var open = select(1.0, view0.behind, view0.contains);
    var weight = select(0.0, view0.weight, view0.contains);
    var votes = select(0u, 1u, view0.contains && view0.weight > 0.0);
    var seen = false;
    let proven_open = view0.contains && !(view0.behind > 0.0) && !(view0.weight > 0.0);
    for (var k = 0u; k < v.extra && !proven_open; k++) {
        let e = extra_vote(k, o, p, n, s);
        if e.contains {
            open = min(open, e.behind);
            weight = max(weight, e.weight);
            seen = true;
            votes |= select(0u, 2u << k, e.weight > 0.0);
        }
    }
    out.weight = select(view0.weight, open * weight, seen);
    out.votes = votes;
    out.sample = s;
    return out;
}

// Tests the sample S = p + dir · reach of the receiver at p (normal n) in
// view `v`: S is projected to the screen, the surfaces seen at its pixel
// are read back, and S occludes where it lies inside a solid. With one
// layer that is the visible surface Q and the constant thickness behind it.
// With two, the surfaces along the pixel's ray are layer 1's front face Q,
// the back face closing Q's object (where one does) and layer 2's front
// face Q2, and S is inside a solid when an odd number of them lie in front
// of it (the parity test): between Q and its back face, or behind Q2 (whose
// own back face is not known: the constant thickness applies, and behind
// Q where no back face closes it). A thin solid whose surface separates the
// receiver from S still occludes S behind it (the crossing test below),
// and so does one that the previous point along the direction lies behind
// while S lies in front of it (the straddle and plane-crossing tests:
// `prev_reach` is that point's distance from p, 0 for the first;
// `prev_interval` and `prev_plane` what its pixel showed).
// Samples behind the camera, off screen or over empty pixels are
// unoccluded (weight 0) in view 0; the extra views then have their say
// (combine_views).
//
// Written without branches: the pixel is clamped to the screen and read
// whatever the sample, and the tests only zero the weight. A CPU rasteriser
// runs a branch's body for the whole group of pixels anyway, and merging the
// occluder's pixel and point out of several branches costs the bounce more
// than the read it would skip.
fn find_occluder(v: OccluderView, o: Occlusion, p: vec3<f32>, n: vec3<f32>, dir: vec3<f32>, reach: f32, prev_reach: f32, prev_interval: vec2<f32>, prev_plane: vec4<f32>) -> Occluder {
    let sc = v.screen;
    let s = p + dir * reach;
    let in_front = s.z < 0.0;
    // Kept finite behind the camera, so the conversion to pixels is defined.
    let w = select(1.0, -s.z, in_front);
    let ndc = (sc.proj_scale * s.xy + sc.proj_offset * s.z) / w;
    let at = floor(vec2<f32>((ndc.x * 0.5 + 0.5) * sc.size.x, (0.5 - ndc.y * 0.5) * sc.size.y));
    let q_pixel = vec2<i32>(clamp(at, vec2<f32>(-1.0), sc.size));
    let on_screen = all(q_pixel >= vec2<i32>(0)) && all(q_pixel <= sc.max_pixel);
    let pixel = clamp(q_pixel, vec2<i32>(0), sc.max_pixel);
    if LAYERS == 1u {
        let depth = textureLoad(depth_tex, pixel, 0);
        let q = view_position(sc, pixel, depth);
        let seen = in_front && on_screen && has_geometry(sc, depth);
        let w1 = select(0.0, occlusion_weight(o, p, n, s, q) * thickness_fade(o, q.z - s.z), seen);
        let behind0 = select(0.0, clamp((q.z - s.z - o.bias) * o.inv_bias, 0.0, 1.0), seen);
        let view0 = Vote(in_front && on_screen, behind0, w1);
        return combine_views(v, o, p, n, s, view0, Occluder(w1, pixel, q, false, 0u, s, prev_reach, vec2<f32>(q.z, NO_BACK), vec4<f32>(0.0)));
    }
    let layers = textureLoad(layer_depths_tex, pixel, 0);
    let q = view_position(sc, pixel, layers.r);
    let seen = in_front && on_screen && has_geometry(sc, layers.r);
    let gap = q.z - s.z;
    // Layer 1 to its back face: the object's measured thickness. Beyond the
    // back face S is outside the solid, but still counts (up to the
    // constant thickness) where P lies in front of Q's surface: the way
    // from P to S then crosses that surface, a thin wall between them (a
    // room's wall seen from inside), not an object that only hides S from
    // the camera.
    let back_z = view_z_from_depth(sc, layers.g);
    let n_q = decode_normal(layers.a);
    let crosses = dot(n_q, p - q) > o.bias;
    let measured = max(interval_fade(o, gap, q.z - back_z), select(0.0, thickness_fade(o, gap), crosses));
    let has_back = has_geometry(sc, layers.g);
    let fade1 = select(thickness_fade(o, gap), measured, has_back);
    // The straddle test: the previous point along the direction (P itself
    // for the first) lies behind the solid's back face at S's pixel and S
    // in front of its front face, so the way between them passed through
    // the solid (a thin plank the points straddle, which no point lands in).
    // Tested at S's pixel and at the previous point's (`prev_interval`),
    // as the solid between them is seen at both.
    let prev_z = p.z + dir.z * prev_reach;
    let above = clamp((dot(n, q - p) - o.bias) * o.inv_bias, 0.0, 1.0);
    let here = select(0.0, clamp((back_z - prev_z - o.bias) * o.inv_bias, 0.0, 1.0), has_back)
        * (1.0 - clamp((gap - o.bias) * o.inv_bias, 0.0, 1.0));
    let there = clamp((prev_interval.y - prev_z - o.bias) * o.inv_bias, 0.0, 1.0)
        * clamp((s.z - prev_interval.x - o.bias) * o.inv_bias, 0.0, 1.0);
    // The plane-crossing test: S lies in front of the plane of Q's face and
    // the previous point behind the plane of the back face on the same
    // ray (Q · back_z / Q.z; the solid's thickness along n_Q), so the way
    // between them crossed the slab between the planes; and the previous
    // point's pixel saw the same plane (`prev_plane`: coplanar, normals
    // agreeing), so the slab spans the screen line between the two pixels
    // (a convex face seen at both ends is seen all along) and holds the
    // crossing, not only its plane (no halo beyond a plank's far edge).
    let prev = p + dir * prev_reach;
    let slab = dot(n_q, q) * (1.0 - back_z / q.z);
    let witness = select(0.0, 1.0 - clamp((abs(dot(prev_plane.xyz, q) - prev_plane.w) - o.bias) * o.inv_bias, 0.0, 1.0), dot(prev_plane.xyz, n_q) > 0.99);
    let through = clamp((dot(n_q, s - q) - o.bias) * o.inv_bias, 0.0, 1.0)
        * clamp((-dot(n_q, prev - q) - slab - o.bias) * o.inv_bias, 0.0, 1.0);
    let plane_crossing = select(0.0, through * witness, has_back);
    let crossing = max(max(here, there), plane_crossing) * above;
    let w1 = select(0.0, max(occlusion_weight(o, p, n, s, q) * fade1, crossing), seen);
    let q2 = view_position(sc, pixel, layers.b);
    let seen2 = in_front && on_screen && has_geometry(sc, layers.b);
    let w2 = select(0.0, occlusion_weight(o, p, n, s, q2) * thickness_fade(o, q2.z - s.z), seen2);
    // Layer 1's interval first: it is the nearer sender.
    let on2 = !(w1 > 0.0) && w2 > 0.0;
    let w12 = select(w1, w2, on2);
    // S in front of layer 1 proves it open, unless the way to it
    // straddled the solid.
    let behind0 = select(0.0, max(clamp((gap - o.bias) * o.inv_bias, 0.0, 1.0), crossing), seen);
    let view0 = Vote(in_front && on_screen, behind0, w12);
    let interval = vec2<f32>(q.z, select(NO_BACK, back_z, has_back && seen));
    let plane = select(vec4<f32>(0.0), vec4<f32>(n_q, dot(n_q, q)), has_back && seen);
    return combine_views(v, o, p, n, s, view0, Occluder(w12, pixel, select(q, q2, on2), on2, 0u, s, prev_reach, interval, plane));
}

// The occlusion rule's constants, read once per pixel like Screen.
struct Occlusion {
    bias: f32,
    inv_bias: f32,
    inv_thickness: f32,
};

fn load_occlusion() -> Occlusion {
    return Occlusion(frame.bias, 1.0 / max(frame.bias, 1e-20), 1.0 / frame.thickness);
}

// Occlusion weight of sample S for the receiver at P (normal n) against the
// front face Q seen at S's pixel (all view space), before the fade at the
// solid's far side. S occludes when it lies behind Q (gap along the view
// axis) and Q rises above P's tangent plane; both tests ramp in linearly
// over one bias length beyond the bias, so tiny depth or normal differences
// never flip a sample. The tangent-plane test keeps a flat surface from
// occluding itself at grazing angles, where the depth at a pixel's centre
// can lie far in front of a sample projected near the pixel's edge.
fn occlusion_weight(o: Occlusion, p: vec3<f32>, n: vec3<f32>, s: vec3<f32>, q: vec3<f32>) -> f32 {
    let gap = q.z - s.z;
    let height = dot(n, q - p);
    let behind = clamp((gap - o.bias) * o.inv_bias, 0.0, 1.0);
    let above = clamp((height - o.bias) * o.inv_bias, 0.0, 1.0);
    return behind * above;
}

// The far side of a solid of unknown depth, S lying `gap` behind its front
// face: a surface far in front of S is a separate foreground object, not an
// occluder (no halos), so the weight fades linearly from 1 at a gap of
// `thickness` to 0 at twice that.
fn thickness_fade(o: Occlusion, gap: f32) -> f32 {
    return clamp(2.0 - gap * o.inv_thickness, 0.0, 1.0);
}

// The far side of a solid `depth` deep along the view axis (its back face
// measured): full weight inside, none beyond one bias length past the back.
fn interval_fade(o: Occlusion, gap: f32, depth: f32) -> f32 {
    return clamp((depth - gap) * o.inv_bias + 1.0, 0.0, 1.0);
}

// A receiver of the sample loop: the surface seen at a pixel, its tangent
// frame and interleaved sample set, and the search's constants, read once
// per pixel (on CPU rasterisers a uniform read inside the loop is a
// bounds-checked load per sample).
struct Receiver {
    // false over empty pixels: nothing to shade
    valid: bool,
    // view-space position P and unit normal n
    pos: vec3<f32>,
    n: vec3<f32>,
    // tangent frame around n (columns t, b, n)
    basis: mat3x3<f32>,
    // index of the set's first sample in `sample_sets`
    first: u32,
    radius: f32,
    // points tested along each direction (the `steps` setting) and 1/steps
    steps: u32,
    inv_steps: f32,
    view: OccluderView,
    rule: Occlusion,
};

// The receiver seen at pixel `p`, taking the interleaved sample set of
// `set_pixel` (p itself, or the bounce's texel at half resolution).
fn load_receiver(p: vec2<i32>, set_pixel: vec2<i32>) -> Receiver {
    let sc = load_screen();
    let depth = textureLoad(depth_tex, p, 0);
    let n = textureLoad(normal_tex, p, 0).xyz;
    return Receiver(
        has_geometry(sc, depth),
        view_position(sc, p, depth),
        n,
        tangent_frame(n),
        sample_set(set_pixel) * frame.samples,
        frame.radius,
        frame.steps,
        1.0 / f32(frame.steps),
        camera_view(sc),
        load_occlusion(),
    );
}

// `load_receiver` for the passes that bind the extra views (group 2): the
// search consults them too where the pipeline has VIEWS.
fn load_searching_receiver(p: vec2<i32>, set_pixel: vec2<i32>) -> Receiver {
    var r = load_receiver(p, set_pixel);
    if VIEWS {
        r.view.extra = extra_views[0].count;
    }
    return r;
}

// `load_searching_receiver` for the ambient term (`direct`, `ssao`), whose
// slab is `direct_thickness`: thinner while the far-field maps stand for the
// occluders beyond r that a deep slab otherwise has to stand in for.
fn load_ambient_receiver(p: vec2<i32>) -> Receiver {
    var r = load_searching_receiver(p, p);
    r.rule.inv_thickness = 1.0 / frame.direct_thickness;
    return r;
}

// One sample direction of a receiver: the view-space direction ω_i and how
// far along it the sample point lies (λ_i, world units).
struct SampleRay {
    dir: vec3<f32>,
    reach: f32,
};

// Sample `i` (0 ≤ i < N) of the receiver's set, turned into view space.
fn receiver_sample(r: Receiver, i: u32) -> SampleRay {
    let smp = sample_sets[r.first + i];
    return SampleRay(r.basis * smp.xyz, smp.w * r.radius);
}

// What the search finds along sample ray `ray` of receiver `r`: the
// nearest of `steps` points along the direction that occludes decides, and
// is the bounce's sender. With steps = 1 the point is the sample point
// itself, at λ_i (the paper's test). With k = steps > 1, point j < k − 1
// lies at (λ_i + j r) / k, one point in each of the first k − 1 k-ths of
// (0, r] at the fraction of it that λ_i is of r, and the last at r: the
// whole segment within r is searched, so occluders nearer than λ_i and
// thin ones a single point overshoots are found, and the end point finds
// every occluder within r that is at least one k-th of r deep (as the
// constant thickness takes every surface to be), whose hit a jittered last
// point could fall short of (docs/design.md, estimators). The search stops
// at the first occluding point, so only open directions pay every step.
fn search(r: Receiver, ray: SampleRay) -> Occluder {
    var prev = ray.reach * r.inv_steps;
    // P is the surface seen at its own pixel: nothing there hides it.
    var found = find_occluder(r.view, r.rule, r.pos, r.n, ray.dir, prev, 0.0, vec2<f32>(r.pos.z, NO_BACK), vec4<f32>(0.0));
    for (var j = 1u; j < r.steps && !(found.weight > 0.0); j++) {
        let stratum = (ray.reach + f32(j) * r.radius) * r.inv_steps;
        let reach = select(stratum, r.radius, j + 1u == r.steps);
        found = find_occluder(r.view, r.rule, r.pos, r.n, ray.dir, reach, prev, found.interval, found.plane);
        prev = reach;
    }
    return found;
}

// Sets of the interleaving pattern (4 x 4), over which `screen_sun_ray`
// spreads its directions.
const SUN_SETS: u32 = 16u;

// With `sun = screen`, the direction towards the sun that receiver `r`'s
// set tests: set k of the 16 takes point k of a Vogel spiral over the disc
// (radius sqrt((k + ½) / 16), angle k times the golden angle), so the blur's
// average over a tile is the disc's visibility; its points lie at the
// set's first λ, as a sample direction's would.
fn screen_sun_ray(r: Receiver) -> SampleRay {
    let l = normalize((frame.view_from_world * vec4<f32>(frame.env_sun_direction.xyz, 0.0)).xyz);
    let k = f32(r.first / frame.samples);
    let cos_radius = frame.env_sun_direction.w;
    let spread = sqrt((k + 0.5) / f32(SUN_SETS)) * sqrt(max(1.0 - cos_radius * cos_radius, 0.0));
    let angle = k * 2.3999632;
    let around = tangent_frame(l);
    let dir = normalize(l + spread * (cos(angle) * around[0] + sin(angle) * around[1]));
    return SampleRay(dir, sample_sets[r.first].w * r.radius);
}

// With `sun = screen`, the light (unscaled) that occluders within r take
// from the sun at receiver `r`: its irradiance there, E_sun max(n·l, 0)/π,
// times the search's occlusion along the set's direction of the disc
// (`screen_sun_ray`). Sampled apart from the cosine directions, which read
// the residual environment: 16 directions a pixel find a disc half a
// degree across about once a tile.
fn screen_sun_occluded(r: Receiver) -> vec3<f32> {
    if !env_sun_screen() {
        return vec3<f32>(0.0);
    }
    let light = screen_sun_light(r.n);
    let ray = screen_sun_ray(r);
    if all(light == vec3<f32>(0.0)) || dot(r.n, ray.dir) <= 0.0 {
        return vec3<f32>(0.0);
    }
    return light * search(r, ray).weight;
}

// The occlusion rule for a point `step` along the way from the previous
// one, beyond r: the thickness plus the view depth the way spans over that
// step (search_beyond says why).
fn widened_rule(r: Receiver, ray: SampleRay, step: f32) -> Occlusion {
    var rule = r.rule;
    rule.inv_thickness = 1.0 / (frame.thickness + abs(ray.dir.z) * step);
    return rule;
}

// The bounce's search beyond r (`bounce_reach`, docs/design.md section
// 9.5): a direction that `search` found open (or partly occluded, its
// result `near`) goes on over (r, far] with `steps` points placed there as
// `search` places them within r: point j < k − 1 at r + (far − r)(λ_i / r +
// j) / k, the last at far itself. The nearest occluding one sends the light
// of a surface beyond r, which the points within r cannot reach (the floor
// seen from the far side of a box, a room's far wall). The straddle and
// plane-crossing tests carry on from the last point within r. These
// points lie farther apart than the constant thickness would let a surface
// be crossed unseen: seen at a grazing angle, a floor the way dips under
// lies many thicknesses in front of the next point at its pixel. So each
// point takes the thickness plus the view depth the way spans from the
// previous point, and a surface that depth in front still occludes (the
// way passed behind it since the previous point).
fn search_beyond(r: Receiver, ray: SampleRay, far: f32, near: Occluder) -> Occluder {
    let span = (far - r.radius) * r.inv_steps;
    let jitter = ray.reach / r.radius;
    // With one step the last point within r is λ_i itself.
    var prev = select(ray.reach, r.radius, r.steps > 1u);
    var found = near;
    for (var j = 0u; j < r.steps; j++) {
        let reach = select(r.radius + (jitter + f32(j)) * span, far, j + 1u == r.steps);
        let rule = widened_rule(r, ray, reach - prev);
        found = find_occluder(r.view, rule, r.pos, r.n, ray.dir, reach, prev, found.interval, found.plane);
        if found.weight > 0.0 {
            break;
        }
        prev = reach;
    }
    return found;
}

// Where along its stretch the way enters the occluder that `search` or
// `search_beyond` found (`bounce_refine` halvings, docs/design.md section
// 9.5): the midpoint of the stretch between the previous point and S is
// tested, and where it is occluded too it is the nearer witness, so the
// stretch shrinks towards the way's entry into the solid; else towards S.
// The found occluder's weight is kept (the bounce and `direct` agree on
// what is occluded); only the sender moves. Without it the sender is the
// surface seen at S's pixel, up to r / steps past the entry: on a ceiling
// or wall seen at a grazing angle, a surface far from it (docs/quality.md).
// A midpoint is tested as a first point (no straddle witness before it),
// with the constant thickness within r and, beyond r, the thickness
// widened over the half stretch as search_beyond widens it (`beyond`: S
// was found there).
fn refine_sender(r: Receiver, ray: SampleRay, found: Occluder, beyond: bool) -> Occluder {
    var lo = found.prev_reach;
    var hi = length(found.sample - r.pos);
    var sender = found;
    for (var b = 0u; b < frame.bounce_refine; b++) {
        let mid = 0.5 * (lo + hi);
        var rule = r.rule;
        if beyond {
            rule = widened_rule(r, ray, mid - lo);
        }
        let m = find_occluder(r.view, rule, r.pos, r.n, ray.dir, mid, lo, vec2<f32>(r.pos.z, NO_BACK), vec4<f32>(0.0));
        if m.weight > 0.0 {
            hi = mid;
            sender = m;
        } else {
            lo = mid;
        }
    }
    sender.weight = found.weight;
    return sender;
}
