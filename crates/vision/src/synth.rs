//! Analysis by synthesis: the rig shows what each AU does to the features, and a frame's
//! features are explained as a sparse, non-negative mix of those.
//!
//! [`Synthesizer`] poses the rig (the paper's own simulator), draws it and runs the same face
//! mesh over the drawing that reads the camera's frames, so an AU's column is what the camera
//! processor itself would see of it, tracker's habits included. [`Basis::learn`] takes every AU
//! and side the face can show at intensities C and E; [`Basis::analyse`] solves a frame's
//! intensities by non-negative, sparse least squares, reads them back through each AU's measured
//! response, and leaves out what FACS says cannot be scored together; [`Synthesizer::refine`]
//! re-renders the candidate and corrects it for what adding AUs up linearly missed.

use face::Face;
use face_render::{FaceAssets, FaceRenderer, FaceStyle, View};
use facs::{ActionUnit, AuIntensities, AuScore, AuSet, IntensityScale, Laterality};
use tension_render::{RenderConfig, RenderError};

use crate::{FaceModels, Features, Neutral, Tracker, VisionError};

/// What went wrong in analysis by synthesis.
#[derive(Debug, thiserror::Error)]
pub enum SynthError {
    /// Drawing the rig failed (no adapter, a device error).
    #[error("drawing the rig: {0}")]
    Render(#[from] RenderError),
    /// Posing the rig failed.
    #[error("posing the rig: {0}")]
    Rig(#[from] face::RigError),
    /// The face models failed.
    #[error(transparent)]
    Vision(#[from] VisionError),
    /// The face mesh found no face in a drawing of the rig.
    #[error("the face mesh finds no face in the rig drawn at {pose}")]
    NoFace {
        /// The pose drawn.
        pose: String,
    },
}

/// Codes left out of the basis: head and eye movements (51-66, taken out by registration or
/// not seen by the face mesh), and 43 and 46, which look in one frame as 45 does (reported as 45,
/// as OpenFace does).
fn analysed(au: ActionUnit) -> bool {
    let n = au.number();
    n < 43 || n == 45
}

/// Draws the rig posed by AU intensities and reads its landmarks with the face mesh.
pub struct Synthesizer {
    neutral_face: Face,
    renderer: FaceRenderer,
    tracker: Tracker,
    size: [u32; 2],
    neutral_crop: Option<crate::FaceCrop>,
}

/// Side of the square drawings the basis is learned from, pixels.
pub const SYNTH_SIDE: u32 = 320;

impl Synthesizer {
    /// A synthesizer for `face` (as it is now: its neutral) drawn with `assets`, at
    /// [`SYNTH_SIDE`] pixels square from the front.
    pub fn new(face: Face, assets: FaceAssets, models: FaceModels) -> Result<Self, SynthError> {
        let config = RenderConfig {
            width: SYNTH_SIDE,
            height: SYNTH_SIDE,
            msaa: true,
        };
        Self::with_config(face, assets, models, config)
    }

    /// A synthesizer that draws at `config`'s size (square or not) and sampling.
    pub fn with_config(
        face: Face,
        assets: FaceAssets,
        models: FaceModels,
        config: RenderConfig,
    ) -> Result<Self, SynthError> {
        let renderer = FaceRenderer::new(&face, assets, config)?;
        Ok(Self {
            neutral_face: face,
            renderer,
            tracker: {
                let mut t = Tracker::new(models);
                t.settle = 3;
                t
            },
            size: [config.width, config.height],
            neutral_crop: None,
        })
    }

    /// The face it poses (neutral).
    pub fn face(&self) -> &Face {
        &self.neutral_face
    }

    /// The face-mesh landmarks of the rig posed at `aus` (from neutral), drawn from the front.
    pub fn landmarks(&mut self, aus: &AuIntensities) -> Result<Vec<[f32; 3]>, SynthError> {
        let mut face = self.neutral_face.clone();
        if !aus.is_empty() {
            let (m, r) = face.status_for_intensities(aus);
            face.apply_status(&m, &r, |_, _| {})?;
        }
        let frame = self.renderer.render(&face, View::Front, FaceStyle::Shaded)?;
        let rgb = image_rgb(&frame.image);
        // Every pose is read from the neutral's crop, as a clip's tracker reads a face that
        // moves from its neutral, so that what a pose shows does not hang on the one before.
        match self.neutral_crop {
            Some(c) => self.tracker.follow_from(c),
            None => self.tracker.reset(),
        }
        match self.tracker.track(&rgb, self.size[0], self.size[1])? {
            Some(t) => {
                if aus.is_empty() {
                    self.neutral_crop = crate::FaceCrop::from_landmarks(&t.points);
                }
                Ok(t.points)
            }
            None => Err(SynthError::NoFace {
                pose: describe(aus, face.intensity_scale()),
            }),
        }
    }

    /// Re-renders the candidate `analysis` of `features` and corrects it once for what a linear
    /// mix of single AUs misses (AUs that mask or add to each other): solves again against the
    /// frame's features moved by the difference between the rendered candidate and its linear
    /// prediction.
    pub fn refine(&mut self, basis: &Basis, features: &Features, analysis: &Analysis) -> Result<Analysis, SynthError> {
        if analysis.intensities.is_empty() {
            return Ok(analysis.clone());
        }
        let points = self.landmarks(&analysis.intensities)?;
        let Some(rendered) = basis.neutral.features(&points) else {
            return Ok(analysis.clone());
        };
        let rendered = basis.neutral.values(&rendered.motion);
        let predicted = basis.predict(&analysis.coefficients);
        let target: Vec<f32> = basis
            .values(features)
            .iter()
            .zip(&rendered)
            .zip(&predicted)
            .map(|((f, r), p)| f - (r - p))
            .collect();
        Ok(basis.analyse_values(&target))
    }
}

fn image_rgb(image: &image::RgbaImage) -> Vec<u8> {
    image.pixels().flat_map(|p| [p[0], p[1], p[2]]).collect()
}

fn describe(aus: &AuIntensities, scale: &IntensityScale) -> String {
    match aus.to_au_set(scale) {
        Ok(s) if s.is_empty() => "neutral".into(),
        Ok(s) => s.to_string(),
        Err(_) => format!("{aus:?}"),
    }
}

/// One AU on one side (or both) as the rig shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// The code.
    pub au: ActionUnit,
    /// Which side it was posed on (`Both` for codes the rig moves the same on either side).
    pub laterality: Laterality,
    /// Its features at E (activation 1).
    pub values: Vec<f32>,
    /// Its measured response: for activations 0, 0.5 and 1, the coefficient of the E column that
    /// best explains the features at that activation (0, about 0.5 where linear, 1).
    pub response: [f32; 3],
}

/// Activations measured for each column's response.
const RESPONSE_AT: [f32; 3] = [0.0, 0.5, 1.0];

/// What each AU the rig can show does to the features.
#[derive(Debug, Clone)]
pub struct Basis {
    /// The rig's own neutral as the face mesh reads it.
    pub neutral: Neutral,
    /// One column per AU and side.
    pub columns: Vec<Column>,
    gram: Vec<f64>,
    scale: IntensityScale,
    /// Least activation reported as present (0-1).
    pub threshold: f32,
    /// Weight of the sparsity term, relative to the mean column norm.
    pub sparsity: f32,
}

/// A frame's AUs.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    /// The solved coefficient of each of the basis's columns (before reading back the response).
    pub coefficients: Vec<f32>,
    /// The intensities reported (activation 0-1 per AU and side), what FACS scores together.
    pub intensities: AuIntensities,
    /// The same as notation.
    pub notation: AuSet,
    /// How much of the features is left unexplained (norm of the residual over the norm of the
    /// features; 0 for a neutral frame).
    pub residual: f32,
}

fn dot(a: &[f32], b: &[f32]) -> f64 {
    a.iter().zip(b).map(|(x, y)| f64::from(*x) * f64::from(*y)).sum()
}

impl Basis {
    /// Learns the basis on a synthesizer's rig: each AU the face moves (heads and eyes aside),
    /// on each side where the rig moves the sides apart, at activations 0.5 and 1 (drawn and
    /// read by the face mesh). `progress(done, of)` is called after each drawing.
    pub fn learn(synth: &mut Synthesizer, mut progress: impl FnMut(usize, usize)) -> Result<Basis, SynthError> {
        let scale = *synth.face().intensity_scale();
        let neutral_points = synth.landmarks(&AuIntensities::new())?;
        let neutral = Neutral::new(&neutral_points).ok_or_else(|| SynthError::NoFace {
            pose: "neutral (its landmarks do not make a face)".into(),
        })?;
        // Each AU both sides at once; where the rig moves one side alone, each side too.
        let mut plan: Vec<(ActionUnit, bool)> = Vec::new();
        for notation in face::fidelity::single_aus(synth.face()) {
            let Ok(set) = AuSet::parse(&notation) else { continue };
            let Some(au) = set.iter().next().map(|s| s.au) else {
                continue;
            };
            if !analysed(au) {
                continue;
            }
            let status = |lat: Laterality| {
                let mut v = AuIntensities::new();
                v.set(au, lat, 1.0);
                synth.face().status_for_intensities(&v)
            };
            plan.push((au, status(Laterality::Right) != status(Laterality::Both)));
        }
        let total: usize = plan.iter().map(|&(_, sided)| if sided { 4 } else { 2 }).sum();
        let mut done = 0;
        let mut columns = Vec::with_capacity(plan.len() * 3);
        for &(au, sided) in &plan {
            let mut at = |laterality: Laterality, a: f32| -> Result<Vec<f32>, SynthError> {
                let mut v = AuIntensities::new();
                v.set(au, laterality, a);
                let points = synth.landmarks(&v)?;
                done += 1;
                progress(done, total);
                neutral
                    .features(&points)
                    .map(|f| neutral.values(&f.motion))
                    .ok_or_else(|| SynthError::NoFace {
                        pose: describe(&v, &scale),
                    })
            };
            let half = at(Laterality::Both, 0.5)?;
            let full = at(Laterality::Both, 1.0)?;
            let energy = dot(&full, &full);
            let mid = if energy > 0.0 {
                (dot(&half, &full) / energy) as f32
            } else {
                0.5
            };
            // One side is taken to answer to intensity as both do.
            let response = [0.0, mid.clamp(0.01, 0.99), 1.0];
            let sides = if sided {
                vec![
                    (Laterality::Right, at(Laterality::Right, 1.0)?),
                    (Laterality::Left, at(Laterality::Left, 1.0)?),
                ]
            } else {
                Vec::new()
            };
            columns.push(Column {
                au,
                laterality: Laterality::Both,
                values: full,
                response,
            });
            for (laterality, values) in sides {
                columns.push(Column {
                    au,
                    laterality,
                    values,
                    response,
                });
            }
        }
        Ok(Basis::from_columns(neutral, columns, scale))
    }

    /// A basis from measured columns.
    pub fn from_columns(neutral: Neutral, columns: Vec<Column>, scale: IntensityScale) -> Basis {
        let n = columns.len();
        let mut gram = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                gram[i * n + j] = dot(&columns[i].values, &columns[j].values);
            }
        }
        Basis {
            neutral,
            columns,
            gram,
            scale,
            threshold: 0.12,
            sparsity: 0.01,
        }
    }

    /// The features the linear mix `coefficients` predicts.
    pub fn predict(&self, coefficients: &[f32]) -> Vec<f32> {
        let len = self.columns.first().map_or(0, |c| c.values.len());
        let mut out = vec![0.0f32; len];
        for (c, col) in coefficients.iter().zip(&self.columns) {
            if *c != 0.0 {
                for (o, v) in out.iter_mut().zip(&col.values) {
                    *o += c * v;
                }
            }
        }
        out
    }

    /// The AUs of a frame whose features (against the subject's neutral) are `features`.
    pub fn analyse(&self, features: &Features) -> Analysis {
        self.analyse_values(&self.values(features))
    }

    /// The feature vector of a frame's features in this basis (weighted as the rig's own).
    pub fn values(&self, features: &Features) -> Vec<f32> {
        self.neutral.values(&features.motion)
    }

    /// [`Basis::analyse`] on a feature vector.
    pub fn analyse_values(&self, values: &[f32]) -> Analysis {
        let n = self.columns.len();
        let b: Vec<f64> = self.columns.iter().map(|c| dot(&c.values, values)).collect();
        // The L1 weight of each column in proportion to its norm (the lasso of unit columns):
        // a score costs what the motion it explains is worth, whichever AU it is.
        let mean_norm = (0..n).map(|i| self.gram[i * n + i].sqrt()).sum::<f64>() / n.max(1) as f64;
        let lambda = f64::from(self.sparsity) * mean_norm;
        // Box-constrained, L1-penalised least squares by cyclic coordinate descent on the normal
        // equations (a few dozen columns: exact to the tolerance in well under a millisecond).
        let mut c = vec![0.0f64; n];
        for _ in 0..500 {
            let mut change = 0.0f64;
            for j in 0..n {
                let g = self.gram[j * n + j];
                if g <= 0.0 {
                    continue;
                }
                let others: f64 = (0..n).filter(|&k| k != j).map(|k| self.gram[j * n + k] * c[k]).sum();
                let v = ((b[j] - others - lambda * g.sqrt()) / g).clamp(0.0, 1.5);
                change = change.max((v - c[j]).abs());
                c[j] = v;
            }
            if change < 1e-6 {
                break;
            }
        }
        self.interpret(c.iter().map(|&v| v as f32).collect(), values)
    }

    /// The analysis that `coefficients` (one per column, e.g. smoothed over frames) make of
    /// features `values`: each read back through its column's response, reported as
    /// [`Basis::analyse`] does.
    pub fn interpret(&self, coefficients: Vec<f32>, values: &[f32]) -> Analysis {
        let predicted = self.predict(&coefficients);
        let norm = dot(values, values).sqrt();
        let residual = if norm > 0.0 {
            let r: f64 = values
                .iter()
                .zip(&predicted)
                .map(|(f, p)| (f64::from(*f) - f64::from(*p)).powi(2))
                .sum();
            (r.sqrt() / norm) as f32
        } else {
            0.0
        };
        let activation: Vec<f32> = coefficients
            .iter()
            .zip(&self.columns)
            .map(|(&k, col)| activation_of(k, &col.response))
            .collect();
        let intensities = self.report(&activation);
        let notation = intensities.to_au_set(&self.scale).unwrap_or_default();
        Analysis {
            coefficients,
            intensities,
            notation,
            residual,
        }
    }

    /// The intensity scale its reports are lettered with.
    pub fn scale(&self) -> &IntensityScale {
        &self.scale
    }

    /// The intensities to report from each column's activation: sides that agree (within a
    /// factor of two) become one bilateral score, weaker than [`Basis::threshold`] is absent, and
    /// of scores FACS does not allow together (26 and 27, 24 and 25, 5 and 45, ...) the stronger stays.
    fn report(&self, activation: &[f32]) -> AuIntensities {
        // Each AU's strength on each side: its bilateral column's plus that side's own.
        let mut sides: Vec<(ActionUnit, bool, [f32; 2])> = Vec::new();
        for (col, &a) in self.columns.iter().zip(activation) {
            if sides.last().is_none_or(|s| s.0 != col.au) {
                sides.push((col.au, false, [0.0; 2]));
            }
            let Some(entry) = sides.last_mut() else { continue };
            match col.laterality {
                Laterality::Right => {
                    entry.1 = true;
                    entry.2[0] += a;
                }
                Laterality::Left => {
                    entry.1 = true;
                    entry.2[1] += a;
                }
                _ => {
                    entry.2[0] += a;
                    entry.2[1] += a;
                }
            }
        }
        let mut candidates: Vec<(ActionUnit, Laterality, f32)> = Vec::new();
        for (au, sided, [r, l]) in sides {
            let (lo, hi) = (r.min(l).min(1.0), r.max(l).min(1.0));
            if hi < self.threshold {
                continue;
            }
            if !sided || lo >= 0.5 * hi {
                candidates.push((au, Laterality::Both, 0.5 * (lo + hi)));
            } else if r > l {
                candidates.push((au, Laterality::Right, hi));
            } else {
                candidates.push((au, Laterality::Left, hi));
            }
        }
        candidates.sort_by(|a, b| b.2.total_cmp(&a.2));
        let mut set = AuSet::new();
        let mut out = AuIntensities::new();
        for (au, lat, v) in candidates {
            let Some(letter) = self.scale.letter(v) else { continue };
            if set.try_insert(AuScore::new(au).on(lat).at(letter)).is_ok() {
                out.set(au, lat, v);
            }
        }
        out
    }
}

/// The activation whose response is coefficient `k` (piecewise linear through the measured
/// points, made monotone; beyond activation 1 it goes on at the last slope, capped at 1).
fn activation_of(k: f32, response: &[f32; 3]) -> f32 {
    let r1 = response[1].clamp(1e-3, 1.0 - 1e-3);
    let r = [0.0, r1, 1.0];
    if k <= 0.0 {
        return 0.0;
    }
    for s in 0..2 {
        if k <= r[s + 1] || s == 1 {
            let t = (k - r[s]) / (r[s + 1] - r[s]);
            return (RESPONSE_AT[s] + t * (RESPONSE_AT[s + 1] - RESPONSE_AT[s])).min(1.0);
        }
    }
    1.0
}
