//! The renderer's typed errors: what was wrong with the input or the device, and where.
//! Nothing in this crate panics on user input; every failure is one of these.

use std::path::PathBuf;

/// Everything that can go wrong when setting up the renderer or drawing a frame.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No wgpu adapter at all, neither a hardware one nor a fallback (software) one.
    #[error(
        "no graphics adapter found (tried {tried}); install a Vulkan driver, e.g. Mesa's lavapipe \
         (Debian/Ubuntu package mesa-vulkan-drivers)"
    )]
    NoAdapter {
        /// What was tried, in words.
        tried: String,
    },
    /// The adapter was found but refused to create a device.
    #[error("the adapter {adapter} refused to create a device: {source}")]
    RequestDevice {
        /// The adapter's name.
        adapter: String,
        /// wgpu's reason.
        #[source]
        source: wgpu::RequestDeviceError,
    },
    /// The image size is zero or larger than the device allows.
    #[error("image size {width}x{height} is not supported (each side must be 1..={max})")]
    InvalidSize {
        /// Requested width in pixels.
        width: u32,
        /// Requested height in pixels.
        height: u32,
        /// The device's largest 2D texture side.
        max: u32,
    },
    /// A triangle or line index points past the end of its positions.
    #[error("{input} #{item}: element {element} uses index {index}, but there are only {len} positions")]
    IndexOutOfRange {
        /// Which kind of input ("mesh", "lines").
        input: &'static str,
        /// Which one of that kind in the scene (0-based).
        item: usize,
        /// The triangle or segment number (0-based).
        element: usize,
        /// The offending index.
        index: u32,
        /// How many positions there are.
        len: usize,
    },
    /// A position, normal, colour or radius is NaN or infinite.
    #[error("{input} #{item}: {field} {element} is not finite")]
    NonFinite {
        /// Which kind of input ("mesh", "lines", "points").
        input: &'static str,
        /// Which one of that kind in the scene (0-based).
        item: usize,
        /// Which field ("position", "normal", "colour", "radius_px", "segment").
        field: &'static str,
        /// The element number within that field (0-based).
        element: usize,
    },
    /// A point set's dot radius is not a positive finite number of pixels.
    #[error("points #{item}: radius_px {radius_px} must be positive and finite")]
    InvalidRadius {
        /// Which point set in the scene (0-based).
        item: usize,
        /// The radius given.
        radius_px: f32,
    },
    /// An optional per-element array has a different length than the positions it annotates.
    #[error("{input} #{item}: {field} has {found} entries, expected {expected}")]
    LengthMismatch {
        /// Which kind of input ("mesh", "lines", "points", "normals").
        input: &'static str,
        /// Which one of that kind in the scene (0-based).
        item: usize,
        /// Which field ("normals", "colors", "out").
        field: &'static str,
        /// The length it must have.
        expected: usize,
        /// The length it has.
        found: usize,
    },
    /// The camera cannot produce a view (zero distance, degenerate up vector, bad planes).
    #[error("degenerate camera: {0}")]
    DegenerateCamera(&'static str),
    /// The scene is larger than one GPU buffer may be on this device.
    #[error("the scene needs a {needed}-byte {what} buffer, the device allows {max}")]
    TooLarge {
        /// Which buffer.
        what: &'static str,
        /// Bytes needed.
        needed: u64,
        /// The device's limit.
        max: u64,
    },
    /// wgpu reported a validation or memory error while drawing (a bug in this crate, or the
    /// device ran out of memory).
    #[error("the GPU reported an error: {0}")]
    Gpu(String),
    /// Reading the image back from the GPU failed.
    #[error("reading the frame back from the GPU failed: {0}")]
    Readback(String),
    /// Writing the PNG failed.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file being written.
        path: PathBuf,
        /// The operating system's reason.
        #[source]
        source: std::io::Error,
    },
    /// Encoding the PNG failed.
    #[error("cannot encode {path} as PNG: {source}")]
    Encode {
        /// The file being written.
        path: PathBuf,
        /// The encoder's reason.
        #[source]
        source: image::ImageError,
    },
}
