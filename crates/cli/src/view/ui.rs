//! The egui layer of the viewer: running the panel (panel.rs draws it) each
//! frame, applying the requests it returns, and painting it over the scene.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use ssdo_render::Gpu;
use winit::event::WindowEvent;
use winit::window::Window;

use super::app::Viewer;
use super::panel::{self, PanelInfo, PanelState, Request};

/// egui's state, its renderer and what the panel edits.
pub struct Ui {
    ctx: egui::Context,
    state: egui_winit::State,
    renderer: egui_wgpu::Renderer,
    pub panel: PanelState,
    /// When egui wants to be run again (animations, tooltips).
    pub repaint_at: Option<Instant>,
    /// Texture changes of frames that were not drawn, for the next one.
    deferred: egui::TexturesDelta,
    /// The extra views' radiance layers shown as insets, as registered
    /// with egui, and their size in pixels.
    insets: Vec<(wgpu::TextureView, egui::TextureId)>,
    inset_size: (u32, u32),
}

/// What a run of the panel produced, to be painted once a frame is
/// acquired.
pub struct UiOutput {
    shapes: Vec<egui::epaint::ClippedShape>,
    pixels_per_point: f32,
    textures: egui::TexturesDelta,
}

/// The panel, uploaded and ready to paint over the window's frame and over
/// a screenshot.
pub struct PaintJobs {
    primitives: Vec<egui::ClippedPrimitive>,
    screen: egui_wgpu::ScreenDescriptor,
    free: Vec<egui::TextureId>,
}

impl Ui {
    pub fn new(window: &Window, gpu: &Gpu, format: wgpu::TextureFormat, panel: PanelState) -> Ui {
        let ctx = egui::Context::default();
        let state = egui_winit::State::new(
            ctx.clone(),
            egui::ViewportId::ROOT,
            window,
            Some(window.scale_factor() as f32),
            window.theme(),
            Some(gpu.device.limits().max_texture_dimension_2d as usize),
        );
        let renderer =
            egui_wgpu::Renderer::new(&gpu.device, format, egui_wgpu::RendererOptions::default());
        Ui {
            ctx,
            state,
            renderer,
            panel,
            repaint_at: None,
            deferred: egui::TexturesDelta::default(),
            insets: Vec::new(),
            inset_size: (1, 1),
        }
    }

    /// Shows `layers` (the extra views' radiance, `size` pixels each) as
    /// insets, registering them with egui when they changed (the renderer
    /// makes new ones when `extra_views` or the size changes).
    pub fn sync_insets(&mut self, gpu: &Gpu, layers: &[wgpu::TextureView], size: (u32, u32)) {
        let same = layers.len() == self.insets.len()
            && layers.iter().zip(&self.insets).all(|(a, (b, _))| a == b);
        if same {
            return;
        }
        for (_, id) in self.insets.drain(..) {
            self.renderer.free_texture(&id);
        }
        for view in layers {
            let id =
                self.renderer
                    .register_native_texture(&gpu.device, view, wgpu::FilterMode::Linear);
            self.insets.push((view.clone(), id));
        }
        self.inset_size = size;
    }

    pub fn on_window_event(
        &mut self,
        window: &Window,
        event: &WindowEvent,
    ) -> egui_winit::EventResponse {
        self.state.on_window_event(window, event)
    }

    /// Whether a text field has the keyboard (keys then type, not act).
    pub fn wants_keyboard(&self) -> bool {
        self.ctx.egui_wants_keyboard_input()
    }

    /// Runs the panel and the help for one frame begun at `start`.
    fn run(
        &mut self,
        window: &Window,
        info: &PanelInfo<'_>,
        start: Instant,
    ) -> (UiOutput, Vec<Request>) {
        let raw = self.state.take_egui_input(window);
        let ctx = self.ctx.clone();
        let mut requests = Vec::new();
        let output = ctx.run_ui(raw, |ui| {
            if self.panel.show_panel {
                requests.extend(panel::panel(ui.ctx(), &mut self.panel, info));
            }
            if self.panel.show_help {
                panel::help(ui.ctx(), &mut self.panel.show_help);
            }
            if self.panel.show_panel && !self.insets.is_empty() {
                self.show_insets(ui.ctx());
            }
        });
        self.state
            .handle_platform_output(window, output.platform_output);
        self.repaint_at = output
            .viewport_output
            .get(&egui::ViewportId::ROOT)
            .map(|v| v.repaint_delay)
            .filter(|d| *d < Duration::from_secs(3600))
            .map(|d| start + d);
        let mut textures = std::mem::take(&mut self.deferred);
        textures.append(output.textures_delta);
        let out = UiOutput {
            shapes: output.shapes,
            pixels_per_point: output.pixels_per_point,
            textures,
        };
        (out, requests)
    }

    /// The extra views' radiance (linear, as the bounce reads it) in a row
    /// along the window's bottom-right corner, 160 points wide each: the
    /// panel opens at the left, so the insets never cover it.
    fn show_insets(&self, ctx: &egui::Context) {
        let (w, h) = self.inset_size;
        let size = egui::vec2(160.0, 160.0 * h as f32 / w.max(1) as f32);
        egui::Area::new(egui::Id::unique("extra views"))
            .anchor(egui::Align2::RIGHT_BOTTOM, egui::vec2(-8.0, -8.0))
            .interactable(false)
            .show(ctx, |ui| {
                ui.horizontal(|ui| {
                    for (k, (_, id)) in self.insets.iter().enumerate() {
                        ui.vertical(|ui| {
                            ui.image((*id, size));
                            ui.small(format!("extra view {}", k + 1));
                        });
                    }
                });
            });
    }

    /// Tessellates the panel and uploads its textures and buffers for a
    /// `size` frame.
    pub fn upload(&mut self, gpu: &Gpu, mut out: UiOutput, size: (u32, u32)) -> PaintJobs {
        let set = std::mem::take(&mut out.textures.set);
        let free = std::mem::take(&mut out.textures.free);
        let primitives = self.ctx.tessellate(out.shapes, out.pixels_per_point);
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [size.0, size.1],
            pixels_per_point: out.pixels_per_point,
        };
        for (id, deltas) in &set {
            for delta in deltas {
                self.renderer
                    .update_texture(&gpu.device, &gpu.queue, *id, delta);
            }
        }
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        let extra = self.renderer.update_buffers(
            &gpu.device,
            &gpu.queue,
            &mut encoder,
            &primitives,
            &screen,
        );
        gpu.queue
            .submit(extra.into_iter().chain([encoder.finish()]));
        PaintJobs {
            primitives,
            screen,
            free: free.into_iter().collect(),
        }
    }

    /// Paints the panel over what `target` holds.
    pub fn paint(&self, gpu: &Gpu, target: &wgpu::TextureView, jobs: &PaintJobs) {
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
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
            self.renderer
                .render(&mut pass, &jobs.primitives, &jobs.screen);
        }
        gpu.queue.submit([encoder.finish()]);
    }

    /// A run whose frame could not be acquired: its texture changes (the
    /// font atlas is sent only once) wait for the next frame.
    pub fn defer(&mut self, out: UiOutput) {
        self.deferred.append(out.textures);
    }

    /// Frees the textures egui no longer needs, once the frame is shown.
    pub fn finish(&mut self, jobs: PaintJobs) {
        for id in &jobs.free {
            self.renderer.free_texture(id);
        }
    }
}

impl Drop for Ui {
    fn drop(&mut self) {
        // Changes never drawn because the window closed first.
        self.deferred.clear();
    }
}

impl Viewer {
    /// Runs the panel with what it shows of the viewer, then applies its
    /// requests.
    pub(super) fn run_ui(&mut self, start: Instant) -> UiOutput {
        let views = self.renderer.extra_views();
        let layers = &views.radiance.layers[..views.count as usize];
        self.ui
            .sync_insets(&self.gpu, layers, (views.width, views.height));
        let adapter = self.gpu.adapter_description();
        let unsavable = self.shown.source.unsavable();
        let info = PanelInfo {
            scene_name: &self.shown.scene.name,
            adapter: &adapter,
            size: self.surface.size(),
            mode: self.shown.camera.mode,
            frame_ms: self.stats.smooth_ms,
            passes: &self.stats.passes,
            present_mode: self.surface.present_mode(self.ui.panel.vsync),
            vsync_choice_matters: self.surface.vsync_choice_matters(),
            unsavable: unsavable.as_deref(),
            loading: self.loader.busy(),
            light: self.shown.scene.lights.first().map(|l| l.position),
            points: &self.shown.scene.lights,
            directionals: &self.shown.scene.directional_lights,
            scene_size: self.shown.camera.scene_size(),
        };
        let (output, requests) = self.ui.run(&self.surface.window, &info, start);
        for r in requests {
            self.request(r);
        }
        output
    }

    /// Does what a panel button or the keyboard asked for.
    pub(super) fn request(&mut self, r: Request) {
        match r {
            Request::Screenshot { with_panel } => self.shots.request(with_panel),
            Request::SaveScene(path) => self.save_scene(&path),
            Request::OpenScene(spec) => self.open_scene(spec),
            Request::LoadEnvironment(path) => self.open_environment(PathBuf::from(path)),
            Request::SetEnvironment(choice) => self.shown.pending_env = Some(choice),
            Request::ResetCamera => self.shown.camera.reset(),
            Request::ToggleMode => self.shown.camera.toggle_mode(),
            Request::EditLight(edit) => {
                if let Err(e) = super::lights_panel::apply(&mut self.shown, edit) {
                    self.ui.panel.fail(e);
                }
            }
        }
    }

    fn save_scene(&mut self, path: &str) {
        match self
            .shown
            .write(std::path::Path::new(path), &self.ui.panel.settings)
        {
            Ok(()) => self.ui.panel.note(format!("saved {path}")),
            Err(e) => {
                let msg: Vec<String> = e.chain().map(|c| c.to_string()).collect();
                self.ui.panel.fail(msg.join(": "));
            }
        }
    }
}
