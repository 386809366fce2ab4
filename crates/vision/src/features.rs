//! What a frame shows against the neutral, region by region: the registered motion of the face
//! mesh's landmarks, in units of the neutral's eye width.

use crate::{MESH_POINTS, Similarity3, ibug68};

/// The predesignated regions of the face, where the camera processor compares a frame with the
/// neutral (Platt & Badler's "predesignated areas").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum FaceRegion {
    /// Above the brows.
    Forehead,
    /// The brows.
    Brows,
    /// Between the brows.
    Glabella,
    /// The eyes' lids and corners.
    Lids,
    /// The nose, bridge to wings.
    Nose,
    /// Below the eyes, beside the nose.
    Cheeks,
    /// Between the nose wings and the lip corners.
    Nasolabial,
    /// Round the lip corners.
    LipCorners,
    /// The lips.
    Lips,
    /// Below the lower lip.
    Chin,
    /// The jaw line and the rest of the lower face.
    Jaw,
}

impl FaceRegion {
    /// Every region, top to bottom.
    pub const ALL: [FaceRegion; 11] = [
        FaceRegion::Forehead,
        FaceRegion::Brows,
        FaceRegion::Glabella,
        FaceRegion::Lids,
        FaceRegion::Nose,
        FaceRegion::Cheeks,
        FaceRegion::Nasolabial,
        FaceRegion::LipCorners,
        FaceRegion::Lips,
        FaceRegion::Chin,
        FaceRegion::Jaw,
    ];

    /// Its name in reports.
    pub fn name(self) -> &'static str {
        match self {
            FaceRegion::Forehead => "forehead",
            FaceRegion::Brows => "brows",
            FaceRegion::Glabella => "glabella",
            FaceRegion::Lids => "lids",
            FaceRegion::Nose => "nose",
            FaceRegion::Cheeks => "cheeks",
            FaceRegion::Nasolabial => "nasolabial",
            FaceRegion::LipCorners => "lip corners",
            FaceRegion::Lips => "lips",
            FaceRegion::Chin => "chin",
            FaceRegion::Jaw => "jaw",
        }
    }
}

/// A subject's neutral face: its landmarks, the face frame they define, and the region of each.
#[derive(Debug, Clone, PartialEq)]
pub struct Neutral {
    points: Vec<[f32; 3]>,
    /// The neutral's eye width (outer corners 33 to 263), pixels: the unit of every feature.
    pub eye_width: f32,
    regions: Vec<FaceRegion>,
}

/// Features per landmark: x, y and depth motion.
pub const PER_POINT: usize = 3;
/// Weight of depth motion beside motion in the image plane (the face mesh's depth is its least
/// certain output).
pub const DEPTH_WEIGHT: f32 = 0.5;

impl Neutral {
    /// The neutral of `points` ([`MESH_POINTS`] face-mesh landmarks in image pixels); `None`
    /// where they are not that many, not finite, or the eyes are in one place.
    pub fn new(points: &[[f32; 3]]) -> Option<Neutral> {
        if points.len() != MESH_POINTS || points.iter().any(|p| p.iter().any(|v| !v.is_finite())) {
            return None;
        }
        let (r, l) = (points[33], points[263]);
        let eye_width = (l[0] - r[0]).hypot(l[1] - r[1]);
        if eye_width <= 1e-3 {
            return None;
        }
        let lm = ibug68(points)?;
        // The face frame: origin between the outer eye corners, x along them, y down, in eye widths.
        let (ux, uy) = ((l[0] - r[0]) / eye_width, (l[1] - r[1]) / eye_width);
        let origin = [0.5 * (l[0] + r[0]), 0.5 * (l[1] + r[1])];
        let frame = |p: [f32; 2]| {
            let (dx, dy) = (p[0] - origin[0], p[1] - origin[1]);
            [(dx * ux + dy * uy) / eye_width, (-dx * uy + dy * ux) / eye_width]
        };
        let f68: Vec<[f32; 2]> = lm.iter().map(|&p| frame(p)).collect();
        let span = |ks: std::ops::RangeInclusive<usize>| {
            let (mut lo, mut hi) = ([f32::INFINITY; 2], [f32::NEG_INFINITY; 2]);
            for k in ks {
                for a in 0..2 {
                    lo[a] = lo[a].min(f68[k][a]);
                    hi[a] = hi[a].max(f68[k][a]);
                }
            }
            (lo, hi)
        };
        let inside = |p: [f32; 2], (lo, hi): ([f32; 2], [f32; 2]), mx: f32, my: f32| {
            p[0] >= lo[0] - mx && p[0] <= hi[0] + mx && p[1] >= lo[1] - my && p[1] <= hi[1] + my
        };
        let (brow_r, brow_l) = (span(17..=21), span(22..=26));
        let (eye_r, eye_l) = (span(36..=41), span(42..=47));
        let lips = span(48..=59);
        let nose = span(27..=35);
        let brow_y = 0.5 * (brow_r.0[1].min(brow_l.0[1]) + brow_r.1[1].max(brow_l.1[1]));
        let nose_base = f68[33][1];
        let wing = 0.5 * (f68[35][0] - f68[31][0]);
        let corners = [f68[48], f68[54]];
        let regions = points
            .iter()
            .map(|p| {
                let q = frame([p[0], p[1]]);
                let near_corner = corners.iter().any(|c| (q[0] - c[0]).hypot(q[1] - c[1]) < 0.12);
                if near_corner {
                    FaceRegion::LipCorners
                } else if inside(q, lips, 0.02, 0.04) {
                    FaceRegion::Lips
                } else if inside(q, eye_r, 0.05, 0.08) || inside(q, eye_l, 0.05, 0.08) {
                    FaceRegion::Lids
                } else if inside(q, brow_r, 0.04, 0.07) || inside(q, brow_l, 0.04, 0.07) {
                    FaceRegion::Brows
                } else if q[1] < brow_y - 0.1 {
                    FaceRegion::Forehead
                } else if q[1] < 0.05 && q[0].abs() < 0.15 {
                    FaceRegion::Glabella
                } else if inside(q, nose, 0.03, 0.0) && q[1] <= nose_base + 0.02 {
                    FaceRegion::Nose
                } else if q[1] > nose_base - 0.05
                    && q[1] < corners[0][1].max(corners[1][1])
                    && q[0].abs() < corners[1][0].abs().max(corners[0][0].abs()) + 0.12
                    && q[0].abs() > wing
                {
                    FaceRegion::Nasolabial
                } else if q[1] <= nose_base + 0.05 && q[1] > 0.0 {
                    FaceRegion::Cheeks
                } else if q[1] > lips.1[1] && q[0].abs() < 0.35 {
                    FaceRegion::Chin
                } else {
                    FaceRegion::Jaw
                }
            })
            .collect();
        Some(Neutral {
            points: points.to_vec(),
            eye_width,
            regions,
        })
    }

    /// The neutral landmarks.
    pub fn points(&self) -> &[[f32; 3]] {
        &self.points
    }

    /// The region of each landmark.
    pub fn regions(&self) -> &[FaceRegion] {
        &self.regions
    }

    /// The landmarks of region `r`.
    pub fn region_points(&self, r: FaceRegion) -> impl Iterator<Item = usize> + '_ {
        self.regions
            .iter()
            .enumerate()
            .filter(move |(_, g)| **g == r)
            .map(|(i, _)| i)
    }

    /// The weight of each landmark's motion in a feature vector: each region's landmarks
    /// together count alike whatever their number (one over the square root of it).
    pub fn weights(&self) -> Vec<f32> {
        let counts = FaceRegion::ALL.map(|r| self.regions.iter().filter(|&&g| g == r).count().max(1));
        self.regions
            .iter()
            .map(|r| {
                let k = FaceRegion::ALL.iter().position(|g| g == r).unwrap_or(0);
                1.0 / (counts[k] as f32).sqrt()
            })
            .collect()
    }

    /// A frame's landmarks against this neutral: registered onto it by [`Similarity3::register`] (in x, y and depth, so a turn of the head is taken out),
    /// then each landmark's motion (x, y, depth) in eye widths. `None` where the frame's
    /// landmarks cannot be registered.
    pub fn features(&self, frame: &[[f32; 3]]) -> Option<Features> {
        let sim = Similarity3::register(frame, &self.points)?;
        let counts = FaceRegion::ALL.map(|r| self.regions.iter().filter(|&&g| g == r).count().max(1));
        let mut motion = Vec::with_capacity(MESH_POINTS);
        let mut region_motion = [0.0f32; 11];
        for (i, (p, n)) in frame.iter().zip(&self.points).enumerate() {
            let q = sim.apply(*p);
            let d = [0, 1, 2].map(|k| (q[k] - n[k]) / self.eye_width);
            let k = FaceRegion::ALL.iter().position(|&g| g == self.regions[i]).unwrap_or(0);
            region_motion[k] += (d[0] * d[0] + d[1] * d[1]) / counts[k] as f32;
            motion.push(d);
        }
        Some(Features {
            motion,
            region_motion: region_motion.map(f32::sqrt),
            registration: sim,
        })
    }

    /// The feature vector of `motion` (one x, y, depth motion per landmark, as
    /// [`Features::motion`]): [`PER_POINT`] values per landmark, weighted by
    /// [`Neutral::weights`], depth at [`DEPTH_WEIGHT`].
    pub fn values(&self, motion: &[[f32; 3]]) -> Vec<f32> {
        let w = self.weights();
        motion
            .iter()
            .zip(&w)
            .flat_map(|(d, &w)| [w * d[0], w * d[1], w * DEPTH_WEIGHT * d[2]])
            .collect()
    }
}

/// A frame against the neutral.
#[derive(Debug, Clone, PartialEq)]
pub struct Features {
    /// Each landmark's registered motion from the neutral (x, y, depth), in the neutral's eye
    /// widths.
    pub motion: Vec<[f32; 3]>,
    /// Root-mean-square motion in the image plane of each of [`FaceRegion::ALL`], eye widths.
    pub region_motion: [f32; 11],
    /// The similarity (a turn of the head, a shift, a scale) that registered the frame onto the
    /// neutral.
    pub registration: Similarity3,
}
