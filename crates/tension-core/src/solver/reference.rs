//! The reference sweep: one Jacobi pass of force reflection, written to be read.
//!
//! Every free point gathers the forces of its arcs and its external force F, and the sum of its
//! arcs' spring constants K; it moves by dl = F / K (the paper's dl = df / k). The move is then
//! accelerated (Chebyshev), guarded so no arc can pass its limit stretch, and projected onto the
//! point's bone floor. Each point reads only the previous state, so the order of points is irrelevant.
//! A law's shape stiffness `s` adds `s d` to the force and `s` to K; its rest part, the net's
//! preload, arrives with the external force.

use super::{SweepInput, SweepStats, project_floor};
use crate::net::TensionNet;
use glam::Vec3;

/// The unbalanced force F and the summed spring constant K at point `i` for positions `x`.
///
/// Also returns the smallest remaining slack (cm) of its arcs before their limit stretch.
#[inline]
pub(super) fn gather(net: &TensionNet, x: &[[f32; 4]], ext: Vec3, i: usize) -> (Vec3, f32, f32) {
    let xi = Vec3::from_slice(&x[i]);
    let mut force = ext;
    let mut k_sum = 0.0f32;
    let mut min_slack = f32::INFINITY;
    for (j, rest, law) in net.row(i) {
        let law = &net.laws[law as usize];
        let d = Vec3::from_slice(&x[j as usize]) - xi;
        let len = d.length();
        let arc = law.eval(len, rest);
        if len > 0.0 {
            // The arc hands on its tension along its own direction only.
            force += d * (arc.tension / len);
        }
        // Its shape stiffness pulls the displacements together (the rest part is in the preload).
        force += d * law.shape;
        k_sum += arc.stiffness;
        k_sum += law.shape;
        let slack = law.limit_length(rest) - len;
        if slack > 0.0 {
            min_slack = min_slack.min(slack);
        }
    }
    (force, k_sum, min_slack)
}

/// Advances point `i` from `x` given its gathered force, spring sum and slack: returns its new position
/// and its residual (the length of the plain, unaccelerated projected move).
#[inline]
pub(super) fn advance(
    net: &TensionNet,
    input: &SweepInput,
    i: usize,
    force: Vec3,
    k_sum: f32,
    min_slack: f32,
) -> (Vec3, f32) {
    let xi = Vec3::from_slice(&input.x[i]);
    let dl = if k_sum > 0.0 { force / k_sum } else { Vec3::ZERO };
    let floor = &input.floors[i];
    let plain = project_floor(xi + dl, floor, input.x) - xi;
    // Chebyshev semi-iteration: x' = omega (x + gamma dl - x_prev) + x_prev; omega = 1 is plain (damped) Jacobi.
    let prev = Vec3::from_slice(&input.prev[i]);
    let target = (xi + dl * input.gamma - prev) * input.omega + prev;
    let mut step = target - xi;
    // Stretch guard: both ends may move, so each may take at most half of the smallest slack.
    let guard = 0.5 * min_slack;
    let len = step.length();
    if len > guard {
        step *= guard / len;
    }
    let _ = net;
    (project_floor(xi + step, floor, input.x), plain.length())
}

/// One reference sweep over all points, writing the new positions to `out`.
pub(super) fn sweep(net: &TensionNet, input: &SweepInput, out: &mut [[f32; 4]]) -> SweepStats {
    let mut stats = SweepStats::default();
    for (i, o) in out.iter_mut().enumerate().take(net.point_count()) {
        if !net.kinds[i].is_free() {
            *o = input.x[i];
            continue;
        }
        let ext = Vec3::from_slice(&input.ext[i]);
        let (force, k_sum, min_slack) = gather(net, input.x, ext, i);
        let (new, residual) = advance(net, input, i, force, k_sum, min_slack);
        stats.record(i as u32, new, residual, Vec3::from_slice(&input.x[i]));
        *o = [new.x, new.y, new.z, 0.0];
    }
    stats
}

impl TensionNet {
    /// The force the arcs of `point` exert on it at positions `x` (one `[x, y, z, 0]` record per
    /// point), as the reference sweep gathers it: each arc's tension along the arc, summed, with
    /// the shape stiffness's pull on the displacements (its [`TensionNet::preload`] included).
    pub fn arc_force(&self, x: &[[f32; 4]], point: u32) -> Vec3 {
        let preload = self
            .preload
            .get(point as usize)
            .map_or(Vec3::ZERO, |p| Vec3::from_slice(p));
        gather(self, x, preload, point as usize).0
    }
}
