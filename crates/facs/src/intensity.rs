//! FACS intensity letters A-E, the configurable table that maps them to activations in [0, 1],
//! and the conversions to and from OpenFace's numeric 0-5 scale.
//!
//! # The default table
//!
//! FACS 2002 divides the intensity continuum into five bands of unequal width: A (trace) and
//! E (maximum) are narrow, C (marked or pronounced) is the widest. The default
//! [`IntensityScale`] uses these bands on [0, 1]:
//!
//! | letter | FACS word | band | value used to animate it |
//! |---|---|---|---|
//! | A | trace | (0.00, 0.15] | 0.10 |
//! | B | slight | (0.15, 0.35] | 0.25 |
//! | C | marked or pronounced | (0.35, 0.70] | 0.50 |
//! | D | severe or extreme | (0.70, 0.90] | 0.80 |
//! | E | maximum | (0.90, 1.00] | 1.00 |
//!
//! A value at or below `absent_below` (0.01) is "not present". An action scored without a letter
//! (`12` rather than `12C`) animates at `unscored` (0.5, the C value).
//!
//! # OpenFace
//!
//! OpenFace's `AUxx_r` columns are regressions on 0-5, where the integers are the FACS levels
//! (0 absent, 1 = A, ..., 5 = E). [`IntensityScale::from_openface`] maps 0-5 to [0, 1] piecewise
//! linearly through (0, 0), (1, A), (2, B), (3, C), (4, D), (5, E);
//! [`IntensityScale::to_openface`] is its exact inverse.

use std::fmt;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::JsonError;
use crate::json;

/// A FACS intensity letter.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum Intensity {
    /// Trace.
    A,
    /// Slight.
    B,
    /// Marked or pronounced.
    C,
    /// Severe or extreme.
    D,
    /// Maximum.
    E,
}

impl Intensity {
    /// All letters, weakest first.
    pub const ALL: [Intensity; 5] = [Intensity::A, Intensity::B, Intensity::C, Intensity::D, Intensity::E];

    /// The letter as written in notation.
    pub fn letter(self) -> char {
        match self {
            Intensity::A => 'A',
            Intensity::B => 'B',
            Intensity::C => 'C',
            Intensity::D => 'D',
            Intensity::E => 'E',
        }
    }

    /// The letter, either case.
    pub fn from_letter(c: char) -> Option<Intensity> {
        match c.to_ascii_uppercase() {
            'A' => Some(Intensity::A),
            'B' => Some(Intensity::B),
            'C' => Some(Intensity::C),
            'D' => Some(Intensity::D),
            'E' => Some(Intensity::E),
            _ => None,
        }
    }

    /// The FACS word for the level.
    pub fn description(self) -> &'static str {
        match self {
            Intensity::A => "trace",
            Intensity::B => "slight",
            Intensity::C => "marked or pronounced",
            Intensity::D => "severe or extreme",
            Intensity::E => "maximum",
        }
    }

    /// The numeric level 1 (A) to 5 (E), as OpenFace and DISFA number them.
    pub fn level(self) -> u8 {
        self as u8 + 1
    }

    /// The letter for a numeric level 1-5.
    pub fn from_level(level: u8) -> Option<Intensity> {
        match level {
            1..=5 => Intensity::ALL.get(usize::from(level - 1)).copied(),
            _ => None,
        }
    }

    /// The nearest letter to an OpenFace 0-5 value; below 0.5 (or not a number) means absent.
    pub fn from_openface_value(r: f32) -> Option<Intensity> {
        if r.is_nan() || r < 0.5 {
            return None;
        }
        let level = r.round().min(5.0) as u8;
        Intensity::from_level(level)
    }

    fn index(self) -> usize {
        self as usize
    }
}

impl fmt::Display for Intensity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.letter())
    }
}

/// Five numbers, one per letter.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PerLetter {
    /// For A.
    #[serde(rename = "A")]
    pub a: f32,
    /// For B.
    #[serde(rename = "B")]
    pub b: f32,
    /// For C.
    #[serde(rename = "C")]
    pub c: f32,
    /// For D.
    #[serde(rename = "D")]
    pub d: f32,
    /// For E.
    #[serde(rename = "E")]
    pub e: f32,
}

impl PerLetter {
    /// The number for one letter.
    pub fn get(&self, letter: Intensity) -> f32 {
        self.as_array()[letter.index()]
    }

    fn as_array(&self) -> [f32; 5] {
        [self.a, self.b, self.c, self.d, self.e]
    }
}

/// How intensity letters map to activations in [0, 1] and back. See the module docs for
/// the default and the reasoning behind it.
///
/// JSON form (all fields required, no others allowed):
/// `{"values": {"A": 0.1, "B": 0.25, "C": 0.5, "D": 0.8, "E": 1.0},
///   "band_upper": {"A": 0.15, "B": 0.35, "C": 0.7, "D": 0.9, "E": 1.0},
///   "unscored": 0.5, "absent_below": 0.01}`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IntensityScale {
    /// The activation that animates each letter; each lies inside its band.
    pub values: PerLetter,
    /// The upper edge of each letter's band; a band runs from the previous edge (exclusive).
    pub band_upper: PerLetter,
    /// The activation used for an action scored without a letter.
    pub unscored: f32,
    /// Activations at or below this are "absent" when classifying into letters.
    pub absent_below: f32,
}

impl Default for IntensityScale {
    fn default() -> Self {
        IntensityScale {
            values: PerLetter {
                a: 0.10,
                b: 0.25,
                c: 0.50,
                d: 0.80,
                e: 1.00,
            },
            band_upper: PerLetter {
                a: 0.15,
                b: 0.35,
                c: 0.70,
                d: 0.90,
                e: 1.00,
            },
            unscored: 0.50,
            absent_below: 0.01,
        }
    }
}

impl IntensityScale {
    /// The activation for a letter, or `unscored` where none was given.
    pub fn value(&self, letter: Option<Intensity>) -> f32 {
        match letter {
            Some(l) => self.values.get(l),
            None => self.unscored,
        }
    }

    /// The letter whose band holds `activation`; `None` at or below `absent_below` or for NaN.
    /// Values above 1 count as E.
    pub fn letter(&self, activation: f32) -> Option<Intensity> {
        if activation.is_nan() || activation <= self.absent_below {
            return None;
        }
        let edges = self.band_upper.as_array();
        Intensity::ALL
            .iter()
            .zip(edges)
            .find(|&(_, upper)| activation <= upper)
            .map(|(&l, _)| l)
            .or(Some(Intensity::E))
    }

    /// OpenFace 0-5 to an activation in [0, 1]: piecewise linear through the letter values.
    /// Input is clamped to [0, 5]; NaN gives 0.
    pub fn from_openface(&self, r: f32) -> f32 {
        if r.is_nan() {
            return 0.0;
        }
        let r = r.clamp(0.0, 5.0);
        let knots = self.knots();
        let i = (r.floor() as usize).min(4);
        let t = r - i as f32;
        knots[i] + (knots[i + 1] - knots[i]) * t
    }

    /// An activation in [0, 1] to OpenFace 0-5: the inverse of [`IntensityScale::from_openface`].
    pub fn to_openface(&self, activation: f32) -> f32 {
        if activation.is_nan() {
            return 0.0;
        }
        let knots = self.knots();
        let v = activation.clamp(0.0, knots[5]);
        for i in 0..5 {
            let (lo, hi) = (knots[i], knots[i + 1]);
            if v <= hi {
                let span = hi - lo;
                let t = if span > 0.0 { (v - lo) / span } else { 0.0 };
                return i as f32 + t;
            }
        }
        5.0
    }

    fn knots(&self) -> [f32; 6] {
        let v = self.values.as_array();
        [0.0, v[0], v[1], v[2], v[3], v[4]]
    }

    /// Checks that values and edges rise strictly within (0, 1] and each value lies in its band.
    pub fn validate(&self) -> Result<(), JsonError> {
        let doc = "intensity scale";
        let values = self.values.as_array();
        let edges = self.band_upper.as_array();
        let mut lower = 0.0f32;
        for (i, letter) in Intensity::ALL.iter().enumerate() {
            let (v, e) = (values[i], edges[i]);
            if !(e > lower && e <= 1.0) {
                return Err(json::field(
                    doc,
                    &format!("band_upper.{letter}"),
                    format!("{e} must be above the previous edge {lower} and at most 1"),
                ));
            }
            if !(v > lower && v <= e) {
                return Err(json::field(
                    doc,
                    &format!("values.{letter}"),
                    format!("{v} must lie in its band ({lower}, {e}]"),
                ));
            }
            lower = e;
        }
        if !(self.unscored > 0.0 && self.unscored <= 1.0) {
            return Err(json::field(doc, "unscored", "must be in (0, 1]"));
        }
        if !(self.absent_below >= 0.0 && self.absent_below < values[0]) {
            return Err(json::field(doc, "absent_below", "must be in [0, values.A)"));
        }
        Ok(())
    }

    /// Reads a scale from JSON text (see the type's docs for the form) and validates it.
    pub fn from_json_str(text: &str) -> Result<IntensityScale, JsonError> {
        let value = json::parse_value("intensity scale", text)?;
        let scale: IntensityScale = json::from_value("intensity scale", "", &value)?;
        scale.validate()?;
        Ok(scale)
    }

    /// Reads a scale from a JSON file.
    pub fn load(path: &Path) -> Result<IntensityScale, JsonError> {
        IntensityScale::from_json_str(&json::read_file("intensity scale", path)?)
    }

    /// The scale as pretty JSON.
    pub fn to_json_string(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_scale_is_valid_and_uneven() {
        let s = IntensityScale::default();
        s.validate().expect("default valid");
        let e = s.band_upper.as_array();
        let widths = [e[0], e[1] - e[0], e[2] - e[1], e[3] - e[2], e[4] - e[3]];
        let widest = widths.iter().cloned().fold(0.0, f32::max);
        assert_eq!(widest, widths[2], "C is the widest band");
        assert!(widths[0] < widths[1] && widths[4] < widths[3], "A and E are narrow");
    }

    #[test]
    fn each_letter_value_classifies_back_to_its_letter() {
        let s = IntensityScale::default();
        for l in Intensity::ALL {
            assert_eq!(s.letter(s.value(Some(l))), Some(l));
        }
        assert_eq!(s.letter(0.0), None);
        assert_eq!(s.letter(f32::NAN), None);
        assert_eq!(s.letter(3.0), Some(Intensity::E));
    }

    #[test]
    fn unscored_action_animates_at_c() {
        let s = IntensityScale::default();
        assert_eq!(s.value(None), s.value(Some(Intensity::C)));
    }

    #[test]
    fn openface_integers_are_the_letter_values() {
        let s = IntensityScale::default();
        assert_eq!(s.from_openface(0.0), 0.0);
        for l in Intensity::ALL {
            let r = f32::from(l.level());
            assert!((s.from_openface(r) - s.value(Some(l))).abs() < 1e-6);
            assert_eq!(Intensity::from_openface_value(r), Some(l));
        }
        assert_eq!(s.from_openface(7.0), 1.0);
        assert_eq!(s.from_openface(-1.0), 0.0);
        assert_eq!(Intensity::from_openface_value(0.3), None);
    }

    #[test]
    fn openface_conversion_round_trips() {
        let s = IntensityScale::default();
        for k in 0..=50 {
            let r = k as f32 / 10.0;
            assert!((s.to_openface(s.from_openface(r)) - r).abs() < 1e-4, "r = {r}");
        }
    }

    #[test]
    fn scale_json_round_trips_and_bad_values_name_the_field() {
        let s = IntensityScale::default();
        let back = IntensityScale::from_json_str(&s.to_json_string()).expect("round trip");
        assert_eq!(back, s);
        let bad = s.to_json_string().replace("0.5,", "0.95,");
        let err = IntensityScale::from_json_str(&bad).unwrap_err();
        assert!(err.to_string().contains("values.C"), "{err}");
        let unknown = r#"{"values": {"A":0.1,"B":0.2,"C":0.5,"D":0.8,"E":1.0,"F":2.0}}"#;
        let err = IntensityScale::from_json_str(unknown).unwrap_err();
        assert!(err.to_string().contains('F'), "{err}");
    }

    #[test]
    fn letters_parse_in_either_case() {
        assert_eq!(Intensity::from_letter('c'), Some(Intensity::C));
        assert_eq!(Intensity::from_letter('F'), None);
        assert_eq!(Intensity::from_level(0), None);
        assert_eq!(Intensity::E.level(), 5);
    }
}
