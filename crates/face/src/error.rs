//! Typed errors of the face crate: what went wrong, in which file, and where in it.
//! Import, export and head generation each have their own enum; [`Place`] says where.

use std::fmt;
use std::path::PathBuf;

use thiserror::Error;

// One clipping rule for every message the project prints (facs's), so hostile input is never echoed
// whole, whichever crate reports it.
pub use facs::{clip, clip_words};

/// Where in a file a problem was found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Place {
    /// A 1-based line number (OBJ, JSON).
    Line(usize),
    /// A 1-based line and column (JSON syntax errors).
    LineColumn(usize, usize),
    /// A named item inside a structured file, e.g. `mesh 0 primitive 1 indices` or `landmarks68[12]`.
    Item(String),
    /// The file as a whole.
    File,
}

impl fmt::Display for Place {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Place::Line(line) => write!(f, "line {line}"),
            Place::LineColumn(line, column) => write!(f, "line {line}, column {column}"),
            Place::Item(item) => f.write_str(item),
            Place::File => f.write_str("file"),
        }
    }
}

/// An error while reading a head mesh or its landmarks.
#[derive(Debug, Error)]
pub enum ImportError {
    /// The file could not be opened or read.
    #[error("{path}: cannot read: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// The file's extension names no format this crate reads.
    #[error("{path}: unsupported file type (expected .obj, .gltf or .glb)")]
    UnsupportedFormat {
        /// The file.
        path: PathBuf,
    },
    /// A line or item could not be parsed.
    #[error("{path}: {place}: {message}")]
    Syntax {
        /// The file.
        path: PathBuf,
        /// Where.
        place: Place,
        /// What was expected or found.
        message: String,
    },
    /// A coordinate is NaN or infinite.
    #[error("{path}: {place}: non-finite {what}")]
    NonFinite {
        /// The file.
        path: PathBuf,
        /// Where.
        place: Place,
        /// Which kind of value (position, normal, uv).
        what: &'static str,
    },
    /// The file has no vertex positions.
    #[error("{path}: no vertex positions")]
    NoPositions {
        /// The file.
        path: PathBuf,
    },
    /// The file has positions but no faces.
    #[error("{path}: no faces")]
    NoFaces {
        /// The file.
        path: PathBuf,
    },
    /// A face or accessor refers to a vertex, normal or uv that does not exist.
    #[error("{path}: {place}: {what} index {index} out of range ({count} available)")]
    IndexOutOfRange {
        /// The file.
        path: PathBuf,
        /// Where.
        place: Place,
        /// Which kind of element (vertex, normal, uv).
        what: &'static str,
        /// The index as written in the file (OBJ: 1-based or negative).
        index: i64,
        /// How many elements of that kind exist.
        count: usize,
    },
    /// A feature of the format this importer does not handle (e.g. glTF line primitives).
    #[error("{path}: {place}: unsupported: {message}")]
    Unsupported {
        /// The file.
        path: PathBuf,
        /// Where.
        place: Place,
        /// What is unsupported.
        message: String,
    },
    /// The landmark list does not have 68 entries.
    #[error("{path}: {place}: expected 68 landmarks, found {found}")]
    LandmarkCount {
        /// The file.
        path: PathBuf,
        /// Where the list is.
        place: Place,
        /// How many were found.
        found: usize,
    },
    /// A landmark names a vertex the mesh does not have (or is not a vertex id at all).
    #[error("{path}: {place}: landmark vertex id {id} out of range ({vertex_count} vertices)")]
    LandmarkOutOfRange {
        /// The file.
        path: PathBuf,
        /// Which entry, e.g. `landmarks68[12]`.
        place: Place,
        /// The id as written (a negative whole number, or an id at or past the vertex count).
        id: i64,
        /// The mesh's vertex count.
        vertex_count: usize,
    },
    /// A landmark entry is a number but not a whole vertex id (fractional, negative or huge).
    #[error("{path}: {place}: landmark vertex id `{found}` is not a whole number in 0..{vertex_count}")]
    LandmarkNotAnId {
        /// The file.
        path: PathBuf,
        /// Which entry, e.g. `landmarks68[12]`.
        place: Place,
        /// The number as read (e.g. `12.5`, `1e+23`), never truncated to an integer.
        found: String,
        /// The mesh's vertex count.
        vertex_count: usize,
    },
    /// The file is not a regular file (a device, a FIFO, a folder), or is larger than this
    /// reader accepts.
    #[error("{path}: {why}")]
    NotReadable {
        /// The file.
        path: PathBuf,
        /// Why it is refused.
        why: String,
    },
    /// The file is larger than the documented limits (see [`crate::import::limits`]).
    #[error("{path}: {place}: too large: {what} (the limit is {limit})")]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Where.
        place: Place,
        /// What is too large, with its size.
        what: String,
        /// The limit, in words.
        limit: String,
    },
    /// A glTF buffer URI that this reader does not follow (absolute, outside the file's
    /// folder, a scheme other than `data:`, a device or special file).
    #[error("{path}: {place}: buffer URI refused: {why}")]
    BufferUri {
        /// The glTF file.
        path: PathBuf,
        /// Which buffer, e.g. `buffers[0].uri`.
        place: Place,
        /// Why it is refused (the URI is not echoed in full).
        why: String,
    },
    /// The file has no `landmarks68` entry.
    #[error("{path}: {place}: no \"landmarks68\" entry")]
    MissingLandmarks {
        /// The file.
        path: PathBuf,
        /// Where it was looked for.
        place: Place,
    },
}

/// An error while writing a mesh.
#[derive(Debug, Error)]
pub enum ExportError {
    /// The mesh breaks an invariant (non-finite coordinates, an index out of range): nothing
    /// was written.
    #[error("{path}: not written: the mesh is invalid: {why}")]
    InvalidMesh {
        /// The destination file.
        path: PathBuf,
        /// What is wrong, from [`crate::Mesh::validate`].
        why: String,
    },
    /// Writing, syncing or renaming failed.
    #[error("{path}: cannot write: {source}")]
    Io {
        /// The destination file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
}

/// An error in the parameters of the generated head.
#[derive(Debug, Error, PartialEq)]
pub enum HeadError {
    /// A parameter is NaN, infinite, or outside its allowed range.
    #[error("head parameter `{name}` = {value} is invalid: must be {allowed}")]
    InvalidParam {
        /// The field name in [`crate::HeadParams`].
        name: &'static str,
        /// The value given.
        value: f32,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// Two parameters contradict each other (e.g. eyes wider than the head).
    #[error("head parameters are inconsistent: {0}")]
    Inconsistent(String),
    /// The requested resolution is outside the supported range.
    #[error("resolution {requested} skin vertices is outside {min}..={max}")]
    Resolution {
        /// The requested target vertex count.
        requested: usize,
        /// The smallest supported.
        min: usize,
        /// The largest supported.
        max: usize,
    },
}

/// 68 landmarks that cannot be a face on their mesh ([`crate::Landmarks68::check_geometry`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LandmarkError {
    /// A landmark names a vertex the mesh does not have.
    #[error("landmark {landmark} is vertex {vertex}, but the mesh has {vertices} vertices")]
    VertexOutOfRange {
        /// The landmark (0-67).
        landmark: usize,
        /// The vertex it names.
        vertex: u32,
        /// How many vertices the mesh has.
        vertices: usize,
    },
    /// The key landmarks all sit on one point (or are not finite).
    #[error("the eye corners, mouth corners, nose tip, nasion and chin are all one point")]
    Collapsed,
    /// Two key landmarks sit on the same point.
    #[error("landmarks {a} and {b} are the same point (vertex {vertex_a} and {vertex_b})")]
    SamePoint {
        /// The first landmark.
        a: usize,
        /// The second landmark.
        b: usize,
        /// The first one's vertex.
        vertex_a: u32,
        /// The second one's vertex.
        vertex_b: u32,
    },
    /// The subject's left and right are swapped, or the head does not face +z.
    #[error(
        "the subject's left {what} (landmark {left}, x = {left_x:.3}) is not to the +x side of the right one \
         (landmark {right}, x = {right_x:.3}): left and right are swapped, or the head does not face +z"
    )]
    Swapped {
        /// Which pair ("outer eye corner", "mouth corner").
        what: &'static str,
        /// The subject's left landmark.
        left: usize,
        /// The subject's right landmark.
        right: usize,
        /// The left one's x, cm.
        left_x: f32,
        /// The right one's x, cm.
        right_x: f32,
    },
    /// The nasion is not above the chin.
    #[error(
        "the nasion (landmark 27, y = {nasion_y:.3}) is not above the chin (landmark 8, y = {chin_y:.3}): the head is \
         not +y up"
    )]
    UpsideDown {
        /// The nasion's y, cm.
        nasion_y: f32,
        /// The chin's y, cm.
        chin_y: f32,
    },
}
