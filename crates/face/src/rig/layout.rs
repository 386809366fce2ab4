//! The muscle layout file: where each muscle of the face lies, written relative to the 68 landmarks
//! so one layout transfers to any head whose landmarks are known.
//!
//! A position is `{"at": [landmarks...], "offset": [dx, dy, dz]}`: the mean of the listed iBUG-68
//! landmarks plus an offset in cm, scaled by the head's `scale` distance (by default the biocular
//! width L36-L45) over `reference_cm`. Entries describe the subject's right side (x < 0) and are
//! mirrored to the left (landmarks mirrored, x negated) unless marked `"midline": true`. Several
//! entries of one muscle add fibers to the same muscle. See `assets/face/muscles.json`.

use facs::Muscle;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// A landmark-relative position.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Anchor {
    /// iBUG-68 landmark indices whose mean is the base point.
    pub at: Vec<usize>,
    /// Offset from the base point, cm at the reference scale.
    #[serde(default)]
    pub offset: [f32; 3],
}

/// How a muscle pulls.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LayoutKind {
    /// Fibers from an insertion on the skin towards an origin on bone.
    Linear,
    /// A ring of fibers pulling towards its centre within its plane.
    Sphincter,
}

/// One layout entry: some or all fibers of one muscle on one side.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MuscleEntry {
    /// Which muscle (the facs crate's snake_case name): what the AU table drives.
    pub muscle: Muscle,
    /// The entry's own name, shown and edited in the editor (e.g. `"upper cheek fibres"`);
    /// absent: it goes by its muscle's name. A name does not change what the entry does.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Linear or sphincter.
    pub kind: LayoutKind,
    /// Where the fibers pull towards (linear).
    #[serde(default)]
    pub origin: Option<Anchor>,
    /// Where the fibers insert in the skin (linear).
    #[serde(default)]
    pub insertion: Option<Anchor>,
    /// Ring centre (sphincter).
    #[serde(default)]
    pub centre: Option<Anchor>,
    /// Ring semi-axes along x and y, cm at the reference scale (sphincter).
    #[serde(default)]
    pub semi_axes_cm: Option<[f32; 2]>,
    /// Ring plane normal (sphincter); default +z.
    #[serde(default)]
    pub normal: Option<[f32; 3]>,
    /// The part of the ring this entry's fibers lie on (sphincter), `[from, to]` in degrees
    /// counter-clockwise as seen from the front, 0 = lateral, 90 = up, 180 = medial, 270 = down
    /// (mirrored with the entry); default the whole ring. Fibers are spread evenly over it, so
    /// entries of one ring with more fibers per degree pull harder there.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arc_deg: Option<[f32; 2]>,
    /// Number of fibers.
    pub fibers: u32,
    /// Width over which a linear muscle's insertions are spread, across the pull, cm.
    #[serde(default)]
    pub spread_cm: f32,
    /// Skin points within this distance of a fiber's insertion are its heads, cm.
    pub head_radius_cm: f32,
    /// Total peak pull of the entry's fibers at activation 1, force units.
    pub max_force: f32,
    /// An unpaired muscle on the midline (not mirrored).
    #[serde(default)]
    pub midline: bool,
    /// A paired muscle's entry on one side only (the subject's `"right"`, as written, or its
    /// mirror image on the `"left"`); absent: both sides.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub side: Option<EntrySide>,
    /// Free text.
    #[serde(default)]
    pub note: Option<String>,
    /// An insertion painted on one mesh (linear): its skin points and their weights, which take
    /// the place of the heads around the insertion (the editor's brush writes it). It applies to
    /// the mesh it was painted on (the same vertex count); on another the heads around the
    /// insertion are used.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub painted: Option<PaintedInsertion>,
}

/// The one side a paired muscle's entry acts on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EntrySide {
    /// The subject's right (the entry as written).
    Right,
    /// The subject's left (the entry mirrored).
    Left,
}

/// Skin points of one mesh with weights: where a linear muscle inserts, painted.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaintedInsertion {
    /// Vertex count of the mesh the ids are of.
    pub vertex_count: usize,
    /// `[vertex, weight]` pairs on the entry's own side (the subject's right, or the midline),
    /// weights in (0, 1]; the mirrored entry takes the mirror images of these points.
    pub weights: Vec<(u32, f32)>,
}

/// Longest entry name, characters.
pub const MAX_NAME: usize = 80;

/// Most points one painted insertion may hold.
pub const MAX_PAINTED: usize = 1_000_000;

/// The distance the layout's offsets scale with.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LayoutScale {
    /// First landmark.
    pub from: usize,
    /// Second landmark.
    pub to: usize,
    /// Their distance on the head the offsets were written for, cm.
    pub reference_cm: f32,
}

/// Jaw kinematics: AUs 26/27 turn the jaw hinge.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JawLayout {
    /// Hinge angle at full opening (jaw_open = 1, AU 27E), degrees.
    pub max_open_deg: f32,
    /// The muscles that drive the hinge (documentation: they act through the facs rigid status).
    #[serde(default)]
    pub drivers: Vec<Muscle>,
}

/// Eyelid kinematics: the lid margins turn about the eyeball centre.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LidLayout {
    /// How far the upper margin rises at full levator palpebrae (AU 5E), cm.
    pub raise_cm: f32,
    /// How far the lower margin rises at full palpebral orbicularis (AU 7E), cm.
    pub tighten_cm: f32,
    /// How far the lower margin slides towards the nose as the eye closes (AU 43/45 at full
    /// closure, mid-lid), cm: a blink moves the lower lid mostly nasally, little up.
    #[serde(default)]
    pub lower_nasal_cm: f32,
    /// How far the orbital orbicularis (AU 6E) squeezes the eye mid-lid, cm: `[upper margin down,
    /// lower margin up]`. The cheek it raises pushes the lower lid up; its upper fibres lower the
    /// upper lid a little. Absent: the lower margin rises 0.6 of `tighten_cm`, the upper stays.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub squint_cm: Option<[f32; 2]>,
}

impl LidLayout {
    /// [`LidLayout::squint_cm`], or its default.
    pub fn squint(&self) -> [f32; 2] {
        self.squint_cm.unwrap_or([0.0, 0.6 * self.tighten_cm])
    }
}

/// A whole muscle layout file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MuscleLayout {
    /// Format tag, `tension-muscle-layout/1`.
    pub format: String,
    /// Free text.
    #[serde(default)]
    pub about: Option<String>,
    /// The scale distance.
    pub scale: LayoutScale,
    /// Jaw kinematics.
    pub jaw: JawLayout,
    /// Eyelid kinematics.
    pub lids: LidLayout,
    /// The muscles.
    pub muscles: Vec<MuscleEntry>,
}

/// The format tag this version reads.
pub const LAYOUT_FORMAT: &str = "tension-muscle-layout/1";

/// The default layout, shipped in `assets/face/muscles.json`.
pub const DEFAULT_LAYOUT_JSON: &str =
    include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/face/muscles.json"));

/// Most entries a layout may list.
pub const MAX_ENTRIES: usize = 1_000;
/// Largest `max_force` of an entry (the shipped layout's largest is a few units).
pub const MAX_FORCE: f32 = 1_000.0;
/// Largest offset, semi-axis, spread, head radius or reference distance, cm.
pub const MAX_CM: f32 = 100.0;
/// Largest lid raise or tighten, cm.
pub const MAX_LID_CM: f32 = 5.0;
/// Largest layout file, bytes.
pub const MAX_LAYOUT_FILE_BYTES: u64 = 16 << 20;

fn invalid_text(file: &str, entry: usize, muscle: &str, why: &str) -> String {
    if entry == usize::MAX {
        format!("{file}: {why}")
    } else {
        format!("{file}: muscles[{entry}] ({muscle}): {why}")
    }
}

fn face_clip(text: &str) -> String {
    crate::error::clip(text)
}

/// A layout that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum LayoutError {
    /// The file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The JSON is malformed or a field has the wrong type or value.
    #[error("{file}: line {line}, column {column}: {message}")]
    Json {
        /// The file, or `<string>`.
        file: String,
        /// Line.
        line: usize,
        /// Column.
        column: usize,
        /// serde's message, which names the field.
        message: String,
    },
    /// A value is out of range: of a muscle entry, or (`entry` = `usize::MAX`, printed as
    /// `file: why`) of a top-level field or the file itself.
    #[error("{}", invalid_text(file, *entry, muscle, why))]
    Invalid {
        /// The file.
        file: String,
        /// Entry index, or `usize::MAX` for top-level fields (not printed).
        entry: usize,
        /// The muscle's name.
        muscle: String,
        /// What is wrong.
        why: String,
    },
}

impl MuscleLayout {
    /// The default layout (`assets/face/muscles.json`, compiled in).
    pub fn default_layout() -> Result<MuscleLayout, LayoutError> {
        Self::from_json_str(DEFAULT_LAYOUT_JSON, "assets/face/muscles.json")
    }

    /// Reads a layout file.
    pub fn load(path: &Path) -> Result<MuscleLayout, LayoutError> {
        let bytes = crate::import::read_regular_file(path, MAX_LAYOUT_FILE_BYTES).map_err(|e| match e {
            crate::ImportError::Io { path, source } => LayoutError::Io { path, source },
            crate::ImportError::NotReadable { why, .. } => LayoutError::Invalid {
                file: path.display().to_string(),
                entry: usize::MAX,
                muscle: String::new(),
                why,
            },
            other => LayoutError::Invalid {
                file: path.display().to_string(),
                entry: usize::MAX,
                muscle: String::new(),
                why: other.to_string(),
            },
        })?;
        let text = String::from_utf8(bytes).map_err(|e| LayoutError::Invalid {
            file: path.display().to_string(),
            entry: usize::MAX,
            muscle: String::new(),
            why: format!("not UTF-8 text (at byte {})", e.utf8_error().valid_up_to()),
        })?;
        Self::from_json_str(&text, &path.display().to_string())
    }

    /// Parses and validates a layout; `file` names it in errors.
    pub fn from_json_str(text: &str, file: &str) -> Result<MuscleLayout, LayoutError> {
        let layout: MuscleLayout = serde_json::from_str(text).map_err(|e| LayoutError::Json {
            file: file.to_string(),
            line: e.line(),
            column: e.column(),
            message: crate::error::clip_words(&e.to_string()),
        })?;
        layout.validate(file)?;
        Ok(layout)
    }

    fn validate(&self, file: &str) -> Result<(), LayoutError> {
        let top = |why: String| LayoutError::Invalid {
            file: file.into(),
            entry: usize::MAX,
            muscle: String::new(),
            why,
        };
        if self.muscles.len() > MAX_ENTRIES {
            return Err(top(format!(
                "muscles lists {} entries, more than the limit of {MAX_ENTRIES}",
                self.muscles.len()
            )));
        }
        if self.format != LAYOUT_FORMAT {
            return Err(top(format!(
                "format must be \"{LAYOUT_FORMAT}\", got \"{}\"",
                face_clip(&self.format)
            )));
        }
        if self.scale.from >= 68 || self.scale.to >= 68 || self.scale.from == self.scale.to {
            return Err(top(
                "scale.from and scale.to must be two different landmarks 0-67".into()
            ));
        }
        if !(self.scale.reference_cm.is_finite() && self.scale.reference_cm > 0.0 && self.scale.reference_cm <= MAX_CM)
        {
            return Err(top(format!("scale.reference_cm must be positive, at most {MAX_CM}")));
        }
        if !(self.jaw.max_open_deg.is_finite() && (0.0..=60.0).contains(&self.jaw.max_open_deg)) {
            return Err(top("jaw.max_open_deg must be in [0, 60]".into()));
        }
        if !(self.lids.raise_cm.is_finite()
            && self.lids.tighten_cm.is_finite()
            && self.lids.lower_nasal_cm.is_finite()
            && (0.0..=MAX_LID_CM).contains(&self.lids.raise_cm)
            && (0.0..=MAX_LID_CM).contains(&self.lids.tighten_cm)
            && (0.0..=MAX_LID_CM).contains(&self.lids.lower_nasal_cm)
            && self
                .lids
                .squint()
                .iter()
                .all(|v| v.is_finite() && (0.0..=MAX_LID_CM).contains(v)))
        {
            return Err(top(format!(
                "lids.raise_cm, lids.tighten_cm, lids.lower_nasal_cm and lids.squint_cm must be in [0, {MAX_LID_CM}]"
            )));
        }
        for (i, m) in self.muscles.iter().enumerate() {
            let bad = |why: &str| LayoutError::Invalid {
                file: file.into(),
                entry: i,
                muscle: m.muscle.name().to_string(),
                why: why.into(),
            };
            let anchors: Vec<(&str, &Option<Anchor>)> = match m.kind {
                LayoutKind::Linear => vec![("origin", &m.origin), ("insertion", &m.insertion)],
                LayoutKind::Sphincter => vec![("centre", &m.centre)],
            };
            for (name, a) in anchors {
                let a = a
                    .as_ref()
                    .ok_or_else(|| bad(&format!("{name} is required for a {:?} muscle", m.kind)))?;
                if a.at.is_empty() || a.at.len() > 68 || a.at.iter().any(|&l| l >= 68) {
                    return Err(bad(&format!("{name}.at must list 1-68 landmarks 0-67")));
                }
                if a.offset.iter().any(|v| !(v.is_finite() && v.abs() <= MAX_CM)) {
                    return Err(bad(&format!("{name}.offset must be finite, at most {MAX_CM} cm")));
                }
            }
            if m.kind == LayoutKind::Sphincter {
                let ax = m
                    .semi_axes_cm
                    .ok_or_else(|| bad("semi_axes_cm is required for a sphincter"))?;
                if ax.iter().any(|v| !(v.is_finite() && *v > 0.0 && *v <= MAX_CM)) {
                    return Err(bad(&format!("semi_axes_cm must be positive, at most {MAX_CM}")));
                }
                if m.normal
                    .is_some_and(|n| !(n.iter().all(|v| v.is_finite()) && n.iter().any(|v| *v != 0.0)))
                {
                    return Err(bad("normal must be finite and not zero"));
                }
                if let Some([from, to]) = m.arc_deg {
                    if !(from.is_finite() && to.is_finite() && from < to && to - from <= 360.0) {
                        return Err(bad("arc_deg must be [from, to] with from < to <= from + 360"));
                    }
                } else if m.fibers < 3 {
                    return Err(bad("a sphincter needs at least 3 fibers"));
                }
            }
            if let Some(p) = &m.painted {
                if m.kind != LayoutKind::Linear {
                    return Err(bad("painted is for a linear muscle"));
                }
                if p.vertex_count == 0 || p.vertex_count > 4_000_000 {
                    return Err(bad("painted.vertex_count must be 1-4000000"));
                }
                if p.weights.len() > MAX_PAINTED.min(p.vertex_count) {
                    return Err(bad("painted.weights lists more points than the mesh has"));
                }
                if let Some((k, (v, w))) = p
                    .weights
                    .iter()
                    .enumerate()
                    .find(|(_, (v, w))| *v as usize >= p.vertex_count || !(w.is_finite() && *w > 0.0 && *w <= 1.0))
                {
                    return Err(bad(&format!(
                        "painted.weights[{k}] = [{v}, {w}]: a vertex below {} with a weight in (0, 1]",
                        p.vertex_count
                    )));
                }
            }
            if m.fibers == 0 || m.fibers > 64 {
                return Err(bad("fibers must be 1-64"));
            }
            if !(m.head_radius_cm.is_finite() && m.head_radius_cm > 0.0 && m.head_radius_cm <= MAX_CM) {
                return Err(bad(&format!("head_radius_cm must be positive, at most {MAX_CM}")));
            }
            // Forces add up over fibers, heads and sweeps in f32: a bound keeps them finite.
            if !(m.max_force.is_finite() && (0.0..=MAX_FORCE).contains(&m.max_force)) {
                return Err(bad(&format!("max_force must be in [0, {MAX_FORCE}]")));
            }
            if !(m.spread_cm.is_finite() && (0.0..=MAX_CM).contains(&m.spread_cm)) {
                return Err(bad(&format!("spread_cm must be in [0, {MAX_CM}]")));
            }
            if let Some(name) = &m.name
                && (name.trim().is_empty() || name.chars().count() > MAX_NAME || name.chars().any(char::is_control))
            {
                return Err(bad(&format!(
                    "name must be 1-{MAX_NAME} characters, not blank, without control characters"
                )));
            }
            if m.midline && m.side.is_some() {
                return Err(bad("a midline muscle has no side"));
            }
            if m.midline != m.muscle.is_midline() {
                return Err(bad(if m.muscle.is_midline() {
                    "this muscle is unpaired: mark it \"midline\": true"
                } else {
                    "this muscle is paired: it cannot be midline"
                }));
            }
        }
        Ok(())
    }

    /// Writes the layout as pretty JSON (what the editor saves).
    pub fn to_json_string(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }
}
