// Pass 1, geometry: rasterise the meshes into depth, view-space normal and
// albedo. Positions are not stored; later passes rebuild them from depth.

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
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    let view = frame.view_from_world * vec4<f32>(v.position, 1.0);
    out.clip = frame.clip_from_view * view;
    out.normal_view = (frame.view_from_world * vec4<f32>(v.normal, 0.0)).xyz;
    out.uv = v.uv;
    return out;
}

struct GBufferOut {
    // view-space normal, facing the camera; w: shininess
    @location(0) normal: vec4<f32>,
    // linear albedo; a: specular strength
    @location(1) albedo: vec4<f32>,
};

@fragment
fn fs_main(in: VertexOut, @builtin(front_facing) front: bool) -> GBufferOut {
    var n = normalize(in.normal_view);
    // Surfaces are two-sided: seen from behind, the normal turns to the viewer.
    if !front {
        n = -n;
    }
    var albedo = material.albedo;
    if material.has_texture != 0u {
        albedo *= textureSample(albedo_texture, albedo_sampler, in.uv).rgb;
    }
    var out: GBufferOut;
    out.normal = vec4<f32>(n, material.shininess);
    out.albedo = vec4<f32>(albedo, material.specular);
    return out;
}
