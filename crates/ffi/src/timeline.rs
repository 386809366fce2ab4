//! Timelines: the facs JSON timeline or an OpenFace CSV, read once and played on any face.

use std::ffi::c_char;
use std::path::Path;
use std::sync::Arc;

use facs::{IntensityScale, OpenFaceRecording, Presence, Timeline};

use crate::error::{Error, TensionStatus, guard, guard_void};
use crate::ptr;

/// OpenFace's convention for an OpenFace CSV: an AU whose presence (`AUxx_c`) is 0 in a frame is
/// absent there, whatever its intensity (`AUxx_r`).
pub const TENSION_PRESENCE_GATES: u32 = 0;
/// Read an OpenFace CSV's intensity columns alone (presence still drives presence-only AUs).
pub const TENSION_PRESENCE_IGNORE: u32 = 1;

/// A FACS timeline (events and tracks of AU intensity over time). Opaque; made by
/// `tension_timeline_load`, `tension_timeline_from_json` or `tension_timeline_from_openface_csv`,
/// freed by `tension_timeline_free`. Immutable once made: one timeline may be played on any
/// number of faces, from any threads, at once.
pub struct TensionTimeline {
    pub(crate) inner: Arc<Timeline>,
}

fn presence(value: u32) -> Result<Presence, Error> {
    match value {
        TENSION_PRESENCE_GATES => Ok(Presence::Gates),
        TENSION_PRESENCE_IGNORE => Ok(Presence::Ignore),
        other => Err(Error::invalid(format!(
            "presence {other} is neither TENSION_PRESENCE_GATES (0) nor TENSION_PRESENCE_IGNORE (1)"
        ))),
    }
}

/// The frame rate `fps` if it is one: finite and positive.
pub(crate) fn check_fps(fps: f64) -> Result<f64, Error> {
    if fps.is_finite() && fps > 0.0 {
        Ok(fps)
    } else {
        Err(Error::invalid(format!("{fps} frames per second is not a frame rate")))
    }
}

/// Hands a new timeline handle to the caller through `out`.
///
/// # Safety
///
/// `out` is valid for writing one pointer.
unsafe fn give_timeline(out: *mut *mut TensionTimeline, timeline: facs::Timeline) {
    // SAFETY: as the caller guarantees.
    unsafe {
        ptr::give(
            out,
            TensionTimeline {
                inner: Arc::new(timeline),
            },
        )
    }
}

/// Reads a timeline file: an OpenFace CSV (by a `.csv` extension or a first line starting
/// `frame`, its presence columns read by `presence`, `TENSION_PRESENCE_GATES` or
/// `TENSION_PRESENCE_IGNORE`) or the facs JSON timeline. Letter intensities use the default scale.
///
/// Returns `TENSION_STATUS_IO` for a file that cannot be read and `TENSION_STATUS_FORMAT` for one
/// that does not parse (the message gives the file and the line, column or field).
///
/// # Safety
///
/// `path` is a NUL-terminated UTF-8 path; `out` is valid for writing one pointer and receives the
/// new timeline (null on failure).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_timeline_load(
    path: *const c_char,
    presence: u32,
    out: *mut *mut TensionTimeline,
) -> TensionStatus {
    guard("tension_timeline_load", || {
        // SAFETY: `out` is writable, as the caller guarantees.
        unsafe { ptr::clear_out(out, "out") }?;
        // SAFETY: a NUL-terminated string, as the caller guarantees.
        let path = unsafe { ptr::read_str(path, "path") }?;
        let presence = self::presence(presence)?;
        let timeline = facs::load_timeline_with(Path::new(path), &IntensityScale::default(), presence)?;
        // SAFETY: `out` was checked writable at the start.
        unsafe { give_timeline(out, timeline) };
        Ok(())
    })
}

/// Parses a facs JSON timeline from text.
///
/// # Safety
///
/// `json` is a NUL-terminated UTF-8 string; `out` is valid for writing one pointer and receives
/// the new timeline (null on failure).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_timeline_from_json(
    json: *const c_char,
    out: *mut *mut TensionTimeline,
) -> TensionStatus {
    guard("tension_timeline_from_json", || {
        // SAFETY: `out` is writable, as the caller guarantees.
        unsafe { ptr::clear_out(out, "out") }?;
        // SAFETY: a NUL-terminated string, as the caller guarantees.
        let json = unsafe { ptr::read_str(json, "json") }?;
        let timeline = Timeline::from_json_str(json)?;
        // SAFETY: `out` was checked writable at the start.
        unsafe { give_timeline(out, timeline) };
        Ok(())
    })
}

/// Parses an OpenFace CSV from text (its first face), presence columns read by `presence`
/// (`TENSION_PRESENCE_GATES` or `TENSION_PRESENCE_IGNORE`).
///
/// # Safety
///
/// `csv` is a NUL-terminated UTF-8 string; `out` is valid for writing one pointer and receives
/// the new timeline (null on failure).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_timeline_from_openface_csv(
    csv: *const c_char,
    presence: u32,
    out: *mut *mut TensionTimeline,
) -> TensionStatus {
    guard("tension_timeline_from_openface_csv", || {
        // SAFETY: `out` is writable, as the caller guarantees.
        unsafe { ptr::clear_out(out, "out") }?;
        // SAFETY: a NUL-terminated string, as the caller guarantees.
        let csv = unsafe { ptr::read_str(csv, "csv") }?;
        let presence = self::presence(presence)?;
        let recording = OpenFaceRecording::from_csv_str(csv)?;
        let timeline = recording.to_timeline_with(&IntensityScale::default(), presence);
        // SAFETY: `out` was checked writable at the start.
        unsafe { give_timeline(out, timeline) };
        Ok(())
    })
}

/// Writes the timeline's end (the last event's offset or track key), seconds, to `out`.
///
/// # Safety
///
/// `timeline` is a live timeline or null; `out` is valid for writing one `double`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_timeline_duration(timeline: *const TensionTimeline, out: *mut f64) -> TensionStatus {
    guard("tension_timeline_duration", || {
        // SAFETY: a live timeline or null, as the caller guarantees.
        let timeline = unsafe { ptr::handle(timeline, "timeline") }?;
        // SAFETY: writable, as the caller guarantees.
        unsafe { ptr::write_out(out, timeline.inner.duration(), "out") }
    })
}

/// Writes to `out` how many frames playing the timeline at `fps` takes (`tension_face_play`):
/// frame k at k / fps seconds, from 0 through the timeline's end.
///
/// Returns `TENSION_STATUS_INVALID_ARGUMENT` for an `fps` that is not finite and positive.
///
/// # Safety
///
/// `timeline` is a live timeline or null; `out` is valid for writing one `uint64_t`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_timeline_frame_count(
    timeline: *const TensionTimeline,
    fps: f64,
    out: *mut u64,
) -> TensionStatus {
    guard("tension_timeline_frame_count", || {
        // SAFETY: a live timeline or null, as the caller guarantees.
        let timeline = unsafe { ptr::handle(timeline, "timeline") }?;
        let fps = check_fps(fps)?;
        let frames = timeline.inner.frame_times(fps).size_hint().0 as u64;
        // SAFETY: writable, as the caller guarantees.
        unsafe { ptr::write_out(out, frames, "out") }
    })
}

/// Frees a timeline (null is ignored). A face playing it keeps its own reference, so freeing
/// a timeline mid-play is allowed.
///
/// # Safety
///
/// `timeline` is null or a live timeline not used again afterwards, and no other thread is
/// using it.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_timeline_free(timeline: *mut TensionTimeline) {
    guard_void("tension_timeline_free", || {
        // SAFETY: null or a live timeline used by no one else, as the caller guarantees.
        unsafe { ptr::free(timeline) }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presence_codes_are_the_two_rules_and_nothing_else() {
        assert_eq!(presence(TENSION_PRESENCE_GATES).unwrap(), Presence::Gates);
        assert_eq!(presence(TENSION_PRESENCE_IGNORE).unwrap(), Presence::Ignore);
        let e = presence(7).unwrap_err();
        assert_eq!(e.status, TensionStatus::InvalidArgument);
        assert!(e.message.contains("presence 7"), "{}", e.message);
    }

    #[test]
    fn a_frame_rate_is_finite_and_positive() {
        assert_eq!(check_fps(24.0).unwrap(), 24.0);
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert_eq!(check_fps(bad).unwrap_err().status, TensionStatus::InvalidArgument);
        }
    }
}
