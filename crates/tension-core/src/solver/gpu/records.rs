//! The plain-data records of the GPU path, `#[repr(C)]` + bytemuck, mirrored by name in
//! `shaders/records.wgsl` (as are [`crate::SpringLaw`] and [`crate::FloorRecord`] of the CPU path),
//! and the constants both sides use, written into WGSL by [`wgsl_constants`].
// Without the `gpu` feature only the force records are used (by `solver/forces.rs`).
#![cfg_attr(not(feature = "gpu"), allow(dead_code))]

use bytemuck::{Pod, Zeroable};

/// Sweeps one batch may hold (the size of [`ReduceHeader::stats`]).
pub(crate) const MAX_BATCH: usize = 64;
/// Spring laws a net may have on the GPU path (they live in one uniform block).
pub(crate) const MAX_LAWS: usize = 1024;
/// "None" for point indices (no non-finite point, no bad force).
pub(crate) const NONE: u32 = u32::MAX;
/// Marks a bone (fixed) point in the degree word of `rows`.
pub(crate) const FIXED_BIT: u32 = 0x8000_0000;
/// Threads of a relax workgroup, and so points per partial reduction record.
pub(crate) const RELAX_WG: u32 = 256;
/// Threads of the reduce workgroup (one workgroup folds a sweep's partial records).
pub(crate) const REDUCE_WG: u32 = 256;
/// Threads of a forces workgroup.
pub(crate) const FORCES_WG: u32 = 64;
/// Bytes between the per-sweep [`Params`] records of a batch (the largest uniform offset alignment).
pub(crate) const PARAMS_STRIDE: u64 = 256;

/// Why the GPU controller halted a batch (`Control::reason`).
pub(crate) mod reason {
    /// The residual fell below tolerance.
    pub(crate) const CONVERGED: u32 = 1;
    /// A new position or residual was NaN or infinite.
    pub(crate) const NON_FINITE_POSITION: u32 = 2;
    /// An external force was NaN or infinite.
    pub(crate) const NON_FINITE_FORCE: u32 = 3;
    /// The residual grew 10^4-fold past the mean arc length.
    pub(crate) const DIVERGED: u32 = 4;
    /// The Chebyshev schedule changes (restart, stall, or acceleration back on).
    pub(crate) const SCHEDULE: u32 = 5;
}

/// One sweep's parameters (WGSL `Params`), one per sweep of a batch at [`PARAMS_STRIDE`].
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub(crate) struct Params {
    /// Points of the net.
    pub(crate) point_count: u32,
    /// Slices of [`crate::SLICE`] points.
    pub(crate) slice_count: u32,
    /// Records in the forced-points buffer.
    pub(crate) forced_count: u32,
    /// Relax workgroups, so partial records to fold.
    pub(crate) partial_count: u32,
    /// Damping of each move.
    pub(crate) gamma: f32,
    /// Chebyshev weight of this sweep (1: none).
    pub(crate) omega: f32,
    /// Convergence tolerance, cm (negative: never converged, as in a single sweep).
    pub(crate) tol_cm: f32,
    /// Mean arc rest length, cm (the divergence scale).
    pub(crate) mean_rest_len: f32,
    /// This sweep's index within its batch.
    pub(crate) slot: u32,
    /// 1 when this sweep is accelerated (a residual jump then restarts the schedule).
    pub(crate) accelerating: u32,
    /// 1 for the first sweep of a solve (its residual is the divergence reference).
    pub(crate) first_sweep: u32,
    /// Padding.
    pub(crate) _pad: u32,
}

/// One slot of the sliced-CSR rows (WGSL `SlotRecord`): built from `neighbours`, `slot_law`, `slot_rest_len`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub(crate) struct SlotRecord {
    /// The arc's other end (the point itself on padding).
    pub(crate) neighbour: u32,
    /// Spring-law index (0, the null law, on padding).
    pub(crate) law: u32,
    /// Rest length, cm.
    pub(crate) rest_len: f32,
}

/// A point with an external force (WGSL `ForcedRecord`).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub(crate) struct ForcedRecord {
    /// The point.
    pub(crate) point: u32,
    /// First of its fibers in the fiber buffer.
    pub(crate) first_fiber: u32,
    /// How many fibers pull it.
    pub(crate) fiber_count: u32,
    /// Padding.
    pub(crate) _pad: u32,
    /// Applied force, added after the fibers' pulls.
    pub(crate) applied: [f32; 4],
}

/// A fiber with a non-zero pull (WGSL `FiberRecord`): the inputs of [`crate::muscle::fiber_pull`].
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub(crate) struct FiberRecord {
    /// The muscle point it pulls.
    pub(crate) muscle_point: u32,
    /// The point it pulls towards.
    pub(crate) anchor: u32,
    /// Activation x max force.
    pub(crate) force: f32,
    /// Distance from the anchor within which the pull tapers, cm.
    pub(crate) taper_cm: f32,
    /// Sphincter plane normal (zero for a linear muscle).
    pub(crate) plane_normal: [f32; 4],
}

/// The reductions of one sweep (WGSL `SweepRecord`); [`crate::SweepStats`] with an f32 sum.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub(crate) struct SweepRecord {
    /// Largest residual move, cm.
    pub(crate) residual_max: f32,
    /// Sum of squared residual moves, cm^2.
    pub(crate) residual_sq: f32,
    /// Largest actual move, cm.
    pub(crate) move_max: f32,
    /// First non-finite point, or [`NONE`].
    pub(crate) non_finite: u32,
}

/// The controller's state across a batch (WGSL `Control`).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub(crate) struct Control {
    /// Non-zero once the batch has halted.
    pub(crate) halted: u32,
    /// The slot of the sweep that halted it.
    pub(crate) halt_slot: u32,
    /// Why (see [`reason`]).
    pub(crate) reason: u32,
    /// First point with a non-finite external force, or [`NONE`].
    pub(crate) bad_force: u32,
    /// Residual of the solve's first sweep, cm (at least the smallest normal f32).
    pub(crate) first_residual: f32,
    /// Residual of the previous sweep, cm.
    pub(crate) last_residual: f32,
    /// Best residual so far, cm.
    pub(crate) best: f32,
    /// Sweeps since the best residual improved by 1%.
    pub(crate) since_best: u32,
}

/// The fixed head of the WGSL `Reduce` buffer: the controller and one record per sweep of a batch;
/// the relax workgroups' partial records follow it.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub(crate) struct ReduceHeader {
    /// The controller.
    pub(crate) control: Control,
    /// One record per sweep of the batch.
    pub(crate) stats: [SweepRecord; MAX_BATCH],
}

/// The WGSL sources of the GPU path, as `(name, source)`: each stage is compiled with the
/// generated constants and the shared records prefixed, as [`stage_source`] builds it.
pub(crate) const SHADERS: [(&str, &str); 3] = [
    ("forces.wgsl", include_str!("shaders/forces.wgsl")),
    ("relax.wgsl", include_str!("shaders/relax.wgsl")),
    ("reduce.wgsl", include_str!("shaders/reduce.wgsl")),
];

/// The shared records every stage is prefixed with.
pub(crate) const RECORDS_WGSL: &str = include_str!("shaders/records.wgsl");

/// The constants the shaders share with Rust, as WGSL `const` declarations generated from the Rust
/// ones: the layout limits, the sliced-row width, the workgroup sizes, the schedule's thresholds and
/// the halt reasons. So a change on the Rust side reaches the shaders, and nothing is typed twice.
pub(crate) fn wgsl_constants() -> String {
    use crate::solver::schedule::{DIVERGED_GROWTH, IMPROVEMENT, RESTART_GROWTH, STALL_SWEEPS};
    let u32s: [(&str, u32); 15] = [
        ("MAX_BATCH", MAX_BATCH as u32),
        ("MAX_LAWS", MAX_LAWS as u32),
        ("NONE", NONE),
        ("NO_FLOOR", crate::net::NO_FLOOR),
        ("FIXED_BIT", FIXED_BIT),
        ("SLICE", crate::net::SLICE as u32),
        ("RELAX_WG", RELAX_WG),
        ("FORCES_WG", FORCES_WG),
        ("REDUCE_WG", REDUCE_WG),
        ("STALL_SWEEPS", STALL_SWEEPS),
        ("CONVERGED", reason::CONVERGED),
        ("NON_FINITE_POSITION", reason::NON_FINITE_POSITION),
        ("NON_FINITE_FORCE", reason::NON_FINITE_FORCE),
        ("DIVERGED", reason::DIVERGED),
        ("SCHEDULE", reason::SCHEDULE),
    ];
    let f32s: [(&str, f32); 5] = [
        ("LIMIT_GUARD", crate::spring::LIMIT_GUARD),
        ("LIMIT_CREEP", crate::solver::reference::LIMIT_CREEP),
        ("IMPROVEMENT", IMPROVEMENT),
        ("RESTART_GROWTH", RESTART_GROWTH),
        ("DIVERGED_GROWTH", DIVERGED_GROWTH),
    ];
    let mut out = String::from("// Generated from the Rust constants (records::wgsl_constants).\n");
    for (name, v) in u32s {
        out.push_str(&format!("const {name}: u32 = {v}u;\n"));
    }
    for (name, v) in f32s {
        // `{:?}` prints the shortest decimal that reads back as the same f32, always with a point.
        out.push_str(&format!("const {name}: f32 = {v:?};\n"));
    }
    out
}

/// The full source of one stage: the generated constants, the shared records, then the stage.
pub(crate) fn stage_source(stage: &str) -> String {
    format!("{}\n{RECORDS_WGSL}\n{stage}", wgsl_constants())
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

    /// Asserts that WGSL struct `$name` has the members of Rust `$ty`, in this order, at the same
    /// byte offsets, and the same size.
    macro_rules! same_layout {
        ($m:expr, $layouter:expr, $name:literal, $ty:ty, [$($field:ident),+ $(,)?]) => {{
            let (h, t) = $m
                .types
                .iter()
                .find(|(_, t)| t.name.as_deref() == Some($name))
                .unwrap_or_else(|| panic!("no WGSL struct {}", $name));
            let naga::TypeInner::Struct { members, .. } = &t.inner else {
                panic!("{} is not a struct", $name)
            };
            let want: Vec<(&str, usize)> = vec![$((stringify!($field), std::mem::offset_of!($ty, $field))),+];
            let got: Vec<(&str, usize)> = members
                .iter()
                .map(|m| (m.name.as_deref().unwrap_or("?"), m.offset as usize))
                .collect();
            assert_eq!(got, want, "WGSL {} members and offsets against Rust {}", $name, stringify!($ty));
            assert_eq!($layouter[h].size as usize, std::mem::size_of::<$ty>(), "size of {}", $name);
        }};
    }

    #[test]
    fn wgsl_records_have_the_rust_members_offsets_and_sizes() {
        let m = module("relax.wgsl", SHADERS[1].1);
        let mut layouter = naga::proc::Layouter::default();
        layouter.update(m.to_ctx()).unwrap();
        same_layout!(
            m,
            layouter,
            "Params",
            Params,
            [
                point_count,
                slice_count,
                forced_count,
                partial_count,
                gamma,
                omega,
                tol_cm,
                mean_rest_len,
                slot,
                accelerating,
                first_sweep,
                _pad,
            ]
        );
        same_layout!(
            m,
            layouter,
            "SpringLaw",
            SpringLaw,
            [stiffness, limit_stretch, compression, shape]
        );
        same_layout!(m, layouter, "FloorRecord", FloorRecord, [normal, anchor]);
        same_layout!(m, layouter, "SlotRecord", SlotRecord, [neighbour, law, rest_len]);
        same_layout!(
            m,
            layouter,
            "ForcedRecord",
            ForcedRecord,
            [point, first_fiber, fiber_count, _pad, applied]
        );
        same_layout!(
            m,
            layouter,
            "FiberRecord",
            FiberRecord,
            [muscle_point, anchor, force, taper_cm, plane_normal]
        );
        same_layout!(
            m,
            layouter,
            "SweepRecord",
            SweepRecord,
            [residual_max, residual_sq, move_max, non_finite]
        );
        same_layout!(
            m,
            layouter,
            "Control",
            Control,
            [
                halted,
                halt_slot,
                reason,
                bad_force,
                first_residual,
                last_residual,
                best,
                since_best,
            ]
        );
        let size = |name: &str| {
            let (h, _) = m.types.iter().find(|(_, t)| t.name.as_deref() == Some(name)).unwrap();
            layouter[h].size as usize
        };
        assert_eq!(size("Laws"), MAX_LAWS * std::mem::size_of::<SpringLaw>());
        assert!(std::mem::size_of::<Params>() as u64 <= PARAMS_STRIDE);
        // The stats array sits right after the controller, with MAX_BATCH records; partials follow.
        let (_, t) = m
            .types
            .iter()
            .find(|(_, t)| t.name.as_deref() == Some("Reduce"))
            .unwrap();
        let naga::TypeInner::Struct { members, .. } = &t.inner else {
            panic!("Reduce is not a struct")
        };
        assert_eq!(members[1].offset as usize, std::mem::offset_of!(ReduceHeader, stats));
        assert_eq!(members[2].offset as usize, std::mem::size_of::<ReduceHeader>());
    }

    #[test]
    fn every_stage_runs_the_workgroup_size_the_dispatch_assumes() {
        for ((name, stage), want) in SHADERS.into_iter().zip([FORCES_WG, RELAX_WG, REDUCE_WG]) {
            let m = module(name, stage);
            let main = m.entry_points.iter().find(|e| e.name == "main").unwrap();
            assert_eq!(main.workgroup_size, [want, 1, 1], "{name}");
        }
    }

    #[test]
    fn the_generated_constants_read_back_as_the_rust_values() {
        let m = module("reduce.wgsl", SHADERS[2].1);
        let value = |name: &str| {
            let (_, c) = m
                .constants
                .iter()
                .find(|(_, c)| c.name.as_deref() == Some(name))
                .unwrap_or_else(|| panic!("no WGSL const {name}"));
            match m.global_expressions[c.init] {
                naga::Expression::Literal(naga::Literal::U32(v)) => v as f64,
                naga::Expression::Literal(naga::Literal::F32(v)) => v as f64,
                ref e => panic!("{name} = {e:?}"),
            }
        };
        use crate::solver::schedule::{DIVERGED_GROWTH, IMPROVEMENT, RESTART_GROWTH, STALL_SWEEPS};
        assert_eq!(value("STALL_SWEEPS"), STALL_SWEEPS as f64);
        assert_eq!(value("IMPROVEMENT") as f32, IMPROVEMENT);
        assert_eq!(value("RESTART_GROWTH") as f32, RESTART_GROWTH);
        assert_eq!(value("DIVERGED_GROWTH") as f32, DIVERGED_GROWTH);
        assert_eq!(value("LIMIT_GUARD") as f32, crate::spring::LIMIT_GUARD);
        assert_eq!(value("LIMIT_CREEP") as f32, crate::solver::reference::LIMIT_CREEP);
        assert_eq!(value("SLICE"), crate::net::SLICE as f64);
        assert_eq!(value("NONE"), NONE as f64);
        assert_eq!(value("SCHEDULE"), reason::SCHEDULE as f64);
    }
}
