//! Per-vertex normals from the current positions, recomputed every frame as the skin deforms.
//! Area-weighted (the sum of the unnormalised face normals around a vertex), allocation-free.

use glam::Vec3;

use crate::error::RenderError;

/// Writes into `out` the unit normal of every vertex: the normalised sum of the cross products
/// of the triangles around it, so larger triangles weigh more. The direction follows the
/// winding: counter-clockwise seen from outside gives outward normals. Vertices in no
/// (non-degenerate) triangle get `+z`. Allocates nothing, so it can run every frame.
///
/// Fails with [`RenderError::LengthMismatch`] if `out` is not as long as `positions`, and with
/// [`RenderError::IndexOutOfRange`] (before writing anything) if a triangle's index is too large.
///
/// ```
/// use tension_render::compute_vertex_normals;
/// use glam::Vec3;
/// let positions = [Vec3::ZERO, Vec3::X, Vec3::Y];
/// let mut normals = [Vec3::ZERO; 3];
/// compute_vertex_normals(&positions, &[[0, 1, 2]], &mut normals).unwrap();
/// assert_eq!(normals, [Vec3::Z; 3]);
/// ```
pub fn compute_vertex_normals(positions: &[Vec3], triangles: &[[u32; 3]], out: &mut [Vec3]) -> Result<(), RenderError> {
    let n = positions.len();
    if out.len() != n {
        return Err(RenderError::LengthMismatch {
            input: "normals",
            item: 0,
            field: "out",
            expected: n,
            found: out.len(),
        });
    }
    for (element, t) in triangles.iter().enumerate() {
        if let Some(&index) = t.iter().find(|&&i| i as usize >= n) {
            return Err(RenderError::IndexOutOfRange {
                input: "mesh",
                item: 0,
                element,
                index,
                len: n,
            });
        }
    }
    out.fill(Vec3::ZERO);
    for &[a, b, c] in triangles {
        let (a, b, c) = (a as usize, b as usize, c as usize);
        // Twice the triangle's area times its unit normal.
        let face = (positions[b] - positions[a]).cross(positions[c] - positions[a]);
        out[a] += face;
        out[b] += face;
        out[c] += face;
    }
    for v in out.iter_mut() {
        *v = v.normalize_or(Vec3::Z);
    }
    Ok(())
}
