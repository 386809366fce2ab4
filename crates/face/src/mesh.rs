//! The plain triangle mesh every other part of the crate (and the renderer, rig and editor) reads.
//! Vertex order is meaningful: importers keep the file's order, exporters write it back unchanged.

use std::collections::HashMap;

use glam::{Vec2, Vec3};

/// An indexed triangle mesh in the project's frame (+y up, +z out of the face, cm).
///
/// `normals` has one entry per position; `uvs`, when present, too. Triangles are
/// counter-clockwise seen from outside (outward normals).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions in cm.
    pub positions: Vec<Vec3>,
    /// Unit vertex normals, one per position.
    pub normals: Vec<Vec3>,
    /// Texture coordinates, one per position, if the source had them.
    pub uvs: Option<Vec<Vec2>>,
    /// Vertex indices, three per triangle, counter-clockwise from outside.
    pub triangles: Vec<[u32; 3]>,
}

/// An axis-aligned bounding box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    /// Smallest coordinate on each axis.
    pub min: Vec3,
    /// Largest coordinate on each axis.
    pub max: Vec3,
}

impl Aabb {
    /// Extent on each axis (`max - min`).
    pub fn size(&self) -> Vec3 {
        self.max - self.min
    }

    /// The box centre.
    pub fn centre(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }
}

/// Area-weighted vertex normals of `positions` under `triangles`, written into `out`.
///
/// Allocation-free, so a renderer can call it every frame. `out` must have `positions.len()`
/// entries (extra entries are left as they are; missing ones are skipped). Triangles with an
/// index out of range are ignored; vertices on no (non-degenerate) triangle get `Vec3::Z`.
pub fn compute_normals(positions: &[Vec3], triangles: &[[u32; 3]], out: &mut [Vec3]) {
    let n = positions.len().min(out.len());
    out[..n].fill(Vec3::ZERO);
    for &[a, b, c] in triangles {
        let (a, b, c) = (a as usize, b as usize, c as usize);
        if a >= n || b >= n || c >= n {
            continue;
        }
        // The cross product's length is twice the area: summing it weights by area.
        let face = (positions[b] - positions[a]).cross(positions[c] - positions[a]);
        out[a] += face;
        out[b] += face;
        out[c] += face;
    }
    for normal in &mut out[..n] {
        *normal = normal.try_normalize().unwrap_or(Vec3::Z);
    }
}

impl Mesh {
    /// A mesh from positions and triangles, with area-weighted normals and no uvs.
    pub fn new(positions: Vec<Vec3>, triangles: Vec<[u32; 3]>) -> Self {
        let mut mesh = Mesh {
            normals: vec![Vec3::Z; positions.len()],
            positions,
            uvs: None,
            triangles,
        };
        mesh.recompute_normals();
        mesh
    }

    /// Number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// Recomputes `normals` from `positions` (see [`compute_normals`]).
    pub fn recompute_normals(&mut self) {
        self.normals.resize(self.positions.len(), Vec3::Z);
        compute_normals(&self.positions, &self.triangles, &mut self.normals);
    }

    /// The unique undirected edges, each as `[low, high]`, sorted.
    pub fn edges(&self) -> Vec<[u32; 2]> {
        let mut edges: Vec<[u32; 2]> = self
            .triangles
            .iter()
            .flat_map(|&[a, b, c]| [[a, b], [b, c], [c, a]])
            .map(|[a, b]| [a.min(b), a.max(b)])
            .collect();
        edges.sort_unstable();
        edges.dedup();
        edges
    }

    /// The closed loops of boundary edges (edges used by one triangle only), each as a list
    /// of vertex ids in the direction the triangles run along them.
    ///
    /// For an outward-wound surface, a hole's loop runs clockwise seen from outside.
    /// Non-manifold tangles are split into as many loops as can be followed.
    pub fn boundary_loops(&self) -> Vec<Vec<u32>> {
        let mut count: HashMap<[u32; 2], u32> = HashMap::new();
        for &[a, b, c] in &self.triangles {
            for [u, v] in [[a, b], [b, c], [c, a]] {
                *count.entry([u.min(v), u.max(v)]).or_insert(0) += 1;
            }
        }
        let mut next: HashMap<u32, Vec<u32>> = HashMap::new();
        for &[a, b, c] in &self.triangles {
            for [u, v] in [[a, b], [b, c], [c, a]] {
                if count.get(&[u.min(v), u.max(v)]) == Some(&1) {
                    next.entry(u).or_default().push(v);
                }
            }
        }
        let mut starts: Vec<u32> = next.keys().copied().collect();
        starts.sort_unstable();
        let mut loops = Vec::new();
        for start in starts {
            while let Some(first) = next.get_mut(&start).and_then(Vec::pop) {
                let mut ring = vec![start];
                let mut at = first;
                while at != start {
                    ring.push(at);
                    match next.get_mut(&at).and_then(Vec::pop) {
                        Some(v) => at = v,
                        None => break,
                    }
                }
                loops.push(ring);
            }
        }
        loops
    }

    /// The bounding box of the positions, or `None` for an empty mesh.
    pub fn bounding_box(&self) -> Option<Aabb> {
        let first = *self.positions.first()?;
        let (min, max) = self
            .positions
            .iter()
            .fold((first, first), |(lo, hi), &p| (lo.min(p), hi.max(p)));
        Some(Aabb { min, max })
    }

    /// The signed volume enclosed (cm^3): positive for outward winding. Meaningful for closed
    /// surfaces; for a surface with small holes it is close to the closed volume.
    pub fn signed_volume(&self) -> f32 {
        let mut six_volume = 0.0f64;
        for &[a, b, c] in &self.triangles {
            let (Some(a), Some(b), Some(c)) = (
                self.positions.get(a as usize),
                self.positions.get(b as usize),
                self.positions.get(c as usize),
            ) else {
                continue;
            };
            six_volume += f64::from(a.dot(b.cross(*c)));
        }
        (six_volume / 6.0) as f32
    }

    /// Area of triangle `t` in cm^2 (0 if an index is out of range).
    pub fn triangle_area(&self, t: usize) -> f32 {
        let Some(&[a, b, c]) = self.triangles.get(t) else {
            return 0.0;
        };
        match (
            self.positions.get(a as usize),
            self.positions.get(b as usize),
            self.positions.get(c as usize),
        ) {
            (Some(&a), Some(&b), Some(&c)) => 0.5 * (b - a).cross(c - a).length(),
            _ => 0.0,
        }
    }

    /// Checks the invariants: per-vertex arrays match in length, every index is in range,
    /// no triangle repeats a vertex, and all coordinates are finite.
    pub fn validate(&self) -> Result<(), String> {
        let n = self.positions.len();
        if self.normals.len() != n {
            return Err(format!("{} normals for {n} positions", self.normals.len()));
        }
        if let Some(uvs) = &self.uvs
            && uvs.len() != n
        {
            return Err(format!("{} uvs for {n} positions", uvs.len()));
        }
        if let Some(i) = self.positions.iter().position(|p| !p.is_finite()) {
            return Err(format!("position {i} is not finite"));
        }
        for (t, tri) in self.triangles.iter().enumerate() {
            if tri.iter().any(|&v| v as usize >= n) {
                return Err(format!("triangle {t} {tri:?} has an index >= {n}"));
            }
            if tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2] {
                return Err(format!("triangle {t} {tri:?} repeats a vertex"));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tetrahedron() -> Mesh {
        Mesh::new(
            vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z],
            vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
        )
    }

    #[test]
    fn closed_outward_tetrahedron_has_positive_volume_and_no_boundary() {
        let mesh = tetrahedron();
        assert!((mesh.signed_volume() - 1.0 / 6.0).abs() < 1e-6);
        assert!(mesh.boundary_loops().is_empty());
        assert_eq!(mesh.edges().len(), 6);
    }

    #[test]
    fn open_fan_has_one_boundary_loop() {
        let mut mesh = tetrahedron();
        mesh.triangles.pop();
        let loops = mesh.boundary_loops();
        assert_eq!(loops.len(), 1);
        assert_eq!(loops[0].len(), 3);
    }

    #[test]
    fn normals_are_area_weighted_and_unit() {
        let mesh = Mesh::new(
            vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(1.0, 1.0, 0.0)],
            vec![[0, 1, 2], [1, 3, 2]],
        );
        for n in &mesh.normals {
            assert!((*n - Vec3::Z).length() < 1e-6);
        }
        let bb = mesh.bounding_box().unwrap();
        assert_eq!(bb.size(), Vec3::new(1.0, 1.0, 0.0));
    }
}
