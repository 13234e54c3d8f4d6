//! The TOML scene file (docs/design.md section 4.2). Unknown keys, wrong types and
//! values out of range are errors that name the file, the line and the key.

use std::path::{Path, PathBuf};

use glam::{Mat4, Vec3};
use serde::Deserialize;

use crate::environment::{Environment, SkyParams};
use crate::mesh::{Material, Object};
use crate::{
    Camera, DEFAULT_SUN_ANGLE_DEG, DirectionalLight, PointLight, Scene, SceneError, limits,
    loaders, primitives,
};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    camera: Option<CameraDesc>,
    environment: Option<EnvironmentDesc>,
    #[serde(default)]
    lights: Vec<LightDesc>,
    #[serde(default)]
    objects: Vec<ObjectDesc>,
    ssdo: Option<toml::Table>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraDesc {
    position: [f32; 3],
    look_at: [f32; 3],
    fov_y_deg: Option<f32>,
    up: Option<[f32; 3]>,
    near: Option<f32>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct EnvironmentDesc {
    uniform: Option<[f32; 3]>,
    file: Option<String>,
    sky: Option<SkyDesc>,
    intensity: Option<f32>,
    /// `auto` (default) or `off`: whether the sun is taken out of the
    /// environment as a shadowed directional light (environment/sun.rs).
    sun: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SkyDesc {
    sun_elevation_deg: Option<f32>,
    sun_azimuth_deg: Option<f32>,
    sun_strength: Option<f32>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LightDesc {
    #[serde(rename = "type")]
    kind: String,
    position: Option<[f32; 3]>,
    direction: Option<[f32; 3]>,
    color: Option<[f32; 3]>,
    intensity: Option<f32>,
    radius: Option<f32>,
    angle_deg: Option<f32>,
    shadows: Option<bool>,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum ScaleDesc {
    Uniform(f32),
    PerAxis([f32; 3]),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectDesc {
    shape: String,
    name: Option<String>,
    size: Option<Vec<f32>>,
    radius: Option<f32>,
    segments: Option<u32>,
    path: Option<String>,
    albedo: Option<[f32; 3]>,
    specular: Option<f32>,
    shininess: Option<f32>,
    translate: Option<[f32; 3]>,
    rotate_deg: Option<[f32; 3]>,
    scale: Option<ScaleDesc>,
}

/// Loads a scene file; paths inside it are relative to its folder.
pub fn load(path: &Path) -> Result<Scene, SceneError> {
    let bytes = loaders::read_limited(path, limits::MAX_SCENE_FILE_BYTES)?;
    let text = String::from_utf8(bytes)
        .map_err(|_| SceneError::parse(path, "scene file is not UTF-8 text"))?;
    parse(&text, path)
}

/// Parses scene-file text; `path` names the file in messages and anchors
/// relative paths.
pub fn parse(text: &str, path: &Path) -> Result<Scene, SceneError> {
    let file: SceneFile = toml::from_str(text).map_err(|e| {
        let line = e
            .span()
            .map(|s| {
                format!(
                    "line {}: ",
                    text[..s.start.min(text.len())].matches('\n').count() + 1
                )
            })
            .unwrap_or_default();
        let message = e
            .message()
            .lines()
            .next()
            .unwrap_or("invalid TOML")
            .to_string();
        SceneError::parse(path, format!("{line}{message}"))
    })?;
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let bad = |message: String| SceneError::invalid(path, message);

    // The budgets are checked as objects are added (a sphere's size before
    // it is built), so that many large objects fail before they are all held.
    let mut budget = Budget::default();
    let mut objects = Vec::new();
    for (i, desc) in file.objects.iter().enumerate() {
        if let Some(size) = primitive_size(desc) {
            budget.add(path, size)?;
        }
        for o in build_object(desc, i, &dir, path)? {
            if primitive_size(desc).is_none() {
                budget.add(path, (o.mesh.positions.len(), o.mesh.triangle_count()))?;
            }
            if objects.len() == limits::MAX_OBJECTS {
                return Err(SceneError::too_large(
                    path,
                    format!(
                        "more than {} objects, over the limit for a scene",
                        limits::MAX_OBJECTS
                    ),
                ));
            }
            objects.push(o);
        }
    }
    // No objects is a valid scene: `render` and `view` show its environment
    // (commands that measure geometry refuse it, see Scene::require_objects).

    let mut lights = Vec::new();
    let mut directional_lights = Vec::new();
    for (i, l) in file.lights.iter().enumerate() {
        match build_light(l).map_err(|m| bad(format!("lights[{i}] ({}): {m}", l.kind)))? {
            Light::Point(p) => lights.push(p),
            Light::Directional(d) => directional_lights.push(d),
        }
    }

    // `[environment] sun` reaches the renderer as its `sun` parameter,
    // which an `[ssdo] sun` or the command line overrides.
    let environment_sun = match file.environment.as_ref().and_then(|e| e.sun.as_deref()) {
        None => None,
        Some(v @ ("auto" | "screen" | "off")) => Some(v.to_string()),
        Some(v) => {
            return Err(bad(format!(
                "[environment] sun = \"{v}\": expected \"auto\", \"screen\" or \"off\""
            )));
        }
    };
    let environment = match &file.environment {
        None => Environment::sky(SkyParams::default()),
        Some(e) => build_environment(e, &dir, path)?,
    };

    let mut scene = Scene {
        name: crate::file_stem(path),
        camera: Camera::default(),
        environment,
        lights,
        directional_lights,
        objects,
        parameters: Vec::new(),
    };
    scene.camera = match &file.camera {
        Some(c) => Camera {
            position: Vec3::from(c.position),
            look_at: Vec3::from(c.look_at),
            up: Vec3::from(c.up.unwrap_or([0.0, 1.0, 0.0])),
            fov_y_deg: c.fov_y_deg.unwrap_or(45.0),
            near: c
                .near
                .unwrap_or_else(|| default_near(&scene, Vec3::from(c.position))),
        },
        None => frame_camera(&scene),
    };
    scene.camera.validate().map_err(bad)?;

    if let Some(table) = &file.ssdo {
        for (key, value) in table {
            let text = match value {
                toml::Value::String(s) => s.clone(),
                toml::Value::Integer(_) | toml::Value::Float(_) | toml::Value::Boolean(_) => {
                    value.to_string()
                }
                _ => {
                    return Err(bad(format!(
                        "[ssdo] {key}: expected a number, boolean or string"
                    )));
                }
            };
            scene.parameters.push((key.clone(), text));
        }
    }
    if let Some(sun) = environment_sun {
        // First, so that an `[ssdo] sun` applied after it wins.
        scene.parameters.insert(0, ("sun".to_string(), sun));
    }
    Ok(scene)
}

enum Light {
    Point(PointLight),
    Directional(DirectionalLight),
}

/// One `[[lights]]` entry, checked: keys of the other type, values out of
/// range and a zero direction are errors.
fn build_light(l: &LightDesc) -> Result<Light, String> {
    let not_for = |key: &str, present: bool| {
        if present {
            Err(format!("'{key}' does not apply to this type"))
        } else {
            Ok(())
        }
    };
    let color = Vec3::from(l.color.unwrap_or([1.0; 3]));
    if !color.is_finite() || color.min_element() < 0.0 {
        return Err("color must be three finite numbers >= 0".into());
    }
    let intensity = l.intensity.unwrap_or(10.0);
    if !(intensity.is_finite() && intensity >= 0.0) {
        return Err("intensity must be a finite number >= 0".into());
    }
    let shadows = l.shadows.unwrap_or(true);
    match l.kind.as_str() {
        "point" => {
            not_for("direction", l.direction.is_some())?;
            not_for("angle_deg", l.angle_deg.is_some())?;
            let Some(position) = l.position else {
                return Err("a point light needs a 'position'".into());
            };
            let position = Vec3::from(position);
            if !position.is_finite() {
                return Err("position must be finite".into());
            }
            let radius = l.radius.unwrap_or(0.0);
            if !(radius.is_finite() && radius >= 0.0) {
                return Err("radius must be a finite number >= 0".into());
            }
            Ok(Light::Point(PointLight {
                position,
                color,
                intensity,
                radius,
                shadows,
            }))
        }
        "directional" => {
            not_for("position", l.position.is_some())?;
            not_for("radius", l.radius.is_some())?;
            let Some(direction) = l.direction else {
                return Err("a directional light needs a 'direction'".into());
            };
            let direction = Vec3::from(direction);
            let length = direction.length();
            if !(length.is_finite() && length > 0.0 && direction.is_finite()) {
                return Err(
                    "direction must be a finite, non-zero vector (the way the light travels)"
                        .into(),
                );
            }
            let angle_deg = l.angle_deg.unwrap_or(DEFAULT_SUN_ANGLE_DEG);
            if !(0.0..=90.0).contains(&angle_deg) {
                return Err("angle_deg must be in [0, 90]".into());
            }
            // A unit vector is kept as written, so that a saved scene
            // loads back bit for bit.
            let direction = if (length - 1.0).abs() < 1e-6 {
                direction
            } else {
                direction / length
            };
            Ok(Light::Directional(DirectionalLight {
                direction,
                color,
                intensity,
                angle_deg,
                shadows,
            }))
        }
        other => Err(format!(
            "unknown type '{other}' (known: point, directional)"
        )),
    }
}

/// Vertices and triangles of the objects so far, against the scene budgets.
#[derive(Default)]
struct Budget {
    vertices: usize,
    triangles: usize,
}

impl Budget {
    fn add(
        &mut self,
        path: &Path,
        (vertices, triangles): (usize, usize),
    ) -> Result<(), SceneError> {
        self.vertices = self.vertices.saturating_add(vertices);
        self.triangles = self.triangles.saturating_add(triangles);
        if self.triangles > limits::MAX_TRIANGLES {
            return Err(SceneError::too_large(
                path,
                format!(
                    "{} triangles or more, over the budget of {}",
                    self.triangles,
                    limits::MAX_TRIANGLES
                ),
            ));
        }
        if self.vertices > limits::MAX_SCENE_VERTICES {
            return Err(SceneError::too_large(
                path,
                format!(
                    "{} vertices or more, over the budget of {}",
                    self.vertices,
                    limits::MAX_SCENE_VERTICES
                ),
            ));
        }
        Ok(())
    }
}

/// (vertices, triangles) of a primitive shape before it is built (an upper
/// bound), or `None` for a mesh file, which is counted once loaded.
fn primitive_size(desc: &ObjectDesc) -> Option<(usize, usize)> {
    match desc.shape.as_str() {
        "plane" => Some((4, 2)),
        "box" => Some((24, 12)),
        "sphere" => {
            let segments = desc.segments.unwrap_or(64).clamp(3, 1024) as usize;
            let (slices, stacks) = (segments, (segments / 2).max(2));
            Some(((slices + 1) * (stacks + 1), 2 * slices * stacks))
        }
        _ => None,
    }
}

fn build_environment(
    e: &EnvironmentDesc,
    dir: &Path,
    path: &Path,
) -> Result<Environment, SceneError> {
    let bad = |m: &str| SceneError::invalid(path, format!("[environment] {m}"));
    let given = [e.uniform.is_some(), e.file.is_some(), e.sky.is_some()];
    if given.iter().filter(|g| **g).count() > 1 {
        return Err(bad("give only one of uniform, file and sky"));
    }
    let mut env = if let Some(c) = e.uniform {
        let c = Vec3::from(c);
        if !c.is_finite() || c.min_element() < 0.0 {
            return Err(bad("uniform must be three finite numbers >= 0"));
        }
        Environment::uniform(c)
    } else if let Some(f) = &e.file {
        let full = resolve(dir, f);
        Environment {
            source: loaders::load_environment(&full)?,
            sky: None,
            intensity: 1.0,
            description: full.display().to_string(),
        }
    } else {
        let mut p = SkyParams::default();
        if let Some(s) = &e.sky {
            p.sun_elevation_deg = s.sun_elevation_deg.unwrap_or(p.sun_elevation_deg);
            p.sun_azimuth_deg = s.sun_azimuth_deg.unwrap_or(p.sun_azimuth_deg);
            p.sun_strength = s.sun_strength.unwrap_or(p.sun_strength);
        }
        p.validate().map_err(|m| bad(&m))?;
        Environment::sky(p)
    };
    if let Some(i) = e.intensity {
        if !(i.is_finite() && i >= 0.0) {
            return Err(bad("intensity must be a finite number >= 0"));
        }
        env.intensity = i;
    }
    Ok(env)
}

fn build_object(
    desc: &ObjectDesc,
    index: usize,
    dir: &Path,
    path: &Path,
) -> Result<Vec<Object>, SceneError> {
    let name = desc
        .name
        .clone()
        .unwrap_or_else(|| format!("{} {index}", desc.shape));
    let bad =
        |m: String| SceneError::invalid(path, format!("objects[{index}] ({}): {m}", desc.shape));
    let not_for = |key: &str, present: bool| -> Result<(), SceneError> {
        if present {
            Err(bad(format!("'{key}' does not apply to this shape")))
        } else {
            Ok(())
        }
    };
    let positive = |v: &[f32]| v.iter().all(|x| x.is_finite() && *x > 0.0);

    let mut material = Material::default();
    if let Some(a) = desc.albedo {
        let a = Vec3::from(a);
        if !a.is_finite() || a.min_element() < 0.0 || a.max_element() > 1.0 {
            return Err(bad("albedo must be three numbers in [0, 1]".into()));
        }
        material.albedo = a;
    }
    if let Some(s) = desc.specular {
        if !(0.0..=1.0).contains(&s) {
            return Err(bad("specular must be in [0, 1]".into()));
        }
        material.specular = s;
    }
    if let Some(s) = desc.shininess {
        if !(1.0..=4096.0).contains(&s) {
            return Err(bad("shininess must be in [1, 4096]".into()));
        }
        material.shininess = s;
    }

    let transform = object_transform(desc).map_err(bad)?;
    let mut meshes: Vec<Object> = match desc.shape.as_str() {
        "plane" => {
            not_for("radius", desc.radius.is_some())?;
            not_for("path", desc.path.is_some())?;
            not_for("segments", desc.segments.is_some())?;
            let size = desc.size.clone().unwrap_or_else(|| vec![10.0, 10.0]);
            if size.len() != 2 || !positive(&size) {
                return Err(bad("size must be [w, d], both > 0".into()));
            }
            vec![(primitives::plane(size[0], size[1]), material.clone())]
        }
        "box" => {
            not_for("radius", desc.radius.is_some())?;
            not_for("path", desc.path.is_some())?;
            not_for("segments", desc.segments.is_some())?;
            let size = desc.size.clone().unwrap_or_else(|| vec![1.0, 1.0, 1.0]);
            if size.len() != 3 || !positive(&size) {
                return Err(bad("size must be [x, y, z], all > 0".into()));
            }
            vec![(
                primitives::cuboid(Vec3::new(size[0], size[1], size[2])),
                material.clone(),
            )]
        }
        "sphere" => {
            not_for("size", desc.size.is_some())?;
            not_for("path", desc.path.is_some())?;
            let r = desc.radius.unwrap_or(0.5);
            if !positive(&[r]) {
                return Err(bad("radius must be > 0".into()));
            }
            let segments = desc.segments.unwrap_or(64);
            if !(3..=1024).contains(&segments) {
                return Err(bad("segments must be in [3, 1024]".into()));
            }
            vec![(primitives::sphere(r, segments), material.clone())]
        }
        "mesh" => {
            not_for("size", desc.size.is_some())?;
            not_for("radius", desc.radius.is_some())?;
            not_for("segments", desc.segments.is_some())?;
            let Some(p) = &desc.path else {
                return Err(bad("a mesh needs a 'path'".into()));
            };
            let loaded = loaders::load_mesh_file(&resolve(dir, p), &material)?;
            loaded
                .into_iter()
                .map(|mut o| {
                    // The scene file's material settings override the file's.
                    if desc.albedo.is_some() {
                        o.material.albedo = material.albedo;
                    }
                    if desc.specular.is_some() {
                        o.material.specular = material.specular;
                    }
                    if desc.shininess.is_some() {
                        o.material.shininess = material.shininess;
                    }
                    (o.mesh, o.material)
                })
                .collect()
        }
        other => {
            return Err(bad(format!(
                "unknown shape '{other}' (known: plane, box, sphere, mesh)"
            )));
        }
    }
    .into_iter()
    .enumerate()
    .map(|(k, (mesh, material))| {
        // In world space every triangle must still be usable: a transform
        // that overflows the float range, or shrinks triangles to nothing,
        // is refused rather than drawn as infinities.
        let (mesh, report) = mesh.transformed(transform).sanitized();
        if report.dropped_triangles > 0 {
            return Err(bad(format!(
                "scale, rotate_deg and translate make {} of its triangles degenerate or not finite \
                 (values too large or too small)",
                report.dropped_triangles
            )));
        }
        Ok(Object {
            name: if k == 0 {
                name.clone()
            } else {
                format!("{name} #{k}")
            },
            mesh,
            material,
        })
    })
    .collect::<Result<_, _>>()?;
    meshes.retain(|o| o.mesh.triangle_count() > 0);
    if meshes.is_empty() {
        return Err(bad("the mesh has no triangles".into()));
    }
    Ok(meshes)
}

/// scale, then rotate X, then Y, then Z, then translate.
fn object_transform(desc: &ObjectDesc) -> Result<Mat4, String> {
    let scale = match desc.scale {
        None => Vec3::ONE,
        Some(ScaleDesc::Uniform(s)) => Vec3::splat(s),
        Some(ScaleDesc::PerAxis(s)) => Vec3::from(s),
    };
    if !scale.is_finite() || scale.abs().min_element() < 1e-12 {
        return Err("scale must be finite and non-zero".into());
    }
    let r = Vec3::from(desc.rotate_deg.unwrap_or([0.0; 3]));
    let t = Vec3::from(desc.translate.unwrap_or([0.0; 3]));
    if !r.is_finite() || !t.is_finite() {
        return Err("rotate_deg and translate must be finite".into());
    }
    Ok(Mat4::from_translation(t)
        * Mat4::from_rotation_z(r.z.to_radians())
        * Mat4::from_rotation_y(r.y.to_radians())
        * Mat4::from_rotation_x(r.x.to_radians())
        * Mat4::from_scale(scale))
}

fn resolve(dir: &Path, p: &str) -> PathBuf {
    let p = Path::new(p);
    if p.is_absolute() {
        p.to_path_buf()
    } else {
        dir.join(p)
    }
}

/// A near plane a thousandth of the way across the scene from the eye, so
/// depth precision is spent where the geometry is.
fn default_near(scene: &Scene, eye: Vec3) -> f32 {
    let b = scene.bounds();
    if b.is_empty() {
        return 0.01;
    }
    let reach = (b.center() - eye).length() + b.diagonal() * 0.5;
    (reach * 1e-3).max(1e-5)
}

/// A camera for a scene file without one: looks at the scene's centre from
/// the front, a little above and to the right, so all of it is in view.
pub fn frame_camera(scene: &Scene) -> Camera {
    let b = scene.bounds();
    if b.is_empty() {
        // Nothing to frame: stand at the origin looking down -Z (at `front`).
        return Camera {
            position: Vec3::ZERO,
            look_at: -Vec3::Z,
            up: Vec3::Y,
            fov_y_deg: 60.0,
            near: 0.01,
        };
    }
    let radius = (b.diagonal() * 0.5).max(1e-3);
    let dir = Vec3::new(0.35, 0.45, 1.0).normalize();
    let fov = 45.0f32;
    let position = b.center() + dir * (radius / (fov.to_radians() * 0.5).sin());
    let mut cam = Camera {
        position,
        look_at: b.center(),
        up: Vec3::Y,
        fov_y_deg: fov,
        near: 0.01,
    };
    cam.near = default_near(scene, position);
    cam
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_environment_sun_becomes_a_parameter_the_ssdo_table_overrides() {
        let s = parse_str("[environment]\nsun = \"off\"\n").unwrap();
        assert_eq!(s.parameters, vec![("sun".to_string(), "off".to_string())]);
        let s = parse_str("[environment]\nsun = \"off\"\n[ssdo]\nsun = \"auto\"\n").unwrap();
        assert_eq!(
            s.parameters.last().unwrap(),
            &("sun".to_string(), "auto".to_string())
        );
        assert!(parse_str("[environment]\n").unwrap().parameters.is_empty());
    }

    fn parse_str(text: &str) -> Result<Scene, SceneError> {
        parse(text, Path::new("test.toml"))
    }

    #[test]
    fn a_scene_without_objects_is_its_environment_seen_from_the_origin() {
        let s = parse_str("[environment]\nuniform = [0.5, 0.5, 0.5]\n").unwrap();
        assert!(s.objects.is_empty());
        assert_eq!(
            (s.camera.position, s.camera.look_at),
            (Vec3::ZERO, -Vec3::Z)
        );
        s.camera.validate().unwrap();
        let msg = s.require_objects("compare").unwrap_err();
        assert!(
            msg.contains("no objects") && msg.contains("compare"),
            "{msg}"
        );
        // A camera of its own is kept, with a near plane that is a number.
        let s = parse_str("[camera]\nposition = [0,1,0]\nlook_at = [1,1,0]\n").unwrap();
        assert_eq!(s.camera.look_at, Vec3::new(1.0, 1.0, 0.0));
        assert!(s.camera.near > 0.0 && s.camera.near.is_finite());
    }

    const VALID: &str = r#"
[camera]
position = [0.0, 1.5, 4.0]
look_at  = [0.0, 0.5, 0.0]
fov_y_deg = 45.0

[environment]
uniform = [1.0, 1.0, 1.0]
intensity = 2.0

[[lights]]
type = "point"
position = [2.0, 3.0, 2.0]
color = [1.0, 1.0, 1.0]
intensity = 10.0

[[objects]]
shape = "plane"
size = [10.0, 10.0]
albedo = [0.8, 0.8, 0.8]

[[objects]]
shape = "box"
size = [1.0, 2.0, 1.0]
translate = [0.0, 1.0, 0.0]
rotate_deg = [0.0, 90.0, 0.0]

[[objects]]
shape = "sphere"
radius = 0.5
scale = [1.0, 2.0, 1.0]
translate = [2.0, 1.0, 0.0]

[ssdo]
samples = 16
radius = 0.5
"#;

    #[test]
    fn a_valid_file_parses_with_every_section() {
        let s = parse_str(VALID).unwrap();
        assert_eq!(s.objects.len(), 3);
        assert_eq!(s.lights.len(), 1);
        assert_eq!(s.environment.intensity, 2.0);
        assert_eq!(s.camera.fov_y_deg, 45.0);
        assert_eq!(
            s.parameters,
            vec![
                ("radius".to_string(), "0.5".to_string()),
                ("samples".to_string(), "16".to_string())
            ]
        );
        // The box was rotated 90 degrees about Y: its 1 x 2 x 1 size stays.
        let b = s.objects[1].mesh.bounds();
        assert!((b.size() - Vec3::new(1.0, 2.0, 1.0)).length() < 1e-5);
        assert!((b.min.y).abs() < 1e-6);
        // The sphere was stretched to 2 units tall.
        let b = s.objects[2].mesh.bounds();
        assert!((b.size().y - 2.0).abs() < 1e-3);
    }

    #[test]
    fn the_camera_is_framed_when_missing() {
        let s = parse_str("[[objects]]\nshape = \"sphere\"\n").unwrap();
        let b = s.bounds();
        let to_center = (b.center() - s.camera.position).normalize();
        let forward = (s.camera.look_at - s.camera.position).normalize();
        assert!(to_center.dot(forward) > 0.999);
        assert!(s.environment.sky.is_some(), "the default sky");
    }

    #[test]
    fn lights_of_both_types_load_with_their_defaults() {
        let s = parse_str(
            "[[lights]]\ntype = \"point\"\nposition = [0,2,0]\n\
             [[lights]]\ntype = \"point\"\nposition = [1,2,0]\nradius = 0.25\nshadows = false\n\
             [[lights]]\ntype = \"directional\"\ndirection = [0,-2,0]\nintensity = 3.0\n\
             [[lights]]\ntype = \"directional\"\ndirection = [3,-4,0]\nangle_deg = 5.0\nshadows = false\n",
        )
        .unwrap();
        assert_eq!(s.lights.len(), 2);
        assert_eq!((s.lights[0].radius, s.lights[0].shadows), (0.0, true));
        assert_eq!((s.lights[1].radius, s.lights[1].shadows), (0.25, false));
        let [a, b] = [s.directional_lights[0], s.directional_lights[1]];
        assert_eq!(a.direction, Vec3::new(0.0, -1.0, 0.0), "normalised");
        assert_eq!((a.intensity, a.angle_deg, a.shadows), (3.0, 0.53, true));
        assert!((b.direction - Vec3::new(0.6, -0.8, 0.0)).length() < 1e-6);
        assert_eq!((b.angle_deg, b.shadows), (5.0, false));
        assert_eq!(a.irradiance(), Vec3::splat(3.0));
    }

    fn error_of(text: &str) -> String {
        match parse_str(text) {
            Ok(_) => panic!("accepted: {text}"),
            Err(e) => e.to_string(),
        }
    }

    #[test]
    fn invalid_files_give_one_line_errors_that_name_the_problem() {
        let cases = [
            (
                "[camera]\nposition = [0,0,0]\nlook_at = [0,0,-1]\nzoom = 2\n[[objects]]\nshape = \"box\"\n",
                "zoom",
            ),
            ("[[objects]]\nshape = \"torus\"\n", "torus"),
            ("[[objects]]\nshape = \"box\"\nsize = [1.0, 2.0]\n", "size"),
            ("[[objects]]\nshape = \"box\"\nradius = 1.0\n", "radius"),
            (
                "[[objects]]\nshape = \"sphere\"\nradius = \"big\"\n",
                "line 3",
            ),
            ("[[objects]]\nshape = \"mesh\"\n", "path"),
            (
                "[[objects]]\nshape = \"box\"\nalbedo = [2.0, 0.0, 0.0]\n",
                "albedo",
            ),
            (
                "[[lights]]\ntype = \"spot\"\nposition = [0,1,0]\n[[objects]]\nshape = \"box\"\n",
                "spot",
            ),
            (
                "[environment]\nuniform = [1,1,1]\nsky = {}\n[[objects]]\nshape = \"box\"\n",
                "only one",
            ),
            (
                "[[lights]]\ntype = \"directional\"\ndirection = [0,0,0]\n",
                "non-zero",
            ),
            (
                "[[lights]]\ntype = \"directional\"\ndirection = [0,-1,0]\nangle_deg = -1.0\n",
                "angle_deg",
            ),
            (
                "[[lights]]\ntype = \"directional\"\ndirection = [0,-1,0]\nintensity = -2.0\n",
                "intensity",
            ),
            (
                "[[lights]]\ntype = \"directional\"\nposition = [0,1,0]\ndirection = [0,-1,0]\n",
                "position",
            ),
            ("[[lights]]\ntype = \"directional\"\n", "direction"),
            (
                "[[lights]]\ntype = \"point\"\nposition = [0,1,0]\nradius = -0.5\n",
                "radius",
            ),
            (
                "[[lights]]\ntype = \"point\"\nposition = [0,1,0]\nangle_deg = 1.0\n",
                "angle_deg",
            ),
            ("[[lights]]\ntype = \"point\"\n", "position"),
            (
                "[[lights]]\ntype = \"point\"\nposition = [0,1,0]\nshadows = \"yes\"\n",
                "line 4",
            ),
            (
                "[camera]\nposition = [0,0,0]\nlook_at = [0,0,0]\n[[objects]]\nshape = \"box\"\n",
                "same point",
            ),
            (
                "[camera]\nposition = [0,0,1]\nlook_at = [0,0,0]\nfov_y_deg = 0.0\n[[objects]]\nshape = \"box\"\n",
                "fov",
            ),
            ("[[objects]\nshape = \"box\"\n", "line 1"),
            (
                "[environment]\nsky = { sun_elevation_deg = 100.0 }\n[[objects]]\nshape = \"box\"\n",
                "elevation",
            ),
            (
                "[ssdo]\nsamples = [1, 2]\n[[objects]]\nshape = \"box\"\n",
                "samples",
            ),
            (
                "[environment]\nsun = \"on\"\n[[objects]]\nshape = \"box\"\n",
                "sun = \"on\": expected \"auto\", \"screen\" or \"off\"",
            ),
        ];
        for (text, needle) in cases {
            let e = error_of(text);
            assert!(
                e.contains(needle),
                "error {e:?} does not mention {needle:?}"
            );
            assert!(
                e.starts_with("test.toml"),
                "error {e:?} does not name the file"
            );
            assert!(!e.contains('\n'), "error is not one line: {e:?}");
        }
    }
}
