//! Heads (the generated default head, or a mesh read from OBJ/glTF with its 68 landmarks) and
//! muscle layouts: what a face is rigged from.

use std::ffi::c_char;
use std::path::Path;

use face::rig::{MuscleLayout, RigInput};
use face::{GeneratedHead, HeadParams, Landmarks68, Mesh};

use crate::error::{Error, TensionStatus, guard, guard_void};
use crate::ptr;

/// Vertex count of the default head that `tension_face_new_default` and `tension_head_generate`
/// are usually given (about 7k skin vertices: the `animate` binary's default).
pub const TENSION_DEFAULT_RESOLUTION: usize = 7_000;
/// The smallest resolution the generated head accepts.
pub const TENSION_MIN_RESOLUTION: usize = 1_000;
/// The largest resolution the generated head accepts.
pub const TENSION_MAX_RESOLUTION: usize = 2_000_000;

// Written out for the header (cbindgen does not follow constants into other crates), and kept
// equal to the face crate's.
const _: () = assert!(TENSION_MIN_RESOLUTION == face::MIN_RESOLUTION && TENSION_MAX_RESOLUTION == face::MAX_RESOLUTION);

/// A head to rig: a mesh and its 68 landmarks (and, for the generated head, the hints it knows
/// by construction). Opaque; made by `tension_head_generate` or `tension_head_load`, freed by
/// `tension_head_free`. Immutable once made: one head may be used from any number of threads
/// at once.
pub struct TensionHead {
    inner: Head,
}

enum Head {
    Generated(Box<GeneratedHead>),
    Imported(Box<(Mesh, Landmarks68)>),
}

impl TensionHead {
    pub(crate) fn generated(head: GeneratedHead) -> TensionHead {
        TensionHead {
            inner: Head::Generated(Box::new(head)),
        }
    }

    pub(crate) fn rig_input(&self) -> RigInput<'_> {
        match &self.inner {
            Head::Generated(head) => RigInput::generated(head),
            Head::Imported(imported) => RigInput::new(&imported.0, &imported.1),
        }
    }

    fn mesh(&self) -> &Mesh {
        match &self.inner {
            Head::Generated(head) => &head.mesh,
            Head::Imported(imported) => &imported.0,
        }
    }
}

/// A muscle layout (where each muscle lies, relative to the landmarks). Opaque; made by
/// `tension_layout_default` or `tension_layout_load`, freed by `tension_layout_free`. Immutable
/// once made: one layout may be used from any number of threads at once.
pub struct TensionLayout {
    pub(crate) inner: MuscleLayout,
}

pub(crate) fn generate(resolution: usize) -> Result<GeneratedHead, Error> {
    Ok(face::generate_head(&HeadParams::default(), resolution)?)
}

/// Generates the project's default head at `resolution` skin vertices
/// (`TENSION_MIN_RESOLUTION` to `TENSION_MAX_RESOLUTION`; `TENSION_DEFAULT_RESOLUTION` is the usual).
///
/// Returns `TENSION_STATUS_HEAD` for a resolution out of range.
///
/// # Safety
///
/// `out` is valid for writing one pointer; it receives the new head (null on failure).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_head_generate(resolution: usize, out: *mut *mut TensionHead) -> TensionStatus {
    guard("tension_head_generate", || {
        // SAFETY: `out` is writable, as the caller guarantees.
        unsafe { ptr::clear_out(out, "out") }?;
        let head = TensionHead::generated(generate(resolution)?);
        // SAFETY: checked just above.
        unsafe { ptr::give(out, head) };
        Ok(())
    })
}

/// Reads a head from `mesh_path` (`.obj`, `.gltf` or `.glb`, by extension) with its 68 iBUG
/// landmarks from the JSON file `landmarks_path`, or, where that is null, from the glTF's
/// `landmarks68` extras. Vertex order is the file's, and every positions, normals and index buffer
/// the face hands out later follows it. Units are the file's (cm; a glTF in metres is read into cm).
///
/// Returns `TENSION_STATUS_IO` for a file that cannot be read, `TENSION_STATUS_FORMAT` for one
/// that does not parse (the message names the file and line or item) and
/// `TENSION_STATUS_LANDMARKS` when the landmarks are missing or do not fit the mesh.
///
/// # Safety
///
/// `mesh_path` is a NUL-terminated UTF-8 path; `landmarks_path` is one or null; `out` is valid
/// for writing one pointer and receives the new head (null on failure).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_head_load(
    mesh_path: *const c_char,
    landmarks_path: *const c_char,
    out: *mut *mut TensionHead,
) -> TensionStatus {
    guard("tension_head_load", || {
        // SAFETY: `out` is writable, as the caller guarantees.
        unsafe { ptr::clear_out(out, "out") }?;
        // SAFETY: NUL-terminated strings (or null), as the caller guarantees.
        let mesh_path = unsafe { ptr::read_str(mesh_path, "mesh_path") }?;
        // SAFETY: as above.
        let landmarks_path = unsafe { ptr::read_opt_str(landmarks_path, "landmarks_path") }?;
        let imported = face::load_head(Path::new(mesh_path), landmarks_path.map(Path::new))?;
        let landmarks = imported.landmarks.ok_or_else(|| {
            Error::new(
                TensionStatus::Landmarks,
                format!(
                    "{mesh_path}: no landmarks: give a landmarks JSON (`landmarks_path`) or a glTF with \
                     `landmarks68` extras"
                ),
            )
        })?;
        let head = TensionHead {
            inner: Head::Imported(Box::new((imported.mesh, landmarks))),
        };
        // SAFETY: checked at the start.
        unsafe { ptr::give(out, head) };
        Ok(())
    })
}

/// Writes the head's vertex count to `out`.
///
/// # Safety
///
/// `head` is a live head or null; `out` is valid for writing one `size_t`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_head_vertex_count(head: *const TensionHead, out: *mut usize) -> TensionStatus {
    guard("tension_head_vertex_count", || {
        // SAFETY: a live head or null, as the caller guarantees.
        let head = unsafe { ptr::handle(head, "head") }?;
        // SAFETY: writable, as the caller guarantees.
        unsafe { ptr::write_out(out, head.mesh().vertex_count(), "out") }
    })
}

/// Frees a head (null is ignored). Faces rigged from it do not need it and stay valid.
///
/// # Safety
///
/// `head` is null or a live head not used again afterwards, and no other thread is using it.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_head_free(head: *mut TensionHead) {
    guard_void("tension_head_free", || {
        // SAFETY: null or a live head used by no one else, as the caller guarantees.
        unsafe { ptr::free(head) }
    });
}

/// The default muscle layout (`assets/face/muscles.json`, compiled in).
///
/// # Safety
///
/// `out` is valid for writing one pointer; it receives the new layout (null on failure).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_layout_default(out: *mut *mut TensionLayout) -> TensionStatus {
    guard("tension_layout_default", || {
        // SAFETY: `out` is writable, as the caller guarantees.
        unsafe { ptr::clear_out(out, "out") }?;
        let inner = MuscleLayout::default_layout()?;
        // SAFETY: checked just above.
        unsafe { ptr::give(out, TensionLayout { inner }) };
        Ok(())
    })
}

/// Reads a muscle layout JSON file (the format of `assets/face/muscles.json`).
///
/// Returns `TENSION_STATUS_IO` for a file that cannot be read and `TENSION_STATUS_FORMAT` for
/// one that does not parse or validate (the message names the file, line and column, or entry).
///
/// # Safety
///
/// `path` is a NUL-terminated UTF-8 path; `out` is valid for writing one pointer and receives the
/// new layout (null on failure).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_layout_load(path: *const c_char, out: *mut *mut TensionLayout) -> TensionStatus {
    guard("tension_layout_load", || {
        // SAFETY: `out` is writable, as the caller guarantees.
        unsafe { ptr::clear_out(out, "out") }?;
        // SAFETY: a NUL-terminated string, as the caller guarantees.
        let path = unsafe { ptr::read_str(path, "path") }?;
        let inner = MuscleLayout::load(Path::new(path))?;
        // SAFETY: checked at the start.
        unsafe { ptr::give(out, TensionLayout { inner }) };
        Ok(())
    })
}

/// Parses a muscle layout from JSON text (errors name it `<string>`).
///
/// # Safety
///
/// `json` is a NUL-terminated UTF-8 string; `out` is valid for writing one pointer and receives
/// the new layout (null on failure).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_layout_from_json(json: *const c_char, out: *mut *mut TensionLayout) -> TensionStatus {
    guard("tension_layout_from_json", || {
        // SAFETY: `out` is writable, as the caller guarantees.
        unsafe { ptr::clear_out(out, "out") }?;
        // SAFETY: a NUL-terminated string, as the caller guarantees.
        let json = unsafe { ptr::read_str(json, "json") }?;
        let inner = MuscleLayout::from_json_str(json, "<string>")?;
        // SAFETY: checked at the start.
        unsafe { ptr::give(out, TensionLayout { inner }) };
        Ok(())
    })
}

/// Frees a layout (null is ignored). Faces rigged with it do not need it and stay valid.
///
/// # Safety
///
/// `layout` is null or a live layout not used again afterwards, and no other thread is using it.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_layout_free(layout: *mut TensionLayout) {
    guard_void("tension_layout_free", || {
        // SAFETY: null or a live layout used by no one else, as the caller guarantees.
        unsafe { ptr::free(layout) }
    });
}
