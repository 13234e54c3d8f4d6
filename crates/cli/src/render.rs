//! `ssdo render`: one frame to a file.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Result, bail};
use clap::Args;
use ssdo_render::{Gpu, Headless, Method, Settings, View};
use ssdo_scene::Scene;

use crate::accumulate::{self, AccumulateArgs};
use crate::args::{self, ParamArgs, SceneArgs, SizeArgs};
use crate::figure::{self, Cell};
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
    /// indirect, indirect-raw, ambient, sky, and with `--set layers=2`
    /// depth2, normal2, depth-back. A comma-separated list (and/or
    /// several methods, `--method ssdo,ssao`) writes one labelled PNG
    /// figure: a row per method, a column per view.
    #[arg(long, default_value = "final")]
    pub view: String,
    #[command(flatten)]
    pub params: ParamArgs,
    #[command(flatten)]
    pub accumulate: AccumulateArgs,
    /// Say where the time went: loading (files read and decoded), the
    /// environment's filtering, half floats and SH (one pass), upload and
    /// prefiltering, the rest of the set-up, the frame.
    #[arg(short, long)]
    pub verbose: bool,
}

/// Times of the stages of `render`, printed by `-v`.
struct Stages {
    load: std::time::Duration,
    setup: std::time::Duration,
}

impl Stages {
    fn report(&self, frame: &Headless, rest: std::time::Duration) {
        let env = frame.renderer.environment().timings;
        let other = self
            .setup
            .saturating_sub(env.prepare + env.upload + env.prefilter);
        eprintln!(
            "time: load {:.2} s (scene and environment files read and decoded), environment \
             filter, half floats and SH {:.2} s, upload {:.2} s, cube and prefilter {:.2} s, \
             other set-up {:.2} s, frames and output {:.2} s",
            self.load.as_secs_f64(),
            env.prepare.as_secs_f64(),
            env.upload.as_secs_f64(),
            env.prefilter.as_secs_f64(),
            other.as_secs_f64(),
            rest.as_secs_f64()
        );
    }
}

pub fn run(mut a: RenderArgs) -> Result<()> {
    let start = Instant::now();
    a.accumulate.validate()?;
    let views = a
        .view
        .split(',')
        .map(|v| args::parse_view(v.trim()))
        .collect::<Result<Vec<View>>>()?;
    let methods = match a.params.method.take() {
        Some(list) => list
            .split(',')
            .map(|m| m.trim().parse::<Method>().map_err(anyhow::Error::msg))
            .collect::<Result<Vec<Method>>>()
            .map(Some)?,
        None => None,
    };
    let load = Instant::now();
    let scene = args::load_scene(&a.scene)?;
    let load = load.elapsed();
    let mut settings = args::resolve_settings(&scene, &a.params)?;
    let out = a
        .output
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{}.png", scene.name)));
    let kind = ImageKind::of(&out)?;
    if views.len() > 1 || methods.as_ref().is_some_and(|m| m.len() > 1) {
        if kind != ImageKind::Png {
            bail!("a figure of several views or methods is written as .png only");
        }
        let methods = methods.unwrap_or_else(|| vec![settings.method]);
        return render_figure(&a, &scene, &settings, &methods, &views, &out, start, load);
    }
    if let Some(m) = methods {
        settings.method = m[0];
    }
    let view = views[0];
    let gpu = Gpu::headless()?;
    let setup = Instant::now();
    let mut frame = Headless::new(&gpu, &scene, &settings, a.size.width, a.size.height)?;
    let stages = Stages {
        load,
        setup: setup.elapsed(),
    };
    let rest = Instant::now();
    accumulate::render(
        &mut frame,
        &gpu,
        &scene.camera,
        &settings,
        view,
        &a.accumulate,
    );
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
    if a.verbose {
        stages.report(&frame, rest.elapsed());
    }
    let frames = match a.accumulate.accumulate {
        1 => String::new(),
        k => format!(", {k} frames"),
    };
    eprintln!(
        "wrote {} ({}x{}, {} of '{}', {} N={}{frames}) in {:.2} s on {}",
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

/// A labelled grid: a row per method, a column per view.
#[allow(clippy::too_many_arguments)]
fn render_figure(
    a: &RenderArgs,
    scene: &Scene,
    settings: &Settings,
    methods: &[Method],
    views: &[View],
    out: &std::path::Path,
    start: Instant,
    load: std::time::Duration,
) -> Result<()> {
    let gpu = Gpu::headless()?;
    // One frame for every row: scene, environment and pipelines are made
    // once, and each method is a change of settings.
    let setup = Instant::now();
    let mut frame = Headless::new(&gpu, scene, settings, a.size.width, a.size.height)?;
    let stages = Stages {
        load,
        setup: setup.elapsed(),
    };
    let rest = Instant::now();
    let mut rows = Vec::with_capacity(methods.len());
    for &method in methods {
        let settings = Settings {
            method,
            ..*settings
        };
        frame.renderer.set_settings(&gpu, &settings);
        let mut row = Vec::with_capacity(views.len());
        for &view in views {
            accumulate::render(
                &mut frame,
                &gpu,
                &scene.camera,
                &settings,
                view,
                &a.accumulate,
            );
            let (w, h) = (frame.width(), frame.height());
            let image = image::RgbaImage::from_raw(w, h, frame.read_display(&gpu))
                .expect("a read-back frame holds width x height RGBA8 pixels");
            row.push(Some(Cell {
                image,
                caption: format!("{method}: {view}"),
            }));
        }
        rows.push(row);
    }
    let title = format!(
        "'{}', {}x{}, N={}",
        scene.name, a.size.width, a.size.height, settings.samples
    );
    let picture = figure::grid(&title, &rows);
    output::write_png(out, picture.width(), picture.height(), picture.as_raw())?;
    if a.verbose {
        stages.report(&frame, rest.elapsed());
    }
    eprintln!(
        "wrote {} ({} views x {} methods of '{}') in {:.2} s on {}",
        out.display(),
        views.len(),
        methods.len(),
        scene.name,
        start.elapsed().as_secs_f64(),
        gpu.adapter_description()
    );
    Ok(())
}
