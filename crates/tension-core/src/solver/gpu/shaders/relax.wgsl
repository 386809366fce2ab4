// relax.wgsl: one relaxation sweep of force reflection, the twin of solver/reference.rs (gather + advance)
// on the same sliced-CSR (SELL-16) rows: every free point gathers its arcs' forces and spring constants,
// moves by dl = F / K (Chebyshev-weighted, stretch-guarded, projected onto its bone floor) and its
// workgroup reduces the residuals (max, sum of squares), the largest move and the first non-finite point.
// One thread a point; the 16 lanes of a slice read each column with unit stride.

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> x: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> prev: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read_write> out: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> ext: array<vec4<f32>>;
// rows[0 ..= slice_count]: first slot of each slice; rows[slice_count + 1 + i]: degree of point i,
// with FIXED_BIT set for bone points.
@group(0) @binding(5) var<storage, read> rows: array<u32>;
@group(0) @binding(6) var<storage, read> slots: array<SlotRecord>;
@group(0) @binding(7) var<storage, read> floors: array<FloorRecord>;
@group(0) @binding(8) var<uniform> laws: Laws;
@group(0) @binding(9) var<storage, read_write> reduce: Reduce;

var<workgroup> wg_halted: u32;
var<workgroup> wg_res_max: array<f32, RELAX_WG>;
var<workgroup> wg_res_sq: array<f32, RELAX_WG>;
var<workgroup> wg_move: array<f32, RELAX_WG>;
var<workgroup> wg_bad: array<u32, RELAX_WG>;

// SpringLaw::eval: tension and tangent stiffness at length `len` for rest length `rest`.
fn eval_law(law: SpringLaw, len: f32, rest: f32) -> vec2<f32> {
    let e = len - rest;
    if e >= 0.0 {
        let e_max = law.limit_stretch - 1.0;
        let span = rest * e_max;
        let ratio = min(e / span, 1.0 - LIMIT_GUARD);
        let soft = 1.0 / (1.0 - ratio);
        // Past the limit the tension goes on along its tangent there.
        let e_c = ratio * span;
        var e_t = e;
        if e > e_c {
            e_t = e_c + soft * (e - e_c);
        }
        return vec2<f32>(law.stiffness * e_t * soft, law.stiffness * soft * soft);
    }
    let k = law.stiffness * law.compression;
    return vec2<f32>(k * e, k);
}

// solver::project_floor: flesh flows over bone, not through it.
fn project_floor(p: vec3<f32>, floor: FloorRecord) -> vec3<f32> {
    if floor.anchor == NO_FLOOR {
        return p;
    }
    let n = floor.normal;
    let depth = dot3(p - x[floor.anchor].xyz, n);
    if depth < 0.0 {
        return p - n * depth;
    }
    return p;
}

@compute @workgroup_size(RELAX_WG)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(local_invocation_index) lid: u32,
        @builtin(workgroup_id) wid: vec3<u32>) {
    if lid == 0u {
        wg_halted = reduce.control.halted;
    }
    if workgroupUniformLoad(&wg_halted) != 0u {
        return;
    }
    let i = gid.x;
    var res = 0.0;
    var moved = 0.0;
    var bad = NONE;
    if i < params.point_count {
        let xi = x[i].xyz;
        let row_info = rows[params.slice_count + 1u + i];
        if (row_info & FIXED_BIT) != 0u {
            out[i] = x[i];
        } else {
            // reference::gather
            let degree = row_info & ~FIXED_BIT;
            let base = rows[i / SLICE] + i % SLICE;
            var force = ext[i].xyz;
            // The fibers pulling the point bring their own spring constant (ext's fourth component).
            var k_sum = ext[i].w;
            var min_slack = BIG;
            for (var c = 0u; c < degree; c++) {
                let s = slots[base + c * SLICE];
                let law = laws.laws[s.law];
                let d = x[s.neighbour].xyz - xi;
                let len = length3(d);
                let arc = eval_law(law, len, s.rest_len);
                if len > 0.0 {
                    // The arc hands on its tension along its own direction only.
                    force = force + d * (arc.x / len);
                }
                // Its shape stiffness pulls the displacements together (the rest part is in ext).
                force = force + d * law.shape;
                k_sum = k_sum + arc.y;
                k_sum = k_sum + law.shape;
                // Every arc counts, those at or past their limit (slack <= 0) too.
                min_slack = min(min_slack, s.rest_len * law.limit_stretch - len);
            }
            // reference::advance
            var dl = vec3<f32>(0.0);
            if k_sum > 0.0 {
                dl = force / k_sum;
            }
            let fl = floors[i];
            let plain = project_floor(xi + dl, fl) - xi;
            let p = prev[i].xyz;
            let target_pos = (xi + dl * params.gamma - p) * params.omega + p;
            var mv = target_pos - xi;
            // Stretch guard (reference::guard_step): a move shorter than half the smallest slack
            // passes; a longer one is cut where it would lengthen one of the point's arcs by more
            // than half its slack plus LIMIT_CREEP of its rest length.
            let guard = 0.5 * min_slack;
            let mv_len = length3(mv);
            let s2 = dot3(mv, mv);
            if mv_len > guard && s2 > 0.0 {
                var t = 1.0;
                for (var c = 0u; c < degree; c++) {
                    let s = slots[base + c * SLICE];
                    let law = laws.laws[s.law];
                    let a = x[s.neighbour].xyz - xi;
                    let len = length3(a);
                    let allowed = len + 0.5 * max(s.rest_len * law.limit_stretch - len, 0.0)
                        + LIMIT_CREEP * s.rest_len;
                    let after = a - mv * t;
                    if dot3(after, after) <= allowed * allowed {
                        continue;
                    }
                    let a_s = dot3(a, mv);
                    let cc = len * len - allowed * allowed;
                    let root = (a_s + sqrt(max(a_s * a_s - s2 * cc, 0.0))) / s2;
                    t = min(t, max(root, 0.0));
                }
                mv = mv * t;
            }
            let new_pos = project_floor(xi + mv, fl);
            res = length3(plain);
            out[i] = vec4<f32>(new_pos, 0.0);
            // SweepStats::record
            if not_finite3(new_pos) || not_finite(res) {
                bad = i;
                res = 0.0;
            } else {
                moved = length3(new_pos - xi);
            }
        }
    }
    wg_res_max[lid] = res;
    wg_res_sq[lid] = res * res;
    wg_move[lid] = moved;
    wg_bad[lid] = bad;
    for (var width = RELAX_WG / 2u; width > 0u; width = width / 2u) {
        workgroupBarrier();
        if lid < width {
            wg_res_max[lid] = max(wg_res_max[lid], wg_res_max[lid + width]);
            wg_res_sq[lid] = wg_res_sq[lid] + wg_res_sq[lid + width];
            wg_move[lid] = max(wg_move[lid], wg_move[lid + width]);
            wg_bad[lid] = min(wg_bad[lid], wg_bad[lid + width]);
        }
    }
    if lid == 0u {
        reduce.partials[wid.x] = SweepRecord(wg_res_max[0], wg_res_sq[0], wg_move[0], wg_bad[0]);
    }
}
