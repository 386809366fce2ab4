//! A face followed through the frames of a clip: found by the detector, then followed from the
//! last frame's landmarks, as MediaPipe's face mesh graph does, until it is lost.

use crate::{DETECTOR_SIDE, Detection, FaceCrop, FaceModels, MESH_POINTS, VisionError};

/// A face's 468 landmarks in one frame.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackedFace {
    /// The [`MESH_POINTS`] landmarks in the frame's pixels (x right, y down; z relative depth,
    /// towards the camera negative, in the scale of x).
    pub points: Vec<[f32; 3]>,
    /// The face mesh's confidence that a face fills the crop, 0-1.
    pub presence: f32,
    /// The crop the face mesh read.
    pub crop: FaceCrop,
    /// Whether the detector found the face in this frame (else it was followed from the last).
    pub detected: bool,
}

/// Follows one face through a clip's frames (the best-scored face where the detector has to look).
#[derive(Debug, Clone)]
pub struct Tracker {
    models: FaceModels,
    last: Option<FaceCrop>,
    /// The detector's least score for a face, 0-1 (MediaPipe's 0.5).
    pub min_detection: f32,
    /// The face mesh's least presence to keep following a face, 0-1 (MediaPipe's 0.5).
    pub min_presence: f32,
    /// Further passes of the face mesh per frame, each on the crop round the last pass's
    /// landmarks. The landmarks of a face without texture depend on the crop they are read in;
    /// each pass takes the crop closer to the one its own landmarks frame, and after three the
    /// landmarks of one image move by a tenth of what they do between crops 10 % apart (0.2 % of
    /// the eye width on a render, 1 % on a photograph). A still head in a clip settles over its
    /// frames even with none.
    pub settle: usize,
}

/// Passes of the face mesh on a face the detector has just found.
const SETTLE_AFTER_DETECTION: usize = 4;

fn sigmoid(logit: f32) -> f32 {
    1.0 / (1.0 + (-logit.clamp(-100.0, 100.0)).exp())
}

impl FaceModels {
    /// The faces in an RGB frame of any size (`width` x `height`, three bytes a pixel): the frame
    /// is fitted into the detector's square (padded black on its shorter side), and each face
    /// comes back in [0, 1] coordinates of the frame itself, best first.
    pub fn find_faces(
        &self,
        rgb: &[u8],
        width: u32,
        height: u32,
        min_score: f32,
    ) -> Result<Vec<Detection>, VisionError> {
        let square = FaceCrop::whole(width, height);
        let input: Vec<f32> = square
            .sample_square(rgb, width, height, DETECTOR_SIDE)?
            .iter()
            .map(|v| 2.0 * v - 1.0)
            .collect();
        let (w, h) = (width as f32, height as f32);
        let to_frame = |p: [f32; 2]| {
            let [x, y] = square.to_image(p[0], p[1]);
            [x / w, y / h]
        };
        Ok(self
            .detect(&input)?
            .faces(min_score)
            .into_iter()
            .map(|d| Detection {
                centre: to_frame(d.centre),
                size: [d.size[0] * square.side / w, d.size[1] * square.side / h],
                keypoints: d.keypoints.map(to_frame),
                score: d.score,
            })
            .collect())
    }

    /// The face mesh's landmarks in the crop `crop` of an RGB frame, in the frame's pixels, and
    /// its presence (0-1).
    pub fn landmarks(
        &self,
        rgb: &[u8],
        width: u32,
        height: u32,
        crop: &FaceCrop,
    ) -> Result<(Vec<[f32; 3]>, f32), VisionError> {
        let mesh = self.mesh(&crop.sample(rgb, width, height)?)?;
        Ok((mesh.in_image(crop), sigmoid(mesh.score)))
    }
}

impl Tracker {
    /// A tracker with MediaPipe's thresholds, that has not seen a face yet.
    pub fn new(models: FaceModels) -> Self {
        Self {
            models,
            last: None,
            min_detection: 0.5,
            min_presence: 0.5,
            settle: 2,
        }
    }

    /// Forgets the face: the next frame is searched by the detector (e.g. after a cut).
    pub fn reset(&mut self) {
        self.last = None;
    }

    /// Follows on from `crop` in the next frame (as if the last frame's face had been there).
    pub fn follow_from(&mut self, crop: FaceCrop) {
        self.last = Some(crop);
    }

    /// The models it runs.
    pub fn models(&self) -> &FaceModels {
        &self.models
    }

    /// `passes` more passes of the face mesh, each in the crop round the last one's landmarks
    /// (a pass whose face falls below [`Tracker::min_presence`] ends them).
    fn settled(
        &self,
        rgb: &[u8],
        width: u32,
        height: u32,
        mut found: (Vec<[f32; 3]>, f32, FaceCrop),
        passes: usize,
    ) -> Result<(Vec<[f32; 3]>, f32, FaceCrop), VisionError> {
        for _ in 0..passes {
            let Some(crop) = FaceCrop::from_landmarks(&found.0) else {
                break;
            };
            let (points, presence) = self.models.landmarks(rgb, width, height, &crop)?;
            if presence < self.min_presence {
                break;
            }
            found = (points, presence, crop);
        }
        Ok(found)
    }

    /// The face in the next frame of the clip (RGB, `width` x `height`, three bytes a pixel, rows
    /// top to bottom), or `None` where there is none. A face followed from the last frame whose
    /// presence falls below [`Tracker::min_presence`] is looked for again by the detector in the
    /// same frame.
    pub fn track(&mut self, rgb: &[u8], width: u32, height: u32) -> Result<Option<TrackedFace>, VisionError> {
        if let Some(crop) = self.last.take() {
            let (points, presence) = self.models.landmarks(rgb, width, height, &crop)?;
            if presence >= self.min_presence {
                let (points, presence, crop) =
                    self.settled(rgb, width, height, (points, presence, crop), self.settle)?;
                self.last = FaceCrop::from_landmarks(&points);
                return Ok(Some(TrackedFace {
                    points,
                    presence,
                    crop,
                    detected: false,
                }));
            }
        }
        let faces = self.models.find_faces(rgb, width, height, self.min_detection)?;
        let Some(best) = faces.first() else {
            return Ok(None);
        };
        let crop = FaceCrop::around(best, width, height);
        let (points, presence) = self.models.landmarks(rgb, width, height, &crop)?;
        if presence < self.min_presence {
            return Ok(None);
        }
        // The crop MediaPipe reads from here on: round the landmarks, which frame the face more
        // closely than the detector's box.
        let (points, presence, crop) = self.settled(
            rgb,
            width,
            height,
            (points, presence, crop),
            SETTLE_AFTER_DETECTION.max(self.settle),
        )?;
        debug_assert_eq!(points.len(), MESH_POINTS);
        self.last = FaceCrop::from_landmarks(&points);
        Ok(Some(TrackedFace {
            points,
            presence,
            crop,
            detected: true,
        }))
    }
}
