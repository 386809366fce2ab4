//! Reading third-party heads: OBJ, glTF/GLB, and the 68-landmark JSON beside them.
//! [`load_head`] picks the reader by extension and attaches the landmarks.

mod gltf;
mod landmarks_json;
mod obj;

use std::io::Read;
use std::path::Path;

pub use self::gltf::load_gltf;
pub use landmarks_json::load_landmarks_json;
pub use obj::{load_obj, parse_obj};

use crate::error::{ImportError, Place};
use crate::landmarks::Landmarks68;
use crate::mesh::Mesh;

/// The documented size limits of the importers: larger input is refused with
/// [`ImportError::TooLarge`] before it is read in full, so a hostile file cannot exhaust memory.
pub mod limits {
    /// Most vertices a head may have (after merging a glTF's primitives). Rigging, solving and
    /// baking time grow with it: far fewer vertices (the reference heads have about 11k) are
    /// what the rig is made for.
    pub const MAX_VERTICES: usize = 1_000_000;
    /// Most triangles a head may have.
    pub const MAX_TRIANGLES: usize = 4_000_000;
    /// Largest mesh file (OBJ text, glTF JSON, GLB) in bytes: 1 GiB.
    pub const MAX_MESH_FILE_BYTES: u64 = 1 << 30;
    /// Largest external glTF buffer (`byteLength`) in bytes: 1 GiB.
    pub const MAX_BUFFER_BYTES: u64 = 1 << 30;
    /// Largest landmarks JSON in bytes: 16 MiB.
    pub const MAX_LANDMARKS_FILE_BYTES: u64 = 16 << 20;
    /// Most primitives (summed over meshes) a glTF may list.
    pub const MAX_PRIMITIVES: usize = 10_000;
}

/// Reads all of `path`, refusing anything but a regular file (devices, FIFOs, folders) and
/// files over `max_bytes`. Reads at most `max_bytes + 1` bytes, so a file that grows while it
/// is read is refused too.
pub fn read_regular_file(path: &Path, max_bytes: u64) -> Result<Vec<u8>, ImportError> {
    let meta = regular_file(path)?;
    if meta.len() > max_bytes {
        return Err(too_large_file(path, meta.len(), max_bytes));
    }
    let io = |source| ImportError::Io {
        path: path.to_path_buf(),
        source,
    };
    let file = std::fs::File::open(path).map_err(io)?;
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(max_bytes + 1).read_to_end(&mut bytes).map_err(io)?;
    if bytes.len() as u64 > max_bytes {
        return Err(too_large_file(path, bytes.len() as u64, max_bytes));
    }
    Ok(bytes)
}

/// The metadata of `path` if it is a regular file; a folder, device or pipe is refused.
pub(crate) fn regular_file(path: &Path) -> Result<std::fs::Metadata, ImportError> {
    let meta = std::fs::metadata(path).map_err(|source| ImportError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    if !meta.is_file() {
        return Err(ImportError::NotReadable {
            path: path.to_path_buf(),
            why: "not a regular file (a folder, device or pipe is never read)".into(),
        });
    }
    Ok(meta)
}

fn too_large_file(path: &Path, bytes: u64, max_bytes: u64) -> ImportError {
    ImportError::TooLarge {
        path: path.to_path_buf(),
        place: Place::File,
        what: format!("{} bytes or more", bytes),
        limit: format!("{max_bytes} bytes"),
    }
}

/// A head read from a file: its mesh (vertex order as in the file) and, if known, landmarks.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedHead {
    /// The skin mesh.
    pub mesh: Mesh,
    /// The 68 landmarks, from a JSON file or the glTF's extras.
    pub landmarks: Option<Landmarks68>,
    /// The skin's vertex colours (linear RGB in 0..=1, glTF's `COLOR_0`), when the file has them.
    pub colors: Option<Vec<[f32; 3]>>,
    /// Further meshes of a glTF whose skin is marked by its landmarks (eyeballs, teeth, ...),
    /// one per node, in the scene's node order.
    pub parts: Vec<ImportedPart>,
}

/// A mesh of a glTF beside the skin, as one node shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedPart {
    /// The node's name (or the mesh's).
    pub name: String,
    /// The mesh, in centimetres, moved by the node's world transform.
    pub mesh: Mesh,
    /// Its vertex colours (linear RGB), when the file has them.
    pub colors: Option<Vec<[f32; 3]>>,
}

/// Reads a head from `.obj`, `.gltf` or `.glb` (by extension, case-insensitive).
///
/// With `landmarks`, the 68 landmarks are read from that JSON file (see
/// [`load_landmarks_json`]) and override any in the glTF extras; without, a glTF's extras are
/// used if present and an OBJ has none. The ids are checked against the vertex count here;
/// whether they describe a face ([`Landmarks68::check_geometry`]) is checked by the rig.
pub fn load_head(path: &Path, landmarks: Option<&Path>) -> Result<ImportedHead, ImportError> {
    let extension = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let mut head = match extension.as_deref() {
        Some("obj") => ImportedHead {
            mesh: load_obj(path)?,
            landmarks: None,
            colors: None,
            parts: Vec::new(),
        },
        Some("gltf" | "glb") => load_gltf(path)?,
        _ => {
            return Err(ImportError::UnsupportedFormat {
                path: path.to_path_buf(),
            });
        }
    };
    if let Some(json) = landmarks {
        head.landmarks = Some(load_landmarks_json(json, head.mesh.vertex_count())?);
    }
    Ok(head)
}
