//! The 68 iBUG 300-W / Multi-PIE landmarks as vertex ids of a mesh: the shared vocabulary
//! between meshes, muscle layouts and images. Right and left are the subject's.

use std::ops::Range;

use glam::Vec3;

use crate::error::LandmarkError;

/// The vertex ids of the 68 landmarks, in iBUG order
/// (0-16 jaw line, 17-21 right brow, 22-26 left brow, 27-35 nose, 36-41 right eye,
/// 42-47 left eye, 48-59 outer lips, 60-67 inner lips).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Landmarks68(pub [u32; 68]);

impl Landmarks68 {
    /// Number of landmarks.
    pub const COUNT: usize = 68;
    /// The jaw line, from the subject's right (near the ear) round the chin to the left.
    pub const JAW: Range<usize> = 0..17;
    /// The right brow, outer end (17) to inner end (21).
    pub const RIGHT_BROW: Range<usize> = 17..22;
    /// The left brow, inner end (22) to outer end (26).
    pub const LEFT_BROW: Range<usize> = 22..27;
    /// The nose bridge, nasion (27) down to the tip (30).
    pub const NOSE_BRIDGE: Range<usize> = 27..31;
    /// The nose base, right ala (31) through subnasale (33) to left ala (35).
    pub const NOSE_BASE: Range<usize> = 31..36;
    /// The right eye: outer corner, upper lid (2), inner corner, lower lid (2).
    pub const RIGHT_EYE: Range<usize> = 36..42;
    /// The left eye: inner corner, upper lid (2), outer corner, lower lid (2).
    pub const LEFT_EYE: Range<usize> = 42..48;
    /// The outer lip contour (vermilion border), from the right corner over the upper lip.
    pub const OUTER_LIPS: Range<usize> = 48..60;
    /// The inner lip contour (where the lips meet), from the right inner corner.
    pub const INNER_LIPS: Range<usize> = 60..68;

    /// Right end of the jaw line, near the right ear.
    pub const JAW_RIGHT: usize = 0;
    /// Chin (menton), the lowest point of the jaw line.
    pub const CHIN: usize = 8;
    /// Left end of the jaw line, near the left ear.
    pub const JAW_LEFT: usize = 16;
    /// Nasion: top of the nose bridge between the eyes.
    pub const NASION: usize = 27;
    /// Pronasale: the nose tip.
    pub const NOSE_TIP: usize = 30;
    /// Subnasale: where the columella meets the upper lip.
    pub const SUBNASALE: usize = 33;
    /// Right eye, outer corner (exocanthion).
    pub const RIGHT_EYE_OUTER: usize = 36;
    /// Right eye, inner corner (endocanthion).
    pub const RIGHT_EYE_INNER: usize = 39;
    /// Left eye, inner corner.
    pub const LEFT_EYE_INNER: usize = 42;
    /// Left eye, outer corner.
    pub const LEFT_EYE_OUTER: usize = 45;
    /// Right mouth corner (cheilion).
    pub const MOUTH_RIGHT: usize = 48;
    /// Top of the upper lip in the midline (labrale superius).
    pub const UPPER_LIP_TOP: usize = 51;
    /// Left mouth corner.
    pub const MOUTH_LEFT: usize = 54;
    /// Bottom of the lower lip in the midline (labrale inferius).
    pub const LOWER_LIP_BOTTOM: usize = 57;
    /// Upper inner lip, midline.
    pub const UPPER_LIP_INNER: usize = 62;
    /// Lower inner lip, midline.
    pub const LOWER_LIP_INNER: usize = 66;

    /// Landmarks from a slice of vertex ids; `None` unless it has exactly 68 entries all
    /// below `vertex_count`.
    pub fn from_slice(ids: &[u32], vertex_count: usize) -> Option<Self> {
        let ids: [u32; 68] = ids.try_into().ok()?;
        ids.iter()
            .all(|&id| (id as usize) < vertex_count)
            .then_some(Landmarks68(ids))
    }

    /// The vertex id of landmark `i` (0..68), or `None` past the end.
    pub fn vertex(&self, i: usize) -> Option<u32> {
        self.0.get(i).copied()
    }

    /// The position of landmark `i` on a mesh with these `positions`.
    pub fn position(&self, i: usize, positions: &[Vec3]) -> Option<Vec3> {
        positions.get(self.vertex(i)? as usize).copied()
    }

    /// All 68 positions, or `None` if an id is out of range for `positions`.
    pub fn positions(&self, positions: &[Vec3]) -> Option<[Vec3; 68]> {
        let mut out = [Vec3::ZERO; 68];
        for (slot, &id) in out.iter_mut().zip(&self.0) {
            *slot = *positions.get(id as usize)?;
        }
        Some(out)
    }

    /// Checks that the landmarks can be a face in the project's frame on a mesh with these
    /// `positions`: every id in range, the eye corners, mouth corners, nose tip, nasion and
    /// chin on distinct points, the subject's left (45, 54) at larger x than the right (36, 48),
    /// and the nasion above the chin (+y up). Returns what is wrong, in words.
    pub fn check_geometry(&self, positions: &[Vec3]) -> Result<(), LandmarkError> {
        if let Some((i, &id)) = self
            .0
            .iter()
            .enumerate()
            .find(|(_, id)| **id as usize >= positions.len())
        {
            return Err(LandmarkError::VertexOutOfRange {
                landmark: i,
                vertex: id,
                vertices: positions.len(),
            });
        }
        let p = |i: usize| positions[self.0[i] as usize];
        let key = [
            Self::CHIN,
            Self::NASION,
            Self::NOSE_TIP,
            Self::RIGHT_EYE_OUTER,
            Self::RIGHT_EYE_INNER,
            Self::LEFT_EYE_INNER,
            Self::LEFT_EYE_OUTER,
            Self::MOUTH_RIGHT,
            Self::MOUTH_LEFT,
        ];
        let size = key
            .iter()
            .flat_map(|&a| key.iter().map(move |&b| (p(a) - p(b)).length()))
            .fold(0.0f32, f32::max);
        if !(size.is_finite() && size > 0.0) {
            return Err(LandmarkError::Collapsed);
        }
        for (k, &a) in key.iter().enumerate() {
            for &b in &key[k + 1..] {
                if (p(a) - p(b)).length() <= 1e-4 * size {
                    return Err(LandmarkError::SamePoint {
                        a,
                        b,
                        vertex_a: self.0[a],
                        vertex_b: self.0[b],
                    });
                }
            }
        }
        for (left, right, what) in [
            (Self::LEFT_EYE_OUTER, Self::RIGHT_EYE_OUTER, "outer eye corner"),
            (Self::MOUTH_LEFT, Self::MOUTH_RIGHT, "mouth corner"),
        ] {
            if p(left).x <= p(right).x {
                return Err(LandmarkError::Swapped {
                    what,
                    left,
                    right,
                    left_x: p(left).x,
                    right_x: p(right).x,
                });
            }
        }
        if p(Self::NASION).y <= p(Self::CHIN).y {
            return Err(LandmarkError::UpsideDown {
                nasion_y: p(Self::NASION).y,
                chin_y: p(Self::CHIN).y,
            });
        }
        Ok(())
    }

    /// The landmark that mirrors `i` across the midline (e.g. 36 <-> 45, 48 <-> 54);
    /// midline landmarks (8, 27-30, 33, 51, 57, 62, 66) map to themselves.
    pub fn mirror(i: usize) -> usize {
        match i {
            0..=16 => 16 - i,
            17..=26 => 43 - i,
            27..=30 => i,
            31..=35 => 66 - i,
            36..=39 => 81 - i,
            40 | 41 => 87 - i,
            42..=45 => 81 - i,
            46 | 47 => 87 - i,
            48..=54 => 102 - i,
            55..=59 => 114 - i,
            60..=64 => 124 - i,
            65..=67 => 132 - i,
            _ => i,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mirror_is_an_involution_that_swaps_sides() {
        for i in 0..68 {
            assert_eq!(Landmarks68::mirror(Landmarks68::mirror(i)), i, "landmark {i}");
        }
        assert_eq!(Landmarks68::mirror(36), 45);
        assert_eq!(Landmarks68::mirror(39), 42);
        assert_eq!(Landmarks68::mirror(41), 46);
        assert_eq!(Landmarks68::mirror(40), 47);
        assert_eq!(Landmarks68::mirror(48), 54);
        assert_eq!(Landmarks68::mirror(59), 55);
        assert_eq!(Landmarks68::mirror(60), 64);
        assert_eq!(Landmarks68::mirror(67), 65);
        assert_eq!(Landmarks68::mirror(17), 26);
        assert_eq!(Landmarks68::mirror(31), 35);
        assert_eq!(Landmarks68::mirror(30), 30);
    }

    #[test]
    fn from_slice_checks_count_and_range() {
        let ids: Vec<u32> = (0..68).collect();
        assert!(Landmarks68::from_slice(&ids, 68).is_some());
        assert!(Landmarks68::from_slice(&ids, 67).is_none());
        assert!(Landmarks68::from_slice(&ids[..67], 100).is_none());
    }
}
