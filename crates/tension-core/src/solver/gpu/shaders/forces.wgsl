// forces.wgsl: the external force of every forced point, the twin of solver/forces.rs (sum_external_forces)
// (muscle::fiber_pull for each of its fibers, in muscle order, then the applied force). One thread a point.

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> x: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read_write> ext: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> forced: array<ForcedRecord>;
@group(0) @binding(4) var<storage, read> fibers: array<FiberRecord>;
@group(0) @binding(5) var<storage, read_write> reduce: Reduce;

fn fiber_pull(m: vec3<f32>, a: vec3<f32>, force: f32, taper_cm: f32, plane_normal: vec3<f32>) -> vec3<f32> {
    var d = a - m;
    d = d - plane_normal * dot3(d, plane_normal);
    let len = length3(d);
    if len <= 0.0 || force == 0.0 {
        return vec3<f32>(0.0);
    }
    return d * (force / max(len, taper_cm));
}

// muscle::fiber_stiffness: the pull's own spring constant, joined to the point's spring sum.
fn fiber_stiffness(m: vec3<f32>, a: vec3<f32>, force: f32, taper_cm: f32, plane_normal: vec3<f32>) -> f32 {
    var d = a - m;
    d = d - plane_normal * dot3(d, plane_normal);
    let len = length3(d);
    if len <= 0.0 || force == 0.0 {
        return 0.0;
    }
    return abs(force) / max(len, taper_cm);
}

@compute @workgroup_size(FORCES_WG)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let f = gid.x;
    if f >= params.forced_count || reduce.control.halted != 0u {
        return;
    }
    let rec = forced[f];
    var e = vec3<f32>(0.0);
    var k_ext = 0.0;
    for (var k = 0u; k < rec.fiber_count; k++) {
        let fib = fibers[rec.first_fiber + k];
        let pull = fiber_pull(x[fib.muscle_point].xyz, x[fib.anchor].xyz, fib.force, fib.taper_cm, fib.plane_normal.xyz);
        e = e + pull;
        k_ext = k_ext + fiber_stiffness(x[fib.muscle_point].xyz, x[fib.anchor].xyz, fib.force, fib.taper_cm, fib.plane_normal.xyz);
    }
    e = e + rec.applied.xyz;
    // The fourth component is the fibers' spring constant (solver::forces::sum_external_forces).
    ext[rec.point] = vec4<f32>(e, k_ext);
    if not_finite3(e) {
        atomicMin(&reduce.control.bad_force, rec.point);
    }
}
