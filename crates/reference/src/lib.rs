//! CPU ground truth for ssdo: BVH ray tracing of the quantities that Screen
//! Space Directional Occlusion approximates.

pub mod sampling;
pub mod stats;
mod tracer;

pub use tracer::{Hit, Surface, Tracer};
