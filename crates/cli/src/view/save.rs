//! Writing what the viewer shows back as a scene file (docs/design.md
//! section 4): the current camera, environment and lights, every setting
//! that differs from its default, and the objects of the scene as they were
//! given.
//!
//! Objects are only ever written faithfully: a scene file's `[[objects]]`
//! are copied through (relative paths re-anchored at the new file's folder),
//! a mesh file becomes one `mesh` object framed exactly as opening the mesh
//! frames it, plus its floor, and the built-in scenes (boxes, planes and a
//! sphere) are written as those primitives. Before a file replaces anything,
//! [`same_objects`] checks that it loads back to the objects on screen.

use std::path::{Component, Path, PathBuf};

use glam::Vec3;
use ssdo_render::Settings;
use ssdo_render::settings::PARAMS;
use ssdo_render::settings::table::Value as ParamValue;
use ssdo_scene::{Camera, DirectionalLight, PointLight, SkyParams};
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
            SceneSource::Builtin(name) if builtin_objects(name).is_none() => Some(format!(
                "the built-in scene '{name}' has no scene-file form and cannot be saved \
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
    pub directional_lights: &'a [DirectionalLight],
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
            t.insert("radius".into(), float(l.radius));
            t.insert("shadows".into(), Value::Boolean(l.shadows));
            Value::Table(t)
        })
        .chain(input.directional_lights.iter().map(|l| {
            let mut t = Table::new();
            t.insert("type".into(), Value::String("directional".into()));
            t.insert("direction".into(), vec3(l.direction));
            t.insert("color".into(), vec3(l.color));
            t.insert("intensity".into(), float(l.intensity));
            t.insert("angle_deg".into(), float(l.angle_deg));
            t.insert("shadows".into(), Value::Boolean(l.shadows));
            Value::Table(t)
        }))
        .collect();
    if !lights.is_empty() {
        doc.insert("lights".into(), Value::Array(lights));
    }

    let objects = match input.source {
        SceneSource::File(path) => objects_of_scene_file(path, &target_dir)?,
        SceneSource::Mesh(path) => framed_mesh_objects(path, &target_dir)?,
        SceneSource::Builtin(name) => builtin_objects(name).expect("refused above"),
    };
    doc.insert("objects".into(), Value::Array(objects));
    let ssdo = settings_table(input.settings)?;
    if !ssdo.is_empty() {
        doc.insert("ssdo".into(), Value::Table(ssdo));
    }

    let source = match input.source {
        SceneSource::File(p) | SceneSource::Mesh(p) => p.display().to_string(),
        SceneSource::Builtin(n) => n.clone(),
    };
    let body = toml::to_string(&doc).map_err(|e| format!("cannot write the scene: {e}"))?;
    Ok(format!(
        "# Saved by ssdo view from {source}.\n# Paths are relative to this file.\n\n{body}"
    ))
}

/// The `[ssdo]` table: every setting that differs from its default, by its
/// key in the parameter table, as the TOML value of its kind. The
/// environment intensity is left out: it is written as `[environment]
/// intensity`, where `Settings::for_scene` starts it from.
pub fn settings_table(s: &Settings) -> Result<Table, String> {
    let mut t = Table::new();
    for p in PARAMS {
        let value = (p.get)(s);
        if p.key == "environment_intensity" || value == p.default_value() {
            continue;
        }
        let text = s
            .get(p.key)
            .ok_or_else(|| format!("no setting '{}'", p.key))?;
        let toml_value = match value {
            // The shortest decimal of the f32, so it reads back bit for bit.
            ParamValue::Float(_) => Value::Float(
                text.parse::<f64>()
                    .map_err(|_| format!("{} = {text}: not a number", p.key))?,
            ),
            ParamValue::Whole(n) => Value::Integer(n.into()),
            ParamValue::Bool(b) => Value::Boolean(b),
            ParamValue::Name(_) => Value::String(text),
        };
        t.insert(p.key.into(), toml_value);
    }
    Ok(t)
}

/// The original file's `[[objects]]`, unchanged but for relative paths,
/// which are re-anchored at `target_dir`.
fn objects_of_scene_file(path: &Path, target_dir: &Path) -> Result<Vec<Value>, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read {} again: {e}", path.display()))?;
    let doc: Table = toml::from_str(&text)
        .map_err(|e| format!("{}: {}", path.display(), e.message().replace('\n', " ")))?;
    let source_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    // A scene of only an environment has no `[[objects]]`: nothing to copy.
    let empty = Vec::new();
    let objects = match doc.get("objects") {
        None => &empty,
        Some(Value::Array(objects)) => objects,
        Some(_) => {
            return Err(format!(
                "{}: `objects` is not an array of tables",
                path.display()
            ));
        }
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

/// What a primitive of a built-in scene is.
enum Shape {
    Plane(f32, f32),
    Box(Vec3),
    Sphere(f32, u32),
}

/// One object of a built-in scene: shape, albedo, then a turn about Y
/// (radians) and a translation, as `ssdo_scene::builtin` builds it.
struct Primitive {
    name: &'static str,
    shape: Shape,
    albedo: Vec3,
    rotate_y: f32,
    translate: Vec3,
}

fn primitive(
    name: &'static str,
    shape: Shape,
    albedo: Vec3,
    rotate_y: f32,
    translate: [f32; 3],
) -> Primitive {
    Primitive {
        name,
        shape,
        albedo,
        rotate_y,
        translate: Vec3::from(translate),
    }
}

/// The objects of a built-in scene as scene-file primitives; `None` for a
/// name without a file form. [`same_objects`] guards against drift from
/// `ssdo_scene::builtin` whenever a scene is saved.
pub fn builtin_objects(name: &str) -> Option<Vec<Value>> {
    use Shape::{Box, Plane, Sphere};
    let list = match name {
        "default" => {
            let white = Vec3::new(0.75, 0.75, 0.72);
            let red = Vec3::new(0.80, 0.12, 0.08);
            let green = Vec3::new(0.12, 0.65, 0.15);
            let blue = Vec3::new(0.20, 0.30, 0.75);
            let b = |x, y, z| Box(Vec3::new(x, y, z));
            vec![
                primitive("floor", Plane(14.0, 14.0), white, 0.0, [0.0; 3]),
                primitive("back wall", b(7.0, 3.0, 0.2), white, 0.0, [0.0, 1.5, -2.6]),
                primitive("red wall", b(0.2, 3.0, 5.0), red, 0.0, [-3.2, 1.5, -0.2]),
                primitive(
                    "green block",
                    b(0.9, 1.6, 0.9),
                    green,
                    0.35,
                    [1.9, 0.8, -1.6],
                ),
                primitive("box", b(0.9, 0.9, 0.9), white, -0.3, [-1.9, 0.45, -1.7]),
                primitive("sphere", Sphere(0.55, 64), blue, 0.0, [-0.4, 0.55, 0.2]),
                primitive("step 1", b(1.2, 0.3, 0.9), white, 0.0, [0.9, 0.15, 0.9]),
                primitive("step 2", b(0.8, 0.3, 0.9), white, 0.0, [1.1, 0.45, 0.9]),
                primitive("step 3", b(0.4, 0.3, 0.9), white, 0.0, [1.3, 0.75, 0.9]),
            ]
        }
        "cornell" => {
            let white = Vec3::splat(0.73);
            let red = Vec3::new(0.63, 0.065, 0.05);
            let green = Vec3::new(0.14, 0.45, 0.091);
            let t = 0.1;
            let b = |x, y, z| Box(Vec3::new(x, y, z));
            vec![
                primitive(
                    "floor",
                    b(2.0 + 2.0 * t, t, 2.0),
                    white,
                    0.0,
                    [0.0, -t / 2.0, 0.0],
                ),
                primitive(
                    "ceiling",
                    b(2.0 + 2.0 * t, t, 2.0),
                    white,
                    0.0,
                    [0.0, 2.0 + t / 2.0, 0.0],
                ),
                primitive(
                    "back",
                    b(2.0 + 2.0 * t, 2.0 + 2.0 * t, t),
                    white,
                    0.0,
                    [0.0, 1.0, -1.0 - t / 2.0],
                ),
                primitive("left", b(t, 2.0, 2.0), red, 0.0, [-1.0 - t / 2.0, 1.0, 0.0]),
                primitive(
                    "right",
                    b(t, 2.0, 2.0),
                    green,
                    0.0,
                    [1.0 + t / 2.0, 1.0, 0.0],
                ),
                primitive(
                    "tall box",
                    b(0.6, 1.2, 0.6),
                    white,
                    0.3,
                    [-0.35, 0.6, -0.35],
                ),
                primitive("short box", b(0.6, 0.6, 0.6), white, -0.3, [0.35, 0.3, 0.3]),
            ]
        }
        _ => return None,
    };
    Some(
        list.into_iter()
            .map(|p| {
                let mut t = Table::new();
                t.insert("name".into(), Value::String(p.name.into()));
                match p.shape {
                    Shape::Plane(w, d) => {
                        t.insert("shape".into(), Value::String("plane".into()));
                        t.insert("size".into(), Value::Array(vec![float(w), float(d)]));
                    }
                    Shape::Box(size) => {
                        t.insert("shape".into(), Value::String("box".into()));
                        t.insert("size".into(), vec3(size));
                    }
                    Shape::Sphere(r, segments) => {
                        t.insert("shape".into(), Value::String("sphere".into()));
                        t.insert("radius".into(), float(r));
                        t.insert("segments".into(), Value::Integer(segments as i64));
                    }
                }
                t.insert("albedo".into(), vec3(p.albedo));
                if p.rotate_y != 0.0 {
                    t.insert(
                        "rotate_deg".into(),
                        vec3(Vec3::new(0.0, p.rotate_y.to_degrees(), 0.0)),
                    );
                }
                if p.translate != Vec3::ZERO {
                    t.insert("translate".into(), vec3(p.translate));
                }
                Value::Table(t)
            })
            .collect(),
    )
}

/// Whether `saved` (a written file loaded back) holds the same objects as
/// `shown`, in order: materials, triangles (degenerate ones aside) and
/// bounds within `tolerance` world units. Names are not compared: a scene
/// file names the parts of a mesh file its own way.
pub fn same_objects(
    saved: &[ssdo_scene::Object],
    shown: &[ssdo_scene::Object],
    tolerance: f32,
) -> Result<(), String> {
    if saved.len() != shown.len() {
        return Err(format!(
            "it holds {} objects instead of {}",
            saved.len(),
            shown.len()
        ));
    }
    for (a, b) in saved.iter().zip(shown) {
        let triangles = |o: &ssdo_scene::Object| o.mesh.clone().sanitized().0.triangle_count();
        let (ba, bb) = (a.mesh.bounds(), b.mesh.bounds());
        let close = (ba.min - bb.min).abs().max_element() <= tolerance
            && (ba.max - bb.max).abs().max_element() <= tolerance;
        let same_material = (a.material.albedo - b.material.albedo).abs().max_element() <= 1e-6
            && a.material.specular == b.material.specular
            && a.material.shininess == b.material.shininess
            && a.material.albedo_texture.is_some() == b.material.albedo_texture.is_some();
        if triangles(a) != triangles(b) || !close || !same_material {
            return Err(format!(
                "its object '{}' differs from '{}' on screen",
                a.name, b.name
            ));
        }
    }
    Ok(())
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
