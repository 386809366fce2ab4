//! Wavefront OBJ reading: one vertex per `v` line, in file order, so vertex ids match the file.
//! Quads and n-gons are fan-triangulated; per-corner normals and uvs are averaged per position.

use std::io::{BufRead, Read};
use std::path::{Path, PathBuf};

use glam::{Vec2, Vec3};

use crate::error::{ImportError, Place};
use crate::import::limits;
use crate::mesh::{Mesh, compute_normals};

/// Reads an OBJ file. See [`parse_obj`] for what is kept.
///
/// Only a regular file of at most [`limits::MAX_MESH_FILE_BYTES`] is read (never a device or
/// pipe); it is streamed, not read whole.
pub fn load_obj(path: &Path) -> Result<Mesh, ImportError> {
    let meta = crate::import::regular_file(path)?;
    if meta.len() > limits::MAX_MESH_FILE_BYTES {
        return Err(ImportError::TooLarge {
            path: path.to_path_buf(),
            place: Place::File,
            what: format!("{} bytes", meta.len()),
            limit: format!("{} bytes", limits::MAX_MESH_FILE_BYTES),
        });
    }
    let file = std::fs::File::open(path).map_err(|source| ImportError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_obj(std::io::BufReader::new(file.take(limits::MAX_MESH_FILE_BYTES)), path)
}

/// Parses OBJ text from `reader`; `path` only names the source in errors.
///
/// Keeps `v` (x y z; an optional w and vertex colours are ignored), `vt`, `vn` and `f`
/// (with `v`, `v/vt`, `v//vn`, `v/vt/vn` corners and negative, relative indices). Other
/// statements (`o`, `g`, `s`, `usemtl`, `mtllib`, `l`, `p`, ...) are ignored. Normals are the
/// file's, averaged per position, when every vertex on a face got one; otherwise they are
/// computed from the geometry. Uvs are kept when any face corner has one (vertices without
/// one get (0, 0)), averaged per position where a seam splits them.
///
/// A UTF-8 byte order mark before the first line is skipped (it would otherwise hide the
/// first statement and shift every vertex id). Text that is not UTF-8 is a syntax error naming
/// its line; more than [`limits::MAX_VERTICES`] vertices or [`limits::MAX_TRIANGLES`] triangles
/// is [`ImportError::TooLarge`].
pub fn parse_obj(reader: impl BufRead, path: &Path) -> Result<Mesh, ImportError> {
    let mut parser = ObjParser::new(path);
    for (index, line) in reader.lines().enumerate() {
        let line = line.map_err(|source| {
            if source.kind() == std::io::ErrorKind::InvalidData {
                parser.syntax(index + 1, "not UTF-8 text")
            } else {
                ImportError::Io {
                    path: path.to_path_buf(),
                    source,
                }
            }
        })?;
        let line = if index == 0 {
            line.strip_prefix('\u{feff}').unwrap_or(&line)
        } else {
            &line
        };
        parser.line(index + 1, line)?;
    }
    parser.finish()
}

/// The accumulating state of one parse.
struct ObjParser {
    path: PathBuf,
    positions: Vec<Vec3>,
    file_normals: Vec<Vec3>,
    file_uvs: Vec<Vec2>,
    triangles: Vec<[u32; 3]>,
    normal_sum: Vec<Vec3>,
    normal_hits: Vec<u32>,
    uv_sum: Vec<Vec2>,
    uv_hits: Vec<u32>,
    any_uv: bool,
    corners: Vec<(u32, Option<usize>, Option<usize>)>,
}

impl ObjParser {
    fn new(path: &Path) -> Self {
        ObjParser {
            path: path.to_path_buf(),
            positions: Vec::new(),
            file_normals: Vec::new(),
            file_uvs: Vec::new(),
            triangles: Vec::new(),
            normal_sum: Vec::new(),
            normal_hits: Vec::new(),
            uv_sum: Vec::new(),
            uv_hits: Vec::new(),
            any_uv: false,
            corners: Vec::new(),
        }
    }

    fn syntax(&self, line: usize, message: impl Into<String>) -> ImportError {
        ImportError::Syntax {
            path: self.path.clone(),
            place: Place::Line(line),
            message: message.into(),
        }
    }

    fn too_large(&self, line: usize, what: &str, limit: usize) -> ImportError {
        ImportError::TooLarge {
            path: self.path.clone(),
            place: Place::Line(line),
            what: what.to_string(),
            limit: limit.to_string(),
        }
    }

    fn floats<const N: usize>(
        &self,
        line: usize,
        fields: &mut std::str::SplitWhitespace<'_>,
        what: &'static str,
    ) -> Result<[f32; N], ImportError> {
        let mut out = [0.0f32; N];
        for slot in &mut out {
            let text = fields
                .next()
                .ok_or_else(|| self.syntax(line, format!("{what} needs {N} numbers")))?;
            *slot = text
                .parse()
                .map_err(|_| self.syntax(line, format!("{what}: `{text}` is not a number")))?;
            if !slot.is_finite() {
                return Err(ImportError::NonFinite {
                    path: self.path.clone(),
                    place: Place::Line(line),
                    what,
                });
            }
        }
        Ok(out)
    }

    fn line(&mut self, line: usize, text: &str) -> Result<(), ImportError> {
        let text = text.split('#').next().unwrap_or("");
        let mut fields = text.split_whitespace();
        match fields.next() {
            Some("v") => {
                if self.positions.len() >= limits::MAX_VERTICES {
                    return Err(self.too_large(line, "more vertices", limits::MAX_VERTICES));
                }
                let [x, y, z] = self.floats(line, &mut fields, "position")?;
                self.positions.push(Vec3::new(x, y, z));
            }
            Some("vn") => {
                if self.file_normals.len() >= 4 * limits::MAX_VERTICES {
                    return Err(self.too_large(line, "more normals", 4 * limits::MAX_VERTICES));
                }
                let [x, y, z] = self.floats(line, &mut fields, "normal")?;
                self.file_normals.push(Vec3::new(x, y, z));
            }
            Some("vt") => {
                if self.file_uvs.len() >= 4 * limits::MAX_VERTICES {
                    return Err(self.too_large(line, "more uvs", 4 * limits::MAX_VERTICES));
                }
                // The v coordinate is optional in OBJ (1D textures).
                let mut uv = [0.0f32; 2];
                let [u] = self.floats(line, &mut fields, "uv")?;
                uv[0] = u;
                if let Some(text) = fields.next() {
                    uv[1] = text
                        .parse()
                        .map_err(|_| self.syntax(line, format!("uv: `{text}` is not a number")))?;
                    if !uv[1].is_finite() {
                        return Err(ImportError::NonFinite {
                            path: self.path.clone(),
                            place: Place::Line(line),
                            what: "uv",
                        });
                    }
                }
                self.file_uvs.push(Vec2::from(uv));
            }
            Some("f") => self.face(line, fields)?,
            _ => {}
        }
        Ok(())
    }

    fn resolve(&self, line: usize, text: &str, count: usize, what: &'static str) -> Result<usize, ImportError> {
        let index: i64 = text
            .parse()
            .map_err(|_| self.syntax(line, format!("{what} index `{text}` is not an integer")))?;
        let resolved = if index > 0 { index - 1 } else { count as i64 + index };
        if index == 0 || resolved < 0 || resolved >= count as i64 {
            return Err(ImportError::IndexOutOfRange {
                path: self.path.clone(),
                place: Place::Line(line),
                what,
                index,
                count,
            });
        }
        Ok(resolved as usize)
    }

    fn face(&mut self, line: usize, fields: std::str::SplitWhitespace<'_>) -> Result<(), ImportError> {
        let mut corners = std::mem::take(&mut self.corners);
        corners.clear();
        for corner in fields {
            let mut parts = corner.split('/');
            let v = parts.next().unwrap_or("");
            let vt = parts.next().filter(|s| !s.is_empty());
            let vn = parts.next().filter(|s| !s.is_empty());
            let v = self.resolve(line, v, self.positions.len(), "vertex")?;
            let vt = vt
                .map(|t| self.resolve(line, t, self.file_uvs.len(), "uv"))
                .transpose()?;
            let vn = vn
                .map(|t| self.resolve(line, t, self.file_normals.len(), "normal"))
                .transpose()?;
            corners.push((v as u32, vt, vn));
        }
        if corners.len() < 3 {
            return Err(self.syntax(line, format!("a face needs 3 vertices, found {}", corners.len())));
        }
        let n = self.positions.len();
        self.normal_sum.resize(n, Vec3::ZERO);
        self.normal_hits.resize(n, 0);
        self.uv_sum.resize(n, Vec2::ZERO);
        self.uv_hits.resize(n, 0);
        for &(v, vt, vn) in &corners {
            if let Some(t) = vt {
                self.uv_sum[v as usize] += self.file_uvs[t];
                self.uv_hits[v as usize] += 1;
                self.any_uv = true;
            }
            if let Some(k) = vn {
                self.normal_sum[v as usize] += self.file_normals[k];
                self.normal_hits[v as usize] += 1;
            }
        }
        for k in 1..corners.len() - 1 {
            let tri = [corners[0].0, corners[k].0, corners[k + 1].0];
            if tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2] {
                return Err(self.syntax(line, "a face repeats a vertex"));
            }
            if self.triangles.len() >= limits::MAX_TRIANGLES {
                return Err(self.too_large(line, "more triangles", limits::MAX_TRIANGLES));
            }
            self.triangles.push(tri);
        }
        self.corners = corners;
        Ok(())
    }

    fn finish(mut self) -> Result<Mesh, ImportError> {
        if self.positions.is_empty() {
            return Err(ImportError::NoPositions { path: self.path });
        }
        if self.triangles.is_empty() {
            return Err(ImportError::NoFaces { path: self.path });
        }
        let n = self.positions.len();
        self.normal_hits.resize(n, 0);
        self.normal_sum.resize(n, Vec3::ZERO);
        self.uv_sum.resize(n, Vec2::ZERO);
        self.uv_hits.resize(n, 0);
        let mut used = vec![false; n];
        for tri in &self.triangles {
            for &v in tri {
                used[v as usize] = true;
            }
        }
        let file_normals_complete = (0..n).all(|v| !used[v] || self.normal_hits[v] > 0);
        let mut normals = vec![Vec3::Z; n];
        compute_normals(&self.positions, &self.triangles, &mut normals);
        if file_normals_complete {
            for (v, normal) in normals.iter_mut().enumerate() {
                if let Some(n) = self.normal_sum[v].try_normalize() {
                    *normal = n;
                }
            }
        }
        let uvs = self.any_uv.then(|| {
            self.uv_sum
                .iter()
                .zip(&self.uv_hits)
                .map(|(&sum, &hits)| if hits > 0 { sum / hits as f32 } else { Vec2::ZERO })
                .collect()
        });
        Ok(Mesh {
            positions: self.positions,
            normals,
            uvs,
            triangles: self.triangles,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Mesh, ImportError> {
        parse_obj(text.as_bytes(), Path::new("test.obj"))
    }

    #[test]
    fn quad_is_split_into_two_triangles_in_file_order() {
        let mesh = parse("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n").unwrap();
        assert_eq!(mesh.triangles, vec![[0, 1, 2], [0, 2, 3]]);
        assert!(mesh.normals.iter().all(|n| (*n - Vec3::Z).length() < 1e-6));
        assert!(mesh.uvs.is_none());
    }

    #[test]
    fn negative_indices_and_slashes_resolve() {
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\nf -3/1/1 -2/2/1 -1/3/1\n";
        let mesh = parse(text).unwrap();
        assert_eq!(mesh.triangles, vec![[0, 1, 2]]);
        assert_eq!(mesh.uvs.unwrap()[1], Vec2::new(1.0, 0.0));
    }

    #[test]
    fn index_zero_is_out_of_range() {
        let err = parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n").unwrap_err();
        assert!(matches!(
            err,
            ImportError::IndexOutOfRange {
                place: Place::Line(4),
                index: 0,
                ..
            }
        ));
    }
}
