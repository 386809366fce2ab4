//! Combination rules: which codes exclude each other (alternatives of one movement) and which
//! combinations contradict each other (actions a face cannot show at once).

use crate::catalogue::ActionUnit;

/// Pairs of codes of which FACS scores at most one: opposite directions of one movement, or
/// degrees of one movement that are scored as separate codes.
pub const MUTUALLY_EXCLUSIVE: &[(u8, u8)] = &[
    (26, 27), // jaw drop vs mouth stretch: 27 is the larger opening
    (33, 35), // cheek blow vs cheek suck
    (34, 35), // cheek puff vs cheek suck
    (38, 39), // nostril dilator vs compressor
    (41, 42), // lid droop, slit and eyes closed are degrees of one lowering
    (41, 43),
    (42, 43),
    (51, 52), // head turn left vs right
    (53, 54), // head up vs down
    (55, 56), // head tilt left vs right
    (57, 58), // head forward vs back
    (61, 62), // eyes left vs right
    (63, 64), // eyes up vs down
    (65, 66), // walleye vs cross-eye
];

/// Combinations that cannot happen on one face (on the same side), with the reason.
pub const CONTRADICTIONS: &[(u8, u8, &str)] = &[
    (5, 41, "the upper lid cannot be raised and drooping"),
    (5, 42, "the upper lid cannot be raised and slit"),
    (5, 43, "the upper lid cannot be raised with the eyes closed"),
    (5, 45, "the upper lid cannot be raised during a blink"),
    (5, 46, "the upper lid cannot be raised during a wink"),
    (43, 45, "closed eyes cannot blink"),
    (43, 46, "closed eyes cannot wink"),
    (24, 25, "lips pressed together are not parted"),
    (26, 31, "a clenched jaw cannot drop"),
    (27, 31, "a clenched jaw cannot stretch open"),
];

fn pair_contains(pair: (u8, u8), a: ActionUnit, b: ActionUnit) -> bool {
    let (x, y) = (a.number(), b.number());
    (pair.0 == x && pair.1 == y) || (pair.0 == y && pair.1 == x)
}

/// Whether FACS allows only one of the two codes.
pub fn mutually_exclusive(a: ActionUnit, b: ActionUnit) -> bool {
    MUTUALLY_EXCLUSIVE.iter().any(|&p| pair_contains(p, a, b))
}

/// Why the two actions cannot be shown together, if they cannot.
pub fn contradiction(a: ActionUnit, b: ActionUnit) -> Option<&'static str> {
    CONTRADICTIONS
        .iter()
        .find(|&&(x, y, _)| pair_contains((x, y), a, b))
        .map(|&(_, _, reason)| reason)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn au(n: u8) -> ActionUnit {
        ActionUnit::new(n).expect("known AU")
    }

    #[test]
    fn every_rule_names_known_codes() {
        for &(a, b) in MUTUALLY_EXCLUSIVE {
            assert!(ActionUnit::new(a).is_some() && ActionUnit::new(b).is_some());
        }
        for &(a, b, _) in CONTRADICTIONS {
            assert!(ActionUnit::new(a).is_some() && ActionUnit::new(b).is_some());
        }
    }

    #[test]
    fn opposite_head_and_eye_directions_exclude_each_other_in_either_order() {
        assert!(mutually_exclusive(au(51), au(52)));
        assert!(mutually_exclusive(au(54), au(53)));
        assert!(mutually_exclusive(au(62), au(61)));
        assert!(mutually_exclusive(au(63), au(64)));
        assert!(!mutually_exclusive(au(51), au(53)));
    }

    #[test]
    fn raised_lid_contradicts_closed_eyes() {
        assert!(contradiction(au(5), au(43)).is_some());
        assert!(contradiction(au(43), au(5)).is_some());
        assert!(contradiction(au(1), au(2)).is_none());
    }
}
