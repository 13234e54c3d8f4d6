//! `ssdo render`: one frame to a file.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Result;
use clap::Args;
use ssdo_render::{Gpu, Headless, Timing};

use crate::args::{self, ParamArgs, SceneArgs, SizeArgs};
use crate::output::{self, ImageKind};

#[derive(Args, Debug)]
pub struct RenderArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Output file: .png (exposed, tonemapped sRGB) or .exr (linear values of
    /// the view). Default: SCENE-NAME.png.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    #[command(flatten)]
    pub size: SizeArgs,
    /// What to show: final, albedo, normal, depth, light, direct, direct-raw,
    /// indirect, indirect-raw, ambient, sky.
    #[arg(long, default_value = "final")]
    pub view: String,
    #[command(flatten)]
    pub params: ParamArgs,
}

pub fn run(a: RenderArgs) -> Result<()> {
    let start = Instant::now();
    let view = args::parse_view(&a.view)?;
    let scene = args::load_scene(&a.scene)?;
    let settings = args::resolve_settings(&scene, &a.params)?;
    let out = a
        .output
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{}.png", scene.name)));
    let kind = ImageKind::of(&out)?;
    let gpu = Gpu::headless()?;
    let mut frame = Headless::new(&gpu, &scene, &settings, a.size.width, a.size.height)?;
    frame.render(&gpu, &scene.camera, view, Timing::Off);
    let (w, h) = (frame.width(), frame.height());
    match kind {
        ImageKind::Png => output::write_png(&out, w, h, &frame.read_display(&gpu))?,
        ImageKind::Exr => {
            let rgb: Vec<[f32; 3]> = frame
                .read_hdr(&gpu)
                .iter()
                .map(|p| [p[0], p[1], p[2]])
                .collect();
            output::write_exr(&out, w, h, &rgb)?
        }
    }
    eprintln!(
        "wrote {} ({}x{}, {} of '{}', {} N={}) in {:.2} s on {}",
        out.display(),
        w,
        h,
        view,
        scene.name,
        settings.method,
        settings.samples,
        start.elapsed().as_secs_f64(),
        gpu.adapter_description()
    );
    Ok(())
}
