//! CPU picking: which triangle of a mesh a ray (from [`crate::Camera::ray`]) hits first.
//! For the editor's painting and selection; exact, two-sided, no GPU needed.

use glam::Vec3;

use crate::scene::MeshInput;

/// A half-line in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Where it starts (for camera rays: on the near plane), world cm.
    pub origin: Vec3,
    /// Unit direction.
    pub dir: Vec3,
}

impl Ray {
    /// The point `distance` cm along the ray.
    pub fn at(&self, distance: f32) -> Vec3 {
        self.origin + self.dir * distance
    }
}

/// Where a ray first meets a mesh.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PickHit {
    /// Index into the mesh's `triangles`.
    pub triangle: usize,
    /// Barycentric weights of the triangle's three corners at the hit (sum to 1): the hit point is
    /// `b.x * p0 + b.y * p1 + b.z * p2`.
    pub barycentric: Vec3,
    /// Distance from the ray's origin along its (unit) direction, cm.
    pub distance: f32,
}

/// The nearest triangle of `mesh` that `ray` hits in front of its origin, either side facing.
/// Triangles with out-of-range indices or non-finite corners are skipped, not an error.
///
/// ```
/// use tension_render::{pick_triangle, MeshInput, Ray};
/// use glam::Vec3;
/// let positions = [Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0), Vec3::new(0.0, 1.0, 0.0)];
/// let triangles = [[0, 1, 2]];
/// let mesh = MeshInput::new(&positions, &triangles);
/// let ray = Ray { origin: Vec3::new(0.0, 0.0, 5.0), dir: Vec3::NEG_Z };
/// let hit = pick_triangle(&mesh, &ray).unwrap();
/// assert_eq!(hit.triangle, 0);
/// assert!((hit.distance - 5.0).abs() < 1e-5);
/// ```
pub fn pick_triangle(mesh: &MeshInput<'_>, ray: &Ray) -> Option<PickHit> {
    let mut best: Option<PickHit> = None;
    for (t, tri) in mesh.triangles.iter().enumerate() {
        let corner = |k: usize| mesh.positions.get(tri[k] as usize).copied();
        let (Some(p0), Some(p1), Some(p2)) = (corner(0), corner(1), corner(2)) else {
            continue;
        };
        if let Some((distance, u, v)) = intersect(ray, p0, p1, p2)
            && best.is_none_or(|b| distance < b.distance)
        {
            best = Some(PickHit {
                triangle: t,
                barycentric: Vec3::new(1.0 - u - v, u, v),
                distance,
            });
        }
    }
    best
}

/// Möller-Trumbore: distance and the weights of `p1`, `p2`, or `None` for a miss, a hit behind
/// the origin, a ray in the triangle's plane or a degenerate triangle.
fn intersect(ray: &Ray, p0: Vec3, p1: Vec3, p2: Vec3) -> Option<(f32, f32, f32)> {
    let e1 = p1 - p0;
    let e2 = p2 - p0;
    let pv = ray.dir.cross(e2);
    let det = e1.dot(pv);
    // Relative threshold so tiny (sub-millimetre) triangles are still pickable.
    if det.is_nan() || det.abs() <= f32::EPSILON * e1.length() * e2.length() {
        return None;
    }
    let inv = 1.0 / det;
    let tv = ray.origin - p0;
    let u = tv.dot(pv) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let qv = tv.cross(e1);
    let v = ray.dir.dot(qv) * inv;
    if !(v >= 0.0 && u + v <= 1.0) {
        return None;
    }
    let distance = e2.dot(qv) * inv;
    (distance >= 0.0 && distance.is_finite()).then_some((distance, u, v))
}
