//! A bounding sphere (centre and radius, centimetres) that the camera presets frame.
//! Computed from the points of a scene, or given by the caller for a fixed framing across frames.

use glam::Vec3;

/// A sphere enclosing what is to be framed: the camera presets keep it fully in view.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// Centre of the sphere, world coordinates (cm).
    pub center: Vec3,
    /// Radius of the sphere (cm); positive.
    pub radius: f32,
}

impl Bounds {
    /// A sphere with the given centre and radius.
    pub fn new(center: Vec3, radius: f32) -> Self {
        Self { center, radius }
    }

    /// The sphere around the axis-aligned box of `points`: centre at the box's centre, radius half
    /// its diagonal. `None` when there are no finite points.
    ///
    /// ```
    /// use tension_render::Bounds;
    /// use glam::Vec3;
    /// let b = Bounds::from_points([Vec3::new(-1.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0)]).unwrap();
    /// assert_eq!(b.center, Vec3::ZERO);
    /// assert_eq!(b.radius, 1.0);
    /// ```
    pub fn from_points(points: impl IntoIterator<Item = Vec3>) -> Option<Self> {
        let mut min = Vec3::splat(f32::INFINITY);
        let mut max = Vec3::splat(f32::NEG_INFINITY);
        let mut any = false;
        for p in points {
            if p.is_finite() {
                min = min.min(p);
                max = max.max(p);
                any = true;
            }
        }
        any.then(|| {
            let center = (min + max) * 0.5;
            // A single point still gets a usable (non-zero) sphere.
            let radius = ((max - min).length() * 0.5).max(1e-3);
            Self { center, radius }
        })
    }

    /// The smallest sphere of this kind enclosing both.
    pub fn union(self, other: Self) -> Self {
        let d = other.center - self.center;
        let dist = d.length();
        if dist + other.radius <= self.radius {
            return self;
        }
        if dist + self.radius <= other.radius {
            return other;
        }
        let radius = (dist + self.radius + other.radius) * 0.5;
        let center = self.center + d * ((radius - self.radius) / dist);
        Self { center, radius }
    }
}
