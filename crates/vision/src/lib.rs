//! The camera processor's eyes (issue 12, first part): MediaPipe's face detector and face mesh,
//! run in pure Rust by tract.
//!
//! The models are Google's, Apache-2.0, shipped with this crate (`assets/models/mediapipe/`,
//! fetched from the `mediapipe` 0.10.21 wheel by `tools/fetch_mediapipe_models.py`, hashes
//! pinned). tract-tflite 0.23.9 is used through a patched copy that adds the operators they need
//! (`vendor/tract-tflite/PATCHES.md`); on the same input both models agree with LiteRT within
//! 1.4e-4 (`tests/models.rs`).
//!
//! This layer runs the networks, hands back their raw outputs (per anchor, per landmark), and
//! decodes the detector's: its anchors, each face's box and six keypoints, the boxes of one face
//! merged ([`RawDetections::faces`]; on NASA's astronaut portrait it finds the one face with its
//! eyes, nose and mouth within 8 pixels of where a person marks them), and takes the face mesh's
//! upright crop round a face ([`FaceCrop`]) and its 468 landmarks back into the image (the eye and
//! mouth corners of the same portrait within 5 pixels of hand-marked ones). Tracking from the last
//! frame and the mapping to the 68 iBUG landmarks build on it.
//!
//! ```
//! let models = vision::FaceModels::load()?;
//! // A grey 128 x 128 frame (the detector reads RGB scaled to [-1, 1]).
//! let frame = vec![0.0f32; vision::DETECTOR_SIDE * vision::DETECTOR_SIDE * 3];
//! let raw = models.detect(&frame)?;
//! assert_eq!(raw.scores.len(), vision::ANCHORS);
//! # Ok::<(), vision::VisionError>(())
//! ```

use std::io::Cursor;

use tract_tflite::prelude::*;

/// Side of the detector's square RGB input, pixels.
pub const DETECTOR_SIDE: usize = 128;
/// Side of the face mesh's square RGB input (the face's crop), pixels.
pub const MESH_SIDE: usize = 192;
/// Anchors the detector scores (its short-range SSD grid: 16x16x2 + 8x8x6).
pub const ANCHORS: usize = 896;
/// Landmarks of the face mesh.
pub const MESH_POINTS: usize = 468;

const DETECTOR_MODEL: &[u8] = include_bytes!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../assets/models/mediapipe/face_detection_short_range.tflite"
));
const MESH_MODEL: &[u8] = include_bytes!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../assets/models/mediapipe/face_landmark.tflite"
));

/// What went wrong in the vision layer.
#[derive(Debug, thiserror::Error)]
pub enum VisionError {
    /// A model could not be loaded or run.
    #[error("the {model} model: {reason}")]
    Model {
        /// Which model.
        model: &'static str,
        /// What tract said.
        reason: String,
    },
    /// An input tensor of the wrong size.
    #[error("{what}: {got} values, expected {expected} ({side} x {side} RGB)")]
    InputSize {
        /// Which input.
        what: &'static str,
        /// Values given.
        got: usize,
        /// Values expected.
        expected: usize,
        /// The image side the model reads.
        side: usize,
    },
    /// An input value that is NaN or infinite.
    #[error("{what}: value {index} is {value}, not a finite number")]
    NotFinite {
        /// Which input.
        what: &'static str,
        /// Index of the first bad value.
        index: usize,
        /// The value.
        value: f32,
    },
}

/// The detector's raw output: per anchor, its 16 regressors (box centre offset x, y, width,
/// height, then six keypoints' x, y: right eye, left eye, nose tip, mouth, right and left
/// tragion; pixels of the 128 input, relative to the anchor) and its score logit.
#[derive(Debug, Clone, PartialEq)]
pub struct RawDetections {
    /// The 16 regressors of each of the [`ANCHORS`] anchors.
    pub regressors: Vec<[f32; 16]>,
    /// The score logit of each anchor (a face where its sigmoid is high).
    pub scores: Vec<f32>,
}

/// The face mesh's raw output: the [`MESH_POINTS`] landmarks (x, y in pixels of the 192 crop, z
/// relative depth in the same scale) and the face-presence logit.
#[derive(Debug, Clone, PartialEq)]
pub struct RawMesh {
    /// Landmark positions.
    pub points: Vec<[f32; 3]>,
    /// Face-presence logit.
    pub score: f32,
}

/// A face the detector found, in coordinates of its input image scaled to [0, 1] (x right, y down).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Detection {
    /// Centre of the face's box.
    pub centre: [f32; 2],
    /// Width and height of the box.
    pub size: [f32; 2],
    /// Right eye, left eye, nose tip, mouth centre, right and left tragion (the subject's sides).
    pub keypoints: [[f32; 2]; 6],
    /// The detector's confidence, 0-1.
    pub score: f32,
}

impl Detection {
    fn iou(&self, o: &Detection) -> f32 {
        let lo = |d: &Detection, k: usize| d.centre[k] - 0.5 * d.size[k];
        let hi = |d: &Detection, k: usize| d.centre[k] + 0.5 * d.size[k];
        let overlap = |k: usize| (hi(self, k).min(hi(o, k)) - lo(self, k).max(lo(o, k))).max(0.0);
        let inter = overlap(0) * overlap(1);
        let union = self.size[0] * self.size[1] + o.size[0] * o.size[1] - inter;
        if union > 0.0 { inter / union } else { 0.0 }
    }
}

/// Boxes that overlap the best remaining one by more than this (intersection over union) are the
/// same face: MediaPipe's setting for this detector.
pub const SAME_FACE_IOU: f32 = 0.3;

/// The centres of the detector's [`ANCHORS`] anchors, in [0, 1] of its input, in the order of its
/// outputs: its SSD grid of 16 x 16 cells (stride 8) with 2 anchors each, then 8 x 8 cells
/// (stride 16) with 6 (MediaPipe's `face_detection_short_range` anchor options: strides 8, 16,
/// 16, 16, offset 0.5, fixed anchor size, one aspect ratio plus the interpolated scale).
pub fn anchors() -> Vec<[f32; 2]> {
    let mut out = Vec::with_capacity(ANCHORS);
    for (cells, per_cell) in [(DETECTOR_SIDE / 8, 2), (DETECTOR_SIDE / 16, 6)] {
        for y in 0..cells {
            for x in 0..cells {
                let c = [(x as f32 + 0.5) / cells as f32, (y as f32 + 0.5) / cells as f32];
                out.extend(std::iter::repeat_n(c, per_cell));
            }
        }
    }
    out
}

impl RawDetections {
    /// The faces: every anchor whose score is at least `min_score` (0-1; MediaPipe uses 0.5),
    /// decoded against its anchor, and the boxes of one face merged (weighted by score) into one,
    /// best first.
    pub fn faces(&self, min_score: f32) -> Vec<Detection> {
        let side = DETECTOR_SIDE as f32;
        let mut candidates: Vec<Detection> = anchors()
            .iter()
            .zip(&self.regressors)
            .zip(&self.scores)
            .filter_map(|((a, r), &logit)| {
                let score = 1.0 / (1.0 + (-logit.clamp(-100.0, 100.0)).exp());
                (score >= min_score).then(|| {
                    let mut keypoints = [[0.0; 2]; 6];
                    for (k, p) in keypoints.iter_mut().enumerate() {
                        *p = [r[4 + 2 * k] / side + a[0], r[5 + 2 * k] / side + a[1]];
                    }
                    Detection {
                        centre: [r[0] / side + a[0], r[1] / side + a[1]],
                        size: [r[2] / side, r[3] / side],
                        keypoints,
                        score,
                    }
                })
            })
            .collect();
        candidates.sort_by(|a, b| b.score.total_cmp(&a.score));
        let mut faces = Vec::new();
        while let Some(best) = candidates.first().copied() {
            let (same, rest): (Vec<Detection>, Vec<Detection>) =
                candidates.into_iter().partition(|c| c.iou(&best) > SAME_FACE_IOU);
            candidates = rest;
            let total: f32 = same.iter().map(|d| d.score).sum();
            let mean = |f: &dyn Fn(&Detection) -> f32| same.iter().map(|d| f(d) * d.score).sum::<f32>() / total;
            let mut merged = best;
            for k in 0..2 {
                merged.centre[k] = mean(&|d| d.centre[k]);
                merged.size[k] = mean(&|d| d.size[k]);
                for p in 0..6 {
                    merged.keypoints[p][k] = mean(&|d| d.keypoints[p][k]);
                }
            }
            faces.push(merged);
        }
        faces
    }
}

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
        let (w, h) = (width as usize, height as usize);
        if rgb.len() != w * h * 3 {
            return Err(VisionError::InputSize {
                what: "image to crop",
                got: rgb.len(),
                expected: w * h * 3,
                side: w,
            });
        }
        let texel = |x: isize, y: isize, c: usize| -> f32 {
            if x < 0 || y < 0 || x as usize >= w || y as usize >= h {
                0.0
            } else {
                f32::from(rgb[(y as usize * w + x as usize) * 3 + c]) / 255.0
            }
        };
        let mut out = Vec::with_capacity(MESH_SIDE * MESH_SIDE * 3);
        for j in 0..MESH_SIDE {
            for i in 0..MESH_SIDE {
                let side = MESH_SIDE as f32;
                let [x, y] = self.to_image((i as f32 + 0.5) / side, (j as f32 + 0.5) / side);
                // Pixel centres sit at half-integers.
                let (fx, fy) = (x - 0.5, y - 0.5);
                let (x0, y0) = (fx.floor(), fy.floor());
                let (tx, ty) = (fx - x0, fy - y0);
                let (x0, y0) = (x0 as isize, y0 as isize);
                for c in 0..3 {
                    let top = texel(x0, y0, c) * (1.0 - tx) + texel(x0 + 1, y0, c) * tx;
                    let bottom = texel(x0, y0 + 1, c) * (1.0 - tx) + texel(x0 + 1, y0 + 1, c) * tx;
                    out.push(top * (1.0 - ty) + bottom * ty);
                }
            }
        }
        Ok(out)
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

type Plan = TypedRunnableModel;

/// MediaPipe's face detector and face mesh, loaded and optimised once.
#[derive(Debug, Clone)]
pub struct FaceModels {
    detector: std::sync::Arc<Plan>,
    mesh: std::sync::Arc<Plan>,
}

fn load(model: &'static str, bytes: &[u8]) -> Result<std::sync::Arc<Plan>, VisionError> {
    let err = |e: TractError| VisionError::Model {
        model,
        reason: format!("{e:#}"),
    };
    tract_tflite::tflite()
        .model_for_read(&mut Cursor::new(bytes))
        .and_then(|m| m.into_optimized())
        .and_then(|m| m.into_runnable())
        .map_err(err)
}

/// Runs `plan` on a `side`-square RGB `input` and reads back its two outputs, of `sizes` values.
fn run(
    model: &'static str,
    plan: &std::sync::Arc<Plan>,
    input: &[f32],
    side: usize,
    sizes: [usize; 2],
) -> Result<[Vec<f32>; 2], VisionError> {
    let expected = side * side * 3;
    if input.len() != expected {
        return Err(VisionError::InputSize {
            what: model,
            got: input.len(),
            expected,
            side,
        });
    }
    if let Some((index, &value)) = input.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(VisionError::NotFinite {
            what: model,
            index,
            value,
        });
    }
    let bad = |reason: String| VisionError::Model { model, reason };
    let err = |e: TractError| bad(format!("{e:#}"));
    let tensor = Tensor::from_shape(&[1, side, side, 3], input).map_err(err)?;
    let out = plan.run(tvec!(tensor.into())).map_err(err)?;
    let [first, second] = &out[..] else {
        return Err(bad(format!("{} outputs, expected 2", out.len())));
    };
    let read = |o: &TValue, n: usize| -> Result<Vec<f32>, VisionError> {
        let v: Vec<f32> = o.to_plain_array_view::<f32>().map_err(err)?.iter().copied().collect();
        if v.len() == n {
            Ok(v)
        } else {
            Err(bad(format!("an output of {} values, expected {n}", v.len())))
        }
    };
    Ok([read(first, sizes[0])?, read(second, sizes[1])?])
}

impl FaceModels {
    /// Loads and optimises both bundled models (a few tens of milliseconds).
    pub fn load() -> Result<Self, VisionError> {
        Ok(Self {
            detector: load("face detector", DETECTOR_MODEL)?,
            mesh: load("face mesh", MESH_MODEL)?,
        })
    }

    /// Runs the detector on a [`DETECTOR_SIDE`]-square RGB image, row by row, three values a pixel,
    /// scaled to [-1, 1] as MediaPipe feeds it.
    pub fn detect(&self, rgb: &[f32]) -> Result<RawDetections, VisionError> {
        let [reg, scores] = run(
            "face detector",
            &self.detector,
            rgb,
            DETECTOR_SIDE,
            [ANCHORS * 16, ANCHORS],
        )?;
        let regressors = reg
            .chunks_exact(16)
            .map(|c| {
                let mut r = [0.0; 16];
                r.copy_from_slice(c);
                r
            })
            .collect();
        Ok(RawDetections { regressors, scores })
    }

    /// Runs the face mesh on a [`MESH_SIDE`]-square RGB crop of a face, row by row, three values a
    /// pixel, scaled to [0, 1] as MediaPipe feeds it.
    pub fn mesh(&self, rgb: &[f32]) -> Result<RawMesh, VisionError> {
        let [pts, score] = run("face mesh", &self.mesh, rgb, MESH_SIDE, [MESH_POINTS * 3, 1])?;
        Ok(RawMesh {
            points: pts.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
            score: score[0],
        })
    }
}
