//! Writing what the viewer shows back as a scene file (DESIGN.md section 4):
//! the current camera, environment, lights and every setting, with the
//! objects of the scene as they were given.
//!
//! Objects are only ever written faithfully: a scene file's `[[objects]]`
//! are copied through (relative paths re-anchored at the new file's folder),
//! a mesh file becomes one `mesh` object framed exactly as opening the mesh
//! frames it, plus its floor. Built-in scenes are generated in code and have
//! no file form, so they cannot be saved.

use std::path::{Component, Path, PathBuf};

use glam::Vec3;
use ssdo_render::Settings;
use ssdo_scene::{Camera, PointLight, SkyParams};
use toml::{Table, Value};

/// Where the scene on screen came from.
#[derive(Debug, Clone, PartialEq)]
pub enum SceneSource {
    Builtin(String),
    /// A `.toml` scene file (absolute path).
    File(PathBuf),
    /// A bare mesh file, framed under the default sky (absolute path).
    Mesh(PathBuf),
}

impl SceneSource {
    /// Where SCENE (as the command line or a dropped file names it) comes from.
    pub fn of(spec: &str) -> SceneSource {
        if ssdo_scene::builtin::NAMES.contains(&spec) {
            return SceneSource::Builtin(spec.to_string());
        }
        let path = absolute(Path::new(spec));
        let is_toml = path
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| e.eq_ignore_ascii_case("toml"));
        if is_toml {
            SceneSource::File(path)
        } else {
            SceneSource::Mesh(path)
        }
    }

    /// Why this scene cannot be saved, if it cannot.
    pub fn unsavable(&self) -> Option<String> {
        match self {
            SceneSource::Builtin(name) => Some(format!(
                "the built-in scene '{name}' is generated in code and cannot be saved as a file \
                 (open a .toml scene or a mesh to save one)"
            )),
            _ => None,
        }
    }
}

/// The environment as the viewer holds it: what the scene file can say.
#[derive(Debug, Clone, PartialEq)]
pub enum EnvChoice {
    Sky(SkyParams),
    Uniform(Vec3),
    /// A panorama or a folder of cube faces (absolute path).
    File(PathBuf),
}

/// Everything a saved scene holds besides its objects.
pub struct SaveInput<'a> {
    pub camera: Camera,
    pub environment: &'a EnvChoice,
    pub lights: &'a [PointLight],
    pub settings: &'a Settings,
    pub source: &'a SceneSource,
}

/// The scene file text for `input`, to be written at `target`.
pub fn scene_toml(input: &SaveInput<'_>, target: &Path) -> Result<String, String> {
    if let Some(why) = input.source.unsavable() {
        return Err(why);
    }
    let target_dir = absolute(target)
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default();
    let mut doc = Table::new();

    let c = &input.camera;
    let mut camera = Table::new();
    camera.insert("position".into(), vec3(c.position));
    camera.insert("look_at".into(), vec3(c.look_at));
    camera.insert("up".into(), vec3(c.up));
    camera.insert("fov_y_deg".into(), float(c.fov_y_deg));
    camera.insert("near".into(), float(c.near));
    doc.insert("camera".into(), Value::Table(camera));

    let mut env = Table::new();
    match input.environment {
        EnvChoice::Uniform(color) => {
            env.insert("uniform".into(), vec3(*color));
        }
        EnvChoice::File(path) => {
            env.insert("file".into(), path_value(path, &target_dir));
        }
        EnvChoice::Sky(p) => {
            let mut sky = Table::new();
            sky.insert("sun_elevation_deg".into(), float(p.sun_elevation_deg));
            sky.insert("sun_azimuth_deg".into(), float(p.sun_azimuth_deg));
            sky.insert("sun_strength".into(), float(p.sun_strength));
            env.insert("sky".into(), Value::Table(sky));
        }
    }
    env.insert(
        "intensity".into(),
        float(input.settings.environment_intensity),
    );
    doc.insert("environment".into(), Value::Table(env));

    let lights: Vec<Value> = input
        .lights
        .iter()
        .map(|l| {
            let mut t = Table::new();
            t.insert("type".into(), Value::String("point".into()));
            t.insert("position".into(), vec3(l.position));
            t.insert("color".into(), vec3(l.color));
            t.insert("intensity".into(), float(l.intensity));
            Value::Table(t)
        })
        .collect();
    if !lights.is_empty() {
        doc.insert("lights".into(), Value::Array(lights));
    }

    let objects = match input.source {
        SceneSource::File(path) => objects_of_scene_file(path, &target_dir)?,
        SceneSource::Mesh(path) => framed_mesh_objects(path, &target_dir)?,
        SceneSource::Builtin(_) => unreachable!("refused above"),
    };
    doc.insert("objects".into(), Value::Array(objects));
    doc.insert("ssdo".into(), Value::Table(settings_table(input.settings)));

    let source = match input.source {
        SceneSource::File(p) | SceneSource::Mesh(p) => p.display().to_string(),
        SceneSource::Builtin(n) => n.clone(),
    };
    let body = toml::to_string(&doc).map_err(|e| format!("cannot write the scene: {e}"))?;
    Ok(format!(
        "# Saved by ssdo view from {source}.\n# Paths are relative to this file.\n\n{body}"
    ))
}

/// The `[ssdo]` table: every setting by its `Settings::set` name.
pub fn settings_table(s: &Settings) -> Table {
    let mut t = Table::new();
    t.insert("method".into(), Value::String(s.method.name().into()));
    t.insert("samples".into(), Value::Integer(s.samples as i64));
    for (key, v) in [
        ("radius", s.radius),
        ("bias", s.bias),
        ("thickness", s.thickness),
        ("bounce", s.bounce),
        ("distance_clamp", s.distance_clamp),
        ("blur_depth", s.blur_depth),
        ("blur_normal", s.blur_normal),
        ("environment_intensity", s.environment_intensity),
        ("light_intensity", s.light_intensity),
        ("exposure", s.exposure),
    ] {
        t.insert(key.into(), float(v));
    }
    t.insert("blur".into(), Value::Boolean(s.blur));
    t.insert("indirect".into(), Value::Boolean(s.indirect));
    t
}

/// The original file's `[[objects]]`, unchanged but for relative paths,
/// which are re-anchored at `target_dir`.
fn objects_of_scene_file(path: &Path, target_dir: &Path) -> Result<Vec<Value>, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read {} again: {e}", path.display()))?;
    let doc: Table = toml::from_str(&text)
        .map_err(|e| format!("{}: {}", path.display(), e.message().replace('\n', " ")))?;
    let source_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let Some(Value::Array(objects)) = doc.get("objects") else {
        return Err(format!("{}: no [[objects]] to copy", path.display()));
    };
    let mut out = Vec::with_capacity(objects.len());
    for o in objects {
        let mut o = o.clone();
        if let Value::Table(t) = &mut o
            && let Some(Value::String(p)) = t.get("path")
        {
            let full = source_dir.join(p);
            t.insert("path".into(), path_value(&full, target_dir));
        }
        out.push(o);
    }
    Ok(out)
}

/// Size of the cube a bare mesh is scaled to fit, and its floor: as
/// `ssdo_scene::builtin::framed` frames a mesh file.
const FRAME_SIZE: f32 = 2.0;
const FLOOR_SIZE: f32 = 40.0;
const FLOOR_ALBEDO: f32 = 0.75;

/// A mesh file as scene-file objects: the mesh scaled and moved exactly as
/// opening it frames it (to fit a 2-unit cube standing on y = 0), and the
/// floor it stands on.
fn framed_mesh_objects(path: &Path, target_dir: &Path) -> Result<Vec<Value>, String> {
    let objects = ssdo_scene::loaders::load_mesh_file(path, &ssdo_scene::Material::default())
        .map_err(|e| e.to_string())?;
    let mut b = ssdo_scene::Aabb::empty();
    for o in &objects {
        b = b.union(&o.mesh.bounds());
    }
    let scale = FRAME_SIZE / b.size().max_element().max(1e-20);
    let offset = Vec3::new(-b.center().x, -b.min.y, -b.center().z);
    let mut mesh = Table::new();
    mesh.insert("shape".into(), Value::String("mesh".into()));
    mesh.insert("path".into(), path_value(path, target_dir));
    mesh.insert("scale".into(), float(scale));
    mesh.insert("translate".into(), vec3(offset * scale));
    let mut floor = Table::new();
    floor.insert("shape".into(), Value::String("plane".into()));
    floor.insert("name".into(), Value::String("floor".into()));
    floor.insert(
        "size".into(),
        Value::Array(vec![float(FLOOR_SIZE), float(FLOOR_SIZE)]),
    );
    floor.insert("albedo".into(), vec3(Vec3::splat(FLOOR_ALBEDO)));
    Ok(vec![Value::Table(mesh), Value::Table(floor)])
}

/// An f32 as the TOML float that prints as the same shortest decimal, so
/// 0.005 is written as 0.005 and reads back as the same f32.
fn float(v: f32) -> Value {
    Value::Float(v.to_string().parse::<f64>().unwrap_or(v as f64))
}

fn vec3(v: Vec3) -> Value {
    Value::Array(vec![float(v.x), float(v.y), float(v.z)])
}

/// `path` written relative to `dir` where it can be, absolute otherwise.
fn path_value(path: &Path, dir: &Path) -> Value {
    let full = absolute(path);
    let p = relative_to(&full, dir).unwrap_or(full);
    Value::String(p.to_string_lossy().replace('\\', "/"))
}

/// An absolute, normalised form of `p` (resolving links where it exists).
pub fn absolute(p: &Path) -> PathBuf {
    if let Ok(c) = std::fs::canonicalize(p) {
        return c;
    }
    let abs = std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    // Resolve the folder when only the file is missing.
    match (abs.parent(), abs.file_name()) {
        (Some(dir), Some(name)) => std::fs::canonicalize(dir)
            .map(|d| d.join(name))
            .unwrap_or(abs),
        _ => abs,
    }
}

/// `path` relative to the folder `dir`, both absolute; `None` when they
/// share no root (another drive).
pub fn relative_to(path: &Path, dir: &Path) -> Option<PathBuf> {
    let p: Vec<Component> = path.components().collect();
    let d: Vec<Component> = dir.components().collect();
    if p.first() != d.first() {
        return None;
    }
    let common = p.iter().zip(&d).take_while(|(a, b)| a == b).count();
    let mut out = PathBuf::new();
    for _ in common..d.len() {
        out.push("..");
    }
    for c in &p[common..] {
        out.push(c.as_os_str());
    }
    if out.as_os_str().is_empty() {
        out.push(".");
    }
    Some(out)
}
