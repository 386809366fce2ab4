//! The camera processor's eyes (issue 12, first part): MediaPipe's face detector and face mesh,
//! run in pure Rust by tract.
//!
//! The models are Google's, Apache-2.0, shipped with this crate (`assets/models/mediapipe/`,
//! fetched from the `mediapipe` 0.10.21 wheel by `tools/fetch_mediapipe_models.py`, hashes
//! pinned). tract-tflite 0.23.9 is used through a patched copy that adds the operators they need
//! (`vendor/tract-tflite/PATCHES.md`); on the same input both models agree with LiteRT within
//! 1.4e-4 (`tests/models.rs`).
//!
//! On top of the networks: the detector's anchors and merged boxes ([`RawDetections::faces`]),
//! the face mesh's upright crop ([`FaceCrop`]), a [`Tracker`] that follows a face from frame to
//! frame, the 68 iBUG landmarks ([`ibug68`]), registration onto the subject's neutral
//! ([`Similarity`]), the regions and features of a frame ([`Neutral`], [`Features`]), and AU
//! inference by analysis by synthesis ([`Synthesizer`], [`Basis`]): the rig drawn at each AU and
//! read by the same face mesh, a frame explained as a sparse non-negative mix of those. The
//! `recognize` binary (feature `cli`) puts it on the command line.
//!
//! ```
//! let models = vision::FaceModels::load()?;
//! // A grey 128 x 128 frame (the detector reads RGB scaled to [-1, 1]).
//! let frame = vec![0.0f32; vision::DETECTOR_SIDE * vision::DETECTOR_SIDE * 3];
//! let raw = models.detect(&frame)?;
//! assert_eq!(raw.scores.len(), vision::ANCHORS);
//! # Ok::<(), vision::VisionError>(())
//! ```

mod crop;
mod detect;
mod error;
mod features;
mod fit;
mod ibug;
mod models;
mod register;
mod synth;
mod track;
mod y4m;

pub use crop::{FaceCrop, MESH_CROP_SCALE};
pub use detect::{Detection, SAME_FACE_IOU, anchors};
pub use error::VisionError;
pub use features::{DEPTH_WEIGHT, FaceRegion, Features, Neutral, PER_POINT};
pub use fit::{HeadFit, fit_head, neutral_landmarks};
pub use ibug::{IBUG68_FROM_MESH, ibug68};
pub use models::{FaceModels, RawDetections, RawMesh};
pub use register::{STABLE_POINTS, Similarity, Similarity3};
pub use synth::{Analysis, Basis, Column, SYNTH_SIDE, SynthError, Synthesizer};
pub use track::{TrackedFace, Tracker};
pub use y4m::{Y4mError, Y4mReader};

/// Side of the detector's square RGB input, pixels.
pub const DETECTOR_SIDE: usize = 128;
/// Side of the face mesh's square RGB input (the face's crop), pixels.
pub const MESH_SIDE: usize = 192;
/// Anchors the detector scores (its short-range SSD grid: 16x16x2 + 8x8x6).
pub const ANCHORS: usize = 896;
/// Landmarks of the face mesh.
pub const MESH_POINTS: usize = 468;
