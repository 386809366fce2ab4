//! The GPU backend: force reflection in WGSL compute shaders (wgpu), the twin of [`super::cpu`].
//!
//! Each sweep is three dispatches, each the twin of a piece of the CPU path:
//! `forces.wgsl` (the external forces of the few forced points: fiber pulls from the current positions
//! plus applied forces, as `Solver::update_external_forces` computes them), `relax.wgsl` (gather and
//! advance over the sliced-CSR rows, as [`super::cpu::sweep`], with per-workgroup reductions) and
//! `reduce.wgsl` (the sweep's residual maximum, sum of squares, largest move and first non-finite
//! point, and the checks of `Solver::solve_for`). The net is uploaded once; positions stay on the GPU in
//! three ping-pong buffers (x, prev, out) between sweeps, solves and increments, and only what the CPU
//! changed (hinge-carried bone points, restored frames, turned floor normals) is uploaded again.
//!
//! The Chebyshev schedule is the CPU path's: the CPU plans the weights of a batch of sweeps (8 by
//! default, [`GpuSolver::with_sweeps_per_readback`]) and writes them as one `Params` uniform per sweep.
//! The GPU records every sweep's reductions and halts the batch at the first sweep after which the
//! schedule could not have been planned (converged, non-finite, diverging, a restart, a stall); the CPU
//! reads the records back, replays the schedule over them and plans the next batch. So the GPU runs the
//! same sweeps with the same weights as the CPU would, and reads back only a kilobyte per batch, plus
//! the positions at the end of a solve.
//!
//! Agreement: on Mesa lavapipe the positions are bit-identical to the reference's, in the same number
//! of sweeps. A hardware GPU may fuse multiply-adds and round division and square roots an ulp
//! differently, so `tests/gpu_parity.rs` bounds the difference: 1e-5 of the mean arc rest length after
//! a sweep, 5e-3 at convergence. Limits: at most [`records::MAX_LAWS`] spring laws, and buffers within
//! the device's binding size (a [`GpuError`] otherwise).
//!
//! ```no_run
//! use tension_core::{Backend, GpuSolver, Solver, SolverConfig};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let sheet = tension_core::synthetic::sheet(&tension_core::synthetic::SheetSpec::new(40, 40))?;
//! let gpu = GpuSolver::new()?; // or GpuSolver::with_device(device, queue) to share the app's device
//! println!("solving on {}", gpu.adapter_name());
//! let config = SolverConfig { backend: Backend::Gpu, ..SolverConfig::default() };
//! let centre = sheet.centre();
//! let mut solver = Solver::new(sheet.net, config).with_gpu(gpu);
//! solver.set_activation(0, 1.0)?;
//! let report = solver.solve()?;
//! println!("{report:?}, centre at {}", solver.position(centre));
//! # Ok(()) }
//! ```

pub mod records;

use std::future::Future;
use std::pin::pin;
use std::sync::Arc;
use std::task::{Context, Poll, Wake, Waker};
use std::thread::{self, Thread};

use glam::Vec3;
use records::*;

use super::{Acceleration, STALL_SWEEPS, SolveReport, Solver, SweepStats};
use crate::error::{GpuError, SolveError};
use crate::muscle::MuscleKind;
use crate::net::{FloorRecord, SLICE, TensionNet};
use crate::spring::SpringLaw;

/// Runs a future to completion on this thread (wgpu's native futures are ready at once or woken by
/// the thread that polls the device).
fn block_on<F: Future>(future: F) -> F::Output {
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

/// Finds the best adapter there is: one instance over the primary backends (Vulkan, Metal, DX12; GL's
/// compute is too limited), a hardware adapter first, then a fallback (software) one such as lavapipe.
/// `WGPU_BACKEND` and wgpu's other variables are honoured.
fn find_adapter() -> Result<wgpu::Adapter, GpuError> {
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
    desc.backends = wgpu::Backends::PRIMARY;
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
            GpuError::NoAdapter { tried }
        }),
    }
}

/// The name and backend of the adapter the GPU backend would use, or why there is none.
pub fn probe() -> Result<String, GpuError> {
    let info = find_adapter()?.get_info();
    Ok(format!("{} ({:?})", info.name, info.backend))
}

/// The compiled pipelines of the three stages and their layouts, for one device.
#[derive(Debug)]
struct Pipelines {
    forces: wgpu::ComputePipeline,
    relax: wgpu::ComputePipeline,
    reduce: wgpu::ComputePipeline,
    forces_layout: wgpu::BindGroupLayout,
    relax_layout: wgpu::BindGroupLayout,
    reduce_layout: wgpu::BindGroupLayout,
}

#[derive(Debug)]
struct Shared {
    device: wgpu::Device,
    queue: wgpu::Queue,
    adapter: String,
    pipelines: Pipelines,
}

/// A GPU ready to run force-reflection sweeps: a device, its queue and the compiled shaders.
///
/// Cheap to clone (the device is shared). Hand it to a [`Solver`] with [`Solver::with_gpu`]; a solver
/// whose backend is [`super::Backend::Gpu`] and that has none finds an adapter itself on its first solve.
#[derive(Debug, Clone)]
pub struct GpuSolver {
    shared: Arc<Shared>,
    sweeps_per_readback: u32,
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
        Self::build(device, queue, format!("{} ({:?})", info.name, info.backend))
    }

    /// Uses a device the caller already has (an editor's or renderer's), so both share one GPU. It needs
    /// 8 storage buffers per stage (wgpu's default limits) and buffers as large as the net.
    pub fn with_device(device: wgpu::Device, queue: wgpu::Queue) -> Result<Self, GpuError> {
        let info = device.adapter_info();
        Self::build(device, queue, format!("{} ({:?})", info.name, info.backend))
    }

    fn build(device: wgpu::Device, queue: wgpu::Queue, adapter: String) -> Result<Self, GpuError> {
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

    /// The device the sweeps run on.
    pub fn device(&self) -> &wgpu::Device {
        &self.shared.device
    }

    /// The queue the sweeps are submitted to.
    pub fn queue(&self) -> &wgpu::Queue {
        &self.shared.queue
    }
}

fn storage_entry(binding: u32, read_only: bool) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

fn uniform_entry(binding: u32, dynamic: bool) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: dynamic,
            min_binding_size: wgpu::BufferSize::new(std::mem::size_of::<Params>() as u64).filter(|_| dynamic),
        },
        count: None,
    }
}

impl Pipelines {
    fn new(device: &wgpu::Device) -> Self {
        let layout = |label, entries: &[wgpu::BindGroupLayoutEntry]| {
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some(label),
                entries,
            })
        };
        let forces_layout = layout(
            "forces",
            &[
                uniform_entry(0, true),
                storage_entry(1, true),
                storage_entry(2, false),
                storage_entry(3, true),
                storage_entry(4, true),
                storage_entry(5, false),
            ],
        );
        let relax_layout = layout(
            "relax",
            &[
                uniform_entry(0, true),
                storage_entry(1, true),
                storage_entry(2, true),
                storage_entry(3, false),
                storage_entry(4, true),
                storage_entry(5, true),
                storage_entry(6, true),
                storage_entry(7, true),
                uniform_entry(8, false),
                storage_entry(9, false),
            ],
        );
        let reduce_layout = layout("reduce", &[uniform_entry(0, true), storage_entry(1, false)]);
        let pipeline = |name: &str, src: &str, bgl: &wgpu::BindGroupLayout| {
            let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(name),
                source: wgpu::ShaderSource::Wgsl(stage_source(src).into()),
            });
            let pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(name),
                bind_group_layouts: &[Some(bgl)],
                immediate_size: 0,
            });
            device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(name),
                layout: Some(&pl),
                module: &module,
                entry_point: Some("main"),
                compilation_options: Default::default(),
                cache: None,
            })
        };
        Self {
            forces: pipeline("forces.wgsl", SHADERS[0].1, &forces_layout),
            relax: pipeline("relax.wgsl", SHADERS[1].1, &relax_layout),
            reduce: pipeline("reduce.wgsl", SHADERS[2].1, &reduce_layout),
            forces_layout,
            relax_layout,
            reduce_layout,
        }
    }
}

/// The buffers of one net on one device, and what the CPU last knew to be in them.
#[derive(Debug)]
struct NetBuffers {
    gpu: GpuSolver,
    n: usize,
    slice_count: u32,
    partial_count: u32,
    positions: [wgpu::Buffer; 3],
    /// Which of `positions` hold x, prev and out now.
    roles: [usize; 3],
    ext: wgpu::Buffer,
    // Held so the bind groups that name them stay valid.
    _rows: wgpu::Buffer,
    _slots: wgpu::Buffer,
    floors: wgpu::Buffer,
    _laws: wgpu::Buffer,
    reduce: wgpu::Buffer,
    params: wgpu::Buffer,
    forced: wgpu::Buffer,
    fibers: wgpu::Buffer,
    header_readback: wgpu::Buffer,
    positions_readback: wgpu::Buffer,
    /// Relax bind groups by (x, prev) roles (out is the third).
    relax_groups: Vec<wgpu::BindGroup>,
    /// Forces bind groups by x role.
    forces_groups: Vec<wgpu::BindGroup>,
    reduce_group: wgpu::BindGroup,
    /// What the GPU's x and prev buffers hold, and the floors it has.
    mirror_x: Vec<[f32; 4]>,
    mirror_prev: Vec<[f32; 4]>,
    mirror_floors: Vec<FloorRecord>,
    /// The forced points and fibers uploaded, and how many.
    uploaded_forces: (Vec<ForcedRecord>, Vec<FiberRecord>),
    forced_count: u32,
}

/// A solver's GPU state: the device it uses and, once a solve ran, its net's buffers. A clone keeps
/// the device and uploads the net again on its next solve (two solvers never share state buffers).
#[derive(Debug, Default)]
pub(crate) struct GpuSlot {
    gpu: Option<GpuSolver>,
    buffers: Option<Box<NetBuffers>>,
}

impl Clone for GpuSlot {
    fn clone(&self) -> Self {
        Self {
            gpu: self.gpu.clone(),
            buffers: None,
        }
    }
}

const POS_BYTES: u64 = 16;

fn perm_index(x: usize, prev: usize) -> usize {
    x * 3 + prev
}

impl NetBuffers {
    fn new(gpu: &GpuSolver, net: &TensionNet) -> Result<Self, GpuError> {
        let device = &gpu.shared.device;
        if net.laws.len() > MAX_LAWS {
            return Err(GpuError::TooManyLaws {
                laws: net.laws.len(),
                max: MAX_LAWS,
            });
        }
        let n = net.point_count();
        let slice_count = n.div_ceil(SLICE) as u32;
        let partial_count = (n as u32).div_ceil(RELAX_WG).max(1);
        let slots: Vec<SlotRecord> = (0..net.neighbours.len())
            .map(|s| SlotRecord {
                neighbour: net.neighbours[s],
                law: net.law[s],
                rest_len: net.rest_len[s],
            })
            .collect();
        let limits = device.limits();
        let slot_bytes = (slots.len() * std::mem::size_of::<SlotRecord>()) as u64;
        let pos_bytes = (n as u64 * POS_BYTES).max(POS_BYTES);
        for (what, bytes) in [("arc slots", slot_bytes), ("positions", pos_bytes)] {
            let limit = limits.max_storage_buffer_binding_size.min(limits.max_buffer_size);
            if bytes > limit {
                return Err(GpuError::BufferTooLarge { what, bytes, limit });
            }
        }
        let mut rows: Vec<u32> = net.slice_base.clone();
        rows.extend(
            net.degree
                .iter()
                .zip(&net.kinds)
                .map(|(&d, k)| if k.is_free() { d } else { d | FIXED_BIT }),
        );
        let mut laws = vec![SpringLaw::new(0.0, 2.0, 1.0); MAX_LAWS];
        laws[..net.laws.len()].copy_from_slice(&net.laws);

        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let oom = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        use wgpu::BufferUsages as U;
        let init = |label: &str, bytes: &[u8], usage: U| {
            let size = (bytes.len() as u64).max(16).next_multiple_of(4);
            let b = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage: usage | U::COPY_DST,
                mapped_at_creation: false,
            });
            if !bytes.is_empty() {
                gpu.shared.queue.write_buffer(&b, 0, bytes);
            }
            b
        };
        let empty = |label: &str, size: u64, usage: U| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: size.max(16),
                usage,
                mapped_at_creation: false,
            })
        };
        let pos_usage = U::STORAGE | U::COPY_DST | U::COPY_SRC;
        let positions = [
            empty("x", pos_bytes, pos_usage),
            empty("prev", pos_bytes, pos_usage),
            empty("out", pos_bytes, pos_usage),
        ];
        let ext = empty("ext", pos_bytes, U::STORAGE | U::COPY_DST);
        let rows = init("rows", bytemuck::cast_slice(&rows), U::STORAGE);
        let slots = init("slots", bytemuck::cast_slice(&slots), U::STORAGE);
        let floors = init("floors", bytemuck::cast_slice(&net.floors), U::STORAGE);
        let laws = init("laws", bytemuck::cast_slice(&laws), U::UNIFORM);
        let header = std::mem::size_of::<ReduceHeader>() as u64;
        let reduce = empty(
            "reduce",
            header + partial_count as u64 * std::mem::size_of::<SweepRecord>() as u64,
            U::STORAGE | U::COPY_DST | U::COPY_SRC,
        );
        let params = empty("params", PARAMS_STRIDE * MAX_BATCH as u64, U::UNIFORM | U::COPY_DST);
        let forced = empty("forced", 32, U::STORAGE | U::COPY_DST);
        let fibers = empty("fibers", 32, U::STORAGE | U::COPY_DST);
        let header_readback = empty("reduce readback", header, U::MAP_READ | U::COPY_DST);
        let positions_readback = empty("positions readback", 2 * pos_bytes, U::MAP_READ | U::COPY_DST);
        let p = &gpu.shared.pipelines;
        let params_binding = wgpu::BindingResource::Buffer(wgpu::BufferBinding {
            buffer: &params,
            offset: 0,
            size: wgpu::BufferSize::new(std::mem::size_of::<Params>() as u64),
        });
        let mut relax_groups = Vec::with_capacity(9);
        for xr in 0..3 {
            for pr in 0..3 {
                // Only permutations are used; the diagonal is never bound (x and prev differ).
                let outr = if xr == pr { (xr + 1) % 3 } else { 3 - xr - pr };
                let pr = if xr == pr { (xr + 2) % 3 } else { pr };
                let buffers = [
                    &positions[xr],
                    &positions[pr],
                    &positions[outr],
                    &ext,
                    &rows,
                    &slots,
                    &floors,
                    &laws,
                    &reduce,
                ];
                let mut entries = vec![wgpu::BindGroupEntry {
                    binding: 0,
                    resource: params_binding.clone(),
                }];
                entries.extend(buffers.iter().enumerate().map(|(k, b)| wgpu::BindGroupEntry {
                    binding: k as u32 + 1,
                    resource: b.as_entire_binding(),
                }));
                relax_groups.push(device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("relax"),
                    layout: &p.relax_layout,
                    entries: &entries,
                }));
            }
        }
        let reduce_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("reduce"),
            layout: &p.reduce_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: params_binding.clone(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: reduce.as_entire_binding(),
                },
            ],
        });
        let mut me = Self {
            gpu: gpu.clone(),
            n,
            slice_count,
            partial_count,
            positions,
            roles: [0, 1, 2],
            ext,
            _rows: rows,
            _slots: slots,
            floors,
            _laws: laws,
            reduce,
            params,
            forced,
            fibers,
            header_readback,
            positions_readback,
            relax_groups,
            forces_groups: Vec::new(),
            reduce_group,
            // NaN bits never equal a real position, so the first sync uploads everything.
            mirror_x: vec![[f32::NAN; 4]; n],
            mirror_prev: vec![[f32::NAN; 4]; n],
            mirror_floors: net.floors.clone(),
            uploaded_forces: (Vec::new(), Vec::new()),
            forced_count: 0,
        };
        me.rebuild_forces_groups();
        if let Some(e) = block_on(oom.pop()) {
            drop(block_on(scope.pop()));
            return Err(GpuError::Device { reason: e.to_string() });
        }
        if let Some(e) = block_on(scope.pop()) {
            return Err(GpuError::Device { reason: e.to_string() });
        }
        Ok(me)
    }

    fn rebuild_forces_groups(&mut self) {
        let device = &self.gpu.shared.device;
        let params_binding = wgpu::BindingResource::Buffer(wgpu::BufferBinding {
            buffer: &self.params,
            offset: 0,
            size: wgpu::BufferSize::new(std::mem::size_of::<Params>() as u64),
        });
        self.forces_groups = (0..3)
            .map(|xr| {
                let buffers = [&self.positions[xr], &self.ext, &self.forced, &self.fibers, &self.reduce];
                let mut entries = vec![wgpu::BindGroupEntry {
                    binding: 0,
                    resource: params_binding.clone(),
                }];
                entries.extend(buffers.iter().enumerate().map(|(k, b)| wgpu::BindGroupEntry {
                    binding: k as u32 + 1,
                    resource: b.as_entire_binding(),
                }));
                device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("forces"),
                    layout: &self.gpu.shared.pipelines.forces_layout,
                    entries: &entries,
                })
            })
            .collect();
    }

    fn queue(&self) -> &wgpu::Queue {
        &self.gpu.shared.queue
    }

    /// Uploads the records of `now` that differ from `mirror` (in runs), then remembers them.
    fn upload_changes<T: bytemuck::Pod + PartialEq>(
        queue: &wgpu::Queue,
        buf: &wgpu::Buffer,
        now: &[T],
        mirror: &mut [T],
    ) {
        let size = std::mem::size_of::<T>();
        let same = |a: &T, b: &T| bytemuck::bytes_of(a) == bytemuck::bytes_of(b);
        let mut i = 0;
        while i < now.len() {
            if same(&now[i], &mirror[i]) {
                i += 1;
                continue;
            }
            // A run of changes, bridging gaps of up to 64 unchanged records.
            let start = i;
            let mut end = i + 1;
            let mut gap = 0;
            let mut j = end;
            while j < now.len() && gap <= 64 {
                if same(&now[j], &mirror[j]) {
                    gap += 1;
                } else {
                    gap = 0;
                    end = j + 1;
                }
                j += 1;
            }
            queue.write_buffer(buf, (start * size) as u64, bytemuck::cast_slice(&now[start..end]));
            mirror[start..end].copy_from_slice(&now[start..end]);
            i = end;
        }
    }

    /// Brings the GPU's x (and prev, unless it is to be a copy of x), floors and forces up to the solver's.
    fn sync(&mut self, solver: &Solver, with_prev: bool, encoder: &mut wgpu::CommandEncoder) {
        let queue = self.gpu.shared.queue.clone();
        let [xr, pr, _] = self.roles;
        Self::upload_changes(&queue, &self.positions[xr], &solver.x, &mut self.mirror_x);
        if with_prev {
            Self::upload_changes(&queue, &self.positions[pr], &solver.prev, &mut self.mirror_prev);
        } else {
            encoder.copy_buffer_to_buffer(
                &self.positions[xr],
                0,
                &self.positions[pr],
                0,
                self.n as u64 * POS_BYTES,
            );
            self.mirror_prev.copy_from_slice(&self.mirror_x);
        }
        Self::upload_changes(&queue, &self.floors, &solver.floors, &mut self.mirror_floors);
        let forces = forced_records(solver);
        if forces != self.uploaded_forces {
            let device = &self.gpu.shared.device;
            let (forced, fibers) = &forces;
            let mut regroup = false;
            for (buf, bytes, label) in [
                (&mut self.forced, bytemuck::cast_slice::<_, u8>(forced), "forced"),
                (&mut self.fibers, bytemuck::cast_slice::<_, u8>(fibers), "fibers"),
            ] {
                if bytes.len() as u64 > buf.size() {
                    *buf = device.create_buffer(&wgpu::BufferDescriptor {
                        label: Some(label),
                        size: (bytes.len() as u64).next_power_of_two(),
                        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
                        mapped_at_creation: false,
                    });
                    regroup = true;
                }
                if !bytes.is_empty() {
                    queue.write_buffer(buf, 0, bytes);
                }
            }
            if regroup {
                self.rebuild_forces_groups();
            }
            // Points no longer forced must read zero.
            encoder.clear_buffer(&self.ext, 0, None);
            self.forced_count = forced.len() as u32;
            self.uploaded_forces = forces;
        }
    }

    /// Runs up to `params.len()` sweeps from the controller state `control`, then reads the
    /// controller and the sweeps' records back.
    fn run_batch(
        &mut self,
        mut encoder: wgpu::CommandEncoder,
        params: &[Params],
        control: Control,
    ) -> Result<ReduceHeader, GpuError> {
        let queue = self.queue().clone();
        let mut bytes = vec![0u8; PARAMS_STRIDE as usize * params.len()];
        for (k, p) in params.iter().enumerate() {
            let at = k * PARAMS_STRIDE as usize;
            bytes[at..at + std::mem::size_of::<Params>()].copy_from_slice(bytemuck::bytes_of(p));
        }
        queue.write_buffer(&self.params, 0, &bytes);
        queue.write_buffer(&self.reduce, 0, bytemuck::bytes_of(&control));
        let p = &self.gpu.shared.pipelines;
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("sweeps"),
                timestamp_writes: None,
            });
            let mut roles = self.roles;
            for k in 0..params.len() {
                let offset = [(k as u64 * PARAMS_STRIDE) as u32];
                let [xr, pr, _] = roles;
                if self.forced_count > 0 {
                    pass.set_pipeline(&p.forces);
                    pass.set_bind_group(0, &self.forces_groups[xr], &offset);
                    pass.dispatch_workgroups(self.forced_count.div_ceil(FORCES_WG), 1, 1);
                }
                pass.set_pipeline(&p.relax);
                pass.set_bind_group(0, &self.relax_groups[perm_index(xr, pr)], &offset);
                pass.dispatch_workgroups(self.partial_count, 1, 1);
                pass.set_pipeline(&p.reduce);
                pass.set_bind_group(0, &self.reduce_group, &offset);
                pass.dispatch_workgroups(1, 1, 1);
                roles = rotate(roles);
            }
        }
        let header = std::mem::size_of::<ReduceHeader>() as u64;
        encoder.copy_buffer_to_buffer(&self.reduce, 0, &self.header_readback, 0, header);
        queue.submit([encoder.finish()]);
        let data = self.read(&self.header_readback, header)?;
        Ok(*bytemuck::from_bytes::<ReduceHeader>(&data))
    }

    fn read(&self, buf: &wgpu::Buffer, bytes: u64) -> Result<Vec<u8>, GpuError> {
        let slice = buf.slice(..bytes);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| drop(tx.send(r)));
        self.gpu
            .shared
            .device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| GpuError::Device { reason: e.to_string() })?;
        rx.recv()
            .map_err(|e| GpuError::Device { reason: e.to_string() })?
            .map_err(|e| GpuError::Device { reason: e.to_string() })?;
        let out = slice
            .get_mapped_range()
            .map_err(|e| GpuError::Device { reason: e.to_string() })?
            .to_vec();
        buf.unmap();
        Ok(out)
    }

    /// Reads x (and prev) back into the solver and the mirrors.
    fn download(&mut self, solver: &mut Solver, with_prev: bool) -> Result<(), GpuError> {
        let bytes = self.n as u64 * POS_BYTES;
        if bytes == 0 {
            return Ok(());
        }
        let mut encoder = self.gpu.shared.device.create_command_encoder(&Default::default());
        let [xr, pr, _] = self.roles;
        encoder.copy_buffer_to_buffer(&self.positions[xr], 0, &self.positions_readback, 0, bytes);
        if with_prev {
            encoder.copy_buffer_to_buffer(&self.positions[pr], 0, &self.positions_readback, bytes, bytes);
        }
        self.queue().submit([encoder.finish()]);
        let data = self.read(&self.positions_readback, if with_prev { 2 * bytes } else { bytes })?;
        let recs: &[[f32; 4]] = bytemuck::cast_slice(&data);
        solver.x.copy_from_slice(&recs[..self.n]);
        self.mirror_x.copy_from_slice(&recs[..self.n]);
        if with_prev {
            solver.prev.copy_from_slice(&recs[self.n..]);
            self.mirror_prev.copy_from_slice(&recs[self.n..]);
        }
        Ok(())
    }
}

/// prev <- x <- out, as `Solver::sweep_with` rotates its buffers.
fn rotate([x, prev, out]: [usize; 3]) -> [usize; 3] {
    [out, x, prev]
}

/// The forced points and their fibers, in the order `Solver::update_external_forces` sums them:
/// each point's fibers in muscle order, then its applied force.
fn forced_records(solver: &Solver) -> (Vec<ForcedRecord>, Vec<FiberRecord>) {
    let net = &solver.net;
    let mut fibers: Vec<FiberRecord> = Vec::new();
    for (m, muscle) in net.muscles.iter().enumerate() {
        let force = solver.activations[m] * muscle.max_force;
        if force == 0.0 {
            continue;
        }
        let normal = match muscle.kind {
            MuscleKind::Linear => Vec3::ZERO,
            MuscleKind::Sphincter { normal } => normal,
        };
        for (f, fiber) in muscle.fibers.iter().enumerate() {
            fibers.push(FiberRecord {
                muscle_point: fiber.muscle_point,
                anchor: fiber.anchor,
                force,
                taper_cm: net.fiber_taper[m][f],
                plane_normal: [normal.x, normal.y, normal.z, 0.0],
            });
        }
    }
    // A stable sort keeps each point's fibers in muscle order.
    fibers.sort_by_key(|f| f.muscle_point);
    let mut forced: Vec<ForcedRecord> = Vec::new();
    for (k, f) in fibers.iter().enumerate() {
        match forced.last_mut() {
            Some(r) if r.point == f.muscle_point => r.fiber_count += 1,
            _ => forced.push(ForcedRecord {
                point: f.muscle_point,
                first_fiber: k as u32,
                fiber_count: 1,
                _pad: 0,
                applied: [0.0; 4],
            }),
        }
    }
    for &(p, force) in &solver.applied {
        let applied = [force.x, force.y, force.z, 0.0];
        match forced.binary_search_by_key(&p, |r| r.point) {
            Ok(k) => forced[k].applied = applied,
            Err(k) => forced.insert(
                k,
                ForcedRecord {
                    point: p,
                    first_fiber: 0,
                    fiber_count: 0,
                    _pad: 0,
                    applied,
                },
            ),
        }
    }
    (forced, fibers)
}

/// The state of `Solver::solve_for`'s loop, replayed here over the GPU's records so the GPU runs the
/// same Chebyshev schedule (the parity tests catch any drift between the two).
#[derive(Debug, Clone)]
struct Schedule {
    rho: Option<f32>,
    delay: u32,
    auto_rho: bool,
    omega: f32,
    since_restart: u32,
    first_residual: Option<f32>,
    last_norm: f64,
    last_residual: f32,
    best: f32,
    since_best: u32,
    tol_cm: f32,
    mean: f32,
}

/// What a sweep's record means for the solve.
enum Step {
    Continue,
    /// Continue, with prev set to x first (a restart or a stall).
    ResetPrev,
    Converged,
    Diverged(SolveError),
}

impl Schedule {
    fn new(solver: &Solver) -> Self {
        let (rho, delay) = match solver.config.acceleration {
            Acceleration::None => (None, u32::MAX),
            Acceleration::Chebyshev { rho, delay } => (rho, delay.max(2)),
        };
        Self {
            rho,
            delay,
            auto_rho: rho.is_none(),
            omega: 1.0,
            since_restart: 0,
            first_residual: None,
            last_norm: 0.0,
            last_residual: f32::INFINITY,
            best: f32::INFINITY,
            since_best: 0,
            tol_cm: solver.config.tolerance * solver.net.mean_rest_len,
            mean: solver.net.mean_rest_len,
        }
    }

    /// The weight of the next sweep and whether it is accelerated.
    fn plan(&mut self) -> (f32, bool) {
        let accelerating = self.since_restart >= self.delay && self.rho.is_some() && self.since_best < STALL_SWEEPS;
        if accelerating {
            let r2 = self.rho.unwrap_or(0.0).powi(2);
            self.omega = if self.since_restart == self.delay {
                2.0 / (2.0 - r2)
            } else {
                4.0 / (4.0 - r2 * self.omega)
            };
        } else {
            self.omega = 1.0;
        }
        (self.omega, accelerating)
    }

    /// Whether the spectral radius is estimated from this sweep's record (so the next sweep's weight
    /// cannot be planned before it is read back).
    fn estimates_rho(&self, accelerating: bool) -> bool {
        !accelerating && self.auto_rho && self.since_restart + 1 == self.delay
    }

    fn observe(&mut self, sweep: u32, s: &SweepRecord, accelerating: bool, report: &mut SolveReport) -> Step {
        let r = s.residual_max;
        report.sweeps = sweep + 1;
        report.residual = r / self.mean;
        report.largest_move_cm = s.move_max;
        let first = *self.first_residual.get_or_insert(r.max(f32::MIN_POSITIVE));
        if r <= self.tol_cm {
            report.converged = true;
            return Step::Converged;
        }
        let growth = r / first;
        if growth > 1.0e4 && r > self.mean {
            return Step::Diverged(SolveError::Diverged {
                sweep,
                largest_move_cm: s.move_max,
                growth,
            });
        }
        let mut reset = false;
        if r < 0.99 * self.best {
            self.best = r;
            self.since_best = 0;
        } else if self.since_best < STALL_SWEEPS {
            self.since_best += 1;
            reset |= self.since_best == STALL_SWEEPS;
        }
        let norm = (s.residual_sq as f64).sqrt();
        if !accelerating && self.auto_rho && self.since_restart + 1 == self.delay && self.last_norm > 0.0 {
            self.rho = Some(((norm / self.last_norm) as f32).clamp(0.5, 0.9995));
        }
        if accelerating && r > 2.0 * self.last_residual {
            self.rho = self.rho.map(|r| 0.5 * (1.0 + r));
            self.since_restart = 0;
            reset = true;
        } else {
            self.since_restart += 1;
        }
        self.last_norm = norm;
        self.last_residual = r;
        if reset { Step::ResetPrev } else { Step::Continue }
    }

    /// The controller state the GPU starts a batch from (infinities as f32::MAX: WGSL may assume finite).
    fn control(&self) -> Control {
        let fin = |v: f32| if v.is_finite() { v } else { f32::MAX };
        Control {
            halted: 0,
            halt_slot: 0,
            reason: 0,
            bad_force: NONE,
            first_residual: self.first_residual.unwrap_or(f32::MAX),
            last_residual: fin(self.last_residual),
            best: fin(self.best),
            since_best: self.since_best,
        }
    }
}

impl Solver {
    /// Runs this solver's [`super::Backend::Gpu`] sweeps on `gpu` (e.g. one sharing the editor's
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

    fn gpu_buffers(&mut self) -> Result<Box<NetBuffers>, GpuError> {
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

fn params_for(solver: &Solver, b: &NetBuffers, slot: usize, omega: f32, accelerating: bool, first: bool) -> Params {
    Params {
        point_count: b.n as u32,
        slice_count: b.slice_count,
        forced_count: b.forced_count,
        partial_count: b.partial_count,
        gamma: solver.config.gamma,
        omega,
        tol_cm: solver.config.tolerance * solver.net.mean_rest_len,
        mean_rest_len: solver.net.mean_rest_len,
        slot: slot as u32,
        accelerating: accelerating as u32,
        first_sweep: first as u32,
        _pad: 0,
    }
}

fn non_finite(header: &ReduceHeader, sweep: u32) -> SolveError {
    let c = &header.control;
    let what = if c.reason == reason::NON_FINITE_FORCE {
        "force"
    } else {
        "position"
    };
    SolveError::NonFinite {
        sweep,
        point: header.stats[c.halt_slot as usize].non_finite,
        what,
    }
}

/// `Solver::sweep_with` on the GPU: one sweep from the solver's x and prev with weight `omega`.
pub(crate) fn sweep_with(solver: &mut Solver, omega: f32, sweep_no: u32) -> Result<SweepStats, SolveError> {
    let mut b = solver.gpu_buffers()?;
    let result = sweep_on(solver, &mut b, omega, sweep_no);
    solver.gpu.buffers = Some(b);
    result
}

fn sweep_on(solver: &mut Solver, b: &mut NetBuffers, omega: f32, sweep_no: u32) -> Result<SweepStats, SolveError> {
    let mut encoder = b.gpu.shared.device.create_command_encoder(&Default::default());
    b.sync(solver, true, &mut encoder);
    let mut p = params_for(solver, b, 0, omega, false, true);
    // A lone sweep is never converged or diverging: only non-finite values halt it.
    p.tol_cm = -1.0;
    p.mean_rest_len = f32::MAX;
    let mut control = Schedule::new(solver).control();
    control.best = f32::MAX;
    let header = b.run_batch(encoder, &[p], control)?;
    if header.control.halted != 0 && header.control.reason != reason::SCHEDULE {
        return Err(non_finite(&header, sweep_no));
    }
    b.roles = rotate(b.roles);
    // prev is now the old x; the new x comes back.
    solver.prev.copy_from_slice(&solver.x);
    b.mirror_prev.copy_from_slice(&b.mirror_x);
    b.download(solver, false)?;
    let s = header.stats[0];
    Ok(SweepStats {
        residual_max: s.residual_max,
        residual_sq: s.residual_sq as f64,
        move_max: s.move_max,
        non_finite: None,
    })
}

/// `Solver::solve_for` on the GPU: the same sweeps with the same Chebyshev weights, in batches.
pub(crate) fn solve_for(solver: &mut Solver, max_sweeps: u32) -> Result<SolveReport, SolveError> {
    let mut b = solver.gpu_buffers()?;
    let result = solve_on(solver, &mut b, max_sweeps);
    let downloaded = b.download(solver, true);
    solver.gpu.buffers = Some(b);
    let report = result?;
    downloaded?;
    Ok(report)
}

fn solve_on(solver: &mut Solver, b: &mut NetBuffers, max_sweeps: u32) -> Result<SolveReport, SolveError> {
    let mut report = SolveReport {
        converged: false,
        sweeps: 0,
        residual: f32::INFINITY,
        largest_move_cm: 0.0,
    };
    let mut sched = Schedule::new(solver);
    let mut encoder = b.gpu.shared.device.create_command_encoder(&Default::default());
    // As on the CPU, a solve starts with prev = x.
    b.sync(solver, false, &mut encoder);
    solver.prev.copy_from_slice(&solver.x);
    let batch = b.gpu.sweeps_per_readback as usize;
    let mut sweep = 0u32;
    while sweep < max_sweeps {
        // Plan the weights of the next sweeps, assuming nothing the GPU would halt on happens.
        let mut plan = sched.clone();
        let mut params = Vec::with_capacity(batch);
        while params.len() < batch && sweep + (params.len() as u32) < max_sweeps {
            let (omega, acc) = plan.plan();
            let first = sweep == 0 && params.is_empty();
            params.push(params_for(solver, b, params.len(), omega, acc, first));
            let ends = plan.estimates_rho(acc);
            plan.since_restart += 1;
            if ends {
                break;
            }
        }
        let header = b.run_batch(encoder, &params, sched.control())?;
        encoder = b.gpu.shared.device.create_command_encoder(&Default::default());
        let c = header.control;
        let ran = if c.halted != 0 {
            c.halt_slot as usize + 1
        } else {
            params.len()
        };
        if c.halted != 0 && matches!(c.reason, reason::NON_FINITE_FORCE | reason::NON_FINITE_POSITION) {
            for _ in 0..c.halt_slot {
                b.roles = rotate(b.roles);
            }
            for k in 0..c.halt_slot as usize {
                let (_, acc) = sched.plan();
                sched.observe(sweep + k as u32, &header.stats[k], acc, &mut report);
            }
            return Err(non_finite(&header, sweep + c.halt_slot));
        }
        let mut reset_prev = false;
        for k in 0..ran {
            b.roles = rotate(b.roles);
            let (_, acc) = sched.plan();
            match sched.observe(sweep + k as u32, &header.stats[k], acc, &mut report) {
                Step::Continue => {}
                Step::ResetPrev => reset_prev = true,
                Step::Converged => return Ok(report),
                Step::Diverged(e) => return Err(e),
            }
        }
        sweep += ran as u32;
        if reset_prev {
            let [xr, pr, _] = b.roles;
            encoder.copy_buffer_to_buffer(&b.positions[xr], 0, &b.positions[pr], 0, b.n as u64 * POS_BYTES);
        }
    }
    Ok(report)
}
