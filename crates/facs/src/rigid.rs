//! The kinematic part of a face command: action-unit intensities to [`RigidStatus`]
//! (jaw, head, eyes, lids, air). The mapping is tabled on [`RigidStatus`].

use crate::catalogue::ActionUnit;
use crate::intensities::AuIntensities;
use crate::muscle::Side;
use crate::status::{PerSide, RigidStatus};

/// Fraction of the full gape that AU 26 (a relaxed jaw drop) reaches at E.
pub const JAW_DROP_GAPE: f32 = 0.5;

/// Fraction of the full gape that AU 19 (tongue show) opens the jaw at E: the tongue cannot come
/// out between closed teeth, so showing it drops the jaw a little and parts the lips.
pub const TONGUE_GAPE: f32 = 0.55;

/// Lid closure, at E, of 41 lid droop, 42 slit, 43 closed, 44 squint, 45 blink, 46 wink.
pub const LID_CLOSURE: [(u8, f32); 6] = [(41, 0.35), (42, 0.65), (43, 1.0), (44, 0.5), (45, 1.0), (46, 1.0)];

/// The rigid status of a set of intensities.
pub fn rigid_status(i: &AuIntensities) -> RigidStatus {
    let both = |n: u8| ActionUnit::new(n).map_or(0.0, |au| i.max_either_side(au));
    let side = |n: u8, s: Side| ActionUnit::new(n).map_or(0.0, |au| i.on_side(au, s));
    let per_side = |f: &dyn Fn(Side) -> f32| PerSide {
        left: f(Side::Left).clamp(0.0, 1.0),
        right: f(Side::Right).clamp(0.0, 1.0),
    };
    let signed = |pos: u8, neg: u8| (both(pos) - both(neg)).clamp(-1.0, 1.0);
    let jaw_sideways = ActionUnit::new(30).map_or(0.0, |au| {
        use crate::muscle::Laterality;
        i.get(au, Laterality::Left) - i.get(au, Laterality::Right).max(i.get(au, Laterality::Unilateral))
    });
    RigidStatus {
        jaw_open: (JAW_DROP_GAPE * both(26))
            .max(both(27))
            .max(TONGUE_GAPE * both(19))
            .clamp(0.0, 1.0),
        jaw_thrust: both(29),
        jaw_sideways: jaw_sideways.clamp(-1.0, 1.0),
        lips_part: both(25).max(both(19)),
        head_yaw: signed(51, 52),
        head_pitch: signed(53, 54),
        head_roll: signed(55, 56),
        head_forward: signed(57, 58),
        eyes_yaw: signed(61, 62),
        eyes_pitch: signed(63, 64),
        eyes_vergence: signed(66, 65),
        eyelid_closure: per_side(&|s| LID_CLOSURE.iter().map(|&(n, k)| k * side(n, s)).fold(0.0, f32::max)),
        cheek_puff: per_side(&|s| side(33, s).max(side(34, s))),
        cheek_suck: per_side(&|s| side(35, s)),
        tongue_out: both(19).max(0.5 * both(36)).max(0.5 * both(37)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::muscle::Laterality;

    fn au(n: u8) -> ActionUnit {
        ActionUnit::new(n).expect("known AU")
    }

    #[test]
    fn jaw_drop_opens_half_as_far_as_mouth_stretch() {
        let mut i = AuIntensities::new();
        i.set(au(26), Laterality::Both, 1.0);
        assert_eq!(rigid_status(&i).jaw_open, JAW_DROP_GAPE);
        let mut j = AuIntensities::new();
        j.set(au(27), Laterality::Both, 1.0);
        assert_eq!(rigid_status(&j).jaw_open, 1.0);
    }

    #[test]
    fn tongue_show_drops_the_jaw_and_parts_the_lips() {
        let mut i = AuIntensities::new();
        i.set(au(19), Laterality::Both, 1.0);
        let r = rigid_status(&i);
        assert_eq!(r.tongue_out, 1.0);
        assert_eq!(r.jaw_open, TONGUE_GAPE);
        assert_eq!(r.lips_part, 1.0);
        // A wider opening from another unit is kept, not narrowed.
        i.set(au(27), Laterality::Both, 0.8);
        assert_eq!(rigid_status(&i).jaw_open, 0.8);
    }

    #[test]
    fn head_and_gaze_directions_are_signed_toward_the_subjects_left_and_up() {
        let mut i = AuIntensities::new();
        i.set(au(51), Laterality::Both, 0.5);
        i.set(au(54), Laterality::Both, 0.25);
        i.set(au(62), Laterality::Both, 1.0);
        let r = rigid_status(&i);
        assert_eq!(r.head_yaw, 0.5);
        assert_eq!(r.head_pitch, -0.25);
        assert_eq!(r.eyes_yaw, -1.0);
    }

    #[test]
    fn wink_closes_only_its_side_and_eyes_closed_closes_both() {
        let mut i = AuIntensities::new();
        i.set(au(46), Laterality::Left, 1.0);
        let r = rigid_status(&i);
        assert_eq!(r.eyelid_closure.left, 1.0);
        assert_eq!(r.eyelid_closure.right, 0.0);
        let mut j = AuIntensities::new();
        j.set(au(43), Laterality::Both, 0.8);
        assert_eq!(rigid_status(&j).eyelid_closure, PerSide { left: 0.8, right: 0.8 });
    }

    #[test]
    fn jaw_sideways_follows_the_side_prefix() {
        let mut i = AuIntensities::new();
        i.set(au(30), Laterality::Left, 0.6);
        assert_eq!(rigid_status(&i).jaw_sideways, 0.6);
        let mut j = AuIntensities::new();
        j.set(au(30), Laterality::Right, 0.6);
        assert_eq!(rigid_status(&j).jaw_sideways, -0.6);
        let mut k = AuIntensities::new();
        k.set(au(30), Laterality::Both, 0.6);
        assert_eq!(rigid_status(&k).jaw_sideways, 0.0);
    }

    #[test]
    fn lips_part_and_cheek_air_are_reported() {
        let mut i = AuIntensities::new();
        i.set(au(25), Laterality::Both, 0.5);
        i.set(au(34), Laterality::Right, 0.7);
        let r = rigid_status(&i);
        assert_eq!(r.lips_part, 0.5);
        assert_eq!(r.cheek_puff, PerSide { left: 0.0, right: 0.7 });
    }
}
