//! The parameter grid of the generated head: columns by angle round the vertical axis,
//! rows as rays from the neck, horizontal slices across the face, and rays over the crown.
//! Knots put grid columns exactly at the eye and mouth corners and rows on the eye and mouth lines.

use std::f32::consts::{FRAC_PI_2, PI};

use glam::Vec3;

use super::base::BaseShape;
use super::layout::Layout;

/// Row density of the chin's underside relative to the neck's (the face band's is 4).
const BOTTOM_DENSITY: f32 = 4.0;

/// How one grid row places its vertices.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Row {
    /// Rays from the axis at the bottom of the face band, tilted down by (1 - t) of the angle
    /// that meets the neck cut: t = 0 is the cut, t = 1 horizontal.
    Bottom(f32),
    /// A horizontal slice at height y: rays from the axis (x = z = 0) outwards.
    Band(f32),
    /// Rays from the axis at the top of the face band, tilted up by this angle (radians).
    Top(f32),
}

/// The grid: column angles, rows, and the columns and rows of the eye and mouth seams.
#[derive(Debug, Clone)]
pub(crate) struct Grid {
    /// Column angles round +y, ascending from -pi; 0 faces +z, positive is +x.
    pub thetas: Vec<f32>,
    /// Per column, the downward tilt of the bottom row's ray that meets the neck cut.
    bottom_phi: Vec<f32>,
    /// Index of the column at angle 0 (the midline, front).
    pub mid: usize,
    /// Rows from the neck cut up; the pole vertex comes after the last.
    pub rows: Vec<Row>,
    /// Row of the eye line (canthi).
    pub eye_row: usize,
    /// Row of the mouth line (stomion).
    pub mouth_row: usize,
    /// Corner columns (lower x, higher x) of the right and left eye.
    pub eye_cols: [(usize, usize); 2],
    /// Corner columns of the mouth.
    pub mouth_cols: (usize, usize),
    band_low: f32,
    band_high: f32,
    /// The step counts, to build other heads with the same topology.
    pub counts: GridCounts,
}

/// Unit direction at angle `theta` round +y, elevated by `phi`.
pub(crate) fn direction(theta: f32, phi: f32) -> Vec3 {
    Vec3::new(phi.cos() * theta.sin(), phi.sin(), phi.cos() * theta.cos())
}

/// The angle in (0, pi/2) at which the horizontal slice at `y` reaches `x` on `base`.
pub(crate) fn solve_theta(base: &BaseShape, y: f32, x: f32) -> f32 {
    let (mut lo, mut hi) = (0.0f32, FRAC_PI_2);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        let p = base.cast(Vec3::new(0.0, y, 0.0), direction(mid, 0.0));
        if p.x < x {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Splits `[knots]` into `total` steps, each interval getting a share by `weight` (at least
/// `min_steps`); returns the sample points, first knot included, last excluded.
/// With `fixed`, the per-interval counts are taken from it instead (same topology).
fn distribute(
    knots: &[f32],
    weight: impl Fn(f32, f32) -> f32,
    total: usize,
    min_steps: usize,
    fixed: Option<&[usize]>,
) -> (Vec<f32>, Vec<usize>, Vec<usize>) {
    let weights: Vec<f32> = knots.windows(2).map(|w| weight(w[0], w[1])).collect();
    let sum: f32 = weights.iter().sum();
    let mut counts: Vec<usize> = weights
        .iter()
        .map(|w| ((w / sum * total as f32).round() as usize).max(min_steps))
        .collect();
    // Keep the total: take surplus from (or give shortfall to) the largest interval.
    let have: usize = counts.iter().sum();
    if let Some(big) = (0..counts.len()).max_by_key(|&i| counts[i]) {
        if have > total {
            counts[big] = counts[big].saturating_sub(have - total).max(min_steps);
        } else {
            counts[big] += total - have;
        }
    }
    if let Some(fixed) = fixed.filter(|f| f.len() == counts.len()) {
        counts = fixed.to_vec();
    }
    let mut points = Vec::new();
    let mut starts = Vec::new();
    for (w, &n) in knots.windows(2).zip(&counts) {
        starts.push(points.len());
        for k in 0..n {
            points.push(w[0] + (w[1] - w[0]) * k as f32 / n as f32);
        }
    }
    starts.push(points.len());
    (points, starts, counts)
}

/// The numbers of grid steps in each interval: equal counts give equal topology.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct GridCounts {
    columns: Vec<usize>,
    bottom: usize,
    band: Vec<usize>,
    top: usize,
}

impl Grid {
    /// Lays out a grid of about `target` vertices on `base`.
    /// With `reference` (the counts of another head's grid), the step counts are copied so
    /// the two heads share one topology.
    pub(crate) fn new(base: &BaseShape, l: &Layout, target: usize, reference: Option<&GridCounts>) -> Self {
        let half = ((target as f32 * 1.25).sqrt() / 2.0).round().max(12.0) as usize;
        let row_count = ((target as f32 / (2 * half) as f32).round() as usize).max(20);

        // Columns: the half 0..pi with knots at the corners, mirrored for symmetry.
        let theta_inner = solve_theta(base, 0.0, l.eye_inner_x);
        let theta_outer = solve_theta(base, 0.0, l.eye_outer_x);
        let theta_mouth = solve_theta(base, l.stomion_y, l.mouth_half);
        let mut knots = vec![0.0, theta_inner, theta_mouth, theta_outer];
        for extra in [1.05, 1.6] {
            if extra > theta_outer + 0.15 {
                knots.push(extra);
            }
        }
        knots.push(PI);
        knots.sort_by(f32::total_cmp);
        let density = |t: f32| 1.0 + 4.0 * (1.0 - ((t - 0.7) / 0.8).clamp(0.0, 1.0));
        let (positive, starts, column_counts) = distribute(
            &knots,
            |a, b| (b - a) * 0.5 * (density(a) + density(b)),
            half,
            2,
            reference.map(|r| &r.columns[..]),
        );
        let knot_col = |theta: f32| {
            let k = knots.iter().position(|&t| t == theta).unwrap_or(0);
            starts[k]
        };
        let (k_inner, k_outer, k_mouth) = (knot_col(theta_inner), knot_col(theta_outer), knot_col(theta_mouth));
        let half = positive.len();
        let mut thetas = Vec::with_capacity(2 * half);
        thetas.push(-PI);
        for k in (1..half).rev() {
            thetas.push(-positive[k]);
        }
        thetas.extend_from_slice(&positive);
        let mid = half;
        let bottom_phi = thetas
            .iter()
            .map(|&t| -(l.band_low - l.neck_cut_y).atan2(base.neck_reach(t)))
            .collect();

        // Rows: bottom rays, the face band with knots at the mouth and eye lines, crown rays.
        let meridian = |rows: &[Row]| -> f32 {
            let mut length = 0.0;
            for theta in [0.0, PI] {
                let mut last: Option<Vec3> = None;
                for &row in rows {
                    let p = Self::place(base, l, row, theta, Self::phi_at(base, l, theta));
                    if let Some(q) = last {
                        length += (p - q).length();
                    }
                    last = Some(p);
                }
            }
            0.5 * length
        };
        // The rays next to the band (the chin's underside, where the mentalis and the opening jaw
        // move the skin) get rows as dense as the band's; the neck below them keeps its spacing.
        let bottom_density = |t: f32| {
            let u = ((t - 0.5) / 0.3).clamp(0.0, 1.0);
            1.0 + (BOTTOM_DENSITY - 1.0) * u * u * (3.0 - 2.0 * u)
        };
        let sample = |f: &dyn Fn(f32) -> Row| (0..=24).map(|k| f(k as f32 / 24.0)).collect::<Vec<_>>();
        // The bottom's length as its rows see it: each stretch weighted by its row density.
        let bottom_len = {
            let rows = sample(&Row::Bottom);
            let mut weighted = 0.0;
            for k in 0..rows.len() - 1 {
                let t = (k as f32 + 0.5) / (rows.len() - 1) as f32;
                weighted += meridian(&rows[k..k + 2]) * bottom_density(t);
            }
            weighted
        };
        let band_len = l.band_high - l.band_low;
        let top_len = meridian(&sample(&|t| Row::Top(t * FRAC_PI_2)));
        let band_density = 4.0;
        let weight = bottom_len + band_density * band_len + top_len;
        let n_bottom = reference.map_or(
            ((row_count as f32 * bottom_len / weight).round() as usize).max(4),
            |r| r.bottom,
        );
        let n_top = reference.map_or(((row_count as f32 * top_len / weight).round() as usize).max(5), |r| {
            r.top
        });
        let n_band = row_count.saturating_sub(n_bottom + n_top).max(10);
        let band_knots = [l.band_low, l.stomion_y, 0.0, l.band_high];
        let (band, band_starts, band_counts) =
            distribute(&band_knots, |a, b| b - a, n_band, 3, reference.map(|r| &r.band[..]));

        // Bottom rows at equal arc length along the mean of the front and back meridians:
        // the ray angle sweeps the underside of the chin quickly, the neck slowly.
        let samples = 256;
        let mut arc = vec![0.0f32; samples + 1];
        for theta in [0.0, PI] {
            let phi = Self::phi_at(base, l, theta);
            let mut last = Self::place(base, l, Row::Bottom(0.0), theta, phi);
            for (k, length) in arc.iter_mut().enumerate().skip(1) {
                let t = k as f32 / samples as f32;
                let p = Self::place(base, l, Row::Bottom(t), theta, phi);
                *length += (p - last).length() * bottom_density(t - 0.5 / samples as f32);
                last = p;
            }
        }
        for k in 1..=samples {
            arc[k] += arc[k - 1];
        }
        let total = arc[samples].max(1e-6);
        let bottom_t = |target: f32| {
            let k = arc.partition_point(|&a| a < target * total).clamp(1, samples);
            let (a0, a1) = (arc[k - 1], arc[k]);
            let f = if a1 > a0 {
                (target * total - a0) / (a1 - a0)
            } else {
                0.0
            };
            (k as f32 - 1.0 + f) / samples as f32
        };
        let mut rows: Vec<Row> = (0..n_bottom)
            .map(|k| Row::Bottom(bottom_t(k as f32 / n_bottom as f32)))
            .collect();
        let mouth_row = rows.len() + band_starts[1];
        let eye_row = rows.len() + band_starts[2];
        rows.extend(band.into_iter().map(Row::Band));
        rows.extend((0..n_top).map(|k| Row::Top(FRAC_PI_2 * k as f32 / n_top as f32)));

        Grid {
            counts: GridCounts {
                columns: column_counts,
                bottom: n_bottom,
                band: band_counts,
                top: n_top,
            },
            eye_cols: [(mid - k_outer, mid - k_inner), (mid + k_inner, mid + k_outer)],
            mouth_cols: (mid - k_mouth, mid + k_mouth),
            thetas,
            bottom_phi,
            mid,
            rows,
            eye_row,
            mouth_row,
            band_low: l.band_low,
            band_high: l.band_high,
        }
    }

    fn phi_at(base: &BaseShape, l: &Layout, theta: f32) -> f32 {
        -(l.band_low - l.neck_cut_y).atan2(base.neck_reach(theta))
    }

    /// The base-surface point of `row` at angle `theta` (bottom rows need `bottom_phi`).
    fn place(base: &BaseShape, l: &Layout, row: Row, theta: f32, bottom_phi: f32) -> Vec3 {
        match row {
            Row::Bottom(t) => base.cast(
                Vec3::new(0.0, l.band_low, 0.0),
                direction(theta, bottom_phi * (1.0 - t)),
            ),
            Row::Band(y) => base.cast(Vec3::new(0.0, y, 0.0), direction(theta, 0.0)),
            Row::Top(phi) => base.cast(Vec3::new(0.0, l.band_high, 0.0), direction(theta, phi)),
        }
    }

    /// Number of columns.
    pub(crate) fn columns(&self) -> usize {
        self.thetas.len()
    }

    /// The base-surface point of grid vertex (column, row), with a band row's height replaced
    /// by `band_y` when given (the lid and lip openings shift rows near their seams).
    pub(crate) fn point(&self, base: &BaseShape, column: usize, row: Row) -> Vec3 {
        let theta = self.thetas[column];
        match row {
            Row::Bottom(t) => base.cast(
                Vec3::new(0.0, self.band_low, 0.0),
                direction(theta, self.bottom_phi[column] * (1.0 - t)),
            ),
            Row::Band(y) => base.cast(Vec3::new(0.0, y, 0.0), direction(theta, 0.0)),
            Row::Top(phi) => base.cast(Vec3::new(0.0, self.band_high, 0.0), direction(theta, phi)),
        }
    }

    /// The pole vertex on top of the head.
    pub(crate) fn pole(&self, base: &BaseShape) -> Vec3 {
        base.cast(Vec3::new(0.0, self.band_high, 0.0), Vec3::Y)
    }
}
