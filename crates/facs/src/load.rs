//! Reading a timeline from a file: an OpenFace CSV or the facs JSON timeline, picked by
//! extension or content, size-limited and refused unless a regular file.

use std::io::Read;
use std::path::Path;

use crate::error::LoadError;
use crate::intensity::IntensityScale;
use crate::openface::OpenFaceRecording;
use crate::timeline::Timeline;

/// Largest timeline file (JSON or OpenFace CSV) [`load_timeline`] reads, bytes: 256 MiB.
pub const MAX_TIMELINE_FILE_BYTES: u64 = 256 << 20;

/// Reads a timeline: an OpenFace CSV (by a `.csv` extension or a first line starting `frame`,
/// converted with `scale`) or the facs JSON timeline. Anything but a regular file, and files over
/// [`MAX_TIMELINE_FILE_BYTES`], are refused before they are read in full.
///
/// ```
/// let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
///     .join("../../assets/facs/smile_then_cheek.timeline.json");
/// let timeline = facs::load_timeline(&path, &facs::IntensityScale::default())?;
/// assert!(timeline.duration() > 0.0);
/// # Ok::<(), facs::LoadError>(())
/// ```
pub fn load_timeline(path: &Path, scale: &IntensityScale) -> Result<Timeline, LoadError> {
    let bytes = read_regular_file(path, MAX_TIMELINE_FILE_BYTES)?;
    let text = String::from_utf8(bytes).map_err(|e| LoadError::NotUtf8 {
        path: path.to_path_buf(),
        at: e.utf8_error().valid_up_to(),
    })?;
    let is_csv = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("csv"))
        || text.trim_start().to_ascii_lowercase().starts_with("frame");
    if is_csv {
        let rec = OpenFaceRecording::from_csv_str(&text).map_err(|source| LoadError::OpenFace {
            path: path.to_path_buf(),
            source,
        })?;
        Ok(rec.to_timeline(scale))
    } else {
        Timeline::from_json_str(&text).map_err(|source| LoadError::Json {
            path: path.to_path_buf(),
            source,
        })
    }
}

/// All of `path` if it is a regular file of at most `limit` bytes. Reads at most `limit + 1`
/// bytes, so a file that grows while it is read is refused too.
fn read_regular_file(path: &Path, limit: u64) -> Result<Vec<u8>, LoadError> {
    let io = |source| LoadError::Io {
        path: path.to_path_buf(),
        source,
    };
    let meta = std::fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        return Err(LoadError::NotAFile {
            path: path.to_path_buf(),
        });
    }
    let too_large = |bytes| LoadError::TooLarge {
        path: path.to_path_buf(),
        bytes,
        limit,
    };
    if meta.len() > limit {
        return Err(too_large(meta.len()));
    }
    let file = std::fs::File::open(path).map_err(io)?;
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(limit + 1).read_to_end(&mut bytes).map_err(io)?;
    if bytes.len() as u64 > limit {
        return Err(too_large(bytes.len() as u64));
    }
    Ok(bytes)
}
