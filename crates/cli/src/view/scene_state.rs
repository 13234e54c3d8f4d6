//! The scene on screen: its objects and lights, where it came from, its
//! environment, the camera looking at it, the changes waiting to reach the
//! renderer, and writing it back as a scene file.

use std::path::Path;

use anyhow::{Context, Result, anyhow, bail};
use glam::Vec3;
use ssdo_render::{Gpu, Renderer, Settings};
use ssdo_scene::{Environment, EnvironmentSource, Scene};

use super::camera_control::CameraControl;
use super::input::LightMove;
use super::save::{self, EnvChoice, SaveInput, SceneSource};
use crate::output;

/// One light-move key press moves the light this fraction of the scene size.
const LIGHT_STEP: f32 = 0.02;

/// The environment as a choice the panel and the scene file know.
pub fn env_choice_of(env: &Environment) -> EnvChoice {
    if let Some(sky) = env.sky {
        return EnvChoice::Sky(sky);
    }
    match &env.source {
        EnvironmentSource::Uniform(c) => EnvChoice::Uniform(*c),
        _ => EnvChoice::File(save::absolute(Path::new(&env.description))),
    }
}

pub struct SceneState {
    pub scene: Scene,
    pub source: SceneSource,
    pub env: EnvChoice,
    pub camera: CameraControl,
    /// An environment chosen in the panel, for the next frame.
    pub pending_env: Option<EnvChoice>,
    /// A light moved or was edited: the lights go to the GPU (and the
    /// shadow maps are redrawn) next frame.
    pub lights_dirty: bool,
}

impl SceneState {
    pub fn new(scene: Scene, source: SceneSource, env: EnvChoice) -> SceneState {
        let camera = CameraControl::new(scene.camera, scene.bounds().diagonal());
        SceneState {
            scene,
            source,
            env,
            camera,
            pending_env: None,
            lights_dirty: false,
        }
    }

    /// Whether changes wait for the next frame.
    pub fn has_changes(&self) -> bool {
        self.pending_env.is_some() || self.lights_dirty
    }

    /// Replaces the scene with a newly opened one; the camera mode stays.
    pub fn replace(&mut self, scene: Scene, source: SceneSource) {
        self.env = env_choice_of(&scene.environment);
        let mode = self.camera.mode;
        self.camera = CameraControl::new(scene.camera, scene.bounds().diagonal());
        self.camera.mode = mode;
        self.scene = scene;
        self.source = source;
        self.lights_dirty = false;
    }

    /// Lights the scene with an environment loaded from `path`.
    pub fn set_environment_file(&mut self, source: EnvironmentSource, path: &Path, intensity: f32) {
        self.scene.environment = Environment {
            source,
            sky: None,
            intensity,
            description: path.display().to_string(),
        };
        self.env = EnvChoice::File(save::absolute(path));
    }

    /// Moves the first point light by one step (five when `fast`) in the
    /// directions `m` names, relative to the view.
    pub fn move_light(&mut self, m: LightMove, fast: bool) -> Result<(), &'static str> {
        let camera = &self.camera;
        let up = camera.up;
        let (right, view_up) = camera.view_axes();
        let flat = |v: Vec3| (v - up * v.dot(up)).normalize_or_zero();
        let mut forward = flat(camera.forward());
        if forward == Vec3::ZERO {
            forward = flat(view_up);
        }
        let step = camera.scene_size() * LIGHT_STEP * if fast { 5.0 } else { 1.0 };
        let Some(light) = self.scene.lights.first_mut() else {
            return Err("the scene has no point light to move");
        };
        light.position += (flat(right) * m.right + forward * m.forward + up * m.up) * step;
        self.lights_dirty = true;
        Ok(())
    }

    /// Sends the waiting changes to `renderer`. A sky the panel set wrong
    /// is left out and named in the error; the rest still goes.
    pub fn upload_changes(
        &mut self,
        gpu: &Gpu,
        renderer: &mut Renderer,
        intensity: f32,
    ) -> Result<(), String> {
        let mut problem = Ok(());
        if let Some(choice) = self.pending_env.take() {
            let env = match &choice {
                EnvChoice::Sky(p) => match p.validate() {
                    Ok(()) => Some(Environment::sky(*p)),
                    Err(e) => {
                        problem = Err(e);
                        None
                    }
                },
                EnvChoice::Uniform(c) => Some(Environment::uniform(*c)),
                EnvChoice::File(_) => None,
            };
            if let Some(mut env) = env {
                env.intensity = intensity;
                self.scene.environment = env;
                self.env = choice;
                renderer.set_environment(gpu, &self.scene.environment);
            }
        }
        if self.lights_dirty {
            // The lights alone: the geometry stays, the shadow maps are
            // drawn again once.
            renderer.set_lights(gpu, &self.scene.lights, &self.scene.directional_lights);
            self.lights_dirty = false;
        }
        problem
    }

    /// Writes the scene with `settings` to `path` as a scene file, checked
    /// to load back to the objects on screen before it replaces anything.
    pub fn write(&self, path: &Path, settings: &Settings) -> Result<()> {
        if path.as_os_str().is_empty() {
            bail!("name the .toml file to save the scene to");
        }
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            bail!("{}: a scene file ends in .toml", path.display());
        }
        let input = SaveInput {
            camera: self.camera.camera(),
            environment: &self.env,
            lights: &self.scene.lights,
            directional_lights: &self.scene.directional_lights,
            settings,
            source: &self.source,
        };
        let text = save::scene_toml(&input, path).map_err(anyhow::Error::msg)?;
        let tolerance = 1e-4 * self.camera.scene_size().max(1.0);
        output::write_atomically(path, |tmp| {
            std::fs::write(tmp, &text)
                .with_context(|| format!("cannot write {}", path.display()))?;
            let back = ssdo_scene::scene_file::load(tmp)
                .map_err(|e| anyhow!("the saved scene does not load back: {e}"))?;
            save::same_objects(&back.objects, &self.scene.objects, tolerance).map_err(|e| {
                anyhow!(
                    "{}: not saved, the file would not reproduce the scene: {e}",
                    path.display()
                )
            })
        })
    }
}
