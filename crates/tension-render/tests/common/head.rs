//! A synthetic head for tests and the example: a UV sphere (radius 10 cm, centred at the origin)
//! with a nose bump on +z, two dark eye patches, red lips, and a blue-tinted underside.

#![allow(dead_code)]

use glam::Vec3;

/// The head's radius, cm.
pub(crate) const RADIUS: f32 = 10.0;
/// How far the nose stands out of the sphere, cm.
pub(crate) const NOSE_HEIGHT: f32 = 2.5;

/// A generated head mesh with the points tests look at.
pub(crate) struct Head {
    pub positions: Vec<Vec3>,
    pub colors: Vec<[f32; 3]>,
    pub triangles: Vec<[u32; 3]>,
    /// The nose tip, on the +z side.
    pub nose_tip: Vec3,
    /// The centres of the subject's right (x < 0) and left eye patches, on the surface.
    pub eyes: [Vec3; 2],
}

pub(crate) const SKIN: [f32; 3] = [0.86, 0.67, 0.56];
pub(crate) const EYE: [f32; 3] = [0.07, 0.05, 0.05];
pub(crate) const LIPS: [f32; 3] = [0.72, 0.25, 0.27];
pub(crate) const UNDERSIDE: [f32; 3] = [0.20, 0.35, 0.85];

fn nose_dir() -> Vec3 {
    Vec3::new(0.0, -0.05, 1.0).normalize()
}

fn eye_dirs() -> [Vec3; 2] {
    [
        Vec3::new(-0.36, 0.28, 0.89).normalize(),
        Vec3::new(0.36, 0.28, 0.89).normalize(),
    ]
}

/// The head with `rings` latitude bands and `segments` longitude slices.
pub(crate) fn head(rings: u32, segments: u32) -> Head {
    let mut positions = Vec::new();
    let mut colors = Vec::new();
    for i in 0..=rings {
        let theta = std::f32::consts::PI * i as f32 / rings as f32;
        for j in 0..segments {
            let phi = std::f32::consts::TAU * j as f32 / segments as f32;
            let dir = Vec3::new(theta.sin() * phi.sin(), theta.cos(), theta.sin() * phi.cos());
            let bump = (-(dir.angle_between(nose_dir()) / 0.16).powi(2)).exp();
            positions.push(dir * (RADIUS + NOSE_HEIGHT * bump));
            let color = if eye_dirs().iter().any(|e| dir.angle_between(*e) < 0.13) {
                EYE
            } else if (dir.y + 0.42).abs() < 0.06 && dir.z > 0.8 {
                LIPS
            } else if dir.y < -0.75 {
                UNDERSIDE
            } else {
                SKIN
            };
            // Designed as displayed (sRGB); meshes take linear colours.
            colors.push(color.map(tension_render::srgb_to_linear));
        }
    }
    let mut triangles = Vec::new();
    let idx = |i: u32, j: u32| i * segments + j % segments;
    for i in 0..rings {
        for j in 0..segments {
            let (a, b, c, d) = (idx(i, j), idx(i + 1, j), idx(i, j + 1), idx(i + 1, j + 1));
            // Counter-clockwise seen from outside.
            triangles.push([a, b, c]);
            triangles.push([c, b, d]);
        }
    }
    Head {
        positions,
        colors,
        triangles,
        nose_tip: nose_dir() * (RADIUS + NOSE_HEIGHT),
        eyes: eye_dirs().map(|e| e * RADIUS),
    }
}
