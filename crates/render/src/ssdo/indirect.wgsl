// Pass 5, SSDO indirect: one diffuse bounce from the occluders of pass 3.
// Each occluded sample's visible surface point Q_i is a sender with normal
// n_s and outgoing diffuse radiance L_s = light (diffuse) + direct there.
// Two estimators (`bounce_estimator`, docs/design.md section 9.5):
//
// patch, the paper's form-factor sum over sender patches:
//
//   L_ind(P) = Σ_i ρ/π · L_s · (1 − V_i) · A_s · cos θ_s · cos θ_r / d_i²,
//   A_s = π r² / N · bounce
//
// d_i = |P − Q_i| clamped from below; both cosines clamped at 0, so
// back-facing senders and senders below P's tangent plane add nothing. The
// sum is capped at what the occluded directions could bring at most,
// bounce · (Σ_i (1 − V_i) / N) · max_i L_s (per channel): senders filling
// a share of P's cosine-weighted hemisphere cannot send more than that
// share of their brightest radiance, which patches close to P, weighted by
// 1/d², would otherwise exceed.
//
// gather, the Monte-Carlo sum of the cosine-distributed directions:
//
//   L_ind(P) = ρ/N · bounce · Σ_i (1 − V_i) · L_s · [cos θ_s > 0]
//
// the radiance each occluded direction brings, as `direct` weighs the
// sky; a sender facing away from P is not the surface the direction hits,
// so it adds nothing here either.
//
// With `bounce_reach` > 1 every other direction, where open within r,
// searches on beyond r (occlusion.wgsl search_beyond) and the surface it
// finds there sends by twice the gather weight, 2ρ/N · bounce · L_s,
// whatever the estimator.
//
// Each sender is the surface where the way enters the occluder, found by
// `bounce_refine` halvings of the stretch the search found it in
// (occlusion.wgsl refine_sender).
//
// With `far_bounce` (shadows/far_bounce_lookup.wgsl) what the search
// leaves open along a direction, from where it ended (r, or `bounce_reach`
// · r for the directions that search beyond r), takes the light of the
// surface the far-field bounce's map of the direction's cell holds beyond
// that point, by the same weight as the search's senders (ρ/N, or 2ρ/N for
// the directions beyond r).
//
// With `hidden_senders`, a direction whose surface faces away from P, or
// whose way does not visibly enter that surface's face (entry_seen), hit a
// surface the camera does not see, and sends hidden_sender's estimate of
// its light instead of nothing.
//
// Written without the receiver's albedo ρ (the blur multiplies it in).
//
// At half resolution (`indirect_resolution = half`) the pass is drawn into
// the top-left quarter of its target: texel t stands for the full-resolution
// pixel 2t, whose G-buffer it reads, and takes its interleaved sample set
// from t, so the pattern repeats every 4 texels as at full resolution.
// Senders are still read at full resolution. With `layers = 2` an occluder
// the search found on layer 2 sends layer 2's own normal and radiance (a
// wall hidden behind a pillar still lights the floor beside the pillar),
// lit at the bounce's resolution (common.wgsl sender2_texel).

const BOUNCE_PATCH: u32 = 0u;
const BOUNCE_GATHER: u32 = 1u;

// Whether the search goes on beyond r (`bounce_reach` > 1), a pipeline
// constant: with it off the pipeline is the bounce within r alone, without
// the registers and code the search beyond r costs a CPU rasteriser.
override BEYOND: bool = false;

// Group 1: bindings 0 to 2, the depth, normals and layer depths, are
// occlusion.wgsl's (group 2 too, the extra views); then the senders' point light and their blurred direct
// light, and layer 2's normal and outgoing radiance packed in one texel
// (layers/, targets.rs SENDER2_FORMAT).
@group(1) @binding(3) var light_diffuse_tex: texture_2d<f32>;
@group(1) @binding(4) var direct_tex: texture_2d<f32>;
@group(1) @binding(5) var sender2_tex: texture_2d<f32>;
// The albedo, for the senders the camera does not see.
@group(1) @binding(6) var albedo_tex: texture_2d<f32>;

// Whether senders the camera does not see get an estimate of their light
// (`hidden_senders`), a pipeline constant: without it the pass is the
// bounce of the seen faces alone, without the reads the tests cost (a CPU
// rasteriser pays for a uniform branch's both sides).
override HIDDEN: bool = false;

// The surface an occluded direction hits, as the bounce sees it: its
// normal, outgoing diffuse radiance and view-space point.
struct Sender {
    n: vec3<f32>,
    l: vec3<f32>,
    q: vec3<f32>,
};

// The curvature of the surface seen at pixel `qi` (view depth q.z, unit
// normal n), in 1/length: the normal's change to the neighbouring pixel
// over the width a pixel spans at that depth, on each screen axis from the
// side where it changes least (a neighbour across an edge or a
// silhouette, or an empty one, belongs to another surface), the larger of
// the two axes. Where the surface is tilted from the camera the two points
// lie farther apart than a pixel's width and the estimate is too high,
// which only widens entry_seen's allowance. Normals alone: the depth reads
// that would measure the distance cost a CPU rasteriser a fifth of the
// bounce.
fn surface_curvature(sc: Screen, qi: vec2<i32>, q: vec3<f32>, n: vec3<f32>) -> f32 {
    var turn = 0.0;
    for (var axis = 0; axis < 2; axis++) {
        var smoothest = 2.0;
        for (var side = -1; side <= 1; side += 2) {
            var offset = vec2<i32>(0);
            offset[axis] = side;
            let p = clamp(qi + offset, vec2<i32>(0), sc.max_pixel);
            if all(p == qi) {
                continue;
            }
            smoothest = min(smoothest, length(textureLoad(normal_tex, p, 0).xyz - n));
        }
        turn = max(turn, smoothest);
    }
    let pixel = -q.z * 2.0 / (sc.proj_scale.y * sc.size.y);
    return turn / max(pixel, 1e-20);
}

// Whether an offset `excess` beyond the bias off the tangent plane of the
// sender's face (normal n_s at found.point), at a squared distance `d2`
// from it, is no more than a surface of the curvature measured there
// departs from its tangent plane (κ d2 / 2); the curvature is read only
// where the offset is positive.
fn curvature_explains(sc: Screen, found: Occluder, n_s: vec3<f32>, excess: f32, d2: f32) -> bool {
    if !(excess > 0.0) {
        return true;
    }
    return !(excess > 0.5 * surface_curvature(sc, found.pixel, found.point, n_s) * d2);
}

// Whether the way from P enters the face of view 0's sender (normal n_s
// at Q) where the camera sees that face. It cannot have where
// - the way's crossing X of the face's plane, between the last open point
//   and S, lies in front of the surface seen at X's pixel: the way passed
//   behind a silhouette (into the gap behind a box, which the box's top
//   hides from the camera) and hit a surface the camera does not see;
// - the last open point already lies behind the plane: the way was below
//   the face before it reached S and cannot enter it from the front.
// Both are exact for a plane. A curved surface leaves its tangent plane
// at Q by κ d²/2 at a distance d from Q (κ: surface_curvature), so each
// offset may exceed the middle of the occlusion tests' bias ramp (1.5
// bias) by that much; the curvature is read only where the offset does.
// X's allowance is at most d/2 (surfaces curved no tighter than d, the
// rule before the curvature was measured), so a crossing far in front is
// rejected without the reads. Off screen nothing is seen: there the face
// counts as entered.
fn entry_seen(r: Receiver, found: Occluder, n_s: vec3<f32>) -> bool {
    let q = found.point;
    let b = found.sample;
    let a = r.pos + (b - r.pos) * (found.prev_reach / max(length(b - r.pos), 1e-20));
    let above_a = dot(n_s, a - q);
    let above_b = dot(n_s, b - q);
    if !(above_a > 0.0) {
        let along = a - q - n_s * above_a;
        let behind = -above_a - 1.5 * r.rule.bias;
        return curvature_explains(r.view.screen, found, n_s, behind, dot(along, along));
    }
    if above_b >= 0.0 {
        return true;
    }
    let x = a + (b - a) * (above_a / (above_a - above_b));
    let sc = r.view.screen;
    if !(x.z < 0.0) {
        return true;
    }
    let pixel = project_to_pixel(sc, x);
    if pixel.x < 0 {
        return true;
    }
    let depth = textureLoad(depth_tex, pixel, 0);
    if !has_geometry(sc, depth) {
        return false;
    }
    let seen = view_position(sc, pixel, depth);
    let in_front = dot(textureLoad(normal_tex, pixel, 0).xyz, x - seen) - 1.5 * r.rule.bias;
    let d = length(x - q);
    if in_front > 0.5 * d {
        return false;
    }
    return curvature_explains(sc, found, n_s, in_front, d * d);
}

// The light of a surface the camera does not see, which the way hit at
// its point `s` (where the search found it occluded): facing back along
// the way (normal w, from s towards P), of the albedo seen at s's pixel
// (most often the same object), lit by the environment's unoccluded
// irradiance around w, of which the share (1 + w · n) / 2 of its
// cosine-weighted hemisphere lies above P's tangent plane; the rest sees
// the ground P stands on, whose light would be a second bounce. The
// lights' share of it is left out (their shadows there are unknown). Where
// s lies outside the frame no albedo is seen, and nothing is sent.
fn hidden_sender(r: Receiver, s: vec3<f32>) -> Sender {
    let to_p = r.pos - s;
    let w = to_p / max(length(to_p), 1e-20);
    let above = 0.5 * (1.0 + dot(w, r.n));
    var albedo = vec3<f32>(0.0);
    let pixel = project_to_pixel(r.view.screen, s);
    if s.z < 0.0 && pixel.x >= 0 {
        albedo = textureLoad(albedo_tex, pixel, 0).rgb;
    }
    return Sender(w, albedo * irradiance(w) * (above * frame.environment_intensity / PI), s);
}

// A sample ray's direction in world space (the far-field bounce's maps are
// world-space).
fn world_dir(ray: SampleRay) -> vec3<f32> {
    return (frame.world_from_view * vec4<f32>(ray.dir, 0.0)).xyz;
}

fn sender_of(r: Receiver, occluder: Occluder) -> Sender {
    let qi = occluder.pixel;
    var n_s: vec3<f32>;
    var l_s = vec3<f32>(0.0);
    var q = occluder.point;
    let on_layer2 = LAYERS == 2u && occluder.layer2;
    // Layer 2 is the rare sender: each lane reads only its own sender's
    // texels, and a group of pixels with no layer-2 sender skips that
    // read.
    if on_layer2 {
        let sender2 = textureLoad(sender2_tex, sender2_texel(qi), 0);
        n_s = decode_normal(sender2.x);
        l_s = sender2.yzw;
    } else {
        n_s = textureLoad(normal_tex, qi, 0).xyz;
    }
    // A sender hidden from view 0 (S outside it, or its surface there
    // faces away from P: another surface hides the one the direction
    // hits) is read from the first extra view that found S occluded and
    // sees a surface facing P there; where none does, the first that
    // found S occluded (its sender then adds nothing, or with
    // `hidden_senders` hidden_sender's estimate). View 0's face counts as
    // facing P only where the way visibly enters it (entry_seen); layer 2
    // is measured where the camera does not see, so has no entry to test.
    var chosen = (occluder.votes & 1u) != 0u;
    var facing = chosen && dot(n_s, r.pos - q) > 0.0;
    if HIDDEN && facing && !on_layer2 {
        facing = entry_seen(r, occluder, n_s);
    }
    var from_view = false;
    for (var k = 0u; k < r.view.extra && !facing; k++) {
        if ((occluder.votes >> (k + 1u)) & 1u) == 0u {
            continue;
        }
        let vs = extra_surface(k, occluder.sample);
        let qk = (extra_views[k].main_from_view * vec4<f32>(vs.q, 1.0)).xyz;
        let nk = textureLoad(view_normal_tex, vs.pixel, i32(k), 0).xyz;
        let faces = dot(nk, r.pos - qk) > 0.0;
        if !chosen || faces {
            n_s = nk;
            l_s = textureLoad(view_radiance_tex, vs.pixel, i32(k), 0).rgb;
            q = qk;
            chosen = true;
            facing = faces;
            from_view = true;
        }
    }
    if HIDDEN && !facing {
        return hidden_sender(r, occluder.sample);
    }
    // View 0's radiance, read once the sender is known to be its surface
    // (the energy cap reads it even from a sender that faces away).
    if !from_view && !on_layer2 {
        l_s = textureLoad(light_diffuse_tex, qi, 0).rgb + textureLoad(direct_tex, qi, 0).rgb;
    }
    return Sender(n_s, l_s, q);
}

@fragment
fn main(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let t = vec2<i32>(frag.xy);
    let r = load_searching_receiver(t * i32(frame.bounce_stride), t);
    if !r.valid {
        return vec4<f32>(0.0);
    }
    let n_samples = frame.samples;
    let min_distance = frame.distance_clamp;
    let gather = frame.bounce_estimator == BOUNCE_GATHER;
    let far = frame.bounce_reach;
    var occluded = 0.0;
    var brightest = vec3<f32>(0.0);

    // `sum` in the estimator's units; `sum_beyond`, the senders beyond r,
    // in gather's whatever the estimator (patches of area πr²/N stand for
    // senders within r only).
    var sum = vec3<f32>(0.0);
    var sum_beyond = vec3<f32>(0.0);
    // The far-field bounce's light of the ways open within r (without the
    // search beyond r), in gather's units.
    var sum_far = vec3<f32>(0.0);
    let world_pos = (frame.world_from_view * vec4<f32>(r.pos, 1.0)).xyz;
    let world_n = (frame.world_from_view * vec4<f32>(r.n, 0.0)).xyz;
    for (var i = 0u; i < n_samples; i++) {
        let ray = receiver_sample(r, i);
        let occluder = search(r, ray);
        if occluder.weight > 0.0 {
            let s = sender_of(r, refine_sender(r, ray, occluder, false));
            let to_receiver = r.pos - s.q;
            let dist = length(to_receiver);
            let w = to_receiver / max(dist, 1e-20);
            let cos_s = max(dot(s.n, w), 0.0);
            let cos_r = max(dot(r.n, -w), 0.0);
            let d = max(dist, min_distance);
            let weight = select(cos_s * cos_r / (d * d), select(0.0, 1.0, cos_s > 0.0), gather);
            sum += s.l * (occluder.weight * weight);
            occluded += occluder.weight;
            brightest = max(brightest, s.l);
        }
        // The rest of the direction's weight goes on beyond r, for every
        // other direction (docs/design.md 9.5: the far bounce is smooth
        // enough for N/2 directions at twice the weight, and the search
        // beyond r costs as many reads as the one within).
        if BEYOND && (i & 1u) == 0u && occluder.weight < 1.0 {
            let far_occluder = search_beyond(r, ray, far, occluder);
            let share = (1.0 - occluder.weight) * far_occluder.weight;
            if share > 0.0 {
                let s = sender_of(r, refine_sender(r, ray, far_occluder, true));
                let facing = dot(s.n, r.pos - s.q) > 0.0;
                sum_beyond += s.l * select(0.0, share, facing);
            }
            // What the way left open beyond `far` takes the far-field
            // bounce's light, by the same weight.
            let open = (1.0 - occluder.weight) * (1.0 - far_occluder.weight);
            if FAR_BOUNCE && open > 0.0 {
                sum_beyond += open * far_bounce_light(world_pos, world_n, world_dir(ray), far);
            }
        }
        // Without the search beyond r every direction left open within r
        // takes the far-field bounce's light from r on.
        if FAR_BOUNCE && !BEYOND && occluder.weight < 1.0 {
            sum_far += (1.0 - occluder.weight) * far_bounce_light(world_pos, world_n, world_dir(ray), r.radius);
        }
    }
    // The cap, in the units of the sum (patch: A_s / π = r² bounce / N is
    // applied below, so the cap is divided by r²; gather never reaches it),
    // over the senders within r (gather's weights bound those beyond).
    let cap = brightest * (occluded * select(1.0 / (r.radius * r.radius), 1.0, gather));
    sum = min(sum, cap);
    // patch: ρ/π · A_s with A_s = π r² bounce / N, the π cancels; gather:
    // bounce / N; beyond r, bounce / (N / 2). ρ comes in the blur.
    let l_ind = sum * frame.bounce_area + (2.0 * sum_beyond + sum_far) * (frame.bounce_strength / f32(n_samples));
    return vec4<f32>(l_ind, 1.0);
}
