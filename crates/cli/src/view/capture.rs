//! Screenshots: the frame rendered again into a texture that can be read
//! back (a window's surface need not allow copies), written as PNGs of the
//! scene view alone and of the scene with the panel.

use std::path::PathBuf;

use anyhow::{Result, bail};
use ssdo_render::{Gpu, Renderer, Timing, View};
use ssdo_scene::Camera;

use super::app::Viewer;
use super::ui::{PaintJobs, Ui};
use crate::output;

/// Screenshots to take of a source.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Shot {
    /// The scene view alone (what `ssdo render` makes).
    pub scene: Option<PathBuf>,
    /// The whole window, panel included.
    pub ui: Option<PathBuf>,
}

impl Shot {
    /// The files it writes, for the panel's notice.
    pub fn names(&self) -> String {
        let names: Vec<String> = [&self.scene, &self.ui]
            .into_iter()
            .flatten()
            .map(|p| p.display().to_string())
            .collect();
        names.join(", ")
    }
}

/// The screenshot asked for from the keyboard or the panel, waiting for the
/// next frame, and the numbering of their files.
#[derive(Default)]
pub struct Screenshots {
    pub pending: Option<Shot>,
    counter: u32,
}

impl Screenshots {
    /// Asks for a screenshot of the next frame, with or without the panel,
    /// to the next free `ssdo-screenshot-<n>.png`.
    pub fn request(&mut self, with_panel: bool) {
        let path = self.next_path();
        self.pending = Some(if with_panel {
            Shot {
                scene: None,
                ui: Some(path),
            }
        } else {
            Shot {
                scene: Some(path),
                ui: None,
            }
        });
    }

    fn next_path(&mut self) -> PathBuf {
        loop {
            self.counter += 1;
            let p = PathBuf::from(format!("ssdo-screenshot-{}.png", self.counter));
            if !p.exists() {
                return p;
            }
        }
    }
}

/// What a screenshot renders: the frame's camera and view at the window's
/// size and format.
pub struct ShotSource<'a> {
    pub camera: Camera,
    pub view: View,
    pub size: (u32, u32),
    pub format: wgpu::TextureFormat,
    pub ui: &'a Ui,
    pub jobs: &'a PaintJobs,
}

/// Renders `source` again and writes the PNGs `shot` names.
pub fn capture(
    gpu: &Gpu,
    renderer: &mut Renderer,
    source: &ShotSource<'_>,
    shot: &Shot,
) -> Result<()> {
    let (w, h) = source.size;
    let texture = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("screenshot"),
        size: wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: source.format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
    renderer.render(gpu, &source.camera, source.view, &view, false, Timing::Off);
    if let Some(path) = &shot.scene {
        let rgba = read_rgba(gpu, &texture)?;
        output::write_png(path, w, h, &rgba)?;
    }
    if let Some(path) = &shot.ui {
        source.ui.paint(gpu, &view, source.jobs);
        let rgba = read_rgba(gpu, &texture)?;
        output::write_png(path, w, h, &rgba)?;
    }
    Ok(())
}

impl Viewer {
    /// Writes the screenshots asked for: the script's on the `last` frame,
    /// else one the keyboard or the panel asked for. A failure ends a
    /// scripted run and shows in the panel otherwise.
    pub(super) fn take_screenshots(&mut self, last: bool, jobs: &PaintJobs) {
        let shot = if last {
            self.script.final_shot()
        } else {
            self.shots.pending.take()
        };
        let Some(shot) = shot else {
            return;
        };
        let source = ShotSource {
            camera: self.shown.camera.camera(),
            view: self.ui.panel.view,
            size: self.surface.size(),
            format: self.surface.format(),
            ui: &self.ui,
            jobs,
        };
        match capture(&self.gpu, &mut self.renderer, &source, &shot) {
            Err(e) if self.script.frames.is_some() => self.exit = Some(Err(e)),
            Err(e) => self.ui.panel.fail(format!("{e:#}")),
            Ok(()) if !last => self.ui.panel.note(format!("wrote {}", shot.names())),
            Ok(()) => {}
        }
    }
}

/// A display-format texture as opaque RGBA8 (already encoded for display).
fn read_rgba(gpu: &Gpu, texture: &wgpu::Texture) -> Result<Vec<u8>> {
    use wgpu::TextureFormat as F;
    let swap = match texture.format() {
        F::Rgba8Unorm | F::Rgba8UnormSrgb => false,
        F::Bgra8Unorm | F::Bgra8UnormSrgb => true,
        other => bail!("screenshots need an 8-bit window format; this window uses {other:?}"),
    };
    let mut bytes =
        ssdo_render::readback::read_texture_bytes(gpu, texture, wgpu::TextureAspect::All);
    for px in bytes.chunks_exact_mut(4) {
        if swap {
            px.swap(0, 2);
        }
        px[3] = 255;
    }
    Ok(bytes)
}
