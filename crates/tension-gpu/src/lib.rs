//! The one adapter policy of the tension crates, shared by the GPU solver (`tension-core`, feature
//! `gpu`), the renderer (`tension-render`) and the `animate` binary's `--backend auto`:
//!
//! * one wgpu instance over the primary backends ([`BACKENDS`]: Vulkan, Metal, DX12; GL's compute
//!   is too limited for the solver), `WGPU_BACKEND` and wgpu's other variables honoured;
//! * a hardware adapter first, then a fallback one (a software rasteriser such as lavapipe);
//! * an adapter is software when wgpu says its [`wgpu::DeviceType`] is `Cpu` ([`is_software`]),
//!   never by matching its name.
//!
//! ```no_run
//! let adapter = tension_gpu::find_adapter()?;
//! let info = adapter.get_info();
//! println!("{} (software: {})", tension_gpu::describe(&info), tension_gpu::is_software(&info));
//! # Ok::<(), tension_gpu::NoAdapter>(())
//! ```

use std::future::Future;
use std::pin::pin;
use std::sync::Arc;
use std::task::{Context, Poll, Wake, Waker};
use std::thread::{self, Thread};

/// The backends the policy searches (before `WGPU_BACKEND` overrides them).
pub const BACKENDS: wgpu::Backends = wgpu::Backends::PRIMARY;

/// No adapter could be found: what was tried and what wgpu answered.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("no GPU adapter ({tried})")]
pub struct NoAdapter {
    /// The backends and adapters tried, with wgpu's answers.
    pub tried: String,
}

/// Runs a future to completion on this thread. wgpu's native futures are ready at once or woken
/// from the thread that polls the device; nothing else is needed for an executor.
pub fn block_on<F: Future>(future: F) -> F::Output {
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

/// The adapter the policy picks: a hardware one over [`BACKENDS`] if there is one, else a
/// fallback (software) one.
pub fn find_adapter() -> Result<wgpu::Adapter, NoAdapter> {
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
    desc.backends = BACKENDS;
    let instance = wgpu::Instance::new(desc.with_env());
    let request = |force_fallback_adapter| {
        block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter,
            compatible_surface: None,
            apply_limit_buckets: false,
        }))
    };
    match request(false) {
        Ok(a) => Ok(a),
        Err(first) => request(true).map_err(|second| {
            let (first, second) = (first.to_string(), second.to_string());
            let tried = if first == second {
                format!("Vulkan, Metal and DX12, hardware and fallback: {first}")
            } else {
                format!("Vulkan, Metal and DX12: {first}; fallback adapter: {second}")
            };
            NoAdapter { tried }
        }),
    }
}

/// Whether an adapter is a software rasteriser (lavapipe, llvmpipe, SwiftShader, WARP), as wgpu
/// reports it: such an adapter draws correctly, but the parallel CPU solver outruns its compute.
pub fn is_software(info: &wgpu::AdapterInfo) -> bool {
    info.device_type == wgpu::DeviceType::Cpu
}

/// An adapter's name and backend, e.g. `llvmpipe (LLVM 19.1.7, 256 bits) (Vulkan)`.
pub fn describe(info: &wgpu::AdapterInfo) -> String {
    format!("{} ({:?})", info.name, info.backend)
}

/// The adapter the policy would pick, described, or why there is none; opens no device.
pub fn probe() -> Result<wgpu::AdapterInfo, NoAdapter> {
    Ok(find_adapter()?.get_info())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn software_is_told_by_the_device_type_not_the_name() {
        let mut info = wgpu::AdapterInfo::new(wgpu::DeviceType::Cpu, wgpu::Backend::Vulkan);
        info.name = "llvmpipe (LLVM 19.1.7, 256 bits)".into();
        assert!(is_software(&info));
        assert_eq!(describe(&info), "llvmpipe (LLVM 19.1.7, 256 bits) (Vulkan)");
        info.device_type = wgpu::DeviceType::DiscreteGpu;
        info.name = "SwiftShader software".into();
        assert!(!is_software(&info), "a hardware adapter whatever its name");
    }

    #[test]
    fn a_future_that_is_ready_at_once_completes() {
        assert_eq!(block_on(async { 42 }), 42);
    }
}
