//! The frame exporter: solving, drawing and encoding overlap on their own threads. The caller's
//! thread solves and hands [`FrameJob`]s over short queues to one render thread per
//! [`FaceRenderer`] (round robin), which hand images to an encode thread that puts them back in
//! order and writes the PNGs (and OBJs) under temporary names, then renames them.

use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::time::{Duration, Instant};

use face::Mesh;
use facs::{MuscleStatus, RigidStatus};
use glam::Vec2;
use image::RgbaImage;

use crate::error::AnimateError;
use face_render::{FacePose, FaceRenderer, FaceStyle, View, thumbnail};

/// One frame to draw, from the solver.
#[derive(Clone, Debug)]
pub struct FrameJob {
    /// Frame number (0-based, in order).
    pub index: usize,
    /// File name of its PNG inside [`FrameOutputs::png_dir`] (e.g. `frame_0000.png`).
    pub name: String,
    /// Camera preset.
    pub view: View,
    /// Drawing style.
    pub style: FaceStyle,
    /// What to draw.
    pub pose: FacePose,
    /// The muscle status of the frame (for the CSV).
    pub muscles: MuscleStatus,
    /// The rigid status of the frame.
    pub rigid: RigidStatus,
}

/// Where frames go.
#[derive(Clone, Debug, Default)]
pub struct FrameOutputs {
    /// Folder for the PNGs, or `None` to draw without writing images.
    pub png_dir: Option<PathBuf>,
    /// Folder for one OBJ per frame (`frame_0000.obj`, ..., vertices in the mesh's order).
    pub obj_dir: Option<PathBuf>,
    /// The mesh whose triangles and uvs the OBJs use (positions are replaced per frame).
    pub obj_mesh: Option<Mesh>,
    /// Keep a thumbnail of each frame this wide (for a contact sheet).
    pub thumbnail_width: Option<u32>,
    /// Keep every full image (for callers that compose them, e.g. Fig. 4's sheet).
    pub keep_images: bool,
    /// Hand every frame's pose, in order, to this recorder of an exact glTF playback.
    pub record: Option<std::sync::Arc<std::sync::Mutex<crate::gltf_out::ExactRecorder>>>,
}

/// Busy time of each stage over a whole export.
#[derive(Clone, Copy, Debug, Default)]
pub struct StageTimes {
    /// Solving (the caller's thread, inside the producer).
    pub solve: Duration,
    /// Drawing and reading back.
    pub render: Duration,
    /// PNG encoding and writing (and OBJs).
    pub encode: Duration,
    /// Wall-clock time of the whole export.
    pub wall: Duration,
}

/// What an export produced, in frame order.
#[derive(Debug, Default)]
pub struct ExportReport {
    /// Number of frames.
    pub frames: usize,
    /// The files written (PNGs, OBJs), in order.
    pub written: Vec<PathBuf>,
    /// The 68 landmarks' pixel positions per frame.
    pub landmarks_px: Vec<Vec<Option<Vec2>>>,
    /// Muscle and rigid status per frame.
    pub status: Vec<(MuscleStatus, RigidStatus)>,
    /// Thumbnails when asked for.
    pub thumbnails: Vec<RgbaImage>,
    /// Full images when asked for.
    pub images: Vec<RgbaImage>,
    /// Stage timings.
    pub times: StageTimes,
}

/// Sends frames from the producer to the render threads (round robin); returns `false` once
/// the export has stopped (a later stage failed), so the producer can stop too.
pub struct FrameSink {
    txs: Vec<SyncSender<(usize, FrameJob)>>,
    sent: usize,
    solve: Duration,
    last: Instant,
}

impl FrameSink {
    /// Hands `job` on. Time since the last call (or the start) counts as solving.
    pub fn send(&mut self, job: FrameJob) -> bool {
        self.solve += self.last.elapsed();
        let k = self.sent % self.txs.len().max(1);
        let ok = self.txs.get(k).is_some_and(|tx| tx.send((self.sent, job)).is_ok());
        self.sent += 1;
        self.last = Instant::now();
        ok
    }
}

struct Rendered {
    seq: usize,
    job: FrameJob,
    image: RgbaImage,
    landmarks: Vec<Option<Vec2>>,
}

/// Runs an export: `produce` solves frames on this thread and sends them into the sink; one
/// render thread per renderer in `renderers` draws them (round robin: several renderers keep a
/// software rasteriser's latency from bounding the frame rate); an encode thread puts them back
/// in order, writes them to `outputs` and calls `progress` after each frame. The first error of any stage is
/// returned.
pub fn export_frames(
    renderers: &mut [FaceRenderer],
    outputs: &FrameOutputs,
    progress: &(dyn Fn() + Sync),
    produce: impl FnOnce(&mut FrameSink) -> Result<(), AnimateError>,
) -> Result<ExportReport, AnimateError> {
    if renderers.is_empty() {
        return Err(AnimateError::NoRenderer);
    }
    let start = Instant::now();
    let (img_tx, img_rx) = sync_channel::<Rendered>(2 * renderers.len());
    let mut txs = Vec::new();
    let mut rxs = Vec::new();
    for _ in 0..renderers.len() {
        let (tx, rx) = sync_channel::<(usize, FrameJob)>(2);
        txs.push(tx);
        rxs.push(rx);
    }
    let mut sink = FrameSink {
        txs,
        sent: 0,
        solve: Duration::ZERO,
        last: Instant::now(),
    };
    let (produced, rendered, encoded) = std::thread::scope(|s| {
        let workers: Vec<_> = renderers
            .iter_mut()
            .zip(rxs)
            .map(|(r, rx)| {
                let tx = img_tx.clone();
                s.spawn(move || render_stage(r, rx, tx))
            })
            .collect();
        drop(img_tx);
        let encode = s.spawn(move || encode_stage(outputs, img_rx, progress));
        let produced = produce(&mut sink);
        sink.txs.clear();
        let mut rendered = Ok(Duration::ZERO);
        for w in workers {
            let r = w
                .join()
                .unwrap_or_else(|_| Err(AnimateError::ThreadPanicked { thread: "render" }));
            rendered = match (rendered, r) {
                (Ok(a), Ok(b)) => Ok(a + b),
                (Err(e), _) | (_, Err(e)) => Err(e),
            };
        }
        let encoded = encode
            .join()
            .unwrap_or_else(|_| Err(AnimateError::ThreadPanicked { thread: "encode" }));
        (produced.map(|()| sink.solve), rendered, encoded)
    });
    // The stage that failed first explains best; a producer that stopped because a later
    // stage closed its queue reports that stage's error.
    let render_time = rendered?;
    let (mut report, encode_time) = encoded?;
    let solve_time = produced?;
    report.times = StageTimes {
        solve: solve_time,
        render: render_time,
        encode: encode_time,
        wall: start.elapsed(),
    };
    Ok(report)
}

fn render_stage(
    renderer: &mut FaceRenderer,
    rx: Receiver<(usize, FrameJob)>,
    tx: SyncSender<Rendered>,
) -> Result<Duration, AnimateError> {
    let mut busy = Duration::ZERO;
    for (seq, job) in rx {
        let t = Instant::now();
        let mut image = RgbaImage::new(0, 0);
        let landmarks = renderer.render_pose_into(&job.pose, job.view, job.style, &mut image)?;
        busy += t.elapsed();
        if tx
            .send(Rendered {
                seq,
                job,
                image,
                landmarks,
            })
            .is_err()
        {
            break;
        }
    }
    Ok(busy)
}

fn encode_stage(
    outputs: &FrameOutputs,
    rx: Receiver<Rendered>,
    progress: &(dyn Fn() + Sync),
) -> Result<(ExportReport, Duration), AnimateError> {
    let mut report = ExportReport::default();
    let mut busy = Duration::ZERO;
    let mut obj_mesh = outputs.obj_mesh.clone();
    let mut waiting = std::collections::BTreeMap::new();
    let mut next = 0usize;
    let mut ordered = rx.into_iter().flat_map(|r: Rendered| {
        waiting.insert(r.seq, r);
        let mut ready = Vec::new();
        while let Some(r) = waiting.remove(&next) {
            ready.push(r);
            next += 1;
        }
        ready
    });
    for r in ordered.by_ref() {
        let t = Instant::now();
        if let Some(dir) = &outputs.png_dir {
            let path = dir.join(&r.job.name);
            save_png_fast(&r.image, &path)?;
            report.written.push(path);
        }
        if let (Some(dir), Some(mesh)) = (&outputs.obj_dir, obj_mesh.as_mut()) {
            let path = dir.join(format!("frame_{:04}.obj", r.job.index));
            mesh.positions.clone_from(&r.job.pose.skin);
            face::save_obj(mesh, &path).map_err(|e| AnimateError::Write {
                path: path.clone(),
                source: e.into(),
            })?;
            report.written.push(path);
        }
        if let Some(w) = outputs.thumbnail_width {
            report.thumbnails.push(thumbnail(&r.image, w));
        }
        busy += t.elapsed();
        if outputs.keep_images {
            report.images.push(r.image);
        }
        if let Some(record) = &outputs.record {
            // A recorder poisoned by a panic elsewhere has nothing more to keep.
            if let Ok(mut record) = record.lock() {
                record.push(r.job.index, &r.job.pose);
            }
        }
        report.landmarks_px.push(r.landmarks);
        report.status.push((r.job.muscles, r.job.rigid));
        report.frames += 1;
        progress();
    }
    Ok((report, busy))
}

/// Encodes `image` as PNG with fast compression (a few times quicker than the default, files
/// somewhat larger), in memory.
pub fn encode_png_fast(image: &RgbaImage) -> Result<Vec<u8>, image::ImageError> {
    use image::ImageEncoder;
    use image::codecs::png::{CompressionType, FilterType, PngEncoder};
    let mut bytes = Vec::with_capacity(image.as_raw().len() / 2);
    PngEncoder::new_with_quality(&mut bytes, CompressionType::Fast, FilterType::Adaptive).write_image(
        image.as_raw(),
        image.width(),
        image.height(),
        image::ExtendedColorType::Rgba8,
    )?;
    Ok(bytes)
}

/// [`encode_png_fast`], then written to `path` atomically.
pub fn save_png_fast(image: &RgbaImage, path: &Path) -> Result<(), AnimateError> {
    let bytes = encode_png_fast(image).map_err(|e| AnimateError::Write {
        path: path.to_path_buf(),
        source: e.into(),
    })?;
    write_renamed(path, &bytes, false)
}

/// Writes `bytes` to `path` atomically: a temporary file beside it, synced, then a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), AnimateError> {
    write_renamed(path, bytes, true)
}

/// A temporary file beside `path`, synced to disk when `sync`, renamed over `path`.
fn write_renamed(path: &Path, bytes: &[u8], sync: bool) -> Result<(), AnimateError> {
    let err = |e: std::io::Error| AnimateError::Write {
        path: path.to_path_buf(),
        source: e.into(),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.tmp{}", std::process::id()));
    let written = (|| {
        use std::io::Write;
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        if sync {
            f.sync_all()?;
        }
        Ok(())
    })();
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        return Err(err(e));
    }
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        err(e)
    })
}

/// The `landmarks2d.json` document: image size, view and the 68 landmarks' pixel positions
/// (`[x, y]`, origin top-left; `null` behind the camera) per frame.
pub fn landmarks_json(width: u32, height: u32, view: View, frames: &[Vec<Option<Vec2>>]) -> String {
    let frames: Vec<serde_json::Value> = frames
        .iter()
        .enumerate()
        .map(|(i, lm)| {
            let pts: Vec<serde_json::Value> = lm
                .iter()
                .map(|p| match p {
                    Some(p) => serde_json::json!([p.x, p.y]),
                    None => serde_json::Value::Null,
                })
                .collect();
            serde_json::json!({ "frame": i, "file": format!("frame_{i:04}.png"), "landmarks": pts })
        })
        .collect();
    let doc = serde_json::json!({
        "format": "tension-landmarks2d/1",
        "scheme": "ibug-68",
        "width": width,
        "height": height,
        "view": view.name(),
        "frames": frames,
    });
    serde_json::to_string_pretty(&doc).unwrap_or_default()
}
