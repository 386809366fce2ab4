//! Reading a timeline from a file: an OpenFace CSV or the facs JSON timeline, picked by
//! extension or content, size-limited and refused unless a regular file.

use std::path::Path;

use crate::error::LoadError;
use crate::intensity::IntensityScale;
use crate::openface::{OpenFaceRecording, Presence};
use crate::timeline::Timeline;

/// Largest timeline file (JSON or OpenFace CSV) [`load_timeline`] reads, bytes: 256 MiB, as for
/// every file this crate reads.
pub const MAX_TIMELINE_FILE_BYTES: u64 = crate::json::MAX_FILE_BYTES;

/// Reads a timeline: an OpenFace CSV (by a `.csv` extension or a first line starting `frame`,
/// converted with `scale`) or the facs JSON timeline. Anything but a regular file, files over
/// [`MAX_TIMELINE_FILE_BYTES`] and text that is not UTF-8 are refused ([`LoadError::Io`]), by the
/// reader [`Timeline::load`] and [`OpenFaceRecording::load`] use too.
///
/// ```
/// let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
///     .join("../../assets/facs/smile_then_cheek.timeline.json");
/// let timeline = facs::load_timeline(&path, &facs::IntensityScale::default())?;
/// assert!(timeline.duration() > 0.0);
/// # Ok::<(), facs::LoadError>(())
/// ```
pub fn load_timeline(path: &Path, scale: &IntensityScale) -> Result<Timeline, LoadError> {
    load_timeline_with(path, scale, Presence::Gates)
}

/// [`load_timeline`] with the given rule for an OpenFace CSV's presence columns (a facs JSON
/// timeline has none).
pub fn load_timeline_with(path: &Path, scale: &IntensityScale, presence: Presence) -> Result<Timeline, LoadError> {
    let text = crate::json::read_text(path).map_err(|source| LoadError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let is_csv = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("csv"))
        || text.trim_start().to_ascii_lowercase().starts_with("frame");
    if is_csv {
        let rec = OpenFaceRecording::from_csv_str(&text).map_err(|source| LoadError::OpenFace {
            path: path.to_path_buf(),
            source,
        })?;
        Ok(rec.to_timeline_with(scale, presence))
    } else {
        Timeline::from_json_str(&text).map_err(|source| LoadError::Json {
            path: path.to_path_buf(),
            source,
        })
    }
}
