//! Rigid bodies that carry bone points: a hinge (axis, pivot, angle), such as the jaw on its condyles,
//! and a glide on top of it (a translation and a small turn), such as the jaw's protrusion and side shift.

use glam::{Quat, Vec3};

/// The largest turn a [`Glide`] may hold, radians: a glide is a small motion beside the hinge's,
/// and its turn is ramped component by component, which stays close to a single-axis turn only
/// well below a half turn.
pub const MAX_GLIDE_TURN_RAD: f32 = std::f32::consts::FRAC_PI_2;

/// A revolute joint: its points turn about `axis` through `pivot` by `angle_rad` from their rest positions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hinge {
    /// A point on the axis, cm.
    pub pivot: Vec3,
    /// Axis direction (normalised when built); positive angles turn by the right-hand rule.
    pub axis: Vec3,
    /// Current angle from the rest pose, radians.
    pub angle_rad: f32,
}

impl Hinge {
    /// The rotation of this hinge at its current angle.
    pub fn rotation(&self) -> Quat {
        Quat::from_axis_angle(self.axis.normalize(), self.angle_rad)
    }

    /// Where a point at rest position `rest` is now.
    pub fn transform(&self, rest: Vec3) -> Vec3 {
        self.pivot + self.rotation() * (rest - self.pivot)
    }

    /// The rotation of this hinge at its current angle followed by `glide`'s turn.
    pub fn rotation_with(&self, glide: &Glide) -> Quat {
        glide.rotation() * self.rotation()
    }

    /// Where a point at rest position `rest` is with the hinge at its angle and then `glide`:
    /// `pivot + translation + R_glide R_hinge (rest - pivot)`.
    pub fn transform_with(&self, glide: &Glide, rest: Vec3) -> Vec3 {
        self.pivot + glide.translation_cm + self.rotation_with(glide) * (rest - self.pivot)
    }
}

/// A rigid body's motion on top of its hinge's turn: a turn about the hinge's pivot (a rotation
/// vector: axis times angle, radians, in the net's frame, so it does not turn with the hinge) and
/// then a translation, cm. For the jaw: protrusion is a translation forward; the side shift is a
/// small turn about a vertical axis through one condyle ([`Glide::turn_about`]).
///
/// Ramped in increments, the translation and the rotation vector go linearly from start to target.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Glide {
    /// The slide after the turns, cm.
    pub translation_cm: Vec3,
    /// The turn about the hinge's pivot after the hinge's own, as axis times angle, radians
    /// (at most [`MAX_GLIDE_TURN_RAD`] long).
    pub turn_rad: Vec3,
}

impl Glide {
    /// No glide: the body sits where its hinge puts it.
    pub const NONE: Glide = Glide {
        translation_cm: Vec3::ZERO,
        turn_rad: Vec3::ZERO,
    };

    /// A pure translation, cm.
    pub fn translation(translation_cm: Vec3) -> Glide {
        Glide {
            translation_cm,
            turn_rad: Vec3::ZERO,
        }
    }

    /// A turn by `angle_rad` about the line through `centre` along `axis`, written as a glide of
    /// a body whose hinge pivot is `pivot` (the turn about the pivot plus the translation that
    /// keeps `centre` in place).
    pub fn turn_about(pivot: Vec3, centre: Vec3, axis: Vec3, angle_rad: f32) -> Glide {
        let turn_rad = axis.normalize_or_zero() * angle_rad;
        let r = Quat::from_scaled_axis(turn_rad);
        let arm = centre - pivot;
        Glide {
            translation_cm: arm - r * arm,
            turn_rad,
        }
    }

    /// This glide's turn.
    pub fn rotation(&self) -> Quat {
        Quat::from_scaled_axis(self.turn_rad)
    }

    /// The glide a fraction `t` of the way from `self` to `to` (component by component).
    pub fn lerp(&self, to: &Glide, t: f32) -> Glide {
        Glide {
            translation_cm: self.translation_cm.lerp(to.translation_cm, t),
            turn_rad: self.turn_rad.lerp(to.turn_rad, t),
        }
    }

    /// Whether every component is finite.
    pub fn is_finite(&self) -> bool {
        self.translation_cm.is_finite() && self.turn_rad.is_finite()
    }
}

/// A rigid body: a named hinge and the bone points it carries.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidBody {
    /// Name, for messages ("jaw").
    pub name: String,
    /// The joint.
    pub hinge: Hinge,
    /// The bone points it carries.
    pub points: Vec<u32>,
}
