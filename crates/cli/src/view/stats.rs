//! Frame statistics of the viewer: the mean frame time reported when the
//! window closes, and the smoothed times the panel shows.

use ssdo_render::{Gpu, PassTime, Settings, Timing};

/// How to time the passes when the panel shows them (`wanted`): the wall
/// clock on a CPU rasteriser, timestamp queries where the GPU has them.
pub fn timing(gpu: &Gpu, wanted: bool) -> Timing {
    if !wanted {
        Timing::Off
    } else if gpu.is_cpu() {
        Timing::WallClock
    } else if gpu
        .device
        .features()
        .contains(wgpu::Features::TIMESTAMP_QUERY)
    {
        Timing::Timestamps
    } else {
        Timing::Off
    }
}

/// Frame times: the mean over the frames after the first (which builds
/// pipelines) and a smoothed value for the panel.
#[derive(Default)]
pub struct FrameStats {
    pub frames: u32,
    sum_after_first_ms: f64,
    first_ms: f64,
    /// Smoothed frame time, for the panel.
    pub smooth_ms: f64,
    /// Smoothed per-pass times of the last frames, for the panel.
    pub passes: Vec<PassTime>,
}

impl FrameStats {
    pub fn record(&mut self, ms: f64, passes: Vec<PassTime>) {
        self.frames += 1;
        if self.frames == 1 {
            self.first_ms = ms;
            self.smooth_ms = ms;
        } else {
            self.sum_after_first_ms += ms;
            self.smooth_ms = 0.9 * self.smooth_ms + 0.1 * ms;
        }
        if passes.is_empty() {
            self.passes.clear();
        } else if passes.len() == self.passes.len()
            && passes
                .iter()
                .zip(&self.passes)
                .all(|(a, b)| a.name == b.name)
        {
            for (old, new) in self.passes.iter_mut().zip(&passes) {
                old.ms = 0.9 * old.ms + 0.1 * new.ms;
            }
        } else {
            self.passes = passes;
        }
    }

    pub fn mean_ms(&self) -> f64 {
        match self.frames {
            0 => 0.0,
            1 => self.first_ms,
            n => self.sum_after_first_ms / (n - 1) as f64,
        }
    }

    /// "N frames, mean X ms/frame ..." for stderr, or nothing before the
    /// first frame.
    pub fn report(&self, size: (u32, u32), settings: &Settings, adapter: &str) -> Option<String> {
        if self.frames == 0 {
            return None;
        }
        let mean = self.mean_ms();
        Some(format!(
            "{} frames, mean {:.1} ms/frame ({:.1} fps{}) at {}x{}, {} N={}, on {}",
            self.frames,
            mean,
            if mean > 0.0 { 1000.0 / mean } else { 0.0 },
            if self.frames > 1 {
                ", first frame excluded"
            } else {
                ""
            },
            size.0,
            size.1,
            settings.method,
            settings.samples,
            adapter
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pass(name: &'static str, ms: f64) -> PassTime {
        PassTime { name, ms }
    }

    #[test]
    fn the_mean_leaves_out_the_first_frame() {
        let mut s = FrameStats::default();
        assert_eq!(s.mean_ms(), 0.0);
        s.record(100.0, Vec::new());
        assert_eq!(s.mean_ms(), 100.0);
        s.record(10.0, Vec::new());
        s.record(20.0, Vec::new());
        assert_eq!(s.mean_ms(), 15.0);
        let line = s
            .report((64, 32), &Settings::default(), "lavapipe")
            .unwrap();
        assert!(
            line.starts_with(
                "3 frames, mean 15.0 ms/frame (66.7 fps, first frame excluded) at 64x32"
            ),
            "{line}"
        );
    }

    #[test]
    fn pass_times_are_smoothed_while_the_passes_stay_the_same() {
        let mut s = FrameStats::default();
        s.record(1.0, vec![pass("a", 10.0), pass("b", 20.0)]);
        s.record(1.0, vec![pass("a", 20.0), pass("b", 20.0)]);
        assert!((s.passes[0].ms - 11.0).abs() < 1e-9);
        assert_eq!(s.passes[1].ms, 20.0);
        s.record(1.0, vec![pass("c", 5.0)]);
        assert_eq!(s.passes.len(), 1);
        assert_eq!(s.passes[0].ms, 5.0);
        s.record(1.0, Vec::new());
        assert!(s.passes.is_empty());
        assert!(
            FrameStats::default()
                .report((1, 1), &Settings::default(), "x")
                .is_none()
        );
    }
}
