//! Air in the closed mouth (AU 33 cheek blow, AU 34 cheek puff; ARKit `cheekPuff`), the case
//! Platt & Badler left open: a pressure inside the vestibule pushes each cheek outwards.
//!
//! The net has no air, so the pressure becomes an external force on every cheek skin point over
//! the vestibule: pressure times the point's share of the skin's area, along its outward normal
//! (the point's vector area: a third of each triangle's area vector), both taken at rest. Every
//! stiffness of the rig is per unit area too, so the bulge does not depend on the mesh's
//! resolution. The vestibule's edge (where the mucosa turns onto the gums) is soft: the pressed
//! share falls smoothly to zero at the region's border, and before the lips and the mouth corners,
//! which the same AUs press shut (the facs table gives both orbicularis oris).

use glam::Vec3;

use crate::Mesh;

/// Air pressure on the cheeks at full puff (AU 34E, `cheek_puff` = 1), in the net's force units
/// per cm^2: on the default head (7,000 vertices) it bulges the middle of the cheek by about
/// 0.85 cm (0.6 cm on average over the pressed skin), about as far as a puffed cheek stands out
/// (an estimate, anatomy.md's \[M\]: no source gives it).
pub const CHEEK_PRESSURE: f32 = 12.0;

/// Within this distance of the line of the lips (corner to corner), cm at the reference scale,
/// the air presses nothing: the lips and the modiolus beside each corner are held by the muscles
/// that seal the mouth.
const LIPS_HELD_CM: f32 = 0.6;
/// From this distance of the line of the lips on, the air presses fully.
const LIPS_CLEAR_CM: f32 = 1.6;

/// The cheeks' skin points and their pressed areas: `[right, left]`, each `(skin point, outward
/// vector area in cm^2 times the share the air presses)`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CheekAir {
    /// `[right, left]` cheek: `(point, vector area x share)`.
    pub sides: [Vec<(u32, Vec3)>; 2],
}

impl CheekAir {
    /// The cheeks of `mesh` (at rest, cm) with landmark positions `lm` and head scale `scale`.
    pub fn new(mesh: &Mesh, lm: &[Vec3; 68], scale: f32) -> CheekAir {
        let pos = &mesh.positions;
        let mut area = vec![Vec3::ZERO; pos.len()];
        for &[a, b, c] in &mesh.triangles {
            let (Some(&pa), Some(&pb), Some(&pc)) = (pos.get(a as usize), pos.get(b as usize), pos.get(c as usize))
            else {
                continue;
            };
            // Half the cross product is the triangle's area vector; each corner holds a third.
            let third = (pb - pa).cross(pc - pa) / 6.0;
            for v in [a, b, c] {
                area[v as usize] += third;
            }
        }
        let mouth = (lm[48] + lm[54]) * 0.5;
        // Distance from the line of the closed lips, corner to corner.
        let from_lips = |p: Vec3| {
            let (a, b) = (lm[48], lm[54]);
            let t = ((p - a).dot(b - a) / (b - a).length_squared().max(1.0e-6)).clamp(0.0, 1.0);
            (p - (a + (b - a) * t)).length()
        };
        // The head's centre behind the mouth: skin facing away from it (the inside of the lips, the
        // mouth's own opening) is not over the vestibule.
        let inside = mouth - Vec3::Z * 4.0 * scale;
        let mut sides: [Vec<(u32, Vec3)>; 2] = Default::default();
        for (side, (jaw, corner)) in [(lm[4], lm[48]), (lm[12], lm[54])].into_iter().enumerate() {
            // The vestibule behind the cheek: between the mouth corner and the jaw line, reaching
            // from under the cheekbone to above the mandible's border.
            let centre = (jaw + corner) * 0.5;
            let radius = 0.7 * (jaw - corner).length().max(1.0e-3) + 0.4 * scale;
            for (i, (&p, &a)) in pos.iter().zip(&area).enumerate() {
                let on_side = if side == 0 { p.x < mouth.x } else { p.x > mouth.x };
                if !on_side || a.dot(p - inside) <= 0.0 {
                    continue;
                }
                // Full inside 0.6 of the radius, none at the radius; none on the pressed lips and
                // the modiolus beside each corner, full from LIPS_CLEAR_CM out.
                let share = (1.0 - smooth(((p - centre).length() / radius - 0.6) / 0.4))
                    * smooth((from_lips(p) / scale - LIPS_HELD_CM) / (LIPS_CLEAR_CM - LIPS_HELD_CM));
                if share > 0.0 {
                    sides[side].push((i as u32, a * share));
                }
            }
        }
        CheekAir { sides }
    }

    /// The forces of pressures `[right, left]` (net force units per cm^2): one per cheek point,
    /// zero where its side has none (so a change to them lets go of the other).
    pub fn forces(&self, pressure: [f32; 2]) -> Vec<(u32, Vec3)> {
        self.sides
            .iter()
            .zip(pressure)
            .flat_map(|(points, p)| points.iter().map(move |&(i, a)| (i, a * p)))
            .collect()
    }

    /// Whether the head has any cheek skin for the air to press.
    pub fn is_empty(&self) -> bool {
        self.sides.iter().all(Vec::is_empty)
    }
}

/// 0 at 0, 1 from 1 on, smooth between.
fn smooth(t: f32) -> f32 {
    let t = t.clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pressed_area_of_a_flat_patch_is_its_area_whatever_the_resolution() {
        // A flat square facing +z, 4 cm wide, at two resolutions, with landmarks that put one
        // cheek's centre in its middle: the summed force is the same.
        let patch = |n: usize| {
            let mut positions = Vec::new();
            for iy in 0..=n {
                for ix in 0..=n {
                    positions.push(Vec3::new(
                        -6.0 + 4.0 * ix as f32 / n as f32,
                        -2.0 + 4.0 * iy as f32 / n as f32,
                        0.0,
                    ));
                }
            }
            let mut triangles = Vec::new();
            let at = |ix: usize, iy: usize| (iy * (n + 1) + ix) as u32;
            for iy in 0..n {
                for ix in 0..n {
                    triangles.push([at(ix, iy), at(ix + 1, iy), at(ix + 1, iy + 1)]);
                    triangles.push([at(ix, iy), at(ix + 1, iy + 1), at(ix, iy + 1)]);
                }
            }
            Mesh::new(positions, triangles)
        };
        let mut lm = [Vec3::ZERO; 68];
        lm[48] = Vec3::new(-2.5, 0.0, 0.0);
        lm[54] = Vec3::new(2.5, 0.0, 0.0);
        lm[4] = Vec3::new(-5.5, 0.0, 0.0);
        lm[12] = Vec3::new(5.5, 0.0, 0.0);
        let total = |n: usize| {
            let air = CheekAir::new(&patch(n), &lm, 1.0);
            air.forces([1.0, 0.0]).iter().map(|f| f.1).sum::<Vec3>()
        };
        let (coarse, fine) = (total(20), total(80));
        assert!(coarse.z > 1.0 && coarse.x.abs() < 1.0e-3 * coarse.z, "{coarse}");
        assert!((coarse.z - fine.z).abs() < 0.03 * fine.z, "{coarse} vs {fine}");
    }
}
