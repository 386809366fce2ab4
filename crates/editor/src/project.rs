//! The editor's project file: one JSON document with the head, the muscle layout, the AU table's
//! rows, the AU pose being tried and an optional timeline, versioned by its `format` tag, saved
//! atomically; and the undo history over it.
//!
//! ```json
//! {
//!   "format": "tension-editor-project/1",
//!   "head": { "kind": "default", "resolution": 7000 },
//!   "layout": { "format": "tension-muscle-layout/1", ... },
//!   "table": { "combine": "probabilistic_or", "aus": { "4": [ ... ] } },
//!   "pose": [ { "au": 12, "side": "both", "value": 1.0 } ],
//!   "timeline": null
//! }
//! ```
//! `head` is `{"kind": "default", "resolution": N}` or `{"kind": "mesh", "path": "head.obj",
//! "landmarks": "head.json"}` (paths relative to the project file, or absolute). `layout` is
//! what `animate --layout` reads and `table` what `animate --table` reads (every row, so the file
//! says what the face does without the built-in table).

use std::path::{Path, PathBuf};

use face::rig::MuscleLayout;
use facs::{ActionUnit, AuIntensities, Laterality, MuscleTable, Timeline};
use serde::{Deserialize, Serialize};

/// The format tag this version writes and reads.
pub const PROJECT_FORMAT: &str = "tension-editor-project/1";
/// Largest project file read, bytes.
pub const MAX_PROJECT_BYTES: u64 = 64 << 20;

/// Which head a project animates.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum HeadChoice {
    /// The generated default head at a vertex count.
    Default {
        /// Vertex count asked for.
        resolution: usize,
    },
    /// A mesh file with its landmarks file.
    Mesh {
        /// The mesh (`.obj`, `.gltf`, `.glb`).
        path: PathBuf,
        /// Its 68 landmarks (JSON), unless the glTF's extras hold them.
        #[serde(default)]
        landmarks: Option<PathBuf>,
    },
}

/// One AU of the pose being tried.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseAu {
    /// The AU's number.
    pub au: u8,
    /// `both`, `left` or `right`.
    pub side: PoseSide,
    /// Intensity 0-1 (E = 1).
    pub value: f32,
}

/// The side of a [`PoseAu`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PoseSide {
    /// Both sides.
    Both,
    /// The subject's left.
    Left,
    /// The subject's right.
    Right,
}

impl PoseSide {
    /// The facs laterality.
    pub fn laterality(self) -> Laterality {
        match self {
            PoseSide::Both => Laterality::Both,
            PoseSide::Left => Laterality::Left,
            PoseSide::Right => Laterality::Right,
        }
    }

    /// From a facs laterality (`U` drives the right side).
    pub fn from_laterality(l: Laterality) -> PoseSide {
        match l {
            Laterality::Both => PoseSide::Both,
            Laterality::Left => PoseSide::Left,
            _ => PoseSide::Right,
        }
    }
}

/// The whole editable state that is saved: what undo and redo step through.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Project {
    /// [`PROJECT_FORMAT`].
    pub format: String,
    /// The head.
    pub head: HeadChoice,
    /// The muscle layout.
    pub layout: MuscleLayout,
    /// The AU table (facs JSON, every row).
    pub table: serde_json::Value,
    /// The AU pose being tried.
    #[serde(default)]
    pub pose: Vec<PoseAu>,
    /// A timeline (facs JSON, [`Timeline::from_json_str`]'s format), if one was made or imported.
    #[serde(default)]
    pub timeline: Option<serde_json::Value>,
}

/// A project that cannot be read or written.
#[derive(Debug, thiserror::Error)]
pub enum ProjectError {
    /// The file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The file is not a project of this version.
    #[error("{path}: {why}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// What is wrong, and where.
        why: String,
    },
}

impl Project {
    /// A new project on the default head with the shipped layout and table.
    pub fn new_default(resolution: usize) -> Result<Project, face::rig::LayoutError> {
        Ok(Project {
            format: PROJECT_FORMAT.into(),
            head: HeadChoice::Default { resolution },
            layout: MuscleLayout::default_layout()?,
            table: table_json(&MuscleTable::default()),
            pose: Vec::new(),
            timeline: None,
        })
    }

    /// The AU table.
    pub fn table(&self) -> Result<MuscleTable, facs::JsonError> {
        MuscleTable::from_json_str(&self.table.to_string())
    }

    /// Sets the AU table.
    pub fn set_table(&mut self, table: &MuscleTable) {
        self.table = table_json(table);
    }

    /// The pose as intensities.
    pub fn intensities(&self) -> AuIntensities {
        let mut out = AuIntensities::new();
        for p in &self.pose {
            if let Some(au) = ActionUnit::new(p.au) {
                out.set(au, p.side.laterality(), p.value.clamp(0.0, 1.0));
            }
        }
        out
    }

    /// Sets the pose from intensities.
    pub fn set_intensities(&mut self, aus: &AuIntensities) {
        self.pose = aus
            .iter()
            .filter(|(_, _, v)| *v > 0.0)
            .map(|(au, l, v)| PoseAu {
                au: au.number(),
                side: PoseSide::from_laterality(l),
                value: v,
            })
            .collect();
    }

    /// Reads a project file; errors name the file and, for JSON, the line and column.
    pub fn load(path: &Path) -> Result<Project, ProjectError> {
        let invalid = |why: String| ProjectError::Invalid {
            path: path.to_path_buf(),
            why,
        };
        let meta = std::fs::metadata(path).map_err(|source| ProjectError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        if !meta.is_file() {
            return Err(invalid("not a regular file".into()));
        }
        if meta.len() > MAX_PROJECT_BYTES {
            return Err(invalid(format!(
                "{} bytes, more than the limit of {MAX_PROJECT_BYTES}",
                meta.len()
            )));
        }
        let text = std::fs::read_to_string(path).map_err(|source| ProjectError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let project: Project = serde_json::from_str(&text)
            .map_err(|e| invalid(format!("line {}, column {}: {e}", e.line(), e.column())))?;
        if project.format != PROJECT_FORMAT {
            return Err(invalid(format!(
                "format must be \"{PROJECT_FORMAT}\", got \"{}\"",
                facs::clip(&project.format)
            )));
        }
        // The layout and table go through their own checks (ranges, names).
        MuscleLayout::from_json_str(&serde_json::to_string(&project.layout).unwrap_or_default(), "layout")
            .map_err(|e| invalid(format!("layout: {e}")))?;
        project.table().map_err(|e| invalid(format!("table: {e}")))?;
        if let Some(t) = &project.timeline {
            Timeline::from_json_str(&t.to_string()).map_err(|e| invalid(format!("timeline: {e}")))?;
        }
        for (i, p) in project.pose.iter().enumerate() {
            if ActionUnit::new(p.au).is_none() {
                return Err(invalid(format!("pose[{i}].au: {} is not a FACS action unit", p.au)));
            }
            if !(p.value.is_finite() && (0.0..=1.0).contains(&p.value)) {
                return Err(invalid(format!("pose[{i}].value: {} is not in [0, 1]", p.value)));
            }
        }
        Ok(project)
    }

    /// Writes the project atomically: a temporary file beside `path`, synced, then renamed over
    /// it, so a crash leaves either the old file or the new one.
    pub fn save(&self, path: &Path) -> Result<(), ProjectError> {
        let io = |source| ProjectError::Io {
            path: path.to_path_buf(),
            source,
        };
        let text = serde_json::to_string_pretty(self).map_err(|e| ProjectError::Invalid {
            path: path.to_path_buf(),
            why: e.to_string(),
        })?;
        let dir = path
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
        let write = || -> std::io::Result<()> {
            use std::io::Write;
            let mut f = std::fs::File::create(&tmp)?;
            f.write_all(text.as_bytes())?;
            f.write_all(b"\n")?;
            f.sync_all()?;
            std::fs::rename(&tmp, path)
        };
        write().map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            io(e)
        })
    }
}

/// A table as its JSON override document with every row.
pub fn table_json(table: &MuscleTable) -> serde_json::Value {
    serde_json::from_str(&table.to_json_string()).unwrap_or(serde_json::Value::Null)
}

/// Undo and redo over whole project states (a project is small: a layout, a table, a pose).
#[derive(Clone, Debug, Default)]
pub struct History {
    undo: Vec<Project>,
    redo: Vec<Project>,
}

/// Most steps kept.
pub const HISTORY_DEPTH: usize = 200;

impl History {
    /// Records `before`, the state an edit is about to change.
    pub fn record(&mut self, before: Project) {
        if self.undo.last() == Some(&before) {
            return;
        }
        self.undo.push(before);
        if self.undo.len() > HISTORY_DEPTH {
            self.undo.remove(0);
        }
        self.redo.clear();
    }

    /// The state before the last edit, taking `now` onto the redo stack.
    pub fn undo(&mut self, now: Project) -> Option<Project> {
        let prev = self.undo.pop()?;
        self.redo.push(now);
        Some(prev)
    }

    /// The state the last undo left, taking `now` onto the undo stack.
    pub fn redo(&mut self, now: Project) -> Option<Project> {
        let next = self.redo.pop()?;
        self.undo.push(now);
        Some(next)
    }

    /// Whether there is something to undo.
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    /// Whether there is something to redo.
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }
}
