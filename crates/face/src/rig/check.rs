//! The checks a rig input passes before a net is built: the mesh's invariants, the size limits,
//! landmarks that can be a face, and hints that fit the mesh. Everything else may index freely.

use crate::rig::{RigError, RigInput};

/// Most vertices a rig is built for: twice the generated head's largest resolution (imported
/// heads are bounded lower, by [`crate::import::limits::MAX_VERTICES`]).
pub const MAX_RIG_VERTICES: usize = 2 * crate::MAX_RESOLUTION;
/// Most triangles a rig is built for.
pub const MAX_RIG_TRIANGLES: usize = 4 * MAX_RIG_VERTICES;

/// Checks `input` so that building its net cannot index out of range or divide by a
/// degenerate face: [`crate::Mesh::validate`], at most [`MAX_RIG_VERTICES`] vertices and
/// [`MAX_RIG_TRIANGLES`] triangles, [`crate::Landmarks68::check_geometry`], and lid
/// margin ids, jaw weights, tissue depths, hinge and eye centres that fit the mesh.
pub fn check_input(input: &RigInput) -> Result<(), RigError> {
    let mesh = input.mesh;
    let n = mesh.positions.len();
    if n > MAX_RIG_VERTICES {
        return Err(RigError::Mesh(format!(
            "{n} vertices: more than the limit of {}",
            MAX_RIG_VERTICES
        )));
    }
    if mesh.triangles.len() > MAX_RIG_TRIANGLES {
        return Err(RigError::Mesh(format!(
            "{} triangles: more than the limit of {}",
            mesh.triangles.len(),
            MAX_RIG_TRIANGLES
        )));
    }
    if mesh.triangles.is_empty() {
        return Err(RigError::Mesh("no triangles".into()));
    }
    mesh.validate().map_err(RigError::Mesh)?;
    input
        .landmarks
        .check_geometry(&mesh.positions)
        .map_err(RigError::Landmarks)?;
    if let Some(lids) = input.lids {
        for (e, eye) in lids.iter().enumerate() {
            let side = ["right", "left"][e];
            for (margin, ids) in [("upper", &eye.upper), ("lower", &eye.lower)] {
                if let Some(&v) = ids.iter().find(|&&v| v as usize >= n) {
                    return Err(RigError::Hint(format!(
                        "{side} {margin} lid margin names vertex {v}, but the mesh has {n} vertices"
                    )));
                }
            }
        }
    }
    if let Some(w) = input.jaw_weights
        && let Some(i) = w.iter().position(|w| !w.is_finite())
    {
        return Err(RigError::Hint(format!("jaw weight of vertex {i} is not finite")));
    }
    if let Some(d) = input.tissue_depth_cm
        && let Some(i) = d.iter().position(|d| !d.is_finite())
    {
        return Err(RigError::Hint(format!("tissue depth of vertex {i} is not finite")));
    }
    if let Some(h) = input.jaw_hinge
        && !(h.left.is_finite() && h.right.is_finite())
    {
        return Err(RigError::Hint("the jaw hinge is not finite".into()));
    }
    if let Some(c) = input.eye_centres
        && !c.iter().all(|c| c.is_finite())
    {
        return Err(RigError::Hint("an eye centre is not finite".into()));
    }
    Ok(())
}
