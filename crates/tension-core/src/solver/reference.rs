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

/// The unbalanced force F and the summed spring constant K at point `i` for positions `x`, starting
/// from the external force and spring constant `ext` (`[fx, fy, fz, k]`).
///
/// Also returns the smallest remaining slack (cm) of its arcs before their limit stretch (negative
/// where an arc is past it).
#[inline]
pub(super) fn gather(net: &TensionNet, x: &[[f32; 4]], ext: [f32; 4], i: usize) -> (Vec3, f32, f32) {
    let xi = Vec3::from_slice(&x[i]);
    let mut force = Vec3::from_slice(&ext);
    // The fibers pulling the point bring their own spring constant (`ext`'s fourth component).
    let mut k_sum = ext[3];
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
        // Every arc counts, those at or past their limit (slack <= 0) too: those may only shorten.
        min_slack = min_slack.min(law.limit_length(rest) - len);
    }
    (force, k_sum, min_slack)
}

/// How far past its limit one sweep may carry an arc, per end, as a share of its rest length.
///
/// The spring law goes on past the limit along its tangent there (stiffness `k0 10^8`), so the next
/// sweep takes any overstretch back. A guard that allowed no lengthening at all at the limit locked
/// chains of taut arcs: a point between two of them could not move towards the one that pulled it,
/// nor its neighbour towards it, and the whole chain (the skin under an opening jaw) froze torn.
pub(crate) const LIMIT_CREEP: f32 = 0.02;

/// The stretch guard on a move `step` of point `i`: the longest part `t step` (0 <= t <= 1) of it
/// along which none of the point's arcs lengthens by more than half its slack before its limit
/// (both ends may move, so each takes at most half) plus [`LIMIT_CREEP`] of its rest length. A move
/// that shortens an arc is never held back by it, so a point next to a taut arc can still move along
/// it or away from the pull of the others.
#[inline]
pub(super) fn guard_step(net: &TensionNet, x: &[[f32; 4]], i: usize, step: Vec3) -> Vec3 {
    let s2 = step.dot(step);
    if s2.is_nan() || s2 <= 0.0 {
        return step;
    }
    let xi = Vec3::from_slice(&x[i]);
    let mut t = 1.0f32;
    for (j, rest, law) in net.row(i) {
        let law = &net.laws[law as usize];
        let a = Vec3::from_slice(&x[j as usize]) - xi;
        let len = a.length();
        let allowed = len + 0.5 * (law.limit_length(rest) - len).max(0.0) + LIMIT_CREEP * rest;
        let after = a - step * t;
        if after.dot(after) <= allowed * allowed {
            continue;
        }
        // The positive root of |a - t step|^2 = allowed^2 (|a| <= allowed, so there is one).
        let a_s = a.dot(step);
        let c = len * len - allowed * allowed;
        let root = (a_s + (a_s * a_s - s2 * c).max(0.0).sqrt()) / s2;
        t = t.min(root.max(0.0));
    }
    step * t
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
    // Stretch guard: a move shorter than half the smallest slack passes; a longer one (or any move
    // of a point with an arc at its limit) is cut where it would overstretch one of its arcs.
    let guard = 0.5 * min_slack;
    if step.length() > guard {
        step = guard_step(net, input.x, i, step);
    }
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
        let (force, k_sum, min_slack) = gather(net, input.x, input.ext[i], i);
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
        let preload = self.preload.get(point as usize).copied().unwrap_or_default();
        gather(self, x, [preload[0], preload[1], preload[2], 0.0], point as usize).0
    }
}
