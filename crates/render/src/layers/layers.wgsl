// The layer passes behind layer 1 (`layers = 2`), drawn after pass 1 with
// its vertex shader and material (gbuffer.wgsl, prepended). Each rasterises
// the scene again, one side of it only (the pipelines cull the other, so
// the rasteriser drops half the triangles before any fragment is shaded),
// keeps only the fragments of its own layer and lets the reversed-Z depth
// test (its own depth buffer) keep the nearest of them:
//
// - `fs_back`, back faces: the back face closing layer 1's object. A
//   fragment counts when it lies behind layer 1 and belongs to the object
//   layer 1 shows there, seen from the front. The rasteriser is two-sided,
//   so the object id is what keeps the back of a plank from closing the box
//   below it into one solid. Layer 1 to this depth is the object's measured
//   thickness at the pixel.
// - `fs_layer2`, front faces: layer 2, the nearest camera-facing surface at
//   least `layer_separation` behind layer 1 (the deep G-buffer's minimum
//   separation: no thin duplicates of layer 1). A back face is the inside
//   of a solid, which sends no light; the back-face pass covers what it
//   bounds. It stores layer 2's normal and albedo; layer2_light.wgsl then
//   lights each pixel's layer 2 once (shading every kept fragment here
//   instead costs several times this pass: docs/performance.md).
//
// Both write the fragment's depth-buffer value into their channel of the
// layer-depth target (g: back face, b: layer 2; write masks keep the rest;
// r is layer 1's, from the geometry pass). Where it finds a back face, the
// back-face pass also writes layer 1's normal into a (normal_code), so the
// search reads it in the same texel.

// The back-face pass: layer 1 as the geometry pass wrote it (r its
// depth-buffer value, a its object_code, a float holding the integer), and
// its normal.
@group(2) @binding(0) var layer1: texture_2d<f32>;
@group(2) @binding(1) var layer1_normal: texture_2d<f32>;
// The layer-2 pass: layer 1's depth.
@group(2) @binding(2) var layer1_depth: texture_depth_2d;

@fragment
fn fs_back(in: VertexOut) -> @location(0) vec4<f32> {
    // In the fragment stage the clip position is the fragment's window
    // position and depth-buffer value.
    let frag = in.clip;
    let p = vec2<i32>(frag.xy);
    let l1 = textureLoad(layer1, p, 0);
    let same_object = u32(l1.a) == object_code(in.object, true);
    // Reversed Z: behind is smaller.
    let behind = frag.z < l1.r;
    if !same_object || !behind {
        discard;
    }
    // a: layer 1's normal for the search's crossing test (where a back face
    // was found; the object code elsewhere).
    return vec4<f32>(0.0, frag.z, 0.0, normal_code(textureLoad(layer1_normal, p, 0).xyz));
}

struct Layer2Out {
    // b: the depth-buffer value
    @location(0) depths: vec4<f32>,
    // x the unit view-space normal (normal_code), yzw the albedo: what
    // layer2_light.wgsl lights
    @location(1) surface: vec4<f32>,
};

@fragment
fn fs_layer2(in: VertexOut) -> Layer2Out {
    let frag = in.clip;
    let p = vec2<i32>(frag.xy);
    let sc = load_screen();
    let z1 = view_z_from_depth(sc, textureLoad(layer1_depth, p, 0));
    let z = view_z_from_depth(sc, frag.z);
    if z > z1 - frame.layer_separation {
        discard;
    }
    var out: Layer2Out;
    out.depths = vec4<f32>(0.0, 0.0, frag.z, 0.0);
    out.surface = vec4<f32>(normal_code(normalize(in.normal_view)), surface_albedo(in.uv));
    return out;
}
