//! Evaluation probe: learns the basis on one head, then recognises front renders of AU sets on
//! that head, on the other generated presets (`PRESETS=1`) and on the ICT head (when
//! `TENSION_FACES_DIR` is set), printing truth beside what was found.
//!
//! `cargo run --release -p vision --example eval_renders -- 1E 12E 1+2E ...`; `LEARN_ON=NAME`
//! learns on another of the heads; `SYNTH_SIDE`, `SYNTH_MSAA` set the learning drawings;
//! `SPARSITY`, `THRESHOLD` the solve.

use face_render::{FaceAssets, FaceRenderer, FaceStyle, View};
use facs::AuSet;
use std::time::Instant;
use vision::{Basis, FaceModels, Neutral, Synthesizer, Tracker};

#[path = "common/heads.rs"]
mod heads;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let sets: Vec<String> = std::env::args().skip(1).collect();
    let models = FaceModels::load()?;
    // The average head ("default") first; the other presets with `PRESETS=1`.
    let presets = if std::env::var("PRESETS").is_ok_and(|s| s == "1") {
        usize::MAX
    } else {
        1
    };
    let mut heads = heads::heads(presets)?;
    heads[0].0 = "default".into();
    let side: u32 = std::env::var("SYNTH_SIDE")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(320);
    let msaa = std::env::var("SYNTH_MSAA").map(|s| s == "1").unwrap_or(true);
    let config = tension_render::RenderConfig {
        width: side,
        height: side,
        msaa,
    };
    let learn_on = std::env::var("LEARN_ON")
        .ok()
        .and_then(|n| heads.iter().position(|h| h.0 == n))
        .unwrap_or(0);
    let t = Instant::now();
    let mut synth = Synthesizer::with_config(
        heads[learn_on].1.clone(),
        heads[learn_on].2.clone(),
        models.clone(),
        config,
    )?;
    let basis = Basis::learn(&mut synth, |_, _| {})?;
    println!(
        "learned {} columns on {} in {:.1} s",
        basis.columns.len(),
        heads[learn_on].0,
        t.elapsed().as_secs_f64()
    );
    for (name, face, assets) in heads {
        let config = tension_render::RenderConfig {
            width: 512,
            height: 512,
            msaa: false,
        };
        let mut renderer = FaceRenderer::new(&face, assets, config)?;
        let mut tracker = Tracker::new(models.clone());
        tracker.settle = 3;
        let mut start: Option<vision::FaceCrop> = None;
        let mut track =
            |f: &face::rig::Face, renderer: &mut FaceRenderer| -> Result<Vec<[f32; 3]>, Box<dyn std::error::Error>> {
                let img = renderer.render(f, View::Front, FaceStyle::Shaded)?.image;
                let rgb: Vec<u8> = img.pixels().flat_map(|p| [p[0], p[1], p[2]]).collect();
                if let Some(c) = start {
                    tracker.follow_from(c);
                }
                let pts = tracker.track(&rgb, 512, 512)?.ok_or("no face")?.points;
                if start.is_none() {
                    start = vision::FaceCrop::from_landmarks(&pts);
                }
                Ok(pts)
            };
        let neutral = Neutral::new(&track(&face, &mut renderer)?).ok_or("neutral")?;
        // The noise floor: the neutral again, and the basis's own neutral against it.
        let again = neutral.features(&track(&face, &mut renderer)?).ok_or("features")?;
        let cross = neutral.features(basis.neutral.points()).ok_or("features")?;
        let norm = |v: &[[f32; 3]]| {
            v.iter()
                .map(|x| x[0] * x[0] + x[1] * x[1] + x[2] * x[2])
                .sum::<f32>()
                .sqrt()
        };
        let e = basis
            .columns
            .iter()
            .map(|c| c.values.iter().map(|x| x * x).sum::<f32>().sqrt())
            .sum::<f32>()
            / basis.columns.len() as f32;
        let mut basis = basis.clone();
        if std::env::var("FIT").is_ok_and(|s| s == "1") {
            let t = Instant::now();
            let fit = vision::fit_head(&neutral, &models, 7000, 4, |_, _| {})?;
            println!(
                "{name}: head fitted in {:.1} s, {} drawings, landmark error {:.4} -> {:.4} eye widths",
                t.elapsed().as_secs_f64(),
                fit.drawings,
                fit.error[0],
                fit.error[1]
            );
            println!("{:?}", fit.params);
            let h = face::generate_head(&fit.params, 7000)?;
            let f = face::rig::rig_generated(&h)?;
            let mut s = Synthesizer::with_config(f, FaceAssets::from_generated(&h), models.clone(), config)?;
            basis = Basis::learn(&mut s, |_, _| {})?;
        }
        if let Some(v) = std::env::var("SPARSITY").ok().and_then(|s| s.parse().ok()) {
            basis.sparsity = v;
        }
        if let Some(v) = std::env::var("THRESHOLD").ok().and_then(|s| s.parse().ok()) {
            basis.threshold = v;
        }

        println!(
            "{name}: neutral again {:.4}, basis neutral vs this {:.4}, mean column {:.4}",
            norm(&again.motion),
            norm(&cross.motion),
            e
        );
        let mut hits = 0;
        for s in &sets {
            let set = AuSet::parse(s)?;
            let mut posed = face.clone();
            let (m, r) = posed.status_for(&set);
            posed.apply_status(&m, &r, |_, _| {})?;
            let pts = track(&posed, &mut renderer)?;
            let f = neutral.features(&pts).ok_or("features")?;
            let a = basis.analyse(&f);
            let ok = a.notation.to_string() == set.to_string();
            hits += usize::from(ok);
            println!(
                "{name:8} {:>14} -> {:<24} residual {:.2} {}",
                set.to_string(),
                a.notation.to_string(),
                a.residual,
                if ok { "ok" } else { "" }
            );
        }
        println!("{name}: {hits}/{} exact", sets.len());
    }
    Ok(())
}
