//! The seed paper's Fig. 4 series on a face: neutral shaded, neutral with muscles (front and
//! profile), R1, 1, R2, 2, 4, 2+4, R6, 4+6, and neutral and 4 from below the chin, every action at
//! intensity E (maximum) so that it reads clearly; each a PNG, plus a labelled contact sheet.

use std::path::{Path, PathBuf};

use face::Face;
use facs::{AuSet, MuscleStatus, RigidStatus};
use rayon::prelude::*;

use crate::error::AnimateError;
use crate::pipeline::{FrameJob, FrameOutputs, export_frames, landmarks_json, write_atomic};
use face_render::{FacePose, FaceRenderer, FaceStyle, SheetLayout, View, contact_sheet};

/// One panel of the figure.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Panel {
    /// Its letter in the sheet (a, b, ...).
    pub letter: char,
    /// FACS notation posed from neutral (empty: neutral).
    pub aus: &'static str,
    /// Camera preset.
    pub view: View,
    /// Drawing style.
    pub style: FaceStyle,
    /// What the label says after the letter.
    pub caption: &'static str,
    /// File name stem (`fig4d_R1E` is written as `fig4d_R1E.png`).
    pub stem: &'static str,
}

const fn panel(
    letter: char,
    aus: &'static str,
    view: View,
    style: FaceStyle,
    caption: &'static str,
    stem: &'static str,
) -> Panel {
    Panel {
        letter,
        aus,
        view,
        style,
        caption,
        stem,
    }
}

/// The panels, in order.
pub const PANELS: [Panel; 13] = [
    panel('a', "", View::Front, FaceStyle::Shaded, "NEUTRAL", "fig4a_neutral"),
    panel(
        'b',
        "",
        View::Front,
        FaceStyle::Muscles,
        "NEUTRAL MUSCLES",
        "fig4b_neutral_muscles",
    ),
    panel(
        'c',
        "",
        View::Profile,
        FaceStyle::Muscles,
        "MUSCLES PROFILE",
        "fig4c_neutral_muscles_profile",
    ),
    panel('d', "R1E", View::Front, FaceStyle::Shaded, "R1E", "fig4d_R1E"),
    panel('e', "1E", View::Front, FaceStyle::Shaded, "1E", "fig4e_1E"),
    panel('f', "R2E", View::Front, FaceStyle::Shaded, "R2E", "fig4f_R2E"),
    panel('g', "2E", View::Front, FaceStyle::Shaded, "2E", "fig4g_2E"),
    panel('h', "4E", View::Front, FaceStyle::Shaded, "4E", "fig4h_4E"),
    panel('i', "2E+4E", View::Front, FaceStyle::Shaded, "2E+4E", "fig4i_2E_4E"),
    panel('j', "R6E", View::Front, FaceStyle::Shaded, "R6E", "fig4j_R6E"),
    panel('k', "4E+6E", View::Front, FaceStyle::Shaded, "4E+6E", "fig4k_4E_6E"),
    panel(
        'l',
        "",
        View::Chin,
        FaceStyle::Shaded,
        "NEUTRAL CHIN",
        "fig4l_chin_neutral",
    ),
    panel('m', "4E", View::Chin, FaceStyle::Shaded, "4E CHIN", "fig4m_chin_4E"),
];

/// The label drawn under a panel, e.g. `(D) R1E`.
pub fn label(p: &Panel) -> String {
    format!("({}) {}", p.letter.to_ascii_uppercase(), p.caption)
}

/// A posed AU set: its notation, what is drawn, and its status.
type Posed<'a> = (&'a str, FacePose, MuscleStatus, RigidStatus);

/// What [`render_fig4`] wrote.
#[derive(Clone, Debug)]
pub struct Fig4Output {
    /// The panels' PNGs, in order.
    pub panels: Vec<PathBuf>,
    /// The contact sheet.
    pub sheet: PathBuf,
    /// The landmarks' pixel positions per panel (`fig4_landmarks2d.json`).
    pub landmarks: PathBuf,
}

/// Poses each distinct AU set of the figure from `neutral` (in parallel, on clones), draws every
/// panel with `renderers` (one render thread each) into `dir`, then writes the sheet at `sheet` and `fig4_landmarks2d.json`.
pub fn render_fig4(
    neutral: &Face,
    renderers: &mut [FaceRenderer],
    dir: &Path,
    sheet: &Path,
    progress: &(dyn Fn() + Sync),
) -> Result<Fig4Output, AnimateError> {
    let mut sets: Vec<&str> = PANELS.iter().map(|p| p.aus).collect();
    sets.sort();
    sets.dedup();
    let poses: Vec<Result<Posed<'_>, AnimateError>> = sets
        .par_iter()
        .map(|&aus| {
            let mut face = neutral.clone();
            if !aus.is_empty() {
                let set = AuSet::parse(aus).map_err(|source| AnimateError::Notation {
                    what: format!("Fig. 4 panel `{aus}`"),
                    source,
                })?;
                let (m, r) = face.status_for(&set);
                face.apply_status(&m, &r, |_, _| {})?;
            }
            Ok((
                aus,
                FacePose::capture(&face),
                face.muscle_status().clone(),
                *face.rigid_status(),
            ))
        })
        .collect();
    let poses = poses.into_iter().collect::<Result<Vec<_>, _>>()?;
    std::fs::create_dir_all(dir).map_err(|e| AnimateError::Write {
        path: dir.to_path_buf(),
        source: e.into(),
    })?;
    let outputs = FrameOutputs {
        png_dir: Some(dir.to_path_buf()),
        keep_images: true,
        ..FrameOutputs::default()
    };
    let report = export_frames(renderers, &outputs, progress, |sink| {
        for (index, p) in PANELS.iter().enumerate() {
            let Some((_, pose, m, r)) = poses.iter().find(|(a, ..)| *a == p.aus) else {
                continue;
            };
            let job = FrameJob {
                index,
                name: format!("{}.png", p.stem),
                view: p.view,
                style: p.style,
                pose: pose.clone(),
                muscles: m.clone(),
                rigid: *r,
            };
            if !sink.send(job) {
                break;
            }
        }
        Ok(())
    })?;
    let cells: Vec<(image::RgbaImage, String)> = report.images.iter().cloned().zip(PANELS.iter().map(label)).collect();
    let size = renderers.first().map(|r| r.size()).unwrap_or_default();
    let cell_width = (size.x / 2).clamp(96, 320);
    let img = contact_sheet(&cells, SheetLayout::for_count(cells.len(), cell_width));
    tension_render::save_png_atomic(&img, sheet).map_err(|e| AnimateError::Write {
        path: sheet.to_path_buf(),
        source: e.into(),
    })?;
    let mut json: serde_json::Value =
        serde_json::from_str(&landmarks_json(size.x, size.y, View::Front, &report.landmarks_px)).unwrap_or_default();
    if let Some(frames) = json.get_mut("frames").and_then(|f| f.as_array_mut()) {
        for (f, p) in frames.iter_mut().zip(PANELS.iter()) {
            f["file"] = format!("{}.png", p.stem).into();
            f["view"] = p.view.name().into();
            f["aus"] = p.aus.into();
        }
    }
    if let Some(obj) = json.as_object_mut() {
        obj.remove("view");
    }
    let landmarks = dir.join("fig4_landmarks2d.json");
    write_atomic(
        &landmarks,
        serde_json::to_string_pretty(&json).unwrap_or_default().as_bytes(),
    )?;
    Ok(Fig4Output {
        panels: report.written,
        sheet: sheet.to_path_buf(),
        landmarks,
    })
}
