//! The muscle status of a face (one activation per muscle and side, the paper's second
//! tie-point) and the rigid status (jaw, head, eyes, lids, air) that is not muscle contraction.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

use crate::error::StatusError;
use crate::muscle::{Muscle, Side};

/// One column of a muscle status: a paired muscle on one side, or a midline muscle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Channel {
    /// The muscle.
    pub muscle: Muscle,
    /// The side; `None` for a midline muscle.
    pub side: Option<Side>,
}

impl Channel {
    /// Every channel in CSV order: [`Muscle::ALL`] order, left before right, midline once.
    pub fn all() -> impl Iterator<Item = Channel> {
        Muscle::ALL.iter().flat_map(|&muscle| {
            let sides: &[Option<Side>] = if muscle.is_midline() {
                &[None]
            } else {
                &[Some(Side::Left), Some(Side::Right)]
            };
            sides.iter().map(move |&side| Channel { muscle, side })
        })
    }

    /// The column name: `zygomaticus_major_left`, `zygomaticus_major_right`, `procerus`.
    pub fn name(&self) -> String {
        match self.side {
            None => self.muscle.name().to_string(),
            Some(Side::Left) => format!("{}_left", self.muscle.name()),
            Some(Side::Right) => format!("{}_right", self.muscle.name()),
        }
    }
}

/// The comma-separated header of [`MuscleStatus::csv_row`]: one column per [`Channel`].
pub fn muscle_status_csv_header() -> String {
    Channel::all().map(|c| c.name()).collect::<Vec<_>>().join(",")
}

/// Activation in [0, 1] of every muscle on each side: the muscle status of Platt & Badler.
///
/// Midline muscles (procerus, orbicularis oris) have one activation: [`MuscleStatus::set`] on
/// either side sets it, and both sides read the same value.
///
/// Serialises as a map from [`Channel::name`] to activation; channels missing when reading are 0.
///
/// ```
/// use facs::{Muscle, MuscleStatus, Side, muscle_status_csv_header};
///
/// let mut status = MuscleStatus::new();
/// status.set(Muscle::ZygomaticusMajor, Side::Left, 0.6);
/// let header = muscle_status_csv_header();
/// let row = status.csv_row();
/// assert_eq!(header.split(',').count(), row.split(',').count());
/// assert_eq!(MuscleStatus::from_csv_row(&row)?, status);
/// # Ok::<(), facs::StatusError>(())
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "BTreeMap<String, f32>", into = "BTreeMap<String, f32>")]
pub struct MuscleStatus {
    activation: Vec<[f32; 2]>,
}

impl Default for MuscleStatus {
    fn default() -> Self {
        MuscleStatus {
            activation: vec![[0.0; 2]; Muscle::COUNT],
        }
    }
}

impl MuscleStatus {
    /// Every muscle relaxed.
    pub fn new() -> MuscleStatus {
        MuscleStatus::default()
    }

    /// The activation of a muscle on a side.
    pub fn get(&self, muscle: Muscle, side: Side) -> f32 {
        self.activation
            .get(muscle.index())
            .map_or(0.0, |pair| pair[side.index()])
    }

    /// Sets the activation of a muscle on a side, clamped to [0, 1] (NaN becomes 0).
    /// For a midline muscle both sides are set.
    pub fn set(&mut self, muscle: Muscle, side: Side, activation: f32) {
        let v = if activation.is_nan() {
            0.0
        } else {
            activation.clamp(0.0, 1.0)
        };
        if let Some(pair) = self.activation.get_mut(muscle.index()) {
            if muscle.is_midline() {
                *pair = [v, v];
            } else {
                pair[side.index()] = v;
            }
        }
    }

    /// Sets a muscle on both sides.
    pub fn set_both(&mut self, muscle: Muscle, activation: f32) {
        self.set(muscle, Side::Left, activation);
        self.set(muscle, Side::Right, activation);
    }

    /// The value of one channel.
    pub fn channel(&self, channel: Channel) -> f32 {
        self.get(channel.muscle, channel.side.unwrap_or(Side::Left))
    }

    /// Every channel with its activation, in CSV order.
    pub fn iter(&self) -> impl Iterator<Item = (Channel, f32)> + '_ {
        Channel::all().map(move |c| (c, self.channel(c)))
    }

    /// Whether every muscle is relaxed.
    pub fn is_relaxed(&self) -> bool {
        self.activation.iter().all(|p| p[0] == 0.0 && p[1] == 0.0)
    }

    /// The status a fraction `t` (clamped to [0, 1]) of the way from `self` to `target`: the
    /// paper applies a change in n increments, `t = k / n`.
    pub fn lerp(&self, target: &MuscleStatus, t: f32) -> MuscleStatus {
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        let mut out = MuscleStatus::new();
        for (c, a) in self.iter() {
            let b = target.channel(c);
            out.set(c.muscle, c.side.unwrap_or(Side::Left), a + (b - a) * t);
        }
        out
    }

    /// The largest change of any channel between two statuses.
    pub fn max_difference(&self, other: &MuscleStatus) -> f32 {
        self.iter()
            .map(|(c, a)| (a - other.channel(c)).abs())
            .fold(0.0, f32::max)
    }

    /// One CSV row under [`muscle_status_csv_header`]; values are written so that they read back
    /// exactly.
    pub fn csv_row(&self) -> String {
        let mut row = String::new();
        for (i, (_, v)) in self.iter().enumerate() {
            if i > 0 {
                row.push(',');
            }
            let _ = write!(row, "{v}");
        }
        row
    }

    /// Reads a row written by [`MuscleStatus::csv_row`].
    pub fn from_csv_row(row: &str) -> Result<MuscleStatus, StatusError> {
        let fields: Vec<&str> = row.trim_end_matches(['\r', '\n']).split(',').collect();
        let channels: Vec<Channel> = Channel::all().collect();
        if fields.len() != channels.len() {
            return Err(StatusError::FieldCount {
                expected: channels.len(),
                found: fields.len(),
            });
        }
        let mut out = MuscleStatus::new();
        for (c, field) in channels.iter().zip(fields) {
            let bad = || StatusError::BadValue {
                column: c.name(),
                value: field.to_string(),
            };
            let v: f32 = field.trim().parse().map_err(|_| bad())?;
            if !(0.0..=1.0).contains(&v) {
                return Err(bad());
            }
            out.set(c.muscle, c.side.unwrap_or(Side::Left), v);
        }
        Ok(out)
    }
}

impl From<MuscleStatus> for BTreeMap<String, f32> {
    fn from(s: MuscleStatus) -> Self {
        s.iter().map(|(c, v)| (c.name(), v)).collect()
    }
}

impl TryFrom<BTreeMap<String, f32>> for MuscleStatus {
    type Error = StatusError;

    fn try_from(map: BTreeMap<String, f32>) -> Result<Self, Self::Error> {
        let channels: Vec<Channel> = Channel::all().collect();
        let mut out = MuscleStatus::new();
        for (name, v) in map {
            let c = channels
                .iter()
                .find(|c| c.name() == name)
                .ok_or_else(|| StatusError::UnknownChannel(name.clone()))?;
            if !(0.0..=1.0).contains(&v) {
                return Err(StatusError::BadValue {
                    column: name,
                    value: v.to_string(),
                });
            }
            out.set(c.muscle, c.side.unwrap_or(Side::Left), v);
        }
        Ok(out)
    }
}

/// A value for each side of the face.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PerSide {
    /// The subject's left.
    pub left: f32,
    /// The subject's right.
    pub right: f32,
}

impl PerSide {
    /// The value on one side.
    pub fn get(&self, side: Side) -> f32 {
        match side {
            Side::Left => self.left,
            Side::Right => self.right,
        }
    }

    /// Sets the value on one side.
    pub fn set(&mut self, side: Side, value: f32) {
        match side {
            Side::Left => self.left = value,
            Side::Right => self.right = value,
        }
    }
}

/// What the face does that is not a muscle contraction: relaxations, rigid motion of the jaw,
/// head and eyes, lid closure and air. The face crate turns these into kinematics.
///
/// Directions follow the subject: positive yaw turns toward the subject's left.
/// The mapping from action units (intensities i in [0, 1], per side where FACS allows sides):
///
/// | field | range | from |
/// |---|---|---|
/// | `jaw_open` | 0..1 | max(0.5 · i26, i27, 0.55 · i19): AU 26 is the passive drop (about half the gape), 27 the full stretch; showing the tongue (19) drops the jaw a little |
/// | `jaw_thrust` | 0..1 | i29 |
/// | `jaw_sideways` | −1..1 | i30 on the left − i30 on the right (`L30` moves the jaw to the subject's left); a bare `30` has no direction and gives 0 |
/// | `lips_part` | 0..1 | max(i25, i19): the relaxation of orbicularis oris that lets the lips separate (the muscle table adds a little depressor labii inferioris activation as well) |
/// | `head_yaw` | −1..1 | i51 − i52 |
/// | `head_pitch` | −1..1 | i53 − i54 (up positive) |
/// | `head_roll` | −1..1 | i55 − i56 (tilt toward the left shoulder positive) |
/// | `head_forward` | −1..1 | i57 − i58 |
/// | `eyes_yaw` | −1..1 | i61 − i62 |
/// | `eyes_pitch` | −1..1 | i63 − i64 |
/// | `eyes_vergence` | −1..1 | i66 − i65 (cross-eye positive, walleye negative) |
/// | `eyelid_closure` | 0..1 per side | max(0.35 · i41, 0.65 · i42, i43, 0.5 · i44, i45, i46) |
/// | `cheek_puff` | 0..1 per side | max(i33, i34) |
/// | `cheek_suck` | 0..1 per side | i35 |
/// | `tongue_out` | 0..1 | max(i19, 0.5 · i36, 0.5 · i37) |
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RigidStatus {
    /// Mouth opening by jaw rotation, 1 = widest (AU 27 E).
    pub jaw_open: f32,
    /// Jaw protrusion.
    pub jaw_thrust: f32,
    /// Jaw shift, positive toward the subject's left.
    pub jaw_sideways: f32,
    /// Lips parted by relaxation.
    pub lips_part: f32,
    /// Head turn, positive toward the subject's left.
    pub head_yaw: f32,
    /// Head pitch, positive up.
    pub head_pitch: f32,
    /// Head tilt, positive toward the subject's left shoulder.
    pub head_roll: f32,
    /// Head moved forward (positive) or back.
    pub head_forward: f32,
    /// Gaze turn, positive toward the subject's left.
    pub eyes_yaw: f32,
    /// Gaze pitch, positive up.
    pub eyes_pitch: f32,
    /// Convergence (cross-eye) positive, divergence (walleye) negative.
    pub eyes_vergence: f32,
    /// Upper lid lowered over the eye, 1 = closed.
    pub eyelid_closure: PerSide,
    /// Cheek inflated with air.
    pub cheek_puff: PerSide,
    /// Cheek sucked in.
    pub cheek_suck: PerSide,
    /// Tongue shown.
    pub tongue_out: f32,
}

impl RigidStatus {
    /// The fields as `(column name, value)`, per-side ones as `_left`/`_right`, in CSV order.
    pub fn fields(&self) -> Vec<(&'static str, f32)> {
        vec![
            ("jaw_open", self.jaw_open),
            ("jaw_thrust", self.jaw_thrust),
            ("jaw_sideways", self.jaw_sideways),
            ("lips_part", self.lips_part),
            ("head_yaw", self.head_yaw),
            ("head_pitch", self.head_pitch),
            ("head_roll", self.head_roll),
            ("head_forward", self.head_forward),
            ("eyes_yaw", self.eyes_yaw),
            ("eyes_pitch", self.eyes_pitch),
            ("eyes_vergence", self.eyes_vergence),
            ("eyelid_closure_left", self.eyelid_closure.left),
            ("eyelid_closure_right", self.eyelid_closure.right),
            ("cheek_puff_left", self.cheek_puff.left),
            ("cheek_puff_right", self.cheek_puff.right),
            ("cheek_suck_left", self.cheek_suck.left),
            ("cheek_suck_right", self.cheek_suck.right),
            ("tongue_out", self.tongue_out),
        ]
    }

    /// The comma-separated header of [`RigidStatus::csv_row`].
    pub fn csv_header() -> String {
        RigidStatus::default()
            .fields()
            .iter()
            .map(|(name, _)| *name)
            .collect::<Vec<_>>()
            .join(",")
    }

    /// One CSV row under [`RigidStatus::csv_header`].
    pub fn csv_row(&self) -> String {
        self.fields()
            .iter()
            .map(|(_, v)| v.to_string())
            .collect::<Vec<_>>()
            .join(",")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn midline_muscle_has_one_value_for_both_sides() {
        let mut s = MuscleStatus::new();
        s.set(Muscle::OrbicularisOris, Side::Right, 0.7);
        assert_eq!(s.get(Muscle::OrbicularisOris, Side::Left), 0.7);
        s.set(Muscle::Mentalis, Side::Right, 0.4);
        assert_eq!(s.get(Muscle::Mentalis, Side::Left), 0.0);
    }

    #[test]
    fn activations_are_clamped_to_unit_interval() {
        let mut s = MuscleStatus::new();
        s.set(Muscle::ZygomaticusMajor, Side::Left, 1.7);
        s.set(Muscle::ZygomaticusMajor, Side::Right, -0.2);
        assert_eq!(s.get(Muscle::ZygomaticusMajor, Side::Left), 1.0);
        assert_eq!(s.get(Muscle::ZygomaticusMajor, Side::Right), 0.0);
    }

    #[test]
    fn csv_header_has_one_column_per_channel_with_midline_once() {
        let header = muscle_status_csv_header();
        let cols: Vec<&str> = header.split(',').collect();
        let paired = Muscle::ALL.iter().filter(|m| !m.is_midline()).count();
        let midline = Muscle::ALL.len() - paired;
        assert_eq!(cols.len(), 2 * paired + midline);
        assert_eq!(cols[0], "frontalis_medial_left");
        assert!(cols.contains(&"procerus") && !cols.contains(&"procerus_left"));
    }

    #[test]
    fn csv_row_reads_back_exactly() {
        let mut s = MuscleStatus::new();
        s.set(Muscle::ZygomaticusMajor, Side::Left, 0.123_456_7);
        s.set(Muscle::Procerus, Side::Left, 1.0 / 3.0);
        let back = MuscleStatus::from_csv_row(&s.csv_row()).expect("reads");
        assert_eq!(back, s);
        assert!(matches!(
            MuscleStatus::from_csv_row("0.5"),
            Err(StatusError::FieldCount { .. })
        ));
        let bad = s.csv_row().replacen('0', "x", 1);
        assert!(matches!(
            MuscleStatus::from_csv_row(&bad),
            Err(StatusError::BadValue { ref column, .. }) if column == "frontalis_medial_left"
        ));
    }

    #[test]
    fn serde_round_trips_and_rejects_unknown_channels() {
        let mut s = MuscleStatus::new();
        s.set(Muscle::Buccinator, Side::Right, 0.25);
        let json = serde_json::to_string(&s).expect("json");
        assert!(json.contains("\"buccinator_right\":0.25"));
        assert_eq!(serde_json::from_str::<MuscleStatus>(&json).expect("json"), s);
        assert!(serde_json::from_str::<MuscleStatus>(r#"{"nose":0.1}"#).is_err());
        assert_eq!(
            serde_json::from_str::<MuscleStatus>("{}").expect("json"),
            MuscleStatus::new()
        );
    }

    #[test]
    fn lerp_moves_a_fraction_of_the_way() {
        let a = MuscleStatus::new();
        let mut b = MuscleStatus::new();
        b.set(Muscle::FrontalisMedial, Side::Left, 0.8);
        let half = a.lerp(&b, 0.5);
        assert!((half.get(Muscle::FrontalisMedial, Side::Left) - 0.4).abs() < 1e-6);
        assert!((a.max_difference(&b) - 0.8).abs() < 1e-6);
    }

    #[test]
    fn rigid_csv_header_matches_row_length() {
        let header = RigidStatus::csv_header();
        let row = RigidStatus::default().csv_row();
        assert_eq!(header.split(',').count(), row.split(',').count());
    }
}
