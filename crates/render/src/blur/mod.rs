//! Passes 4 and 6: the geometry-aware separable blur, which also multiplies
//! in the albedo that the estimators leave out (and, without it, the
//! far-field factor's sets in pass 2b). `direct` is blurred as the light
//! its occluders take, which the last pass subtracts from each pixel's
//! unoccluded light ([`Signal::Occluded`], blur.wgsl).

use crate::recorder::Recorder;
use crate::util::{self, HDR_FORMAT};
use crate::views::DisplayRect;

pub struct BlurPass {
    layout: wgpu::BindGroupLayout,
    /// Full resolution, along x.
    horizontal: wgpu::RenderPipeline,
    /// Full resolution, along y, times the albedo.
    vertical_modulate: wgpu::RenderPipeline,
    /// Full resolution, along y, taken from the unoccluded light, times the
    /// albedo.
    vertical_occluded: wgpu::RenderPipeline,
    /// Full resolution, along y, as it is (a factor, not a radiance).
    vertical: wgpu::RenderPipeline,
    /// Only the albedo (blur off).
    modulate: wgpu::RenderPipeline,
    /// Only the subtraction from the unoccluded light and the albedo (blur
    /// off).
    modulate_occluded: wgpu::RenderPipeline,
    /// Half resolution, along x.
    horizontal_half: wgpu::RenderPipeline,
    /// Half resolution, along y, into the half-size target.
    vertical_half: wgpu::RenderPipeline,
    /// Half resolution to every pixel, times the albedo.
    upsample_modulate: wgpu::RenderPipeline,
}

/// What a blurred signal holds, which decides what its last pass writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Signal {
    /// A radiance before its albedo (the bounce): times the albedo.
    Light,
    /// The light `direct`'s occluders take: the pixel's unoccluded light
    /// E(n)/π less it, clamped at 0, times the albedo.
    Occluded,
}

/// Bind groups and targets of one blurred signal: input → scratch →
/// output, or input → output when only modulating.
pub struct BlurBindings {
    horizontal: wgpu::BindGroup,
    vertical: wgpu::BindGroup,
    scratch: wgpu::TextureView,
    output: wgpu::TextureView,
}

/// What a half-resolution signal adds to its [`BlurBindings`]: the
/// half-size target between the vertical blur and the upsampling, and the
/// upsampling's bind group reading it.
pub struct HalfBindings {
    half: wgpu::TextureView,
    upsample: wgpu::BindGroup,
}

/// The G-buffer views the blur weighs by.
pub struct BlurGeometry<'a> {
    pub depth: &'a wgpu::TextureView,
    pub normal: &'a wgpu::TextureView,
    pub albedo: &'a wgpu::TextureView,
}

impl BlurPass {
    pub fn new(device: &wgpu::Device, frame_layout: &wgpu::BindGroupLayout) -> Self {
        let layout = util::depth_and_float_textures_layout(device, "blur", 3);
        let module = util::shader(device, "blur", include_str!("blur.wgsl"));
        let pipeline = |entry_point, constants: &[(&str, f64)]| {
            util::fullscreen_variant(
                device,
                "blur",
                &module,
                &util::Variant {
                    entry_point,
                    constants,
                },
                frame_layout,
                &layout,
                &[HDR_FORMAT],
            )
        };
        // The separable blur's variants (blur.wgsl's pipeline constants).
        let occluded = |signal: Signal| (signal == Signal::Occluded) as u32 as f64;
        let blur = |vertical: bool, stride: i32, modulate: Option<Signal>| {
            pipeline(
                "blur",
                &[
                    ("BLUR_VERTICAL", vertical as u32 as f64),
                    ("BLUR_STRIDE", stride as f64),
                    ("BLUR_MODULATE", modulate.is_some() as u32 as f64),
                    ("BLUR_OCCLUDED", modulate.map_or(0.0, occluded)),
                ],
            )
        };
        let modulate = |signal| pipeline("modulate", &[("BLUR_OCCLUDED", occluded(signal))]);
        BlurPass {
            horizontal: blur(false, 1, None),
            vertical_modulate: blur(true, 1, Some(Signal::Light)),
            vertical_occluded: blur(true, 1, Some(Signal::Occluded)),
            vertical: blur(true, 1, None),
            modulate: modulate(Signal::Light),
            modulate_occluded: modulate(Signal::Occluded),
            horizontal_half: blur(false, 2, None),
            vertical_half: blur(true, 2, None),
            upsample_modulate: pipeline("upsample_modulate", &[]),
            layout,
        }
    }

    pub fn bind(
        &self,
        device: &wgpu::Device,
        g: &BlurGeometry,
        input: &wgpu::TextureView,
        scratch: &wgpu::TextureView,
        output: &wgpu::TextureView,
    ) -> BlurBindings {
        let group = |src| {
            util::texture_bind_group(
                device,
                "blur",
                &self.layout,
                &[g.depth, g.normal, g.albedo, src],
            )
        };
        BlurBindings {
            horizontal: group(input),
            vertical: group(scratch),
            scratch: scratch.clone(),
            output: output.clone(),
        }
    }

    /// [`HalfBindings`] for a signal bound with [`Self::bind`], whose blurred
    /// half-resolution image goes to `half` (of [`crate::targets::half_size`]).
    pub fn bind_half(
        &self,
        device: &wgpu::Device,
        g: &BlurGeometry,
        half: &wgpu::TextureView,
    ) -> HalfBindings {
        HalfBindings {
            half: half.clone(),
            upsample: util::texture_bind_group(
                device,
                "blur upsample",
                &self.layout,
                &[g.depth, g.normal, g.albedo, half],
            ),
        }
    }

    /// For a signal drawn at half resolution into the texels `area.half()`
    /// of its input (those that stand for the displayed pixels `area`):
    /// blurs it there (with `blur` on) and upsamples it to the displayed
    /// pixels of the output, times the albedo, all as the pass named `name`.
    #[allow(clippy::too_many_arguments)]
    pub fn record_half(
        &self,
        rec: &mut Recorder,
        name: &'static str,
        frame: &wgpu::BindGroup,
        b: &BlurBindings,
        h: &HalfBindings,
        area: DisplayRect,
        blur: bool,
    ) {
        let half = Some(area.half());
        let upsample_from = if blur {
            util::draw_fullscreen_in(
                rec,
                name,
                &[&b.scratch],
                &self.horizontal_half,
                frame,
                &b.horizontal,
                half,
            );
            util::draw_fullscreen_in(
                rec,
                name,
                &[&h.half],
                &self.vertical_half,
                frame,
                &b.vertical,
                half,
            );
            &h.upsample
        } else {
            &b.horizontal
        };
        util::draw_fullscreen_in(
            rec,
            name,
            &[&b.output],
            &self.upsample_modulate,
            frame,
            upsample_from,
            Some(area),
        );
    }

    /// The full-resolution horizontal pass: input → scratch.
    fn record_horizontal(
        &self,
        rec: &mut Recorder,
        name: &'static str,
        frame: &wgpu::BindGroup,
        b: &BlurBindings,
        area: Option<DisplayRect>,
    ) {
        util::draw_fullscreen_in(
            rec,
            name,
            &[&b.scratch],
            &self.horizontal,
            frame,
            &b.horizontal,
            area,
        );
    }

    /// Blurs the displayed pixels `area` of a signal that has no albedo to
    /// multiply in (the far-field factor), as the pass named `name`; the
    /// output keeps its pixels outside `area`.
    pub fn record_unmodulated(
        &self,
        rec: &mut Recorder,
        name: &'static str,
        frame: &wgpu::BindGroup,
        b: &BlurBindings,
        area: DisplayRect,
    ) {
        self.record_horizontal(rec, name, frame, b, Some(area));
        util::draw_fullscreen_keeping(
            rec,
            name,
            &b.output,
            &self.vertical,
            &[frame, &b.vertical],
            area,
        );
    }

    /// Blurs (or, with `blur` off, only modulates) the displayed pixels
    /// `area` of `signal` as the pass named `name`.
    #[allow(clippy::too_many_arguments)]
    pub fn record(
        &self,
        rec: &mut Recorder,
        name: &'static str,
        frame: &wgpu::BindGroup,
        b: &BlurBindings,
        signal: Signal,
        blur: bool,
        area: DisplayRect,
    ) {
        let area = Some(area);
        let (vertical, modulate) = match signal {
            Signal::Light => (&self.vertical_modulate, &self.modulate),
            Signal::Occluded => (&self.vertical_occluded, &self.modulate_occluded),
        };
        if blur {
            self.record_horizontal(rec, name, frame, b, area);
            util::draw_fullscreen_in(rec, name, &[&b.output], vertical, frame, &b.vertical, area);
        } else {
            util::draw_fullscreen_in(
                rec,
                name,
                &[&b.output],
                modulate,
                frame,
                &b.horizontal,
                area,
            );
        }
    }
}
