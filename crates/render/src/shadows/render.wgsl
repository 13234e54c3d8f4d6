// Shadow maps: the scene's depth seen from each light, every tile of the
// atlas in one pass (shadows/mod.rs). A draw's instance index is its tile.

// shadows/mod.rs ShadowTileGpu, field for field.
struct ShadowTile {
    // world to the light's clip space
    clip_from_world: mat4x4<f32>,
    // the tile in atlas uv: corner xy, size zw
    rect: vec4<f32>,
    // near, far, 1 for an orthographic tile (else 0), world size of a
    // texel (orthographic) or of a texel per unit of depth (perspective)
    depth: vec4<f32>,
};

@group(0) @binding(0) var<storage, read> tiles: array<ShadowTile>;

@vertex
fn vs_main(@location(0) position: vec3<f32>, @builtin(instance_index) tile: u32) -> @builtin(position) vec4<f32> {
    return tiles[tile].clip_from_world * vec4<f32>(position, 1.0);
}
