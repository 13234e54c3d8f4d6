//! Budgets checked before anything is allocated, so that a file claiming
//! absurd sizes gets an error instead of an allocation attempt.
//! `docs/robustness.md` lists them with the policies that go with them.

/// Largest file any loader reads (2 GiB).
pub const MAX_FILE_BYTES: u64 = 2 << 30;
/// Largest scene file (16 MiB).
pub const MAX_SCENE_FILE_BYTES: u64 = 16 << 20;
/// Triangles in one scene, all objects together. At 32 bytes a vertex this
/// keeps every vertex buffer well under the 256 MiB binding limit of wgpu's
/// default limits.
pub const MAX_TRIANGLES: usize = 8_000_000;
/// Vertices in one mesh.
pub const MAX_VERTICES: usize = 8_000_000;
/// Vertices in one scene, all objects (and glTF instances) together: three
/// per triangle of the triangle budget, so any scene within that budget
/// fits, but a few triangles can no longer carry millions of unused
/// vertices each into every instance.
pub const MAX_SCENE_VERTICES: usize = 3 * MAX_TRIANGLES;
/// Objects (draws) in one scene, glTF instances and OBJ groups included.
pub const MAX_OBJECTS: usize = 100_000;
/// Width or height of any image (panorama, cube face, texture).
pub const MAX_IMAGE_DIMENSION: u32 = 16_384;
/// Pixels of any image (a 16384 x 8192 panorama).
pub const MAX_IMAGE_PIXELS: u64 = 16_384 * 8_192;
/// Texels of all the textures of one mesh file together (1 GiB of RGBA8).
pub const MAX_TEXTURE_PIXELS: u64 = 2 * MAX_IMAGE_PIXELS;
/// Nodes visited in a glTF scene graph, instances included.
pub const MAX_GLTF_NODE_VISITS: usize = 100_000;
