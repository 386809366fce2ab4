//! The 52 ARKit face blendshapes and their mapping to and from action units with sides.
//!
//! ARKit's `Left`/`Right` are taken as the subject's sides (`mouthSmileLeft` is `L12`); a
//! mirrored capture must swap them. Mappings that are not one blendshape to one action are
//! marked by [`Blendshape::is_approximate`] and explained by [`Blendshape::note`]:
//!
//! - `jawOpen` is AU 26 up to half the gape and AU 27 beyond (the same split as
//!   [`RigidStatus::jaw_open`](crate::RigidStatus)).
//! - The eight `eyeLook*` shapes are per eye, FACS gaze codes are for both eyes: the mean of the
//!   two eyes' turn gives 61/62 and 63/64, and the shared inward (outward) part gives 66 (65).
//! - `eyeBlink*` becomes 45 and is read back from the lid closure of 41-46.
//! - `eyeSquint*` is 7 (read back from 7 or 44); `cheekSquint*` is 6.
//! - `mouthPress*` becomes 24, which FACS scores on both sides; `mouthShrugUpper` is half an
//!   AU 17; `mouthLeft`/`mouthRight` are half of 14 and 20 on that side and are not read back.

use std::fmt;
use std::str::FromStr;

use crate::catalogue::ActionUnit;
use crate::error::UnknownName;
use crate::intensities::AuIntensities;
use crate::muscle::{Laterality, Side};
use crate::rigid::{JAW_DROP_GAPE, rigid_status};

macro_rules! blendshapes {
    ($($variant:ident = $name:literal,)*) => {
        /// One of ARKit's 52 face blendshape locations.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
        pub enum Blendshape {
            $(#[doc = concat!("`", $name, "`")] $variant,)*
        }

        impl Blendshape {
            /// All 52, in ARKit's documentation order.
            pub const ALL: &'static [Blendshape] = &[$(Blendshape::$variant,)*];

            /// The ARKit name, e.g. `mouthSmileLeft`.
            pub fn name(self) -> &'static str {
                match self {
                    $(Blendshape::$variant => $name,)*
                }
            }
        }
    };
}

blendshapes! {
    EyeBlinkLeft = "eyeBlinkLeft",
    EyeLookDownLeft = "eyeLookDownLeft",
    EyeLookInLeft = "eyeLookInLeft",
    EyeLookOutLeft = "eyeLookOutLeft",
    EyeLookUpLeft = "eyeLookUpLeft",
    EyeSquintLeft = "eyeSquintLeft",
    EyeWideLeft = "eyeWideLeft",
    EyeBlinkRight = "eyeBlinkRight",
    EyeLookDownRight = "eyeLookDownRight",
    EyeLookInRight = "eyeLookInRight",
    EyeLookOutRight = "eyeLookOutRight",
    EyeLookUpRight = "eyeLookUpRight",
    EyeSquintRight = "eyeSquintRight",
    EyeWideRight = "eyeWideRight",
    JawForward = "jawForward",
    JawLeft = "jawLeft",
    JawRight = "jawRight",
    JawOpen = "jawOpen",
    MouthClose = "mouthClose",
    MouthFunnel = "mouthFunnel",
    MouthPucker = "mouthPucker",
    MouthLeft = "mouthLeft",
    MouthRight = "mouthRight",
    MouthSmileLeft = "mouthSmileLeft",
    MouthSmileRight = "mouthSmileRight",
    MouthFrownLeft = "mouthFrownLeft",
    MouthFrownRight = "mouthFrownRight",
    MouthDimpleLeft = "mouthDimpleLeft",
    MouthDimpleRight = "mouthDimpleRight",
    MouthStretchLeft = "mouthStretchLeft",
    MouthStretchRight = "mouthStretchRight",
    MouthRollLower = "mouthRollLower",
    MouthRollUpper = "mouthRollUpper",
    MouthShrugLower = "mouthShrugLower",
    MouthShrugUpper = "mouthShrugUpper",
    MouthPressLeft = "mouthPressLeft",
    MouthPressRight = "mouthPressRight",
    MouthLowerDownLeft = "mouthLowerDownLeft",
    MouthLowerDownRight = "mouthLowerDownRight",
    MouthUpperUpLeft = "mouthUpperUpLeft",
    MouthUpperUpRight = "mouthUpperUpRight",
    BrowDownLeft = "browDownLeft",
    BrowDownRight = "browDownRight",
    BrowInnerUp = "browInnerUp",
    BrowOuterUpLeft = "browOuterUpLeft",
    BrowOuterUpRight = "browOuterUpRight",
    CheekPuff = "cheekPuff",
    CheekSquintLeft = "cheekSquintLeft",
    CheekSquintRight = "cheekSquintRight",
    NoseSneerLeft = "noseSneerLeft",
    NoseSneerRight = "noseSneerRight",
    TongueOut = "tongueOut",
}

use Blendshape::*;
use Laterality::{Both, Left as L, Right as R};

/// A forward term: action unit, side, and its intensity per unit of blendshape weight.
type Term = (u8, Laterality, f32);

impl Blendshape {
    /// The action units a weight of 1 on this blendshape stands for. Empty for the shapes that
    /// are mapped jointly (`jawOpen`, `eyeLook*`), which [`aus_from_blendshapes`] handles.
    pub fn au_terms(self) -> &'static [Term] {
        match self {
            EyeBlinkLeft => &[(45, L, 1.0)],
            EyeBlinkRight => &[(45, R, 1.0)],
            EyeSquintLeft => &[(7, L, 1.0)],
            EyeSquintRight => &[(7, R, 1.0)],
            EyeWideLeft => &[(5, L, 1.0)],
            EyeWideRight => &[(5, R, 1.0)],
            EyeLookDownLeft | EyeLookInLeft | EyeLookOutLeft | EyeLookUpLeft | EyeLookDownRight | EyeLookInRight
            | EyeLookOutRight | EyeLookUpRight | JawOpen => &[],
            JawForward => &[(29, Both, 1.0)],
            JawLeft => &[(30, L, 1.0)],
            JawRight => &[(30, R, 1.0)],
            MouthClose => &[(8, Both, 1.0)],
            MouthFunnel => &[(22, Both, 1.0)],
            MouthPucker => &[(18, Both, 1.0)],
            MouthLeft => &[(14, L, 0.5), (20, L, 0.5)],
            MouthRight => &[(14, R, 0.5), (20, R, 0.5)],
            MouthSmileLeft => &[(12, L, 1.0)],
            MouthSmileRight => &[(12, R, 1.0)],
            MouthFrownLeft => &[(15, L, 1.0)],
            MouthFrownRight => &[(15, R, 1.0)],
            MouthDimpleLeft => &[(14, L, 1.0)],
            MouthDimpleRight => &[(14, R, 1.0)],
            MouthStretchLeft => &[(20, L, 1.0)],
            MouthStretchRight => &[(20, R, 1.0)],
            MouthRollLower | MouthRollUpper => &[(28, Both, 1.0)],
            MouthShrugLower => &[(17, Both, 1.0)],
            MouthShrugUpper => &[(17, Both, 0.5)],
            MouthPressLeft | MouthPressRight => &[(24, Both, 1.0)],
            MouthLowerDownLeft => &[(16, L, 1.0)],
            MouthLowerDownRight => &[(16, R, 1.0)],
            MouthUpperUpLeft => &[(10, L, 1.0)],
            MouthUpperUpRight => &[(10, R, 1.0)],
            BrowDownLeft => &[(4, L, 1.0)],
            BrowDownRight => &[(4, R, 1.0)],
            BrowInnerUp => &[(1, Both, 1.0)],
            BrowOuterUpLeft => &[(2, L, 1.0)],
            BrowOuterUpRight => &[(2, R, 1.0)],
            CheekPuff => &[(34, Both, 1.0)],
            CheekSquintLeft => &[(6, L, 1.0)],
            CheekSquintRight => &[(6, R, 1.0)],
            NoseSneerLeft => &[(9, L, 1.0)],
            NoseSneerRight => &[(9, R, 1.0)],
            TongueOut => &[(19, Both, 1.0)],
        }
    }

    /// Why the mapping is approximate, for the shapes where it is.
    pub fn note(self) -> Option<&'static str> {
        Some(match self {
            JawOpen => "AU 26 up to half the gape, AU 27 beyond",
            EyeLookDownLeft | EyeLookInLeft | EyeLookOutLeft | EyeLookUpLeft | EyeLookDownRight | EyeLookInRight
            | EyeLookOutRight | EyeLookUpRight => "per-eye gaze; FACS gaze codes 61-66 are for both eyes together",
            EyeBlinkLeft | EyeBlinkRight => "becomes 45; read back from the lid closure of 41-46",
            EyeSquintLeft | EyeSquintRight => "lid tightener 7; read back from 7 or 44",
            MouthPressLeft | MouthPressRight => "lip pressor 24 is scored on both sides",
            MouthShrugUpper => "half an AU 17: the upper lip follows the chin raiser",
            MouthShrugLower => "chin raiser 17, which also reads back as half a mouthShrugUpper",
            MouthRollUpper | MouthRollLower => "both are lip suck 28",
            MouthLeft | MouthRight => "half of 14 and 20 on that side; not read back from AUs",
            _ => return None,
        })
    }

    /// Whether the mapping is not one blendshape to one action unit.
    pub fn is_approximate(self) -> bool {
        self.note().is_some()
    }
}

impl fmt::Display for Blendshape {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Blendshape {
    type Err = UnknownName;

    /// Parses the ARKit name; case is ignored (`mouthsmileleft` works too).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let wanted = s.trim();
        Blendshape::ALL
            .iter()
            .copied()
            .find(|b| b.name().eq_ignore_ascii_case(wanted))
            .ok_or_else(|| UnknownName {
                kind: "ARKit blendshape",
                name: s.to_string(),
            })
    }
}

fn raise(out: &mut AuIntensities, n: u8, laterality: Laterality, v: f32) {
    if let Some(au) = ActionUnit::new(n) {
        out.raise(au, laterality, v);
    }
}

/// Action-unit intensities from blendshape weights (each in [0, 1]; repeated shapes keep the
/// largest weight). Equal left and right values of an action become one bilateral value.
pub fn aus_from_blendshapes(weights: impl IntoIterator<Item = (Blendshape, f32)>) -> AuIntensities {
    let mut w = [0.0f32; 52];
    for (b, v) in weights {
        let v = if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) };
        if let Some(slot) = w.get_mut(b as usize) {
            *slot = slot.max(v);
        }
    }
    let get = |b: Blendshape| w.get(b as usize).copied().unwrap_or(0.0);
    let mut out = AuIntensities::new();
    for &b in Blendshape::ALL {
        for &(n, lat, k) in b.au_terms() {
            raise(&mut out, n, lat, k * get(b));
        }
    }
    // Jaw: 26 covers the first half of the gape.
    let jaw = get(JawOpen);
    if jaw > JAW_DROP_GAPE {
        raise(&mut out, 27, Both, jaw);
    } else {
        raise(&mut out, 26, Both, jaw / JAW_DROP_GAPE);
    }
    // Gaze: turn toward the subject's left is the left eye out and the right eye in.
    let to_left = 0.5 * (get(EyeLookOutLeft) + get(EyeLookInRight));
    let to_right = 0.5 * (get(EyeLookInLeft) + get(EyeLookOutRight));
    let yaw = to_left - to_right;
    raise(&mut out, if yaw > 0.0 { 61 } else { 62 }, Both, yaw.abs());
    let up = 0.5 * (get(EyeLookUpLeft) + get(EyeLookUpRight));
    let down = 0.5 * (get(EyeLookDownLeft) + get(EyeLookDownRight));
    raise(&mut out, if up > down { 63 } else { 64 }, Both, (up - down).abs());
    raise(&mut out, 66, Both, get(EyeLookInLeft).min(get(EyeLookInRight)));
    raise(&mut out, 65, Both, get(EyeLookOutLeft).min(get(EyeLookOutRight)));
    merge_equal_sides(out)
}

/// `L` and `R` values of one action that are equal become a single bilateral value.
fn merge_equal_sides(i: AuIntensities) -> AuIntensities {
    let mut out = i.clone();
    for au in ActionUnit::all() {
        let (l, r) = (i.get(au, L), i.get(au, R));
        if l > 0.0 && (l - r).abs() < 1e-6 && i.get(au, Both) <= l {
            out.set(au, L, 0.0);
            out.set(au, R, 0.0);
            out.set(au, Both, l);
        }
    }
    out
}

/// Blendshape weights from action-unit intensities, all 52 in [`Blendshape::ALL`] order.
pub fn blendshapes_from_aus(i: &AuIntensities) -> Vec<(Blendshape, f32)> {
    let rigid = rigid_status(i);
    let side = |n: u8, s: Side| ActionUnit::new(n).map_or(0.0, |au| i.on_side(au, s));
    let any = |n: u8| ActionUnit::new(n).map_or(0.0, |au| i.max_either_side(au));
    let yaw = rigid.eyes_yaw;
    let verge = rigid.eyes_vergence;
    let look_in_left = ((-yaw).max(0.0) + verge.max(0.0)).min(1.0);
    let look_in_right = (yaw.max(0.0) + verge.max(0.0)).min(1.0);
    let look_out_left = (yaw.max(0.0) + (-verge).max(0.0)).min(1.0);
    let look_out_right = ((-yaw).max(0.0) + (-verge).max(0.0)).min(1.0);
    let (up, down) = (rigid.eyes_pitch.max(0.0), (-rigid.eyes_pitch).max(0.0));
    Blendshape::ALL
        .iter()
        .map(|&b| {
            let v = match b {
                EyeBlinkLeft => rigid.eyelid_closure.left,
                EyeBlinkRight => rigid.eyelid_closure.right,
                EyeLookDownLeft | EyeLookDownRight => down,
                EyeLookUpLeft | EyeLookUpRight => up,
                EyeLookInLeft => look_in_left,
                EyeLookInRight => look_in_right,
                EyeLookOutLeft => look_out_left,
                EyeLookOutRight => look_out_right,
                EyeSquintLeft => side(7, Side::Left).max(side(44, Side::Left)),
                EyeSquintRight => side(7, Side::Right).max(side(44, Side::Right)),
                // The jaw's own units: the small drop that showing the tongue brings is part of
                // `tongueOut`, as a capture reports it.
                JawOpen => (JAW_DROP_GAPE * any(26)).max(any(27)),
                JawLeft => rigid.jaw_sideways.max(0.0),
                JawRight => (-rigid.jaw_sideways).max(0.0),
                MouthLeft | MouthRight => 0.0,
                MouthShrugUpper => 0.5 * any(17),
                _ => match b.au_terms() {
                    [(n, Both, _)] => any(*n),
                    [(n, L, _)] => side(*n, Side::Left),
                    [(n, R, _)] => side(*n, Side::Right),
                    _ => 0.0,
                },
            };
            (b, v.clamp(0.0, 1.0))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::intensity::IntensityScale;

    fn au(n: u8) -> ActionUnit {
        ActionUnit::new(n).expect("known AU")
    }

    fn weight(list: &[(Blendshape, f32)], b: Blendshape) -> f32 {
        list.iter().find(|(x, _)| *x == b).map_or(0.0, |&(_, v)| v)
    }

    #[test]
    fn there_are_52_distinct_names_that_parse_back() {
        assert_eq!(Blendshape::ALL.len(), 52);
        for (k, &b) in Blendshape::ALL.iter().enumerate() {
            assert_eq!(b as usize, k);
            assert_eq!(b.name().parse::<Blendshape>(), Ok(b));
        }
        assert!("mouthGrin".parse::<Blendshape>().is_err());
    }

    #[test]
    fn named_examples_map_as_documented() {
        let i = aus_from_blendshapes([(BrowInnerUp, 0.7)]);
        assert_eq!(i.get(au(1), Both), 0.7);
        let i = aus_from_blendshapes([(MouthSmileLeft, 0.6)]);
        assert_eq!(i.get(au(12), L), 0.6);
        let i = aus_from_blendshapes([(EyeBlinkLeft, 1.0)]);
        assert_eq!(i.get(au(45), L), 1.0);
        let i = aus_from_blendshapes([(JawOpen, 0.25)]);
        assert_eq!(i.get(au(26), Both), 0.5);
        let i = aus_from_blendshapes([(JawOpen, 0.9)]);
        assert_eq!(i.get(au(27), Both), 0.9);
        assert_eq!(i.get(au(26), Both), 0.0);
    }

    #[test]
    fn equal_sides_merge_into_a_bilateral_score() {
        let i = aus_from_blendshapes([(MouthSmileLeft, 0.5), (MouthSmileRight, 0.5), (CheekSquintLeft, 0.5)]);
        let set = i.to_au_set(&IntensityScale::default()).expect("valid");
        assert_eq!(set.to_string(), "L6C+12C");
    }

    #[test]
    fn gaze_of_both_eyes_becomes_facs_gaze_codes() {
        let i = aus_from_blendshapes([(EyeLookOutLeft, 0.8), (EyeLookInRight, 0.8)]);
        assert!((i.get(au(61), Both) - 0.8).abs() < 1e-6);
        assert_eq!(i.get(au(62), Both), 0.0);
        let back = blendshapes_from_aus(&i);
        assert!((weight(&back, EyeLookOutLeft) - 0.8).abs() < 1e-6);
        assert!((weight(&back, EyeLookInRight) - 0.8).abs() < 1e-6);
        assert_eq!(weight(&back, EyeLookInLeft), 0.0);
    }

    #[test]
    fn exact_blendshapes_round_trip_through_aus() {
        for &b in Blendshape::ALL {
            if b.is_approximate() {
                continue;
            }
            let back = blendshapes_from_aus(&aus_from_blendshapes([(b, 0.6)]));
            assert!((weight(&back, b) - 0.6).abs() < 1e-5, "{b}");
            let others: f32 = back.iter().filter(|(x, _)| *x != b).map(|(_, v)| v).sum();
            assert_eq!(others, 0.0, "{b} leaks into other shapes");
        }
    }

    #[test]
    fn aus_reach_their_blendshapes() {
        let mut i = AuIntensities::new();
        i.set(au(12), L, 0.4);
        i.set(au(26), Both, 1.0);
        i.set(au(43), Both, 1.0);
        let b = blendshapes_from_aus(&i);
        assert_eq!(weight(&b, MouthSmileLeft), 0.4);
        assert_eq!(weight(&b, MouthSmileRight), 0.0);
        assert_eq!(weight(&b, JawOpen), JAW_DROP_GAPE);
        assert_eq!(weight(&b, EyeBlinkLeft), 1.0);
        assert_eq!(weight(&b, EyeBlinkRight), 1.0);
    }
}
