//! EMFACS emotion prototypes: the seven basic emotions as action-unit sets, usable by name
//! wherever notation is accepted (`AuSet::parse("surprise")`).

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::catalogue::ActionUnit;
use crate::error::UnknownName;
use crate::intensity::Intensity;
use crate::muscle::Laterality;
use crate::notation::{AuScore, AuSet};

/// A basic emotion with an EMFACS prototype.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Emotion {
    /// 6+12.
    Happiness,
    /// 1+4+15.
    Sadness,
    /// 1+2+5B+26.
    Surprise,
    /// 1+2+4+5+7+20+26.
    Fear,
    /// 4+5+7+23.
    Anger,
    /// 9+15+16.
    Disgust,
    /// R12A+R14A (one-sided).
    Contempt,
}

type Term = (u8, Laterality, Option<Intensity>);

const fn t(n: u8) -> Term {
    (n, Laterality::Both, None)
}

impl Emotion {
    /// All seven.
    pub const ALL: [Emotion; 7] = [
        Emotion::Happiness,
        Emotion::Sadness,
        Emotion::Surprise,
        Emotion::Fear,
        Emotion::Anger,
        Emotion::Disgust,
        Emotion::Contempt,
    ];

    /// The lower-case name used in notation and files.
    pub fn name(self) -> &'static str {
        match self {
            Emotion::Happiness => "happiness",
            Emotion::Sadness => "sadness",
            Emotion::Surprise => "surprise",
            Emotion::Fear => "fear",
            Emotion::Anger => "anger",
            Emotion::Disgust => "disgust",
            Emotion::Contempt => "contempt",
        }
    }

    fn terms(self) -> &'static [Term] {
        const HAPPINESS: &[Term] = &[t(6), t(12)];
        const SADNESS: &[Term] = &[t(1), t(4), t(15)];
        const SURPRISE: &[Term] = &[t(1), t(2), (5, Laterality::Both, Some(Intensity::B)), t(26)];
        const FEAR: &[Term] = &[t(1), t(2), t(4), t(5), t(7), t(20), t(26)];
        const ANGER: &[Term] = &[t(4), t(5), t(7), t(23)];
        const DISGUST: &[Term] = &[t(9), t(15), t(16)];
        const CONTEMPT: &[Term] = &[
            (12, Laterality::Right, Some(Intensity::A)),
            (14, Laterality::Right, Some(Intensity::A)),
        ];
        match self {
            Emotion::Happiness => HAPPINESS,
            Emotion::Sadness => SADNESS,
            Emotion::Surprise => SURPRISE,
            Emotion::Fear => FEAR,
            Emotion::Anger => ANGER,
            Emotion::Disgust => DISGUST,
            Emotion::Contempt => CONTEMPT,
        }
    }

    /// The prototype as an action-unit set.
    pub fn prototype(self) -> AuSet {
        let mut set = AuSet::new();
        for &(n, laterality, intensity) in self.terms() {
            if let Some(au) = ActionUnit::new(n) {
                let score = AuScore {
                    au,
                    laterality,
                    intensity,
                };
                // The prototypes are fixed and valid; a failure here would only drop a term.
                let _ = set.try_insert(score);
            }
        }
        set
    }
}

/// The prototype of an emotion by name (any case), e.g. `emotion_prototype("fear")`.
pub fn emotion_prototype(name: &str) -> Result<AuSet, UnknownName> {
    name.parse::<Emotion>().map(Emotion::prototype)
}

impl fmt::Display for Emotion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Emotion {
    type Err = UnknownName;

    /// Parses the name in any case; `happy`, `sad`, `surprised`, `afraid`, `angry` and
    /// `disgusted` are accepted too.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let name = s.trim().to_ascii_lowercase();
        let found = Emotion::ALL
            .into_iter()
            .find(|e| e.name() == name)
            .or(match name.as_str() {
                "happy" | "joy" => Some(Emotion::Happiness),
                "sad" => Some(Emotion::Sadness),
                "surprised" => Some(Emotion::Surprise),
                "afraid" | "scared" => Some(Emotion::Fear),
                "angry" => Some(Emotion::Anger),
                "disgusted" => Some(Emotion::Disgust),
                "contemptuous" => Some(Emotion::Contempt),
                _ => None,
            });
        found.ok_or_else(|| UnknownName {
            kind: "emotion",
            name: s.to_string(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prototypes_print_as_emfacs_writes_them() {
        let expect = [
            (Emotion::Happiness, "6+12"),
            (Emotion::Sadness, "1+4+15"),
            (Emotion::Surprise, "1+2+5B+26"),
            (Emotion::Fear, "1+2+4+5+7+20+26"),
            (Emotion::Anger, "4+5+7+23"),
            (Emotion::Disgust, "9+15+16"),
            (Emotion::Contempt, "R12A+R14A"),
        ];
        for (e, s) in expect {
            assert_eq!(e.prototype().to_string(), s, "{e}");
            assert_eq!(AuSet::parse(s).expect("valid"), e.prototype());
        }
    }

    #[test]
    fn names_parse_in_any_case_and_unknown_names_fail() {
        assert_eq!("FEAR".parse::<Emotion>(), Ok(Emotion::Fear));
        assert_eq!("happy".parse::<Emotion>(), Ok(Emotion::Happiness));
        assert!("boredom".parse::<Emotion>().is_err());
        assert_eq!(
            emotion_prototype("Anger").map(|s| s.to_string()),
            Ok("4+5+7+23".to_string())
        );
    }
}
