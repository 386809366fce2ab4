//! Reading third-party heads: OBJ, glTF/GLB, and the 68-landmark JSON beside them.
//! [`load_head`] picks the reader by extension and attaches the landmarks.

mod gltf;
mod landmarks_json;
mod obj;

use std::path::Path;

pub use self::gltf::load_gltf;
pub use landmarks_json::load_landmarks_json;
pub use obj::{load_obj, parse_obj};

use crate::error::ImportError;
use crate::landmarks::Landmarks68;
use crate::mesh::Mesh;

/// A head read from a file: its mesh (vertex order as in the file) and, if known, landmarks.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedHead {
    /// The skin mesh.
    pub mesh: Mesh,
    /// The 68 landmarks, from a JSON file or the glTF's extras.
    pub landmarks: Option<Landmarks68>,
}

/// Reads a head from `.obj`, `.gltf` or `.glb` (by extension, case-insensitive).
///
/// With `landmarks`, the 68 landmarks are read from that JSON file (see
/// [`load_landmarks_json`]) and override any in the glTF extras; without, a glTF's extras are
/// used if present and an OBJ has none.
pub fn load_head(path: &Path, landmarks: Option<&Path>) -> Result<ImportedHead, ImportError> {
    let extension = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let mut head = match extension.as_deref() {
        Some("obj") => ImportedHead {
            mesh: load_obj(path)?,
            landmarks: None,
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
