// The application's own geometry pass: world-space triangles into the
// G-buffer SsdoEffect reads. Depth through the host's projection, in
// whichever convention it uses; view-space normal; linear albedo.

struct Camera {
    clip_from_world: mat4x4<f32>,
    view_from_world: mat4x4<f32>,
};

@group(0) @binding(0) var<uniform> camera: Camera;

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal_view: vec3<f32>,
    @location(1) albedo: vec3<f32>,
};

@vertex
fn vs_main(
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) albedo: vec3<f32>,
) -> VertexOut {
    var out: VertexOut;
    out.clip = camera.clip_from_world * vec4<f32>(position, 1.0);
    // The view matrix is rigid, so it carries normals as it carries directions.
    out.normal_view = (camera.view_from_world * vec4<f32>(normal, 0.0)).xyz;
    out.albedo = albedo;
    return out;
}

struct GBuffer {
    @location(0) normal: vec4<f32>,
    @location(1) albedo: vec4<f32>,
};

@fragment
fn fs_main(in: VertexOut) -> GBuffer {
    return GBuffer(vec4<f32>(normalize(in.normal_view), 0.0), vec4<f32>(in.albedo, 1.0));
}
