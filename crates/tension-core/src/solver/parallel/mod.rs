//! The fast CPU sweep: the reference sweep computed 16 points at a time over the sliced rows, on threads.
//!
//! Work is split into tasks of up to 16 slices of 16 points, run on rayon; every task writes
//! its own points and its own statistics, which are merged in task order, so the result does not depend
//! on the number of threads.
//!
//! On x86-64 CPUs with AVX-512F (detected once, at the first sweep) each slice is one explicit SIMD
//! kernel: the 16 lanes are the 16 points, the columns of the slice are walked with unit-stride loads
//! of the slots, the neighbours' positions are fetched with 32-bit-index gathers, the spring laws are
//! looked up in registers (nets with at most 16 laws) or gathered from the law table, and the
//! finishing step of [`reference::advance`] (Chebyshev, stretch guard, bone floor, statistics) runs on all
//! 16 lanes at once. Slices whose points are all fixed are copied. The kernel evaluates exactly the
//! reference formulas in the reference order (no fused multiply-adds, no approximate reciprocals,
//! padding slots masked out), so its positions are bit-identical to [`reference::sweep`].
//!
//! On x86-64 CPUs with AVX2 but not AVX-512 (AMD Zen 2 and 3, older Intel) each slice is two halves of
//! 8 lanes through the same formulas in the same order (`avx2`), so its positions are bit-identical
//! to the reference too. Elsewhere a portable loop over the same layout runs; it uses the spring law
//! rearranged to one division per arc and agrees with the reference to rounding.

use super::{SweepInput, SweepStats};
use crate::net::{SLICE, TensionNet};
use portable::sweep_slices;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Mutex, OnceLock};

/// Slices per rayon task at most: big enough to amortise scheduling, small enough to balance two cores.
const SLICES_PER_TASK: usize = 16;

/// Slices per task for a net of `slices` slices: small nets are cut into at least 8 tasks so that
/// several threads share them. Depends on the net only, so the statistics do not depend on the threads.
fn slices_per_task(slices: usize) -> usize {
    slices.div_ceil(8).clamp(4, SLICES_PER_TASK)
}

/// Which sweep loop this CPU runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
pub(super) enum Isa {
    Avx512,
    Avx2,
    Portable,
}

fn detect() -> Isa {
    #[cfg(target_arch = "x86_64")]
    {
        if std::is_x86_feature_detected!("avx512f")
            && std::is_x86_feature_detected!("avx512vl")
            && std::is_x86_feature_detected!("avx2")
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

/// The instruction set of this CPU, detected once per process.
fn isa() -> Isa {
    static ISA: OnceLock<Isa> = OnceLock::new();
    *ISA.get_or_init(detect)
}

/// One sweep over all points on the rayon pool (or `pool` if given), writing the new positions to `out`.
pub(super) fn sweep(
    net: &TensionNet,
    input: &SweepInput,
    out: &mut [[f32; 4]],
    pool: Option<&rayon::ThreadPool>,
) -> SweepStats {
    sweep_on(net, input, out, pool, isa())
}

fn sweep_on(
    net: &TensionNet,
    input: &SweepInput,
    out: &mut [[f32; 4]],
    pool: Option<&rayon::ThreadPool>,
    isa: Isa,
) -> SweepStats {
    let n = net.point_count();
    // The kernels index these arrays by point without bounds checks: they must all cover the net.
    assert_eq!(input.x.len(), n, "positions do not match the net");
    assert_eq!(input.prev.len(), n, "previous positions do not match the net");
    assert_eq!(input.ext.len(), n, "external forces do not match the net");
    assert_eq!(input.floors.len(), n, "bone floors do not match the net");
    assert_eq!(out.len(), n, "output does not match the net");
    #[cfg(target_arch = "x86_64")]
    let isa = match isa {
        // The kernel scales point indices by 4 floats in signed 32-bit gather offsets.
        Isa::Avx512 if n >= 1 << 29 || net.laws.len() >= 1 << 29 => Isa::Avx2,
        other => other,
    };
    let per_task = slices_per_task(n.div_ceil(SLICE));
    let threads = pool.map_or_else(rayon::current_num_threads, |p| p.current_num_threads());
    let task_points = SLICE * per_task;
    let tasks = n.div_ceil(task_points);
    let parts: Vec<SweepStats> = if threads <= 1 || tasks <= 1 {
        // One thread: the calling thread does the work (no hand-over to the pool and back).
        out.chunks_mut(task_points)
            .enumerate()
            .map(|(t, chunk)| sweep_task(net, input, chunk, t * per_task, isa))
            .collect()
    } else {
        // The calling thread and `threads - 1` of the pool's workers take tasks in turn from a counter:
        // the caller starts at once instead of waiting for a worker to wake, and the work balances.
        let chunks: Vec<Mutex<&mut [[f32; 4]]>> = out.chunks_mut(task_points).map(Mutex::new).collect();
        let results: Vec<OnceLock<SweepStats>> = (0..tasks).map(|_| OnceLock::new()).collect();
        let next = AtomicUsize::new(0);
        let work = || {
            loop {
                let t = next.fetch_add(1, Ordering::Relaxed);
                if t >= tasks {
                    break;
                }
                let mut chunk = chunks[t].lock().unwrap_or_else(|e| e.into_inner());
                let _ = results[t].set(sweep_task(net, input, &mut chunk, t * per_task, isa));
            }
        };
        let work = &work;
        let helpers = threads.min(tasks) - 1;
        match pool {
            Some(p) => p.in_place_scope(|s| {
                for _ in 0..helpers {
                    s.spawn(move |_| work());
                }
                work();
            }),
            None => rayon::in_place_scope(|s| {
                for _ in 0..helpers {
                    s.spawn(move |_| work());
                }
                work();
            }),
        }
        results
            .into_iter()
            .map(|r| r.into_inner().expect("every task ran"))
            .collect()
    };
    // Merged in task order: the same sums whatever the number of threads.
    parts.into_iter().fold(SweepStats::default(), SweepStats::merge)
}

fn sweep_task(net: &TensionNet, input: &SweepInput, out: &mut [[f32; 4]], first_slice: usize, isa: Isa) -> SweepStats {
    match isa {
        // SAFETY: AVX-512F/VL were detected on this CPU; `sweep_on` checked that every per-point array
        // covers the net and that point and law indices fit the kernel's 32-bit gather offsets.
        #[cfg(target_arch = "x86_64")]
        Isa::Avx512 => unsafe { avx512::sweep_task(net, input, out, first_slice) },
        // SAFETY: AVX2 was detected on this CPU; `sweep_on` checked that every per-point array
        // covers the net.
        #[cfg(target_arch = "x86_64")]
        Isa::Avx2 if net.laws.iter().any(|l| l.shape != 0.0) => unsafe {
            avx2::sweep_task::<true>(net, input, out, first_slice)
        },
        // SAFETY: as for the arm above.
        #[cfg(target_arch = "x86_64")]
        Isa::Avx2 => unsafe { avx2::sweep_task::<false>(net, input, out, first_slice) },
        _ => sweep_slices(net, input, out, first_slice),
    }
}

/// Copies a slice of bone points (from `i0`) unchanged: they have nothing to gather. Returns whether
/// the slice was all bone (the shared first step of every sweep loop).
fn copy_if_bone_only(net: &TensionNet, input: &SweepInput, chunk: &mut [[f32; 4]], i0: usize) -> bool {
    let bone = net.kinds[i0..i0 + chunk.len()].iter().all(|k| !k.is_free());
    if bone {
        chunk.copy_from_slice(&input.x[i0..i0 + chunk.len()]);
    }
    bone
}

/// The stretch guard, rare, lane by lane for the SIMD loops: each lane set in `lanes` (point
/// `point(lane)`) has its step `(sx, sy, sz)[lane]` cut by [`reference::guard_step`].
#[cfg(target_arch = "x86_64")]
fn guard_lanes(
    net: &TensionNet,
    x: &[[f32; 4]],
    mut lanes: u32,
    point: impl Fn(usize) -> usize,
    (sx, sy, sz): (&mut [f32], &mut [f32], &mut [f32]),
) {
    while lanes != 0 {
        let l = lanes.trailing_zeros() as usize;
        lanes &= lanes - 1;
        let step = crate::solver::reference::guard_step(net, x, point(l), glam::Vec3::new(sx[l], sy[l], sz[l]));
        (sx[l], sy[l], sz[l]) = (step.x, step.y, step.z);
    }
}

mod portable;

// The AVX2 sweep (x86-64 without AVX-512).
#[cfg(target_arch = "x86_64")]
mod avx2;

// The AVX-512 kernel and its safety contract. Its intrinsics are stable since Rust 1.89, the
// workspace's `rust-version`.
#[cfg(target_arch = "x86_64")]
#[clippy::msrv = "1.89"]
mod avx512;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::net::{FloorRecord, NetBuilder, PointKind};
    use crate::solver::reference;
    use crate::spring::SpringLaw;
    use crate::synthetic::{SheetSpec, sheet};

    /// A deterministic jitter in [-1, 1).
    fn jitter(i: usize, c: usize) -> f32 {
        let mut h = (i as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ (c as u64).wrapping_mul(0xc2b2_ae3d_27d4_eb4f);
        h ^= h >> 29;
        h = h.wrapping_mul(0xbf58_476d_1ce4_e5b9);
        h ^= h >> 32;
        (h % 2_000_000) as f32 / 1_000_000.0 - 1.0
    }

    /// A state away from rest: arcs in tension and in compression, some near their limit, points
    /// under their floors, external forces, a previous position for Chebyshev.
    struct State {
        x: Vec<[f32; 4]>,
        prev: Vec<[f32; 4]>,
        ext: Vec<[f32; 4]>,
        floors: Vec<FloorRecord>,
    }

    fn state(net: &TensionNet, amplitude: f32, force: f32) -> State {
        let n = net.point_count();
        let mut x = Vec::with_capacity(n);
        let mut prev = Vec::with_capacity(n);
        // The solver's external force starts at the shape preload, as here.
        let mut ext = if net.preload.is_empty() {
            vec![[0.0; 4]; n]
        } else {
            net.preload.clone()
        };
        for (i, p) in net.rest_positions().iter().enumerate() {
            if net.kinds()[i].is_free() {
                let q = [
                    p.x + amplitude * jitter(i, 0),
                    p.y + amplitude * jitter(i, 1),
                    p.z + amplitude * jitter(i, 2),
                ];
                x.push([q[0], q[1], q[2], 0.0]);
                prev.push([q[0] - 0.1 * amplitude * jitter(i, 3), q[1], q[2], 0.0]);
                if i % 7 == 0 {
                    ext[i][0] += force * jitter(i, 4);
                    ext[i][1] += force * jitter(i, 5);
                    ext[i][2] += force * jitter(i, 6);
                }
            } else {
                x.push([p.x, p.y, p.z, 0.0]);
                prev.push([p.x, p.y, p.z, 0.0]);
            }
        }
        State {
            x,
            prev,
            ext,
            floors: net.floors().to_vec(),
        }
    }

    fn input<'a>(s: &'a State, omega: f32) -> SweepInput<'a> {
        SweepInput {
            x: &s.x,
            prev: &s.prev,
            ext: &s.ext,
            floors: &s.floors,
            gamma: 0.9,
            omega,
        }
    }

    /// A sheet whose every skin row has its own spring law: more laws than the 16 kept in registers.
    /// With `bone_first` its bone points come first, so the last slice is short and all skin.
    fn many_laws_net(bone_first: bool) -> TensionNet {
        let (nx, ny) = (13, 11);
        let mut b = NetBuilder::new();
        let mut laws = Vec::new();
        for r in 0..ny {
            let (k, limit, c) = (0.5 + 0.1 * r as f32, 1.3 + 0.05 * r as f32, 0.2 + 0.05 * r as f32);
            // Every other row with a shape stiffness, so the gathered-law path reads it too.
            let shape = if r % 2 == 0 { 0.03 * r as f32 } else { 0.0 };
            laws.push(b.add_law(SpringLaw::new(k, limit, c).with_shape(shape)).unwrap());
        }
        for r in 0..10 {
            laws.push(b.add_law(SpringLaw::new(0.05 + 0.01 * r as f32, 2.0, 0.5)).unwrap());
        }
        assert!(laws.len() > SLICE);
        let layer = |b: &mut NetBuilder, z: f32, kind: PointKind| {
            for iy in 0..ny {
                for ix in 0..nx {
                    b.add_point(glam::Vec3::new(ix as f32 * 0.2, iy as f32 * 0.2, z), kind)
                        .unwrap();
                }
            }
        };
        let (skin, bone) = if bone_first {
            layer(&mut b, -0.5, PointKind::Bone);
            layer(&mut b, 0.0, PointKind::Skin);
            ((nx * ny) as u32, 0)
        } else {
            layer(&mut b, 0.0, PointKind::Skin);
            layer(&mut b, -0.5, PointKind::Bone);
            (0, (nx * ny) as u32)
        };
        let at = |ix: usize, iy: usize| skin + (iy * nx + ix) as u32;
        for iy in 0..ny {
            for ix in 0..nx {
                let p = at(ix, iy);
                if ix + 1 < nx {
                    b.add_arc(p, at(ix + 1, iy), laws[iy]).unwrap();
                }
                if iy + 1 < ny {
                    b.add_arc(p, at(ix, iy + 1), laws[(iy + 3) % ny]).unwrap();
                }
                let under = bone + (p - skin);
                b.add_arc(p, under, laws[ny + (ix % 10)]).unwrap();
                b.set_floor(p, under, glam::Vec3::Z).unwrap();
            }
        }
        b.build().unwrap()
    }

    fn nets() -> Vec<TensionNet> {
        let mut spec = SheetSpec::new(37, 29);
        spec.pre_stretch = 1.1;
        let plain = sheet(&spec).unwrap().net;
        // The same sheet with a shape stiffness on its skin (the register-law path with shape).
        spec.skin = spec.skin.with_shape(0.4);
        vec![
            plain,
            sheet(&spec).unwrap().net,
            many_laws_net(false),
            many_laws_net(true),
        ]
    }

    fn bits(x: &[[f32; 4]]) -> Vec<u32> {
        x.iter().flat_map(|p| p.map(f32::to_bits)).collect()
    }

    /// Sweeps every test net with `isa`'s loop and the reference, from small moves to large ones
    /// (the stretch guard and the floors bite), plain and accelerated: bit for bit the same.
    fn assert_bit_identical(isa: Isa) {
        for net in nets() {
            for (amplitude, force, omega) in [(0.01, 0.01, 1.0), (0.08, 5.0, 1.7), (0.2, 100.0, 1.2)] {
                let s = state(&net, amplitude, force);
                let inp = input(&s, omega);
                let mut want = vec![[0.0; 4]; net.point_count()];
                let mut got = vec![[0.0; 4]; net.point_count()];
                let r = reference::sweep(&net, &inp, &mut want);
                let p = sweep_on(&net, &inp, &mut got, None, isa);
                assert_eq!(
                    bits(&got),
                    bits(&want),
                    "{isa:?}: positions differ (amplitude {amplitude})"
                );
                assert_eq!(p.residual_max.to_bits(), r.residual_max.to_bits());
                assert_eq!(p.move_max.to_bits(), r.move_max.to_bits());
                assert_eq!(p.non_finite, r.non_finite);
                assert!((p.residual_sq - r.residual_sq).abs() <= 1.0e-12 * r.residual_sq);
            }
        }
    }

    #[test]
    fn the_avx512_kernel_is_bit_identical_to_the_reference() {
        #[cfg(target_arch = "x86_64")]
        let has_avx512 = std::is_x86_feature_detected!("avx512f")
            && std::is_x86_feature_detected!("avx512vl")
            && std::is_x86_feature_detected!("avx2")
            && std::is_x86_feature_detected!("fma");
        #[cfg(not(target_arch = "x86_64"))]
        let has_avx512 = false;
        if !has_avx512 {
            eprintln!("skipped: no AVX-512 on this CPU, nothing to compare");
            return;
        }
        // A CPU that has AVX-512 must run the kernel: a dispatcher that quietly chose another loop
        // would leave the kernel untested.
        assert_eq!(
            isa(),
            Isa::Avx512,
            "this CPU has AVX-512F/VL but the sweep chose another loop"
        );
        assert_bit_identical(Isa::Avx512);
    }

    #[test]
    fn the_avx2_loop_is_bit_identical_to_the_reference() {
        #[cfg(target_arch = "x86_64")]
        let has_avx2 = std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma");
        #[cfg(not(target_arch = "x86_64"))]
        let has_avx2 = false;
        if !has_avx2 {
            eprintln!("skipped: no AVX2 on this CPU, nothing to compare");
            return;
        }
        // A CPU with AVX2 must run this loop or the AVX-512 kernel, never the portable one.
        assert_ne!(
            isa(),
            Isa::Portable,
            "this CPU has AVX2 but the sweep chose the portable loop"
        );
        assert_bit_identical(Isa::Avx2);
    }

    #[test]
    fn the_portable_loop_matches_the_reference_to_rounding() {
        for (net, isa) in nets().into_iter().map(|net| (net, Isa::Portable)) {
            let s = state(&net, 0.01, 0.01);
            let inp = input(&s, 1.3);
            let mut want = vec![[0.0; 4]; net.point_count()];
            let mut got = vec![[0.0; 4]; net.point_count()];
            let r = reference::sweep(&net, &inp, &mut want);
            let p = sweep_on(&net, &inp, &mut got, None, isa);
            // To rounding: a millionth of an arc, or two units in the last place of the coordinate
            // (the loop sums the external force last, the reference first).
            let worst = got
                .iter()
                .zip(&want)
                .flat_map(|(a, b)| (0..3).map(move |c| (a[c], b[c])))
                .map(|(a, b)| {
                    let ulp = f32::EPSILON * a.abs().max(b.abs());
                    (a - b).abs() / (1.0e-6 * net.mean_rest_len()).max(2.0 * ulp)
                })
                .fold(0.0, f32::max);
            assert!(worst <= 1.0, "{isa:?} differs by {worst} of its rounding tolerance");
            assert!((p.residual_max - r.residual_max).abs() <= 1.0e-4 * r.residual_max);
        }
    }

    #[test]
    fn results_do_not_depend_on_the_number_of_threads() {
        let net = nets().swap_remove(0);
        let s = state(&net, 0.05, 1.0);
        let inp = input(&s, 1.5);
        let mut runs = Vec::new();
        for threads in [1, 2, 3] {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            let mut out = vec![[0.0; 4]; net.point_count()];
            let st = sweep(&net, &inp, &mut out, Some(&pool));
            runs.push((
                bits(&out),
                st.residual_sq.to_bits(),
                st.residual_max.to_bits(),
                st.move_max.to_bits(),
            ));
        }
        assert!(runs.windows(2).all(|w| w[0] == w[1]));
    }

    #[test]
    fn a_non_finite_move_names_the_first_such_point() {
        let net = nets().swap_remove(0);
        let mut s = state(&net, 0.01, 0.0);
        for i in [40usize, 300, 301] {
            s.ext[i] = [f32::NAN, 0.0, 0.0, 0.0];
        }
        let inp = input(&s, 1.0);
        let mut want = vec![[0.0; 4]; net.point_count()];
        let mut got = vec![[0.0; 4]; net.point_count()];
        let r = reference::sweep(&net, &inp, &mut want);
        let p = sweep(&net, &inp, &mut got, None);
        assert_eq!(r.non_finite, Some(40));
        assert_eq!(p.non_finite, Some(40));
    }
}
