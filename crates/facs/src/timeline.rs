//! Timelines: action-unit events with onset, apex and offset (and sampled tracks, such as
//! tracked video gives), sampled at any time or frame rate to intensities and muscle status.
//!
//! # Sampling
//!
//! An [`Event`] rises from 0 at `onset` to its peak at `apex_start` along its `ease_in` curve,
//! holds the peak until `apex_end`, and falls back to 0 at `offset` along `ease_out` (applied as
//! 1 − curve). Each event keeps its own times, so events overlap and run at different rates.
//! A [`Track`] is a list of (time, value) samples, linearly interpolated, 0 outside its span.
//! Where several events or tracks drive the same action on the same side at once, the largest
//! value wins: an action does not add to itself.
//!
//! # JSON format (version 1)
//!
//! ```json
//! {
//!   "version": 1,
//!   "events": [
//!     { "au": 12, "side": "both", "peak": "C",
//!       "onset": 0.0, "apex_start": 0.5, "apex_end": 2.5, "offset": 3.0,
//!       "ease_in": "smoothstep", "ease_out": "linear" }
//!   ],
//!   "tracks": [
//!     { "au": 45, "side": "left", "times": [1.0, 1.1, 1.2], "values": [0.0, 1.0, 0.0] }
//!   ]
//! }
//! ```
//!
//! - Times are seconds, `onset <= apex_start <= apex_end <= offset`, all finite and >= 0.
//! - `au` is a FACS code number; `side` is `both` (default), `left`, `right` or `unilateral`
//!   and must be `both` for codes FACS scores bilaterally.
//! - `peak` is a letter `"A"`-`"E"` (resolved through the [`IntensityScale`] when sampled) or a
//!   number in [0, 1].
//! - `ease_in`/`ease_out` are `linear`, `smoothstep` (default), `ease_in` or `ease_out`.
//! - Track `times` rise strictly; `values` are in [0, 1] and as many as `times`.
//! - `version`, `events` and `tracks` are optional; other fields are errors naming the field.

use std::path::Path;

use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::catalogue::ActionUnit;
use crate::error::{JsonError, TimelineError};
use crate::intensities::AuIntensities;
use crate::intensity::{Intensity, IntensityScale};
use crate::json;
use crate::muscle::Laterality;
use crate::notation::AuSet;
use crate::status::{MuscleStatus, RigidStatus};
use crate::table::MuscleTable;

const DOC: &str = "timeline";

/// The shape of a rise or fall, from 0 to 1 over the phase.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Ease {
    /// Constant rate.
    Linear,
    /// Slow at both ends: 3u² − 2u³.
    #[default]
    Smoothstep,
    /// Slow start: u².
    EaseIn,
    /// Slow end: 1 − (1 − u)².
    EaseOut,
}

impl Ease {
    /// The curve at `u`, clamped to [0, 1].
    pub fn apply(self, u: f32) -> f32 {
        let u = if u.is_nan() { 0.0 } else { u.clamp(0.0, 1.0) };
        match self {
            Ease::Linear => u,
            Ease::Smoothstep => u * u * (3.0 - 2.0 * u),
            Ease::EaseIn => u * u,
            Ease::EaseOut => 1.0 - (1.0 - u) * (1.0 - u),
        }
    }
}

/// An event's peak: a FACS letter or an activation.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Peak {
    /// A letter, resolved through the intensity scale.
    Letter(Intensity),
    /// An activation in [0, 1].
    Value(f32),
}

impl Peak {
    /// The activation under a scale.
    pub fn value(self, scale: &IntensityScale) -> f32 {
        match self {
            Peak::Letter(l) => scale.value(Some(l)),
            Peak::Value(v) => v.clamp(0.0, 1.0),
        }
    }
}

/// One action: onset, apex and offset in seconds. Build with [`Event::new`] to have it checked.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Event {
    /// The action unit.
    pub au: ActionUnit,
    /// Which side(s).
    #[serde(default)]
    pub side: Laterality,
    /// Intensity at the apex.
    pub peak: Peak,
    /// Start of the rise, seconds.
    pub onset: f64,
    /// Peak reached, seconds.
    pub apex_start: f64,
    /// Fall begins, seconds.
    pub apex_end: f64,
    /// Back to neutral, seconds.
    pub offset: f64,
    /// Curve of the rise.
    #[serde(default)]
    pub ease_in: Ease,
    /// Curve of the fall (applied as 1 − curve).
    #[serde(default)]
    pub ease_out: Ease,
}

impl Event {
    /// A checked event with smoothstep rise and fall.
    pub fn new(
        au: ActionUnit,
        side: Laterality,
        peak: Peak,
        onset: f64,
        apex_start: f64,
        apex_end: f64,
        offset: f64,
    ) -> Result<Event, TimelineError> {
        let e = Event {
            au,
            side,
            peak,
            onset,
            apex_start,
            apex_end,
            offset,
            ease_in: Ease::default(),
            ease_out: Ease::default(),
        };
        e.check().map_err(|(_, reason)| TimelineError::InvalidEvent {
            au: au.number(),
            reason,
        })?;
        Ok(e)
    }

    /// The same event with other ease curves.
    pub fn with_ease(self, ease_in: Ease, ease_out: Ease) -> Event {
        Event {
            ease_in,
            ease_out,
            ..self
        }
    }

    /// The field at fault and why, if the event is invalid.
    fn check(&self) -> Result<(), (&'static str, &'static str)> {
        let times = [
            ("onset", self.onset),
            ("apex_start", self.apex_start),
            ("apex_end", self.apex_end),
            ("offset", self.offset),
        ];
        for (name, t) in times {
            if !t.is_finite() || t < 0.0 {
                return Err((name, "must be a finite time in seconds, at least 0"));
            }
        }
        for pair in times.windows(2) {
            if let [(_, a), (name, b)] = pair
                && b < a
            {
                return Err((
                    name,
                    "times must not decrease: onset <= apex_start <= apex_end <= offset",
                ));
            }
        }
        if let Peak::Value(v) = self.peak
            && !(0.0..=1.0).contains(&v)
        {
            return Err(("peak", "must be a letter A-E or a number in [0, 1]"));
        }
        if self.side != Laterality::Both && !self.au.info().unilateral {
            return Err(("side", "this action cannot be scored on one side"));
        }
        Ok(())
    }

    /// Fraction of the peak reached at time `t` (seconds), in [0, 1].
    pub fn envelope(&self, t: f64) -> f32 {
        if t.is_nan() || t < self.onset || t > self.offset {
            return 0.0;
        }
        if t < self.apex_start {
            let u = (t - self.onset) / (self.apex_start - self.onset);
            return self.ease_in.apply(u as f32);
        }
        if t <= self.apex_end {
            return 1.0;
        }
        if t >= self.offset {
            return 0.0;
        }
        let u = (t - self.apex_end) / (self.offset - self.apex_end);
        1.0 - self.ease_out.apply(u as f32)
    }

    /// The action's activation at time `t`.
    pub fn value(&self, t: f64, scale: &IntensityScale) -> f32 {
        self.peak.value(scale) * self.envelope(t)
    }
}

/// Sampled values of one action over time, linearly interpolated.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Track {
    /// The action unit.
    pub au: ActionUnit,
    /// Which side(s).
    #[serde(default)]
    pub side: Laterality,
    /// Sample times, seconds, strictly rising.
    pub times: Vec<f64>,
    /// Activations in [0, 1], one per time.
    pub values: Vec<f32>,
}

impl Track {
    /// A checked track.
    pub fn new(au: ActionUnit, side: Laterality, times: Vec<f64>, values: Vec<f32>) -> Result<Track, TimelineError> {
        let track = Track {
            au,
            side,
            times,
            values,
        };
        track.check().map_err(|(_, reason)| TimelineError::InvalidTrack {
            au: au.number(),
            reason,
        })?;
        Ok(track)
    }

    fn check(&self) -> Result<(), (&'static str, &'static str)> {
        if self.times.len() != self.values.len() {
            return Err(("values", "must have as many entries as times"));
        }
        if self.times.iter().any(|t| !t.is_finite() || *t < 0.0) {
            return Err(("times", "must be finite times in seconds, at least 0"));
        }
        if self.times.windows(2).any(|w| w[1] <= w[0]) {
            return Err(("times", "must rise strictly"));
        }
        if self.values.iter().any(|v| !(0.0..=1.0).contains(v)) {
            return Err(("values", "must be activations in [0, 1]"));
        }
        if self.side != Laterality::Both && !self.au.info().unilateral {
            return Err(("side", "this action cannot be scored on one side"));
        }
        Ok(())
    }

    /// The interpolated value at `t`; 0 before the first and after the last sample.
    pub fn value(&self, t: f64) -> f32 {
        let (Some(&first), Some(&last)) = (self.times.first(), self.times.last()) else {
            return 0.0;
        };
        if t.is_nan() || t < first || t > last {
            return 0.0;
        }
        let k = self.times.partition_point(|&s| s <= t);
        // k >= 1 because t >= first.
        let i = k.saturating_sub(1);
        let (Some(&t0), Some(&v0)) = (self.times.get(i), self.values.get(i)) else {
            return 0.0;
        };
        match (self.times.get(i + 1), self.values.get(i + 1)) {
            (Some(&t1), Some(&v1)) if t1 > t0 => v0 + (v1 - v0) * ((t - t0) / (t1 - t0)) as f32,
            _ => v0,
        }
    }
}

/// Events and tracks over time. See the module docs for sampling and the JSON format.
///
/// ```
/// use facs::{ActionUnit, IntensityScale, Laterality, Timeline};
///
/// let json = r#"{"events": [{"au": 12, "peak": "E",
///     "onset": 0.0, "apex_start": 0.5, "apex_end": 1.5, "offset": 2.0}]}"#;
/// let timeline = Timeline::from_json_str(json)?;
/// let scale = IntensityScale::default();
/// let smile = ActionUnit::new(12).unwrap();
/// assert_eq!(timeline.sample(1.0, &scale).get(smile, Laterality::Both), 1.0);
/// assert_eq!(timeline.frame_times(25.0).count(), 51);
/// # Ok::<(), facs::JsonError>(())
/// ```
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Timeline {
    /// Format version, 1.
    pub version: u32,
    /// The events.
    pub events: Vec<Event>,
    /// The sampled tracks.
    pub tracks: Vec<Track>,
}

impl Default for Timeline {
    fn default() -> Self {
        Timeline::new()
    }
}

impl Timeline {
    /// An empty timeline.
    pub fn new() -> Timeline {
        Timeline {
            version: 1,
            events: Vec::new(),
            tracks: Vec::new(),
        }
    }

    /// Adds an event.
    pub fn push_event(&mut self, event: Event) {
        self.events.push(event);
    }

    /// Adds one event per score of a set, all with the same times (a whole expression at once).
    /// Letters become [`Peak::Letter`]; unlettered scores peak at the scale's `unscored` value.
    pub fn push_au_set(&mut self, set: &AuSet, scale: &IntensityScale, times: [f64; 4]) -> Result<(), TimelineError> {
        let [onset, apex_start, apex_end, offset] = times;
        let mut events = Vec::with_capacity(set.len());
        for s in set {
            let peak = match s.intensity {
                Some(letter) => Peak::Letter(letter),
                None => Peak::Value(scale.unscored),
            };
            events.push(Event::new(
                s.au,
                s.laterality,
                peak,
                onset,
                apex_start,
                apex_end,
                offset,
            )?);
        }
        self.events.extend(events);
        Ok(())
    }

    /// Adds a track.
    pub fn push_track(&mut self, track: Track) {
        self.tracks.push(track);
    }

    /// The end of the last event or track, seconds (0 when empty).
    pub fn duration(&self) -> f64 {
        let events = self.events.iter().map(|e| e.offset);
        let tracks = self.tracks.iter().filter_map(|t| t.times.last().copied());
        events.chain(tracks).fold(0.0, f64::max)
    }

    /// Action-unit intensities at time `t` seconds.
    pub fn sample(&self, t: f64, scale: &IntensityScale) -> AuIntensities {
        let mut out = AuIntensities::new();
        for e in &self.events {
            out.raise(e.au, e.side, e.value(t, scale));
        }
        for tr in &self.tracks {
            out.raise(tr.au, tr.side, tr.value(t));
        }
        out
    }

    /// Muscle and rigid status at time `t` seconds.
    pub fn sample_status(&self, t: f64, table: &MuscleTable, scale: &IntensityScale) -> (MuscleStatus, RigidStatus) {
        table.status(&self.sample(t, scale))
    }

    /// The frame times at `fps` from 0 through [`Timeline::duration`]: frame k is at k / fps.
    /// Empty for a rate that is not a positive finite number.
    pub fn frame_times(&self, fps: f64) -> impl Iterator<Item = f64> + use<> {
        let count = if fps.is_finite() && fps > 0.0 {
            let n = (self.duration() * fps).floor();
            if n.is_finite() && n < u64::MAX as f64 {
                n as u64 + 1
            } else {
                0
            }
        } else {
            0
        };
        (0..count).map(move |k| k as f64 / fps)
    }

    /// Samples every frame at `fps`: `(time, intensities)` per frame.
    pub fn sample_frames<'a>(
        &'a self,
        fps: f64,
        scale: &'a IntensityScale,
    ) -> impl Iterator<Item = (f64, AuIntensities)> + 'a {
        self.frame_times(fps).map(move |t| (t, self.sample(t, scale)))
    }

    /// Reads the JSON format of the module docs, checking every field.
    pub fn from_json_str(text: &str) -> Result<Timeline, JsonError> {
        let value = json::parse_value(DOC, text)?;
        let top = json::object(DOC, "", &value)?;
        json::deny_unknown(DOC, "", top, &["version", "events", "tracks"])?;
        let mut timeline = Timeline::new();
        if let Some(v) = top.get("version")
            && v.as_u64() != Some(1)
        {
            return Err(json::field(DOC, "version", "only version 1 is known"));
        }
        for (k, item) in array(top.get("events"), "events")?.iter().enumerate() {
            let path = format!("events[{k}]");
            check_fields(&path, item, EVENT_FIELDS, EVENT_REQUIRED)?;
            let event: Event = json::from_value(DOC, &path, item)?;
            event
                .check()
                .map_err(|(name, why)| json::field(DOC, &json::join(&path, name), why))?;
            timeline.events.push(event);
        }
        for (k, item) in array(top.get("tracks"), "tracks")?.iter().enumerate() {
            let path = format!("tracks[{k}]");
            check_fields(&path, item, TRACK_FIELDS, TRACK_REQUIRED)?;
            let track: Track = json::from_value(DOC, &path, item)?;
            track
                .check()
                .map_err(|(name, why)| json::field(DOC, &json::join(&path, name), why))?;
            timeline.tracks.push(track);
        }
        Ok(timeline)
    }

    /// Reads a timeline file.
    pub fn load(path: &Path) -> Result<Timeline, JsonError> {
        Timeline::from_json_str(&json::read_file(DOC, path)?)
    }

    /// The timeline as pretty JSON in the documented format.
    pub fn to_json_string(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }
}

fn array<'a>(value: Option<&'a Value>, path: &str) -> Result<&'a [Value], JsonError> {
    match value {
        None => Ok(&[]),
        Some(Value::Array(items)) => Ok(items),
        Some(other) => Err(json::field(
            DOC,
            path,
            format!("expected an array, found {}", json::kind(other)),
        )),
    }
}

const EVENT_FIELDS: &[&str] = &[
    "au",
    "side",
    "peak",
    "onset",
    "apex_start",
    "apex_end",
    "offset",
    "ease_in",
    "ease_out",
];
const EVENT_REQUIRED: &[&str] = &["au", "peak", "onset", "apex_start", "apex_end", "offset"];
const TRACK_FIELDS: &[&str] = &["au", "side", "times", "values"];
const TRACK_REQUIRED: &[&str] = &["au", "times", "values"];

/// Checks each field of an event or track on its own, so an error names the exact field
/// (`events[2].side`) rather than the whole event.
fn check_fields(path: &str, item: &Value, allowed: &[&str], required: &[&str]) -> Result<(), JsonError> {
    let map = json::object(DOC, path, item)?;
    json::deny_unknown(DOC, path, map, allowed)?;
    if let Some(missing) = required.iter().find(|k| !map.contains_key(**k)) {
        return Err(json::field(DOC, &json::join(path, missing), "missing field"));
    }
    for (key, value) in map {
        let at = json::join(path, key);
        match key.as_str() {
            "au" => {
                let known = value
                    .as_u64()
                    .and_then(|n| u8::try_from(n).ok())
                    .and_then(ActionUnit::new);
                if known.is_none() {
                    return Err(json::field(DOC, &at, "not a FACS action unit number"));
                }
            }
            "side" => {
                json::from_value::<Laterality>(DOC, &at, value)?;
            }
            "peak" => {
                if json::from_value::<Peak>(DOC, &at, value).is_err() {
                    return Err(json::field(
                        DOC,
                        &at,
                        "expected a letter \"A\"-\"E\" or a number in [0, 1]",
                    ));
                }
            }
            "ease_in" | "ease_out" => {
                json::from_value::<Ease>(DOC, &at, value)?;
            }
            "times" => {
                json::from_value::<Vec<f64>>(DOC, &at, value)?;
            }
            "values" => {
                json::from_value::<Vec<f32>>(DOC, &at, value)?;
            }
            _ => {
                json::from_value::<f64>(DOC, &at, value)?;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn au(n: u8) -> ActionUnit {
        ActionUnit::new(n).expect("known AU")
    }

    fn event(n: u8, peak: f32, times: [f64; 4]) -> Event {
        Event::new(
            au(n),
            Laterality::Both,
            Peak::Value(peak),
            times[0],
            times[1],
            times[2],
            times[3],
        )
        .expect("valid event")
        .with_ease(Ease::Linear, Ease::Linear)
    }

    #[test]
    fn envelope_rises_holds_and_falls() {
        let e = event(12, 0.8, [1.0, 2.0, 3.0, 5.0]);
        let s = IntensityScale::default();
        assert_eq!(e.value(0.5, &s), 0.0);
        assert!((e.value(1.5, &s) - 0.4).abs() < 1e-6);
        assert_eq!(e.value(2.5, &s), 0.8);
        assert!((e.value(4.0, &s) - 0.4).abs() < 1e-6);
        assert_eq!(e.value(5.0, &s), 0.0);
        assert_eq!(e.value(f64::NAN, &s), 0.0);
    }

    #[test]
    fn instant_onset_reaches_peak_at_once() {
        let e = event(12, 1.0, [1.0, 1.0, 2.0, 2.0]);
        assert_eq!(e.envelope(1.0), 1.0);
        assert_eq!(e.envelope(2.0), 1.0);
        assert_eq!(e.envelope(2.0001), 0.0);
    }

    #[test]
    fn ease_curves_start_at_zero_end_at_one_and_smoothstep_is_symmetric() {
        for ease in [Ease::Linear, Ease::Smoothstep, Ease::EaseIn, Ease::EaseOut] {
            assert_eq!(ease.apply(0.0), 0.0);
            assert_eq!(ease.apply(1.0), 1.0);
        }
        assert_eq!(Ease::Smoothstep.apply(0.5), 0.5);
        assert!(Ease::EaseIn.apply(0.5) < 0.5 && Ease::EaseOut.apply(0.5) > 0.5);
    }

    #[test]
    fn overlapping_events_at_different_rates_sample_independently() {
        let mut tl = Timeline::new();
        tl.push_event(event(12, 1.0, [0.0, 1.0, 3.0, 4.0]));
        tl.push_event(event(6, 0.5, [2.0, 2.5, 3.0, 3.2]));
        let s = IntensityScale::default();
        let at = |t| tl.sample(t, &s);
        assert_eq!(at(1.5).get(au(12), Laterality::Both), 1.0);
        assert_eq!(at(1.5).get(au(6), Laterality::Both), 0.0);
        assert!((at(2.25).get(au(6), Laterality::Both) - 0.25).abs() < 1e-6);
        assert_eq!(at(3.0).get(au(6), Laterality::Both), 0.5);
        assert!((at(3.5).get(au(12), Laterality::Both) - 0.5).abs() < 1e-6);
        assert_eq!(at(3.5).get(au(6), Laterality::Both), 0.0);
    }

    #[test]
    fn the_same_action_twice_at_once_takes_the_larger() {
        let mut tl = Timeline::new();
        tl.push_event(event(12, 0.3, [0.0, 0.0, 2.0, 2.0]));
        tl.push_event(event(12, 0.6, [1.0, 1.0, 3.0, 3.0]));
        let s = IntensityScale::default();
        assert_eq!(tl.sample(1.5, &s).get(au(12), Laterality::Both), 0.6);
        assert_eq!(tl.sample(0.5, &s).get(au(12), Laterality::Both), 0.3);
    }

    #[test]
    fn frame_times_cover_the_duration_at_the_rate() {
        let mut tl = Timeline::new();
        tl.push_event(event(12, 1.0, [0.0, 0.5, 1.0, 2.0]));
        let times: Vec<f64> = tl.frame_times(10.0).collect();
        assert_eq!(times.len(), 21);
        assert_eq!(times.last().copied(), Some(2.0));
        assert_eq!(tl.frame_times(0.0).count(), 0);
        assert_eq!(tl.frame_times(f64::NAN).count(), 0);
        let frames: Vec<_> = tl.sample_frames(4.0, &IntensityScale::default()).collect();
        assert_eq!(frames.len(), 9);
        assert_eq!(frames[4].1.get(au(12), Laterality::Both), 1.0);
    }

    #[test]
    fn track_interpolates_linearly_and_is_zero_outside() {
        let tr = Track::new(au(45), Laterality::Left, vec![1.0, 2.0], vec![0.0, 1.0]).expect("valid");
        assert_eq!(tr.value(0.5), 0.0);
        assert!((tr.value(1.25) - 0.25).abs() < 1e-6);
        assert_eq!(tr.value(2.0), 1.0);
        assert_eq!(tr.value(2.5), 0.0);
        assert!(Track::new(au(45), Laterality::Left, vec![2.0, 1.0], vec![0.0, 1.0]).is_err());
        assert!(Track::new(au(26), Laterality::Left, vec![1.0], vec![0.5]).is_err());
    }

    #[test]
    fn sampled_status_reaches_the_muscles() {
        let mut tl = Timeline::new();
        tl.push_event(event(12, 1.0, [0.0, 1.0, 2.0, 3.0]));
        let (m, _) = tl.sample_status(1.5, &MuscleTable::default(), &IntensityScale::default());
        assert_eq!(m.get(crate::Muscle::ZygomaticusMajor, crate::Side::Left), 1.0);
    }

    #[test]
    fn a_whole_expression_can_be_scheduled_at_once() {
        let mut tl = Timeline::new();
        let s = IntensityScale::default();
        let set = AuSet::parse("surprise").expect("valid");
        tl.push_au_set(&set, &s, [0.0, 0.5, 1.0, 1.5]).expect("valid times");
        assert_eq!(tl.events.len(), 4);
        let at_apex = tl.sample(0.75, &s).to_au_set(&s).expect("valid");
        assert_eq!(at_apex.to_string(), "1C+2C+5B+26C");
        assert!(tl.push_au_set(&set, &s, [1.0, 0.5, 1.0, 1.5]).is_err());
        assert_eq!(tl.events.len(), 4);
    }

    #[test]
    fn json_round_trips() {
        let mut tl = Timeline::new();
        tl.push_event(
            Event::new(au(12), Laterality::Left, Peak::Letter(Intensity::C), 0.0, 0.5, 1.0, 1.5).expect("valid"),
        );
        tl.push_track(Track::new(au(6), Laterality::Both, vec![0.0, 1.0], vec![0.0, 0.5]).expect("valid"));
        let back = Timeline::from_json_str(&tl.to_json_string()).expect("valid");
        assert_eq!(back, tl);
    }

    #[test]
    fn bad_timeline_files_name_the_field() {
        let ev = |body: &str| format!(r#"{{"events": [{{"au": 12, "peak": "C", {body}}}]}}"#);
        let times = r#""onset": 0, "apex_start": 1, "apex_end": 2, "offset": 3"#;
        let cases = [
            (ev(r#""onset": 0, "apex_start": 1, "apex_end": 0.5, "offset": 3"#), "events[0].apex_end"),
            (ev(&format!(r#"{times}, "ease_in": "bounce""#)), "events[0].ease_in"),
            (ev(&format!(r#"{times}, "colour": 1"#)), "events[0].colour"),
            (ev(&format!(r#"{times}, "side": "up""#)), "events[0].side"),
            (ev(r#""onset": 0, "apex_start": 1, "apex_end": 2"#), "events[0].offset"),
            (ev(r#""onset": "soon", "apex_start": 1, "apex_end": 2, "offset": 3"#), "events[0].onset"),
            (
                r#"{"events": [{"au": 12, "peak": "F", "onset": 0, "apex_start": 1, "apex_end": 2, "offset": 3}]}"#
                    .to_string(),
                "events[0].peak",
            ),
            (r#"{"tracks": [{"au": 6, "times": [0, "x"], "values": [0.5, 0.5]}]}"#.to_string(), "tracks[0].times"),
            (r#"{"events": [3]}"#.to_string(), "events[0]"),
            (ev(r#""onset": -1, "apex_start": 1, "apex_end": 2, "offset": 3"#), "events[0].onset"),
            (
                r#"{"events": [{"au": 3, "peak": "C", "onset": 0, "apex_start": 1, "apex_end": 2, "offset": 3}]}"#
                    .to_string(),
                "events[0].au",
            ),
            (
                r#"{"events": [{"au": 26, "side": "left", "peak": 0.5, "onset": 0, "apex_start": 1, "apex_end": 2, "offset": 3}]}"#
                    .to_string(),
                "events[0].side",
            ),
            (
                r#"{"tracks": [{"au": 6, "times": [0, 1], "values": [0.5]}]}"#.to_string(),
                "tracks[0].values",
            ),
            (r#"{"events": {}}"#.to_string(), "events"),
            (r#"{"version": 2}"#.to_string(), "version"),
            (r#"{"evnts": []}"#.to_string(), "evnts"),
        ];
        for (text, path) in cases {
            match Timeline::from_json_str(&text) {
                Err(JsonError::Field { path: p, .. }) => assert_eq!(p, path, "{text}"),
                other => panic!("{text}: expected a field error, got {other:?}"),
            }
        }
    }
}
