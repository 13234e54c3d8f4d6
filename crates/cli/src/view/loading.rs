//! Opening files while the window stays responsive: scenes, meshes and
//! environments load on a worker thread that wakes the event loop when done
//! (an environment's GPU form, its cube, mips and SH, is made there too);
//! dropped files are sorted into the one or the other.

use std::path::{Path, PathBuf};
use std::sync::mpsc;

use ssdo_render::Settings;
use ssdo_render::env::EnvironmentGpu;
use ssdo_scene::{Environment, EnvironmentSource, Scene};
use winit::event_loop::EventLoopProxy;

use super::app::Viewer;
use super::save::SceneSource;

/// Wakes the event loop when a background load finishes.
#[derive(Debug, Clone, Copy)]
pub struct Wake;

/// What a background load brings back.
pub enum Loaded {
    Scene {
        scene: Box<Scene>,
        source: SceneSource,
    },
    Environment {
        source: EnvironmentSource,
        path: PathBuf,
        gpu: Box<EnvironmentGpu>,
    },
}

type Outcome = Result<Loaded, String>;

/// The one load running at a time, if any.
pub struct Loader {
    job: Option<(String, mpsc::Receiver<Outcome>)>,
    proxy: EventLoopProxy<Wake>,
}

impl Loader {
    pub fn new(proxy: EventLoopProxy<Wake>) -> Loader {
        Loader { job: None, proxy }
    }

    /// What is loading, if anything.
    pub fn busy(&self) -> Option<&str> {
        self.job.as_ref().map(|(what, _)| what.as_str())
    }

    pub fn is_busy(&self) -> bool {
        self.job.is_some()
    }

    fn spawn(
        &mut self,
        what: String,
        job: impl FnOnce() -> Outcome + Send + 'static,
    ) -> Result<(), String> {
        if let Some(busy) = self.busy() {
            return Err(format!("still loading {busy}"));
        }
        let (tx, rx) = mpsc::channel();
        let proxy = self.proxy.clone();
        std::thread::spawn(move || {
            let _ = tx.send(job());
            let _ = proxy.send_event(Wake);
        });
        self.job = Some((what, rx));
        Ok(())
    }

    /// Starts loading the scene `spec` (a scene file, a mesh or a built-in).
    pub fn load_scene(&mut self, spec: String) -> Result<(), String> {
        if spec.is_empty() {
            return Err("name a scene file, a mesh or a built-in scene to open".into());
        }
        self.spawn(spec.clone(), move || {
            let scene = Scene::load(&spec).map_err(|e| e.to_string())?;
            Ok(Loaded::Scene {
                scene: Box::new(scene),
                source: SceneSource::of(&spec),
            })
        })
    }

    /// Starts loading an environment: a panorama or a folder of cube faces,
    /// decoded and made into its GPU form on `device` and `queue`.
    pub fn load_environment(
        &mut self,
        path: PathBuf,
        device: wgpu::Device,
        queue: wgpu::Queue,
    ) -> Result<(), String> {
        if path.as_os_str().is_empty() {
            return Err("name an environment file (.hdr, .exr) or a folder of cube faces".into());
        }
        self.spawn(path.display().to_string(), move || {
            let source = ssdo_scene::loaders::load_environment(&path).map_err(|e| e.to_string())?;
            // The GPU form depends on the radiance alone, not on the
            // intensity or the name the window gives it.
            let env = Environment {
                source: source.clone(),
                sky: None,
                intensity: 1.0,
                description: String::new(),
            };
            let gpu = Box::new(EnvironmentGpu::new(&device, &queue, &env));
            Ok(Loaded::Environment { source, path, gpu })
        })
    }

    /// The outcome of the load, once it is done.
    pub fn poll(&mut self) -> Option<Outcome> {
        let (_, rx) = self.job.as_ref()?;
        let outcome = match rx.try_recv() {
            Ok(r) => r,
            Err(mpsc::TryRecvError::Empty) => return None,
            Err(mpsc::TryRecvError::Disconnected) => Err("the loader stopped unexpectedly".into()),
        };
        self.job = None;
        Some(outcome)
    }
}

/// What a dropped file is.
#[derive(Debug, PartialEq)]
pub enum Dropped {
    Scene(String),
    Environment(PathBuf),
}

/// Sorts a dropped file by its extension (a folder is cube faces).
pub fn dropped(path: &Path) -> Result<Dropped, String> {
    match ssdo_scene::loaders::extension(path).as_str() {
        "toml" => Ok(Dropped::Scene(path.display().to_string())),
        _ if ssdo_scene::loaders::is_mesh_file(path) => {
            Ok(Dropped::Scene(path.display().to_string()))
        }
        "hdr" | "exr" => Ok(Dropped::Environment(path.to_path_buf())),
        _ if path.is_dir() => Ok(Dropped::Environment(path.to_path_buf())),
        _ => Err(format!(
            "{}: not a scene (.toml, {}) or an environment (.hdr, .exr or a folder)",
            path.display(),
            ssdo_scene::loaders::mesh_extensions_text()
        )),
    }
}

impl Viewer {
    pub(super) fn open_dropped(&mut self, path: &Path) {
        match dropped(path) {
            Ok(Dropped::Scene(spec)) => self.open_scene(spec),
            Ok(Dropped::Environment(path)) => self.open_environment(path),
            Err(e) => self.ui.panel.fail(e),
        }
        self.redraw_wanted = true;
    }

    pub(super) fn open_scene(&mut self, spec: String) {
        if let Err(e) = self.loader.load_scene(spec) {
            self.ui.panel.fail(e);
        }
    }

    pub(super) fn open_environment(&mut self, path: PathBuf) {
        let (device, queue) = (self.gpu.device.clone(), self.gpu.queue.clone());
        if let Err(e) = self.loader.load_environment(path, device, queue) {
            self.ui.panel.fail(e);
        }
    }

    /// Shows what a finished load brought, or its error.
    pub(super) fn poll_loader(&mut self) {
        let Some(outcome) = self.loader.poll() else {
            return;
        };
        self.redraw_wanted = true;
        match outcome {
            Err(e) => self.ui.panel.fail(e),
            Ok(Loaded::Scene { scene, source }) => self.show_scene(*scene, source),
            Ok(Loaded::Environment { source, path, gpu }) => {
                let intensity = self.ui.panel.settings.environment_intensity;
                self.shown.set_environment_file(source, &path, intensity);
                self.ui.panel.show_environment(&self.shown.env);
                self.renderer.set_environment_gpu(&self.gpu, *gpu);
                self.ui
                    .panel
                    .note(format!("environment {}", path.display()));
            }
        }
    }

    /// Shows a newly loaded scene with the settings `ssdo render` gives it
    /// (`Settings::for_scene`: the defaults, its environment intensity, its
    /// `[ssdo]` table), so the window shows what the file describes.
    fn show_scene(&mut self, scene: Scene, source: SceneSource) {
        let settings = match Settings::for_scene(&scene) {
            Ok(s) => s,
            Err(e) => {
                self.ui.panel.fail(format!("{}: {e}", scene.name));
                return;
            }
        };
        self.ui.panel.settings = settings;
        self.renderer.set_scene(&self.gpu, &scene);
        self.surface
            .window
            .set_title(&format!("ssdo view: {}", scene.name));
        self.ui.panel.save_path = format!("{}-saved.toml", scene.name);
        self.ui.panel.note(format!(
            "opened {} ({} triangles)",
            scene.name,
            scene.triangle_count()
        ));
        self.shown.replace(scene, source);
        self.ui.panel.show_environment(&self.shown.env);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dropped_files_are_sorted_by_extension() {
        assert_eq!(
            dropped(Path::new("a/room.TOML")),
            Ok(Dropped::Scene("a/room.TOML".into()))
        );
        for name in ["m.obj", "m.gltf", "m.glb", "m.ply", "m.off"] {
            assert!(
                matches!(dropped(Path::new(name)), Ok(Dropped::Scene(_))),
                "{name}"
            );
        }
        assert_eq!(
            dropped(Path::new("sky.hdr")),
            Ok(Dropped::Environment("sky.hdr".into()))
        );
        assert!(matches!(
            dropped(Path::new("sky.exr")),
            Ok(Dropped::Environment(_))
        ));
        let e = dropped(Path::new("notes.txt")).unwrap_err();
        assert!(e.starts_with("notes.txt: not a scene"), "{e}");
        let dir = std::env::temp_dir();
        assert_eq!(dropped(&dir), Ok(Dropped::Environment(dir.clone())));
    }
}
