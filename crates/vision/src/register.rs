//! Registration of a frame's landmarks onto the neutral's: the similarity (scale, turn, shift)
//! that best maps the points expressions barely move, so that what is left is the expression.

use crate::MESH_POINTS;

/// Face-mesh landmarks that expressions move least, used to register a frame to the neutral:
/// the nose bridge and dorsum (168, 6, 197, 195, 5), the inner and outer eye corners (133, 362,
/// 33, 263) and the face outline at the temples and beside the eyes (127, 356, 234, 454).
pub const STABLE_POINTS: [usize; 13] = [168, 6, 197, 195, 5, 133, 362, 33, 263, 127, 356, 234, 454];

/// A 2D similarity: `p -> scale R(angle) p + shift`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Similarity {
    /// `scale cos(angle)`.
    pub a: f32,
    /// `scale sin(angle)`.
    pub b: f32,
    /// The shift, pixels.
    pub shift: [f32; 2],
}

impl Similarity {
    /// Maps a point.
    pub fn apply(&self, p: [f32; 2]) -> [f32; 2] {
        [
            self.a * p[0] - self.b * p[1] + self.shift[0],
            self.b * p[0] + self.a * p[1] + self.shift[1],
        ]
    }

    /// The scale factor.
    pub fn scale(&self) -> f32 {
        self.a.hypot(self.b)
    }

    /// The least-squares similarity taking `from` onto `to` (pairs of points; at least two
    /// distinct), or `None` when the points are too few, not finite or all in one place.
    pub fn fit(from: &[[f32; 2]], to: &[[f32; 2]]) -> Option<Similarity> {
        if from.len() != to.len() || from.len() < 2 {
            return None;
        }
        if from.iter().chain(to).any(|p| !(p[0].is_finite() && p[1].is_finite())) {
            return None;
        }
        let n = from.len() as f64;
        let mean = |ps: &[[f32; 2]]| {
            let s = ps
                .iter()
                .fold([0.0f64; 2], |s, p| [s[0] + f64::from(p[0]), s[1] + f64::from(p[1])]);
            [s[0] / n, s[1] / n]
        };
        let (mf, mt) = (mean(from), mean(to));
        let (mut dot, mut cross, mut norm) = (0.0f64, 0.0f64, 0.0f64);
        for (p, q) in from.iter().zip(to) {
            let (x, y) = (f64::from(p[0]) - mf[0], f64::from(p[1]) - mf[1]);
            let (u, v) = (f64::from(q[0]) - mt[0], f64::from(q[1]) - mt[1]);
            dot += x * u + y * v;
            cross += x * v - y * u;
            norm += x * x + y * y;
        }
        if norm <= 1e-12 {
            return None;
        }
        let (a, b) = (dot / norm, cross / norm);
        let shift = [mt[0] - (a * mf[0] - b * mf[1]), mt[1] - (b * mf[0] + a * mf[1])];
        Some(Similarity {
            a: a as f32,
            b: b as f32,
            shift: [shift[0] as f32, shift[1] as f32],
        })
    }

    /// The similarity taking a frame's face-mesh landmarks onto the neutral's, on
    /// [`STABLE_POINTS`]; `None` unless both have [`MESH_POINTS`] finite points.
    pub fn register(frame: &[[f32; 3]], neutral: &[[f32; 3]]) -> Option<Similarity> {
        if frame.len() != MESH_POINTS || neutral.len() != MESH_POINTS {
            return None;
        }
        let pick = |ps: &[[f32; 3]]| STABLE_POINTS.map(|i| [ps[i][0], ps[i][1]]);
        Similarity::fit(&pick(frame), &pick(neutral))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_known_similarity_is_recovered_and_degenerate_points_are_refused() {
        let (scale, angle, shift) = (1.7f32, 0.4f32, [12.0f32, -5.0]);
        let truth = Similarity {
            a: scale * angle.cos(),
            b: scale * angle.sin(),
            shift,
        };
        let from: Vec<[f32; 2]> = (0..9)
            .map(|k| [k as f32 * 3.0 - 7.0, (k * k) as f32 * 0.5 - 4.0])
            .collect();
        let to: Vec<[f32; 2]> = from.iter().map(|&p| truth.apply(p)).collect();
        let fit = Similarity::fit(&from, &to).expect("fits");
        assert!((fit.scale() - scale).abs() < 1e-4, "scale {}", fit.scale());
        assert!((fit.b.atan2(fit.a) - angle).abs() < 1e-4);
        for (p, q) in from.iter().zip(&to) {
            let r = fit.apply(*p);
            assert!((r[0] - q[0]).abs() < 1e-3 && (r[1] - q[1]).abs() < 1e-3);
        }
        assert!(
            Similarity::fit(&[[1.0, 1.0]; 4], &to[..4]).is_none(),
            "all in one place"
        );
        assert!(Similarity::fit(&from[..1], &to[..1]).is_none(), "one point");
        assert!(
            Similarity::fit(&[[f32::NAN, 0.0], [1.0, 1.0]], &to[..2]).is_none(),
            "NaN"
        );
        assert!(
            Similarity::register(&[[0.0; 3]; 10], &[[0.0; 3]; 10]).is_none(),
            "not a face mesh"
        );
    }
}
