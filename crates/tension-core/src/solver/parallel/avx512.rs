//! The AVX-512 sweep: one slice of 16 points per kernel call, the 16 points in the 16 lanes.
//!
//! Soundness rests on invariants of [`TensionNet`] established by [`crate::NetBuilder::build`] (the
//! only constructor): every slot's neighbour is a point of the net (padding slots name the point
//! itself, or point 0 past the last point), every slot's law indexes `net.laws`, `slice_base` is
//! increasing with `slice_base[g + 1] - slice_base[g]` a multiple of 16 and its last entry the number
//! of slots, and `degree` has one entry per point. [`super::sweep_on`] adds that the per-point arrays of the
//! input and the output have one record per point, and that `4 x` point and law counts fit in an `i32`
//! (the gather offsets). Bone-floor anchors come with the input and are checked here before use.

use crate::net::{FloorRecord, NO_FLOOR, PointKind, SLICE, TensionNet};
use crate::solver::{SweepInput, SweepStats};
use crate::spring::LIMIT_GUARD;
use core::arch::x86_64::*;

/// After a 4x4-block transpose of 16 records, lane `m` holds point `4 (m % 4) + m / 4`: permuting by
/// this table (its own inverse) restores point order, and applies the same shuffle before a store.
static TRANSPOSE: [i32; 16] = [0, 4, 8, 12, 1, 5, 9, 13, 2, 6, 10, 14, 3, 7, 11, 15];

/// Law parameters by law index, for nets of at most 16 laws: a slot's law is a register permute.
struct LawRegs {
    /// `stiffness`
    k: __m512,
    /// `limit_stretch - 1`
    e_max: __m512,
    /// `stiffness * compression`
    kc: __m512,
    /// `limit_stretch`
    limit: __m512,
    /// `shape`
    shape: __m512,
}

/// Where one slice's 16 point records are: the solver's arrays, or padded copies for a short last slice.
struct Points {
    x: *const [f32; 4],
    prev: *const [f32; 4],
    ext: *const [f32; 4],
    floors: *const FloorRecord,
    degree: *const u32,
    out: *mut [f32; 4],
}

/// A task's statistics, lane by lane.
struct Acc {
    residual_max: __m512,
    move_sq_max: __m512,
    sq_lo: __m512d,
    sq_hi: __m512d,
    non_finite: Option<u32>,
}

/// Loads 16 consecutive 16-byte records as four vectors of their fields, lane = record.
macro_rules! load_soa {
    ($p:expr, $tr:expr) => {{
        let p: *const f32 = $p;
        // SAFETY: the caller passes a pointer to 16 readable records of four 32-bit fields.
        let (a, b, c, d) = unsafe {
            (
                _mm512_loadu_ps(p),
                _mm512_loadu_ps(p.add(16)),
                _mm512_loadu_ps(p.add(32)),
                _mm512_loadu_ps(p.add(48)),
            )
        };
        let t0 = _mm512_castps_pd(_mm512_unpacklo_ps(a, b));
        let t1 = _mm512_castps_pd(_mm512_unpackhi_ps(a, b));
        let t2 = _mm512_castps_pd(_mm512_unpacklo_ps(c, d));
        let t3 = _mm512_castps_pd(_mm512_unpackhi_ps(c, d));
        (
            _mm512_permutexvar_ps($tr, _mm512_castpd_ps(_mm512_unpacklo_pd(t0, t2))),
            _mm512_permutexvar_ps($tr, _mm512_castpd_ps(_mm512_unpackhi_pd(t0, t2))),
            _mm512_permutexvar_ps($tr, _mm512_castpd_ps(_mm512_unpacklo_pd(t1, t3))),
            _mm512_permutexvar_ps($tr, _mm512_castpd_ps(_mm512_unpackhi_pd(t1, t3))),
        )
    }};
}

/// Stores four field vectors (lane = record) as 16 consecutive 16-byte records.
macro_rules! store_aos {
    ($p:expr, $tr:expr, $x:expr, $y:expr, $z:expr, $w:expr) => {{
        let p: *mut f32 = $p;
        let xs = _mm512_permutexvar_ps($tr, $x);
        let ys = _mm512_permutexvar_ps($tr, $y);
        let zs = _mm512_permutexvar_ps($tr, $z);
        let ws = _mm512_permutexvar_ps($tr, $w);
        let u0 = _mm512_castps_pd(_mm512_unpacklo_ps(xs, ys));
        let u1 = _mm512_castps_pd(_mm512_unpackhi_ps(xs, ys));
        let v0 = _mm512_castps_pd(_mm512_unpacklo_ps(zs, ws));
        let v1 = _mm512_castps_pd(_mm512_unpackhi_ps(zs, ws));
        // SAFETY: the caller passes a pointer to 16 writable records of four 32-bit fields.
        unsafe {
            _mm512_storeu_ps(p, _mm512_castpd_ps(_mm512_unpacklo_pd(u0, v0)));
            _mm512_storeu_ps(p.add(16), _mm512_castpd_ps(_mm512_unpackhi_pd(u0, v0)));
            _mm512_storeu_ps(p.add(32), _mm512_castpd_ps(_mm512_unpacklo_pd(u1, v1)));
            _mm512_storeu_ps(p.add(48), _mm512_castpd_ps(_mm512_unpackhi_pd(u1, v1)));
        }
    }};
}

/// `(a.x * b.x + a.y * b.y) + a.z * b.z` lane by lane, glam's `Vec3::dot` order.
macro_rules! dot {
    ($ax:expr, $ay:expr, $az:expr, $bx:expr, $by:expr, $bz:expr) => {
        _mm512_add_ps(
            _mm512_add_ps(_mm512_mul_ps($ax, $bx), _mm512_mul_ps($ay, $by)),
            _mm512_mul_ps($az, $bz),
        )
    };
}

/// One sweep task: the slices `first_slice..` whose points `out` holds.
///
/// # Safety
/// The CPU must support AVX-512F and AVX-512VL, and the invariants of this module's documentation hold.
#[target_feature(enable = "avx512f,avx512vl")]
pub(super) unsafe fn sweep_task(
    net: &TensionNet,
    input: &SweepInput,
    out: &mut [[f32; 4]],
    first_slice: usize,
) -> SweepStats {
    // Without shape stiffness (most nets) the kernel skips its two adds per arc.
    let shaped = net.laws.iter().any(|l| l.shape != 0.0);
    if net.laws.len() <= SLICE {
        let mut table = [[0.0f32; SLICE]; 5];
        for (l, law) in net.laws.iter().enumerate() {
            // The same expressions as `SpringLaw::eval` and `limit_length`, so the same values.
            table[0][l] = law.stiffness;
            table[1][l] = law.limit_stretch - 1.0;
            table[2][l] = law.stiffness * law.compression;
            table[3][l] = law.limit_stretch;
            table[4][l] = law.shape;
        }
        // SAFETY: each row of the table is 16 floats.
        let laws = unsafe {
            LawRegs {
                k: _mm512_loadu_ps(table[0].as_ptr()),
                e_max: _mm512_loadu_ps(table[1].as_ptr()),
                kc: _mm512_loadu_ps(table[2].as_ptr()),
                limit: _mm512_loadu_ps(table[3].as_ptr()),
                shape: _mm512_loadu_ps(table[4].as_ptr()),
            }
        };
        // SAFETY: as for this function.
        unsafe {
            if shaped {
                task::<true, true>(net, input, out, first_slice, &laws)
            } else {
                task::<true, false>(net, input, out, first_slice, &laws)
            }
        }
    } else {
        let zero = _mm512_setzero_ps();
        let unused = LawRegs {
            k: zero,
            e_max: zero,
            kc: zero,
            limit: zero,
            shape: zero,
        };
        // SAFETY: as for this function.
        unsafe {
            if shaped {
                task::<false, true>(net, input, out, first_slice, &unused)
            } else {
                task::<false, false>(net, input, out, first_slice, &unused)
            }
        }
    }
}

/// The slices of one task; `LAW_REGS`: the laws are looked up in `laws` rather than gathered;
/// `SHAPE`: some law has a shape stiffness.
///
/// # Safety
/// As [`sweep_task`].
#[target_feature(enable = "avx512f,avx512vl")]
unsafe fn task<const LAW_REGS: bool, const SHAPE: bool>(
    net: &TensionNet,
    input: &SweepInput,
    out: &mut [[f32; 4]],
    first_slice: usize,
    laws: &LawRegs,
) -> SweepStats {
    let mut acc = Acc {
        residual_max: _mm512_setzero_ps(),
        move_sq_max: _mm512_setzero_ps(),
        sq_lo: _mm512_setzero_pd(),
        sq_hi: _mm512_setzero_pd(),
        non_finite: None,
    };
    for (k, chunk) in out.chunks_mut(SLICE).enumerate() {
        let g = first_slice + k;
        let i0 = g * SLICE;
        let lanes = chunk.len();
        let free = if lanes == SLICE {
            // SAFETY: points i0..i0 + 16 exist; `PointKind` is a `repr(u8)` enum, so its bytes are u8s.
            let kinds = unsafe { _mm_loadu_si128(net.kinds.as_ptr().add(i0).cast::<__m128i>()) };
            let bone = _mm_movemask_epi8(_mm_cmpeq_epi8(kinds, _mm_set1_epi8(PointKind::Bone as i8)));
            !(bone as u16)
        } else {
            net.kinds[i0..i0 + lanes]
                .iter()
                .enumerate()
                .fold(0u16, |m, (l, k)| if k.is_free() { m | 1 << l } else { m })
        };
        if free == 0 {
            // Bone only: nothing to gather.
            chunk.copy_from_slice(&input.x[i0..i0 + lanes]);
            continue;
        }
        if lanes == SLICE {
            let pts = Points {
                x: input.x[i0..].as_ptr(),
                prev: input.prev[i0..].as_ptr(),
                ext: input.ext[i0..].as_ptr(),
                floors: input.floors[i0..].as_ptr(),
                degree: net.degree[i0..].as_ptr(),
                out: chunk.as_mut_ptr(),
            };
            // SAFETY: all six arrays have 16 records from i0 (the slice is full).
            unsafe { slice::<LAW_REGS, SHAPE>(net, input, g, free, &pts, laws, &mut acc) };
        } else {
            // The short last slice: run on padded copies (padding lanes are fixed, without arcs).
            let mut x = [[0.0f32; 4]; SLICE];
            let mut prev = [[0.0f32; 4]; SLICE];
            let mut ext = [[0.0f32; 4]; SLICE];
            let mut floors = [FloorRecord {
                normal: [0.0; 3],
                anchor: NO_FLOOR,
            }; SLICE];
            let mut degree = [0u32; SLICE];
            let mut o = [[0.0f32; 4]; SLICE];
            x[..lanes].copy_from_slice(&input.x[i0..i0 + lanes]);
            prev[..lanes].copy_from_slice(&input.prev[i0..i0 + lanes]);
            ext[..lanes].copy_from_slice(&input.ext[i0..i0 + lanes]);
            floors[..lanes].copy_from_slice(&input.floors[i0..i0 + lanes]);
            degree[..lanes].copy_from_slice(&net.degree[i0..i0 + lanes]);
            let pts = Points {
                x: x.as_ptr(),
                prev: prev.as_ptr(),
                ext: ext.as_ptr(),
                floors: floors.as_ptr(),
                degree: degree.as_ptr(),
                out: o.as_mut_ptr(),
            };
            // SAFETY: the padded copies have 16 records each; the slice's slots exist in full.
            unsafe { slice::<LAW_REGS, SHAPE>(net, input, g, free, &pts, laws, &mut acc) };
            chunk.copy_from_slice(&o[..lanes]);
        }
    }
    let mut sq = [0.0f64; SLICE];
    // SAFETY: `sq` holds 16 doubles.
    unsafe {
        _mm512_storeu_pd(sq.as_mut_ptr(), acc.sq_lo);
        _mm512_storeu_pd(sq.as_mut_ptr().add(8), acc.sq_hi);
    }
    SweepStats {
        residual_max: _mm512_reduce_max_ps(acc.residual_max),
        residual_sq: sq.iter().sum(),
        move_max: _mm512_reduce_max_ps(acc.move_sq_max).sqrt(),
        non_finite: acc.non_finite,
    }
}

/// Gathers and advances the 16 points of slice `g`: `reference::gather` then `reference::advance`, lane by lane.
///
/// # Safety
/// As [`sweep_task`]; `p` points at 16 records of each kind, `free` marks the free lanes.
#[target_feature(enable = "avx512f,avx512vl")]
#[inline]
unsafe fn slice<const LAW_REGS: bool, const SHAPE: bool>(
    net: &TensionNet,
    input: &SweepInput,
    g: usize,
    free: u16,
    p: &Points,
    laws: &LawRegs,
    acc: &mut Acc,
) {
    // SAFETY: the table has 16 entries.
    let tr = unsafe { _mm512_loadu_si512(TRANSPOSE.as_ptr().cast()) };
    let zero = _mm512_setzero_ps();
    let one = _mm512_set1_ps(1.0);
    let x0 = input.x.as_ptr().cast::<f32>();
    let (xx, xy, xz, xw) = load_soa!(p.x.cast::<f32>(), tr);
    // The reference starts each point's force at its external force and adds the arcs in row order.
    // ... and its spring sum at the fibers' own spring constant (the fourth component).
    let (mut fx, mut fy, mut fz, mut k_sum) = load_soa!(p.ext.cast::<f32>(), tr);
    let mut min_slack = _mm512_set1_ps(f32::INFINITY);
    // SAFETY: 16 degrees from `p.degree`.
    let degree = unsafe { _mm512_loadu_si512(p.degree.cast()) };
    let base = net.slice_base[g] as usize;
    let width = (net.slice_base[g + 1] as usize - base) / SLICE;
    let limit_ratio = _mm512_set1_ps(1.0 - LIMIT_GUARD);
    // One column of arcs (`reference::gather`'s loop body for 16 rows), up to the contributions it adds.
    macro_rules! column {
        ($c:expr) => {{
            let c: usize = $c;
            let s = base + c * SLICE;
            // SAFETY: slots s..s + 16 lie in this slice (c < width), inside the slot arrays.
            let (nb, rest, law) = unsafe {
                (
                    _mm512_loadu_si512(net.neighbours.as_ptr().add(s).cast()),
                    _mm512_loadu_ps(net.rest_len.as_ptr().add(s)),
                    _mm512_loadu_si512(net.law.as_ptr().add(s).cast()),
                )
            };
            // Padding slots (c >= degree) take no part, as the reference walks the row only.
            let real = _mm512_cmpgt_epi32_mask(degree, _mm512_set1_epi32(c as i32));
            let off = _mm512_slli_epi32::<2>(nb);
            // SAFETY: every neighbour is a point of the net, so 4 neighbour + 2 < 4 n floats of `x`.
            let (jx, jy, jz) = unsafe {
                (
                    _mm512_i32gather_ps::<4>(off, x0),
                    _mm512_i32gather_ps::<4>(off, x0.add(1)),
                    _mm512_i32gather_ps::<4>(off, x0.add(2)),
                )
            };
            let (k, e_max, kc, limit, shape) = if LAW_REGS {
                // Law indices are below the law count (<= 16); the permute reads their low 4 bits only.
                (
                    _mm512_permutexvar_ps(law, laws.k),
                    _mm512_permutexvar_ps(law, laws.e_max),
                    _mm512_permutexvar_ps(law, laws.kc),
                    _mm512_permutexvar_ps(law, laws.limit),
                    if SHAPE {
                        _mm512_permutexvar_ps(law, laws.shape)
                    } else {
                        zero
                    },
                )
            } else {
                let lo = _mm512_slli_epi32::<2>(law);
                let lp = net.laws.as_ptr().cast::<f32>();
                // SAFETY: every slot's law indexes `net.laws`, records of four floats.
                let (k, limit, compression, shape) = unsafe {
                    (
                        _mm512_i32gather_ps::<4>(lo, lp),
                        _mm512_i32gather_ps::<4>(lo, lp.add(1)),
                        _mm512_i32gather_ps::<4>(lo, lp.add(2)),
                        if SHAPE {
                            _mm512_i32gather_ps::<4>(lo, lp.add(3))
                        } else {
                            zero
                        },
                    )
                };
                (
                    k,
                    _mm512_sub_ps(limit, one),
                    _mm512_mul_ps(k, compression),
                    limit,
                    shape,
                )
            };
            let dx = _mm512_sub_ps(jx, xx);
            let dy = _mm512_sub_ps(jy, xy);
            let dz = _mm512_sub_ps(jz, xz);
            let len = _mm512_sqrt_ps(dot!(dx, dy, dz, dx, dy, dz));
            // `SpringLaw::eval`, both branches, blended.
            let ext = _mm512_sub_ps(len, rest);
            let tension_side = _mm512_cmp_ps_mask::<_CMP_GE_OQ>(ext, zero);
            let span = _mm512_mul_ps(rest, e_max);
            let ratio = _mm512_min_ps(_mm512_div_ps(ext, span), limit_ratio);
            let soft = _mm512_div_ps(one, _mm512_sub_ps(one, ratio));
            // Past the limit, along the tangent there.
            let ext_c = _mm512_mul_ps(ratio, span);
            let past = _mm512_cmp_ps_mask::<_CMP_GT_OQ>(ext, ext_c);
            let ext_t = _mm512_mask_blend_ps(
                past,
                ext,
                _mm512_add_ps(ext_c, _mm512_mul_ps(soft, _mm512_sub_ps(ext, ext_c))),
            );
            let tension = _mm512_mask_blend_ps(
                tension_side,
                _mm512_mul_ps(kc, ext),
                _mm512_mul_ps(_mm512_mul_ps(k, ext_t), soft),
            );
            let stiffness = _mm512_mask_blend_ps(tension_side, kc, _mm512_mul_ps(_mm512_mul_ps(k, soft), soft));
            let pulls = real & _mm512_cmp_ps_mask::<_CMP_GT_OQ>(len, zero);
            let w = _mm512_div_ps(tension, len);
            let slack = _mm512_sub_ps(_mm512_mul_ps(rest, limit), len);
            // Every real arc's slack counts (negative past the limit), as the reference's `min`.
            let slackens = real & _mm512_cmp_ps_mask::<_CMP_ORD_Q>(slack, slack);
            (
                pulls,
                _mm512_mul_ps(dx, w),
                _mm512_mul_ps(dy, w),
                _mm512_mul_ps(dz, w),
                real,
                stiffness,
                slackens,
                slack,
                (
                    _mm512_mul_ps(dx, shape),
                    _mm512_mul_ps(dy, shape),
                    _mm512_mul_ps(dz, shape),
                    shape,
                ),
            )
        }};
    }
    // Adds one column's contributions, in column order as the reference does.
    macro_rules! accumulate {
        ($col:expr) => {{
            let (pulls, wx, wy, wz, real, stiffness, slackens, slack, (sx, sy, sz, shape)) = $col;
            fx = _mm512_mask_add_ps(fx, pulls, fx, wx);
            fy = _mm512_mask_add_ps(fy, pulls, fy, wy);
            fz = _mm512_mask_add_ps(fz, pulls, fz, wz);
            k_sum = _mm512_mask_add_ps(k_sum, real, k_sum, stiffness);
            if SHAPE {
                // The shape stiffness's pull and spring constant, after the tension's, as the reference.
                fx = _mm512_mask_add_ps(fx, real, fx, sx);
                fy = _mm512_mask_add_ps(fy, real, fy, sy);
                fz = _mm512_mask_add_ps(fz, real, fz, sz);
                k_sum = _mm512_mask_add_ps(k_sum, real, k_sum, shape);
            }
            min_slack = _mm512_mask_min_ps(min_slack, slackens, min_slack, slack);
        }};
    }
    // Two columns per step: their long latency chains (gathers, square root, three divisions) are
    // independent and interleave; only the sums wait for each other.
    let mut c = 0;
    while c + 2 <= width {
        let first = column!(c);
        let second = column!(c + 1);
        accumulate!(first);
        accumulate!(second);
        c += 2;
    }
    if c < width {
        accumulate!(column!(c));
    }

    // `reference::advance`, lane by lane.
    let (px, py, pz, _) = load_soa!(p.prev.cast::<f32>(), tr);
    let (nx, ny, nz, anchor) = load_soa!(p.floors.cast::<f32>(), tr);
    let anchor = _mm512_castps_si512(anchor);
    let floored = free & _mm512_cmpneq_epi32_mask(anchor, _mm512_set1_epi32(NO_FLOOR as i32));
    let n = net.point_count();
    if floored & _mm512_cmpge_epu32_mask(anchor, _mm512_set1_epi32(n as i32)) != 0 {
        panic!("a bone-floor anchor is not a point of the net ({n} points)");
    }
    let aoff = _mm512_slli_epi32::<2>(anchor);
    // SAFETY: the floored lanes' anchors were just checked to be points of the net; other lanes load nothing.
    let (ax, ay, az) = unsafe {
        (
            _mm512_mask_i32gather_ps::<4>(zero, floored, aoff, x0),
            _mm512_mask_i32gather_ps::<4>(zero, floored, aoff, x0.add(1)),
            _mm512_mask_i32gather_ps::<4>(zero, floored, aoff, x0.add(2)),
        )
    };
    // `project_floor`: depth = (p - anchor) . n; below the floor, p - n depth.
    macro_rules! project_floor {
        ($qx:expr, $qy:expr, $qz:expr) => {{
            let (qx, qy, qz) = ($qx, $qy, $qz);
            let depth = dot!(
                _mm512_sub_ps(qx, ax),
                _mm512_sub_ps(qy, ay),
                _mm512_sub_ps(qz, az),
                nx,
                ny,
                nz
            );
            let below = floored & _mm512_cmp_ps_mask::<_CMP_LT_OQ>(depth, zero);
            (
                _mm512_mask_sub_ps(qx, below, qx, _mm512_mul_ps(nx, depth)),
                _mm512_mask_sub_ps(qy, below, qy, _mm512_mul_ps(ny, depth)),
                _mm512_mask_sub_ps(qz, below, qz, _mm512_mul_ps(nz, depth)),
            )
        }};
    }
    let moves = _mm512_cmp_ps_mask::<_CMP_GT_OQ>(k_sum, zero);
    let dlx = _mm512_maskz_div_ps(moves, fx, k_sum);
    let dly = _mm512_maskz_div_ps(moves, fy, k_sum);
    let dlz = _mm512_maskz_div_ps(moves, fz, k_sum);
    let (qx, qy, qz) = project_floor!(_mm512_add_ps(xx, dlx), _mm512_add_ps(xy, dly), _mm512_add_ps(xz, dlz));
    let (rx, ry, rz) = (_mm512_sub_ps(qx, xx), _mm512_sub_ps(qy, xy), _mm512_sub_ps(qz, xz));
    let residual = _mm512_sqrt_ps(dot!(rx, ry, rz, rx, ry, rz));
    let gamma = _mm512_set1_ps(input.gamma);
    let omega = _mm512_set1_ps(input.omega);
    // target = (x + dl gamma - prev) omega + prev; step = target - x.
    let target = |x: __m512, dl: __m512, prev: __m512| {
        _mm512_add_ps(
            _mm512_mul_ps(_mm512_sub_ps(_mm512_add_ps(x, _mm512_mul_ps(dl, gamma)), prev), omega),
            prev,
        )
    };
    let mut sx = _mm512_sub_ps(target(xx, dlx, px), xx);
    let mut sy = _mm512_sub_ps(target(xy, dly, py), xy);
    let mut sz = _mm512_sub_ps(target(xz, dlz, pz), xz);
    // Stretch guard: at most half the smallest slack.
    let guard = _mm512_mul_ps(_mm512_set1_ps(0.5), min_slack);
    let step_len = _mm512_sqrt_ps(dot!(sx, sy, sz, sx, sy, sz));
    let guarded = _mm512_cmp_ps_mask::<_CMP_GT_OQ>(step_len, guard);
    let guarded = guarded & free;
    if guarded != 0 {
        // Rare (a move that might overstretch an arc): `reference::guard_step` lane by lane.
        let (mut ax_, mut ay_, mut az_) = ([0.0f32; SLICE], [0.0f32; SLICE], [0.0f32; SLICE]);
        // SAFETY: each array holds 16 floats.
        unsafe {
            _mm512_storeu_ps(ax_.as_mut_ptr(), sx);
            _mm512_storeu_ps(ay_.as_mut_ptr(), sy);
            _mm512_storeu_ps(az_.as_mut_ptr(), sz);
        }
        super::guard_lanes(
            net,
            input.x,
            u32::from(guarded),
            |l| g * SLICE + l,
            (&mut ax_, &mut ay_, &mut az_),
        );
        // SAFETY: each array holds 16 floats.
        unsafe {
            sx = _mm512_loadu_ps(ax_.as_ptr());
            sy = _mm512_loadu_ps(ay_.as_ptr());
            sz = _mm512_loadu_ps(az_.as_ptr());
        }
    }
    let (wx, wy, wz) = project_floor!(_mm512_add_ps(xx, sx), _mm512_add_ps(xy, sy), _mm512_add_ps(xz, sz));

    // `SweepStats::record` for the free lanes.
    let (mx, my, mz) = (_mm512_sub_ps(wx, xx), _mm512_sub_ps(wy, xy), _mm512_sub_ps(wz, xz));
    // The square root is monotonic, so the largest move is the root of the largest squared move.
    let moved_sq = dot!(mx, my, mz, mx, my, mz);
    let inf = _mm512_set1_ps(f32::INFINITY);
    let finite = _mm512_cmp_ps_mask::<_CMP_LT_OQ>(_mm512_abs_ps(wx), inf)
        & _mm512_cmp_ps_mask::<_CMP_LT_OQ>(_mm512_abs_ps(wy), inf)
        & _mm512_cmp_ps_mask::<_CMP_LT_OQ>(_mm512_abs_ps(wz), inf)
        & _mm512_cmp_ps_mask::<_CMP_LT_OQ>(_mm512_abs_ps(residual), inf);
    let bad = free & !finite;
    if bad != 0 && acc.non_finite.is_none() {
        // Slices run in point order, so the first bad lane of the first bad slice is the task's first.
        acc.non_finite = Some((g * SLICE) as u32 + bad.trailing_zeros());
    }
    let good = free & finite;
    acc.residual_max = _mm512_mask_max_ps(acc.residual_max, good, acc.residual_max, residual);
    acc.move_sq_max = _mm512_mask_max_ps(acc.move_sq_max, good, acc.move_sq_max, moved_sq);
    let r = _mm512_maskz_mov_ps(good, residual);
    let r_lo = _mm512_cvtps_pd(_mm512_castps512_ps256(r));
    let r_hi = _mm512_cvtps_pd(_mm256_castpd_ps(_mm512_extractf64x4_pd::<1>(_mm512_castps_pd(r))));
    acc.sq_lo = _mm512_add_pd(acc.sq_lo, _mm512_mul_pd(r_lo, r_lo));
    acc.sq_hi = _mm512_add_pd(acc.sq_hi, _mm512_mul_pd(r_hi, r_hi));

    // Free points get their new position (w = 0), fixed points keep theirs.
    store_aos!(
        p.out.cast::<f32>(),
        tr,
        _mm512_mask_blend_ps(free, xx, wx),
        _mm512_mask_blend_ps(free, xy, wy),
        _mm512_mask_blend_ps(free, xz, wz),
        _mm512_mask_blend_ps(free, xw, zero)
    );
}
