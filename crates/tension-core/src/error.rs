//! Typed errors of the tension net: what went wrong and where (which point, arc, muscle or sweep).

use thiserror::Error;

/// An error while building a [`crate::TensionNet`] or changing its inputs.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum NetError {
    /// A point index that the net does not have.
    #[error("{what}: point {index} does not exist (the net has {count} points)")]
    PointOutOfRange {
        /// What referred to the point (an arc, a fiber, a rigid body, ...).
        what: &'static str,
        /// The offending index.
        index: u32,
        /// How many points the net has.
        count: usize,
    },
    /// A coordinate, force or parameter that is NaN or infinite.
    #[error("{what} {index} is not finite ({value})")]
    NotFinite {
        /// Which quantity (e.g. "position of point", "external force on point").
        what: &'static str,
        /// The index of the point, arc or muscle it belongs to.
        index: usize,
        /// The offending value.
        value: f32,
    },
    /// An arc that joins a point to itself or has no length.
    #[error("arc {index} ({a} - {b}) is degenerate: {why}")]
    DegenerateArc {
        /// Arc index, in the order arcs were added.
        index: usize,
        /// First end.
        a: u32,
        /// Second end.
        b: u32,
        /// Why it is rejected.
        why: &'static str,
    },
    /// A spring law with parameters outside their valid range.
    #[error("spring law {index}: {why}")]
    InvalidSpringLaw {
        /// Law index.
        index: usize,
        /// What is wrong.
        why: &'static str,
    },
    /// A law that cannot follow a muscle's activation ([`crate::NetBuilder::tone_law`]).
    #[error("spring law {law} cannot follow an activation: {why}")]
    InvalidTone {
        /// Law index.
        law: usize,
        /// What is wrong.
        why: String,
    },
    /// A muscle or fiber that cannot work as given.
    #[error("muscle {muscle} ({name}): {why}")]
    InvalidMuscle {
        /// Muscle index.
        muscle: usize,
        /// Muscle name.
        name: String,
        /// What is wrong.
        why: String,
    },
    /// An activation that is NaN or outside [0, 1].
    #[error("activation of muscle {muscle} ({name}) must be in [0, 1], got {value}")]
    ActivationOutOfRange {
        /// Muscle index.
        muscle: usize,
        /// Muscle name.
        name: String,
        /// The offending value.
        value: f32,
    },
    /// A list that must have one entry per point, muscle or fiber has another length.
    #[error("{what}: {got} given for {expected}")]
    LengthMismatch {
        /// What the list holds (e.g. "activations, one per muscle").
        what: &'static str,
        /// Its length.
        got: usize,
        /// The length it must have.
        expected: usize,
    },
    /// A muscle or rigid-body id the net does not have.
    #[error("{what} {index} does not exist (the net has {count})")]
    UnknownId {
        /// "muscle" or "rigid body".
        what: &'static str,
        /// The offending id.
        index: usize,
        /// How many exist.
        count: usize,
    },
    /// A rigid body's glide that turns further than [`crate::MAX_GLIDE_TURN_RAD`].
    #[error("glide of rigid body {body} ({name}) turns {turn_rad} rad; at most {max_rad} rad")]
    GlideOutOfRange {
        /// Rigid body index.
        body: usize,
        /// Its name.
        name: String,
        /// The turn asked for, radians.
        turn_rad: f32,
        /// The largest turn allowed, radians.
        max_rad: f32,
    },
    /// A point that is constrained in two incompatible ways.
    #[error("point {index}: {why}")]
    InvalidPoint {
        /// Point index.
        index: u32,
        /// What is wrong.
        why: &'static str,
    },
}

/// An error while solving: the state could not be advanced to a valid frame.
///
/// On any of these the solver keeps the last valid positions: no NaN is ever handed out as positions.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SolveError {
    /// A non-finite value appeared during a sweep (a force or position became NaN or infinite).
    #[error("sweep {sweep}: the {what} of point {point} became non-finite")]
    NonFinite {
        /// Sweep number within this solve (0-based).
        sweep: u32,
        /// First point where it was seen.
        point: u32,
        /// "force" or "position".
        what: &'static str,
    },
    /// The moves grew instead of shrinking: the iteration is diverging.
    #[error("sweep {sweep}: diverging (largest move {largest_move_cm} cm, {growth}x the first sweep's)")]
    Diverged {
        /// Sweep number within this solve.
        sweep: u32,
        /// The largest move of that sweep, in cm.
        largest_move_cm: f32,
        /// Its ratio to the first sweep's largest move.
        growth: f32,
    },
    /// An input was rejected before solving.
    #[error(transparent)]
    Input(#[from] NetError),
    /// The GPU backend could not run (no adapter, a device error, a net too large for it).
    #[error(transparent)]
    Gpu(#[from] GpuError),
}

/// An error of the GPU backend ([`crate::Backend::Gpu`]).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GpuError {
    /// No wgpu adapter, hardware or software (lavapipe), was found.
    #[error("no GPU adapter found (tried {tried})")]
    NoAdapter {
        /// What was tried and why each failed.
        tried: String,
    },
    /// The adapter refused a device.
    #[error("GPU adapter {adapter} refused a device: {reason}")]
    RequestDevice {
        /// The adapter's name.
        adapter: String,
        /// wgpu's message.
        reason: String,
    },
    /// tension-core was built without its `gpu` feature.
    #[error("tension-core was built without the `gpu` feature")]
    NotBuilt,
    /// The net has more spring laws than the GPU path holds.
    #[error("the net has {laws} spring laws; the GPU path holds at most {max}")]
    TooManyLaws {
        /// Laws of the net (with the null law).
        laws: usize,
        /// The most the GPU path holds.
        max: usize,
    },
    /// A buffer of the net exceeds the device's limits.
    #[error("the net's {what} need {bytes} bytes; the device binds at most {limit}")]
    BufferTooLarge {
        /// Which buffer.
        what: &'static str,
        /// Its size.
        bytes: u64,
        /// The device's limit.
        limit: u64,
    },
    /// wgpu reported an error (validation, out of memory, a lost device, a failed readback).
    #[error("GPU device error: {reason}")]
    Device {
        /// wgpu's message.
        reason: String,
    },
}
