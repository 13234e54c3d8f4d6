//! Budgets checked before anything is allocated, so that a file claiming
//! absurd sizes gets an error instead of an allocation attempt.

/// Largest file any loader reads (2 GiB).
pub const MAX_FILE_BYTES: u64 = 2 << 30;
/// Triangles in one scene, all objects together. At 32 bytes a vertex this
/// keeps every vertex buffer well under the 256 MiB binding limit of wgpu's
/// default limits.
pub const MAX_TRIANGLES: usize = 8_000_000;
/// Vertices in one mesh.
pub const MAX_VERTICES: usize = 8_000_000;
/// Width or height of any image (panorama, cube face, texture).
pub const MAX_IMAGE_DIMENSION: u32 = 16_384;
/// Pixels of any image (a 16384 x 8192 panorama).
pub const MAX_IMAGE_PIXELS: u64 = 16_384 * 8_192;
/// Nodes visited in a glTF scene graph, instances included.
pub const MAX_GLTF_NODE_VISITS: usize = 100_000;
