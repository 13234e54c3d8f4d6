//! The GPU frame of ssdo: Screen Space Directional Occlusion (Ritschel et
//! al., I3D 2009) on wgpu.
//!
//! One frame is the pass table of DESIGN.md section 1, recorded by
//! [`frame::Renderer`]: geometry, lighting, SSDO direct, blur, SSDO
//! indirect, blur, sky, composite. Each pass lives in its own module beside
//! its `.wgsl`; every parameter is in [`Settings`].
//!
//! An application with its own G-buffer runs passes 3 to 6 alone through
//! [`embed::SsdoEffect`] (`examples/embed.rs`).

pub mod blur;
pub mod composite;
pub mod device;
pub mod embed;
pub mod env;
pub mod frame;
pub mod gbuffer;
pub mod headless;
pub mod lighting;
pub mod readback;
pub mod recorder;
pub mod samples;
pub mod scene_gpu;
pub mod settings;
pub mod shared;
pub mod sky;
pub mod ssao;
pub mod ssdo;
pub mod targets;
pub mod uniforms;
pub mod util;

pub use device::{Gpu, GpuError};
pub use embed::{EffectError, EffectInputs, EffectOutputs, SsdoEffect};
pub use frame::{FrameError, Renderer};
pub use headless::Headless;
pub use recorder::{PassTime, Timing};
pub use settings::{Lookup, Method, Resolution, Settings, View};
