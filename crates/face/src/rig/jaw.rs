//! The jaw's glide beside its hinge: AU 29 (jaw thrust) slides the mandible forward and a little
//! down the articular eminence, AU 30 (jaw sideways) turns it about a vertical axis through the
//! condyle on the side it moves to, as the net's [`Glide`] of the jaw body.
//!
//! In a lateral excursion the working condyle (on the side the jaw moves to) turns almost in place
//! and the other one slides forward and in (anatomy.md section 1, lateral pterygoid): a turn about
//! a vertical axis through the working condyle, which takes the incisors sideways and a little
//! forward. Magnitudes at E, scaled by the head ([`super::RigMap::scale`]):
//! [`JAW_THRUST_CM`] of protrusion, [`JAW_SIDEWAYS_CM`] of lateral travel at the incisors.

use glam::Vec3;
use tension_core::Glide;

use crate::JawHinge;

/// Forward slide of the mandible at AU 29E (ARKit `jawForward` = 1), cm at the reference scale:
/// maximal protrusion puts the lower incisors some 0.5-1 cm in front of the upper ones (an
/// estimate, anatomy.md's \[M\]: its section 4 gives the condyles' travel in opening, not this).
pub const JAW_THRUST_CM: f32 = 0.7;

/// Drop per unit of forward slide in a thrust: the condyles ride down the articular eminence,
/// 7 mm down over 21 mm forward in 3D tracking (anatomy.md section 4, Leader 2003).
pub const JAW_THRUST_DROP: f32 = 7.0 / 21.0;

/// Lateral travel of the lower incisors at AU 30E (ARKit `jawLeft` / `jawRight` = 1), cm at the
/// reference scale: a lateral excursion of about 1 cm at the incisors (an estimate, anatomy.md's
/// \[M\]).
pub const JAW_SIDEWAYS_CM: f32 = 0.8;

/// Where a face's jaw glides from: its condyles, the jaw body's hinge pivot and the incisors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JawGlide {
    /// The condyle centres, cm.
    pub condyles: JawHinge,
    /// The jaw body's hinge pivot (where the glide's turn is written about), cm.
    pub pivot: Vec3,
    /// The lower incisors (the stomion between L62 and L66 stands in), cm.
    pub incisors: Vec3,
    /// The head's scale (biocular width / 9.6 cm).
    pub scale: f32,
}

impl JawGlide {
    /// The glide for a jaw thrust in [0, 1] (AU 29) and a sideways shift in [-1, 1] (AU 30,
    /// positive towards the subject's left, as [`facs::RigidStatus::jaw_sideways`]).
    pub fn glide(&self, thrust: f32, sideways: f32) -> Glide {
        let mut glide = self.sideways(sideways);
        let forward = thrust * JAW_THRUST_CM * self.scale;
        glide.translation_cm += Vec3::new(0.0, -JAW_THRUST_DROP * forward, forward);
        glide
    }

    /// The turn about the working condyle that takes the incisors `sideways x JAW_SIDEWAYS_CM`
    /// (scaled) sideways.
    fn sideways(&self, sideways: f32) -> Glide {
        let left = sideways > 0.0;
        let condyle = if left { self.condyles.left } else { self.condyles.right };
        let want = sideways.abs() * JAW_SIDEWAYS_CM * self.scale;
        // The incisors seen from the working condyle in the horizontal plane, mirrored so that
        // the working side is +x: `a` across (negative, towards the midline), `b` forward. A turn
        // by t about +y takes them to `a cos t + b sin t` across; solve that for `a + want`.
        let arm = self.incisors - condyle;
        let (a, b) = (if left { arm.x } else { -arm.x }, arm.z);
        let r = (a * a + b * b).sqrt();
        // (A NaN status gives a NaN glide, which the solver's check turns into an error.)
        if want == 0.0 || r < 1.0e-3 {
            return Glide::NONE;
        }
        let t = b.atan2(a) - ((a + want) / r).clamp(-1.0, 1.0).acos();
        // Mirroring x turns the sense of a turn about y.
        let angle = if left { t } else { -t };
        Glide::turn_about(self.pivot, condyle, Vec3::Y, angle)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn jaw() -> JawGlide {
        JawGlide {
            condyles: JawHinge {
                right: Vec3::new(-5.0, 0.0, -1.0),
                left: Vec3::new(5.0, 0.0, -1.0),
            },
            pivot: Vec3::new(0.0, -3.24, -1.0),
            incisors: Vec3::new(0.0, -4.0, 8.0),
            scale: 1.0,
        }
    }

    fn moved(g: &Glide, pivot: Vec3, p: Vec3) -> Vec3 {
        pivot + g.translation_cm + g.rotation() * (p - pivot)
    }

    #[test]
    fn sideways_turns_about_the_working_condyle_and_moves_the_incisors_by_the_excursion() {
        let j = jaw();
        for (s, condyle, other) in [
            (1.0f32, j.condyles.left, j.condyles.right),
            (-1.0, j.condyles.right, j.condyles.left),
        ] {
            let g = j.glide(0.0, s);
            let inc = moved(&g, j.pivot, j.incisors) - j.incisors;
            assert!((inc.x - s * JAW_SIDEWAYS_CM).abs() < 1.0e-4, "{s}: incisors {inc}");
            assert!(inc.z > 0.0, "the incisors come a little forward: {inc}");
            assert!(
                (moved(&g, j.pivot, condyle) - condyle).length() < 1.0e-4,
                "the working condyle stays"
            );
            let swing = moved(&g, j.pivot, other) - other;
            assert!(
                swing.z > 0.5 * JAW_SIDEWAYS_CM,
                "the other condyle slides forward: {swing}"
            );
        }
        let (l, r) = (j.glide(0.0, 0.6), j.glide(0.0, -0.6));
        let (dl, dr) = (
            moved(&l, j.pivot, j.incisors) - j.incisors,
            moved(&r, j.pivot, j.incisors) - j.incisors,
        );
        assert!(
            (dl.x + dr.x).abs() < 1.0e-4 && (dl.z - dr.z).abs() < 1.0e-4,
            "{dl} vs {dr}"
        );
    }

    #[test]
    fn thrust_slides_forward_and_down_the_eminence_without_turning() {
        let g = jaw().glide(1.0, 0.0);
        assert_eq!(g.turn_rad, Vec3::ZERO);
        assert!((g.translation_cm.z - JAW_THRUST_CM).abs() < 1.0e-6);
        assert!((g.translation_cm.y + JAW_THRUST_DROP * JAW_THRUST_CM).abs() < 1.0e-6);
        assert_eq!(jaw().glide(0.0, 0.0), Glide::NONE);
    }
}
