//! Records the frame's passes and, when asked, times each one.
//!
//! On real GPUs each pass carries timestamp writes. On CPU rasterisers such
//! as lavapipe timestamps are not to be trusted, so each pass is submitted
//! on its own and timed with the wall clock around its submission and a
//! blocking poll (docs/design.md section 6).

use std::time::Instant;

/// How passes are timed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Timing {
    /// One command buffer, no timing.
    Off,
    /// One submission per pass, wall clock with a blocking poll.
    WallClock,
    /// Timestamp queries around each pass.
    Timestamps,
}

const MAX_PASSES: u32 = 32;

/// One timed pass.
#[derive(Debug, Clone, PartialEq)]
pub struct PassTime {
    pub name: &'static str,
    pub ms: f64,
}

/// Where the passes go: the recorder's own encoder, submitted by
/// [`Recorder::finish`], or one the caller owns and submits.
enum Encoder<'a> {
    Own(wgpu::CommandEncoder),
    Caller(&'a mut wgpu::CommandEncoder),
}

impl Encoder<'_> {
    fn get(&mut self) -> &mut wgpu::CommandEncoder {
        match self {
            Encoder::Own(e) => e,
            Encoder::Caller(e) => e,
        }
    }
}

pub struct Recorder<'a> {
    device: &'a wgpu::Device,
    queue: &'a wgpu::Queue,
    encoder: Option<Encoder<'a>>,
    timing: Timing,
    names: Vec<&'static str>,
    wall_ms: Vec<f64>,
    queries: Option<wgpu::QuerySet>,
}

impl<'a> Recorder<'a> {
    pub fn new(device: &'a wgpu::Device, queue: &'a wgpu::Queue, timing: Timing) -> Recorder<'a> {
        let queries = (timing == Timing::Timestamps).then(|| {
            device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("pass timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count: 2 * MAX_PASSES,
            })
        });
        Recorder {
            device,
            queue,
            encoder: Some(Encoder::Own(
                device.create_command_encoder(&Default::default()),
            )),
            timing,
            names: Vec::new(),
            wall_ms: Vec::new(),
            queries,
        }
    }

    /// Records into the caller's `encoder`, untimed; [`Recorder::finish`]
    /// submits nothing (the caller does).
    pub fn into_encoder(
        device: &'a wgpu::Device,
        queue: &'a wgpu::Queue,
        encoder: &'a mut wgpu::CommandEncoder,
    ) -> Recorder<'a> {
        Recorder {
            device,
            queue,
            encoder: Some(Encoder::Caller(encoder)),
            timing: Timing::Off,
            names: Vec::new(),
            wall_ms: Vec::new(),
            queries: None,
        }
    }

    pub fn encoder(&mut self) -> &mut wgpu::CommandEncoder {
        self.encoder
            .as_mut()
            .expect("recorder already finished")
            .get()
    }

    fn begin(&mut self, name: &'static str) -> Option<(u32, u32)> {
        assert!((self.names.len() as u32) < MAX_PASSES, "too many passes");
        self.names.push(name);
        let i = self.names.len() as u32 - 1;
        self.queries.as_ref().map(|_| (2 * i, 2 * i + 1))
    }

    fn end(&mut self) {
        if self.timing == Timing::WallClock {
            let fresh = Encoder::Own(self.device.create_command_encoder(&Default::default()));
            let Some(Encoder::Own(encoder)) = self.encoder.replace(fresh) else {
                unreachable!("a caller's encoder is never timed")
            };
            let start = Instant::now();
            self.queue.submit([encoder.finish()]);
            let _ = self.device.poll(wgpu::PollType::wait_indefinitely());
            self.wall_ms.push(start.elapsed().as_secs_f64() * 1e3);
        }
    }

    /// Records one compute pass named `name`.
    pub fn compute(&mut self, name: &'static str, f: impl FnOnce(&mut wgpu::ComputePass<'_>)) {
        let writes = self.begin(name);
        {
            let timestamp_writes = writes.map(|(b, e)| wgpu::ComputePassTimestampWrites {
                query_set: self.queries.as_ref().unwrap(),
                beginning_of_pass_write_index: Some(b),
                end_of_pass_write_index: Some(e),
            });
            let mut pass = self.encoder.as_mut().unwrap().get().begin_compute_pass(
                &wgpu::ComputePassDescriptor {
                    label: Some(name),
                    timestamp_writes,
                },
            );
            f(&mut pass);
        }
        self.end();
    }

    /// Records one render pass named `name`.
    pub fn render(
        &mut self,
        name: &'static str,
        color_attachments: &[Option<wgpu::RenderPassColorAttachment<'_>>],
        depth_stencil_attachment: Option<wgpu::RenderPassDepthStencilAttachment<'_>>,
        f: impl FnOnce(&mut wgpu::RenderPass<'_>),
    ) {
        let writes = self.begin(name);
        {
            let timestamp_writes = writes.map(|(b, e)| wgpu::RenderPassTimestampWrites {
                query_set: self.queries.as_ref().unwrap(),
                beginning_of_pass_write_index: Some(b),
                end_of_pass_write_index: Some(e),
            });
            let mut pass = self.encoder.as_mut().unwrap().get().begin_render_pass(
                &wgpu::RenderPassDescriptor {
                    label: Some(name),
                    color_attachments,
                    depth_stencil_attachment,
                    timestamp_writes,
                    occlusion_query_set: None,
                    ..Default::default()
                },
            );
            f(&mut pass);
        }
        self.end();
    }

    /// Submits what is left and returns the pass times (empty when timing is
    /// off). Blocks until the GPU is done when timing. With the caller's
    /// encoder ([`Recorder::into_encoder`]) it submits nothing.
    pub fn finish(mut self) -> Vec<PassTime> {
        let mut encoder = match self.encoder.take().unwrap() {
            Encoder::Own(e) => e,
            Encoder::Caller(_) => return Vec::new(),
        };
        let times = match self.timing {
            Timing::Off => {
                self.queue.submit([encoder.finish()]);
                Vec::new()
            }
            Timing::WallClock => {
                self.queue.submit([encoder.finish()]);
                self.wall_ms.clone()
            }
            Timing::Timestamps => {
                let n = 2 * self.names.len() as u64;
                let resolve = self.device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("timestamps resolve"),
                    size: n * 8,
                    usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
                    mapped_at_creation: false,
                });
                let read = self.device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("timestamps read"),
                    size: n * 8,
                    usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                });
                encoder.resolve_query_set(self.queries.as_ref().unwrap(), 0..n as u32, &resolve, 0);
                encoder.copy_buffer_to_buffer(&resolve, 0, &read, 0, n * 8);
                self.queue.submit([encoder.finish()]);
                let slice = read.slice(..);
                slice.map_async(wgpu::MapMode::Read, |_| {});
                let _ = self.device.poll(wgpu::PollType::wait_indefinitely());
                let data = slice.get_mapped_range().expect("mapped timestamp buffer");
                let ticks: &[u64] = bytemuck::cast_slice(&data);
                let period = self.queue.get_timestamp_period() as f64;
                ticks
                    .chunks_exact(2)
                    .map(|t| t[1].saturating_sub(t[0]) as f64 * period * 1e-6)
                    .collect()
            }
        };
        // A pass made of several GPU passes (the blurs) is one entry.
        let mut merged: Vec<PassTime> = Vec::new();
        for (name, ms) in self.names.iter().zip(times) {
            match merged.last_mut() {
                Some(last) if last.name == *name => last.ms += ms,
                _ => merged.push(PassTime { name, ms }),
            }
        }
        merged
    }
}
