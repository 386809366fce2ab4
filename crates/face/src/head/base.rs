//! The smooth base volume of the generated head (cranium, face mass, jaw, chin, neck as
//! blended ellipsoids) and the ray cast that puts grid vertices on its surface.

use glam::{Vec2, Vec3};

use super::layout::Layout;
use super::params::HeadParams;

/// An axis-aligned ellipsoid.
#[derive(Debug, Clone, Copy)]
struct Ellipsoid {
    centre: Vec3,
    radii: Vec3,
}

impl Ellipsoid {
    /// Approximate signed distance (negative inside), good near the surface.
    fn distance(&self, p: Vec3) -> f32 {
        let q = (p - self.centre) / self.radii;
        let k0 = q.length();
        let k1 = (q / self.radii).length();
        if k1 < 1e-9 {
            return -self.radii.min_element();
        }
        k0 * (k0 - 1.0) / k1
    }
}

/// Polynomial smooth minimum (union with a fillet of size `k`).
fn smooth_min(a: f32, b: f32, k: f32) -> f32 {
    let h = (0.5 + 0.5 * (b - a) / k).clamp(0.0, 1.0);
    b + (a - b) * h - k * h * (1.0 - h)
}

/// The base volume: its surface is the head before any feature is sculpted on.
#[derive(Debug, Clone)]
pub(crate) struct BaseShape {
    cranium: Ellipsoid,
    face: Ellipsoid,
    jaw: Ellipsoid,
    chin: Ellipsoid,
    /// Neck: an elliptic cylinder along y, centre (x = 0, z), radii (x, z), closed above `neck_top`.
    neck_centre_z: f32,
    neck_radii: Vec2,
    neck_top: f32,
}

impl BaseShape {
    pub(crate) fn new(p: &HeadParams, l: &Layout) -> Self {
        let cranium_ry = 8.5f32.min(p.crown_height + 1.5 - 0.5);
        let cranium = Ellipsoid {
            centre: Vec3::new(0.0, p.crown_height - cranium_ry, l.glabella_z - p.head_length * 0.5),
            radii: Vec3::new(p.head_width * 0.5, cranium_ry, p.head_length * 0.5),
        };
        let face_top = l.brow_y + 0.4;
        let face_bottom = l.menton_y + 0.3;
        let face_rz = 7.0;
        let face = Ellipsoid {
            centre: Vec3::new(0.0, 0.5 * (face_top + face_bottom), l.glabella_z + 0.2 - face_rz),
            radii: Vec3::new(p.face_width * 0.5, 0.5 * (face_top - face_bottom), face_rz),
        };
        let jaw_rz = 7.6;
        let jaw = Ellipsoid {
            centre: Vec3::new(0.0, l.menton_y + 3.1, l.glabella_z - 0.4 - jaw_rz),
            radii: Vec3::new(p.jaw_width * 0.5, 3.4, jaw_rz),
        };
        // The chin: a broad mass whose front is the chin pad and whose underside runs back
        // level with the jaw's, so no ray from above sees an overhang.
        let chin_rz = 3.0;
        let chin = Ellipsoid {
            centre: Vec3::new(0.0, l.menton_y + 2.0, l.glabella_z - 0.8 + p.chin_projection - chin_rz),
            radii: Vec3::new(p.chin_width * 0.5 + 0.6, 2.2, chin_rz),
        };
        BaseShape {
            cranium,
            face,
            jaw,
            chin,
            neck_centre_z: -1.6,
            neck_radii: Vec2::new(p.neck_radius, p.neck_radius * 1.04),
            neck_top: -1.5,
        }
    }

    /// Horizontal distance from the vertical axis (x = z = 0) to the neck surface in direction
    /// `theta` (0 = +z, positive towards +x).
    pub(crate) fn neck_reach(&self, theta: f32) -> f32 {
        let (s, c) = theta.sin_cos();
        let (a, b) = (self.neck_radii.x, self.neck_radii.y);
        let z0 = self.neck_centre_z;
        let qa = s * s / (a * a) + c * c / (b * b);
        let qb = -2.0 * c * z0 / (b * b);
        let qc = z0 * z0 / (b * b) - 1.0;
        (-qb + (qb * qb - 4.0 * qa * qc).max(0.0).sqrt()) / (2.0 * qa)
    }

    /// Depth of the front of the neck (the throat).
    pub(crate) fn neck_front_z(&self) -> f32 {
        self.neck_centre_z + self.neck_radii.y
    }

    /// Approximate signed distance to the head without the neck: near zero on the skull,
    /// face and jaw, large on the neck.
    pub(crate) fn head_distance(&self, p: Vec3) -> f32 {
        let d = smooth_min(self.cranium.distance(p), self.face.distance(p), 1.6);
        let d = smooth_min(d, self.jaw.distance(p), 1.6);
        smooth_min(d, self.chin.distance(p), 1.0)
    }

    /// Approximate signed distance to the base surface (negative inside).
    pub(crate) fn distance(&self, p: Vec3) -> f32 {
        let q = Vec2::new(p.x, p.z - self.neck_centre_z) / self.neck_radii;
        let k0 = q.length();
        let k1 = (q / self.neck_radii).length().max(1e-9);
        let neck = (k0 * (k0 - 1.0) / k1).max(p.y - self.neck_top);
        let d = smooth_min(self.cranium.distance(p), self.face.distance(p), 1.6);
        let d = smooth_min(d, self.jaw.distance(p), 1.6);
        let d = smooth_min(d, self.chin.distance(p), 1.0);
        smooth_min(d, neck, 2.6)
    }

    /// The outermost surface point along the ray `origin + r * dir` (dir unit), found by
    /// marching in from far outside and bisecting the first sign change.
    pub(crate) fn cast(&self, origin: Vec3, dir: Vec3) -> Vec3 {
        let mut r_out = 40.0f32;
        let mut d = self.distance(origin + dir * r_out);
        let mut r_in = None;
        for _ in 0..200 {
            let step = (d * 0.8).max(0.02);
            let r = r_out - step;
            if r <= 0.0 {
                r_in = Some(0.0);
                break;
            }
            let dn = self.distance(origin + dir * r);
            if dn < 0.0 {
                r_in = Some(r);
                break;
            }
            r_out = r;
            d = dn;
            if d < 1e-4 {
                return origin + dir * r_out;
            }
        }
        let mut r_in = r_in.unwrap_or(0.0);
        for _ in 0..30 {
            let mid = 0.5 * (r_in + r_out);
            if self.distance(origin + dir * mid) < 0.0 {
                r_in = mid;
            } else {
                r_out = mid;
            }
        }
        origin + dir * (0.5 * (r_in + r_out))
    }
}
