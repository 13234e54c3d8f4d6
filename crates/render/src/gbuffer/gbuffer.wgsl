// Pass 1, geometry: rasterise the meshes into depth, view-space normal and
// albedo (and, with `layers = 2`, the object each pixel shows). Positions
// are not stored; later passes rebuild them from depth. Each object is
// drawn as instance <its index in the scene>, so the fragment knows its
// object without a per-object uniform. The layer passes (layers/) draw with
// this vertex shader and material too.

// scene_gpu.rs MaterialGpu, field for field.
struct Material {
    // linear albedo
    albedo: vec3<f32>,
    // specular strength
    specular: f32,
    // Blinn-Phong exponent
    shininess: f32,
    // 1: the albedo is multiplied by the texture
    has_texture: u32,
};

@group(1) @binding(0) var<uniform> material: Material;
@group(1) @binding(1) var albedo_texture: texture_2d<f32>;
@group(1) @binding(2) var albedo_sampler: sampler;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal_view: vec3<f32>,
    @location(1) uv: vec2<f32>,
    // the object's index in the scene
    @location(2) @interpolate(flat) object: u32,
};

@vertex
fn vs_main(v: VertexIn, @builtin(instance_index) object: u32) -> VertexOut {
    return transform(v, object);
}

// Vertex `v` of object `object` into clip and view space.
fn transform(v: VertexIn, object: u32) -> VertexOut {
    var out: VertexOut;
    let view = frame.view_from_world * vec4<f32>(v.position, 1.0);
    out.clip = frame.clip_from_view * view;
    out.normal_view = (frame.view_from_world * vec4<f32>(v.normal, 0.0)).xyz;
    out.uv = v.uv;
    out.object = object;
    return out;
}

// A vertex of a render that shades in world space (the extra views and
// the far-field bounce's maps, each with its own camera).
struct WorldVertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal_world: vec3<f32>,
    @location(1) uv: vec2<f32>,
    @location(2) world: vec3<f32>,
};

// Vertex `v` seen through `clip_from_world`, its world point and normal
// passed on.
fn world_vertex(v: VertexIn, clip_from_world: mat4x4<f32>) -> WorldVertexOut {
    var out: WorldVertexOut;
    out.clip = clip_from_world * vec4<f32>(v.position, 1.0);
    out.normal_world = v.normal;
    out.uv = v.uv;
    out.world = v.position;
    return out;
}

struct GBufferOut {
    // view-space normal, facing the camera; w: shininess
    @location(0) normal: vec4<f32>,
    // linear albedo; a: specular strength
    @location(1) albedo: vec4<f32>,
};

// The normal turned to the viewer: surfaces are two-sided.
fn facing_normal(in: VertexOut, front: bool) -> vec3<f32> {
    let n = normalize(in.normal_view);
    return select(-n, n, front);
}

fn surface_albedo(uv: vec2<f32>) -> vec3<f32> {
    var albedo = material.albedo;
    if material.has_texture != 0u {
        albedo *= textureSample(albedo_texture, albedo_sampler, uv).rgb;
    }
    return albedo;
}

fn surface(in: VertexOut, front: bool) -> GBufferOut {
    var out: GBufferOut;
    out.normal = vec4<f32>(facing_normal(in, front), material.shininess);
    out.albedo = vec4<f32>(surface_albedo(in.uv), material.specular);
    return out;
}

// The code the object-id target holds for object `object` seen from the
// front (or not): 0 stays free for empty pixels.
fn object_code(object: u32, front: bool) -> u32 {
    return (object + 1u) * 2u + u32(front);
}

@fragment
fn fs_main(in: VertexOut, @builtin(front_facing) front: bool) -> GBufferOut {
    return surface(in, front);
}

struct GBufferIdOut {
    @location(0) normal: vec4<f32>,
    @location(1) albedo: vec4<f32>,
    // the layer-depth target, whose g and b the layer passes fill: r the
    // depth-buffer value again (the search reads the layers in one texel),
    // a the object_code of the surface (exact as a float)
    @location(2) depths: vec4<f32>,
};

// `layers = 2`: the G-buffer, and layer 1's depth and object for the
// layer passes.
@fragment
fn fs_main_ids(in: VertexOut, @builtin(front_facing) front: bool) -> GBufferIdOut {
    let g = surface(in, front);
    let code = f32(object_code(in.object, front));
    return GBufferIdOut(g.normal, g.albedo, vec4<f32>(in.clip.z, 0.0, 0.0, code));
}
