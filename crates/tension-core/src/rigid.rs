//! Rigid bodies that carry bone points: a hinge (axis, pivot, angle), such as the jaw on its condyles.

use glam::{Quat, Vec3};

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
