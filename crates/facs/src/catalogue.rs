//! The FACS 2002 catalogue: every action unit and action descriptor code with its name, muscles,
//! region, whether it may be scored on one side, and what kind of action it is.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::error::UnknownName;
use crate::muscle::Muscle;

/// What an action unit does mechanically, which decides where its effect goes
/// (muscle status, or the kinematic [`RigidStatus`](crate::RigidStatus)).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AuKind {
    /// A facial muscle contracts.
    Contraction,
    /// A muscle lets go: 25 lips part, 26 jaw drop, 41 lid droop, 43 eyes closed.
    Relaxation,
    /// A rigid body moves: the jaw (27, 29, 30), the head (51-58), the eyes (61-66).
    Rigid,
    /// Air moves the cheeks or nostrils: 33 blow, 34 puff, 35 suck, 40 sniff.
    Air,
}

/// The part of the face where an action's appearance changes are scored.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Region {
    /// Brows and forehead.
    Brow,
    /// Eyelids and the eye cover fold.
    Eyelids,
    /// Cheeks and infraorbital triangle.
    Cheeks,
    /// Nose and nostrils.
    Nose,
    /// Lips, lip corners and the tongue.
    Mouth,
    /// Chin boss.
    Chin,
    /// Jaw position.
    Jaw,
    /// Neck.
    Neck,
    /// Head position.
    Head,
    /// Eye (gaze) position.
    Gaze,
}

/// One entry of the catalogue.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AuInfo {
    /// The FACS code number.
    pub number: u8,
    /// The FACS name, e.g. `"Inner Brow Raiser"`.
    pub name: &'static str,
    /// The muscles FACS names for the action (for relaxation codes, the muscles that relax;
    /// empty where no modelled muscle is involved: tongue, head and eye movements).
    pub muscles: &'static [Muscle],
    /// Where the action shows.
    pub region: Region,
    /// Whether FACS allows scoring it on one side (`L`, `R`, `U` prefixes).
    pub unilateral: bool,
    /// Contraction, relaxation, rigid motion or air.
    pub kind: AuKind,
    /// Whether it is one of the main action units of FACS 2002 (the numbered muscular codes
    /// 1-28 with intensity scoring), as opposed to the further action descriptors and position codes.
    pub main: bool,
}

use AuKind::{Air, Contraction, Relaxation, Rigid};
use Muscle::*;
use Region::*;

const fn au(
    number: u8,
    name: &'static str,
    muscles: &'static [Muscle],
    region: Region,
    unilateral: bool,
    kind: AuKind,
    main: bool,
) -> AuInfo {
    AuInfo {
        number,
        name,
        muscles,
        region,
        unilateral,
        kind,
        main,
    }
}

/// Every code, sorted by number.
///
/// Left out on purpose: 3 (unused in FACS), 50 speech and the gross behaviour codes 80-99,
/// and the visibility codes 70-74, which describe the recording rather than the face.
static CATALOGUE: &[AuInfo] = &[
    au(
        1,
        "Inner Brow Raiser",
        &[FrontalisMedial],
        Brow,
        true,
        Contraction,
        true,
    ),
    au(
        2,
        "Outer Brow Raiser",
        &[FrontalisLateral],
        Brow,
        true,
        Contraction,
        true,
    ),
    au(
        4,
        "Brow Lowerer",
        &[CorrugatorSupercilii, DepressorSupercilii, Procerus],
        Brow,
        true,
        Contraction,
        true,
    ),
    au(
        5,
        "Upper Lid Raiser",
        &[LevatorPalpebraeSuperioris],
        Eyelids,
        true,
        Contraction,
        true,
    ),
    au(
        6,
        "Cheek Raiser",
        &[OrbicularisOculiOrbital],
        Cheeks,
        true,
        Contraction,
        true,
    ),
    au(
        7,
        "Lid Tightener",
        &[OrbicularisOculiPalpebral],
        Eyelids,
        true,
        Contraction,
        true,
    ),
    au(
        8,
        "Lips Toward Each Other",
        &[OrbicularisOris],
        Mouth,
        false,
        Contraction,
        false,
    ),
    au(
        9,
        "Nose Wrinkler",
        &[LevatorLabiiSuperiorisAlaequeNasi],
        Nose,
        true,
        Contraction,
        true,
    ),
    au(
        10,
        "Upper Lip Raiser",
        &[LevatorLabiiSuperioris],
        Mouth,
        true,
        Contraction,
        true,
    ),
    au(
        11,
        "Nasolabial Deepener",
        &[ZygomaticusMinor],
        Cheeks,
        true,
        Contraction,
        true,
    ),
    au(
        12,
        "Lip Corner Puller",
        &[ZygomaticusMajor],
        Mouth,
        true,
        Contraction,
        true,
    ),
    au(
        13,
        "Sharp Lip Puller",
        &[LevatorAnguliOris],
        Mouth,
        true,
        Contraction,
        true,
    ),
    au(14, "Dimpler", &[Buccinator], Mouth, true, Contraction, true),
    au(
        15,
        "Lip Corner Depressor",
        &[DepressorAnguliOris],
        Mouth,
        true,
        Contraction,
        true,
    ),
    au(
        16,
        "Lower Lip Depressor",
        &[DepressorLabiiInferioris],
        Mouth,
        true,
        Contraction,
        true,
    ),
    au(17, "Chin Raiser", &[Mentalis], Chin, false, Contraction, true),
    au(
        18,
        "Lip Pucker",
        &[IncisivusSuperior, IncisivusInferior, OrbicularisOris],
        Mouth,
        false,
        Contraction,
        true,
    ),
    au(19, "Tongue Show", &[], Mouth, false, Contraction, false),
    au(
        20,
        "Lip Stretcher",
        &[Risorius, Platysma],
        Mouth,
        true,
        Contraction,
        true,
    ),
    au(21, "Neck Tightener", &[Platysma], Neck, true, Contraction, false),
    au(22, "Lip Funneler", &[OrbicularisOris], Mouth, false, Contraction, true),
    au(23, "Lip Tightener", &[OrbicularisOris], Mouth, false, Contraction, true),
    au(24, "Lip Pressor", &[OrbicularisOris], Mouth, false, Contraction, true),
    au(
        25,
        "Lips Part",
        &[DepressorLabiiInferioris, Mentalis, OrbicularisOris],
        Mouth,
        false,
        Relaxation,
        true,
    ),
    au(
        26,
        "Jaw Drop",
        &[Masseter, Temporalis, MedialPterygoid],
        Jaw,
        false,
        Relaxation,
        true,
    ),
    au(
        27,
        "Mouth Stretch",
        &[LateralPterygoid, Digastric],
        Jaw,
        false,
        Rigid,
        true,
    ),
    au(28, "Lip Suck", &[OrbicularisOris], Mouth, false, Contraction, true),
    au(
        29,
        "Jaw Thrust",
        &[LateralPterygoid, MedialPterygoid],
        Jaw,
        false,
        Rigid,
        false,
    ),
    au(30, "Jaw Sideways", &[LateralPterygoid], Jaw, true, Rigid, false),
    au(
        31,
        "Jaw Clencher",
        &[Masseter, Temporalis],
        Jaw,
        false,
        Contraction,
        false,
    ),
    au(32, "Lip Bite", &[], Mouth, true, Contraction, false),
    au(33, "Cheek Blow", &[OrbicularisOris], Cheeks, true, Air, false),
    au(34, "Cheek Puff", &[OrbicularisOris], Cheeks, true, Air, false),
    au(35, "Cheek Suck", &[Buccinator], Cheeks, true, Air, false),
    au(36, "Tongue Bulge", &[], Mouth, true, Contraction, false),
    au(37, "Lip Wipe", &[], Mouth, false, Contraction, false),
    au(38, "Nostril Dilator", &[NasalisAlar], Nose, true, Contraction, false),
    au(
        39,
        "Nostril Compressor",
        &[NasalisTransverse],
        Nose,
        true,
        Contraction,
        false,
    ),
    au(40, "Sniff", &[], Nose, false, Air, false),
    au(
        41,
        "Lid Droop",
        &[LevatorPalpebraeSuperioris],
        Eyelids,
        true,
        Relaxation,
        false,
    ),
    au(
        42,
        "Slit",
        &[OrbicularisOculiPalpebral],
        Eyelids,
        true,
        Contraction,
        false,
    ),
    au(
        43,
        "Eyes Closed",
        &[LevatorPalpebraeSuperioris],
        Eyelids,
        true,
        Relaxation,
        false,
    ),
    au(
        44,
        "Squint",
        &[OrbicularisOculiPalpebral],
        Eyelids,
        true,
        Contraction,
        false,
    ),
    au(
        45,
        "Blink",
        &[LevatorPalpebraeSuperioris, OrbicularisOculiPalpebral],
        Eyelids,
        true,
        Contraction,
        false,
    ),
    au(
        46,
        "Wink",
        &[LevatorPalpebraeSuperioris, OrbicularisOculiPalpebral],
        Eyelids,
        true,
        Contraction,
        false,
    ),
    au(51, "Head Turn Left", &[], Head, false, Rigid, false),
    au(52, "Head Turn Right", &[], Head, false, Rigid, false),
    au(53, "Head Up", &[], Head, false, Rigid, false),
    au(54, "Head Down", &[], Head, false, Rigid, false),
    au(55, "Head Tilt Left", &[], Head, false, Rigid, false),
    au(56, "Head Tilt Right", &[], Head, false, Rigid, false),
    au(57, "Head Forward", &[], Head, false, Rigid, false),
    au(58, "Head Back", &[], Head, false, Rigid, false),
    au(61, "Eyes Turn Left", &[], Gaze, false, Rigid, false),
    au(62, "Eyes Turn Right", &[], Gaze, false, Rigid, false),
    au(63, "Eyes Up", &[], Gaze, false, Rigid, false),
    au(64, "Eyes Down", &[], Gaze, false, Rigid, false),
    au(65, "Walleye", &[], Gaze, false, Rigid, false),
    au(66, "Cross-eye", &[], Gaze, false, Rigid, false),
];

/// The whole catalogue, sorted by code number.
pub fn catalogue() -> &'static [AuInfo] {
    CATALOGUE
}

/// A FACS code known to the catalogue. Constructed only from valid numbers, so
/// [`ActionUnit::info`] always succeeds.
///
/// Serialises as its number.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(try_from = "u8", into = "u8")]
pub struct ActionUnit(u8);

impl ActionUnit {
    /// The code with this number, if FACS has one.
    pub fn new(number: u8) -> Option<ActionUnit> {
        CATALOGUE
            .binary_search_by_key(&number, |info| info.number)
            .ok()
            .map(|_| ActionUnit(number))
    }

    /// The code number.
    pub fn number(self) -> u8 {
        self.0
    }

    /// The catalogue entry.
    pub fn info(self) -> &'static AuInfo {
        // Every ActionUnit was checked against the catalogue when made; the fallback is unreachable
        // but keeps this free of panics.
        match CATALOGUE.binary_search_by_key(&self.0, |info| info.number) {
            Ok(i) => &CATALOGUE[i],
            Err(_) => &CATALOGUE[0],
        }
    }

    /// The FACS name.
    pub fn name(self) -> &'static str {
        self.info().name
    }

    /// The kind of action.
    pub fn kind(self) -> AuKind {
        self.info().kind
    }

    /// Every code in the catalogue, in number order.
    pub fn all() -> impl Iterator<Item = ActionUnit> {
        CATALOGUE.iter().map(|info| ActionUnit(info.number))
    }

    /// The OpenFace column stem, `AU01` .. `AU45`.
    pub fn openface_stem(self) -> String {
        format!("AU{:02}", self.0)
    }
}

impl TryFrom<u8> for ActionUnit {
    type Error = UnknownName;

    fn try_from(number: u8) -> Result<Self, Self::Error> {
        ActionUnit::new(number).ok_or_else(|| UnknownName {
            kind: "action unit",
            name: number.to_string(),
        })
    }
}

impl From<ActionUnit> for u8 {
    fn from(au: ActionUnit) -> u8 {
        au.0
    }
}

impl fmt::Display for ActionUnit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.0)
    }
}

impl FromStr for ActionUnit {
    type Err = UnknownName;

    /// Parses `12`, `AU12` or `AU 12` (any case).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let unknown = || UnknownName {
            kind: "action unit",
            name: s.to_string(),
        };
        let t = s.trim();
        let digits = match t.get(..2) {
            Some(p) if p.eq_ignore_ascii_case("au") => t.get(2..).unwrap_or("").trim_start(),
            _ => t,
        };
        let number: u8 = digits.parse().map_err(|_| unknown())?;
        ActionUnit::new(number).ok_or_else(unknown)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn catalogue_is_sorted_without_duplicates() {
        assert!(CATALOGUE.windows(2).all(|w| w[0].number < w[1].number));
    }

    #[test]
    fn catalogue_holds_every_main_au_of_facs_2002() {
        let main = [
            1, 2, 4, 5, 6, 7, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 20, 22, 23, 24, 25, 26, 27, 28,
        ];
        for n in main {
            let au = ActionUnit::new(n).expect("main AU present");
            assert!(au.info().main, "AU {n} should be main");
        }
        let main_count = CATALOGUE.iter().filter(|i| i.main).count();
        assert_eq!(main_count, main.len());
    }

    #[test]
    fn catalogue_holds_descriptors_head_and_eye_codes() {
        for n in [
            8, 19, 21, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 41, 42, 43, 44, 45, 46,
        ] {
            assert!(ActionUnit::new(n).is_some(), "AU {n}");
        }
        for n in (51..=58).chain(61..=66) {
            assert_eq!(ActionUnit::new(n).map(|a| a.kind()), Some(AuKind::Rigid), "AU {n}");
        }
        assert!(ActionUnit::new(3).is_none());
        assert!(ActionUnit::new(47).is_none());
    }

    #[test]
    fn au_1_is_the_inner_brow_raiser_of_medial_frontalis() {
        let info = ActionUnit::new(1).expect("AU 1").info();
        assert_eq!(info.name, "Inner Brow Raiser");
        assert_eq!(info.muscles, &[Muscle::FrontalisMedial]);
        assert_eq!(info.region, Region::Brow);
        assert!(info.unilateral);
    }

    #[test]
    fn au_4_names_corrugator_depressor_and_procerus() {
        let info = ActionUnit::new(4).expect("AU 4").info();
        assert_eq!(
            info.muscles,
            &[
                Muscle::CorrugatorSupercilii,
                Muscle::DepressorSupercilii,
                Muscle::Procerus
            ]
        );
    }

    #[test]
    fn kinds_follow_facs() {
        let kind = |n| ActionUnit::new(n).map(|a| a.kind());
        for n in [25, 26, 43] {
            assert_eq!(kind(n), Some(AuKind::Relaxation), "AU {n}");
        }
        for n in [33, 34, 35] {
            assert_eq!(kind(n), Some(AuKind::Air), "AU {n}");
        }
        for n in [27, 29, 30] {
            assert_eq!(kind(n), Some(AuKind::Rigid), "AU {n}");
        }
        assert_eq!(kind(12), Some(AuKind::Contraction));
    }

    #[test]
    fn head_and_eye_positions_cannot_be_scored_on_one_side() {
        for n in (51..=58).chain(61..=66).chain([25, 26, 27]) {
            assert!(!ActionUnit::new(n).expect("known").info().unilateral, "AU {n}");
        }
    }

    #[test]
    fn action_unit_parses_with_or_without_au_prefix() {
        let twelve = ActionUnit::new(12);
        assert_eq!("12".parse().ok(), twelve);
        assert_eq!("au12".parse().ok(), twelve);
        assert_eq!(" AU 12 ".parse().ok(), twelve);
        assert!("3".parse::<ActionUnit>().is_err());
        assert!("AU".parse::<ActionUnit>().is_err());
    }

    #[test]
    fn action_unit_serde_is_its_number_and_rejects_unknown_codes() {
        let au = ActionUnit::new(26).expect("AU 26");
        assert_eq!(serde_json::to_string(&au).expect("json"), "26");
        assert_eq!(serde_json::from_str::<ActionUnit>("26").expect("json"), au);
        assert!(serde_json::from_str::<ActionUnit>("3").is_err());
    }
}
