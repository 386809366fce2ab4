//! A solve on the GPU in batches: the CPU plans a batch's Chebyshev weights with the shared
//! [`Schedule`], the GPU runs its sweeps and halts where the schedule would change, and the CPU
//! replays the schedule over the records it reads back.

use super::buffers::{NetBuffers, POS_BYTES, rotate};
use super::records::*;
use crate::error::SolveError;
use crate::solver::schedule::{Observed, Schedule, Step};
use crate::solver::{SolveReport, Solver, SweepStats};

/// A sweep's record as the schedule reads it.
fn observed(s: &SweepRecord) -> Observed {
    Observed {
        residual_max: s.residual_max,
        residual_sq: s.residual_sq as f64,
        move_max: s.move_max,
    }
}

/// The controller state the GPU starts a batch from (infinities as f32::MAX: WGSL may assume finite).
fn control(sched: &Schedule) -> Control {
    let fin = |v: f32| if v.is_finite() { v } else { f32::MAX };
    Control {
        halted: 0,
        halt_slot: 0,
        reason: 0,
        bad_force: NONE,
        first_residual: sched.first_residual.unwrap_or(f32::MAX),
        last_residual: fin(sched.last_residual),
        best: fin(sched.best),
        since_best: sched.since_best,
    }
}

#[allow(clippy::too_many_arguments)]
fn params_for(
    solver: &Solver,
    b: &NetBuffers,
    tol_cm: f32,
    slot: usize,
    omega: f32,
    gamma_scale: f32,
    accelerating: bool,
    first: bool,
) -> Params {
    Params {
        point_count: b.n as u32,
        slice_count: b.slice_count,
        forced_count: b.forced_count,
        partial_count: b.partial_count,
        gamma: solver.config.gamma * gamma_scale,
        omega,
        tol_cm,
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
    let mut p = params_for(solver, b, -1.0, 0, omega, 1.0, false, true);
    // A lone sweep is never converged or diverging: only non-finite values halt it.
    p.tol_cm = -1.0;
    p.mean_rest_len = f32::MAX;
    let mut control = control(&Schedule::new(&solver.config, solver.net.mean_rest_len));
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
    let mut report = SolveReport::NONE;
    let mut sched = Schedule::new(&solver.config, solver.net.mean_rest_len).with_learned_rho(solver.learned_rho);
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
            // The move scale is the schedule's at the batch's start: damping that begins inside a
            // batch (the GPU does not halt on it) takes effect from the next one.
            params.push(params_for(
                solver,
                b,
                plan.tol_cm,
                params.len(),
                omega,
                plan.gamma_scale(),
                acc,
                first,
            ));
            // The schedule may change its radius after this sweep, or stop trying to meet the
            // accuracy: the batch ends there.
            let count = sweep + params.len() as u32;
            let ends = plan.estimates_rho(acc) || plan.ends_window(acc) || plan.settled(count);
            plan.since_restart += 1;
            if ends {
                break;
            }
        }
        let header = b.run_batch(encoder, &params, control(&sched))?;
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
                sched.observe(sweep + k as u32, observed(&header.stats[k]), acc, &mut report);
            }
            return Err(non_finite(&header, sweep + c.halt_slot));
        }
        let mut reset_prev = false;
        for k in 0..ran {
            b.roles = rotate(b.roles);
            let (_, acc) = sched.plan();
            let step = sched.observe(sweep + k as u32, observed(&header.stats[k]), acc, &mut report);
            if let Some(rho) = sched.learned_rho(&solver.config) {
                solver.learned_rho = Some(rho);
            }
            match step {
                Step::Continue => {}
                Step::ResetPrev => reset_prev = true,
                Step::Converged => {
                    // The GPU halted on this sweep (below its tolerance, which is the schedule's),
                    // or the schedule settled there, where the batch was planned to end.
                    // The positions come back to measure the displacement the rule reads.
                    b.download(solver, false)?;
                    let (moved, extent) = solver.displacement();
                    if sched.accept(&mut report, moved, extent) {
                        return Ok(report);
                    }
                }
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
