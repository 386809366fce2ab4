//! The plain-data records of the GPU path, `#[repr(C)]` + bytemuck, mirrored by name in
//! `solver/records.wgsl` (as are [`crate::SpringLaw`] and [`crate::FloorRecord`] of the CPU path).

use bytemuck::{Pod, Zeroable};

/// Sweeps one batch may hold (the size of [`ReduceHeader::stats`]).
pub const MAX_BATCH: usize = 64;
/// Spring laws a net may have on the GPU path (they live in one uniform block).
pub const MAX_LAWS: usize = 1024;
/// "None" for point indices (no non-finite point, no bad force).
pub const NONE: u32 = u32::MAX;
/// Marks a bone (fixed) point in the degree word of `rows`.
pub const FIXED_BIT: u32 = 0x8000_0000;
/// Threads of a relax workgroup, and so points per partial reduction record.
pub const RELAX_WG: u32 = 256;
/// Threads of a forces workgroup.
pub const FORCES_WG: u32 = 64;
/// Bytes between the per-sweep [`Params`] records of a batch (the largest uniform offset alignment).
pub const PARAMS_STRIDE: u64 = 256;

/// Why the GPU controller halted a batch (`Control::reason`).
pub mod reason {
    /// The residual fell below tolerance.
    pub const CONVERGED: u32 = 1;
    /// A new position or residual was NaN or infinite.
    pub const NON_FINITE_POSITION: u32 = 2;
    /// An external force was NaN or infinite.
    pub const NON_FINITE_FORCE: u32 = 3;
    /// The residual grew 10^4-fold past the mean arc length.
    pub const DIVERGED: u32 = 4;
    /// The Chebyshev schedule changes (restart, stall, or acceleration back on).
    pub const SCHEDULE: u32 = 5;
}

/// One sweep's parameters (WGSL `Params`), one per sweep of a batch at [`PARAMS_STRIDE`].
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct Params {
    /// Points of the net.
    pub point_count: u32,
    /// Slices of [`crate::SLICE`] points.
    pub slice_count: u32,
    /// Records in the forced-points buffer.
    pub forced_count: u32,
    /// Relax workgroups, so partial records to fold.
    pub partial_count: u32,
    /// Damping of each move.
    pub gamma: f32,
    /// Chebyshev weight of this sweep (1: none).
    pub omega: f32,
    /// Convergence tolerance, cm (negative: never converged, as in a single sweep).
    pub tol_cm: f32,
    /// Mean arc rest length, cm (the divergence scale).
    pub mean_rest_len: f32,
    /// This sweep's index within its batch.
    pub slot: u32,
    /// 1 when this sweep is accelerated (a residual jump then restarts the schedule).
    pub accelerating: u32,
    /// 1 for the first sweep of a solve (its residual is the divergence reference).
    pub first_sweep: u32,
    /// Padding.
    pub _pad: u32,
}

/// One slot of the sliced-CSR rows (WGSL `SlotRecord`): built from `neighbours`, `slot_law`, `slot_rest_len`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct SlotRecord {
    /// The arc's other end (the point itself on padding).
    pub neighbour: u32,
    /// Spring-law index (0, the null law, on padding).
    pub law: u32,
    /// Rest length, cm.
    pub rest_len: f32,
}

/// A point with an external force (WGSL `ForcedRecord`).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct ForcedRecord {
    /// The point.
    pub point: u32,
    /// First of its fibers in the fiber buffer.
    pub first_fiber: u32,
    /// How many fibers pull it.
    pub fiber_count: u32,
    /// Padding.
    pub _pad: u32,
    /// Applied force, added after the fibers' pulls.
    pub applied: [f32; 4],
}

/// A fiber with a non-zero pull (WGSL `FiberRecord`): the inputs of [`crate::muscle::fiber_pull`].
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct FiberRecord {
    /// The muscle point it pulls.
    pub muscle_point: u32,
    /// The point it pulls towards.
    pub anchor: u32,
    /// Activation x max force.
    pub force: f32,
    /// Distance from the anchor within which the pull tapers, cm.
    pub taper_cm: f32,
    /// Sphincter plane normal (zero for a linear muscle).
    pub plane_normal: [f32; 4],
}

/// The reductions of one sweep (WGSL `SweepRecord`); [`crate::SweepStats`] with an f32 sum.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct SweepRecord {
    /// Largest residual move, cm.
    pub residual_max: f32,
    /// Sum of squared residual moves, cm^2.
    pub residual_sq: f32,
    /// Largest actual move, cm.
    pub move_max: f32,
    /// First non-finite point, or [`NONE`].
    pub non_finite: u32,
}

/// The controller's state across a batch (WGSL `Control`).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct Control {
    /// Non-zero once the batch has halted.
    pub halted: u32,
    /// The slot of the sweep that halted it.
    pub halt_slot: u32,
    /// Why (see [`reason`]).
    pub reason: u32,
    /// First point with a non-finite external force, or [`NONE`].
    pub bad_force: u32,
    /// Residual of the solve's first sweep, cm (at least the smallest normal f32).
    pub first_residual: f32,
    /// Residual of the previous sweep, cm.
    pub last_residual: f32,
    /// Best residual so far, cm.
    pub best: f32,
    /// Sweeps since the best residual improved by 1%.
    pub since_best: u32,
}

/// The fixed head of the WGSL `Reduce` buffer: the controller and one record per sweep of a batch;
/// the relax workgroups' partial records follow it.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct ReduceHeader {
    /// The controller.
    pub control: Control,
    /// One record per sweep of the batch.
    pub stats: [SweepRecord; MAX_BATCH],
}

/// The WGSL sources of the GPU path, as `(name, source)`: each stage is compiled with the shared
/// records prefixed, as [`stage_source`] builds it.
pub const SHADERS: [(&str, &str); 3] = [
    ("forces.wgsl", include_str!("../forces.wgsl")),
    ("relax.wgsl", include_str!("../relax.wgsl")),
    ("reduce.wgsl", include_str!("../reduce.wgsl")),
];

/// The shared records every stage is prefixed with.
pub const RECORDS_WGSL: &str = include_str!("../records.wgsl");

/// The full source of one stage: the shared records, then the stage.
pub fn stage_source(stage: &str) -> String {
    format!("{RECORDS_WGSL}\n{stage}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::net::FloorRecord;
    use crate::spring::SpringLaw;

    fn module(name: &str, stage: &str) -> naga::Module {
        let src = stage_source(stage);
        naga::front::wgsl::parse_str(&src)
            .unwrap_or_else(|e| panic!("{name} does not parse:\n{}", e.emit_to_string(&src)))
    }

    #[test]
    fn every_shader_parses_and_validates() {
        for (name, stage) in SHADERS {
            let m = module(name, stage);
            naga::valid::Validator::new(
                naga::valid::ValidationFlags::all(),
                naga::valid::Capabilities::default(),
            )
            .validate(&m)
            .unwrap_or_else(|e| panic!("{name} does not validate: {e:?}"));
            assert!(
                m.entry_points
                    .iter()
                    .any(|e| e.name == "main" && e.stage == naga::ShaderStage::Compute),
                "{name} lacks a compute entry point `main`"
            );
        }
    }

    #[test]
    fn wgsl_records_have_the_rust_layout() {
        let m = module("relax.wgsl", SHADERS[1].1);
        let mut layouter = naga::proc::Layouter::default();
        layouter.update(m.to_ctx()).unwrap();
        let size = |name: &str| {
            let (h, _) = m
                .types
                .iter()
                .find(|(_, t)| t.name.as_deref() == Some(name))
                .unwrap_or_else(|| panic!("no WGSL struct {name}"));
            layouter[h].size as usize
        };
        use std::mem::size_of;
        assert_eq!(size("Params"), size_of::<Params>());
        assert_eq!(size("SpringLaw"), size_of::<SpringLaw>());
        assert_eq!(size("FloorRecord"), size_of::<FloorRecord>());
        assert_eq!(size("SlotRecord"), size_of::<SlotRecord>());
        assert_eq!(size("ForcedRecord"), size_of::<ForcedRecord>());
        assert_eq!(size("FiberRecord"), size_of::<FiberRecord>());
        assert_eq!(size("SweepRecord"), size_of::<SweepRecord>());
        assert_eq!(size("Control"), size_of::<Control>());
        assert_eq!(size("Laws"), MAX_LAWS * size_of::<SpringLaw>());
        assert!(size_of::<Params>() as u64 <= PARAMS_STRIDE);
        // The stats array sits right after the controller, with MAX_BATCH records.
        let (h, t) = m
            .types
            .iter()
            .find(|(_, t)| t.name.as_deref() == Some("Reduce"))
            .unwrap();
        let naga::TypeInner::Struct { members, .. } = &t.inner else {
            panic!("Reduce is not a struct")
        };
        assert_eq!(members[1].offset as usize, size_of::<Control>());
        assert_eq!(members[2].offset as usize, size_of::<ReduceHeader>());
        let _ = h;
    }
}
