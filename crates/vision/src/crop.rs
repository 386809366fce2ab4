//! The face mesh's upright crop round a face, and its landmarks back in the image.

use crate::{Detection, MESH_SIDE, RawMesh, VisionError};

/// How much larger than the detector's box the face mesh's crop is (MediaPipe's 1.5).
pub const MESH_CROP_SCALE: f32 = 1.5;

/// The square, rotated crop of an image that the face mesh reads: centred on a face, upright
/// (turned so that the eyes are level), in the image's pixels (x right, y down).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaceCrop {
    /// Centre, pixels.
    pub centre: [f32; 2],
    /// Side, pixels.
    pub side: f32,
    /// How far the face is turned clockwise in the image, radians (the crop turns with it).
    pub angle: f32,
}

impl FaceCrop {
    /// The crop round `face` (a [`Detection`] of an image `width` x `height` pixels): its box made
    /// square on its longer side and [`MESH_CROP_SCALE`] times larger, turned by the line from
    /// the subject's right eye to the left.
    pub fn around(face: &Detection, width: u32, height: u32) -> FaceCrop {
        let (w, h) = (width as f32, height as f32);
        let [r, l] = [face.keypoints[0], face.keypoints[1]];
        let angle = ((l[1] - r[1]) * h).atan2((l[0] - r[0]) * w);
        FaceCrop {
            centre: [face.centre[0] * w, face.centre[1] * h],
            side: MESH_CROP_SCALE * (face.size[0] * w).max(face.size[1] * h),
            angle,
        }
    }

    /// The image point of crop coordinates `(u, v)` in [0, 1] (u along the crop's top edge).
    pub fn to_image(&self, u: f32, v: f32) -> [f32; 2] {
        let (sin, cos) = self.angle.sin_cos();
        let (a, b) = ((u - 0.5) * self.side, (v - 0.5) * self.side);
        [self.centre[0] + a * cos - b * sin, self.centre[1] + a * sin + b * cos]
    }

    /// Samples the crop from an RGB image (`width` x `height`, three bytes a pixel, rows top to
    /// bottom) as the face mesh reads it: [`MESH_SIDE`] square, bilinear, scaled to [0, 1];
    /// outside the image it is black.
    pub fn sample(&self, rgb: &[u8], width: u32, height: u32) -> Result<Vec<f32>, VisionError> {
        self.sample_square(rgb, width, height, MESH_SIDE)
    }

    /// Samples the crop at `out` x `out` pixels, RGB scaled to [0, 1], black outside the image.
    /// Each output pixel is the mean of a grid of bilinear taps as fine as the source's pixels
    /// (one tap where the crop is not shrunk), so that shrinking a large frame does not alias.
    pub fn sample_square(&self, rgb: &[u8], width: u32, height: u32, out: usize) -> Result<Vec<f32>, VisionError> {
        let (w, h) = (width as usize, height as usize);
        if rgb.len() != w * h * 3 || w == 0 || h == 0 {
            return Err(VisionError::ImageSize {
                got: rgb.len(),
                width,
                height,
            });
        }
        let finite = self.side.is_finite() && self.angle.is_finite() && self.centre.iter().all(|c| c.is_finite());
        if !(finite && self.side > 0.0) {
            return Err(VisionError::BadCrop { crop: *self });
        }
        let texel = |x: isize, y: isize, c: usize| -> f32 {
            if x < 0 || y < 0 || x as usize >= w || y as usize >= h {
                0.0
            } else {
                f32::from(rgb[(y as usize * w + x as usize) * 3 + c]) / 255.0
            }
        };
        let bilinear = |x: f32, y: f32, acc: &mut [f32; 3]| {
            // Pixel centres sit at half-integers.
            let (fx, fy) = (x - 0.5, y - 0.5);
            let (x0, y0) = (fx.floor(), fy.floor());
            let (tx, ty) = (fx - x0, fy - y0);
            let (x0, y0) = (x0 as isize, y0 as isize);
            for (c, a) in acc.iter_mut().enumerate() {
                let top = texel(x0, y0, c) * (1.0 - tx) + texel(x0 + 1, y0, c) * tx;
                let bottom = texel(x0, y0 + 1, c) * (1.0 - tx) + texel(x0 + 1, y0 + 1, c) * tx;
                *a += top * (1.0 - ty) + bottom * ty;
            }
        };
        let side = out as f32;
        // Source pixels per output pixel, and taps per axis to cover them (at most 16).
        let taps = (self.side / side).ceil().clamp(1.0, 16.0) as usize;
        let norm = 1.0 / (taps * taps) as f32;
        let mut px = Vec::with_capacity(out * out * 3);
        for j in 0..out {
            for i in 0..out {
                let mut acc = [0.0f32; 3];
                for tj in 0..taps {
                    for ti in 0..taps {
                        let u = (i as f32 + (ti as f32 + 0.5) / taps as f32) / side;
                        let v = (j as f32 + (tj as f32 + 0.5) / taps as f32) / side;
                        let [x, y] = self.to_image(u, v);
                        bilinear(x, y, &mut acc);
                    }
                }
                px.extend(acc.map(|a| a * norm));
            }
        }
        Ok(px)
    }

    /// The whole `width` x `height` frame as a square crop (centred, on its longer side, padded
    /// black), as the detector reads a frame that is not square.
    pub fn whole(width: u32, height: u32) -> FaceCrop {
        FaceCrop {
            centre: [width as f32 / 2.0, height as f32 / 2.0],
            side: width.max(height) as f32,
            angle: 0.0,
        }
    }

    /// The crop the face mesh reads next round a face whose landmarks (in image pixels) it found
    /// in the last frame: turned by the line between the outer eye corners (33 to 263), round the
    /// landmarks' box in that turned frame, square on its longer side and [`MESH_CROP_SCALE`]
    /// times larger (MediaPipe's tracking ROI). `None` unless there are [`crate::MESH_POINTS`]
    /// finite points.
    pub fn from_landmarks(points: &[[f32; 3]]) -> Option<FaceCrop> {
        if points.len() != crate::MESH_POINTS || points.iter().any(|p| p.iter().any(|v| !v.is_finite())) {
            return None;
        }
        let (r, l) = (points[33], points[263]);
        let angle = (l[1] - r[1]).atan2(l[0] - r[0]);
        let (sin, cos) = angle.sin_cos();
        // Into the upright frame: turned back by the angle.
        let (mut lo, mut hi) = ([f32::INFINITY; 2], [f32::NEG_INFINITY; 2]);
        for p in points {
            let q = [p[0] * cos + p[1] * sin, -p[0] * sin + p[1] * cos];
            for k in 0..2 {
                lo[k] = lo[k].min(q[k]);
                hi[k] = hi[k].max(q[k]);
            }
        }
        let (a, b) = (0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]));
        let side = MESH_CROP_SCALE * (hi[0] - lo[0]).max(hi[1] - lo[1]);
        (side > 0.0).then_some(FaceCrop {
            centre: [a * cos - b * sin, a * sin + b * cos],
            side,
            angle,
        })
    }
}

impl RawMesh {
    /// The landmarks in the pixels of the image `crop` was taken from (x, y; z scaled as x).
    pub fn in_image(&self, crop: &FaceCrop) -> Vec<[f32; 3]> {
        let side = MESH_SIDE as f32;
        self.points
            .iter()
            .map(|p| {
                let [x, y] = crop.to_image(p[0] / side, p[1] / side);
                [x, y, p[2] / side * crop.side]
            })
            .collect()
    }
}
