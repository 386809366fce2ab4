//! `animate`: FACS in, frames out.
//!
//! With no arguments it reproduces the seed paper's Fig. 4 series on the default head into
//! `./out/` (every action at intensity E). With `--aus` (notation or an emotion name) it animates
//! from neutral to that expression; with `--timeline` it plays a facs JSON timeline or an
//! OpenFace CSV. Frames go to `--out` as `frame_0000.png`, ... plus `landmarks2d.json`; a contact
//! sheet, a glTF with morph targets, OBJs per frame and the muscle status CSV on request.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use animate::progress::bar;
use anyhow::{Context, Result, bail};
use clap::{Parser, ValueEnum};
use tension_core::BackendChoice;

use animate::animation::{DEFAULT_RESOLUTION, FramePlan, load_timeline_with, parse_aus, solve_plan};
use animate::fig4;
use animate::gltf_out;
use animate::output::OutputSet;
use animate::pipeline::{FrameOutputs, export_frames, landmarks_json, write_atomic};
use face::export::bake::{bake_pose_count, bake_targets};
use face::parts::HeadPart;
use face::rig::{MuscleLayout, RigConfig, RigInput};
use face::{Face, Mesh};
use face_render::{FaceAssets, FaceRenderer, FaceStyle, View};
use face_render::{SheetLayout, contact_sheet};
use facs::{IntensityScale, MuscleTable, RigidStatus, muscle_status_csv_header};
use tension_render::RenderConfig;

/// Which solver runs the tension net: tension-core's [`BackendChoice`] on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct BackendArg(BackendChoice);

impl ValueEnum for BackendArg {
    fn value_variants<'a>() -> &'a [Self] {
        &[
            BackendArg(BackendChoice::Auto),
            BackendArg(BackendChoice::Cpu),
            BackendArg(BackendChoice::Gpu),
        ]
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        use clap::builder::PossibleValue;
        Some(match self.0 {
            BackendChoice::Auto => PossibleValue::new("auto")
                .help("The GPU solver on a hardware adapter, else the parallel CPU solver (with a one-line notice)"),
            BackendChoice::Cpu => PossibleValue::new("cpu").help("The parallel CPU solver"),
            BackendChoice::Gpu => PossibleValue::new("gpu")
                .help("The GPU solver (WGSL compute); no adapter, or a build without it, is an error"),
        })
    }
}

impl std::fmt::Display for BackendArg {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = self.to_possible_value().expect("every choice has a name");
        f.write_str(v.get_name())
    }
}

/// The solver backend for `choice`, with the notice to print when `auto` settles for the CPU: the
/// one adapter policy of tension-core (software adapters such as lavapipe are passed over, told by
/// wgpu's device type).
fn solver_backend(choice: BackendArg) -> Result<(tension_core::Backend, Option<String>)> {
    match choice.0 {
        BackendChoice::Gpu => choice
            .0
            .resolve()
            .map_err(|e| anyhow::anyhow!("--backend gpu: the GPU solver cannot run here: {e}")),
        other => Ok(other
            .resolve()
            .unwrap_or((tension_core::Backend::Parallel, Some("using the CPU solver".into())))),
    }
}

/// A camera preset on the command line: face-render's [`View`], spelt by its name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct ViewArg(View);

impl ValueEnum for ViewArg {
    fn value_variants<'a>() -> &'a [Self] {
        const ALL: [ViewArg; 4] = [
            ViewArg(View::ALL[0]),
            ViewArg(View::ALL[1]),
            ViewArg(View::ALL[2]),
            ViewArg(View::ALL[3]),
        ];
        &ALL
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        Some(clap::builder::PossibleValue::new(self.0.name()).help(self.0.description()))
    }
}

impl std::fmt::Display for ViewArg {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.0.name())
    }
}

/// A drawing style on the command line: face-render's [`FaceStyle`], spelt by its name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct StyleArg(FaceStyle);

impl ValueEnum for StyleArg {
    fn value_variants<'a>() -> &'a [Self] {
        const ALL: [StyleArg; 3] = [
            StyleArg(FaceStyle::ALL[0]),
            StyleArg(FaceStyle::ALL[1]),
            StyleArg(FaceStyle::ALL[2]),
        ];
        &ALL
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        Some(clap::builder::PossibleValue::new(self.0.name()).help(self.0.description()))
    }
}

impl std::fmt::Display for StyleArg {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.0.name())
    }
}

/// Muscle-driven facial animation (Platt & Badler 1981): FACS in, frames out.
///
/// With no arguments: the paper's Fig. 4 series on the default head into ./out/ (every action at
/// intensity E), with a labelled contact sheet out/fig4.png.
#[derive(Parser, Debug)]
#[command(name = "animate", version, about, long_about)]
struct Args {
    /// The head: `default` (the generated head) or a mesh file (.obj, .gltf, .glb).
    #[arg(long, value_name = "default|MESH", default_value = "default")]
    face: String,
    /// The 68 landmarks of an imported head (JSON), unless its glTF extras have them.
    #[arg(long, value_name = "FILE")]
    landmarks: Option<PathBuf>,
    /// A muscle layout (JSON) instead of the shipped one.
    #[arg(long, value_name = "FILE")]
    layout: Option<PathBuf>,
    /// An AU-to-muscle table (facs JSON, e.g. what `fit --table-out` writes): the rows it lists
    /// replace the built-in ones.
    #[arg(long, value_name = "FILE")]
    table: Option<PathBuf>,
    /// Animate from neutral to this AU set (FACS notation like `R1+2B+4C`, or an emotion name).
    #[arg(long, value_name = "NOTATION", conflicts_with = "timeline")]
    aus: Option<String>,
    /// Play a facs JSON timeline or an OpenFace CSV (by extension or content).
    #[arg(long, value_name = "FILE")]
    timeline: Option<PathBuf>,
    /// In an OpenFace CSV, read the AUxx_r intensities alone: by default an AU whose AUxx_c
    /// (presence) is 0 in a frame is absent there, as OpenFace's convention has it.
    #[arg(long, requires = "timeline")]
    ignore_presence: bool,
    /// Number of frames: of the --aus ramp (default 24), or at most this many of the timeline.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=100_000))]
    frames: Option<u32>,
    /// Frames per second (timeline sampling and the glTF animation's times).
    #[arg(long, value_name = "F", default_value_t = 24.0, value_parser = parse_fps)]
    fps: f64,
    /// Solver increments per change of muscle status (the paper's n; each increment is solved
    /// to convergence, only the last is a frame). Default: 1 per animation frame, 4 for the
    /// poses of Fig. 4 and the glTF's morph targets.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=1000))]
    increments: Option<u32>,
    /// Image size in pixels.
    #[arg(long, value_name = "WxH", default_value = "512x512", value_parser = parse_size)]
    size: Size,
    /// Camera preset of the frames.
    #[arg(long, value_enum, default_value_t = ViewArg(View::Front))]
    view: ViewArg,
    /// How the frames are drawn.
    #[arg(long, value_enum, default_value_t = StyleArg(FaceStyle::Shaded))]
    style: StyleArg,
    /// 4x multisampling (smooth edges; about three times slower on a software rasteriser).
    /// Default: on for Fig. 4, off for animation frames (30+ frames/s on two cores).
    #[arg(long, value_enum, value_name = "on|off")]
    msaa: Option<Switch>,
    /// Draw the 68 landmarks on the frames.
    #[arg(long)]
    show_landmarks: bool,
    /// Output folder of the frames (frame_0000.png, ... and landmarks2d.json; Fig. 4's panels).
    #[arg(long, value_name = "DIR", default_value = "out")]
    out: PathBuf,
    /// Also write a contact sheet of the frames (Fig. 4: where its sheet goes, default out/fig4.png).
    #[arg(long, value_name = "FILE")]
    sheet: Option<PathBuf>,
    /// Also write a glTF (.glb or .gltf) of the head, its eyeballs and mouth interior, and the
    /// animation (see --gltf-mode).
    #[arg(long, value_name = "FILE")]
    gltf: Option<PathBuf>,
    /// What the glTF holds: `exact` plays the solved frames back exactly (one morph target per
    /// key frame, weighted one-hot); `authoring` has a target per AU and side and per ARKit
    /// name, and an animation that blends them linearly (an approximation). Without an
    /// animation (no --aus or --timeline) the glTF is the authoring one.
    #[arg(long, value_enum, value_name = "MODE", default_value_t = GltfModeArg::Exact)]
    gltf_mode: GltfModeArg,
    /// Also write one OBJ per frame (frame_0000.obj, ...), vertices in the input mesh's order.
    #[arg(long, value_name = "DIR")]
    obj_dir: Option<PathBuf>,
    /// Also write the muscle and rigid status of every frame as CSV.
    #[arg(long, value_name = "FILE")]
    muscles_csv: Option<PathBuf>,
    /// Solver backend.
    #[arg(long, value_enum, default_value_t = BackendArg(BackendChoice::Auto))]
    backend: BackendArg,
    /// Render threads, each with its own device (a software rasteriser draws two frames at once
    /// faster than one after the other).
    #[arg(long, value_name = "N", default_value_t = 2, value_parser = clap::value_parser!(u32).range(1..=8))]
    render_threads: u32,
    /// Vertex count of the default head.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_RESOLUTION)]
    resolution: usize,
    /// Print nothing but errors.
    #[arg(long, short)]
    quiet: bool,
}

/// What the glTF holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum GltfModeArg {
    /// The solved frames, exactly: one morph target per key frame.
    Exact,
    /// A morph target per AU and side and per ARKit name; the animation blends them linearly.
    Authoring,
}

/// On or off.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Switch {
    /// On.
    On,
    /// Off.
    Off,
}

/// An image size.
#[derive(Clone, Copy, Debug)]
struct Size {
    width: u32,
    height: u32,
}

fn parse_size(s: &str) -> Result<Size, String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("`{}` is not WIDTHxHEIGHT (e.g. 512x512)", clip(s)))?;
    let n = |v: &str| {
        v.trim()
            .parse::<u32>()
            .map_err(|_| format!("`{}` is not WIDTHxHEIGHT (e.g. 512x512)", clip(s)))
    };
    let (width, height) = (n(w)?, n(h)?);
    if width == 0 || height == 0 || width > 8192 || height > 8192 {
        return Err(format!("`{}`: width and height must be 1 to 8192 pixels", clip(s)));
    }
    Ok(Size { width, height })
}

fn parse_fps(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(f) if f.is_finite() && (0.01..=1000.0).contains(&f) => Ok(f),
        _ => Err(format!("`{}` is not a frame rate in [0.01, 1000]", clip(s))),
    }
}

fn main() -> ExitCode {
    animate::quiet_headless_vulkan();
    let args = Args::parse();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("animate: error: {}", animate::error::one_line(e.as_ref()));
            ExitCode::FAILURE
        }
    }
}

/// A line of progress on stderr unless `--quiet`.
fn say(args: &Args, line: impl std::fmt::Display) {
    if !args.quiet {
        eprintln!("{line}");
    }
}

fn clip(s: &str) -> String {
    face::error::clip(s)
}

/// A head ready to animate: the rigged face, what it draws with, and its mesh (for OBJ and glTF).
struct Head {
    face: Face,
    assets: FaceAssets,
    mesh: Mesh,
    parts: Vec<HeadPart>,
}

/// The head and layout as read and checked, before anything is rigged (or a GPU probed).
enum Loaded {
    Generated(Box<face::GeneratedHead>, MuscleLayout),
    Imported(Box<(face::ImportedHead, face::Landmarks68)>, MuscleLayout),
}

fn load_inputs(args: &Args) -> Result<Loaded> {
    let layout = match &args.layout {
        Some(l) => MuscleLayout::load(l).context("--layout")?,
        None => MuscleLayout::default_layout()?,
    };
    if args.face == "default" {
        if args.landmarks.is_some() {
            bail!("--landmarks is for an imported head (--face MESH); the default head knows its own");
        }
        let head = face::generate_head(&face::HeadParams::default(), args.resolution)?;
        return Ok(Loaded::Generated(Box::new(head), layout));
    }
    let path = Path::new(&args.face);
    let size = std::fs::metadata(path).map(|m| m.len()).unwrap_or(0);
    say(
        args,
        format!("loading {} ({:.1} MB)", path.display(), size as f64 / 1e6),
    );
    let t = Instant::now();
    let imported = face::load_head(path, args.landmarks.as_deref())?;
    let Some(landmarks) = imported.landmarks else {
        bail!(
            "{} has no 68 landmarks: give them with --landmarks FILE (JSON)",
            path.display()
        );
    };
    // Checked here as well as by the rig, so that bad landmarks fail before the GPU is probed.
    landmarks.check_geometry(&imported.mesh.positions).map_err(|why| {
        anyhow::anyhow!(
            "{}: the 68 landmarks do not describe a face: {why}",
            landmark_source(args)
        )
    })?;
    say(
        args,
        format!(
            "loaded {} vertices, {} triangles in {:.1} s",
            imported.mesh.vertex_count(),
            imported.mesh.triangle_count(),
            t.elapsed().as_secs_f64()
        ),
    );
    Ok(Loaded::Imported(Box::new((imported, landmarks)), layout))
}

/// Where the landmarks came from, for messages.
fn landmark_source(args: &Args) -> String {
    match &args.landmarks {
        Some(l) => l.display().to_string(),
        None => format!("{} (extras landmarks68)", args.face),
    }
}

fn rig(args: &Args, loaded: Loaded, backend: tension_core::Backend) -> Result<Head> {
    let solver = tension_core::SolverConfig {
        backend,
        ..Face::default_solver_config()
    };
    let t = Instant::now();
    let head = match loaded {
        Loaded::Generated(head, layout) => {
            let mut face = Face::new(RigInput::generated(&head), &layout, &RigConfig::default(), solver)?;
            face.set_increments(args.increments.unwrap_or(4));
            let assets = FaceAssets::from_generated(&head);
            Head {
                parts: assets.parts.clone(),
                assets,
                mesh: head.mesh,
                face,
            }
        }
        Loaded::Imported(imported, layout) => {
            let (imported, landmarks) = *imported;
            let mesh = imported.mesh;
            say(args, format!("rigging {} vertices", mesh.vertex_count()));
            let mut face = Face::new(RigInput::new(&mesh, &landmarks), &layout, &RigConfig::default(), solver)
                .with_context(|| format!("rigging {}", args.face))?;
            face.set_increments(args.increments.unwrap_or(4));
            say(args, format!("rigged in {:.1} s", t.elapsed().as_secs_f64()));
            // What a glTF brings beside the skin is drawn and exported as it is: its colours
            // (when one per vertex) and its other meshes, held still (a file says nothing of
            // what carries them).
            let colors = imported.colors.filter(|c| c.len() == mesh.vertex_count());
            let parts: Vec<HeadPart> = imported
                .parts
                .into_iter()
                .map(|p| HeadPart {
                    name: p.name,
                    mesh: p.mesh,
                    colors: p.colors,
                    motion: face::parts::PartMotion::Skull,
                })
                .collect();
            Head {
                face,
                assets: FaceAssets {
                    colors,
                    parts: parts.clone(),
                },
                mesh,
                parts,
            }
        }
    };
    Ok(head)
}

fn run(args: &Args) -> Result<()> {
    let started = Instant::now();
    let scale = IntensityScale::default();
    let table = match &args.table {
        Some(t) => MuscleTable::load(t).map_err(|e| anyhow::anyhow!("--table {}: {e}", t.display()))?,
        None => MuscleTable::default(),
    };
    let animating = args.aus.is_some() || args.timeline.is_some();
    if !animating {
        for (given, flag) in [
            (args.obj_dir.is_some(), "--obj-dir"),
            (args.muscles_csv.is_some(), "--muscles-csv"),
            (args.frames.is_some(), "--frames"),
        ] {
            if given {
                bail!("{flag} needs an animation: give --aus NOTATION or --timeline FILE");
            }
        }
    }
    if let Some(g) = &args.gltf {
        let ext = g.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        if !matches!(ext.as_deref(), Some("glb" | "gltf")) {
            bail!("--gltf {}: the file name must end in .glb or .gltf", g.display());
        }
    }
    // Every output path is checked before any input is read or any work is done.
    let mut inputs: Vec<(&str, &Path)> = Vec::new();
    if args.face != "default" {
        inputs.push(("--face", Path::new(&args.face)));
    }
    for (flag, p) in [
        ("--landmarks", &args.landmarks),
        ("--layout", &args.layout),
        ("--table", &args.table),
        ("--timeline", &args.timeline),
    ] {
        if let Some(p) = p {
            inputs.push((flag, p.as_path()));
        }
    }
    let mut outputs = OutputSet::new(&inputs);
    let out_dir = outputs.dir("--out", &args.out)?;
    let obj_dir = args.obj_dir.as_ref().map(|d| outputs.dir("--obj-dir", d)).transpose()?;
    let sheet_target = match (animating, &args.sheet) {
        (false, sheet) => Some(sheet.clone().unwrap_or_else(|| args.out.join("fig4.png"))),
        (true, sheet) => sheet.clone(),
    };
    let sheet = sheet_target.as_ref().map(|s| outputs.file("--sheet", s)).transpose()?;
    let muscles_csv = args
        .muscles_csv
        .as_ref()
        .map(|c| outputs.file("--muscles-csv", c))
        .transpose()?;
    let gltf_out = args.gltf.as_ref().map(|g| outputs.file("--gltf", g)).transpose()?;
    outputs.check_contents()?;

    // The animation input, then the head: read and checked before the GPU is probed.
    let plan = match (&args.aus, &args.timeline) {
        (Some(aus), _) => Some(FramePlan::ramp(
            &parse_aus(aus)?,
            &scale,
            args.frames.unwrap_or(24) as usize,
            args.fps,
        )),
        (None, Some(path)) => {
            let presence = if args.ignore_presence {
                facs::Presence::Ignore
            } else {
                facs::Presence::Gates
            };
            let tl = load_timeline_with(path, &scale, presence)?;
            let plan = FramePlan::timeline(&tl, &scale, args.fps, args.frames.map(|f| f as usize))
                .with_context(|| format!("--timeline {}", path.display()))?;
            if plan.is_empty() {
                bail!("{}: the timeline has no frames", path.display());
            }
            Some(plan)
        }
        (None, None) => None,
    };

    let loaded = load_inputs(args)?;
    let (backend, notice) = solver_backend(args.backend)?;
    if let Some(n) = notice {
        say(args, format!("note: {n}"));
    }
    let mut head = rig(args, loaded, backend)?;
    head.face.set_table(table.clone());
    let config = RenderConfig {
        width: args.size.width,
        height: args.size.height,
        msaa: args.msaa.map_or(!animating, |m| m == Switch::On),
    };
    let mut renderer = FaceRenderer::new(&head.face, head.assets.clone(), config)?;
    renderer.show_landmarks = args.show_landmarks;
    let mut renderers = vec![renderer];
    for _ in 1..args.render_threads {
        let r = renderers[0].duplicate()?;
        renderers.push(r);
    }
    // Fig. 4 and the glTF's targets pose from neutral in one go (4 increments unless told);
    // an animation's frames are already small steps (1 increment per frame unless told).
    let neutral = head.face.clone();
    head.face.set_increments(args.increments.unwrap_or(1));
    say(
        args,
        format!(
            "head: {} vertices; drawing on {}",
            head.face.vertex_count(),
            renderers[0].renderer().adapter_summary()
        ),
    );

    outputs.create()?;
    let mut wrote: Vec<String> = Vec::new();
    let recorder = match (&plan, &gltf_out) {
        (Some(plan), Some(_)) if args.gltf_mode == GltfModeArg::Exact => {
            let times = plan.times.iter().map(|&t| t as f32).collect();
            Some(std::sync::Arc::new(std::sync::Mutex::new(
                gltf_out::ExactRecorder::new(times, head.parts.clone()),
            )))
        }
        _ => None,
    };
    match &plan {
        None => {
            let sheet = sheet.clone().unwrap_or_else(|| out_dir.join("fig4.png"));
            let pb = bar(fig4::PANELS.len(), "fig. 4", args.quiet);
            let out = fig4::render_fig4(&neutral, &mut renderers, &out_dir, &sheet, &|| pb.inc(1))?;
            pb.finish_and_clear();
            for (p, panel) in out.panels.iter().zip(fig4::PANELS.iter()) {
                wrote.push(format!("{}  ({})", shown(&outputs, p), fig4::label(panel)));
            }
            wrote.push(format!("{}  (contact sheet)", shown(&outputs, &out.sheet)));
            wrote.push(format!(
                "{}  (landmark pixels per panel)",
                shown(&outputs, &out.landmarks)
            ));
        }
        Some(plan) => {
            let outputs_spec = FrameOutputs {
                png_dir: Some(out_dir.clone()),
                obj_dir: obj_dir.clone(),
                obj_mesh: obj_dir.as_ref().map(|_| head.mesh.clone()),
                thumbnail_width: sheet.as_ref().map(|_| (args.size.width / 2).clamp(64, 256)),
                keep_images: false,
                record: recorder.clone(),
            };
            let pb = bar(plan.len(), "frames", args.quiet);
            let (view, style) = (args.view.0, args.style.0);
            let face = &mut head.face;
            let report = export_frames(&mut renderers, &outputs_spec, &|| pb.inc(1), |sink| {
                solve_plan(face, plan, &table, view, style, sink)
            })?;
            pb.finish_and_clear();
            write_atomic(
                &out_dir.join("landmarks2d.json"),
                landmarks_json(args.size.width, args.size.height, view, &report.landmarks_px).as_bytes(),
            )?;
            let t = report.times;
            wrote.push(format!(
                "{}/frame_0000.png .. frame_{:04}.png  ({} frames, {}x{}, {} {}; {:.1} frames/s: solve {:.1} ms, render {:.1} ms, encode {:.1} ms per frame)",
                args.out.display(),
                report.frames.saturating_sub(1),
                report.frames,
                args.size.width,
                args.size.height,
                view.name(),
                style.name(),
                report.frames as f64 / t.wall.as_secs_f64().max(1e-9),
                t.solve.as_secs_f64() * 1e3 / report.frames.max(1) as f64,
                t.render.as_secs_f64() * 1e3 / report.frames.max(1) as f64,
                t.encode.as_secs_f64() * 1e3 / report.frames.max(1) as f64,
            ));
            if let Some(dir) = &args.obj_dir {
                wrote.push(format!("{}/frame_0000.obj ..  ({} OBJs)", dir.display(), report.frames));
            }
            wrote.push(format!(
                "{}  (68 landmark pixels per frame)",
                args.out.join("landmarks2d.json").display()
            ));
            if let (Some(sheet), Some(target)) = (&sheet, &sheet_target) {
                let cells: Vec<_> = report
                    .thumbnails
                    .iter()
                    .cloned()
                    .enumerate()
                    .map(|(i, img)| (img, format!("{i} {:.2}S", plan.times[i])))
                    .collect();
                let w = cells.first().map(|c| c.0.width()).unwrap_or(128);
                let img = contact_sheet(&cells, SheetLayout::for_count(cells.len(), w));
                tension_render::save_png_atomic(&img, sheet)
                    .with_context(|| format!("cannot write {}", target.display()))?;
                wrote.push(format!("{}  (contact sheet)", target.display()));
            }
            if let (Some(csv), Some(target)) = (&muscles_csv, &args.muscles_csv) {
                let mut text = format!(
                    "frame,time_s,{},{}\n",
                    muscle_status_csv_header(),
                    RigidStatus::csv_header()
                );
                for (i, (m, r)) in report.status.iter().enumerate() {
                    text.push_str(&format!("{i},{},{},{}\n", plan.times[i], m.csv_row(), r.csv_row()));
                }
                write_atomic(csv, text.as_bytes())?;
                wrote.push(format!("{}  (muscle and rigid status per frame)", target.display()));
            }
        }
    }

    if let (Some(path), Some(target)) = (&gltf_out, &args.gltf) {
        let t = Instant::now();
        let mut base = Mesh::new(neutral.skin_positions(), head.mesh.triangles.clone());
        base.uvs = head.mesh.uvs.clone();
        let colors = head.assets.colors.clone();
        let landmarks = *neutral.landmarks();
        let name = args.aus.clone().unwrap_or_else(|| "timeline".to_string());
        let exact = match recorder {
            Some(r) => Some(
                std::sync::Arc::try_unwrap(r)
                    .map_err(|_| anyhow::anyhow!("the frame recorder is still shared after the frames were written"))?
                    .into_inner()
                    .map_err(|_| anyhow::anyhow!("a frame thread failed while recording the glTF's frames"))?,
            ),
            None => None,
        }
        .zip(plan.as_ref());
        let (content, what) = match exact {
            Some((recorder, plan)) => {
                let content = recorder.finish(base, colors, landmarks, &name);
                let keys = content.animation.as_ref().map_or(0, |a| a.times_s.len());
                (content, format!("exact playback: {keys} key frames of {}", plan.len()))
            }
            None => {
                say(
                    args,
                    format!("baking {} poses for the glTF's morph targets", bake_pose_count()),
                );
                let pb = bar(bake_pose_count(), "baking", args.quiet);
                let targets = bake_targets(&neutral, &table, &|| pb.inc(1))?;
                pb.finish_and_clear();
                let times: Vec<f32> = plan
                    .as_ref()
                    .map(|p| p.times.iter().map(|&t| t as f32).collect())
                    .unwrap_or_default();
                let animation = plan
                    .as_ref()
                    .map(|p| (name.as_str(), times.as_slice(), p.intensities.as_slice()));
                let content = gltf_out::authoring(base, colors, &head.parts, landmarks, &targets, animation);
                let what = format!(
                    "authoring: {} targets per AU and ARKit name{}",
                    content.targets.len(),
                    if content.animation.is_some() {
                        ", weights animation"
                    } else {
                        ""
                    }
                );
                (content, what)
            }
        };
        content
            .save(path)
            .with_context(|| format!("cannot write {}", target.display()))?;
        wrote.push(format!(
            "{}  (glTF, {what}; {} morph targets in all; {:.1} s)",
            target.display(),
            content.target_count(),
            t.elapsed().as_secs_f64()
        ));
    }

    // Every output was written: swap the whole set in.
    outputs.commit()?;
    if !args.quiet {
        println!("wrote:");
        for w in &wrote {
            println!("  {w}");
        }
        println!("in {:.1} s", started.elapsed().as_secs_f64());
    }
    Ok(())
}

/// A staged path as the user will find it after the commit, relative where the user gave it so.
fn shown(outputs: &OutputSet, staged: &Path) -> String {
    let target = outputs.final_path(staged);
    let cwd = std::env::current_dir().unwrap_or_default();
    target.strip_prefix(&cwd).unwrap_or(&target).display().to_string()
}
