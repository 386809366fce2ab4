//! FACS notation: parsing and canonical printing of scores such as `R1+2B+4C+L12E`.
//!
//! # Grammar
//!
//! A score is terms joined by `+`. A term is `[L|R|U][AU]number[A-E]` — side prefix, optional
//! `AU` (spaces may follow it: `AU 12`), the code, intensity letter — or an emotion prototype name such as `surprise`, which
//! stands for its action units (see [`crate::Emotion`]). Letters may be in either case and
//! whitespace around `+` and at the ends is ignored; inside a term it is an error.
//!
//! # Canonical form
//!
//! Printing sorts by code, then side (none, `L`, `R`, `U`), writes prefixes and letters in upper
//! case and joins with `+` without spaces, so `print(parse(s))` is a fixed point.
//!
//! # Checks
//!
//! Unknown codes (3), bad letters (F), dangling or double `+`, empty input, a code scored twice
//! on the same side, side prefixes on codes FACS scores bilaterally, mutually exclusive codes
//! ([`crate::rules::MUTUALLY_EXCLUSIVE`]) and contradictions ([`crate::rules::CONTRADICTIONS`])
//! are errors naming the term and its byte offset. `L12+R12` (different sides) is allowed;
//! `U` might be either side, so `U12+L12` is a repeat.

use crate::error::clip;
use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::catalogue::ActionUnit;
use crate::emotion::Emotion;
use crate::error::NotationError;
use crate::intensities::AuIntensities;
use crate::intensity::{Intensity, IntensityScale};
use crate::muscle::Laterality;
use crate::rules;
use crate::status::{MuscleStatus, RigidStatus};
use crate::table::MuscleTable;

/// One scored action: code, side and (optional) intensity letter.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct AuScore {
    /// The action unit.
    pub au: ActionUnit,
    /// Which side(s).
    pub laterality: Laterality,
    /// The intensity letter, if scored.
    pub intensity: Option<Intensity>,
}

impl AuScore {
    /// A bilateral score without intensity.
    pub fn new(au: ActionUnit) -> AuScore {
        AuScore {
            au,
            laterality: Laterality::Both,
            intensity: None,
        }
    }

    /// The same score with a side.
    pub fn on(self, laterality: Laterality) -> AuScore {
        AuScore { laterality, ..self }
    }

    /// The same score with an intensity letter.
    pub fn at(self, intensity: Intensity) -> AuScore {
        AuScore {
            intensity: Some(intensity),
            ..self
        }
    }
}

impl fmt::Display for AuScore {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}{}", self.laterality.prefix(), self.au.number())?;
        if let Some(i) = self.intensity {
            write!(f, "{}", i.letter())?;
        }
        Ok(())
    }
}

/// A valid set of scores: what one face shows at one moment, as FACS writes it.
///
/// Always in canonical order and free of repeats, exclusions and contradictions.
/// Serialises as its canonical notation string.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct AuSet {
    scores: Vec<AuScore>,
}

impl AuSet {
    /// The empty set (a neutral face).
    pub fn new() -> AuSet {
        AuSet::default()
    }

    /// Parses notation; see the module docs for the grammar and checks.
    pub fn parse(text: &str) -> Result<AuSet, NotationError> {
        parse(text)
    }

    /// Adds a score, applying the same checks as the parser. The error's offset is 0 and its
    /// token the score's printed form.
    pub fn try_insert(&mut self, score: AuScore) -> Result<(), NotationError> {
        let token = score.to_string();
        self.check_and_insert(score, &token, 0, &mut Vec::new())
    }

    /// The scores, in canonical order.
    pub fn scores(&self) -> &[AuScore] {
        &self.scores
    }

    /// Iterates the scores in canonical order.
    pub fn iter(&self) -> impl Iterator<Item = &AuScore> {
        self.scores.iter()
    }

    /// How many scores.
    pub fn len(&self) -> usize {
        self.scores.len()
    }

    /// Whether the set is empty (neutral).
    pub fn is_empty(&self) -> bool {
        self.scores.is_empty()
    }

    /// The scores of one action unit (more than one only for `L`+`R` pairs).
    pub fn scores_of(&self, au: ActionUnit) -> impl Iterator<Item = &AuScore> {
        self.scores.iter().filter(move |s| s.au == au)
    }

    /// Whether the action unit is scored on any side.
    pub fn contains(&self, au: ActionUnit) -> bool {
        self.scores_of(au).next().is_some()
    }

    /// The continuous intensities of the set under a scale.
    pub fn to_intensities(&self, scale: &IntensityScale) -> AuIntensities {
        let mut out = AuIntensities::new();
        for s in &self.scores {
            out.raise(s.au, s.laterality, scale.value(s.intensity));
        }
        out
    }

    /// The face command: muscle status and rigid status for this set. This is the AU parser of
    /// Platt & Badler, from a list of AUs to the muscle status of the face.
    pub fn to_status(&self, table: &MuscleTable, scale: &IntensityScale) -> (MuscleStatus, RigidStatus) {
        table.status(&self.to_intensities(scale))
    }

    /// `tokens` keeps the term text and offset that introduced each score, for error messages.
    fn check_and_insert(
        &mut self,
        score: AuScore,
        token: &str,
        offset: usize,
        tokens: &mut Vec<(AuScore, String)>,
    ) -> Result<(), NotationError> {
        let owned = || clip(token);
        if score.laterality != Laterality::Both && !score.au.info().unilateral {
            return Err(NotationError::NotUnilateral { token: owned(), offset });
        }
        let earlier_token = |other: &AuScore| {
            tokens
                .iter()
                .find(|(s, _)| s == other)
                .map(|(_, t)| t.clone())
                .unwrap_or_else(|| other.to_string())
        };
        for other in &self.scores {
            if !other.laterality.overlaps(score.laterality) {
                continue;
            }
            if other.au == score.au {
                return Err(NotationError::Duplicate {
                    token: owned(),
                    offset,
                    first: earlier_token(other),
                });
            }
            if rules::mutually_exclusive(other.au, score.au) {
                return Err(NotationError::MutuallyExclusive {
                    token: owned(),
                    offset,
                    other: earlier_token(other),
                });
            }
            if let Some(reason) = rules::contradiction(other.au, score.au) {
                return Err(NotationError::Contradictory {
                    token: owned(),
                    offset,
                    other: earlier_token(other),
                    reason,
                });
            }
        }
        let at = self
            .scores
            .partition_point(|s| canonical_key(s) < canonical_key(&score));
        self.scores.insert(at, score);
        tokens.push((score, token.to_string()));
        Ok(())
    }
}

fn canonical_key(s: &AuScore) -> (u8, Laterality) {
    (s.au.number(), s.laterality)
}

impl fmt::Display for AuSet {
    /// The canonical notation; the empty set prints as the empty string.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, s) in self.scores.iter().enumerate() {
            if i > 0 {
                f.write_str("+")?;
            }
            write!(f, "{s}")?;
        }
        Ok(())
    }
}

impl FromStr for AuSet {
    type Err = NotationError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        parse(s)
    }
}

impl Serialize for AuSet {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(&self.to_string())
    }
}

impl<'de> Deserialize<'de> for AuSet {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let text = String::deserialize(deserializer)?;
        if text.trim().is_empty() {
            return Ok(AuSet::new());
        }
        parse(&text).map_err(serde::de::Error::custom)
    }
}

impl<'a> IntoIterator for &'a AuSet {
    type Item = &'a AuScore;
    type IntoIter = std::slice::Iter<'a, AuScore>;

    fn into_iter(self) -> Self::IntoIter {
        self.scores.iter()
    }
}

/// The longest notation [`AuSet::parse`] reads, in bytes: far more than every action unit
/// scored once with a side and an intensity.
pub const MAX_NOTATION_BYTES: usize = 4096;

fn parse(text: &str) -> Result<AuSet, NotationError> {
    if text.len() > MAX_NOTATION_BYTES {
        return Err(NotationError::TooLong {
            bytes: text.len(),
            limit: MAX_NOTATION_BYTES,
        });
    }
    if text.trim().is_empty() {
        return Err(NotationError::Empty);
    }
    // Segments between '+' signs, each with the byte offset where it starts.
    let mut segments: Vec<(usize, &str)> = Vec::new();
    let mut start = 0;
    for (i, c) in text.char_indices() {
        if c == '+' {
            segments.push((start, &text[start..i]));
            start = i + 1;
        }
    }
    segments.push((start, &text[start..]));

    let last = segments.len() - 1;
    let mut set = AuSet::new();
    let mut tokens = Vec::new();
    for (k, &(seg_start, seg)) in segments.iter().enumerate() {
        let trimmed = seg.trim_start();
        let offset = seg_start + (seg.len() - trimmed.len());
        let term = trimmed.trim_end();
        if term.is_empty() {
            // The '+' after this segment sits at seg_start + seg.len(); the one before at seg_start - 1.
            return Err(if k == 0 {
                NotationError::DanglingPlus {
                    offset: seg_start + seg.len(),
                }
            } else if k == last {
                NotationError::DanglingPlus {
                    offset: seg_start.saturating_sub(1),
                }
            } else {
                NotationError::DoublePlus {
                    offset: seg_start + seg.len(),
                }
            });
        }
        for score in parse_term(term, offset)? {
            set.check_and_insert(score, term, offset, &mut tokens)?;
        }
    }
    Ok(set)
}

/// One term: an emotion name or `[L|R|U][AU]number[A-E]`.
fn parse_term(term: &str, offset: usize) -> Result<Vec<AuScore>, NotationError> {
    let bad = |reason| NotationError::BadToken {
        token: clip(term),
        offset,
        reason,
    };
    if !term.bytes().any(|b| b.is_ascii_digit()) {
        if let Ok(emotion) = term.parse::<Emotion>() {
            return Ok(emotion.prototype().scores().to_vec());
        }
        return Err(bad(
            "expected an action unit such as 12, L12 or 12C, or an emotion name",
        ));
    }
    let bytes = term.as_bytes();
    let mut i = 0;
    let mut laterality = Laterality::Both;
    let starts_au = |at: usize| {
        bytes.get(at).is_some_and(|b| b.eq_ignore_ascii_case(&b'a'))
            && bytes.get(at + 1).is_some_and(|b| b.eq_ignore_ascii_case(&b'u'))
    };
    if !starts_au(0) {
        match bytes.first().map(u8::to_ascii_uppercase) {
            Some(b'L') => laterality = Laterality::Left,
            Some(b'R') => laterality = Laterality::Right,
            Some(b'U') => laterality = Laterality::Unilateral,
            _ => {}
        }
        if laterality != Laterality::Both {
            i = 1;
        }
    }
    if starts_au(i) {
        i += 2;
        // "AU 12" is common in prose; allow spaces between "AU" and the number.
        while bytes.get(i) == Some(&b' ') {
            i += 1;
        }
    }
    let digits_start = i;
    while bytes.get(i).is_some_and(u8::is_ascii_digit) {
        i += 1;
    }
    if i == digits_start {
        return Err(bad("expected the action unit number after the side prefix"));
    }
    let digits = term.get(digits_start..i).unwrap_or("");
    let au = digits
        .parse::<u8>()
        .ok()
        .and_then(ActionUnit::new)
        .ok_or_else(|| NotationError::UnknownAu {
            token: clip(term),
            offset,
        })?;
    let rest = term.get(i..).unwrap_or("");
    let mut chars = rest.chars();
    let intensity = match chars.next() {
        None => None,
        Some(c) if c.is_alphabetic() => match Intensity::from_letter(c) {
            Some(level) => Some(level),
            None => {
                return Err(NotationError::BadIntensity {
                    token: clip(term),
                    offset,
                });
            }
        },
        Some(_) => return Err(bad("unexpected character after the action unit number")),
    };
    if chars.next().is_some() {
        return Err(if rest.chars().all(char::is_alphabetic) {
            NotationError::BadIntensity {
                token: clip(term),
                offset,
            }
        } else {
            bad("unexpected text after the intensity letter")
        });
    }
    Ok(vec![AuScore {
        au,
        laterality,
        intensity,
    }])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn au(n: u8) -> ActionUnit {
        ActionUnit::new(n).expect("known AU")
    }

    fn canon(s: &str) -> String {
        AuSet::parse(s).expect("valid notation").to_string()
    }

    #[test]
    fn parses_sides_and_intensities() {
        let set = AuSet::parse("R1+2B+4C+L12E").expect("valid");
        let scores = set.scores();
        assert_eq!(scores.len(), 4);
        assert_eq!(scores[0], AuScore::new(au(1)).on(Laterality::Right));
        assert_eq!(scores[1], AuScore::new(au(2)).at(Intensity::B));
        assert_eq!(scores[2], AuScore::new(au(4)).at(Intensity::C));
        assert_eq!(scores[3], AuScore::new(au(12)).on(Laterality::Left).at(Intensity::E));
    }

    #[test]
    fn printing_is_canonical_and_stable() {
        assert_eq!(canon("R1+2B+4C+L12E"), "R1+2B+4C+L12E");
        assert_eq!(canon("26 + 5b + 2 + 1"), "1+2+5B+26");
        assert_eq!(canon(" 6+4 "), "4+6");
        assert_eq!(canon("r12+l12c"), "L12C+R12");
        assert_eq!(canon("AU12C+au6"), "6+12C");
        assert_eq!(canon("AU 12 + LAU4"), "L4+12");
        assert_eq!(canon("U14"), "U14");
        for s in ["R1+2B+4C+L12E", "1+2+5B+26", "4+6"] {
            assert_eq!(canon(&canon(s)), canon(s));
        }
    }

    #[test]
    fn emotion_names_expand_to_their_prototype() {
        assert_eq!(canon("surprise"), "1+2+5B+26");
        assert_eq!(canon("Happiness"), "6+12");
        assert_eq!(canon("contempt+4"), "4+R12A+R14A");
    }

    #[test]
    fn unknown_au_names_token_and_offset() {
        let err = AuSet::parse("1+3").unwrap_err();
        assert_eq!(
            err,
            NotationError::UnknownAu {
                token: "3".into(),
                offset: 2
            }
        );
        assert!(matches!(
            AuSet::parse("1+999999"),
            Err(NotationError::UnknownAu { offset: 2, .. })
        ));
    }

    #[test]
    fn bad_intensity_names_token_and_offset() {
        let err = AuSet::parse("1+ 2F").unwrap_err();
        assert_eq!(
            err,
            NotationError::BadIntensity {
                token: "2F".into(),
                offset: 3
            }
        );
        assert!(matches!(
            AuSet::parse("12CC"),
            Err(NotationError::BadIntensity { offset: 0, .. })
        ));
    }

    #[test]
    fn dangling_and_double_plus_are_located() {
        assert_eq!(AuSet::parse("1+2+"), Err(NotationError::DanglingPlus { offset: 3 }));
        assert_eq!(AuSet::parse("+1"), Err(NotationError::DanglingPlus { offset: 0 }));
        assert_eq!(AuSet::parse("1++2"), Err(NotationError::DoublePlus { offset: 2 }));
        assert_eq!(AuSet::parse("1+ +2"), Err(NotationError::DoublePlus { offset: 3 }));
    }

    #[test]
    fn empty_input_is_an_error() {
        assert_eq!(AuSet::parse(""), Err(NotationError::Empty));
        assert_eq!(AuSet::parse("   "), Err(NotationError::Empty));
    }

    #[test]
    fn same_au_twice_on_one_side_is_an_error() {
        let err = AuSet::parse("12+4+12C").unwrap_err();
        assert_eq!(
            err,
            NotationError::Duplicate {
                token: "12C".into(),
                offset: 5,
                first: "12".into()
            }
        );
        assert!(AuSet::parse("L12+R12").is_ok());
        assert!(AuSet::parse("L12+12").is_err());
        assert!(AuSet::parse("U12+L12").is_err());
    }

    #[test]
    fn mutually_exclusive_codes_are_errors() {
        for s in ["51+52", "53+54", "61+62", "63+64", "26+27"] {
            assert!(
                matches!(AuSet::parse(s), Err(NotationError::MutuallyExclusive { offset: 3, .. })),
                "{s}"
            );
        }
    }

    #[test]
    fn contradictory_combinations_are_errors() {
        let err = AuSet::parse("5+43").unwrap_err();
        assert!(matches!(err, NotationError::Contradictory { ref token, offset: 2, .. } if token == "43"));
        // On different sides there is no contradiction: one eye wide, the other closed.
        assert!(AuSet::parse("L5+R43").is_ok());
    }

    #[test]
    fn side_prefix_on_bilateral_code_is_an_error() {
        assert!(matches!(
            AuSet::parse("1+L26"),
            Err(NotationError::NotUnilateral { offset: 2, .. })
        ));
        assert!(matches!(AuSet::parse("R51"), Err(NotationError::NotUnilateral { .. })));
    }

    #[test]
    fn malformed_terms_are_bad_tokens() {
        for s in ["L", "x12", "12 B", "1-2", "AU", "12.5", "frown"] {
            assert!(matches!(AuSet::parse(s), Err(NotationError::BadToken { .. })), "{s}");
        }
    }

    #[test]
    fn multibyte_text_gives_byte_offsets_not_char_offsets() {
        let err = AuSet::parse("1+é").unwrap_err();
        assert!(matches!(err, NotationError::BadToken { offset: 2, .. }));
        let err = AuSet::parse("1 + 2é").unwrap_err();
        assert!(matches!(err, NotationError::BadIntensity { offset: 4, .. }), "{err:?}");
        let err = AuSet::parse("é+1+3").unwrap_err();
        assert!(matches!(err, NotationError::BadToken { offset: 0, .. }), "{err:?}");
    }

    #[test]
    fn serde_uses_canonical_notation() {
        let set = AuSet::parse("12C+6").expect("valid");
        assert_eq!(serde_json::to_string(&set).expect("json"), "\"6+12C\"");
        let back: AuSet = serde_json::from_str("\"6+12C\"").expect("json");
        assert_eq!(back, set);
        assert!(serde_json::from_str::<AuSet>("\"3\"").is_err());
    }

    #[test]
    fn try_insert_applies_parser_checks() {
        let mut set = AuSet::new();
        set.try_insert(AuScore::new(au(51))).expect("first");
        assert!(matches!(
            set.try_insert(AuScore::new(au(52))),
            Err(NotationError::MutuallyExclusive { .. })
        ));
        assert_eq!(set.len(), 1);
    }
}
