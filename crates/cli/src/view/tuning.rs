//! What the panel offers for each parameter: quality presets and the slider
//! range of every numeric setting, kept inside the range `Settings::set`
//! documents and accepts.

use ssdo_render::Settings;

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

const fn slider(
    key: &'static str,
    label: &'static str,
    min: f32,
    max: f32,
    logarithmic: bool,
) -> SliderRange {
    SliderRange {
        key,
        label,
        min,
        max,
        logarithmic,
    }
}

/// Largest value the radius slider offers (the setting itself has no upper
/// bound; typed values beyond it are kept).
pub const RADIUS_MAX: f32 = 50.0;

/// Every float setting of [`Settings`] with its slider. `samples` is an
/// integer slider of its own (1 to `ssdo_render::settings::MAX_SAMPLES`).
pub const SLIDERS: [SliderRange; 11] = [
    slider("radius", "radius r (world units)", 0.001, RADIUS_MAX, true),
    slider("bias", "bias (x r)", 0.0, 1.0, true),
    slider("thickness", "thickness (x r)", 0.01, 100.0, true),
    slider("bounce", "bounce strength", 0.0, 10.0, false),
    slider("distance_clamp", "distance clamp (x r)", 0.001, 1.0, true),
    slider("blur_depth", "blur depth tolerance", 0.001, 1.0, true),
    slider("blur_normal", "blur normal cosine", -1.0, 0.999, false),
    slider(
        "environment_intensity",
        "environment intensity",
        0.0,
        1000.0,
        true,
    ),
    slider("light_intensity", "light intensity", 0.0, 1000.0, true),
    slider("exposure", "exposure (EV)", -20.0, 20.0, false),
    // Not a Settings field: the sun of the built-in sky, in degrees.
    slider(
        "sun_elevation_deg",
        "sun elevation (deg)",
        -90.0,
        90.0,
        false,
    ),
];

/// The float field of `s` a slider edits (`None` for keys that are not
/// settings, such as the sky's).
pub fn field<'a>(s: &'a mut Settings, key: &str) -> Option<&'a mut f32> {
    Some(match key {
        "radius" => &mut s.radius,
        "bias" => &mut s.bias,
        "thickness" => &mut s.thickness,
        "bounce" => &mut s.bounce,
        "distance_clamp" => &mut s.distance_clamp,
        "blur_depth" => &mut s.blur_depth,
        "blur_normal" => &mut s.blur_normal,
        "environment_intensity" => &mut s.environment_intensity,
        "light_intensity" => &mut s.light_intensity,
        "exposure" => &mut s.exposure,
        _ => return None,
    })
}

/// The slider for `key`.
pub fn slider_for(key: &str) -> Option<SliderRange> {
    SLIDERS.into_iter().find(|s| s.key == key)
}
