//! Building the generated head: the grid on the base volume, the lid and lip seams opened,
//! the features sculpted on, then landmarks, regions, colours and rig hints by construction.

use std::f32::consts::PI;

use glam::{Vec2, Vec3};

use super::base::BaseShape;
use super::eyeball::Eyeball;
use super::grid::{Grid, Row, direction, solve_theta};
use super::layout::Layout;
use super::mouth::{MouthFrame, MouthInterior};
use super::params::HeadParams;
use super::region::Region;
use super::sculpt::{Sample, Sculpt, smoothstep};
use super::tissue::tissue_depths;
use super::{EyeLids, GeneratedHead, JawHinge, LipContours};
use crate::error::HeadError;
use crate::landmarks::Landmarks68;
use crate::mesh::Mesh;

/// The smallest supported resolution (target skin vertex count).
pub const MIN_RESOLUTION: usize = 1_000;
/// The largest supported resolution.
pub const MAX_RESOLUTION: usize = 2_000_000;

/// Builds the default head for `params` with about `resolution` skin vertices.
///
/// The skin is a grid of about `sqrt(1.25 * resolution)` columns round the head by
/// `resolution / columns` rows from the neck cut to the crown, plus the duplicated vertices
/// of the lid and lip seams and one pole vertex: the vertex count is within a few percent of
/// `resolution` (e.g. 2,000 gives ~2,000; 100,000 gives ~100,000; 1,000,000 gives ~1,000,000).
/// `resolution` must be in [`MIN_RESOLUTION`]..=[`MAX_RESOLUTION`].
///
/// ```
/// let head = face::generate_head(&face::HeadParams::default(), 2_000)?;
/// assert_eq!(head.mesh.vertex_count(), head.regions.len());
/// # Ok::<(), face::HeadError>(())
/// ```
pub fn generate_head(params: &HeadParams, resolution: usize) -> Result<GeneratedHead, HeadError> {
    params.validate()?;
    if !(MIN_RESOLUTION..=MAX_RESOLUTION).contains(&resolution) {
        return Err(HeadError::Resolution {
            requested: resolution,
            min: MIN_RESOLUTION,
            max: MAX_RESOLUTION,
        });
    }
    let layout = Layout::new(params);
    let base = BaseShape::new(params, &layout);
    // The step counts come from the average head, so every identity shares one topology.
    let reference = HeadParams::default();
    let reference_layout = Layout::new(&reference);
    let reference_base = BaseShape::new(&reference, &reference_layout);
    let counts = Grid::new(&reference_base, &reference_layout, resolution, None).counts;
    let grid = Grid::new(&base, &layout, resolution, Some(&counts));
    let mut sculpt = Sculpt::new(params, &layout);
    let theta = solve_theta(&base, layout.eye_centre_y, layout.eye_centre_x);
    let eye_base = base.cast(Vec3::new(0.0, layout.eye_centre_y, 0.0), direction(theta, 0.0));
    sculpt.set_eye_depth(eye_base.z + sculpt.sample(eye_base.x, eye_base.y).dz_features);
    Ok(Builder::new(params, layout, base, grid, sculpt).build(resolution))
}

/// A predicate over vertex ids.
type Filter<'a> = &'a dyn Fn(usize) -> bool;

/// One of the three openings: the grid row it sits on and its corner columns.
#[derive(Debug, Clone, Copy)]
struct Seam {
    row: usize,
    corners: (usize, usize),
    line_y: f32,
    reach: f32,
    kind: SeamKind,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum SeamKind {
    Eye,
    Mouth,
}

impl Seam {
    fn interior(&self, column: usize) -> bool {
        column > self.corners.0 && column < self.corners.1
    }
}

/// What the builder remembers about each skin vertex.
#[derive(Debug, Clone, Copy)]
struct VertexInfo {
    column: usize,
    /// 1 above the nearest seam line (or the upper copy on it), -1 below.
    side: f32,
    sample: Sample,
    front: f32,
    /// Ear mask, 0..1.
    ear: f32,
}

struct Builder {
    p: HeadParams,
    l: Layout,
    base: BaseShape,
    grid: Grid,
    sculpt: Sculpt,
    seams: [Seam; 3],
}

impl Builder {
    fn new(p: &HeadParams, l: Layout, base: BaseShape, grid: Grid, sculpt: Sculpt) -> Self {
        let eye_reach = (2.6 * (0.5 * p.fissure_height + l.eye_centre_y)).max(1.6);
        let seams = [
            Seam {
                row: grid.eye_row,
                corners: grid.eye_cols[0],
                line_y: 0.0,
                reach: eye_reach,
                kind: SeamKind::Eye,
            },
            Seam {
                row: grid.eye_row,
                corners: grid.eye_cols[1],
                line_y: 0.0,
                reach: eye_reach,
                kind: SeamKind::Eye,
            },
            Seam {
                row: grid.mouth_row,
                corners: grid.mouth_cols,
                line_y: l.stomion_y,
                reach: 0.9,
                kind: SeamKind::Mouth,
            },
        ];
        Builder {
            p: *p,
            l,
            base,
            grid,
            sculpt,
            seams,
        }
    }

    /// How far a seam's margin moves away from its line at `x` on `side` (cm).
    fn opening(&self, seam: &Seam, x: f32, side: f32) -> f32 {
        match seam.kind {
            SeamKind::Eye => {
                let t = (x.abs() - self.l.eye_inner_x) / (self.l.eye_outer_x - self.l.eye_inner_x);
                if t <= 0.0 || t >= 1.0 {
                    return 0.0;
                }
                let half = 0.5 * self.p.fissure_height;
                if side > 0.0 {
                    (half + self.l.eye_centre_y) * (PI * t.powf(0.85)).sin()
                } else {
                    (half - self.l.eye_centre_y) * (PI * t.powf(1.2)).sin()
                }
            }
            SeamKind::Mouth => 0.5 * self.p.mouth_gap * self.sculpt.lip_span(x),
        }
    }

    /// Places grid vertex (column, row); `side` picks the copy on a seam row.
    fn place(&self, column: usize, row: usize, side: f32) -> (Vec3, VertexInfo) {
        let kind = self.grid.rows[row];
        let mut base = self.grid.point(&self.base, column, kind);
        let mut vertex_side = if base.y >= self.l.stomion_y * 0.5 { 1.0 } else { -1.0 };
        if let Row::Band(y) = kind {
            for seam in &self.seams {
                let d = y - seam.line_y;
                if seam.interior(column) && d.abs() < seam.reach {
                    let s = if row == seam.row { side } else { d.signum() };
                    let fall = (1.0 - d.abs() / seam.reach).powi(2);
                    let shift = s * self.opening(seam, base.x, s) * fall;
                    if shift != 0.0 {
                        base = self.grid.point(&self.base, column, Row::Band(y + shift));
                    }
                }
                if seam.kind == SeamKind::Eye && (d.abs() < seam.reach || row == seam.row) {
                    vertex_side = if row == seam.row { side } else { d.signum() };
                }
                if seam.kind == SeamKind::Mouth && (d.abs() < 1.5 || row == seam.row) {
                    vertex_side = if row == seam.row { side } else { d.signum() };
                }
            }
        }
        let theta = self.grid.thetas[column];
        let front = smoothstep(0.0, 0.4, theta.cos());
        let sample = self.sculpt.sample(base.x, base.y);
        let w = sample.lid_weight;
        let dz = (1.0 - w) * sample.dz_features + w * (sample.lid_z - base.z);
        let mut position = base + Vec3::Z * (front * dz);
        let side = smoothstep(0.55, 0.85, theta.sin().abs());
        let (ear, ear_mask) = self.sculpt.ear(base.z, base.y);
        if side > 0.0 && ear_mask > 0.0 {
            // Straight out along x: a radial push would shear the flap's edge over its neighbours.
            position.x += base.x.signum() * ear * side;
        }
        (
            position,
            VertexInfo {
                column,
                side: vertex_side,
                sample,
                front,
                ear: ear_mask * side,
            },
        )
    }

    fn build(self, resolution: usize) -> GeneratedHead {
        let columns = self.grid.columns();
        let rows = self.grid.rows.len();
        let mut positions = Vec::with_capacity(columns * rows + 64);
        let mut info = Vec::with_capacity(columns * rows + 64);
        for row in 0..rows {
            for column in 0..columns {
                let (p, i) = self.place(column, row, 1.0);
                positions.push(p);
                info.push(i);
            }
        }
        // The lower copies of the seam rows: [seam][column - first interior].
        let mut lower: [Vec<u32>; 3] = Default::default();
        for (s, seam) in self.seams.iter().enumerate() {
            for column in seam.corners.0 + 1..seam.corners.1 {
                let (p, i) = self.place(column, seam.row, -1.0);
                lower[s].push(positions.len() as u32);
                positions.push(p);
                info.push(i);
            }
        }
        let pole = positions.len() as u32;
        let top = self.grid.pole(&self.base);
        positions.push(top);
        info.push(VertexInfo {
            column: self.grid.mid,
            side: 1.0,
            sample: Sample::default(),
            front: 0.0,
            ear: 0.0,
        });

        let grid_id = |column: usize, row: usize| (row * columns + column) as u32;
        let below_id = |column: usize, row: usize| {
            for (s, seam) in self.seams.iter().enumerate() {
                if row == seam.row && seam.interior(column) {
                    return lower[s][column - seam.corners.0 - 1];
                }
            }
            grid_id(column, row)
        };
        let mut triangles = Vec::with_capacity(2 * columns * rows);
        for row in 0..rows - 1 {
            for column in 0..columns {
                let next = (column + 1) % columns;
                let a = grid_id(column, row);
                let b = grid_id(next, row);
                let c = below_id(next, row + 1);
                let d = below_id(column, row + 1);
                if column >= self.grid.mid {
                    triangles.push([a, b, c]);
                    triangles.push([a, c, d]);
                } else {
                    triangles.push([a, b, d]);
                    triangles.push([b, c, d]);
                }
            }
        }
        for column in 0..columns {
            let next = (column + 1) % columns;
            triangles.push([grid_id(column, rows - 1), grid_id(next, rows - 1), pole]);
        }
        let mesh = Mesh::new(positions, triangles);

        // Lid and lip loops, from the seams.
        let seam_loops = |s: usize| {
            let seam = &self.seams[s];
            let (c0, c1) = seam.corners;
            let upper: Vec<u32> = (c0..=c1).map(|c| grid_id(c, seam.row)).collect();
            let mut low = vec![grid_id(c0, seam.row)];
            low.extend_from_slice(&lower[s]);
            low.push(grid_id(c1, seam.row));
            (upper, low)
        };
        let (ru, rl) = seam_loops(0);
        let (lu, ll) = seam_loops(1);
        let lids = [EyeLids { upper: ru, lower: rl }, EyeLids { upper: lu, lower: ll }];
        let (mouth_upper, mouth_lower) = seam_loops(2);
        let mut inner = mouth_upper.clone();
        inner.extend(mouth_lower[1..mouth_lower.len() - 1].iter().rev());

        let landmarks = self.landmarks(&mesh, &info, &lids, &mouth_upper, &mouth_lower);
        let lm = landmarks.positions(&mesh.positions).unwrap_or([Vec3::ZERO; 68]);
        let outer = self.vermilion_loop(&mesh, &info, &mouth_upper);
        let jaw_hinge = JawHinge {
            right: lm[0] + Vec3::new(1.75, 0.0, -1.0),
            left: lm[16] + Vec3::new(-1.75, 0.0, -1.0),
        };
        let regions: Vec<Region> = (0..mesh.vertex_count())
            .map(|v| self.region(mesh.positions[v], &info[v]))
            .collect();
        let mut jaw_weights: Vec<f32> = mesh
            .positions
            .iter()
            .zip(&info)
            .map(|(&p, i)| self.jaw_weight(p, &jaw_hinge) * (1.0 - i.ear))
            .collect();
        for &v in &mouth_upper[1..mouth_upper.len() - 1] {
            jaw_weights[v as usize] = 0.0;
        }
        for &v in &mouth_lower[1..mouth_lower.len() - 1] {
            jaw_weights[v as usize] = 1.0;
        }
        let colors: Vec<[f32; 3]> = (0..mesh.vertex_count())
            .map(|v| self.color(mesh.positions[v], &info[v], regions[v]))
            .collect();
        // Designed as display values; handed out linear, as glTF's COLOR_0 and the renderer read them.
        let colors: Vec<[f32; 3]> = filter_to_mesh(colors, &mesh.triangles)
            .into_iter()
            .map(crate::color::srgb_to_linear)
            .collect();
        let tissue_depth_cm = tissue_depths(&mesh.positions, &regions, &lm);
        let rings = ((resolution as f32).sqrt() / 4.0).clamp(12.0, 64.0) as usize;
        let iris = [0.28, 0.38, 0.48];
        let eyes = [
            Eyeball::new(self.sculpt.eye_centres[0], self.p.eye_radius, rings, iris),
            Eyeball::new(self.sculpt.eye_centres[1], self.p.eye_radius, rings, iris),
        ];
        let mouth = MouthInterior::new(
            MouthFrame {
                stomion: 0.5 * (lm[62] + lm[66]),
                half_width: 0.5 * (lm[64].x - lm[60].x),
            },
            rings,
        );
        GeneratedHead {
            params: self.p,
            mesh,
            landmarks,
            regions,
            colors,
            eyes,
            mouth,
            lids,
            lips: LipContours { outer, inner },
            jaw_hinge,
            jaw_weights,
            tissue_depth_cm,
        }
    }

    /// The vertex nearest `target` in the front view among those `ok` accepts (vertex 0 if
    /// none does; see [`Self::nearest_of`] for a fallback).
    fn nearest(&self, mesh: &Mesh, target: Vec2, ok: impl Fn(usize) -> bool) -> u32 {
        self.nearest_of(mesh, target, ok).unwrap_or(0)
    }

    /// The vertex nearest `target` in the front view among those `ok` accepts, if any.
    fn nearest_of(&self, mesh: &Mesh, target: Vec2, ok: impl Fn(usize) -> bool) -> Option<u32> {
        let mut best: Option<(f32, u32)> = None;
        for (v, p) in mesh.positions.iter().enumerate() {
            let d = (Vec2::new(p.x, p.y) - target).length_squared();
            if best.is_none_or(|b| d < b.0) && ok(v) {
                best = Some((d, v as u32));
            }
        }
        best.map(|b| b.1)
    }

    fn landmarks(
        &self,
        mesh: &Mesh,
        info: &[VertexInfo],
        lids: &[EyeLids; 2],
        mouth_upper: &[u32],
        mouth_lower: &[u32],
    ) -> Landmarks68 {
        let l = &self.l;
        let mut ids = [0u32; 68];
        let facing = |v: usize| mesh.normals[v].z > 0.2 && info[v].front > 0.5;
        let frontal = |v: usize| mesh.normals[v].z > 0.4 && info[v].front > 0.5;

        // Jaw line: the outermost forward-facing vertex along 17 directions round the face.
        let centre = Vec2::new(0.0, 0.35 * l.menton_y);
        let beta = 0.2f32;
        // The chin (8) first, then outwards on both sides: each point stays above its neighbour
        // nearer the chin, so the line climbs from the chin to the ears (a fine mesh offers
        // vertices under the jaw that would otherwise score as outermost).
        let mut line_y = [f32::NEG_INFINITY; 17];
        let order = std::iter::once(8).chain((1..=8).flat_map(|d| [8 - d, 8 + d]));
        for k in order {
            let inner_y = match k {
                8 => f32::NEG_INFINITY,
                k if k < 8 => line_y[k + 1],
                k => line_y[k - 1],
            };
            let alpha = PI - beta + k as f32 * (PI + 2.0 * beta) / 16.0;
            let dir = Vec2::new(alpha.cos(), alpha.sin());
            let mut best = (f32::NEG_INFINITY, 0u32);
            for (v, p) in mesh.positions.iter().enumerate() {
                // The lower jaw line must stay on the mandible, in front of the throat.
                let turned = if (4..=12).contains(&k) {
                    frontal(v) && p.z > self.base.neck_front_z() + 1.0
                } else {
                    // The upper ends sit in front of the ear (the hinge is placed from them).
                    facing(v) && p.z > self.sculpt.ear_front_z() + 1.5
                };
                if !turned
                    || p.y < l.menton_y - 0.5
                    || p.y > 1.0
                    || (k != 8 && p.y < inner_y + 0.1)
                    || self.base.head_distance(*p) > 0.4
                {
                    continue;
                }
                let r = Vec2::new(p.x, p.y) - centre;
                let score = r.dot(dir) - 4.0 * r.perp_dot(dir).abs();
                if score > best.0 {
                    best = (score, v as u32);
                }
            }
            ids[k] = best.1;
            line_y[k] = mesh.positions[best.1 as usize].y;
        }

        // Brows: along the brow line, right outer end to inner end, then left inner to outer.
        let start = l.eye_inner_x - 0.45;
        let end = l.eye_outer_x + 0.55;
        for (k, s) in [0.95f32, 0.72, 0.5, 0.28, 0.05].into_iter().enumerate() {
            let ax = start + s * (end - start);
            let y = self.sculpt.brow_line(ax).map_or(l.brow_y, |b| b.0);
            ids[17 + k] = self.nearest(mesh, Vec2::new(-ax, y), facing);
            ids[26 - k] = self.nearest(mesh, Vec2::new(ax, y), facing);
        }

        // Nose bridge in the midline column; the tip is its most forward vertex.
        let mid = |v: usize| info[v].column == self.grid.mid && mesh.positions[v].y > l.menton_y;
        let span = l.nasion_y - l.tip_y;
        for (k, f) in [0.0f32, 1.0 / 3.0, 2.0 / 3.0].into_iter().enumerate() {
            ids[27 + k] = self.nearest(mesh, Vec2::new(0.0, l.nasion_y - f * span), mid);
        }
        let mut tip = (f32::NEG_INFINITY, 0u32);
        for (v, p) in mesh.positions.iter().enumerate() {
            if mid(v) && p.y < l.nasion_y && p.y > l.subnasale_y && p.z > tip.0 {
                tip = (p.z, v as u32);
            }
        }
        ids[30] = tip.1;
        ids[33] = self.nearest(mesh, Vec2::new(0.0, l.subnasale_y), mid);
        let ala = self.p.nose_width * 0.5 - 0.45;
        let base_y = l.subnasale_y + 0.2;
        let not_neck = |v: usize| info[v].front > 0.5;
        // Pairs are picked mirror-wise after the midline point, each distinct from those
        // before it (at low resolution neighbours would otherwise share a vertex).
        let mut taken = vec![ids[33]];
        for (k, x, dy) in [(32, 0.5 * ala, 0.0), (31, ala, 0.1)] {
            let pair = [k, 66 - k];
            for (i, sign) in pair.into_iter().zip([-1.0, 1.0]) {
                let free = |v: usize| not_neck(v) && !taken.contains(&(v as u32));
                ids[i] = self.nearest(mesh, Vec2::new(sign * x, base_y + dy), free);
            }
            taken.extend(pair.map(|i| ids[i]));
        }

        // Eyes from the lid loops (ordered by increasing x, corners included).
        let at = |ring: &[u32], x: f32| -> u32 {
            let inner = &ring[1..ring.len() - 1];
            *inner
                .iter()
                .min_by(|&&a, &&b| {
                    let da = (mesh.positions[a as usize].x - x).abs();
                    let db = (mesh.positions[b as usize].x - x).abs();
                    da.total_cmp(&db)
                })
                .unwrap_or(&ring[0])
        };
        let (xi, xo) = (l.eye_inner_x, l.eye_outer_x);
        let third = (xo - xi) / 3.0;
        let right = &lids[0];
        ids[36] = right.upper[0];
        ids[37] = at(&right.upper, -xo + third);
        ids[38] = at(&right.upper, -xi - third);
        ids[39] = *right.upper.last().unwrap_or(&0);
        ids[40] = at(&right.lower, -xi - third);
        ids[41] = at(&right.lower, -xo + third);
        let left = &lids[1];
        ids[42] = left.upper[0];
        ids[43] = at(&left.upper, xi + third);
        ids[44] = at(&left.upper, xo - third);
        ids[45] = *left.upper.last().unwrap_or(&0);
        ids[46] = at(&left.lower, xo - third);
        ids[47] = at(&left.lower, xi + third);

        // Lips: corners are the seam ends; the outer contour follows the vermilion border.
        let xm = l.mouth_half;
        ids[48] = mouth_upper[0];
        ids[54] = *mouth_upper.last().unwrap_or(&0);
        ids[60] = ids[48];
        ids[64] = ids[54];
        let mut on_seam = vec![false; mesh.vertex_count()];
        for &v in mouth_upper.iter().chain(mouth_lower) {
            on_seam[v as usize] = true;
        }
        // On the red lip off the seam; at low resolution, where a lip may have no such row,
        // anywhere off the seam on that side.
        let upper_side = |v: usize| info[v].side > 0.0 && facing(v) && !on_seam[v];
        let lower_side = |v: usize| info[v].side < 0.0 && facing(v) && !on_seam[v];
        let upper_red = |v: usize| upper_side(v) && info[v].sample.upper_vermilion > 0.5;
        let lower_red = |v: usize| lower_side(v) && info[v].sample.lower_vermilion > 0.5;
        let st = l.stomion_y;
        let bow = 0.45f32.min(0.3 * xm);
        // Upper border: 51 in the midline, then (50, 52) at the bow peaks, then (49, 53);
        // lower border: 57, then (58, 56), then (59, 55). Mirror pairs, each distinct.
        let mut taken = Vec::new();
        for (upper, right, x) in [
            (true, 51, 0.0),
            (true, 50, bow),
            (true, 49, 0.6 * xm),
            (false, 57, 0.0),
            (false, 58, 0.3 * xm),
            (false, 59, 0.6 * xm),
        ] {
            let left = if right == 51 || right == 57 {
                right
            } else {
                Landmarks68::mirror(right)
            };
            for (i, sign) in [(right, -1.0f32), (left, 1.0)] {
                let x = sign * x;
                let (target, red, side): (f32, Filter<'_>, Filter<'_>) = if upper {
                    (st + self.sculpt.upper_border(x), &upper_red, &upper_side)
                } else {
                    (st - self.sculpt.lower_border(x), &lower_red, &lower_side)
                };
                let target = Vec2::new(x, target);
                let own_side = |v: usize| i == right && i == left || mesh.positions[v].x * sign > 1e-4;
                let free = |v: usize| own_side(v) && !taken.contains(&(v as u32));
                ids[i] = self
                    .nearest_of(mesh, target, |v| red(v) && free(v))
                    .or_else(|| self.nearest_of(mesh, target, |v| side(v) && free(v)))
                    .unwrap_or(0);
            }
            taken.extend([ids[right], ids[left]]);
        }
        let inner_x = 0.4 * xm;
        ids[61] = at(mouth_upper, -inner_x);
        ids[62] = at(mouth_upper, 0.0);
        ids[63] = at(mouth_upper, inner_x);
        ids[65] = at(mouth_lower, inner_x);
        ids[66] = at(mouth_lower, 0.0);
        ids[67] = at(mouth_lower, -inner_x);
        Landmarks68(ids)
    }

    /// The vermilion border as a loop: right corner, along the upper border, left corner,
    /// back along the lower border. Per mouth column, the vertex nearest the border height.
    fn vermilion_loop(&self, mesh: &Mesh, info: &[VertexInfo], mouth_upper: &[u32]) -> Vec<u32> {
        let st = self.l.stomion_y;
        let (c0, c1) = self.seams[2].corners;
        let mut best_up = vec![(f32::INFINITY, 0u32); c1 - c0 + 1];
        let mut best_low = best_up.clone();
        for (v, p) in mesh.positions.iter().enumerate() {
            let i = &info[v];
            if i.column <= c0 || i.column >= c1 || i.front < 0.5 || mesh.normals[v].z < 0.0 {
                continue;
            }
            let k = i.column - c0;
            if i.side > 0.0 {
                let d = (p.y - (st + self.sculpt.upper_border(p.x))).abs();
                if d < best_up[k].0 && p.y > st {
                    best_up[k] = (d, v as u32);
                }
            } else {
                let d = (p.y - (st - self.sculpt.lower_border(p.x))).abs();
                if d < best_low[k].0 && p.y < st {
                    best_low[k] = (d, v as u32);
                }
            }
        }
        let mut ring = vec![mouth_upper[0]];
        ring.extend(best_up[1..best_up.len() - 1].iter().map(|b| b.1));
        ring.push(*mouth_upper.last().unwrap_or(&0));
        ring.extend(best_low[1..best_low.len() - 1].iter().rev().map(|b| b.1));
        ring
    }

    fn region(&self, p: Vec3, i: &VertexInfo) -> Region {
        let l = &self.l;
        let s = &i.sample;
        let ax = p.x.abs();
        if i.ear > 0.1 {
            return Region::Ear;
        }
        if i.front < 0.3 {
            return if p.y > -2.5 { Region::Scalp } else { Region::Neck };
        }
        if p.y < l.menton_y - 1.2 || (p.y < l.menton_y + 1.0 && p.z < 2.0) {
            return Region::Neck;
        }
        if p.y > l.brow_y + 5.0 {
            return Region::Scalp;
        }
        if s.lid_weight > 0.35 && self.sculpt.lid_fraction(p.x, p.y).is_some() {
            return if i.side > 0.0 {
                Region::UpperLid
            } else {
                Region::LowerLid
            };
        }
        if s.brow > 0.5 {
            return Region::Brow;
        }
        if s.nose > 0.5 || s.nostril > 0.3 {
            return Region::Nose;
        }
        if s.upper_vermilion > 0.5 && p.y >= l.stomion_y {
            return Region::UpperLip;
        }
        if s.lower_vermilion > 0.5 && p.y <= l.stomion_y {
            return Region::LowerLip;
        }
        if p.y > l.brow_y - 0.2 && ax < l.eye_outer_x + 0.6 {
            return Region::Forehead;
        }
        if ax > l.eye_outer_x + 0.4 && p.y > -1.2 {
            return Region::Temple;
        }
        if ax < l.mouth_half + 0.1 && p.y > l.stomion_y && p.y < l.subnasale_y + 0.1 {
            return Region::Philtrum;
        }
        if p.y < l.stomion_y - 0.3 && ax < l.mouth_half + 0.8 - 0.2 * (l.stomion_y - p.y) {
            return Region::Chin;
        }
        if p.y < l.stomion_y - 0.3 - 0.3 * (ax - l.mouth_half).max(0.0) {
            return Region::Jaw;
        }
        Region::Cheek
    }

    /// 1 below the mouth line over the mandible, 0 above it, smooth across a band that widens
    /// from the mouth corners towards the hinge; fading out behind the hinge and down the neck.
    fn jaw_weight(&self, p: Vec3, hinge: &JawHinge) -> f32 {
        let l = &self.l;
        let ax = p.x.abs();
        let hinge_x = hinge.left.x.abs().max(l.mouth_half + 0.5);
        let lateral = ((ax - l.mouth_half) / (hinge_x - l.mouth_half)).clamp(0.0, 1.0);
        let line = l.stomion_y + lateral * (hinge.left.y - l.stomion_y);
        let band = 0.12 + 1.2 * lateral;
        let below = smoothstep(line + band, line - band, p.y);
        let front = smoothstep(hinge.left.z - 1.5, hinge.left.z + 1.0, p.z);
        let neck = smoothstep(l.menton_y - 4.0, l.menton_y - 0.5, p.y);
        below * front * neck
    }

    fn color(&self, p: Vec3, i: &VertexInfo, region: Region) -> [f32; 3] {
        let skin = Vec3::from(self.p.skin_color);
        let s = &i.sample;
        let lip = skin * Vec3::new(0.88, 0.55, 0.58);
        let brow = Vec3::new(0.16, 0.11, 0.08);
        let hair = Vec3::new(0.13, 0.09, 0.06);
        let red = (s.upper_vermilion.max(s.lower_vermilion)) * i.front;
        let mut c = skin.lerp(lip, red);
        c = c.lerp(brow, 0.97 * s.brow * i.front);
        c = c.lerp(skin * 0.25, 0.8 * s.nostril * i.front);
        if matches!(region, Region::UpperLid | Region::LowerLid) {
            c *= 0.96;
        }
        // Hair: above a hairline that runs from the forehead down the temples to a sideburn,
        // round behind the ear and down to the nape.
        let hair_mask = smoothstep(-0.3, 0.3, p.y - self.hairline(p)) * (1.0 - i.ear);
        c = c.lerp(skin * Vec3::new(0.97, 0.88, 0.88), i.ear);
        c = c.lerp(hair, hair_mask);
        c.to_array()
    }

    /// Height of the hairline at the horizontal angle of `p` round the vertical axis.
    fn hairline(&self, p: Vec3) -> f32 {
        let angle = p.x.abs().atan2(p.z);
        let b = self.l.brow_y;
        let knots = [
            (0.0, b + 5.3),
            (0.75, b + 4.6),
            (1.05, 3.0),
            (1.2, -0.5),
            (1.3, 2.9),
            (1.85, 2.9),
            (2.3, -3.0),
            (PI, -5.0),
        ];
        for w in knots.windows(2) {
            let ((a0, y0), (a1, y1)) = (w[0], w[1]);
            if angle <= a1 {
                let t = ((angle - a0) / (a1 - a0)).clamp(0.0, 1.0);
                return y0 + (y1 - y0) * t;
            }
        }
        -5.0
    }
}

/// Per-vertex colours filtered to the mesh's own resolution: the colour functions have edges
/// (the hairline, the brows) sharper than a vertex spacing, which the rasteriser's interpolation
/// turns into stair steps along the mesh's rows. Two passes of averaging each vertex with its
/// neighbours (half and half) spread every edge over about two rings, whatever the resolution:
/// a finer head keeps a sharper edge (the brows are drawn dark enough to stay dark at 8k).
fn filter_to_mesh(colors: Vec<[f32; 3]>, triangles: &[[u32; 3]]) -> Vec<[f32; 3]> {
    let n = colors.len();
    let mut neighbours: Vec<Vec<u32>> = vec![Vec::new(); n];
    for t in triangles {
        for k in 0..3 {
            let (a, b) = (t[k] as usize, t[(k + 1) % 3]);
            if a < n && (b as usize) < n && !neighbours[a].contains(&b) {
                neighbours[a].push(b);
                neighbours[b as usize].push(a as u32);
            }
        }
    }
    let mut c = colors;
    for _ in 0..2 {
        c = (0..n)
            .map(|i| {
                let nb = &neighbours[i];
                if nb.is_empty() {
                    return c[i];
                }
                let mut mean = [0.0f32; 3];
                for &j in nb {
                    for (m, v) in mean.iter_mut().zip(c[j as usize]) {
                        *m += v;
                    }
                }
                let k = 1.0 / nb.len() as f32;
                [0, 1, 2].map(|ch| 0.5 * c[i][ch] + 0.5 * mean[ch] * k)
            })
            .collect();
    }
    c
}
