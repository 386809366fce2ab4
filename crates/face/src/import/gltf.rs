//! glTF 2.0 reading (`.gltf` with external or embedded buffers, and binary `.glb`).
//! The skin is the mesh whose extras hold the 68 landmarks (as tension writes it), read in
//! mesh-local space, with every other mesh a node shows read as a separate part placed by its
//! node; a file without landmarks has all triangle primitives merged in document order.
//!
//! The file is untrusted: buffers are read only from the GLB's BIN chunk, `data:` URIs, or
//! relative paths to regular files inside the file's own folder, never more than their
//! `byteLength`; the document is checked (indices, component types, strides, bounds, sizes)
//! before the gltf crate reads an accessor, so malformed input is a typed error, not a panic.

use std::io::Read;
use std::path::{Path, PathBuf};

use glam::{Vec2, Vec3};
use gltf::json::accessor::{ComponentType, GenericComponentType, Type};
use gltf::json::mesh::Semantic;
use gltf::json::validation::Checked;
use serde_json::Value;

use crate::error::{ImportError, Place, clip};
use crate::import::landmarks_json::landmarks_from_value;
use crate::import::limits;
use crate::import::{ImportedHead, ImportedPart};
use crate::mesh::{Mesh, compute_normals};

/// Centimetres per metre: glTF's unit to this crate's.
pub(crate) const CM_PER_METRE: f32 = 100.0;

/// The largest extent (units along any axis) a glTF head may have to be read as metres; a larger
/// one is read as centimetres.
pub(crate) const CM_FILE_EXTENT: f32 = 5.0;

/// Reads a glTF or GLB file.
///
/// Where a mesh's `extras` hold `"landmarks68"` (tension's own exports), that mesh alone is the
/// skin and every other mesh shown by a node of the default scene (eyeballs, teeth, tongue,
/// mouth cavity) becomes an [`ImportedPart`](crate::import::ImportedPart), one per node, placed
/// by the node's world transform and named by the node. Otherwise every primitive of every mesh,
/// in document order, is appended to one [`Mesh`]; vertex ids
/// are the concatenation of the primitives' vertex arrays (for a one-primitive head: the
/// accessor's order). Node transforms are *not* applied to the skin: a head is expected to be authored +y
/// up, +z forward, in metres as glTF's unit is, and is read into this crate's centimetres
/// (x 100). A file whose mesh spans more than 5 units along an axis is taken to be in
/// centimetres already (tension's exports before it wrote metres, and tools that ignore the
/// unit): no head is 5 m across. Triangle lists, strips and fans are accepted; points and lines are
/// an [`ImportError::Unsupported`] error. Normals are the file's when every primitive has them,
/// otherwise computed; uvs (set 0) and colours (`COLOR_0`, linear RGB as glTF defines it, alpha
/// dropped) are kept when every primitive has them.
///
/// Landmarks come from the first `extras` object holding `"landmarks68": [68 ids]`, looked
/// for on the meshes, then the nodes, then the scenes; ids index the merged vertex array.
///
/// Untrusted input: only a regular file is read; a buffer's `uri` must be a `data:` URI
/// (base64) or a relative path to a regular file inside this file's folder (no `..`, no
/// absolute path, no scheme, no link out of the folder), and at most `byteLength` bytes of it
/// are read. Sizes are bounded by [`limits`]; an index that overruns its view is an error,
/// never a silently unindexed mesh.
pub fn load_gltf(path: &Path) -> Result<ImportedHead, ImportError> {
    let bytes = super::read_regular_file(path, limits::MAX_MESH_FILE_BYTES)?;
    let syntax = |place: Place, message: String| ImportError::Syntax {
        path: path.to_path_buf(),
        place,
        message,
    };
    let (json, blob) = if bytes.starts_with(b"glTF") {
        split_glb(&bytes).map_err(|m| syntax(Place::Item("GLB container".into()), m))?
    } else {
        (&bytes[..], None)
    };
    let root: gltf::json::Root = gltf::json::deserialize::from_slice(json).map_err(|e| {
        syntax(
            Place::LineColumn(e.line(), e.column()),
            crate::error::clip_words(&e.to_string()),
        )
    })?;
    check_references(&root, path)?;
    let document = gltf::Document::from_json(root).map_err(|e| match e {
        gltf::Error::Validation(errors) => {
            let (at, what) = errors
                .first()
                .map(|(p, e)| (p.to_string(), e.to_string()))
                .unwrap_or_default();
            let more = if errors.len() > 1 {
                format!(" (and {} more problems)", errors.len() - 1)
            } else {
                String::new()
            };
            syntax(Place::Item(clip(&at)), format!("invalid glTF: {what}{more}"))
        }
        other => syntax(Place::File, crate::error::clip_words(&other.to_string())),
    })?;
    let folder = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let buffers = load_buffers(&document, path, &folder, blob)?;
    check_accessors(&document, &buffers, path)?;
    let document = &document;

    // The skin: the mesh whose extras hold the 68 landmarks (as tension writes it, beside
    // separate meshes for eyeballs, teeth, ...), otherwise every mesh merged.
    let skin_index = skin_mesh(document);
    let skin_meshes: Vec<gltf::Mesh> = match skin_index {
        Some(i) => document.meshes().filter(|m| m.index() == i).collect(),
        None => document.meshes().collect(),
    };
    let skin = read_meshes(&skin_meshes, &buffers, path, None)?;
    if skin.positions.is_empty() {
        return Err(ImportError::NoPositions {
            path: path.to_path_buf(),
        });
    }
    if skin.triangles.is_empty() {
        return Err(ImportError::NoFaces {
            path: path.to_path_buf(),
        });
    }
    let (lo, hi) = skin.positions.iter().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    let scale = if (hi - lo).max_element() <= CM_FILE_EXTENT {
        CM_PER_METRE
    } else {
        1.0
    };
    let (mesh, colors) = skin.finish(scale);

    // The other meshes, one per node that shows one, placed by the node's world transform.
    let mut parts = Vec::new();
    if let Some(skin_index) = skin_index {
        let scene = document.default_scene().or_else(|| document.scenes().next());
        let mut stack: Vec<(gltf::Node, glam::Mat4)> = scene
            .map(|s| s.nodes().map(|n| (n, glam::Mat4::IDENTITY)).collect())
            .unwrap_or_default();
        let mut visited = 0usize;
        while let Some((node, parent)) = stack.pop() {
            visited += 1;
            if visited > limits::MAX_PRIMITIVES {
                return Err(ImportError::TooLarge {
                    path: path.to_path_buf(),
                    place: Place::Item("nodes".into()),
                    what: format!("more than {} node instances", limits::MAX_PRIMITIVES),
                    limit: format!("{} node instances", limits::MAX_PRIMITIVES),
                });
            }
            let world = parent * glam::Mat4::from_cols_array_2d(&node.transform().matrix());
            if let Some(m) = node.mesh().filter(|m| m.index() != skin_index) {
                let read = read_meshes(std::slice::from_ref(&m), &buffers, path, Some(world))?;
                if !read.positions.is_empty() && !read.triangles.is_empty() {
                    let (mesh, colors) = read.finish(scale);
                    let name = node.name().or(m.name()).unwrap_or("").to_string();
                    parts.push(ImportedPart { name, mesh, colors });
                }
            }
            stack.extend(node.children().map(|c| (c, world)));
        }
        parts.reverse();
    }
    let landmarks = find_landmarks(document, path, mesh.vertex_count())?;
    Ok(ImportedHead {
        mesh,
        landmarks,
        colors,
        parts,
    })
}

/// The first mesh whose `extras` hold `landmarks68`.
fn skin_mesh(document: &gltf::Document) -> Option<usize> {
    document.meshes().find_map(|m| {
        let raw = m.extras().as_ref()?;
        let value: Value = serde_json::from_str(raw.get()).ok()?;
        value.get("landmarks68").map(|_| m.index())
    })
}

/// Vertices, normals, uvs, colours and triangles of some primitives, merged, in file units.
#[derive(Default)]
struct RawMesh {
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    uvs: Vec<Vec2>,
    colors: Vec<[f32; 3]>,
    triangles: Vec<[u32; 3]>,
    all_normals: bool,
    all_uvs: bool,
    all_colors: bool,
}

impl RawMesh {
    /// The mesh in centimetres (positions x `scale`) and its colours, if every primitive had them.
    fn finish(self, scale: f32) -> (Mesh, Option<Vec<[f32; 3]>>) {
        let mut positions = self.positions;
        for p in &mut positions {
            *p *= scale;
        }
        let mut normals = self.normals;
        if !self.all_normals || normals.iter().any(|n| !n.is_finite()) {
            compute_normals(&positions, &self.triangles, &mut normals);
        } else {
            for n in &mut normals {
                *n = n.try_normalize().unwrap_or(Vec3::Z);
            }
        }
        let uvs = (self.all_uvs && self.uvs.iter().all(|uv| uv.is_finite())).then_some(self.uvs);
        let colors = (self.all_colors && self.colors.iter().all(|c| c.iter().all(|v| v.is_finite())))
            .then(|| self.colors.into_iter().map(|c| c.map(|v| v.clamp(0.0, 1.0))).collect());
        let mesh = Mesh {
            positions,
            normals,
            uvs,
            triangles: self.triangles,
        };
        (mesh, colors)
    }
}

/// Reads every triangle primitive of `meshes` into one [`RawMesh`], positions and normals
/// moved by `transform` when given (a node's world matrix).
fn read_meshes(
    meshes: &[gltf::Mesh],
    buffers: &[Vec<u8>],
    path: &Path,
    transform: Option<glam::Mat4>,
) -> Result<RawMesh, ImportError> {
    let mut out = RawMesh {
        all_normals: true,
        all_uvs: true,
        all_colors: true,
        ..RawMesh::default()
    };
    let normal_matrix = transform.map(|t| glam::Mat3::from_mat4(t).inverse().transpose());
    for mesh in meshes {
        for primitive in mesh.primitives() {
            let place =
                |what: &str| Place::Item(format!("mesh {} primitive {} {what}", mesh.index(), primitive.index()));
            let reader = primitive.reader(|buffer| buffers.get(buffer.index()).map(|d| &d[..]));
            let base = out.positions.len();
            let Some(read) = reader.read_positions() else {
                return Err(ImportError::Syntax {
                    path: path.to_path_buf(),
                    place: place("attributes"),
                    message: "primitive has no POSITION attribute".into(),
                });
            };
            for (k, p) in read.enumerate() {
                let mut p = Vec3::from(p);
                if let Some(t) = transform {
                    p = t.transform_point3(p);
                }
                if !p.is_finite() {
                    return Err(ImportError::NonFinite {
                        path: path.to_path_buf(),
                        place: place(&format!("POSITION[{k}]")),
                        what: "position",
                    });
                }
                out.positions.push(p);
            }
            let count = out.positions.len() - base;
            match reader.read_normals() {
                Some(read) => out.normals.extend(read.map(|n| {
                    let n = Vec3::from(n);
                    normal_matrix.map_or(n, |m| m * n)
                })),
                None => out.all_normals = false,
            }
            out.normals.resize(out.positions.len(), Vec3::Z);
            match reader.read_tex_coords(0) {
                Some(read) => out.uvs.extend(read.into_f32().map(Vec2::from)),
                None => out.all_uvs = false,
            }
            out.uvs.resize(out.positions.len(), Vec2::ZERO);
            match reader.read_colors(0) {
                Some(read) => out.colors.extend(read.into_rgb_f32()),
                None => out.all_colors = false,
            }
            out.colors.resize(out.positions.len(), [1.0; 3]);

            let indices: Vec<u32> = match (primitive.indices(), reader.read_indices()) {
                (None, _) => (0..count as u32).collect(),
                (Some(_), Some(read)) => read.into_u32().collect(),
                (Some(_), None) => {
                    return Err(ImportError::Syntax {
                        path: path.to_path_buf(),
                        place: place("indices"),
                        message: "the index accessor cannot be read from its buffer".into(),
                    });
                }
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
            out.triangles.extend(
                local
                    .into_iter()
                    .filter(|t| t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
                    .map(|t| t.map(|i| i + base as u32)),
            );
        }
    }
    Ok(out)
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
            message: crate::error::clip_words(&e.to_string()),
        })?;
        if let Some(list) = value.get("landmarks68") {
            let place = format!("{place} landmarks68");
            return landmarks_from_value(list, path, &place, vertex_count).map(Some);
        }
    }
    Ok(None)
}

/// The JSON chunk and the optional BIN chunk of a GLB container, checked against its own
/// lengths (the gltf crate's reader trusts the header's length).
fn split_glb(bytes: &[u8]) -> Result<(&[u8], Option<&[u8]>), String> {
    let u32_at = |at: usize| -> Option<u32> {
        bytes
            .get(at..at + 4)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    };
    let version = u32_at(4).ok_or("the 12-byte header is cut short")?;
    if version != 2 {
        return Err(format!("GLB version {version} (only 2 is read)"));
    }
    let length = u32_at(8).ok_or("the 12-byte header is cut short")? as usize;
    if length < 20 || length > bytes.len() {
        return Err(format!(
            "the header's length {length} does not fit the file (at least 20, at most the file's size)"
        ));
    }
    let bytes = &bytes[..length];
    let chunk = |at: usize| -> Result<Option<(u32, &[u8])>, String> {
        if at >= bytes.len() {
            return Ok(None);
        }
        let (Some(len), Some(kind)) = (u32_at(at), u32_at(at + 4)) else {
            return Err(format!("a chunk header at byte {at} is cut short"));
        };
        let data = bytes
            .get(at + 8..)
            .and_then(|rest| rest.get(..len as usize))
            .ok_or_else(|| format!("the chunk at byte {at} claims {len} bytes past the end of the file"))?;
        Ok(Some((kind, data)))
    };
    const JSON: u32 = 0x4E4F_534A;
    const BIN: u32 = 0x004E_4942;
    let (kind, json) = chunk(12)?.ok_or("no JSON chunk")?;
    if kind != JSON {
        return Err("the first chunk is not JSON".into());
    }
    let next = 12 + 8 + json.len();
    let next = next + (4 - next % 4) % 4;
    let bin = match chunk(next)? {
        Some((BIN, data)) => Some(data),
        _ => None,
    };
    Ok((json, bin))
}

/// Checks the indices that the gltf crate's own validation dereferences without checking
/// (a primitive's attribute and index accessors), and the number of primitives.
fn check_references(root: &gltf::json::Root, path: &Path) -> Result<(), ImportError> {
    let primitives: usize = root.meshes.iter().map(|m| m.primitives.len()).sum();
    if primitives > limits::MAX_PRIMITIVES {
        return Err(ImportError::TooLarge {
            path: path.to_path_buf(),
            place: Place::Item("meshes".into()),
            what: format!("{primitives} primitives"),
            limit: limits::MAX_PRIMITIVES.to_string(),
        });
    }
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            let named = primitive
                .attributes
                .iter()
                .map(|(semantic, index)| (semantic_name(semantic), index.value()))
                .chain(primitive.indices.map(|i| ("indices".to_string(), i.value())));
            for (what, index) in named {
                if index >= root.accessors.len() {
                    return Err(ImportError::IndexOutOfRange {
                        path: path.to_path_buf(),
                        place: Place::Item(format!("meshes[{m}].primitives[{p}] {}", clip(&what))),
                        what: "accessor",
                        index: i64::try_from(index).unwrap_or(i64::MAX),
                        count: root.accessors.len(),
                    });
                }
            }
        }
    }
    Ok(())
}

fn semantic_name(semantic: &Checked<Semantic>) -> String {
    match semantic {
        Checked::Valid(s) => format!("attributes.{}", s.to_string()),
        Checked::Invalid => "attributes (an unknown semantic)".into(),
    }
}

/// Every buffer's bytes: exactly `byteLength` of them, from the GLB's BIN chunk, a `data:`
/// URI or a regular file inside `folder`.
fn load_buffers(
    document: &gltf::Document,
    path: &Path,
    folder: &Path,
    blob: Option<&[u8]>,
) -> Result<Vec<Vec<u8>>, ImportError> {
    let mut total = 0u64;
    let mut out = Vec::new();
    for buffer in document.buffers() {
        let i = buffer.index();
        let place = || Place::Item(format!("buffers[{i}]"));
        let len = buffer.length() as u64;
        total = total.saturating_add(len);
        if len > limits::MAX_BUFFER_BYTES || total > limits::MAX_BUFFER_BYTES {
            return Err(ImportError::TooLarge {
                path: path.to_path_buf(),
                place: place(),
                what: format!("byteLength {len} (all buffers: {total} bytes)"),
                limit: format!("{} bytes in all", limits::MAX_BUFFER_BYTES),
            });
        }
        let short = |from: &str| ImportError::Syntax {
            path: path.to_path_buf(),
            place: place(),
            message: format!("{from} holds fewer bytes than the buffer's byteLength {len}"),
        };
        let data = match buffer.source() {
            gltf::buffer::Source::Bin => {
                let blob = blob.filter(|_| i == 0).ok_or_else(|| ImportError::Syntax {
                    path: path.to_path_buf(),
                    place: place(),
                    message: "a buffer without a uri must be the first buffer of a GLB with a BIN chunk".into(),
                })?;
                blob.get(..len as usize)
                    .ok_or_else(|| short("the GLB's BIN chunk"))?
                    .to_vec()
            }
            gltf::buffer::Source::Uri(uri) => {
                let refused = |why: &str| ImportError::BufferUri {
                    path: path.to_path_buf(),
                    place: Place::Item(format!("buffers[{i}].uri")),
                    why: why.to_string(),
                };
                if let Some(rest) = uri.strip_prefix("data:") {
                    let (_, payload) = rest
                        .split_once(";base64,")
                        .ok_or_else(|| refused("a data URI must be base64 (`data:...;base64,...`)"))?;
                    let mut data = decode_base64(payload, len as usize)
                        .ok_or_else(|| refused("the data URI's base64 is malformed"))?;
                    if (data.len() as u64) < len {
                        return Err(short("the data URI"));
                    }
                    data.truncate(len as usize);
                    data
                } else {
                    read_relative(uri, folder, len).map_err(|why| refused(&why))?
                }
            }
        };
        out.push(data);
    }
    Ok(out)
}

/// Reads `len` bytes of the file that the relative URI `uri` names inside `folder`, or says
/// why it is not followed.
fn read_relative(uri: &str, folder: &Path, len: u64) -> Result<Vec<u8>, String> {
    if uri.contains('\\') {
        return Err("backslashes are not allowed in a URI".into());
    }
    if uri.starts_with('/') {
        return Err("an absolute path is never followed".into());
    }
    let first = uri.split(['/', '?', '#']).next().unwrap_or("");
    if first.contains(':') {
        return Err("only data: URIs and relative paths are followed (no scheme such as file:)".into());
    }
    let decoded = percent_decode(uri).ok_or("the URI's %-escapes are malformed")?;
    if decoded.contains('\0') || decoded.starts_with('/') {
        return Err("the URI decodes to an absolute path or a NUL byte".into());
    }
    if decoded.split('/').any(|c| c == "..") {
        return Err("`..` may not leave the glTF file's folder".into());
    }
    let base = folder
        .canonicalize()
        .map_err(|e| format!("the glTF file's folder cannot be resolved: {e}"))?;
    let target = base
        .join(&decoded)
        .canonicalize()
        .map_err(|_| format!("`{}` cannot be opened beside the glTF file", clip(&decoded)))?;
    if !target.starts_with(&base) {
        return Err("it links out of the glTF file's folder".into());
    }
    let meta = std::fs::metadata(&target).map_err(|_| format!("`{}` cannot be opened", clip(&decoded)))?;
    if !meta.is_file() {
        return Err(format!(
            "`{}` is not a regular file (a device, pipe or folder is never read)",
            clip(&decoded)
        ));
    }
    let file = std::fs::File::open(&target).map_err(|_| format!("`{}` cannot be opened", clip(&decoded)))?;
    let mut data = Vec::with_capacity(len.min(meta.len()) as usize);
    file.take(len)
        .read_to_end(&mut data)
        .map_err(|_| format!("`{}` cannot be read", clip(&decoded)))?;
    if (data.len() as u64) < len {
        return Err(format!(
            "`{}` is shorter than the buffer's byteLength {len}",
            clip(&decoded)
        ));
    }
    Ok(data)
}

/// `%XX` escapes decoded; `None` for a malformed escape or text that is not UTF-8.
fn percent_decode(text: &str) -> Option<String> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut k = 0;
    while k < bytes.len() {
        if bytes[k] == b'%' {
            let hex = std::str::from_utf8(bytes.get(k + 1..k + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            k += 3;
        } else {
            out.push(bytes[k]);
            k += 1;
        }
    }
    String::from_utf8(out).ok()
}

/// Standard base64 (padding optional), decoding at most `limit` bytes (more are not needed).
fn decode_base64(text: &str, limit: usize) -> Option<Vec<u8>> {
    let value = |c: u8| -> Option<u32> {
        Some(match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' | b'-' => 62,
            b'/' | b'_' => 63,
            _ => return None,
        } as u32)
    };
    let text = text.trim_end_matches('=').as_bytes();
    let mut out = Vec::with_capacity((text.len() / 4 * 3 + 3).min(limit + 3));
    for chunk in text.chunks(4) {
        if out.len() >= limit {
            break;
        }
        if chunk.len() == 1 {
            return None;
        }
        let mut acc = 0u32;
        for (k, &c) in chunk.iter().enumerate() {
            acc |= value(c)? << (18 - 6 * k);
        }
        let bytes = acc.to_be_bytes();
        out.extend_from_slice(&bytes[1..chunk.len()]);
    }
    Some(out)
}

/// The component types and shapes this reader accepts for each accessor it reads.
fn accepts(what: &str, ct: ComponentType, ty: Type, normalized: bool) -> bool {
    match what {
        "POSITION" | "NORMAL" => ct == ComponentType::F32 && ty == Type::Vec3,
        "TEXCOORD_0" => {
            ty == Type::Vec2
                && (ct == ComponentType::F32 || (normalized && matches!(ct, ComponentType::U8 | ComponentType::U16)))
        }
        "COLOR_0" => {
            matches!(ty, Type::Vec3 | Type::Vec4)
                && (ct == ComponentType::F32 || (normalized && matches!(ct, ComponentType::U8 | ComponentType::U16)))
        }
        "indices" => ty == Type::Scalar && matches!(ct, ComponentType::U8 | ComponentType::U16 | ComponentType::U32),
        _ => false,
    }
}

/// The glTF specification's name of a component type.
fn component_name(ct: ComponentType) -> &'static str {
    match ct {
        ComponentType::I8 => "BYTE",
        ComponentType::U8 => "UNSIGNED_BYTE",
        ComponentType::I16 => "SHORT",
        ComponentType::U16 => "UNSIGNED_SHORT",
        ComponentType::U32 => "UNSIGNED_INT",
        ComponentType::F32 => "FLOAT",
    }
}

/// The glTF specification's name of an accessor type.
fn type_name(ty: Type) -> &'static str {
    match ty {
        Type::Scalar => "SCALAR",
        Type::Vec2 => "VEC2",
        Type::Vec3 => "VEC3",
        Type::Vec4 => "VEC4",
        Type::Mat2 => "MAT2",
        Type::Mat3 => "MAT3",
        Type::Mat4 => "MAT4",
    }
}

fn expected(what: &str) -> &'static str {
    match what {
        "POSITION" | "NORMAL" => "VEC3 of FLOAT",
        "TEXCOORD_0" => "VEC2 of FLOAT or normalized UNSIGNED_BYTE/UNSIGNED_SHORT",
        "COLOR_0" => "VEC3 or VEC4 of FLOAT or normalized UNSIGNED_BYTE/UNSIGNED_SHORT",
        _ => "SCALAR of UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT",
    }
}

/// Checks every accessor that [`load_gltf`] reads (POSITION, NORMAL, TEXCOORD_0, COLOR_0, indices):
/// component type and shape, a buffer view (no sparse storage), a stride no smaller than an
/// element, every element inside its view and every view inside its buffer; attribute counts
/// that agree within a primitive, and the merged vertex count within [`limits::MAX_VERTICES`].
fn check_accessors(document: &gltf::Document, buffers: &[Vec<u8>], path: &Path) -> Result<(), ImportError> {
    let root = document.as_json();
    let mut vertices = 0usize;
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            let count_of = |what: &str, index: usize| -> Result<usize, ImportError> {
                let place = Place::Item(format!("meshes[{m}].primitives[{p}] {what} (accessors[{index}])"));
                let bad = |message: String| ImportError::Syntax {
                    path: path.to_path_buf(),
                    place: place.clone(),
                    message,
                };
                let a = &root.accessors[index];
                let (Checked::Valid(GenericComponentType(ct)), Checked::Valid(ty)) = (&a.component_type, &a.type_)
                else {
                    return Err(bad("invalid componentType or type".into()));
                };
                if !accepts(what, *ct, *ty, a.normalized) {
                    return Err(bad(format!(
                        "{} of {}{} where this reader needs {}",
                        type_name(*ty),
                        component_name(*ct),
                        if a.normalized { " (normalized)" } else { "" },
                        expected(what)
                    )));
                }
                if a.sparse.is_some() {
                    return Err(ImportError::Unsupported {
                        path: path.to_path_buf(),
                        place,
                        message: "sparse accessors".into(),
                    });
                }
                let count = a.count.0;
                if count == 0 {
                    return Err(bad("the accessor has no elements (count 0)".into()));
                }
                let view_index = a
                    .buffer_view
                    .ok_or_else(|| bad("the accessor has no bufferView".into()))?
                    .value();
                let view = &root.buffer_views[view_index];
                let element = (ct.size() * ty.multiplicity()) as u64;
                let stride = view.byte_stride.map_or(element, |s| s.0 as u64);
                if stride < element {
                    return Err(bad(format!(
                        "bufferViews[{view_index}].byteStride {stride} is smaller than one element ({element} bytes)"
                    )));
                }
                let offset = a.byte_offset.map_or(0, |o| o.0);
                let end = (count - 1)
                    .checked_mul(stride)
                    .and_then(|b| b.checked_add(offset))
                    .and_then(|b| b.checked_add(element));
                let view_len = view.byte_length.0;
                if end.is_none_or(|end| end > view_len) {
                    return Err(bad(format!(
                        "{count} elements at byteOffset {offset} overrun bufferViews[{view_index}] ({view_len} bytes)"
                    )));
                }
                let buffer_index = view.buffer.value();
                let view_offset = view.byte_offset.map_or(0, |o| o.0);
                let have = buffers.get(buffer_index).map_or(0, |b| b.len() as u64);
                if view_offset.checked_add(view_len).is_none_or(|e| e > have) {
                    return Err(bad(format!(
                        "bufferViews[{view_index}] (byteOffset {view_offset}, byteLength {view_len}) overruns buffers[{buffer_index}] ({have} bytes)"
                    )));
                }
                usize::try_from(count).map_err(|_| bad(format!("count {count} is too large")))
            };
            let mut positions = None;
            for (semantic, index) in &primitive.attributes {
                let what = match semantic {
                    Checked::Valid(Semantic::Positions) => "POSITION",
                    Checked::Valid(Semantic::Normals) => "NORMAL",
                    Checked::Valid(Semantic::TexCoords(0)) => "TEXCOORD_0",
                    Checked::Valid(Semantic::Colors(0)) => "COLOR_0",
                    _ => continue,
                };
                let count = count_of(what, index.value())?;
                match positions {
                    None => positions = Some(count),
                    Some(n) if n != count => {
                        return Err(ImportError::Syntax {
                            path: path.to_path_buf(),
                            place: Place::Item(format!("meshes[{m}].primitives[{p}] {what}")),
                            message: format!("{count} elements where the other attributes have {n}"),
                        });
                    }
                    Some(_) => {}
                }
            }
            if let Some(i) = primitive.indices {
                let count = count_of("indices", i.value())?;
                if count > 3 * limits::MAX_TRIANGLES {
                    return Err(ImportError::TooLarge {
                        path: path.to_path_buf(),
                        place: Place::Item(format!("meshes[{m}].primitives[{p}] indices")),
                        what: format!("{count} indices"),
                        limit: format!("{} indices", 3 * limits::MAX_TRIANGLES),
                    });
                }
            }
            vertices = vertices.saturating_add(positions.unwrap_or(0));
            if vertices > limits::MAX_VERTICES {
                return Err(ImportError::TooLarge {
                    path: path.to_path_buf(),
                    place: Place::Item(format!("meshes[{m}].primitives[{p}]")),
                    what: format!(
                        "{vertices} vertices so far (every primitive of every mesh is merged, so a mesh listed many times counts each time)"
                    ),
                    limit: format!("{} vertices", limits::MAX_VERTICES),
                });
            }
        }
    }
    Ok(())
}
