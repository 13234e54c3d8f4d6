//! The GPU frame of ssdo: Screen Space Directional Occlusion (Ritschel et
//! al., I3D 2009) on wgpu.
//!
//! One frame is the pass table of docs/design.md, recorded by [`Renderer`]:
//! geometry, lighting, SSDO direct, blur, SSDO indirect, blur, sky,
//! composite. Each pass lives in its own module beside its `.wgsl`; every
//! parameter is in [`Settings`].
//!
//! An application with its own G-buffer and camera runs passes 3 to 6 alone
//! through [`SsdoEffect`], recorded into its own command encoder
//! (`examples/embed.rs`).
//!
//! The public API is what this root re-exports, plus [`settings`] (the
//! parameter table) and [`readback`] (reading textures back to the CPU).

mod blur;
mod device;
mod embed;
mod frame;
mod gbuffer;
mod headless;
mod layers;
mod lighting;
mod recorder;
mod scene_gpu;
mod shared;
mod sky;
mod ssao;
mod targets;
mod temporal;
mod util;
pub mod views;

pub mod readback;
pub mod settings;

// Not API: the integration tests reach these to hold the shaders to their
// CPU ports (the same uniforms, sample sets and estimators on the CPU).
#[doc(hidden)]
pub mod composite;
#[doc(hidden)]
pub mod env;
#[doc(hidden)]
pub mod samples;
#[doc(hidden)]
pub mod shadows;
#[doc(hidden)]
pub mod ssdo;
#[doc(hidden)]
pub mod uniforms;
#[doc(hidden)]
pub mod vb;

pub use composite::display_srgb8;
pub use device::{Gpu, GpuError};
pub use embed::{
    CameraMatrices, DepthConvention, EffectError, EffectInputs, EffectOutputs, LayerInputs,
    SsdoEffect,
};
pub use frame::{FrameError, Renderer, check_size};
pub use headless::Headless;
pub use recorder::{PassTime, Timing};
pub use settings::{BounceEstimator, Lookup, Method, Resolution, Settings, View, ViewPasses};
pub use targets::{FrameTargets, GBuffer, LayerTargets, Target};
pub use uniforms::CLEAR_DEPTH;
pub use views::{DisplayRect, FrameExtent};
