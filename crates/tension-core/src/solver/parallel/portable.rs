//! The portable sweep loop: the reference's gather and advance over the sliced rows, 16 points at
//! a time, for CPUs without AVX2 (and other architectures), written for the compiler to vectorise.
//! The spring law is rearranged to one division per arc, so it agrees with the reference to rounding.

use crate::net::{SLICE, TensionNet};
use crate::solver::{SweepInput, SweepStats, reference};
use crate::spring::LIMIT_GUARD;
use glam::Vec3;

/// Per-lane sums of one slice's gather.
struct Gathered {
    fx: [f32; SLICE],
    fy: [f32; SLICE],
    fz: [f32; SLICE],
    k: [f32; SLICE],
    slack: [f32; SLICE],
}

/// Gathers the arc forces of the 16 points of slice `g`.
///
/// # Safety
/// Every slot neighbour must be a valid point index of `x` (guaranteed by [`crate::NetBuilder::build`]).
#[inline(always)]
unsafe fn gather_slice(net: &TensionNet, x: &[[f32; 4]], g: usize) -> Gathered {
    let base = net.slice_base[g] as usize;
    let width = (net.slice_base[g + 1] as usize - base) / SLICE;
    let mut acc = Gathered {
        fx: [0.0; SLICE],
        fy: [0.0; SLICE],
        fz: [0.0; SLICE],
        k: [0.0; SLICE],
        slack: [f32::INFINITY; SLICE],
    };
    let i0 = g * SLICE;
    let n = x.len();
    let mut xi = [[0.0f32; 3]; SLICE];
    for (l, p) in xi.iter_mut().enumerate() {
        let q = x[(i0 + l).min(n - 1)];
        *p = [q[0], q[1], q[2]];
    }
    let laws = &net.laws;
    for c in 0..width {
        let s0 = base + c * SLICE;
        let nbr = &net.neighbours[s0..s0 + SLICE];
        let rest = &net.rest_len[s0..s0 + SLICE];
        let law = &net.law[s0..s0 + SLICE];
        for l in 0..SLICE {
            // SAFETY: `l < SLICE` and both slices are SLICE long; neighbour indices are below
            // the point count (`x.len()`) by construction of the net.
            let pj = unsafe { x.get_unchecked(*nbr.get_unchecked(l) as usize) };
            // SAFETY: `l < SLICE` as above; law indices are below `laws.len()` by construction.
            let lw = unsafe { laws.get_unchecked(*law.get_unchecked(l) as usize) };
            let r = rest[l];
            let dx = pj[0] - xi[l][0];
            let dy = pj[1] - xi[l][1];
            let dz = pj[2] - xi[l][2];
            let len = (dx * dx + dy * dy + dz * dz).sqrt();
            let ext = len - r;
            let span = r * (lw.limit_stretch - 1.0);
            let tension = ext >= 0.0;
            let ext_c = if tension {
                ext.min(span * (1.0 - LIMIT_GUARD))
            } else {
                0.0
            };
            let scale = if tension {
                lw.stiffness
            } else {
                lw.stiffness * lw.compression
            };
            let denom = span - ext_c;
            // soft = span / (span - ext_c) is the hardening factor; q folds the divisions by denom and len.
            let q = 1.0 / (denom * len.max(1.0e-30));
            let soft = span * len * q;
            // Past the limit the tension goes on along its tangent there (`SpringLaw::eval`).
            let ext_t = if tension && ext > ext_c {
                ext_c + span * (ext - ext_c) / denom
            } else {
                ext
            };
            let w = if len > 0.0 { scale * ext_t * span * q } else { 0.0 };
            acc.fx[l] += dx * w;
            acc.fy[l] += dy * w;
            acc.fz[l] += dz * w;
            acc.k[l] += scale * soft * soft;
            // The shape stiffness's pull, added after the tension's as the reference does.
            acc.fx[l] += dx * lw.shape;
            acc.fy[l] += dy * lw.shape;
            acc.fz[l] += dz * lw.shape;
            acc.k[l] += lw.shape;
            let slack = r * lw.limit_stretch - len;
            if slack < acc.slack[l] {
                acc.slack[l] = slack;
            }
        }
    }
    acc
}

/// The portable sweep of one task (the fallback without AVX-512).
pub(super) fn sweep_slices(
    net: &TensionNet,
    input: &SweepInput,
    out: &mut [[f32; 4]],
    first_slice: usize,
) -> SweepStats {
    let mut stats = SweepStats::default();
    let n = net.point_count();
    for (k, chunk) in out.chunks_mut(SLICE).enumerate() {
        let g = first_slice + k;
        let i0 = g * SLICE;
        if super::copy_if_bone_only(net, input, chunk, i0) {
            continue;
        }
        // SAFETY: the net's slot indices are valid (see gather_slice).
        let acc = unsafe { gather_slice(net, input.x, g) };
        for (l, o) in chunk.iter_mut().enumerate() {
            let i = g * SLICE + l;
            if i >= n {
                break;
            }
            if !net.kinds[i].is_free() {
                *o = input.x[i];
                continue;
            }
            let force = Vec3::new(acc.fx[l], acc.fy[l], acc.fz[l]) + Vec3::from_slice(&input.ext[i]);
            let k = input.ext[i][3] + acc.k[l];
            let (new, residual) = reference::advance(net, input, i, force, k, acc.slack[l]);
            stats.record(i as u32, new, residual, Vec3::from_slice(&input.x[i]));
            *o = [new.x, new.y, new.z, 0.0];
        }
    }
    stats
}
