//! The two networks, loaded once and run by tract.

use std::io::Cursor;

use tract_tflite::prelude::*;

use crate::{ANCHORS, DETECTOR_SIDE, MESH_POINTS, MESH_SIDE, VisionError};

const DETECTOR_MODEL: &[u8] = include_bytes!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../assets/models/mediapipe/face_detection_short_range.tflite"
));
const MESH_MODEL: &[u8] = include_bytes!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../assets/models/mediapipe/face_landmark.tflite"
));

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
