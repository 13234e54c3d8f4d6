//! The window and its wgpu surface: the format and present mode, resizing
//! and minimising, and acquiring and presenting each frame's texture.

use std::sync::Arc;

use anyhow::{Context, Result, anyhow, bail};
use ssdo_render::Gpu;
use winit::dpi::PhysicalSize;
use winit::event_loop::ActiveEventLoop;
use winit::window::Window;

use super::device::Fatal;

/// The surface format: an 8-bit sRGB one when offered (the composite pass
/// then lets the hardware encode), else an 8-bit linear one (the composite
/// encodes by hand), else whatever comes first.
fn pick_format(formats: &[wgpu::TextureFormat]) -> wgpu::TextureFormat {
    use wgpu::TextureFormat as F;
    let eight_bit = |f: &F| {
        matches!(
            f,
            F::Bgra8UnormSrgb | F::Rgba8UnormSrgb | F::Bgra8Unorm | F::Rgba8Unorm
        )
    };
    formats
        .iter()
        .copied()
        .find(|f| eight_bit(f) && f.is_srgb())
        .or_else(|| formats.iter().copied().find(eight_bit))
        .unwrap_or(formats[0])
}

fn present_mode(vsync: bool) -> wgpu::PresentMode {
    if vsync {
        wgpu::PresentMode::AutoVsync
    } else {
        wgpu::PresentMode::AutoNoVsync
    }
}

/// The mode wgpu picks for an automatic one among those `offered`: vsync is
/// FifoRelaxed or Fifo, no vsync is Immediate, Mailbox or else Fifo.
fn resolved_present_mode(vsync: bool, offered: &[wgpu::PresentMode]) -> wgpu::PresentMode {
    use wgpu::PresentMode as P;
    let order: &[P] = if vsync {
        &[P::FifoRelaxed, P::Fifo]
    } else {
        &[P::Immediate, P::Mailbox, P::Fifo]
    };
    order
        .iter()
        .copied()
        .find(|m| offered.contains(m))
        .unwrap_or(P::Fifo)
}

/// Opens a `width` x `height` window titled `title`, a surface on it, and
/// the GPU that presents to that surface.
pub fn open_window(
    el: &ActiveEventLoop,
    title: &str,
    width: u32,
    height: u32,
) -> Result<(Arc<Window>, wgpu::Surface<'static>, Gpu)> {
    let attrs = Window::default_attributes()
        .with_title(title)
        .with_inner_size(PhysicalSize::new(width, height));
    let window = Arc::new(
        el.create_window(attrs)
            .context("cannot create the window")?,
    );
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_with_display_handle_from_env(
        Box::new(el.owned_display_handle()),
    ));
    let surface = instance
        .create_surface(window.clone())
        .context("cannot create a drawing surface for the window")?;
    let gpu = Gpu::new(instance, Some(&surface))?;
    Ok((window, surface, gpu))
}

/// The window and the surface the frame is drawn into.
pub struct Surface {
    pub window: Arc<Window>,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    /// Present modes this surface offers.
    present_modes: Vec<wgpu::PresentMode>,
    /// The window is minimised (or 0 x 0): nothing is drawn.
    pub minimized: bool,
}

/// One acquired frame: the surface texture and a view to draw into.
pub struct Frame {
    texture: wgpu::SurfaceTexture,
    pub view: wgpu::TextureView,
    /// The surface still presents but wants configuring again.
    pub suboptimal: bool,
}

/// What asking the surface for a frame gave.
pub enum Acquired {
    Frame(Frame),
    /// Timed out or hidden: try again a little later rather than spin.
    RetryLater,
    /// The surface was configured again or replaced: draw again now.
    RetryNow,
    /// The surface is gone for good, or the device with it.
    Failed(anyhow::Error),
}

impl Surface {
    /// The surface of `window` for `gpu`, configured unless the window is
    /// minimised.
    pub fn new(
        window: Arc<Window>,
        surface: wgpu::Surface<'static>,
        gpu: &Gpu,
        vsync: bool,
    ) -> Result<Surface> {
        let caps = surface.get_capabilities(&gpu.adapter);
        if caps.formats.is_empty() {
            bail!(
                "the adapter {} cannot present to this window",
                gpu.adapter_description()
            );
        }
        let format = pick_format(&caps.formats);
        let size = window.inner_size();
        let max = gpu.device.limits().max_texture_dimension_2d;
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            width: size.width.clamp(1, max),
            height: size.height.clamp(1, max),
            present_mode: present_mode(vsync),
            desired_maximum_frame_latency: 2,
            alpha_mode: caps.alpha_modes[0],
            view_formats: vec![],
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        let minimized = size.width == 0 || size.height == 0;
        if !minimized {
            surface.configure(&gpu.device, &config);
        }
        Ok(Surface {
            window,
            surface,
            config,
            present_modes: caps.present_modes.clone(),
            minimized,
        })
    }

    pub fn format(&self) -> wgpu::TextureFormat {
        self.config.format
    }

    /// The drawing size in pixels.
    pub fn size(&self) -> (u32, u32) {
        (self.config.width, self.config.height)
    }

    /// The present mode in use with `vsync` on or off.
    pub fn present_mode(&self, vsync: bool) -> wgpu::PresentMode {
        resolved_present_mode(vsync, &self.present_modes)
    }

    /// Whether turning vsync on or off changes the present mode here.
    pub fn vsync_choice_matters(&self) -> bool {
        self.present_mode(false) != self.present_mode(true)
    }

    /// Switches vsync; the surface is configured again when shown.
    pub fn set_vsync(&mut self, gpu: &Gpu, vsync: bool) {
        let mode = present_mode(vsync);
        if mode != self.config.present_mode {
            self.config.present_mode = mode;
            if !self.minimized {
                self.surface.configure(&gpu.device, &self.config);
            }
        }
    }

    /// Follows a window resize. Returns the new drawing size when it
    /// changed (the renderer then needs resizing too); a 0 x 0 size means
    /// minimised and keeps the surface as it is.
    pub fn resize(&mut self, gpu: &Gpu, size: PhysicalSize<u32>) -> Option<(u32, u32)> {
        if size.width == 0 || size.height == 0 {
            self.minimized = true;
            return None;
        }
        self.minimized = false;
        let max = gpu.device.limits().max_texture_dimension_2d;
        let (w, h) = (size.width.min(max), size.height.min(max));
        let changed = (w, h) != self.size();
        if changed {
            self.config.width = w;
            self.config.height = h;
        }
        self.surface.configure(&gpu.device, &self.config);
        self.window.request_redraw();
        changed.then_some((w, h))
    }

    /// The next texture to draw into, or why there is none this time.
    pub fn acquire(&mut self, gpu: &Gpu, fatal: &Fatal) -> Acquired {
        let (texture, suboptimal) = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t) => (t, false),
            wgpu::CurrentSurfaceTexture::Suboptimal(t) => (t, true),
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                return Acquired::RetryLater;
            }
            wgpu::CurrentSurfaceTexture::Outdated => {
                self.surface.configure(&gpu.device, &self.config);
                return Acquired::RetryNow;
            }
            wgpu::CurrentSurfaceTexture::Lost => {
                return match gpu.instance.create_surface(self.window.clone()) {
                    Ok(s) => {
                        self.surface = s;
                        self.surface.configure(&gpu.device, &self.config);
                        Acquired::RetryNow
                    }
                    Err(e) => Acquired::Failed(anyhow!("the window's surface was lost: {e}")),
                };
            }
            wgpu::CurrentSurfaceTexture::Validation => {
                // A lost device shows first as a surface that cannot be
                // acquired; polling delivers the loss, the better message.
                let _ = gpu.device.poll(wgpu::PollType::Poll);
                return Acquired::Failed(match fatal.take() {
                    Some(reason) => anyhow!(reason),
                    None => {
                        anyhow!("the window's surface could not be acquired (validation error)")
                    }
                });
            }
        };
        let view = texture
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        Acquired::Frame(Frame {
            texture,
            view,
            suboptimal,
        })
    }

    /// Shows `frame`, then configures a suboptimal surface again.
    pub fn present(&mut self, gpu: &Gpu, frame: Frame) {
        gpu.queue.present(frame.texture);
        if frame.suboptimal {
            self.surface.configure(&gpu.device, &self.config);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wgpu::PresentMode as P;
    use wgpu::TextureFormat as F;

    #[test]
    fn the_format_is_8_bit_srgb_when_offered() {
        assert_eq!(
            pick_format(&[F::Rgba16Float, F::Bgra8Unorm, F::Bgra8UnormSrgb]),
            F::Bgra8UnormSrgb
        );
        assert_eq!(
            pick_format(&[F::Rgb10a2Unorm, F::Rgba8Unorm]),
            F::Rgba8Unorm
        );
        assert_eq!(pick_format(&[F::Rgba16Float]), F::Rgba16Float);
    }

    #[test]
    fn the_resolved_present_mode_follows_wgpus_order() {
        assert_eq!(
            resolved_present_mode(true, &[P::Fifo, P::FifoRelaxed]),
            P::FifoRelaxed
        );
        assert_eq!(resolved_present_mode(true, &[P::Immediate]), P::Fifo);
        assert_eq!(
            resolved_present_mode(false, &[P::Fifo, P::Mailbox]),
            P::Mailbox
        );
        assert_eq!(
            resolved_present_mode(false, &[P::Mailbox, P::Immediate]),
            P::Immediate
        );
        assert_eq!(resolved_present_mode(false, &[P::Fifo]), P::Fifo);
    }
}
