//! The paper's literal force reflection: one wave outwards from the forced points.
//!
//! Platt & Badler move the point where a force is applied by df / k, then hand the unbalanced force
//! on along its arcs to the neighbours, and so on outwards. This mode does exactly one such pass in
//! breadth-first order, each point moving once using its neighbours' newest positions. It is kept
//! as a comparison to the relaxation sweeps, which iterate the same local rule to equilibrium.

use super::{SolveReport, Solver, reference};
use crate::error::SolveError;
use glam::Vec3;
use std::collections::VecDeque;

/// Runs one reflection wave and reports the residual it leaves behind.
pub(super) fn one_pass(solver: &mut Solver) -> Result<SolveReport, SolveError> {
    let gamma = solver.config().gamma;
    let super::WaveParts {
        net,
        x,
        ext,
        floors,
        forced,
    } = solver.wave_parts();
    let n = net.point_count();
    let mut seen = vec![false; n];
    let mut queue: VecDeque<u32> = VecDeque::new();
    for &p in forced {
        if !seen[p as usize] {
            seen[p as usize] = true;
            queue.push_back(p);
        }
    }
    let mut largest = 0.0f32;
    while let Some(i) = queue.pop_front() {
        let i = i as usize;
        if net.kinds()[i].is_free() {
            let (force, k_sum, min_slack) = reference::gather(net, x, ext[i], i);
            let input = super::SweepInput {
                x,
                prev: x,
                ext,
                floors,
                gamma,
                omega: 1.0,
            };
            let (new, _) = reference::advance(net, &input, i, force, k_sum, min_slack);
            if !new.is_finite() {
                return Err(SolveError::NonFinite {
                    sweep: 0,
                    point: i as u32,
                    what: "position",
                });
            }
            largest = largest.max((new - Vec3::from_slice(&x[i])).length());
            x[i] = [new.x, new.y, new.z, 0.0];
        }
        for (j, _, _) in net.row(i) {
            if !seen[j as usize] {
                seen[j as usize] = true;
                queue.push_back(j);
            }
        }
    }
    let residual = solver.residual();
    Ok(SolveReport {
        converged: residual <= solver.config().tolerance,
        sweeps: 1,
        residual,
        largest_move_cm: largest,
        // One pass: no contraction rate to estimate the error from.
        error_estimate_cm: f32::INFINITY,
    })
}
