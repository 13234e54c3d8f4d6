//! `ssdo compare`: SSDO, SSAO and no occlusion measured against the CPU
//! reference (docs/design.md section 3): images, FLIP error maps, a labelled grid
//! and a JSON table of FLIP, RMSE and relative MAE per method and term.

use std::hash::{Hash, Hasher};
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use clap::Args;
use image::RgbaImage;
use serde::Serialize;
use ssdo_reference::{ReferenceImage, TermErrors, Visibility};
use ssdo_render::{Gpu, Headless, Method, Settings, View};
use ssdo_scene::{EnvironmentSource, Scene};

use crate::accumulate::{self, AccumulateArgs};
use crate::args::{self, ParamArgs, SceneArgs};
use crate::figure::{self, Cell};
use crate::output;
use crate::reference;

pub mod measure;

#[derive(Args, Debug)]
pub struct CompareArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Image width in pixels.
    #[arg(long, default_value_t = 256)]
    pub width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = 256)]
    pub height: u32,
    /// Reference samples per pixel.
    #[arg(long, default_value_t = 256)]
    pub spp: u32,
    /// Reference visibility: near (hits within the radius, what screen space
    /// can see) or full (any hit).
    #[arg(long, default_value = "near")]
    pub visibility: String,
    /// Reference random seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Folder for the images, error maps, grid and JSON.
    /// Default: compare-SCENE-NAME.
    #[arg(long)]
    pub out_dir: Option<PathBuf>,
    /// Where to write the JSON table. Default: OUT-DIR/compare.json.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Folder of cached references. Default: $XDG_CACHE_HOME/ssdo or
    /// ~/.cache/ssdo.
    #[arg(long)]
    pub cache_dir: Option<PathBuf>,
    #[command(flatten)]
    pub params: ParamArgs,
    /// With `--orbit`, the reference is of the last frame's pose.
    #[command(flatten)]
    pub accumulate: AccumulateArgs,
}

/// One row of the JSON table.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    pub method: String,
    pub term: String,
    pub flip_mean: f32,
    pub rmse: f32,
    pub rel_mae: f32,
}

#[derive(Debug, Serialize)]
struct ReferenceInfo {
    spp: u32,
    visibility: String,
    seed: u64,
    relative_standard_error: StandardErrors,
}

#[derive(Debug, Serialize)]
struct StandardErrors {
    direct: f32,
    indirect: f32,
    #[serde(rename = "final")]
    final_: f32,
}

#[derive(Debug, Serialize)]
struct Report {
    scene: String,
    size: [u32; 2],
    reference: ReferenceInfo,
    samples: u32,
    radius: f32,
    adapter: String,
    results: Vec<Row>,
}

/// A term the reference and the renderer both produce.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Term {
    Direct,
    Indirect,
    Final,
}

impl Term {
    /// In the order of the JSON rows.
    pub const ALL: [Term; 3] = [Term::Direct, Term::Indirect, Term::Final];

    pub fn name(self) -> &'static str {
        match self {
            Term::Direct => "direct",
            Term::Indirect => "indirect",
            Term::Final => "final",
        }
    }

    /// The renderer's view of it.
    pub fn view(self) -> View {
        match self {
            Term::Direct => View::Direct,
            Term::Indirect => View::Indirect,
            Term::Final => View::Final,
        }
    }

    /// The reference's image of it.
    pub fn of(self, r: &ReferenceImage) -> &[[f32; 3]] {
        match self {
            Term::Direct => &r.direct,
            Term::Indirect => &r.indirect,
            Term::Final => &r.final_,
        }
    }
}

impl std::fmt::Display for Term {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// One term and its linear image.
pub type TermImage = (Term, Vec<[f32; 3]>);

/// Everything a comparison measured, for callers (the tuning search, tests).
pub struct Comparison {
    pub rows: Vec<Row>,
    pub reference: ReferenceImage,
    /// method → term → linear image.
    pub images: Vec<(Method, Vec<TermImage>)>,
}

/// The settings compared with the near-visibility reference, which has no
/// occluder or sender beyond r: the scene's with the parts that see beyond r
/// off (`Settings::screen_space_only`), so the comparison measures the
/// screen-space part alone, unless the command line sets them. Says which it
/// turned off, and which the command line keeps on.
fn near_settings(scene: &Scene, params: &ParamArgs) -> Result<Settings> {
    let scenes = args::resolve_settings(scene, params)?;
    let settings = args::resolve_settings_then(scene, params, Settings::screen_space_only)?;
    let mut turned_off = Vec::new();
    let mut kept = Vec::new();
    for (key, off) in ssdo_render::settings::BEYOND_R_OFF {
        let now = settings.get(key).expect("a key of the table");
        if now != off {
            kept.push(format!("{key} = {now}"));
        } else if scenes.get(key).as_deref() != Some(off) {
            turned_off.push(format!("{key} = {off}"));
        }
    }
    if !turned_off.is_empty() {
        eprintln!(
            "near visibility: comparing the screen-space part alone, with {} (--set one to keep it)",
            turned_off.join(", ")
        );
    }
    if !kept.is_empty() {
        eprintln!(
            "note: the near reference has no occluder or sender beyond r, which {} still adds",
            kept.join(", ")
        );
    }
    Ok(settings)
}

pub fn run(a: CompareArgs) -> Result<()> {
    let start = Instant::now();
    let visibility = reference::parse_visibility(&a.visibility)?;
    a.accumulate.validate()?;
    let mut scene = args::load_scene(&a.scene)?;
    // The frames orbit towards the scene's camera turned by --orbit: the
    // reference is of that pose, and the accumulation starts from the pose
    // turned back.
    let acc = a.accumulate;
    let first_pose = accumulate::orbit(&scene.camera, -acc.orbit);
    scene.camera = acc.last_camera(&first_pose);
    scene
        .require_objects("compare")
        .map_err(anyhow::Error::msg)?;
    let settings = match visibility {
        Visibility::Near => near_settings(&scene, &a.params)?,
        Visibility::Full => args::resolve_settings(&scene, &a.params)?,
    };
    let out_dir = a
        .out_dir
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("compare-{}", scene.name)));
    std::fs::create_dir_all(&out_dir)
        .with_context(|| format!("cannot create {}", out_dir.display()))?;
    let json_path = a
        .json
        .clone()
        .unwrap_or_else(|| out_dir.join("compare.json"));
    let gpu = Gpu::headless()?;
    ssdo_render::check_size(&gpu.device, a.width, a.height)?;

    let rs = reference::reference_settings(&settings, a.width, a.height, a.spp, visibility, a.seed);
    let cache_dir = a.cache_dir.clone().unwrap_or_else(default_cache_dir);
    let reference = cached_reference(&scene, &rs, &cache_dir)?;
    let cmp = compare_accumulated(&gpu, &scene, &settings, &reference, &acc, &first_pose)?;

    write_images(&out_dir, &settings, &cmp)?;
    let se = &cmp.reference.standard_error;
    let report = Report {
        scene: scene.name.clone(),
        size: [a.width, a.height],
        reference: ReferenceInfo {
            spp: a.spp,
            visibility: visibility.to_string(),
            seed: a.seed,
            relative_standard_error: StandardErrors {
                direct: se.direct,
                indirect: se.indirect,
                final_: se.final_,
            },
        },
        samples: settings.samples,
        radius: settings.radius,
        adapter: gpu.adapter_description(),
        results: cmp.rows.clone(),
    };
    let json = serde_json::to_string_pretty(&report)?;
    output::write_atomically(&json_path, |tmp| Ok(std::fs::write(tmp, json.as_bytes())?))?;

    println!(
        "{:<6} {:<9} {:>9} {:>9} {:>9}",
        "method", "term", "FLIP", "RMSE", "rel MAE"
    );
    for r in &cmp.rows {
        println!(
            "{:<6} {:<9} {:>9.4} {:>9.4} {:>9.4}",
            r.method, r.term, r.flip_mean, r.rmse, r.rel_mae
        );
    }
    eprintln!(
        "wrote {} and {} ({}x{}, reference {} spp {visibility}, standard error {:.2} % direct / {:.2} % final) in {:.1} s",
        out_dir.display(),
        json_path.display(),
        a.width,
        a.height,
        a.spp,
        100.0 * se.direct,
        100.0 * se.final_,
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

/// Renders every method at the reference's size and measures each term,
/// each term's image the last of `acc`'s frames, the first
/// seen from `start` (the last one from the scene's camera, the reference's).
pub fn compare_accumulated(
    gpu: &Gpu,
    scene: &Scene,
    settings: &Settings,
    reference: &ReferenceImage,
    acc: &AccumulateArgs,
    start: &ssdo_scene::Camera,
) -> Result<Comparison> {
    let (w, h) = (reference.width, reference.height);
    let mut frame = Headless::new(gpu, scene, settings, w, h)?;
    let camera = &scene.camera;
    let mask = measure::mask(
        &measure::gpu_geometry(&mut frame, gpu, camera),
        &reference.geometry,
    );
    let mut rows = Vec::new();
    let mut images = Vec::new();
    for method in Method::ALL {
        let s = Settings {
            method,
            ..*settings
        };
        frame.renderer.set_settings(gpu, &s);
        let mut terms = Vec::new();
        for term in Term::ALL {
            accumulate::render(&mut frame, gpu, start, &s, term.view(), acc);
            let test = measure::read_rgb(&frame, gpu);
            let m = metrics(term.of(reference), &test, &mask, w, h, settings.exposure);
            rows.push(Row {
                method: method.name().to_string(),
                term: term.name().to_string(),
                flip_mean: m.flip_mean,
                rmse: m.rmse,
                rel_mae: m.rel_mae,
            });
            terms.push((term, test));
        }
        images.push((method, terms));
    }
    Ok(Comparison {
        rows,
        reference: reference.clone(),
        images,
    })
}

/// Error of one image against the reference over the masked pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Metrics {
    /// Mean FLIP of the exposed, tonemapped sRGB images.
    pub flip_mean: f32,
    /// Root mean square error of linear values (all channels).
    pub rmse: f32,
    /// Σ |test − reference| / Σ |reference| over linear values.
    pub rel_mae: f32,
}

pub fn metrics(
    reference: &[[f32; 3]],
    test: &[[f32; 3]],
    mask: &[bool],
    width: u32,
    height: u32,
    exposure: f32,
) -> Metrics {
    let map = flip_map(reference, test, width, height, exposure);
    let (mut flip, mut sq, mut abs, mut norm, mut n) = (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0usize);
    for i in 0..mask.len() {
        if !mask[i] {
            continue;
        }
        n += 1;
        flip += map[i] as f64;
        for c in 0..3 {
            let d = (test[i][c] - reference[i][c]) as f64;
            sq += d * d;
            abs += d.abs();
            norm += (reference[i][c] as f64).abs();
        }
    }
    if n == 0 {
        return Metrics {
            flip_mean: 0.0,
            rmse: 0.0,
            rel_mae: 0.0,
        };
    }
    let rel_mae = if norm > 0.0 {
        abs / norm
    } else if abs == 0.0 {
        0.0
    } else {
        1.0
    };
    Metrics {
        flip_mean: (flip / n as f64) as f32,
        rmse: (sq / (3 * n) as f64).sqrt() as f32,
        rel_mae: rel_mae as f32,
    }
}

fn display_rgb8(linear: &[[f32; 3]], exposure: f32) -> Vec<u8> {
    linear
        .iter()
        .flat_map(|p| ssdo_render::display_srgb8(*p, exposure))
        .collect()
}

/// Per-pixel FLIP error in [0, 1].
pub fn flip_map(
    reference: &[[f32; 3]],
    test: &[[f32; 3]],
    width: u32,
    height: u32,
    exposure: f32,
) -> Vec<f32> {
    let r = nv_flip::FlipImageRgb8::with_data(width, height, &display_rgb8(reference, exposure));
    let t = nv_flip::FlipImageRgb8::with_data(width, height, &display_rgb8(test, exposure));
    nv_flip::flip(r, t, nv_flip::DEFAULT_PIXELS_PER_DEGREE).to_vec()
}

fn to_rgba(rgb8: &[u8], width: u32, height: u32) -> RgbaImage {
    let data: Vec<u8> = rgb8
        .chunks_exact(3)
        .flat_map(|p| [p[0], p[1], p[2], 255])
        .collect();
    RgbaImage::from_raw(width, height, data).expect("sized buffer")
}

/// The FLIP map in the magma colour map, black where not measured.
fn flip_picture(map: &[f32], mask: &[bool], width: u32, height: u32) -> RgbaImage {
    let lut = nv_flip::magma_lut().to_vec();
    let rgb: Vec<u8> = map
        .iter()
        .zip(mask)
        .flat_map(|(v, m)| {
            if *m {
                let k = ((v.clamp(0.0, 1.0) * 255.0) as usize).min(255) * 3;
                [lut[k], lut[k + 1], lut[k + 2]]
            } else {
                [0, 0, 0]
            }
        })
        .collect();
    to_rgba(&rgb, width, height)
}

fn write_images(dir: &Path, settings: &Settings, cmp: &Comparison) -> Result<()> {
    let r = &cmp.reference;
    let (w, h) = (r.width, r.height);
    let save = |name: &str, img: &RgbaImage| output::write_png(&dir.join(name), w, h, img.as_raw());
    let picture = |linear: &[[f32; 3]]| to_rgba(&display_rgb8(linear, settings.exposure), w, h);
    let mut rows: Vec<Vec<Option<Cell>>> = Vec::new();
    for term in [Term::Final, Term::Direct, Term::Indirect] {
        let reference_img = picture(term.of(r));
        save(&format!("reference-{term}.png"), &reference_img)?;
        let mut images = vec![Some(Cell {
            image: reference_img,
            caption: format!("reference {term}"),
        })];
        let mut errors = vec![None];
        for (method, terms) in &cmp.images {
            let test = &terms
                .iter()
                .find(|(t, _)| *t == term)
                .expect("term rendered")
                .1;
            let img = picture(test);
            save(&format!("{method}-{term}.png"), &img)?;
            let row = cmp
                .rows
                .iter()
                .find(|x| x.method == method.name() && x.term == term.name())
                .expect("measured");
            let mask: Vec<bool> = r.geometry.clone();
            let err = flip_picture(
                &flip_map(term.of(r), test, w, h, settings.exposure),
                &mask,
                w,
                h,
            );
            save(&format!("flip-{method}-{term}.png"), &err)?;
            images.push(Some(Cell {
                image: img,
                caption: format!("{method} {term}"),
            }));
            errors.push(Some(Cell {
                image: err,
                caption: format!("FLIP {:.3}, rel MAE {:.3}", row.flip_mean, row.rel_mae),
            }));
        }
        rows.push(images);
        rows.push(errors);
    }
    let title = format!("N = {}, r = {}", settings.samples, settings.radius);
    let g = figure::grid(&title, &rows);
    output::write_png(&dir.join("grid.png"), g.width(), g.height(), g.as_raw())
}

pub fn default_cache_dir() -> PathBuf {
    if let Some(x) = std::env::var_os("XDG_CACHE_HOME") {
        return PathBuf::from(x).join("ssdo");
    }
    if let Some(home) = std::env::var_os("HOME") {
        return PathBuf::from(home).join(".cache").join("ssdo");
    }
    PathBuf::from(".ssdo-cache")
}

/// Everything the reference depends on, hashed: geometry, materials,
/// environment, camera, lights and the reference settings.
pub fn reference_key(scene: &Scene, rs: &ssdo_reference::ReferenceSettings) -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    let f = |h: &mut std::collections::hash_map::DefaultHasher, v: f32| v.to_bits().hash(h);
    "ssdo reference cache 1".hash(&mut h);
    for o in &scene.objects {
        for p in o.mesh.positions.iter().chain(&o.mesh.normals) {
            p.to_array().iter().for_each(|v| f(&mut h, *v));
        }
        o.mesh
            .uvs
            .iter()
            .for_each(|v| v.to_array().iter().for_each(|x| f(&mut h, *x)));
        o.mesh.indices.hash(&mut h);
        let m = &o.material;
        m.albedo.to_array().iter().for_each(|v| f(&mut h, *v));
        f(&mut h, m.specular);
        f(&mut h, m.shininess);
        if let Some(t) = &m.albedo_texture {
            (t.width, t.height, &t.rgba8).hash(&mut h);
        }
    }
    match &scene.environment.source {
        EnvironmentSource::Uniform(c) => c.to_array().iter().for_each(|v| f(&mut h, *v)),
        EnvironmentSource::Equirect(img) => {
            (img.width, img.height).hash(&mut h);
            img.pixels.iter().flatten().for_each(|v| f(&mut h, *v));
        }
        EnvironmentSource::CubeFaces(faces) => {
            for img in faces.iter() {
                (img.width, img.height).hash(&mut h);
                img.pixels.iter().flatten().for_each(|v| f(&mut h, *v));
            }
        }
    }
    let c = &scene.camera;
    for v in [c.position, c.look_at, c.up] {
        v.to_array().iter().for_each(|x| f(&mut h, *x));
    }
    f(&mut h, c.fov_y_deg);
    f(&mut h, c.near);
    for l in &scene.lights {
        for v in [l.position, l.color] {
            v.to_array().iter().for_each(|x| f(&mut h, *x));
        }
        f(&mut h, l.intensity);
        // Only when set, so that references of scenes from before radii
        // existed stay valid (their images are the same).
        if l.radius != 0.0 {
            f(&mut h, l.radius);
        }
    }
    // The reference shadows every light whatever its `shadows` key says.
    for l in &scene.directional_lights {
        for v in [l.direction, l.color] {
            v.to_array().iter().for_each(|x| f(&mut h, *x));
        }
        f(&mut h, l.intensity);
        f(&mut h, l.angle_deg);
    }
    format!("{rs:?}").hash(&mut h);
    h.finish()
}

const CACHE_MAGIC: &[u8; 8] = b"SSDOREF1";

/// The reference from the cache, or rendered (with a progress bar) and
/// cached.
pub fn cached_reference(
    scene: &Scene,
    rs: &ssdo_reference::ReferenceSettings,
    cache_dir: &Path,
) -> Result<ReferenceImage> {
    let path = cache_dir.join(format!("reference-{:016x}.bin", reference_key(scene, rs)));
    if let Ok(bytes) = std::fs::read(&path)
        && let Some(image) = decode_cache(&bytes, rs.width, rs.height)
    {
        eprintln!("reference: cached in {}", path.display());
        return Ok(image);
    }
    let (image, rays_per_second) = reference::render_with_progress(scene, rs)?;
    eprintln!("reference: {:.1} Mrays/s", rays_per_second * 1e-6);
    if std::fs::create_dir_all(cache_dir).is_ok() {
        let bytes = encode_cache(&image);
        // A cache that cannot be written only costs time next run.
        if let Err(e) = output::write_atomically(&path, |tmp| Ok(std::fs::write(tmp, &bytes)?)) {
            eprintln!("reference: not cached ({e})");
        }
    }
    Ok(image)
}

fn encode_cache(r: &ReferenceImage) -> Vec<u8> {
    let mut out = CACHE_MAGIC.to_vec();
    for v in [r.width, r.height] {
        out.extend_from_slice(&v.to_le_bytes());
    }
    for v in [
        r.standard_error.direct,
        r.standard_error.indirect,
        r.standard_error.final_,
    ] {
        out.extend_from_slice(&v.to_le_bytes());
    }
    for term in [&r.light, &r.direct, &r.indirect, &r.final_] {
        for v in term.iter().flatten() {
            out.extend_from_slice(&v.to_le_bytes());
        }
    }
    out.extend(r.geometry.iter().map(|g| *g as u8));
    out
}

fn decode_cache(bytes: &[u8], width: u32, height: u32) -> Option<ReferenceImage> {
    let n = width as usize * height as usize;
    let expected = 8 + 8 + 12 + 4 * 3 * 4 * n + n;
    if bytes.len() != expected || &bytes[..8] != CACHE_MAGIC {
        return None;
    }
    let u32_at = |o: usize| u32::from_le_bytes(bytes[o..o + 4].try_into().unwrap());
    let f32_at = |o: usize| f32::from_le_bytes(bytes[o..o + 4].try_into().unwrap());
    if (u32_at(8), u32_at(12)) != (width, height) {
        return None;
    }
    let term = |k: usize| -> Vec<[f32; 3]> {
        let base = 28 + k * 12 * n;
        (0..n)
            .map(|i| std::array::from_fn(|c| f32_at(base + 12 * i + 4 * c)))
            .collect()
    };
    let geometry = bytes[28 + 48 * n..].iter().map(|b| *b != 0).collect();
    Some(ReferenceImage {
        width,
        height,
        light: term(0),
        direct: term(1),
        indirect: term(2),
        final_: term(3),
        geometry,
        standard_error: TermErrors {
            direct: f32_at(16),
            indirect: f32_at(20),
            final_: f32_at(24),
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ramp(n: usize, scale: f32) -> Vec<[f32; 3]> {
        (0..n)
            .map(|i| [scale * (i % 17) as f32 / 17.0 + 0.1; 3])
            .collect()
    }

    #[test]
    fn metrics_are_zero_for_identical_images_and_grow_with_noise() {
        let (w, h) = (64u32, 64u32);
        let n = (w * h) as usize;
        let r = ramp(n, 1.0);
        let mask = vec![true; n];
        let same = metrics(&r, &r, &mask, w, h, 0.0);
        assert_eq!(
            same,
            Metrics {
                flip_mean: 0.0,
                rmse: 0.0,
                rel_mae: 0.0
            }
        );
        let mut last = same;
        for amplitude in [0.02f32, 0.1, 0.3] {
            let noisy: Vec<[f32; 3]> = r
                .iter()
                .enumerate()
                .map(|(i, p)| {
                    let s = if (i * 7919) % 13 < 6 {
                        amplitude
                    } else {
                        -amplitude
                    };
                    p.map(|v| (v + s).max(0.0))
                })
                .collect();
            let m = metrics(&r, &noisy, &mask, w, h, 0.0);
            assert!(
                m.flip_mean > last.flip_mean && m.rmse > last.rmse && m.rel_mae > last.rel_mae,
                "{m:?} after {last:?}"
            );
            last = m;
        }
    }

    #[test]
    fn the_reference_cache_round_trips_and_rejects_other_sizes() {
        let n = 6;
        let image = ReferenceImage {
            width: 3,
            height: 2,
            light: ramp(n, 1.0),
            direct: ramp(n, 2.0),
            indirect: ramp(n, 3.0),
            final_: ramp(n, 4.0),
            geometry: vec![true, false, true, true, false, true],
            standard_error: TermErrors {
                direct: 0.01,
                indirect: 0.02,
                final_: 0.03,
            },
        };
        let bytes = encode_cache(&image);
        let back = decode_cache(&bytes, 3, 2).unwrap();
        assert_eq!(back.final_, image.final_);
        assert_eq!(back.geometry, image.geometry);
        assert_eq!(back.standard_error.indirect, 0.02);
        assert!(decode_cache(&bytes, 2, 3).is_none());
        assert!(decode_cache(&bytes[..bytes.len() - 1], 3, 2).is_none());
    }

    #[test]
    fn each_term_reads_its_own_reference_image_and_view() {
        let n = 4;
        let r = ReferenceImage {
            width: 2,
            height: 2,
            light: ramp(n, 1.0),
            direct: ramp(n, 2.0),
            indirect: ramp(n, 3.0),
            final_: ramp(n, 4.0),
            geometry: vec![true; n],
            standard_error: TermErrors {
                direct: 0.0,
                indirect: 0.0,
                final_: 0.0,
            },
        };
        assert_eq!(Term::Direct.of(&r), &r.direct[..]);
        assert_eq!(Term::Indirect.of(&r), &r.indirect[..]);
        assert_eq!(Term::Final.of(&r), &r.final_[..]);
        let names: Vec<_> = Term::ALL.iter().map(|t| (t.name(), t.view())).collect();
        assert_eq!(
            names,
            [
                ("direct", View::Direct),
                ("indirect", View::Indirect),
                ("final", View::Final)
            ]
        );
    }

    #[test]
    fn the_cache_key_follows_the_scene_and_the_settings() {
        let scene = ssdo_scene::builtin::cornell_box();
        let rs = ssdo_reference::ReferenceSettings::default();
        let k = reference_key(&scene, &rs);
        assert_eq!(k, reference_key(&scene, &rs));
        let mut moved = scene.clone();
        moved.lights[0].position.x += 0.01;
        assert_ne!(k, reference_key(&moved, &rs));
        assert_ne!(
            k,
            reference_key(&scene, &ssdo_reference::ReferenceSettings { spp: 17, ..rs })
        );
    }
}
