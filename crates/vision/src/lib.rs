//! The camera processor's eyes (issue 12, first part): MediaPipe's face detector and face mesh,
//! run in pure Rust by tract.
//!
//! The models are Google's, Apache-2.0, shipped with this crate (`assets/models/mediapipe/`,
//! fetched from the `mediapipe` 0.10.21 wheel by `tools/fetch_mediapipe_models.py`, hashes
//! pinned). tract-tflite 0.23.9 is used through a patched copy that adds the operators they need
//! (`vendor/tract-tflite/PATCHES.md`); on the same input both models agree with LiteRT within
//! 1.4e-4 (`tests/models.rs`).
//!
//! This layer runs the networks and hands back their raw outputs, per anchor and per landmark.
//! Decoding the detector's anchors, merging boxes, the rotated crop, tracking and the mapping to
//! the 68 iBUG landmarks build on it.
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
