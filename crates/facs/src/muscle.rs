//! The facial and jaw muscles that FACS action units name, and the subject's sides.
//! Names are anatomical; the snake_case form is the stable name in files and CSV headers.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::error::UnknownName;

/// A side of the face, always the subject's own (as in FACS): `Left` is the subject's left.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// The subject's left (+x in the project's frame).
    Left,
    /// The subject's right (−x in the project's frame).
    Right,
}

impl Side {
    /// Both sides, left first.
    pub const BOTH: [Side; 2] = [Side::Left, Side::Right];

    /// The other side.
    pub fn opposite(self) -> Side {
        match self {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        }
    }

    /// `0` for left, `1` for right: the index used by per-side arrays.
    pub fn index(self) -> usize {
        match self {
            Side::Left => 0,
            Side::Right => 1,
        }
    }
}

/// How an action unit was scored with respect to sides, as FACS notation writes it.
///
/// FACS scores an action on both sides unless a prefix says otherwise: `L12` (left only), `R12`
/// (right only), `U12` (one side, which one not recorded).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Laterality {
    /// Both sides (no prefix).
    #[default]
    Both,
    /// The subject's left only (`L`).
    Left,
    /// The subject's right only (`R`).
    Right,
    /// One side, not recorded which (`U`). When animated it drives the subject's right side,
    /// so that a `U` score still moves the face; see [`Laterality::drives`].
    Unilateral,
}

impl Laterality {
    /// The notation prefix: `""`, `"L"`, `"R"` or `"U"`.
    pub fn prefix(self) -> &'static str {
        match self {
            Laterality::Both => "",
            Laterality::Left => "L",
            Laterality::Right => "R",
            Laterality::Unilateral => "U",
        }
    }

    /// Whether an action scored this way moves `side` when animated. `Unilateral` drives the right.
    pub fn drives(self, side: Side) -> bool {
        match self {
            Laterality::Both => true,
            Laterality::Left => side == Side::Left,
            Laterality::Right | Laterality::Unilateral => side == Side::Right,
        }
    }

    /// Whether two scores of the same action could describe the same side of the face.
    /// Only `L` against `R` is disjoint; `U` might be either side, so it overlaps everything.
    pub fn overlaps(self, other: Laterality) -> bool {
        !matches!(
            (self, other),
            (Laterality::Left, Laterality::Right) | (Laterality::Right, Laterality::Left)
        )
    }

    /// The laterality that scores exactly one side.
    pub fn of_side(side: Side) -> Laterality {
        match side {
            Side::Left => Laterality::Left,
            Side::Right => Laterality::Right,
        }
    }
}

macro_rules! muscles {
    ($($(#[$doc:meta])* $variant:ident = $name:literal, midline: $mid:literal;)*) => {
        /// A muscle that an action unit moves, by its anatomical name.
        ///
        /// Paired muscles have a left and a right instance; [`Muscle::is_midline`] ones
        /// (procerus, orbicularis oris) are single and carry one activation.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
        #[serde(rename_all = "snake_case")]
        pub enum Muscle {
            $($(#[$doc])* $variant,)*
        }

        impl Muscle {
            /// Every muscle, in declaration order (the order of CSV columns).
            pub const ALL: &'static [Muscle] = &[$(Muscle::$variant,)*];

            /// The stable snake_case name used in files, serde and CSV headers.
            pub fn name(self) -> &'static str {
                match self {
                    $(Muscle::$variant => $name,)*
                }
            }

            /// Whether the muscle is unpaired and crosses the midline, so it has one activation.
            pub fn is_midline(self) -> bool {
                match self {
                    $(Muscle::$variant => $mid,)*
                }
            }
        }
    };
}

muscles! {
    /// Medial belly of frontalis: raises the inner brow (AU 1).
    FrontalisMedial = "frontalis_medial", midline: false;
    /// Lateral belly of frontalis: raises the outer brow (AU 2).
    FrontalisLateral = "frontalis_lateral", midline: false;
    /// Corrugator supercilii: draws the brow down and in (AU 4).
    CorrugatorSupercilii = "corrugator_supercilii", midline: false;
    /// Depressor supercilii: lowers the medial brow (AU 4).
    DepressorSupercilii = "depressor_supercilii", midline: false;
    /// Procerus: pulls the glabella down (AU 4). Unpaired.
    Procerus = "procerus", midline: true;
    /// Orbital part of orbicularis oculi: raises the cheek, forced closure (AU 6).
    OrbicularisOculiOrbital = "orbicularis_oculi_orbital", midline: false;
    /// Palpebral part of orbicularis oculi: tightens and closes the lids (AU 7, 42, 44-46).
    OrbicularisOculiPalpebral = "orbicularis_oculi_palpebral", midline: false;
    /// Levator palpebrae superioris: raises the upper lid (AU 5); its relaxation lowers it (41, 43).
    LevatorPalpebraeSuperioris = "levator_palpebrae_superioris", midline: false;
    /// Levator labii superioris alaeque nasi: wrinkles the nose, lifts the ala (AU 9).
    LevatorLabiiSuperiorisAlaequeNasi = "levator_labii_superioris_alaeque_nasi", midline: false;
    /// Levator labii superioris: raises the upper lip (AU 10).
    LevatorLabiiSuperioris = "levator_labii_superioris", midline: false;
    /// Zygomaticus major: pulls the lip corner up and out (AU 12).
    ZygomaticusMajor = "zygomaticus_major", midline: false;
    /// Zygomaticus minor: deepens the nasolabial furrow (AU 11).
    ZygomaticusMinor = "zygomaticus_minor", midline: false;
    /// Levator anguli oris (caninus): raises the lip corner sharply (AU 13).
    LevatorAnguliOris = "levator_anguli_oris", midline: false;
    /// Buccinator: presses the cheek to the teeth, dimples (AU 14).
    Buccinator = "buccinator", midline: false;
    /// Risorius: pulls the lip corner laterally (AU 20).
    Risorius = "risorius", midline: false;
    /// Depressor anguli oris (triangularis): pulls the lip corner down (AU 15).
    DepressorAnguliOris = "depressor_anguli_oris", midline: false;
    /// Depressor labii inferioris: lowers the lower lip (AU 16, 25).
    DepressorLabiiInferioris = "depressor_labii_inferioris", midline: false;
    /// Mentalis: raises the chin boss, pushes the lower lip up (AU 17). Paired.
    Mentalis = "mentalis", midline: false;
    /// Incisivus labii superioris: draws the corner medially (AU 18).
    IncisivusSuperior = "incisivus_superior", midline: false;
    /// Incisivus labii inferioris: draws the corner medially (AU 18).
    IncisivusInferior = "incisivus_inferior", midline: false;
    /// Orbicularis oris: the mouth's sphincter (AU 8, 18, 22-24, 28). One ring, unpaired.
    OrbicularisOris = "orbicularis_oris", midline: true;
    /// Platysma: pulls the corner and lower lip down, tightens the neck (AU 20, 21).
    Platysma = "platysma", midline: false;
    /// Transverse part of nasalis: compresses the nostril (AU 39).
    NasalisTransverse = "nasalis_transverse", midline: false;
    /// Alar part of nasalis: dilates the nostril (AU 38).
    NasalisAlar = "nasalis_alar", midline: false;
    /// Masseter: closes and clenches the jaw (AU 31); relaxed in AU 26.
    Masseter = "masseter", midline: false;
    /// Temporalis: elevates and retracts the jaw (AU 31); relaxed in AU 26.
    Temporalis = "temporalis", midline: false;
    /// Lateral pterygoid: protrudes the jaw and moves it to the opposite side (AU 27, 29, 30).
    LateralPterygoid = "lateral_pterygoid", midline: false;
    /// Medial pterygoid: elevates and protrudes the jaw (AU 29); relaxed in AU 26.
    MedialPterygoid = "medial_pterygoid", midline: false;
    /// Digastric (anterior belly): depresses the jaw in a wide opening (AU 27).
    Digastric = "digastric", midline: false;
}

impl Muscle {
    /// The number of muscles in [`Muscle::ALL`].
    pub const COUNT: usize = Muscle::ALL.len();

    /// Position of this muscle in [`Muscle::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }
}

impl fmt::Display for Muscle {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Muscle {
    type Err = UnknownName;

    /// Parses the snake_case name; case and surrounding whitespace are ignored.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let wanted = s.trim();
        Muscle::ALL
            .iter()
            .copied()
            .find(|m| m.name().eq_ignore_ascii_case(wanted))
            .ok_or_else(|| UnknownName {
                kind: "muscle",
                name: s.to_string(),
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_muscle_name_parses_back_to_itself() {
        for &m in Muscle::ALL {
            assert_eq!(m.name().parse::<Muscle>(), Ok(m));
            assert_eq!(Muscle::ALL[m.index()], m);
        }
    }

    #[test]
    fn serde_name_matches_stable_name() {
        for &m in Muscle::ALL {
            let json = serde_json::to_string(&m).expect("serialises");
            assert_eq!(json, format!("\"{}\"", m.name()));
        }
    }

    #[test]
    fn only_procerus_and_orbicularis_oris_are_midline() {
        let midline: Vec<Muscle> = Muscle::ALL.iter().copied().filter(|m| m.is_midline()).collect();
        assert_eq!(midline, vec![Muscle::Procerus, Muscle::OrbicularisOris]);
        assert!(!Muscle::Mentalis.is_midline());
    }

    #[test]
    fn unknown_muscle_name_is_an_error_naming_it() {
        let err = "zygomatic".parse::<Muscle>().unwrap_err();
        assert_eq!(err.name, "zygomatic");
    }

    #[test]
    fn unilateral_laterality_drives_the_right_side_only() {
        assert!(Laterality::Unilateral.drives(Side::Right));
        assert!(!Laterality::Unilateral.drives(Side::Left));
        assert!(Laterality::Both.drives(Side::Left) && Laterality::Both.drives(Side::Right));
        assert!(!Laterality::Left.overlaps(Laterality::Right));
        assert!(Laterality::Unilateral.overlaps(Laterality::Left));
    }
}
