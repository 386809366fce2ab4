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

/// A 3D similarity: `p -> scale R p + shift`, R a rotation (as the face mesh's x, y, depth
/// landmarks turn with the head).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Similarity3 {
    /// The rotation, row-major.
    pub rotation: [[f32; 3]; 3],
    /// The scale factor.
    pub scale: f32,
    /// The shift.
    pub shift: [f32; 3],
}

impl Similarity3 {
    /// Maps a point.
    pub fn apply(&self, p: [f32; 3]) -> [f32; 3] {
        let r = &self.rotation;
        let q = [0, 1, 2].map(|i| r[i][0] * p[0] + r[i][1] * p[1] + r[i][2] * p[2]);
        [0, 1, 2].map(|i| self.scale * q[i] + self.shift[i])
    }

    /// The least-squares similarity taking `from` onto `to` (Horn's closed form with unit
    /// quaternions), or `None` when the points are fewer than three, not finite or all in one
    /// place.
    pub fn fit(from: &[[f32; 3]], to: &[[f32; 3]]) -> Option<Similarity3> {
        if from.len() != to.len() || from.len() < 3 {
            return None;
        }
        if from.iter().chain(to).any(|p| p.iter().any(|v| !v.is_finite())) {
            return None;
        }
        let n = from.len() as f64;
        let mean = |ps: &[[f32; 3]]| {
            let mut m = [0.0f64; 3];
            for p in ps {
                for k in 0..3 {
                    m[k] += f64::from(p[k]) / n;
                }
            }
            m
        };
        let (mf, mt) = (mean(from), mean(to));
        let mut s = [[0.0f64; 3]; 3];
        let mut norm = 0.0f64;
        for (p, q) in from.iter().zip(to) {
            let a = [0, 1, 2].map(|k| f64::from(p[k]) - mf[k]);
            let b = [0, 1, 2].map(|k| f64::from(q[k]) - mt[k]);
            for i in 0..3 {
                for j in 0..3 {
                    s[i][j] += a[i] * b[j];
                }
            }
            norm += a.iter().map(|v| v * v).sum::<f64>();
        }
        if norm <= 1e-12 {
            return None;
        }
        let [[sxx, sxy, sxz], [syx, syy, syz], [szx, szy, szz]] = s;
        let m = [
            [sxx + syy + szz, syz - szy, szx - sxz, sxy - syx],
            [syz - szy, sxx - syy - szz, sxy + syx, szx + sxz],
            [szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy],
            [sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz],
        ];
        // The eigenvector of the largest eigenvalue, by power iteration on m shifted positive.
        let shift: f64 = m.iter().flatten().map(|v| v.abs()).sum();
        let mut q = [1.0f64, 0.0, 0.0, 0.0];
        for _ in 0..200 {
            let mut next = [0.0f64; 4];
            for i in 0..4 {
                next[i] = (0..4).map(|j| m[i][j] * q[j]).sum::<f64>() + shift * q[i];
            }
            let len = next.iter().map(|v| v * v).sum::<f64>().sqrt();
            if len <= 0.0 {
                return None;
            }
            let next = next.map(|v| v / len);
            let change: f64 = next.iter().zip(&q).map(|(a, b)| (a - b).abs()).sum();
            q = next;
            if change < 1e-12 {
                break;
            }
        }
        let [w, x, y, z] = q;
        let r = [
            [
                w * w + x * x - y * y - z * z,
                2.0 * (x * y - w * z),
                2.0 * (x * z + w * y),
            ],
            [
                2.0 * (x * y + w * z),
                w * w - x * x + y * y - z * z,
                2.0 * (y * z - w * x),
            ],
            [
                2.0 * (x * z - w * y),
                2.0 * (y * z + w * x),
                w * w - x * x - y * y + z * z,
            ],
        ];
        let mut dot = 0.0f64;
        for (p, q) in from.iter().zip(to) {
            let a = [0, 1, 2].map(|k| f64::from(p[k]) - mf[k]);
            let b = [0, 1, 2].map(|k| f64::from(q[k]) - mt[k]);
            for i in 0..3 {
                dot += b[i] * (r[i][0] * a[0] + r[i][1] * a[1] + r[i][2] * a[2]);
            }
        }
        let scale = dot / norm;
        let shift = [0, 1, 2].map(|i| mt[i] - scale * (r[i][0] * mf[0] + r[i][1] * mf[1] + r[i][2] * mf[2]));
        Some(Similarity3 {
            rotation: r.map(|row| row.map(|v| v as f32)),
            scale: scale as f32,
            shift: shift.map(|v| v as f32),
        })
    }

    /// The similarity taking a frame's face-mesh landmarks (x, y, depth) onto the neutral's, on
    /// [`STABLE_POINTS`]: it takes out a turn of the head as well as a shift and a scale.
    pub fn register(frame: &[[f32; 3]], neutral: &[[f32; 3]]) -> Option<Similarity3> {
        if frame.len() != MESH_POINTS || neutral.len() != MESH_POINTS {
            return None;
        }
        Similarity3::fit(&STABLE_POINTS.map(|i| frame[i]), &STABLE_POINTS.map(|i| neutral[i]))
    }
}

#[cfg(test)]
mod tests3 {
    use super::*;

    #[test]
    fn a_known_3d_similarity_is_recovered() {
        let (a, b) = (0.3f32, -0.2f32);
        // A turn about y, then about x.
        let ry = [[a.cos(), 0.0, a.sin()], [0.0, 1.0, 0.0], [-a.sin(), 0.0, a.cos()]];
        let rx = [[1.0, 0.0, 0.0], [0.0, b.cos(), -b.sin()], [0.0, b.sin(), b.cos()]];
        let mut r = [[0.0f32; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                r[i][j] = (0..3).map(|k| rx[i][k] * ry[k][j]).sum();
            }
        }
        let truth = Similarity3 {
            rotation: r,
            scale: 1.4,
            shift: [3.0, -2.0, 5.0],
        };
        let from: Vec<[f32; 3]> = (0..12)
            .map(|k| {
                let t = k as f32;
                [t.sin() * 5.0, t * 0.7 - 3.0, (t * 1.3).cos() * 2.0]
            })
            .collect();
        let to: Vec<[f32; 3]> = from.iter().map(|&p| truth.apply(p)).collect();
        let fit = Similarity3::fit(&from, &to).expect("fits");
        assert!((fit.scale - 1.4).abs() < 1e-4, "scale {}", fit.scale);
        for (p, q) in from.iter().zip(&to) {
            let g = fit.apply(*p);
            for k in 0..3 {
                assert!((g[k] - q[k]).abs() < 1e-3, "{g:?} vs {q:?}");
            }
        }
        assert!(Similarity3::fit(&from[..2], &to[..2]).is_none());
    }
}
