//! The viewer's event loop: the winit application, the [`Viewer`] made of
//! the parts the sibling modules own, and the frame as a sequence of their
//! steps (the frame of `ssdo render` into the window, the panel on top).

use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::{Context, Result, anyhow};
use ssdo_render::{Gpu, PassTime, Renderer, Settings, View};
use ssdo_scene::Scene;
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop, EventLoopProxy};
use winit::window::WindowId;

use super::capture::{Screenshots, Shot};
use super::controls::Controls;
use super::device::Fatal;
use super::loading::{Loader, Wake};
use super::panel::PanelState;
use super::save::{self, EnvChoice, SceneSource};
use super::scene_state::{SceneState, env_choice_of};
use super::script::{ResizeStep, Script};
use super::stats::{self, FrameStats};
use super::surface::{self, Acquired, Frame, Surface};
use super::ui::Ui;

/// Everything `ssdo view` was asked for.
pub struct Options {
    pub scene: Scene,
    pub scene_spec: String,
    pub env_override: Option<PathBuf>,
    pub settings: Settings,
    pub view: View,
    pub width: u32,
    pub height: u32,
    pub frames: Option<u32>,
    pub screenshot: Option<PathBuf>,
    pub screenshot_ui: Option<PathBuf>,
    pub vsync: bool,
    pub show_panel: bool,
    pub resize_script: Vec<ResizeStep>,
    /// Paths handled as dropped files once the window is up.
    pub drops: Vec<PathBuf>,
    /// Scene file to save after the last frame of a scripted run.
    pub save_scene: Option<PathBuf>,
    /// Redraw tick at which to destroy the device (testing device loss).
    pub lose_device_at: Option<u32>,
}

pub fn run(o: Options) -> Result<()> {
    let event_loop = EventLoop::<Wake>::with_user_event()
        .build()
        .context("cannot open a window (is DISPLAY or WAYLAND_DISPLAY set?)")?;
    event_loop.set_control_flow(ControlFlow::Wait);
    let mut app = App {
        options: Some(o),
        viewer: None,
        error: None,
        proxy: event_loop.create_proxy(),
    };
    event_loop
        .run_app(&mut app)
        .context("the window's event loop failed")?;
    if let Some(v) = &app.viewer {
        v.report();
    }
    // Drop the surface and the device before the window goes.
    drop(app.viewer.take());
    match app.error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

struct App {
    options: Option<Options>,
    viewer: Option<Viewer>,
    error: Option<anyhow::Error>,
    proxy: EventLoopProxy<Wake>,
}

impl App {
    /// Leaves the event loop once the viewer is done or the GPU failed.
    fn check(&mut self, el: &ActiveEventLoop) {
        let Some(v) = self.viewer.as_mut() else {
            return;
        };
        if let Some(e) = v.fatal.take() {
            v.exit = Some(Err(anyhow!(e)));
        }
        if let Some(result) = v.exit.take() {
            if let Err(e) = result {
                self.error.get_or_insert(e);
            }
            el.exit();
        }
    }
}

impl ApplicationHandler<Wake> for App {
    fn resumed(&mut self, el: &ActiveEventLoop) {
        if self.viewer.is_some() {
            return;
        }
        let Some(o) = self.options.take() else {
            return;
        };
        match Viewer::new(el, o, self.proxy.clone()) {
            Ok(v) => self.viewer = Some(v),
            Err(e) => {
                self.error = Some(e);
                el.exit();
            }
        }
    }

    fn window_event(&mut self, el: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        if let Some(v) = self.viewer.as_mut() {
            v.window_event(event);
        }
        self.check(el);
    }

    fn user_event(&mut self, el: &ActiveEventLoop, _event: Wake) {
        if let Some(v) = self.viewer.as_mut() {
            v.poll_loader();
        }
        self.check(el);
    }

    fn about_to_wait(&mut self, el: &ActiveEventLoop) {
        if let Some(v) = self.viewer.as_mut() {
            v.poll_loader();
            let flow = v.schedule();
            el.set_control_flow(flow);
        }
        self.check(el);
    }
}

/// The open viewer: each part belongs to the module that drives it.
pub struct Viewer {
    /// The window, its surface and their size (surface.rs).
    pub(super) surface: Surface,
    pub(super) gpu: Gpu,
    pub(super) renderer: Renderer,
    /// egui and the panel's state (ui.rs).
    pub(super) ui: Ui,
    /// The scene, its environment and camera, changes for the GPU
    /// (scene_state.rs).
    pub(super) shown: SceneState,
    /// Held keys and buttons (controls.rs).
    pub(super) controls: Controls,
    /// The background load (loading.rs).
    pub(super) loader: Loader,
    /// What a scripted run asked for (script.rs).
    pub(super) script: Script,
    /// A screenshot waiting for the next frame (capture.rs).
    pub(super) shots: Screenshots,
    pub(super) stats: FrameStats,
    /// A device loss or GPU error reported by wgpu's callbacks.
    pub(super) fatal: Fatal,
    /// Something changed that the next frame shows.
    pub(super) redraw_wanted: bool,
    /// Temporal accumulation's side of the frame loop.
    pub(super) accumulation: Accumulation,
    /// Set to leave the event loop, with the outcome.
    pub(super) exit: Option<Result<()>>,
}

impl Viewer {
    fn new(el: &ActiveEventLoop, o: Options, proxy: EventLoopProxy<Wake>) -> Result<Viewer> {
        let title = format!("ssdo view: {}", o.scene.name);
        let (window, raw_surface, gpu) = surface::open_window(el, &title, o.width, o.height)?;
        let fatal = Fatal::watch(&gpu);
        let surface = Surface::new(window, raw_surface, &gpu, o.vsync)?;
        let (width, height) = surface.size();
        let renderer = Renderer::new(&gpu, &o.scene, &o.settings, width, height, surface.format())?;
        let env = match &o.env_override {
            Some(p) => EnvChoice::File(save::absolute(p)),
            None => env_choice_of(&o.scene.environment),
        };
        let mut panel = PanelState::new(o.settings, o.view, &env, &o.scene.name);
        panel.vsync = o.vsync;
        panel.show_panel = o.show_panel;
        panel.scene_path = o.scene_spec.clone();
        let ui = Ui::new(&surface.window, &gpu, surface.format(), panel);
        let shown = SceneState::new(o.scene, SceneSource::of(&o.scene_spec), env);
        let final_shot = Shot {
            scene: o.screenshot,
            ui: o.screenshot_ui,
        };
        let script = Script::new(
            o.frames,
            final_shot,
            o.resize_script,
            o.drops,
            o.save_scene,
            o.lose_device_at,
        );
        surface.window.request_redraw();
        Ok(Viewer {
            surface,
            gpu,
            renderer,
            ui,
            shown,
            controls: Controls::default(),
            loader: Loader::new(proxy),
            script,
            shots: Screenshots::default(),
            stats: FrameStats::default(),
            fatal,
            redraw_wanted: true,
            accumulation: Accumulation::default(),
            exit: None,
        })
    }

    /// "N frames, mean X ms/frame" on stderr.
    fn report(&self) {
        let adapter = self.gpu.adapter_description();
        let settings = self.renderer.settings();
        if let Some(line) = self.stats.report(self.surface.size(), settings, &adapter) {
            eprintln!("{line}");
        }
    }

    /// How the event loop waits after this round of events.
    fn schedule(&mut self) -> ControlFlow {
        let flying = !self.controls.fly_input(self.shown.camera.mode).is_idle();
        let counted = self.script.frames.is_some();
        let busy = counted
            || self.accumulation.wants_frames(&self.ui.panel.settings)
            || self.ui.panel.continuous
            || flying
            || self.redraw_wanted
            || self.shown.has_changes()
            || self.shots.pending.is_some();
        if busy && (!self.surface.minimized || self.script.resizes_pending() || counted) {
            self.surface.window.request_redraw();
            return ControlFlow::Poll;
        }
        match self.ui.repaint_at {
            Some(t) if t <= Instant::now() => {
                self.surface.window.request_redraw();
                ControlFlow::Poll
            }
            Some(t) => ControlFlow::WaitUntil(t),
            None if self.loader.is_busy() => {
                ControlFlow::WaitUntil(Instant::now() + Duration::from_millis(100))
            }
            None => ControlFlow::Wait,
        }
    }

    fn window_event(&mut self, event: WindowEvent) {
        let response = self.ui.on_window_event(&self.surface.window, &event);
        if response.repaint {
            self.surface.window.request_redraw();
        }
        match event {
            WindowEvent::CloseRequested => self.exit = Some(Ok(())),
            WindowEvent::Resized(size) => self.resize(size),
            WindowEvent::ScaleFactorChanged { .. } => self.surface.window.request_redraw(),
            WindowEvent::RedrawRequested => self.redraw(),
            WindowEvent::DroppedFile(path) => self.open_dropped(&path),
            other => self.input_event(other, response.consumed),
        }
    }

    pub(super) fn resize(&mut self, size: PhysicalSize<u32>) {
        if let Some((w, h)) = self.surface.resize(&self.gpu, size)
            && let Err(e) = self.renderer.resize(&self.gpu, w, h)
        {
            self.ui.panel.fail(e.to_string());
        }
    }

    /// One frame: the script's step, the camera's fly step, the panel, the
    /// changes it made, then the scene and the panel into the window.
    fn redraw(&mut self) {
        self.run_script_step();
        if self.surface.minimized {
            if let Some(e) = self.script.minimised(self.stats.frames) {
                self.exit = Some(Err(e));
            }
            return;
        }
        self.script.shown();
        let start = Instant::now();
        self.redraw_wanted = false;
        self.controls.fly(&mut self.shown.camera, start);
        let ui = self.run_ui(start);
        self.apply_changes();
        let Some(frame) = self.acquire_frame() else {
            self.ui.defer(ui);
            return;
        };
        let jobs = self.ui.upload(&self.gpu, ui, self.surface.size());
        let passes = self.render_scene(&frame.view);
        let last = self
            .script
            .is_last_frame(self.loader.is_busy(), self.stats.frames);
        self.take_screenshots(last, &jobs);
        self.ui.paint(&self.gpu, &frame.view, &jobs);
        self.surface.present(&self.gpu, frame);
        self.ui.finish(jobs);
        self.stats
            .record(start.elapsed().as_secs_f64() * 1e3, passes);
        if last && self.exit.is_none() {
            self.exit = Some(self.finish_script());
        }
    }

    /// Sends what changed since the last frame to the renderer and the
    /// surface.
    fn apply_changes(&mut self) {
        let intensity = self.ui.panel.settings.environment_intensity;
        if let Err(e) = self
            .shown
            .upload_changes(&self.gpu, &mut self.renderer, intensity)
        {
            self.ui.panel.fail(e);
        }
        if *self.renderer.settings() != self.ui.panel.settings {
            self.renderer
                .set_settings(&self.gpu, &self.ui.panel.settings);
        }
        self.surface.set_vsync(&self.gpu, self.ui.panel.vsync);
    }

    /// The window's next texture, or none this time (then why decides when
    /// to try again, or ends the run).
    fn acquire_frame(&mut self) -> Option<Frame> {
        match self.surface.acquire(&self.gpu, &self.fatal) {
            Acquired::Frame(frame) => {
                self.redraw_wanted |= frame.suboptimal;
                Some(frame)
            }
            Acquired::RetryLater => {
                self.ui.repaint_at = Some(Instant::now() + Duration::from_millis(100));
                None
            }
            Acquired::RetryNow => {
                self.redraw_wanted = true;
                None
            }
            Acquired::Failed(e) => {
                self.exit = Some(Err(e));
                None
            }
        }
    }

    /// The scene, the frame of `ssdo render`, into the window's texture.
    fn render_scene(&mut self, target: &wgpu::TextureView) -> Vec<PassTime> {
        let camera = self.shown.camera.camera();
        let timing = stats::timing(&self.gpu, self.ui.panel.time_passes);
        if let Some(s) = self.accumulation.next(&self.ui.panel.settings, &camera) {
            self.renderer.set_settings(&self.gpu, &s);
        }
        self.renderer.render(
            &self.gpu,
            &camera,
            self.ui.panel.view,
            target,
            false,
            timing,
        )
    }
}

/// How many frames the viewer draws by itself once the camera and settings
/// are still, as a multiple of 1 / temporal_blend (about where the blend's
/// window stops shrinking the noise), and at most.
const STILL_FRAMES_PER_WINDOW: f32 = 2.0;
const MAX_STILL_FRAMES: u32 = 256;

/// Temporal accumulation in the viewer: every drawn frame takes the next
/// sample sets (the `frame` setting counts on from the panel's), and while
/// the camera and settings stay still the viewer keeps drawing until the
/// history has converged. Camera motion does not reset the history (the
/// temporal pass reprojects it), it only restarts the count of still frames.
#[derive(Default)]
pub struct Accumulation {
    /// Frames drawn with accumulation on: the offset of the sample sets.
    drawn: u32,
    /// Frames since the camera or the settings last changed.
    still: u32,
    last: Option<(ssdo_scene::Camera, Settings)>,
}

impl Accumulation {
    /// The settings of the next frame (`None` with accumulation off), and
    /// counts it.
    pub fn next(&mut self, panel: &Settings, camera: &ssdo_scene::Camera) -> Option<Settings> {
        if !panel.temporal {
            self.still = 0;
            self.last = None;
            return None;
        }
        let now = (*camera, *panel);
        if self.last.as_ref() == Some(&now) {
            self.still = self.still.saturating_add(1);
        } else {
            self.still = 0;
            self.last = Some(now);
        }
        self.drawn = self.drawn.wrapping_add(1);
        Some(Settings {
            frame: panel.frame.wrapping_add(self.drawn),
            ..*panel
        })
    }

    /// Whether the still image has not converged yet, so the viewer should
    /// draw another frame without being asked.
    pub fn wants_frames(&self, panel: &Settings) -> bool {
        let window = (STILL_FRAMES_PER_WINDOW / panel.temporal_blend).ceil() as u32;
        panel.temporal && self.still < window.min(MAX_STILL_FRAMES)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_still_view_draws_new_samples_until_the_blend_window_is_full() {
        let panel = Settings {
            temporal_blend: 0.25,
            frame: 10,
            ..Settings::default()
        };
        let camera = ssdo_scene::Camera::default();
        let mut a = Accumulation::default();
        let mut frames = vec![];
        while a.wants_frames(&panel) {
            frames.push(a.next(&panel, &camera).unwrap().frame);
            assert!(frames.len() < 100);
        }
        // 2 / 0.25 = 8 still frames after the first, each with new samples.
        assert_eq!(frames, (11..=19).collect::<Vec<_>>());
        // A moved camera draws again (the history itself is kept).
        let moved = ssdo_scene::Camera {
            fov_y_deg: 50.0,
            ..camera
        };
        a.next(&panel, &moved);
        assert!(a.wants_frames(&panel));
        // With accumulation off nothing changes and nothing is drawn.
        let off = Settings {
            temporal: false,
            ..panel
        };
        assert!(a.next(&off, &camera).is_none());
        assert!(!a.wants_frames(&off));
    }
}
