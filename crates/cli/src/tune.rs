//! `ssdo tune` (hidden): the search that chose the defaults of `bias`,
//! `thickness`, `bounce`, `distance_clamp` and `radius`, and checks those
//! of the estimator's form, `steps`, `bounce_estimator` and `bounce_refine`; repeatable
//! (docs/quality.md records its runs).
//!
//! The objective is the mean over the scenes of the FLIP error of SSDO's
//! ambient light (`direct` + `indirect`) against the reference's, on the
//! pixels that hold geometry in both. Point lights are left out on purpose:
//! the rasteriser has no shadows and no parameter changes that.
//!
//! Three stages, each a coordinate search: one parameter at a time, every
//! candidate value is tried with the others held. A value replaces the one
//! held only if it lowers the objective by more than `--margin` (a fraction
//! of it) and raises no scene's error by more than that fraction: better
//! across the scenes, not a trade of one scene for another. Of such values
//! the lowest objective wins; with none, the held value stays.
//! 1. `near`: against the reference with near visibility at the starting
//!    radius (only hits within r: what screen space can see; the defaults
//!    unless `--set radius=...`), steps, bounce estimator, bounce refine, bias,
//!    thickness, bounce and distance clamp, for `--rounds` rounds or until
//!    a round changes nothing. This isolates the screen-space approximation.
//! 2. `full`: against the reference with full visibility (any hit, what a
//!    path tracer shows), the radius. A near reference cannot choose r,
//!    since it changes with r. The stage-1 lengths are fractions of r, so
//!    they carry over.
//! 3. `near-r`: if the radius changed, one more round of stage 1 against
//!    near visibility at the new radius, to check that its winners still
//!    hold there.
//!
//! Before stage 1 the objective at the starting values is also measured
//! against references with another seed: the difference is how much of a
//! change reference noise alone makes, which the margin should exceed.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use clap::Args;
use serde::Serialize;
use ssdo_reference::{ReferenceImage, Visibility};
use ssdo_render::settings::param;
use ssdo_render::settings::table::Value;
use ssdo_render::{Gpu, Headless, Method, Settings, View};
use ssdo_scene::Scene;

use crate::args::{self, SceneArgs};
use crate::compare::{self, measure};
use crate::output;
use crate::reference;

#[derive(Args, Debug)]
pub struct TuneArgs {
    /// Scenes to tune over (files or built-in names).
    #[arg(default_values_t = [
        "default".to_string(),
        "cornell".to_string(),
        "assets/scenes/dragon.toml".to_string(),
    ])]
    pub scenes: Vec<String>,
    /// Image width in pixels.
    #[arg(long, default_value_t = 256)]
    pub width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = 192)]
    pub height: u32,
    /// Reference samples per pixel.
    #[arg(long, default_value_t = 1024)]
    pub spp: u32,
    /// Rounds of the stage-1 coordinate search (it stops early when a round
    /// changes nothing).
    #[arg(long, default_value_t = 3)]
    pub rounds: u32,
    /// A value is taken only if it lowers the objective by more than this
    /// fraction and raises no scene's error by more.
    #[arg(long, default_value_t = 0.01)]
    pub margin: f32,
    /// Folder of cached references (as for compare).
    #[arg(long)]
    pub cache_dir: Option<PathBuf>,
    /// Where to write every evaluation as JSON.
    #[arg(long, default_value = "tune.json")]
    pub json: PathBuf,
    /// Where to write the tables of the search as Markdown.
    #[arg(long)]
    pub markdown: Option<PathBuf>,
    /// Start from these values instead of the defaults, e.g. --set
    /// radius=0.5 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub start: Vec<String>,
    /// The method whose error the search lowers: `ssdo` or `vb` (the
    /// methods with a bounce; both read the tuned settings).
    #[arg(long, default_value = "ssdo")]
    pub method: String,
}

/// The `--method` of tune: one with a bounce.
fn tuned_method(name: &str) -> Result<Method> {
    let m: Method = name.parse().map_err(anyhow::Error::msg)?;
    if !m.has_bounce() {
        bail!("tune --method {m}: only ssdo and vb have every tuned parameter");
    }
    Ok(m)
}

/// The parameters stages 1 and 3 move, with their candidates: the
/// estimator's form first (`steps`, `bounce_estimator`, `bounce_refine`), then the lengths
/// and the strength it is used with.
const CANDIDATES: [(&str, &[Value]); 7] = [
    (
        "steps",
        &[
            Value::Whole(1),
            Value::Whole(2),
            Value::Whole(4),
            Value::Whole(8),
        ],
    ),
    (
        "bounce_estimator",
        &[Value::Name("patch"), Value::Name("gather")],
    ),
    (
        "bounce_refine",
        &[
            Value::Whole(0),
            Value::Whole(1),
            Value::Whole(2),
            Value::Whole(3),
            Value::Whole(4),
        ],
    ),
    ("bias", &floats::<6>([0.0, 0.0025, 0.005, 0.01, 0.02, 0.04])),
    ("thickness", &floats::<6>([0.25, 0.5, 1.0, 2.0, 4.0, 8.0])),
    (
        "bounce",
        &floats::<8>([0.5, 0.75, 1.0, 1.25, 1.5, 2.0, 3.0, 4.0]),
    ),
    (
        "distance_clamp",
        &floats::<6>([0.05, 0.1, 0.2, 0.3, 0.5, 1.0]),
    ),
];
const RADII: (&str, &[Value]) = (
    "radius",
    &floats::<7>([0.25, 0.35, 0.5, 0.7, 1.0, 1.4, 2.0]),
);

/// Float candidates as table values.
const fn floats<const N: usize>(v: [f32; N]) -> [Value; N] {
    let mut out = [Value::Float(0.0); N];
    let mut i = 0;
    while i < N {
        out[i] = Value::Float(v[i]);
        i += 1;
    }
    out
}

/// The settings the search moves, by their keys in the parameter table
/// (`ssdo_render::settings`).
const TUNED: [&str; 8] = [
    "bias",
    "thickness",
    "bounce",
    "distance_clamp",
    "radius",
    "steps",
    "bounce_estimator",
    "bounce_refine",
];

/// Values of the [`TUNED`] settings, in that order.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Params([Value; TUNED.len()]);

/// Where `key` sits in [`Params`], or an error naming the tuned keys.
fn slot(key: &str) -> Result<usize> {
    TUNED.iter().position(|k| *k == key).ok_or_else(|| {
        anyhow::anyhow!(
            "'{key}' is not a tuned parameter (tuned: {})",
            TUNED.join(", ")
        )
    })
}

impl Params {
    /// The tuned settings of `s`, read through the parameter table.
    fn of(s: &Settings) -> Result<Params> {
        let mut values = [Value::Float(0.0); TUNED.len()];
        for (v, key) in values.iter_mut().zip(TUNED) {
            *v = s
                .value(key)
                .ok_or_else(|| anyhow::anyhow!("tuned parameter {key}: not in the table"))?;
        }
        Ok(Params(values))
    }

    fn get(&self, key: &str) -> Result<Value> {
        Ok(self.0[slot(key)?])
    }

    /// A float setting's value (the radius), or an error for another kind.
    fn float(&self, key: &str) -> Result<f32> {
        match self.get(key)? {
            Value::Float(x) => Ok(x),
            other => bail!("tuned parameter {key}: not a float ({other:?})"),
        }
    }

    /// These values with `key` at `v`, checked against the table's kind
    /// and range.
    fn with(mut self, key: &str, v: Value) -> Result<Params> {
        let v = param(key)
            .and_then(|p| p.check(v))
            .map_err(anyhow::Error::msg)?;
        self.0[slot(key)?] = v;
        Ok(self)
    }

    /// `s` with these values and its method if that is `vb`, else SSDO.
    fn apply(&self, s: &Settings) -> Result<Settings> {
        let method = if s.method == Method::Vb {
            Method::Vb
        } else {
            Method::Ssdo
        };
        let mut out = Settings { method, ..*s };
        for (key, v) in TUNED.iter().zip(self.0) {
            out.set_value(key, v).map_err(anyhow::Error::msg)?;
        }
        Ok(out)
    }
}

/// Every key the search moves is a tuned setting and every candidate a
/// valid value of it: checked before any reference is rendered.
fn check_candidates() -> Result<()> {
    let defaults = Params::of(&Settings::default())?;
    for (key, values) in CANDIDATES.iter().chain([&RADII]) {
        for &v in values.iter() {
            defaults.with(key, v).context("tune candidates")?;
        }
    }
    Ok(())
}

/// `key value` pairs, as the search's log prints them.
impl std::fmt::Display for Params {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for (i, (key, v)) in TUNED.iter().zip(self.0).enumerate() {
            let sep = if i == 0 { "" } else { " " };
            write!(f, "{sep}{key} {v}")?;
        }
        Ok(())
    }
}

/// A table value in JSON: numbers as numbers, names as strings.
fn value_json<S: serde::Serializer>(v: &Value, serializer: S) -> Result<S::Ok, S::Error> {
    match *v {
        Value::Float(x) => serializer.serialize_f32(x),
        Value::Whole(n) => serializer.serialize_u32(n),
        Value::Bool(b) => serializer.serialize_bool(b),
        Value::Name(n) => serializer.serialize_str(n),
    }
}

/// A table value as an object's entry, through [`value_json`].
struct JsonValue(Value);

impl Serialize for JsonValue {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        value_json(&self.0, serializer)
    }
}

/// An object of key: value, as tune.json has always held them.
impl Serialize for Params {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = serializer.serialize_map(Some(TUNED.len()))?;
        for (key, v) in TUNED.iter().zip(self.0) {
            map.serialize_entry(key, &JsonValue(v))?;
        }
        map.end()
    }
}

#[derive(Debug, Clone, Serialize)]
struct SceneScore {
    scene: String,
    flip_ambient: f32,
    rel_mae_ambient: f32,
    flip_final: f32,
}

#[derive(Debug, Clone, Serialize)]
struct Evaluation {
    stage: String,
    params: Params,
    /// Mean over the scenes of FLIP(direct + indirect): the objective.
    objective: f32,
    rel_mae_ambient: f32,
    flip_final: f32,
    scenes: Vec<SceneScore>,
}

/// One parameter's sweep: every value tried, which one was held, which
/// one won.
#[derive(Debug, Clone, Serialize)]
struct Sweep {
    stage: String,
    key: String,
    #[serde(serialize_with = "value_json")]
    held: Value,
    #[serde(serialize_with = "value_json")]
    taken: Value,
    tried: Vec<Evaluation>,
}

/// One scene, its renderer and the reference of the current stage.
struct Case {
    scene: Scene,
    base: Settings,
    frame: Headless,
    gpu_geometry: Vec<bool>,
    reference: Option<ReferenceImage>,
    /// The reference has near visibility: no occluder or sender lies beyond
    /// r, so the parts that see beyond r are off
    /// (`Settings::screen_space_only`), whatever is tuned.
    near: bool,
    mask: Vec<bool>,
    ambient: Vec<[f32; 3]>,
}

impl Case {
    fn new(gpu: &Gpu, scene: Scene, base: Settings, w: u32, h: u32) -> Result<Case> {
        let mut frame = Headless::new(gpu, &scene, &base, w, h)?;
        let gpu_geometry = measure::gpu_geometry(&mut frame, gpu, &scene.camera);
        Ok(Case {
            scene,
            base,
            frame,
            gpu_geometry,
            reference: None,
            near: false,
            mask: vec![],
            ambient: vec![],
        })
    }

    fn set_reference(&mut self, reference: ReferenceImage) {
        self.ambient = measure::add(&reference.direct, &reference.indirect);
        self.mask = measure::mask(&self.gpu_geometry, &reference.geometry);
        self.reference = Some(reference);
    }

    fn score(&mut self, gpu: &Gpu, p: &Params) -> Result<SceneScore> {
        let mut s = p.apply(&self.base)?;
        if self.near {
            s = s.screen_space_only();
        }
        self.frame.renderer.set_settings(gpu, &s);
        let cam = self.scene.camera;
        let mut term = |view| measure::render_rgb(&mut self.frame, gpu, &cam, view);
        let direct = term(View::Direct);
        let indirect = term(View::Indirect);
        let final_ = term(View::Final);
        let ambient = measure::add(&direct, &indirect);
        let r = self.reference.as_ref().expect("a reference is set");
        let (w, h) = (r.width, r.height);
        let a = compare::metrics(&self.ambient, &ambient, &self.mask, w, h, s.exposure);
        let f = compare::metrics(&r.final_, &final_, &self.mask, w, h, s.exposure);
        Ok(SceneScore {
            scene: self.scene.name.clone(),
            flip_ambient: a.flip_mean,
            rel_mae_ambient: a.rel_mae,
            flip_final: f.flip_mean,
        })
    }
}

struct Search<'a> {
    gpu: &'a Gpu,
    cases: Vec<Case>,
    margin: f32,
    evaluations: Vec<Evaluation>,
    sweeps: Vec<Sweep>,
}

impl Search<'_> {
    fn evaluate(&mut self, stage: &str, p: Params) -> Result<Evaluation> {
        let gpu = self.gpu;
        let scenes = self
            .cases
            .iter_mut()
            .map(|c| c.score(gpu, &p))
            .collect::<Result<Vec<SceneScore>>>()?;
        let mean =
            |f: fn(&SceneScore) -> f32| scenes.iter().map(f).sum::<f32>() / scenes.len() as f32;
        let e = Evaluation {
            stage: stage.to_string(),
            params: p,
            objective: mean(|s| s.flip_ambient),
            rel_mae_ambient: mean(|s| s.rel_mae_ambient),
            flip_final: mean(|s| s.flip_final),
            scenes,
        };
        let per_scene: Vec<String> = e
            .scenes
            .iter()
            .map(|s| format!("{} {:.4}", s.scene, s.flip_ambient))
            .collect();
        println!(
            "{stage:<6} {p} | FLIP {:.4} relMAE {:.4} final {:.4} | {}",
            e.objective,
            e.rel_mae_ambient,
            e.flip_final,
            per_scene.join(", ")
        );
        self.evaluations.push(e.clone());
        Ok(e)
    }

    /// Sweeps one parameter from `held`; returns the parameters after it.
    fn sweep(&mut self, stage: &str, held: Params, key: &str, values: &[Value]) -> Result<Params> {
        let mut tried = Vec::new();
        for &v in values {
            tried.push(self.evaluate(stage, held.with(key, v)?)?);
        }
        let current = held.get(key)?;
        let i = slot(key)?;
        let held_eval = match tried.iter().find(|e| e.params.0[i] == current) {
            Some(e) => e.clone(),
            None => self.evaluate(stage, held)?,
        };
        // Better by more than the margin on the mean, and worse by no more
        // than the margin on any one scene.
        let m = self.margin;
        let taken = tried
            .iter()
            .filter(|e| {
                e.objective < held_eval.objective * (1.0 - m)
                    && e.scenes
                        .iter()
                        .zip(&held_eval.scenes)
                        .all(|(x, h)| x.flip_ambient <= h.flip_ambient * (1.0 + m))
            })
            .min_by(|a, b| a.objective.total_cmp(&b.objective))
            .map_or(current, |e| e.params.0[i]);
        println!("{stage}: {key} held {current}, taken {taken}");
        self.sweeps.push(Sweep {
            stage: stage.to_string(),
            key: key.to_string(),
            held: current,
            taken,
            tried,
        });
        held.with(key, taken)
    }

    fn rounds(&mut self, stage: &str, start: Params, rounds: u32) -> Result<Params> {
        let mut p = start;
        for round in 0..rounds {
            let before = p;
            for (key, values) in CANDIDATES {
                p = self.sweep(stage, p, key, values)?;
            }
            println!("{stage} round {}: {p}", round + 1);
            if p == before {
                break;
            }
        }
        Ok(p)
    }

    fn set_references(
        &mut self,
        cache_dir: &std::path::Path,
        a: &TuneArgs,
        visibility: Visibility,
        radius: f32,
        seed: u64,
    ) -> Result<()> {
        // With full visibility `reference_settings` leaves the radius out:
        // one cache entry for every radius.
        for c in self.cases.iter_mut() {
            let s = Settings { radius, ..c.base };
            let rs = reference::reference_settings(&s, a.width, a.height, a.spp, visibility, seed);
            let r = compare::cached_reference(&c.scene, &rs, cache_dir)?;
            c.set_reference(r);
            c.near = visibility == Visibility::Near;
        }
        Ok(())
    }
}

fn scene_header(e: &Evaluation) -> (String, String) {
    let names: Vec<&str> = e.scenes.iter().map(|s| s.scene.as_str()).collect();
    (
        names.join(" | "),
        names.iter().map(|_| "---:").collect::<Vec<_>>().join("|"),
    )
}

fn markdown(sweeps: &[Sweep], noise: &[(String, f32)]) -> Result<String> {
    let mut md = String::new();
    let _ = writeln!(
        md,
        "Objective: mean over the scenes of FLIP(direct + indirect). Noise: the objective at the starting values against references of another seed differs by {}.\n",
        noise
            .iter()
            .map(|(k, v)| format!("{v:.1e} ({k})"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    for s in sweeps {
        let (names, align) = scene_header(&s.tried[0]);
        let _ = writeln!(
            md,
            "**{} `{}`** (held {}, taken {})\n\n| {} | mean FLIP | rel MAE | FLIP final | {names} |\n|---:|---:|---:|---:|{align}|",
            s.stage, s.key, s.held, s.taken, s.key
        );
        for e in &s.tried {
            let v = e.params.get(&s.key)?;
            let mark = if v == s.taken { " **←**" } else { "" };
            let per: Vec<String> = e
                .scenes
                .iter()
                .map(|x| format!("{:.4}", x.flip_ambient))
                .collect();
            let _ = writeln!(
                md,
                "| {v}{mark} | {:.4} | {:.4} | {:.4} | {} |",
                e.objective,
                e.rel_mae_ambient,
                e.flip_final,
                per.join(" | ")
            );
        }
        md.push('\n');
    }
    Ok(md)
}

pub fn run(a: TuneArgs) -> Result<()> {
    let start = Instant::now();
    check_candidates()?;
    let method = tuned_method(&a.method)?;
    let gpu = Gpu::headless()?;
    ssdo_render::check_size(&gpu.device, a.width, a.height)?;
    let cache_dir = a
        .cache_dir
        .clone()
        .unwrap_or_else(compare::default_cache_dir);
    let defaults = Settings::default();
    let mut cases = Vec::new();
    for name in &a.scenes {
        let scene = args::load_scene(&SceneArgs {
            scene: name.clone(),
            env: None,
        })
        .with_context(|| {
            format!("scene '{name}' (the dragon scene needs scripts/fetch-assets.sh first)")
        })?;
        scene.require_objects("tune").map_err(anyhow::Error::msg)?;
        let base = Settings {
            method,
            ..Settings::for_scene(&scene).map_err(anyhow::Error::msg)?
        };
        if Params::of(&base)? != Params::of(&defaults)? {
            bail!("scene '{name}' sets tuned parameters itself; tune on scenes that do not");
        }
        cases.push(Case::new(&gpu, scene, base, a.width, a.height)?);
    }
    let mut search = Search {
        gpu: &gpu,
        cases,
        margin: a.margin,
        evaluations: vec![],
        sweeps: vec![],
    };
    let mut start_settings = defaults;
    for pair in &a.start {
        start_settings
            .set_pair(pair)
            .map_err(anyhow::Error::msg)
            .context("--set")?;
    }
    let start_params = Params::of(&start_settings)?;
    let r0 = start_params.float("radius")?;

    // Reference noise: the starting values against a second seed.
    let mut noise = Vec::new();
    for visibility in [Visibility::Near, Visibility::Full] {
        search.set_references(&cache_dir, &a, visibility, r0, 2)?;
        let other = search.evaluate("seed-2", start_params)?.objective;
        search.set_references(&cache_dir, &a, visibility, r0, 1)?;
        let this = search.evaluate("seed-1", start_params)?.objective;
        noise.push((visibility.to_string(), (other - this).abs()));
    }

    // Stage 1.
    search.set_references(&cache_dir, &a, Visibility::Near, r0, 1)?;
    let near = search.rounds("near", start_params, a.rounds)?;

    // Stage 2.
    search.set_references(&cache_dir, &a, Visibility::Full, r0, 1)?;
    let full = search.sweep("full", near, RADII.0, RADII.1)?;

    // Stage 3.
    let radius = full.float("radius")?;
    let winner = if radius != near.float("radius")? {
        search.set_references(&cache_dir, &a, Visibility::Near, radius, 1)?;
        search.rounds("near-r", full, 1)?
    } else {
        full
    };

    #[derive(Serialize)]
    struct Out<'a> {
        scenes: &'a [String],
        size: [u32; 2],
        spp: u32,
        margin: f32,
        reference_noise: &'a [(String, f32)],
        start: Params,
        winner: Params,
        sweeps: &'a [Sweep],
        evaluations: &'a [Evaluation],
    }
    let out = Out {
        scenes: &a.scenes,
        size: [a.width, a.height],
        spp: a.spp,
        margin: a.margin,
        reference_noise: &noise,
        start: start_params,
        winner,
        sweeps: &search.sweeps,
        evaluations: &search.evaluations,
    };
    let json = serde_json::to_string_pretty(&out)?;
    output::write_atomically(&a.json, |tmp| Ok(std::fs::write(tmp, json.as_bytes())?))?;
    if let Some(path) = &a.markdown {
        let md = markdown(&search.sweeps, &noise)?;
        output::write_atomically(path, |tmp| Ok(std::fs::write(tmp, md.as_bytes())?))?;
    }
    println!("start:  {start_params}\nwinner: {winner}");
    eprintln!(
        "{} evaluations, wrote {} in {:.1} s",
        search.evaluations.len(),
        a.json.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use ssdo_render::settings::table::Kind;

    #[test]
    fn the_tuned_keys_are_settings_of_the_table_and_the_candidates_valid() {
        for key in TUNED {
            let p = param(key).unwrap_or_else(|e| panic!("{e}"));
            assert_ne!(p.kind, Kind::Bool, "{key}");
        }
        for (key, values) in CANDIDATES.iter().chain([&RADII]) {
            slot(key).unwrap();
            assert!(values.len() >= 2, "{key}: one candidate is no search");
        }
        check_candidates().unwrap();
    }

    #[test]
    fn params_read_and_write_the_settings_by_key() {
        let d = Settings::default();
        let p = Params::of(&d).unwrap();
        assert_eq!(p.get("bias").unwrap(), Value::Float(d.bias));
        assert_eq!(p.float("radius").unwrap(), d.radius);
        assert_eq!(p.get("steps").unwrap(), Value::Whole(d.steps));
        let q = p
            .with("thickness", Value::Float(2.0))
            .unwrap()
            .with("radius", Value::Float(0.25))
            .unwrap()
            .with("steps", Value::Whole(2))
            .unwrap()
            .with("bounce_estimator", Value::Name("patch"))
            .unwrap();
        let s = q
            .apply(&Settings {
                method: Method::Ssao,
                samples: 8,
                ..d
            })
            .unwrap();
        assert_eq!((s.thickness, s.radius, s.bias), (2.0, 0.25, d.bias));
        assert_eq!(s.steps, 2);
        assert_eq!(s.get("bounce_estimator").as_deref(), Some("patch"));
        assert_eq!((s.method, s.samples), (Method::Ssdo, 8));
        let vb = p
            .apply(&Settings {
                method: Method::Vb,
                ..d
            })
            .unwrap();
        assert_eq!(vb.method, Method::Vb);
        assert!(tuned_method("ssao").is_err() && tuned_method("vb").is_ok());
        assert_eq!(Params::of(&s).unwrap(), q);
        assert_eq!(
            serde_json::to_value(q).unwrap(),
            serde_json::json!({
                "bias": d.bias, "thickness": 2.0, "bounce": d.bounce,
                "distance_clamp": d.distance_clamp, "radius": 0.25,
                "steps": 2, "bounce_estimator": "patch",
                "bounce_refine": d.bounce_refine,
            })
        );
    }

    #[test]
    fn an_unknown_key_or_an_invalid_value_is_an_error() {
        let p = Params::of(&Settings::default()).unwrap();
        for key in ["radiuss", "samples", "blur_depth", ""] {
            let e = p.get(key).unwrap_err().to_string();
            assert!(e.contains("not a tuned parameter"), "{e}");
            assert!(p.with(key, Value::Float(0.5)).is_err(), "{key}");
        }
        let e = p
            .with("thickness", Value::Float(0.0))
            .unwrap_err()
            .to_string();
        assert!(e.contains("thickness") && e.contains("(0, 100]"), "{e}");
        assert!(p.with("bias", Value::Float(f32::NAN)).is_err());
        assert!(p.with("radius", Value::Float(-1.0)).is_err());
        assert!(p.with("steps", Value::Whole(9)).is_err());
        assert!(p.with("steps", Value::Float(2.0)).is_err());
        assert!(p.with("bounce_estimator", Value::Name("both")).is_err());
        assert!(p.float("steps").is_err());
    }
}
