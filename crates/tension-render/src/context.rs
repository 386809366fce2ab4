//! Opening a device on the adapter of `tension-gpu`'s policy (the one the solver uses too):
//! a hardware adapter first, then a fallback (software) one such as lavapipe.

use crate::error::RenderError;

pub(crate) use tension_gpu::block_on;

/// A device and queue on the adapter of the shared policy ([`tension_gpu::find_adapter`]), with
/// that adapter's description. `WGPU_BACKEND` and the other wgpu environment variables are honoured.
pub(crate) fn open_device() -> Result<(wgpu::Device, wgpu::Queue, wgpu::AdapterInfo), RenderError> {
    let adapter = tension_gpu::find_adapter().map_err(|e| RenderError::NoAdapter { tried: e.tried })?;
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
