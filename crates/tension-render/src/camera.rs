//! The camera: presets that frame a face (front, profile, chin, three-quarter), free rotation,
//! and the exact world-to-pixel mapping the rasteriser uses (for landmarks) and its inverse (for picking).
//!
//! Conventions (world: right-handed, +y up, +z out of the face, +x the subject's left, cm):
//! - [`Camera::front`] looks along -z from +z: the subject's right (x < 0) is on the image's left.
//! - [`Camera::profile`] stands on the subject's right (-x) looking along +x: the nose (+z) points
//!   to the image's right, the back of the head is on the left.
//! - [`Camera::chin`] is in front of and below the face (60 degrees under the horizontal) looking up
//!   at the chin, forehead at the top of the image (the paper's Fig. 4m/4n).
//! - [`Camera::three_quarter`] is turned 45 degrees from the front towards the subject's right
//!   and raised 10 degrees.
//! - Projection: mild perspective (25 degree vertical field of view) by default,
//!   [`Camera::orthographic`] for the same framing without perspective.
//! - Pixels: origin at the image's top-left corner, +x right, +y down; pixel `(i, j)` covers
//!   `[i, i+1) x [j, j+1)`, so its centre is at `(i + 0.5, j + 0.5)`.

use glam::{EulerRot, Mat4, Quat, UVec2, Vec2, Vec3, Vec4, Vec4Swizzles};

use crate::bounds::Bounds;
use crate::error::RenderError;
use crate::pick::Ray;

/// The default vertical field of view of the presets: mild perspective, like a portrait lens.
pub const DEFAULT_FOV_Y_DEG: f32 = 25.0;

/// How much room the presets leave around the framed sphere (1.0 = the sphere touches the edges).
const FRAME_MARGIN: f32 = 1.08;

/// How the camera maps its view volume to the image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// Perspective with this vertical field of view (radians). When the image is taller than
    /// wide, the field of view widens so the horizontal one is at least this.
    Perspective {
        /// Vertical field of view, radians, in (0, pi).
        fov_y: f32,
    },
    /// Parallel projection showing `half_height` cm above and below the target (widened for
    /// images taller than wide, like the perspective case).
    Orthographic {
        /// Half the visible height at any depth, cm.
        half_height: f32,
    },
}

/// A look-at camera with its projection and depth range. Build one with a preset, turn it with
/// [`Camera::rotated`], and hand it to the renderer with each frame.
///
/// ```
/// use tension_render::{Bounds, Camera};
/// use glam::{UVec2, Vec3};
/// let cam = Camera::front(Bounds::new(Vec3::ZERO, 10.0));
/// // The framed centre lands on the image centre.
/// let p = cam.project(Vec3::ZERO, UVec2::new(128, 128)).unwrap();
/// assert!((p - glam::Vec2::splat(64.0)).length() < 1e-3);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Where the camera is, world cm.
    pub eye: Vec3,
    /// The point it looks at (the centre of rotation for [`Camera::rotated`]).
    pub target: Vec3,
    /// Which way is up in the image (need not be perpendicular to the view direction).
    pub up: Vec3,
    /// Perspective or orthographic.
    pub projection: Projection,
    /// Distance from the eye to the near clipping plane, cm (> 0).
    pub near: f32,
    /// Distance from the eye to the far clipping plane, cm (> near).
    pub far: f32,
}

impl Camera {
    /// Looking along -z from +z at the face: the subject's right (x < 0) on the image's left.
    pub fn front(bounds: Bounds) -> Self {
        Self::framing(bounds, Vec3::Z, Vec3::Y)
    }

    /// From the subject's right side (camera on -x looking along +x): the nose (+z) points to the
    /// image's right. Equal to `front(bounds).rotated(0, pi/2, 0)`.
    pub fn profile(bounds: Bounds) -> Self {
        Self::framing(bounds, Vec3::NEG_X, Vec3::Y)
    }

    /// From below and in front (60 degrees under the horizontal) looking up at the chin, as in
    /// the paper's Fig. 4m/4n; the forehead is at the top of the image.
    pub fn chin(bounds: Bounds) -> Self {
        let (s, c) = (-60f32).to_radians().sin_cos();
        Self::framing(bounds, Vec3::new(0.0, s, c), Vec3::Y)
    }

    /// Turned 45 degrees from the front towards the subject's right and raised 10 degrees.
    pub fn three_quarter(bounds: Bounds) -> Self {
        let yaw = 45f32.to_radians();
        let pitch = 10f32.to_radians();
        let dir = Vec3::new(-yaw.sin() * pitch.cos(), pitch.sin(), yaw.cos() * pitch.cos());
        Self::framing(bounds, dir, Vec3::Y)
    }

    /// A perspective camera at `dir` (unit, from the centre) from the sphere's centre, far enough
    /// away that the whole sphere is in view.
    fn framing(bounds: Bounds, dir: Vec3, up: Vec3) -> Self {
        let fov_y = DEFAULT_FOV_Y_DEG.to_radians();
        let r = bounds.radius.abs().max(1e-3) * FRAME_MARGIN;
        let dist = r / (fov_y * 0.5).sin();
        Self {
            eye: bounds.center + dir.normalize() * dist,
            target: bounds.center,
            up,
            projection: Projection::Perspective { fov_y },
            near: (dist - 2.0 * r).max(dist * 0.05),
            far: dist + 2.0 * r,
        }
    }

    /// The same view as if the subject were turned by `rx` about the world x axis, then `ry`
    /// about y, then `rz` about z (radians, right-handed, through [`Camera::target`]); the camera
    /// orbits the other way. Repeated calls compose, each later one turning about the subject's
    /// already-turned axes.
    ///
    /// A positive `ry` turns the nose towards the subject's left (+x), i.e. to the image's right
    /// in the front view; `front(b).rotated(0.0, FRAC_PI_2, 0.0)` is the profile view.
    pub fn rotated(self, rx: f32, ry: f32, rz: f32) -> Self {
        let subject = Quat::from_euler(EulerRot::ZYX, rz, ry, rx);
        let orbit = subject.inverse();
        Self {
            eye: self.target + orbit * (self.eye - self.target),
            up: orbit * self.up,
            ..self
        }
    }

    /// The same framing without perspective: the visible height at the target is kept.
    pub fn orthographic(self) -> Self {
        let half_height = match self.projection {
            Projection::Perspective { fov_y } => self.distance() * (fov_y * 0.5).tan(),
            Projection::Orthographic { .. } => return self,
        };
        Self {
            projection: Projection::Orthographic { half_height },
            ..self
        }
    }

    /// Distance from the eye to the target, cm.
    pub fn distance(&self) -> f32 {
        (self.target - self.eye).length()
    }

    /// Unit vector from the eye towards the target.
    pub fn forward(&self) -> Vec3 {
        (self.target - self.eye).normalize_or_zero()
    }

    /// Unit vector to the image's right, in world space.
    pub fn right(&self) -> Vec3 {
        self.forward().cross(self.up).normalize_or_zero()
    }

    /// Unit vector to the image's top, in world space (perpendicular to [`Camera::forward`]).
    pub fn image_up(&self) -> Vec3 {
        self.right().cross(self.forward())
    }

    /// Checks that the camera can produce a view: finite values, eye away from target, up not
    /// along the view direction, `0 < near < far`, a sensible field of view.
    pub fn validate(&self) -> Result<(), RenderError> {
        let finite = self.eye.is_finite()
            && self.target.is_finite()
            && self.up.is_finite()
            && self.near.is_finite()
            && self.far.is_finite();
        if !finite {
            return Err(RenderError::DegenerateCamera("a value is not finite"));
        }
        if self.distance() <= f32::EPSILON {
            return Err(RenderError::DegenerateCamera("eye and target coincide"));
        }
        if self.forward().cross(self.up.normalize_or_zero()).length() < 1e-4 {
            return Err(RenderError::DegenerateCamera("up is parallel to the view direction"));
        }
        if !(self.near > 0.0 && self.far > self.near) {
            return Err(RenderError::DegenerateCamera("need 0 < near < far"));
        }
        match self.projection {
            Projection::Perspective { fov_y } if !(f32::EPSILON..3.1).contains(&fov_y) => {
                Err(RenderError::DegenerateCamera("field of view must be in (0, pi)"))
            }
            Projection::Orthographic { half_height } if half_height.is_nan() || half_height <= 0.0 => Err(
                RenderError::DegenerateCamera("orthographic half height must be positive"),
            ),
            _ => Ok(()),
        }
    }

    /// World to view (camera at the origin looking along -z, +y up), right-handed.
    pub fn view(&self) -> Mat4 {
        let f = self.forward();
        let s = self.right();
        let u = s.cross(f);
        Mat4::from_cols(
            Vec4::new(s.x, u.x, -f.x, 0.0),
            Vec4::new(s.y, u.y, -f.y, 0.0),
            Vec4::new(s.z, u.z, -f.z, 0.0),
            Vec4::new(-s.dot(self.eye), -u.dot(self.eye), f.dot(self.eye), 1.0),
        )
    }

    /// View to clip space for an image of `aspect` = width / height, depth in [0, 1] (wgpu).
    pub fn proj(&self, aspect: f32) -> Mat4 {
        // Taller-than-wide images widen vertically so the framed sphere stays in view.
        let widen = if aspect < 1.0 { 1.0 / aspect } else { 1.0 };
        match self.projection {
            Projection::Perspective { fov_y } => {
                // Right-handed, view -z in front, depth 0 at near and 1 at far.
                let t = 1.0 / ((fov_y * 0.5).tan() * widen);
                let (n, f) = (self.near, self.far);
                Mat4::from_cols(
                    Vec4::new(t / aspect, 0.0, 0.0, 0.0),
                    Vec4::new(0.0, t, 0.0, 0.0),
                    Vec4::new(0.0, 0.0, f / (n - f), -1.0),
                    Vec4::new(0.0, 0.0, n * f / (n - f), 0.0),
                )
            }
            Projection::Orthographic { half_height } => {
                let h = half_height * widen;
                let w = h * aspect;
                let (n, f) = (self.near, self.far);
                Mat4::from_cols(
                    Vec4::new(1.0 / w, 0.0, 0.0, 0.0),
                    Vec4::new(0.0, 1.0 / h, 0.0, 0.0),
                    Vec4::new(0.0, 0.0, 1.0 / (n - f), 0.0),
                    Vec4::new(0.0, 0.0, n / (n - f), 1.0),
                )
            }
        }
    }

    /// World to clip space for an image of `aspect` = width / height; what the shaders use.
    pub fn view_proj(&self, aspect: f32) -> Mat4 {
        self.proj(aspect) * self.view()
    }

    /// Where `point` lands in an image of `size` pixels: pixel coordinates, origin top-left,
    /// +y down (pixel `(i, j)` has its centre at `(i + 0.5, j + 0.5)`), exactly as the rasteriser
    /// maps it. `None` when the point is behind the camera or outside the near/far range; points
    /// beside the image still get (out-of-image) coordinates.
    pub fn project(&self, point: Vec3, size: UVec2) -> Option<Vec2> {
        let s = size.as_vec2();
        let clip = self.view_proj(s.x / s.y) * point.extend(1.0);
        if clip.w.is_nan() || clip.w <= 0.0 {
            return None;
        }
        let ndc = clip.xyz() / clip.w;
        if !(0.0..=1.0).contains(&ndc.z) {
            return None;
        }
        // The viewport transform of WebGPU: x right, y down, over the whole image.
        Some(Vec2::new((ndc.x + 1.0) * 0.5 * s.x, (1.0 - ndc.y) * 0.5 * s.y))
    }

    /// The ray through pixel coordinates `pixel` (same convention as [`Camera::project`]; use
    /// `(i + 0.5, j + 0.5)` for the centre of pixel `(i, j)`) of an image of `size` pixels:
    /// starting on the near plane, unit direction into the scene.
    pub fn ray(&self, pixel: Vec2, size: UVec2) -> Ray {
        let s = size.as_vec2();
        let inv = self.view_proj(s.x / s.y).inverse();
        let ndc = Vec2::new(pixel.x / s.x * 2.0 - 1.0, 1.0 - pixel.y / s.y * 2.0);
        let near = inv.project_point3(ndc.extend(0.0));
        let far = inv.project_point3(ndc.extend(1.0));
        Ray {
            origin: near,
            dir: (far - near).normalize_or_zero(),
        }
    }
}
