//! `ssdo reference`: the CPU ground truth of docs/design.md section 3, one term
//! to a file.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result};
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use ssdo_reference::{ReferenceImage, ReferenceSettings, Term, Tracer, Visibility};
use ssdo_render::Settings;
use ssdo_scene::Scene;

use crate::args::{self, ParamArgs, SceneArgs, SizeArgs};
use crate::output::{self, ImageKind};

#[derive(Args, Debug)]
pub struct ReferenceArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Which quantity: light, direct, indirect or final.
    #[arg(long, default_value = "final")]
    pub term: String,
    /// Visibility: near (only hits within the radius occlude, like screen
    /// space) or full (any hit, like a path tracer).
    #[arg(long, default_value = "near")]
    pub visibility: String,
    /// Samples per pixel.
    #[arg(long, default_value_t = 256)]
    pub spp: u32,
    /// Random seed (the same seed gives the same image).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output file: .exr (linear) or .png (exposed and tonemapped like the
    /// renderer's). Default: SCENE-NAME-reference-TERM.exr.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    #[command(flatten)]
    pub size: SizeArgs,
    #[command(flatten)]
    pub params: ParamArgs,
}

/// Reference settings that match a renderer configuration. With full
/// visibility the radius changes nothing in the image, so it is left at the
/// reference's default: one cached reference serves every radius.
pub fn reference_settings(
    settings: &Settings,
    width: u32,
    height: u32,
    spp: u32,
    visibility: Visibility,
    seed: u64,
) -> ReferenceSettings {
    ReferenceSettings {
        width,
        height,
        spp,
        visibility,
        radius: match visibility {
            Visibility::Near => settings.radius,
            Visibility::Full => ReferenceSettings::default().radius,
        },
        environment_intensity: settings.environment_intensity,
        light_intensity: settings.light_intensity,
        seed,
        ..ReferenceSettings::default()
    }
}

/// Renders the reference with a progress bar; returns it with the rays
/// traced per second.
pub fn render_with_progress(
    scene: &Scene,
    rs: &ReferenceSettings,
) -> Result<(ReferenceImage, f64)> {
    rs.validate().map_err(anyhow::Error::msg)?;
    let tracer = Tracer::new(scene);
    let bar = ProgressBar::new(rs.height as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "reference {bar:40} {pos}/{len} rows, {elapsed} elapsed, ETA {eta}",
        )
        .expect("valid template"),
    );
    let start = Instant::now();
    let image = ssdo_reference::render_with(&tracer, scene, rs, &|done, _| bar.set_position(done))
        .map_err(anyhow::Error::msg)?;
    bar.finish_and_clear();
    let rays_per_second = tracer.rays_traced() as f64 / start.elapsed().as_secs_f64();
    Ok((image, rays_per_second))
}

pub fn run(a: ReferenceArgs) -> Result<()> {
    let start = Instant::now();
    let term: Term = a.term.parse().map_err(anyhow::Error::msg)?;
    let visibility: Visibility = a.visibility.parse().map_err(anyhow::Error::msg)?;
    let scene = args::load_scene(&a.scene)?;
    scene
        .require_objects("reference")
        .map_err(anyhow::Error::msg)?;
    let settings = args::resolve_settings(&scene, &a.params)?;
    let out = a
        .output
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{}-reference-{term}.exr", scene.name)));
    let kind = ImageKind::of(&out)?;
    let rs = reference_settings(
        &settings,
        a.size.width,
        a.size.height,
        a.spp,
        visibility,
        a.seed,
    );
    let (image, rays_per_second) = render_with_progress(&scene, &rs)?;
    let pixels = image.term(term);
    match kind {
        ImageKind::Exr => output::write_exr(&out, rs.width, rs.height, pixels)?,
        ImageKind::Png => {
            let rgba: Vec<u8> = pixels
                .iter()
                .flat_map(|p| {
                    let [r, g, b] = ssdo_render::display_srgb8(*p, settings.exposure);
                    [r, g, b, 255]
                })
                .collect();
            output::write_png(&out, rs.width, rs.height, &rgba)?
        }
    }
    let se = image.standard_error;
    let error = match term {
        Term::Light => "exact (no sampling)".to_string(),
        Term::Direct => format!("{:.2} %", 100.0 * se.direct),
        Term::Indirect => format!("{:.2} %", 100.0 * se.indirect),
        Term::Final => format!("{:.2} %", 100.0 * se.final_),
    };
    eprintln!(
        "wrote {} ({}x{}, {term} of '{}', {visibility} visibility, {} spp): relative standard error {error}, {:.1} Mrays/s, {:.1} s",
        out.display(),
        rs.width,
        rs.height,
        scene.name,
        rs.spp,
        rays_per_second * 1e-6,
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

/// Parses "near" / "full" for other commands.
pub fn parse_visibility(s: &str) -> Result<Visibility> {
    s.parse()
        .map_err(anyhow::Error::msg)
        .context("--visibility")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_near_visibility_keys_the_reference_by_the_radius() {
        let at = |radius, visibility| {
            let s = Settings {
                radius,
                ..Settings::default()
            };
            format!("{:?}", reference_settings(&s, 64, 48, 16, visibility, 1))
        };
        assert_eq!(at(0.7, Visibility::Full), at(2.0, Visibility::Full));
        assert_ne!(at(0.7, Visibility::Near), at(2.0, Visibility::Near));
        let near = Settings {
            radius: 2.0,
            ..Settings::default()
        };
        let rs = reference_settings(&near, 64, 48, 16, Visibility::Near, 1);
        assert_eq!(rs.radius, 2.0);
    }
}
