//! The device side of the GPU path: [`GpuSolver`] (a device, its queue and the compiled
//! pipelines) on the adapter that `tension-gpu`'s policy picks.

use std::sync::Arc;

pub(super) use tension_gpu::block_on;

use super::buffers::{GpuSlot, NetBuffers};
use super::records::MAX_BATCH;
use super::shaders::{Pipelines, Shared};
use crate::error::GpuError;
use crate::solver::Solver;

/// The adapter of `tension-gpu`'s policy (hardware first, then a software fallback).
fn find_adapter() -> Result<wgpu::Adapter, GpuError> {
    tension_gpu::find_adapter().map_err(|e| GpuError::NoAdapter { tried: e.tried })
}

/// The adapter the GPU backend would use, or why there is none.
pub(crate) fn probe() -> Result<wgpu::AdapterInfo, GpuError> {
    Ok(find_adapter()?.get_info())
}

/// A GPU ready to run force-reflection sweeps: a device, its queue and the compiled shaders.
///
/// Cheap to clone (the device is shared). Hand it to a [`Solver`] with [`Solver::with_gpu`]; a solver
/// whose backend is [`crate::Backend::Gpu`] and that has none finds an adapter itself on its first solve.
#[derive(Debug, Clone)]
pub struct GpuSolver {
    pub(super) shared: Arc<Shared>,
    pub(super) sweeps_per_readback: u32,
}

/// Default sweeps between two readbacks of the convergence reductions.
pub const DEFAULT_SWEEPS_PER_READBACK: u32 = 8;

impl GpuSolver {
    /// Finds an adapter (hardware first, then a software fallback such as lavapipe) and opens a device
    /// on it with the limits a large net needs.
    pub fn new() -> Result<Self, GpuError> {
        let adapter = find_adapter()?;
        let info = adapter.get_info();
        let al = adapter.limits();
        let limits = wgpu::Limits {
            max_storage_buffer_binding_size: al.max_storage_buffer_binding_size,
            max_buffer_size: al.max_buffer_size,
            max_compute_workgroups_per_dimension: al.max_compute_workgroups_per_dimension,
            ..wgpu::Limits::default()
        };
        let (device, queue) = block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("tension-core solver"),
            required_features: wgpu::Features::empty(),
            required_limits: limits,
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::Performance,
            trace: wgpu::Trace::Off,
        }))
        .map_err(|e| GpuError::RequestDevice {
            adapter: info.name.clone(),
            reason: e.to_string(),
        })?;
        Self::build(device, queue, info)
    }

    /// Uses a device the caller already has (an editor's or renderer's), so both share one GPU. It needs
    /// 8 storage buffers per stage (wgpu's default limits) and buffers as large as the net.
    pub fn with_device(device: wgpu::Device, queue: wgpu::Queue) -> Result<Self, GpuError> {
        let info = device.adapter_info();
        Self::build(device, queue, info)
    }

    fn build(device: wgpu::Device, queue: wgpu::Queue, info: wgpu::AdapterInfo) -> Result<Self, GpuError> {
        let adapter = tension_gpu::describe(&info);
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let pipelines = Pipelines::new(&device);
        if let Some(e) = block_on(scope.pop()) {
            return Err(GpuError::Device { reason: e.to_string() });
        }
        Ok(Self {
            shared: Arc::new(Shared {
                device,
                queue,
                adapter,
                info,
                pipelines,
            }),
            sweeps_per_readback: DEFAULT_SWEEPS_PER_READBACK,
        })
    }

    /// Sweeps run between two readbacks of the convergence reductions (1 to 64; default 8). The GPU
    /// halts a batch itself at the sweep that converges, so this changes only how often the CPU waits
    /// for the GPU: more sweeps mean fewer waits, and up to that many empty dispatches after a halt.
    pub fn with_sweeps_per_readback(mut self, sweeps: u32) -> Self {
        self.sweeps_per_readback = sweeps.clamp(1, MAX_BATCH as u32);
        self
    }

    /// Sweeps between readbacks.
    pub fn sweeps_per_readback(&self) -> u32 {
        self.sweeps_per_readback
    }

    /// The adapter's name and backend, e.g. `llvmpipe (LLVM 19.1.7, 256 bits) (Vulkan)`.
    pub fn adapter_name(&self) -> &str {
        &self.shared.adapter
    }

    /// What wgpu says of the adapter (its [`wgpu::DeviceType`] tells a software one).
    pub fn adapter_info(&self) -> &wgpu::AdapterInfo {
        &self.shared.info
    }

    /// Whether the adapter is a software rasteriser ([`tension_gpu::is_software`]).
    pub fn is_software(&self) -> bool {
        tension_gpu::is_software(&self.shared.info)
    }

    /// The device the sweeps run on.
    pub fn device(&self) -> &wgpu::Device {
        &self.shared.device
    }

    /// The queue the sweeps are submitted to.
    pub fn queue(&self) -> &wgpu::Queue {
        &self.shared.queue
    }
}

impl Solver {
    /// Runs this solver's [`crate::Backend::Gpu`] sweeps on `gpu` (e.g. one sharing the editor's
    /// device) instead of finding an adapter on the first solve.
    pub fn with_gpu(mut self, gpu: GpuSolver) -> Self {
        self.gpu = GpuSlot {
            gpu: Some(gpu),
            buffers: None,
        };
        self
    }

    /// The GPU this solver runs on, once it has one (set by [`Solver::with_gpu`] or its first GPU solve).
    pub fn gpu(&self) -> Option<&GpuSolver> {
        self.gpu.gpu.as_ref()
    }

    pub(super) fn gpu_buffers(&mut self) -> Result<Box<NetBuffers>, GpuError> {
        if let Some(b) = self.gpu.buffers.take() {
            return Ok(b);
        }
        let gpu = match &self.gpu.gpu {
            Some(g) => g.clone(),
            None => {
                let g = GpuSolver::new()?;
                self.gpu.gpu = Some(g.clone());
                g
            }
        };
        Ok(Box::new(NetBuffers::new(&gpu, &self.net)?))
    }
}
