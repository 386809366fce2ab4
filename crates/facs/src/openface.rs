//! OpenFace 2.x per-frame CSV: reading what OpenFace's FeatureExtraction writes (to drive a face
//! from tracked video) and writing the same columns for what our vision recognises.
//!
//! # What is read
//!
//! The header names the columns; OpenFace writes `", "` between them and the reader trims every
//! name and field, so both `a,b` and `a, b` work. It needs `timestamp`; it reads `frame`,
//! `face_id`, `confidence` and `success` where present, every `AUxx_r` (intensity, 0-5) and
//! `AUxx_c` (presence, 0 or 1) column, and ignores the rest (gaze, pose, landmarks, shape
//! parameters). OpenFace 2 has `_r` for 1, 2, 4, 5, 6, 7, 9, 10, 12, 14, 15, 17, 20, 23, 25, 26,
//! 45 and `_c` for those and 28.
//!
//! A data line with the wrong number of fields, or a value that is not a number where one is
//! read, is an [`OpenFaceError`] with its 1-based line number (the header is line 1): strict
//! reading stops there, [`OpenFaceRecording::from_csv_str_lenient`] keeps the good rows and
//! returns every bad one. Blank lines are skipped.
//!
//! # To a timeline
//!
//! [`OpenFaceRecording::to_timeline`] makes one [`Track`] per action unit of one face: the
//! `_r` value through [`IntensityScale::from_openface`], or for presence-only codes (AU 28)
//! the scale's `unscored` value while present. As OpenFace's own convention has it, presence
//! gates intensity: where a frame has an `AUxx_c` of 0, that AU is absent in that frame whatever
//! its `_r` says ([`Presence::Gates`], the default; [`Presence::Ignore`] reads `_r` alone), and
//! an intensity at or below the scale's `absent_below` (0.01) is absent too. Frames where
//! tracking failed (`success` 0) are left out, so the track interpolates across them; frames
//! whose timestamp does not rise are left out too.

use crate::error::clip;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use crate::catalogue::ActionUnit;
use crate::error::OpenFaceError;
use crate::intensities::AuIntensities;
use crate::intensity::IntensityScale;
use crate::muscle::Laterality;
use crate::timeline::{Timeline, Track};

/// The action units OpenFace 2 estimates an intensity (`_r`) for.
pub const OPENFACE_INTENSITY_AUS: [u8; 17] = [1, 2, 4, 5, 6, 7, 9, 10, 12, 14, 15, 17, 20, 23, 25, 26, 45];

/// The action units OpenFace 2 estimates presence (`_c`) for.
pub const OPENFACE_PRESENCE_AUS: [u8; 18] = [1, 2, 4, 5, 6, 7, 9, 10, 12, 14, 15, 17, 20, 23, 25, 26, 28, 45];

/// How an OpenFace CSV's presence (`AUxx_c`) columns act on its intensities (`AUxx_r`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Presence {
    /// OpenFace's convention: an AU whose `_c` is 0 in a frame is absent there, whatever its
    /// `_r` (a frame without a `_c` value for it keeps the `_r`).
    #[default]
    Gates,
    /// Read the `_r` columns alone (presence still drives presence-only codes such as AU 28).
    Ignore,
}

/// One row of an OpenFace CSV.
#[derive(Clone, Debug, PartialEq)]
pub struct OpenFaceFrame {
    /// Frame number (OpenFace counts from 1).
    pub frame: u64,
    /// Which face in the frame (0 when the file has no `face_id` column).
    pub face_id: u32,
    /// Seconds from the start of the video.
    pub timestamp: f64,
    /// Tracking confidence in [0, 1] (1 when the file has no such column).
    pub confidence: f32,
    /// Whether tracking succeeded (true when the file has no such column).
    pub success: bool,
    /// `AUxx_r` values, OpenFace's 0-5 scale.
    pub intensity: BTreeMap<ActionUnit, f32>,
    /// `AUxx_c` values.
    pub presence: BTreeMap<ActionUnit, bool>,
    /// The 68 landmarks in image pixels (`x_0..x_67`, `y_0..y_67`), or empty where the file has
    /// none (or not all 136 columns).
    pub landmarks: Vec<[f32; 2]>,
}

impl OpenFaceFrame {
    /// A frame for what vision recognised: intensity in the standard `_r` columns (the larger
    /// side, on 0-5) and presence in the `_c` columns (a letter above "absent" on the scale).
    pub fn from_intensities(
        frame: u64,
        timestamp: f64,
        confidence: f32,
        intensities: &AuIntensities,
        scale: &IntensityScale,
    ) -> OpenFaceFrame {
        let value = |au: ActionUnit| intensities.max_either_side(au);
        OpenFaceFrame {
            frame,
            face_id: 0,
            timestamp,
            confidence,
            success: true,
            intensity: OPENFACE_INTENSITY_AUS
                .iter()
                .filter_map(|&n| ActionUnit::new(n))
                .map(|au| (au, scale.to_openface(value(au))))
                .collect(),
            presence: OPENFACE_PRESENCE_AUS
                .iter()
                .filter_map(|&n| ActionUnit::new(n))
                .map(|au| (au, scale.letter(value(au)).is_some()))
                .collect(),
            landmarks: Vec::new(),
        }
    }

    /// This frame's intensities in [0, 1] (bilateral: OpenFace has no sides), presence gating
    /// intensity ([`Presence::Gates`]). Presence-only codes take the scale's `unscored` value while
    /// present.
    pub fn to_intensities(&self, scale: &IntensityScale) -> AuIntensities {
        self.to_intensities_with(scale, Presence::Gates)
    }

    /// [`OpenFaceFrame::to_intensities`] with the given rule for the presence columns. Values at
    /// or below the scale's `absent_below` are absent.
    ///
    /// ```
    /// use facs::{ActionUnit, IntensityScale, Laterality, OpenFaceRecording, Presence};
    /// let csv = "frame, timestamp, AU12_r, AU12_c\n1, 0.0, 3.0, 0\n";
    /// let rec = OpenFaceRecording::from_csv_str(csv).unwrap();
    /// let (scale, smile) = (IntensityScale::default(), ActionUnit::new(12).unwrap());
    /// let f = &rec.frames[0];
    /// assert_eq!(f.to_intensities(&scale).get(smile, Laterality::Both), 0.0);
    /// assert!(f.to_intensities_with(&scale, Presence::Ignore).get(smile, Laterality::Both) > 0.4);
    /// ```
    pub fn to_intensities_with(&self, scale: &IntensityScale, presence: Presence) -> AuIntensities {
        let mut out = AuIntensities::new();
        for (&au, &r) in &self.intensity {
            if presence == Presence::Gates && self.presence.get(&au) == Some(&false) {
                continue;
            }
            let v = scale.from_openface(r);
            if v > scale.absent_below {
                out.raise(au, Laterality::Both, v);
            }
        }
        for (&au, &present) in &self.presence {
            if present && !self.intensity.contains_key(&au) {
                out.raise(au, Laterality::Both, scale.unscored);
            }
        }
        out
    }
}

/// A whole OpenFace CSV: its AU columns and its rows.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OpenFaceRecording {
    /// Codes with an `_r` column, in column order.
    pub intensity_aus: Vec<ActionUnit>,
    /// Codes with a `_c` column, in column order.
    pub presence_aus: Vec<ActionUnit>,
    /// The rows, in file order.
    pub frames: Vec<OpenFaceFrame>,
}

enum Column {
    Frame,
    FaceId,
    Timestamp,
    Confidence,
    Success,
    Intensity(ActionUnit),
    Presence(ActionUnit),
    /// `x_k` (axis 0) or `y_k` (axis 1) of 2D landmark k.
    Landmark(usize, usize),
    Other,
}

/// The landmarks an OpenFace 2 row has (the 68 of the iBUG scheme).
pub const OPENFACE_LANDMARKS: usize = 68;

fn classify(name: &str) -> Column {
    match name {
        "frame" => return Column::Frame,
        "face_id" => return Column::FaceId,
        "timestamp" => return Column::Timestamp,
        "confidence" => return Column::Confidence,
        "success" => return Column::Success,
        _ => {}
    }
    for (axis, prefix) in ["x_", "y_"].into_iter().enumerate() {
        if let Some(k) = name.strip_prefix(prefix).and_then(|d| d.parse::<usize>().ok())
            && k < OPENFACE_LANDMARKS
            && !name[2..].starts_with('+')
        {
            return Column::Landmark(axis, k);
        }
    }
    let au = |digits: &str| digits.parse::<u8>().ok().and_then(ActionUnit::new);
    match (name.strip_prefix("AU"), name.len()) {
        (Some(rest), 6) => match (rest.get(..2).and_then(au), rest.get(2..)) {
            (Some(a), Some("_r")) => Column::Intensity(a),
            (Some(a), Some("_c")) => Column::Presence(a),
            _ => Column::Other,
        },
        _ => Column::Other,
    }
}

struct Header {
    names: Vec<String>,
    columns: Vec<Column>,
}

/// Most columns an OpenFace CSV header may have (OpenFace 2 writes about 700).
pub const MAX_COLUMNS: usize = 10_000;

fn parse_header(line: &str) -> Result<Header, OpenFaceError> {
    let line = line.strip_prefix('\u{feff}').unwrap_or(line);
    let found = line.split(',').count();
    if found > MAX_COLUMNS {
        return Err(OpenFaceError::TooManyColumns {
            found,
            limit: MAX_COLUMNS,
        });
    }
    let names: Vec<String> = line.split(',').map(|f| f.trim().to_string()).collect();
    let mut seen = std::collections::HashSet::with_capacity(names.len());
    for name in &names {
        if !seen.insert(name.as_str()) {
            return Err(OpenFaceError::DuplicateColumn { column: clip(name) });
        }
    }
    let columns: Vec<Column> = names.iter().map(|n| classify(n)).collect();
    if !columns.iter().any(|c| matches!(c, Column::Timestamp)) {
        return Err(OpenFaceError::MissingColumn { column: "timestamp" });
    }
    Ok(Header { names, columns })
}

fn parse_row(header: &Header, line_no: usize, line: &str) -> Result<OpenFaceFrame, OpenFaceError> {
    let fields: Vec<&str> = line.split(',').map(str::trim).collect();
    if fields.len() != header.columns.len() {
        return Err(OpenFaceError::FieldCount {
            line: line_no,
            expected: header.columns.len(),
            found: fields.len(),
        });
    }
    let mut frame = OpenFaceFrame {
        frame: 0,
        face_id: 0,
        timestamp: 0.0,
        confidence: 1.0,
        success: true,
        intensity: BTreeMap::new(),
        presence: BTreeMap::new(),
        landmarks: Vec::new(),
    };
    let mut xy = [[f32::NAN; 2]; OPENFACE_LANDMARKS];
    for ((column, name), field) in header.columns.iter().zip(&header.names).zip(fields) {
        let bad = |reason| OpenFaceError::BadValue {
            line: line_no,
            column: clip(name),
            value: clip(field),
            reason,
        };
        let number = || {
            field
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad("expected a finite number"))
        };
        match column {
            Column::Frame => frame.frame = field.parse().map_err(|_| bad("expected a frame number"))?,
            Column::FaceId => frame.face_id = field.parse().map_err(|_| bad("expected a face number"))?,
            Column::Timestamp => {
                frame.timestamp = number()?;
                if frame.timestamp < 0.0 {
                    return Err(bad("expected a time in seconds, at least 0"));
                }
            }
            Column::Confidence => frame.confidence = number()? as f32,
            Column::Success => frame.success = flag(field).ok_or_else(|| bad("expected 0 or 1"))?,
            Column::Intensity(au) => {
                frame.intensity.insert(*au, number()? as f32);
            }
            Column::Presence(au) => {
                frame
                    .presence
                    .insert(*au, flag(field).ok_or_else(|| bad("expected 0 or 1"))?);
            }
            Column::Landmark(axis, k) => xy[*k][*axis] = number()? as f32,
            Column::Other => {}
        }
    }
    if xy.iter().all(|p| p.iter().all(|v| v.is_finite())) {
        frame.landmarks = xy.to_vec();
    }
    Ok(frame)
}

/// `0`/`1`, also written as `0.0`, `1.00` and so on.
fn flag(field: &str) -> Option<bool> {
    let v: f64 = field.parse().ok()?;
    if v == 0.0 {
        Some(false)
    } else if v == 1.0 {
        Some(true)
    } else {
        None
    }
}

impl OpenFaceRecording {
    /// Reads a CSV, stopping at the first unreadable row.
    ///
    /// ```
    /// use facs::{IntensityScale, OpenFaceRecording};
    ///
    /// let csv = "frame, face_id, timestamp, confidence, success, AU12_r, AU28_c\n\
    ///            1, 0, 0.000, 0.98, 1, 0.00, 0.00\n\
    ///            2, 0, 0.033, 0.98, 1, 3.00, 1.00\n";
    /// let recording = OpenFaceRecording::from_csv_str(csv)?;
    /// assert_eq!(recording.frames.len(), 2);
    /// let timeline = recording.to_timeline(&IntensityScale::default());
    /// assert_eq!(timeline.tracks.len(), 2);
    /// # Ok::<(), facs::OpenFaceError>(())
    /// ```
    pub fn from_csv_str(text: &str) -> Result<OpenFaceRecording, OpenFaceError> {
        let (recording, mut errors) = Self::read(text, true)?;
        match errors.pop() {
            Some(e) => Err(e),
            None => Ok(recording),
        }
    }

    /// Reads a CSV, keeping every readable row and returning the errors of the others.
    /// Only a bad header is fatal.
    pub fn from_csv_str_lenient(text: &str) -> Result<(OpenFaceRecording, Vec<OpenFaceError>), OpenFaceError> {
        Self::read(text, false)
    }

    /// Reads a CSV file strictly.
    pub fn load(path: &Path) -> Result<OpenFaceRecording, OpenFaceError> {
        let text = crate::json::read_text(path).map_err(|source| OpenFaceError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        OpenFaceRecording::from_csv_str(&text)
    }

    fn read(text: &str, stop_at_error: bool) -> Result<(OpenFaceRecording, Vec<OpenFaceError>), OpenFaceError> {
        let mut lines = text
            .split('\n')
            .enumerate()
            .map(|(i, l)| (i + 1, l.strip_suffix('\r').unwrap_or(l)))
            .filter(|(_, l)| !l.trim().is_empty());
        let (_, header_line) = lines.next().ok_or(OpenFaceError::Empty)?;
        let header = parse_header(header_line)?;
        let mut recording = OpenFaceRecording {
            intensity_aus: header
                .columns
                .iter()
                .filter_map(|c| match c {
                    Column::Intensity(au) => Some(*au),
                    _ => None,
                })
                .collect(),
            presence_aus: header
                .columns
                .iter()
                .filter_map(|c| match c {
                    Column::Presence(au) => Some(*au),
                    _ => None,
                })
                .collect(),
            frames: Vec::new(),
        };
        let mut errors = Vec::new();
        for (line_no, line) in lines {
            match parse_row(&header, line_no, line) {
                Ok(frame) => recording.frames.push(frame),
                Err(e) => {
                    errors.push(e);
                    if stop_at_error {
                        break;
                    }
                }
            }
        }
        Ok((recording, errors))
    }

    /// A recording of recognised frames, with OpenFace 2's standard AU columns.
    pub fn from_frames(frames: Vec<OpenFaceFrame>) -> OpenFaceRecording {
        OpenFaceRecording {
            intensity_aus: OPENFACE_INTENSITY_AUS
                .iter()
                .filter_map(|&n| ActionUnit::new(n))
                .collect(),
            presence_aus: OPENFACE_PRESENCE_AUS
                .iter()
                .filter_map(|&n| ActionUnit::new(n))
                .collect(),
            frames,
        }
    }

    /// The face id of the first row (the face [`OpenFaceRecording::to_timeline`] follows).
    pub fn first_face(&self) -> Option<u32> {
        self.frames.first().map(|f| f.face_id)
    }

    /// The timeline of the first face in the file (see the module docs), presence gating
    /// intensity.
    pub fn to_timeline(&self, scale: &IntensityScale) -> Timeline {
        self.to_timeline_with(scale, Presence::Gates)
    }

    /// [`OpenFaceRecording::to_timeline`] with the given rule for the presence columns.
    pub fn to_timeline_with(&self, scale: &IntensityScale, presence: Presence) -> Timeline {
        match self.first_face() {
            Some(face) => self.to_timeline_for_face_with(face, scale, presence),
            None => Timeline::new(),
        }
    }

    /// The timeline of one face, presence gating intensity.
    pub fn to_timeline_for_face(&self, face_id: u32, scale: &IntensityScale) -> Timeline {
        self.to_timeline_for_face_with(face_id, scale, Presence::Gates)
    }

    /// The timeline of one face with the given rule for the presence columns.
    pub fn to_timeline_for_face_with(&self, face_id: u32, scale: &IntensityScale, presence: Presence) -> Timeline {
        let mut frames: Vec<&OpenFaceFrame> = Vec::new();
        for f in self.frames.iter().filter(|f| f.face_id == face_id && f.success) {
            if frames.last().is_none_or(|last| f.timestamp > last.timestamp) {
                frames.push(f);
            }
        }
        let times: Vec<f64> = frames.iter().map(|f| f.timestamp).collect();
        let mut timeline = Timeline::new();
        let mut aus: Vec<ActionUnit> = self.intensity_aus.clone();
        aus.extend(self.presence_aus.iter().filter(|au| !self.intensity_aus.contains(au)));
        for au in aus {
            let values: Vec<f32> = frames
                .iter()
                .map(|f| f.to_intensities_with(scale, presence).get(au, Laterality::Both))
                .collect();
            if values.iter().all(|&v| v == 0.0) {
                continue;
            }
            timeline.push_track(Track {
                au,
                side: Laterality::Both,
                times: times.clone(),
                values,
            });
        }
        timeline
    }

    /// The CSV text: `frame, face_id, timestamp, confidence, success`, the 68 landmarks
    /// (`x_0..x_67, y_0..y_67`, where any frame has them; a frame without is written as zeros),
    /// then the `_r` and `_c` columns, separated by `", "` as OpenFace writes them.
    pub fn to_csv_string(&self) -> String {
        let mut out = String::from("frame, face_id, timestamp, confidence, success");
        let with_landmarks = self.frames.iter().any(|f| f.landmarks.len() == OPENFACE_LANDMARKS);
        if with_landmarks {
            for axis in ["x", "y"] {
                for k in 0..OPENFACE_LANDMARKS {
                    let _ = write!(out, ", {axis}_{k}");
                }
            }
        }
        for au in &self.intensity_aus {
            let _ = write!(out, ", {}_r", au.openface_stem());
        }
        for au in &self.presence_aus {
            let _ = write!(out, ", {}_c", au.openface_stem());
        }
        out.push('\n');
        for f in &self.frames {
            let _ = write!(
                out,
                "{}, {}, {:.3}, {:.2}, {}",
                f.frame,
                f.face_id,
                f.timestamp,
                f.confidence,
                u8::from(f.success)
            );
            if with_landmarks {
                let has = f.landmarks.len() == OPENFACE_LANDMARKS;
                for axis in 0..2 {
                    for k in 0..OPENFACE_LANDMARKS {
                        let v = if has { f.landmarks[k][axis] } else { 0.0 };
                        let _ = write!(out, ", {v:.1}");
                    }
                }
            }
            for au in &self.intensity_aus {
                let _ = write!(out, ", {:.2}", f.intensity.get(au).copied().unwrap_or(0.0));
            }
            for au in &self.presence_aus {
                let present = f.presence.get(au).copied().unwrap_or(false);
                out.push_str(if present { ", 1.00" } else { ", 0.00" });
            }
            out.push('\n');
        }
        out
    }

    /// Writes the CSV atomically: to a temporary file beside `path`, then renamed over it.
    pub fn save(&self, path: &Path) -> std::io::Result<()> {
        let mut tmp = path.as_os_str().to_owned();
        tmp.push(".tmp");
        let tmp = std::path::PathBuf::from(tmp);
        std::fs::write(&tmp, self.to_csv_string())?;
        std::fs::rename(&tmp, path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn au(n: u8) -> ActionUnit {
        ActionUnit::new(n).expect("known AU")
    }

    /// A header laid out as OpenFace 2.2 FeatureExtraction writes it.
    fn real_header() -> String {
        let mut cols: Vec<String> = ["frame", "face_id", "timestamp", "confidence", "success"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        for e in 0..2 {
            for a in ["x", "y", "z"] {
                cols.push(format!("gaze_{e}_{a}"));
            }
        }
        cols.push("gaze_angle_x".into());
        cols.push("gaze_angle_y".into());
        for a in ["x", "y", "X", "Y", "Z"] {
            for i in 0..56 {
                cols.push(format!("eye_lmk_{a}_{i}"));
            }
        }
        for p in ["Tx", "Ty", "Tz", "Rx", "Ry", "Rz"] {
            cols.push(format!("pose_{p}"));
        }
        for a in ["x", "y", "X", "Y", "Z"] {
            for i in 0..68 {
                cols.push(format!("{a}_{i}"));
            }
        }
        for p in ["scale", "rx", "ry", "rz", "tx", "ty"] {
            cols.push(format!("p_{p}"));
        }
        for i in 0..34 {
            cols.push(format!("p_{i}"));
        }
        for n in OPENFACE_INTENSITY_AUS {
            cols.push(format!("AU{n:02}_r"));
        }
        for n in OPENFACE_PRESENCE_AUS {
            cols.push(format!("AU{n:02}_c"));
        }
        cols.join(", ")
    }

    fn real_row(header: &str, frame: u64, t: f64, success: u8, au12_r: f32) -> String {
        header
            .split(", ")
            .map(|name| match name {
                "frame" => frame.to_string(),
                "face_id" => "0".into(),
                "timestamp" => format!("{t:.3}"),
                "confidence" => "0.98".into(),
                "success" => success.to_string(),
                "AU12_r" => format!("{au12_r:.2}"),
                "AU12_c" => if au12_r > 0.5 { "1.00" } else { "0.00" }.into(),
                "AU28_c" => "1.00".into(),
                n if n.ends_with("_r") || n.ends_with("_c") => "0.00".into(),
                _ => "12.345".into(),
            })
            .collect::<Vec<_>>()
            .join(", ")
    }

    #[test]
    fn reads_a_file_laid_out_as_openface_writes_it() {
        let header = real_header();
        let text = format!(
            "{header}\r\n{}\r\n{}\r\n",
            real_row(&header, 1, 0.0, 1, 0.0),
            real_row(&header, 2, 0.033, 1, 3.0)
        );
        let rec = OpenFaceRecording::from_csv_str(&text).expect("reads");
        assert_eq!(rec.frames.len(), 2);
        assert_eq!(rec.intensity_aus.len(), 17);
        assert_eq!(rec.presence_aus.len(), 18);
        assert!(!rec.intensity_aus.contains(&au(28)) && rec.presence_aus.contains(&au(28)));
        let f = &rec.frames[1];
        assert_eq!((f.frame, f.face_id, f.success), (2, 0, true));
        assert!((f.timestamp - 0.033).abs() < 1e-9);
        assert_eq!(f.intensity.get(&au(12)), Some(&3.0));
        assert_eq!(f.presence.get(&au(12)), Some(&true));
    }

    #[test]
    fn timeline_follows_the_intensity_through_the_scale() {
        let header = real_header();
        let text = format!(
            "{header}\n{}\n{}\n{}\n",
            real_row(&header, 1, 0.0, 1, 0.0),
            real_row(&header, 2, 1.0, 0, 5.0),
            real_row(&header, 3, 2.0, 1, 3.0)
        );
        let rec = OpenFaceRecording::from_csv_str(&text).expect("reads");
        let scale = IntensityScale::default();
        let tl = rec.to_timeline(&scale);
        // Frame 2 failed tracking: the track interpolates from frame 1 to frame 3.
        let at_one = tl.sample(1.0, &scale).get(au(12), Laterality::Both);
        assert!((at_one - 0.25).abs() < 1e-6, "{at_one}");
        assert!((tl.sample(2.0, &scale).get(au(12), Laterality::Both) - 0.5).abs() < 1e-6);
        // AU 28 has only a presence column: present means the unscored value.
        assert_eq!(tl.sample(0.0, &scale).get(au(28), Laterality::Both), scale.unscored);
    }

    #[test]
    fn unreadable_rows_are_reported_with_their_line_number() {
        let text = "frame, timestamp, AU12_r\n1, 0.0, 1.0\n2, 0.1, abc\n3, 0.2\n4, 0.3, 2.0\n";
        match OpenFaceRecording::from_csv_str(text) {
            Err(OpenFaceError::BadValue {
                line, column, value, ..
            }) => {
                assert_eq!((line, column.as_str(), value.as_str()), (3, "AU12_r", "abc"));
            }
            other => panic!("expected a bad value, got {other:?}"),
        }
        let (rec, errors) = OpenFaceRecording::from_csv_str_lenient(text).expect("header ok");
        assert_eq!(rec.frames.len(), 2);
        assert_eq!(errors.len(), 2);
        assert!(matches!(
            errors[1],
            OpenFaceError::FieldCount {
                line: 4,
                expected: 3,
                found: 2
            }
        ));
    }

    #[test]
    fn header_problems_are_errors() {
        assert!(matches!(OpenFaceRecording::from_csv_str(""), Err(OpenFaceError::Empty)));
        assert!(matches!(
            OpenFaceRecording::from_csv_str("frame, AU12_r\n1, 0.5\n"),
            Err(OpenFaceError::MissingColumn { column: "timestamp" })
        ));
        assert!(matches!(
            OpenFaceRecording::from_csv_str("timestamp, AU12_r, AU12_r\n"),
            Err(OpenFaceError::DuplicateColumn { .. })
        ));
    }

    #[test]
    fn non_finite_and_negative_values_are_rejected() {
        for text in [
            "timestamp, AU12_r\n0.0, nan\n",
            "timestamp, AU12_r\n-1.0, 1\n",
            "timestamp, success\n0.0, 2\n",
        ] {
            assert!(
                matches!(
                    OpenFaceRecording::from_csv_str(text),
                    Err(OpenFaceError::BadValue { line: 2, .. })
                ),
                "{text}"
            );
        }
    }

    #[test]
    fn written_csv_reads_back_with_the_same_values() {
        let scale = IntensityScale::default();
        let mut i = AuIntensities::new();
        i.set(au(12), Laterality::Left, 0.5);
        i.set(au(6), Laterality::Both, 0.25);
        let frames = vec![
            OpenFaceFrame::from_intensities(1, 0.0, 0.9, &AuIntensities::new(), &scale),
            OpenFaceFrame::from_intensities(2, 0.04, 0.9, &i, &scale),
        ];
        let rec = OpenFaceRecording::from_frames(frames);
        let text = rec.to_csv_string();
        assert!(text.starts_with("frame, face_id, timestamp, confidence, success, AU01_r, AU02_r"));
        let back = OpenFaceRecording::from_csv_str(&text).expect("reads");
        assert_eq!(back.frames.len(), 2);
        let f = &back.frames[1];
        assert_eq!(f.intensity.get(&au(12)), Some(&3.0));
        assert_eq!(f.intensity.get(&au(6)), Some(&2.0));
        assert_eq!(f.presence.get(&au(12)), Some(&true));
        assert_eq!(f.presence.get(&au(28)), Some(&false));
        let again = f.to_intensities(&scale);
        assert!((again.get(au(12), Laterality::Both) - 0.5).abs() < 1e-6);
    }

    #[test]
    fn only_the_first_face_is_followed_by_default() {
        let text = "frame, face_id, timestamp, AU12_r\n1, 1, 0.0, 5\n1, 0, 0.0, 1\n2, 1, 1.0, 5\n2, 0, 1.0, 1\n";
        let rec = OpenFaceRecording::from_csv_str(text).expect("reads");
        let scale = IntensityScale::default();
        let tl = rec.to_timeline(&scale);
        assert_eq!(tl.sample(0.5, &scale).get(au(12), Laterality::Both), 1.0);
        let other = rec.to_timeline_for_face(0, &scale);
        assert!((other.sample(0.5, &scale).get(au(12), Laterality::Both) - 0.1).abs() < 1e-6);
    }

    #[test]
    fn presence_gates_intensity_unless_told_to_ignore_it_and_tiny_values_are_absent() {
        let csv = "frame, timestamp, AU12_r, AU12_c, AU06_r\n\
                   1, 0.0, 3.0, 1, 0.001\n\
                   2, 0.1, 3.0, 0, 2.0\n\
                   3, 0.2, 3.0, 1, 2.0\n";
        let rec = OpenFaceRecording::from_csv_str(csv).unwrap();
        let scale = IntensityScale::default();
        let v = |f: usize, a: u8, p: Presence| {
            rec.frames[f]
                .to_intensities_with(&scale, p)
                .get(au(a), Laterality::Both)
        };
        // Frame 2 says AU 12 is absent: its 3.0 counts for nothing unless presence is ignored.
        assert!(v(0, 12, Presence::Gates) > 0.4);
        assert_eq!(v(1, 12, Presence::Gates), 0.0);
        assert_eq!(v(1, 12, Presence::Ignore), v(0, 12, Presence::Gates));
        // AU 6 has no presence column here: its intensity stands; 0.001 on 0-5 is absent.
        assert_eq!(v(0, 6, Presence::Gates), 0.0);
        assert!(v(1, 6, Presence::Gates) > 0.2);
        // The timeline follows the same rule: a dip to zero at 0.1 s, none when presence is ignored.
        let gated = rec.to_timeline(&scale);
        let ignored = rec.to_timeline_with(&scale, Presence::Ignore);
        assert_eq!(gated.sample(0.1, &scale).get(au(12), Laterality::Both), 0.0);
        assert!(ignored.sample(0.1, &scale).get(au(12), Laterality::Both) > 0.4);
    }

    #[test]
    fn landmark_columns_are_written_and_read_back() {
        let scale = IntensityScale::default();
        let mut aus = AuIntensities::new();
        aus.set(au(12), Laterality::Both, 0.8);
        let mut with = OpenFaceFrame::from_intensities(1, 0.0, 0.9, &aus, &scale);
        with.landmarks = (0..OPENFACE_LANDMARKS)
            .map(|k| [k as f32 + 0.5, 100.0 - k as f32])
            .collect();
        let mut lost = OpenFaceFrame::from_intensities(2, 0.04, 0.0, &AuIntensities::new(), &scale);
        lost.success = false;
        let text = OpenFaceRecording::from_frames(vec![with.clone(), lost]).to_csv_string();
        let header = text.lines().next().expect("a header");
        assert!(
            header.contains(", x_0, x_1,") && header.contains(", y_67, AU01_r"),
            "{header}"
        );
        let back = OpenFaceRecording::from_csv_str(&text).expect("reads back");
        assert_eq!(back.frames[0].landmarks, with.landmarks);
        assert!(!back.frames[1].success);
        // A file with only some of the 136 columns has no landmarks, and OpenFace's 3D `X_0`
        // columns are not 2D landmarks.
        let partial =
            OpenFaceRecording::from_csv_str("frame, timestamp, x_0, y_0, X_1\n1, 0.0, 3, 4, 5\n").expect("reads");
        assert!(partial.frames[0].landmarks.is_empty());
    }
}
