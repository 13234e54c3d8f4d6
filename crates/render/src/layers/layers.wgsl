// The layer passes behind layer 1 (`layers = 2`), drawn after pass 1 with
// its vertex shader and material (gbuffer.wgsl, prepended). Each rasterises
// the scene again, keeps only the fragments of its own layer and lets the
// reversed-Z depth test (its own depth buffer) keep the nearest of them:
//
// - `fs_back`: the back face closing layer 1's object. A fragment counts
//   when it faces away from the camera, lies behind layer 1 and belongs to
//   the object layer 1 shows there, seen from the front. The rasteriser is
//   two-sided, so the object id is what keeps the back of a plank from
//   closing the box below it into one solid. Layer 1 to this depth is the
//   object's measured thickness at the pixel.
// - `fs_layer2`: layer 2, the nearest camera-facing surface at least
//   `layer_separation` behind layer 1 (the deep G-buffer's minimum
//   separation: no thin duplicates of layer 1). Only front faces: a back
//   face is the inside of a solid, which sends no light; the back-face pass
//   covers what it bounds. Layer 2 stores its depth, and its normal and the
//   diffuse radiance it sends in the bounce packed in one texel: albedo times the point lights'
//   irradiance (unshadowed) and the unoccluded environment's, over π. The
//   irradiance is computed per vertex (`vs_layer2`) and interpolated: this
//   pass shades every fragment of the scene to find the few it keeps, and
//   a bounce sender's smooth diffuse light loses little by it.
//
// Both write the fragment's depth-buffer value into their channel of the
// layer-depth target (g: back face, b: layer 2; write masks keep the rest;
// r is layer 1's, from the geometry pass). Where it finds a back face, the
// back-face pass also writes layer 1's normal into a (normal_code), so the
// search reads it in the same texel.

// Layer 1 as the geometry pass wrote it: r its depth-buffer value, a its
// object_code (a float holding the integer); and its normal.
@group(2) @binding(0) var layer1: texture_2d<f32>;
@group(2) @binding(1) var layer1_normal: texture_2d<f32>;

@fragment
fn fs_back(in: VertexOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    // In the fragment stage the clip position is the fragment's window
    // position and depth-buffer value.
    let frag = in.clip;
    let p = vec2<i32>(frag.xy);
    let l1 = textureLoad(layer1, p, 0);
    let same_object = u32(l1.a) == object_code(in.object, true);
    // Reversed Z: behind is smaller.
    let behind = frag.z < l1.r;
    if front || !same_object || !behind {
        discard;
    }
    // a: layer 1's normal for the search's crossing test (where a back face
    // was found; the object code elsewhere).
    return vec4<f32>(0.0, frag.z, 0.0, normal_code(textureLoad(layer1_normal, p, 0).xyz));
}

// What `vs_layer2` passes on: gbuffer.wgsl's VertexOut and the irradiance
// at the vertex, over π (environment and point lights, for the side its
// normal faces; layer 2 keeps front faces only, which show that side).
struct Layer2VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal_view: vec3<f32>,
    @location(1) uv: vec2<f32>,
    @location(2) irradiance: vec3<f32>,
};

@vertex
fn vs_layer2(v: VertexIn, @builtin(instance_index) object: u32) -> Layer2VertexOut {
    let g = transform(v, object);
    let n = normalize(g.normal_view);
    let pos = (frame.view_from_world * vec4<f32>(v.position, 1.0)).xyz;
    var e = irradiance(n) * frame.environment_intensity;
    for (var i = 0u; i < frame.light_count; i++) {
        let to_light = lights[i].position.xyz - pos;
        let d2 = max(dot(to_light, to_light), 1e-8);
        let n_dot_l = max(dot(n, to_light * inverseSqrt(d2)), 0.0);
        e += lights[i].intensity.rgb * frame.light_intensity * (n_dot_l / d2);
    }
    return Layer2VertexOut(g.clip, g.normal_view, g.uv, e / PI);
}

struct Layer2Out {
    // b: the depth-buffer value
    @location(0) depths: vec4<f32>,
    // normal and outgoing diffuse radiance as targets.rs SENDER2_FORMAT
    // packs them
    @location(1) sender: vec4<f32>,
};

@fragment
fn fs_layer2(in: Layer2VertexOut, @builtin(front_facing) front: bool) -> Layer2Out {
    let frag = in.clip;
    let p = vec2<i32>(frag.xy);
    let sc = load_screen();
    let z1 = view_z_from_depth(sc, textureLoad(layer1, p, 0).r);
    let z = view_z_from_depth(sc, frag.z);
    if !front || z > z1 - frame.layer_separation {
        discard;
    }
    var out: Layer2Out;
    out.depths = vec4<f32>(0.0, 0.0, frag.z, 0.0);
    let n = normalize(in.normal_view);
    let l = surface_albedo(in.uv) * in.irradiance;
    out.sender = vec4<f32>(normal_code(n), l);
    return out;
}
