//! `ssdo bench`: per-pass times over sizes, sample counts and methods
//! (docs/design.md section 6). On CPU adapters (lavapipe) each pass is timed
//! with the wall clock around its own submission and a blocking poll; on
//! GPUs with timestamp queries, with timestamps. Frame totals are the wall
//! clock of whole frames submitted at once.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use clap::Args;
use plotters::prelude::*;
use serde::Serialize;
use ssdo_render::{Gpu, Headless, Method, Settings, Timing, View};

use crate::accumulate;
use crate::args::{self, ParamArgs, SceneArgs, TuningArgs};
use crate::output;

#[derive(Args, Debug)]
pub struct BenchArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Frame sizes, WIDTHxHEIGHT, comma-separated.
    #[arg(long, default_value = "1280x720,1920x1080")]
    pub sizes: String,
    /// Sample counts N, comma-separated.
    #[arg(long = "samples", default_value = "8,16")]
    pub sample_counts: String,
    /// Methods, comma-separated.
    #[arg(long, default_value = "ssdo,ssao,vb,none")]
    pub methods: String,
    /// Timed frames per configuration (medians and minima over them).
    #[arg(long, default_value_t = 15)]
    pub frames: usize,
    /// Untimed frames first.
    #[arg(long, default_value_t = 3)]
    pub warmup: usize,
    /// Degrees the camera turns about its look-at point between the frames
    /// timed for the `temporal-moving` row (the temporal pass reprojecting
    /// its history); 0 leaves the row out. The other rows time a still
    /// camera.
    #[arg(long, default_value_t = 0.5)]
    pub orbit: f32,
    /// Pass timing: auto (wall clock on CPU adapters, timestamps where the
    /// GPU has them), wall or timestamps.
    #[arg(long, default_value = "auto")]
    pub timing: String,
    /// Draw the shadow maps again before every frame, as when the lights
    /// or the geometry move (the passes `shadow-maps` and, with
    /// `far_bounce` on, `far-bounce-maps`); by default they are
    /// drawn once and every frame reads them.
    #[arg(long)]
    pub redraw_shadow_maps: bool,
    /// Write the results as JSON.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Draw the results as a PNG chart.
    #[arg(long)]
    pub chart: Option<PathBuf>,
    /// Other parameters (the method and sample count are swept).
    #[command(flatten)]
    pub params: TuningArgs,
}

#[derive(Debug, Clone, Serialize)]
pub struct BenchRow {
    pub width: u32,
    pub height: u32,
    pub samples: u32,
    pub method: String,
    pub pass: String,
    pub ms_median: f64,
    pub ms_min: f64,
}

#[derive(Debug, Serialize)]
struct BenchReport {
    adapter: String,
    backend: String,
    timing: String,
    scene: String,
    frames: usize,
    /// How occluded directions read the environment (resolved for the
    /// adapter) and where the bounce is sampled.
    lookup: String,
    indirect_resolution: String,
    /// GPU memory of the frame's render targets per size.
    targets: Vec<TargetMemory>,
    results: Vec<BenchRow>,
}

#[derive(Debug, Clone, Serialize)]
struct TargetMemory {
    width: u32,
    height: u32,
    bytes: u64,
}

fn parse_list<T>(text: &str, what: &str, parse: impl Fn(&str) -> Result<T>) -> Result<Vec<T>> {
    let items: Vec<T> = text
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| parse(s).with_context(|| format!("--{what}")))
        .collect::<Result<_>>()?;
    if items.is_empty() {
        bail!("--{what} is empty");
    }
    Ok(items)
}

fn parse_size(s: &str) -> Result<(u32, u32)> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .with_context(|| format!("'{s}': expected WIDTHxHEIGHT"))?;
    Ok((
        w.parse().with_context(|| format!("'{s}': bad width"))?,
        h.parse().with_context(|| format!("'{s}': bad height"))?,
    ))
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn min(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::INFINITY, f64::min)
}

pub fn run(a: BenchArgs) -> Result<()> {
    let sizes = parse_list(&a.sizes, "sizes", parse_size)?;
    let counts = parse_list(&a.sample_counts, "samples", |s| Ok(s.parse::<u32>()?))?;
    let methods = parse_list(&a.methods, "methods", |s| {
        s.parse::<Method>().map_err(anyhow::Error::msg)
    })?;
    if a.frames == 0 {
        bail!("--frames must be at least 1");
    }
    if !a.orbit.is_finite() {
        bail!("--orbit {} is not a finite number of degrees", a.orbit);
    }
    let scene = args::load_scene(&a.scene)?;
    scene.require_objects("bench").map_err(anyhow::Error::msg)?;
    let params = ParamArgs {
        tuning: a.params.clone(),
        ..ParamArgs::default()
    };
    let base = args::resolve_settings(&scene, &params)?;
    for &n in &counts {
        Settings::default()
            .set("samples", &n.to_string())
            .map_err(anyhow::Error::msg)?;
    }
    let gpu = Gpu::headless()?;
    for &(w, h) in &sizes {
        ssdo_render::check_size(&gpu.device, w, h)?;
    }
    let has_timestamps = gpu
        .device
        .features()
        .contains(wgpu::Features::TIMESTAMP_QUERY);
    let timing = match a.timing.as_str() {
        "auto" if !gpu.is_cpu() && has_timestamps => Timing::Timestamps,
        "auto" | "wall" => Timing::WallClock,
        "timestamps" if has_timestamps => Timing::Timestamps,
        "timestamps" => bail!("this adapter has no timestamp queries; use --timing wall"),
        other => bail!("unknown timing '{other}' (known: auto, wall, timestamps)"),
    };
    let timing_name = if timing == Timing::Timestamps {
        "timestamp queries"
    } else {
        "wall clock per submission"
    };
    let lookup = base.lookup.resolve(gpu.is_cpu());
    eprintln!(
        "bench on {} ({timing_name}), scene '{}', lookup {lookup}, bounce at {} resolution, shadow maps {}",
        gpu.adapter_description(),
        scene.name,
        base.indirect_resolution,
        if a.redraw_shadow_maps {
            "drawn every frame"
        } else {
            "cached"
        }
    );

    let mut rows = Vec::new();
    let mut targets = Vec::new();
    for &(w, h) in &sizes {
        let mut frame: Option<Headless> = None;
        for &n in &counts {
            for &method in &methods {
                let settings = Settings {
                    method,
                    samples: n,
                    ..base
                };
                let frame = match &mut frame {
                    Some(f) => {
                        f.renderer.set_settings(&gpu, &settings);
                        f
                    }
                    None => frame.insert(Headless::new(&gpu, &scene, &settings, w, h)?),
                };
                for _ in 0..a.warmup {
                    frame.render(&gpu, &scene.camera, View::Final, Timing::Off);
                }
                let mut per_pass: Vec<(String, Vec<f64>)> = Vec::new();
                for _ in 0..a.frames {
                    if a.redraw_shadow_maps {
                        frame.renderer.invalidate_shadow_maps();
                    }
                    for t in frame.render(&gpu, &scene.camera, View::Final, timing) {
                        match per_pass.iter_mut().find(|(name, _)| name == t.name) {
                            Some((_, v)) => v.push(t.ms),
                            None => per_pass.push((t.name.to_string(), vec![t.ms])),
                        }
                    }
                }
                let mut totals = Vec::with_capacity(a.frames);
                for _ in 0..a.frames {
                    if a.redraw_shadow_maps {
                        frame.renderer.invalidate_shadow_maps();
                    }
                    let start = Instant::now();
                    frame.render(&gpu, &scene.camera, View::Final, Timing::Off);
                    totals.push(start.elapsed().as_secs_f64() * 1e3);
                }
                per_pass.push(("total".to_string(), totals));
                if settings.temporal && a.orbit != 0.0 {
                    let moving =
                        time_temporal_moving(frame, &gpu, &scene.camera, a.orbit, a.frames, timing);
                    if !moving.is_empty() {
                        per_pass.push(("temporal-moving".to_string(), moving));
                    }
                }
                for (pass, mut times) in per_pass {
                    rows.push(BenchRow {
                        width: w,
                        height: h,
                        samples: n,
                        method: method.name().to_string(),
                        pass,
                        ms_min: min(&times),
                        ms_median: median(&mut times),
                    });
                }
            }
        }
        if let Some(f) = &frame {
            let bytes = f.renderer.target_bytes();
            eprintln!(
                "{w}x{h}: render targets {:.1} MiB",
                bytes as f64 / f64::from(1 << 20)
            );
            targets.push(TargetMemory {
                width: w,
                height: h,
                bytes,
            });
        }
    }
    print_table(&rows);
    if let Some(path) = &a.json {
        let report = BenchReport {
            adapter: gpu.adapter.get_info().name,
            backend: format!("{:?}", gpu.adapter.get_info().backend),
            timing: timing_name.to_string(),
            scene: scene.name.clone(),
            frames: a.frames,
            lookup: lookup.to_string(),
            indirect_resolution: base.indirect_resolution.to_string(),
            targets,
            results: rows.clone(),
        };
        let json = serde_json::to_string_pretty(&report)?;
        output::write_atomically(path, |tmp| Ok(std::fs::write(tmp, json.as_bytes())?))?;
        eprintln!("wrote {}", path.display());
    }
    if let Some(path) = &a.chart {
        draw_chart(path, &rows, &gpu.adapter_description())?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

/// The temporal pass over `frames` frames, each seen from `camera` turned
/// `orbit` degrees further than the one before: every timed frame
/// reprojects its history, as while the user moves the camera (the other
/// rows time a still camera, whose history is each pixel's own texel).
fn time_temporal_moving(
    frame: &mut Headless,
    gpu: &Gpu,
    camera: &ssdo_scene::Camera,
    orbit: f32,
    frames: usize,
    timing: Timing,
) -> Vec<f64> {
    (1..=frames)
        .filter_map(|i| {
            let pose = accumulate::orbit(camera, orbit * i as f32);
            frame
                .render(gpu, &pose, View::Final, timing)
                .into_iter()
                .find(|t| t.name == "temporal")
                .map(|t| t.ms)
        })
        .collect()
}

/// The sampling passes, whose cost grows with N.
fn samples_pass(pass: &str) -> bool {
    matches!(
        pass,
        "ssdo-direct" | "ssdo-indirect" | "ssao" | "vb" | "vb-indirect"
    )
}

fn ms(rows: &[BenchRow], w: u32, h: u32, n: u32, method: &str, pass: &str) -> Option<f64> {
    rows.iter()
        .find(|r| {
            (r.width, r.height, r.samples) == (w, h, n) && r.method == method && r.pass == pass
        })
        .map(|r| r.ms_median)
}

fn print_table(rows: &[BenchRow]) {
    println!(
        "{:>9} {:>3} {:<6} {:<14} {:>10} {:>10} {:>12}",
        "size", "N", "method", "pass", "median ms", "min ms", "ns/px/sample"
    );
    for r in rows {
        let per = if samples_pass(&r.pass) {
            format!(
                "{:.2}",
                r.ms_median * 1e6 / (r.width as f64 * r.height as f64 * r.samples as f64)
            )
        } else {
            String::new()
        };
        println!(
            "{:>9} {:>3} {:<6} {:<14} {:>10.3} {:>10.3} {:>12}",
            format!("{}x{}", r.width, r.height),
            r.samples,
            r.method,
            r.pass,
            r.ms_median,
            r.ms_min,
            per
        );
    }
    let mut configs: Vec<(u32, u32, u32)> = rows
        .iter()
        .map(|r| (r.width, r.height, r.samples))
        .collect();
    configs.dedup();
    for (w, h, n) in configs {
        let direct = ms(rows, w, h, n, "ssdo", "ssdo-direct");
        let ssao = ms(rows, w, h, n, "ssao", "ssao");
        let ssao_blur = ms(rows, w, h, n, "ssao", "blur-ssao");
        let full: Option<f64> = [
            "ssdo-direct",
            "blur-direct",
            "ssdo-indirect",
            "blur-indirect",
        ]
        .iter()
        .map(|p| ms(rows, w, h, n, "ssdo", p))
        .sum();
        if let (Some(d), Some(s)) = (direct, ssao) {
            println!("{w}x{h} N={n}: ssdo-direct / ssao = {:.3}", d / s);
        }
        if let (Some(v), Some(s)) = (ms(rows, w, h, n, "vb", "vb"), ssao) {
            println!("{w}x{h} N={n}: vb (direct) / ssao = {:.3}", v / s);
        }
        let vb_full: Option<f64> = ["vb", "blur-vb", "vb-indirect", "blur-vb-indirect"]
            .iter()
            .map(|p| ms(rows, w, h, n, "vb", p))
            .sum();
        if let (Some(v), Some(f)) = (vb_full, full) {
            println!(
                "{w}x{h} N={n}: vb direct+indirect+blurs / ssdo's = {:.3} ({v:.2} ms vs {f:.2} ms)",
                v / f
            );
        }
        if let Some(total) = ms(rows, w, h, n, "ssdo", "total") {
            for (pass, what) in [("temporal", "still"), ("temporal-moving", "moving")] {
                if let Some(t) = ms(rows, w, h, n, "ssdo", pass) {
                    println!(
                        "{w}x{h} N={n}: temporal ({what} camera) / ssdo frame = {:.1} %",
                        100.0 * t / total
                    );
                }
            }
        }
        if let (Some(f), Some(s), Some(b)) = (full, ssao, ssao_blur) {
            println!(
                "{w}x{h} N={n}: ssdo direct+indirect+blurs / ssao+blur = {:.3} ({f:.2} ms vs {:.2} ms)",
                f / (s + b),
                s + b
            );
        }
    }
}

/// Stacked bars of pass medians, one bar per configuration and method.
fn draw_chart(path: &std::path::Path, rows: &[BenchRow], adapter: &str) -> Result<()> {
    plotters::style::register_font(
        "sans-serif",
        FontStyle::Normal,
        epaint_default_fonts::UBUNTU_LIGHT,
    )
    .map_err(|_| anyhow::anyhow!("cannot load the chart font"))?;
    let mut bars: Vec<(String, Vec<(String, f64)>)> = Vec::new();
    for r in rows.iter().filter(|r| r.pass != "total") {
        let label = format!("{} {}x{} N={}", r.method, r.width, r.height, r.samples);
        match bars.iter_mut().find(|(l, _)| *l == label) {
            Some((_, passes)) => passes.push((r.pass.clone(), r.ms_median)),
            None => bars.push((label, vec![(r.pass.clone(), r.ms_median)])),
        }
    }
    let mut pass_names: Vec<String> = Vec::new();
    for (_, passes) in &bars {
        for (p, _) in passes {
            if !pass_names.contains(p) {
                pass_names.push(p.clone());
            }
        }
    }
    let top = bars
        .iter()
        .map(|(_, p)| p.iter().map(|(_, v)| v).sum::<f64>())
        .fold(0.0, f64::max)
        // Headroom above the tallest bar for the legend.
        * 1.7;
    let (w, h) = (1200u32, 700u32);
    let mut buffer = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buffer, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e}"))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!("ssdo bench: median ms per pass, {adapter}"),
                ("sans-serif", 22),
            )
            .margin(12)
            .x_label_area_size(130)
            .y_label_area_size(60)
            .build_cartesian_2d(0f64..bars.len() as f64, 0f64..top.max(1e-3))
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        let labels: Vec<String> = bars.iter().map(|(l, _)| l.clone()).collect();
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(bars.len() * 2 + 1)
            .x_label_formatter(&|x| {
                let i = x.floor() as usize;
                if (x - i as f64 - 0.5).abs() < 0.26 {
                    // Plotters centres a rotated label on its tick, half of
                    // it behind the plot: trailing spaces (about half a
                    // character wide) push the words below the axis.
                    let label = labels.get(i).cloned().unwrap_or_default();
                    let pad = " ".repeat(2 * label.chars().count() + 2);
                    format!("{label}{pad}")
                } else {
                    String::new()
                }
            })
            .x_label_style(
                ("sans-serif", 13)
                    .into_font()
                    .transform(FontTransform::Rotate270),
            )
            .y_desc("ms")
            .draw()
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        for (k, name) in pass_names.iter().enumerate() {
            let colour = Palette99::pick(k).to_rgba();
            let rects: Vec<Rectangle<(f64, f64)>> = bars
                .iter()
                .enumerate()
                .filter_map(|(i, (_, passes))| {
                    let below: f64 = passes
                        .iter()
                        .take_while(|(p, _)| p != name)
                        .map(|(_, v)| v)
                        .sum();
                    passes.iter().find(|(p, _)| p == name).map(|(_, v)| {
                        Rectangle::new(
                            [(i as f64 + 0.15, below), (i as f64 + 0.85, below + v)],
                            colour.filled(),
                        )
                    })
                })
                .collect();
            chart
                .draw_series(rects)
                .map_err(|e| anyhow::anyhow!("{e}"))?
                .label(name.clone())
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 6), (x + 12, y + 6)], colour.filled())
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .label_font(("sans-serif", 14))
            .draw()
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        root.present().map_err(|e| anyhow::anyhow!("{e}"))?;
    }
    let rgba: Vec<u8> = buffer
        .chunks_exact(3)
        .flat_map(|p| [p[0], p[1], p[2], 255])
        .collect();
    output::write_png(path, w, h, &rgba)
}
