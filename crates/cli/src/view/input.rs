//! Key bindings of the viewer: a pure mapping from keys to actions, and the
//! help text built from the same table, so the overlay cannot drift from
//! what the keys do. Keys are physical positions (WASD stays WASD on any
//! layout).

use ssdo_render::View;
use winit::keyboard::KeyCode;

use super::camera_control::{FlyInput, Mode};

/// Modifier keys held with a key.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Mods {
    pub shift: bool,
    pub ctrl: bool,
    pub alt: bool,
}

/// Where a light-move key pushes the first point light: `right` along the
/// view's right projected on the ground, `forward` along the view direction
/// projected on the ground, `up` along the world up axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LightMove {
    pub right: f32,
    pub forward: f32,
    pub up: f32,
}

/// What a key press does (on press, not while held: fly movement is read
/// from the held keys, see [`fly_input`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Action {
    ToggleFly,
    ResetCamera,
    ToggleHelp,
    TogglePanel,
    Screenshot,
    /// Cycle the ambient method ssdo → ssao → vb → none.
    NextMethod,
    /// Next (or, with shift, previous) view of `View::ALL`.
    NextView,
    PreviousView,
    /// Show this view (the number keys: 1 the first of `View::ALL`, ..., 0
    /// the tenth).
    SelectView(View),
    ToggleVsync,
    /// Move the first point light by one step (shift: five steps).
    MoveLight(LightMove, bool),
    /// Leave fly mode, or close the help; quits from orbit mode.
    Escape,
    Quit,
}

/// The action bound to `key` with `mods`, if any. Movement keys of fly mode
/// (W A S D Q E) map to nothing here.
pub fn action_for_key(key: KeyCode, mods: Mods) -> Option<Action> {
    let light = |right: f32, forward: f32, up: f32| {
        Some(Action::MoveLight(
            LightMove { right, forward, up },
            mods.shift,
        ))
    };
    if let Some(view) = number_key(key).and_then(|n| View::ALL.get(n)) {
        return Some(Action::SelectView(*view));
    }
    match key {
        KeyCode::KeyQ if mods.ctrl => Some(Action::Quit),
        KeyCode::KeyF if !mods.ctrl => Some(Action::ToggleFly),
        KeyCode::KeyR if !mods.ctrl => Some(Action::ResetCamera),
        KeyCode::KeyH | KeyCode::F1 => Some(Action::ToggleHelp),
        KeyCode::Tab => Some(Action::TogglePanel),
        KeyCode::F12 => Some(Action::Screenshot),
        KeyCode::KeyM => Some(Action::NextMethod),
        KeyCode::KeyV if mods.shift => Some(Action::PreviousView),
        KeyCode::KeyV => Some(Action::NextView),
        KeyCode::KeyY => Some(Action::ToggleVsync),
        KeyCode::ArrowLeft => light(-1.0, 0.0, 0.0),
        KeyCode::ArrowRight => light(1.0, 0.0, 0.0),
        KeyCode::ArrowUp => light(0.0, 1.0, 0.0),
        KeyCode::ArrowDown => light(0.0, -1.0, 0.0),
        KeyCode::PageUp => light(0.0, 0.0, 1.0),
        KeyCode::PageDown => light(0.0, 0.0, -1.0),
        KeyCode::Escape => Some(Action::Escape),
        _ => None,
    }
}

/// The view index of a number key of the main row: 1 is 0, ..., 9 is 8 and
/// 0 is 9, as the keys lie on the keyboard.
fn number_key(key: KeyCode) -> Option<usize> {
    const DIGITS: [KeyCode; 10] = [
        KeyCode::Digit1,
        KeyCode::Digit2,
        KeyCode::Digit3,
        KeyCode::Digit4,
        KeyCode::Digit5,
        KeyCode::Digit6,
        KeyCode::Digit7,
        KeyCode::Digit8,
        KeyCode::Digit9,
        KeyCode::Digit0,
    ];
    DIGITS.iter().position(|k| *k == key)
}

/// The fly movement from the keys currently held: W/S forward/back, A/D
/// left/right, E/Q up/down, shift faster. Zero in orbit mode.
pub fn fly_input(mode: Mode, held: &[KeyCode], shift: bool) -> FlyInput {
    if mode != Mode::Fly {
        return FlyInput::default();
    }
    let on = |k: KeyCode| if held.contains(&k) { 1.0 } else { 0.0 };
    FlyInput {
        forward: on(KeyCode::KeyW) - on(KeyCode::KeyS),
        right: on(KeyCode::KeyD) - on(KeyCode::KeyA),
        up: on(KeyCode::KeyE) - on(KeyCode::KeyQ),
        fast: shift,
    }
}

/// Whether `key` is one of the held fly-movement keys.
pub fn is_fly_key(key: KeyCode) -> bool {
    matches!(
        key,
        KeyCode::KeyW
            | KeyCode::KeyA
            | KeyCode::KeyS
            | KeyCode::KeyD
            | KeyCode::KeyQ
            | KeyCode::KeyE
    )
}

/// The help overlay: (keys, what they do), mouse included.
pub const HELP: &[(&str, &str)] = &[
    (
        "left drag",
        "orbit: rotate around the target / fly: look around",
    ),
    ("right drag", "orbit: pan / fly: look around"),
    ("middle drag", "pan"),
    ("shift + left drag", "pan (orbit mode)"),
    ("wheel", "zoom towards the target"),
    ("F", "toggle orbit / fly mode"),
    ("W A S D", "fly: forward, left, back, right"),
    ("Q / E", "fly: down / up"),
    ("shift", "fly: four times faster"),
    ("R", "reset the camera to the scene's"),
    (
        "arrow keys",
        "move the first light left/right/away/nearer (shift: 5x)",
    ),
    (
        "PageUp / PageDown",
        "move the first light up / down (shift: 5x)",
    ),
    ("M", "next method: ssdo, ssao, vb, none"),
    ("V / shift + V", "next / previous view"),
    (
        "1 ... 9, 0",
        "view: 1 final, 2 albedo, 3 normal, 4 depth, 5 light, 6 direct, 7 direct-raw, 8 indirect, 9 indirect-raw, 0 ambient",
    ),
    ("Y", "vsync on / off"),
    ("F12", "screenshot of the scene (ssdo-screenshot-<n>.png)"),
    ("Tab", "hide / show the panel"),
    ("H or F1", "this help"),
    ("Esc", "close the help, leave fly mode, or quit"),
    ("ctrl + Q", "quit"),
    (
        "drop a file",
        ".toml/.obj/.gltf/.glb/.ply/.off: open; .hdr/.exr/folder: environment",
    ),
];

/// The key list as plain text, for `ssdo view --help`.
pub fn help_text() -> String {
    let width = HELP.iter().map(|(k, _)| k.len()).max().unwrap_or(0);
    let mut text = String::from("Keys and mouse (H or F1 in the window shows them too):\n");
    for (keys, what) in HELP {
        text.push_str(&format!("  {keys:width$}  {what}\n"));
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn number_keys_select_the_views_in_keyboard_order() {
        let none = Mods::default();
        let expected = [
            (KeyCode::Digit1, View::Final),
            (KeyCode::Digit2, View::Albedo),
            (KeyCode::Digit3, View::Normal),
            (KeyCode::Digit4, View::Depth),
            (KeyCode::Digit5, View::Light),
            (KeyCode::Digit6, View::Direct),
            (KeyCode::Digit7, View::DirectRaw),
            (KeyCode::Digit8, View::Indirect),
            (KeyCode::Digit9, View::IndirectRaw),
            (KeyCode::Digit0, View::Ambient),
        ];
        for (key, view) in expected {
            assert_eq!(
                action_for_key(key, none),
                Some(Action::SelectView(view)),
                "{key:?}"
            );
        }
        // V still cycles.
        assert_eq!(action_for_key(KeyCode::KeyV, none), Some(Action::NextView));
    }

    #[test]
    fn the_help_names_the_view_of_every_number_key() {
        let (_, what) = HELP
            .iter()
            .find(|(k, _)| k.starts_with("1 "))
            .expect("a help line for the number keys");
        for (digit, view) in ["1", "2", "3", "4", "5", "6", "7", "8", "9", "0"]
            .iter()
            .zip(View::ALL)
        {
            let entry = format!("{digit} {}", view.name());
            assert!(what.contains(&entry), "help lacks '{entry}': {what}");
        }
    }
}
