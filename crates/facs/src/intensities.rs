//! Continuous action-unit intensities at one moment: what a timeline sample, an OpenFace frame
//! or a parsed score becomes before it is turned into muscle status.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::catalogue::ActionUnit;
use crate::error::NotationError;
use crate::intensity::IntensityScale;
use crate::muscle::{Laterality, Side};
use crate::notation::{AuScore, AuSet};
use crate::status::{MuscleStatus, RigidStatus};
use crate::table::MuscleTable;

/// Activation in [0, 1] per action unit and laterality.
///
/// Serialises as a map from a notation-style key (`"12"`, `"L12"`, `"U14"`) to the value.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "BTreeMap<String, f32>", into = "BTreeMap<String, f32>")]
pub struct AuIntensities {
    values: BTreeMap<(ActionUnit, Laterality), f32>,
}

impl AuIntensities {
    /// No action at all (neutral).
    pub fn new() -> AuIntensities {
        AuIntensities::default()
    }

    /// Sets a value, clamped to [0, 1] (NaN becomes 0); a zero removes the entry.
    pub fn set(&mut self, au: ActionUnit, laterality: Laterality, value: f32) {
        let v = clamp01(value);
        if v > 0.0 {
            self.values.insert((au, laterality), v);
        } else {
            self.values.remove(&(au, laterality));
        }
    }

    /// Raises a value to at least `value`: how overlapping demands for one action combine
    /// (the stronger wins; an action does not add to itself).
    pub fn raise(&mut self, au: ActionUnit, laterality: Laterality, value: f32) {
        let v = clamp01(value);
        if v > self.get(au, laterality) {
            self.set(au, laterality, v);
        }
    }

    /// The value stored for exactly this action and laterality (0 if absent).
    pub fn get(&self, au: ActionUnit, laterality: Laterality) -> f32 {
        self.values.get(&(au, laterality)).copied().unwrap_or(0.0)
    }

    /// How strongly the action drives one side: the largest value among lateralities that drive
    /// it (both, that side, and for the right side also `U`).
    pub fn on_side(&self, au: ActionUnit, side: Side) -> f32 {
        self.values
            .range((au, Laterality::Both)..=(au, Laterality::Unilateral))
            .filter(|((_, lat), _)| lat.drives(side))
            .map(|(_, &v)| v)
            .fold(0.0, f32::max)
    }

    /// The largest value of the action on either side.
    pub fn max_either_side(&self, au: ActionUnit) -> f32 {
        self.on_side(au, Side::Left).max(self.on_side(au, Side::Right))
    }

    /// The non-zero entries, ordered by code then laterality.
    pub fn iter(&self) -> impl Iterator<Item = (ActionUnit, Laterality, f32)> + '_ {
        self.values.iter().map(|(&(au, lat), &v)| (au, lat, v))
    }

    /// Whether nothing is active.
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// Classifies each value into a letter and checks the result like notation; values at or
    /// below the scale's `absent_below` are left out.
    pub fn to_au_set(&self, scale: &IntensityScale) -> Result<AuSet, NotationError> {
        let mut set = AuSet::new();
        for (au, laterality, v) in self.iter() {
            if let Some(letter) = scale.letter(v) {
                set.try_insert(AuScore::new(au).on(laterality).at(letter))?;
            }
        }
        Ok(set)
    }

    /// Muscle and rigid status under a table.
    pub fn to_status(&self, table: &MuscleTable) -> (MuscleStatus, RigidStatus) {
        table.status(self)
    }
}

fn clamp01(v: f32) -> f32 {
    if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) }
}

impl From<AuIntensities> for BTreeMap<String, f32> {
    fn from(i: AuIntensities) -> Self {
        i.iter()
            .map(|(au, lat, v)| (format!("{}{}", lat.prefix(), au.number()), v))
            .collect()
    }
}

impl TryFrom<BTreeMap<String, f32>> for AuIntensities {
    type Error = String;

    fn try_from(map: BTreeMap<String, f32>) -> Result<Self, Self::Error> {
        let mut out = AuIntensities::new();
        for (key, v) in map {
            let set = AuSet::parse(&key).map_err(|e| format!("key `{key}`: {e}"))?;
            match set.scores() {
                [s] if s.intensity.is_none() => out.set(s.au, s.laterality, v),
                _ => return Err(format!("key `{key}` must be one action unit such as 12 or L12")),
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn au(n: u8) -> ActionUnit {
        ActionUnit::new(n).expect("known AU")
    }

    #[test]
    fn bilateral_and_one_sided_values_combine_by_maximum_per_side() {
        let mut i = AuIntensities::new();
        i.set(au(12), Laterality::Both, 0.3);
        i.set(au(12), Laterality::Left, 0.8);
        assert_eq!(i.on_side(au(12), Side::Left), 0.8);
        assert_eq!(i.on_side(au(12), Side::Right), 0.3);
        i.set(au(14), Laterality::Unilateral, 0.5);
        assert_eq!(i.on_side(au(14), Side::Right), 0.5);
        assert_eq!(i.on_side(au(14), Side::Left), 0.0);
    }

    #[test]
    fn values_are_clamped_and_zero_removes() {
        let mut i = AuIntensities::new();
        i.set(au(1), Laterality::Both, 3.0);
        assert_eq!(i.get(au(1), Laterality::Both), 1.0);
        i.set(au(1), Laterality::Both, f32::NAN);
        assert!(i.is_empty());
        i.raise(au(2), Laterality::Both, 0.4);
        i.raise(au(2), Laterality::Both, 0.2);
        assert_eq!(i.get(au(2), Laterality::Both), 0.4);
    }

    #[test]
    fn classifying_gives_notation_letters() {
        let scale = IntensityScale::default();
        let mut i = AuIntensities::new();
        i.set(au(6), Laterality::Both, 0.5);
        i.set(au(12), Laterality::Right, 0.95);
        i.set(au(1), Laterality::Both, 0.005);
        assert_eq!(i.to_au_set(&scale).expect("valid").to_string(), "6C+R12E");
    }

    #[test]
    fn serde_keys_are_notation() {
        let mut i = AuIntensities::new();
        i.set(au(12), Laterality::Left, 0.5);
        let json = serde_json::to_string(&i).expect("json");
        assert_eq!(json, r#"{"L12":0.5}"#);
        assert_eq!(serde_json::from_str::<AuIntensities>(&json).expect("json"), i);
        assert!(serde_json::from_str::<AuIntensities>(r#"{"3":0.5}"#).is_err());
    }
}
