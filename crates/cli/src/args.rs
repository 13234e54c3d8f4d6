//! Options shared by every command that renders.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use ssdo_render::{Method, Settings, View};
use ssdo_scene::Scene;

#[derive(Args, Debug, Clone)]
pub struct SceneArgs {
    /// A scene file (.toml), a mesh (.obj .gltf .glb .ply .off) or a built-in
    /// name (default, cornell).
    #[arg(default_value = "default")]
    pub scene: String,
    /// Environment to light the scene with instead of the scene's own
    /// (.hdr or .exr panorama, or a folder of six cube faces).
    #[arg(long, value_name = "FILE")]
    pub env: Option<PathBuf>,
}

#[derive(Args, Debug, Clone)]
pub struct SizeArgs {
    /// Image width in pixels.
    #[arg(long, default_value_t = 1280)]
    pub width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = 720)]
    pub height: u32,
}

#[derive(Args, Debug, Clone, Default)]
pub struct ParamArgs {
    /// Ambient method: ssdo, ssao, vb or none.
    #[arg(long)]
    pub method: Option<String>,
    /// Samples per pixel N (1 to 256).
    #[arg(long)]
    pub samples: Option<u32>,
    #[command(flatten)]
    pub tuning: TuningArgs,
}

/// The parameters `bench` takes as they are (it sweeps method and N).
#[derive(Args, Debug, Clone, Default)]
pub struct TuningArgs {
    /// Sampling radius r in world units.
    #[arg(long)]
    pub radius: Option<f32>,
    /// Strength of the one-bounce indirect light.
    #[arg(long)]
    pub bounce: Option<f32>,
    /// Set any parameter by name, e.g. --set bias=0.05 (repeatable; see
    /// docs/parameters.md).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

/// Loads SCENE, applying --env.
pub fn load_scene(a: &SceneArgs) -> Result<Scene> {
    let mut scene = Scene::load(&a.scene)?;
    if let Some(env) = &a.env {
        let source = ssdo_scene::loaders::load_environment(env)?;
        scene.environment = ssdo_scene::Environment {
            source,
            sky: None,
            intensity: scene.environment.intensity,
            description: env.display().to_string(),
        };
    }
    Ok(scene)
}

/// The scene's settings, then the command line's, in that order.
pub fn resolve_settings(scene: &Scene, p: &ParamArgs) -> Result<Settings> {
    resolve_settings_then(scene, p, |s| s)
}

/// The scene's settings, then `then` of them, then the command line's: what
/// the command line sets wins over both.
pub fn resolve_settings_then(
    scene: &Scene,
    p: &ParamArgs,
    then: impl FnOnce(Settings) -> Settings,
) -> Result<Settings> {
    let mut s = then(Settings::for_scene(scene).map_err(anyhow::Error::msg)?);
    if let Some(m) = &p.method {
        s.method = m.parse::<Method>().map_err(anyhow::Error::msg)?;
    }
    let mut set = |k: &str, v: String| s.set(k, &v).map_err(anyhow::Error::msg);
    if let Some(n) = p.samples {
        set("samples", n.to_string())?;
    }
    if let Some(r) = p.tuning.radius {
        set("radius", r.to_string())?;
    }
    if let Some(b) = p.tuning.bounce {
        set("bounce", b.to_string())?;
    }
    for pair in &p.tuning.set {
        s.set_pair(pair)
            .map_err(anyhow::Error::msg)
            .context("--set")?;
    }
    Ok(s)
}

pub fn parse_view(v: &str) -> Result<View> {
    v.parse::<View>().map_err(anyhow::Error::msg)
}
