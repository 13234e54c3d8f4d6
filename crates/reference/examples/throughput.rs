//! Rays per second of the reference on a built-in scene, and the standard
//! errors they buy, for both ways of sampling the environment:
//! `cargo run --release -p ssdo-reference --example throughput [SCENE] [WxH] [SPP]`.
//!
//! Besides wall-clock time it reports the CPU time of the process's threads
//! where Linux tells it (`/proc/self/task/*/schedstat`), which stays
//! meaningful on a machine that other work shares, and the time the render
//! would take to bring the standard error of `final` to 1 % (the standard
//! error falls as 1/sqrt(spp)).

use std::time::Instant;

/// CPU time of all of this process's threads so far, seconds (Linux).
fn cpu_seconds() -> Option<f64> {
    let mut ns = 0u64;
    for task in std::fs::read_dir("/proc/self/task").ok()? {
        let stat = std::fs::read_to_string(task.ok()?.path().join("schedstat")).ok()?;
        ns += stat.split_whitespace().next()?.parse::<u64>().ok()?;
    }
    Some(ns as f64 * 1e-9)
}

use ssdo_reference::{ReferenceSettings, Sampling, Tracer, Visibility, render_with};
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
        "{name}: {} triangles, tracer (BVH and environment distribution) built in {:.1} ms, \
         {} threads",
        tracer.triangle_count(),
        build.as_secs_f64() * 1e3,
        rayon::current_num_threads()
    );
    let runs = [Sampling::CosineAndEnvironment, Sampling::Cosine]
        .into_iter()
        .flat_map(|s| [Visibility::Full, Visibility::Near].map(|v| (s, v)));
    for (sampling, visibility) in runs {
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
        let before = tracer.rays_traced();
        let cpu_before = cpu_seconds();
        let start = Instant::now();
        let image = render_with(&tracer, &scene, &settings, &|_, _| {})?;
        let seconds = start.elapsed().as_secs_f64();
        let cpu = cpu_before.zip(cpu_seconds()).map(|(a, b)| b - a);
        let rays = tracer.rays_traced() - before;
        let e = image.standard_error;
        let cpu_text = cpu.map_or(String::new(), |c| {
            format!(
                ", {c:.2} CPU s, {:.2} M rays per CPU s",
                rays as f64 / 1e6 / c
            )
        });
        println!(
            "{sampling:>6} {visibility:>4}: {width}x{height}, {spp} spp: {seconds:.2} s{cpu_text}, \
             {:.1} M rays, {:.2} M rays/s; standard error direct {:.4} indirect {:.4} final \
             {:.4}; final to 1 %: {:.0} s",
            rays as f64 / 1e6,
            rays as f64 / 1e6 / seconds,
            e.direct,
            e.indirect,
            e.final_,
            seconds * (e.final_ as f64 / 0.01).powi(2),
        );
    }
    Ok(())
}
