//! The errors of the facade's exporters: what went wrong and with which file, printed by the
//! `animate` binary as one line.

use std::path::PathBuf;

/// An error and its causes as one line for a binary to print: each cause said once (typed
/// errors that print their source already are not followed by it again), and words longer
/// than 80 characters clipped, so a hostile input is never echoed whole.
///
/// ```
/// let io = std::io::Error::new(std::io::ErrorKind::NotFound, "No such file");
/// let e = face::ImportError::Io { path: "head.obj".into(), source: io };
/// assert_eq!(animate::error::one_line(&e), "head.obj: cannot read: No such file");
/// ```
pub fn one_line(error: &(dyn std::error::Error + 'static)) -> String {
    facs::one_line(error)
}

/// Why an export or a render could not be done.
#[derive(Debug, thiserror::Error)]
pub enum AnimateError {
    /// Drawing failed (no adapter, bad scene, GPU error).
    #[error("render: {0}")]
    Render(#[from] tension_render::RenderError),
    /// The face could not be rigged or driven.
    #[error(transparent)]
    Rig(#[from] face::RigError),
    /// A head could not be generated.
    #[error(transparent)]
    Head(#[from] face::HeadError),
    /// A head could not be imported.
    #[error(transparent)]
    Import(#[from] face::ImportError),
    /// The glTF could not be built or written.
    #[error("glTF: {0}")]
    Gltf(#[from] face::export::GltfExportError),
    /// FACS notation that does not parse; `what` says whose (`--aus `12x``).
    #[error("{what}")]
    Notation {
        /// Where the notation came from.
        what: String,
        /// What is wrong and where.
        #[source]
        source: facs::NotationError,
    },
    /// A timeline file (facs JSON or OpenFace CSV) that cannot be read or parsed.
    #[error("timeline")]
    Timeline(#[source] facs::LoadError),
    /// An animation would have more frames than [`crate::animation::MAX_FRAMES`], or no rate.
    #[error("{0}")]
    FrameLimit(String),
    /// An output path is unusable or would overwrite an input; checked before any work.
    #[error("{0}")]
    Output(String),
    /// A file could not be written.
    #[error("cannot write {}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// Why: the operating system's error, or the encoder's or exporter's.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// An output folder's staging folder could not be created.
    #[error("cannot write {}: cannot create its staging folder", path.display())]
    Staging {
        /// The output folder.
        path: PathBuf,
        /// The operating system's reason.
        #[source]
        source: std::io::Error,
    },
    /// A worker thread of the frame pipeline panicked (a bug).
    #[error("internal error: the {thread} thread panicked")]
    ThreadPanicked {
        /// Which worker: `render` or `encode`.
        thread: &'static str,
    },
    /// The frame pipeline was given no renderer to draw with (a bug in the caller).
    #[error("internal error: the frame exporter needs a renderer")]
    NoRenderer,
}
