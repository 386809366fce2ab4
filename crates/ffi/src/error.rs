//! Status codes, the thread-local last-error message, and the guard every exported function runs
//! its body in (errors become codes, panics become [`TensionStatus::Panic`]).

use std::cell::RefCell;
use std::ffi::{CStr, CString, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

/// What a call returned. Every fallible function returns one; on anything but
/// `TENSION_STATUS_OK` the calling thread's last-error message (`tension_last_error`) says what
/// went wrong and where. The numbers are part of the ABI: they never change meaning, and new
/// codes are only ever added at the end.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TensionStatus {
    /// Success.
    Ok = 0,
    /// A pointer argument that must not be null was null.
    NullPointer = 1,
    /// An output buffer is shorter than the call needs; nothing was written to it.
    BufferTooSmall = 2,
    /// A string argument is not UTF-8.
    InvalidUtf8 = 3,
    /// An argument is out of range (a frame rate, an activation, an increment count, a count of
    /// values, a misaligned buffer).
    InvalidArgument = 4,
    /// FACS notation that does not parse (the message gives the byte offset).
    Notation = 5,
    /// A file could not be read (missing, not a regular file, too large).
    Io = 6,
    /// A file or string was read but its content is malformed (OBJ, glTF, layout JSON, timeline
    /// JSON, OpenFace CSV; the message gives the line or item).
    Format = 7,
    /// The generated head's parameters or resolution are out of range.
    Head = 8,
    /// The 68 landmarks are missing, or do not fit the mesh or describe a face.
    Landmarks = 9,
    /// The head cannot be rigged with the layout (mesh invariants, hints, the tension net).
    Rig = 10,
    /// The solver failed (diverged, became non-finite).
    Solver = 11,
    /// `tension_face_step` was called with no motion in progress.
    NoMotion = 12,
    /// A panic inside the library was caught; the handle it happened on may be unusable
    /// (later calls on it return this code too) and should be freed.
    Panic = 13,
}

impl TensionStatus {
    /// Every status, in code order.
    pub(crate) const ALL: [TensionStatus; 14] = [
        TensionStatus::Ok,
        TensionStatus::NullPointer,
        TensionStatus::BufferTooSmall,
        TensionStatus::InvalidUtf8,
        TensionStatus::InvalidArgument,
        TensionStatus::Notation,
        TensionStatus::Io,
        TensionStatus::Format,
        TensionStatus::Head,
        TensionStatus::Landmarks,
        TensionStatus::Rig,
        TensionStatus::Solver,
        TensionStatus::NoMotion,
        TensionStatus::Panic,
    ];

    /// The code's name as a NUL-terminated static string, e.g. `NOTATION`.
    pub(crate) fn name(self) -> &'static CStr {
        match self {
            TensionStatus::Ok => c"OK",
            TensionStatus::NullPointer => c"NULL_POINTER",
            TensionStatus::BufferTooSmall => c"BUFFER_TOO_SMALL",
            TensionStatus::InvalidUtf8 => c"INVALID_UTF8",
            TensionStatus::InvalidArgument => c"INVALID_ARGUMENT",
            TensionStatus::Notation => c"NOTATION",
            TensionStatus::Io => c"IO",
            TensionStatus::Format => c"FORMAT",
            TensionStatus::Head => c"HEAD",
            TensionStatus::Landmarks => c"LANDMARKS",
            TensionStatus::Rig => c"RIG",
            TensionStatus::Solver => c"SOLVER",
            TensionStatus::NoMotion => c"NO_MOTION",
            TensionStatus::Panic => c"PANIC",
        }
    }
}

/// An error on its way out of the library: its code and its one-line message.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Error {
    pub(crate) status: TensionStatus,
    pub(crate) message: String,
}

impl Error {
    pub(crate) fn new(status: TensionStatus, message: impl Into<String>) -> Error {
        Error {
            status,
            message: message.into(),
        }
    }

    pub(crate) fn null(what: &str) -> Error {
        Error::new(TensionStatus::NullPointer, format!("`{what}` is null"))
    }

    pub(crate) fn invalid(message: impl Into<String>) -> Error {
        Error::new(TensionStatus::InvalidArgument, message)
    }

    /// A typed error of the library crates with its code: the message is the error and its
    /// causes on one line, each said once, as the `animate` binary prints them.
    pub(crate) fn from_source(status: TensionStatus, error: &(dyn std::error::Error + 'static)) -> Error {
        Error::new(status, facs::one_line(error))
    }
}

impl From<face::ImportError> for Error {
    fn from(e: face::ImportError) -> Error {
        use face::ImportError as E;
        let status = match &e {
            E::Io { .. } | E::NotReadable { .. } => TensionStatus::Io,
            E::LandmarkCount { .. }
            | E::LandmarkOutOfRange { .. }
            | E::LandmarkNotAnId { .. }
            | E::MissingLandmarks { .. } => TensionStatus::Landmarks,
            _ => TensionStatus::Format,
        };
        Error::from_source(status, &e)
    }
}

impl From<face::HeadError> for Error {
    fn from(e: face::HeadError) -> Error {
        Error::from_source(TensionStatus::Head, &e)
    }
}

impl From<face::rig::LayoutError> for Error {
    fn from(e: face::rig::LayoutError) -> Error {
        let status = match &e {
            face::rig::LayoutError::Io { .. } => TensionStatus::Io,
            _ => TensionStatus::Format,
        };
        Error::from_source(status, &e)
    }
}

impl From<face::RigError> for Error {
    fn from(e: face::RigError) -> Error {
        use face::RigError as E;
        match e {
            E::Layout(layout) => layout.into(),
            E::Head(head) => head.into(),
            E::Landmarks(_) => Error::from_source(TensionStatus::Landmarks, &e),
            E::Solve(_) => Error::from_source(TensionStatus::Solver, &e),
            E::Facs(_) => Error::from_source(TensionStatus::Notation, &e),
            E::Mesh(_) | E::Hint(_) | E::Net(_) => Error::from_source(TensionStatus::Rig, &e),
        }
    }
}

impl From<facs::LoadError> for Error {
    fn from(e: facs::LoadError) -> Error {
        let status = match &e {
            facs::LoadError::Io { .. } => TensionStatus::Io,
            _ => TensionStatus::Format,
        };
        Error::from_source(status, &e)
    }
}

impl From<facs::JsonError> for Error {
    fn from(e: facs::JsonError) -> Error {
        let status = match &e {
            facs::JsonError::Io { .. } => TensionStatus::Io,
            _ => TensionStatus::Format,
        };
        Error::from_source(status, &e)
    }
}

impl From<facs::OpenFaceError> for Error {
    fn from(e: facs::OpenFaceError) -> Error {
        let status = match &e {
            facs::OpenFaceError::Io { .. } => TensionStatus::Io,
            _ => TensionStatus::Format,
        };
        Error::from_source(status, &e)
    }
}

thread_local! {
    /// The calling thread's last error (none after a call that succeeded).
    static LAST_ERROR: RefCell<Option<CString>> = const { RefCell::new(None) };
}

fn set_last_error(message: &str) {
    // A NUL inside a message (echoed from a file) would cut it short in C: shown as U+FFFD.
    let bytes = message.replace('\0', "\u{FFFD}").into_bytes();
    let text = CString::new(bytes).unwrap_or_default();
    LAST_ERROR.with(|e| *e.borrow_mut() = Some(text));
}

fn clear_last_error() {
    LAST_ERROR.with(|e| *e.borrow_mut() = None);
}

/// Calls `f` with the last-error message of this thread (empty if the last call succeeded).
pub(crate) fn with_last_error<R>(f: impl FnOnce(&CStr) -> R) -> R {
    LAST_ERROR.with(|e| f(e.borrow().as_deref().unwrap_or(c"")))
}

/// A pointer to this thread's last-error message (a static empty string if the last call
/// succeeded); valid until the next call into the library on this thread.
pub(crate) fn last_error_ptr() -> *const c_char {
    with_last_error(CStr::as_ptr)
}

/// Runs the body of exported function `function`: clears this thread's last error, runs `f`
/// with panics caught, and turns its result into a status (setting the last error unless it is
/// `Ok`). Messages start with the function's name.
pub(crate) fn guard(function: &str, f: impl FnOnce() -> Result<(), Error>) -> TensionStatus {
    clear_last_error();
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(())) => TensionStatus::Ok,
        Ok(Err(e)) => {
            set_last_error(&format!("{function}: {}", e.message));
            e.status
        }
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "a panic without a message".to_string());
            // A payload whose drop panics must not unwind out of here either.
            let _ = catch_unwind(AssertUnwindSafe(move || drop(payload)));
            set_last_error(&format!(
                "{function}: internal panic (a bug in tension, please report it): {}",
                facs::clip_words(&what)
            ));
            TensionStatus::Panic
        }
    }
}

/// Runs `f` with panics caught, for the functions that cannot report a status (`*_free`): a
/// panic is recorded as this thread's last error and otherwise swallowed.
pub(crate) fn guard_void(function: &str, f: impl FnOnce()) {
    let _ = guard(function, || {
        f();
        Ok(())
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    fn last() -> String {
        with_last_error(|m| m.to_str().unwrap().to_string())
    }

    #[test]
    fn a_panic_inside_is_caught_and_becomes_the_panic_code_with_its_message() {
        let status = guard("tension_test", || panic!("the solver fell over at sweep {}", 3));
        assert_eq!(status, TensionStatus::Panic);
        let message = last();
        assert!(message.starts_with("tension_test: internal panic"), "{message}");
        assert!(message.contains("the solver fell over at sweep 3"), "{message}");
        // The next call that succeeds clears it.
        assert_eq!(guard("tension_test", || Ok(())), TensionStatus::Ok);
        assert_eq!(last(), "");
    }

    #[test]
    fn a_panic_in_a_free_function_is_swallowed_and_recorded() {
        guard_void("tension_thing_free", || panic!("dropped twice"));
        assert!(last().contains("dropped twice"), "{}", last());
    }

    #[test]
    fn an_error_message_is_prefixed_by_the_function_and_keeps_no_interior_nul() {
        let status = guard("tension_x", || Err(Error::invalid("bad\0byte")));
        assert_eq!(status, TensionStatus::InvalidArgument);
        assert_eq!(last(), "tension_x: bad\u{FFFD}byte");
    }

    #[test]
    fn errors_carry_their_causes_once_on_one_line() {
        let io = std::io::Error::new(std::io::ErrorKind::NotFound, "No such file");
        let e: Error = face::ImportError::Io {
            path: "head.obj".into(),
            source: io,
        }
        .into();
        assert_eq!(e.status, TensionStatus::Io);
        assert_eq!(e.message, "head.obj: cannot read: No such file");
    }

    #[test]
    fn status_names_are_the_header_names_without_the_prefix() {
        for (i, s) in TensionStatus::ALL.iter().enumerate() {
            assert_eq!(*s as usize, i, "codes are dense and in order");
            assert!(!s.name().to_bytes().is_empty());
        }
        assert_eq!(TensionStatus::Notation.name(), c"NOTATION");
    }
}
