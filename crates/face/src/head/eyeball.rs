//! Eyeballs of the generated head: spheres looking along +z, with iris and pupil caps
//! tagged per vertex so a renderer can colour them.

use std::f32::consts::{PI, TAU};

use glam::Vec3;

use crate::mesh::Mesh;

/// The part of the eyeball a vertex belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum EyeRegion {
    /// The white.
    Sclera,
    /// The coloured ring.
    Iris,
    /// The black centre.
    Pupil,
}

/// One eyeball: a closed sphere mesh looking along +z at rest.
#[derive(Debug, Clone)]
pub struct Eyeball {
    /// The sphere (outward winding).
    pub mesh: Mesh,
    /// Centre of rotation (cm).
    pub centre: Vec3,
    /// Radius (cm).
    pub radius: f32,
    /// Radius of the iris on the sphere (cm, measured across the front).
    pub iris_radius: f32,
    /// Radius of the pupil (cm).
    pub pupil_radius: f32,
    /// Per-vertex part of the eye.
    pub regions: Vec<EyeRegion>,
    /// Per-vertex suggested colour, linear RGB (designed in sRGB, converted).
    pub colors: Vec<[f32; 3]>,
}

impl Eyeball {
    /// A sphere at `centre` of `radius` with `rings` latitude rings (>= 8) from the front pole.
    pub(crate) fn new(centre: Vec3, radius: f32, rings: usize, iris_color: [f32; 3]) -> Self {
        // `iris_color` and the sclera and pupil colours below are sRGB (display) values.
        let rings = rings.max(8);
        let segments = 2 * rings;
        let iris_radius = 0.5 * radius;
        let pupil_radius = 0.18 * radius;
        let iris_angle = (iris_radius / radius).asin();
        let pupil_angle = (pupil_radius / radius).asin();
        // The front cap gets rings of its own so the iris and pupil edges are sharp.
        let mut angles: Vec<f32> = Vec::new();
        let cap = (rings / 3).max(3);
        for k in 1..=cap {
            angles.push(iris_angle * k as f32 / cap as f32);
        }
        for k in 1..rings {
            angles.push(iris_angle + (PI - iris_angle) * k as f32 / rings as f32);
        }
        let mut positions = vec![centre + Vec3::Z * radius];
        for &alpha in &angles {
            for s in 0..segments {
                let beta = TAU * s as f32 / segments as f32;
                let d = Vec3::new(alpha.sin() * beta.cos(), alpha.sin() * beta.sin(), alpha.cos());
                positions.push(centre + d * radius);
            }
        }
        positions.push(centre - Vec3::Z * radius);
        let back = positions.len() as u32 - 1;
        let ring = |r: usize, s: usize| (1 + r * segments + s % segments) as u32;
        let mut triangles = Vec::new();
        for s in 0..segments {
            triangles.push([0, ring(0, s), ring(0, s + 1)]);
        }
        for r in 0..angles.len() - 1 {
            for s in 0..segments {
                let (a, b, c, d) = (ring(r, s), ring(r, s + 1), ring(r + 1, s + 1), ring(r + 1, s));
                triangles.push([a, d, c]);
                triangles.push([a, c, b]);
            }
        }
        let last = angles.len() - 1;
        for s in 0..segments {
            triangles.push([ring(last, s), back, ring(last, s + 1)]);
        }
        let mut regions = Vec::with_capacity(positions.len());
        let mut colors = Vec::with_capacity(positions.len());
        for p in &positions {
            let alpha = ((*p - centre) / radius).z.clamp(-1.0, 1.0).acos();
            let (region, color) = if alpha <= pupil_angle + 1e-4 {
                (EyeRegion::Pupil, [0.02, 0.02, 0.02])
            } else if alpha <= iris_angle + 1e-4 {
                (EyeRegion::Iris, iris_color)
            } else {
                (EyeRegion::Sclera, [0.90, 0.88, 0.85])
            };
            regions.push(region);
            colors.push(crate::color::srgb_to_linear(color));
        }
        Eyeball {
            mesh: Mesh::new(positions, triangles),
            centre,
            radius,
            iris_radius,
            pupil_radius,
            regions,
            colors,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eyeball_is_closed_outward_and_looks_forward() {
        let eye = Eyeball::new(Vec3::new(3.0, 0.0, 7.0), 1.2, 12, [0.3, 0.4, 0.5]);
        eye.mesh.validate().unwrap();
        assert!(eye.mesh.boundary_loops().is_empty());
        let volume = 4.0 / 3.0 * PI * 1.2f32.powi(3);
        assert!((eye.mesh.signed_volume() - volume).abs() < 0.1 * volume);
        assert_eq!(eye.regions[0], EyeRegion::Pupil);
        assert!(eye.regions.contains(&EyeRegion::Iris));
        assert_eq!(*eye.regions.last().unwrap(), EyeRegion::Sclera);
    }
}
