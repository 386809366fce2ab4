//! Muscles: sets of fibers, each a muscle point pulled towards its bone point, with heads on skin points.
//!
//! A fiber's pull is `activation x max_force x weight`, directed from the muscle point to its anchor; the
//! muscle point hands it to the skin through the arcs that join it to its heads (force reflection).

use glam::Vec3;

/// How a muscle's fibers pull.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MuscleKind {
    /// Each fiber pulls its muscle point straight towards its anchor (a bone point): zygomaticus, frontalis.
    Linear,
    /// A ring: each fiber pulls its muscle point towards the ring's centre (the fiber's anchor), within
    /// the ring's plane (the component along `normal` is removed), so the ring tightens without being
    /// pulled into the face: orbicularis oris and oculi.
    Sphincter {
        /// Normal of the ring's plane (need not be unit length; it is normalised when built).
        normal: Vec3,
    },
}

/// One fiber of a muscle.
#[derive(Debug, Clone, PartialEq)]
pub struct Fiber {
    /// The muscle point the fiber pulls. A muscle point serves one fiber.
    pub muscle_point: u32,
    /// The point it pulls towards: the bone point of a linear fiber, the ring centre of a sphincter.
    pub anchor: u32,
    /// Skin points joined to the muscle point by arcs (the fiber's insertion).
    pub heads: Vec<u32>,
    /// The share of the muscle's `max_force` this fiber pulls with, in [0, 1]: 1 for a muscle whose
    /// fibers pull alike; less where one part of a muscle is weaker than another (the upper fibers
    /// of the orbicularis oculi's orbital part, a frontalis's galea end).
    pub weight: f32,
}

/// A muscle of the net: named, with fibers, a peak force and (in the solver) an activation in [0, 1].
#[derive(Debug, Clone, PartialEq)]
pub struct Muscle {
    /// Name, for messages and for the layer above (e.g. "zygomaticus_major.left").
    pub name: String,
    /// How its fibers pull.
    pub kind: MuscleKind,
    /// Peak pull of each fiber at activation 1, in force units.
    pub max_force: f32,
    /// The fibers.
    pub fibers: Vec<Fiber>,
}

/// The spring constant of one fiber's pull at muscle point `m`: how fast the pull turns (across it,
/// `force / len`) or fades (within `taper_cm` of the anchor, `force / taper_cm`) as the point moves.
/// It joins the point's spring sum, so the point's move `dl = df / k` never overshoots the pull: a
/// fiber that pulls hard towards a near anchor would otherwise swing its muscle point to and fro.
#[inline]
pub fn fiber_stiffness(m: Vec3, a: Vec3, force: f32, taper_cm: f32, plane_normal: Vec3) -> f32 {
    let mut d = a - m;
    d -= plane_normal * d.dot(plane_normal);
    let len = d.length();
    if len <= 0.0 || force == 0.0 {
        return 0.0;
    }
    force.abs() / len.max(taper_cm)
}

/// Pull of one fiber on its muscle point at position `m` towards anchor `a`.
///
/// The magnitude is `force` except within `taper_cm` of the anchor, where it falls linearly to zero,
/// so a muscle point that reaches its anchor stays there instead of flipping direction.
#[inline]
pub fn fiber_pull(m: Vec3, a: Vec3, force: f32, taper_cm: f32, plane_normal: Vec3) -> Vec3 {
    let mut d = a - m;
    d -= plane_normal * d.dot(plane_normal);
    let len = d.length();
    if len <= 0.0 || force == 0.0 {
        return Vec3::ZERO;
    }
    d * (force / len.max(taper_cm))
}
