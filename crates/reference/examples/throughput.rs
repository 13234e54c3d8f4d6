//! Rays per second of the reference on a built-in scene:
//! `cargo run --release -p ssdo-reference --example throughput [SCENE] [WxH] [SPP]`.

use std::time::Instant;

use ssdo_reference::{ReferenceSettings, Tracer, Visibility, render_with};
use ssdo_scene::Scene;

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let name = args.first().map_or("default", |s| s.as_str());
    let (width, height) = match args.get(1) {
        Some(size) => {
            let (w, h) = size.split_once('x').ok_or("size must be WxH")?;
            (
                w.parse().map_err(|_| "bad width")?,
                h.parse().map_err(|_| "bad height")?,
            )
        }
        None => (160, 90),
    };
    let spp = match args.get(2) {
        Some(s) => s.parse().map_err(|_| "bad spp")?,
        None => 64,
    };
    let scene = Scene::load(name).map_err(|e| e.to_string())?;
    let start = Instant::now();
    let tracer = Tracer::new(&scene);
    let build = start.elapsed();
    println!(
        "{name}: {} triangles, BVH built in {:.1} ms, {} threads",
        tracer.triangle_count(),
        build.as_secs_f64() * 1e3,
        rayon::current_num_threads()
    );
    for visibility in [Visibility::Full, Visibility::Near] {
        let settings = ReferenceSettings {
            width,
            height,
            spp,
            visibility,
            radius: 0.5,
            environment_intensity: scene.environment.intensity,
            ..ReferenceSettings::default()
        };
        let before = tracer.rays_traced();
        let start = Instant::now();
        let image = render_with(&tracer, &scene, &settings, &|_, _| {})?;
        let seconds = start.elapsed().as_secs_f64();
        let rays = tracer.rays_traced() - before;
        println!(
            "{visibility:>4}: {width}x{height}, {spp} spp: {:.2} s, {:.1} M rays, {:.2} M rays/s, \
             standard error direct {:.4} indirect {:.4} final {:.4}",
            seconds,
            rays as f64 / 1e6,
            rays as f64 / 1e6 / seconds,
            image.standard_error.direct,
            image.standard_error.indirect,
            image.standard_error.final_,
        );
    }
    Ok(())
}
