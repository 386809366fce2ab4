//! File > Export timeline: the project's timeline as PNG frames and an exact-playback glTF, through
//! `animate`'s own code (its frame plan, its solve-render-encode pipeline, its glTF recorder and its
//! staged outputs, swapped in whole or not at all), on a thread of its own with a progress count.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::thread::JoinHandle;

use animate::animation::{FramePlan, solve_plan};
use animate::gltf_out::ExactRecorder;
use animate::output::OutputSet;
use animate::pipeline::{FrameOutputs, export_frames, landmarks_json, write_atomic};
use face::{Face, Mesh};
use face_render::{FaceAssets, FaceRenderer, FaceStyle, View};
use facs::{IntensityScale, MuscleTable, Timeline};
use tension_render::RenderConfig;

/// What to export.
#[derive(Clone, Debug)]
pub struct ExportRequest {
    /// The timeline, sampled from 0 to its end.
    pub timeline: Timeline,
    /// The AU table it is posed through.
    pub table: MuscleTable,
    /// Frames per second.
    pub fps: f64,
    /// Image size, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
    /// Camera preset.
    pub view: View,
    /// Drawing style.
    pub style: FaceStyle,
    /// Folder for `frame_0000.png`, ... and `landmarks2d.json` (replaced whole), if any.
    pub png_dir: Option<PathBuf>,
    /// The glTF (`.glb` or `.gltf`) with the frames as an exact playback, if any.
    pub gltf: Option<PathBuf>,
}

/// The head an export poses: the neutral rigged face, its mesh and what it brings for drawing.
#[derive(Clone, Debug)]
pub struct ExportHead {
    /// The face at rest (rigged with the project's layout and table).
    pub face: Face,
    /// The skin mesh (triangles and uvs for the glTF).
    pub mesh: Mesh,
    /// Colours and rigid parts.
    pub assets: FaceAssets,
}

/// An export under way.
#[derive(Debug)]
pub struct ExportJob {
    done: Arc<AtomicUsize>,
    total: usize,
    finished: Arc<AtomicBool>,
    handle: Option<JoinHandle<Result<String, String>>>,
}

impl ExportJob {
    /// Checks `request` (frame count, outputs) and starts the export on its own thread.
    pub fn start(head: ExportHead, request: ExportRequest) -> Result<ExportJob, String> {
        if request.png_dir.is_none() && request.gltf.is_none() {
            return Err("nothing to export: give a frames folder, a glTF file or both".into());
        }
        let plan = FramePlan::timeline(&request.timeline, &IntensityScale::default(), request.fps, None)
            .map_err(|e| e.to_string())?;
        let total = plan.len();
        let done = Arc::new(AtomicUsize::new(0));
        let finished = Arc::new(AtomicBool::new(false));
        let (d, f) = (done.clone(), finished.clone());
        let handle = std::thread::Builder::new()
            .name("editor export".into())
            .spawn(move || {
                let r = run(head, request, plan, &d);
                f.store(true, Ordering::Release);
                r
            })
            .map_err(|e| format!("cannot start the export: {e}"))?;
        Ok(ExportJob {
            done,
            total,
            finished,
            handle: Some(handle),
        })
    }

    /// Frames written so far, and in all.
    pub fn progress(&self) -> (usize, usize) {
        (self.done.load(Ordering::Acquire).min(self.total), self.total)
    }

    /// Whether the export has ended (written, or failed).
    pub fn is_finished(&self) -> bool {
        self.finished.load(Ordering::Acquire)
    }

    /// Waits for the end: what was written, or why nothing was.
    pub fn join(mut self) -> Result<String, String> {
        match self.handle.take().map(JoinHandle::join) {
            Some(Ok(r)) => r,
            Some(Err(_)) => Err("the export thread failed".into()),
            None => Err("the export was already taken".into()),
        }
    }
}

fn run(head: ExportHead, request: ExportRequest, plan: FramePlan, done: &AtomicUsize) -> Result<String, String> {
    let s = |e: animate::AnimateError| e.to_string();
    let mut outputs = OutputSet::new(&[]);
    let png_dir = match &request.png_dir {
        Some(d) => Some(outputs.dir("frames folder", d).map_err(s)?),
        None => None,
    };
    let gltf = match &request.gltf {
        Some(p) => Some(outputs.file("glTF", p).map_err(s)?),
        None => None,
    };
    outputs.check_contents().map_err(s)?;
    outputs.create().map_err(s)?;
    let ExportHead { face, mesh, assets } = head;
    let neutral = face.clone();
    let mut face = face;
    face.set_table(request.table.clone());
    // Each frame is one warm-started increment from the last, as `animate --timeline` solves it.
    face.set_increments(1);
    let config = RenderConfig {
        width: request.width,
        height: request.height,
        msaa: false,
    };
    let mut renderers = vec![FaceRenderer::new(&face, assets.clone(), config).map_err(|e| e.to_string())?];
    let recorder = gltf.as_ref().map(|_| {
        let times = plan.times.iter().map(|&t| t as f32).collect();
        Arc::new(std::sync::Mutex::new(ExactRecorder::new(times, assets.parts.clone())))
    });
    let spec = FrameOutputs {
        png_dir: png_dir.clone(),
        record: recorder.clone(),
        ..FrameOutputs::default()
    };
    let (view, style, table) = (request.view, request.style, request.table.clone());
    let progress = || {
        done.fetch_add(1, Ordering::AcqRel);
    };
    let report = export_frames(&mut renderers, &spec, &progress, |sink| {
        solve_plan(&mut face, &plan, &table, view, style, sink)
    })
    .map_err(s)?;
    // The outputs' spec holds the recorder too.
    drop(spec);
    let mut wrote = Vec::new();
    if let (Some(dir), Some(target)) = (&png_dir, &request.png_dir) {
        write_atomic(
            &dir.join("landmarks2d.json"),
            landmarks_json(request.width, request.height, view, &report.landmarks_px).as_bytes(),
        )
        .map_err(s)?;
        wrote.push(format!("{} frames in {}", report.frames, target.display()));
    }
    if let (Some(path), Some(recorder), Some(target)) = (&gltf, recorder, &request.gltf) {
        let recorder = Arc::try_unwrap(recorder)
            .map_err(|_| "the frame recorder is still shared".to_string())?
            .into_inner()
            .map_err(|_| "a frame thread failed while recording the glTF".to_string())?;
        let mut base = Mesh::new(neutral.skin_positions(), mesh.triangles.clone());
        base.uvs = mesh.uvs.clone();
        let content = recorder.finish(base, assets.colors.clone(), *neutral.landmarks(), "timeline");
        content.save(path).map_err(|e| format!("{}: {e}", target.display()))?;
        wrote.push(format!("glTF {}", target.display()));
    }
    outputs.commit().map_err(s)?;
    Ok(format!("exported {}", wrote.join(" and ")))
}
