//! The fast CPU sweep: the reference sweep computed 16 points at a time over the sliced rows, on threads.
//!
//! Each slice of 16 points is gathered column by column with unit-stride slot loads, so the inner
//! loop vectorises (AVX-512 or AVX2 gathers where the CPU has them, chosen at run time). The spring
//! law is the same as [`crate::SpringLaw::eval`] rearranged to one square root and one division per
//! arc; results agree with the reference sweep to rounding (see the `parallel_matches_reference` tests).

use super::{SweepInput, SweepStats, cpu};
use crate::net::{SLICE, TensionNet};
use crate::spring::LIMIT_GUARD;
use glam::Vec3;
use rayon::prelude::*;

/// Slices per rayon task: big enough to amortise scheduling, small enough to balance two cores.
const SLICES_PER_TASK: usize = 64;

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
            // SAFETY: neighbours and law indices are in range by construction of the net.
            let pj = unsafe { x.get_unchecked(*nbr.get_unchecked(l) as usize) };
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
            let w = if len > 0.0 { scale * ext * span * q } else { 0.0 };
            acc.fx[l] += dx * w;
            acc.fy[l] += dy * w;
            acc.fz[l] += dz * w;
            acc.k[l] += scale * soft * soft;
            let slack = r * lw.limit_stretch - len;
            if slack > 0.0 && slack < acc.slack[l] {
                acc.slack[l] = slack;
            }
        }
    }
    acc
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512vl,avx2,fma")]
unsafe fn gather_slice_avx512(net: &TensionNet, x: &[[f32; 4]], g: usize) -> Gathered {
    unsafe { gather_slice(net, x, g) }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn gather_slice_avx2(net: &TensionNet, x: &[[f32; 4]], g: usize) -> Gathered {
    unsafe { gather_slice(net, x, g) }
}

#[derive(Clone, Copy)]
enum Isa {
    Avx512,
    Avx2,
    Portable,
}

fn detect() -> Isa {
    #[cfg(target_arch = "x86_64")]
    {
        if std::is_x86_feature_detected!("avx512f")
            && std::is_x86_feature_detected!("avx512vl")
            && std::is_x86_feature_detected!("fma")
        {
            return Isa::Avx512;
        }
        if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
            return Isa::Avx2;
        }
    }
    Isa::Portable
}

fn sweep_slices(
    net: &TensionNet,
    input: &SweepInput,
    out: &mut [[f32; 4]],
    first_slice: usize,
    isa: Isa,
) -> SweepStats {
    let mut stats = SweepStats::default();
    let n = net.point_count();
    for (k, chunk) in out.chunks_mut(SLICE).enumerate() {
        let g = first_slice + k;
        // SAFETY: the net's slot indices are valid (see gather_slice); the CPU features were detected.
        let acc = unsafe {
            match isa {
                #[cfg(target_arch = "x86_64")]
                Isa::Avx512 => gather_slice_avx512(net, input.x, g),
                #[cfg(target_arch = "x86_64")]
                Isa::Avx2 => gather_slice_avx2(net, input.x, g),
                _ => gather_slice(net, input.x, g),
            }
        };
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
            let (new, residual) = cpu::advance(net, input, i, force, acc.k[l], acc.slack[l]);
            stats.record(i as u32, new, residual, Vec3::from_slice(&input.x[i]));
            *o = [new.x, new.y, new.z, 0.0];
        }
    }
    stats
}

/// One sweep over all points on the rayon pool (or `pool` if given), writing the new positions to `out`.
pub fn sweep(
    net: &TensionNet,
    input: &SweepInput,
    out: &mut [[f32; 4]],
    pool: Option<&rayon::ThreadPool>,
) -> SweepStats {
    let isa = detect();
    let task_points = SLICE * SLICES_PER_TASK;
    let mut run = || {
        out.par_chunks_mut(task_points)
            .enumerate()
            .map(|(t, chunk)| sweep_slices(net, input, chunk, t * SLICES_PER_TASK, isa))
            .reduce(SweepStats::default, SweepStats::merge)
    };
    match pool {
        Some(p) => p.install(run),
        None => run(),
    }
}
