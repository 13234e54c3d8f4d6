//! `ssdo view`: the interactive viewer. A winit window with a wgpu surface,
//! rendered by the same frame code as `ssdo render` (the viewer adds only
//! the window, the input and the egui panel).
//!
//! - [`app`]: the event loop and the frame as a sequence of steps
//! - [`surface`]: the window's surface: format, present mode, resize,
//!   acquire and present
//! - [`device`]: device loss and GPU errors reported by wgpu
//! - [`ui`]: running the egui panel, applying its requests, painting it
//! - [`panel`]: the egui panel and help overlay
//! - [`lights_panel`]: the panel's lights and their shadows, edited
//! - [`controls`]: held keys and buttons, what drags and actions do
//! - [`input`]: key bindings and the help text (pure)
//! - [`camera_control`]: orbit and fly navigation (pure maths)
//! - [`scene_state`]: the scene on screen, its pending changes, saving it
//! - [`loading`]: scenes and environments loaded on a worker thread,
//!   dropped files
//! - [`capture`]: screenshots of the window
//! - [`script`]: scripted runs for tests (`--frames` and the testing aids)
//! - [`stats`]: frame statistics and the report
//! - [`tuning`]: quality presets and slider ranges
//! - [`save`]: writing the current state back as a scene file

mod app;
pub mod camera_control;
mod capture;
mod controls;
mod device;
pub mod input;
mod lights_panel;
mod loading;
mod panel;
pub mod save;
mod scene_state;
mod script;
mod stats;
mod surface;
pub mod tuning;
mod ui;

use std::path::PathBuf;

use anyhow::{Result, bail};
use clap::Args;

use crate::args::{self, ParamArgs, SceneArgs, SizeArgs};

#[derive(Args, Debug)]
#[command(after_long_help = input::help_text())]
pub struct ViewArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    #[command(flatten)]
    pub size: SizeArgs,
    /// What to show first: final, albedo, normal, depth, light, direct,
    /// direct-raw, indirect, indirect-raw, ambient, sky, depth2, normal2,
    /// depth-back (the last three with `layers = 2`).
    #[arg(long, default_value = "final")]
    pub view: String,
    #[command(flatten)]
    pub params: ParamArgs,
    /// Render this many frames, then exit (for scripted runs). Prints the
    /// mean frame time.
    #[arg(long, value_name = "N")]
    pub frames: Option<u32>,
    /// With --frames: write the last frame's scene view, without the panel,
    /// to this PNG (the same image `ssdo render` makes).
    #[arg(long, value_name = "FILE", requires = "frames")]
    pub screenshot: Option<PathBuf>,
    /// With --frames: write the last frame of the whole window, panel
    /// included, to this PNG.
    #[arg(long, value_name = "FILE", requires = "frames")]
    pub screenshot_ui: Option<PathBuf>,
    /// With --frames: after the last frame, save the scene with its
    /// settings as a scene file (.toml), as the panel's "Save scene…" does.
    #[arg(long, value_name = "FILE", requires = "frames")]
    pub save_scene: Option<PathBuf>,
    /// Start with vsync off (present as fast as the surface allows).
    #[arg(long)]
    pub no_vsync: bool,
    /// Start with the panel hidden (Tab shows it).
    #[arg(long)]
    pub no_panel: bool,
    /// Testing aid: "TICK:WxH,..." resizes the window at the given redraw
    /// ticks; 0x0 acts as a minimise.
    #[arg(long, hide = true, value_name = "SCRIPT")]
    pub test_resize_script: Option<String>,
    /// Testing aid: handles PATH as if it were dropped onto the window
    /// (repeatable). With --frames the run waits for the loads.
    #[arg(long, hide = true, value_name = "PATH")]
    pub test_drop: Vec<PathBuf>,
    /// Testing aid: destroys the GPU device at redraw tick TICK, as a
    /// driver reset or a removed GPU would.
    #[arg(long, hide = true, value_name = "TICK")]
    pub test_lose_device: Option<u32>,
}

pub fn run(a: ViewArgs) -> Result<()> {
    let view = args::parse_view(&a.view)?;
    let (w, h) = (a.size.width, a.size.height);
    if w == 0 || h == 0 || w > 16384 || h > 16384 {
        bail!("window size {w}x{h} is not possible: width and height must be between 1 and 16384");
    }
    for p in [&a.screenshot, &a.screenshot_ui].into_iter().flatten() {
        crate::output::ImageKind::of(p).and_then(|k| {
            if k != crate::output::ImageKind::Png {
                bail!("{}: screenshots are PNG files", p.display());
            }
            Ok(())
        })?;
        let dir = p.parent().filter(|d| !d.as_os_str().is_empty());
        if let Some(d) = dir
            && !d.is_dir()
        {
            bail!("{}: the folder {} does not exist", p.display(), d.display());
        }
    }
    if let Some(p) = &a.save_scene
        && p.extension().and_then(|e| e.to_str()) != Some("toml")
    {
        bail!("{}: a scene file ends in .toml", p.display());
    }
    if a.frames == Some(0) {
        bail!("--frames must be at least 1");
    }
    let script = match &a.test_resize_script {
        Some(s) => script::parse_resize_script(s).map_err(anyhow::Error::msg)?,
        None => Vec::new(),
    };
    let scene = args::load_scene(&a.scene)?;
    let settings = args::resolve_settings(&scene, &a.params)?;
    app::run(app::Options {
        scene,
        scene_spec: a.scene.scene.clone(),
        env_override: a.scene.env.clone(),
        settings,
        view,
        width: w,
        height: h,
        frames: a.frames,
        screenshot: a.screenshot,
        screenshot_ui: a.screenshot_ui,
        vsync: !a.no_vsync,
        show_panel: !a.no_panel,
        resize_script: script,
        drops: a.test_drop,
        save_scene: a.save_scene,
        lose_device_at: a.test_lose_device,
    })
}
