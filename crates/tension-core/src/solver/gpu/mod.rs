//! The GPU backend: force reflection in WGSL compute shaders (wgpu), the twin of [`super::reference`].
//!
//! Each sweep is three dispatches (`shaders/*.wgsl`), each the twin of a piece of the CPU path:
//! `forces.wgsl` (the external forces of the few forced points from the records of
//! [`super::forces`], as [`super::forces::sum_external_forces`] sums them), `relax.wgsl` (gather and
//! advance over the sliced-CSR rows, as [`super::reference::sweep`], with per-workgroup reductions) and
//! `reduce.wgsl` (the sweep's residual maximum, sum of squares, largest move and first non-finite
//! point, and the stop rules of [`super::schedule`]). Files: `device.rs` ([`GpuSolver`]), `buffers.rs`
//! (the net's buffers), `batch.rs` (a solve in batches), `records.rs` (the shared records and the
//! generated WGSL constants), `shaders.rs` (the pipelines). The net is uploaded once; positions stay on the GPU in
//! three ping-pong buffers (x, prev, out) between sweeps, solves and increments, and only what the CPU
//! changed (hinge-carried bone points, restored frames, turned floor normals) is uploaded again.
//!
//! The Chebyshev schedule is the CPU path's own [`super::schedule::Schedule`]: the CPU plans the weights of a batch of sweeps (8 by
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

#[cfg(feature = "gpu")]
mod batch;
#[cfg(feature = "gpu")]
mod buffers;
#[cfg(feature = "gpu")]
mod device;
pub(crate) mod records;
#[cfg(feature = "gpu")]
mod shaders;

#[cfg(feature = "gpu")]
pub(crate) use batch::{solve_for, sweep_with};
#[cfg(feature = "gpu")]
pub(crate) use buffers::GpuSlot;
#[cfg(feature = "gpu")]
pub(crate) use device::probe;
#[cfg(feature = "gpu")]
pub use device::{DEFAULT_SWEEPS_PER_READBACK, GpuSolver};
