//! Fitting the rig to the subject: the generated head's proportions chosen so that its neutral,
//! drawn and read by the face mesh, has the subject's neutral landmarks (the shape of the head),
//! before the basis is learned on it.

use face::HeadParams;
use face_render::{FaceAssets, FaceRenderer, FaceStyle, View};
use tension_render::RenderConfig;

use crate::{FaceModels, MESH_POINTS, Neutral, SYNTH_SIDE, Similarity, SynthError, Tracker};

/// What fitting the head found.
#[derive(Debug, Clone)]
pub struct HeadFit {
    /// The fitted proportions.
    pub params: HeadParams,
    /// Root-mean-square landmark distance from the subject's neutral, in its eye widths, of the
    /// average head and of the fitted one.
    pub error: [f32; 2],
    /// Heads drawn.
    pub drawings: usize,
}

type Knob = (&'static str, fn(&mut HeadParams) -> &mut f32);

/// The proportions a front view shows: the face's widths, the eyes, the nose, the mouth and the
/// lower face's heights.
const KNOBS: [Knob; 11] = [
    ("face_width", |p| &mut p.face_width),
    ("jaw_width", |p| &mut p.jaw_width),
    ("chin_width", |p| &mut p.chin_width),
    ("brow_height", |p| &mut p.brow_height),
    ("intercanthal_width", |p| &mut p.intercanthal_width),
    ("biocular_width", |p| &mut p.biocular_width),
    ("nose_length", |p| &mut p.nose_length),
    ("nose_width", |p| &mut p.nose_width),
    ("mouth_width", |p| &mut p.mouth_width),
    ("upper_lip_height", |p| &mut p.upper_lip_height),
    ("lower_face_height", |p| &mut p.lower_face_height),
];

/// How far from the average head a proportion may go (a factor either way).
const RANGE: f32 = 1.35;

/// The neutral face-mesh landmarks of the head `params` at `resolution` vertices, drawn from the
/// front as the synthesizer draws.
pub fn neutral_landmarks(
    params: &HeadParams,
    resolution: usize,
    models: &FaceModels,
) -> Result<Vec<[f32; 3]>, SynthError> {
    let head = face::generate_head(params, resolution).map_err(|e| SynthError::Rig(e.into()))?;
    let face = face::rig::rig_generated(&head)?;
    let config = RenderConfig {
        width: SYNTH_SIDE,
        height: SYNTH_SIDE,
        msaa: true,
    };
    let mut renderer = FaceRenderer::new(&face, FaceAssets::from_generated(&head), config)?;
    let img = renderer.render(&face, View::Front, FaceStyle::Shaded)?.image;
    let rgb: Vec<u8> = img.pixels().flat_map(|p| [p[0], p[1], p[2]]).collect();
    let mut tracker = Tracker::new(models.clone());
    tracker.settle = 3;
    tracker
        .track(&rgb, SYNTH_SIDE, SYNTH_SIDE)?
        .map(|t| t.points)
        .ok_or_else(|| SynthError::NoFace {
            pose: "a fitted neutral".into(),
        })
}

/// `points` aligned onto the subject's neutral (a similarity on all of them), in its eye widths.
fn aligned(points: &[[f32; 3]], subject: &Neutral) -> Option<Vec<f32>> {
    let from: Vec<[f32; 2]> = points.iter().map(|p| [p[0], p[1]]).collect();
    let to: Vec<[f32; 2]> = subject.points().iter().map(|p| [p[0], p[1]]).collect();
    let s = Similarity::fit(&from, &to)?;
    Some(
        from.iter()
            .zip(&to)
            .flat_map(|(&p, q)| {
                let r = s.apply(p);
                [(r[0] - q[0]) / subject.eye_width, (r[1] - q[1]) / subject.eye_width]
            })
            .collect(),
    )
}

fn rms(v: &[f32]) -> f32 {
    (v.iter().map(|x| x * x).sum::<f32>() / (v.len() / 2).max(1) as f32).sqrt()
}

/// Clamps each proportion into its range round the average and keeps the generator's rules
/// (jaw within the face, mouth within the jaw, nose within the mouth, eyes within the face).
fn clamp(p: &mut HeadParams) {
    let avg = HeadParams::default();
    for (_, get) in KNOBS {
        let base = *get(&mut { avg });
        let v = get(p);
        *v = v.clamp(base / RANGE, base * RANGE);
    }
    p.face_width = p.face_width.min(p.head_width + 1.0).max(p.biocular_width + 2.0);
    p.jaw_width = p.jaw_width.min(p.face_width);
    p.mouth_width = p.mouth_width.min(p.jaw_width - 2.0);
    p.nose_width = p.nose_width.min(p.mouth_width);
}

/// Fits the generated head's front proportions to a subject's neutral by damped Gauss-Newton
/// (Levenberg-Marquardt) on forward differences, `iterations` steps (each draws 12 heads).
pub fn fit_head(
    subject: &Neutral,
    models: &FaceModels,
    resolution: usize,
    iterations: usize,
    mut progress: impl FnMut(usize, usize),
) -> Result<HeadFit, SynthError> {
    if subject.points().len() != MESH_POINTS {
        return Err(SynthError::NoFace {
            pose: "the subject's neutral".into(),
        });
    }
    let total = iterations * (KNOBS.len() + 1) + 1;
    let mut drawings = 0usize;
    let mut residual = |p: &HeadParams, drawings: &mut usize| -> Result<Option<Vec<f32>>, SynthError> {
        *drawings += 1;
        progress((*drawings).min(total), total);
        if p.validate().is_err() {
            return Ok(None);
        }
        let pts = neutral_landmarks(p, resolution, models)?;
        Ok(aligned(&pts, subject))
    };
    let mut params = HeadParams::default();
    let mut r = residual(&params, &mut drawings)?.ok_or_else(|| SynthError::NoFace {
        pose: "the average head".into(),
    })?;
    let first = rms(&r);
    let mut damping = 1e-2f64;
    for _ in 0..iterations {
        let n = KNOBS.len();
        let mut jac: Vec<Vec<f32>> = Vec::with_capacity(n);
        for (_, get) in KNOBS {
            let mut q = params;
            let v = get(&mut q);
            let h = 0.03 * v.abs().max(0.5);
            *v += h;
            let col = match residual(&q, &mut drawings)? {
                Some(rq) => rq.iter().zip(&r).map(|(a, b)| (a - b) / h).collect(),
                None => vec![0.0; r.len()],
            };
            jac.push(col);
        }
        let mut jtj = vec![0.0f64; n * n];
        let mut jtr = vec![0.0f64; n];
        for i in 0..n {
            for j in 0..n {
                jtj[i * n + j] = jac[i]
                    .iter()
                    .zip(&jac[j])
                    .map(|(a, b)| f64::from(*a) * f64::from(*b))
                    .sum();
            }
            jtr[i] = -jac[i]
                .iter()
                .zip(&r)
                .map(|(a, b)| f64::from(*a) * f64::from(*b))
                .sum::<f64>();
        }
        // Try the damped step; where it does not lower the error, damp harder (twice at most).
        let mut accepted = false;
        for _ in 0..3 {
            let mut a = jtj.clone();
            let mean_diag = (0..n).map(|i| jtj[i * n + i]).sum::<f64>() / n as f64;
            for i in 0..n {
                a[i * n + i] += damping * mean_diag.max(1e-12);
            }
            let Some(step) = solve(a, jtr.clone(), n) else { break };
            let mut q = params;
            for ((_, get), dx) in KNOBS.iter().zip(&step) {
                *get(&mut q) += *dx as f32;
            }
            clamp(&mut q);
            if let Some(rq) = residual(&q, &mut drawings)?
                && rms(&rq) < rms(&r)
            {
                params = q;
                r = rq;
                damping = (damping * 0.3).max(1e-4);
                accepted = true;
                break;
            }
            damping *= 10.0;
        }
        if !accepted {
            break;
        }
    }
    progress(total, total);
    Ok(HeadFit {
        params,
        error: [first, rms(&r)],
        drawings,
    })
}

/// Solves `a x = b` (`n` x `n`, row-major) by Gaussian elimination with partial pivoting.
fn solve(mut a: Vec<f64>, mut b: Vec<f64>, n: usize) -> Option<Vec<f64>> {
    for c in 0..n {
        let piv = (c..n).max_by(|&x, &y| a[x * n + c].abs().total_cmp(&a[y * n + c].abs()))?;
        if a[piv * n + c].abs() < 1e-15 {
            return None;
        }
        for k in 0..n {
            a.swap(c * n + k, piv * n + k);
        }
        b.swap(c, piv);
        for row in c + 1..n {
            let f = a[row * n + c] / a[c * n + c];
            for k in c..n {
                a[row * n + k] -= f * a[c * n + k];
            }
            b[row] -= f * b[c];
        }
    }
    let mut x = vec![0.0f64; n];
    for c in (0..n).rev() {
        x[c] = (b[c] - (c + 1..n).map(|k| a[c * n + k] * x[k]).sum::<f64>()) / a[c * n + c];
    }
    Some(x)
}
