//! The mouth interior of the generated head: a cavity behind the lips (a dome and a back wall on
//! the skull, a bowl on the jaw), upper and lower teeth on their arches and a tongue, as separate
//! meshes so the skin's topology and the tension net do not change.
//!
//! Everything is placed from the mouth's landmarks: the dental arch's front sits just behind the
//! lips' inner line, the cavity is an ellipsoid centred behind it with its front cut open, so
//! that through parted lips one sees teeth, tongue and the dark cavity, never the inside of the
//! head. The upper parts are fixed to the skull; the lower ones turn with the jaw hinge.

use std::f32::consts::{PI, TAU};

use glam::{Vec2, Vec3};

use crate::color::srgb_to_linear;
use crate::mesh::Mesh;

/// What carries a part of the head beside the skin.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Carrier {
    /// Fixed to the skull (upper teeth, the cavity's dome and back wall).
    Skull,
    /// Turned with the jaw hinge (lower teeth, the cavity's bowl).
    Jaw,
    /// Carried by the jaw and slid forward by AU 19 (tongue show).
    Tongue,
}

/// One mesh of the mouth interior.
#[derive(Debug, Clone)]
pub struct MouthPart {
    /// Its name in exports (`teeth_upper`, `tongue`, ...).
    pub name: &'static str,
    /// The mesh at rest (cm, head coordinates); teeth and tongue wound outward, the cavity's
    /// walls inward (they are seen from inside) and its back wall towards the lips.
    pub mesh: Mesh,
    /// Linear RGB per vertex.
    pub colors: Vec<[f32; 3]>,
    /// What moves it.
    pub carrier: Carrier,
}

/// The mouth interior: cavity, teeth and tongue.
#[derive(Debug, Clone)]
pub struct MouthInterior {
    /// The parts, skull-fixed ones first: `cavity_upper`, `teeth_upper`, `cavity_lower`,
    /// `teeth_lower`, `tongue`.
    pub parts: Vec<MouthPart>,
    /// How far (cm) and where to the tongue's tip goes at full AU 19, in head coordinates
    /// before the jaw's turn.
    pub tongue_out_cm: Vec3,
}

/// Where the mouth is, from the landmarks: the inner lip line's midpoints (62, 66) and corners
/// (60, 64), in cm.
#[derive(Debug, Clone, Copy)]
pub(crate) struct MouthFrame {
    /// The stomion: between the inner lips' midpoints.
    pub stomion: Vec3,
    /// Half the distance between the inner corners.
    pub half_width: f32,
}

/// A cavity colour (sRGB design value): dark red mucosa.
const CAVITY: [f32; 3] = [0.36, 0.10, 0.10];
/// Teeth: ivory.
const TOOTH: [f32; 3] = [0.93, 0.90, 0.82];
/// Tongue: pink red.
const TONGUE: [f32; 3] = [0.74, 0.36, 0.36];

impl MouthInterior {
    /// Builds the interior for a mouth at `frame`; `detail` (>= 8) sets the cavity's rings.
    pub(crate) fn new(frame: MouthFrame, detail: usize) -> Self {
        let s = frame.stomion;
        let w = frame.half_width.max(1.0);
        // The dental arch: its front 0.9 cm behind the inner lip line, bending back as a parabola;
        // narrower than the mouth (the premolars sit inside the corners, which move in as they pucker).
        let arch_front = s.z - 0.9;
        let arch_half = 0.85 * w;
        let bend = 1.75 / (arch_half * arch_half);
        let arch = |x: f32, z0: f32| Vec2::new(x, z0 - bend * x * x);
        // The cavity: an ellipsoid behind the arch, wider than the mouth, opened at the front.
        let centre = Vec3::new(0.0, s.y, s.z - 3.8);
        let radii = Vec3::new(1.15 * w, 1.6, 3.4);
        let open_z = s.z - 2.4;
        let rings = detail.max(8);

        // The cavity is seen from inside: its walls face inwards, so players that cull back
        // faces (three.js, Blender with backface culling) show them.
        let dome = inward(ellipsoid_band(centre, radii, rings, -0.55, 1.0, open_z));
        let curtain = back_wall(
            Vec3::new(0.0, s.y, centre.z - 0.55 * radii.z),
            1.2 * radii.x,
            (s.y - 3.6, s.y + 0.6),
        );
        let cavity_upper = merge(&[dome, curtain]);
        let cavity_lower = inward(ellipsoid_band(centre, radii * 0.95, rings, -1.0, 0.45, open_z));
        let teeth_upper = teeth(&arch, arch_front, arch_half, (s.y - 0.55, s.y + 0.6), 10, true);
        // The lower arch behind the upper one (the overbite), so the two rows never cross.
        let teeth_lower = teeth(
            &arch,
            arch_front - 0.6,
            0.9 * arch_half,
            (s.y - 1.0, s.y - 0.15),
            10,
            false,
        );
        let tongue = ellipsoid(
            Vec3::new(0.0, s.y - 0.85, arch_front - 3.3),
            Vec3::new(0.78 * w, 0.45, 2.05),
            rings,
        );
        let colour = |mesh: &Mesh, c: [f32; 3]| vec![srgb_to_linear(c); mesh.vertex_count()];
        let part = |name, mesh: Mesh, c, carrier| MouthPart {
            name,
            colors: colour(&mesh, c),
            mesh,
            carrier,
        };
        MouthInterior {
            parts: vec![
                part("cavity_upper", cavity_upper, CAVITY, Carrier::Skull),
                part("teeth_upper", teeth_upper, TOOTH, Carrier::Skull),
                part("cavity_lower", cavity_lower, CAVITY, Carrier::Jaw),
                part("teeth_lower", teeth_lower, TOOTH, Carrier::Jaw),
                part("tongue", tongue, TONGUE, Carrier::Tongue),
            ],
            tongue_out_cm: Vec3::new(0.0, 1.75, 3.0),
        }
    }
}

/// A closed ellipsoid with outward winding.
fn ellipsoid(centre: Vec3, radii: Vec3, rings: usize) -> Mesh {
    let segments = 2 * rings;
    let mut positions = vec![centre + Vec3::Y * radii.y];
    for r in 1..rings {
        let theta = PI * r as f32 / rings as f32;
        for k in 0..segments {
            let phi = TAU * k as f32 / segments as f32;
            let d = Vec3::new(theta.sin() * phi.cos(), theta.cos(), theta.sin() * phi.sin());
            positions.push(centre + d * radii);
        }
    }
    positions.push(centre - Vec3::Y * radii.y);
    let bottom = positions.len() as u32 - 1;
    let ring = |r: usize, k: usize| (1 + r * segments + k % segments) as u32;
    let mut triangles = Vec::new();
    for k in 0..segments {
        triangles.push([0, ring(0, k + 1), ring(0, k)]);
    }
    for r in 0..rings - 2 {
        for k in 0..segments {
            let (a, b, c, d) = (ring(r, k), ring(r, k + 1), ring(r + 1, k + 1), ring(r + 1, k));
            triangles.push([a, b, c]);
            triangles.push([a, c, d]);
        }
    }
    for k in 0..segments {
        triangles.push([ring(rings - 2, k), ring(rings - 2, k + 1), bottom]);
    }
    let mut mesh = Mesh::new(positions, triangles);
    mesh.recompute_normals();
    mesh
}

/// The part of an ellipsoid between heights `lo` and `hi` (in units of the y radius, -1..1),
/// without the triangles in front of `open_z` (the mouth's opening into it).
fn ellipsoid_band(centre: Vec3, radii: Vec3, rings: usize, lo: f32, hi: f32, open_z: f32) -> Mesh {
    let full = ellipsoid(centre, radii, 2 * rings);
    let keep = |p: Vec3| {
        let h = (p.y - centre.y) / radii.y;
        (lo - 1e-4..=hi + 1e-4).contains(&h)
    };
    let triangles: Vec<[u32; 3]> = full
        .triangles
        .iter()
        .copied()
        .filter(|t| {
            let c =
                (full.positions[t[0] as usize] + full.positions[t[1] as usize] + full.positions[t[2] as usize]) / 3.0;
            t.iter().all(|&i| keep(full.positions[i as usize])) && c.z < open_z
        })
        .collect();
    compact(&full.positions, &triangles)
}

/// A flat wall facing +z at `centre.z`, `half_width` across, from `ys.0` to `ys.1` high.
fn back_wall(centre: Vec3, half_width: f32, ys: (f32, f32)) -> Mesh {
    let z = centre.z;
    let positions = vec![
        Vec3::new(-half_width, ys.0, z),
        Vec3::new(half_width, ys.0, z),
        Vec3::new(half_width, ys.1, z),
        Vec3::new(-half_width, ys.1, z),
    ];
    let mut mesh = Mesh::new(positions, vec![[0, 1, 2], [0, 2, 3]]);
    mesh.recompute_normals();
    mesh
}

/// `count` teeth as small boxes along the arch from -`half` to `half` in x, between heights
/// `ys` (low, high); the biting edge is the low one for `upper` teeth, the high one otherwise.
fn teeth(arch: &dyn Fn(f32, f32) -> Vec2, front_z: f32, half: f32, ys: (f32, f32), count: usize, upper: bool) -> Mesh {
    let mut boxes = Vec::with_capacity(count);
    let step = 2.0 * half / count as f32;
    for k in 0..count {
        let x0 = -half + step * (k as f32 + 0.06);
        let x1 = -half + step * (k as f32 + 0.94);
        // Side teeth a little shorter than the front incisors.
        let short = 0.18 * (0.5 * (x0 + x1)).abs() / half;
        let (a, b) = (arch(x0, front_z), arch(x1, front_z));
        let along = (b - a).normalize_or(Vec2::X);
        // Towards the tongue: the arch's inside (the -z side at the front).
        let inward = Vec2::new(-along.y, along.x);
        let inward = if inward.y > 0.0 { -inward } else { inward };
        let depth = 0.55;
        let corners = [a, b, b + inward * depth, a + inward * depth];
        let mut positions = Vec::with_capacity(8);
        for (level, y) in [(0, ys.0), (1, ys.1)] {
            let y = match (upper, level) {
                (true, 0) => y + short,
                (false, 1) => y - short,
                _ => y,
            };
            positions.extend(corners.iter().map(|c| Vec3::new(c.x, y, c.y)));
        }
        boxes.push(cuboid(positions));
    }
    merge(&boxes)
}

/// A box from its 8 corners (bottom 4 then top 4, in order round the box), wound outward.
fn cuboid(positions: Vec<Vec3>) -> Mesh {
    let mut triangles = vec![[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7]];
    for k in 0..4u32 {
        let n = (k + 1) % 4;
        triangles.push([k, n, n + 4]);
        triangles.push([k, n + 4, k + 4]);
    }
    let mut mesh = Mesh::new(positions, triangles);
    if mesh.signed_volume() < 0.0 {
        for t in &mut mesh.triangles {
            t.swap(1, 2);
        }
    }
    mesh.recompute_normals();
    mesh
}

/// `mesh` with its winding (and normals) turned to face the other way.
fn inward(mut mesh: Mesh) -> Mesh {
    for t in &mut mesh.triangles {
        t.swap(1, 2);
    }
    mesh.recompute_normals();
    mesh
}

/// Several meshes as one (vertex ids offset).
fn merge(meshes: &[Mesh]) -> Mesh {
    let mut positions = Vec::new();
    let mut triangles = Vec::new();
    for m in meshes {
        let base = positions.len() as u32;
        positions.extend_from_slice(&m.positions);
        triangles.extend(m.triangles.iter().map(|t| t.map(|i| i + base)));
    }
    let mut mesh = Mesh::new(positions, triangles);
    mesh.recompute_normals();
    mesh
}

/// The vertices `triangles` use, renumbered.
fn compact(positions: &[Vec3], triangles: &[[u32; 3]]) -> Mesh {
    let mut map = vec![u32::MAX; positions.len()];
    let mut out = Vec::new();
    let triangles = triangles
        .iter()
        .map(|t| {
            t.map(|i| {
                if map[i as usize] == u32::MAX {
                    map[i as usize] = out.len() as u32;
                    out.push(positions[i as usize]);
                }
                map[i as usize]
            })
        })
        .collect();
    let mut mesh = Mesh::new(out, triangles);
    mesh.recompute_normals();
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parts_are_valid_meshes_and_teeth_sit_behind_the_lips() {
        let frame = MouthFrame {
            stomion: Vec3::new(0.0, -6.85, 9.7),
            half_width: 2.7,
        };
        let m = MouthInterior::new(frame, 12);
        assert_eq!(m.parts.len(), 5);
        for p in &m.parts {
            p.mesh.validate().unwrap();
            assert_eq!(p.colors.len(), p.mesh.vertex_count(), "{}", p.name);
            assert!(
                p.mesh.positions.iter().all(|q| q.z < frame.stomion.z),
                "{} in front of the lips",
                p.name
            );
        }
        let tongue = &m.parts[4].mesh;
        assert!(tongue.signed_volume() > 0.0, "tongue winds outward");
    }
}
