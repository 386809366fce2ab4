// reduce.wgsl: the convergence reduction of one sweep and the controller of the batch, the twin of
// the stop rules of solver/schedule.rs (Schedule::observe), with its thresholds. One workgroup folds
// the relax workgroups' partial records in a fixed order into the sweep's record (stats[slot]); its first thread then halts the batch on anything that
// ends the solve or changes the Chebyshev schedule (converged, non-finite, diverging, a restart, a stall),
// so the sweeps the CPU planned after it do not run.

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read_write> reduce: Reduce;


var<workgroup> wg_halted: u32;
var<workgroup> wg_res_max: array<f32, REDUCE_WG>;
var<workgroup> wg_res_sq: array<f32, REDUCE_WG>;
var<workgroup> wg_move: array<f32, REDUCE_WG>;
var<workgroup> wg_bad: array<u32, REDUCE_WG>;

fn halt(reason: u32) {
    reduce.control.halted = 1u;
    reduce.control.halt_slot = params.slot;
    reduce.control.reason = reason;
}

@compute @workgroup_size(REDUCE_WG)
fn main(@builtin(local_invocation_index) lid: u32) {
    if lid == 0u {
        wg_halted = reduce.control.halted;
    }
    if workgroupUniformLoad(&wg_halted) != 0u {
        return;
    }
    var r = SweepRecord(0.0, 0.0, 0.0, NONE);
    for (var p = lid; p < params.partial_count; p += REDUCE_WG) {
        let q = reduce.partials[p];
        r.residual_max = max(r.residual_max, q.residual_max);
        r.residual_sq = r.residual_sq + q.residual_sq;
        r.move_max = max(r.move_max, q.move_max);
        r.non_finite = min(r.non_finite, q.non_finite);
    }
    wg_res_max[lid] = r.residual_max;
    wg_res_sq[lid] = r.residual_sq;
    wg_move[lid] = r.move_max;
    wg_bad[lid] = r.non_finite;
    for (var width = REDUCE_WG / 2u; width > 0u; width = width / 2u) {
        workgroupBarrier();
        if lid < width {
            wg_res_max[lid] = max(wg_res_max[lid], wg_res_max[lid + width]);
            wg_res_sq[lid] = wg_res_sq[lid] + wg_res_sq[lid + width];
            wg_move[lid] = max(wg_move[lid], wg_move[lid + width]);
            wg_bad[lid] = min(wg_bad[lid], wg_bad[lid + width]);
        }
    }
    if lid != 0u {
        return;
    }
    let s = SweepRecord(wg_res_max[0], wg_res_sq[0], wg_move[0], wg_bad[0]);
    reduce.stats[params.slot] = s;
    let bad_force = atomicLoad(&reduce.control.bad_force);
    if bad_force != NONE {
        reduce.stats[params.slot].non_finite = bad_force;
        halt(NON_FINITE_FORCE);
        return;
    }
    if s.non_finite != NONE {
        halt(NON_FINITE_POSITION);
        return;
    }
    let res = s.residual_max;
    if params.first_sweep != 0u {
        reduce.control.first_residual = max(res, 1.17549435e-38);
    }
    if res <= params.tol_cm {
        halt(CONVERGED);
        return;
    }
    let growth = res / reduce.control.first_residual;
    if growth > DIVERGED_GROWTH && res > params.mean_rest_len {
        halt(DIVERGED);
        return;
    }
    var event = false;
    if res < IMPROVEMENT * reduce.control.best {
        if reduce.control.since_best >= STALL_SWEEPS {
            event = true; // acceleration comes back on
        }
        reduce.control.best = res;
        reduce.control.since_best = 0u;
    } else if reduce.control.since_best < STALL_SWEEPS {
        reduce.control.since_best += 1u;
        if reduce.control.since_best == STALL_SWEEPS {
            event = true; // stalled: the rest runs plain
        }
    }
    if params.accelerating != 0u && res > RESTART_GROWTH * reduce.control.last_residual {
        event = true; // restart the acceleration
    }
    reduce.control.last_residual = res;
    if event {
        halt(SCHEDULE);
    }
}
