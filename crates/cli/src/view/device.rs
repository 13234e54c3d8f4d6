//! Device loss and uncaught GPU errors: wgpu reports them from its own
//! callbacks, which keep the first one here for the event loop to end with.

use std::sync::{Arc, Mutex};

use ssdo_render::Gpu;

/// The first fatal GPU problem reported, shared with wgpu's callbacks.
#[derive(Clone, Default)]
pub struct Fatal(Arc<Mutex<Option<String>>>);

impl Fatal {
    /// Watches `gpu` for a lost device and for uncaught errors.
    pub fn watch(gpu: &Gpu) -> Fatal {
        let fatal = Fatal::default();
        {
            let fatal = fatal.clone();
            gpu.device.set_device_lost_callback(move |reason, message| {
                let detail = message.lines().next().unwrap_or("").to_string();
                fatal.keep_first(
                    format!("the GPU device was lost ({reason:?}) {detail}")
                        .trim()
                        .to_string(),
                );
            });
        }
        {
            let fatal = fatal.clone();
            gpu.device
                .on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
                    let text = match &e {
                        wgpu::Error::OutOfMemory { .. } => "out of GPU memory".to_string(),
                        other => format!(
                            "GPU error: {}",
                            other.to_string().lines().next().unwrap_or("")
                        ),
                    };
                    fatal.keep_first(text);
                }));
        }
        fatal
    }

    fn keep_first(&self, message: String) {
        self.0.lock().unwrap().get_or_insert(message);
    }

    /// The problem reported, once.
    pub fn take(&self) -> Option<String> {
        self.0.lock().unwrap().take()
    }
}
