//! Scripted runs, for tests and benchmarks: `--frames` (render N frames,
//! then exit), the final screenshots and `--save-scene`, and the hidden
//! testing aids (a resize script, dropped files, a device loss at a tick).

use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::{Result, anyhow};
use winit::dpi::PhysicalSize;

use super::app::Viewer;
use super::capture::Shot;

/// A scripted run (--frames) gives up when its window stays minimised this
/// long.
const MINIMISED_TIMEOUT: Duration = Duration::from_secs(10);

/// A scripted resize: at redraw tick `tick`, make the window `width` x
/// `height` (0 x 0: as if minimised).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ResizeStep {
    pub tick: u32,
    pub width: u32,
    pub height: u32,
}

/// Parses "TICK:WxH,TICK:WxH,...".
pub fn parse_resize_script(s: &str) -> Result<Vec<ResizeStep>, String> {
    s.split(',')
        .filter(|p| !p.trim().is_empty())
        .map(|p| {
            let bad = || format!("resize script step '{p}': expected TICK:WxH");
            let (t, size) = p.trim().split_once(':').ok_or_else(bad)?;
            let (w, h) = size.split_once('x').ok_or_else(bad)?;
            Ok(ResizeStep {
                tick: t.parse().map_err(|_| bad())?,
                width: w.parse().map_err(|_| bad())?,
                height: h.parse().map_err(|_| bad())?,
            })
        })
        .collect()
}

/// What a scripted run was asked for, and where it is.
pub struct Script {
    /// Frames to render before exiting; `None` in an interactive session.
    pub frames: Option<u32>,
    /// Redraw requests so far (the clock of the resize script).
    ticks: u32,
    resizes: Vec<ResizeStep>,
    drops: Vec<PathBuf>,
    /// Screenshots of the last frame.
    final_shot: Shot,
    save_at_exit: Option<PathBuf>,
    lose_device_at: Option<u32>,
    minimized_since: Option<Instant>,
}

impl Script {
    pub fn new(
        frames: Option<u32>,
        final_shot: Shot,
        resizes: Vec<ResizeStep>,
        drops: Vec<PathBuf>,
        save_at_exit: Option<PathBuf>,
        lose_device_at: Option<u32>,
    ) -> Script {
        Script {
            frames,
            ticks: 0,
            resizes,
            drops,
            final_shot,
            save_at_exit,
            lose_device_at,
            minimized_since: None,
        }
    }

    /// Counts a redraw request and returns the resizes due at it.
    pub fn tick(&mut self) -> Vec<ResizeStep> {
        self.ticks += 1;
        let now = self.ticks;
        let due = self
            .resizes
            .iter()
            .copied()
            .filter(|s| s.tick == now)
            .collect();
        self.resizes.retain(|s| s.tick > now);
        due
    }

    /// Whether the device is to be destroyed at this tick.
    pub fn loses_device_now(&self) -> bool {
        self.lose_device_at == Some(self.ticks)
    }

    /// Whether resizes are still to come (they go on while minimised).
    pub fn resizes_pending(&self) -> bool {
        !self.resizes.is_empty()
    }

    /// The next file to drop. Drops go one at a time: each waits for the
    /// last load (`loading`).
    pub fn next_drop(&mut self, loading: bool) -> Option<PathBuf> {
        (!loading && !self.drops.is_empty()).then(|| self.drops.remove(0))
    }

    /// A redraw found the window minimised: the error that ends a scripted
    /// run stuck there for too long.
    pub fn minimised(&mut self, frames_done: u32) -> Option<anyhow::Error> {
        let since = *self.minimized_since.get_or_insert_with(Instant::now);
        let frames = self.frames?;
        (since.elapsed() > MINIMISED_TIMEOUT).then(|| {
            anyhow!(
                "the window stayed minimised for {} s: {} of {} frames rendered",
                MINIMISED_TIMEOUT.as_secs(),
                frames_done,
                frames
            )
        })
    }

    /// A redraw found the window shown.
    pub fn shown(&mut self) {
        self.minimized_since = None;
    }

    /// Whether the frame about to be drawn, after `frames_done`, ends the
    /// run: a scripted run ends with the frame after its loads are done.
    pub fn is_last_frame(&self, loading: bool, frames_done: u32) -> bool {
        let settled = !loading && self.drops.is_empty();
        settled && matches!(self.frames, Some(n) if frames_done + 1 >= n)
    }

    /// The screenshots of the last frame, if any were asked for.
    pub fn final_shot(&self) -> Option<Shot> {
        let shot = self.final_shot.clone();
        (shot.scene.is_some() || shot.ui.is_some()).then_some(shot)
    }

    /// The scene file to save after the last frame (once).
    pub fn take_save_at_exit(&mut self) -> Option<PathBuf> {
        self.save_at_exit.take()
    }
}

impl Viewer {
    /// What the script does at this redraw, before the frame: its resizes,
    /// the device loss, the next dropped file.
    pub(super) fn run_script_step(&mut self) {
        for step in self.script.tick() {
            self.scripted_resize(step);
        }
        if self.script.loses_device_now() {
            self.gpu.device.destroy();
        }
        if let Some(path) = self.script.next_drop(self.loader.is_busy()) {
            self.open_dropped(&path);
        }
    }

    fn scripted_resize(&mut self, step: ResizeStep) {
        if step.width == 0 || step.height == 0 {
            // What a minimise reports on most platforms; X servers refuse a
            // real 0 x 0 window.
            self.resize(PhysicalSize::new(0, 0));
            return;
        }
        let window = self.surface.window.clone();
        if self.surface.minimized {
            self.resize(window.inner_size());
        }
        if let Some(now) = window.request_inner_size(PhysicalSize::new(step.width, step.height)) {
            self.resize(now);
        }
    }

    /// After the last frame: saves the scene when asked to; the outcome
    /// ends the run.
    pub(super) fn finish_script(&mut self) -> Result<()> {
        match self.script.take_save_at_exit() {
            Some(path) => self.shown.write(&path, &self.ui.panel.settings),
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn script(frames: Option<u32>, resizes: Vec<ResizeStep>, drops: Vec<PathBuf>) -> Script {
        Script::new(frames, Shot::default(), resizes, drops, None, Some(2))
    }

    #[test]
    fn a_resize_script_parses_and_bad_steps_are_named() {
        assert_eq!(
            parse_resize_script("2:64x48, 5:0x0,").unwrap(),
            vec![
                ResizeStep {
                    tick: 2,
                    width: 64,
                    height: 48
                },
                ResizeStep {
                    tick: 5,
                    width: 0,
                    height: 0
                },
            ]
        );
        let e = parse_resize_script("2:64x48,3-10x10").unwrap_err();
        assert!(e.contains("'3-10x10'"), "{e}");
        assert!(parse_resize_script("1:ax2").is_err());
    }

    #[test]
    fn resizes_come_due_at_their_tick_once() {
        let step = |tick| ResizeStep {
            tick,
            width: 10,
            height: 10,
        };
        let mut s = script(None, vec![step(2), step(3), step(3)], Vec::new());
        assert!(s.tick().is_empty());
        assert!(!s.loses_device_now());
        assert_eq!(s.tick(), vec![step(2)]);
        assert!(s.loses_device_now());
        assert!(s.resizes_pending());
        assert_eq!(s.tick().len(), 2);
        assert!(!s.resizes_pending());
        assert!(s.tick().is_empty());
    }

    #[test]
    fn the_last_frame_waits_for_the_drops_and_the_loads() {
        let mut s = script(Some(2), Vec::new(), vec!["a.toml".into(), "b.obj".into()]);
        assert!(!s.is_last_frame(false, 5));
        assert_eq!(s.next_drop(true), None);
        assert_eq!(s.next_drop(false), Some(PathBuf::from("a.toml")));
        assert_eq!(s.next_drop(false), Some(PathBuf::from("b.obj")));
        assert!(!s.is_last_frame(true, 5), "a load is still running");
        assert!(!s.is_last_frame(false, 0));
        assert!(s.is_last_frame(false, 1));
        assert!(!script(None, Vec::new(), Vec::new()).is_last_frame(false, 100));
    }

    #[test]
    fn only_a_scripted_run_gives_up_while_minimised() {
        let mut s = script(None, Vec::new(), Vec::new());
        assert!(s.minimised(0).is_none());
        let mut s = script(Some(3), Vec::new(), Vec::new());
        s.minimized_since = Some(Instant::now() - MINIMISED_TIMEOUT - Duration::from_secs(1));
        let e = s.minimised(1).unwrap().to_string();
        assert!(e.contains("1 of 3 frames"), "{e}");
        s.shown();
        assert!(s.minimised(1).is_none());
    }
}
