//! Finding a GPU: a wgpu instance over all backends, a hardware adapter if there is one, else a
//! fallback (software) one such as lavapipe, and a tiny `block_on` for wgpu's futures.

use std::future::Future;
use std::pin::pin;
use std::sync::Arc;
use std::task::{Context, Poll, Wake, Waker};
use std::thread::{self, Thread};

use crate::error::RenderError;

/// Runs a future to completion on this thread. wgpu's native futures are ready at once or woken
/// from the thread that polls the device; nothing else is needed for an executor.
pub(crate) fn block_on<F: Future>(future: F) -> F::Output {
    struct Unpark(Thread);
    impl Wake for Unpark {
        fn wake(self: Arc<Self>) {
            self.0.unpark();
        }
    }
    let waker = Waker::from(Arc::new(Unpark(thread::current())));
    let mut cx = Context::from_waker(&waker);
    let mut future = pin!(future);
    loop {
        match future.as_mut().poll(&mut cx) {
            Poll::Ready(v) => return v,
            Poll::Pending => thread::park(),
        }
    }
}

/// A device and queue of the best adapter there is, with that adapter's description: one
/// instance over all backends, a hardware adapter first, then a fallback (software) one such as
/// lavapipe. `WGPU_BACKEND` and the other wgpu environment variables are honoured.
pub(crate) fn open_device() -> Result<(wgpu::Device, wgpu::Queue, wgpu::AdapterInfo), RenderError> {
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
    desc.backends = wgpu::Backends::all();
    let instance = wgpu::Instance::new(desc.with_env());
    let request = |force_fallback_adapter| {
        block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter,
            compatible_surface: None,
            apply_limit_buckets: false,
        }))
    };
    let adapter = match request(false) {
        Ok(a) => a,
        Err(first) => request(true).map_err(|second| {
            let (first, second) = (first.to_string(), second.to_string());
            let tried = if first == second {
                format!("all backends, hardware and fallback: {first}")
            } else {
                format!("all backends: {first}; fallback adapter: {second}")
            };
            RenderError::NoAdapter { tried }
        })?,
    };
    let info = adapter.get_info();
    let limits = wgpu::Limits::downlevel_defaults().using_resolution(adapter.limits());
    let (device, queue) = block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("tension-render"),
        required_features: wgpu::Features::empty(),
        required_limits: limits,
        experimental_features: wgpu::ExperimentalFeatures::disabled(),
        memory_hints: wgpu::MemoryHints::Performance,
        trace: wgpu::Trace::Off,
    }))
    .map_err(|source| RenderError::RequestDevice {
        adapter: info.name.clone(),
        source,
    })?;
    Ok((device, queue, info))
}
