// records.wgsl: the plain-data records every stage reads, mirrored by name from `solver/gpu/records.rs`
// (and `SpringLaw`, `FloorRecord` of the CPU path). Prefixed to each stage's source before it is compiled.

// One sweep's parameters: the Chebyshev weight and the controller's switches, written by the CPU.
struct Params {
    point_count: u32,
    slice_count: u32,
    forced_count: u32,
    partial_count: u32,
    gamma: f32,
    omega: f32,
    tol_cm: f32,
    mean_rest_len: f32,
    slot: u32,
    accelerating: u32,
    first_sweep: u32,
    _pad: u32,
}

// A spring law (spring.rs): k0, limit stretch, compression factor, shape stiffness.
struct SpringLaw {
    stiffness: f32,
    limit_stretch: f32,
    compression: f32,
    shape: f32,
}

// The bone floor of a point (net.rs); anchor == NO_FLOOR: none.
struct FloorRecord {
    normal: vec3<f32>,
    anchor: u32,
}

// One slot of the sliced-CSR rows: the arc's other end, its law and rest length (cm).
struct SlotRecord {
    neighbour: u32,
    law: u32,
    rest_len: f32,
}

// A point with an external force: its fibers' pulls (fibers[first .. first + count]) plus an applied force.
struct ForcedRecord {
    point: u32,
    first_fiber: u32,
    fiber_count: u32,
    _pad: u32,
    applied: vec4<f32>,
}

// One fiber with a non-zero pull: its muscle point, anchor, force, taper (cm) and sphincter plane normal.
struct FiberRecord {
    muscle_point: u32,
    anchor: u32,
    force: f32,
    taper_cm: f32,
    plane_normal: vec4<f32>,
}

// The reductions of one sweep (or of one workgroup of it): SweepStats of the CPU path.
struct SweepRecord {
    residual_max: f32,
    residual_sq: f32,
    move_max: f32,
    non_finite: u32,
}

// The controller's state across the sweeps of a batch; `halted` stops the batch's remaining sweeps.
struct Control {
    halted: u32,
    halt_slot: u32,
    reason: u32,
    bad_force: atomic<u32>,
    first_residual: f32,
    last_residual: f32,
    best: f32,
    since_best: u32,
}

// MAX_BATCH, MAX_LAWS, NONE, NO_FLOOR, FIXED_BIT, LIMIT_GUARD, LIMIT_CREEP, SLICE, the workgroup sizes, the
// schedule's thresholds and the halt reasons are generated from their Rust twins
// (records::wgsl_constants) and prefixed to every stage: never typed here.
const BIG: f32 = 1.0e38;

struct Reduce {
    control: Control,
    stats: array<SweepRecord, MAX_BATCH>,
    partials: array<SweepRecord>,
}

struct Laws {
    laws: array<SpringLaw, MAX_LAWS>,
}

// Whether a value is NaN or infinite, by its bits (WGSL lets compilers assume floats are finite).
fn not_finite(v: f32) -> bool {
    return (bitcast<u32>(v) & 0x7f800000u) == 0x7f800000u;
}

fn not_finite3(v: vec3<f32>) -> bool {
    return not_finite(v.x) || not_finite(v.y) || not_finite(v.z);
}

// Dot and length written out in the CPU path's order of terms (glam's scalar Vec3).
fn dot3(a: vec3<f32>, b: vec3<f32>) -> f32 {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

fn length3(a: vec3<f32>) -> f32 {
    return sqrt(dot3(a, a));
}
