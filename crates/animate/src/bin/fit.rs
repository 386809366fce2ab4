//! `fit`: fits a muscle layout's forces to reference shapes by analysis by synthesis.
//!
//! Takes a head with landmarks and a folder of reference shapes (`<name>.obj` in the head's vertex
//! order) with an AU map (`map.json`'s format), or ARKit-named shapes (`mouthSmileLeft.obj`, ...)
//! mapped through facs's ARKit table when no map is given. Each round poses every reference's AUs
//! and scales the peak force of the muscles they drive towards the references' amplitude; it writes
//! the fitted layout (for `animate --layout` and `fidelity --layout`) and reports cosine and
//! amplitude before and after.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::Parser;

use face::fidelity::{self, FitReport, Region};
use face::rig::{MuscleLayout, RigConfig, RigInput};
use face::{Face, load_head};

/// Fits a muscle layout's forces to reference shapes.
#[derive(Parser, Debug)]
#[command(name = "fit", version)]
struct Args {
    /// The head (`.obj/.gltf/.glb`).
    #[arg(long, value_name = "MESH")]
    face: PathBuf,
    /// Its 68-landmark JSON.
    #[arg(long, value_name = "FILE")]
    landmarks: Option<PathBuf>,
    /// Folder of reference shapes.
    #[arg(long, value_name = "DIR")]
    shapes: PathBuf,
    /// AU -> shapes map; without it the folder's ARKit-named shapes are used.
    #[arg(long, value_name = "MAP.json")]
    map: Option<PathBuf>,
    /// The layout to start from (default: the shipped one).
    #[arg(long, value_name = "FILE")]
    layout: Option<PathBuf>,
    /// Measure only vertices 0..N (ICT-FaceKit's face region: 9409).
    #[arg(long, value_name = "N")]
    region: Option<usize>,
    /// Rounds of analysis by synthesis.
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u32).range(1..=10))]
    rounds: u32,
    /// Where to write the fitted layout.
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// Also write the report as JSON.
    #[arg(long, value_name = "FILE")]
    report: Option<PathBuf>,
}

fn main() -> ExitCode {
    animate::quiet_headless_vulkan();
    let args = Args::parse();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fit: error: {}", animate::error::one_line(e.as_ref()));
            ExitCode::FAILURE
        }
    }
}

fn run(args: &Args) -> Result<()> {
    let mut layout = match &args.layout {
        Some(l) => MuscleLayout::load(l).with_context(|| format!("muscle layout {}", l.display()))?,
        None => MuscleLayout::default_layout()?,
    };
    let head = load_head(&args.face, args.landmarks.as_deref())?;
    let Some(lm) = head.landmarks else {
        bail!(
            "{} has no 68 landmarks: give them with --landmarks FILE",
            args.face.display()
        );
    };
    let n = head.mesh.positions.len();
    let region = match args.region {
        Some(k) if k == 0 || k > n => bail!("--region {k}: the head has {n} vertices"),
        Some(k) => Region::first(k, n),
        None => Region::all(n),
    };
    let references = match &args.map {
        Some(map) => fidelity::load_references(&args.shapes, map, &head.mesh.positions)?,
        None => fidelity::load_arkit_references(&args.shapes, &head.mesh.positions)?,
    };
    if references.is_empty() {
        bail!(
            "{}: no reference shapes (give --map, or name the OBJs after ARKit blendshapes)",
            args.shapes.display()
        );
    }
    let rig = |layout: &MuscleLayout| {
        Face::new(
            RigInput::new(&head.mesh, &lm),
            layout,
            &RigConfig::default(),
            Face::default_solver_config(),
        )
    };
    let report = fidelity::fit_forces(&mut layout, &references, &region, args.rounds as usize, rig, |line| {
        eprintln!("fit: {line}")
    })?;
    println!(
        "{:<16} {:>10} {:>10} {:>10} {:>10}",
        "reference", "cos before", "amp before", "cos after", "amp after"
    );
    for (b, a) in report.before.iter().zip(&report.after) {
        println!("{:<16} {:>10.3} {:>10.3} {:>10.3} {:>10.3}", b.0, b.1, b.2, a.1, a.2);
    }
    let (cb, ab) = FitReport::means(&report.before);
    let (ca, aa) = FitReport::means(&report.after);
    println!("mean             {cb:>10.3} {ab:>10.3} {ca:>10.3} {aa:>10.3}");
    for (m, f) in &report.factors {
        println!("force x {f:.3}  {m}");
    }
    animate::pipeline::write_atomic(&args.out, layout.to_json_string().as_bytes())
        .with_context(|| format!("writing {}", args.out.display()))?;
    if let Some(path) = &args.report {
        animate::pipeline::write_atomic(path, serde_json::to_string_pretty(&report)?.as_bytes())
            .with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(())
}
