//! The AVX2 sweep: each slice of 16 points as two halves of 8 lanes, gathered and advanced in the
//! reference's formulas and order, so that the sweep is bit-identical to [`crate::solver::reference::sweep`] (no
//! fused multiply-adds, exact divisions and square roots; the stretch guard, rare, runs
//! [`crate::solver::reference::guard_step`] lane by lane). It is the fast loop on x86-64 CPUs without AVX-512
//! (such as AMD Zen 2 and 3).
//!
//! The neighbours' positions and the slots' spring laws are both 16-byte records; eight of them are
//! fetched with plain 128-bit loads and transposed to field vectors, which is faster than three or
//! four hardware gathers on the CPUs this loop is for.
//!
//! Soundness rests on the invariants of [`TensionNet`] listed in the AVX-512 module: every slot's
//! neighbour is a point of the net, every slot's law indexes `net.laws`, and each slice's slots
//! exist in full (`slice_base[g + 1] - slice_base[g]` is a multiple of 16).

use crate::net::{NO_FLOOR, SLICE, TensionNet};
use crate::solver::{SweepInput, SweepStats};
use crate::spring::LIMIT_GUARD;
use core::arch::x86_64::*;

/// Half a slice: the lanes of one AVX2 vector.
const HALF: usize = SLICE / 2;

/// Loads the 16-byte records `base[idx[k]]` (k = 0..8) as four field vectors, lane k = record k.
///
/// # Safety
/// Every `idx[k]` must index a record of four floats at `base`; the CPU must have AVX2.
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn load_records(base: *const f32, idx: &[u32; HALF]) -> (__m256, __m256, __m256, __m256) {
    // SAFETY: the caller guarantees that each record is readable.
    let r = |k: usize| unsafe { _mm_loadu_ps(base.add(4 * idx[k] as usize)) };
    let a0 = _mm256_insertf128_ps::<1>(_mm256_castps128_ps256(r(0)), r(4));
    let a1 = _mm256_insertf128_ps::<1>(_mm256_castps128_ps256(r(1)), r(5));
    let a2 = _mm256_insertf128_ps::<1>(_mm256_castps128_ps256(r(2)), r(6));
    let a3 = _mm256_insertf128_ps::<1>(_mm256_castps128_ps256(r(3)), r(7));
    // Per 128-bit half: t0 = x0 x1 y0 y1, t1 = z0 z1 w0 w1, t2 = x2 x3 y2 y3, t3 = z2 z3 w2 w3.
    let t0 = _mm256_unpacklo_ps(a0, a1);
    let t1 = _mm256_unpackhi_ps(a0, a1);
    let t2 = _mm256_unpacklo_ps(a2, a3);
    let t3 = _mm256_unpackhi_ps(a2, a3);
    (
        _mm256_shuffle_ps::<0x44>(t0, t2),
        _mm256_shuffle_ps::<0xEE>(t0, t2),
        _mm256_shuffle_ps::<0x44>(t1, t3),
        _mm256_shuffle_ps::<0xEE>(t1, t3),
    )
}

/// `(a.x * b.x + a.y * b.y) + a.z * b.z` lane by lane, glam's `Vec3::dot` order.
#[target_feature(enable = "avx2")]
#[inline]
fn dot(ax: __m256, ay: __m256, az: __m256, bx: __m256, by: __m256, bz: __m256) -> __m256 {
    _mm256_add_ps(
        _mm256_add_ps(_mm256_mul_ps(ax, bx), _mm256_mul_ps(ay, by)),
        _mm256_mul_ps(az, bz),
    )
}

/// The running sums of one half slice: force, spring sum and smallest slack, lane by lane.
struct Sums {
    fx: __m256,
    fy: __m256,
    fz: __m256,
    k: __m256,
    slack: __m256,
}

/// The gather of one half slice, as [`crate::solver::reference::gather`] does: the points `own` (8 lanes, `degree`
/// arcs each, 0 for padding lanes), whose slots start `lane0` lanes into each column of slice `g`.
/// Each point's force starts at its external force `ext` (and its spring sum at the fibers' spring
/// constant, the fourth component), then the arcs are added in row order. `SHAPE`: some law has a
/// shape stiffness (without one the shape's adds, of zeros, are skipped; the sums are the same).
/// Returns the points' positions and the sums.
///
/// # Safety
/// As [`sweep_task`]; `own` names points of the net.
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn half<const SHAPE: bool>(
    net: &TensionNet,
    x: &[[f32; 4]],
    ext: &[[f32; 4]],
    g: usize,
    lane0: usize,
    own: &[u32; HALF],
    degree: &[i32; HALF],
) -> ((__m256, __m256, __m256), Sums) {
    let base = net.slice_base[g] as usize;
    let width = (net.slice_base[g + 1] as usize - base) / SLICE;
    let x0 = x.as_ptr().cast::<f32>();
    let laws = net.laws.as_ptr().cast::<f32>();
    let zero = _mm256_setzero_ps();
    let one = _mm256_set1_ps(1.0);
    let limit_ratio = _mm256_set1_ps(1.0 - LIMIT_GUARD);
    // SAFETY: `own` names points of the net; `x` and `ext` hold a record per point.
    let ((ix, iy, iz, _), (ex, ey, ez, ek)) =
        unsafe { (load_records(x0, own), load_records(ext.as_ptr().cast(), own)) };
    let mut a = Sums {
        fx: ex,
        fy: ey,
        fz: ez,
        k: ek,
        slack: _mm256_set1_ps(f32::INFINITY),
    };
    // SAFETY: `degree` holds 8 integers.
    let deg = unsafe { _mm256_loadu_si256(degree.as_ptr().cast()) };
    for c in 0..width {
        let s = base + c * SLICE + lane0;
        // SAFETY: slots s..s + 8 lie inside this slice's slots (c < width, lane0 <= 8).
        let (nbr, law, rest) = unsafe {
            (
                &*net.neighbours.as_ptr().add(s).cast::<[u32; HALF]>(),
                &*net.law.as_ptr().add(s).cast::<[u32; HALF]>(),
                _mm256_loadu_ps(net.rest_len.as_ptr().add(s)),
            )
        };
        // SAFETY: every neighbour is a point of the net and every law indexes `net.laws`, both
        // arrays of 16-byte records.
        let ((jx, jy, jz, _), (k, limit, compression, shape)) =
            unsafe { (load_records(x0, nbr), load_records(laws, law)) };
        // Padding slots (c >= degree) take no part, as the reference walks the row only.
        let real = _mm256_castsi256_ps(_mm256_cmpgt_epi32(deg, _mm256_set1_epi32(c as i32)));
        let dx = _mm256_sub_ps(jx, ix);
        let dy = _mm256_sub_ps(jy, iy);
        let dz = _mm256_sub_ps(jz, iz);
        let len = _mm256_sqrt_ps(dot(dx, dy, dz, dx, dy, dz));
        // `SpringLaw::eval`, both branches, blended.
        let e = _mm256_sub_ps(len, rest);
        let tension_side = _mm256_cmp_ps::<_CMP_GE_OQ>(e, zero);
        let span = _mm256_mul_ps(rest, _mm256_sub_ps(limit, one));
        let ratio = _mm256_min_ps(_mm256_div_ps(e, span), limit_ratio);
        let soft = _mm256_div_ps(one, _mm256_sub_ps(one, ratio));
        // Past the limit, along the tangent there.
        let e_c = _mm256_mul_ps(ratio, span);
        let past = _mm256_cmp_ps::<_CMP_GT_OQ>(e, e_c);
        let e_t = _mm256_blendv_ps(e, _mm256_add_ps(e_c, _mm256_mul_ps(soft, _mm256_sub_ps(e, e_c))), past);
        let kc = _mm256_mul_ps(k, compression);
        let tension = _mm256_blendv_ps(
            _mm256_mul_ps(kc, e),
            _mm256_mul_ps(_mm256_mul_ps(k, e_t), soft),
            tension_side,
        );
        let stiffness = _mm256_blendv_ps(kc, _mm256_mul_ps(_mm256_mul_ps(k, soft), soft), tension_side);
        let pulls = _mm256_and_ps(real, _mm256_cmp_ps::<_CMP_GT_OQ>(len, zero));
        let w = _mm256_div_ps(tension, len);
        let slack = _mm256_sub_ps(_mm256_mul_ps(rest, limit), len);
        // Every real arc's slack counts (negative past the limit), as the reference's `min`.
        let slackens = _mm256_and_ps(real, _mm256_cmp_ps::<_CMP_ORD_Q>(slack, slack));
        a.fx = _mm256_blendv_ps(a.fx, _mm256_add_ps(a.fx, _mm256_mul_ps(dx, w)), pulls);
        a.fy = _mm256_blendv_ps(a.fy, _mm256_add_ps(a.fy, _mm256_mul_ps(dy, w)), pulls);
        a.fz = _mm256_blendv_ps(a.fz, _mm256_add_ps(a.fz, _mm256_mul_ps(dz, w)), pulls);
        a.k = _mm256_blendv_ps(a.k, _mm256_add_ps(a.k, stiffness), real);
        if SHAPE {
            // The shape stiffness's pull and spring constant, after the tension's, as the reference.
            a.fx = _mm256_blendv_ps(a.fx, _mm256_add_ps(a.fx, _mm256_mul_ps(dx, shape)), real);
            a.fy = _mm256_blendv_ps(a.fy, _mm256_add_ps(a.fy, _mm256_mul_ps(dy, shape)), real);
            a.fz = _mm256_blendv_ps(a.fz, _mm256_add_ps(a.fz, _mm256_mul_ps(dz, shape)), real);
            a.k = _mm256_blendv_ps(a.k, _mm256_add_ps(a.k, shape), real);
        }
        a.slack = _mm256_blendv_ps(a.slack, _mm256_min_ps(a.slack, slack), slackens);
    }
    ((ix, iy, iz), a)
}

/// One sweep task on AVX2: the slices `first_slice..` whose points `out` holds, each half slice
/// gathered ([`half`]) and advanced ([`advance`]) in 8 lanes.
///
/// # Safety
/// The CPU must have AVX2; the per-point arrays of `input` and `out` cover the net (checked by
/// `sweep_on`), and the invariants of this module's documentation hold.
#[target_feature(enable = "avx2")]
pub(super) unsafe fn sweep_task<const SHAPE: bool>(
    net: &TensionNet,
    input: &SweepInput,
    out: &mut [[f32; 4]],
    first_slice: usize,
) -> SweepStats {
    let n = net.point_count();
    let mut acc = Acc {
        residual_max: _mm256_setzero_ps(),
        move_sq_max: _mm256_setzero_ps(),
        sq: [0.0; HALF],
        non_finite: None,
    };
    for (k, chunk) in out.chunks_mut(SLICE).enumerate() {
        let g = first_slice + k;
        let i0 = g * SLICE;
        if super::copy_if_bone_only(net, input, chunk, i0) {
            continue;
        }
        for h in 0..2 {
            let first = i0 + h * HALF;
            if first >= n {
                break;
            }
            // Lanes past the last point (a short last slice) read the last point and have no arcs.
            let mut own = [0u32; HALF];
            let mut degree = [0i32; HALF];
            let mut free = [0i32; HALF];
            for l in 0..HALF {
                let i = first + l;
                own[l] = i.min(n - 1) as u32;
                if i < n {
                    degree[l] = net.degree[i] as i32;
                    free[l] = if net.kinds[i].is_free() { -1 } else { 0 };
                }
            }
            // SAFETY: `own` names points of the net, whose records `input`'s arrays hold; the
            // slice's slots from `h * HALF` are this half's.
            let (xi, sums) = unsafe { half::<SHAPE>(net, input.x, input.ext, g, h * HALF, &own, &degree) };
            let lanes = (n - first).min(HALF);
            let o = &mut chunk[h * HALF..h * HALF + lanes];
            // SAFETY: as above; `free` marks the lanes of free points, all below `n`.
            unsafe { advance(net, input, &own, &free, xi, &sums, o, &mut acc) };
        }
    }
    let mut move_sq = [0.0f32; HALF];
    let mut residual = [0.0f32; HALF];
    // SAFETY: both arrays hold 8 floats.
    unsafe {
        _mm256_storeu_ps(move_sq.as_mut_ptr(), acc.move_sq_max);
        _mm256_storeu_ps(residual.as_mut_ptr(), acc.residual_max);
    }
    SweepStats {
        residual_max: residual.iter().copied().fold(0.0, f32::max),
        residual_sq: acc.sq.iter().sum(),
        move_max: move_sq.iter().copied().fold(0.0, f32::max).sqrt(),
        non_finite: acc.non_finite,
    }
}

/// A task's statistics, lane by lane.
struct Acc {
    residual_max: __m256,
    move_sq_max: __m256,
    sq: [f64; HALF],
    non_finite: Option<u32>,
}

/// [`crate::solver::reference::advance`] and [`crate::solver::SweepStats::record`] for the 8 points `own` (the
/// lanes `free` marks), from their gathered sums, writing their new positions to `out` (one
/// record per lane that is a point).
///
/// # Safety
/// As [`sweep_task`]; `own` names points of the net.
#[target_feature(enable = "avx2")]
#[inline]
#[allow(clippy::too_many_arguments)]
unsafe fn advance(
    net: &TensionNet,
    input: &SweepInput,
    own: &[u32; HALF],
    free: &[i32; HALF],
    (ix, iy, iz): (__m256, __m256, __m256),
    a: &Sums,
    out: &mut [[f32; 4]],
    acc: &mut Acc,
) {
    let n = net.point_count();
    let zero = _mm256_setzero_ps();
    let x0 = input.x.as_ptr().cast::<f32>();
    // SAFETY: `free` holds 8 integers.
    let free_mask = _mm256_castsi256_ps(unsafe { _mm256_loadu_si256(free.as_ptr().cast()) });
    // SAFETY: `own` names points of the net; `prev` and `floors` hold a record per point.
    let ((px, py, pz, _), (nx, ny, nz, _)) = unsafe {
        (
            load_records(input.prev.as_ptr().cast(), own),
            load_records(input.floors.as_ptr().cast(), own),
        )
    };
    // Each floored lane reads its anchor (checked to be a point); the others their own point.
    let mut anchor = [0u32; HALF];
    let mut floored = [0i32; HALF];
    for l in 0..HALF {
        let f = &input.floors[own[l] as usize];
        if free[l] != 0 && f.anchor != NO_FLOOR {
            assert!(
                (f.anchor as usize) < n,
                "a bone-floor anchor is not a point of the net ({n} points)"
            );
            anchor[l] = f.anchor;
            floored[l] = -1;
        } else {
            anchor[l] = own[l];
        }
    }
    // SAFETY: every entry of `anchor` is a point of the net; `floored` holds 8 integers.
    let ((ax, ay, az, _), floored) = unsafe {
        (
            load_records(x0, &anchor),
            _mm256_castsi256_ps(_mm256_loadu_si256(floored.as_ptr().cast())),
        )
    };
    // `project_floor`: depth = (p - anchor) . n; below the floor, p - n depth.
    let project = |qx: __m256, qy: __m256, qz: __m256| {
        let depth = dot(
            _mm256_sub_ps(qx, ax),
            _mm256_sub_ps(qy, ay),
            _mm256_sub_ps(qz, az),
            nx,
            ny,
            nz,
        );
        let below = _mm256_and_ps(floored, _mm256_cmp_ps::<_CMP_LT_OQ>(depth, zero));
        (
            _mm256_blendv_ps(qx, _mm256_sub_ps(qx, _mm256_mul_ps(nx, depth)), below),
            _mm256_blendv_ps(qy, _mm256_sub_ps(qy, _mm256_mul_ps(ny, depth)), below),
            _mm256_blendv_ps(qz, _mm256_sub_ps(qz, _mm256_mul_ps(nz, depth)), below),
        )
    };
    let moves = _mm256_cmp_ps::<_CMP_GT_OQ>(a.k, zero);
    let dlx = _mm256_and_ps(moves, _mm256_div_ps(a.fx, a.k));
    let dly = _mm256_and_ps(moves, _mm256_div_ps(a.fy, a.k));
    let dlz = _mm256_and_ps(moves, _mm256_div_ps(a.fz, a.k));
    let (qx, qy, qz) = project(_mm256_add_ps(ix, dlx), _mm256_add_ps(iy, dly), _mm256_add_ps(iz, dlz));
    let (rx, ry, rz) = (_mm256_sub_ps(qx, ix), _mm256_sub_ps(qy, iy), _mm256_sub_ps(qz, iz));
    let residual = _mm256_sqrt_ps(dot(rx, ry, rz, rx, ry, rz));
    let gamma = _mm256_set1_ps(input.gamma);
    let omega = _mm256_set1_ps(input.omega);
    // target = (x + dl gamma - prev) omega + prev; step = target - x.
    let target = |x: __m256, dl: __m256, prev: __m256| {
        _mm256_add_ps(
            _mm256_mul_ps(_mm256_sub_ps(_mm256_add_ps(x, _mm256_mul_ps(dl, gamma)), prev), omega),
            prev,
        )
    };
    let mut sx = _mm256_sub_ps(target(ix, dlx, px), ix);
    let mut sy = _mm256_sub_ps(target(iy, dly, py), iy);
    let mut sz = _mm256_sub_ps(target(iz, dlz, pz), iz);
    // Stretch guard: at most half the smallest slack.
    let guard = _mm256_mul_ps(_mm256_set1_ps(0.5), a.slack);
    let step_len = _mm256_sqrt_ps(dot(sx, sy, sz, sx, sy, sz));
    let guarded = _mm256_movemask_ps(_mm256_and_ps(free_mask, _mm256_cmp_ps::<_CMP_GT_OQ>(step_len, guard)));
    if guarded != 0 {
        // Rare (a move that might overstretch an arc): `reference::guard_step` lane by lane.
        let (mut bx, mut by, mut bz) = ([0.0f32; HALF], [0.0f32; HALF], [0.0f32; HALF]);
        // SAFETY: each array holds 8 floats.
        unsafe {
            _mm256_storeu_ps(bx.as_mut_ptr(), sx);
            _mm256_storeu_ps(by.as_mut_ptr(), sy);
            _mm256_storeu_ps(bz.as_mut_ptr(), sz);
        }
        super::guard_lanes(
            net,
            input.x,
            guarded as u32,
            |l| own[l] as usize,
            (&mut bx, &mut by, &mut bz),
        );
        // SAFETY: each array holds 8 floats.
        unsafe {
            sx = _mm256_loadu_ps(bx.as_ptr());
            sy = _mm256_loadu_ps(by.as_ptr());
            sz = _mm256_loadu_ps(bz.as_ptr());
        }
    }
    let (wx, wy, wz) = project(_mm256_add_ps(ix, sx), _mm256_add_ps(iy, sy), _mm256_add_ps(iz, sz));

    // `SweepStats::record` for the free lanes.
    let (mx, my, mz) = (_mm256_sub_ps(wx, ix), _mm256_sub_ps(wy, iy), _mm256_sub_ps(wz, iz));
    // The square root is monotonic, so the largest move is the root of the largest squared move.
    let moved_sq = dot(mx, my, mz, mx, my, mz);
    let inf = _mm256_set1_ps(f32::INFINITY);
    let abs = |v: __m256| _mm256_andnot_ps(_mm256_set1_ps(-0.0), v);
    let finite = _mm256_and_ps(
        _mm256_and_ps(
            _mm256_cmp_ps::<_CMP_LT_OQ>(abs(wx), inf),
            _mm256_cmp_ps::<_CMP_LT_OQ>(abs(wy), inf),
        ),
        _mm256_and_ps(
            _mm256_cmp_ps::<_CMP_LT_OQ>(abs(wz), inf),
            _mm256_cmp_ps::<_CMP_LT_OQ>(abs(residual), inf),
        ),
    );
    let bad = _mm256_movemask_ps(_mm256_andnot_ps(finite, free_mask));
    if bad != 0 && acc.non_finite.is_none() {
        // Halves run in point order, so the first bad lane of the first bad half is the task's first.
        acc.non_finite = Some(own[bad.trailing_zeros() as usize]);
    }
    let good = _mm256_and_ps(free_mask, finite);
    acc.residual_max = _mm256_blendv_ps(acc.residual_max, _mm256_max_ps(acc.residual_max, residual), good);
    acc.move_sq_max = _mm256_blendv_ps(acc.move_sq_max, _mm256_max_ps(acc.move_sq_max, moved_sq), good);
    let r = _mm256_and_ps(good, residual);
    let lo = _mm256_cvtps_pd(_mm256_castps256_ps128(r));
    let hi = _mm256_cvtps_pd(_mm256_extractf128_ps::<1>(r));
    // SAFETY: `acc.sq` holds 8 doubles.
    unsafe {
        let p = acc.sq.as_mut_ptr();
        _mm256_storeu_pd(p, _mm256_add_pd(_mm256_loadu_pd(p), _mm256_mul_pd(lo, lo)));
        _mm256_storeu_pd(
            p.add(4),
            _mm256_add_pd(_mm256_loadu_pd(p.add(4)), _mm256_mul_pd(hi, hi)),
        );
    }
    let (mut nx_, mut ny_, mut nz_) = ([0.0f32; HALF], [0.0f32; HALF], [0.0f32; HALF]);
    // SAFETY: each array holds 8 floats.
    unsafe {
        _mm256_storeu_ps(nx_.as_mut_ptr(), wx);
        _mm256_storeu_ps(ny_.as_mut_ptr(), wy);
        _mm256_storeu_ps(nz_.as_mut_ptr(), wz);
    }
    // Free points get their new position (w = 0), fixed points keep theirs.
    for (l, o) in out.iter_mut().enumerate() {
        *o = if free[l] != 0 {
            [nx_[l], ny_[l], nz_[l], 0.0]
        } else {
            input.x[own[l] as usize]
        };
    }
}
