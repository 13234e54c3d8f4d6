//! Every parameter of the frame, declared once: the table below writes the
//! plain [`Settings`] struct, its defaults and [`PARAMS`], where each
//! parameter's key, meaning, unit, kind, valid range and slider range live
//! (in the spirit of XeGTAO's one line per constant). The scene file's
//! `[ssdo]` table, `--set key=value`, the viewer's controls, the scene saver,
//! `ssdo tune` and docs/parameters.md all read that table, so they accept
//! the same names and reject the same mistakes.
//!
//! Adding a parameter is one entry in [`declare_settings!`] below, plus its
//! use in a shader.

pub mod table;

use table::{
    FieldType, Param, Value, above, closed, closed_open, declare_settings, linear, log, named_enum,
    open_closed,
};

named_enum! {
    /// Which ambient estimator replaces passes 3 to 6.
    pub enum Method ("method") {
        /// Screen-space directional occlusion with one bounce.
        Ssdo = "ssdo",
        /// Hemisphere-kernel ambient occlusion times SH irradiance.
        Ssao = "ssao",
        /// Visibility bitmask (slices of 32 sectors, constant thickness):
        /// directional occlusion with one bounce, at the same N depth reads.
        Vb = "vb",
        /// Unoccluded environment light (SH irradiance).
        None = "none",
    }
}

named_enum! {
    /// How SSDO reads the environment radiance of an occluded direction.
    pub enum Lookup ("lookup") {
        /// `cube` on GPUs, `map` on CPU rasterisers (lavapipe), where its one
        /// plain texel read costs less than the filtered cube read.
        Auto = "auto",
        /// The prefiltered cube-map level whose texel solid angle is 2π/(16 N),
        /// one direction's share of the 16 interleaved sets the blur
        /// combines, filtered (trilinear, seamless) at each lookup.
        Cube = "cube",
        /// The same level resampled into a 128 x 128 octahedral map over view-space
        /// directions (rebuilt each frame), read at the nearest texel: one plain texel read.
        Map = "map",
        /// The environment's order-2 spherical-harmonic radiance, the same
        /// projection the unoccluded part E(n)/π comes from. It is a quadratic
        /// polynomial in the direction, so the occluded sum needs only the
        /// occlusion-weighted moments of the sample directions, evaluated once
        /// per pixel: no texture read per sample. Smoother than the cube level
        /// (lobes of about 90 degrees instead of the 2π/(16 N) cone).
        Sh = "sh",
    }
}

impl Method {
    /// Whether the method has a one-bounce pass (`indirect` then runs).
    pub fn has_bounce(self) -> bool {
        matches!(self, Method::Ssdo | Method::Vb)
    }
}

impl Lookup {
    /// The lookup used on an adapter that is (`cpu_adapter`) or is not a
    /// CPU rasteriser: never `Auto`.
    pub fn resolve(self, cpu_adapter: bool) -> Lookup {
        match self {
            Lookup::Auto if cpu_adapter => Lookup::Map,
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

named_enum! {
    /// The resolution the one-bounce pass samples at.
    pub enum Resolution ("resolution") {
        /// Every pixel.
        Full = "full",
        /// One pixel of each 2 x 2 block (its top-left one), blurred at that
        /// resolution and brought back to every pixel by a geometry-aware 2 x 2
        /// upsampling: a quarter of the samples for a term that varies slowly.
        Half = "half",
    }
}

impl Resolution {
    /// Full-resolution pixels per sampled pixel along each axis.
    pub fn stride(self) -> u32 {
        match self {
            Resolution::Full => 1,
            Resolution::Half => 2,
        }
    }
}

named_enum! {
    /// What the composite pass shows (docs/design.md section 4).
    pub enum View ("view") {
        /// light + ambient on geometry, the sky elsewhere.
        Final = "final",
        Albedo = "albedo",
        /// View-space normal.
        Normal = "normal",
        /// View-space distance along -Z, world units (0 where no geometry).
        Depth = "depth",
        /// Point lights, Blinn-Phong diffuse + specular.
        Light = "light",
        /// The method's environment term, blurred.
        Direct = "direct",
        DirectRaw = "direct-raw",
        /// One bounce (SSDO only), blurred.
        Indirect = "indirect",
        IndirectRaw = "indirect-raw",
        /// Everything the method adds to `light`: direct + indirect.
        Ambient = "ambient",
        Sky = "sky",
        /// Layer 2's view-space distance along -Z, world units (0 where
        /// there is none; `layers = 2`).
        Depth2 = "depth2",
        /// Layer 2's view-space normal (`layers = 2`).
        Normal2 = "normal2",
        /// View-space distance of the back face closing layer 1's object
        /// (0 where none does: the constant `thickness` applies there).
        DepthBack = "depth-back",
    }
}

impl View {
    /// Views that hold data rather than radiance: shown without exposure and
    /// tonemapping.
    pub fn is_data(self) -> bool {
        matches!(
            self,
            View::Albedo
                | View::Normal
                | View::Depth
                | View::Depth2
                | View::Normal2
                | View::DepthBack
        )
    }
    /// Index the composite shader switches on.
    pub(crate) fn index(self) -> u32 {
        View::ALL.iter().position(|v| *v == self).unwrap() as u32
    }
}

named_enum! {
    /// Which lights the shadow maps shadow.
    pub enum Shadows ("shadows") {
        /// Each light's own `shadows` key.
        Scene = "scene",
        /// Every light, whatever its key says.
        On = "on",
        /// No light.
        Off = "off",
    }
}

impl Shadows {
    /// Whether a light whose own key says `light_shadows` is shadowed.
    pub fn applies(self, light_shadows: bool) -> bool {
        match self {
            Shadows::Scene => light_shadows,
            Shadows::On => true,
            Shadows::Off => false,
        }
    }
}

named_enum! {
    /// Whether the environment's sun becomes a shadowed directional light.
    pub enum SunMode ("sun") {
        /// The procedural sky's disc, or a panorama's compact bright region
        /// carrying a sizeable share of the light (docs/design.md 9.1).
        Auto = "auto",
        /// The same sun taken out, but kept as environment light: no shadow
        /// map; SSDO and `vb` test its own direction with the ambient
        /// search (near visibility, like the rest of the environment).
        Screen = "screen",
        /// The environment as it is.
        Off = "off",
    }
}

named_enum! {
    /// How the one bounce turns its senders into light.
    pub enum BounceEstimator ("bounce estimator") {
        /// The paper's form-factor sum: each occluder is a sender patch of
        /// area πr²/N · bounce, weighted by cos θ_s cos θ_r / d².
        Patch = "patch",
        /// The directions' own Monte-Carlo weight: ρ/N Σ (1 − V_i) L_s over
        /// the cosine-distributed directions, as `direct` weighs the sky.
        Gather = "gather",
    }
}

named_enum! {
    /// Which passes' searches consult the extra views.
    pub enum ViewPasses ("extra view passes") {
        /// The bounce alone (pass 5): its senders hidden from the camera or
        /// beyond r are what the views add most, at a quarter of the pixels
        /// at half resolution.
        Bounce = "bounce",
        /// `direct` (pass 3) and the SSAO baseline's search too.
        All = "all",
    }
}

named_enum! {
    /// How many sets the far-field directions come in (docs/design.md
    /// section 9.1): each pixel of a 1 x 1, 2 x 2 or 4 x 4 tile reads one
    /// set of `env_shadows` directions, and a geometry-aware blur of the
    /// factor averages the tile, so the frame sees `env_shadows` × sets
    /// directions for the lookups of `env_shadows`.
    pub enum FarFieldSets ("environment shadow sets") {
        /// One set: every pixel reads every direction, no blur.
        One = "1",
        /// A 2 x 2 tile of sets.
        Four = "4",
        /// A 4 x 4 tile of sets.
        Sixteen = "16",
    }
}

named_enum! {
    /// How many maps the far-field bounce has (docs/design.md section
    /// 9.1): the sphere's directions split into the g × g cells of each
    /// face of a cube, g = 2 or 4. g is even so that no cell looks along a
    /// world axis: a floor or a wall parallel to a cell's direction would
    /// show no area in its map.
    pub enum FarBounce ("far bounce maps") {
        /// No far-field bounce.
        Off = "0",
        /// 2 x 2 cells per face.
        TwentyFour = "24",
        /// 4 x 4 cells per face.
        NinetySix = "96",
    }
}

impl FarBounce {
    /// Cells per cube-face side (0 when off).
    pub fn cells(self) -> u32 {
        match self {
            FarBounce::Off => 0,
            FarBounce::TwentyFour => 2,
            FarBounce::NinetySix => 4,
        }
    }
}

impl FarFieldSets {
    /// The number of sets.
    pub fn count(self) -> u32 {
        match self {
            FarFieldSets::One => 1,
            FarFieldSets::Four => 4,
            FarFieldSets::Sixteen => 16,
        }
    }
}

/// Largest supported sample count.
pub const MAX_SAMPLES: u32 = 256;

/// The parameters whose parts see beyond r, each with the value that turns
/// it off: the environment sun's shadow map (`off` leaves the sun in the
/// environment, for the search's directions to find), the far-field
/// shadows and bounce, and the bounce's search beyond r. A comparison with
/// the near-visibility reference, which has no occluder or sender beyond r,
/// measures the screen-space part alone with these off (docs/design.md
/// section 9).
pub const BEYOND_R_OFF: [(&str, &str); 4] = [
    ("sun", "off"),
    ("env_shadows", "0"),
    ("far_bounce", "0"),
    ("bounce_reach", "1"),
];

declare_settings! {
    /// All parameters of a frame. Lengths marked "× radius" scale with the
    /// sampling radius, so one set of defaults fits scenes of any unit.
    pub struct Settings {
        /// Ambient estimator.
        pub method: Method = Method::Ssdo => {
            meaning: "ambient estimator for passes 3–6",
            unit: "",
        },
        /// Samples per pixel N.
        pub samples: u32 = 16 => {
            meaning: "samples per pixel N",
            unit: "",
            range: closed(1.0, MAX_SAMPLES as f64),
            slider: log("samples N", 1.0, MAX_SAMPLES as f32),
        },
        /// Sampling radius r, world units. The default fits the built-in
        /// scenes and framed meshes, a few units across; it was chosen
        /// against the reference (docs/quality.md).
        pub radius: f32 = 0.7 => {
            meaning: "sampling radius r",
            unit: "world units",
            range: above(0.0),
            slider: log("radius r (world units)", 0.001, 50.0),
        },
        /// Bias of the occlusion test, × radius. A sample starts to occlude
        /// when it lies more than this behind the visible surface and that
        /// surface rises more than this above the receiver's tangent plane;
        /// it occludes fully at twice this.
        pub bias: f32 = 0.005 => {
            meaning: "occlusion bias: a sample starts to occlude when it lies this far behind the visible surface and that surface rises this far above the receiver's tangent plane; full occlusion at twice this",
            unit: "× r",
            range: closed(0.0, 1.0),
            slider: log("bias (× r)", 0.0, 1.0),
        },
        /// Occluder thickness, × radius. A sample lying `gap` behind the
        /// visible surface occludes fully while gap ≤ thickness, fading
        /// linearly to nothing at 2 × thickness: a surface far in front of
        /// the sample is a separate foreground object, not an occluder (no
        /// halos).
        pub thickness: f32 = 1.0 => {
            meaning: "occluder thickness: a sample lying `gap` behind the visible surface occludes fully up to this gap and fades linearly to nothing at twice it (a surface far in front of the sample is a separate object: no halos)",
            unit: "× r",
            range: open_closed(0.0, 100.0),
            slider: log("thickness (× r)", 0.01, 100.0),
        },
        /// Strength of the one-bounce indirect light; 1 is the physical
        /// value of the sender-patch estimate.
        pub bounce: f32 = 1.0 => {
            meaning: "strength of the one-bounce indirect light; 1 is the physical value of the sender-patch estimate",
            unit: "",
            range: closed(0.0, 10.0),
            slider: linear("bounce strength", 0.0, 10.0),
        },
        /// Lower clamp of the receiver-sender distance in the form factor,
        /// × radius. Keeps close senders from blowing up.
        pub distance_clamp: f32 = 0.1 => {
            meaning: "lower clamp of the receiver–sender distance in the form factor",
            unit: "× r",
            range: open_closed(0.0, 1.0),
            slider: log("distance clamp (× r)", 0.001, 1.0),
        },
        /// Blur depth tolerance: a neighbour whose distance from the centre
        /// pixel's tangent plane exceeds this fraction of the centre's view
        /// depth gets no weight.
        pub blur_depth: f32 = 0.02 => {
            meaning: "blur tolerance: a neighbour farther than this from the centre's tangent plane gets no weight",
            unit: "× view depth",
            range: open_closed(0.0, 1.0),
            slider: log("blur depth tolerance", 0.001, 1.0),
        },
        /// Blur normal tolerance: neighbours whose normal makes a cosine
        /// below this with the centre's get no weight.
        pub blur_normal: f32 = 0.8 => {
            meaning: "blur tolerance: a neighbour whose normal makes a cosine below this with the centre's gets no weight",
            unit: "cosine",
            range: closed_open(-1.0, 1.0),
            slider: linear("blur normal cosine", -1.0, 0.999),
        },
        /// How occluded directions read the environment.
        pub lookup: Lookup = Lookup::Auto => {
            meaning: "how `direct` reads the environment of an occluded direction: the prefiltered cube map, a 128 × 128 octahedral map of the same level in view space, or the environment's order-2 spherical harmonics; `auto` takes `map` on CPU rasterisers (lavapipe), `cube` on GPUs",
            unit: "",
        },
        /// Run the geometry-aware blur (passes 4 and 6).
        pub blur: bool = true => {
            meaning: "run the geometry-aware blur (passes 4 and 6)",
            unit: "",
        },
        /// Run the one-bounce indirect pass (5 and 6).
        pub indirect: bool = true => {
            meaning: "run the one-bounce pass (5 and 6)",
            unit: "",
        },
        /// Resolution of the one-bounce pass.
        pub indirect_resolution: Resolution = Resolution::Half => {
            meaning: "where the bounce is sampled: every pixel, or one pixel of each 2 × 2 block, blurred at that resolution and upsampled by geometry",
            unit: "",
        },
        /// Environment radiance scale. [`Settings::for_scene`] starts it at
        /// the scene file's `[environment] intensity`.
        pub environment_intensity: f32 = 1.0 => {
            meaning: "environment radiance scale (a scene file's `[environment] intensity` replaces the default)",
            unit: "",
            range: closed(0.0, 1000.0),
            slider: log("environment intensity", 0.0, 1000.0),
        },
        /// Point-light intensity scale.
        pub light_intensity: f32 = 1.0 => {
            meaning: "point-light intensity scale",
            unit: "",
            range: closed(0.0, 1000.0),
            slider: log("light intensity", 0.0, 1000.0),
        },
        /// Exposure in stops (EV) applied before tonemapping.
        pub exposure: f32 = 0.0 => {
            meaning: "exposure before tonemapping (PNG, display)",
            unit: "stops (EV)",
            range: closed(-20.0, 20.0),
            slider: linear("exposure (EV)", -20.0, 20.0),
        },
        /// Temporal accumulation of `direct` and `indirect` over frames
        /// (the `temporal` pass, crate::temporal): each frame's result is
        /// blended with the previous frames' reprojected history. The first
        /// frame after a reset is the frame alone, so a single-frame render
        /// is unaffected.
        pub temporal: bool = true => {
            meaning: "accumulate `direct` and `indirect` over frames: reproject the history with the previous camera, reject it where depth or normal disagree, clamp it to the current neighbourhood, blend (a single frame is unaffected)",
            unit: "",
        },
        /// Smallest weight of the current frame in the temporal blend: the
        /// k-th frame since a reset weighs max(1/k, this), so a still
        /// averages its first 1/temporal_blend frames equally and then
        /// keeps an exponential window of about 2/temporal_blend frames.
        pub temporal_blend: f32 = 0.05 => {
            meaning: "smallest weight of the current frame in the temporal blend: the k-th frame since a reset weighs max(1/k, this)",
            unit: "",
            range: open_closed(0.0, 1.0),
            slider: log("temporal blend (min weight)", 0.005, 1.0),
        },
        /// The frame index that picks the sample sets: frame f uses the
        /// sequence's points after those of frames 0 to f - 1, so every
        /// frame samples new directions (crate::samples).
        pub frame: u32 = 0 => {
            meaning: "frame index that picks the sample sets (each frame takes the next points of the low-discrepancy sequence)",
            unit: "",
            range: closed(0.0, u32::MAX as f64),
            slider: linear("frame index", 0.0, 1000.0),
        },
        /// Depth layers the occlusion test reads: 1, the visible surface
        /// with the constant `thickness` behind it; 2 adds the back face
        /// closing each visible object (its measured thickness) and the
        /// second layer, whose surfaces occlude and send light too
        /// (docs/design.md section 9.2).
        pub layers: u32 = 1 => {
            meaning: "depth layers: 1, the visible surface with `thickness` behind it; 2 adds each visible object's back face (its measured thickness) and a second layer of surfaces that occlude and send light",
            unit: "",
            range: closed(1.0, 2.0),
            slider: linear("layers", 1.0, 2.0),
        },
        /// Least distance of layer 2 behind layer 1, × radius: nearer
        /// surfaces (decals, coplanar duplicates) are skipped.
        pub layer_separation: f32 = 0.1 => {
            meaning: "layer 2 is the nearest camera-facing surface at least this far behind layer 1",
            unit: "× r",
            range: closed(0.0, 10.0),
            slider: log("layer separation (× r)", 0.0, 10.0),
        },
        /// Which lights cast shadows: each light's own `shadows`, or all of
        /// them, or none (docs/design.md section 9.1).
        pub shadows: Shadows = Shadows::Scene => {
            meaning: "which lights the shadow maps shadow: each light's own `shadows` key (`scene`), every light (`on`) or none (`off`)",
            unit: "",
        },
        /// Texels along each side of a shadow map (each cube face of a
        /// point light, the orthographic map of a directional light).
        pub shadow_resolution: u32 = 1024 => {
            meaning: "texels along each side of a shadow map (a point light's cube face, a directional light's map)",
            unit: "texels",
            range: closed(16.0, 4096.0),
            slider: log("shadow map resolution", 16.0, 4096.0),
        },
        /// Shadow bias, in shadow-map texels at the receiver: a plane tilted
        /// by θ from the light changes depth by texel × tan θ per texel
        /// across the map. The lookup's centre moves this many times that
        /// (the bilinear tap's reach of one texel), three quarters towards
        /// the light (slope-scaled depth bias) and a quarter along the normal
        /// (normal offset). Each tap of the blocker search and of the filter
        /// compares against the receiver's plane at its own offset, moved
        /// as far. 1.5 left a pixel of acne near the default scene's sphere's
        /// terminator at 64 × 48; 2 does not, and keeps a box's shadow
        /// within a pixel.
        pub shadow_bias: f32 = 2.0 => {
            meaning: "shadow bias: the lookup's centre moves this many times the depth a plane tilted by θ from the light spans across a texel (texel × tan θ), ¾ towards the light (slope-scaled) and ¼ along the normal (normal offset); each tap of the blocker search and the filter compares against the receiver's plane at its offset, moved as far",
            unit: "texels",
            range: closed(0.0, 50.0),
            slider: linear("shadow bias (texels)", 0.0, 10.0),
        },
        /// Contact shadows: for a pixel a shadowed light reaches, a march of
        /// 8 steps in screen space towards the light over `contact_length`;
        /// a step behind the visible surface (by less than the march)
        /// shadows it. Restores the contact shadows of small objects that
        /// the shadow maps' bias and resolution remove.
        pub contact_shadows: bool = true => {
            meaning: "contact shadows: a short screen-space march towards each shadowed light that restores the shadows the shadow maps' bias removes where small objects touch a surface",
            unit: "",
        },
        /// Length of the contact shadows' march, × radius.
        pub contact_length: f32 = 0.1 => {
            meaning: "length of the contact shadows' march towards the light",
            unit: "× r",
            range: closed(0.0, 10.0),
            slider: log("contact length (× r)", 0.001, 10.0),
        },
        /// The sun out of the environment: `auto` takes the sky's disc or a
        /// panorama's compact bright region out of the environment as a
        /// shadowed directional light whose diffuse light joins `direct`
        /// after the blur; overrides the scene's `[environment] sun`.
        /// `auto` by measurement: it lowers `final`'s error on every scene
        /// with a sun and leaves the others bit for bit (docs/quality.md,
        /// "Should `sun = auto` be the default?").
        pub sun: SunMode = SunMode::Auto => {
            meaning: "the environment's sun (the sky's disc, a panorama's compact bright region) as a shadowed directional light in `direct` (`auto`), taken out but kept as environment light whose own direction SSDO's and `vb`'s search tests within r (`screen`), or left in the environment (`off`); overrides `[environment] sun`",
            unit: "",
        },
        /// Far-field environment shadows: K directions drawn from the
        /// residual environment by power, each with an orthographic shadow
        /// map looked up from P + r·ω, give `direct` the visibility beyond
        /// r that screen space cannot see (docs/design.md section 9.1).
        /// 0 turns them off. 16 by measurement, with `far_bounce`: together
        /// they lower `final`'s error against the full-visibility reference
        /// on every scene measured (docs/quality.md, "The far field by
        /// default"); the maps are drawn once, when the scene, its lights
        /// or a shadow setting change.
        pub env_shadows: u32 = 16 => {
            meaning: "far-field environment shadows: K directions drawn from the residual environment by power, each with a small shadow map looked up from P + r·ω, scale `direct` by the visibility beyond r (0: off)",
            unit: "directions",
            range: closed(0.0, 64.0),
            slider: linear("environment shadow directions", 0.0, 32.0),
        },
        /// Sets of far-field directions, one per pixel of a tile whose
        /// factor the blur averages: `env_shadows` lookups a pixel, with
        /// `env_shadows` × sets maps (at most 256) drawn once. 4 by
        /// measurement (docs/quality.md, "Far-field directions in sets").
        pub env_shadow_sets: FarFieldSets = FarFieldSets::Four => {
            meaning: "sets of far-field directions: each pixel of a 2 x 2 (4) or 4 x 4 (16) tile reads its own set of `env_shadows` directions and a geometry-aware blur averages the factor over the tile, so `env_shadows` × sets maps (at most 256) stand for the environment at the cost of `env_shadows` lookups; 1: every pixel reads the same directions, unblurred",
            unit: "",
        },
        /// Occluder thickness of the ambient term's search (SSDO's `direct`,
        /// `ssao`'s, and `vb`'s one march) while `env_shadows` is on,
        /// × radius; it replaces `thickness` there. Without the far field
        /// a deep slab behind each visible surface also stands in for the
        /// occluders beyond r that screen space cannot see; with the maps
        /// supplying those, the slab need only guess the visible objects'
        /// own depth. SSDO's bounce keeps `thickness`: a deeper slab finds
        /// its senders. 0.5 by measurement (docs/quality.md, "The slab with
        /// the far field").
        pub env_shadow_thickness: f32 = 0.5 => {
            meaning: "occluder thickness of the ambient search (SSDO's `direct`, `ssao`, `vb`) while `env_shadows` is on, in place of `thickness`: the far-field maps supply the occluders beyond r that a deep slab otherwise stands in for (SSDO's bounce keeps `thickness`)",
            unit: "× r",
            range: open_closed(0.0, 100.0),
            slider: log("thickness with environment shadows (× r)", 0.01, 100.0),
        },
        /// Texels along each side of a far-field direction's shadow map.
        pub env_shadow_resolution: u32 = 256 => {
            meaning: "texels along each side of a far-field environment direction's shadow map",
            unit: "texels",
            range: closed(16.0, 4096.0),
            slider: log("environment shadow map resolution", 16.0, 4096.0),
        },
        /// The far-field bounce (docs/design.md section 9.1): the sphere's
        /// directions split into cells, each cell's direction with a small
        /// map of the depth and radiance of the surfaces that face back
        /// along it, drawn with the shadow maps; SSDO's bounce follows
        /// each direction its search left open through its cell's map,
        /// for the light of what lies beyond (a floor below the frame, a
        /// wall past `bounce_reach`), and `vb`'s the sectors its march
        /// left open. `0` turns it off. 96 by measurement, with
        /// `env_shadows`, which dims the maps' senders: without the
        /// far-field shadows they send their unoccluded light
        /// (docs/quality.md, "The far-field bounce").
        pub far_bounce: FarBounce = FarBounce::NinetySix => {
            meaning: "far-field bounce: the sphere's directions in 24 or 96 cells, each with a small map of the depth and radiance of the surfaces facing back along it; SSDO's bounce (and `vb`'s) follows each direction its search left open through its cell's map and takes the light of the surface it meets there (0: off)",
            unit: "maps",
        },
        /// Texels along each side of a far-bounce map.
        pub far_bounce_resolution: u32 = 128 => {
            meaning: "texels along each side of a far-field bounce map",
            unit: "texels",
            range: closed(16.0, 1024.0),
            slider: log("far bounce map resolution", 16.0, 1024.0),
        },
        /// Points tested along each sample direction (docs/design.md
        /// section 9.5): the nearest occluded one decides, and is the
        /// bounce's sender. With 1 the single point at the sample's own
        /// distance λ_i (the paper's test); with k > 1 one point in each of
        /// the first k − 1 k-ths of (0, r], at the fraction of it that λ_i
        /// is of r, and the last at r, so the whole segment within r is
        /// searched. Depth reads are at most N × steps (the search stops at
        /// the first occluding point). 4 by measurement (docs/quality.md).
        pub steps: u32 = 4 => {
            meaning: "points tested along each sample direction: 1, the sample point at its own distance λ_i; k > 1, one point in each of the first k − 1 k-ths of (0, r] and the last at r (the nearest occluded one decides and sends the bounce); depth reads are at most N × steps",
            unit: "",
            range: closed(1.0, 8.0),
            slider: linear("steps per direction", 1.0, 8.0),
        },
        /// How the bounce weighs its senders (docs/design.md section 9.5);
        /// `gather` by measurement (docs/quality.md).
        pub bounce_estimator: BounceEstimator = BounceEstimator::Gather => {
            meaning: "the bounce's estimator: `patch`, the paper's sender patches of area πr²/N with their form factor; `gather`, each occluded direction's sender radiance with the cosine-distributed directions' own weight ρ/N",
            unit: "",
        },
        /// How far SSDO's bounce searches along a direction, × radius (docs/
        /// design.md section 9.5): a direction open within r goes on over
        /// (r, bounce_reach · r] with `steps` more points placed as within
        /// r, and the nearest occluding one sends its light by the gather
        /// weight ρ/N (whatever `bounce_estimator`). 1 stops at r. `direct`
        /// never reads these points: the environment light they block is
        /// removed by `env_shadows` (section 9.1). 1 by measurement against
        /// the full-visibility reference with `far_bounce` on, whose maps
        /// find the senders beyond r better than this search
        /// (docs/quality.md, "The far-field bounce"); with `far_bounce = 0`
        /// set 4 ("The bounce beyond r"). Comparisons with near visibility,
        /// whose reference has no senders beyond r, take 1.
        pub bounce_reach: f32 = 1.0 => {
            meaning: "how far SSDO's bounce searches along each direction: a direction open within r goes on to this distance with `steps` more points, and the first surface found there sends its light (gather weight); 1 stops at r",
            unit: "× r",
            range: closed(1.0, 16.0),
            slider: linear("bounce reach (× r)", 1.0, 8.0),
        },
        /// Halvings of the stretch along a direction in which the bounce's
        /// search found the occluder (docs/design.md section 9.5): each
        /// tests the stretch's midpoint, and where that point is occluded
        /// too it becomes the sender, so the surface that sends lies near
        /// where the way enters the solid, not at the far end of a point
        /// spacing of r / steps (on a ceiling or a wall seen at a grazing
        /// angle, a surface far from that entry). The direction's weight
        /// stays the search's, so `direct` and the bounce still agree on
        /// what is occluded. At most one depth read per halving and
        /// occluded direction. 2 by measurement (docs/quality.md).
        pub bounce_refine: u32 = 2 => {
            meaning: "halvings of the stretch along a direction in which the bounce's search found the occluder: each tests its midpoint, and an occluded midpoint becomes the sender (the direction's weight stays the search's); 0 sends the surface at the point found",
            unit: "",
            range: closed(0.0, 4.0),
            slider: linear("bounce refinement (halvings)", 0.0, 4.0),
        },
        /// Senders the camera does not see (docs/design.md section 9.5):
        /// where the surface seen at an occluded direction's point faces
        /// away from P, or the way does not visibly enter its face (the
        /// crossing of the face's plane lies in front of the surface seen
        /// there: the way passed behind a silhouette), the direction hit a
        /// surface hidden from the camera. `true` sends an estimate of that
        /// surface's light: the albedo seen there times the environment's
        /// irradiance towards P, over π, times the share of that surface's
        /// hemisphere above P's tangent plane; `false` sends nothing there
        /// (and takes every visible face as entered). `true` by measurement
        /// (docs/quality.md, "Senders the camera does not see").
        pub hidden_senders: bool = true => {
            meaning: "SSDO's bounce: where the surface a direction finds faces away from P, or the way does not visibly enter its face, send an estimate of the hidden surface's light (albedo × the environment's irradiance towards P) instead of nothing",
            unit: "",
        },
        /// The guard band (docs/design.md section 9.3): the geometry and
        /// lighting passes render this fraction of the frame's width and
        /// height beyond each edge (rounded up to 8 pixels) through the
        /// camera's projection widened, so occluders just off screen still
        /// occlude and send light; the displayed image keeps its size and
        /// framing, and the passes after lighting shade it alone. 0.1
        /// lowered the full-visibility error of `default`, `cornell` and
        /// `frame-edge` (docs/quality.md, Guard band) for about a tenth
        /// of the SSDO frame (docs/performance.md).
        pub guard_band: f32 = 0.1 => {
            meaning: "guard band: the fraction of the frame's width and height rendered beyond each edge (geometry and lighting only), so occluders just off screen still occlude",
            unit: "× frame",
            range: closed(0.0, 0.5),
            slider: linear("guard band (× frame)", 0.0, 0.5),
        },
        /// The temporal history's span of view directions: where the camera
        /// moved, a pixel keeps at most this angle divided by the angle its
        /// surface point's view direction turned since the previous frame
        /// (in frames): the screen-space estimate depends on the view, and a
        /// history gathered over a wider arc keeps what other poses saw
        /// (docs/design.md section 9.4; the default by measurement,
        /// docs/quality.md, Temporal accumulation).
        pub temporal_arc: f32 = 0.5 => {
            meaning: "while the camera moves, the history a pixel keeps spans at most this angle of its view direction (in frames: this angle over the angle turned since the previous frame); a still is unaffected",
            unit: "degrees",
            range: open_closed(0.0, 180.0),
            slider: log("temporal arc (degrees)", 0.5, 180.0),
        },
        /// Extra views (docs/design.md section 9.3): low-resolution
        /// G-buffers (depth, normal, radiance) from cameras placed around
        /// the main camera's focus by the rule of views/cameras.rs, which
        /// the occluder search consults beside the main view: a view that
        /// sees a sample in front of its surface proves it open, a sample
        /// is occluded only where every view that sees it finds it behind
        /// a surface, and a sender hidden from the main camera is read from
        /// a view that sees it. Rendered every frame (they follow the
        /// camera). 0 by measurement: with the far field on, two views in
        /// the bounce lower the full-visibility `final` error of six of
        /// eight scenes measured (not the Cornell box's or the wall's;
        /// docs/quality.md, "The views in the bounce alone") but cost 1.8
        /// times the SSDO frame on lavapipe, 2.4 times in every search
        /// (docs/performance.md, "The views compiled out").
        pub extra_views: u32 = 0 => {
            meaning: "extra views: cameras around the main camera's focus whose low-resolution depth, normal and radiance the occluder search and the bounce consult beside the main view (0: the main view alone)",
            unit: "",
            range: closed(0.0, 4.0),
            slider: linear("extra views", 0.0, 4.0),
        },
        /// The extra views' resolution as a fraction of the displayed
        /// frame's width and height. 0.5: 0.25 and 1 change the error by
        /// under 1 % (docs/quality.md, Extra views).
        pub extra_view_scale: f32 = 0.5 => {
            meaning: "the extra views' width and height as a fraction of the displayed frame's",
            unit: "× frame",
            range: closed(0.125, 1.0),
            slider: linear("extra view scale (× frame)", 0.125, 1.0),
        },
        /// Which searches consult the extra views (docs/design.md section
        /// 9.3): all of them, or the bounce's alone. `all`, as the views
        /// were built: `direct` keeps the darkening of occluders the
        /// camera does not see, and it has the lower error; `bounce` is the
        /// cheaper choice, since on lavapipe each view consulted costs
        /// `direct` more than the whole bounce pass (docs/performance.md,
        /// "The views compiled out"; docs/quality.md, "The views in the
        /// bounce alone").
        pub extra_view_passes: ViewPasses = ViewPasses::All => {
            meaning: "which searches consult the extra views: `direct`'s, the SSAO baseline's and the bounce's (`all`), or the bounce's alone (`bounce`)",
            unit: "",
        },
    }
}

/// The table entry of `key`, or an error listing the known keys.
pub fn param(key: &str) -> Result<&'static Param, String> {
    PARAMS.iter().find(|p| p.key == key).ok_or_else(|| {
        let names: Vec<_> = PARAMS.iter().map(|p| p.key).collect();
        format!("unknown parameter '{key}' (known: {})", names.join(", "))
    })
}

impl Settings {
    /// How many far-field directions have maps: `env_shadows` per set,
    /// at most [`crate::shadows::far_field::MAX_MAPS`] in all (then each
    /// set has fewer).
    pub fn far_field_maps(&self) -> u32 {
        (self.env_shadows * self.env_shadow_sets.count())
            .min(crate::shadows::far_field::MAX_MAPS as u32)
    }

    /// Sets one parameter from text, checking its type and range.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), String> {
        let p = param(key)?;
        let v = p.parse(value)?;
        self.write(p, v)
    }

    /// Sets one parameter to a value, checking its kind and range.
    pub fn set_value(&mut self, key: &str, value: Value) -> Result<(), String> {
        let p = param(key)?;
        let v = p.check(value)?;
        self.write(p, v)
    }

    fn write(&mut self, p: &Param, v: Value) -> Result<(), String> {
        if (p.write)(self, v) {
            Ok(())
        } else {
            Err(format!("{} = {v}: expected {}", p.key, p.accepted()))
        }
    }

    /// One parameter's value, `None` for an unknown key.
    pub fn value(&self, key: &str) -> Option<Value> {
        param(key).ok().map(|p| (p.get)(self))
    }

    /// One parameter as text that [`Settings::set`] reads back to the same
    /// value; `None` for an unknown key.
    pub fn get(&self, key: &str) -> Option<String> {
        self.value(key).map(|v| v.to_string())
    }

    /// Every field within its range: the check for settings built in code
    /// rather than through [`Settings::set`] (the embedding API's).
    pub fn validate(&self) -> Result<(), String> {
        for p in PARAMS.iter() {
            p.check((p.get)(self))?;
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

    /// These settings with the parts that see beyond r off
    /// ([`BEYOND_R_OFF`]): what screen space alone estimates, and all that
    /// a reference with near visibility (hits within r) can show.
    pub fn screen_space_only(mut self) -> Settings {
        for (key, off) in BEYOND_R_OFF {
            self.set(key, off)
                .expect("the table accepts its own off values");
        }
        self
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
#[cfg(test)]
mod tests {
    use super::table::{Bound, Kind};
    use super::*;

    #[test]
    fn keys_set_the_fields_they_name() {
        let mut s = Settings::default();
        for (key, text) in [
            ("method", "ssao"),
            ("samples", "64"),
            ("radius", "0.5"),
            ("bias", "0.25"),
            ("thickness", "3"),
            ("bounce", "2.5"),
            ("distance_clamp", "0.75"),
            ("blur_depth", "0.125"),
            ("blur_normal", "-0.5"),
            ("lookup", "map"),
            ("blur", "off"),
            ("indirect", "0"),
            ("indirect_resolution", "full"),
            ("environment_intensity", "7"),
            ("light_intensity", "8"),
            ("exposure", "-3"),
        ] {
            s.set(key, text).unwrap_or_else(|e| panic!("{key}: {e}"));
        }
        assert_eq!(s.method, Method::Ssao);
        assert_eq!(s.samples, 64);
        assert_eq!(
            [s.radius, s.bias, s.thickness, s.bounce, s.distance_clamp],
            [0.5, 0.25, 3.0, 2.5, 0.75]
        );
        assert_eq!([s.blur_depth, s.blur_normal], [0.125, -0.5]);
        assert_eq!(s.lookup, Lookup::Map);
        assert!(!s.blur && !s.indirect);
        assert_eq!(s.indirect_resolution, Resolution::Full);
        assert_eq!(
            [s.environment_intensity, s.light_intensity, s.exposure],
            [7.0, 8.0, -3.0]
        );
        s.set("blur", "on").unwrap();
        s.set("indirect", "1").unwrap();
        assert!(s.blur && s.indirect);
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
            ("exposure", "NaN"),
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
        assert_eq!(
            s,
            Settings {
                radius: 2.0,
                ..Settings::default()
            }
        );
    }

    /// A valid value of `p` other than its default.
    fn other_value(p: &Param) -> Value {
        let d = p.default_value();
        match p.kind {
            Kind::Bool => Value::Bool(d != Value::Bool(true)),
            Kind::Enum(names) => {
                Value::Name(names.iter().copied().find(|n| Value::Name(n) != d).unwrap())
            }
            Kind::Float | Kind::Whole => {
                let r = p.range.unwrap();
                let sl = p.slider.unwrap();
                let mid = 0.5 * (sl.min + sl.max);
                [mid, sl.max, sl.min, mid * 0.37]
                    .into_iter()
                    .map(|x| match p.kind {
                        Kind::Whole => Value::Whole(x.round() as u32),
                        _ => Value::Float(x),
                    })
                    .find(|v| *v != d && r.contains(v.number().unwrap()))
                    .unwrap_or_else(|| panic!("{}: no other valid value", p.key))
            }
        }
    }

    #[test]
    fn every_key_round_trips_through_its_text_and_touches_only_its_field() {
        for p in PARAMS {
            let mut s = Settings::default();
            let v = other_value(p);
            s.set_value(p.key, v).unwrap();
            assert_ne!(s, Settings::default(), "{}", p.key);
            let text = s.get(p.key).unwrap();
            let mut back = Settings::default();
            back.set(p.key, &text).unwrap();
            assert_eq!(back, s, "{} = {text}", p.key);
            assert_eq!(back.value(p.key), Some(v));
            // Every other key still reads its default.
            for q in PARAMS.iter().filter(|q| q.key != p.key) {
                assert_eq!(
                    s.value(q.key),
                    Some(q.default_value()),
                    "{} moved {}",
                    p.key,
                    q.key
                );
            }
        }
        // Awkward floats come back bit for bit.
        let mut s = Settings::default();
        for x in [0.1f32, 1.0 / 3.0, 7.000001, 1e-7, 123456.79] {
            s.radius = x;
            let mut back = Settings::default();
            back.set("radius", &s.get("radius").unwrap()).unwrap();
            assert_eq!(back.radius.to_bits(), x.to_bits());
        }
        assert_eq!(s.get("radiuss"), None);
    }

    #[test]
    fn every_key_rejects_nonsense_and_out_of_range_values_naming_key_and_range() {
        for p in PARAMS {
            let mut s = Settings::default();
            let e = s.set(p.key, "nonsense").unwrap_err();
            assert!(e.contains(p.key), "{e}");
            assert!(e.contains("nonsense"), "{e}");
            let mut outside: Vec<String> = vec![];
            if let Some(r) = p.range {
                let range = r.to_string();
                match r.lo {
                    Bound::Closed(lo) => outside.push(format!("{}", lo - 1.0)),
                    Bound::Open(lo) => outside.push(format!("{lo}")),
                    Bound::Unbounded => {}
                }
                match r.hi {
                    Bound::Closed(hi) => outside.push(format!("{}", hi + 1.0)),
                    Bound::Open(hi) => outside.push(format!("{hi}")),
                    Bound::Unbounded => {}
                }
                if p.kind == Kind::Float {
                    outside.extend(["inf".into(), "-inf".into(), "NaN".into()]);
                } else {
                    outside.push("2.5".into());
                }
                assert!(!outside.is_empty(), "{}", p.key);
                for v in &outside {
                    let e = s.set(p.key, v).unwrap_err();
                    assert!(e.contains(p.key), "{e}");
                    if !v.contains('.') && v != "NaN" && !v.contains("inf") {
                        assert!(e.contains(&range), "{e} does not give {range}");
                    }
                }
            }
            assert_eq!(
                s,
                Settings::default(),
                "{}: a rejected value changed it",
                p.key
            );
            // A value of another kind is refused too.
            let wrong = match p.kind {
                Kind::Bool => Value::Float(1.0),
                _ => Value::Bool(true),
            };
            assert!(s.set_value(p.key, wrong).is_err(), "{}", p.key);
        }
        let e = Settings::default().set("exposure", "21").unwrap_err();
        assert_eq!(e, "exposure = 21 is outside [-20, 20]");
        let e = Settings::default().set("radius", "0").unwrap_err();
        assert_eq!(e, "radius = 0 is outside (0, ∞)");
        let e = Settings::default().set("blur_normal", "1").unwrap_err();
        assert_eq!(e, "blur_normal = 1 is outside [-1, 1)");
    }

    #[test]
    fn enum_keys_reject_unknown_names_and_list_the_known_ones() {
        let mut enums = 0;
        for p in PARAMS {
            let Kind::Enum(names) = p.kind else { continue };
            enums += 1;
            let mut s = Settings::default();
            for bad in ["", "SSDO", "Full", "auto ,", "cube-map"] {
                let e = s.set(p.key, bad).unwrap_err();
                assert!(e.contains(p.key), "{e}");
                assert!(e.contains(&names.join(", ")), "{e}");
            }
            for n in names {
                s.set(p.key, n).unwrap();
                assert_eq!(s.get(p.key).as_deref(), Some(*n));
            }
        }
        assert!(enums > 0);
        assert_eq!(
            Settings::default().set("lookup", "hash").unwrap_err(),
            "unknown lookup 'hash' (known: auto, cube, map, sh)"
        );
    }

    #[test]
    fn the_table_is_whole() {
        let mut keys: Vec<_> = PARAMS.iter().map(|p| p.key).collect();
        keys.sort();
        keys.dedup();
        assert_eq!(keys.len(), PARAMS.len(), "a key is declared twice");
        for p in PARAMS {
            let numeric = p.kind.is_numeric();
            assert_eq!(p.range.is_some(), numeric, "{}: range", p.key);
            assert_eq!(p.slider.is_some(), numeric, "{}: slider", p.key);
            assert!(!p.meaning.is_empty(), "{}", p.key);
            p.check(p.default_value())
                .unwrap_or_else(|e| panic!("the default is invalid: {e}"));
            let mut s = Settings::default();
            assert_eq!((p.float_mut)(&mut s).is_some(), p.kind == Kind::Float);
        }
    }

    #[test]
    fn slider_ranges_lie_within_the_valid_ranges() {
        for p in PARAMS {
            let (Some(r), Some(sl)) = (p.range, p.slider) else {
                continue;
            };
            assert!(sl.min < sl.max, "{}", p.key);
            for v in [sl.min, sl.max] {
                assert!(
                    r.contains(v as f64),
                    "{}: slider end {v} outside {r}",
                    p.key
                );
            }
            if p.kind == Kind::Whole {
                assert_eq!(sl.min.fract() + sl.max.fract(), 0.0, "{}", p.key);
            }
            assert!(!sl.label.is_empty());
        }
    }

    #[test]
    fn float_fields_are_edited_in_place() {
        let mut s = Settings::default();
        *(param("bias").unwrap().float_mut)(&mut s).unwrap() = 0.25;
        assert_eq!(s.bias, 0.25);
        assert!((param("samples").unwrap().float_mut)(&mut s).is_none());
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
        assert_eq!(View::ALL.len(), 14);
        assert_eq!(View::NAMES[6], "direct-raw");
        assert_eq!(
            "hbao".parse::<Method>().unwrap_err(),
            "unknown method 'hbao' (known: ssdo, ssao, vb, none)"
        );
    }
}
