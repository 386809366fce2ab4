//! `recognize`: FACS action units from camera frames, against the subject's neutral.
//!
//! Frames come as image files, folders of them, or a Y4M stream on stdin. Each frame's face is
//! found and followed (MediaPipe's face detector and face mesh), registered onto the neutral, and
//! explained as a mix of what the rig's AUs do when drawn (analysis by synthesis). One line per
//! frame, `NAME: NOTATION`; an OpenFace 2.x CSV that `animate --timeline` plays; overlays.

use std::io::{BufReader, IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, anyhow, bail};
use clap::Parser;
use face_render::FaceAssets;
use facs::{OpenFaceFrame, OpenFaceRecording};
use indicatif::{ProgressBar, ProgressStyle};
use vision::{Analysis, Basis, FaceModels, Neutral, Similarity, Synthesizer, Tracker, Y4mReader};

#[derive(Parser, Debug)]
#[command(
    name = "recognize",
    version,
    about = "FACS action units from camera frames, against the subject's neutral: one line per frame (`NAME: NOTATION`), an OpenFace CSV, overlays.",
    after_help = "Examples:\n  recognize frames/ --csv aus.csv\n  recognize --neutral neutral.png smile.png frown.png\n  ffmpeg -i clip.mp4 -f yuv4mpegpipe - | recognize --neutral auto - --csv clip.csv"
)]
struct Args {
    /// Frames: image files (PNG, JPEG), folders of them (read in name order), or `-` for a
    /// YUV4MPEG2 stream on stdin (`ffmpeg -i clip.mp4 -f yuv4mpegpipe -`)
    #[arg(required = true)]
    frames: Vec<PathBuf>,

    /// The subject's neutral: an image file, or `auto` (each landmark's median over the clip,
    /// as OpenFace normalises a person). Default: the first frame (`--neutral-frame 0`)
    #[arg(long, value_name = "IMAGE|auto", conflicts_with = "neutral_frame")]
    neutral: Option<String>,

    /// The neutral is frame K of the clip (from 0)
    #[arg(long, value_name = "K")]
    neutral_frame: Option<usize>,

    /// Also write an OpenFace 2.x CSV (frame, timestamp, confidence, success, x_0..x_67,
    /// y_0..y_67, AUxx_r, AUxx_c) that `animate --timeline` plays
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,

    /// Also write each frame with its landmarks and AUs drawn on it into DIR (PNG)
    #[arg(long, value_name = "DIR")]
    overlay: Option<PathBuf>,

    /// Frames per second of image sequences (a Y4M stream gives its own), for the CSV's timestamps
    #[arg(long, default_value_t = 25.0)]
    fps: f64,

    /// Re-render each frame's candidate on the rig and correct it once (slower, better where AUs
    /// mask or add to each other)
    #[arg(long)]
    refine: bool,

    /// Median window over frames of each AU's solved strength (1: none)
    #[arg(long, default_value_t = 3, value_name = "FRAMES")]
    smooth: usize,

    /// Least activation (0-1) reported as present
    #[arg(long, default_value_t = 0.12)]
    threshold: f32,

    /// Fit the generated head's proportions to the subject's neutral landmarks first and learn
    /// the AUs on that head (about 20 s more)
    #[arg(long)]
    fit_head: bool,

    /// Vertex count of the default head the AUs are learned on
    #[arg(long, default_value_t = 7000)]
    resolution: usize,

    /// Print nothing but the frames' lines and errors
    #[arg(short, long)]
    quiet: bool,
}

/// One frame of the clip after tracking.
struct Frame {
    name: String,
    points: Option<Vec<[f32; 3]>>,
    presence: f32,
    /// Why the frame has no face, when it has none.
    problem: Option<String>,
}

fn bar(len: usize, what: &str, quiet: bool) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::new(len as u64);
    pb.set_style(
        ProgressStyle::with_template("{msg:>10} [{bar:30}] {pos}/{len} {elapsed_precise}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    pb.set_message(what.to_string());
    pb
}

fn is_image(p: &Path) -> bool {
    p.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| matches!(e.to_ascii_lowercase().as_str(), "png" | "jpg" | "jpeg"))
}

/// The image files the arguments name, folders expanded in name order.
fn image_files(args: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for a in args {
        if a.is_dir() {
            let mut inside: Vec<PathBuf> = std::fs::read_dir(a)
                .with_context(|| format!("reading the folder {}", a.display()))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.is_file() && is_image(p))
                .collect();
            if inside.is_empty() {
                bail!("the folder {} has no PNG or JPEG frames", a.display());
            }
            inside.sort();
            out.extend(inside);
        } else {
            out.push(a.clone());
        }
    }
    Ok(out)
}

fn load_rgb(path: &Path) -> Result<(Vec<u8>, u32, u32)> {
    let img = image::open(path)
        .with_context(|| format!("reading {}", path.display()))?
        .to_rgb8();
    let (w, h) = img.dimensions();
    Ok((img.into_raw(), w, h))
}

/// A clip after tracking.
struct Clip {
    frames: Vec<Frame>,
    fps: f64,
    /// Each frame's RGB where overlays are drawn (else `None`).
    images: Vec<Option<Vec<u8>>>,
    /// The frames' size, pixels.
    size: (u32, u32),
}

/// Tracks every frame; frames that cannot be read or show no face are kept with their problem.
fn track_all(args: &Args, tracker: &mut Tracker, keep_images: bool) -> Result<Clip> {
    let mut frames = Vec::new();
    let mut kept = Vec::new();
    let mut size: Option<(u32, u32)> = None;
    let mut push = |frames: &mut Vec<Frame>,
                    name: String,
                    rgb: Result<(Vec<u8>, u32, u32)>,
                    tracker: &mut Tracker,
                    kept: &mut Vec<Option<Vec<u8>>>|
     -> Result<()> {
        let frame = match rgb {
            Err(e) => {
                tracker.reset();
                kept.push(None);
                Frame {
                    name,
                    points: None,
                    presence: 0.0,
                    problem: Some(format!("{e:#}")),
                }
            }
            Ok((rgb, w, h)) => {
                let first = *size.get_or_insert((w, h));
                if first != (w, h) {
                    kept.push(None);
                    Frame {
                        name,
                        points: None,
                        presence: 0.0,
                        problem: Some(format!(
                            "its size {w} x {h} is not the clip's {} x {}",
                            first.0, first.1
                        )),
                    }
                } else {
                    let found = tracker.track(&rgb, w, h)?;
                    kept.push(keep_images.then_some(rgb));
                    match found {
                        Some(t) => Frame {
                            name,
                            points: Some(t.points),
                            presence: t.presence,
                            problem: None,
                        },
                        None => Frame {
                            name,
                            points: None,
                            presence: 0.0,
                            problem: Some("no face found".into()),
                        },
                    }
                }
            }
        };
        frames.push(frame);
        Ok(())
    };
    let fps;
    if args.frames.len() == 1 && args.frames[0] == Path::new("-") {
        let stdin = std::io::stdin();
        let mut reader = Y4mReader::new(BufReader::new(stdin.lock())).context("reading the Y4M stream on stdin")?;
        fps = f64::from(reader.fps.0) / f64::from(reader.fps.1);
        let (w, h) = (reader.width, reader.height);
        let pb = bar(0, "tracking", args.quiet);
        let mut i = 0usize;
        while let Some(rgb) = reader
            .next_frame()
            .with_context(|| format!("frame {i} of the Y4M stream"))?
        {
            push(
                &mut frames,
                format!("frame_{i:04}"),
                Ok((rgb, w, h)),
                tracker,
                &mut kept,
            )?;
            i += 1;
            pb.inc(1);
        }
        pb.finish_and_clear();
    } else {
        if args.frames.iter().any(|p| p == Path::new("-")) {
            bail!("`-` (a Y4M stream on stdin) cannot be mixed with files");
        }
        if !(args.fps.is_finite() && args.fps > 0.0) {
            bail!("--fps must be a number above 0, not {}", args.fps);
        }
        fps = args.fps;
        let files = image_files(&args.frames)?;
        let pb = bar(files.len(), "tracking", args.quiet);
        for f in &files {
            let name = f
                .file_name()
                .map_or_else(|| f.display().to_string(), |n| n.to_string_lossy().into_owned());
            push(&mut frames, name, load_rgb(f), tracker, &mut kept)?;
            pb.inc(1);
        }
        pb.finish_and_clear();
    }
    Ok(Clip {
        frames,
        fps,
        images: kept,
        size: size.unwrap_or((0, 0)),
    })
}

/// Each landmark's median over the frames, after registering each onto the first with a face.
fn median_neutral(frames: &[Frame]) -> Option<Vec<[f32; 3]>> {
    let with: Vec<&Vec<[f32; 3]>> = frames.iter().filter_map(|f| f.points.as_ref()).collect();
    let first = *with.first()?;
    let registered: Vec<Vec<[f32; 3]>> = with
        .iter()
        .filter_map(|p| {
            let s = Similarity::register(p, first)?;
            Some(
                p.iter()
                    .map(|q| {
                        let [x, y] = s.apply([q[0], q[1]]);
                        [x, y, q[2] * s.scale()]
                    })
                    .collect(),
            )
        })
        .collect();
    if registered.is_empty() {
        return None;
    }
    let mut out = vec![[0.0f32; 3]; first.len()];
    let mut column = Vec::with_capacity(registered.len());
    for (i, o) in out.iter_mut().enumerate() {
        for (k, v) in o.iter_mut().enumerate() {
            column.clear();
            column.extend(registered.iter().map(|p| p[i][k]));
            column.sort_by(f32::total_cmp);
            *v = column[column.len() / 2];
        }
    }
    Some(out)
}

fn neutral_points(args: &Args, frames: &[Frame], models: &FaceModels) -> Result<Vec<[f32; 3]>> {
    match (&args.neutral, args.neutral_frame) {
        (Some(n), _) if n == "auto" => {
            median_neutral(frames).ok_or_else(|| anyhow!("--neutral auto: no frame has a face"))
        }
        (Some(path), _) => {
            let (rgb, w, h) = load_rgb(Path::new(path)).context("--neutral")?;
            let mut t = Tracker::new(models.clone());
            let face = t
                .track(&rgb, w, h)?
                .ok_or_else(|| anyhow!("--neutral {path}: no face found"))?;
            Ok(face.points)
        }
        (None, k) => {
            let k = k.unwrap_or(0);
            let f = frames
                .get(k)
                .ok_or_else(|| anyhow!("--neutral-frame {k}: the clip has {} frames", frames.len()))?;
            f.points.clone().ok_or_else(|| {
                anyhow!(
                    "the neutral, frame {k} ({}): {}; name another with --neutral-frame or --neutral",
                    f.name,
                    f.problem.as_deref().unwrap_or("no face")
                )
            })
        }
    }
}

/// Median of each coefficient over a window of frames with a face (`None` frames are skipped).
fn smooth(coeffs: &[Option<Vec<f32>>], window: usize) -> Vec<Option<Vec<f32>>> {
    if window <= 1 {
        return coeffs.to_vec();
    }
    let half = window / 2;
    (0..coeffs.len())
        .map(|i| {
            let own = coeffs[i].as_ref()?;
            let lo = i.saturating_sub(half);
            let hi = (i + half + 1).min(coeffs.len());
            let near: Vec<&Vec<f32>> = coeffs[lo..hi].iter().flatten().collect();
            Some(
                (0..own.len())
                    .map(|j| {
                        let mut v: Vec<f32> = near.iter().map(|c| c[j]).collect();
                        v.sort_by(f32::total_cmp);
                        v[v.len() / 2]
                    })
                    .collect(),
            )
        })
        .collect()
}

fn draw_overlay(rgb: &[u8], w: u32, h: u32, points: Option<&Vec<[f32; 3]>>, text: &str) -> image::RgbaImage {
    let mut img = image::RgbaImage::from_fn(w, h, |x, y| {
        let i = ((y * w + x) * 3) as usize;
        image::Rgba([rgb[i], rgb[i + 1], rgb[i + 2], 255])
    });
    let mut dot = |x: f32, y: f32, r: i64, c: [u8; 4]| {
        for dy in -r..=r {
            for dx in -r..=r {
                let (px, py) = (x.round() as i64 + dx, y.round() as i64 + dy);
                if px >= 0 && py >= 0 && (px as u32) < w && (py as u32) < h {
                    img.put_pixel(px as u32, py as u32, image::Rgba(c));
                }
            }
        }
    };
    if let Some(p) = points {
        for q in p {
            dot(q[0], q[1], 0, [90, 200, 255, 255]);
        }
        if let Some(lm) = vision::ibug68(p) {
            for q in lm {
                dot(q[0], q[1], 1, [40, 255, 40, 255]);
            }
        }
    }
    let scale = if w >= 640 { 3 } else { 2 };
    face_render::draw_text(&mut img, 6, 6, text, scale, image::Rgba([255, 255, 0, 255]));
    img
}

fn write_png_atomic(img: &image::RgbaImage, path: &Path) -> Result<()> {
    let tmp = path.with_extension("png.tmp");
    img.save_with_format(&tmp, image::ImageFormat::Png)
        .with_context(|| format!("writing {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("writing {}", path.display()))
}

fn run(args: &Args) -> Result<()> {
    if !(args.threshold.is_finite() && (0.0..1.0).contains(&args.threshold)) {
        bail!("--threshold must be from 0 to below 1, not {}", args.threshold);
    }
    if args.smooth == 0 {
        bail!("--smooth must be at least 1 (1: no smoothing)");
    }
    let started = Instant::now();
    let models = FaceModels::load()?;
    let mut tracker = Tracker::new(models.clone());
    let Clip {
        frames,
        fps,
        images,
        size: (w, h),
    } = track_all(args, &mut tracker, args.overlay.is_some())?;
    if frames.is_empty() {
        bail!("no frames");
    }
    let neutral = Neutral::new(&neutral_points(args, &frames, &models)?)
        .ok_or_else(|| anyhow!("the neutral's landmarks do not make a face"))?;

    let (head, face) = if args.fit_head {
        let pb = bar(0, "fitting", args.quiet);
        let fit = vision::fit_head(&neutral, &models, args.resolution, 4, |done, of| {
            pb.set_length(of as u64);
            pb.set_position(done as u64);
        })?;
        pb.finish_and_clear();
        if !args.quiet {
            eprintln!(
                "head fitted to the neutral: landmarks {:.1} % -> {:.1} % of the eye width from it (rms)",
                100.0 * fit.error[0],
                100.0 * fit.error[1]
            );
        }
        let head = face::generate_head(&fit.params, args.resolution).context("the fitted head")?;
        let face = face::rig::rig_generated(&head).context("rigging the fitted head")?;
        (head, face)
    } else {
        face::rig::default_face(args.resolution).context("the default head")?
    };
    let mut synth = Synthesizer::new(face, FaceAssets::from_generated(&head), models)
        .context("drawing the rig needs a Vulkan adapter (Mesa's lavapipe works)")?;
    let pb = bar(0, "learning", args.quiet);
    let mut basis = Basis::learn(&mut synth, |done, of| {
        pb.set_length(of as u64);
        pb.set_position(done as u64);
    })?;
    pb.finish_and_clear();
    basis.threshold = args.threshold;

    let feats: Vec<Option<vision::Features>> = frames
        .iter()
        .map(|f| f.points.as_ref().and_then(|p| neutral.features(p)))
        .collect();
    let pb = bar(frames.len(), "analysing", args.quiet);
    let mut coeffs: Vec<Option<Vec<f32>>> = Vec::with_capacity(frames.len());
    for f in &feats {
        coeffs.push(match f {
            Some(f) => {
                let mut a = basis.analyse(f);
                if args.refine {
                    a = synth.refine(&basis, f, &a)?;
                }
                Some(a.coefficients)
            }
            None => None,
        });
        pb.inc(1);
    }
    pb.finish_and_clear();
    let smoothed = smooth(&coeffs, args.smooth);
    let analyses: Vec<Option<Analysis>> = smoothed
        .into_iter()
        .zip(&feats)
        .map(|(c, f)| Some(basis.interpret(c?, &basis.values(f.as_ref()?))))
        .collect();

    if let Some(dir) = &args.overlay {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    let mut out = std::io::stdout().lock();
    let mut rows = Vec::with_capacity(frames.len());
    for (i, (f, a)) in frames.iter().zip(&analyses).enumerate() {
        let text = match (a, &f.problem) {
            (Some(a), _) if a.notation.is_empty() => "neutral".to_string(),
            (Some(a), _) => a.notation.to_string(),
            (None, Some(p)) => format!("({p})"),
            (None, None) => "(cannot be registered onto the neutral)".into(),
        };
        writeln!(out, "{}: {text}", f.name)?;
        let t = i as f64 / fps;
        let row = match (a, &f.points) {
            (Some(a), Some(p)) => {
                let mut r = OpenFaceFrame::from_intensities(i as u64 + 1, t, f.presence, &a.intensities, basis.scale());
                r.landmarks = vision::ibug68(p).map(|l| l.to_vec()).unwrap_or_default();
                r
            }
            _ => {
                let mut r =
                    OpenFaceFrame::from_intensities(i as u64 + 1, t, 0.0, &facs::AuIntensities::new(), basis.scale());
                r.success = false;
                r
            }
        };
        rows.push(row);
        if let (Some(dir), Some(Some(rgb))) = (&args.overlay, images.get(i)) {
            let stem = Path::new(&f.name)
                .file_stem()
                .map_or_else(|| format!("frame_{i:04}"), |s| s.to_string_lossy().into_owned());
            let img = draw_overlay(rgb, w, h, f.points.as_ref(), &text);
            write_png_atomic(&img, &dir.join(format!("{stem}.png")))?;
        }
    }
    if let Some(csv) = &args.csv {
        OpenFaceRecording::from_frames(rows)
            .save(csv)
            .with_context(|| format!("writing {}", csv.display()))?;
    }
    if !args.quiet {
        let found = frames.iter().filter(|f| f.points.is_some()).count();
        eprintln!(
            "{} frames ({found} with a face) in {:.1} s",
            frames.len(),
            started.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

fn main() {
    tension_render::quiet_headless_vulkan();
    let args = Args::parse();
    if let Err(e) = run(&args) {
        eprintln!("recognize: {e:#}");
        std::process::exit(1);
    }
}
