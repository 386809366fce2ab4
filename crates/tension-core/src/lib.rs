//! # tension-core
//!
//! The tension net of Platt & Badler, "Animating Facial Expressions" (SIGGRAPH 1981), and the
//! force-reflection solver that moves it. Nothing here knows about faces: points, arcs, muscles,
//! constraints and the solver, by index.
//!
//! * A net is skin, muscle and bone points joined by arcs ([`NetBuilder`], [`TensionNet`]); each arc
//!   has a [`SpringLaw`] whose stiffness grows without bound near a limit stretch.
//! * A [`Muscle`] is a set of [`Fiber`]s: a muscle point pulled towards its bone point (or a ring
//!   centre, for sphincters), with heads on skin points.
//! * The [`Solver`] moves each free point by its unbalanced force over the sum of its spring
//!   constants, `dl = df / k`, sweep after sweep until equilibrium; bone points are fixed or carried
//!   by a [`Hinge`] (with a [`Glide`] on top: a slide and a small turn); flesh may not pass below its
//!   bone floor. Applied external forces (e.g. air pressure on a cheek) load free points.
//! * [`Increments`] applies a change of muscle status in `n` increments of `1/n`, each a frame.
//!
//! ```
//! use tension_core::*;
//! use glam::Vec3;
//! // A skin point held by a tissue arc to a bone point, pulled by a muscle.
//! let mut b = NetBuilder::new();
//! let law = b.add_law(SpringLaw::new(1.0, 1.5, 0.2)).unwrap();
//! let bone = b.add_point(Vec3::new(-1.0, 1.0, 0.0), PointKind::Bone).unwrap();
//! let skin = b.add_point(Vec3::new(0.0, 1.0, 0.0), PointKind::Skin).unwrap();
//! let origin = b.add_point(Vec3::new(2.0, 1.0, 0.0), PointKind::Bone).unwrap();
//! let mp = b.add_point(Vec3::new(1.0, 1.0, 0.0), PointKind::Muscle).unwrap();
//! b.add_arc(bone, skin, law).unwrap();
//! b.add_muscle(Muscle { name: "m".into(), kind: MuscleKind::Linear, max_force: 0.2,
//!     fibers: vec![Fiber { muscle_point: mp, anchor: origin, heads: vec![skin], weight: 1.0 }] }, law).unwrap();
//! let mut solver = Solver::new(b.build().unwrap(), SolverConfig::default());
//! solver.set_activation(0, 1.0).unwrap();
//! let report = solver.solve().unwrap();
//! assert!(report.converged, "{report:?}");
//! assert!(solver.position(skin).x > 0.05); // the skin moved towards the muscle's origin
//! ```

mod error;
mod increments;
mod muscle;
mod net;
mod rigid;
mod solver;
mod spring;
pub mod synthetic;

pub use error::{GpuError, NetError, SolveError};
pub use increments::{Increment, IncrementPolicy, Increments, StatusChange};
pub use muscle::{Fiber, Muscle, MuscleKind, fiber_pull, fiber_stiffness};
pub use net::{FloorRecord, LawId, NO_FLOOR, NetBuilder, PointKind, SLICE, TensionNet, TonedLaw};
pub use rigid::{Glide, Hinge, MAX_GLIDE_TURN_RAD, RigidBody};
#[cfg(feature = "gpu")]
pub use solver::gpu::{DEFAULT_SWEEPS_PER_READBACK, GpuSolver};
pub use solver::{
    Acceleration, Backend, BackendChoice, DEFAULT_ACCURACY, DEFAULT_COARSE_EVERY, ReflectionMode, SolveReport, Solver,
    SolverConfig, SweepStats, project_floor,
};
pub use spring::{ArcForce, LIMIT_GUARD, SpringLaw};
