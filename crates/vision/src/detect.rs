//! The detector's anchors and the decoding of its output into faces.

use crate::{ANCHORS, DETECTOR_SIDE, RawDetections};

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
