//! The AU -> muscle table: relative magnitudes of each muscle in each action unit, how demands
//! from several actions on one muscle combine, and the JSON file that overrides it.
//!
//! # Combining
//!
//! An action at intensity i demands `weight · i` of each of its muscles, on the side(s) it is
//! scored (or the opposite side, for entries marked `"opposite"`, such as the lateral pterygoid
//! that moves the jaw to the other side in AU 30). For a midline muscle a bilateral action
//! demands once, not once per side. Demands from different actions on one muscle and side then
//! combine by the table's [`CombineRule`]; the default, [`CombineRule::ProbabilisticOr`], gives
//! `1 − Π(1 − dₖ)`: a lone demand passes unchanged, two demands give more than either but never
//! more than 1, and the order of actions does not matter. Antagonists (12 against 15) are
//! different muscles and both contract; the tension net settles the tug of war. Relaxation codes
//! (25, 26, 41, 43) do not subtract from other demands; their effect is in [`RigidStatus`].
//!
//! # JSON override file
//!
//! ```json
//! {
//!   "combine": "probabilistic_or",
//!   "aus": {
//!     "12": [{ "muscle": "zygomaticus_major", "weight": 1.0 },
//!            { "muscle": "risorius", "weight": 0.1 }],
//!     "30": [{ "muscle": "lateral_pterygoid", "weight": 1.0, "side": "opposite" }]
//!   }
//! }
//! ```
//! Both fields are optional. Each listed AU replaces that AU's row; unlisted AUs keep theirs.
//! `combine` is `probabilistic_or`, `max` or `sum` (clamped). Weights lie in [0, 1]; `side` is
//! `same` (default) or `opposite`. Unknown fields, codes and muscle names are errors that name
//! the field, e.g. `aus."12"[1].muscle`.

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::catalogue::ActionUnit;
use crate::error::JsonError;
use crate::intensities::AuIntensities;
use crate::json;
use crate::muscle::{Muscle, Side};
use crate::rigid::rigid_status;
use crate::status::{MuscleStatus, RigidStatus};

const DOC: &str = "muscle table";

/// Which side of the face a muscle entry acts on, relative to the side the action is scored on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WeightSide {
    /// The scored side (the usual case).
    #[default]
    Same,
    /// The other side (jaw muscles that push the jaw away from their own side).
    Opposite,
}

/// One muscle's share of an action unit.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MuscleWeight {
    /// The muscle.
    pub muscle: Muscle,
    /// Its activation at the action's full intensity, in [0, 1].
    pub weight: f32,
    /// Which side it acts on.
    #[serde(default, skip_serializing_if = "is_same")]
    pub side: WeightSide,
}

fn is_same(side: &WeightSide) -> bool {
    *side == WeightSide::Same
}

impl MuscleWeight {
    /// An entry on the scored side.
    pub const fn new(muscle: Muscle, weight: f32) -> MuscleWeight {
        MuscleWeight {
            muscle,
            weight,
            side: WeightSide::Same,
        }
    }
}

/// How demands on one muscle from several action units combine. See the module docs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CombineRule {
    /// `1 − Π(1 − dₖ)`.
    #[default]
    ProbabilisticOr,
    /// The largest demand.
    Max,
    /// The sum, clamped to 1.
    Sum,
}

impl CombineRule {
    /// Combines an accumulated activation with one more demand (both in [0, 1]).
    pub fn combine(self, acc: f32, demand: f32) -> f32 {
        let r = match self {
            CombineRule::ProbabilisticOr => 1.0 - (1.0 - acc) * (1.0 - demand),
            CombineRule::Max => acc.max(demand),
            CombineRule::Sum => acc + demand,
        };
        r.clamp(0.0, 1.0)
    }
}

use Muscle::*;

const fn w(muscle: Muscle, weight: f32) -> MuscleWeight {
    MuscleWeight::new(muscle, weight)
}

/// The built-in rows: relative magnitudes chosen from the FACS muscle basis of each action.
static DEFAULT_ROWS: &[(u8, &[MuscleWeight])] = &[
    (1, &[w(FrontalisMedial, 1.0)]),
    (2, &[w(FrontalisLateral, 1.0)]),
    (
        4,
        // Depressor supercilii and procerus fitted on ICT-FaceKit's browDown (by hand 0.6 and 0.5).
        &[
            w(CorrugatorSupercilii, 1.0),
            w(DepressorSupercilii, 0.45),
            w(Procerus, 0.35),
        ],
    ),
    (5, &[w(LevatorPalpebraeSuperioris, 1.0)]),
    (6, &[w(OrbicularisOculiOrbital, 1.0)]),
    (7, &[w(OrbicularisOculiPalpebral, 1.0)]),
    (8, &[w(OrbicularisOris, 0.6)]),
    (9, &[w(LevatorLabiiSuperiorisAlaequeNasi, 1.0)]),
    (10, &[w(LevatorLabiiSuperioris, 1.0)]),
    (11, &[w(ZygomaticusMinor, 1.0)]),
    (12, &[w(ZygomaticusMajor, 1.0)]),
    (13, &[w(LevatorAnguliOris, 1.0)]),
    (14, &[w(Buccinator, 1.0)]),
    (15, &[w(DepressorAnguliOris, 1.0)]),
    (16, &[w(DepressorLabiiInferioris, 1.0)]),
    (17, &[w(Mentalis, 1.0)]),
    (
        18,
        &[
            w(IncisivusSuperior, 1.0),
            w(IncisivusInferior, 1.0),
            w(OrbicularisOris, 0.5),
        ],
    ),
    (20, &[w(Risorius, 1.0), w(Platysma, 0.4)]),
    (21, &[w(Platysma, 1.0)]),
    (22, &[w(OrbicularisOris, 0.7)]),
    (23, &[w(OrbicularisOris, 0.9)]),
    (24, &[w(OrbicularisOris, 1.0)]),
    (25, &[w(DepressorLabiiInferioris, 0.25)]),
    (27, &[w(LateralPterygoid, 1.0), w(Digastric, 1.0)]),
    (28, &[w(OrbicularisOris, 1.0)]),
    (29, &[w(LateralPterygoid, 0.8), w(MedialPterygoid, 0.5)]),
    (
        30,
        &[MuscleWeight {
            muscle: LateralPterygoid,
            weight: 1.0,
            side: WeightSide::Opposite,
        }],
    ),
    (31, &[w(Masseter, 1.0), w(Temporalis, 0.8)]),
    (33, &[w(OrbicularisOris, 0.5)]),
    (34, &[w(OrbicularisOris, 0.4)]),
    (35, &[w(Buccinator, 0.8)]),
    (38, &[w(NasalisAlar, 1.0)]),
    (39, &[w(NasalisTransverse, 1.0)]),
    (42, &[w(OrbicularisOculiPalpebral, 0.4)]),
    (44, &[w(OrbicularisOculiPalpebral, 0.6)]),
    // A blink is the pretarsal part, on the tarsus that the lid's hinge carries, with the levator
    // let go; the preseptal lid and the brow above stay (ICT-FaceKit's eyeBlink moves the brow
    // under 0.4 mm), so little of the ring pulls. A wink (46) squeezes.
    (45, &[w(OrbicularisOculiPalpebral, 0.2)]),
    (46, &[w(OrbicularisOculiPalpebral, 0.6)]),
];

/// AU -> muscle weights plus the rule that combines them. `Default` is the built-in table.
#[derive(Clone, Debug, PartialEq)]
pub struct MuscleTable {
    rows: BTreeMap<ActionUnit, Vec<MuscleWeight>>,
    combine: CombineRule,
}

impl Default for MuscleTable {
    fn default() -> Self {
        let rows = DEFAULT_ROWS
            .iter()
            .filter_map(|&(n, row)| ActionUnit::new(n).map(|au| (au, row.to_vec())))
            .collect();
        MuscleTable {
            rows,
            combine: CombineRule::default(),
        }
    }
}

impl MuscleTable {
    /// A table with no rows (every action moves no muscle).
    pub fn empty() -> MuscleTable {
        MuscleTable {
            rows: BTreeMap::new(),
            combine: CombineRule::default(),
        }
    }

    /// The weights of one action (empty for actions without muscles in the rig).
    pub fn row(&self, au: ActionUnit) -> &[MuscleWeight] {
        self.rows.get(&au).map_or(&[], Vec::as_slice)
    }

    /// Replaces one action's row; weights are clamped to [0, 1].
    pub fn set_row(&mut self, au: ActionUnit, row: Vec<MuscleWeight>) {
        let row = row
            .into_iter()
            .map(|mut m| {
                m.weight = if m.weight.is_nan() {
                    0.0
                } else {
                    m.weight.clamp(0.0, 1.0)
                };
                m
            })
            .collect();
        self.rows.insert(au, row);
    }

    /// The rule combining demands on one muscle.
    pub fn combine_rule(&self) -> CombineRule {
        self.combine
    }

    /// Sets the rule combining demands on one muscle.
    pub fn set_combine_rule(&mut self, rule: CombineRule) {
        self.combine = rule;
    }

    /// Every row, in code order.
    pub fn rows(&self) -> impl Iterator<Item = (ActionUnit, &[MuscleWeight])> {
        self.rows.iter().map(|(&au, row)| (au, row.as_slice()))
    }

    /// Muscle status and rigid status for a set of intensities (see the module docs).
    pub fn status(&self, intensities: &AuIntensities) -> (MuscleStatus, RigidStatus) {
        (self.muscle_status(intensities), rigid_status(intensities))
    }

    /// The muscle part of [`MuscleTable::status`].
    pub fn muscle_status(&self, intensities: &AuIntensities) -> MuscleStatus {
        let mut status = MuscleStatus::new();
        let mut last: Option<ActionUnit> = None;
        for (au, _, _) in intensities.iter() {
            if last == Some(au) {
                continue;
            }
            last = Some(au);
            // One action's demand per channel: the larger over the sides that reach it.
            let mut demands: BTreeMap<(Muscle, Side), f32> = BTreeMap::new();
            for side in Side::BOTH {
                let i = intensities.on_side(au, side);
                if i <= 0.0 {
                    continue;
                }
                for m in self.row(au) {
                    let target = match m.side {
                        WeightSide::Same => side,
                        WeightSide::Opposite => side.opposite(),
                    };
                    let key = (m.muscle, if m.muscle.is_midline() { Side::Left } else { target });
                    let d = demands.entry(key).or_insert(0.0);
                    *d = d.max(m.weight * i);
                }
            }
            for ((muscle, side), d) in demands {
                let acc = status.get(muscle, side);
                status.set(muscle, side, self.combine.combine(acc, d));
            }
        }
        status
    }

    /// The built-in table with the overrides of a JSON document applied (see the module docs).
    pub fn from_json_str(text: &str) -> Result<MuscleTable, JsonError> {
        let mut table = MuscleTable::default();
        table.apply_json_str(text)?;
        Ok(table)
    }

    /// Reads an override file onto the built-in table.
    pub fn load(path: &Path) -> Result<MuscleTable, JsonError> {
        MuscleTable::from_json_str(&json::read_file(DOC, path)?)
    }

    /// Applies the overrides of a JSON document to this table. On error the table is unchanged.
    pub fn apply_json_str(&mut self, text: &str) -> Result<(), JsonError> {
        let value = json::parse_value(DOC, text)?;
        let top = json::object(DOC, "", &value)?;
        json::deny_unknown(DOC, "", top, &["combine", "aus"])?;
        let mut next = self.clone();
        if let Some(rule) = top.get("combine") {
            next.combine = json::from_value(DOC, "combine", rule)?;
        }
        if let Some(aus) = top.get("aus") {
            for (key, row_value) in json::object(DOC, "aus", aus)? {
                let path = format!("aus.\"{key}\"");
                let au = key
                    .trim()
                    .parse::<u8>()
                    .ok()
                    .and_then(ActionUnit::new)
                    .ok_or_else(|| json::field(DOC, &path, "not a FACS action unit number"))?;
                let items = row_value.as_array().ok_or_else(|| {
                    json::field(
                        DOC,
                        &path,
                        format!("expected an array, found {}", json::kind(row_value)),
                    )
                })?;
                let mut row = Vec::with_capacity(items.len());
                for (k, item) in items.iter().enumerate() {
                    row.push(parse_weight(&format!("{path}[{k}]"), item)?);
                }
                next.rows.insert(au, row);
            }
        }
        *self = next;
        Ok(())
    }

    /// The whole table as a JSON document in the override format (every row listed).
    pub fn to_json_string(&self) -> String {
        let aus: serde_json::Map<String, Value> = self
            .rows
            .iter()
            .map(|(au, row)| {
                (
                    au.number().to_string(),
                    serde_json::to_value(row).unwrap_or(Value::Null),
                )
            })
            .collect();
        let doc = serde_json::json!({
            "combine": self.combine,
            "aus": Value::Object(aus),
        });
        serde_json::to_string_pretty(&doc).unwrap_or_default()
    }
}

fn parse_weight(path: &str, item: &Value) -> Result<MuscleWeight, JsonError> {
    let map = json::object(DOC, path, item)?;
    json::deny_unknown(DOC, path, map, &["muscle", "weight", "side"])?;
    let get = |key: &str| {
        map.get(key)
            .ok_or_else(|| json::field(DOC, &json::join(path, key), "missing field"))
    };
    let muscle_path = json::join(path, "muscle");
    let muscle: Muscle = match get("muscle")? {
        Value::String(s) => s.parse().map_err(|e| json::field(DOC, &muscle_path, format!("{e}")))?,
        other => {
            return Err(json::field(
                DOC,
                &muscle_path,
                format!("expected a muscle name, found {}", json::kind(other)),
            ));
        }
    };
    let weight_path = json::join(path, "weight");
    let weight = get("weight")?
        .as_f64()
        .filter(|v| (0.0..=1.0).contains(v))
        .ok_or_else(|| json::field(DOC, &weight_path, "expected a number in [0, 1]"))? as f32;
    let side = match map.get("side") {
        Some(v) => json::from_value(DOC, &json::join(path, "side"), v)?,
        None => WeightSide::Same,
    };
    Ok(MuscleWeight { muscle, weight, side })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalogue::AuKind;
    use crate::muscle::Laterality;

    fn au(n: u8) -> ActionUnit {
        ActionUnit::new(n).expect("known AU")
    }

    fn intensities(items: &[(u8, Laterality, f32)]) -> AuIntensities {
        let mut i = AuIntensities::new();
        for &(n, lat, v) in items {
            i.set(au(n), lat, v);
        }
        i
    }

    #[test]
    fn every_contraction_with_rig_muscles_has_a_row_within_its_catalogue_muscles() {
        let table = MuscleTable::default();
        for a in ActionUnit::all() {
            let info = a.info();
            for m in table.row(a) {
                assert!(info.muscles.contains(&m.muscle), "AU {a}: {m:?} not in catalogue");
                assert!(m.weight > 0.0 && m.weight <= 1.0);
            }
            if info.kind == AuKind::Contraction && !info.muscles.is_empty() {
                assert!(!table.row(a).is_empty(), "AU {a} has muscles but no row");
            }
        }
    }

    #[test]
    fn au_4_drives_corrugator_depressor_and_procerus_in_proportion() {
        let s = MuscleTable::default().muscle_status(&intensities(&[(4, Laterality::Both, 1.0)]));
        // Each muscle at its weight (probabilistic-or of one demand, exact to f32 rounding).
        for (m, side, w) in [
            (Muscle::CorrugatorSupercilii, Side::Left, 1.0),
            (Muscle::DepressorSupercilii, Side::Right, 0.45),
            (Muscle::Procerus, Side::Left, 0.35),
        ] {
            assert!((s.get(m, side) - w).abs() < 1.0e-6, "{m:?}: {} not {w}", s.get(m, side));
        }
    }

    #[test]
    fn one_sided_score_moves_only_that_side() {
        let s = MuscleTable::default().muscle_status(&intensities(&[(12, Laterality::Left, 0.8)]));
        assert_eq!(s.get(Muscle::ZygomaticusMajor, Side::Left), 0.8);
        assert_eq!(s.get(Muscle::ZygomaticusMajor, Side::Right), 0.0);
    }

    #[test]
    fn jaw_sideways_uses_the_opposite_lateral_pterygoid() {
        let s = MuscleTable::default().muscle_status(&intensities(&[(30, Laterality::Left, 1.0)]));
        assert_eq!(s.get(Muscle::LateralPterygoid, Side::Right), 1.0);
        assert_eq!(s.get(Muscle::LateralPterygoid, Side::Left), 0.0);
    }

    #[test]
    fn demands_on_one_muscle_combine_by_probabilistic_or() {
        let table = MuscleTable::default();
        let s = table.muscle_status(&intensities(&[
            (23, Laterality::Both, 0.5),
            (24, Laterality::Both, 0.5),
        ]));
        let (d23, d24) = (0.9f32 * 0.5, 1.0f32 * 0.5);
        let expected = 1.0 - (1.0 - d23) * (1.0 - d24);
        let got = s.get(Muscle::OrbicularisOris, Side::Left);
        assert!((got - expected).abs() < 1e-6, "{got} vs {expected}");
        assert!(got > d23.max(d24) && got <= 1.0);
    }

    #[test]
    fn bilateral_action_demands_a_midline_muscle_once() {
        let s = MuscleTable::default().muscle_status(&intensities(&[(24, Laterality::Both, 0.5)]));
        assert_eq!(s.get(Muscle::OrbicularisOris, Side::Left), 0.5);
    }

    #[test]
    fn max_and_sum_rules_differ_as_documented() {
        let mut table = MuscleTable::default();
        let i = intensities(&[(23, Laterality::Both, 1.0), (24, Laterality::Both, 0.5)]);
        table.set_combine_rule(CombineRule::Max);
        assert_eq!(table.muscle_status(&i).get(Muscle::OrbicularisOris, Side::Left), 0.9);
        table.set_combine_rule(CombineRule::Sum);
        assert_eq!(table.muscle_status(&i).get(Muscle::OrbicularisOris, Side::Left), 1.0);
    }

    #[test]
    fn json_override_replaces_listed_rows_only() {
        let text = r#"{"combine": "max", "aus": {"12": [{"muscle": "zygomaticus_major", "weight": 0.5},
                      {"muscle": "risorius", "weight": 0.2}]}}"#;
        let table = MuscleTable::from_json_str(text).expect("valid");
        assert_eq!(table.combine_rule(), CombineRule::Max);
        assert_eq!(table.row(au(12)).len(), 2);
        assert_eq!(table.row(au(6)), MuscleTable::default().row(au(6)));
    }

    #[test]
    fn json_round_trips_the_whole_table() {
        let table = MuscleTable::default();
        let back = MuscleTable::from_json_str(&table.to_json_string()).expect("valid");
        assert_eq!(back, table);
    }

    #[test]
    fn bad_override_files_name_the_field() {
        let cases = [
            (
                r#"{"aus": {"12": [{"muscle": "zygomatic", "weight": 1}]}}"#,
                "aus.\"12\"[0].muscle",
            ),
            (
                r#"{"aus": {"12": [{"muscle": "risorius", "weight": 2}]}}"#,
                "aus.\"12\"[0].weight",
            ),
            (r#"{"aus": {"3": []}}"#, "aus.\"3\""),
            (r#"{"aus": {"12": [{"muscle": "risorius"}]}}"#, "aus.\"12\"[0].weight"),
            (
                r#"{"aus": {"12": [{"muscle": "risorius", "weight": 1, "x": 0}]}}"#,
                "aus.\"12\"[0].x",
            ),
            (r#"{"aus": {"12": {}}}"#, "aus.\"12\""),
            (r#"{"combine": "mean"}"#, "combine"),
            (r#"{"muscles": {}}"#, "muscles"),
        ];
        for (text, path) in cases {
            match MuscleTable::from_json_str(text) {
                Err(JsonError::Field { path: p, .. }) => assert_eq!(p, path, "{text}"),
                other => panic!("{text}: expected a field error, got {other:?}"),
            }
        }
        match MuscleTable::from_json_str("{\n  \"aus\": ") {
            Err(JsonError::Syntax { line, .. }) => assert_eq!(line, 2),
            other => panic!("expected a syntax error, got {other:?}"),
        }
    }

    #[test]
    fn failed_override_leaves_table_unchanged() {
        let mut table = MuscleTable::default();
        let text = r#"{"combine": "max", "aus": {"12": [{"muscle": "nope", "weight": 1}]}}"#;
        assert!(table.apply_json_str(text).is_err());
        assert_eq!(table, MuscleTable::default());
    }
}
