//! The recognizer's evaluation harness (issue 12): random AU combinations on several heads,
//! drawn with small head turns, shifts and sensor noise, read back by the tracker and the basis
//! learned on the default head. Prints per-AU F1 and intensity correlation, and frames/s of
//! tracking plus analysis.
//!
//! `cargo bench -p vision --bench recognition` (needs a Vulkan adapter; lavapipe works).
//! `EVAL_FRAMES` sets the frames per head (default 40); `TENSION_FACES_DIR` adds the ICT head;
//! `EVAL_NUISANCE=0` leaves out the head turns, shifts and noise; `EVAL_FIT=1` fits the rig to
//! each head's neutral (`vision::fit_head`) and learns its basis there.

use std::collections::BTreeMap;
use std::time::Instant;

use face_render::{FaceAssets, FaceRenderer, FaceStyle, View};
use facs::{ActionUnit, AuIntensities, Laterality};
use vision::{Basis, FaceModels, Neutral, Synthesizer, Tracker};

#[path = "../examples/common/heads.rs"]
mod heads;

/// A small deterministic generator (xorshift), so every run draws the same frames.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn unit(&mut self) -> f32 {
        (self.next() >> 40) as f32 / (1u64 << 24) as f32
    }
    fn pick<T: Copy>(&mut self, v: &[T]) -> T {
        v[(self.next() % v.len() as u64) as usize]
    }
}

/// Shifts the image by (dx, dy) pixels (edge pixels repeated) and adds noise of `sigma` levels.
fn disturb(img: &image::RgbaImage, dx: i64, dy: i64, sigma: f32, rng: &mut Rng) -> Vec<u8> {
    let (w, h) = img.dimensions();
    let mut out = Vec::with_capacity((w * h * 3) as usize);
    for y in 0..h as i64 {
        for x in 0..w as i64 {
            let p = img.get_pixel(
                (x - dx).clamp(0, w as i64 - 1) as u32,
                (y - dy).clamp(0, h as i64 - 1) as u32,
            );
            for c in 0..3 {
                // Sum of uniforms: close enough to Gaussian sensor noise.
                let n = (rng.unit() + rng.unit() + rng.unit() - 1.5) * 2.0 * sigma;
                out.push((f32::from(p[c]) + n).round().clamp(0.0, 255.0) as u8);
            }
        }
    }
    out
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    tension_render::quiet_headless_vulkan();
    let per_head: usize = std::env::var("EVAL_FRAMES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(40);
    // `EVAL_NUISANCE=0` draws the frames without head turns, shifts and noise.
    let nuisance = std::env::var("EVAL_NUISANCE").map_or(1.0f32, |s| if s == "0" { 0.0 } else { 1.0 });
    let models = FaceModels::load()?;
    let heads = heads::heads(3)?;
    let t = Instant::now();
    let mut synth = Synthesizer::new(heads[0].1.clone(), heads[0].2.clone(), models.clone())?;
    let basis = Basis::learn(&mut synth, |_, _| {})?;
    println!(
        "basis: {} columns learned on the default head in {:.1} s",
        basis.columns.len(),
        t.elapsed().as_secs_f64()
    );
    let mut aus: Vec<ActionUnit> = basis.columns.iter().map(|c| c.au).collect();
    aus.dedup();
    let sided: Vec<ActionUnit> = basis
        .columns
        .iter()
        .filter(|c| c.laterality == Laterality::Right)
        .map(|c| c.au)
        .collect();
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    // Per AU: true positives, false positives, false negatives, and (truth, estimate) pairs.
    let mut counts: BTreeMap<u8, [usize; 3]> = BTreeMap::new();
    let mut pairs: BTreeMap<u8, Vec<(f32, f32)>> = BTreeMap::new();
    let mut analysis_seconds = 0.0;
    let mut analysed = 0usize;
    for (name, face, assets) in &heads {
        let config = tension_render::RenderConfig {
            width: 640,
            height: 480,
            msaa: false,
        };
        let mut renderer = FaceRenderer::new(face, assets.clone(), config)?;
        let mut tracker = Tracker::new(models.clone());
        let img = renderer.render(face, View::Front, FaceStyle::Shaded)?.image;
        let neutral_rgb = disturb(&img, 0, 0, 0.0, &mut rng);
        let neutral =
            Neutral::new(&tracker.track(&neutral_rgb, 640, 480)?.ok_or("no neutral face")?.points).ok_or("neutral")?;
        // `EVAL_FIT=1`: the rig fitted to this head's neutral first, its own basis learned.
        let fitted;
        let basis = if std::env::var("EVAL_FIT").is_ok_and(|s| s == "1") {
            let fit = vision::fit_head(&neutral, &models, 7000, 4, |_, _| {})?;
            let h = face::generate_head(&fit.params, 7000)?;
            let f = face::rig::rig_generated(&h)?;
            let mut s = Synthesizer::new(f, FaceAssets::from_generated(&h), models.clone())?;
            fitted = Basis::learn(&mut s, |_, _| {})?;
            println!(
                "{name}: rig fitted (landmark error {:.4} -> {:.4} eye widths)",
                fit.error[0], fit.error[1]
            );
            &fitted
        } else {
            &basis
        };
        let mut head_counts = [0usize; 3];
        for _ in 0..per_head {
            // One to three AUs, intensities A-E, one side or both where the rig has sides.
            let mut truth = AuIntensities::new();
            for _ in 0..1 + rng.next() % 3 {
                let au = rng.pick(&aus);
                let lat = if sided.contains(&au) && rng.unit() < 0.3 {
                    rng.pick(&[Laterality::Left, Laterality::Right])
                } else {
                    Laterality::Both
                };
                let level = rng.pick(&[0.1f32, 0.25, 0.5, 0.8, 1.0]);
                truth.set(au, lat, level);
            }
            let Ok(set) = truth.to_au_set(face.intensity_scale()) else {
                continue;
            };
            // The nuisances: a small head turn (AU 51/52 and 53/54 at A-B), shifts, noise.
            let mut posed = face.clone();
            let mut with_head = truth.clone();
            let turn = rng.pick(&[51u8, 52, 53, 54]);
            with_head.set(
                ActionUnit::new(turn).ok_or("AU")?,
                Laterality::Both,
                nuisance * (0.1 + 0.15 * rng.unit()),
            );
            let (m, r) = posed.status_for_intensities(&with_head);
            posed.apply_status(&m, &r, |_, _| {})?;
            let img = renderer.render(&posed, View::Front, FaceStyle::Shaded)?.image;
            let (dx, dy) = ((rng.next() % 21) as i64 - 10, (rng.next() % 21) as i64 - 10);
            let k = nuisance as i64;
            let rgb = disturb(&img, k * dx, k * dy, 3.0 * nuisance, &mut rng);
            let t = Instant::now();
            let Some(found) = tracker.track(&rgb, 640, 480)? else {
                for s in set.iter() {
                    counts.entry(s.au.number()).or_default()[2] += 1;
                }
                continue;
            };
            let Some(features) = neutral.features(&found.points) else {
                continue;
            };
            let got = basis.analyse(&features);
            analysis_seconds += t.elapsed().as_secs_f64();
            analysed += 1;
            for &au in &aus {
                let (tv, gv) = (truth.max_either_side(au), got.intensities.max_either_side(au));
                let c = counts.entry(au.number()).or_default();
                let h = &mut head_counts;
                match (tv > 0.0, gv > 0.0) {
                    (true, true) => {
                        c[0] += 1;
                        h[0] += 1;
                    }
                    (false, true) => {
                        c[1] += 1;
                        h[1] += 1;
                    }
                    (true, false) => {
                        c[2] += 1;
                        h[2] += 1;
                    }
                    (false, false) => {}
                }
                pairs.entry(au.number()).or_default().push((tv, gv));
            }
        }
        let f1 = 2.0 * head_counts[0] as f64 / (2 * head_counts[0] + head_counts[1] + head_counts[2]).max(1) as f64;
        println!(
            "{name}: pooled F1 {f1:.2} over {per_head} frames ({} true, {} false positives, {} missed)",
            head_counts[0], head_counts[1], head_counts[2]
        );
    }
    println!("\n| AU | F1 | intensity r | frames with it |\n|---|---|---|---|");
    let (mut f1s, mut rs) = (Vec::new(), Vec::new());
    for (au, [tp, fp, fnn]) in &counts {
        if tp + fnn == 0 {
            continue;
        }
        let f1 = 2.0 * *tp as f64 / (2 * tp + fp + fnn) as f64;
        let p = &pairs[au];
        let n = p.len() as f64;
        let (mt, mg) = (
            p.iter().map(|x| f64::from(x.0)).sum::<f64>() / n,
            p.iter().map(|x| f64::from(x.1)).sum::<f64>() / n,
        );
        let cov: f64 = p.iter().map(|x| (f64::from(x.0) - mt) * (f64::from(x.1) - mg)).sum();
        let vt: f64 = p.iter().map(|x| (f64::from(x.0) - mt).powi(2)).sum();
        let vg: f64 = p.iter().map(|x| (f64::from(x.1) - mg).powi(2)).sum();
        let r = if vt > 0.0 && vg > 0.0 {
            cov / (vt * vg).sqrt()
        } else {
            0.0
        };
        f1s.push(f1);
        rs.push(r);
        println!("| {au} | {f1:.2} | {r:.2} | {} |", tp + fnn);
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    println!(
        "\nmean over {} AUs: F1 {:.2}, intensity r {:.2}",
        f1s.len(),
        mean(&f1s),
        mean(&rs)
    );
    println!(
        "tracking + analysis: {:.1} frames/s at 640 x 480 ({analysed} frames)",
        analysed as f64 / analysis_seconds.max(1e-9)
    );
    Ok(())
}
