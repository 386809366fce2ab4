//! Fitting a muscle layout and an AU table to reference shapes by analysis by synthesis.
//!
//! [`fit_layout`] searches the layout's geometry (each entry's insertion and origin offsets, so
//! where the fibres pull from and in which direction; their spread and head radius; a ring's
//! centre, semi-axes and arc), its peak forces, and the AU table's relative magnitudes of the
//! muscles each reference AU drives. The search is a coordinate (pattern) search: every knob is
//! stepped both ways, the face re-rigged and the references that the knob's muscle or AU takes part
//! in re-posed and measured; a step is kept when it raises their summed score
//! `cosine - amplitude_weight * |ln amplitude|` and keeps every skin-quality limit the pose kept
//! before (folds, roughness, arcs past their limit, points under bone). Steps halve every pass.
//!
//! Bounds keep the fit anatomical: offsets move at most `max_offset_cm` from where the layout put
//! them, radii and spreads at most halve or double, forces at most quarter or quadruple, arcs turn
//! at most 30 degrees, and table weights stay in [0.05, 1].

use facs::{ActionUnit, Laterality, MuscleTable};

use crate::Face;
use crate::fidelity::{FitReport, Measurer, Reference, Region, SkinQuality};
use crate::rig::layout::LayoutKind;
use crate::rig::{MuscleLayout, RigError};

/// How a fit searches.
#[derive(Debug, Clone, PartialEq)]
pub struct FitOptions {
    /// Passes over every knob; steps halve after each.
    pub passes: usize,
    /// Farthest an insertion, origin or centre offset may move from the starting layout, cm.
    pub max_offset_cm: f32,
    /// Weight of `|ln amplitude|` against the cosine in each reference's score.
    pub amplitude_weight: f32,
    /// Also fit the AU table's magnitudes (rows with two or more muscles).
    pub fit_table: bool,
    /// Search on the references whose AUs are all bilateral (when there are any): a layout entry
    /// is mirrored, so the one-sided references show the same muscles and cost twice the poses.
    /// Every reference is still reported.
    pub bilateral_only: bool,
    /// Largest folded-triangle share a pose may reach, % (unless it was already past it).
    pub max_folded_pct: f32,
    /// Largest roughness a pose may reach (unless it was already past it).
    pub max_roughness: f32,
    /// Most solver sweeps a pose may take, as a multiple of what it took with the starting layout:
    /// a layout that moves the skin further in many more sweeps is a slower face to pose live.
    /// 1.75: with toned muscles a better placement can cost half as many sweeps again (12E on the
    /// 2,000-vertex default head: 180 sweeps with the zygomaticus misplaced, 280 in its place), and
    /// what the bound is for is the several-fold slower layout (the platysma step that took 2,348
    /// sweeps for 308).
    pub max_sweeps_ratio: f32,
}

impl Default for FitOptions {
    fn default() -> Self {
        Self {
            passes: 2,
            max_offset_cm: 1.0,
            amplitude_weight: 0.3,
            fit_table: true,
            bilateral_only: true,
            max_folded_pct: 0.2,
            max_roughness: 0.1,
            max_sweeps_ratio: 1.75,
        }
    }
}

/// What [`fit_layout`] did.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LayoutFit {
    /// Cosine and amplitude per reference, before and after.
    pub report: FitReport,
    /// Every knob that moved: `(what, from, to)`, e.g. `("zygomaticus_major[12].origin.y", -2.0, -1.5)`.
    pub moved: Vec<(String, f32, f32)>,
    /// Candidate faces rigged and posed.
    pub evaluations: usize,
}

/// One scalar of the layout or the table that the search may move.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Knob {
    Insertion(usize, usize),
    Origin(usize, usize),
    Centre(usize, usize),
    Axis(usize, usize),
    Arc(usize, usize),
    Spread(usize),
    Radius(usize),
    Force(usize),
    Weight(ActionUnit, usize),
}

impl Knob {
    fn get(self, layout: &MuscleLayout, table: &MuscleTable) -> f32 {
        let e = |i: usize| &layout.muscles[i];
        match self {
            Knob::Insertion(i, k) => e(i).insertion.as_ref().map_or(0.0, |a| a.offset[k]),
            Knob::Origin(i, k) => e(i).origin.as_ref().map_or(0.0, |a| a.offset[k]),
            Knob::Centre(i, k) => e(i).centre.as_ref().map_or(0.0, |a| a.offset[k]),
            Knob::Axis(i, k) => e(i).semi_axes_cm.map_or(1.0, |a| a[k]),
            Knob::Arc(i, k) => e(i).arc_deg.map_or(0.0, |a| a[k]),
            Knob::Spread(i) => e(i).spread_cm,
            Knob::Radius(i) => e(i).head_radius_cm,
            Knob::Force(i) => e(i).max_force,
            Knob::Weight(au, k) => table.row(au).get(k).map_or(0.0, |w| w.weight),
        }
    }

    fn set(self, layout: &mut MuscleLayout, table: &mut MuscleTable, v: f32) {
        match self {
            Knob::Insertion(i, k) => {
                if let Some(a) = layout.muscles[i].insertion.as_mut() {
                    a.offset[k] = v;
                }
            }
            Knob::Origin(i, k) => {
                if let Some(a) = layout.muscles[i].origin.as_mut() {
                    a.offset[k] = v;
                }
            }
            Knob::Centre(i, k) => {
                if let Some(a) = layout.muscles[i].centre.as_mut() {
                    a.offset[k] = v;
                }
            }
            Knob::Axis(i, k) => {
                if let Some(a) = layout.muscles[i].semi_axes_cm.as_mut() {
                    a[k] = v;
                }
            }
            Knob::Arc(i, k) => {
                if let Some(a) = layout.muscles[i].arc_deg.as_mut() {
                    a[k] = v;
                }
            }
            Knob::Spread(i) => layout.muscles[i].spread_cm = v,
            Knob::Radius(i) => layout.muscles[i].head_radius_cm = v,
            Knob::Force(i) => layout.muscles[i].max_force = v,
            Knob::Weight(au, k) => {
                let mut row = table.row(au).to_vec();
                if let Some(w) = row.get_mut(k) {
                    w.weight = v;
                }
                table.set_row(au, row);
            }
        }
    }

    /// The first step and the bounds, from the starting value.
    fn range(self, start: f32, options: &FitOptions) -> (f32, f32, f32) {
        let m = options.max_offset_cm;
        match self {
            Knob::Insertion(..) | Knob::Centre(..) => (0.3, start - m, start + m),
            Knob::Origin(..) => (0.5, start - 1.5 * m, start + 1.5 * m),
            Knob::Axis(..) => (0.15 * start, 0.7 * start, 1.4 * start),
            Knob::Arc(..) => (10.0, start - 30.0, start + 30.0),
            Knob::Spread(..) => (0.3, 0.0, (2.0 * start).max(1.0)),
            Knob::Radius(..) => (0.25 * start, 0.5 * start, 2.0 * start),
            Knob::Force(..) => (0.3 * start, 0.25 * start, 4.0 * start),
            Knob::Weight(..) => (0.15, 0.05, 1.0),
        }
    }

    fn name(self, layout: &MuscleLayout) -> String {
        let e = |i: usize| format!("{}[{i}]", layout.muscles[i].muscle.name());
        const XYZ: [&str; 3] = ["x", "y", "z"];
        match self {
            Knob::Insertion(i, k) => format!("{}.insertion.{}", e(i), XYZ[k]),
            Knob::Origin(i, k) => format!("{}.origin.{}", e(i), XYZ[k]),
            Knob::Centre(i, k) => format!("{}.centre.{}", e(i), XYZ[k]),
            Knob::Axis(i, k) => format!("{}.semi_axes_cm[{k}]", e(i)),
            Knob::Arc(i, k) => format!("{}.arc_deg[{k}]", e(i)),
            Knob::Spread(i) => format!("{}.spread_cm", e(i)),
            Knob::Radius(i) => format!("{}.head_radius_cm", e(i)),
            Knob::Force(i) => format!("{}.max_force", e(i)),
            Knob::Weight(au, k) => format!("table.{}[{k}].weight", au.number()),
        }
    }
}

/// One reference's measure in the search.
#[derive(Debug, Clone, Copy)]
struct Score {
    cosine: f32,
    amplitude: f32,
    folded_pct: f32,
    roughness: f32,
    broken: bool,
    converged: bool,
    sweeps: u32,
}

impl Score {
    fn value(&self, amplitude_weight: f32) -> f32 {
        self.cosine - amplitude_weight * self.amplitude.max(1.0e-3).ln().abs()
    }

    /// Whether `self` keeps each limit that `before` kept, and converges in at most
    /// `options.max_sweeps_ratio` times the sweeps the starting layout took (`start`).
    fn keeps_limits(&self, before: &Score, start: &Score, options: &FitOptions) -> bool {
        let ok = |now: f32, was: f32, limit: f32| now <= limit || now <= was;
        ok(self.folded_pct, before.folded_pct, options.max_folded_pct)
            && ok(self.roughness, before.roughness, options.max_roughness)
            && (!self.broken || before.broken)
            && (self.converged || !before.converged)
            && self.sweeps as f32 <= options.max_sweeps_ratio * start.sweeps.max(50) as f32
    }
}

fn score_of(m: &Measurer, r: &Reference) -> Result<Score, RigError> {
    let got = m.measure(&r.aus, Some(&r.displacement))?;
    let q: &SkinQuality = &got.quality;
    Ok(Score {
        cosine: got.cosine.unwrap_or(0.0),
        amplitude: got.amplitude.unwrap_or(0.0),
        folded_pct: q.folded_pct,
        roughness: q.roughness,
        broken: q.arcs_past_limit > 0 || q.under_bone > 0,
        converged: got.converged,
        sweeps: got.sweeps,
    })
}

/// Fits `layout` and `table` to `references` (see the module docs). `rig` rigs the head with a
/// layout (the table is set on the face afterwards); `progress` gets a line per knob group.
pub fn fit_layout(
    layout: &mut MuscleLayout,
    table: &mut MuscleTable,
    references: &[Reference],
    region: &Region,
    options: &FitOptions,
    mut rig: impl FnMut(&MuscleLayout) -> Result<Face, RigError>,
    mut progress: impl FnMut(&str),
) -> Result<LayoutFit, RigError> {
    let mut evaluations = 0usize;
    let mut measurer = |layout: &MuscleLayout, table: &MuscleTable| -> Result<Measurer, RigError> {
        let mut face = rig(layout)?;
        face.set_table(table.clone());
        Ok(Measurer::new(face, region.clone()))
    };
    let report_rows = |m: &Measurer| -> Result<Vec<(String, f32, f32)>, RigError> {
        references
            .iter()
            .map(|r| score_of(m, r).map(|s| (r.key.clone(), s.cosine, s.amplitude)))
            .collect()
    };
    let start = measurer(layout, table)?;
    let before = report_rows(&start)?;

    let bilateral = |r: &Reference| r.aus.iter().all(|s| s.laterality == Laterality::Both);
    let search: Vec<usize> = if options.bilateral_only && references.iter().any(bilateral) {
        (0..references.len()).filter(|&i| bilateral(&references[i])).collect()
    } else {
        (0..references.len()).collect()
    };
    let mut current: Vec<Option<Score>> = vec![None; references.len()];
    for &i in &search {
        current[i] = Some(score_of(&start, &references[i])?);
    }

    // Which search references each muscle and each AU take part in.
    let initial = current.clone();
    let statuses: Vec<Vec<facs::Muscle>> = references.iter().map(|r| muscles_of(r, table)).collect();
    drop(start);

    let mut groups: Vec<(String, Vec<Knob>, Vec<usize>)> = Vec::new();
    for (i, e) in layout.muscles.iter().enumerate() {
        let refs: Vec<usize> = search
            .iter()
            .copied()
            .filter(|&r| statuses[r].contains(&e.muscle))
            .collect();
        if refs.is_empty() {
            continue;
        }
        let mut knobs = Vec::new();
        match e.kind {
            LayoutKind::Linear => {
                for k in 0..3 {
                    knobs.push(Knob::Insertion(i, k));
                }
                for k in 0..3 {
                    knobs.push(Knob::Origin(i, k));
                }
                if e.fibers > 1 {
                    knobs.push(Knob::Spread(i));
                }
            }
            LayoutKind::Sphincter => {
                for k in 0..2 {
                    knobs.push(Knob::Centre(i, k));
                }
                knobs.push(Knob::Axis(i, 0));
                knobs.push(Knob::Axis(i, 1));
                if e.arc_deg.is_some() {
                    knobs.push(Knob::Arc(i, 0));
                    knobs.push(Knob::Arc(i, 1));
                }
            }
        }
        knobs.push(Knob::Radius(i));
        knobs.push(Knob::Force(i));
        groups.push((format!("{}[{i}]", e.muscle.name()), knobs, refs));
    }
    if options.fit_table {
        let mut aus: Vec<ActionUnit> = search
            .iter()
            .flat_map(|&r| references[r].aus.iter().map(|s| s.au))
            .collect();
        aus.sort();
        aus.dedup();
        for au in aus {
            let row = table.row(au);
            if row.len() < 2 {
                continue;
            }
            let refs: Vec<usize> = search
                .iter()
                .copied()
                .filter(|&r| references[r].aus.contains(au))
                .collect();
            let knobs = (0..row.len()).map(|k| Knob::Weight(au, k)).collect();
            groups.push((format!("AU {}", au.number()), knobs, refs));
        }
    }

    let starts: Vec<Vec<f32>> = groups
        .iter()
        .map(|(_, knobs, _)| knobs.iter().map(|k| k.get(layout, table)).collect())
        .collect();
    let aw = options.amplitude_weight;
    for pass in 0..options.passes {
        let shrink = 0.5f32.powi(pass as i32);
        for (g, (name, knobs, refs)) in groups.iter().enumerate() {
            let total = |cur: &[Option<Score>]| refs.iter().filter_map(|&r| cur[r]).map(|s| s.value(aw)).sum::<f32>();
            let was = total(&current);
            let mut evals = 0usize;
            for (k, knob) in knobs.iter().enumerate() {
                let (step, lo, hi) = knob.range(starts[g][k], options);
                let step = step * shrink;
                if step.abs() < 1.0e-6 {
                    continue;
                }
                let base = knob.get(layout, table);
                let mut best: Option<(f32, f32, Vec<Score>)> = None;
                for dir in [1.0f32, -1.0] {
                    // Rounded to 1e-3 so the layout file reads as written by hand.
                    let v = ((base + dir * step).clamp(lo.min(hi), lo.max(hi)) * 1.0e3).round() / 1.0e3;
                    if (v - base).abs() < 1.0e-6 || !arc_ok(*knob, layout, v) {
                        continue;
                    }
                    let (mut l2, mut t2) = (layout.clone(), table.clone());
                    knob.set(&mut l2, &mut t2, v);
                    evals += 1;
                    evaluations += 1;
                    // A candidate the rig refuses (an origin off the bone) is not a step.
                    let Ok(m) = measurer(&l2, &t2) else { continue };
                    let mut scores = Vec::with_capacity(refs.len());
                    let mut ok = true;
                    for &r in refs {
                        let s = score_of(&m, &references[r])?;
                        if let (Some(c), Some(i)) = (current[r], initial[r]) {
                            ok &= s.keeps_limits(&c, &i, options);
                        }
                        scores.push(s);
                    }
                    let value: f32 = scores.iter().map(|s| s.value(aw)).sum();
                    let gain = value
                        - refs
                            .iter()
                            .filter_map(|&r| current[r])
                            .map(|s| s.value(aw))
                            .sum::<f32>();
                    if ok && gain > 1.0e-3 * refs.len() as f32 && best.as_ref().is_none_or(|b| value > b.0) {
                        best = Some((value, v, scores));
                    }
                }
                if let Some((_, v, scores)) = best {
                    knob.set(layout, table, v);
                    for (&r, s) in refs.iter().zip(scores) {
                        current[r] = Some(s);
                    }
                }
            }
            progress(&format!(
                "pass {}: {name}: score {:.3} -> {:.3} over {} references ({evals} faces)",
                pass + 1,
                was / refs.len() as f32,
                total(&current) / refs.len() as f32,
                refs.len()
            ));
        }
    }

    let after = report_rows(&measurer(layout, table)?)?;
    let mut moved = Vec::new();
    for (g, (_, knobs, _)) in groups.iter().enumerate() {
        for (k, knob) in knobs.iter().enumerate() {
            let now = knob.get(layout, table);
            if (now - starts[g][k]).abs() > 1.0e-6 {
                moved.push((knob.name(layout), starts[g][k], now));
            }
        }
    }
    moved.dedup_by(|a, b| a.0 == b.0);
    Ok(LayoutFit {
        report: FitReport {
            before,
            after,
            factors: Vec::new(),
        },
        moved,
        evaluations,
    })
}

/// The muscles `r`'s AUs drive on the face with `table`.
fn muscles_of(r: &Reference, table: &MuscleTable) -> Vec<facs::Muscle> {
    let (status, _) = r.aus.to_status(table, &facs::IntensityScale::default());
    let mut out: Vec<facs::Muscle> = status.iter().filter(|(_, a)| *a > 0.0).map(|(c, _)| c.muscle).collect();
    out.sort();
    out.dedup();
    out
}

/// Whether a ring's arc stays ordered and at most a whole turn after setting `knob` to `v`.
fn arc_ok(knob: Knob, layout: &MuscleLayout, v: f32) -> bool {
    match knob {
        Knob::Arc(i, k) => layout.muscles[i].arc_deg.is_some_and(|mut a| {
            a[k] = v;
            a[0] < a[1] && a[1] - a[0] <= 360.0
        }),
        _ => true,
    }
}
