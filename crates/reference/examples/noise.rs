//! Relative standard errors of the sampled terms on the built-in default
//! scene, for each way of sampling the environment:
//! `cargo run --release -p ssdo-reference --example noise [WxH]`.

use std::time::Instant;

use ssdo_reference::{ReferenceSettings, Sampling, Tracer, Visibility, render_with};

fn main() -> Result<(), String> {
    let (width, height) = match std::env::args().nth(1) {
        Some(size) => {
            let (w, h) = size.split_once('x').ok_or("size must be WxH")?;
            (
                w.parse().map_err(|_| "bad width")?,
                h.parse().map_err(|_| "bad height")?,
            )
        }
        None => (256, 144),
    };
    let scene = ssdo_scene::builtin::default_scene();
    let tracer = Tracer::new(&scene);
    for (sampling, visibility, spp) in [Sampling::Cosine, Sampling::CosineAndEnvironment]
        .into_iter()
        .flat_map(|s| [Visibility::Near, Visibility::Full].map(|v| (s, v)))
        .flat_map(|(s, v)| [64, 256].map(|spp| (s, v, spp)))
    {
        {
            let settings = ReferenceSettings {
                width,
                height,
                spp,
                visibility,
                radius: 0.5,
                environment_intensity: scene.environment.intensity,
                sampling,
                ..ReferenceSettings::default()
            };
            let start = Instant::now();
            let image = render_with(&tracer, &scene, &settings, &|_, _| {})?;
            let e = image.standard_error;
            println!(
                "{sampling:>6} {visibility:>4} {spp:>4} spp: direct {:.4} indirect {:.4} final {:.4} ({:.2} s)",
                e.direct,
                e.indirect,
                e.final_,
                start.elapsed().as_secs_f64()
            );
        }
    }
    Ok(())
}
