//! Rendering without a window: a renderer plus an offscreen display target,
//! for `ssdo render`, the tests and the benchmark.

use ssdo_scene::{Camera, Scene};

use crate::device::Gpu;
use crate::frame::{FrameError, Renderer};
use crate::readback;
use crate::recorder::{PassTime, Timing};
use crate::settings::{Settings, View};
use crate::targets::Target;

/// Display format of offscreen frames: PNG bytes come straight out of it.
pub const DISPLAY_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

pub struct Headless {
    pub renderer: Renderer,
    display: Target,
}

impl Headless {
    pub fn new(
        gpu: &Gpu,
        scene: &Scene,
        settings: &Settings,
        width: u32,
        height: u32,
    ) -> Result<Headless, FrameError> {
        let renderer = Renderer::new(gpu, scene, settings, width, height, DISPLAY_FORMAT)?;
        let display = Target::new(
            &gpu.device,
            "display",
            width,
            height,
            DISPLAY_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        );
        Ok(Headless { renderer, display })
    }

    pub fn width(&self) -> u32 {
        self.display.texture.width()
    }

    pub fn height(&self) -> u32 {
        self.display.texture.height()
    }

    /// Renders a frame (with the linear view kept for [`Headless::read_hdr`]).
    pub fn render(
        &mut self,
        gpu: &Gpu,
        camera: &Camera,
        view: View,
        timing: Timing,
    ) -> Vec<PassTime> {
        let times = self
            .renderer
            .render(gpu, camera, view, &self.display.view, true, timing);
        gpu.wait();
        times
    }

    /// The last frame as tonemapped sRGB RGBA8, row 0 at the top.
    pub fn read_display(&self, gpu: &Gpu) -> Vec<u8> {
        readback::read_texture_bytes(gpu, &self.display.texture, wgpu::TextureAspect::All)
    }

    /// The last frame's view as linear RGBA32F, row 0 at the top.
    pub fn read_hdr(&self, gpu: &Gpu) -> Vec<[f32; 4]> {
        readback::read_rgba32f(gpu, &self.renderer.targets().hdr.texture)
    }
}
