//! What the panel offers for each parameter: quality presets, and each
//! setting's control as the parameter table (`ssdo_render::settings`)
//! declares it: its slider range, kept inside the range `Settings::set`
//! accepts, and the section it is shown in.

use ssdo_render::Settings;
use ssdo_render::settings::table::Param;
use ssdo_render::settings::{PARAMS, param};

/// A quality preset: a name and the sample count N it sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Preset {
    pub name: &'static str,
    pub samples: u32,
}

pub const PRESETS: [Preset; 4] = [
    Preset {
        name: "Low",
        samples: 8,
    },
    Preset {
        name: "Medium",
        samples: 16,
    },
    Preset {
        name: "High",
        samples: 32,
    },
    Preset {
        name: "Ultra",
        samples: 64,
    },
];

impl Preset {
    pub fn apply(&self, s: &mut Settings) {
        s.samples = self.samples;
    }

    /// The preset the settings are at, if any.
    pub fn matching(s: &Settings) -> Option<Preset> {
        PRESETS.into_iter().find(|p| p.samples == s.samples)
    }
}

/// A numeric setting's slider.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SliderRange {
    /// The name `Settings::set` knows it by.
    pub key: &'static str,
    pub label: &'static str,
    pub min: f32,
    pub max: f32,
    pub logarithmic: bool,
}

/// The sun elevation of the built-in sky, in degrees: not a setting but
/// part of the environment (`SkyParams` accepts [-90, 90]).
pub const SUN_ELEVATION: SliderRange = SliderRange {
    key: "sun_elevation_deg",
    label: "sun elevation (deg)",
    min: -90.0,
    max: 90.0,
    logarithmic: false,
};

/// The slider the parameter table gives a numeric setting.
fn slider_of(p: &Param) -> Option<SliderRange> {
    p.slider.map(|s| SliderRange {
        key: p.key,
        label: s.label,
        min: s.min,
        max: s.max,
        logarithmic: s.logarithmic,
    })
}

/// Every numeric setting's slider, in table order, then the sky's.
pub fn sliders() -> impl Iterator<Item = SliderRange> {
    PARAMS.iter().filter_map(slider_of).chain([SUN_ELEVATION])
}

/// The float field of `s` a slider edits (`None` for keys that are not
/// float settings, such as the sky's).
pub fn field<'a>(s: &'a mut Settings, key: &str) -> Option<&'a mut f32> {
    (param(key).ok()?.float_mut)(s)
}

/// The slider for `key`.
pub fn slider_for(key: &str) -> Option<SliderRange> {
    sliders().find(|s| s.key == key)
}

/// Settings the panel shows in sections of their own: method and samples
/// under "Method and view" and "Quality", the intensities and exposure with
/// the environment and the lights, the shadow settings with the lights.
pub const SHOWN_APART: [&str; 10] = [
    "method",
    "samples",
    "environment_intensity",
    "light_intensity",
    "exposure",
    "shadows",
    "shadow_resolution",
    "shadow_bias",
    "contact_shadows",
    "contact_length",
];

/// Every other setting, in table order: the "Occlusion and bounce" section,
/// where a new setting appears without further code.
pub fn estimator_params() -> impl Iterator<Item = &'static Param> {
    PARAMS.iter().filter(|p| !SHOWN_APART.contains(&p.key))
}

/// The section's "defaults" button: its settings back to their defaults,
/// the rest as they are.
pub fn reset_estimator_params(s: &mut Settings) {
    for p in estimator_params() {
        (p.write)(s, p.default_value());
    }
}

/// The label of a setting's control: its slider's, or its key in words.
pub fn label(p: &Param) -> String {
    match p.slider {
        Some(s) => s.label.to_string(),
        None => p.key.replace('_', " "),
    }
}
