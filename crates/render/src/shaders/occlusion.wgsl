// The occluder search of SSDO direct, its bounce and the SSAO baseline: how
// one sample direction of a receiver is tested against what the camera saw.
// Prepended (after common.wgsl) to the passes that sample, which leave
// group 1 bindings 0 and 1 to it. Every caller starts from `load_receiver`
// and tests its samples with `search`, so a refinement of the search (points
// along the direction, a second depth layer, another view) changes this
// file only.

// The G-buffer of view 0, the camera's: depth and unit view-space normals.
@group(1) @binding(0) var depth_tex: texture_depth_2d;
@group(1) @binding(1) var normal_tex: texture_2d<f32>;

// A view the search looks through: the screen it projects samples to and
// reads depth from. Only the camera's (view 0, `depth_tex`) exists today.
struct OccluderView {
    screen: Screen,
};

fn camera_view(sc: Screen) -> OccluderView {
    return OccluderView(sc);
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
};

// Tests the sample S = p + dir · reach of the receiver at p (normal n) in
// view `v`: S is projected to the screen, the surface Q seen at its pixel is
// read back, and `occlusion_weight` decides. Samples behind the camera, off
// screen or over empty pixels are unoccluded (weight 0).
//
// Written without branches: the pixel is clamped to the screen and read
// whatever the sample, and the tests only zero the weight. A CPU rasteriser
// runs a branch's body for the whole group of pixels anyway, and merging the
// occluder's pixel and point out of several branches costs the bounce more
// than the read it would skip.
fn find_occluder(v: OccluderView, o: Occlusion, p: vec3<f32>, n: vec3<f32>, dir: vec3<f32>, reach: f32) -> Occluder {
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
    let depth = textureLoad(depth_tex, pixel, 0);
    let q = view_position(sc, pixel, depth);
    let seen = in_front && on_screen && has_geometry(sc, depth);
    return Occluder(select(0.0, occlusion_weight(o, p, n, s, q), seen), pixel, q);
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
        camera_view(sc),
        load_occlusion(),
    );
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

// What the search finds along sample ray `ray` of receiver `r`.
fn search(r: Receiver, ray: SampleRay) -> Occluder {
    return find_occluder(r.view, r.rule, r.pos, r.n, ray.dir, ray.reach);
}
