//! The viewer's window: a winit event loop, a wgpu surface the renderer
//! draws into with `Renderer::render` (the frame of `ssdo render`), the
//! egui panel on top, input, file loading, screenshots and scene saving.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, mpsc};
use std::time::{Duration, Instant};

use anyhow::{Context, Result, anyhow, bail};
use glam::Vec3;
use ssdo_render::{Gpu, Method, PassTime, Renderer, Settings, Timing, View};
use ssdo_scene::{Environment, EnvironmentSource, Scene};
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::{ElementState, KeyEvent, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop, EventLoopProxy};
use winit::keyboard::{KeyCode, PhysicalKey};
use winit::window::{Window, WindowId};

use super::camera_control::{CameraControl, Mode};
use super::input::{self, Action, LightMove, Mods};
use super::panel::{self, PanelInfo, PanelState, Request};
use super::save::{self, EnvChoice, SaveInput, SceneSource};
use crate::output;

/// A scripted run (--frames) gives up when its window stays minimised this
/// long.
const MINIMISED_TIMEOUT: Duration = Duration::from_secs(10);

/// One light-move key press moves the light this fraction of the scene size.
const LIGHT_STEP: f32 = 0.02;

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

/// A scripted resize: at redraw tick `tick`, make the window `width` x
/// `height` (0 x 0: as if minimised).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ResizeStep {
    pub tick: u32,
    pub width: u32,
    pub height: u32,
}

/// Parses "TICK:WxH,TICK:WxH,...".
pub fn parse_resize_script(s: &str) -> Result<Vec<ResizeStep>, String> {
    s.split(',')
        .filter(|p| !p.trim().is_empty())
        .map(|p| {
            let bad = || format!("resize script step '{p}': expected TICK:WxH");
            let (t, size) = p.trim().split_once(':').ok_or_else(bad)?;
            let (w, h) = size.split_once('x').ok_or_else(bad)?;
            Ok(ResizeStep {
                tick: t.parse().map_err(|_| bad())?,
                width: w.parse().map_err(|_| bad())?,
                height: h.parse().map_err(|_| bad())?,
            })
        })
        .collect()
}

/// Wakes the event loop when a background load finishes.
#[derive(Debug, Clone, Copy)]
struct Wake;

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
    fn check(&mut self, el: &ActiveEventLoop) {
        let Some(v) = self.viewer.as_mut() else {
            return;
        };
        if let Some(e) = v.fatal.lock().unwrap().take() {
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

/// What a background load brings back.
enum Loaded {
    Scene {
        scene: Box<Scene>,
        source: SceneSource,
    },
    Environment {
        source: EnvironmentSource,
        path: PathBuf,
    },
}

/// Screenshots to take of the next frame.
#[derive(Default)]
struct Shot {
    scene: Option<PathBuf>,
    ui: Option<PathBuf>,
}

/// Frame times: the mean over the frames after the first (which builds
/// pipelines) and a smoothed value for the panel.
#[derive(Default)]
struct FrameStats {
    frames: u32,
    sum_after_first_ms: f64,
    first_ms: f64,
    smooth_ms: f64,
    passes: Vec<PassTime>,
}

impl FrameStats {
    fn record(&mut self, ms: f64, passes: Vec<PassTime>) {
        self.frames += 1;
        if self.frames == 1 {
            self.first_ms = ms;
            self.smooth_ms = ms;
        } else {
            self.sum_after_first_ms += ms;
            self.smooth_ms = 0.9 * self.smooth_ms + 0.1 * ms;
        }
        if passes.is_empty() {
            self.passes.clear();
        } else if passes.len() == self.passes.len()
            && passes
                .iter()
                .zip(&self.passes)
                .all(|(a, b)| a.name == b.name)
        {
            for (old, new) in self.passes.iter_mut().zip(&passes) {
                old.ms = 0.9 * old.ms + 0.1 * new.ms;
            }
        } else {
            self.passes = passes;
        }
    }

    fn mean_ms(&self) -> f64 {
        match self.frames {
            0 => 0.0,
            1 => self.first_ms,
            n => self.sum_after_first_ms / (n - 1) as f64,
        }
    }
}

struct Viewer {
    window: Arc<Window>,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    /// Present modes this surface offers.
    present_modes: Vec<wgpu::PresentMode>,
    gpu: Gpu,
    renderer: Renderer,
    egui_ctx: egui::Context,
    egui_state: egui_winit::State,
    egui_renderer: egui_wgpu::Renderer,
    panel: PanelState,

    scene: Scene,
    source: SceneSource,
    env: EnvChoice,
    camera: CameraControl,

    // Changes waiting for the next frame.
    pending_env: Option<EnvChoice>,
    lights_dirty: bool,
    shot: Option<Shot>,

    // Input.
    mods: Mods,
    held: Vec<KeyCode>,
    drag: Option<MouseButton>,
    cursor: Option<(f32, f32)>,
    last_fly: Option<Instant>,

    loader: Option<(String, mpsc::Receiver<Result<Loaded, String>>)>,
    proxy: EventLoopProxy<Wake>,

    minimized: bool,
    minimized_since: Option<Instant>,
    egui_repaint_at: Option<Instant>,
    redraw_wanted: bool,
    stats: FrameStats,
    ticks: u32,
    options_frames: Option<u32>,
    final_shot: (Option<PathBuf>, Option<PathBuf>),
    script: Vec<ResizeStep>,
    drops: Vec<PathBuf>,
    save_at_exit: Option<PathBuf>,
    screenshot_counter: u32,
    lose_device_at: Option<u32>,

    /// A device loss or GPU error reported by wgpu's callbacks.
    fatal: Arc<Mutex<Option<String>>>,
    /// Set to leave the event loop, with the outcome.
    exit: Option<Result<()>>,
}

/// The surface format: an 8-bit sRGB one when offered (the composite pass
/// then lets the hardware encode), else an 8-bit linear one (the composite
/// encodes by hand), else whatever comes first.
fn pick_format(formats: &[wgpu::TextureFormat]) -> wgpu::TextureFormat {
    use wgpu::TextureFormat as F;
    let eight_bit = |f: &F| {
        matches!(
            f,
            F::Bgra8UnormSrgb | F::Rgba8UnormSrgb | F::Bgra8Unorm | F::Rgba8Unorm
        )
    };
    formats
        .iter()
        .copied()
        .find(|f| eight_bit(f) && f.is_srgb())
        .or_else(|| formats.iter().copied().find(eight_bit))
        .unwrap_or(formats[0])
}

fn present_mode(vsync: bool) -> wgpu::PresentMode {
    if vsync {
        wgpu::PresentMode::AutoVsync
    } else {
        wgpu::PresentMode::AutoNoVsync
    }
}

/// The mode wgpu picks for an automatic one among those `offered`: vsync is
/// FifoRelaxed or Fifo, no vsync is Immediate, Mailbox or else Fifo.
fn resolved_present_mode(vsync: bool, offered: &[wgpu::PresentMode]) -> wgpu::PresentMode {
    use wgpu::PresentMode as P;
    let order: &[P] = if vsync {
        &[P::FifoRelaxed, P::Fifo]
    } else {
        &[P::Immediate, P::Mailbox, P::Fifo]
    };
    order
        .iter()
        .copied()
        .find(|m| offered.contains(m))
        .unwrap_or(P::Fifo)
}

/// The environment as a choice the panel and the scene file know.
fn env_choice_of(env: &Environment) -> EnvChoice {
    if let Some(sky) = env.sky {
        return EnvChoice::Sky(sky);
    }
    match &env.source {
        EnvironmentSource::Uniform(c) => EnvChoice::Uniform(*c),
        _ => EnvChoice::File(save::absolute(Path::new(&env.description))),
    }
}

impl Viewer {
    fn new(el: &ActiveEventLoop, o: Options, proxy: EventLoopProxy<Wake>) -> Result<Viewer> {
        let attrs = Window::default_attributes()
            .with_title(format!("ssdo view: {}", o.scene.name))
            .with_inner_size(PhysicalSize::new(o.width, o.height));
        let window = Arc::new(
            el.create_window(attrs)
                .context("cannot create the window")?,
        );
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_with_display_handle_from_env(
                Box::new(el.owned_display_handle()),
            ));
        let surface = instance
            .create_surface(window.clone())
            .context("cannot create a drawing surface for the window")?;
        let gpu = Gpu::new(instance, Some(&surface))?;

        let fatal: Arc<Mutex<Option<String>>> = Arc::default();
        {
            let fatal = fatal.clone();
            gpu.device.set_device_lost_callback(move |reason, message| {
                let mut f = fatal.lock().unwrap();
                if f.is_none() {
                    let detail = message.lines().next().unwrap_or("").to_string();
                    *f = Some(
                        format!("the GPU device was lost ({reason:?}) {detail}")
                            .trim()
                            .to_string(),
                    );
                }
            });
        }
        {
            let fatal = fatal.clone();
            gpu.device
                .on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
                    let text = match &e {
                        wgpu::Error::OutOfMemory { .. } => "out of GPU memory".to_string(),
                        other => format!(
                            "GPU error: {}",
                            other.to_string().lines().next().unwrap_or("")
                        ),
                    };
                    fatal.lock().unwrap().get_or_insert(text);
                }));
        }

        let caps = surface.get_capabilities(&gpu.adapter);
        if caps.formats.is_empty() {
            bail!(
                "the adapter {} cannot present to this window",
                gpu.adapter_description()
            );
        }
        let format = pick_format(&caps.formats);
        let size = window.inner_size();
        let max = gpu.device.limits().max_texture_dimension_2d;
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            width: size.width.clamp(1, max),
            height: size.height.clamp(1, max),
            present_mode: present_mode(o.vsync),
            desired_maximum_frame_latency: 2,
            alpha_mode: caps.alpha_modes[0],
            view_formats: vec![],
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        let minimized = size.width == 0 || size.height == 0;
        if !minimized {
            surface.configure(&gpu.device, &config);
        }
        let renderer = Renderer::new(
            &gpu,
            &o.scene,
            &o.settings,
            config.width,
            config.height,
            format,
        )?;

        let egui_ctx = egui::Context::default();
        let egui_state = egui_winit::State::new(
            egui_ctx.clone(),
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            window.theme(),
            Some(gpu.device.limits().max_texture_dimension_2d as usize),
        );
        let egui_renderer =
            egui_wgpu::Renderer::new(&gpu.device, format, egui_wgpu::RendererOptions::default());

        let env = match &o.env_override {
            Some(p) => EnvChoice::File(save::absolute(p)),
            None => env_choice_of(&o.scene.environment),
        };
        let mut panel = PanelState::new(o.settings, o.view, &env, &o.scene.name);
        panel.vsync = o.vsync;
        panel.show_panel = o.show_panel;
        panel.scene_path = o.scene_spec.clone();
        let source = SceneSource::of(&o.scene_spec);
        let camera = CameraControl::new(o.scene.camera, o.scene.bounds().diagonal());
        window.request_redraw();
        Ok(Viewer {
            window,
            surface,
            config,
            present_modes: caps.present_modes.clone(),
            gpu,
            renderer,
            egui_ctx,
            egui_state,
            egui_renderer,
            panel,
            scene: o.scene,
            source,
            env,
            camera,
            pending_env: None,
            lights_dirty: false,
            shot: None,
            mods: Mods::default(),
            held: Vec::new(),
            drag: None,
            cursor: None,
            last_fly: None,
            loader: None,
            proxy,
            minimized,
            minimized_since: None,
            egui_repaint_at: None,
            redraw_wanted: true,
            stats: FrameStats::default(),
            ticks: 0,
            options_frames: o.frames,
            final_shot: (o.screenshot, o.screenshot_ui),
            script: o.resize_script,
            drops: o.drops,
            save_at_exit: o.save_scene,
            screenshot_counter: 0,
            lose_device_at: o.lose_device_at,
            fatal,
            exit: None,
        })
    }

    /// "N frames, mean X ms/frame" on stderr.
    fn report(&self) {
        let s = &self.stats;
        if s.frames == 0 {
            return;
        }
        let mean = s.mean_ms();
        let settings = self.renderer.settings();
        eprintln!(
            "{} frames, mean {:.1} ms/frame ({:.1} fps{}) at {}x{}, {} N={}, on {}",
            s.frames,
            mean,
            if mean > 0.0 { 1000.0 / mean } else { 0.0 },
            if s.frames > 1 {
                ", first frame excluded"
            } else {
                ""
            },
            self.config.width,
            self.config.height,
            settings.method,
            settings.samples,
            self.gpu.adapter_description()
        );
    }

    fn timing(&self) -> Timing {
        if !self.panel.time_passes {
            Timing::Off
        } else if self.gpu.is_cpu() {
            Timing::WallClock
        } else if self
            .gpu
            .device
            .features()
            .contains(wgpu::Features::TIMESTAMP_QUERY)
        {
            Timing::Timestamps
        } else {
            Timing::Off
        }
    }

    /// How the event loop waits after this round of events.
    fn schedule(&mut self) -> ControlFlow {
        let flying = !input::fly_input(self.camera.mode, &self.held, self.mods.shift).is_idle();
        let scripted = !self.script.is_empty();
        let busy = self.options_frames.is_some()
            || self.panel.continuous
            || flying
            || self.redraw_wanted
            || self.pending_env.is_some()
            || self.lights_dirty
            || self.shot.is_some();
        if busy && (!self.minimized || scripted || self.options_frames.is_some()) {
            self.window.request_redraw();
            return ControlFlow::Poll;
        }
        match self.egui_repaint_at {
            Some(t) if t <= Instant::now() => {
                self.window.request_redraw();
                ControlFlow::Poll
            }
            Some(t) => ControlFlow::WaitUntil(t),
            None if self.loader.is_some() => {
                ControlFlow::WaitUntil(Instant::now() + Duration::from_millis(100))
            }
            None => ControlFlow::Wait,
        }
    }

    fn window_event(&mut self, event: WindowEvent) {
        let response = self.egui_state.on_window_event(&self.window, &event);
        if response.repaint {
            self.window.request_redraw();
        }
        match event {
            WindowEvent::CloseRequested => self.exit = Some(Ok(())),
            WindowEvent::Resized(size) => self.resize(size),
            WindowEvent::ScaleFactorChanged { .. } => self.window.request_redraw(),
            WindowEvent::RedrawRequested => self.redraw(),
            WindowEvent::DroppedFile(path) => self.open_dropped(&path),
            WindowEvent::ModifiersChanged(m) => {
                let s = m.state();
                self.mods = Mods {
                    shift: s.shift_key(),
                    ctrl: s.control_key(),
                    alt: s.alt_key(),
                };
            }
            WindowEvent::KeyboardInput { event, .. } => self.key(&event),
            WindowEvent::MouseInput { state, button, .. } => match state {
                ElementState::Pressed if !response.consumed => self.drag = Some(button),
                ElementState::Released if self.drag == Some(button) => self.drag = None,
                _ => {}
            },
            WindowEvent::CursorMoved { position, .. } => {
                let p = (position.x as f32, position.y as f32);
                if let (Some(last), Some(button)) = (self.cursor, self.drag) {
                    self.drag_by(button, p.0 - last.0, p.1 - last.1);
                }
                self.cursor = Some(p);
            }
            WindowEvent::CursorLeft { .. } => self.cursor = None,
            WindowEvent::MouseWheel { delta, .. } if !response.consumed => {
                let steps = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y,
                    MouseScrollDelta::PixelDelta(p) => p.y as f32 / 50.0,
                };
                self.camera.zoom(steps);
                self.redraw_wanted = true;
            }
            WindowEvent::Focused(false) => {
                self.held.clear();
                self.drag = None;
            }
            _ => {}
        }
    }

    fn drag_by(&mut self, button: MouseButton, dx: f32, dy: f32) {
        let height = self.config.height as f32;
        match (self.camera.mode, button) {
            (Mode::Orbit, MouseButton::Left) if self.mods.shift => self.camera.pan(dx, dy, height),
            (Mode::Orbit, MouseButton::Left) => self.camera.rotate(dx, dy),
            (Mode::Fly, MouseButton::Left | MouseButton::Right) => self.camera.look(dx, dy),
            (_, MouseButton::Middle | MouseButton::Right) => self.camera.pan(dx, dy, height),
            _ => return,
        }
        self.redraw_wanted = true;
    }

    fn key(&mut self, event: &KeyEvent) {
        let PhysicalKey::Code(code) = event.physical_key else {
            return;
        };
        if event.state == ElementState::Released {
            self.held.retain(|k| *k != code);
            return;
        }
        if self.egui_ctx.egui_wants_keyboard_input() {
            return;
        }
        if input::is_fly_key(code) && !self.held.contains(&code) {
            self.held.push(code);
        }
        let Some(action) = input::action_for_key(code, self.mods) else {
            return;
        };
        if event.repeat && !matches!(action, Action::MoveLight(..)) {
            return;
        }
        self.act(action);
        self.redraw_wanted = true;
    }

    fn act(&mut self, action: Action) {
        match action {
            Action::ToggleFly => self.camera.toggle_mode(),
            Action::ResetCamera => self.camera.reset(),
            Action::ToggleHelp => self.panel.show_help = !self.panel.show_help,
            Action::TogglePanel => self.panel.show_panel = !self.panel.show_panel,
            Action::Screenshot => self.request(Request::Screenshot {
                with_panel: self.panel.screenshot_with_panel,
            }),
            Action::NextMethod => {
                let i = Method::ALL
                    .iter()
                    .position(|m| *m == self.panel.settings.method)
                    .unwrap_or(0);
                self.panel.settings.method = Method::ALL[(i + 1) % Method::ALL.len()];
            }
            Action::NextView | Action::PreviousView => {
                let n = View::ALL.len();
                let i = View::ALL
                    .iter()
                    .position(|v| *v == self.panel.view)
                    .unwrap_or(0);
                let step = if action == Action::NextView { 1 } else { n - 1 };
                self.panel.view = View::ALL[(i + step) % n];
            }
            Action::ToggleVsync => self.panel.vsync = !self.panel.vsync,
            Action::MoveLight(m, fast) => self.move_light(m, fast),
            Action::Escape => {
                if self.panel.show_help {
                    self.panel.show_help = false;
                } else if self.camera.mode == Mode::Fly {
                    self.camera.toggle_mode();
                } else {
                    self.exit = Some(Ok(()));
                }
            }
            Action::Quit => self.exit = Some(Ok(())),
        }
    }

    fn move_light(&mut self, m: LightMove, fast: bool) {
        let up = self.camera.up;
        let (right, view_up) = self.camera.view_axes();
        let flat = |v: Vec3| (v - up * v.dot(up)).normalize_or_zero();
        let mut forward = flat(self.camera.forward());
        if forward == Vec3::ZERO {
            forward = flat(view_up);
        }
        let step = self.camera.scene_size() * LIGHT_STEP * if fast { 5.0 } else { 1.0 };
        let Some(light) = self.scene.lights.first_mut() else {
            self.panel.fail("the scene has no point light to move");
            return;
        };
        light.position += (flat(right) * m.right + forward * m.forward + up * m.up) * step;
        self.lights_dirty = true;
    }

    fn resize(&mut self, size: PhysicalSize<u32>) {
        if size.width == 0 || size.height == 0 {
            // Minimised: keep the surface as it is and draw nothing.
            self.minimized = true;
            return;
        }
        self.minimized = false;
        let max = self.gpu.device.limits().max_texture_dimension_2d;
        let (w, h) = (size.width.min(max), size.height.min(max));
        if (w, h) != (self.config.width, self.config.height) {
            self.config.width = w;
            self.config.height = h;
            if let Err(e) = self.renderer.resize(&self.gpu, w, h) {
                self.panel.fail(e.to_string());
            }
        }
        self.surface.configure(&self.gpu.device, &self.config);
        self.window.request_redraw();
    }

    fn apply_script(&mut self) {
        let due: Vec<ResizeStep> = self
            .script
            .iter()
            .copied()
            .filter(|s| s.tick == self.ticks)
            .collect();
        self.script.retain(|s| s.tick > self.ticks);
        for step in due {
            if step.width == 0 || step.height == 0 {
                // What a minimise reports on most platforms; X servers
                // refuse a real 0 x 0 window.
                self.resize(PhysicalSize::new(0, 0));
                continue;
            }
            let size = PhysicalSize::new(step.width, step.height);
            if self.minimized {
                self.resize(self.window.inner_size());
            }
            if let Some(now) = self.window.request_inner_size(size) {
                self.resize(now);
            }
        }
    }

    fn request(&mut self, r: Request) {
        match r {
            Request::Screenshot { with_panel } => {
                let path = self.next_screenshot_path();
                self.shot = Some(if with_panel {
                    Shot {
                        scene: None,
                        ui: Some(path),
                    }
                } else {
                    Shot {
                        scene: Some(path),
                        ui: None,
                    }
                });
            }
            Request::SaveScene(path) => self.save_scene(&path),
            Request::OpenScene(spec) => self.open_scene(spec),
            Request::LoadEnvironment(path) => self.open_environment(PathBuf::from(path)),
            Request::SetEnvironment(choice) => self.pending_env = Some(choice),
            Request::ResetCamera => self.camera.reset(),
            Request::ToggleMode => self.camera.toggle_mode(),
        }
    }

    fn next_screenshot_path(&mut self) -> PathBuf {
        loop {
            self.screenshot_counter += 1;
            let p = PathBuf::from(format!("ssdo-screenshot-{}.png", self.screenshot_counter));
            if !p.exists() {
                return p;
            }
        }
    }

    fn open_dropped(&mut self, path: &Path) {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase())
            .unwrap_or_default();
        match ext.as_str() {
            "toml" | "obj" | "gltf" | "glb" | "ply" | "off" => {
                self.open_scene(path.display().to_string())
            }
            "hdr" | "exr" => self.open_environment(path.to_path_buf()),
            _ if path.is_dir() => self.open_environment(path.to_path_buf()),
            _ => self.panel.fail(format!(
                "{}: not a scene (.toml .obj .gltf .glb .ply .off) or an environment (.hdr .exr or a folder)",
                path.display()
            )),
        }
        self.redraw_wanted = true;
    }

    fn spawn_load(
        &mut self,
        what: String,
        job: impl FnOnce() -> Result<Loaded, String> + Send + 'static,
    ) {
        if let Some((busy, _)) = &self.loader {
            self.panel.fail(format!("still loading {busy}"));
            return;
        }
        let (tx, rx) = mpsc::channel();
        let proxy = self.proxy.clone();
        std::thread::spawn(move || {
            let _ = tx.send(job());
            let _ = proxy.send_event(Wake);
        });
        self.loader = Some((what, rx));
    }

    fn open_scene(&mut self, spec: String) {
        if spec.is_empty() {
            self.panel
                .fail("name a scene file, a mesh or a built-in scene to open");
            return;
        }
        let what = spec.clone();
        self.spawn_load(what, move || {
            let scene = Scene::load(&spec).map_err(|e| e.to_string())?;
            Ok(Loaded::Scene {
                scene: Box::new(scene),
                source: SceneSource::of(&spec),
            })
        });
    }

    fn open_environment(&mut self, path: PathBuf) {
        if path.as_os_str().is_empty() {
            self.panel
                .fail("name an environment file (.hdr, .exr) or a folder of cube faces");
            return;
        }
        let what = path.display().to_string();
        self.spawn_load(what, move || {
            let source = ssdo_scene::loaders::load_environment(&path).map_err(|e| e.to_string())?;
            Ok(Loaded::Environment { source, path })
        });
    }

    fn poll_loader(&mut self) {
        let Some((_, rx)) = &self.loader else {
            return;
        };
        let result = match rx.try_recv() {
            Ok(r) => r,
            Err(mpsc::TryRecvError::Empty) => return,
            Err(mpsc::TryRecvError::Disconnected) => Err("the loader stopped unexpectedly".into()),
        };
        self.loader = None;
        self.redraw_wanted = true;
        match result {
            Err(e) => self.panel.fail(e),
            Ok(Loaded::Scene { scene, source }) => self.take_scene(*scene, source),
            Ok(Loaded::Environment { source, path }) => {
                self.scene.environment = Environment {
                    source,
                    sky: None,
                    intensity: self.panel.settings.environment_intensity,
                    description: path.display().to_string(),
                };
                self.env = EnvChoice::File(save::absolute(&path));
                self.panel.show_environment(&self.env);
                self.renderer
                    .set_environment(&self.gpu, &self.scene.environment);
                self.panel.note(format!("environment {}", path.display()));
            }
        }
    }

    /// Shows a newly loaded scene. The panel's settings stay, then the new
    /// scene's environment intensity and `[ssdo]` table apply on top.
    fn take_scene(&mut self, scene: Scene, source: SceneSource) {
        let mut s = self.panel.settings;
        s.environment_intensity = scene.environment.intensity;
        for (k, v) in &scene.parameters {
            if let Err(e) = s.set(k, v) {
                self.panel.fail(format!("{}: [ssdo] {e}", scene.name));
                return;
            }
        }
        self.panel.settings = s;
        self.renderer.set_scene(&self.gpu, &scene);
        self.env = env_choice_of(&scene.environment);
        self.panel.show_environment(&self.env);
        let mode = self.camera.mode;
        self.camera = CameraControl::new(scene.camera, scene.bounds().diagonal());
        self.camera.mode = mode;
        self.window.set_title(&format!("ssdo view: {}", scene.name));
        self.panel.save_path = format!("{}-saved.toml", scene.name);
        self.panel.note(format!(
            "opened {} ({} triangles)",
            scene.name,
            scene.triangle_count()
        ));
        self.scene = scene;
        self.source = source;
        self.lights_dirty = false;
    }

    fn save_scene(&mut self, path: &str) {
        match self.write_scene(Path::new(path)) {
            Ok(()) => self.panel.note(format!("saved {path}")),
            Err(e) => {
                let msg: Vec<String> = e.chain().map(|c| c.to_string()).collect();
                self.panel.fail(msg.join(": "));
            }
        }
    }

    fn write_scene(&self, path: &Path) -> Result<()> {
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
            settings: &self.panel.settings,
            source: &self.source,
        };
        let text = save::scene_toml(&input, path).map_err(anyhow::Error::msg)?;
        // Checked before it replaces anything: the file must load back to
        // the objects on screen.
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

    /// Applies what changed since the last frame to the renderer.
    fn apply_changes(&mut self) {
        if let Some(choice) = self.pending_env.take() {
            let env = match &choice {
                EnvChoice::Sky(p) => match p.validate() {
                    Ok(()) => Some(Environment::sky(*p)),
                    Err(e) => {
                        self.panel.fail(e);
                        None
                    }
                },
                EnvChoice::Uniform(c) => Some(Environment::uniform(*c)),
                EnvChoice::File(_) => None,
            };
            if let Some(mut env) = env {
                env.intensity = self.panel.settings.environment_intensity;
                self.scene.environment = env;
                self.env = choice;
                if !self.lights_dirty {
                    self.renderer
                        .set_environment(&self.gpu, &self.scene.environment);
                }
            }
        }
        if self.lights_dirty {
            // Lights only reach the GPU with the scene.
            self.renderer.set_scene(&self.gpu, &self.scene);
            self.lights_dirty = false;
        }
        if *self.renderer.settings() != self.panel.settings {
            self.renderer.set_settings(&self.gpu, &self.panel.settings);
        }
        let mode = present_mode(self.panel.vsync);
        if mode != self.config.present_mode {
            self.config.present_mode = mode;
            if !self.minimized {
                self.surface.configure(&self.gpu.device, &self.config);
            }
        }
    }

    fn run_ui(&mut self) -> egui::FullOutput {
        let raw = self.egui_state.take_egui_input(&self.window);
        let ctx = self.egui_ctx.clone();
        let light = self.scene.lights.first().map(|l| l.position);
        let unsavable = self.source.unsavable();
        let loading = self.loader.as_ref().map(|(w, _)| w.clone());
        let adapter = self.gpu.adapter_description();
        let mut requests = Vec::new();
        let output = ctx.run_ui(raw, |ui| {
            let info = PanelInfo {
                scene_name: &self.scene.name,
                adapter: &adapter,
                size: (self.config.width, self.config.height),
                mode: self.camera.mode,
                frame_ms: self.stats.smooth_ms,
                passes: &self.stats.passes,
                present_mode: resolved_present_mode(self.panel.vsync, &self.present_modes),
                vsync_choice_matters: resolved_present_mode(false, &self.present_modes)
                    != resolved_present_mode(true, &self.present_modes),
                unsavable: unsavable.as_deref(),
                loading: loading.as_deref(),
                light,
            };
            if self.panel.show_panel {
                requests.extend(panel::panel(ui.ctx(), &mut self.panel, &info));
            }
            if self.panel.show_help {
                panel::help(ui.ctx(), &mut self.panel.show_help);
            }
        });
        for r in requests {
            self.request(r);
        }
        output
    }

    fn redraw(&mut self) {
        self.ticks += 1;
        self.apply_script();
        if self.lose_device_at == Some(self.ticks) {
            self.gpu.device.destroy();
        }
        // Scripted drops go one at a time: each waits for the last load.
        if self.loader.is_none() && !self.drops.is_empty() {
            let path = self.drops.remove(0);
            self.open_dropped(&path);
        }
        if self.minimized {
            let since = *self.minimized_since.get_or_insert_with(Instant::now);
            if self.options_frames.is_some() && since.elapsed() > MINIMISED_TIMEOUT {
                self.exit = Some(Err(anyhow!(
                    "the window stayed minimised for {} s: {} of {} frames rendered",
                    MINIMISED_TIMEOUT.as_secs(),
                    self.stats.frames,
                    self.options_frames.unwrap_or(0)
                )));
            }
            return;
        }
        self.minimized_since = None;
        let start = Instant::now();
        self.redraw_wanted = false;

        // Fly movement since the last frame.
        let fly = input::fly_input(self.camera.mode, &self.held, self.mods.shift);
        if fly.is_idle() {
            self.last_fly = None;
        } else {
            let dt = self
                .last_fly
                .map_or(1.0 / 60.0, |t| t.elapsed().as_secs_f32().min(0.25));
            self.camera.fly(fly, dt);
            self.last_fly = Some(start);
        }

        let ui = self.run_ui();
        self.egui_state
            .handle_platform_output(&self.window, ui.platform_output);
        self.egui_repaint_at = ui
            .viewport_output
            .get(&egui::ViewportId::ROOT)
            .map(|v| v.repaint_delay)
            .filter(|d| *d < Duration::from_secs(3600))
            .map(|d| start + d);
        self.apply_changes();

        let (frame, suboptimal) = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t) => (t, false),
            wgpu::CurrentSurfaceTexture::Suboptimal(t) => {
                self.redraw_wanted = true;
                (t, true)
            }
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                // Try again a little later rather than spinning while hidden.
                self.egui_repaint_at = Some(Instant::now() + Duration::from_millis(100));
                return;
            }
            wgpu::CurrentSurfaceTexture::Outdated => {
                self.surface.configure(&self.gpu.device, &self.config);
                self.redraw_wanted = true;
                return;
            }
            wgpu::CurrentSurfaceTexture::Lost => {
                match self.gpu.instance.create_surface(self.window.clone()) {
                    Ok(s) => {
                        self.surface = s;
                        self.surface.configure(&self.gpu.device, &self.config);
                        self.redraw_wanted = true;
                    }
                    Err(e) => self.exit = Some(Err(anyhow!("the window's surface was lost: {e}"))),
                }
                return;
            }
            wgpu::CurrentSurfaceTexture::Validation => {
                // A lost device shows first as a surface that cannot be
                // acquired; polling delivers the loss, the better message.
                let _ = self.gpu.device.poll(wgpu::PollType::Poll);
                let lost = self.fatal.lock().unwrap().take();
                self.exit = Some(Err(match lost {
                    Some(reason) => anyhow!(reason),
                    None => {
                        anyhow!("the window's surface could not be acquired (validation error)")
                    }
                }));
                return;
            }
        };
        let target = frame
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());

        // egui's textures and buffers, for both the window and a screenshot.
        let jobs = self.egui_ctx.tessellate(ui.shapes, ui.pixels_per_point);
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [self.config.width, self.config.height],
            pixels_per_point: ui.pixels_per_point,
        };
        for (id, deltas) in &ui.textures_delta.set {
            for delta in deltas {
                self.egui_renderer
                    .update_texture(&self.gpu.device, &self.gpu.queue, *id, delta);
            }
        }
        let mut encoder = self.gpu.device.create_command_encoder(&Default::default());
        let extra = self.egui_renderer.update_buffers(
            &self.gpu.device,
            &self.gpu.queue,
            &mut encoder,
            &jobs,
            &screen,
        );
        self.gpu
            .queue
            .submit(extra.into_iter().chain([encoder.finish()]));

        // The scene: the frame of `ssdo render`, into the window.
        let camera = self.camera.camera();
        let passes = self.renderer.render(
            &self.gpu,
            &camera,
            self.panel.view,
            &target,
            false,
            self.timing(),
        );

        // A scripted run ends with the frame after its loads are done.
        let settled = self.loader.is_none() && self.drops.is_empty();
        let last = settled && matches!(self.options_frames, Some(n) if self.stats.frames + 1 >= n);
        let shot = if last {
            let (scene, ui) = self.final_shot.clone();
            (scene.is_some() || ui.is_some()).then_some(Shot { scene, ui })
        } else {
            self.shot.take()
        };
        if let Some(shot) = shot {
            if let Err(e) = self.capture(&shot, &jobs, &screen) {
                if self.options_frames.is_some() {
                    self.exit = Some(Err(e));
                } else {
                    self.panel.fail(format!("{e:#}"));
                }
            } else if !last {
                let names: Vec<String> = [&shot.scene, &shot.ui]
                    .into_iter()
                    .flatten()
                    .map(|p| p.display().to_string())
                    .collect();
                self.panel.note(format!("wrote {}", names.join(", ")));
            }
        }

        self.paint_ui(&target, &jobs, &screen);
        self.gpu.queue.present(frame);
        for id in &ui.textures_delta.free {
            self.egui_renderer.free_texture(id);
        }
        if suboptimal {
            self.surface.configure(&self.gpu.device, &self.config);
        }

        self.stats
            .record(start.elapsed().as_secs_f64() * 1e3, passes);
        if last && self.exit.is_none() {
            let saved = match self.save_at_exit.take() {
                Some(path) => self.write_scene(&path),
                None => Ok(()),
            };
            self.exit = Some(saved);
        }
    }

    fn paint_ui(
        &self,
        target: &wgpu::TextureView,
        jobs: &[egui::ClippedPrimitive],
        screen: &egui_wgpu::ScreenDescriptor,
    ) {
        let mut encoder = self.gpu.device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder
                .begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some("egui"),
                    color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                        view: target,
                        resolve_target: None,
                        depth_slice: None,
                        ops: wgpu::Operations {
                            load: wgpu::LoadOp::Load,
                            store: wgpu::StoreOp::Store,
                        },
                    })],
                    ..Default::default()
                })
                .forget_lifetime();
            self.egui_renderer.render(&mut pass, jobs, screen);
        }
        self.gpu.queue.submit([encoder.finish()]);
    }

    /// Renders the frame again into a texture that can be read back (a
    /// window's surface need not allow copies), and writes the PNGs: the
    /// scene view alone, and the scene with the panel.
    fn capture(
        &mut self,
        shot: &Shot,
        jobs: &[egui::ClippedPrimitive],
        screen: &egui_wgpu::ScreenDescriptor,
    ) -> Result<()> {
        let (w, h) = (self.config.width, self.config.height);
        let texture = self.gpu.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("screenshot"),
            size: wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: self.config.format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        let camera = self.camera.camera();
        self.renderer.render(
            &self.gpu,
            &camera,
            self.panel.view,
            &view,
            false,
            Timing::Off,
        );
        if let Some(path) = &shot.scene {
            let rgba = read_rgba(&self.gpu, &texture)?;
            output::write_png(path, w, h, &rgba)?;
        }
        if let Some(path) = &shot.ui {
            self.paint_ui(&view, jobs, screen);
            let rgba = read_rgba(&self.gpu, &texture)?;
            output::write_png(path, w, h, &rgba)?;
        }
        Ok(())
    }
}

/// A display-format texture as opaque RGBA8 (already encoded for display).
fn read_rgba(gpu: &Gpu, texture: &wgpu::Texture) -> Result<Vec<u8>> {
    use wgpu::TextureFormat as F;
    let swap = match texture.format() {
        F::Rgba8Unorm | F::Rgba8UnormSrgb => false,
        F::Bgra8Unorm | F::Bgra8UnormSrgb => true,
        other => bail!("screenshots need an 8-bit window format; this window uses {other:?}"),
    };
    let mut bytes =
        ssdo_render::readback::read_texture_bytes(gpu, texture, wgpu::TextureAspect::All);
    for px in bytes.chunks_exact_mut(4) {
        if swap {
            px.swap(0, 2);
        }
        px[3] = 255;
    }
    Ok(bytes)
}
