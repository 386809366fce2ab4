//! glTF 2.0 reading (`.gltf` with external or embedded buffers, and binary `.glb`).
//! All triangle primitives of all meshes are merged in document order, in mesh-local space.

use std::path::Path;

use glam::{Vec2, Vec3};
use serde_json::Value;

use crate::error::{ImportError, Place};
use crate::import::ImportedHead;
use crate::import::landmarks_json::landmarks_from_value;
use crate::mesh::{Mesh, compute_normals};

/// Reads a glTF or GLB file.
///
/// Every primitive of every mesh, in document order, is appended to one [`Mesh`]; vertex ids
/// are the concatenation of the primitives' vertex arrays (for a one-primitive head: the
/// accessor's order). Node transforms are *not* applied: a head is expected to be authored in
/// cm, +y up, +z forward. Triangle lists, strips and fans are accepted; points and lines are
/// an [`ImportError::Unsupported`] error. Normals are the file's when every primitive has them,
/// otherwise computed; uvs (set 0) are kept when every primitive has them.
///
/// Landmarks come from the first `extras` object holding `"landmarks68": [68 ids]`, looked
/// for on the meshes, then the nodes, then the scenes; ids index the merged vertex array.
pub fn load_gltf(path: &Path) -> Result<ImportedHead, ImportError> {
    let gltf_error = |e: gltf::Error| match e {
        gltf::Error::Io(source) => ImportError::Io {
            path: path.to_path_buf(),
            source,
        },
        other => ImportError::Syntax {
            path: path.to_path_buf(),
            place: Place::File,
            message: other.to_string(),
        },
    };
    let gltf = gltf::Gltf::open(path).map_err(gltf_error)?;
    let buffers = gltf::import_buffers(&gltf.document, path.parent(), gltf.blob.clone()).map_err(gltf_error)?;
    let document = &gltf.document;

    let mut positions: Vec<Vec3> = Vec::new();
    let mut normals: Vec<Vec3> = Vec::new();
    let mut uvs: Vec<Vec2> = Vec::new();
    let mut triangles: Vec<[u32; 3]> = Vec::new();
    let mut all_normals = true;
    let mut all_uvs = true;

    for mesh in document.meshes() {
        for primitive in mesh.primitives() {
            let place =
                |what: &str| Place::Item(format!("mesh {} primitive {} {what}", mesh.index(), primitive.index()));
            let reader = primitive.reader(|buffer| buffers.get(buffer.index()).map(|d| &d.0[..]));
            let base = positions.len();
            let Some(read) = reader.read_positions() else {
                return Err(ImportError::Syntax {
                    path: path.to_path_buf(),
                    place: place("attributes"),
                    message: "primitive has no POSITION attribute".into(),
                });
            };
            for (k, p) in read.enumerate() {
                let p = Vec3::from(p);
                if !p.is_finite() {
                    return Err(ImportError::NonFinite {
                        path: path.to_path_buf(),
                        place: place(&format!("POSITION[{k}]")),
                        what: "position",
                    });
                }
                positions.push(p);
            }
            let count = positions.len() - base;
            match reader.read_normals() {
                Some(read) => normals.extend(read.map(Vec3::from)),
                None => all_normals = false,
            }
            normals.resize(positions.len(), Vec3::Z);
            match reader.read_tex_coords(0) {
                Some(read) => uvs.extend(read.into_f32().map(Vec2::from)),
                None => all_uvs = false,
            }
            uvs.resize(positions.len(), Vec2::ZERO);

            let indices: Vec<u32> = match reader.read_indices() {
                Some(read) => read.into_u32().collect(),
                None => (0..count as u32).collect(),
            };
            if let Some((k, &i)) = indices.iter().enumerate().find(|&(_, &i)| i as usize >= count) {
                return Err(ImportError::IndexOutOfRange {
                    path: path.to_path_buf(),
                    place: place(&format!("indices[{k}]")),
                    what: "vertex",
                    index: i64::from(i),
                    count,
                });
            }
            let local: Vec<[u32; 3]> = match primitive.mode() {
                gltf::mesh::Mode::Triangles => indices.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
                gltf::mesh::Mode::TriangleStrip => (2..indices.len())
                    .map(|k| {
                        if k % 2 == 0 {
                            [indices[k - 2], indices[k - 1], indices[k]]
                        } else {
                            [indices[k - 1], indices[k - 2], indices[k]]
                        }
                    })
                    .collect(),
                gltf::mesh::Mode::TriangleFan => (2..indices.len())
                    .map(|k| [indices[0], indices[k - 1], indices[k]])
                    .collect(),
                other => {
                    return Err(ImportError::Unsupported {
                        path: path.to_path_buf(),
                        place: place("mode"),
                        message: format!("primitive mode {other:?} (only triangles)"),
                    });
                }
            };
            triangles.extend(
                local
                    .into_iter()
                    .filter(|t| t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
                    .map(|t| t.map(|i| i + base as u32)),
            );
        }
    }
    if positions.is_empty() {
        return Err(ImportError::NoPositions {
            path: path.to_path_buf(),
        });
    }
    if triangles.is_empty() {
        return Err(ImportError::NoFaces {
            path: path.to_path_buf(),
        });
    }
    if !all_normals || normals.iter().any(|n| !n.is_finite()) {
        compute_normals(&positions, &triangles, &mut normals);
    } else {
        for n in &mut normals {
            *n = n.try_normalize().unwrap_or(Vec3::Z);
        }
    }
    let uvs = (all_uvs && uvs.iter().all(|uv| uv.is_finite())).then_some(uvs);
    let mesh = Mesh {
        positions,
        normals,
        uvs,
        triangles,
    };
    let landmarks = find_landmarks(document, path, mesh.vertex_count())?;
    Ok(ImportedHead { mesh, landmarks })
}

/// Looks for `landmarks68` in mesh, node and scene extras, in that order.
fn find_landmarks(
    document: &gltf::Document,
    path: &Path,
    vertex_count: usize,
) -> Result<Option<crate::Landmarks68>, ImportError> {
    let mut candidates: Vec<(String, &gltf::json::Extras)> = Vec::new();
    for mesh in document.meshes() {
        candidates.push((format!("mesh {} extras", mesh.index()), mesh.extras()));
    }
    for node in document.nodes() {
        candidates.push((format!("node {} extras", node.index()), node.extras()));
    }
    for scene in document.scenes() {
        candidates.push((format!("scene {} extras", scene.index()), scene.extras()));
    }
    for (place, extras) in candidates {
        let Some(raw) = extras else { continue };
        let value: Value = serde_json::from_str(raw.get()).map_err(|e| ImportError::Syntax {
            path: path.to_path_buf(),
            place: Place::Item(place.clone()),
            message: e.to_string(),
        })?;
        if let Some(list) = value.get("landmarks68") {
            let place = format!("{place} landmarks68");
            return landmarks_from_value(list, path, &place, vertex_count).map(Some);
        }
    }
    Ok(None)
}
