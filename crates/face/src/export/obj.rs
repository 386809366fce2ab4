//! Wavefront OBJ writing, vertices in mesh order so ids survive a round trip, and atomic saving.

use std::io::Write;
use std::path::Path;

use crate::error::ExportError;
use crate::mesh::Mesh;

/// Writes `mesh` as OBJ text: `v`, then `vt` (if the mesh has uvs), `vn`, and `f v/vt/vn`
/// with 1-based indices equal to the mesh's vertex ids plus one.
pub fn write_obj(mesh: &Mesh, mut out: impl Write) -> std::io::Result<()> {
    writeln!(out, "# written by the tension face crate")?;
    for p in &mesh.positions {
        writeln!(out, "v {} {} {}", p.x, p.y, p.z)?;
    }
    if let Some(uvs) = &mesh.uvs {
        for uv in uvs {
            writeln!(out, "vt {} {}", uv.x, uv.y)?;
        }
    }
    for n in &mesh.normals {
        writeln!(out, "vn {} {} {}", n.x, n.y, n.z)?;
    }
    let has_uvs = mesh.uvs.is_some();
    let has_normals = mesh.normals.len() == mesh.positions.len();
    for tri in &mesh.triangles {
        write!(out, "f")?;
        for &v in tri {
            let i = v as u64 + 1;
            match (has_uvs, has_normals) {
                (true, true) => write!(out, " {i}/{i}/{i}")?,
                (true, false) => write!(out, " {i}/{i}")?,
                (false, true) => write!(out, " {i}//{i}")?,
                (false, false) => write!(out, " {i}")?,
            }
        }
        writeln!(out)?;
    }
    out.flush()
}

/// Saves `mesh` as OBJ at `path` atomically: writes a temporary file beside it, syncs it,
/// then renames it over `path`, so a crash mid-save leaves the old file intact.
///
/// A mesh that breaks [`Mesh::validate`]'s invariants, or whose normals or uvs are not
/// finite, is refused with [`ExportError::InvalidMesh`] and nothing is written: an OBJ with
/// `NaN` or an index past the vertices would not read back.
pub fn save_obj(mesh: &Mesh, path: &Path) -> Result<(), ExportError> {
    let invalid = |why: String| ExportError::InvalidMesh {
        path: path.to_path_buf(),
        why,
    };
    mesh.validate().map_err(invalid)?;
    if let Some(i) = mesh.normals.iter().position(|n| !n.is_finite()) {
        return Err(invalid(format!("normal {i} is not finite")));
    }
    if let Some(i) = mesh.uvs.iter().flatten().position(|uv| !uv.is_finite()) {
        return Err(invalid(format!("uv {i} is not finite")));
    }
    save_atomically(path, |file| write_obj(mesh, std::io::BufWriter::new(file)))
}

/// Runs `write` on a temporary file next to `path`, then renames it to `path`.
pub(crate) fn save_atomically(
    path: &Path,
    write: impl FnOnce(&mut std::fs::File) -> std::io::Result<()>,
) -> Result<(), ExportError> {
    let io = |source| ExportError::Io {
        path: path.to_path_buf(),
        source,
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let temp = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    let result = (|| {
        let mut file = std::fs::File::create(&temp)?;
        write(&mut file)?;
        file.sync_all()?;
        std::fs::rename(&temp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&temp);
    }
    result.map_err(io)
}
