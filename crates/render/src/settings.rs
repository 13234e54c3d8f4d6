//! Every parameter of the frame in one plain struct, with its unit, default
//! and range. The scene file's `[ssdo]` table and `--set key=value` both go
//! through [`Settings::set`], so they accept the same names and reject the
//! same mistakes.

use std::fmt;
use std::str::FromStr;

/// Which ambient estimator replaces passes 3 to 6.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Method {
    /// Screen-space directional occlusion with one bounce.
    Ssdo,
    /// Hemisphere-kernel ambient occlusion times SH irradiance.
    Ssao,
    /// Unoccluded environment light (SH irradiance).
    None,
}

impl Method {
    pub const ALL: [Method; 3] = [Method::Ssdo, Method::Ssao, Method::None];
    pub fn name(self) -> &'static str {
        match self {
            Method::Ssdo => "ssdo",
            Method::Ssao => "ssao",
            Method::None => "none",
        }
    }
}

impl FromStr for Method {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Method::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| format!("unknown method '{s}' (known: ssdo, ssao, none)"))
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// How SSDO reads the environment radiance of an occluded direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Lookup {
    /// `cube` on GPUs, `sh` on CPU rasterisers (lavapipe), where every
    /// per-sample texture read costs about as much as a whole SSAO sample.
    Auto,
    /// The prefiltered cube-map level whose texel solid angle is 2π/N,
    /// filtered (trilinear, seamless) at each lookup.
    Cube,
    /// The same level resampled into a 64 x 64 octahedral map over view-space
    /// directions (rebuilt each frame), read at the nearest texel: one plain texel read.
    Map,
    /// The environment's order-2 spherical-harmonic radiance, the same
    /// projection the unoccluded part E(n)/π comes from. It is a quadratic
    /// polynomial in the direction, so the occluded sum needs only the
    /// occlusion-weighted moments of the sample directions, evaluated once
    /// per pixel: no texture read per sample. Smoother than the cube level
    /// (lobes of about 90 degrees instead of the 2π/N cone).
    Sh,
}

impl Lookup {
    pub const ALL: [Lookup; 4] = [Lookup::Auto, Lookup::Cube, Lookup::Map, Lookup::Sh];
    pub fn name(self) -> &'static str {
        match self {
            Lookup::Auto => "auto",
            Lookup::Cube => "cube",
            Lookup::Map => "map",
            Lookup::Sh => "sh",
        }
    }
    /// The lookup used on an adapter that is (`cpu_adapter`) or is not a
    /// CPU rasteriser: never `Auto`.
    pub fn resolve(self, cpu_adapter: bool) -> Lookup {
        match self {
            Lookup::Auto if cpu_adapter => Lookup::Sh,
            Lookup::Auto => Lookup::Cube,
            other => other,
        }
    }
    /// Its index in the shaders: the pipeline constant `LOOKUP`, `LOOKUP_*`.
    pub fn shader_index(self) -> u32 {
        match self {
            Lookup::Auto | Lookup::Cube => 0,
            Lookup::Map => 1,
            Lookup::Sh => 2,
        }
    }
}

impl FromStr for Lookup {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Lookup::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| format!("unknown lookup '{s}' (known: auto, cube, map, sh)"))
    }
}

impl fmt::Display for Lookup {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The resolution the one-bounce pass samples at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Resolution {
    /// Every pixel.
    Full,
    /// One pixel of each 2 x 2 block (its top-left one), blurred at that
    /// resolution and brought back to every pixel by a geometry-aware 2 x 2
    /// upsampling: a quarter of the samples for a term that varies slowly.
    Half,
}

impl Resolution {
    pub const ALL: [Resolution; 2] = [Resolution::Full, Resolution::Half];
    pub fn name(self) -> &'static str {
        match self {
            Resolution::Full => "full",
            Resolution::Half => "half",
        }
    }
    /// Full-resolution pixels per sampled pixel along each axis.
    pub fn stride(self) -> u32 {
        match self {
            Resolution::Full => 1,
            Resolution::Half => 2,
        }
    }
}

impl FromStr for Resolution {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Resolution::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| format!("unknown resolution '{s}' (known: full, half)"))
    }
}

impl fmt::Display for Resolution {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// What the composite pass shows (DESIGN.md section 4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum View {
    /// light + ambient on geometry, the sky elsewhere.
    Final,
    Albedo,
    /// View-space normal.
    Normal,
    /// View-space distance along -Z, world units (0 where no geometry).
    Depth,
    /// Point lights, Blinn-Phong diffuse + specular.
    Light,
    /// The method's environment term, blurred.
    Direct,
    DirectRaw,
    /// One bounce (SSDO only), blurred.
    Indirect,
    IndirectRaw,
    /// Everything the method adds to `light`: direct + indirect.
    Ambient,
    Sky,
}

impl View {
    pub const ALL: [View; 11] = [
        View::Final,
        View::Albedo,
        View::Normal,
        View::Depth,
        View::Light,
        View::Direct,
        View::DirectRaw,
        View::Indirect,
        View::IndirectRaw,
        View::Ambient,
        View::Sky,
    ];
    pub fn name(self) -> &'static str {
        match self {
            View::Final => "final",
            View::Albedo => "albedo",
            View::Normal => "normal",
            View::Depth => "depth",
            View::Light => "light",
            View::Direct => "direct",
            View::DirectRaw => "direct-raw",
            View::Indirect => "indirect",
            View::IndirectRaw => "indirect-raw",
            View::Ambient => "ambient",
            View::Sky => "sky",
        }
    }
    /// Views that hold data rather than radiance: shown without exposure and
    /// tonemapping.
    pub fn is_data(self) -> bool {
        matches!(self, View::Albedo | View::Normal | View::Depth)
    }
    /// Index the composite shader switches on.
    pub(crate) fn index(self) -> u32 {
        View::ALL.iter().position(|v| *v == self).unwrap() as u32
    }
}

impl FromStr for View {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        View::ALL
            .into_iter()
            .find(|v| v.name() == s)
            .ok_or_else(|| {
                let names: Vec<_> = View::ALL.iter().map(|v| v.name()).collect();
                format!("unknown view '{s}' (known: {})", names.join(", "))
            })
    }
}

impl fmt::Display for View {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// All parameters of a frame. Lengths marked "× radius" scale with the
/// sampling radius, so one set of defaults fits scenes of any unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Ambient estimator. Default `ssdo`.
    pub method: Method,
    /// Samples per pixel N, in [1, 256]. Default 16.
    pub samples: u32,
    /// Sampling radius r, world units, > 0. Default 0.7 (built-in scenes and
    /// framed meshes are a few units across; chosen against the reference,
    /// docs/quality.md).
    pub radius: f32,
    /// Bias of the occlusion test, × radius, in [0, 1]. A sample starts to
    /// occlude when it lies more than this behind the visible surface and
    /// that surface rises more than this above the receiver's tangent plane;
    /// it occludes fully at twice this. Default 0.005.
    pub bias: f32,
    /// Occluder thickness, × radius, in (0, 100]. A sample lying `gap` behind
    /// the visible surface occludes fully while gap ≤ thickness, fading
    /// linearly to nothing at 2 × thickness: a surface far in front of the
    /// sample is a separate foreground object, not an occluder (no halos).
    /// Default 1.0.
    pub thickness: f32,
    /// Strength of the one-bounce indirect light, in [0, 10]; 1 is the
    /// physical value of the sender-patch estimate. Default 1.0.
    pub bounce: f32,
    /// Lower clamp of the receiver-sender distance in the form factor,
    /// × radius, in (0, 1]. Keeps close senders from blowing up. Default 0.1.
    pub distance_clamp: f32,
    /// Blur depth tolerance: a neighbour whose distance from the centre
    /// pixel's tangent plane exceeds this fraction of the centre's view depth
    /// gets no weight. In (0, 1]. Default 0.02.
    pub blur_depth: f32,
    /// Blur normal tolerance: neighbours whose normal makes a cosine below
    /// this with the centre's get no weight. In [-1, 1). Default 0.8.
    pub blur_normal: f32,
    /// How occluded directions read the environment. Default `auto`.
    pub lookup: Lookup,
    /// Run the geometry-aware blur (passes 4 and 6). Default true.
    pub blur: bool,
    /// Run the one-bounce indirect pass (5 and 6). Default true.
    pub indirect: bool,
    /// Resolution of the one-bounce pass. Default `half`.
    pub indirect_resolution: Resolution,
    /// Environment radiance scale, in [0, 1000]. Default 1, or the scene
    /// file's `[environment] intensity`.
    pub environment_intensity: f32,
    /// Point-light intensity scale, in [0, 1000]. Default 1.
    pub light_intensity: f32,
    /// Exposure in stops (EV) applied before tonemapping, in [-20, 20].
    /// Default 0.
    pub exposure: f32,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            method: Method::Ssdo,
            samples: 16,
            radius: 0.7,
            bias: 0.005,
            thickness: 1.0,
            bounce: 1.0,
            distance_clamp: 0.1,
            blur_depth: 0.02,
            blur_normal: 0.8,
            lookup: Lookup::Auto,
            blur: true,
            indirect: true,
            indirect_resolution: Resolution::Half,
            environment_intensity: 1.0,
            light_intensity: 1.0,
            exposure: 0.0,
        }
    }
}

/// The names [`Settings::set`] accepts, with a one-line description each.
pub const SETTING_KEYS: [(&str, &str); 16] = [
    ("method", "ssdo | ssao | none"),
    ("samples", "samples per pixel N, 1..256"),
    ("radius", "sampling radius r, world units, > 0"),
    ("bias", "occlusion depth bias, x radius, 0..1"),
    ("thickness", "occluder thickness, x radius, (0, 100]"),
    ("bounce", "indirect bounce strength, 0..10"),
    (
        "distance_clamp",
        "form-factor distance clamp, x radius, (0, 1]",
    ),
    (
        "blur_depth",
        "blur tangent-plane tolerance, x view depth, (0, 1]",
    ),
    ("blur_normal", "blur normal cosine threshold, [-1, 1)"),
    (
        "lookup",
        "environment lookup of occluded directions, auto | cube | map | sh",
    ),
    ("blur", "run the geometry-aware blur, true | false"),
    ("indirect", "run the one-bounce pass, true | false"),
    (
        "indirect_resolution",
        "resolution of the one-bounce pass, full | half",
    ),
    (
        "environment_intensity",
        "environment radiance scale, 0..1000",
    ),
    ("light_intensity", "point-light intensity scale, 0..1000"),
    ("exposure", "exposure in stops, -20..20"),
];

impl Settings {
    /// Sets one parameter from text, checking its type and range.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), String> {
        let value = value.trim();
        let float = |lo: f32, hi: f32, lo_open: bool, hi_open: bool| -> Result<f32, String> {
            let v: f32 = value
                .parse()
                .map_err(|_| format!("{key} = '{value}': expected a number"))?;
            let below = if lo_open { v <= lo } else { v < lo };
            let above = if hi_open { v >= hi } else { v > hi };
            if !v.is_finite() || below || above {
                let (l, h) = (
                    if lo_open { "(" } else { "[" },
                    if hi_open { ")" } else { "]" },
                );
                return Err(format!("{key} = {value} is outside {l}{lo}, {hi}{h}"));
            }
            Ok(v)
        };
        let boolean = || -> Result<bool, String> {
            match value {
                "true" | "1" | "on" => Ok(true),
                "false" | "0" | "off" => Ok(false),
                _ => Err(format!("{key} = '{value}': expected true or false")),
            }
        };
        match key {
            "method" => self.method = value.parse()?,
            "lookup" => self.lookup = value.parse()?,
            "indirect_resolution" => self.indirect_resolution = value.parse()?,
            "samples" => {
                let n: u32 = value
                    .parse()
                    .map_err(|_| format!("samples = '{value}': expected a whole number"))?;
                if !(1..=MAX_SAMPLES).contains(&n) {
                    return Err(format!("samples = {n} is outside [1, {MAX_SAMPLES}]"));
                }
                self.samples = n;
            }
            "radius" => self.radius = float(0.0, f32::MAX, true, false)?,
            "bias" => self.bias = float(0.0, 1.0, false, false)?,
            "thickness" => self.thickness = float(0.0, 100.0, true, false)?,
            "bounce" => self.bounce = float(0.0, 10.0, false, false)?,
            "distance_clamp" => self.distance_clamp = float(0.0, 1.0, true, false)?,
            "blur_depth" => self.blur_depth = float(0.0, 1.0, true, false)?,
            "blur_normal" => self.blur_normal = float(-1.0, 1.0, false, true)?,
            "blur" => self.blur = boolean()?,
            "indirect" => self.indirect = boolean()?,
            "environment_intensity" => {
                self.environment_intensity = float(0.0, 1000.0, false, false)?
            }
            "light_intensity" => self.light_intensity = float(0.0, 1000.0, false, false)?,
            "exposure" => self.exposure = float(-20.0, 20.0, false, false)?,
            _ => {
                let names: Vec<_> = SETTING_KEYS.iter().map(|(k, _)| *k).collect();
                return Err(format!(
                    "unknown parameter '{key}' (known: {})",
                    names.join(", ")
                ));
            }
        }
        Ok(())
    }

    /// Parses `key=value` and sets it.
    pub fn set_pair(&mut self, pair: &str) -> Result<(), String> {
        let (k, v) = pair
            .split_once('=')
            .ok_or_else(|| format!("'{pair}': expected key=value"))?;
        self.set(k.trim(), v)
    }

    /// The defaults, then the scene's environment intensity, then the scene
    /// file's `[ssdo]` table.
    pub fn for_scene(scene: &ssdo_scene::Scene) -> Result<Settings, String> {
        let mut s = Settings {
            environment_intensity: scene.environment.intensity,
            ..Settings::default()
        };
        for (k, v) in &scene.parameters {
            s.set(k, v).map_err(|e| format!("[ssdo] {e}"))?;
        }
        Ok(s)
    }
}

/// Largest supported sample count.
pub const MAX_SAMPLES: u32 = 256;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_key_is_settable_and_checked() {
        let mut s = Settings::default();
        for (key, _) in SETTING_KEYS {
            let good = match key {
                "method" => "ssao",
                "lookup" => "map",
                "indirect_resolution" => "full",
                "blur" | "indirect" => "false",
                "samples" => "64",
                _ => "0.5",
            };
            s.set(key, good).unwrap_or_else(|e| panic!("{key}: {e}"));
            assert!(s.set(key, "nonsense").is_err(), "{key} took nonsense");
        }
        assert_eq!(s.samples, 64);
        assert_eq!(s.method, Method::Ssao);
        assert!(!s.blur);
    }

    #[test]
    fn out_of_range_values_are_rejected_with_the_range() {
        let mut s = Settings::default();
        for (k, v) in [
            ("samples", "0"),
            ("samples", "257"),
            ("radius", "0"),
            ("radius", "-1"),
            ("bias", "2"),
            ("blur_normal", "1"),
            ("exposure", "inf"),
        ] {
            let e = s.set(k, v).unwrap_err();
            assert!(e.contains(k), "{e}");
        }
        assert!(
            s.set("radiuss", "1")
                .unwrap_err()
                .contains("unknown parameter")
        );
        assert!(s.set_pair("radius").is_err());
        s.set_pair("radius = 2").unwrap();
        assert_eq!(s.radius, 2.0);
    }

    #[test]
    fn views_and_methods_parse_by_name() {
        for v in View::ALL {
            assert_eq!(v.name().parse::<View>().unwrap(), v);
        }
        assert!(
            "diffuse"
                .parse::<View>()
                .unwrap_err()
                .contains("direct-raw")
        );
        for m in Method::ALL {
            assert_eq!(m.name().parse::<Method>().unwrap(), m);
        }
    }
}
