//! Reading the 68 landmarks from JSON: `{"landmarks68": [68 vertex ids], ...}`.
//! Other keys (sources, conventions, rigid vertex lists) are tolerated and ignored.

use std::path::Path;

use serde_json::Value;

use crate::error::{ImportError, Place};
use crate::landmarks::Landmarks68;

/// Reads `{"landmarks68": [...]}` from `path` and checks the ids against `vertex_count`.
pub fn load_landmarks_json(path: &Path, vertex_count: usize) -> Result<Landmarks68, ImportError> {
    let bytes = super::read_regular_file(path, super::limits::MAX_LANDMARKS_FILE_BYTES)?;
    let value: Value = serde_json::from_slice(&bytes).map_err(|e| ImportError::Syntax {
        path: path.to_path_buf(),
        place: Place::LineColumn(e.line(), e.column()),
        message: crate::error::clip_words(&e.to_string()),
    })?;
    let list = value.get("landmarks68").ok_or_else(|| ImportError::MissingLandmarks {
        path: path.to_path_buf(),
        place: Place::Item("top-level object".into()),
    })?;
    landmarks_from_value(list, path, "landmarks68", vertex_count)
}

/// Interprets `list` (found at `place` in `path`) as 68 vertex ids below `vertex_count`.
pub(crate) fn landmarks_from_value(
    list: &Value,
    path: &Path,
    place: &str,
    vertex_count: usize,
) -> Result<Landmarks68, ImportError> {
    let items = list.as_array().ok_or_else(|| ImportError::Syntax {
        path: path.to_path_buf(),
        place: Place::Item(place.to_string()),
        message: "expected an array of vertex ids".into(),
    })?;
    if items.len() != Landmarks68::COUNT {
        return Err(ImportError::LandmarkCount {
            path: path.to_path_buf(),
            place: Place::Item(place.to_string()),
            found: items.len(),
        });
    }
    let mut ids = [0u32; 68];
    for (i, (slot, item)) in ids.iter_mut().zip(items).enumerate() {
        let out_of_range = |id: i64| ImportError::LandmarkOutOfRange {
            path: path.to_path_buf(),
            place: Place::Item(format!("{place}[{i}]")),
            id,
            vertex_count,
        };
        let id = match item.as_u64() {
            Some(id) => id,
            None => {
                return Err(match item.as_f64() {
                    // Negative whole numbers are ids out of range; fractions and numbers past
                    // i64 are no ids at all, reported as written (not truncated).
                    Some(f) if f.fract() == 0.0 && item.is_i64() => out_of_range(f as i64),
                    Some(_) => ImportError::LandmarkNotAnId {
                        path: path.to_path_buf(),
                        place: Place::Item(format!("{place}[{i}]")),
                        found: crate::error::clip(&item.to_string()),
                        vertex_count,
                    },
                    None => ImportError::Syntax {
                        path: path.to_path_buf(),
                        place: Place::Item(format!("{place}[{i}]")),
                        message: format!("expected a vertex id, found {}", crate::error::clip(&item.to_string())),
                    },
                });
            }
        };
        if id >= vertex_count as u64 {
            return Err(match i64::try_from(id) {
                Ok(id) => out_of_range(id),
                Err(_) => ImportError::LandmarkNotAnId {
                    path: path.to_path_buf(),
                    place: Place::Item(format!("{place}[{i}]")),
                    found: id.to_string(),
                    vertex_count,
                },
            });
        }
        *slot = id as u32;
    }
    Ok(Landmarks68(ids))
}
