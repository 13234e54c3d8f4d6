//! The egui panel and the help overlay. The panel edits a [`PanelState`] in
//! place and returns the [`Request`]s that need more than a changed value
//! (files, screenshots, a new environment).

use egui::{Color32, RichText, SliderClamping, Ui};
use ssdo_render::settings::table::{Kind, Param, Value};
use ssdo_render::{Method, PassTime, Settings, View};
use ssdo_scene::SkyParams;

use super::camera_control::Mode;
use super::input::HELP;
use super::lights_panel::{self, LightEdit};
use super::save::EnvChoice;
use super::tuning::{self, PRESETS, Preset};

/// What the panel edits.
pub struct PanelState {
    pub settings: Settings,
    pub view: View,
    pub env_kind: EnvKind,
    pub sky: SkyParams,
    pub uniform: [f32; 3],
    pub env_path: String,
    pub scene_path: String,
    pub save_path: String,
    pub vsync: bool,
    pub time_passes: bool,
    /// Redraw all the time instead of on input only.
    pub continuous: bool,
    pub show_panel: bool,
    pub show_help: bool,
    pub screenshot_with_panel: bool,
    /// Last problem (shown in red) and last notice.
    pub error: Option<String>,
    pub notice: Option<String>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EnvKind {
    Sky,
    Uniform,
    File,
}

/// What the panel shows but does not edit.
pub struct PanelInfo<'a> {
    pub scene_name: &'a str,
    pub adapter: &'a str,
    pub size: (u32, u32),
    pub mode: Mode,
    pub frame_ms: f64,
    pub passes: &'a [PassTime],
    pub present_mode: wgpu::PresentMode,
    pub vsync_choice_matters: bool,
    pub unsavable: Option<&'a str>,
    pub loading: Option<&'a str>,
    pub light: Option<glam::Vec3>,
    /// The scene's lights, which the "Lights and shadows" section edits.
    pub points: &'a [ssdo_scene::PointLight],
    pub directionals: &'a [ssdo_scene::DirectionalLight],
    pub scene_size: f32,
}

/// Actions for the application.
#[derive(Debug, Clone, PartialEq)]
pub enum Request {
    Screenshot { with_panel: bool },
    SaveScene(String),
    OpenScene(String),
    SetEnvironment(EnvChoice),
    LoadEnvironment(String),
    ResetCamera,
    ToggleMode,
    EditLight(LightEdit),
}

impl PanelState {
    pub fn new(settings: Settings, view: View, env: &EnvChoice, scene_name: &str) -> PanelState {
        let mut p = PanelState {
            settings,
            view,
            env_kind: EnvKind::Sky,
            sky: SkyParams::default(),
            uniform: [1.0; 3],
            env_path: String::new(),
            scene_path: String::new(),
            save_path: format!("{scene_name}-saved.toml"),
            vsync: true,
            time_passes: true,
            continuous: false,
            show_panel: true,
            show_help: false,
            screenshot_with_panel: false,
            error: None,
            notice: None,
        };
        p.show_environment(env);
        p
    }

    /// Makes the environment controls show `env`.
    pub fn show_environment(&mut self, env: &EnvChoice) {
        match env {
            EnvChoice::Sky(s) => {
                self.env_kind = EnvKind::Sky;
                self.sky = *s;
            }
            EnvChoice::Uniform(c) => {
                self.env_kind = EnvKind::Uniform;
                self.uniform = c.to_array();
            }
            EnvChoice::File(p) => {
                self.env_kind = EnvKind::File;
                self.env_path = p.display().to_string();
            }
        }
    }

    /// Shows a problem in the panel (and on stderr, for scripted runs).
    pub fn fail(&mut self, message: impl Into<String>) {
        let message = message.into().replace('\n', " ");
        eprintln!("ssdo view: {message}");
        self.error = Some(message);
        self.notice = None;
    }

    pub fn note(&mut self, message: impl Into<String>) {
        self.notice = Some(message.into());
        self.error = None;
    }
}

fn section(ui: &mut Ui, title: &str, open: bool, add: impl FnOnce(&mut Ui)) {
    egui::CollapsingHeader::new(title)
        .default_open(open)
        .show(ui, add);
}

fn slider(ui: &mut Ui, value: &mut f32, key: &str) -> bool {
    let Some(r) = tuning::slider_for(key) else {
        return false;
    };
    let response = ui.add(
        egui::Slider::new(value, r.min..=r.max)
            .logarithmic(r.logarithmic)
            .clamping(SliderClamping::Edits)
            .text(r.label),
    );
    match ssdo_render::settings::param(key) {
        Ok(p) => response.on_hover_text(p.meaning).changed(),
        Err(_) => response.changed(),
    }
}

/// The control of one setting as the parameter table describes it: a
/// slider, a checkbox or a choice of names, its meaning on hover.
fn control(ui: &mut Ui, s: &mut Settings, param: &Param) -> Result<(), String> {
    let label = tuning::label(param);
    let chosen = match (param.kind, (param.get)(s)) {
        (Kind::Bool, Value::Bool(mut on)) => ui
            .checkbox(&mut on, label)
            .on_hover_text(param.meaning)
            .changed()
            .then_some(Value::Bool(on)),
        (Kind::Enum(names), Value::Name(mut current)) => {
            let before = current;
            ui.horizontal(|ui| {
                for &name in names {
                    ui.radio_value(&mut current, name, name);
                }
                ui.label(label).on_hover_text(param.meaning);
            });
            (current != before).then_some(Value::Name(current))
        }
        (Kind::Whole, Value::Whole(mut n)) => match tuning::slider_for(param.key) {
            Some(r) => ui
                .add(
                    egui::Slider::new(&mut n, r.min as u32..=r.max as u32)
                        .logarithmic(r.logarithmic)
                        .clamping(SliderClamping::Edits)
                        .text(r.label),
                )
                .on_hover_text(param.meaning)
                .changed()
                .then_some(Value::Whole(n)),
            None => None,
        },
        _ => {
            if let Some(v) = tuning::field(s, param.key) {
                slider(ui, v, param.key);
            }
            None
        }
    };
    match chosen {
        Some(v) => s.set_value(param.key, v),
        None => Ok(()),
    }
}

/// The whole panel, in a window at the top left.
pub fn panel(ctx: &egui::Context, p: &mut PanelState, info: &PanelInfo<'_>) -> Vec<Request> {
    let mut requests = Vec::new();
    let height = (ctx.content_rect().height() - 24.0).max(120.0);
    egui::Window::new("ssdo")
        .default_pos([8.0, 8.0])
        .default_width(320.0)
        .default_height(height)
        .max_height(height)
        .vscroll(true)
        .show(ctx, |ui| contents(ui, p, info, &mut requests));
    requests
}

fn contents(ui: &mut Ui, p: &mut PanelState, info: &PanelInfo<'_>, requests: &mut Vec<Request>) {
    ui.label(format!(
        "{}  ·  {}x{}  ·  {}",
        info.scene_name,
        info.size.0,
        info.size.1,
        match info.mode {
            Mode::Orbit => "orbit",
            Mode::Fly => "fly",
        }
    ));
    ui.label(RichText::new(info.adapter).small());
    if let Some(e) = &p.error {
        ui.colored_label(Color32::from_rgb(255, 110, 100), e);
    }
    if let Some(n) = &p.notice {
        ui.colored_label(Color32::from_rgb(140, 220, 140), n);
    }
    if let Some(what) = info.loading {
        ui.label(format!("loading {what}…"));
    }

    section(ui, "Frame", true, |ui| {
        let fps = if info.frame_ms > 0.0 {
            1000.0 / info.frame_ms
        } else {
            0.0
        };
        ui.label(format!("frame {:.1} ms ({fps:.1} fps)", info.frame_ms));
        ui.checkbox(&mut p.time_passes, "time each pass");
        if p.time_passes && !info.passes.is_empty() {
            egui::Grid::new("passes").striped(true).show(ui, |ui| {
                for t in info.passes {
                    ui.label(t.name);
                    ui.label(format!("{:.2} ms", t.ms));
                    ui.end_row();
                }
                let total: f64 = info.passes.iter().map(|t| t.ms).sum();
                ui.label(RichText::new("passes").strong());
                ui.label(RichText::new(format!("{total:.2} ms")).strong());
                ui.end_row();
            });
        }
        ui.horizontal(|ui| {
            ui.checkbox(&mut p.vsync, "vsync");
            ui.label(RichText::new(format!("{:?}", info.present_mode)).small());
        });
        if !info.vsync_choice_matters {
            ui.label(RichText::new("(this surface only offers vsync)").small());
        }
        ui.checkbox(&mut p.continuous, "redraw continuously");
    });

    section(ui, "Method and view", true, |ui| {
        ui.horizontal(|ui| {
            for m in Method::ALL {
                ui.radio_value(&mut p.settings.method, m, m.name());
            }
        });
        egui::ComboBox::from_label("view")
            .selected_text(p.view.name())
            .show_ui(ui, |ui| {
                for v in View::ALL {
                    ui.selectable_value(&mut p.view, v, v.name());
                }
            });
    });

    section(ui, "Quality", true, |ui| {
        ui.horizontal(|ui| {
            let current = Preset::matching(&p.settings);
            for preset in PRESETS {
                let label = format!("{} ({})", preset.name, preset.samples);
                if ui
                    .selectable_label(current == Some(preset), label)
                    .clicked()
                {
                    preset.apply(&mut p.settings);
                }
            }
        });
        if let Some(r) = tuning::slider_for("samples") {
            ui.add(
                egui::Slider::new(&mut p.settings.samples, r.min as u32..=r.max as u32)
                    .logarithmic(r.logarithmic)
                    .clamping(SliderClamping::Edits)
                    .text(r.label),
            );
        }
    });

    section(ui, "Occlusion and bounce", true, |ui| {
        for param in tuning::estimator_params() {
            if let Err(e) = control(ui, &mut p.settings, param) {
                p.error = Some(e);
            }
        }
        if ui.button("defaults").clicked() {
            tuning::reset_estimator_params(&mut p.settings);
        }
    });

    section(ui, "Environment", true, |ui| {
        let before = p.env_kind;
        ui.horizontal(|ui| {
            ui.radio_value(&mut p.env_kind, EnvKind::Sky, "sky");
            ui.radio_value(&mut p.env_kind, EnvKind::Uniform, "uniform");
            ui.radio_value(&mut p.env_kind, EnvKind::File, "file");
        });
        let switched = before != p.env_kind;
        match p.env_kind {
            EnvKind::Sky => {
                let mut changed = switched;
                changed |= slider(ui, &mut p.sky.sun_elevation_deg, "sun_elevation_deg");
                changed |= ui
                    .add(
                        egui::Slider::new(&mut p.sky.sun_azimuth_deg, 0.0..=360.0)
                            .clamping(SliderClamping::Edits)
                            .text("sun azimuth (deg)"),
                    )
                    .changed();
                changed |= ui
                    .add(
                        egui::Slider::new(&mut p.sky.sun_strength, 0.0..=10.0)
                            .clamping(SliderClamping::Edits)
                            .text("sun strength"),
                    )
                    .changed();
                if changed {
                    requests.push(Request::SetEnvironment(EnvChoice::Sky(p.sky)));
                }
            }
            EnvKind::Uniform => {
                let mut changed = switched;
                for (c, name) in p.uniform.iter_mut().zip(["red", "green", "blue"]) {
                    changed |= ui
                        .add(
                            egui::Slider::new(c, 0.0..=10.0)
                                .clamping(SliderClamping::Edits)
                                .text(name),
                        )
                        .changed();
                }
                if changed {
                    requests.push(Request::SetEnvironment(EnvChoice::Uniform(
                        glam::Vec3::from(p.uniform),
                    )));
                }
            }
            EnvKind::File => {
                ui.horizontal(|ui| {
                    ui.add(
                        egui::TextEdit::singleline(&mut p.env_path)
                            .hint_text(".hdr, .exr or folder"),
                    );
                    if ui.button("load").clicked() {
                        requests.push(Request::LoadEnvironment(p.env_path.trim().to_string()));
                    }
                });
            }
        }
        slider(
            ui,
            &mut p.settings.environment_intensity,
            "environment_intensity",
        );
    });

    section(ui, "Lights and exposure", true, |ui| {
        slider(ui, &mut p.settings.light_intensity, "light_intensity");
        match info.light {
            Some(l) => ui.label(format!(
                "first light at [{:.2}, {:.2}, {:.2}] (arrows, PageUp/PageDown)",
                l.x, l.y, l.z
            )),
            None => ui.label("the scene has no point light"),
        };
        for key in &tuning::SHOWN_APART[5..] {
            let shown = ssdo_render::settings::param(key)
                .and_then(|param| control(ui, &mut p.settings, param));
            if let Err(e) = shown {
                p.error = Some(e);
            }
        }
        slider(ui, &mut p.settings.exposure, "exposure");
    });

    section(ui, "Lights and shadows", false, |ui| {
        let edits =
            lights_panel::lights_section(ui, info.points, info.directionals, info.scene_size);
        requests.extend(edits.into_iter().map(Request::EditLight));
    });

    section(ui, "Camera", false, |ui| {
        ui.horizontal(|ui| {
            if ui.button("reset (R)").clicked() {
                requests.push(Request::ResetCamera);
            }
            let other = match info.mode {
                Mode::Orbit => "fly mode (F)",
                Mode::Fly => "orbit mode (F)",
            };
            if ui.button(other).clicked() {
                requests.push(Request::ToggleMode);
            }
        });
    });

    section(ui, "Files", true, |ui| {
        ui.horizontal(|ui| {
            ui.add(
                egui::TextEdit::singleline(&mut p.scene_path).hint_text("scene, mesh or built-in"),
            );
            if ui.button("open").clicked() {
                requests.push(Request::OpenScene(p.scene_path.trim().to_string()));
            }
        });
        ui.horizontal(|ui| {
            ui.add(egui::TextEdit::singleline(&mut p.save_path));
            let button = ui.add_enabled(info.unsavable.is_none(), egui::Button::new("Save scene…"));
            if let Some(why) = info.unsavable {
                button.on_disabled_hover_text(why);
            } else if button.clicked() {
                requests.push(Request::SaveScene(p.save_path.trim().to_string()));
            }
        });
        if let Some(why) = info.unsavable {
            ui.label(RichText::new(why).small());
        }
        ui.horizontal(|ui| {
            if ui.button("Screenshot (F12)").clicked() {
                requests.push(Request::Screenshot {
                    with_panel: p.screenshot_with_panel,
                });
            }
            ui.checkbox(&mut p.screenshot_with_panel, "with panel");
        });
        ui.label(
            RichText::new("Drop a scene, mesh or environment onto the window to open it.").small(),
        );
    });

    if ui.button("keys (H)").clicked() {
        p.show_help = !p.show_help;
    }
}

/// The key list, in the middle of the window.
pub fn help(ctx: &egui::Context, open: &mut bool) {
    let room = ctx.content_rect().size() - egui::vec2(24.0, 48.0);
    egui::Window::new("Keys")
        .open(open)
        .collapsible(false)
        .resizable(false)
        .max_width(room.x.max(200.0))
        .max_height(room.y.max(100.0))
        .vscroll(true)
        .anchor(egui::Align2::CENTER_CENTER, [0.0, 0.0])
        .show(ctx, |ui| {
            egui::Grid::new("keys").striped(true).show(ui, |ui| {
                for (keys, what) in HELP {
                    ui.label(RichText::new(*keys).strong());
                    ui.label(*what);
                    ui.end_row();
                }
            });
        });
}
