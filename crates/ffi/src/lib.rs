//! # tension-ffi
//!
//! A C ABI over tension (Platt & Badler 1981: FACS Action Units drive muscles, muscles pull a
//! tension net of skin, the skin moves by force reflection), for hosts written in C, C++, C#,
//! Python or anything else that calls C. The header is `include/tension.h` at the repository root,
//! generated from this crate by cbindgen.
//!
//! The flow: make a head (`tension_head_generate`, or `tension_head_load` for an OBJ/glTF and its
//! landmarks JSON), rig it with a layout (`tension_face_new`; `tension_face_new_default` does both
//! for the default head), pose it (`tension_face_pose` with `6+12E`), or step a pose, muscle
//! activations or a timeline frame by frame (`tension_face_begin_pose`, `tension_face_play`, then
//! `tension_face_step`), and copy positions, normals, indices and landmarks into your buffers.
//! The solver is the CPU one (`Face::default_solver_config`): no GPU is needed.
//!
//! ## Errors
//!
//! Every fallible function returns a [`TensionStatus`] (`TENSION_STATUS_OK` = 0). On any other
//! code, `tension_last_error` (or `tension_last_error_message`, a copy into your buffer) gives a
//! one-line UTF-8 message on the calling thread: the function, then the error with its place as
//! the library says it ("tension_face_pose: FACS: bad intensity in `12X` at byte 2: use A, B, C, D
//! or E", a file's path and line). Every call that returns a status (and every `*_free`) first clears it, so it
//! always belongs to the last such call. No panic crosses the boundary: one is caught
//! and returned as `TENSION_STATUS_PANIC` (this needs the default `panic = "unwind"`; a host
//! building this crate with `panic = "abort"` gets an abort instead).
//!
//! Every pointer argument is checked: a null one is `TENSION_STATUS_NULL_POINTER` (except those
//! documented as optional), a misaligned buffer `TENSION_STATUS_INVALID_ARGUMENT`, a buffer
//! shorter than needed `TENSION_STATUS_BUFFER_TOO_SMALL`; a refused call writes nothing into the
//! caller's buffers, and a failed constructor leaves null in its `out` pointer. What cannot be
//! checked is each function's `# Safety` contract: a non-null pointer must point to as much live
//! memory as its length says, and a handle must be live (not freed).
//!
//! ## Memory
//!
//! * Handles (`TensionHead`, `TensionLayout`, `TensionFace`, `TensionTimeline`) are made by the
//!   library and owned by the caller, who frees each exactly once with its `*_free` function
//!   (null is ignored). A face does not need the head, layout or timeline it was made or played
//!   with: they may be freed at any time.
//! * Buffers are the caller's: the caller allocates, passes the pointer and its length in
//!   elements (floats for positions and normals: 3 per vertex; `uint32_t` for indices), and the
//!   library fills them. Counts come from `tension_face_vertex_count`,
//!   `tension_face_triangle_count`, `tension_muscle_channel_count`, `tension_rigid_field_count` and
//!   `TENSION_LANDMARK_COUNT`.
//! * Strings the library returns are either static (channel and field names, status names, the
//!   version: valid forever, never freed) or the last-error message of `tension_last_error`,
//!   owned by the library and valid until the next call into the library on the same thread;
//!   `tension_last_error_message` copies it into a caller buffer instead.
//! * Strings the caller passes (notation, paths, JSON, CSV) are NUL-terminated UTF-8, read during
//!   the call only.
//!
//! ## Threads
//!
//! * Distinct faces share nothing: use each on its own thread, all at once.
//! * One face may also be called from several threads at once: each face guards its state with
//!   a mutex, so the calls run one after another (a positions read never sees a half-solved
//!   frame, but which of two racing calls runs first is the callers' affair).
//! * A face may be made, used and freed on different threads (it is `Send`).
//! * Heads, layouts and timelines are immutable after they are made: use one from any number of
//!   threads at once, e.g. one timeline played on many faces.
//! * Freeing a handle while another thread still uses it is undefined behaviour, as in C.
//! * The last-error message is per thread.
//!
//! ## ABI version
//!
//! `tension_abi_version()` returns [`TENSION_ABI_VERSION`], the `TENSION_ABI_VERSION` define of the
//! header: a host compares the two at start-up. It grows whenever a function, type or code
//! changes meaning or layout; additions that break nothing keep it.

mod error;
mod face;
mod head;
mod ptr;
mod timeline;

use std::ffi::c_char;

pub use crate::error::TensionStatus;
pub use crate::face::{
    TENSION_LANDMARK_COUNT, TensionFace, TensionStep, tension_face_begin_muscle_activations, tension_face_begin_pose,
    tension_face_free, tension_face_indices, tension_face_landmark_positions, tension_face_landmark_vertices,
    tension_face_muscle_status, tension_face_new, tension_face_new_default, tension_face_normals, tension_face_play,
    tension_face_pose, tension_face_positions, tension_face_relax, tension_face_rigid_status,
    tension_face_set_increments, tension_face_set_muscle_activations, tension_face_step, tension_face_stop,
    tension_face_triangle_count, tension_face_vertex_count, tension_muscle_channel_count, tension_muscle_channel_name,
    tension_rigid_field_count, tension_rigid_field_name,
};
pub use crate::head::{
    TENSION_DEFAULT_RESOLUTION, TENSION_MAX_RESOLUTION, TENSION_MIN_RESOLUTION, TensionHead, TensionLayout,
    tension_head_free, tension_head_generate, tension_head_load, tension_head_vertex_count, tension_layout_default,
    tension_layout_free, tension_layout_from_json, tension_layout_load,
};
pub use crate::timeline::{
    TENSION_PRESENCE_GATES, TENSION_PRESENCE_IGNORE, TensionTimeline, tension_timeline_duration,
    tension_timeline_frame_count, tension_timeline_free, tension_timeline_from_json,
    tension_timeline_from_openface_csv, tension_timeline_load,
};

/// The version of this C ABI; `tension_abi_version()` returns it. It grows whenever a function,
/// type or status code changes meaning or layout.
pub const TENSION_ABI_VERSION: u32 = 1;

/// The ABI version of the library loaded: compare it with `TENSION_ABI_VERSION` from the header
/// the host was compiled against.
#[unsafe(no_mangle)]
pub extern "C" fn tension_abi_version() -> u32 {
    TENSION_ABI_VERSION
}

/// The library's version (the crate's, e.g. `0.1.0`) as a static NUL-terminated string; never
/// free it.
#[unsafe(no_mangle)]
pub extern "C" fn tension_version() -> *const c_char {
    const VERSION: &std::ffi::CStr =
        match std::ffi::CStr::from_bytes_with_nul(concat!(env!("CARGO_PKG_VERSION"), "\0").as_bytes()) {
            Ok(v) => v,
            Err(_) => c"unknown",
        };
    VERSION.as_ptr()
}

/// The name of status code `status` (`OK`, `NULL_POINTER`, `NOTATION`, ...: the header's
/// `TENSION_STATUS_` names without the prefix) as a static NUL-terminated string, or `UNKNOWN`
/// for a number that is no code; never free it.
#[unsafe(no_mangle)]
pub extern "C" fn tension_status_name(status: i32) -> *const c_char {
    usize::try_from(status)
        .ok()
        .and_then(|i| TensionStatus::ALL.get(i))
        .map_or(c"UNKNOWN", |s| s.name())
        .as_ptr()
}

/// The last error on the calling thread, as a NUL-terminated UTF-8 string: the message of the
/// last call that returns a status, or an empty string if that call succeeded. The string is owned by
/// the library and valid until the next call into the library on this thread (copy it to keep
/// it). Never null. Calling this function does not change it.
#[unsafe(no_mangle)]
pub extern "C" fn tension_last_error() -> *const c_char {
    crate::error::last_error_ptr()
}

/// The length in bytes of the calling thread's last error (without the terminating NUL): a
/// buffer for `tension_last_error_message` needs one byte more. Does not change the last error.
#[unsafe(no_mangle)]
pub extern "C" fn tension_last_error_length() -> usize {
    crate::error::with_last_error(|m| m.to_bytes().len())
}

/// Copies the calling thread's last error, NUL-terminated, into `buf` of `len` bytes. Returns
/// `TENSION_STATUS_BUFFER_TOO_SMALL` (writing nothing) when `len` is not above
/// `tension_last_error_length`, `TENSION_STATUS_NULL_POINTER` for a null `buf`. It does not change
/// the last error, whatever it returns.
///
/// # Safety
///
/// `buf` is null or valid for writing `len` bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_last_error_message(buf: *mut c_char, len: usize) -> TensionStatus {
    crate::error::with_last_error(|message| {
        let bytes = message.to_bytes_with_nul();
        // SAFETY: `buf` is writable for `len` bytes, as the caller guarantees.
        match unsafe { ptr::out_slice(buf.cast::<u8>(), len, bytes.len(), "buf") } {
            Ok(dst) => {
                dst.copy_from_slice(bytes);
                TensionStatus::Ok
            }
            Err(e) => e.status,
        }
    })
}
