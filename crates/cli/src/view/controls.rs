//! The viewer's keyboard and mouse: which keys and buttons are held, the
//! camera moves a drag, the wheel and the fly keys make, and what each
//! key's action does (input.rs maps the keys to the actions).

use std::time::Instant;

use ssdo_render::{Method, View};
use winit::event::{ElementState, KeyEvent, MouseButton, MouseScrollDelta, WindowEvent};
use winit::keyboard::{KeyCode, PhysicalKey};

use super::app::Viewer;
use super::camera_control::{CameraControl, FlyInput, Mode};
use super::input::{self, Action, Mods};
use super::panel::Request;

/// What is held down, and where the cursor was.
#[derive(Default)]
pub struct Controls {
    mods: Mods,
    held: Vec<KeyCode>,
    drag: Option<MouseButton>,
    cursor: Option<(f32, f32)>,
    /// When the fly keys last moved the camera.
    last_fly: Option<Instant>,
}

impl Controls {
    /// The fly movement the held keys ask for in `mode`.
    pub fn fly_input(&self, mode: Mode) -> FlyInput {
        input::fly_input(mode, &self.held, self.mods.shift)
    }

    /// Moves `camera` by the fly keys held since the last frame (a first
    /// step counts as a 60th of a second, a long pause as a quarter).
    pub fn fly(&mut self, camera: &mut CameraControl, now: Instant) {
        let fly = self.fly_input(camera.mode);
        if fly.is_idle() {
            self.last_fly = None;
        } else {
            let dt = self
                .last_fly
                .map_or(1.0 / 60.0, |t| t.elapsed().as_secs_f32().min(0.25));
            camera.fly(fly, dt);
            self.last_fly = Some(now);
        }
    }

    /// A key went down or up. Returns the action to run: none on release,
    /// while a text field has the keyboard (`ui_has_keyboard`), or on a
    /// repeat of anything but a light move.
    fn key(&mut self, event: &KeyEvent, ui_has_keyboard: bool) -> Option<Action> {
        let PhysicalKey::Code(code) = event.physical_key else {
            return None;
        };
        if event.state == ElementState::Released {
            self.held.retain(|k| *k != code);
            return None;
        }
        if ui_has_keyboard {
            return None;
        }
        if input::is_fly_key(code) && !self.held.contains(&code) {
            self.held.push(code);
        }
        let action = input::action_for_key(code, self.mods)?;
        if event.repeat && !matches!(action, Action::MoveLight(..)) {
            return None;
        }
        Some(action)
    }
}

/// Moves `camera` for a drag of (dx, dy) pixels with `button` in a
/// viewport `height` pixels tall. Returns whether it moved.
fn drag_camera(
    camera: &mut CameraControl,
    button: MouseButton,
    shift: bool,
    (dx, dy): (f32, f32),
    height: f32,
) -> bool {
    match (camera.mode, button) {
        (Mode::Orbit, MouseButton::Left) if shift => camera.pan(dx, dy, height),
        (Mode::Orbit, MouseButton::Left) => camera.rotate(dx, dy),
        (Mode::Fly, MouseButton::Left | MouseButton::Right) => camera.look(dx, dy),
        (_, MouseButton::Middle | MouseButton::Right) => camera.pan(dx, dy, height),
        _ => return false,
    }
    true
}

/// Wheel steps of a scroll (a pixel scroll of 50 pixels is one step).
fn wheel_steps(delta: MouseScrollDelta) -> f32 {
    match delta {
        MouseScrollDelta::LineDelta(_, y) => y,
        MouseScrollDelta::PixelDelta(p) => p.y as f32 / 50.0,
    }
}

/// The view `step` places after `view` in `View::ALL`, wrapping around.
fn view_after(view: View, step: isize) -> View {
    let n = View::ALL.len() as isize;
    let i = View::ALL.iter().position(|v| *v == view).unwrap_or(0) as isize;
    View::ALL[(i + step).rem_euclid(n) as usize]
}

impl Viewer {
    /// Keyboard and mouse events; `consumed`: egui used the event.
    pub(super) fn input_event(&mut self, event: WindowEvent, consumed: bool) {
        let c = &mut self.controls;
        match event {
            WindowEvent::ModifiersChanged(m) => {
                let s = m.state();
                c.mods = Mods {
                    shift: s.shift_key(),
                    ctrl: s.control_key(),
                    alt: s.alt_key(),
                };
            }
            WindowEvent::KeyboardInput { event, .. } => {
                if let Some(action) = c.key(&event, self.ui.wants_keyboard()) {
                    self.act(action);
                    self.redraw_wanted = true;
                }
            }
            WindowEvent::MouseInput { state, button, .. } => match state {
                ElementState::Pressed if !consumed => c.drag = Some(button),
                ElementState::Released if c.drag == Some(button) => c.drag = None,
                _ => {}
            },
            WindowEvent::CursorMoved { position, .. } => {
                let p = (position.x as f32, position.y as f32);
                if let (Some(last), Some(button)) = (c.cursor, c.drag) {
                    let height = self.surface.size().1 as f32;
                    let delta = (p.0 - last.0, p.1 - last.1);
                    let camera = &mut self.shown.camera;
                    if drag_camera(camera, button, c.mods.shift, delta, height) {
                        self.redraw_wanted = true;
                    }
                }
                c.cursor = Some(p);
            }
            WindowEvent::CursorLeft { .. } => c.cursor = None,
            WindowEvent::MouseWheel { delta, .. } if !consumed => {
                self.shown.camera.zoom(wheel_steps(delta));
                self.redraw_wanted = true;
            }
            WindowEvent::Focused(false) => {
                c.held.clear();
                c.drag = None;
            }
            _ => {}
        }
    }

    fn act(&mut self, action: Action) {
        let panel = &mut self.ui.panel;
        let camera = &mut self.shown.camera;
        match action {
            Action::ToggleFly => camera.toggle_mode(),
            Action::ResetCamera => camera.reset(),
            Action::ToggleHelp => panel.show_help = !panel.show_help,
            Action::TogglePanel => panel.show_panel = !panel.show_panel,
            Action::Screenshot => {
                let with_panel = panel.screenshot_with_panel;
                self.request(Request::Screenshot { with_panel });
            }
            Action::NextMethod => {
                let i = Method::ALL
                    .iter()
                    .position(|m| *m == panel.settings.method)
                    .unwrap_or(0);
                panel.settings.method = Method::ALL[(i + 1) % Method::ALL.len()];
            }
            Action::NextView => panel.view = view_after(panel.view, 1),
            Action::PreviousView => panel.view = view_after(panel.view, -1),
            Action::SelectView(view) => panel.view = view,
            Action::ToggleVsync => panel.vsync = !panel.vsync,
            Action::MoveLight(m, fast) => {
                if let Err(e) = self.shown.move_light(m, fast) {
                    self.ui.panel.fail(e);
                }
            }
            Action::Escape => {
                if panel.show_help {
                    panel.show_help = false;
                } else if camera.mode == Mode::Fly {
                    camera.toggle_mode();
                } else {
                    self.exit = Some(Ok(()));
                }
            }
            Action::Quit => self.exit = Some(Ok(())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn views_cycle_both_ways_and_wrap() {
        let last = *View::ALL.last().unwrap();
        assert_eq!(view_after(View::Final, 1), View::ALL[1]);
        assert_eq!(view_after(View::Final, -1), last);
        assert_eq!(view_after(last, 1), View::Final);
    }

    #[test]
    fn a_pixel_scroll_of_50_pixels_is_one_wheel_step() {
        assert_eq!(wheel_steps(MouseScrollDelta::LineDelta(0.0, -2.0)), -2.0);
        let px = winit::dpi::PhysicalPosition::new(0.0, 100.0);
        assert_eq!(wheel_steps(MouseScrollDelta::PixelDelta(px)), 2.0);
    }
}
